//! The reference robot's state and the bearing from the robot to it.

use crate::{Pose, Real, Velocity};

/// The reference (target) robot: pose `(x_d, y_d, theta_r)`, speed `v_d` (m/s), turn rate `w_d`
/// (rad/s) and, for the rate of the interception heading, its acceleration `v_d'` (m/s^2).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct TargetState<T> {
    /// Pose (m, m, rad).
    pub pose: Pose<T>,
    /// Speed along its heading `v_d` (m/s).
    pub v: T,
    /// Turn rate `w_d` (rad/s).
    pub w: T,
    /// Rate of change of `v_d` (m/s^2).
    pub accel: T,
}

impl<T: Real> TargetState<T> {
    /// A target with pose `pose`, speed `v` (m/s), turn rate `w` (rad/s) and no acceleration.
    ///
    /// ```
    /// use waylay_core::{Pose, TargetState};
    /// let t = TargetState::new(Pose::new(4.0_f64, 0.0, 1.5707963), 4.0, 1.0);
    /// assert_eq!(t.accel, 0.0);
    /// ```
    pub const fn new(pose: Pose<T>, v: T, w: T) -> Self {
        Self { pose, v, w, accel: T::ZERO }
    }

    /// World-frame velocity `(x_d', y_d')` (m/s).
    #[inline]
    pub fn world_velocity(&self) -> (T, T) {
        let (s, c) = self.pose.theta.sin_cos();
        (self.v * c, self.v * s)
    }
}

/// The bearing from the robot to the target and its rates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Bearing<T> {
    /// `x_d - x` (m).
    pub dx: T,
    /// `y_d - y` (m).
    pub dy: T,
    /// Distance `d_2` (m).
    pub distance: T,
    /// Line of sight `theta_TR = atan2(y_d - y, x_d - x)` (rad, eq. 12); 0 when `d_2 = 0`.
    pub theta: T,
    /// `d theta_TR / dt` (rad/s); 0 when `d_2 = 0`; `None` from [`Bearing::position_only`].
    pub theta_rate: Option<T>,
    /// `d d_2 / dt` (m/s); 0 when `d_2 = 0`; `None` from [`Bearing::position_only`].
    pub distance_rate: Option<T>,
}

impl<T: Real> Bearing<T> {
    /// The bearing from a robot at `robot` moving with `u` to `target`.
    ///
    /// ```
    /// use waylay_core::{Bearing, Pose, TargetState, Velocity};
    /// let t = TargetState::new(Pose::new(1.0_f64, 0.0, core::f64::consts::FRAC_PI_2), 2.0, 0.0);
    /// let b = Bearing::new(&Pose::new(0.0, 0.0, 0.0), Velocity::new(0.0, 0.0), &t);
    /// // Target 1 m away moving sideways at 2 m/s: the line of sight turns at 2 rad/s.
    /// assert!((b.theta_rate.unwrap() - 2.0).abs() < 1e-12 && b.distance_rate.unwrap().abs() < 1e-12);
    /// ```
    #[inline]
    pub fn new(robot: &Pose<T>, u: Velocity<T>, target: &TargetState<T>) -> Self {
        let Self { dx, dy, distance, theta, .. } = Self::position_only(robot, target);
        let (tvx, tvy) = target.world_velocity();
        let (s, c) = robot.theta.sin_cos();
        let ddx = tvx - u.v * c;
        let ddy = tvy - u.v * s;
        let d_sq = distance.sq();
        let (theta_rate, distance_rate) = if d_sq > T::ZERO && d_sq.is_finite() {
            ((dx * ddy - dy * ddx) / d_sq, (dx * ddx + dy * ddy) / distance)
        } else {
            (T::ZERO, T::ZERO)
        };
        Self { dx, dy, distance, theta, theta_rate: Some(theta_rate), distance_rate: Some(distance_rate) }
    }

    /// The bearing without its rates.
    #[inline]
    pub fn position_only(robot: &Pose<T>, target: &TargetState<T>) -> Self {
        let dx = target.pose.x - robot.x;
        let dy = target.pose.y - robot.y;
        Self { dx, dy, distance: dx.hypot(dy), theta: dy.atan2(dx), theta_rate: None, distance_rate: None }
    }

    /// The bearing, with its rates when `with_rate`.
    #[inline]
    pub fn evaluate(robot: &Pose<T>, u: Velocity<T>, target: &TargetState<T>, with_rate: bool) -> Self {
        if with_rate {
            Self::new(robot, u, target)
        } else {
            Self::position_only(robot, target)
        }
    }
}
