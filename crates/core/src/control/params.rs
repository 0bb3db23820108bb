//! Errors about controller parameters, and the check of a controller against its specs.

use crate::spec::{Accepted, ParamSpec};
use core::fmt;

/// A controller parameter that is unknown or out of range.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum ParamError {
    /// No parameter of this name; `accepted` lists the names.
    Unknown {
        /// The controller.
        controller: &'static str,
        /// The names it accepts.
        accepted: &'static [&'static str],
    },
    /// A value outside its accepted range.
    OutOfRange {
        /// The parameter.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The accepted range.
        accepted: Accepted,
    },
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Unknown { controller, accepted } => {
                write!(f, "unknown parameter for {controller}; accepted: ")?;
                for (i, n) in accepted.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    f.write_str(n)?;
                }
                Ok(())
            }
            Self::OutOfRange { name, value, accepted } => {
                write!(f, "{name} = {} is not accepted: expected {accepted}", crate::spec::Num(*value))
            }
        }
    }
}

/// Checks every parameter of `specs` that `value` reports (those it returns `None` for are not in
/// use with the controller's current mode).
pub(crate) fn check_specs(
    specs: &'static [ParamSpec],
    value: &dyn Fn(&str) -> Option<f64>,
) -> Result<(), ParamError> {
    for s in specs {
        if let Some(v) = value(s.name) {
            s.check(v)?;
        }
    }
    Ok(())
}
