//! Writing results. Standard output goes through [`say`] (a closed pipe ends the command quietly,
//! a full disk is an error). Files are written to a temporary file beside them and renamed, with
//! the modes the umask gives. A folder of results ([`OutDir`]) is built beside its final place
//! under a recognisable name and swapped in whole at the end, under a lock: it is complete or
//! absent, never a mix of two runs.

use crate::error::{CliError, CliResult};
use serde::Serialize;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use waylay_core::sim::Trace;
pub use waylay_core::sim::{trace_row as row, RunSummary, TRACE_COLUMNS};

/// Prints `text` on standard output.
pub fn say(text: &str) -> CliResult<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes()).and_then(|()| out.flush()).map_err(|e| match e.kind() {
        std::io::ErrorKind::BrokenPipe => CliError::BrokenPipe,
        _ => CliError::Run(format!("cannot write to standard output: {e}")),
    })
}

/// Prints a line on standard output (`say!("{x}")`), returning from the function on failure.
#[macro_export]
macro_rules! say {
    () => { $crate::output::say("\n")? };
    ($($t:tt)*) => { $crate::output::say(&format!("{}\n", format_args!($($t)*)))? };
}

/// The prefix of every temporary file and folder: what a killed run leaves is recognisable.
pub const TEMP_PREFIX: &str = ".waylay-partial-";

fn parent_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Writes `bytes` to `path` atomically (a temporary file beside it, then a rename), with the
/// mode `0666` less the umask.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> CliResult<()> {
    use std::os::unix::fs::PermissionsExt;
    let dir = parent_of(path);
    std::fs::create_dir_all(&dir).map_err(|e| CliError::io(&dir, e))?;
    let mut tmp = tempfile::Builder::new()
        .prefix(TEMP_PREFIX)
        .permissions(std::fs::Permissions::from_mode(0o666))
        .tempfile_in(&dir)
        .map_err(|e| CliError::io(&dir, e))?;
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

/// The file that marks a folder as a waylay output (so that a later run may replace it).
const MARKER: &str = ".waylay-output";

/// A folder of results being written: checked and locked before any work, built under a
/// temporary name beside its final place, and swapped in by [`OutDir::commit`].
#[derive(Debug)]
pub struct OutDir {
    target: PathBuf,
    staging: Option<tempfile::TempDir>,
    lock: Option<(File, PathBuf)>,
}

impl OutDir {
    /// Checks that `target` can take the results (absent, empty, or an earlier waylay output),
    /// locks it against another run, and starts the temporary folder. Exit code 2 when it cannot.
    pub fn prepare(target: &Path) -> CliResult<Self> {
        let bad = |why: String| CliError::Input(format!("--out {}: {why}", target.display()));
        if target.as_os_str().is_empty() {
            return Err(bad("an empty path".into()));
        }
        if target.exists() {
            if !target.is_dir() {
                return Err(bad("exists and is not a folder".into()));
            }
            let mut entries = std::fs::read_dir(target).map_err(|e| bad(e.to_string()))?;
            if entries.next().is_some() && !target.join(MARKER).exists() {
                return Err(bad(
                    "exists, is not empty and is not a waylay output folder; choose another --out or empty it".into(),
                ));
            }
        }
        let name = target.file_name().ok_or_else(|| bad("names no folder".into()))?;
        let parent = parent_of(target);
        std::fs::create_dir_all(&parent).map_err(|e| bad(format!("cannot create its parent: {e}")))?;
        let lock_path = parent.join(format!(".{}.waylay-lock", name.to_string_lossy()));
        let lock = File::create(&lock_path).map_err(|e| bad(format!("cannot write beside it: {e}")))?;
        if lock.try_lock().is_err() {
            return Err(bad(format!(
                "another waylay run is writing it (lock {}); wait for it, or choose another --out",
                lock_path.display()
            )));
        }
        // Holding the lock, any folder left under this name's temporary prefix is a killed run's.
        let prefix = format!("{TEMP_PREFIX}{}-", name.to_string_lossy());
        if let Ok(entries) = std::fs::read_dir(&parent) {
            for e in entries.flatten() {
                if e.file_name().to_string_lossy().starts_with(&prefix) && e.path().is_dir() {
                    let _ = std::fs::remove_dir_all(e.path());
                }
            }
        }
        let staging = tempfile::Builder::new()
            .prefix(&prefix)
            .tempdir_in(&parent)
            .map_err(|e| bad(format!("cannot write beside it: {e}")))?;
        std::fs::write(staging.path().join(MARKER), b"written by waylay\n")
            .map_err(|e| bad(format!("cannot write: {e}")))?;
        Ok(Self { target: target.to_path_buf(), staging: Some(staging), lock: Some((lock, lock_path)) })
    }

    /// The path of `name` in the folder being written.
    pub fn path(&self, name: &str) -> PathBuf {
        self.staging.as_ref().map_or_else(|| self.target.join(name), |s| s.path().join(name))
    }

    /// The final folder.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Swaps the finished folder in (the earlier output, if any, is removed) and releases the lock.
    pub fn commit(mut self) -> CliResult<()> {
        let Some(staging) = self.staging.take() else { return Ok(()) };
        let built = staging.keep();
        if self.target.exists() {
            let old = tempfile::Builder::new()
                .prefix(TEMP_PREFIX)
                .tempdir_in(parent_of(&self.target))
                .map_err(|e| CliError::io(&self.target, e))?
                .keep();
            std::fs::rename(&self.target, old.join("old")).map_err(|e| CliError::io(&self.target, e))?;
            std::fs::rename(&built, &self.target).map_err(|e| CliError::io(&self.target, e))?;
            let _ = std::fs::remove_dir_all(&old);
        } else {
            std::fs::rename(&built, &self.target).map_err(|e| CliError::io(&self.target, e))?;
        }
        if let Some((file, path)) = self.lock.take() {
            let _ = std::fs::remove_file(&path);
            drop(file);
        }
        Ok(())
    }
}

impl Drop for OutDir {
    fn drop(&mut self) {
        // Not committed: the temporary folder goes (TempDir's own drop); the lock file too.
        if let Some((_, path)) = self.lock.take() {
            let _ = std::fs::remove_file(path);
        }
    }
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

/// The longest line of a trace read back (bytes): 27 numbers need far less.
pub const MAX_TRACE_LINE: u64 = 64 << 10;
/// The most rows of a trace read back (the most a run may record).
pub const MAX_TRACE_ROWS: usize = waylay_scenario::sections::run::MAX_TRACE_ROWS as usize;

/// Reads a text file of at most `max` bytes; the error names the file.
pub fn read_bounded(path: &Path, max: u64, what: &str) -> CliResult<String> {
    let f = File::open(path)
        .map_err(|e| CliError::Input(format!("{}: cannot read the {what}: {e}", path.display())))?;
    let mut bytes = Vec::new();
    f.take(max + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| CliError::Input(format!("{}: cannot read the {what}: {e}", path.display())))?;
    if bytes.len() as u64 > max {
        return Err(CliError::Input(format!("{}: longer than {max} bytes: not a {what}", path.display())));
    }
    String::from_utf8(bytes)
        .map_err(|_| CliError::Input(format!("{}: not UTF-8 text: not a {what}", path.display())))
}

/// The lines of a trace file, each at most [`MAX_TRACE_LINE`] bytes and at most
/// [`MAX_TRACE_ROWS`] of them, read one at a time.
pub fn read_trace_lines(path: &Path) -> CliResult<Vec<String>> {
    use std::io::BufRead;
    let bad = |m: String| CliError::Input(format!("{}{m}", path.display()));
    let f = File::open(path).map_err(|e| bad(format!(": cannot read the trace: {e}")))?;
    let mut reader = std::io::BufReader::new(f);
    let mut lines = Vec::new();
    loop {
        let mut buf = Vec::new();
        let n = (&mut reader)
            .take(MAX_TRACE_LINE + 1)
            .read_until(b'\n', &mut buf)
            .map_err(|e| bad(format!(": cannot read the trace: {e}")))?;
        if n == 0 {
            return Ok(lines);
        }
        let number = lines.len() + 1;
        if n as u64 > MAX_TRACE_LINE {
            return Err(bad(format!(":{number}: a line longer than {MAX_TRACE_LINE} bytes: not a trace")));
        }
        if lines.len() > MAX_TRACE_ROWS {
            return Err(bad(format!(": more than {MAX_TRACE_ROWS} rows: not a trace a run records")));
        }
        let line =
            String::from_utf8(buf).map_err(|_| bad(format!(":{number}: not UTF-8 text: not a trace")))?;
        lines.push(line.trim_end_matches(['\n', '\r']).to_string());
    }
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

    /// Parses trace CSV lines; the error names the line. A trace needs at least one row.
    pub fn parse(lines: &[String], file: &Path) -> CliResult<Self> {
        let mut lines = lines.iter().map(String::as_str);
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
        let mut rows = 0;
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
                            "{}:{}: column {h}: {} is not a number",
                            file.display(),
                            n + 2,
                            waylay_scenario::quoted(c)
                        ))
                    })?
                };
                if let Some(col) = columns.get_mut(*h) {
                    col.push(v);
                }
            }
            rows += 1;
        }
        if rows == 0 {
            return Err(CliError::Input(format!(
                "{}: the trace has a header and no rows: nothing to plot",
                file.display()
            )));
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
