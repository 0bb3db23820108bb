//! JSON: pretty, with a final newline, written atomically (stable keys: the structs' fields).

use crate::error::{CliError, CliResult};
use crate::output::write_atomic;
use serde::Serialize;
use std::path::Path;

/// `value` as pretty JSON.
pub fn to_text(value: &impl Serialize) -> CliResult<String> {
    serde_json::to_string_pretty(value).map_err(CliError::run)
}

/// Serializes `value` as pretty JSON to `path`, atomically.
pub fn write(path: &Path, value: &impl Serialize) -> CliResult<()> {
    let mut s = to_text(value)?;
    s.push('\n');
    write_atomic(path, s.as_bytes())
}
