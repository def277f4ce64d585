//! When a planner must stop: OMPL's `PlannerTerminationCondition`, without its weight.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Duration;
use web_time::Instant;

/// Why a planner stopped early.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stop {
    /// The deadline passed.
    Deadline,
    /// The iteration cap was reached.
    Iterations,
    /// Another thread cancelled the run.
    Cancelled,
}

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Stop::Deadline => "the deadline passed",
            Stop::Iterations => "the iteration cap was reached",
            Stop::Cancelled => "it was cancelled",
        })
    }
}

/// A termination condition: a deadline, an iteration cap, a cancel flag, any combination of
/// them, or none ([`Termination::never`], the default). The planners check it inside their
/// loops (every configuration drawn, every edge validated, every search round, every smoothing
/// attempt is one iteration) and end with [`PlanError::Terminated`](crate::PlanError::Terminated)
/// when it fires.
///
/// Clones share the cancel flag and the iteration count, so a clone handed to another thread can
/// [`cancel`](Self::cancel) the run.
///
/// # Example
/// ```
/// use cspace_prm::{Stop, Termination};
/// use std::time::Duration;
///
/// let t = Termination::never().with_timeout(Duration::from_secs(60)).with_max_iterations(2);
/// assert_eq!(t.check(), Ok(()));
/// assert_eq!(t.check(), Ok(()));
/// assert_eq!(t.check(), Err(Stop::Iterations));
///
/// let t = Termination::never();
/// let handle = t.clone();
/// std::thread::spawn(move || handle.cancel()).join().expect("thread");
/// assert_eq!(t.check(), Err(Stop::Cancelled));
/// ```
#[derive(Clone, Debug, Default)]
pub struct Termination {
    deadline: Option<Instant>,
    max_iterations: Option<u64>,
    cancel: Arc<AtomicBool>,
    iterations: Arc<AtomicU64>,
}

impl Termination {
    /// No deadline, no cap: only [`cancel`](Self::cancel) stops the run.
    pub fn never() -> Self {
        Self::default()
    }

    /// The same condition, also firing at `deadline`.
    pub fn with_deadline(mut self, deadline: Instant) -> Self {
        self.deadline = Some(self.deadline.map_or(deadline, |d| d.min(deadline)));
        self
    }

    /// The same condition, also firing `timeout` from now (a timeout too large to represent
    /// means no deadline).
    pub fn with_timeout(self, timeout: Duration) -> Self {
        match Instant::now().checked_add(timeout) {
            Some(deadline) => self.with_deadline(deadline),
            None => self,
        }
    }

    /// The same condition, also firing once `n` iterations have been checked.
    pub fn with_max_iterations(mut self, n: u64) -> Self {
        self.max_iterations = Some(self.max_iterations.map_or(n, |m| m.min(n)));
        self
    }

    /// The same condition, firing also when `flag` is set (by any thread).
    pub fn with_cancel_flag(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = flag;
        self
    }

    /// Cancels the run: every later [`check`](Self::check) fails with [`Stop::Cancelled`].
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Whether the run has been cancelled.
    pub fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// Iterations checked so far by every clone (counted only under an iteration cap).
    pub fn iterations(&self) -> u64 {
        self.iterations.load(Ordering::Relaxed)
    }

    /// Whether the condition has fired (cancelled, past the deadline, or the iteration cap
    /// reached), without counting an iteration: for work that is not iterations, such as the
    /// rows of the grid planner's map.
    pub fn fired(&self) -> Option<Stop> {
        if self.cancel.load(Ordering::Relaxed) {
            return Some(Stop::Cancelled);
        }
        if self
            .max_iterations
            .is_some_and(|m| self.iterations.load(Ordering::Relaxed) >= m)
        {
            return Some(Stop::Iterations);
        }
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            return Some(Stop::Deadline);
        }
        None
    }

    /// Whether the run was cancelled or its deadline passed, without looking at the iteration
    /// cap: for phases that are not iterations (a roadmap's neighbour search), so that an
    /// iteration cap stops a run exactly where it did before those phases polled.
    pub(crate) fn interrupted(&self) -> Option<Stop> {
        if self.cancel.load(Ordering::Relaxed) {
            return Some(Stop::Cancelled);
        }
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            return Some(Stop::Deadline);
        }
        None
    }

    /// How many of the next `m` iterations may go on, and why the one after them may not (if
    /// one of them may not): what `m` calls of [`check`](Self::check) until the first failure
    /// answer, and count. Without an iteration cap or a deadline only the cancel flag is
    /// read, once for all of them (a cancel from another thread is noticed at the next call,
    /// not part-way through).
    #[inline]
    pub(crate) fn check_many(&self, m: usize) -> (usize, Option<Stop>) {
        if self.max_iterations.is_none() && self.deadline.is_none() {
            return match self.cancel.load(Ordering::Relaxed) {
                true => (0, Some(Stop::Cancelled)),
                false => (m, None),
            };
        }
        for i in 0..m {
            if let Err(stop) = self.check() {
                return (i, Some(stop));
            }
        }
        (m, None)
    }

    /// Counts one iteration and says whether the planner may go on.
    #[inline]
    pub fn check(&self) -> Result<(), Stop> {
        if self.cancel.load(Ordering::Relaxed) {
            return Err(Stop::Cancelled);
        }
        if let Some(m) = self.max_iterations
            && self.iterations.fetch_add(1, Ordering::Relaxed) >= m
        {
            return Err(Stop::Iterations);
        }
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            return Err(Stop::Deadline);
        }
        Ok(())
    }
}
