//! Parameter specifications: for each tunable or configurable number of a controller or a
//! heading strategy, its name, unit, default, accepted range, a range worth exploring and a
//! one-line description. They are the one home of that knowledge: the controllers check
//! themselves against them, and the scenario file, `waylay example`, the documentation and the
//! browser playground read them.
//!
//! ```
//! use waylay_core::{Accepted, SlidingMode};
//! let g1 = SlidingMode::<f64>::SPECS.iter().find(|s| s.name == "g1").unwrap();
//! assert_eq!(g1.accepted, Accepted::MagnitudeOrZero);
//! assert!(g1.accepted.contains(13.1741) && !g1.accepted.contains(-1.0) && !g1.accepted.contains(f64::NAN));
//! // A physical quantity's magnitude is at most 1e6 in its unit: a gain of 1e300 1/s is refused.
//! assert!(!g1.accepted.contains(1e300));
//! assert_eq!(g1.accepted.to_string(), "a number in [0, 1e6]");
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
    /// A positive physical quantity (a length, a mass, a gain): `[1e-6, 1e6]` in its unit
    /// ([`LARGEST_MAGNITUDE`]).
    Magnitude,
    /// A physical quantity that may be 0 (an inertia, a standard deviation): `[0, 1e6]`.
    MagnitudeOrZero,
    /// A signed physical quantity (a coordinate, an angle, a velocity): `[-1e6, 1e6]`.
    SignedMagnitude,
}

/// The largest magnitude a physical quantity of a scenario may have in its SI unit (m, kg,
/// kg m^2, s, rad, m/s, N m, 1/s), and inverted the smallest a positive one may have. A step
/// multiplies and divides several of them (a torque `R m K (v_c - v)`, a wheel speed `v / R`):
/// a robot of 1e308 kg or a wheel of 1e-308 m overflows the first product to infinity, and an
/// angle of 1e16 rad has no fraction of a turn left. Within these, each alone keeps a step
/// finite (`crates/cli/tests/magnitudes.rs` runs every key at both ends).
pub const LARGEST_MAGNITUDE: f64 = 1e6;

impl Accepted {
    /// The closed range `[min, max]` of a bounded variant (`Between` and the magnitudes).
    ///
    /// ```
    /// use waylay_core::Accepted;
    /// assert_eq!(Accepted::Magnitude.range(), Some((1e-6, 1e6)));
    /// assert_eq!(Accepted::Positive.range(), None);
    /// ```
    pub const fn range(&self) -> Option<(f64, f64)> {
        match *self {
            Self::Between(lo, hi) => Some((lo, hi)),
            Self::Magnitude => Some((1.0 / LARGEST_MAGNITUDE, LARGEST_MAGNITUDE)),
            Self::MagnitudeOrZero => Some((0.0, LARGEST_MAGNITUDE)),
            Self::SignedMagnitude => Some((-LARGEST_MAGNITUDE, LARGEST_MAGNITUDE)),
            Self::Finite | Self::NonNegative | Self::Positive => None,
        }
    }

    /// Whether `v` is accepted (never for NaN or an infinity).
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite()
            && match (*self, self.range()) {
                (_, Some((lo, hi))) => v >= lo && v <= hi,
                (Self::NonNegative, None) => v >= 0.0,
                (Self::Positive, None) => v > 0.0,
                _ => true,
            }
    }
}

impl fmt::Display for Accepted {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self, self.range()) {
            (_, Some((lo, hi))) => write!(f, "a number in [{}, {}]", End(lo), End(hi)),
            (Self::NonNegative, None) => f.write_str("a finite number >= 0"),
            (Self::Positive, None) => f.write_str("a finite number > 0"),
            _ => f.write_str("a finite number"),
        }
    }
}

/// An end of a range as [`Accepted`] shows it: as [`Num`], but a million and beyond in exponent
/// form (`1e6`, where `Num` writes `1000000`).
struct End(f64);

impl fmt::Display for End {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.abs() >= LARGEST_MAGNITUDE && self.0.is_finite() {
            write!(f, "{:e}", self.0)
        } else {
            Num(self.0).fmt(f)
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
