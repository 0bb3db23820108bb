//! A folder of results ([`OutDir`]): checked and locked before any work, built beside its final
//! place under a recognisable name, and swapped in whole at the end. An existing folder is
//! replaced only when it is empty or holds exactly what an earlier waylay run wrote there (its
//! manifest); a link, a file, or a folder with anything of the user's is refused.

use super::manifest::{self, MANIFEST};
use super::{parent_of, TEMP_PREFIX};
use crate::error::{CliError, CliResult};
use std::fs::File;
use std::path::{Path, PathBuf};

/// The file that marks a folder being built, so that only a killed run's leftovers are cleared.
const STAGING_MARK: &str = ".waylay-staging";

/// A folder of results being written: checked and locked before any work, built under a
/// temporary name beside its final place, and swapped in by [`OutDir::commit`].
#[derive(Debug)]
pub struct OutDir {
    target: PathBuf,
    staging: Option<tempfile::TempDir>,
    lock: Option<(File, PathBuf)>,
}

/// Why `target` cannot take the results, if it cannot: it must be absent, an empty folder, or
/// an earlier waylay output that holds nothing else.
pub fn refusal(target: &Path) -> Option<String> {
    let meta = match std::fs::symlink_metadata(target) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return None,
        Err(e) => return Some(format!("cannot be examined: {e}")),
        Ok(m) => m,
    };
    if meta.file_type().is_symlink() {
        return Some("is a symbolic link; waylay does not follow links: name the folder itself".into());
    }
    if !meta.is_dir() {
        return Some("exists and is not a folder".into());
    }
    match std::fs::read_dir(target).map(|mut entries| entries.next().is_none()) {
        Err(e) => Some(format!("cannot be read: {e}")),
        Ok(true) => None,
        Ok(false) => manifest::verify(target).err().map(|why| {
            format!("{why}; waylay replaces only a folder that holds nothing but its own output: move that out or choose another --out")
        }),
    }
}

/// Opens (creating it empty if absent) and locks the lock file, never through a link.
fn take_lock(path: &Path) -> Result<File, String> {
    use std::os::unix::fs::OpenOptionsExt;
    let file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .custom_flags(rustix::fs::OFlags::NOFOLLOW.bits() as i32)
        .open(path)
        .map_err(|e| format!("cannot write the lock {} beside it: {e}", path.display()))?;
    let meta = file.metadata().map_err(|e| e.to_string())?;
    if !meta.is_file() || meta.len() != 0 {
        return Err(format!("{} is not a waylay lock (an empty file); move it away", path.display()));
    }
    if file.try_lock().is_err() {
        return Err(format!(
            "another waylay run is writing it (lock {}); wait for it, or choose another --out",
            path.display()
        ));
    }
    Ok(file)
}

/// Removes what killed runs left under `prefix` in `parent`: folders that carry the staging mark.
fn clear_leftovers(parent: &Path, prefix: &str) {
    let Ok(entries) = std::fs::read_dir(parent) else { return };
    for e in entries.flatten() {
        let ours = e.file_name().to_string_lossy().starts_with(prefix)
            && e.file_type().is_ok_and(|t| t.is_dir())
            && std::fs::symlink_metadata(e.path().join(STAGING_MARK)).is_ok_and(|m| m.is_file());
        if ours {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

impl OutDir {
    /// Checks that `target` can take the results, locks it against another run, and starts the
    /// temporary folder. Exit code 2 when it cannot.
    pub fn prepare(target: &Path) -> CliResult<Self> {
        let bad = |why: String| CliError::Input(format!("--out {}: {why}", target.display()));
        if target.as_os_str().is_empty() {
            return Err(bad("an empty path".into()));
        }
        if let Some(why) = refusal(target) {
            return Err(bad(why));
        }
        let name = target.file_name().ok_or_else(|| bad("names no folder".into()))?;
        let parent = parent_of(target);
        std::fs::create_dir_all(&parent).map_err(|e| bad(format!("cannot create its parent: {e}")))?;
        let lock_path = parent.join(format!(".{}.waylay-lock", name.to_string_lossy()));
        let lock = take_lock(&lock_path).map_err(bad)?;
        let prefix = format!("{TEMP_PREFIX}{}-", name.to_string_lossy());
        clear_leftovers(&parent, &prefix);
        let staging = tempfile::Builder::new()
            .prefix(&prefix)
            .tempdir_in(&parent)
            .map_err(|e| bad(format!("cannot write beside it: {e}")))?;
        std::fs::write(staging.path().join(STAGING_MARK), b"")
            .map_err(|e| bad(format!("cannot write: {e}")))?;
        crate::interrupt::remove_on_interrupt(staging.path());
        crate::interrupt::remove_on_interrupt(&lock_path);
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
        self.root().join(name)
    }

    /// The final folder.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Writes the manifest and swaps the finished folder in, after checking again that what it
    /// replaces is still only waylay's (a file the user added during the run keeps it: the new
    /// results are then left under their temporary name, and the error says where).
    pub fn commit(mut self) -> CliResult<()> {
        let Some(staging) = self.staging.take() else { return Ok(()) };
        let built = staging.path().to_path_buf();
        let io = |e: std::io::Error| CliError::io(&built, e);
        std::fs::remove_file(built.join(STAGING_MARK)).map_err(io)?;
        manifest::record(&built).map_err(io)?;
        let built = staging.keep();
        crate::interrupt::keep(&built);
        if let Some(why) = refusal(&self.target) {
            return Err(CliError::Run(format!(
                "--out {}: {why}; it was left as it is, and the results are in {}",
                self.target.display(),
                built.display()
            )));
        }
        if std::fs::symlink_metadata(&self.target).is_ok() {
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
        Ok(())
    }
}

impl Drop for OutDir {
    fn drop(&mut self) {
        // Not committed: the temporary folder goes (TempDir's own drop). The lock file, which
        // this run holds and which is empty, goes too.
        if let Some((_, path)) = self.lock.take() {
            let _ = std::fs::remove_file(&path);
            crate::interrupt::keep(&path);
        }
    }
}

/// Whether `dir` is a waylay output folder that holds nothing else (for commands that add to
/// one in place, as `plot` beside its trace).
pub fn is_intact_output(dir: &Path) -> bool {
    std::fs::symlink_metadata(dir.join(MANIFEST)).is_ok() && manifest::verify(dir).is_ok()
}

/// Rewrites the manifest of an intact output folder after a command added to it.
pub fn rerecord(dir: &Path) -> CliResult<()> {
    manifest::record(dir).map_err(|e| CliError::io(dir, e))
}
