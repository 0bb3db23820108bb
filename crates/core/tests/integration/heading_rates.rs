//! The rate each heading strategy reports is the time derivative of its heading (a central
//! difference along both robots' motion).

use waylay_core::{
    HeadingInput, HeadingStrategy, InterceptHeading, LineOfSight, Pose, TargetState, Velocity,
};

fn advance(p: Pose<f64>, v: f64, w: f64, h: f64) -> Pose<f64> {
    // Exact arc for constant v, w (w may be 0).
    if w.abs() < 1e-12 {
        Pose::new(p.x + v * h * p.theta.cos(), p.y + v * h * p.theta.sin(), p.theta)
    } else {
        let th = p.theta + w * h;
        Pose::new(p.x + v / w * (th.sin() - p.theta.sin()), p.y - v / w * (th.cos() - p.theta.cos()), th)
    }
}

fn check(strategy: HeadingStrategy<f64>, robot: Pose<f64>, u: Velocity<f64>, target: TargetState<f64>) {
    let at = |h: f64| {
        let r = advance(robot, u.v, u.w, h);
        let tp = advance(target.pose, target.v + 0.5 * target.accel * h, target.w, h);
        let t = TargetState { pose: tp, v: target.v + target.accel * h, ..target };
        strategy.desired(&HeadingInput { robot: r, robot_velocity: u, target: t, lookahead: None })
    };
    let h = 1e-6;
    let numeric = waylay_core::wrap_angle(at(h).theta - at(-h).theta) / (2.0 * h);
    let reported = at(0.0).rate.unwrap();
    assert!(
        (numeric - reported).abs() < 1e-4 * (1.0 + numeric.abs()),
        "{}: numeric {numeric}, reported {reported}",
        strategy.name()
    );
}

#[test]
fn rates_match_numerical_derivatives() {
    let robot = Pose::new(6.0, 2.0, 3.0);
    let u = Velocity::new(2.5, 0.4);
    let target = TargetState { pose: Pose::new(4.0, 0.0, 1.57), v: 4.0, w: 1.0, accel: 0.0 };
    let nominal = InterceptHeading { nominal_speed: Some(2.5), ..InterceptHeading::default() };
    for s in
        [HeadingStrategy::Reference, HeadingStrategy::line_of_sight(), HeadingStrategy::Intercept(nominal)]
    {
        check(s, robot, u, target);
    }
    // A target that is slower and accelerating; an interceptor at a fixed nominal speed.
    let slow = TargetState { pose: Pose::new(-3.0, 5.0, -0.4), v: 1.0, w: -0.3, accel: 0.2 };
    let fixed = InterceptHeading { nominal_speed: Some(3.0), ..InterceptHeading::default() };
    check(HeadingStrategy::Intercept(fixed), robot, u, slow);
}

#[test]
fn blended_rates_match_numerical_derivatives() {
    // Inside the 0.05 m blend radius, for both blended strategies.
    let robot = Pose::new(0.0, 0.0, 0.3);
    let u = Velocity::new(1.0, 0.2);
    let target = TargetState { pose: Pose::new(0.02, 0.01, 0.9), v: 1.2, w: 0.5, accel: 0.0 };
    let nominal = InterceptHeading { nominal_speed: Some(1.5), ..InterceptHeading::default() };
    check(HeadingStrategy::Intercept(nominal), robot, u, target);
    check(HeadingStrategy::LineOfSight(LineOfSight { blend_radius: Some(0.05) }), robot, u, target);
}

#[test]
fn degenerate_geometry_gives_no_nan() {
    let p = Pose::new(1.0, 1.0, 0.5);
    for (v, vd) in [(0.0f64, 0.0f64), (0.0, 4.0), (4.0, 0.0), (1e-30, 1e30)] {
        let target = TargetState::new(p, vd, 1.0);
        for s in [HeadingStrategy::Reference, HeadingStrategy::line_of_sight(), HeadingStrategy::intercept()]
        {
            let d = s.desired(&HeadingInput {
                robot: p,
                robot_velocity: Velocity::new(v, 0.0),
                target,
                lookahead: None,
            });
            assert!(
                d.theta.is_finite() && d.rate.is_some_and(|r| r.is_finite()),
                "{} {v} {vd}: {d:?}",
                s.name()
            );
        }
    }
}

/// With no interception (the target is faster across the bearing), the line-of-sight fallback
/// jumps by about pi/2 as eq. 15's argument crosses 1; the clipped one takes the largest lead
/// and is continuous there.
#[test]
fn the_clip_fallback_is_continuous_where_the_interception_vanishes() {
    use waylay_core::{Fallback, HeadingInput, InterceptHeading, Pose, TargetState, Velocity};
    let heading = |fallback, target_speed: f64| {
        let h = InterceptHeading {
            nominal_speed: Some(1.0),
            blend_radius: None,
            fallback,
            ..InterceptHeading::default()
        };
        let input = HeadingInput {
            robot: Pose::new(0.0, 0.0, 0.0),
            robot_velocity: Velocity::new(1.0, 0.0),
            // 10 m east, moving north: beta = pi/2, the argument is the speed ratio.
            target: TargetState::new(Pose::new(10.0, 0.0, core::f64::consts::FRAC_PI_2), target_speed, 0.0),
            lookahead: None,
        };
        h.desired(&input).theta
    };
    let (below, above) = (0.9999, 1.0001);
    let jump = |f| (heading(f, above) - heading(f, below)).abs();
    assert!(jump(Fallback::LineOfSight) > 1.5, "the line of sight jumps");
    assert!(jump(Fallback::Clip) < 0.03, "the clip is continuous: {}", jump(Fallback::Clip));
    assert!((heading(Fallback::Clip, 3.0) - core::f64::consts::FRAC_PI_2).abs() < 1e-12);
    assert_eq!(heading(Fallback::LineOfSight, 3.0), 0.0);
}
