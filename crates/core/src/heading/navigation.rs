//! Proportional navigation, the classical homing law (Zarchan, "Tactical and Strategic Missile
//! Guidance"): the desired heading turns `N` times as fast as the line of sight.

use super::{smoothstep_blend, Bearing, DesiredHeading, HeadingInput, InterceptStatus};
use crate::{wrap_angle, Real};

/// The default navigation constant `N`.
const CONSTANT: f64 = 3.0;

/// The proportional-navigation heading: `theta_d' = N lambda'`, with `lambda = theta_TR` the line
/// of sight (eq. 12) and `N` the navigation constant, integrated from the robot's heading at the
/// first tick of a run (tick by tick, `theta_d += N wrap(lambda_k - lambda_k-1)`). It is stateful:
/// [`ProportionalNavigation::update`] advances it once per control tick, and
/// [`ProportionalNavigation::reset`] starts a new run. Against a target moving straight at
/// constant speed, `N > 2` drives the line of sight's rate to zero: the robot settles on a
/// constant-bearing collision course. Within `blend_radius` of the reference the heading blends
/// to `theta_r` and the integration restarts from the blended heading, since the line of sight
/// means nothing at the target. Its rate is `N lambda'`.
///
/// ```
/// use waylay_core::{HeadingInput, Pose, ProportionalNavigation, TargetState, Velocity};
/// let mut pn = ProportionalNavigation::<f64>::default();
/// let target = TargetState::new(Pose::new(10.0, 0.0, core::f64::consts::FRAC_PI_2), 1.0, 0.0);
/// let mut input = HeadingInput { robot: Pose::new(0.0, 0.0, 0.2), target, ..Default::default() };
/// assert_eq!(pn.update(&input, false).theta, 0.2); // the first tick: the robot's heading
/// input.target.pose.y = 0.1; // the line of sight turns by atan(0.01) ...
/// let d = pn.update(&input, false);
/// assert!((d.theta - (0.2 + 3.0 * 0.01_f64.atan())).abs() < 1e-12); // ... the heading by 3 times that
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProportionalNavigation<T> {
    /// The navigation constant `N` (3 by default; 3-5 in guidance practice).
    pub constant: T,
    /// Radius `eps` (m) of the blend to `theta_r` near the reference; `None` for none.
    pub blend_radius: Option<T>,
    theta: T,
    line_of_sight: T,
    started: bool,
}

impl<T: Real> Default for ProportionalNavigation<T> {
    /// `N = 3` and `theta_TVR`'s blend (0.05 m).
    fn default() -> Self {
        Self::new(T::lit(CONSTANT), super::InterceptHeading::<T>::default().blend_radius)
    }
}

impl<T> ProportionalNavigation<T> {
    /// The navigation constant's spec.
    pub const SPECS: &'static [crate::ParamSpec] = &[crate::spec::spec(
        "navigation_constant",
        "",
        Some(CONSTANT),
        crate::Accepted::Between(0.0, 20.0),
        [1.0, 8.0],
        "proportional navigation: N of theta_d' = N lambda', the desired heading's rate over the line of sight's",
    )];
}

impl<T: Real> ProportionalNavigation<T> {
    /// A law with navigation constant `constant` and a blend radius (m), not yet started.
    pub fn new(constant: T, blend_radius: Option<T>) -> Self {
        Self { constant, blend_radius, theta: T::ZERO, line_of_sight: T::ZERO, started: false }
    }

    /// Forgets the run: the next update starts from the robot's heading again.
    pub fn reset(&mut self) {
        self.started = false;
    }

    /// Advances the law by one control tick and returns the desired heading (with `N lambda'`
    /// when `with_rate`).
    pub fn update(&mut self, input: &HeadingInput<T>, with_rate: bool) -> DesiredHeading<T> {
        let b = Bearing::evaluate(&input.robot, input.robot_velocity, &input.target, with_rate);
        if self.started {
            self.theta = wrap_angle(self.theta + self.constant * wrap_angle(b.theta - self.line_of_sight));
        } else {
            self.theta = wrap_angle(input.robot.theta);
            self.started = true;
        }
        self.line_of_sight = b.theta;
        let out = self.output(input, &b);
        if out.blended {
            self.theta = out.theta;
        }
        out
    }

    /// The desired heading of the latest update, without advancing (the robot's heading before
    /// the first).
    pub fn evaluate(&self, input: &HeadingInput<T>, with_rate: bool) -> DesiredHeading<T> {
        let b = Bearing::evaluate(&input.robot, input.robot_velocity, &input.target, with_rate);
        let held = if self.started { *self } else { Self { theta: wrap_angle(input.robot.theta), ..*self } };
        held.output(input, &b)
    }

    fn output(&self, input: &HeadingInput<T>, b: &Bearing<T>) -> DesiredHeading<T> {
        let rate = b.theta_rate.map(|r| self.constant * r);
        let (theta, rate, blended) = match self.blend_radius {
            Some(eps) => smoothstep_blend(self.theta, rate, b, &input.target, eps),
            None => (self.theta, rate, false),
        };
        DesiredHeading { theta, rate, intercept: InterceptStatus::NotPredicted, blended }
    }
}
