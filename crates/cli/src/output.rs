//! Writing results. Standard output goes through [`say`] (a closed pipe ends the command quietly,
//! a full disk is an error). Files are written to a temporary file beside them and renamed, with
//! the modes the umask gives. A folder of results ([`OutDir`]) is built beside its final place
//! under a recognisable name and swapped in whole at the end, under a lock: it is complete or
//! absent, never a mix of two runs.

use crate::error::{CliError, CliResult};
use std::fs::File;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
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

    /// Refuses (exit 2) a file the command reads or keeps that lies inside `target`, which is
    /// replaced whole at the end: `what` names it (`--checkpoint`, `the trace`).
    pub fn refuse_inside(target: &Path, file: &Path, what: &str) -> CliResult<()> {
        let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
        let (t, f) = (abs(target), abs(file));
        let same = |a: &Path, b: &Path| {
            a.canonicalize().ok().zip(b.canonicalize().ok()).is_some_and(|(x, y)| x == y)
        };
        let inside = f.starts_with(&t) || f.parent().is_some_and(|d| same(d, &t) || d.starts_with(&t));
        if inside {
            return Err(CliError::Input(format!(
                "{what} {} is inside --out {}, which is replaced whole when the command ends; put it beside",
                file.display(),
                target.display()
            )));
        }
        Ok(())
    }

    /// The folder being written.
    pub fn root(&self) -> PathBuf {
        self.staging.as_ref().map_or_else(|| self.target.clone(), |s| s.path().to_path_buf())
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
