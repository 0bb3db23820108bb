//! Analytic reference trajectories (no_std). Each gives the reference robot's pose, `v_d`, `w_d`
//! and `v_d'`, consistent with each other: `theta_r` is the direction of motion, `w_d` its rate.
//!
//! The simulator adds trajectories that need allocation (velocity profiles and splines through
//! waypoints) behind the `std` feature.

mod analytic;
mod circle;
mod curves;
mod line;
mod standoff;

pub use analytic::AnalyticTrajectory;
pub use circle::Circle;
pub use curves::{FigureEight, Lemniscate, Sinusoid};
pub use line::{Line, Stationary};
pub use standoff::{beside, Standoff};

use crate::{Pose, Real, TargetState};

/// A reference trajectory: the reference robot's state at time `t` (s).
pub trait Trajectory<T: Real> {
    /// The reference robot at time `t` (s).
    fn sample(&self, t: T) -> TargetState<T>;
}

impl<T: Real, R: Trajectory<T> + ?Sized> Trajectory<T> for &R {
    fn sample(&self, t: T) -> TargetState<T> {
        (**self).sample(t)
    }
}

/// The state of a point moving along a plane curve, from its position `(x, y)` (m) and its
/// first and second time derivatives: `v = |r'|`, `theta = atan2(y', x')`,
/// `w = (x' y'' - y' x'') / v^2`, `v' = (x' x'' + y' y'') / v`. Where `v = 0` the heading is
/// `fallback_heading` and `w = v' = 0`; where `v^2` underflows to 0 (`v` below about 1e-154 m/s
/// in `f64`), `w = 0`: a turn rate is curvature times speed, and no path's curvature makes one
/// of such a speed count.
///
/// ```
/// use waylay_core::trajectory::from_derivatives;
/// // A unit circle at unit speed: v = 1, w = 1.
/// let s = from_derivatives(1.0_f64, 0.0, 0.0, 1.0, -1.0, 0.0, 0.0);
/// assert!((s.v - 1.0).abs() < 1e-15 && (s.w - 1.0).abs() < 1e-15);
/// // The same circle crawled along at 1e-200 m/s.
/// let s = from_derivatives(1.0_f64, 0.0, 0.0, 1e-200, -1e-200, 0.0, 0.0);
/// assert!(s.v == 1e-200 && s.w == 0.0 && s.pose.theta.is_finite());
/// ```
#[inline]
pub fn from_derivatives<T: Real>(
    x: T,
    y: T,
    dx: T,
    dy: T,
    ddx: T,
    ddy: T,
    fallback_heading: T,
) -> TargetState<T> {
    let v = dx.hypot(dy);
    if v > T::ZERO && v.is_finite() {
        TargetState {
            pose: Pose::new(x, y, dy.atan2(dx)),
            v,
            w: if v * v > T::ZERO { (dx * ddy - dy * ddx) / (v * v) } else { T::ZERO },
            accel: (dx * ddx + dy * ddy) / v,
        }
    } else {
        TargetState { pose: Pose::new(x, y, fallback_heading), v: T::ZERO, w: T::ZERO, accel: T::ZERO }
    }
}
