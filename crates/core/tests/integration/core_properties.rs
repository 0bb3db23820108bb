//! Invariants of the core crate (issue 2), as property tests.

use core::f64::consts::PI;
use proptest::prelude::*;
use waylay_core::{
    solve_interception, wrap_angle, Backstepping, ControlInput, Controller, HeadingInput, HeadingStrategy,
    InterceptHeading, InterceptStatus, Kanayama, KinematicController, Lambda2, Pose, PostureError,
    ShuntingModel, SlidingMode, TargetState, Velocity,
};

fn rotate(x: f64, y: f64, phi: f64) -> (f64, f64) {
    (phi.cos() * x - phi.sin() * y, phi.sin() * x + phi.cos() * y)
}

fn controllers(g1: f64, g2: f64, a: f64, bd: f64) -> [Controller<f64>; 4] {
    let mut smc = SlidingMode { g1, g2, ..Default::default() };
    let smc_state = SlidingMode { lambda2: Lambda2::StateDependent { kappa: 1.0 }, ..smc };
    smc.g1 = g1;
    let mut bs = Backstepping::default();
    bs.shunting.a = a;
    bs.shunting.b = bd;
    bs.shunting.d = bd;
    [
        Controller::SlidingMode(smc),
        Controller::SlidingMode(smc_state),
        Controller::Backstepping(bs),
        Controller::Kanayama(Kanayama { kx: g1, ky: g2, ktheta: a }),
    ]
}

/// The classical RK4 step of the unicycle (eq. 1) with its four stages each computed in full,
/// as a textbook writes it.
fn textbook_rk4(p: Pose<f64>, u: Velocity<f64>, h: f64) -> Pose<f64> {
    let stage =
        |q: &Pose<f64>, d: &Pose<f64>, s: f64| Pose::new(q.x + s * d.x, q.y + s * d.y, q.theta + s * d.theta);
    let k1 = p.derivative(u);
    let k2 = stage(&p, &k1, h * 0.5).derivative(u);
    let k3 = stage(&p, &k2, h * 0.5).derivative(u);
    let k4 = stage(&p, &k3, h).derivative(u);
    let sixth = h / 6.0;
    let combine = |a: f64, b: f64, c: f64, d: f64| sixth * (a + 2.0 * (b + c) + d);
    Pose::new(
        p.x + combine(k1.x, k2.x, k3.x, k4.x),
        p.y + combine(k1.y, k2.y, k3.y, k4.y),
        p.theta + combine(k1.theta, k2.theta, k3.theta, k4.theta),
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// The kinematic plant's step takes its third stage's derivative from its second's, and its
    /// first from a sine and cosine computed beforehand: the same bits as the textbook's four.
    #[test]
    fn the_kinematic_rk4_step_is_the_textbook_one_bit_for_bit(
        x in -50.0f64..50.0, y in -50.0f64..50.0, th in -40.0f64..40.0,
        v in -5.0f64..5.0, w in -10.0f64..10.0, h in 1e-5f64..0.1,
    ) {
        let (p, u) = (Pose::new(x, y, th), Velocity::new(v, w));
        let expected = textbook_rk4(p, u, h);
        for got in [p.rk4_step(u, h), p.rk4_step_with(waylay_core::Real::sin_cos(th), u, h)] {
            prop_assert_eq!(got.x.to_bits(), expected.x.to_bits());
            prop_assert_eq!(got.y.to_bits(), expected.y.to_bits());
            prop_assert_eq!(got.theta.to_bits(), expected.theta.to_bits());
        }
    }

    /// Eq. 8's RK4 takes its velocity stages first and its headings' sines and cosines after:
    /// the same bits as the generic RK4 over the full state's derivative, for any robot (with a
    /// centre-of-mass offset and wheel inertia, whose terms couple `v` and `w`).
    #[test]
    fn the_dynamic_rk4_step_is_the_generic_one_bit_for_bit(
        th in -40.0f64..40.0, v in -5.0f64..5.0, w in -10.0f64..10.0,
        tr in -2.0f64..2.0, tl in -2.0f64..2.0, d in -0.2f64..0.2, iw in 0.0f64..0.01, h in 1e-5f64..0.1,
    ) {
        let params = waylay_core::RobotParams { com_offset: d, wheel_inertia: iw, ..waylay_core::RobotParams::paper() };
        let s = waylay_core::DynamicState { pose: Pose::new(1.0, -2.0, th), velocity: Velocity::new(v, w) };
        let tau = waylay_core::Torques::new(tr, tl);
        let expected = s.rk4_with(h, |q| q.derivative(&params, tau));
        let got = s.rk4_step(&params, tau, h);
        let bits = |q: &waylay_core::DynamicState<f64>| {
            [q.pose.x, q.pose.y, q.pose.theta, q.velocity.v, q.velocity.w].map(f64::to_bits)
        };
        prop_assert_eq!(bits(&got), bits(&expected));
    }

    #[test]
    fn wrapped_angle_is_in_range(a in -1e12f64..1e12) {
        let w = wrap_angle(a);
        prop_assert!((-PI..=PI).contains(&w), "{a} -> {w}");
        let w32 = wrap_angle(a as f32);
        prop_assert!((-core::f32::consts::PI..=core::f32::consts::PI).contains(&w32));
        // Wrapping changes the angle by whole turns only.
        let turns = (a - w) / (2.0 * PI);
        prop_assert!((turns - turns.round()).abs() < 1e-3 + 1e-15 * a.abs());
    }

    #[test]
    fn posture_error_is_invariant_to_rigid_motions(
        x in -20.0f64..20.0, y in -20.0f64..20.0, th in -PI..PI,
        xd in -20.0f64..20.0, yd in -20.0f64..20.0, thd in -PI..PI,
        phi in -PI..PI, tx in -50.0f64..50.0, ty in -50.0f64..50.0,
    ) {
        let e = PostureError::new(&Pose::new(x, y, th), xd, yd, thd);
        let (rx, ry) = rotate(x, y, phi);
        let (rxd, ryd) = rotate(xd, yd, phi);
        let moved = PostureError::new(&Pose::new(rx + tx, ry + ty, th + phi), rxd + tx, ryd + ty, thd + phi);
        prop_assert!((e.x - moved.x).abs() < 1e-9 && (e.y - moved.y).abs() < 1e-9);
        prop_assert!(wrap_angle(e.theta - moved.theta).abs() < 1e-9);
        // And the headings built on it rotate with the scene.
        let target = TargetState::new(Pose::new(xd, yd, thd), 3.0, 0.7);
        let moved_target = TargetState::new(Pose::new(rxd + tx, ryd + ty, thd + phi), 3.0, 0.7);
        for s in [HeadingStrategy::Reference, HeadingStrategy::line_of_sight(), HeadingStrategy::intercept()] {
            let u = Velocity::new(2.0, 0.1);
            let h = s.desired(&HeadingInput { robot: Pose::new(x, y, th), robot_velocity: u, target, lookahead: None });
            let hm = s.desired(&HeadingInput { robot: Pose::new(rx + tx, ry + ty, th + phi), robot_velocity: u, target: moved_target, lookahead: None });
            prop_assert!(wrap_angle(h.theta + phi - hm.theta).abs() < 1e-8, "{}", s.name());
        }
    }

    #[test]
    fn controller_outputs_are_finite(
        x in -50.0f64..50.0, y in -50.0f64..50.0, th in -PI..PI,
        v_d in -10.0f64..10.0, w_d in -10.0f64..10.0, dt in 1e-5f64..0.1,
        g1 in 0.1f64..100.0, g2 in 0.1f64..100.0, a in 0.1f64..100.0, bd in 0.1f64..100.0,
        singular in any::<bool>(),
    ) {
        // Half of the cases sit exactly on the FOSMC singularity x_e = -lambda_3 / lambda_2.
        let x = if singular { -1.0 / 6.0 } else { x };
        for mut c in controllers(g1, g2, a, bd) {
            for _ in 0..3 {
                let out = c.update(&ControlInput { error: PostureError { x, y, theta: th }, v_d, w_d, dt });
                prop_assert!(out.command.is_finite(), "{}: {:?}", c.name(), out);
            }
        }
    }

    #[test]
    fn shunting_state_stays_in_its_bounds(
        a in 0.0f64..100.0, b in 0.1f64..100.0, d in 0.1f64..100.0,
        inputs in proptest::collection::vec((-1e3f64..1e3, 1e-5f64..1.0), 1..200),
    ) {
        let m = ShuntingModel { a, b, d };
        let mut v = 0.0;
        for (x_e, h) in inputs {
            v = m.step(v, x_e, h);
            prop_assert!(v >= -d && v <= b, "V_x = {v} outside [-{d}, {b}]");
        }
    }

    #[test]
    fn interception_is_met_where_and_when_predicted(
        x in -20.0f64..20.0, y in -20.0f64..20.0,
        xd in -20.0f64..20.0, yd in -20.0f64..20.0, thr in -PI..PI,
        v_i in 0.1f64..10.0, v_d in 0.0f64..10.0,
    ) {
        let target = TargetState::new(Pose::new(xd, yd, thr), v_d, 0.0);
        let status = solve_interception(x, y, v_i, &target);
        let d2 = (xd - x).hypot(yd - y);
        if let InterceptStatus::Predicted(i) = status {
            let los = (yd - y).atan2(xd - x);
            let heading = los + i.theta_p;
            let robot_at = (x + v_i * i.time * heading.cos(), y + v_i * i.time * heading.sin());
            let target_at = (xd + v_d * i.time * thr.cos(), yd + v_d * i.time * thr.sin());
            let scale = d2 + v_i * i.time + 1e-12;
            prop_assert!((robot_at.0 - target_at.0).hypot(robot_at.1 - target_at.1) <= 1e-6 * scale);
            prop_assert!((robot_at.0 - i.x).hypot(robot_at.1 - i.y) <= 1e-6 * scale);
            prop_assert!(i.time >= 0.0);
        }
        // Oracle: |r0 + v_d t h| = v_i t has a positive root, i.e.
        // (v_d^2 - v_i^2) t^2 + 2 d2 v_d cos(beta) t + d2^2 = 0. No interception is reported exactly
        // when the target is faster along the bearing, i.e. when there is no such root.
        let beta = thr - (yd - y).atan2(xd - x);
        let (qa, qb, qc) = (v_d * v_d - v_i * v_i, 2.0 * d2 * v_d * beta.cos(), d2 * d2);
        let disc = qb * qb - 4.0 * qa * qc;
        let has_root = if qa < 0.0 { true } else if qa == 0.0 { qb < 0.0 } else { qb < 0.0 && disc >= 0.0 };
        let clear = beta.cos().abs() > 1e-6 && (v_d - v_i).abs() > 1e-6 && disc.abs() > 1e-6 * qb * qb && d2 > 1e-9;
        if clear {
            prop_assert_eq!(has_root, status.interception().is_some(), "{:?}", status);
        }
    }

    #[test]
    fn equal_speeds_give_the_reference_heading(
        x in -20.0f64..20.0, y in -20.0f64..20.0,
        xd in -20.0f64..20.0, yd in -20.0f64..20.0, v in 0.2f64..10.0, away in -1.0f64..1.0,
    ) {
        // Target moving away (|theta_r - theta_TR| <= pi/2) at the robot's speed: the principal
        // asin branch gives theta_p = theta_r - theta_TR, so theta_TVR = theta_r (the parallel course).
        prop_assume!((xd - x).hypot(yd - y) > 0.1);
        let los = (yd - y).atan2(xd - x);
        let thr = los + away * PI / 2.0;
        let h = InterceptHeading { nominal_speed: Some(v), ..Default::default() };
        let input = HeadingInput {
            robot: Pose::new(x, y, 0.0),
            robot_velocity: Velocity::new(v, 0.0),
            target: TargetState::new(Pose::new(xd, yd, thr), v, 0.0),
            lookahead: None,
        };
        let d = h.desired(&input);
        prop_assert!(wrap_angle(d.theta - thr).abs() < 1e-7, "{} vs {}", d.theta, thr);
    }

    #[test]
    fn sliding_mode_lyapunov_does_not_increase(
        x in -5.0f64..5.0, y in -5.0f64..5.0, th in -PI..PI,
        v_d in -6.0f64..6.0, w_d in -3.0f64..3.0, g1 in 0.1f64..100.0, g2 in 0.1f64..100.0,
    ) {
        let mut c = SlidingMode { g1, g2, ..Default::default() };
        let input = ControlInput { error: PostureError { x, y, theta: th }, v_d, w_d, dt: 1e-3 };
        let terms = c.terms(&input);
        prop_assume!(!terms.guarded);
        let u = c.update(&input).command;
        // V' = sigma . d sigma / dt along eq. 7 with u applied.
        let de = input.error.derivative(u, v_d, w_d);
        let l = (c.lambda1, 6.0, c.lambda3);
        let v_dot = terms.sigma[0] * l.0 * de.x + terms.sigma[1] * (l.1 * de.y + l.2 * de.theta);
        let expected = -(g1 * terms.sigma_star[0] * terms.sigma_star[0].clamp(-0.5, 0.5)
            + g2 * terms.sigma_star[1] * terms.sigma_star[1].clamp(-0.5, 0.5));
        let scale = 1.0 + u.v.abs() + u.w.abs() + terms.sigma[0].abs() + terms.sigma[1].abs();
        prop_assert!(v_dot <= 1e-9 * scale * scale, "V' = {v_dot}");
        prop_assert!((v_dot - expected).abs() <= 1e-8 * scale * scale, "V' = {v_dot}, expected {expected}");
    }

    #[test]
    fn f32_and_f64_agree(
        x in -10.0f64..10.0, y in -10.0f64..10.0, th in -3.0f64..3.0,
        xd in -10.0f64..10.0, yd in -10.0f64..10.0, thr in -3.0f64..3.0, v in 0.0f64..5.0,
    ) {
        let e64 = PostureError::new(&Pose::new(x, y, th), xd, yd, thr);
        let e32 = PostureError::new(&Pose::new(x as f32, y as f32, th as f32), xd as f32, yd as f32, thr as f32);
        let tol = |a: f64| 1e-5 * (1.0 + a.abs()) * 20.0;
        prop_assert!((e64.x - e32.x as f64).abs() < tol(e64.x));
        prop_assert!((e64.y - e32.y as f64).abs() < tol(e64.y));
        prop_assume!(e64.theta.abs() < 3.1); // away from the +-pi cut
        prop_assert!((e64.theta - e32.theta as f64).abs() < tol(1.0));
        prop_assume!((6.0 * e64.x + 1.0).abs() > 0.2); // away from the FOSMC singularity
        let mut c64 = Controller::<f64>::sliding_mode();
        let mut c32 = Controller::<f32>::sliding_mode();
        // The law in f64 on the f32 error: its switching term has kinks at |sigma*| = phi, and
        // the f32 rounding of the error could land on the other side of one; on the same error
        // the two precisions differ by their arithmetic alone.
        let seen = PostureError { x: e32.x as f64, y: e32.y as f64, theta: e32.theta as f64 };
        let o64 = c64.update(&ControlInput { error: seen, v_d: v as f32 as f64, w_d: 1.0, dt: 1e-3 }).command;
        let o32 = c32.update(&ControlInput { error: e32, v_d: v as f32, w_d: 1.0, dt: 1e-3 }).command;
        let scale = 1.0 + o64.v.abs() + o64.w.abs();
        prop_assert!((o64.v - o32.v as f64).abs() < 1e-3 * scale, "{o64:?} {o32:?}");
        prop_assert!((o64.w - o32.w as f64).abs() < 1e-3 * scale, "{o64:?} {o32:?}");
    }
}
