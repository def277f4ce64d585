//! The motion validators the worker threads of one build share, and the build's stop.

use super::PrmParams;
use crate::{MotionValidator, PlanError, PlanningSpace, Stop, Termination};
use std::sync::Mutex;

/// Motion validators shared by the worker threads of one build: a task takes one (or makes
/// one when all are taken) and gives it back, so at most one per thread is ever made. A
/// validator keeps no state between checks but its counter, so which one checks what does not
/// change any answer.
pub(super) struct Validators<'a> {
    checker: PlanningSpace<'a>,
    params: &'a PrmParams,
    pub(super) space: cspace_arm::JointSpace,
    termination: Termination,
    /// Boxed: a validator holds its scratch inline (several hundred bytes), and a task takes
    /// and returns one per batch of checks, so moving a pointer rather than the validator
    /// saves two copies of it per task.
    #[allow(clippy::vec_box)] // The box is the point: what moves in and out is a pointer.
    idle: Mutex<Vec<Box<MotionValidator<'a>>>>,
    stop: Mutex<Option<Stop>>,
}

impl<'a> Validators<'a> {
    pub(super) fn new(
        checker: PlanningSpace<'a>,
        params: &'a PrmParams,
        termination: &Termination,
    ) -> Result<Self, PlanError> {
        let first = Self::make(checker, params, termination)?;
        Ok(Self {
            checker,
            params,
            space: first.space().clone(),
            termination: termination.clone(),
            idle: Mutex::new(vec![Box::new(first)]),
            stop: Mutex::new(None),
        })
    }

    fn make(
        checker: PlanningSpace<'a>,
        params: &PrmParams,
        termination: &Termination,
    ) -> Result<MotionValidator<'a>, PlanError> {
        Ok(MotionValidator::new(checker, params.edges)?
            .with_probe_limit(params.probe_limit)
            .with_termination(termination.clone()))
    }

    /// `Err(Terminated)` once some validator has been stopped by the termination condition.
    pub(super) fn stopped(&self, during: &'static str) -> Result<(), PlanError> {
        let stop = self.stop.lock().ok().and_then(|s| *s);
        match stop {
            Some(stop) => Err(PlanError::Terminated { stop, during }),
            None => Ok(()),
        }
    }

    /// Runs `f` with a validator; returns its result and the collision checks it made.
    pub(super) fn with<R>(&self, f: impl FnOnce(&mut MotionValidator<'a>) -> R) -> (R, u64) {
        let taken = self.idle.lock().ok().and_then(|mut idle| idle.pop());
        let mut v = match taken {
            Some(v) => v,
            // The parameters were validated when the first one was made: this cannot fail.
            #[allow(clippy::expect_used)]
            None => Box::new(
                Self::make(self.checker, self.params, &self.termination)
                    .expect("validated parameters"),
            ),
        };
        let before = v.checks();
        let r = f(&mut v);
        let checks = v.checks() - before;
        if let Some(stop) = v.stopped()
            && let Ok(mut s) = self.stop.lock()
        {
            s.get_or_insert(stop);
        }
        if let Ok(mut idle) = self.idle.lock() {
            idle.push(v);
        }
        (r, checks)
    }
}
