//! Long computations off the caller's thread: the GIL is released, the caller's thread waits
//! for the result and checks for Ctrl-C every 20 ms meanwhile, and on it sets the computation's cancel flag, waits for it to stop
//! (the core reads the flag every few thousand steps) and raises `KeyboardInterrupt`. A panic
//! of the computation becomes a `RunError`, never an abort of the interpreter.

use crate::errors::RunError;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::time::Duration;

/// How often the caller's thread looks for a signal.
const POLL: Duration = Duration::from_millis(20);

/// Whether this process is a fork of one where waylay may have started its worker threads
/// (set by `os.register_at_fork` in the package): a fork keeps none of a process's threads, so
/// rayon's global pool would wait for ever on workers the child does not have.
static FORKED: AtomicBool = AtomicBool::new(false);

/// Called in a child after `fork()` (`waylay/__init__.py` registers it).
#[pyfunction]
pub fn _after_fork_in_child() {
    FORKED.store(true, Ordering::Relaxed);
}

/// `work` on the global pool, or in a forked child on a pool of its own.
fn on_a_pool<T: Send>(work: impl FnOnce() -> T + Send) -> Result<T, String> {
    if !FORKED.load(Ordering::Relaxed) {
        return Ok(work());
    }
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| e.to_string())?;
    Ok(pool.install(work))
}

/// Runs `work` on a thread of its own, returning its result, or raising `KeyboardInterrupt`
/// once Ctrl-C arrives (after `cancel` is set and `work` has returned).
pub fn interruptible<T: Send>(
    py: Python<'_>,
    cancel: &Arc<AtomicBool>,
    work: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    let finished = Finished::default();
    std::thread::scope(|scope| {
        let worker = scope.spawn(|| {
            let _done = Done(&finished);
            on_a_pool(work)
        });
        let mut interrupted = None;
        while !py.detach(|| finished.wait(POLL)) {
            if interrupted.is_none() {
                if let Err(e) = py.check_signals() {
                    cancel.store(true, Ordering::Relaxed);
                    interrupted = Some(e);
                }
            }
        }
        let outcome = worker.join();
        match (interrupted, outcome) {
            (Some(e), _) => Err(e),
            (None, Ok(Ok(value))) => Ok(value),
            (None, Ok(Err(why))) => Err(RunError::new_err(format!("cannot start the worker threads: {why}"))),
            (None, Err(_)) => Err(panicked()),
        }
    })
}

/// Runs a short `work` (a fifth of a second or so at most) on the caller's thread with the GIL
/// released, where `interruptible`'s thread would cost more than a generation of a small tune
/// spends on it (Ctrl-C is then seen once `work` returns); a panic becomes a `RunError` too.
pub fn briefly<T: Send>(py: Python<'_>, work: impl FnOnce() -> T + Send) -> PyResult<T> {
    py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| on_a_pool(work))))
        .map_err(|_| panicked())?
        .map_err(|why| RunError::new_err(format!("cannot start the worker threads: {why}")))
}

/// Whether the worker has returned (or unwound), for the caller's thread to wait on.
#[derive(Default)]
struct Finished {
    done: Mutex<bool>,
    changed: Condvar,
}

impl Finished {
    /// Waits at most `timeout` for the worker; whether it has finished.
    fn wait(&self, timeout: Duration) -> bool {
        let done = self.done.lock().unwrap_or_else(PoisonError::into_inner);
        let (done, _) =
            self.changed.wait_timeout_while(done, timeout, |d| !*d).unwrap_or_else(PoisonError::into_inner);
        *done
    }
}

/// Marks the worker finished when it returns or panics.
struct Done<'a>(&'a Finished);

impl Drop for Done<'_> {
    fn drop(&mut self) {
        *self.0.done.lock().unwrap_or_else(PoisonError::into_inner) = true;
        self.0.changed.notify_all();
    }
}

/// The error of a computation that panicked.
fn panicked() -> PyErr {
    RunError::new_err("internal error: the computation panicked (a bug of waylay: please report it)")
}
