//! The exception types: every error a caller can cause is one of them (or a `TypeError` /
//! `ValueError` for an argument of the wrong kind), with a message naming what to change.

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use waylay_cli::error::CliError;
use waylay_scenario::InputError;

create_exception!(waylay, WaylayError, PyException, "An error of waylay: the base of the others.");
create_exception!(
    waylay,
    ScenarioError,
    WaylayError,
    "A scenario that is not accepted: `file`, `line`, `column` (1-based; None where the text has no \
     place for it), `key` (the key path, empty for the file as a whole) and the message the command \
     line prints."
);
create_exception!(
    waylay,
    RunError,
    WaylayError,
    "A computation that failed: a run that diverged, a tune that tuned nothing."
);

/// Adds the exception types to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("WaylayError", py.get_type::<WaylayError>())?;
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("RunError", py.get_type::<RunError>())?;
    Ok(())
}

/// A scenario error as `ScenarioError`, its parts as attributes.
pub fn scenario_error(py: Python<'_>, e: &InputError) -> PyErr {
    let err = ScenarioError::new_err(e.to_string());
    let value = err.value(py);
    let (line, column) = e.position.map_or((None, None), |(l, c)| (Some(l), Some(c)));
    let set = || -> PyResult<()> {
        value.setattr("file", &e.file)?;
        value.setattr("line", line)?;
        value.setattr("column", column)?;
        value.setattr("key", &e.path)?;
        value.setattr("message", &e.message)
    };
    match set() {
        Ok(()) => err,
        Err(other) => other,
    }
}

/// A command-line error as the exception its kind is: bad input a `ScenarioError` without a
/// place, a failed computation a `RunError`.
pub fn cli_error(e: CliError) -> PyErr {
    match e {
        CliError::Input(m) => ScenarioError::new_err(m),
        CliError::Run(m) => RunError::new_err(m),
        CliError::BrokenPipe => RunError::new_err("output closed"),
    }
}

/// A `ValueError` naming the argument.
pub fn bad_value(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// The whole number `value` passed as `name`, within `lo..=hi`: a `TypeError` for what is not
/// an integer and a `ValueError` for one out of range, each naming the argument, the value and
/// what is accepted (`accepted` says what else it may be, as `or None for all`), rather than
/// Python's conversion error (`can't convert negative int to unsigned`), which names none.
pub fn whole(name: &str, value: &Bound<'_, PyAny>, lo: u64, hi: u64, accepted: &str) -> PyResult<u64> {
    match value.extract::<u64>() {
        Ok(n) if (lo..=hi).contains(&n) => Ok(n),
        _ => {
            let shown = value.repr().map_or_else(|_| "?".to_string(), |r| r.to_string());
            let why = format!(
                "{name}: {shown} is not accepted: expected a whole number from {lo} to {hi}{accepted}"
            );
            let integer = value.is_instance_of::<pyo3::types::PyInt>();
            Err(if integer { bad_value(why) } else { pyo3::exceptions::PyTypeError::new_err(why) })
        }
    }
}
