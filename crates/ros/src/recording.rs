//! The node's `--record FILE`: an MCAP file of what it heard and sent, written under a
//! temporary name beside the file and renamed over it at the end, and only ever over an MCAP
//! file that waylay wrote (anything else at that name is refused before the node starts).

use std::io::Read;
use std::path::Path;
use tempfile::NamedTempFile;
use waylay_ros_msgs::McapWriter;

/// A recording in progress.
pub type Recording = McapWriter<NamedTempFile>;

/// Why `path` may not receive a recording, if it may not.
pub fn refusal(path: &Path) -> Option<String> {
    let shown = path.display();
    let Ok(meta) = std::fs::symlink_metadata(path) else { return None };
    if meta.file_type().is_symlink() {
        return Some(format!("--record {shown}: is a symbolic link; name the file itself"));
    }
    if !meta.is_file() {
        return Some(format!(
            "--record {shown}: is not a regular file; waylay replaces only its own recordings"
        ));
    }
    let mut head = Vec::new();
    let read = std::fs::File::open(path).and_then(|f| f.take(256).read_to_end(&mut head));
    if read.is_err() || !waylay_ros_msgs::is_waylay_recording(&head) {
        return Some(format!(
            "--record {shown}: exists and is not a recording waylay wrote: move it or name another"
        ));
    }
    None
}

/// A temporary file beside `path` for its recording, `path` checked first.
pub fn temporary(path: &Path) -> Result<NamedTempFile, String> {
    if let Some(why) = refusal(path) {
        return Err(why);
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    let name = path.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let tmp = tempfile::Builder::new()
        .prefix(&format!(".waylay-partial-{name}-"))
        .tempfile_in(&dir)
        .map_err(|e| format!("--record {}: cannot write in {}: {e}", path.display(), dir.display()))?;
    // Should the node be killed or lose power, what it had written of the recording stays
    // under this name: the user is told where.
    eprintln!(
        "waylay-ros: recording into {} until the node stops, then {}",
        tmp.path().display(),
        path.display()
    );
    Ok(tmp)
}

/// Starts a recording for `path`.
pub fn start(path: &Path) -> Result<Recording, String> {
    McapWriter::new(temporary(path)?)
}

/// Puts the finished recording `tmp` at `path`, checked again: nothing that appeared there
/// meanwhile is replaced unless it is waylay's.
pub fn persist(tmp: NamedTempFile, path: &Path) -> Result<(), String> {
    if let Some(why) = refusal(path) {
        return Err(why);
    }
    tmp.persist(path).map(drop).map_err(|e| format!("--record {}: {}", path.display(), e.error))
}

/// Finishes the recording and puts it at `path`.
pub fn finish(r: Recording, path: &Path) -> Result<(), String> {
    persist(r.finish()?, path)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A recording is written beside its file, under a name that says whose it is, and only
    /// the rename at the end puts it at the file.
    #[test]
    fn a_recording_in_progress_is_named_after_its_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.mcap");
        let tmp = temporary(&path).unwrap();
        let name = tmp.path().file_name().unwrap().to_string_lossy().into_owned();
        assert!(name.starts_with(".waylay-partial-run.mcap-"), "{name}");
        assert_eq!(tmp.path().parent(), Some(dir.path()));
        assert!(!path.exists());
        persist(tmp, &path).unwrap();
        assert!(path.is_file());
    }
}
