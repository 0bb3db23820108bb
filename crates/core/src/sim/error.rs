//! Errors of the simulator.

use super::Field;
use core::fmt;
use std::string::{String, ToString};

/// A scenario value outside its accepted range, found before anything runs.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioError {
    /// The field, which shows as its struct path (`model.mass`, `dt`, `controller.g1`).
    pub field: Field,
    /// The value given, in words.
    pub value: String,
    /// What is accepted.
    pub accepted: String,
}

impl ScenarioError {
    /// An error for `field` with `value` and the accepted range `accepted`.
    pub fn new(field: Field, value: impl fmt::Display, accepted: impl Into<String>) -> Self {
        Self::of(field, value.to_string(), accepted.into())
    }

    // One body for every caller's argument types: the browser's module has each generic copy.
    fn of(field: Field, value: String, accepted: String) -> Self {
        // A number shows in exponent form where plain digits would run long.
        let value = value.parse::<f64>().map_or(value, |x| crate::spec::Num(x).to_string());
        Self { field, value, accepted }
    }
}

/// Numbers as a list in a message, `[6, 2, NaN]`, each as [`crate::spec::Num`] shows it.
pub(crate) fn listed(values: &[f64]) -> String {
    let shown: std::vec::Vec<String> = values.iter().map(|v| crate::spec::Num(*v).to_string()).collect();
    std::format!("[{}]", shown.join(", "))
}

/// Whether each of `values` is a signed physical magnitude ([`crate::Accepted::SignedMagnitude`]),
/// or the error for `field` that lists them.
pub(crate) fn signed_magnitudes(field: Field, values: &[f64]) -> Result<(), ScenarioError> {
    let signed = crate::Accepted::SignedMagnitude;
    if values.iter().all(|x| signed.contains(*x)) {
        return Ok(());
    }
    Err(ScenarioError::new(field, listed(values), std::format!("numbers, each {signed}")))
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {} is not accepted: expected {}", self.field, self.value, self.accepted)
    }
}

impl core::error::Error for ScenarioError {}
