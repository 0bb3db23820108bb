//! Writing results: every file goes through a temporary file in the same folder and a rename,
//! so an interrupted run leaves no half-written file.

use crate::error::{CliError, CliResult};
pub use crate::summary::{trace_row as row, RunSummary, TRACE_COLUMNS};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use waylay_core::sim::Trace;

/// Writes `bytes` to `path` atomically (temporary file, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> CliResult<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).map_err(|e| CliError::io(&dir, e))?;
    let mut tmp = tempfile::NamedTempFile::new_in(&dir).map_err(|e| CliError::io(&dir, e))?;
    tmp.write_all(bytes).map_err(|e| CliError::io(path, e))?;
    tmp.as_file().sync_all().map_err(|e| CliError::io(path, e))?;
    tmp.persist(path).map_err(|e| CliError::io(path, e.error))?;
    Ok(())
}

/// Serializes `value` as pretty JSON to `path`, atomically.
pub fn write_json(path: &Path, value: &impl Serialize) -> CliResult<()> {
    let mut s = serde_json::to_string_pretty(value).map_err(CliError::run)?;
    s.push('\n');
    write_atomic(path, s.as_bytes())
}

/// Creates the output folder.
pub fn ensure_dir(dir: &Path) -> CliResult<()> {
    std::fs::create_dir_all(dir).map_err(|e| CliError::io(dir, e))
}

/// The trace as CSV text (an absent interception is an empty cell).
pub fn trace_csv(trace: &Trace<f64>) -> String {
    let mut s = TRACE_COLUMNS.join(",");
    s.push('\n');
    for r in &trace.records {
        let cells: Vec<String> =
            row(r).iter().map(|v| if v.is_nan() { String::new() } else { format!("{v}") }).collect();
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// A trace read back from CSV: one column per name.
#[derive(Clone, Debug, Default)]
pub struct TraceTable {
    /// Column name to values (NaN for empty cells).
    pub columns: BTreeMap<String, Vec<f64>>,
}

impl TraceTable {
    /// A column, or an empty slice.
    pub fn col(&self, name: &str) -> &[f64] {
        self.columns.get(name).map_or(&[], |v| v.as_slice())
    }

    /// Parses trace CSV; the error names the line.
    pub fn parse(text: &str, file: &Path) -> CliResult<Self> {
        let mut lines = text.lines();
        let header: Vec<&str> = lines
            .next()
            .ok_or_else(|| CliError::Input(format!("{}: empty trace file", file.display())))?
            .split(',')
            .collect();
        for needed in ["t", "x", "y", "x_d", "y_d", "xe_control", "v_c", "w_c", "torque_r", "torque_l"] {
            if !header.contains(&needed) {
                return Err(CliError::Input(format!(
                    "{}:1: the header has no column `{needed}`; expected the columns {}",
                    file.display(),
                    TRACE_COLUMNS.join(",")
                )));
            }
        }
        let mut columns: BTreeMap<String, Vec<f64>> =
            header.iter().map(|h| (h.to_string(), Vec::new())).collect();
        for (n, line) in lines.enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != header.len() {
                return Err(CliError::Input(format!(
                    "{}:{}: {} cells, expected {}",
                    file.display(),
                    n + 2,
                    cells.len(),
                    header.len()
                )));
            }
            for (h, c) in header.iter().zip(cells) {
                let v = if c.is_empty() {
                    f64::NAN
                } else {
                    c.parse::<f64>().map_err(|_| {
                        CliError::Input(format!(
                            "{}:{}: column {h}: `{c}` is not a number",
                            file.display(),
                            n + 2
                        ))
                    })?
                };
                if let Some(col) = columns.get_mut(*h) {
                    col.push(v);
                }
            }
        }
        Ok(Self { columns })
    }

    /// A table straight from a recorded trace.
    pub fn from_trace(trace: &Trace<f64>) -> Self {
        let mut columns: BTreeMap<String, Vec<f64>> =
            TRACE_COLUMNS.iter().map(|h| (h.to_string(), Vec::new())).collect();
        for r in &trace.records {
            for (h, v) in TRACE_COLUMNS.iter().zip(row(r)) {
                if let Some(col) = columns.get_mut(*h) {
                    col.push(v);
                }
            }
        }
        Self { columns }
    }
}
