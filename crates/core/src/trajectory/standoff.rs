//! A stand-off from the reference: the point a follower should hold, behind the target along
//! its path and beside it, so that "follow that robot" ends beside it rather than in it.

use super::Trajectory;
use crate::{Pose, Real, TargetState};

/// The reference `path` seen from a stand-off: `delay` (s) behind it along its path (for a path
/// of constant speed `v`, a distance `v delay` behind) and `lateral` (m) to its left (negative:
/// right), rigidly attached to it. The point at lateral offset `l` of a robot at pose
/// `(x, y, theta)` with speeds `(v, w)` is `(x - l sin theta, y + l cos theta)`, moving along the
/// same heading at `v - w l` with the same `w` (and `v' - w' l`, with `w'` taken as 0).
///
/// ```
/// use waylay_core::trajectory::{Circle, Standoff, Trajectory};
/// // 1 m inside the paper's circle (radius 4 m, 4 m/s, 1 rad/s): a 3 m circle at 3 m/s.
/// let s = Standoff { path: Circle::<f64>::paper(), delay: 0.0, lateral: 1.0 }.sample(0.0);
/// assert!((s.pose.x - 3.0).abs() < 1e-12 && (s.v - 3.0).abs() < 1e-12 && (s.w - 1.0).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Standoff<R, T> {
    /// The target's path.
    pub path: R,
    /// How far behind along the path (s).
    pub delay: T,
    /// Offset to the target's left (m; negative: right).
    pub lateral: T,
}

impl<T: Real, R: Trajectory<T>> Trajectory<T> for Standoff<R, T> {
    #[inline]
    fn sample(&self, t: T) -> TargetState<T> {
        beside(self.path.sample(t - self.delay), self.lateral)
    }
}

/// The point `lateral` (m) to the left of the target `s` (negative: right), rigidly attached to
/// it: `(x - l sin theta, y + l cos theta)` on the same heading, at `v - w l` with the same `w`.
/// A follower that senses the target live holds this point of what it senses.
#[inline]
pub fn beside<T: Real>(s: TargetState<T>, lateral: T) -> TargetState<T> {
    if lateral == T::ZERO {
        return s;
    }
    let (sin, cos) = s.pose.theta.sin_cos();
    let l = lateral;
    TargetState {
        pose: Pose::new(s.pose.x - l * sin, s.pose.y + l * cos, s.pose.theta),
        v: s.v - s.w * l,
        ..s
    }
}
