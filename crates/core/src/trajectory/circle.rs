//! The paper's circle (eq. 27, corrected in docs/CONVENTIONS.md) and circles in general.

use super::Trajectory;
use crate::{wrap_angle, Pose, Real, TargetState};

/// A circle of radius `radius` (m) about `(center_x, center_y)` at constant speed `speed`
/// (m/s), starting at polar angle `start_angle` (rad), counter-clockwise unless `clockwise`.
///
/// [`Circle::paper`] is eq. 27 corrected (docs/CONVENTIONS.md): `v_d = 4 m/s`, `w_d = 1 rad/s`, radius
/// `v_d / w_d = 4 m`, start `(4, 0, pi/2)`, `theta_r = pi/2 + w_d t`.
///
/// ```
/// use waylay_core::trajectory::{Circle, Trajectory};
/// let s = Circle::<f64>::paper().sample(0.0);
/// assert_eq!((s.pose.x, s.pose.y, s.v, s.w), (4.0, 0.0, 4.0, 1.0));
/// assert!((s.pose.theta - core::f64::consts::FRAC_PI_2).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct Circle<T> {
    /// Centre x (m).
    pub center_x: T,
    /// Centre y (m).
    pub center_y: T,
    /// Radius (m), `> 0`.
    pub radius: T,
    /// Speed along the circle (m/s).
    pub speed: T,
    /// Polar angle of the start point about the centre (rad).
    pub start_angle: T,
    /// Clockwise instead of counter-clockwise.
    pub clockwise: bool,
}

impl<T: Real> Circle<T> {
    /// The paper's circle (eq. 27, corrected).
    pub fn paper() -> Self {
        Self {
            center_x: T::ZERO,
            center_y: T::ZERO,
            radius: T::lit(crate::paper::CIRCLE.radius()),
            speed: T::lit(crate::paper::CIRCLE.speed),
            start_angle: T::ZERO,
            clockwise: false,
        }
    }

    /// Turn rate `w_d = +-speed / radius` (rad/s).
    #[inline]
    pub fn turn_rate(&self) -> T {
        let w = self.speed / self.radius;
        if self.clockwise {
            -w
        } else {
            w
        }
    }
}

impl<T: Real> Trajectory<T> for Circle<T> {
    #[inline]
    fn sample(&self, t: T) -> TargetState<T> {
        let w = self.turn_rate();
        let phi = self.start_angle + w * t;
        let side = if self.clockwise { -T::FRAC_PI_2 } else { T::FRAC_PI_2 };
        let (s, c) = phi.sin_cos();
        TargetState {
            pose: Pose::new(
                self.center_x + self.radius * c,
                self.center_y + self.radius * s,
                wrap_angle(phi + side),
            ),
            v: self.speed,
            w,
            accel: T::ZERO,
        }
    }
}
