//! Kinematic controllers behind one trait: they turn the posture error and the desired velocities
//! into a commanded body velocity `(v_c, w_c)`.
//!
//! - [`SlidingMode`]: the first-order sliding-mode controller (eqs. 19-21).
//! - [`Backstepping`]: backstepping with the biologically-inspired shunting model (eqs. 22-23).
//! - [`Kanayama`]: the classical Kanayama et al. (1990) tracking law, a baseline.
//! - [`ModelPredictive`]: linear MPC on the linearised posture error (Kühne et al. 2004), solved
//!   by a dual active-set method with the `mpc` feature.
//!
//! [`Controller`] holds any of them, so that the controller is a run-time choice.

mod backstepping;
mod kanayama;
mod mpc;
mod params;
mod sliding_mode;

pub use backstepping::{Backstepping, ShuntingModel};
pub use kanayama::Kanayama;
pub use mpc::{CommandLimits, ModelPredictive, MAX_HORIZON};
pub use params::{Access, Alias, Get, ParamError, Parameters, Set};
pub use sliding_mode::{saturate, Lambda2, SlidingMode, SlidingModeTerms};

use crate::spec::ParamSpec;
use crate::{PostureError, Real, Velocity};

/// What a kinematic controller sees at one control tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControlInput<T> {
    /// The posture error `q_e` (eqs. 4-5) with the strategy's desired heading.
    pub error: PostureError<T>,
    /// Desired linear speed `v_d` (m/s).
    pub v_d: T,
    /// Desired angular rate `w_d` (rad/s): the reference's, or the desired heading's own rate.
    pub w_d: T,
    /// Control period (s): how long the command will be held, for controllers with states.
    pub dt: T,
}

/// A kinematic controller's output: the command and its parts.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControlOutput<T> {
    /// Commanded body velocity `(v_c, w_c)` (m/s, rad/s).
    pub command: Velocity<T>,
    /// The model-based part (the sliding mode's equivalent control; the feed-forward
    /// `(v_d cos theta_e, w_d)` of the other laws).
    pub feedforward: Velocity<T>,
    /// The error-feedback part (the sliding mode's switching term), `command - feedforward`.
    pub feedback: Velocity<T>,
    /// Whether a singularity guard changed the law this tick (sliding mode only).
    pub guarded: bool,
    /// Whether the law could not compute its command and fell back to a simpler one (the MPC
    /// when its solver fails).
    pub fallback: bool,
}

impl<T: Real> ControlOutput<T> {
    /// The output of a law that adds an error feedback to a feed-forward (m/s, rad/s):
    /// `command = feedforward + feedback`, no guard acted and no fallback.
    #[inline]
    pub fn sum(feedforward: Velocity<T>, feedback: Velocity<T>) -> Self {
        Self {
            command: Velocity::new(feedforward.v + feedback.v, feedforward.w + feedback.w),
            feedforward,
            feedback,
            guarded: false,
            fallback: false,
        }
    }
}

/// A kinematic controller, the law itself: one call per control tick. Its tunable side
/// (parameters by name, their specs and check) is [`Parameters`], which waylay's laws derive
/// from one table each; a law of one's own needs only `update` (`examples/custom_law.rs`).
///
/// Implementations never panic and return finite commands for finite input and valid
/// parameters ([`Parameters::check`]).
pub trait KinematicController<T: Real> {
    /// Computes the command for this tick and advances internal states by `input.dt`.
    fn update(&mut self, input: &ControlInput<T>) -> ControlOutput<T>;
    /// Resets internal states to their initial values (a law without states has nothing to do).
    fn reset(&mut self) {}
}

impl<T: Real, C: KinematicController<T> + ?Sized> KinematicController<T> for &mut C {
    fn update(&mut self, input: &ControlInput<T>) -> ControlOutput<T> {
        (**self).update(input)
    }
    fn reset(&mut self) {
        (**self).reset()
    }
}

/// The kinds of kinematic controller, without their parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ControllerKind {
    /// First-order sliding mode (eqs. 19-21).
    SlidingMode,
    /// Backstepping with the shunting model (eqs. 22-23).
    Backstepping,
    /// Kanayama's law.
    Kanayama,
    /// Model-predictive control.
    Mpc,
}

impl ControllerKind {
    /// Every kind.
    pub const ALL: [ControllerKind; 4] = [Self::SlidingMode, Self::Backstepping, Self::Kanayama, Self::Mpc];
    /// Their names, in the order of [`ControllerKind::ALL`].
    // Evaluated at compile time: an index out of range fails the build, it cannot panic.
    #[allow(clippy::indexing_slicing)]
    pub const NAMES: [&'static str; 4] =
        [Self::ALL[0].name(), Self::ALL[1].name(), Self::ALL[2].name(), Self::ALL[3].name()];

    /// The name in scenario files.
    pub const fn name(self) -> &'static str {
        match self {
            Self::SlidingMode => "sliding_mode",
            Self::Backstepping => "backstepping",
            Self::Kanayama => "kanayama",
            Self::Mpc => "mpc",
        }
    }

    /// The kind named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The specs of this kind's parameters.
    pub fn specs(self) -> &'static [ParamSpec] {
        match self {
            Self::SlidingMode => SlidingMode::<f64>::SPECS,
            Self::Backstepping => Backstepping::<f64>::SPECS,
            Self::Kanayama => Kanayama::<f64>::SPECS,
            Self::Mpc => ModelPredictive::<f64>::SPECS,
        }
    }
}

/// Any of the kinematic controllers, chosen at run time.
///
/// ```
/// use waylay_core::{ControlInput, Controller, KinematicController, PostureError};
/// let mut c = Controller::<f64>::backstepping();
/// let out = c.update(&ControlInput { error: PostureError::default(), v_d: 4.0, w_d: 1.0, dt: 0.001 });
/// assert_eq!((out.command.v, out.command.w), (4.0, 1.0)); // zero error: pure feed-forward
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Controller<T> {
    /// First-order sliding mode (eqs. 19-21).
    SlidingMode(SlidingMode<T>),
    /// Backstepping with the shunting model (eqs. 22-23).
    Backstepping(Backstepping<T>),
    /// Kanayama's law.
    Kanayama(Kanayama<T>),
    /// Model-predictive control.
    Mpc(ModelPredictive<T>),
}

impl<T: Real> Controller<T> {
    /// Sliding mode with Table 2's constants and Table 3's gains for `theta_TVR`.
    pub fn sliding_mode() -> Self {
        Self::SlidingMode(SlidingMode::default())
    }
    /// Backstepping with Table 2's constants and Table 6's gains for `theta_TVR`.
    pub fn backstepping() -> Self {
        Self::Backstepping(Backstepping::default())
    }
    /// Kanayama's law with its defaults.
    pub fn kanayama() -> Self {
        Self::Kanayama(Kanayama::default())
    }
    /// The MPC with its defaults (unbounded).
    pub fn mpc() -> Self {
        Self::Mpc(ModelPredictive::default())
    }
    /// The controller of `kind` with its defaults.
    pub fn of_kind(kind: ControllerKind) -> Self {
        match kind {
            ControllerKind::SlidingMode => Self::sliding_mode(),
            ControllerKind::Backstepping => Self::backstepping(),
            ControllerKind::Kanayama => Self::kanayama(),
            ControllerKind::Mpc => Self::mpc(),
        }
    }

    /// The controller of `kind` with the gains the paper's PSO found for `heading`: Table 3's
    /// `(g_1, g_2)` or Table 6's `(A, B = D)`; Kanayama's law, which the paper does not tune, keeps
    /// its defaults, and so does any controller with a heading the paper does not have.
    ///
    /// ```
    /// use waylay_core::{Controller, ControllerKind, HeadingKind, Parameters};
    /// let c = Controller::<f64>::paper_tuned(ControllerKind::Backstepping, HeadingKind::LineOfSight);
    /// assert_eq!((c.param("a"), c.param("d")), (Some(94.2135), Some(18.2315)));
    /// ```
    pub fn paper_tuned(kind: ControllerKind, heading: crate::HeadingKind) -> Self {
        let mut c = Self::of_kind(kind);
        let row = match kind {
            ControllerKind::SlidingMode => crate::paper::SLIDING_MODE_GAINS.get(heading),
            ControllerKind::Backstepping => crate::paper::BACKSTEPPING_GAINS.get(heading),
            ControllerKind::Kanayama | ControllerKind::Mpc => None,
        };
        let Some(crate::paper::TunedRow { gains, .. }) = row else { return c };
        for (name, g) in c.default_tuned().iter().zip(gains) {
            // The names are the controller's own.
            let _ = c.set_param(name, T::lit(g));
        }
        c
    }

    /// This controller with the bounds the robot sets where it has none: its motion limits
    /// `motion`, then those its actuators imply (the MPC's [`CommandLimits::or_robot`]; the other
    /// laws have no bounds).
    pub fn with_robot_limits(
        self,
        robot: &crate::RobotParams<T>,
        torque: Option<T>,
        wheel_speed: Option<T>,
        motion: CommandLimits<T>,
    ) -> Self {
        match self {
            Self::Mpc(mut m) => {
                m.limits = m.limits.or(motion).or_robot(robot, torque, wheel_speed);
                Self::Mpc(m)
            }
            other => other,
        }
    }

    /// The kind of controller.
    pub fn kind(&self) -> ControllerKind {
        match self {
            Self::SlidingMode(_) => ControllerKind::SlidingMode,
            Self::Backstepping(_) => ControllerKind::Backstepping,
            Self::Kanayama(_) => ControllerKind::Kanayama,
            Self::Mpc(_) => ControllerKind::Mpc,
        }
    }

    /// The parameters the paper's PSO tunes (`g1, g2`; `a, bd` for `A, B = D`; Kanayama's three;
    /// the MPC's state weights),
    /// each searched in [`crate::paper::GAIN_BOUNDS`].
    pub fn default_tuned(&self) -> &'static [&'static str] {
        match self {
            Self::SlidingMode(_) => &["g1", "g2"],
            Self::Backstepping(_) => &["a", "bd"],
            Self::Kanayama(_) => &["kx", "ky", "ktheta"],
            Self::Mpc(_) => &["q_x", "q_y", "q_theta"],
        }
    }

    /// A short name: `sliding_mode`, `backstepping` or `kanayama`.
    pub fn name(&self) -> &'static str {
        self.kind().name()
    }
    fn inner(&self) -> &dyn Parameters<T> {
        match self {
            Self::SlidingMode(c) => c,
            Self::Backstepping(c) => c,
            Self::Kanayama(c) => c,
            Self::Mpc(c) => c,
        }
    }
    fn inner_mut(&mut self) -> &mut dyn Parameters<T> {
        match self {
            Self::SlidingMode(c) => c,
            Self::Backstepping(c) => c,
            Self::Kanayama(c) => c,
            Self::Mpc(c) => c,
        }
    }
}

impl<T: Real> KinematicController<T> for Controller<T> {
    #[inline]
    fn update(&mut self, input: &ControlInput<T>) -> ControlOutput<T> {
        match self {
            Self::SlidingMode(c) => c.update(input),
            Self::Backstepping(c) => c.update(input),
            Self::Kanayama(c) => c.update(input),
            Self::Mpc(c) => c.update(input),
        }
    }
    fn reset(&mut self) {
        match self {
            Self::SlidingMode(c) => c.reset(),
            Self::Backstepping(c) => c.reset(),
            Self::Kanayama(c) => c.reset(),
            Self::Mpc(c) => c.reset(),
        }
    }
}

impl<T: Real> Parameters<T> for Controller<T> {
    fn param_names(&self) -> &'static [&'static str] {
        self.inner().param_names()
    }
    fn param(&self, name: &str) -> Option<T> {
        self.inner().param(name)
    }
    fn set_param(&mut self, name: &str, value: T) -> Result<(), ParamError> {
        self.inner_mut().set_param(name, value)
    }
    fn check(&self) -> Result<(), ParamError> {
        self.inner().check()
    }
    fn specs(&self) -> &'static [ParamSpec] {
        self.inner().specs()
    }
}
