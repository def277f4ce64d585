//! Where the work runs once the GIL is released: a rayon pool of this module's own, rebuilt in
//! a forked child, and a watch for Ctrl-C on long calls.
//!
//! Why not rayon's global pool: `os.fork()` (a fork-based `multiprocessing.Pool`, Linux's
//! default before Python 3.14) copies only the calling thread, so in the child the global pool's
//! workers are gone while rayon still believes they exist, and the first parallel call waits
//! for them forever. This pool remembers the process that built it; a call from another
//! process (a forked child) builds a new pool there, and leaks the copy of the old one (whose
//! threads never existed in the child, so there is nothing to join).

use crate::value_error;
use pyo3::prelude::*;
use rayon::{ThreadPool, ThreadPoolBuilder};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, mpsc};
use std::time::Duration;

/// The pool and the process it belongs to.
static POOL: Mutex<Option<(u32, Arc<ThreadPool>)>> = Mutex::new(None);

/// How often a long call looks for Ctrl-C (and other signals with Python handlers).
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// This process's pool, built on first use (and again in a forked child).
fn pool() -> PyResult<Arc<ThreadPool>> {
    let pid = std::process::id();
    let mut slot = POOL.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((owner, pool)) = slot.as_ref()
        && *owner == pid
    {
        return Ok(pool.clone());
    }
    if let Some(inherited) = slot.take() {
        // Forked: its threads live in the parent only.
        std::mem::forget(inherited);
    }
    let pool = ThreadPoolBuilder::new()
        .thread_name(|i| format!("cspace-{i}"))
        .build()
        .map_err(|e| value_error(format!("cannot start the worker threads: {e}")))?;
    let pool = Arc::new(pool);
    *slot = Some((pid, pool.clone()));
    Ok(pool)
}

/// Runs `work` with the GIL released, its parallel parts on this process's pool.
pub(crate) fn detach<T: Send>(py: Python<'_>, work: impl FnOnce() -> T + Send) -> PyResult<T> {
    let pool = pool()?;
    Ok(py.detach(|| pool.install(work)))
}

/// As [`detach`], watching for signals meanwhile: the calling thread waits for the work and
/// every [`SIGNAL_POLL`] runs Python's signal handlers; when one raises (Ctrl-C:
/// `KeyboardInterrupt`), `cancel` is set so the work stops at its next termination check, and
/// the handler's exception is returned once it has.
pub(crate) fn detach_interruptible<T: Send>(
    py: Python<'_>,
    cancel: &Arc<AtomicBool>,
    work: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    let pool = pool()?;
    let mut raised: Option<PyErr> = None;
    let out = py.detach(|| {
        std::thread::scope(|s| {
            let (tx, rx) = mpsc::channel();
            s.spawn(move || {
                // The receiver outlives the scope's threads; a send cannot fail.
                let _ = tx.send(pool.install(work));
            });
            loop {
                match rx.recv_timeout(SIGNAL_POLL) {
                    Ok(out) => return Some(out),
                    Err(mpsc::RecvTimeoutError::Disconnected) => return None,
                    Err(mpsc::RecvTimeoutError::Timeout) => {
                        if raised.is_none()
                            && let Err(e) = Python::attach(|py| py.check_signals())
                        {
                            raised = Some(e);
                            cancel.store(true, Ordering::Relaxed);
                        }
                    }
                }
            }
        })
    });
    if let Some(e) = raised {
        return Err(e);
    }
    // `None`: the work panicked, and the scope has already re-raised that panic.
    out.ok_or_else(|| value_error("the planning thread stopped without an answer"))
}
