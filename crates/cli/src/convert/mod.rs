//! Reading a scenario file and turning it into validated core types. Every bad value is rejected
//! here, before anything runs, with the file, line, column, key path, value and what is accepted.
//!
//! `control` builds controllers and headings, `trajectory` the references, `scenario` the whole
//! core `Scenario`, `tune` the tuning objective.

mod control;
mod scenario;
mod trajectory;
mod tune;

pub use control::{controller, strategy};
#[cfg(feature = "app")]
pub(crate) use trajectory::reference;
pub use tune::{aggregate_name, objective, set_section_param, tuned_params};

use crate::error::{CliError, CliResult, InputError};
use crate::locate::{line_col, locate};
use crate::schema::ScenarioFile;
use std::path::{Path, PathBuf};
use waylay_core::sim::Scenario;

/// The largest trace a run may record (rows): at about 500 bytes a row, 1 GB.
pub const MAX_TRACE_ROWS: f64 = 2e6;

/// A scenario file, read and validated.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// Where it came from.
    pub path: PathBuf,
    /// Its text.
    pub source: String,
    /// The raw file with every default filled in.
    pub file: ScenarioFile,
    /// The core scenario.
    pub scenario: Scenario<f64>,
}

impl Loaded {
    /// The scenario's display name: its `name`, or the file stem.
    pub fn title(&self) -> String {
        if self.file.name.is_empty() {
            self.path.file_stem().map_or_else(|| "scenario".into(), |s| s.to_string_lossy().into_owned())
        } else {
            self.file.name.clone()
        }
    }

    /// An input error at `path` in this file.
    pub fn error(&self, path: &str, message: impl Into<String>) -> CliError {
        error_at(&self.path, &self.source, path, message).into()
    }
}

pub(crate) fn error_at(file: &Path, src: &str, path: &str, message: impl Into<String>) -> InputError {
    InputError {
        file: file.display().to_string(),
        position: locate(src, path).map(|o| line_col(src, o)),
        path: path.to_string(),
        message: message.into(),
    }
}

/// Reads, parses and validates a scenario file.
pub fn load(path: &Path) -> CliResult<Loaded> {
    let source = std::fs::read_to_string(path)
        .map_err(|e| CliError::Input(format!("{}: cannot read the scenario: {e}", path.display())))?;
    load_str(path, source)
}

/// Parses and validates scenario text (`path` names it in errors).
pub fn load_str(path: &Path, source: String) -> CliResult<Loaded> {
    let file: ScenarioFile = toml::from_str(&source).map_err(|e| {
        let position = e.span().map(|s| line_col(&source, s.start));
        InputError {
            file: path.display().to_string(),
            position,
            path: e.span().and_then(|s| crate::locate::path_at(&source, s.start)).unwrap_or_default(),
            message: e.message().trim().replace('\n', " "),
        }
    })?;
    let scenario = scenario::build(path, &source, &file)?;
    Ok(Loaded { path: path.to_path_buf(), source, file, scenario })
}

pub(crate) struct Check<'a> {
    pub(crate) path: &'a Path,
    pub(crate) src: &'a str,
}

impl Check<'_> {
    pub(crate) fn fail(&self, key: &str, value: impl std::fmt::Display, accepted: &str) -> InputError {
        error_at(self.path, self.src, key, format!("{value} is not accepted: expected {accepted}"))
    }
    fn positive(&self, key: &str, v: f64) -> Result<(), InputError> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(self.fail(key, v, "a finite number > 0"))
        }
    }
    fn non_negative(&self, key: &str, v: f64) -> Result<(), InputError> {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(self.fail(key, v, "a finite number >= 0"))
        }
    }
    fn finite(&self, key: &str, v: &[f64]) -> Result<(), InputError> {
        if v.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(self.fail(key, format!("{v:?}"), "finite numbers"))
        }
    }
}
