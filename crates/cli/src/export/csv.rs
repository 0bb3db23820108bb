//! CSV through the `csv` crate: a run's trace (written, and read back by `waylay plot` with every
//! line and the row count bounded) and a campaign's runs.

use crate::error::{CliError, CliResult};
use crate::output::write_atomic;
use std::collections::BTreeMap;
use std::io::Read;
use std::path::Path;
use waylay_core::sim::{trace_row, Trace, TRACE_COLUMNS};

/// The longest line of a trace read back (bytes): 27 numbers need far less.
pub const MAX_LINE: usize = 64 << 10;
/// The most rows of a trace read back (the most a run may record).
pub const MAX_ROWS: usize = waylay_scenario::sections::run::MAX_TRACE_ROWS as usize;

/// A number as a cell: Rust's shortest text that reads back to the same bits; empty for none.
pub(crate) fn cell(v: Option<f64>) -> String {
    match v {
        Some(v) if !v.is_nan() => format!("{v}"),
        _ => String::new(),
    }
}

/// The trace as CSV bytes (an absent interception is an empty cell).
pub fn trace_bytes(trace: &Trace<f64>) -> CliResult<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(TRACE_COLUMNS).map_err(CliError::run)?;
    for r in &trace.records {
        w.write_record(trace_row(r).iter().map(|v| cell(Some(*v)))).map_err(CliError::run)?;
    }
    w.into_inner().map_err(CliError::run)
}

/// Writes the trace to `path`, atomically.
pub fn write_trace(path: &Path, trace: &Trace<f64>) -> CliResult<()> {
    write_atomic(path, &trace_bytes(trace)?)
}

/// A reader that fails on a line longer than [`MAX_LINE`] bytes, so that a file without line
/// breaks (`/dev/zero`) is refused before it fills memory.
pub(crate) struct Lines<R> {
    pub(crate) inner: R,
    pub(crate) line: usize,
}

impl<R: Read> Read for Lines<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        for b in buf.iter().take(n) {
            self.line = if *b == b'\n' { 0 } else { self.line + 1 };
            if self.line > MAX_LINE {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::InvalidData,
                    format!("a line longer than {MAX_LINE} bytes: not a trace"),
                ));
            }
        }
        Ok(n)
    }
}

/// A trace read back: one column per name.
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

    /// Reads a trace CSV written by `simulate --out`; the error names the file and line. A trace
    /// needs the columns the figures draw and at least one row.
    pub fn read(path: &Path) -> CliResult<Self> {
        let bad = |m: String| CliError::Input(format!("{}{m}", path.display()));
        crate::output::refuse_unreadable(path)
            .map_err(|why| bad(format!(": cannot read the trace: {why}")))?;
        let f = std::fs::File::open(path).map_err(|e| bad(format!(": cannot read the trace: {e}")))?;
        let mut r = csv::ReaderBuilder::new().flexible(true).from_reader(Lines { inner: f, line: 0 });
        let header: Vec<String> = r
            .headers()
            .map_err(|e| bad(format!(":1: {}", csv_message(&e))))?
            .iter()
            .map(String::from)
            .collect();
        if header.iter().all(|h| h.is_empty()) {
            return Err(bad(": empty trace file".into()));
        }
        for needed in ["t", "x", "y", "x_d", "y_d", "xe_control", "v_c", "w_c", "torque_r", "torque_l"] {
            if !header.iter().any(|h| h == needed) {
                return Err(bad(format!(
                    ":1: the header has no column `{needed}`; expected the columns {}",
                    TRACE_COLUMNS.join(",")
                )));
            }
        }
        let mut columns: BTreeMap<String, Vec<f64>> =
            header.iter().map(|h| (h.clone(), Vec::new())).collect();
        let mut rows = 0;
        for (n, record) in r.records().enumerate() {
            let line = n + 2;
            let record = record.map_err(|e| bad(format!(":{line}: {}", csv_message(&e))))?;
            if record.len() != header.len() {
                return Err(bad(format!(":{line}: {} cells, expected {}", record.len(), header.len())));
            }
            if rows == MAX_ROWS {
                return Err(bad(format!(": more than {MAX_ROWS} rows: not a trace a run records")));
            }
            for (h, c) in header.iter().zip(record.iter()) {
                // A run writes finite numbers and, for none, an empty cell: `nan` or `inf`
                // there is not a trace's, and would be drawn as a gap or an endless axis.
                let v = match c.parse::<f64>() {
                    Ok(v) if v.is_finite() => v,
                    _ if c.is_empty() => f64::NAN,
                    parsed => {
                        let why = if parsed.is_ok() { "is not a finite number" } else { "is not a number" };
                        let c = waylay_scenario::quoted(c);
                        return Err(bad(format!(":{line}: column {h}: {c} {why} (an empty cell is none)")));
                    }
                };
                if let Some(col) = columns.get_mut(h) {
                    col.push(v);
                }
            }
            rows += 1;
        }
        if rows == 0 {
            return Err(bad(": the trace has a header and no rows: nothing to plot".into()));
        }
        Ok(Self { columns })
    }

    /// A table straight from a recorded trace.
    pub fn from_trace(trace: &Trace<f64>) -> Self {
        let mut columns: BTreeMap<String, Vec<f64>> =
            TRACE_COLUMNS.iter().map(|h| (h.to_string(), Vec::new())).collect();
        for r in &trace.records {
            for (h, v) in TRACE_COLUMNS.iter().zip(trace_row(r)) {
                if let Some(col) = columns.get_mut(*h) {
                    col.push(v);
                }
            }
        }
        Self { columns }
    }

    /// The rows up to time `t_max` (s).
    pub fn until(&self, t_max: f64) -> Self {
        let keep = self.col("t").iter().take_while(|v| **v <= t_max).count();
        Self {
            columns: self
                .columns
                .iter()
                .map(|(k, v)| (k.clone(), v.iter().copied().take(keep).collect()))
                .collect(),
        }
    }
}

fn csv_message(e: &csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::Io(io) => io.to_string(),
        csv::ErrorKind::Utf8 { .. } => "not UTF-8 text: not a trace".into(),
        _ => e.to_string(),
    }
}
