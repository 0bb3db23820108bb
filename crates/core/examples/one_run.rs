//! One run of the paper's scenario, for profilers: `cargo run --release -p waylay-core --example one_run`.
fn main() {
    let r = waylay_core::sim::Simulation::new(waylay_core::sim::Scenario::<f64>::paper())
        .unwrap()
        .run(&mut ())
        .unwrap();
    println!("{}", r.metrics.tracking.itse);
}
