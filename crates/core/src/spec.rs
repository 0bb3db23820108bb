//! Parameter specifications: for each tunable or configurable number of a controller or a
//! heading strategy, its name, unit, default, accepted range, a range worth exploring and a
//! one-line description. They are the one home of that knowledge: the controllers check
//! themselves against them, and the scenario file, `waylay example`, the documentation and the
//! browser playground read them.
//!
//! ```
//! use waylay_core::{Accepted, SlidingMode};
//! let g1 = SlidingMode::<f64>::SPECS.iter().find(|s| s.name == "g1").unwrap();
//! assert_eq!(g1.accepted, Accepted::NonNegative);
//! assert!(g1.accepted.contains(13.1741) && !g1.accepted.contains(-1.0) && !g1.accepted.contains(f64::NAN));
//! ```

use core::fmt;

/// The values a parameter accepts. Every variant also requires a finite value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Accepted {
    /// Any finite number.
    Finite,
    /// `>= 0`.
    NonNegative,
    /// `> 0`.
    Positive,
    /// `[min, max]`.
    Between(f64, f64),
}

impl Accepted {
    /// Whether `v` is accepted (never for NaN or an infinity).
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite()
            && match *self {
                Self::Finite => true,
                Self::NonNegative => v >= 0.0,
                Self::Positive => v > 0.0,
                Self::Between(lo, hi) => v >= lo && v <= hi,
            }
    }
}

impl fmt::Display for Accepted {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Finite => f.write_str("a finite number"),
            Self::NonNegative => f.write_str("a finite number >= 0"),
            Self::Positive => f.write_str("a finite number > 0"),
            Self::Between(lo, hi) => write!(f, "a number in [{}, {}]", Num(*lo), Num(*hi)),
        }
    }
}

/// One parameter's specification.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamSpec {
    /// Its name, as in the scenario file and in `Parameters::param`.
    pub name: &'static str,
    /// Its unit (`m`, `1/s`, `` for none).
    pub unit: &'static str,
    /// Its default, `None` when it is off unless given.
    pub default: Option<f64>,
    /// The values accepted.
    pub accepted: Accepted,
    /// A range worth exploring: the bounds of a slider, or of a tuning.
    pub typical: [f64; 2],
    /// One line on what it is, with the paper's symbol and equation.
    pub doc: &'static str,
}

impl ParamSpec {
    /// Checks `value` against the spec.
    pub fn check(&self, value: f64) -> Result<(), crate::ParamError> {
        if self.accepted.contains(value) {
            Ok(())
        } else {
            Err(crate::ParamError::OutOfRange { name: self.name, value, accepted: self.accepted })
        }
    }
}

/// The spec named `name` in `specs`.
pub fn find(specs: &'static [ParamSpec], name: &str) -> Option<&'static ParamSpec> {
    specs.iter().find(|s| s.name == name)
}

/// A spec, for the tables.
pub(crate) const fn spec(
    name: &'static str,
    unit: &'static str,
    default: Option<f64>,
    accepted: Accepted,
    typical: [f64; 2],
    doc: &'static str,
) -> ParamSpec {
    // Without the `docs` feature (the browser's module) the line is left out of the binary.
    let doc = if cfg!(feature = "docs") { doc } else { "" };
    ParamSpec { name, unit, default, accepted, typical, doc }
}

/// A number as messages show it: plainly (`4.5`, `-1`, `NaN`), or in exponent form when plain
/// digits would run long (`1e-300`, `2.5e20`).
///
/// ```
/// use waylay_core::spec::Num;
/// assert_eq!(Num(4.5).to_string(), "4.5");
/// assert_eq!(Num(1e-300).to_string(), "1e-300");
/// assert_eq!(Num(-2.5e20).to_string(), "-2.5e20");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.0.abs();
        if a.is_finite() && a != 0.0 && !(1e-4..1e15).contains(&a) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}
