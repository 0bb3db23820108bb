//! The particle swarm tuner (issue 4): known optima, determinism across thread counts, bounds,
//! checkpoint and resume, stall, non-finite costs, and tuning gains on the paper's scenario.

use proptest::prelude::*;
use waylay_core::closed_loop::LoopConfig;
use waylay_core::sim::{CommandBound, Scenario};
use waylay_core::tune::{
    Aggregate, Bounds, GainObjective, Metric, Objective, StopReason, Swarm, SwarmOptions, TunedParam,
};
use waylay_core::{Controller, HeadingStrategy};

fn sphere(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum()
}
fn rosenbrock(x: &[f64]) -> f64 {
    x.windows(2).map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2)).sum()
}
fn rastrigin(x: &[f64]) -> f64 {
    10.0 * x.len() as f64
        + x.iter().map(|v| v * v - 10.0 * (2.0 * std::f64::consts::PI * v).cos()).sum::<f64>()
}
fn ackley(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let s1 = x.iter().map(|v| v * v).sum::<f64>() / n;
    let s2 = x.iter().map(|v| (2.0 * std::f64::consts::PI * v).cos()).sum::<f64>() / n;
    -20.0 * (-0.2 * s1.sqrt()).exp() - s2.exp() + 20.0 + std::f64::consts::E
}

fn minimize(f: &(dyn Fn(&[f64]) -> f64 + Sync), n: usize, bound: f64, seed: u64) -> f64 {
    let bounds = Bounds::new(vec![(-bound, bound); n]).unwrap();
    Swarm::new(SwarmOptions::default(), bounds, seed, f).unwrap().run(f, &mut ()).best_cost
}

/// Each function with MATLAB's default options and budget (swarm min(100, 10 n), at most
/// 200 n iterations, stall window 20), on seeds 0-4; the optimum is 0 for all of them.
#[test]
fn known_optima_are_reached() {
    type F = fn(&[f64]) -> f64;
    let cases: [(&str, F, usize, f64, f64); 6] = [
        ("sphere 5-D", sphere, 5, 5.12, 1e-6),
        ("rosenbrock 2-D", rosenbrock, 2, 5.0, 1e-3),
        ("rosenbrock 5-D", rosenbrock, 5, 5.0, 0.5),
        ("rastrigin 2-D", rastrigin, 2, 5.12, 1e-6),
        // Multimodal: the swarm ends in a local minimum a few units above the global one.
        ("rastrigin 10-D", rastrigin, 10, 5.12, 15.0),
        ("ackley 5-D", ackley, 5, 32.768, 1e-5),
    ];
    for (name, f, n, bound, tol) in cases {
        for seed in 0..5 {
            let best = minimize(&f, n, bound, seed);
            assert!(best <= tol, "{name}, seed {seed}: best {best:e} > {tol:e}");
        }
    }
}

fn short_paper(strategy: HeadingStrategy<f64>) -> Scenario<f64> {
    Scenario {
        closed_loop: LoopConfig { horizon: 1.0, strategy, ..LoopConfig::paper() },
        ..Scenario::paper()
    }
}

fn gains(controller: Controller<f64>) -> GainObjective {
    let p = |n: &str| TunedParam { name: n.into(), min: 0.1, max: 100.0 };
    let names: [&str; 2] = if controller.name() == "sliding_mode" { ["g1", "g2"] } else { ["a", "bd"] };
    let mut s = short_paper(HeadingStrategy::intercept());
    s.closed_loop.controller = controller;
    s.closed_loop.command_bound = Some(CommandBound { v: 50.0, w: 200.0 });
    GainObjective::new(vec![s], names.iter().map(|n| p(n)).collect(), Metric::ItseControl, Aggregate::Mean)
        .unwrap()
}

#[test]
fn results_are_identical_whatever_the_thread_count() {
    let objective = gains(Controller::sliding_mode());
    let options = SwarmOptions { max_iterations: Some(6), ..SwarmOptions::default() };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            Swarm::new(options.clone(), objective.bounds(), 11, &objective).unwrap().run(&objective, &mut ())
        })
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(8));
    assert_eq!(one.iterations, 6);
}

#[test]
fn resume_from_a_checkpoint_equals_the_uninterrupted_run() {
    let f = |x: &[f64]| rosenbrock(x) + 0.1 * rastrigin(x);
    let bounds = Bounds::new(vec![(-3.0, 3.0); 3]).unwrap();
    let options = SwarmOptions { max_iterations: Some(80), ..SwarmOptions::default() };
    let whole = Swarm::new(options.clone(), bounds.clone(), 5, &f).unwrap().run(&f, &mut ());
    let mut first = Swarm::new(options, bounds, 5, &f).unwrap();
    first.run_until(&f, &mut (), None, 30);
    let json = serde_json::to_string(&first).unwrap();
    drop(first);
    let resumed: Swarm = serde_json::from_str(&json).unwrap();
    let rest = resumed.run(&f, &mut ());
    assert_eq!(whole, rest);
}

#[test]
fn stall_stop_fires_on_a_flat_function() {
    let flat = |_: &[f64]| 3.0;
    let bounds = Bounds::new(vec![(0.0, 1.0); 2]).unwrap();
    let r = Swarm::new(SwarmOptions::default(), bounds, 1, &flat).unwrap().run(&flat, &mut ());
    assert_eq!(r.stop_reason, StopReason::Stall);
    assert_eq!(r.iterations, 21, "the window is full after 20 iterations and checked after the 21st");
}

#[test]
fn objective_limit_and_cancellation_stop_the_run() {
    let bounds = Bounds::new(vec![(-5.0, 5.0); 2]).unwrap();
    let options = SwarmOptions { objective_limit: Some(1e-2), ..SwarmOptions::default() };
    let r = Swarm::new(options, bounds.clone(), 3, &sphere).unwrap().run(&sphere, &mut ());
    assert_eq!(r.stop_reason, StopReason::ObjectiveLimit);
    assert!(r.best_cost <= 1e-2);
    let cancel = std::sync::atomic::AtomicBool::new(true);
    let r = Swarm::new(SwarmOptions::default(), bounds, 3, &sphere).unwrap().run_cancellable(
        &sphere,
        &mut (),
        Some(&cancel),
    );
    assert_eq!((r.stop_reason, r.iterations), (StopReason::Cancelled, 0));
}

#[test]
fn non_finite_costs_count_as_the_worst() {
    // NaN on half the box: the run goes on and finds the optimum in the other half.
    let f = |x: &[f64]| if x[0] < 0.0 { f64::NAN } else { (x[0] - 1.0).powi(2) + x[1].powi(2) };
    let bounds = Bounds::new(vec![(-5.0, 5.0); 2]).unwrap();
    let r = Swarm::new(SwarmOptions::default(), bounds, 9, &f).unwrap().run(&f, &mut ());
    assert!(r.best_cost < 1e-6 && r.best_position[0] >= 0.0, "{r:?}");
}

#[test]
fn observer_sees_every_iteration() {
    let bounds = Bounds::new(vec![(-5.0, 5.0); 2]).unwrap();
    let mut seen = Vec::new();
    let mut obs = |i: &waylay_core::tune::IterationInfo| {
        seen.push((i.iteration, i.best_cost, i.inertia, i.neighborhood))
    };
    let r = Swarm::new(SwarmOptions::default(), bounds, 4, &sphere).unwrap().run(&sphere, &mut obs);
    assert_eq!(seen.len(), r.iterations + 1);
    assert!(seen.windows(2).all(|w| w[1].1 <= w[0].1), "best cost never increases");
    assert_eq!(seen.iter().map(|s| s.1).collect::<Vec<_>>(), r.best_history);
    assert!(seen.iter().all(|s| (0.1..=1.1).contains(&s.2) && s.3 >= 2 && s.3 <= 19));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]
    #[test]
    fn positions_never_leave_the_bounds(
        seed in any::<u64>(),
        pairs in proptest::collection::vec((-100.0f64..100.0, 0.0f64..50.0), 1..5),
    ) {
        let bounds = Bounds::new(pairs.iter().map(|(lo, w)| (*lo, lo + w)).collect()).unwrap();
        // A cost that pulls far outside the box, so that the clamping is exercised.
        let f = |x: &[f64]| x.iter().map(|v| (v - 1e4).abs()).sum::<f64>();
        let mut swarm = Swarm::new(SwarmOptions::default(), bounds.clone(), seed, &f).unwrap();
        for _ in 0..15 {
            swarm.step(&f);
            for x in swarm.positions() {
                for ((v, lo), hi) in x.iter().zip(bounds.lower()).zip(bounds.upper()) {
                    prop_assert!(*v >= *lo && *v <= *hi, "{v} outside [{lo}, {hi}]");
                }
            }
        }
    }
}

#[test]
fn tuning_the_paper_gains_improves_on_the_published_ones_and_counts_failures() {
    for controller in [Controller::sliding_mode(), Controller::backstepping()] {
        let objective = gains(controller);
        let published = match controller.kind() {
            waylay_core::ControllerKind::SlidingMode => {
                waylay_core::paper::SLIDING_MODE_GAINS.intercept.gains
            }
            _ => waylay_core::paper::BACKSTEPPING_GAINS.intercept.gains,
        };
        let before = objective.cost(&published);
        let options = SwarmOptions { max_iterations: Some(15), ..SwarmOptions::default() };
        let r = Swarm::new(options, objective.bounds(), 2, &objective).unwrap().run(&objective, &mut ());
        assert!(r.best_cost <= before, "{}: tuned {} vs published {before}", controller.name(), r.best_cost);
        assert_eq!(objective.runs(), r.evaluations + 1);
        assert!(objective.failures() <= objective.runs());
    }
}

#[test]
fn unknown_parameters_and_bad_bounds_are_rejected() {
    let s = short_paper(HeadingStrategy::intercept());
    let p = |n: &str, min, max| TunedParam { name: n.into(), min, max };
    let err =
        GainObjective::new(vec![s.clone()], vec![p("k9", 0.1, 1.0)], Metric::ItseTracking, Aggregate::Mean)
            .unwrap_err();
    assert!(err.to_string().contains("k9") && err.to_string().contains("g1"), "{err}");
    let err = GainObjective::new(vec![s], vec![p("g1", 5.0, 1.0)], Metric::ItseTracking, Aggregate::Worst)
        .unwrap_err();
    assert!(err.to_string().contains("min <= max"), "{err}");
}

#[test]
fn time_limit_stops_the_run() {
    // Each evaluation sleeps 1 ms; a 1 ms budget is spent by the initial swarm.
    let slow = |x: &[f64]| {
        std::thread::sleep(std::time::Duration::from_millis(1));
        sphere(x)
    };
    let bounds = Bounds::new(vec![(-5.0, 5.0); 2]).unwrap();
    let options = SwarmOptions { max_time: Some(1e-3), ..SwarmOptions::default() };
    let r = Swarm::new(options, bounds, 1, &slow).unwrap().run(&slow, &mut ());
    assert_eq!((r.stop_reason, r.iterations), (StopReason::TimeLimit, 1));
}

/// Three cases of the paper's scenario from other starts, 2 s each, tuned on `cost`.
fn robust(cost: waylay_core::tune::Cost, aggregate: Aggregate) -> GainObjective {
    robust_from(&[(0.0, 0.0, 0.0), (-3.0, 2.0, 1.5), (4.0, -4.0, -2.5)], cost, aggregate)
}

/// Cases of the paper's scenario from `starts`, 2 s each, tuned on `cost`.
fn robust_from(
    starts: &[(f64, f64, f64)],
    cost: waylay_core::tune::Cost,
    aggregate: Aggregate,
) -> GainObjective {
    let cases = starts
        .iter()
        .map(|&(x, y, theta)| {
            let mut s = Scenario {
                closed_loop: LoopConfig { horizon: 2.0, ..LoopConfig::paper() },
                ..Scenario::paper()
            };
            s.closed_loop.initial.pose = waylay_core::Pose { x, y, theta };
            s.closed_loop.limits.torque = Some(40.0);
            s
        })
        .collect();
    let p = |n: &str| TunedParam { name: n.into(), min: 0.1, max: 100.0 };
    let mut o = GainObjective::new(cases, vec![p("g1"), p("g2")], cost, aggregate).unwrap();
    o.cvar_fraction = 0.5;
    o
}

/// Runs a short swarm on `objective` with its evaluations bounded and again in full, asserts
/// that the two are the same bit for bit, and returns how many evaluations stopped early.
fn bounded_is_whole(objective: &GainObjective, seed: u64, optimizer: waylay_core::tune::Optimizer) -> u64 {
    let full = |x: &[f64]| objective.cost(x);
    let options =
        SwarmOptions { swarm_size: Some(8), max_iterations: Some(6), optimizer, ..SwarmOptions::default() };
    let bounds = objective.bounds();
    let bounded =
        Swarm::new(options.clone(), bounds.clone(), seed, objective).unwrap().run(objective, &mut ());
    let whole = Swarm::new(options, bounds, seed, &full).unwrap().run(&full, &mut ());
    let what = format!(
        "{} of {}, {}, seed {seed}",
        objective.aggregate().name(),
        objective.run_cost().describe(),
        optimizer.name()
    );
    assert_eq!(bounded.best_position, whole.best_position, "{what}");
    assert_eq!(bounded.best_cost.to_bits(), whole.best_cost.to_bits(), "{what}");
    assert_eq!(bounded.best_history, whole.best_history, "{what}");
    assert_eq!(
        (bounded.iterations, bounded.evaluations, bounded.stop_reason),
        (whole.iterations, whole.evaluations, whole.stop_reason),
        "{what}"
    );
    assert_eq!(whole.stopped_early, 0, "{what}");
    bounded.stopped_early
}

/// Cases of a velocity-servo robot at 0.3 m/s at most from `starts` after a target on a
/// circle of 2 m at 0.2 m/s, 20 s each: their starts prove convergences no sooner than the
/// robot can reach the target.
fn servo_chase(
    starts: &[(f64, f64, f64)],
    cost: waylay_core::tune::Cost,
    aggregate: Aggregate,
) -> GainObjective {
    chase(starts, cost, aggregate, None)
}

/// [`servo_chase`], or with `torque_limit` (N m) the same robot on the torque-driven plant.
fn chase(
    starts: &[(f64, f64, f64)],
    cost: waylay_core::tune::Cost,
    aggregate: Aggregate,
    torque_limit: Option<f64>,
) -> GainObjective {
    use waylay_core::closed_loop::PlantKind;
    use waylay_core::trajectory::{AnalyticTrajectory, Circle};
    let cases = starts
        .iter()
        .map(|&(x, y, theta)| {
            let mut s = Scenario::paper();
            let circle = Circle { radius: 2.0, speed: 0.2, ..Circle::paper() };
            s.reference = waylay_core::sim::Reference::Analytic(AnalyticTrajectory::Circle(circle));
            let c = &mut s.closed_loop;
            c.horizon = 12.0;
            c.plant_kind = PlantKind::Servo;
            c.velocity_loop = waylay_core::VelocityLoop { k_v: 20.0, k_w: 20.0 };
            c.limits.motion.v = Some(0.3);
            c.limits.motion.w = Some(2.0);
            c.command_bound = Some(CommandBound { v: 50.0, w: 200.0 });
            c.initial.pose = waylay_core::Pose { x, y, theta };
            if torque_limit.is_some() {
                (c.plant_kind, c.limits.torque) = (PlantKind::Dynamic, torque_limit);
            }
            s
        })
        .collect();
    let p = |n: &str| TunedParam { name: n.into(), min: 0.1, max: 20.0 };
    let mut o = GainObjective::new(cases, vec![p("g1"), p("g2")], cost, aggregate).unwrap();
    o.cvar_fraction = 0.5;
    o
}

/// The bound a start proves (a servo robot's convergence no sooner than it can reach its
/// target) changes nothing of the swarm either, for each optimizer and aggregate, and it stops
/// evaluations before their cases run.
#[test]
fn evaluations_stopped_by_what_their_starts_prove_leave_the_swarm_bit_identical() {
    use waylay_core::tune::{Cost, Evolution, Optimizer};
    let cost = Cost {
        terms: vec![(Metric::ConvergenceTracking, 1.0), (Metric::ItseTracking, 0.01)],
        ..Cost::from(Metric::ItseTracking)
    };
    let starts = [(-1.0, -1.0, 0.0), (5.0, 3.0, 3.0), (-4.0, 4.0, -1.0)];
    let optimizers = [Optimizer::ParticleSwarm, Optimizer::DifferentialEvolution(Evolution::default())];
    let mut stopped = 0;
    for (k, aggregate) in Aggregate::ALL.into_iter().enumerate() {
        let objective = servo_chase(&starts, cost.clone(), aggregate);
        for (seed, optimizer) in optimizers.iter().enumerate() {
            stopped += bounded_is_whole(&objective, (k * 2 + seed) as u64, *optimizer);
        }
        assert!(objective.simulated_seconds().1 > 0.0, "{}", aggregate.name());
    }
    // The torque-driven plant, its torques within 5 N m: its stages run ahead of its state.
    let dynamic = chase(&starts, cost.clone(), Aggregate::Cvar, Some(5.0));
    // An ITSE alone, and an ISE: what the approach proves of the samples to come.
    let itse = servo_chase(&starts, Cost::from(Metric::ItseTracking), Aggregate::Cvar);
    let ise = servo_chase(&starts, Cost::from(Metric::IseTracking), Aggregate::Worst);
    for (seed, optimizer) in optimizers.iter().enumerate() {
        stopped += bounded_is_whole(&dynamic, 7 + seed as u64, *optimizer);
        stopped += bounded_is_whole(&itse, 9 + seed as u64, *optimizer);
        stopped += bounded_is_whole(&ise, 11 + seed as u64, *optimizer);
    }
    assert!(stopped > 20, "only {stopped} evaluations stopped early");
}

/// Starts far from their targets prove a mean convergence time before any case runs: an
/// evaluation under a lower bound stops without simulating a step, and the bound is exact.
#[test]
fn starts_that_prove_a_late_convergence_stop_an_evaluation_before_it_runs() {
    use waylay_core::tune::{Bounded, Cost, Objective};
    let starts = [(-1.0, -1.0, 0.0), (5.0, 3.0, 3.0), (-4.0, 4.0, -1.0)];
    let objective = servo_chase(&starts, Cost::from(Metric::ConvergenceTracking), Aggregate::Mean);
    let x = [2.0, 3.0];
    let bound = 1.0;
    let before = objective.simulated_nanoseconds();
    assert_eq!(objective.cost_below(&x, bound), Bounded::NotBelow);
    let after = objective.simulated_nanoseconds();
    assert_eq!(after.0, before.0, "no step of any case was simulated");
    assert_eq!(after.1 - before.1, 3 * 12_000_000_000, "the three cases' horizons were skipped");
    assert!(objective.cost(&x) >= bound);
}

/// Issue 29: an evaluation stopped once its partial cost reaches its member's best changes
/// nothing of the swarm (its path, best point and best cost, its stop), for both optimizers,
/// every aggregate, a cost that only grows and one with a convergence time and a constraint;
/// and it does stop evaluations.
#[test]
fn evaluations_stopped_at_their_bound_leave_the_swarm_bit_identical() {
    use waylay_core::tune::{Constraint, Cost, Evolution, Optimizer};
    let composite = Cost {
        terms: vec![
            (Metric::ConvergenceTracking, 1.0),
            (Metric::ItseTracking, 0.01),
            (Metric::TorqueEnergy, 1e-4),
        ],
        constraints: vec![Constraint { metric: Metric::PeakTorque, max: 30.0 }],
        constraint_weight: 2.0,
    };
    let optimizers = [Optimizer::ParticleSwarm, Optimizer::DifferentialEvolution(Evolution::default())];
    let mut stopped = 0;
    for (k, (cost, aggregate)) in [Cost::from(Metric::ItseTracking), composite]
        .into_iter()
        .flat_map(|c| Aggregate::ALL.map(|a| (c.clone(), a)))
        .enumerate()
    {
        let objective = robust(cost, aggregate);
        for (seed, optimizer) in optimizers.iter().enumerate() {
            stopped += bounded_is_whole(&objective, (k * 2 + seed) as u64, *optimizer);
        }
    }
    assert!(stopped > 50, "only {stopped} evaluations stopped early");
}

/// The counts of early stopping: every case is a run, stopped or not; the skipped time is what
/// the stopped runs did not simulate.
#[test]
fn a_stopped_evaluation_is_counted_with_the_time_it_skipped() {
    use waylay_core::tune::Bounded;
    let objective = robust(Metric::ItseTracking.into(), Aggregate::Mean);
    let x = [13.1741, 32.7398];
    let cost = objective.cost(&x);
    assert_eq!(
        objective.cost_below(&x, cost * 1.000001),
        Bounded::Cost(cost),
        "below the bound: the cost itself"
    );
    assert_eq!(objective.cost_below(&x, f64::INFINITY), Bounded::Cost(cost));
    let (simulated, skipped) = objective.simulated_seconds();
    assert_eq!((objective.runs(), objective.stopped_runs(), skipped), (9, 0, 0.0));
    assert!((simulated - 18.0).abs() < 1e-6, "{simulated}");
    assert_eq!(objective.cost_below(&x, cost * 0.5), Bounded::NotBelow);
    let (simulated, skipped) = objective.simulated_seconds();
    assert_eq!(objective.runs(), 12);
    assert!(objective.stopped_runs() >= 1 && skipped > 0.0, "{skipped}");
    assert!((simulated + skipped - 24.0).abs() < 1e-6, "{simulated} + {skipped}");
}

/// Issue 27's ask/tell: a swarm whose generations are evaluated outside, in any order, follows
/// `Swarm::run` bit for bit, whether the costs are full or stopped at the asked bounds.
#[test]
fn a_swarm_driven_by_ask_and_tell_follows_run_bit_for_bit() {
    use waylay_core::tune::{Bounded, Evolution, Optimizer};
    let objective = robust(Metric::ItseTracking.into(), Aggregate::Cvar);
    for optimizer in [Optimizer::ParticleSwarm, Optimizer::DifferentialEvolution(Evolution::default())] {
        let options = SwarmOptions {
            swarm_size: Some(6),
            max_iterations: Some(5),
            optimizer,
            ..SwarmOptions::default()
        };
        let whole =
            Swarm::new(options.clone(), objective.bounds(), 3, &objective).unwrap().run(&objective, &mut ());
        for bounded in [false, true] {
            let initial = Swarm::initial(options.clone(), objective.bounds(), 3).unwrap();
            // Evaluated last to first, as an executor may finish them.
            let mut costs: Vec<f64> = initial.positions().iter().rev().map(|x| objective.cost(x)).collect();
            costs.reverse();
            let mut swarm = initial.tell(&costs).unwrap();
            while swarm.stopped().is_none() {
                let xs = swarm.ask().to_vec();
                assert_eq!(swarm.ask(), &xs[..], "asking twice moves the swarm once");
                let told: Vec<Option<f64>> = xs
                    .iter()
                    .zip(swarm.asked_bounds())
                    .map(|(x, &b)| match bounded {
                        false => Some(objective.cost(x)),
                        true => match objective.cost_below(x, b) {
                            Bounded::Cost(c) => Some(c),
                            Bounded::NotBelow => None,
                        },
                    })
                    .collect();
                swarm.tell(&told).unwrap();
            }
            let r = swarm.result();
            assert_eq!(
                (&r.best_position, r.best_cost.to_bits()),
                (&whole.best_position, whole.best_cost.to_bits())
            );
            assert_eq!(
                (&r.best_history, r.iterations, r.evaluations),
                (&whole.best_history, whole.iterations, whole.evaluations)
            );
            assert!(swarm.ask().is_empty(), "a stopped swarm asks nothing");
        }
    }
}

#[test]
fn telling_out_of_turn_or_the_wrong_number_of_costs_is_refused() {
    let bounds = Bounds::new(vec![(-5.0, 5.0); 2]).unwrap();
    let initial = Swarm::initial(SwarmOptions::default(), bounds.clone(), 1).unwrap();
    let err = initial.clone().tell(&[1.0]).unwrap_err().to_string();
    assert!(err.contains("1 costs told for a swarm of 20"), "{err}");
    let mut swarm = initial.tell(&[1.0; 20]).unwrap();
    let err = swarm.tell(&[Some(1.0); 20]).unwrap_err().to_string();
    assert!(err.contains("ask first"), "{err}");
    swarm.ask();
    assert!(swarm.tell(&[Some(1.0); 3]).is_err());
    assert!(swarm.tell(&[Some(f64::NAN); 20]).is_ok(), "a NaN cost counts as the worst");
}

/// The polish's reflected, expanded and contracted points are evaluated under the one cost each
/// is compared with: the polish ends where full evaluations take it, bit for bit.
#[test]
fn the_polish_under_bounds_ends_where_full_evaluations_take_it() {
    use waylay_core::tune::{polish, Constraint, Cost, PolishOptions};
    let composite = Cost {
        terms: vec![(Metric::ConvergenceTracking, 1.0), (Metric::ItseTracking, 0.01)],
        constraints: vec![Constraint { metric: Metric::PeakTorque, max: 30.0 }],
        constraint_weight: 2.0,
    };
    let mut stopped = 0;
    for (cost, aggregate) in [Cost::from(Metric::ItseTracking), composite]
        .into_iter()
        .flat_map(|c| Aggregate::ALL.map(|a| (c.clone(), a)))
    {
        // Nine cases: the polish's batches of four read the batches before them.
        let starts: Vec<(f64, f64, f64)> =
            (0..9).map(|k| (k as f64 - 4.0, 4.0 - k as f64 * 0.7, k as f64 * 0.6 - 2.4)).collect();
        let objective = robust_from(&starts, cost, aggregate);
        let full = |x: &[f64]| objective.cost(x);
        let start = [20.0, 60.0];
        let opts = PolishOptions { max_evaluations: 60, ..PolishOptions::default() };
        let bounded = polish(&objective, &objective.bounds(), &start, objective.cost(&start), opts);
        let whole = polish(&full, &objective.bounds(), &start, objective.cost(&start), opts);
        assert_eq!(bounded, whole, "{}", aggregate.name());
        stopped += objective.stopped_runs();
    }
    assert!(stopped > 0, "no run stopped early");
}
