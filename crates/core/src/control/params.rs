//! Errors about controller parameters.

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
        /// The accepted range, in words.
        accepted: &'static str,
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
                write!(f, "{name} = {value} is out of range; accepted: {accepted}")
            }
        }
    }
}

/// Checks that `value` is finite and `> 0`.
pub(crate) fn positive<T: crate::Real>(name: &'static str, value: T) -> Result<(), ParamError> {
    if value.is_finite() && value > T::ZERO {
        Ok(())
    } else {
        Err(ParamError::OutOfRange { name, value: value.to_f64(), accepted: "finite and > 0" })
    }
}

/// Checks that `value` is finite and `>= 0`.
pub(crate) fn non_negative<T: crate::Real>(name: &'static str, value: T) -> Result<(), ParamError> {
    if value.is_finite() && value >= T::ZERO {
        Ok(())
    } else {
        Err(ParamError::OutOfRange { name, value: value.to_f64(), accepted: "finite and >= 0" })
    }
}
