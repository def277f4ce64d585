//! Where the work runs once the GIL is released: a rayon pool of this module's own, rebuilt in
//! a forked child, and a watch for Ctrl-C on long calls.
//!
//! A call given `threads=n` runs on a pool of exactly `n` threads of the calling thread's own
//! (cached per Python thread, rebuilt when `n` changes or in a forked child): two Dask worker
//! threads each asking for one thread plan side by side, each on its own single thread, instead
//! of queueing on one shared pool or spreading over every core.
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
use std::cell::RefCell;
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

/// Most threads a `threads=` argument may ask for.
pub(crate) const MAX_THREADS: usize = 1024;

thread_local! {
    /// The calling thread's own pool for `threads=n`: its process, `n`, the pool.
    static OWN_POOL: RefCell<Option<(u32, usize, Arc<ThreadPool>)>> = const { RefCell::new(None) };
}

/// A pool of exactly `threads` threads for the calling thread (see the module's docs); `None`:
/// the process's shared pool (every core).
pub(crate) fn pool_of(threads: Option<usize>) -> PyResult<Arc<ThreadPool>> {
    let Some(n) = threads else { return pool() };
    let pid = std::process::id();
    OWN_POOL.with(|slot| {
        let mut slot = slot.borrow_mut();
        if let Some((owner, size, pool)) = slot.as_ref()
            && *owner == pid
            && *size == n
        {
            return Ok(pool.clone());
        }
        if let Some(old) = slot.take()
            && old.0 != pid
        {
            // Forked: the old pool's threads live in the parent only (see `pool`).
            std::mem::forget(old);
        }
        let pool = ThreadPoolBuilder::new()
            .num_threads(n)
            .thread_name(|i| format!("cspace-own-{i}"))
            .build()
            .map_err(|e| value_error(format!("threads: cannot start {n} threads: {e}")))?;
        let pool = Arc::new(pool);
        *slot = Some((pid, n, pool.clone()));
        Ok(pool)
    })
}

/// A `threads=` argument: `None` (every core), or an integer from 1 to [`MAX_THREADS`].
pub(crate) fn threads_arg(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<usize>> {
    let Some(obj) = obj else { return Ok(None) };
    if obj.is_none() {
        return Ok(None);
    }
    let n = crate::args::int_arg(obj, "threads")?;
    match usize::try_from(n) {
        Ok(n) if (1..=MAX_THREADS).contains(&n) => Ok(Some(n)),
        _ => Err(value_error(format!(
            "threads: {n}: the number of threads, 1 to {MAX_THREADS} (or None for every core)"
        ))),
    }
}

/// Runs `work` with the GIL released, its parallel parts on this process's pool.
pub(crate) fn detach<T: Send>(py: Python<'_>, work: impl FnOnce() -> T + Send) -> PyResult<T> {
    detach_on(py, None, work)
}

/// As [`detach`], on [`pool_of`]`(threads)`.
pub(crate) fn detach_on<T: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    work: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    let pool = pool_of(threads)?;
    Ok(py.detach(|| pool.install(work)))
}

/// As [`detach`], watching for signals meanwhile: the calling thread waits for the work and
/// every [`SIGNAL_POLL`] runs Python's signal handlers; when one raises (Ctrl-C:
/// `KeyboardInterrupt`), `cancel` is set so the work stops at its next termination check, and
/// the handler's exception is returned once it has.
// (Kept for calls on the shared pool: `Scene.plan` now passes its `threads=`.)
#[allow(dead_code)]
pub(crate) fn detach_interruptible<T: Send>(
    py: Python<'_>,
    cancel: &Arc<AtomicBool>,
    work: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    detach_interruptible_on(py, None, cancel, work)
}

/// As [`detach_interruptible`], on [`pool_of`]`(threads)`.
pub(crate) fn detach_interruptible_on<T: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    cancel: &Arc<AtomicBool>,
    work: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    let pool = pool_of(threads)?;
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
