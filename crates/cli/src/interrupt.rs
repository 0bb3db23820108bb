//! Ctrl-C and SIGTERM. A command that can stop itself cleanly (a tune, which saves its state)
//! asks for the [`cancel_flag`] and polls it; for every other command the signal removes the
//! output folder being built and its lock, so that no `.waylay-partial-*` is left, and exits
//! with 130.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, OnceLock, PoisonError};

static CANCEL: OnceLock<Arc<AtomicBool>> = OnceLock::new();
static STOPS_ITSELF: AtomicBool = AtomicBool::new(false);
static LEFTOVERS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// The exit code of a command ended by a signal it does not handle itself (128 + SIGINT).
const INTERRUPTED: i32 = 130;

fn on_signal() {
    if let Some(flag) = CANCEL.get() {
        flag.store(true, Ordering::SeqCst);
    }
    if STOPS_ITSELF.load(Ordering::SeqCst) {
        return;
    }
    let paths = LEFTOVERS.lock().unwrap_or_else(PoisonError::into_inner).clone();
    for path in paths {
        // Workers may still be adding files: a second pass takes what the first missed.
        for _ in 0..3 {
            let gone =
                if path.is_dir() { std::fs::remove_dir_all(&path) } else { std::fs::remove_file(&path) };
            if gone.is_ok() || !path.exists() {
                break;
            }
        }
    }
    let _ = std::io::Write::write_all(&mut std::io::stderr(), b"error: interrupted; nothing was written\n");
    std::process::exit(INTERRUPTED);
}

/// Installs the handler once for the process (a second call does nothing).
pub fn install() {
    let _ = flag();
}

/// The flag, installing the handler the first time.
fn flag() -> &'static Arc<AtomicBool> {
    CANCEL.get_or_init(|| {
        // Fails only when a handler is already installed: then that one is in charge.
        let _ = ctrlc::set_handler(on_signal);
        Arc::new(AtomicBool::new(false))
    })
}

/// The flag a signal sets, for a command that stops itself when it is set (the signal then
/// neither removes anything nor exits).
pub fn cancel_flag() -> Arc<AtomicBool> {
    STOPS_ITSELF.store(true, Ordering::SeqCst);
    Arc::clone(flag())
}

/// Removes `path` if a signal ends the command before [`keep`] is called for it.
pub fn remove_on_interrupt(path: &Path) {
    LEFTOVERS.lock().unwrap_or_else(PoisonError::into_inner).push(path.to_path_buf());
}

/// `path` is no longer the signal's to remove.
pub fn keep(path: &Path) {
    LEFTOVERS.lock().unwrap_or_else(PoisonError::into_inner).retain(|p| p != path);
}
