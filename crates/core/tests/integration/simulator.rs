//! The simulator (issue 3): integration order, trajectory consistency, plant agreement, the
//! paper's six runs, failures that say where, determinism.

use core::f64::consts::PI;
use waylay_core::closed_loop::LoopConfig;
use waylay_core::sim::{
    CommandBound, Disturbance, Noise, PlantKind, ProfileKnot, Reference, Scenario, SimError, Simulation,
    SplinePath, Trace, VelocityProfile,
};
use waylay_core::trajectory::{
    AnalyticTrajectory, Circle, FigureEight, Lemniscate, Line, Sinusoid, Stationary, Trajectory,
};
use waylay_core::{
    Controller, DynamicState, HeadingStrategy, Pose, RobotParams, Torques, Velocity, VelocityLoop,
};

/// Closed form of a unicycle with constant w0 != 0 and constant acceleration a from (0, 0, th0).
fn accelerating_arc(v0: f64, a: f64, w0: f64, th0: f64, t: f64) -> (f64, f64, f64) {
    let th = th0 + w0 * t;
    let v = v0 + a * t;
    let x = (v * th.sin() - v0 * th0.sin()) / w0 + a * (th.cos() - th0.cos()) / (w0 * w0);
    let y = -(v * th.cos() - v0 * th0.cos()) / w0 + a * (th.sin() - th0.sin()) / (w0 * w0);
    (x, y, th)
}

#[test]
fn rk4_converges_at_fourth_order() {
    let params = RobotParams::<f64>::paper();
    // Equal torques: a = 2 tau / (R m), no angular acceleration.
    let tau = 0.05;
    let a = 2.0 * tau / (params.wheel_radius * params.mass);
    let (v0, w0, th0, horizon) = (1.0, 2.0, 0.3, 2.0);
    let error = |steps: usize| {
        let h = horizon / steps as f64;
        let mut s = DynamicState { pose: Pose::new(0.0, 0.0, th0), velocity: Velocity::new(v0, w0) };
        for _ in 0..steps {
            s = s.rk4_step(&params, Torques::new(tau, tau), h);
        }
        let (x, y, th) = accelerating_arc(v0, a, w0, th0, horizon);
        (s.pose.x - x).hypot(s.pose.y - y) + (s.pose.theta - th).abs()
    };
    let (e1, e2, e3) = (error(50), error(100), error(200));
    for ratio in [e1 / e2, e2 / e3] {
        assert!(
            (14.0..18.5).contains(&ratio),
            "halving dt divided the error by {ratio} ({e1:e}, {e2:e}, {e3:e})"
        );
    }
}

/// One analytic trajectory of each kind, away from the defaults.
fn analytic() -> Vec<(&'static str, AnalyticTrajectory<f64>)> {
    use AnalyticTrajectory as A;
    vec![
        ("circle", A::Circle(Circle::paper())),
        ("circle_cw", A::Circle(Circle { clockwise: true, center_x: 1.0, ..Circle::paper() })),
        ("line", A::Line(Line { x0: 1.0, y0: 2.0, heading: 0.7, speed: 3.0 })),
        (
            "lemniscate",
            A::Lemniscate(Lemniscate { center_x: 0.5, center_y: -0.5, a: 4.0, rate: 0.6, phase: 0.3 }),
        ),
        (
            "figure_eight",
            A::FigureEight(FigureEight {
                center_x: 0.0,
                center_y: 0.0,
                a: 4.0,
                b: 3.0,
                rate: 0.5,
                phase: 0.0,
            }),
        ),
        (
            "sinusoid",
            A::Sinusoid(Sinusoid { x0: 0.0, y0: 0.0, heading: 0.4, speed: 2.0, amplitude: 1.5, period: 4.0 }),
        ),
        ("stationary", A::Stationary(Stationary { pose: Pose::new(1.0, 2.0, 0.5) })),
    ]
}

fn kinds() -> Vec<(&'static str, Reference<f64>)> {
    let k = |t, v, w| ProfileKnot { t, v, w };
    let profile = VelocityProfile::new(
        Pose::new(1.0, -1.0, 0.4),
        vec![k(0.0, 0.5, 0.0), k(2.0, 2.0, 0.8), k(5.0, 1.0, -0.5), k(8.0, 1.5, 0.0)],
        1e-3,
        10.0,
    )
    .unwrap();
    let spline =
        SplinePath::new(vec![(0.0, 0.0), (3.0, 2.0), (6.0, -1.0), (9.0, 1.0), (12.0, 0.0)], 1.5).unwrap();
    let mut kinds: Vec<_> = analytic().into_iter().map(|(n, a)| (n, Reference::Analytic(a))).collect();
    kinds.extend([("profile", Reference::Profile(profile)), ("spline", Reference::Spline(spline))]);
    kinds
}

#[test]
fn trajectories_are_consistent_with_their_own_derivatives() {
    let h = 1e-5;
    for (name, r) in kinds() {
        for i in 1..40 {
            let t = 0.237 * i as f64;
            let (a, b, c) = (r.sample(t - h), r.sample(t), r.sample(t + h));
            let (dx, dy) = ((c.pose.x - a.pose.x) / (2.0 * h), (c.pose.y - a.pose.y) / (2.0 * h));
            let speed = dx.hypot(dy);
            let tol = 2e-4 * (1.0 + speed);
            assert!((speed - b.v.abs()).abs() < tol, "{name} t={t}: speed {speed} vs v_d {}", b.v);
            if b.v.abs() > 1e-6 && (a.v - c.v).abs() < 1e-3 {
                let along = dx * b.pose.theta.cos() + dy * b.pose.theta.sin();
                assert!((along - b.v).abs() < tol, "{name} t={t}: motion not along theta_r");
                let dth = waylay_core::wrap_angle(c.pose.theta - a.pose.theta) / (2.0 * h);
                assert!((dth - b.w).abs() < 2e-3 * (1.0 + b.w.abs()), "{name} t={t}: w_d {} vs {dth}", b.w);
                let dv = (c.v - a.v) / (2.0 * h);
                assert!(
                    (dv - b.accel).abs() < 2e-3 * (1.0 + dv.abs()),
                    "{name} t={t}: v_d' {} vs {dv}",
                    b.accel
                );
            }
        }
    }
}

#[test]
fn profile_with_constant_rates_is_a_circle() {
    let p = VelocityProfile::new(
        Pose::new(0.0, 0.0, 0.0),
        vec![ProfileKnot { t: 0.0, v: 2.0, w: 0.5 }],
        1e-3,
        10.0,
    )
    .unwrap();
    for t in [0.5f64, 3.3, 9.9] {
        let s = p.sample(t);
        let (x, y) = (4.0 * (0.5 * t).sin(), 4.0 * (1.0 - (0.5 * t).cos()));
        assert!((s.pose.x - x).abs() < 1e-9 && (s.pose.y - y).abs() < 1e-9, "t = {t}");
    }
}

#[test]
fn ideal_kinematic_and_deadbeat_dynamic_plants_agree() {
    // K dt = 1 makes the held-acceleration velocity loop deadbeat: v reaches v_c in one step.
    let base = Scenario::<f64>::paper();
    let kin = Simulation::new(Scenario {
        closed_loop: LoopConfig { plant_kind: PlantKind::Kinematic, ..base.closed_loop },
        ..base.clone()
    })
    .unwrap()
    .run(&mut ())
    .unwrap();
    let fast = Scenario {
        closed_loop: LoopConfig {
            velocity_loop: VelocityLoop { k_v: 1000.0, k_w: 1000.0 },
            ..base.closed_loop
        },
        ..base
    };
    let dyn_ = Simulation::new(fast).unwrap().run(&mut ()).unwrap();
    let (a, b) = (kin.metrics.tracking.itse, dyn_.metrics.tracking.itse);
    assert!((a - b).abs() < 0.02 * a, "ITSE kinematic {a} vs dynamic {b}");
    let d = kin.final_state.pose.distance(&dyn_.final_state.pose);
    assert!(d < 0.01, "final poses {d} m apart");
}

fn paper_six() -> Vec<Scenario<f64>> {
    let strategies =
        [HeadingStrategy::Reference, HeadingStrategy::line_of_sight(), HeadingStrategy::intercept()];
    let mut out = Vec::new();
    for (heading, s) in waylay_core::HeadingKind::PAPER.into_iter().zip(strategies) {
        for kind in [waylay_core::ControllerKind::SlidingMode, waylay_core::ControllerKind::Backstepping] {
            out.push(Scenario {
                closed_loop: LoopConfig {
                    strategy: s,
                    controller: Controller::paper_tuned(kind, heading),
                    ..LoopConfig::paper()
                },
                ..Scenario::paper()
            });
        }
    }
    out
}

#[test]
fn paper_six_runs_complete_and_repeat_exactly() {
    for s in paper_six() {
        let a = Simulation::new(s.clone()).unwrap().run(&mut ()).unwrap();
        let b = Simulation::new(s).unwrap().run(&mut ()).unwrap();
        let m = &a.metrics;
        for x in [
            m.tracking.itse,
            m.control.itse,
            m.torque_energy,
            m.mechanical_energy,
            m.tv_v,
            m.tv_w,
            m.peak_torque,
        ] {
            assert!(x.is_finite());
        }
        assert_eq!(m.steps, 10_000);
        assert_eq!(a, b, "two runs of the same scenario differ");
    }
}

#[test]
fn noise_is_seeded() {
    let noisy = |seed| Scenario {
        noise: Some(Noise { position: 0.01, heading: 0.01, seed }),
        ..Scenario::<f64>::paper()
    };
    let run = |s| Simulation::new(s).unwrap().run(&mut ()).unwrap().metrics;
    assert_eq!(run(noisy(7)), run(noisy(7)));
    assert_ne!(run(noisy(7)).tracking.itse, run(noisy(8)).tracking.itse);
}

#[test]
fn command_bound_stops_the_run_with_time_and_quantity() {
    let s = Scenario {
        closed_loop: LoopConfig {
            command_bound: Some(CommandBound { v: 1.0, w: 100.0 }),
            ..LoopConfig::paper()
        },
        ..Scenario::<f64>::paper()
    };
    match Simulation::new(s).unwrap().run(&mut ()) {
        Err(SimError::CommandBound { time, quantity, value, bound }) => {
            assert_eq!((time, quantity, bound), (0.0, "v_c", 1.0));
            assert!(value.abs() > 1.0);
        }
        other => panic!("expected a command-bound stop, got {other:?}"),
    }
}

#[test]
fn a_command_bound_of_max_bounds_nothing_and_one_beyond_a_magnitude_is_refused() {
    let bounded = |v: f64, w: f64| Scenario {
        closed_loop: LoopConfig { command_bound: Some(CommandBound { v, w }), ..LoopConfig::paper() },
        ..Scenario::<f64>::paper()
    };
    let only_w = Simulation::new(bounded(f64::MAX, 1.0)).unwrap().run(&mut ()).unwrap_err();
    assert!(matches!(only_w, SimError::CommandBound { quantity: "w_c", .. }), "{only_w}");
    assert!(Simulation::new(bounded(f64::MAX, f64::MAX)).unwrap().run(&mut ()).is_ok());
    let err = Simulation::new(bounded(1e7, f64::MAX)).map(|_| ()).expect_err("refused");
    assert!(
        err.to_string()
            .contains("command_bound.v = 10000000 is not accepted: expected a number in [1e-6, 1e6] (m/s)"),
        "{err}"
    );
}

#[test]
fn a_speed_beyond_a_physical_magnitude_is_refused_before_the_run() {
    let fast = Line { x0: 0.0, y0: 0.0, heading: 0.0, speed: f64::MAX / 10.0 };
    let s = Scenario {
        reference: Reference::Analytic(AnalyticTrajectory::Line(fast)),
        ..Scenario::<f64>::paper()
    };
    let err = Simulation::new(s).map(|_| ()).expect_err("refused");
    assert_eq!(
        err.to_string(),
        "reference.speed = 1.7976931348623158e307 is not accepted: expected a number in [-1e6, 1e6]"
    );
}

#[test]
fn a_constant_disturbance_beyond_a_physical_magnitude_is_refused_with_both_torques_readable() {
    let pushed = Scenario {
        disturbance: Disturbance::Constant { right: 1e300, left: -0.5 },
        ..Scenario::<f64>::paper()
    };
    let err = Simulation::new(pushed).map(|_| ()).expect_err("refused");
    assert_eq!(
        err.to_string(),
        "disturbance.right = [1e300, -0.5] is not accepted: expected numbers, each a number in [-1e6, 1e6]"
    );
    let within = Scenario {
        disturbance: Disturbance::Constant { right: 1e6, left: -1e6 },
        ..Scenario::<f64>::paper()
    };
    assert!(Simulation::new(within).is_ok());
}

#[test]
fn a_standoff_behind_a_reference_too_slow_to_travel_it_is_refused() {
    // 0.3 m behind a target at 5e-324 m/s is an infinite delay along its path.
    let slow = Circle { speed: f64::from_bits(1), ..Circle::paper() };
    let s = Scenario {
        reference: Reference::Analytic(AnalyticTrajectory::Circle(slow)),
        standoff: [0.3, 0.0],
        ..Scenario::<f64>::paper()
    };
    let err = Simulation::new(s).map(|_| ()).expect_err("refused");
    assert!(
        err.to_string().starts_with(
            "standoff.behind = 0.3 is not accepted: expected 0 with a reference this slow (5e-324 m/s)"
        ),
        "{err}"
    );
    let moving = Scenario { standoff: [0.3, 0.0], ..Scenario::<f64>::paper() };
    assert!(Simulation::new(moving).is_ok());
}

#[test]
fn non_finite_state_stops_with_time_and_quantity() {
    // A plant a million times lighter than the model its torques are computed for.
    let mut s = Scenario::<f64>::paper();
    s.closed_loop.plant.mass *= 1e-6;
    s.closed_loop.plant.platform_mass *= 1e-6;
    let err = Simulation::new(s).unwrap().run(&mut ()).unwrap_err();
    match err {
        SimError::NonFinite { time, quantity } => {
            assert!(time < 0.1 && !quantity.is_empty(), "{err}");
            assert!(err.to_string().contains("t = "), "{err}");
        }
        other => panic!("expected a non-finite stop, got {other:?}"),
    }
}

#[test]
fn trace_records_every_quantity_and_decimates() {
    let s = Scenario {
        closed_loop: LoopConfig { horizon: 1.0, ..LoopConfig::paper() },
        ..Scenario::<f64>::paper()
    };
    let (result, trace): (_, Trace<f64>) = Simulation::new(s).unwrap().run_traced(7).unwrap();
    let n = trace.records.len();
    assert_eq!(n, 1000 / 7 + 1 + 1, "every 7th of 1001 samples and the last");
    let last = trace.records.last().unwrap();
    assert_eq!(last.step, 1000);
    assert_eq!(last.tracking_error, result.metrics.tracking.final_error);
    // At rest the interceptor speed of eq. 15 is v_min = 0.1 m/s against v_d = 4 m/s: no
    // interception; once the robot is up to speed one is predicted.
    assert!(trace.records[0].heading.intercept.interception().is_none());
    assert!(trace.records.iter().any(|r| r.heading.intercept.interception().is_some_and(|i| i.time > 0.0)));
    assert!(trace.records.iter().all(|r| r.torques.is_finite() && r.wheels.right.is_finite()));
    let _ = PI;
}
