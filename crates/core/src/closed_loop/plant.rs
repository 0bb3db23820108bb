//! The robot's side of the loop, at every integration step whatever the control rate: what a
//! motor driver does with the held command (the dynamic plant's velocity loop of eq. 8, a
//! velocity servo's lag) and the limits the robot's own state cannot pass.

use super::Limits;
use crate::{CommandLimits, DynamicState, Pose, Real, RobotParams, Velocity, VelocityLoop};

/// Which of the robot's limits acted in one integration step, a bit each; the metrics count each
/// ([`super::LimitCounts`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LimitFlags(u8);

impl LimitFlags {
    /// The torque limit clipped a wheel's torque.
    pub const TORQUE: Self = Self(1);
    /// The wheel-speed limit held a wheel (of the command or of the robot's state).
    pub const WHEEL_SPEED: Self = Self(2);
    /// `|v| <= v_max` held the linear speed.
    pub const SPEED: Self = Self(4);
    /// `|w| <= w_max` held the angular speed.
    pub const RATE: Self = Self(8);
    /// `|v'| <= accel_max` held the linear acceleration.
    pub const ACCEL: Self = Self(16);
    /// `|w'| <= alpha_max` held the angular acceleration.
    pub const ALPHA: Self = Self(32);

    /// Whether every flag of `other` is set here.
    #[inline]
    pub fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }

    /// These flags, with `other`'s added when `on`.
    #[inline]
    pub fn with(self, other: Self, on: bool) -> Self {
        // Without a branch: a step sets several flags, each on a condition.
        Self(self.0 | (other.0 & u8::from(on).wrapping_neg()))
    }

    /// The flags of both.
    #[inline]
    pub fn union(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }

    /// Whether no flag is set (no limit acted).
    ///
    /// ```
    /// use waylay_core::closed_loop::LimitFlags;
    /// assert!(LimitFlags::default().is_empty());
    /// assert!(!LimitFlags::default().with(LimitFlags::SPEED, true).is_empty());
    /// ```
    #[inline]
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }
}

use crate::model::within;

/// `u` within the speed limits the robot's own state obeys: `|v|`, `|w|` and then each wheel of
/// `robot` (each clipped on its own, as each motor saturates on its own).
#[inline]
pub fn limit_velocity<T: Real>(
    u: Velocity<T>,
    limits: &Limits<T>,
    robot: &RobotParams<T>,
) -> (Velocity<T>, LimitFlags) {
    let (v, v_held) = within(u.v, limits.motion.v);
    let (w, w_held) = within(u.w, limits.motion.w);
    let flags = LimitFlags::default().with(LimitFlags::SPEED, v_held).with(LimitFlags::RATE, w_held);
    let u = Velocity::new(v, w);
    let Some(max) = limits.wheel_speed else { return (u, flags) };
    let wheels = u.to_wheels(robot.half_track, robot.wheel_radius);
    let ((right, r_held), (left, l_held)) = (within(wheels.right, Some(max)), within(wheels.left, Some(max)));
    if !(r_held || l_held) {
        return (u, flags);
    }
    let clipped = crate::WheelSpeeds { right, left }.to_body(robot.half_track, robot.wheel_radius);
    (clipped, flags.with(LimitFlags::WHEEL_SPEED, true))
}

/// The body accelerations `(v', w')` within `|v'| <= accel`, `|w'| <= alpha`.
#[inline]
pub(crate) fn limit_acceleration<T: Real>(a: Velocity<T>, m: &CommandLimits<T>) -> (Velocity<T>, LimitFlags) {
    let (v, v_held) = within(a.v, m.accel);
    let (w, w_held) = within(a.w, m.alpha);
    let flags = LimitFlags::default().with(LimitFlags::ACCEL, v_held).with(LimitFlags::ALPHA, w_held);
    (Velocity::new(v, w), flags)
}

/// The velocity after one step `h` (s) from `prev` towards `next`, held within the robot's
/// speed limits and then moved only as far along the way as its acceleration limits allow. The
/// speed limits bound a convex set (a box in `(v, w)`, a diamond for the wheels) that holds
/// `prev` and the held `next`, so every point between them is inside it too: scaling the
/// step keeps both the speeds and the accelerations within their limits.
pub fn hold_state<T: Real>(
    prev: Velocity<T>,
    next: Velocity<T>,
    limits: &Limits<T>,
    robot: &RobotParams<T>,
    h: T,
) -> (Velocity<T>, LimitFlags) {
    let m = &limits.motion;
    // A robot without limits (the paper's) takes the step as it is, at no cost per step.
    if !limits.bound_motion() {
        return (next, LimitFlags::default());
    }
    let (held, flags) = limit_velocity(next, limits, robot);
    let (dv, dw) = (held.v - prev.v, held.w - prev.w);
    let share = |d: T, rate: Option<T>| match rate {
        Some(r) if d.abs() > r * h => r * h / d.abs(),
        _ => T::ONE,
    };
    let (sv, sw) = (share(dv, m.accel), share(dw, m.alpha));
    let s = sv.min(sw);
    if s >= T::ONE {
        return (held, flags);
    }
    let moved = Velocity::new(prev.v + s * dv, prev.w + s * dw);
    (moved, flags.with(LimitFlags::ACCEL, sv < T::ONE).with(LimitFlags::ALPHA, sw < T::ONE))
}

/// One integration step `h` (s) of the velocity-servo plant: each wheel follows its commanded
/// speed through the servo's closed loop, a first-order lag of time constant `1 / K`
/// (`v' = K_v (v_t - v)`, `w' = K_w (w_t - w)` with `K_v = K_w` when both wheels have the same
/// servo, since the body velocity is linear in the wheel speeds), its accelerations within the
/// robot's, from a target that is `command` within the robot's speed limits. RK4 on the pose
/// (eq. 1) and the lag together; the state that results is held within the speed limits.
pub fn servo_step<T: Real>(
    state: &DynamicState<T>,
    command: Velocity<T>,
    servo: &VelocityLoop<T>,
    limits: &Limits<T>,
    robot: &RobotParams<T>,
    h: T,
) -> (DynamicState<T>, LimitFlags) {
    servo_step_with(state, state.pose.theta.sin_cos(), command, servo, limits, robot, h)
}

/// [`servo_step`] with `(sin theta, cos theta)` of the state's heading already computed.
pub(crate) fn servo_step_with<T: Real>(
    state: &DynamicState<T>,
    sin_cos: (T, T),
    command: Velocity<T>,
    servo: &VelocityLoop<T>,
    limits: &Limits<T>,
    robot: &RobotParams<T>,
    h: T,
) -> (DynamicState<T>, LimitFlags) {
    let (target, target_flags) = limit_velocity(command, limits, robot);
    let rate = |u: Velocity<T>| {
        let lag = Velocity::new(servo.k_v * (target.v - u.v), servo.k_w * (target.w - u.w));
        limit_acceleration(lag, &limits.motion)
    };
    let (first_rate, accel_flags) = rate(state.velocity);
    let k1 = DynamicState { pose: Pose::derivative_with(sin_cos, state.velocity), velocity: first_rate };
    let next = state.rk4_from(h, k1, |s| DynamicState {
        pose: s.pose.derivative(s.velocity),
        velocity: rate(s.velocity).0,
    });
    let (velocity, state_flags) = hold_state(state.velocity, next.velocity, limits, robot, h);
    (DynamicState { velocity, ..next }, target_flags.union(accel_flags).union(state_flags))
}

/// The ideal kinematic plant's velocity after one integration step `h` (s) from `velocity`:
/// the command within the robot's speed limits, reached at once or, with acceleration limits,
/// as fast as they allow ([`hold_state`]).
pub fn kinematic_velocity<T: Real>(
    velocity: Velocity<T>,
    command: Velocity<T>,
    limits: &Limits<T>,
    robot: &RobotParams<T>,
    h: T,
) -> (Velocity<T>, LimitFlags) {
    if limits.motion.accel.is_none() && limits.motion.alpha.is_none() {
        return limit_velocity(command, limits, robot);
    }
    hold_state(velocity, command, limits, robot, h)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits(wheel: Option<f64>, v: Option<f64>, accel: Option<f64>) -> Limits<f64> {
        Limits {
            wheel_speed: wheel,
            motion: CommandLimits { v, accel, ..Default::default() },
            ..Default::default()
        }
    }

    #[test]
    fn the_servo_lags_its_command_by_its_time_constant() {
        // v' = (1 - v) / 0.1 from rest: v(t) = 1 - exp(-t / 0.1); after 0.1 s, 1 - 1/e.
        let servo = VelocityLoop { k_v: 10.0, k_w: 10.0 };
        let mut s = DynamicState::<f64>::default();
        for _ in 0..100 {
            s = servo_step(
                &s,
                Velocity::new(1.0, 0.0),
                &servo,
                &Limits::default(),
                &RobotParams::paper(),
                1e-3,
            )
            .0;
        }
        assert!((s.velocity.v - (1.0 - (-1.0_f64).exp())).abs() < 1e-9, "{}", s.velocity.v);
    }

    #[test]
    fn the_servo_keeps_its_acceleration_and_speed_within_the_robots() {
        // accel_max 2 m/s^2 against a lag that would start at 10 m/s^2: 0.1 s gives 0.2 m/s.
        let servo = VelocityLoop { k_v: 10.0, k_w: 10.0 };
        let l = limits(None, Some(0.5), Some(2.0));
        let mut s = DynamicState::<f64>::default();
        let mut flags = LimitFlags::default();
        for _ in 0..100 {
            let (next, f) = servo_step(&s, Velocity::new(1.0, 0.0), &servo, &l, &RobotParams::paper(), 1e-3);
            (s, flags) = (next, flags.union(f));
        }
        assert!((s.velocity.v - 0.2).abs() < 1e-9, "{}", s.velocity.v);
        assert!(flags.contains(LimitFlags::ACCEL) && flags.contains(LimitFlags::SPEED));
    }

    #[test]
    fn each_wheel_is_held_at_its_limit_on_its_own() {
        // v = 0.6, w = 2 on the paper's robot: wheels 30 and 10 rad/s; at 20 rad/s the right
        // one is held: v = 0.03 (20 + 10) / 2 = 0.45, w = 0.03 (20 - 10) / 0.3 = 1.
        let (u, f) =
            limit_velocity(Velocity::new(0.6, 2.0), &limits(Some(20.0), None, None), &RobotParams::paper());
        assert!((u.v - 0.45).abs() < 1e-12 && (u.w - 1.0).abs() < 1e-12);
        assert_eq!(f, LimitFlags::WHEEL_SPEED);
    }

    #[test]
    fn a_step_held_at_a_wheel_limit_keeps_the_accelerations_within_theirs() {
        // From (0.2, 0) towards (0.1, 1.5) on the paper's robot (R 0.03 m, L 0.15 m), wheels at
        // most 10 rad/s: (0.1, 1.5) has its right wheel at 10.83 rad/s, held to 10 with the left
        // at -4.17: (0.0875, 1.41667). A step of 1 ms at 2 m/s^2 and 50 rad/s^2 moves at most
        // 2 mm/s and 0.05 rad/s: v's share, 0.002 / 0.1125, is the smaller and scales both,
        // w = 1.41667 * 0.002 / 0.1125 = 0.0251852.
        let l = Limits {
            wheel_speed: Some(10.0),
            motion: CommandLimits { accel: Some(2.0), alpha: Some(50.0), ..Default::default() },
            ..Default::default()
        };
        let p = RobotParams::paper();
        let (u, f) = hold_state(Velocity::new(0.2, 0.0), Velocity::new(0.1, 1.5), &l, &p, 1e-3);
        assert!((u.v - 0.198).abs() < 1e-12 && (u.w - 0.0251852).abs() < 1e-7, "{u:?}");
        let wheels = u.to_wheels(p.half_track, p.wheel_radius);
        assert!(wheels.right.abs() <= 10.0 && wheels.left.abs() <= 10.0);
        assert!(
            f.contains(LimitFlags::WHEEL_SPEED)
                && f.contains(LimitFlags::ACCEL)
                && f.contains(LimitFlags::ALPHA)
        );
    }

    #[test]
    fn the_kinematic_plant_ramps_only_under_an_acceleration_limit() {
        let rest = Velocity::default();
        let p = RobotParams::paper();
        let (jump, f) = kinematic_velocity(rest, Velocity::new(1.0, 0.5), &Limits::default(), &p, 1e-3);
        assert_eq!((jump, f), (Velocity::new(1.0, 0.5), LimitFlags::default()));
        let (ramp, f) =
            kinematic_velocity(rest, Velocity::new(1.0, 0.0), &limits(None, None, Some(2.0)), &p, 1e-3);
        assert!((ramp.v - 2e-3).abs() < 1e-15 && f == LimitFlags::ACCEL);
    }
}
