//! The PSO on the classic test functions, several seeds:
//! `cargo run --release -p waylay-core --example pso_bench_functions`.
use waylay_core::tune::{Bounds, Swarm, SwarmOptions};

fn main() {
    let sphere = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
    let rosen = |x: &[f64]| {
        x.windows(2).map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2)).sum::<f64>()
    };
    let rastrigin = |x: &[f64]| {
        10.0 * x.len() as f64
            + x.iter().map(|v| v * v - 10.0 * (2.0 * std::f64::consts::PI * v).cos()).sum::<f64>()
    };
    let ackley = |x: &[f64]| {
        let n = x.len() as f64;
        let s1 = x.iter().map(|v| v * v).sum::<f64>() / n;
        let s2 = x.iter().map(|v| (2.0 * std::f64::consts::PI * v).cos()).sum::<f64>() / n;
        -20.0 * (-0.2 * s1.sqrt()).exp() - s2.exp() + 20.0 + std::f64::consts::E
    };
    type F<'a> = &'a (dyn Fn(&[f64]) -> f64 + Sync);
    let cases: [(&str, F, usize, f64); 6] = [
        ("sphere", &sphere, 5, 5.12),
        ("rosenbrock", &rosen, 2, 5.0),
        ("rosenbrock", &rosen, 5, 5.0),
        ("rastrigin", &rastrigin, 2, 5.12),
        ("rastrigin", &rastrigin, 10, 5.12),
        ("ackley", &ackley, 5, 32.768),
    ];
    for (name, f, n, b) in cases {
        for seed in 0..5u64 {
            let bounds = Bounds::new(vec![(-b, b); n]).unwrap();
            let r = Swarm::new(SwarmOptions::default(), bounds, seed, f).unwrap().run(f, &mut ());
            println!(
                "{name}-{n} seed {seed}: {:.3e} after {} iterations ({:?})",
                r.best_cost, r.iterations, r.stop_reason
            );
        }
    }
}
