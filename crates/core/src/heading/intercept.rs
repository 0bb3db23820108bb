//! The interception heading `theta_TVR` (eqs. 14-16): head for the virtual reference robot, the
//! point where the reference robot will be when a robot driving straight at its speed meets it.

use super::{smoothstep_blend, Bearing, DesiredHeading, HeadingInput, TargetState};
use crate::{wrap_angle, Real};

/// A predicted interception (Figs. 2c and 3).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Interception<T> {
    /// Predicted interception time `Delta t` (s) from now, `>= 0`.
    pub time: T,
    /// x of the predicted interception point, the virtual reference robot (m).
    pub x: T,
    /// y of the predicted interception point (m).
    pub y: T,
    /// The lead angle `theta_p` (rad, eq. 15), relative to the line of sight.
    pub theta_p: T,
    /// Whether the solution is asin's other branch `pi - theta_p` (docs/CONVENTIONS.md, errata to eq. 15).
    pub second_branch: bool,
}

/// What the interception geometry found.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum InterceptStatus<T> {
    /// The strategy makes no prediction (`theta_r`, `theta_TR`).
    #[default]
    NotPredicted,
    /// An interception exists.
    Predicted(Interception<T>),
    /// The lead angle exists but the target is at least as fast along the bearing, so neither
    /// branch closes the distance: `v_i cos theta_p <= v_d cos(theta_r - theta_TR)` for both.
    /// The heading is then the constant-bearing course `theta_TR + theta_p` of eq. 15 (which
    /// keeps the line of sight from turning), and `theta_p` is given here.
    Outrun {
        /// The lead angle of eq. 15's principal branch (rad).
        theta_p: T,
    },
    /// The asin argument of eq. 15 leaves [-1, 1]: the target's speed across the line of sight
    /// exceeds the interceptor's speed. The heading falls back to the line of sight.
    Unreachable,
}

impl<T: Real> InterceptStatus<T> {
    /// The interception, if one was predicted.
    pub fn interception(&self) -> Option<&Interception<T>> {
        match self {
            Self::Predicted(i) => Some(i),
            _ => None,
        }
    }
}

/// Solves the interception geometry of eqs. 14-15 and Fig. 3 for an interceptor at
/// `(x, y)` (m) moving straight at `v_i` (m/s, `> 0`) and a target moving straight at its
/// current speed and heading. Of asin's two branches, `theta_p` and `pi - theta_p`, the one with
/// the smallest positive `Delta t = d_2 / (v_i cos theta_p - v_d cos(theta_r - theta_TR))` wins.
///
/// ```
/// use waylay_core::{solve_interception, InterceptStatus, Pose, TargetState};
/// // Target 10 m east moving north at 3 m/s; interceptor at 5 m/s: a 3-4-5 triangle, 2.5 s.
/// let t = TargetState::new(Pose::new(10.0_f64, 0.0, core::f64::consts::FRAC_PI_2), 3.0, 0.0);
/// let InterceptStatus::Predicted(i) = solve_interception(0.0, 0.0, 5.0, &t) else { panic!() };
/// assert!((i.time - 2.5).abs() < 1e-12 && (i.y - 7.5).abs() < 1e-12);
/// ```
pub fn solve_interception<T: Real>(x: T, y: T, v_i: T, target: &TargetState<T>) -> InterceptStatus<T> {
    let dx = target.pose.x - x;
    let dy = target.pose.y - y;
    solve_on_bearing(dx, dy, dx.hypot(dy), dy.atan2(dx), v_i, target)
}

/// The geometry on a known bearing: offset `(dx, dy)` (m), distance `d2` (m), line of sight
/// `theta_tr` (rad).
// Always inlined into the heading: its call and `smoothstep_blend`'s cost a paper run 0.59 M
// instructions (callgrind on `one_run`). Not in the playground's modules, built for size, whose
// budget the copies would exceed.
#[cfg_attr(not(target_arch = "wasm32"), inline(always))]
#[cfg_attr(target_arch = "wasm32", inline)]
fn solve_on_bearing<T: Real>(
    dx: T,
    dy: T,
    d2: T,
    theta_tr: T,
    v_i: T,
    target: &TargetState<T>,
) -> InterceptStatus<T> {
    if !(d2 > T::ZERO) {
        return InterceptStatus::Predicted(Interception {
            time: T::ZERO,
            x: target.pose.x,
            y: target.pose.y,
            theta_p: T::ZERO,
            second_branch: false,
        });
    }
    if !(v_i > T::ZERO) {
        return InterceptStatus::Unreachable;
    }
    let beta = wrap_angle(target.pose.theta - theta_tr);
    let (sin_b, cos_b) = beta.sin_cos();
    let arg = target.v / v_i * sin_b;
    if !(arg.abs() <= T::ONE) {
        return InterceptStatus::Unreachable;
    }
    let theta_p = arg.asin();
    let along = v_i * theta_p.cos();
    let target_along = target.v * cos_b;
    // Closing speeds of the two branches: cos(pi - theta_p) = -cos(theta_p).
    let close_first = along - target_along;
    let close_second = -along - target_along;
    let (closing, lead, second_branch) = if close_first > T::ZERO {
        (close_first, theta_p, false)
    } else if close_second > T::ZERO {
        (close_second, wrap_angle(T::PI - theta_p), true)
    } else {
        return InterceptStatus::Outrun { theta_p };
    };
    let time = d2 / closing;
    if !time.is_finite() {
        return InterceptStatus::Outrun { theta_p };
    }
    // The target's direction theta_r = theta_TR + beta, from the bearing's unit vector
    // (cos theta_TR, sin theta_TR) and beta's sine and cosine (no further trigonometry).
    let (c_tr, s_tr) = (dx / d2, dy / d2);
    let (tvx, tvy) = (target.v * (c_tr * cos_b - s_tr * sin_b), target.v * (s_tr * cos_b + c_tr * sin_b));
    InterceptStatus::Predicted(Interception {
        time,
        x: target.pose.x + tvx * time,
        y: target.pose.y + tvy * time,
        theta_p: lead,
        second_branch,
    })
}

/// The interception heading `theta_d = theta_TVR = theta_TR + theta_p` (eqs. 14-16).
///
/// The interceptor's speed in eq. 15 is `nominal_speed` when given, else
/// `max(abs(v), min_speed)` (docs/CONVENTIONS.md, convention 3). Within `blend_radius` of the target the
/// heading blends to `theta_r` (convention 4). When no interception exists it falls back:
/// to the line of sight if the asin argument leaves [-1, 1], to the constant-bearing course of
/// eq. 15 if the target is faster along the bearing ([`InterceptStatus`]).
///
/// The rate holds the interceptor's speed fixed over the tick (its derivative is unknown to the
/// heading) and uses the target's `v_d'` and `w_d`.
///
/// ```
/// use waylay_core::{HeadingInput, InterceptHeading, Pose, TargetState, Velocity};
/// let h = InterceptHeading::<f64>::default();
/// let input = HeadingInput {
///     robot: Pose::new(0.0, 0.0, 0.0),
///     robot_velocity: Velocity::new(5.0, 0.0),
///     target: TargetState::new(Pose::new(10.0, 0.0, core::f64::consts::FRAC_PI_2), 3.0, 0.0),
///     lookahead: None,
/// };
/// let d = h.desired(&input);
/// assert!((d.theta - (0.6_f64).asin()).abs() < 1e-12);
/// assert!((d.intercept.interception().unwrap().time - 2.5).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InterceptHeading<T> {
    /// Lower bound `v_min` of the interceptor speed used in eq. 15 (m/s).
    pub min_speed: T,
    /// A fixed interceptor speed for eq. 15 (m/s) instead of the measured one.
    pub nominal_speed: Option<T>,
    /// Radius `eps` of the close-range blend to `theta_r` (m); `None` for none.
    pub blend_radius: Option<T>,
    /// What the heading does when eq. 15's asin argument leaves [-1, 1] (no interception).
    pub fallback: Fallback,
}

/// The interception heading's course when eq. 15 has no solution (`|v_d sin(beta) / v_i| > 1`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Fallback {
    /// The line of sight `theta_TR` (the default): `theta_d` jumps by up to pi/2 as the argument
    /// crosses 1.
    #[default]
    LineOfSight,
    /// The argument clipped to +-1, `theta_p = +-pi/2`: the largest lead the robot can take,
    /// continuous where the argument crosses 1.
    Clip,
}

impl Fallback {
    /// Both, by name.
    pub const NAMES: [&'static str; 2] = ["line_of_sight", "clip"];
}

impl<T: Real> Default for InterceptHeading<T> {
    /// `v_min = 0.1 m/s`, measured speed, `eps = 0.05 m` (docs/CONVENTIONS.md, conventions 3-4), the
    /// line of sight when no interception exists.
    fn default() -> Self {
        Self {
            min_speed: T::lit(MIN_SPEED),
            nominal_speed: None,
            blend_radius: Some(T::lit(BLEND_RADIUS)),
            fallback: Fallback::LineOfSight,
        }
    }
}

/// `v_min` of eq. 15 (m/s), docs/CONVENTIONS.md, convention 3.
const MIN_SPEED: f64 = 0.1;
/// `eps` of the close-range blend (m), docs/CONVENTIONS.md, convention 4.
const BLEND_RADIUS: f64 = 0.05;

impl<T> InterceptHeading<T> {
    /// The parameters of eq. 15 and of the close-range blend (docs/CONVENTIONS.md, conventions 3-4).
    pub const SPECS: &'static [crate::ParamSpec] = &[
        crate::spec::spec(
            "min_speed",
            "m/s",
            Some(MIN_SPEED),
            crate::Accepted::Magnitude,
            [0.01, 2.0],
            "v_min: eq. 15 divides by max(|v|, v_min), the robot's measured speed floored",
        ),
        crate::spec::spec(
            "nominal_speed",
            "m/s",
            None,
            crate::Accepted::Magnitude,
            [0.1, 20.0],
            "a fixed interceptor speed for eq. 15 instead of the measured one",
        ),
        crate::spec::spec(
            "blend_radius",
            "m",
            Some(BLEND_RADIUS),
            crate::Accepted::MagnitudeOrZero,
            [0.0, 1.0],
            "radius eps of the blend to theta_r as the target is reached; 0 for none",
        ),
    ];
}

impl<T: Real> InterceptHeading<T> {
    /// The interceptor speed that enters eq. 15 (m/s).
    #[inline]
    pub fn interceptor_speed(&self, measured: T) -> T {
        match self.nominal_speed {
            Some(v) => v,
            None => measured.abs().max(self.min_speed),
        }
    }

    /// The desired heading for this tick, with its rate.
    #[inline]
    pub fn desired(&self, input: &HeadingInput<T>) -> DesiredHeading<T> {
        self.evaluate(input, true)
    }

    /// The desired heading, with its rate when `with_rate`.
    // Always inlined into the step (but for the playground's size-built modules), for the
    // reason `solve_on_bearing` is.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    pub fn evaluate(&self, input: &HeadingInput<T>, with_rate: bool) -> DesiredHeading<T> {
        let target = &input.target;
        let b = Bearing::evaluate(&input.robot, input.robot_velocity, target, with_rate);
        let v_i = self.interceptor_speed(input.robot_velocity.v);
        let status = solve_on_bearing(b.dx, b.dy, b.distance, b.theta, v_i, target);
        let lead = |second: bool| b.theta_rate.map(|r| r + lead_rate(&b, r, v_i, target, second));
        let (raw, raw_rate) = match status {
            InterceptStatus::Predicted(i) => (b.theta + i.theta_p, lead(i.second_branch)),
            InterceptStatus::Outrun { theta_p } => (b.theta + theta_p, lead(false)),
            InterceptStatus::Unreachable if self.fallback == Fallback::Clip => {
                // The argument clipped to +-1: the lead +-pi/2 on the side the target moves to.
                let side = target.v * (target.pose.theta - b.theta).sin();
                (b.theta + T::FRAC_PI_2 * side.sign_or_one(), b.theta_rate)
            }
            _ => (b.theta, b.theta_rate),
        };
        let (theta, rate, blended) = match self.blend_radius {
            Some(eps) => smoothstep_blend(raw, raw_rate, &b, target, eps),
            None => (wrap_angle(raw), raw_rate, false),
        };
        DesiredHeading { theta, rate, intercept: status, blended }
    }
}

/// `d theta_p / dt` from eq. 15 with `v_i` held: `theta_p = asin(a)`, `a = v_d sin(beta) / v_i`,
/// `beta = theta_r - theta_TR`; the other branch has the opposite rate.
#[inline]
fn lead_rate<T: Real>(
    b: &Bearing<T>,
    los_rate: T,
    v_i: T,
    target: &TargetState<T>,
    second_branch: bool,
) -> T {
    let beta = target.pose.theta - b.theta;
    let (sin_b, cos_b) = beta.sin_cos();
    let arg = target.v / v_i * sin_b;
    let darg = (target.accel * sin_b + target.v * cos_b * (target.w - los_rate)) / v_i;
    // Near |a| = 1 the derivative of asin is unbounded; floor its denominator.
    let root = (T::ONE - arg.sq()).max(T::ZERO).sqrt().max(T::lit(1e-3));
    let rate = darg / root;
    if second_branch {
        -rate
    } else {
        rate
    }
}
