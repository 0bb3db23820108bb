//! Errors of the simulator.

use core::fmt;
use std::string::{String, ToString};

/// A scenario value outside its accepted range, found before anything runs.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioError {
    /// The struct field's path (`model.mass`, `dt`, `controller.g1`, `reference.knots`, ...).
    pub field: String,
    /// The value given, in words.
    pub value: String,
    /// What is accepted.
    pub accepted: String,
}

impl ScenarioError {
    /// An error for `field` with `value` and the accepted range `accepted`.
    pub fn new(field: impl Into<String>, value: impl fmt::Display, accepted: impl Into<String>) -> Self {
        // A number shows in exponent form where plain digits would run long.
        let value = value.to_string();
        let value = value.parse::<f64>().map_or(value, |x| crate::spec::Num(x).to_string());
        Self { field: field.into(), value, accepted: accepted.into() }
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {} is not accepted: expected {}", self.field, self.value, self.accepted)
    }
}

impl core::error::Error for ScenarioError {}
