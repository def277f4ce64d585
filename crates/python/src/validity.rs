//! A user's validity test (`Scene.plan(validity=f)`): a Python callable asked about each
//! configuration the scene's checker finds free, both having to pass (OMPL's `isValid`).
//!
//! It is a [`CollisionChecker`] over the scene's checker whose `collides` also asks the
//! callable, holding the GIL only around the call. Its verdicts are `Approximate` (nothing is
//! known of the callable), so the planners ask `collides` for every configuration (no reach
//! culling) and certified edges, which need clearance bounds, are refused. The first exception
//! the callable raises is kept, the run is cancelled through its termination flag, and the
//! exception is raised as itself once the planner has stopped.

use cspace_collision::{CollisionChecker, Verdicts, World};
use nalgebra::Point2;
use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

/// The scene's checker and the user's callable, both of which must pass.
pub(crate) struct WithValidity<'a> {
    inner: &'a dyn CollisionChecker,
    callback: Py<PyAny>,
    vectorized: bool,
    raised: Mutex<Option<PyErr>>,
    cancel: Arc<AtomicBool>,
}

impl<'a> WithValidity<'a> {
    /// `callback(q) -> bool` (`q` a float64 array `(dof,)`), or with `vectorized`
    /// `callback(Q) -> bool array` (`Q` an `(N, dof)` array; asked with `N = 1` by the
    /// planners, which test one configuration at a time); `cancel` stops the run on an error.
    pub(crate) fn new(
        inner: &'a dyn CollisionChecker,
        callback: Py<PyAny>,
        vectorized: bool,
        cancel: Arc<AtomicBool>,
    ) -> Self {
        Self {
            inner,
            callback,
            vectorized,
            raised: Mutex::new(None),
            cancel,
        }
    }

    /// The exception the callable raised first (or the one its answer caused), if any.
    pub(crate) fn take_error(&self) -> Option<PyErr> {
        self.raised.lock().unwrap_or_else(|e| e.into_inner()).take()
    }

    fn ask(&self, py: Python<'_>, q: &[f64]) -> PyResult<bool> {
        let n = q.len();
        let q = q.to_vec().into_pyarray(py);
        if self.vectorized {
            let batch = q.reshape([1, n])?;
            let answer = self.callback.call1(py, (batch,))?;
            let answer = py
                .import("numpy")?
                .call_method1("asarray", (answer,))?
                .call_method0("ravel")?;
            let len = answer.len()?;
            if len != 1 {
                return Err(crate::value_error(format!(
                    "validity: a vectorized validity test answered {len} values for 1 configuration"
                )));
            }
            answer.get_item(0)?.is_truthy()
        } else {
            self.callback.call1(py, (q,))?.bind(py).is_truthy()
        }
    }

    fn valid(&self, q: &[f64]) -> bool {
        if self.cancel.load(Ordering::Relaxed) {
            return false;
        }
        Python::attach(|py| match self.ask(py, q) {
            Ok(v) => v,
            Err(e) => {
                let mut slot = self.raised.lock().unwrap_or_else(|e| e.into_inner());
                slot.get_or_insert(e);
                self.cancel.store(true, Ordering::Relaxed);
                false
            }
        })
    }
}

impl CollisionChecker for WithValidity<'_> {
    fn name(&self) -> &'static str {
        "validity"
    }

    fn world(&self) -> &World {
        self.inner.world()
    }

    fn verdicts(&self) -> Verdicts {
        Verdicts::Approximate
    }

    fn link_hits(&self, start: Point2<f64>, end: Point2<f64>, obstacle: usize) -> bool {
        self.inner.link_hits(start, end, obstacle)
    }

    fn links_touch(&self, a: (Point2<f64>, Point2<f64>), b: (Point2<f64>, Point2<f64>)) -> bool {
        self.inner.links_touch(a, b)
    }

    fn collides(&self, q: &[f64]) -> bool {
        self.inner.collides(q) || !self.valid(q)
    }
}
