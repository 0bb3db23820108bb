//! Prints the parameter specs the page builds its controls from (for the browser tests):
//! `cargo run -p waylay-wasm --example specs`.

fn main() {
    println!("{}", waylay_wasm::specs_json());
}
