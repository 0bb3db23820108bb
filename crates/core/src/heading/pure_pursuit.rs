//! Pure pursuit (Coulter 1992; Nav2's Regulated Pure Pursuit follows it): head for the carrot, the
//! first point of the reference's own path ahead of it that lies at least `lookahead` from the
//! robot.

use super::{smoothstep_blend, Bearing, DesiredHeading, HeadingInput, InterceptStatus, TargetState};
use crate::trajectory::Trajectory;
use crate::Real;

/// Nav2's `lookahead_dist` (m).
const LOOKAHEAD: f64 = 0.6;
/// Nav2's `lookahead_time` (s).
const HORIZON: f64 = 1.5;

/// Most samples of the path one tick looks at; a longer horizon is sampled more coarsely.
pub const MAX_PREVIEW_SAMPLES: usize = 10_000;

/// The reference's future, for the headings that look ahead along its path: its trajectory,
/// the time now (s) and the control period (s) at which the future is sampled.
#[derive(Clone, Copy)]
pub struct Lookahead<'a, T> {
    /// The reference trajectory.
    pub path: &'a dyn Trajectory<T>,
    /// The time of this tick (s).
    pub now: T,
    /// The control period (s): the spacing of the samples.
    pub period: T,
}

impl<T: core::fmt::Debug> core::fmt::Debug for Lookahead<'_, T> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Lookahead")
            .field("now", &self.now)
            .field("period", &self.period)
            .finish_non_exhaustive()
    }
}

impl<T: Real> TargetState<T> {
    /// Where this target is `tau` seconds (s) from now if it keeps its speed and turn rate: on its
    /// circle of radius `v / w`, or straight on when `w = 0`. Exact for lines and circles.
    ///
    /// ```
    /// use waylay_core::{Pose, TargetState};
    /// // A quarter of the paper's circle (radius 4 m, 1 rad/s) from (4, 0) heading north.
    /// let t = TargetState::new(Pose::new(4.0_f64, 0.0, core::f64::consts::FRAC_PI_2), 4.0, 1.0);
    /// let q = t.extrapolate(core::f64::consts::FRAC_PI_2);
    /// assert!(q.pose.x.abs() < 1e-12 && (q.pose.y - 4.0).abs() < 1e-12);
    /// ```
    pub fn extrapolate(&self, tau: T) -> Self {
        let th = self.pose.theta;
        let (s0, c0) = th.sin_cos();
        let turn = self.w * tau;
        let (dx, dy) = if turn.abs() > T::lit(1e-9) {
            let (s1, c1) = (th + turn).sin_cos();
            (self.v / self.w * (s1 - s0), self.v / self.w * (c0 - c1))
        } else {
            (self.v * tau * c0, self.v * tau * s0)
        };
        let pose = crate::Pose::new(self.pose.x + dx, self.pose.y + dy, crate::wrap_angle(th + turn));
        Self { pose, ..*self }
    }
}

/// The pure-pursuit heading: `theta_d = atan2(y_c - y, x_c - x)` towards the carrot `(x_c, y_c)`,
/// the first of the reference's future positions (sampled every control period up to `horizon`
/// seconds ahead) at least `lookahead` metres from the robot, or the farthest one. Within
/// `blend_radius` of the reference the heading blends to `theta_r` (as `theta_TVR` does,
/// docs/CONVENTIONS.md, convention 4). Its rate is the line of sight's rate to the carrot, the
/// carrot moving along the path at the reference's speed there.
///
/// Without a [`Lookahead`] in the input (a firmware's tick) the future is the reference's
/// constant-curvature extrapolation ([`TargetState::extrapolate`]).
///
/// ```
/// use waylay_core::{HeadingInput, Pose, PurePursuit, TargetState};
/// // On a straight reference heading east at 1 m/s, 0.3 m behind it: the carrot is 0.6 m from
/// // the robot, on the line, so the heading is east.
/// let target = TargetState::new(Pose::new(0.3_f64, 0.0, 0.0), 1.0, 0.0);
/// let input = HeadingInput { target, ..Default::default() };
/// let pp = PurePursuit { blend_radius: None, ..PurePursuit::default() };
/// let (carrot, _) = pp.carrot(&input);
/// assert!((carrot.pose.x - 0.6).abs() < 1e-3 && pp.desired(&input).theta.abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PurePursuit<T> {
    /// The lookahead distance (m): Nav2's `lookahead_dist`, 0.6 m.
    pub lookahead: T,
    /// How far ahead along the path to look (s): Nav2's `lookahead_time`, 1.5 s.
    pub horizon: T,
    /// Radius `eps` (m) of the blend to `theta_r` near the reference; `None` for none.
    pub blend_radius: Option<T>,
}

impl<T: Real> Default for PurePursuit<T> {
    /// Nav2's lookahead (0.6 m) and lookahead time (1.5 s), and `theta_TVR`'s blend (0.05 m).
    fn default() -> Self {
        let blend = super::InterceptHeading::<T>::default().blend_radius;
        Self { lookahead: T::lit(LOOKAHEAD), horizon: T::lit(HORIZON), blend_radius: blend }
    }
}

impl<T> PurePursuit<T> {
    /// The parameters of pure pursuit.
    pub const SPECS: &'static [crate::ParamSpec] = &[
        crate::spec::spec(
            "lookahead",
            "m",
            Some(LOOKAHEAD),
            crate::Accepted::Magnitude,
            [0.05, 5.0],
            "pure pursuit: the carrot is the first point of the path at least this far from the robot (Nav2's lookahead_dist)",
        ),
        crate::spec::spec(
            "horizon",
            "s",
            Some(HORIZON),
            crate::Accepted::Between(0.0, 60.0),
            [0.1, 10.0],
            "pure pursuit: how far ahead along the reference's path the carrot is looked for (Nav2's lookahead_time)",
        ),
    ];
}

impl<T: Real> PurePursuit<T> {
    /// The desired heading and its rate.
    #[inline]
    pub fn desired(&self, input: &HeadingInput<T>) -> DesiredHeading<T> {
        self.evaluate(input, true)
    }

    /// The carrot (the reference's state there) and how far ahead along the path it is (s).
    pub fn carrot(&self, input: &HeadingInput<T>) -> (TargetState<T>, T) {
        let step = match input.lookahead {
            Some(l) if l.period > T::ZERO && l.period.is_finite() => l.period,
            _ => T::lit(1e-3),
        };
        let horizon = if self.horizon.is_finite() && self.horizon > T::ZERO { self.horizon } else { T::ZERO };
        let wanted = (horizon / step).to_f64();
        let samples = if wanted.is_finite() { (wanted as usize).min(MAX_PREVIEW_SAMPLES) } else { 0 };
        let step = if samples > 0 { step.max(horizon / T::lit(samples as f64)) } else { step };
        let at = |tau: T| match input.lookahead {
            Some(l) => l.path.sample(l.now + tau),
            None => input.target.extrapolate(tau),
        };
        let mut last = (input.target, T::ZERO);
        for k in 0..=samples {
            let tau = step * T::lit(k as f64);
            let s = if k == 0 { input.target } else { at(tau) };
            last = (s, tau);
            let d = (s.pose.x - input.robot.x).hypot(s.pose.y - input.robot.y);
            if !(d < self.lookahead) {
                break;
            }
        }
        last
    }

    /// The desired heading, with its rate when `with_rate`.
    #[inline]
    pub fn evaluate(&self, input: &HeadingInput<T>, with_rate: bool) -> DesiredHeading<T> {
        let (carrot, _) = self.carrot(input);
        let b = Bearing::evaluate(&input.robot, input.robot_velocity, &carrot, with_rate);
        let (theta, rate, blended) = match self.blend_radius {
            Some(eps) => {
                // The blend needs the bearing to the reference itself, not to the carrot.
                let near = Bearing::evaluate(&input.robot, input.robot_velocity, &input.target, with_rate);
                smoothstep_blend(b.theta, b.theta_rate, &near, &input.target, eps)
            }
            None => (crate::wrap_angle(b.theta), b.theta_rate, false),
        };
        DesiredHeading { theta, rate, intercept: InterceptStatus::NotPredicted, blended }
    }
}
