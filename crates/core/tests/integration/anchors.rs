//! The classical anchors beside theta_TVR: pure pursuit's carrot on a straight and a circular
//! reference, its horizon and its rate; proportional navigation's hand-derived step, its reset,
//! and its constant bearing against a target moving straight at constant speed.

use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};
use waylay_core::trajectory::{Circle, Trajectory};
use waylay_core::{
    wrap_angle, HeadingInput, HeadingStrategy, Lookahead, Pose, ProportionalNavigation, PurePursuit,
    TargetState, Velocity,
};

fn no_blend() -> PurePursuit<f64> {
    PurePursuit { blend_radius: None, ..PurePursuit::default() }
}

#[test]
fn the_carrot_on_a_circle_is_the_first_point_a_lookahead_away() {
    // The paper's circle (radius 4 m, 4 m/s, 1 rad/s); the robot on it 0.1 rad behind the
    // target. The chord of 0.6 m spans 2 asin(0.075) = 0.150141 rad, so the carrot sits at
    // polar angle 0.050141 rad, 0.050141 s ahead of the target.
    let circle = Circle::<f64>::paper();
    let target = circle.sample(0.0);
    let robot = Pose::new(4.0 * (-0.1f64).cos(), 4.0 * (-0.1f64).sin(), FRAC_PI_2 - 0.1);
    let phi = -0.1 + 2.0 * 0.075f64.asin();
    for lookahead in [None, Some(Lookahead { path: &circle, now: 0.0, period: 1e-3 })] {
        let input = HeadingInput { robot, robot_velocity: Velocity::new(4.0, 1.0), target, lookahead };
        let (carrot, tau) = no_blend().carrot(&input);
        // Sampled every 1 ms at 4 m/s: the first sample past the chord is within 4 mm of it.
        assert!((tau - phi).abs() <= 1e-3 + 1e-12, "{tau} vs {phi}");
        assert!(
            (carrot.pose.x - 4.0 * phi.cos()).abs() < 4e-3 && (carrot.pose.y - 4.0 * phi.sin()).abs() < 4e-3
        );
        let d = no_blend().desired(&input);
        let expected = (carrot.pose.y - robot.y).atan2(carrot.pose.x - robot.x);
        assert!((d.theta - expected).abs() < 1e-12);
        // The chord's direction: the robot's heading turned by half the angle it spans.
        assert!((d.theta - (FRAC_PI_2 - 0.1 + 0.5 * (phi + 0.1))).abs() < 2e-3, "{}", d.theta);
    }
}

#[test]
fn far_from_the_path_the_carrot_is_the_target_and_near_a_still_target_the_horizon_end() {
    let target = TargetState::new(Pose::new(5.0, 0.0, FRAC_PI_2), 1.0, 0.0);
    let far = HeadingInput { target, ..Default::default() };
    let (carrot, tau) = no_blend().carrot(&far);
    assert_eq!((carrot.pose, tau), (target.pose, 0.0));
    // A target standing still 0.2 m away: no point of its path is 0.6 m away, so the farthest
    // sample, the horizon's end, is the carrot.
    let still = TargetState::new(Pose::new(0.2, 0.0, 0.0), 0.0, 0.0);
    let (carrot, tau) = no_blend().carrot(&HeadingInput { target: still, ..Default::default() });
    assert!((tau - 1.5).abs() < 1e-9 && carrot.pose == still.pose, "{tau}");
}

#[test]
fn the_rate_of_pure_pursuit_is_the_line_of_sight_rate_to_the_moving_carrot() {
    // On a straight reference 0.3 m ahead and 0.2 m to the left, moving east at 1 m/s.
    let at = |t: f64| {
        let moved = TargetState::new(Pose::new(0.3 + t, 0.2, 0.0), 1.0, 0.0);
        let input = HeadingInput {
            robot: Pose::new(0.5 * t, 0.0, 0.0),
            robot_velocity: Velocity::new(0.5, 0.0),
            target: moved,
            lookahead: None,
        };
        no_blend().desired(&input)
    };
    let h = 1e-6;
    let numeric = (at(h).theta - at(-h).theta) / (2.0 * h);
    let analytic = at(0.0).rate.unwrap();
    // The carrot's sample jumps by whole periods, so the numeric derivative is of the same order.
    assert!((numeric - analytic).abs() < 1e-3 * analytic.abs().max(1.0), "{numeric} vs {analytic}");
}

#[test]
fn proportional_navigation_resets_and_advances_only_on_update() {
    let mut s = HeadingStrategy::ProportionalNavigation(ProportionalNavigation::new(4.0, None));
    let target = TargetState::new(Pose::new(10.0, 0.0, FRAC_PI_2), 1.0, 0.0);
    let mut input = HeadingInput { robot: Pose::new(0.0, 0.0, -0.3), target, ..Default::default() };
    assert_eq!(s.update(&input, false).theta, -0.3);
    input.target.pose.y = 1.0;
    // evaluate does not advance the law: it still holds the first tick's heading.
    assert_eq!(s.evaluate(&input, false).theta, -0.3);
    let turned = s.update(&input, true);
    assert!((turned.theta - (-0.3 + 4.0 * 0.1f64.atan())).abs() < 1e-12);
    // Its rate: N times the line of sight's (the target 10.05 m away moving north at 1 m/s).
    let los_rate = 10.0 * 1.0 / (10.0f64.powi(2) + 1.0);
    assert!((turned.rate.unwrap() - 4.0 * los_rate).abs() < 1e-12);
    s.reset();
    input.robot.theta = 1.0;
    assert_eq!(s.update(&input, false).theta, 1.0, "a new run starts from the robot's heading");
}

/// Steers a robot at `vr` (m/s) exactly along proportional navigation's heading (N = 3) towards
/// a target moving straight at `target.v`, 1 ms per tick, for at most `seconds`. Returns the largest
/// turn of the line of sight in one tick (rad), the largest change of the robot's heading from
/// its start (rad), and the time it came within 5 cm (s), if it did.
fn pursue(
    mut robot: Pose<f64>,
    mut target: TargetState<f64>,
    vr: f64,
    seconds: f64,
) -> (f64, f64, Option<f64>) {
    let dt = 1e-3;
    let mut pn = ProportionalNavigation::new(3.0, None);
    let (start, mut los_turn, mut heading_change) = (robot.theta, 0.0f64, 0.0f64);
    let mut last_los: Option<f64> = None;
    for k in 0..(seconds / dt) as usize {
        let input = HeadingInput { robot, robot_velocity: Velocity::new(vr, 0.0), target, lookahead: None };
        robot.theta = pn.update(&input, false).theta;
        heading_change = heading_change.max(wrap_angle(robot.theta - start).abs());
        let (dx, dy) = (target.pose.x - robot.x, target.pose.y - robot.y);
        if dx.hypot(dy) < 0.05 {
            return (los_turn, heading_change, Some(k as f64 * dt));
        }
        let los = dy.atan2(dx);
        if let Some(l) = last_los {
            los_turn = los_turn.max(wrap_angle(los - l).abs());
        }
        last_los = Some(los);
        robot = Pose::new(
            robot.x + vr * dt * robot.theta.cos(),
            robot.y + vr * dt * robot.theta.sin(),
            robot.theta,
        );
        let (tvx, tvy) = target.world_velocity();
        target.pose.x += tvx * dt;
        target.pose.y += tvy * dt;
    }
    (los_turn, heading_change, None)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
    /// On the constant-bearing collision course (eq. 15's lead angle) against a target moving
    /// straight at constant speed, the line of sight does not turn, so proportional navigation
    /// holds the heading, and the robot meets the target when eq. 15 predicts.
    #[test]
    fn on_the_collision_course_the_line_of_sight_stops_turning(
        range in 5.0f64..20.0,
        bearing in -PI..PI,
        target_heading in -PI..PI,
        speed_ratio in 1.2f64..3.0,
    ) {
        let target = TargetState::new(Pose::new(range * bearing.cos(), range * bearing.sin(), target_heading), 1.0, 0.0);
        let waylay_core::InterceptStatus::Predicted(i) = waylay_core::solve_interception(0.0, 0.0, speed_ratio, &target) else {
            return Err(TestCaseError::reject("no interception"));
        };
        let robot = Pose::new(0.0, 0.0, wrap_angle(bearing + i.theta_p));
        let (los_turn, heading_change, met) = pursue(robot, target, speed_ratio, i.time + 1.0);
        prop_assert!(los_turn < 1e-9 && heading_change < 1e-8, "the line of sight turned {los_turn}, the heading {heading_change}");
        let met = met.ok_or_else(|| TestCaseError::fail("never met"))?;
        prop_assert!((met - i.time).abs() < 0.05 / (speed_ratio - 1.0) + 2e-3, "met at {met} s, predicted {} s", i.time);
    }

    /// From any heading within 1 rad of the line of sight, a robot twice as fast meets the target.
    #[test]
    fn from_near_the_line_of_sight_the_robot_meets_a_straight_target(
        range in 5.0f64..20.0,
        bearing in -PI..PI,
        target_heading in -PI..PI,
        off in -1.0f64..1.0,
    ) {
        let target = TargetState::new(Pose::new(range * bearing.cos(), range * bearing.sin(), target_heading), 1.0, 0.0);
        let (_, _, met) = pursue(Pose::new(0.0, 0.0, wrap_angle(bearing + off)), target, 2.0, 40.0);
        prop_assert!(met.is_some(), "never met");
    }
}
