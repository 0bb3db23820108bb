//! The line of sight `theta_TR` (eq. 12) and the close-range blend of docs/CONVENTIONS.md, convention 4.

use super::{Bearing, DesiredHeading, HeadingInput, InterceptStatus};
use crate::{wrap_angle, Real};

/// The line-of-sight heading `theta_d = theta_TR = atan2(y_d - y, x_d - x)` (eq. 12).
///
/// The paper has no close-range blend for it; `blend_radius` turns one on (off by default).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LineOfSight<T> {
    /// Radius `eps` (m) within which the heading blends to `theta_r`; `None` for none.
    pub blend_radius: Option<T>,
}

impl<T> LineOfSight<T> {
    /// The line of sight's one parameter: the close-range blend, off by default as in the paper
    /// (docs/CONVENTIONS.md, convention 4).
    pub const SPECS: &'static [crate::ParamSpec] = &[crate::spec::spec(
        "blend_radius",
        "m",
        None,
        crate::Accepted::MagnitudeOrZero,
        [0.0, 1.0],
        "radius eps of the blend to theta_r as the target is reached; none unless given",
    )];
}

impl<T: Real> LineOfSight<T> {
    /// The desired heading; its rate is `d theta_TR / dt` from both robots' velocities.
    #[inline]
    pub fn desired(&self, input: &HeadingInput<T>) -> DesiredHeading<T> {
        self.evaluate(input, true)
    }

    /// The desired heading, with its rate when `with_rate`.
    #[inline]
    pub fn evaluate(&self, input: &HeadingInput<T>, with_rate: bool) -> DesiredHeading<T> {
        let b = Bearing::evaluate(&input.robot, input.robot_velocity, &input.target, with_rate);
        let (theta, rate, blended) = match self.blend_radius {
            Some(eps) => smoothstep_blend(b.theta, b.theta_rate, &b, &input.target, eps),
            None => (b.theta, b.theta_rate, false),
        };
        DesiredHeading { theta, rate, intercept: InterceptStatus::NotPredicted, blended }
    }
}

/// The close-range blend of docs/CONVENTIONS.md, convention 4: within `d_2 < eps` (m),
/// `theta_d = theta_r + s(d_2 / eps) wrap(theta_raw - theta_r)` with `s(a) = a^2 (3 - 2a)`,
/// continuous with its slope at `d_2 = eps` and equal to `theta_r` at `d_2 = 0`.
///
/// Returns the blended heading (rad, wrapped), its rate (rad/s; `None` unless both `raw_rate`
/// and the bearing's rates are given) and whether the blend was active. A non-positive or
/// non-finite `eps` disables the blend.
///
/// ```
/// use waylay_core::{smoothstep_blend, Bearing, Pose, TargetState, Velocity};
/// let target = TargetState::new(Pose::new(0.0_f64, 0.0, 0.3), 1.0, 0.0);
/// let b = Bearing::new(&Pose::new(0.0, 0.0, 0.0), Velocity::default(), &target);
/// let (theta, rate, blended) = smoothstep_blend(1.0, Some(0.0), &b, &target, 0.05);
/// assert_eq!(rate, Some(1.0 * 0.0)); // w_d = 0 at the centre
/// assert!(blended && (theta - 0.3).abs() < 1e-15); // at d_2 = 0 the heading is theta_r
/// ```
// Always inlined (but for the playground's size-built modules): most calls take the early
// return, cheaper than a call.
#[cfg_attr(not(target_arch = "wasm32"), inline(always))]
#[cfg_attr(target_arch = "wasm32", inline)]
pub fn smoothstep_blend<T: Real>(
    raw_theta: T,
    raw_rate: Option<T>,
    bearing: &Bearing<T>,
    target: &super::TargetState<T>,
    eps: T,
) -> (T, Option<T>, bool) {
    // Farther than the radius first: that answers most calls.
    if !(bearing.distance < eps) || !(eps > T::ZERO) || !eps.is_finite() {
        return (wrap_angle(raw_theta), raw_rate, false);
    }
    let a = bearing.distance / eps;
    let s = a.sq() * (T::lit(3.0) - T::TWO * a);
    let gap = wrap_angle(raw_theta - target.pose.theta);
    let theta = wrap_angle(target.pose.theta + s * gap);
    let rate = match (raw_rate, bearing.distance_rate) {
        (Some(raw_rate), Some(d_rate)) => {
            let ds = T::lit(6.0) * a * (T::ONE - a);
            Some(target.w + ds * (d_rate / eps) * gap + s * (raw_rate - target.w))
        }
        _ => None,
    };
    (theta, rate, true)
}
