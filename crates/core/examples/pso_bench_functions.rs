//! The particle swarm against differential evolution on the classic test functions, at an equal
//! budget of evaluations (1,000 per variable per function, no stall stop), five seeds each; prints
//! each optimizer's median and worst best cost:
//! `cargo run --release -p waylay-core --example pso_bench_functions`.
use std::f64::consts::{E, PI};
use waylay_core::tune::{Bounds, Evolution, Optimizer, Swarm, SwarmOptions};

type F<'a> = &'a (dyn Fn(&[f64]) -> f64 + Sync);

fn sphere(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum()
}
fn rosenbrock(x: &[f64]) -> f64 {
    x.windows(2).map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2)).sum()
}
fn rastrigin(x: &[f64]) -> f64 {
    10.0 * x.len() as f64 + x.iter().map(|v| v * v - 10.0 * (2.0 * PI * v).cos()).sum::<f64>()
}
fn ackley(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let s1 = x.iter().map(|v| v * v).sum::<f64>() / n;
    let s2 = x.iter().map(|v| (2.0 * PI * v).cos()).sum::<f64>() / n;
    -20.0 * (-0.2 * s1.sqrt()).exp() - s2.exp() + 20.0 + E
}
fn schwefel(x: &[f64]) -> f64 {
    418.982_887_272_433_9 * x.len() as f64 - x.iter().map(|v| v * v.abs().sqrt().sin()).sum::<f64>()
}

/// The best cost after `budget` evaluations (the population's first generation included).
fn best(optimizer: Optimizer, f: F, n: usize, b: f64, seed: u64, budget: usize) -> f64 {
    let mut options = SwarmOptions { optimizer, ..SwarmOptions::default() };
    let population = options.swarm_size_for(n);
    options.max_iterations = Some(budget / population - 1);
    options.max_stall_iterations = budget;
    let bounds = Bounds::new(vec![(-b, b); n]).unwrap();
    Swarm::new(options, bounds, seed, &f).unwrap().run(&f, &mut ()).best_cost
}

fn main() {
    let cases: [(&str, F, usize, f64); 8] = [
        ("sphere", &sphere, 5, 5.12),
        ("rosenbrock", &rosenbrock, 2, 5.0),
        ("rosenbrock", &rosenbrock, 5, 5.0),
        ("rastrigin", &rastrigin, 2, 5.12),
        ("rastrigin", &rastrigin, 10, 5.12),
        ("ackley", &ackley, 5, 32.768),
        ("schwefel", &schwefel, 2, 500.0),
        ("schwefel", &schwefel, 5, 500.0),
    ];
    let de = Optimizer::DifferentialEvolution(Evolution::default());
    println!(
        "| function | evaluations | particle swarm: median, worst | differential evolution: median, worst |"
    );
    println!("| --- | ---: | --- | --- |");
    for (name, f, n, b) in cases {
        let budget = 1_000 * n;
        let stats = |o: Optimizer| {
            let mut r: Vec<f64> = (1..=5u64).map(|s| best(o, f, n, b, s, budget)).collect();
            r.sort_by(f64::total_cmp);
            format!("{:.2e}, {:.2e}", r[2], r[4])
        };
        println!("| {name}-{n} | {budget} | {} | {} |", stats(Optimizer::ParticleSwarm), stats(de));
    }
}
