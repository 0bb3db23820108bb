//! Straight lines and a stationary point.

use super::Trajectory;
use crate::{Pose, Real, TargetState};

/// A straight line from `(x0, y0)` (m) along `heading` (rad) at constant `speed` (m/s).
///
/// ```
/// use waylay_core::trajectory::{Line, Trajectory};
/// let l = Line { x0: 0.0_f64, y0: 1.0, heading: 0.0, speed: 2.0 };
/// assert_eq!(l.sample(1.5).pose.x, 3.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line<T> {
    /// Start x (m).
    pub x0: T,
    /// Start y (m).
    pub y0: T,
    /// Direction of motion (rad).
    pub heading: T,
    /// Speed (m/s).
    pub speed: T,
}

impl<T: Real> Trajectory<T> for Line<T> {
    #[inline]
    fn sample(&self, t: T) -> TargetState<T> {
        let d = self.speed * t;
        let (s, c) = self.heading.sin_cos();
        TargetState {
            pose: Pose::new(self.x0 + d * c, self.y0 + d * s, self.heading),
            v: self.speed,
            w: T::ZERO,
            accel: T::ZERO,
        }
    }
}

/// A reference robot standing still at `pose`: the regulation (parking) problem.
///
/// ```
/// use waylay_core::{Pose, trajectory::{Stationary, Trajectory}};
/// let s = Stationary { pose: Pose::new(1.0_f64, 2.0, 0.5) }.sample(3.0);
/// assert_eq!((s.pose.x, s.v, s.w), (1.0, 0.0, 0.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stationary<T> {
    /// The pose (m, m, rad).
    pub pose: Pose<T>,
}

impl<T: Real> Trajectory<T> for Stationary<T> {
    #[inline]
    fn sample(&self, _t: T) -> TargetState<T> {
        TargetState { pose: self.pose, v: T::ZERO, w: T::ZERO, accel: T::ZERO }
    }
}
