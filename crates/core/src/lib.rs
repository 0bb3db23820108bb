//! # waylay-core
//!
//! Interception and trajectory tracking of a differential-drive robot, after Ben Hadj Mohamed et
//! al., "A novel interception and trajectory tracking control approach for a mobile robot",
//! *Electrical Engineering & Electromechanics*, 2026, no. 4, pp. 3-10 (equation numbers below are
//! the paper's; its errata and the conventions fixed where it is silent are in the repository's `docs/CONVENTIONS.md`).
//!
//! Without features the crate is `no_std`, allocation-free and panic-free on finite input, and
//! generic over `f32` and `f64` ([`Real`]): the robot model ([`Pose`], eq. 1; [`RobotParams`],
//! eq. 8), the posture error ([`PostureError`], eqs. 4-7), the desired-heading strategies
//! ([`HeadingStrategy`], eqs. 9-18), the kinematic controllers ([`SlidingMode`], eqs. 19-21;
//! [`Backstepping`], eqs. 22-23; [`Kanayama`]), the dynamic controller
//! ([`DynamicController`]), the whole control tick ([`Tracker`]), analytic reference
//! trajectories ([`trajectory`]), wheel-encoder odometry ([`Odometry`]) and a state filter
//! ([`estimation::DynamicEkf`]).
//!
//! The `std` feature (default) adds the closed-loop simulator and metrics (`sim`) and the
//! parallel particle swarm tuner (`tune`).
//!
//! ```
//! use waylay_core::{Controller, DynamicController, HeadingStrategy, Pose, RobotParams, Tracker,
//!     Velocity, trajectory::{Circle, Trajectory}};
//! let circle = Circle::<f64>::paper();
//! let mut tracker = Tracker::new(HeadingStrategy::intercept(), Controller::sliding_mode(),
//!     DynamicController::new(RobotParams::paper()));
//! let tick = tracker.tick(&Pose::new(6.0, 2.0, core::f64::consts::PI), Velocity::default(),
//!     &circle.sample(0.0), 1e-3);
//! assert!(tick.control.command.is_finite());
//! ```
//!
//! # References
//! - S. Ben Hadj Mohamed, A. Mahjoub, C. Ben Njima, A. Benamor (2026), doi:10.20998/2074-272X.2026.4.01.
//! - Y. Kanayama, Y. Kimura, F. Miyazaki, T. Noguchi (1990), "A stable tracking control method for
//!   an autonomous mobile robot", ICRA.
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![warn(clippy::std_instead_of_core, clippy::alloc_instead_of_core)]
// `!(x > 0)` is deliberate throughout: it is also true for NaN, which must take the safe branch.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
#![cfg_attr(
    not(test),
    warn(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing, clippy::panic)
)]

#[cfg(feature = "std")]
#[macro_use]
extern crate std;

mod angle;
pub mod closed_loop;
pub mod control;
pub mod estimation;
pub mod heading;
pub mod model;
pub mod paper;
mod posture_error;
mod real;
pub mod spec;
mod tracker;
pub mod trajectory;

#[cfg(feature = "std")]
pub mod sim;
#[cfg(feature = "std")]
pub mod sweep;
#[cfg(feature = "std")]
pub mod tune;

pub use angle::wrap_angle;
pub use control::{
    saturate, Backstepping, CommandLimits, ControlInput, ControlOutput, Controller, ControllerKind, Kanayama,
    KinematicController, Lambda2, ModelPredictive, ParamError, Parameters, ShuntingModel, SlidingMode,
    SlidingModeTerms, MAX_HORIZON,
};
pub use heading::{
    smoothstep_blend, solve_interception, Bearing, DesiredHeading, Fallback, HeadingInput, HeadingKind,
    HeadingStrategy, InterceptHeading, InterceptStatus, Interception, LineOfSight, Lookahead,
    ProportionalNavigation, PurePursuit, RateSource, TargetState, MAX_PREVIEW_SAMPLES,
};
pub use model::{
    DynamicController, DynamicState, Odometry, Pose, RobotField, RobotParams, TorqueCommand, Torques,
    Velocity, VelocityLoop, WheelSpeeds,
};
pub use posture_error::PostureError;
pub use real::Real;
pub use spec::{Accepted, ParamSpec};
pub use tracker::{Tick, Tracker};
