//! One 10 s run of the paper's circle scenario (10,000 RK4 steps of 1 ms; sliding mode,
//! interception heading, dynamic plant, metrics on, no trace), through the library and through a
//! hand-written loop of the same equations (the floor). `cargo bench -p waylay-core --bench simulate`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use waylay_core::sim::{Scenario, Simulation};

/// The run with its trace kept every 10 steps (1,001 samples) and its summary: what
/// `waylay.Scenario.simulate()` does in Python (crates/python/bench/simulate.py times that side).
fn traced_run() -> f64 {
    let s = Scenario::<f64>::paper();
    let (r, trace) = Simulation::new(s.clone()).unwrap().run_traced(10).unwrap();
    let summary = waylay_core::sim::RunSummary::new("paper-circle", &s, &r.metrics);
    let rows: f64 = trace.records.iter().map(|r| waylay_core::sim::trace_row(r)[1]).sum();
    summary.itse_tracking + rows
}

fn library_run() -> f64 {
    let r = Simulation::new(Scenario::<f64>::paper()).unwrap().run(&mut ()).unwrap();
    r.metrics.tracking.itse
}

mod floor;
use floor::hand_written_run;

fn bench(c: &mut Criterion) {
    let (lib, hand) = (library_run(), hand_written_run());
    assert!((lib - hand).abs() < 1e-6 * lib, "the floor computes something else: {lib} vs {hand}");
    let mut g = c.benchmark_group("paper_circle_10s");
    g.bench_function("library", |b| b.iter(|| black_box(library_run())));
    g.bench_function("hand_written_floor", |b| b.iter(|| black_box(hand_written_run())));
    g.bench_function("traced_with_summary", |b| b.iter(|| black_box(traced_run())));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
