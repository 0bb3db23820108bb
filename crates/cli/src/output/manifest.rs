//! The manifest of an output folder: every file waylay wrote there, with its size and SHA-256.
//! A later run replaces the folder only when the manifest is waylay's and the folder holds
//! exactly what it lists: a file added, changed, linked or of another kind is the user's, and
//! the folder is refused. A marker that merely claims to be waylay's proves nothing.

use std::fmt::Write as _;
use std::fs::File;
use std::io::Read;
use std::path::{Path, PathBuf};
use waylay_core::tune::digest::Hasher;

/// The manifest's file name in an output folder.
pub const MANIFEST: &str = ".waylay-output";

/// The manifest's first line; anything else is not waylay's manifest.
const HEADER: &str =
    "waylay output folder 1: the files waylay wrote here, as SHA-256 and size; it replaces this folder only while it holds exactly these";

/// The largest manifest read (bytes).
const MAX_MANIFEST_BYTES: u64 = 1 << 20;

/// One file of the folder: its path relative to the folder (`/`-separated), size and digest.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Entry {
    path: String,
    size: u64,
    sha256: String,
}

/// Why a folder cannot be replaced, in words for the user.
pub type Refusal = String;

fn sha256_of(path: &Path) -> std::io::Result<(u64, String)> {
    let mut file = File::open(path)?;
    let (mut hasher, mut buf, mut size) = (Hasher::default(), vec![0u8; 1 << 16], 0u64);
    loop {
        let n = file.read(&mut buf)?;
        if n == 0 {
            break;
        }
        hasher.update(&buf[..n]);
        size += n as u64;
    }
    Ok((size, hasher.finish()))
}

/// Every entry below `dir` (the manifest excepted) as `(relative path, kind)`, without following
/// a link; folders are walked, not listed.
fn walk(dir: &Path) -> std::io::Result<Vec<(String, std::fs::FileType, PathBuf)>> {
    let mut out = Vec::new();
    let mut pending = vec![(dir.to_path_buf(), String::new())];
    while let Some((at, rel)) = pending.pop() {
        for entry in std::fs::read_dir(&at)? {
            let entry = entry?;
            let name = entry.file_name().to_string_lossy().into_owned();
            let rel = if rel.is_empty() { name } else { format!("{rel}/{name}") };
            let kind = entry.file_type()?;
            if kind.is_dir() {
                pending.push((entry.path(), rel));
            } else if rel != MANIFEST {
                out.push((rel, kind, entry.path()));
            }
        }
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    Ok(out)
}

/// Writes the manifest of `dir`, which waylay has just filled: every regular file in it.
pub fn record(dir: &Path) -> std::io::Result<()> {
    std::fs::write(dir.join(MANIFEST), text_of(dir)?)
}

/// The text of the manifest of `dir`: the header and a line for every regular file below it.
fn text_of(dir: &Path) -> std::io::Result<String> {
    let mut text = format!("{HEADER}\n");
    for (rel, kind, path) in walk(dir)? {
        if !kind.is_file() {
            return Err(std::io::Error::other(format!("{rel} is not a regular file")));
        }
        let (size, sha256) = sha256_of(&path)?;
        let _ = writeln!(text, "{sha256} {size} {rel}");
    }
    Ok(text)
}

/// Writes `text` as the manifest of `dir` in one rename, from the file `via` on the same file
/// system outside `dir`: a run killed meanwhile leaves the old manifest or the new, whole.
pub fn put(dir: &Path, text: &str, via: &Path) -> std::io::Result<()> {
    std::fs::write(via, text)?;
    std::fs::rename(via, dir.join(MANIFEST))
}

/// Lists in the manifest of the intact output `dir` the files below `incoming` too, under the
/// same names, beside the versions it lists: while they move in one by one, `dir` holds only
/// what its manifest lists. `via` as for [`put`]. Returns the manifest's text for once they
/// are in (their lines, and its own for the files they do not replace), for [`put`] then:
/// what `dir` held before is not hashed again.
pub fn widen(dir: &Path, incoming: &Path, via: &Path) -> std::io::Result<String> {
    let old = std::fs::read_to_string(dir.join(MANIFEST))?;
    let new = text_of(incoming)?;
    let new_lines: Vec<&str> = new.lines().skip(1).collect();
    let paths: Vec<String> = new_lines.iter().filter_map(|l| parse_line(l)).map(|e| e.path).collect();
    let (mut during, mut after) = (old.clone(), format!("{HEADER}\n"));
    for line in old.lines().skip(1).filter(|l| parse_line(l).is_some_and(|e| !paths.contains(&e.path))) {
        after += &format!("{line}\n");
    }
    for line in new_lines {
        during += &format!("{line}\n");
        after += &format!("{line}\n");
    }
    put(dir, &during, via)?;
    Ok(after)
}

fn parse(text: &str) -> Option<Vec<Entry>> {
    let mut lines = text.lines();
    if lines.next()? != HEADER {
        return None;
    }
    lines.map(parse_line).collect()
}

fn parse_line(line: &str) -> Option<Entry> {
    let (sha256, rest) = line.split_once(' ')?;
    let (size, path) = rest.split_once(' ')?;
    let hex = sha256.len() == 64 && sha256.bytes().all(|b| b.is_ascii_hexdigit());
    let size = size.parse().ok().filter(|_| hex)?;
    Some(Entry { path: path.to_string(), size, sha256: sha256.into() })
}

/// The manifest of `dir`, when it is a regular file in waylay's format.
fn read(dir: &Path) -> Result<Vec<Entry>, Refusal> {
    let path = dir.join(MANIFEST);
    let not_ours = || format!("its {MANIFEST} was not written by waylay");
    let meta = std::fs::symlink_metadata(&path)
        .map_err(|_| "is not empty and is not a waylay output folder".to_string())?;
    if !meta.is_file() || meta.len() > MAX_MANIFEST_BYTES {
        return Err(not_ours());
    }
    let text = std::fs::read_to_string(&path).map_err(|_| not_ours())?;
    parse(&text).ok_or_else(not_ours)
}

/// Checks that `dir` holds only what its manifest lists, unchanged: `Err` names the first thing
/// in it that waylay did not write.
pub fn verify(dir: &Path) -> Result<(), Refusal> {
    let entries = read(dir)?;
    // A file may be listed twice, as it was and as it will be, while a command replaces it.
    let listed = |rel: &str, size: u64, sha256: &str| {
        entries.iter().any(|e| e.path == rel && (e.size, e.sha256.as_str()) == (size, sha256))
    };
    let found = walk(dir).map_err(|e| format!("cannot be read: {e}"))?;
    for (rel, kind, path) in found {
        if kind.is_symlink() {
            return Err(format!("holds {rel}, a symbolic link waylay did not make"));
        }
        if !kind.is_file() {
            return Err(format!("holds {rel}, which is not a regular file"));
        }
        if !entries.iter().any(|e| e.path == rel) {
            return Err(format!("holds {rel}, which waylay did not write"));
        }
        let (size, sha256) = sha256_of(&path).map_err(|e| format!("{rel} cannot be read: {e}"))?;
        if !listed(&rel, size, &sha256) {
            return Err(format!("{rel} was changed after waylay wrote it"));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn filled() -> tempfile::TempDir {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("trace.csv"), "t,x\n0,1\n").unwrap();
        std::fs::create_dir(dir.path().join("figures")).unwrap();
        std::fs::write(dir.path().join("figures/xy.svg"), "<svg/>").unwrap();
        record(dir.path()).unwrap();
        dir
    }

    #[test]
    fn a_folder_as_waylay_wrote_it_verifies() {
        let dir = filled();
        assert_eq!(verify(dir.path()), Ok(()));
        let text = std::fs::read_to_string(dir.path().join(MANIFEST)).unwrap();
        // sha256("<svg/>") and sha256("t,x\n0,1\n"), by `sha256sum`.
        assert!(text
            .contains("d4dc56669143034f31aa309635d4113d9ad76a02b1739da22c965ed2049be9e6 6 figures/xy.svg"));
        assert!(text.contains("2236b4989592e6ce72adf96ba645c7a1b486744aca25334c60217c4d1da992d7 8 trace.csv"));
        assert_eq!(text.lines().count(), 3, "{text}");
    }

    #[test]
    fn an_added_changed_or_linked_file_is_the_users() {
        let dir = filled();
        std::fs::write(dir.path().join("notes.txt"), "n").unwrap();
        assert_eq!(verify(dir.path()), Err("holds notes.txt, which waylay did not write".into()));

        let dir = filled();
        std::fs::write(dir.path().join("trace.csv"), "t,x\n0,2\n").unwrap();
        assert_eq!(verify(dir.path()), Err("trace.csv was changed after waylay wrote it".into()));

        let dir = filled();
        std::os::unix::fs::symlink("/etc/hostname", dir.path().join("figures/link")).unwrap();
        assert!(verify(dir.path()).unwrap_err().contains("symbolic link"));
    }

    #[test]
    fn a_hand_written_marker_proves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("important.txt"), "keep").unwrap();
        std::fs::write(dir.path().join(MANIFEST), "written by waylay\n").unwrap();
        assert_eq!(verify(dir.path()), Err(format!("its {MANIFEST} was not written by waylay")));
    }

    #[test]
    fn a_file_listed_as_it_was_and_as_it_will_be_verifies_as_either_only() {
        let dir = filled();
        let (incoming, via) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
        std::fs::write(incoming.path().join("trace.csv"), "t,x\n0,2\n").unwrap();
        let after = widen(dir.path(), incoming.path(), &via.path().join("next")).unwrap();
        assert_eq!(verify(dir.path()), Ok(()), "as it was");
        std::fs::write(dir.path().join("trace.csv"), "t,x\n0,2\n").unwrap();
        assert_eq!(verify(dir.path()), Ok(()), "as it will be");
        std::fs::write(dir.path().join("trace.csv"), "t,x\n0,3\n").unwrap();
        assert_eq!(verify(dir.path()), Err("trace.csv was changed after waylay wrote it".into()));
        // Once the incoming version is in, the manifest lists what is there, once.
        std::fs::write(dir.path().join("trace.csv"), "t,x\n0,2\n").unwrap();
        put(dir.path(), &after, &via.path().join("next")).unwrap();
        let text = std::fs::read_to_string(dir.path().join(MANIFEST)).unwrap();
        assert_eq!(text.lines().filter(|l| l.ends_with(" trace.csv")).count(), 1);
        assert_eq!(verify(dir.path()), Ok(()));
    }

    #[test]
    fn a_deleted_file_loses_nothing() {
        let dir = filled();
        std::fs::remove_file(dir.path().join("trace.csv")).unwrap();
        assert_eq!(verify(dir.path()), Ok(()));
    }
}
