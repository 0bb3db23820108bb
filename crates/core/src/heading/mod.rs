//! Desired-heading strategies (the paper's Fig. 4 separation: the error block chooses `theta_d`,
//! the control law does not care how).
//!
//! - [`HeadingStrategy::Reference`]: the reference robot's own orientation `theta_r` (eq. 9).
//! - [`HeadingStrategy::LineOfSight`]: the line of sight `theta_TR` (eq. 12).
//! - [`HeadingStrategy::Intercept`]: the interception heading `theta_TVR` (eqs. 14-16).
//!
//! Beside them, the classical anchors the paper does not compare with:
//!
//! - [`HeadingStrategy::PurePursuit`]: towards a carrot on the reference's own path ahead.
//! - [`HeadingStrategy::ProportionalNavigation`]: `theta_d' = N lambda'`, stateful.
//!
//! Each strategy also gives the rate of its desired heading (rad/s), so that a controller can be
//! fed that rate instead of the reference's `w_d` ([`RateSource`]).

mod geometry;
mod intercept;
mod line_of_sight;
mod navigation;
mod pure_pursuit;

pub use geometry::{Bearing, TargetState};
pub use intercept::{solve_interception, Fallback, InterceptHeading, InterceptStatus, Interception};
pub use line_of_sight::{smoothstep_blend, LineOfSight};
pub use navigation::ProportionalNavigation;
pub use pure_pursuit::{Lookahead, PurePursuit, MAX_PREVIEW_SAMPLES};

use crate::{Pose, Real, Velocity};

/// Which angular rate the kinematic controller is fed as `w_d`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RateSource {
    /// The reference robot's `w_d`, as the paper does (exact only for `theta_d = theta_r`).
    #[default]
    Reference,
    /// The rate of the desired heading itself, so that eq. 7 holds for every strategy.
    Heading,
}

/// What a heading strategy sees at one control tick.
#[derive(Clone, Copy, Debug, Default)]
pub struct HeadingInput<'a, T> {
    /// The robot's (measured) pose.
    pub robot: Pose<T>,
    /// The robot's (measured) body velocity; `v` enters eq. 15.
    pub robot_velocity: Velocity<T>,
    /// The reference robot.
    pub target: TargetState<T>,
    /// The reference's future, for pure pursuit; `None`: its constant-curvature extrapolation.
    pub lookahead: Option<Lookahead<'a, T>>,
}

/// The desired heading `theta_d` and what came with it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DesiredHeading<T> {
    /// Desired heading `theta_d` (rad), in [-pi, pi].
    pub theta: T,
    /// Its time derivative (rad/s), analytic (see each strategy for what it holds fixed);
    /// `None` when not asked for ([`HeadingStrategy::desired_without_rate`]).
    pub rate: Option<T>,
    /// The interception prediction (only the interception heading makes one).
    pub intercept: InterceptStatus<T>,
    /// Whether the close-range blend towards `theta_r` was active (docs/CONVENTIONS.md, convention 4).
    pub blended: bool,
}

/// The kinds of desired heading, without their parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum HeadingKind {
    /// `theta_r` (eq. 9).
    Reference,
    /// `theta_TR` (eq. 12).
    LineOfSight,
    /// `theta_TVR` (eqs. 14-16).
    Intercept,
    /// Pure pursuit of a carrot on the reference's path.
    PurePursuit,
    /// Proportional navigation.
    ProportionalNavigation,
}

impl HeadingKind {
    /// Every kind: the paper's three, then the classical anchors.
    pub const ALL: [HeadingKind; 5] = [
        Self::Reference,
        Self::LineOfSight,
        Self::Intercept,
        Self::PurePursuit,
        Self::ProportionalNavigation,
    ];
    /// The paper's three, in its order (its tables and the reproduction).
    pub const PAPER: [HeadingKind; 3] = [Self::Reference, Self::LineOfSight, Self::Intercept];
    /// Their names, in the order of [`HeadingKind::ALL`].
    // Evaluated at compile time: an index out of range fails the build, it cannot panic.
    #[allow(clippy::indexing_slicing)]
    pub const NAMES: [&'static str; 5] = [
        Self::ALL[0].name(),
        Self::ALL[1].name(),
        Self::ALL[2].name(),
        Self::ALL[3].name(),
        Self::ALL[4].name(),
    ];

    /// The name in scenario files: `reference`, `line_of_sight`, `intercept`, `pure_pursuit` or
    /// `proportional_navigation`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Reference => "reference",
            Self::LineOfSight => "line_of_sight",
            Self::Intercept => "intercept",
            Self::PurePursuit => "pure_pursuit",
            Self::ProportionalNavigation => "proportional_navigation",
        }
    }

    /// The paper's symbol: `theta_r`, `theta_TR` or `theta_TVR`; `theta_PP` and `theta_PN` for
    /// the anchors.
    pub const fn symbol(self) -> &'static str {
        match self {
            Self::Reference => "theta_r",
            Self::LineOfSight => "theta_TR",
            Self::Intercept => "theta_TVR",
            Self::PurePursuit => "theta_PP",
            Self::ProportionalNavigation => "theta_PN",
        }
    }

    /// The specs of the strategy's numeric parameters (`[heading]` keys).
    pub fn specs(self) -> &'static [crate::ParamSpec] {
        match self {
            Self::Reference => &[],
            Self::LineOfSight => LineOfSight::<f64>::SPECS,
            Self::Intercept => InterceptHeading::<f64>::SPECS,
            Self::PurePursuit => PurePursuit::<f64>::SPECS,
            Self::ProportionalNavigation => ProportionalNavigation::<f64>::SPECS,
        }
    }

    /// What the strategy steers towards, in two sentences (the playground shows them).
    pub const fn describe(self) -> &'static str {
        match self {
            Self::Reference => {
                "theta_r (eq. 9): the reference robot's own heading. The robot copies the \
                 target's direction of travel and closes the distance only through the controller."
            }
            Self::LineOfSight => {
                "theta_TR (eq. 12): the line of sight from the robot to the target, direct \
                 pursuit. It always points at where the target is now, so the robot trails it."
            }
            Self::Intercept => {
                "theta_TVR (eqs. 14-16): the line of sight to the predicted interception point, \
                 where robot and target meet at the robot's speed. The robot heads ahead of the \
                 target instead of chasing it, then blends into theta_r close to it."
            }
            Self::PurePursuit => {
                "theta_PP: pure pursuit of a carrot on the target's future path, the first point \
                 at least the lookahead away. The classical path follower (Nav2's regulated pure \
                 pursuit)."
            }
            Self::ProportionalNavigation => {
                "theta_PN: proportional navigation, the missile-guidance law: the heading turns N \
                 times as fast as the line of sight. On a collision course the line of sight \
                 stops turning."
            }
        }
    }

    /// The kind named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// A desired-heading strategy: one type, so that any strategy composes with any controller.
///
/// ```
/// use waylay_core::{HeadingInput, HeadingStrategy, Pose, TargetState};
/// let input = HeadingInput {
///     robot: Pose::new(6.0_f64, 2.0, core::f64::consts::PI),
///     target: TargetState::new(Pose::new(4.0, 0.0, core::f64::consts::FRAC_PI_2), 4.0, 1.0),
///     ..Default::default()
/// };
/// let los = HeadingStrategy::line_of_sight().desired(&input);
/// // atan2(-2, -2) = -3 pi / 4.
/// assert!((los.theta + 0.75 * core::f64::consts::PI).abs() < 1e-12);
/// let r = HeadingStrategy::Reference.desired(&input);
/// assert_eq!(r.theta, core::f64::consts::FRAC_PI_2);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HeadingStrategy<T> {
    /// `theta_d = theta_r` (eq. 9); rate `w_d`.
    Reference,
    /// `theta_d = theta_TR` (eq. 12).
    LineOfSight(LineOfSight<T>),
    /// `theta_d = theta_TVR` (eqs. 14-16).
    Intercept(InterceptHeading<T>),
    /// Towards the pure-pursuit carrot.
    PurePursuit(PurePursuit<T>),
    /// Proportional navigation (stateful: advanced by [`HeadingStrategy::update`]).
    ProportionalNavigation(ProportionalNavigation<T>),
}

impl<T: Real> HeadingStrategy<T> {
    /// The line of sight with its defaults (no close-range blend, as the paper).
    pub fn line_of_sight() -> Self {
        Self::LineOfSight(LineOfSight::default())
    }

    /// The interception heading with its defaults (docs/CONVENTIONS.md, conventions 3-4).
    pub fn intercept() -> Self {
        Self::Intercept(InterceptHeading::default())
    }

    /// The desired heading for this tick and its rate. Never NaN for finite input.
    #[inline]
    pub fn desired(&self, input: &HeadingInput<T>) -> DesiredHeading<T> {
        self.evaluate(input, true)
    }

    /// The desired heading without its rate (`rate = None`), which saves the trigonometry the
    /// rate needs when the controller is fed the reference's `w_d`.
    #[inline]
    pub fn desired_without_rate(&self, input: &HeadingInput<T>) -> DesiredHeading<T> {
        self.evaluate(input, false)
    }

    /// The desired heading, with its rate when `with_rate`, without advancing a stateful
    /// strategy (proportional navigation gives the heading of its latest update).
    #[inline]
    pub fn evaluate(&self, input: &HeadingInput<T>, with_rate: bool) -> DesiredHeading<T> {
        match self {
            Self::Reference => DesiredHeading {
                theta: crate::wrap_angle(input.target.pose.theta),
                rate: Some(input.target.w),
                intercept: InterceptStatus::NotPredicted,
                blended: false,
            },
            Self::LineOfSight(los) => los.evaluate(input, with_rate),
            Self::Intercept(i) => i.evaluate(input, with_rate),
            Self::PurePursuit(p) => p.evaluate(input, with_rate),
            Self::ProportionalNavigation(n) => n.evaluate(input, with_rate),
        }
    }

    /// The desired heading of a control tick: as [`HeadingStrategy::evaluate`], and a stateful
    /// strategy advances by one tick. Call it once per control tick.
    #[inline]
    pub fn update(&mut self, input: &HeadingInput<T>, with_rate: bool) -> DesiredHeading<T> {
        match self {
            Self::ProportionalNavigation(n) => n.update(input, with_rate),
            // The paper's heading, inlined into the step on its own: through `evaluate`'s call
            // its input and result pass through memory (0.22 M instructions of a paper run).
            Self::Intercept(i) => i.evaluate(input, with_rate),
            _ => self.evaluate(input, with_rate),
        }
    }

    /// Starts a new run: a stateful strategy forgets the last one.
    pub fn reset(&mut self) {
        if let Self::ProportionalNavigation(n) = self {
            n.reset();
        }
    }

    /// The kind of strategy.
    pub fn kind(&self) -> HeadingKind {
        match self {
            Self::Reference => HeadingKind::Reference,
            Self::LineOfSight(_) => HeadingKind::LineOfSight,
            Self::Intercept(_) => HeadingKind::Intercept,
            Self::PurePursuit(_) => HeadingKind::PurePursuit,
            Self::ProportionalNavigation(_) => HeadingKind::ProportionalNavigation,
        }
    }

    /// The paper's symbol: `theta_r`, `theta_TR` or `theta_TVR`.
    pub fn symbol(&self) -> &'static str {
        self.kind().symbol()
    }

    /// The specs of the strategy's parameters.
    pub fn specs(&self) -> &'static [crate::ParamSpec] {
        self.kind().specs()
    }

    /// A short name: `reference`, `line_of_sight`, `intercept`, `pure_pursuit` or
    /// `proportional_navigation`.
    pub fn name(&self) -> &'static str {
        self.kind().name()
    }
}
