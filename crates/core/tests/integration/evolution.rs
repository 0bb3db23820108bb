//! Differential evolution (`optimizer = "differential_evolution"`): the optima the benchmark
//! shows it reaching where the swarm does not, determinism across threads, checkpoint and resume,
//! bounds, the crossover, and checkpoints of the other optimizer refused.

use proptest::prelude::*;
use waylay_core::closed_loop::LoopConfig;
use waylay_core::sim::{CommandBound, Scenario};
use waylay_core::tune::{
    Aggregate, Bounds, Evolution, GainObjective, Metric, Optimizer, Swarm, SwarmOptions, TunedParam,
};

fn de(evolution: Evolution) -> SwarmOptions {
    SwarmOptions { optimizer: Optimizer::DifferentialEvolution(evolution), ..SwarmOptions::default() }
}

fn rosenbrock(x: &[f64]) -> f64 {
    x.windows(2).map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2)).sum()
}
fn schwefel(x: &[f64]) -> f64 {
    418.982_887_272_433_9 * x.len() as f64 - x.iter().map(|v| v * v.abs().sqrt().sin()).sum::<f64>()
}

/// The two functions on which the swarm stalls far from the optimum (examples/pso_bench_functions):
/// differential evolution with SciPy's defaults reaches them on every seed from a uniform
/// start; from its default Latin-hypercube start (SciPy's too) on every seed but Schwefel's
/// seeds 2 and 5, where it stalls in the next basin (one coordinate at -302.5 instead of 420.97:
/// a cost of 118.4).
#[test]
fn rosenbrock_and_schwefel_optima_are_reached() {
    type F = fn(&[f64]) -> f64;
    let cases: [(&str, F, f64, f64); 2] =
        [("rosenbrock", rosenbrock, 5.0, 1e-6), ("schwefel", schwefel, 500.0, 1e-6)];
    let uniform = Evolution { initial: waylay_core::tune::InitialDesign::Uniform, ..Evolution::default() };
    for (start, evolution) in [("uniform", uniform), ("latin hypercube", Evolution::default())] {
        for (name, f, b, tol) in cases {
            for seed in 1..=5 {
                let bounds = Bounds::new(vec![(-b, b); 2]).unwrap();
                let r = Swarm::new(de(evolution), bounds, seed, &f).unwrap().run(&f, &mut ());
                let stalls = start == "latin hypercube" && name == "schwefel" && [2, 5].contains(&seed);
                let near = |c: f64| (c - 118.4).abs() < 0.1;
                assert!(
                    if stalls { near(r.best_cost) } else { r.best_cost <= tol },
                    "{start}, {name}, seed {seed}: {:e} after {} iterations",
                    r.best_cost,
                    r.iterations
                );
            }
        }
    }
}

#[test]
fn results_are_identical_whatever_the_thread_count() {
    let p = |n: &str| TunedParam { name: n.into(), min: 0.1, max: 100.0 };
    let mut s =
        Scenario { closed_loop: LoopConfig { horizon: 1.0, ..LoopConfig::paper() }, ..Scenario::paper() };
    s.closed_loop.command_bound = Some(CommandBound { v: 50.0, w: 200.0 });
    let objective =
        GainObjective::new(vec![s], vec![p("g1"), p("g2")], Metric::ItseControl, Aggregate::Mean).unwrap();
    let options = SwarmOptions { max_iterations: Some(4), ..de(Evolution::default()) };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            Swarm::new(options.clone(), objective.bounds(), 3, &objective).unwrap().run(&objective, &mut ())
        })
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(8));
    assert_eq!((one.iterations, one.evaluations), (4, 5 * 30));
}

#[test]
fn resume_from_a_checkpoint_equals_the_uninterrupted_run_and_the_other_optimizer_is_refused() {
    let bounds = Bounds::new(vec![(-3.0, 3.0); 3]).unwrap();
    let options = SwarmOptions { max_iterations: Some(60), ..de(Evolution::default()) };
    let whole =
        Swarm::new(options.clone(), bounds.clone(), 5, &rosenbrock).unwrap().run(&rosenbrock, &mut ());
    let mut first = Swarm::new(options.clone(), bounds.clone(), 5, &rosenbrock).unwrap();
    first.run_until(&rosenbrock, &mut (), None, 25);
    let json = serde_json::to_string(&first).unwrap();
    let resumed: Swarm = serde_json::from_str(&json).unwrap();
    resumed.verify(&options, &bounds).unwrap();
    let err = resumed.verify(&SwarmOptions { max_iterations: Some(60), ..SwarmOptions::default() }, &bounds);
    assert!(err.is_err(), "a differential-evolution checkpoint is not a particle swarm's");
    assert_eq!(whole, resumed.run(&rosenbrock, &mut ()));
}

#[test]
fn without_crossover_a_trial_differs_from_its_member_in_exactly_one_component() {
    let bounds = Bounds::new(vec![(0.0, 1.0); 4]).unwrap();
    let f = |x: &[f64]| x.iter().map(|v| (v - 0.3).powi(2)).sum::<f64>();
    let options = de(Evolution { crossover: 0.0, ..Evolution::default() });
    let mut pop = Swarm::new(options, bounds, 2, &f).unwrap();
    let members: Vec<Vec<f64>> = pop.positions().to_vec();
    pop.step(&f);
    for (trial, member) in pop.positions().iter().zip(&members) {
        assert_eq!(trial.iter().zip(member).filter(|(a, b)| a != b).count(), 1, "{trial:?} vs {member:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]
    #[test]
    fn trial_points_never_leave_the_bounds(
        seed in any::<u64>(),
        pairs in proptest::collection::vec((-100.0f64..100.0, 0.0f64..50.0), 1..5),
        rand in any::<bool>(),
    ) {
        let bounds = Bounds::new(pairs.iter().map(|(lo, w)| (*lo, lo + w)).collect()).unwrap();
        let f = |x: &[f64]| x.iter().map(|v| (v - 1e4).abs()).sum::<f64>();
        let mutation = if rand { waylay_core::tune::Mutation::Rand1Bin } else { waylay_core::tune::Mutation::Best1Bin };
        let options = de(Evolution { mutation, differential_weight: (1.5, 2.0), ..Evolution::default() });
        let mut pop = Swarm::new(options, bounds.clone(), seed, &f).unwrap();
        for _ in 0..10 {
            pop.step(&f);
            for x in pop.positions() {
                for ((v, lo), hi) in x.iter().zip(bounds.lower()).zip(bounds.upper()) {
                    prop_assert!(*v >= *lo && *v <= *hi, "{v} outside [{lo}, {hi}]");
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
    /// The Latin-hypercube start (the default) puts exactly one member in each of the `n` equal
    /// strata of each coordinate's range; the uniform start is the swarm's.
    #[test]
    fn a_latin_hypercube_start_fills_every_stratum_of_every_coordinate_once(
        seed in any::<u64>(),
        n in 4usize..60,
        pairs in proptest::collection::vec((-100.0f64..100.0, 0.1f64..50.0), 1..6),
    ) {
        let bounds = Bounds::new(pairs.iter().map(|(lo, w)| (*lo, lo + w)).collect()).unwrap();
        let options = SwarmOptions { swarm_size: Some(n), ..de(Evolution::default()) };
        let start = Swarm::initial(options, bounds.clone(), seed).unwrap();
        let x = start.positions();
        prop_assert_eq!(x.len(), n);
        for (j, (lo, hi)) in bounds.lower().iter().zip(bounds.upper()).enumerate() {
            let mut seen = vec![0; n];
            for xi in x {
                let stratum = (((xi[j] - lo) / (hi - lo)) * n as f64).floor() as usize;
                seen[stratum.min(n - 1)] += 1;
            }
            prop_assert!(seen.iter().all(|c| *c == 1), "coordinate {}: {:?}", j, seen);
        }
        let uniform = de(Evolution { initial: waylay_core::tune::InitialDesign::Uniform, ..Evolution::default() });
        let swarm = Swarm::initial(SwarmOptions { swarm_size: Some(n), ..SwarmOptions::default() }, bounds.clone(), seed).unwrap();
        let drawn = Swarm::initial(SwarmOptions { swarm_size: Some(n), ..uniform }, bounds, seed).unwrap();
        prop_assert_eq!(swarm.positions(), drawn.positions());
    }
}
