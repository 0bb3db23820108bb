//! Why a closed-loop run stopped early.

use core::fmt;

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
                let bound = crate::spec::Num(*bound);
                write!(f, "{quantity} = {value:.4e} left its bound +-{bound} at t = {time:.4} s")
            }
            Self::Finished => f.write_str("the run has reached its horizon"),
        }
    }
}

impl core::error::Error for SimError {}
