//! Prints the parameter specs the page builds its controls from, as the browser's scenario
//! reader accepts them (this crate's features: no MPC): `web/build.sh` writes them to
//! `web/pkg/specs.json`, and the browser tests compare the controls with them.
//! `cargo run -p waylay-wasm --example specs`.

fn main() {
    println!("{}", waylay_scenario::specs::specs_json());
}
