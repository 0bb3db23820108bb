//! A folder of results ([`OutDir`]): checked and locked before any work, built beside its final
//! place under a recognisable name, and swapped in whole at the end. An existing folder is
//! replaced only when it is empty or holds exactly what an earlier waylay run wrote there (its
//! manifest); a link, a file, or a folder with anything of the user's is refused.

use super::lock::PathLock;
use super::manifest::{self, MANIFEST};
use super::{parent_of, temp_prefix};
use crate::error::{CliError, CliResult};
use std::path::{Path, PathBuf};

/// The file that marks a folder being built, so that only a killed run's leftovers are cleared.
const STAGING_MARK: &str = ".waylay-staging";

/// A folder of results being written: checked and locked before any work, built under a
/// temporary name beside its final place, and swapped in by [`OutDir::commit`].
#[derive(Debug)]
pub struct OutDir {
    target: PathBuf,
    staging: Option<tempfile::TempDir>,
    lock: Option<PathLock>,
    /// The name prefix of what this target's runs build beside it, which [`clear_leftovers`]
    /// clears once marked.
    leftovers: String,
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

/// The length of the random part of a temporary folder's name, after its target's prefix.
const SUFFIX: usize = 6;

/// Whether `name` is a temporary folder of the target whose folders are named `prefix` and
/// [`SUFFIX`] letters or digits: `tb3-10hz`'s (`.waylay-partial-tb3-10hz-` and its own six)
/// are not `tb3`'s, though they start with `tb3`'s prefix.
fn is_one_of(name: &str, prefix: &str) -> bool {
    name.strip_prefix(prefix)
        .is_some_and(|rest| rest.len() == SUFFIX && rest.bytes().all(|b| b.is_ascii_alphanumeric()))
}

/// Removes what killed runs left under `prefix` in `parent`: folders of this target that carry
/// the mark, and empty ones (a run killed between making a folder and marking it, or between
/// removing its mark and the folder); the caller holds the target's lock, so no run is
/// building them.
fn clear_leftovers(parent: &Path, prefix: &str) {
    let Ok(entries) = std::fs::read_dir(parent) else { return };
    for e in entries.flatten() {
        let ours =
            is_one_of(&e.file_name().to_string_lossy(), prefix) && e.file_type().is_ok_and(|t| t.is_dir());
        if !ours {
            continue;
        }
        if std::fs::symlink_metadata(e.path().join(STAGING_MARK)).is_ok_and(|m| m.is_file()) {
            let _ = remove_marked(&e.path());
        } else {
            // Only an empty folder goes: `remove_dir` refuses any other.
            let _ = std::fs::remove_dir(e.path());
        }
    }
}

impl OutDir {
    /// Checks that `target` can take the results, locks it against another run, and starts the
    /// temporary folder. Exit code 2 when it cannot.
    pub fn prepare(target: &Path) -> CliResult<Self> {
        Self::prepare_as(target, "--out")
    }

    /// [`OutDir::prepare`], its messages naming `target` as `what` (`--out`, or "the trace's
    /// folder" for `plot` beside its trace).
    pub fn prepare_as(target: &Path, what: &str) -> CliResult<Self> {
        let bad = |why: String| CliError::Input(format!("{what} {}: {why}", target.display()));
        if target.as_os_str().is_empty() {
            return Err(bad("an empty path".into()));
        }
        if let Some(why) = refusal(target) {
            return Err(bad(why));
        }
        Self::begin(target, what)
    }

    /// For a command that adds to the waylay output `dir` in place ([`OutDir::add_to_target`]):
    /// `None` when `dir` is not an intact one (no manifest, or something it does not list), else
    /// it prepared as [`OutDir::prepare_as`] would, without hashing it a second time.
    pub fn into_intact(dir: &Path, what: &str) -> CliResult<Option<Self>> {
        if !is_intact_output(dir) {
            return Ok(None);
        }
        let target = dir.canonicalize().map_err(|e| CliError::io(dir, e))?;
        Self::begin(&target, what).map(Some)
    }

    /// Locks `target`, a folder that may take the results, clears what killed runs for it
    /// left, and starts the marked temporary folder beside it.
    fn begin(target: &Path, what: &str) -> CliResult<Self> {
        let bad = |why: String| CliError::Input(format!("{what} {}: {why}", target.display()));
        let name = target.file_name().ok_or_else(|| bad("names no folder".into()))?;
        let parent = parent_of(target);
        std::fs::create_dir_all(&parent).map_err(|e| bad(format!("cannot create its parent: {e}")))?;
        let lock = PathLock::take(&parent, name, "--out").map_err(bad)?;
        let prefix = temp_prefix(name);
        clear_leftovers(&parent, &prefix);
        let staging = tempfile::Builder::new()
            .prefix(&prefix)
            .rand_bytes(SUFFIX)
            .tempdir_in(&parent)
            .map_err(|e| bad(format!("cannot write beside it: {e}")))?;
        mark(staging.path()).map_err(|e| bad(format!("cannot write: {e}")))?;
        crate::interrupt::remove_on_interrupt(staging.path());
        let (target, staging, lock) = (target.to_path_buf(), Some(staging), Some(lock));
        Ok(Self { target, staging, lock, leftovers: prefix })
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
        // The mark stays, listed in the manifest, until the folder is in place: a run killed at
        // any moment leaves the target whole and beside it only marked folders, which the next
        // run for the target clears.
        manifest::record(&built).map_err(|e| CliError::io(&built, e))?;
        let built = staging.keep();
        crate::interrupt::keep(&built);
        if let Some(why) = refusal(&self.target) {
            // Unmarked, the results stay where the message says they are.
            let _ = std::fs::remove_file(built.join(STAGING_MARK));
            return Err(CliError::Run(format!(
                "--out {}: {why}; it was left as it is, and the results are in {}",
                self.target.display(),
                built.display()
            )));
        }
        if std::fs::symlink_metadata(&self.target).is_ok() {
            self.replace_with(&built)?;
        } else {
            std::fs::rename(&built, &self.target).map_err(|e| CliError::io(&self.target, e))?;
        }
        let _ = std::fs::remove_file(self.target.join(STAGING_MARK));
        Ok(())
    }

    /// Puts `built` in the place of the earlier output at the target, then removes that one.
    /// Where the system exchanges two names at once (Linux's `renameat2`, macOS's
    /// `renameatx_np`), the target names a whole output at every instant; elsewhere the earlier
    /// one first moves into a marked folder beside it. Either way the earlier output is marked
    /// before it is removed, so that a run killed while removing a large one leaves only what
    /// the next run for this target clears.
    fn replace_with(&self, built: &Path) -> CliResult<()> {
        let retired = match exchange(built, &self.target) {
            Ok(()) => built.to_path_buf(),
            Err(_) => self.move_aside(built)?,
        };
        let _ = mark(&retired);
        let _ = remove_marked(&retired);
        Ok(())
    }

    /// Without an exchange: the earlier output moves into a marked folder beside the target,
    /// and `built` takes its place. Returns that folder.
    fn move_aside(&self, built: &Path) -> CliResult<PathBuf> {
        let err = |e: std::io::Error| CliError::io(&self.target, e);
        let aside = tempfile::Builder::new()
            .prefix(&self.leftovers)
            .rand_bytes(SUFFIX)
            .tempdir_in(parent_of(&self.target))
            .map_err(err)?
            .keep();
        mark(&aside).map_err(err)?;
        std::fs::rename(&self.target, aside.join("old")).map_err(err)?;
        std::fs::rename(built, &self.target).map_err(err)?;
        Ok(aside)
    }

    /// For a command that adds files (no folders) to the intact output at the target (`plot`
    /// beside its trace), in place rather than swapped, since a shell may stand in it: the manifest lists
    /// both versions of each file replaced, the files built beside move in one rename each,
    /// then the manifest lists what is there. Each manifest comes by a rename from the marked
    /// folder the files were built in, so that a run killed at any moment leaves the target a
    /// folder that verifies, and beside it only what the next run for it clears.
    pub fn add_to_target(mut self) -> CliResult<()> {
        let Some(staging) = self.staging.take() else { return Ok(()) };
        let (built, target) = (staging.path(), self.target.as_path());
        let io = |e: std::io::Error| CliError::io(target, e);
        // Each manifest is written in the marked folder, then renamed into the target.
        let next = built.join(MANIFEST);
        let after = manifest::widen(target, built, &next).map_err(io)?;
        for e in std::fs::read_dir(built).map_err(io)? {
            let name = e.map_err(io)?.file_name();
            if name != STAGING_MARK {
                std::fs::rename(built.join(&name), target.join(&name)).map_err(io)?;
            }
        }
        manifest::put(target, &after, &next).map_err(io)?;
        let _ = remove_marked(&staging.keep());
        Ok(())
    }
}

/// Marks `dir` as a folder waylay is building or removing ([`clear_leftovers`]).
fn mark(dir: &Path) -> std::io::Result<()> {
    std::fs::write(dir.join(STAGING_MARK), b"")
}

/// Removes the marked folder `dir`, its mark last: a run killed meanwhile leaves it marked,
/// where `remove_dir_all` may take the mark first.
fn remove_marked(dir: &Path) -> std::io::Result<()> {
    for e in std::fs::read_dir(dir)? {
        let e = e?;
        if e.file_name() == STAGING_MARK {
            continue;
        }
        if e.file_type()?.is_dir() {
            std::fs::remove_dir_all(e.path())?;
        } else {
            std::fs::remove_file(e.path())?;
        }
    }
    match std::fs::remove_file(dir.join(STAGING_MARK)) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(e),
        _ => {}
    }
    std::fs::remove_dir(dir)
}

/// Exchanges the names `a` and `b` at once, both of which exist.
#[cfg(any(target_os = "linux", target_os = "android", target_vendor = "apple"))]
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    use rustix::fs::{renameat_with, RenameFlags, CWD};
    renameat_with(CWD, a, CWD, b, RenameFlags::EXCHANGE).map_err(std::io::Error::from)
}

/// No atomic exchange on this system: [`OutDir::replace_with`] moves the earlier output aside.
#[cfg(not(any(target_os = "linux", target_os = "android", target_vendor = "apple")))]
fn exchange(_: &Path, _: &Path) -> std::io::Result<()> {
    Err(std::io::ErrorKind::Unsupported.into())
}

impl Drop for OutDir {
    fn drop(&mut self) {
        // Not committed: the temporary folder goes, its mark last, and then the lock.
        if let Some(staging) = self.staging.take() {
            let _ = remove_marked(&staging.keep());
        }
        drop(self.lock.take());
    }
}

/// Whether `dir` is a waylay output folder that holds nothing else.
fn is_intact_output(dir: &Path) -> bool {
    std::fs::symlink_metadata(dir.join(MANIFEST)).is_ok() && manifest::verify(dir).is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A folder at `path` holding `name`, as waylay writes one.
    fn output(path: &Path, name: &str) {
        std::fs::create_dir_all(path).unwrap();
        std::fs::write(path.join(name), name).unwrap();
        manifest::record(path).unwrap();
    }

    #[test]
    fn a_targets_folders_are_its_prefix_and_six_letters_or_digits() {
        let run = ".waylay-partial-run-";
        assert!(is_one_of(".waylay-partial-run-aZ09xy", run));
        // `run-2`'s, `run-abcdef`'s and names tempfile does not make are not `run`'s.
        for other in [
            ".waylay-partial-run-2-aZ09xy",
            ".waylay-partial-run-abcdef-aZ09xy",
            ".waylay-partial-run-aZ09x",
            ".waylay-partial-run-aZ.09x",
        ] {
            assert!(!is_one_of(other, run), "{other}");
        }
    }

    /// Where names cannot be exchanged at once, the earlier output waits in a marked folder of
    /// the target's, which the next run clears should this one be killed before removing it.
    #[test]
    fn moved_aside_the_earlier_output_is_marked_and_the_new_one_in_place() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("run");
        output(&target, "old.csv");
        let out = OutDir::prepare(&target).unwrap();
        let built = dir.path().join("built");
        output(&built, "new.csv");
        let aside = out.move_aside(&built).unwrap();
        assert!(target.join("new.csv").exists() && !built.exists());
        assert!(aside.join("old/old.csv").exists() && aside.join(STAGING_MARK).is_file());
        assert!(is_one_of(&aside.file_name().unwrap().to_string_lossy(), &out.leftovers));
        clear_leftovers(dir.path(), &out.leftovers);
        assert!(!aside.exists());
    }
}
