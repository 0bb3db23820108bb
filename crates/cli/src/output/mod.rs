//! Writing results. Standard output goes through [`say`] (a closed pipe ends the command quietly,
//! a full disk is an error). Files are written to a temporary file beside them and renamed, with
//! the modes the umask gives, and replace only a regular file: never a link, a device, a FIFO or
//! a folder. A folder of results ([`OutDir`]) is built beside its final place under a
//! recognisable name and swapped in whole at the end, under a lock: it is complete or absent,
//! never a mix of two runs, and it replaces only what waylay wrote.

mod file;
mod lock;
mod manifest;
mod out_dir;

pub(crate) use file::refuse_unreadable;
pub use file::{check_replaceable, write_new};
pub use lock::PathLock;
pub use out_dir::OutDir;

use crate::error::{CliError, CliResult};
use std::fs::File;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
pub use waylay_core::sim::{trace_row as row, RunSummary, TRACE_COLUMNS};

/// Prints `text` on standard output.
pub fn say(text: &str) -> CliResult<()> {
    let mut out = std::io::stdout().lock();
    let written = out.write_all(text.as_bytes()).and_then(|()| out.flush());
    written.map_err(|e| match e.kind() {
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

/// The prefix of the temporary files and folders that become `name`: `.waylay-partial-NAME-`.
pub(crate) fn temp_prefix(name: &std::ffi::OsStr) -> String {
    format!("{TEMP_PREFIX}{}-", name.to_string_lossy())
}

pub(crate) fn parent_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// An empty temporary file beside `path` (its folder made if need be), named after it
/// (`.waylay-partial-NAME-*`, so that what a killed run leaves says whose it is), mode `0666`
/// less the umask, for content too large to hold in memory; [`persist`] puts it at `path`.
pub fn temporary(path: &Path) -> CliResult<tempfile::NamedTempFile> {
    use std::os::unix::fs::PermissionsExt;
    let dir = parent_of(path);
    std::fs::create_dir_all(&dir).map_err(|e| CliError::io(&dir, e))?;
    tempfile::Builder::new()
        .prefix(&temp_prefix(path.file_name().unwrap_or_default()))
        .permissions(std::fs::Permissions::from_mode(0o666))
        .tempfile_in(&dir)
        .map_err(|e| CliError::io(&dir, e))
}

/// Renames the written temporary file `tmp` to `path`, under [`write_atomic`]'s rule: what
/// `path` names, if anything, must be a regular file.
pub fn persist(tmp: tempfile::NamedTempFile, path: &Path) -> CliResult<()> {
    file::refuse_special(path).map_err(|why| CliError::Run(format!("{}: {why}", path.display())))?;
    tmp.as_file().sync_all().map_err(|e| CliError::io(path, e))?;
    tmp.persist(path).map_err(|e| CliError::io(path, e.error))?;
    Ok(())
}

fn staged(path: &Path, bytes: &[u8]) -> CliResult<tempfile::NamedTempFile> {
    let mut tmp = temporary(path)?;
    tmp.write_all(bytes).map_err(|e| CliError::io(path, e))?;
    tmp.as_file().sync_all().map_err(|e| CliError::io(path, e))?;
    Ok(tmp)
}

/// Writes `bytes` to `path` atomically (a temporary file beside it, then a rename), with the
/// mode `0666` less the umask. What `path` names, if anything, must be a regular file: a link,
/// a device, a FIFO or a folder there is an error, and is left as it is.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> CliResult<()> {
    write_atomic_checked(path, bytes, || Ok(()))
}

/// [`write_atomic`], `check` run once the bytes are written and synced beside `path`, just
/// before the rename: what it finds at `path` then holds but for the rename's own instant.
pub fn write_atomic_checked(
    path: &Path,
    bytes: &[u8],
    check: impl FnOnce() -> CliResult<()>,
) -> CliResult<()> {
    file::refuse_special(path).map_err(|why| CliError::Run(format!("{}: {why}", path.display())))?;
    let tmp = staged(path, bytes)?;
    check()?;
    tmp.persist(path).map_err(|e| CliError::io(path, e.error))?;
    Ok(())
}

/// Reads a text file of at most `max` bytes; the error names the file.
pub fn read_bounded(path: &Path, max: u64, what: &str) -> CliResult<String> {
    file::refuse_unreadable(path)
        .map_err(|why| CliError::Input(format!("{}: cannot read the {what}: {why}", path.display())))?;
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
