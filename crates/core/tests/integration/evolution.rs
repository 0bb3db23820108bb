//! Differential evolution (`optimizer = "differential_evolution"`): the optima the benchmark
//! shows it reaching where the swarm does not, determinism across threads, checkpoint and resume,
//! bounds, the crossover, and checkpoints of the other optimizer refused.

use proptest::prelude::*;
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
/// differential evolution with SciPy's defaults reaches them on every seed.
#[test]
fn rosenbrock_and_schwefel_optima_are_reached() {
    type F = fn(&[f64]) -> f64;
    let cases: [(&str, F, f64, f64); 2] =
        [("rosenbrock", rosenbrock, 5.0, 1e-6), ("schwefel", schwefel, 500.0, 1e-6)];
    for (name, f, b, tol) in cases {
        for seed in 1..=5 {
            let bounds = Bounds::new(vec![(-b, b); 2]).unwrap();
            let r = Swarm::new(de(Evolution::default()), bounds, seed, &f).unwrap().run(&f, &mut ());
            assert!(
                r.best_cost <= tol,
                "{name}, seed {seed}: {:e} after {} iterations",
                r.best_cost,
                r.iterations
            );
        }
    }
}

#[test]
fn results_are_identical_whatever_the_thread_count() {
    let p = |n: &str| TunedParam { name: n.into(), min: 0.1, max: 100.0 };
    let mut s = Scenario { horizon: 1.0, ..Scenario::paper() };
    s.command_bound = Some(CommandBound { v: 50.0, w: 200.0 });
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
