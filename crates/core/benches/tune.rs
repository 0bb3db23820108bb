//! Objective evaluations per second on the paper's scenario (10 s, sliding mode, interception
//! heading, dynamic plant), one swarm of 20 evaluated on 1 and on 2 threads:
//! `cargo bench -p waylay-core --bench tune`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rayon::prelude::*;
use std::hint::black_box;
use waylay_core::tune::{GainObjective, Objective};

fn bench(c: &mut Criterion) {
    let objective = GainObjective::paper();
    let swarm: Vec<Vec<f64>> = (0..20).map(|i| vec![1.0 + 4.0 * i as f64, 90.0 - 4.0 * i as f64]).collect();
    let mut g = c.benchmark_group("paper_swarm_of_20");
    g.throughput(Throughput::Elements(20));
    g.sample_size(20);
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        g.bench_function(format!("threads_{threads}"), |b| {
            b.iter(|| pool.install(|| swarm.par_iter().map(|x| objective.cost(x)).collect::<Vec<_>>()));
        });
    }
    g.finish();
    black_box(&objective);
}

criterion_group!(benches, bench);
criterion_main!(benches);
