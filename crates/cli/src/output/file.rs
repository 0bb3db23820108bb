//! The rules for one file waylay reads or writes outside an output folder (a checkpoint, the
//! figures beside a trace): it reads only regular files (a FIFO would block it), and it replaces
//! only a regular file that it wrote itself, never a link, a device, a FIFO, a folder or the
//! scenario it was given.

use super::staged;
use crate::error::{CliError, CliResult};
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

/// `Err` with the reason when `path` exists and is not a regular file (a link included).
pub(super) fn refuse_special(path: &Path) -> Result<(), String> {
    match std::fs::symlink_metadata(path) {
        Err(_) => Ok(()),
        Ok(m) if m.file_type().is_symlink() => {
            Err("is a symbolic link; waylay does not write through links: name the file itself".into())
        }
        Ok(m) if m.is_dir() => Err("is a folder".into()),
        Ok(m) if !m.is_file() => {
            Err("is not a regular file (a device, a FIFO or a socket); waylay replaces only regular files"
                .into())
        }
        Ok(_) => Ok(()),
    }
}

/// `Err` with the reason when `path` (a link to one is fine: reading loses nothing) is not a
/// regular file.
pub(crate) fn refuse_unreadable(path: &Path) -> Result<(), String> {
    match std::fs::metadata(path) {
        Err(e) => Err(e.to_string()),
        Ok(m) if m.is_dir() => Err("is a folder".into()),
        Ok(m) if !m.is_file() => Err("is not a regular file (a device, a FIFO or a socket)".into()),
        Ok(_) => Ok(()),
    }
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => (x.dev(), x.ino()) == (y.dev(), y.ino()),
        _ => false,
    }
}

/// Checks before any work that `path` may be replaced by what the command writes there (`what`
/// names the flag, as `--checkpoint`): absent, or a regular file that is not `keep` (the
/// scenario) whose first `max` bytes `ours` recognises as waylay's. Exit code 2 otherwise.
pub fn check_replaceable(
    path: &Path,
    what: &str,
    keep: &Path,
    max: u64,
    ours: impl Fn(&[u8]) -> bool,
) -> CliResult<()> {
    let bad = |why: &str| CliError::Input(format!("{what} {}: {why}", path.display()));
    if path.as_os_str().is_empty() {
        return Err(bad("an empty path"));
    }
    refuse_special(path).map_err(|why| bad(&why))?;
    if std::fs::symlink_metadata(path).is_err() {
        return probe_writable(path).map_err(|why| bad(&why));
    }
    if same_file(path, keep) {
        return Err(bad("is the scenario itself; name another file"));
    }
    let head = read_head(path, max).ok();
    if !head.as_deref().is_some_and(ours) {
        return Err(bad("exists and was not written by waylay for this; waylay replaces only its own files: move it or name another"));
    }
    probe_writable(path).map_err(|why| bad(&why))
}

/// The first `max` bytes of the regular file `path`.
fn read_head(path: &Path, max: u64) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let mut head = Vec::new();
    std::fs::File::open(path)?.take(max).read_to_end(&mut head)?;
    Ok(head)
}

/// Whether a file can be created beside `path` (its folder exists or can be made, and is writable).
fn probe_writable(path: &Path) -> Result<(), String> {
    let dir = super::parent_of(path);
    std::fs::create_dir_all(&dir).map_err(|e| format!("its folder cannot be made: {e}"))?;
    tempfile::Builder::new()
        .prefix(super::TEMP_PREFIX)
        .tempfile_in(&dir)
        .map(drop)
        .map_err(|e| format!("cannot be written there: {e}"))
}

/// Writes `bytes` to the first of `path`, `path-2`, `path-3`, ... (the number before the
/// extension) that names nothing yet, never replacing anything; returns the path written.
pub fn write_new(path: &Path, bytes: &[u8]) -> CliResult<PathBuf> {
    let stem = path.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    let ext = path.extension().map(|e| format!(".{}", e.to_string_lossy())).unwrap_or_default();
    let mut tmp = staged(path, bytes)?;
    for n in 1..=1000u32 {
        let name = if n == 1 { format!("{stem}{ext}") } else { format!("{stem}-{n}{ext}") };
        let candidate = path.with_file_name(name);
        match tmp.persist_noclobber(&candidate) {
            Ok(_) => return Ok(candidate),
            Err(e) if e.error.kind() == std::io::ErrorKind::AlreadyExists => tmp = e.file,
            Err(e) => return Err(CliError::io(&candidate, e.error)),
        }
    }
    Err(CliError::Run(format!("{}: a thousand files of that name exist already", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn write_new_never_replaces() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("victim-checkpoint.json");
        std::fs::write(&p, "mine").unwrap();
        let written = write_new(&p, b"state").unwrap();
        assert_eq!(written, dir.path().join("victim-checkpoint-2.json"));
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "mine");
        assert_eq!(std::fs::read_to_string(&written).unwrap(), "state");
    }

    #[test]
    fn only_waylays_regular_files_are_replaceable() {
        let dir = tempfile::tempdir().unwrap();
        let scenario = dir.path().join("s.toml");
        std::fs::write(&scenario, "[robot]\n").unwrap();
        let ours = |t: &[u8]| t.starts_with(b"{\"format\"");
        let err = |p: &Path| {
            check_replaceable(p, "--checkpoint", &scenario, 1 << 20, ours).unwrap_err().to_string()
        };
        assert!(err(&scenario).contains("is the scenario itself"));
        std::fs::write(dir.path().join("notes"), "n").unwrap();
        assert!(err(&dir.path().join("notes")).contains("was not written by waylay"));
        std::os::unix::fs::symlink("notes", dir.path().join("link")).unwrap();
        assert!(err(&dir.path().join("link")).contains("symbolic link"));
        assert!(err(Path::new("/dev/null")).contains("not a regular file"));
        std::fs::write(dir.path().join("c.json"), "{\"format\":3}").unwrap();
        assert!(
            check_replaceable(&dir.path().join("c.json"), "--checkpoint", &scenario, 1 << 20, ours).is_ok()
        );
        assert!(
            check_replaceable(&dir.path().join("new.json"), "--checkpoint", &scenario, 1 << 20, ours).is_ok()
        );
    }
}
