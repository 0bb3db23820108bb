//! Errors of the simulator.

use core::fmt;
use std::string::{String, ToString};

/// A scenario value outside its accepted range, found before anything runs.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioError {
    /// The field's path, as in the TOML scenario (`robot.mass`, `simulation.dt`, ...).
    pub field: String,
    /// The value given, in words.
    pub value: String,
    /// What is accepted.
    pub accepted: String,
}

impl ScenarioError {
    /// An error for `field` with `value` and the accepted range `accepted`.
    pub fn new(field: impl Into<String>, value: impl fmt::Display, accepted: impl Into<String>) -> Self {
        Self { field: field.into(), value: value.to_string(), accepted: accepted.into() }
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {} is not accepted: expected {}", self.field, self.value, self.accepted)
    }
}

impl core::error::Error for ScenarioError {}

/// A run that could not go on.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum SimError {
    /// A quantity turned infinite or NaN.
    NonFinite {
        /// Simulated time (s).
        time: f64,
        /// Which quantity (`pose`, `velocity`, `command`, `torque`, ...).
        quantity: &'static str,
    },
    /// A command left the bound the scenario states (a failed run for the tuner).
    CommandBound {
        /// Simulated time (s).
        time: f64,
        /// `v_c` (m/s) or `w_c` (rad/s).
        quantity: &'static str,
        /// The command.
        value: f64,
        /// The bound.
        bound: f64,
    },
    /// The run is already over.
    Finished,
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite { time, quantity } => {
                write!(f, "the {quantity} turned non-finite at t = {time:.4} s")
            }
            Self::CommandBound { time, quantity, value, bound } => {
                write!(f, "{quantity} = {value:.4e} left its bound +-{bound} at t = {time:.4} s")
            }
            Self::Finished => f.write_str("the run has reached its horizon"),
        }
    }
}

impl core::error::Error for SimError {}
