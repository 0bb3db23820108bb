//! The lock beside a path waylay writes for the length of a command (an `--out` folder, a
//! `--checkpoint`): `.NAME.waylay-lock`, an empty file held with an advisory lock, which the
//! system releases when the process ends however it ends. A second run that would write the
//! same path is refused before any work, instead of replacing the first one's results.

use std::fs::File;
use std::path::{Path, PathBuf};

/// The lock of one written path, held until dropped; the empty lock file goes then (and on a
/// signal).
#[derive(Debug)]
pub struct PathLock {
    _file: File,
    path: PathBuf,
}

impl PathLock {
    /// Takes the lock of `target` (its file, `.NAME.waylay-lock`, beside it in `parent`).
    /// `flag` names what the user would choose instead (`--out`, `--checkpoint`).
    pub fn take(parent: &Path, name: &std::ffi::OsStr, flag: &str) -> Result<Self, String> {
        let path = parent.join(format!(".{}.waylay-lock", name.to_string_lossy()));
        let file = open_and_lock(&path, flag)?;
        crate::interrupt::remove_on_interrupt(&path);
        Ok(Self { _file: file, path })
    }
}

impl Drop for PathLock {
    fn drop(&mut self) {
        // The file this run holds is empty: nothing of anyone's goes with it.
        let _ = std::fs::remove_file(&self.path);
        crate::interrupt::keep(&self.path);
    }
}

/// Opens (creating it empty if absent) and locks the lock file, never through a link.
fn open_and_lock(path: &Path, flag: &str) -> Result<File, String> {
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
            "another waylay run is writing it (lock {}); wait for it, or choose another {flag}",
            path.display()
        ));
    }
    Ok(file)
}
