//! The hand-written floor of one run, for callgrind beside `one_run`:
//! `cargo build --release -p waylay-core --examples`, then
//! `valgrind --tool=callgrind target/release/examples/floor_run` (and `one_run`).

#[path = "../benches/floor.rs"]
mod floor;

fn main() {
    println!("{}", floor::hand_written_run());
}
