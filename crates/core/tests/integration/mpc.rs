//! The model-predictive controller: zero steady-state error on a line and on the paper's circle,
//! its bounds and rate bounds never exceeded, the same result for the same inputs, its own
//! period, and the counted fallback.

use waylay_core::closed_loop::{LoopConfig, StepRecord};
use waylay_core::sim::{Reference, Scenario, Simulation};
use waylay_core::trajectory::{AnalyticTrajectory, Line};
use waylay_core::{
    ControlInput, Controller, HeadingStrategy, KinematicController, ModelPredictive, PostureError,
};

fn mpc_on(reference: Reference<f64>) -> Scenario<f64> {
    Scenario {
        reference,
        closed_loop: LoopConfig {
            strategy: HeadingStrategy::Reference,
            controller: Controller::mpc(),
            ..LoopConfig::paper()
        },
        ..Scenario::paper()
    }
}

#[test]
fn the_error_vanishes_on_a_line_and_on_the_circle_at_the_papers_speed() {
    let line =
        Reference::Analytic(AnalyticTrajectory::Line(Line { x0: 0.0, y0: 0.0, heading: 0.5, speed: 4.0 }));
    for s in [mpc_on(line), mpc_on(Scenario::paper().reference)] {
        let m = Simulation::new(s).unwrap().run(&mut ()).unwrap().metrics;
        let e = m.tracking.final_error;
        assert!(e.x.abs() < 1e-6 && e.y.abs() < 1e-6 && e.theta.abs() < 1e-6, "{e:?}");
        assert!(m.tracking.convergence_time.is_some_and(|t| t < 3.0), "{:?}", m.tracking.convergence_time);
        assert_eq!(m.fallback_ticks, 0);
    }
}

#[test]
fn bounds_and_rate_bounds_are_never_exceeded_and_the_command_changes_at_its_own_period() {
    let mut c = ModelPredictive::<f64>::default();
    c.limits.v = Some(5.0);
    c.limits.w = Some(3.0);
    c.limits.accel = Some(8.0);
    c.limits.alpha = Some(20.0);
    let mut s = mpc_on(Scenario::paper().reference);
    s.closed_loop.controller = Controller::Mpc(c);
    let mut commands = Vec::new();
    let mut seen = |r: &StepRecord<f64>| commands.push(r.command);
    Simulation::new(s).unwrap().run(&mut seen).unwrap();
    let t = c.period;
    for pair in commands.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        assert!(b.v.abs() <= 5.0 + 1e-9 && b.w.abs() <= 3.0 + 1e-9, "{b:?}");
        assert!(
            (b.v - a.v).abs() <= 8.0 * t + 1e-9 && (b.w - a.w).abs() <= 20.0 * t + 1e-9,
            "{a:?} -> {b:?}"
        );
    }
    // At 1 kHz, the MPC's 50 Hz command changes at most once every 20 samples.
    let changes = commands.windows(2).filter(|p| p[0] != p[1]).count();
    assert!(changes <= commands.len() / 20 + 1, "{changes} changes in {} samples", commands.len());
}

#[test]
fn the_same_inputs_give_the_same_run() {
    let run = || Simulation::new(mpc_on(Scenario::paper().reference)).unwrap().run(&mut ()).unwrap().metrics;
    assert_eq!(run(), run());
}

#[test]
fn without_a_solvable_problem_it_falls_back_to_the_clipped_feedforward() {
    // A period of zero seconds gives no problem to solve.
    let mut c = ModelPredictive::<f64>::default();
    c.period = 0.0;
    c.limits.v = Some(3.0);
    let input =
        ControlInput { error: PostureError { x: 0.2, y: 0.1, theta: 0.3 }, v_d: 4.0, w_d: 1.0, dt: 1e-3 };
    let out = c.update(&input);
    assert!(out.fallback);
    assert_eq!((out.command.v, out.command.w), (3.0, 1.0), "4 cos 0.3 = 3.82, clipped to 3 m/s");
}
