//! The `cspace` Python module (its native part, `cspace._cspace`): scenes, collision checks on
//! NumPy arrays, C-space and task-space maps, and planning, as thin wrappers over the cspace
//! crates.
//!
//! Everything here converts arguments, releases the GIL around the work and converts results;
//! the work itself (validation, back ends, map building, planning and its defaults) is the
//! crates'. Bad arguments raise `ValueError` naming the argument, a bad scene raises
//! `cspace.SceneError`, a planning failure `cspace.PlanError` (both `ValueError` subclasses).

mod args;
mod checker;
mod figures;
mod parallel;
mod plan;
mod points;
mod roadmap;
mod scene;
mod scene_methods;
mod trajectory;
mod validity;
mod values;

use cspace_collision::{Backend, CircleTree};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    cspace,
    SceneError,
    PyValueError,
    "A scene file or text was refused. The message is the CLI's: `file: field: rule`\n\
     (with a line and column for syntax errors)."
);
create_exception!(
    cspace,
    PlanError,
    PyValueError,
    "Planning failed: no path was found, the start or goal is in collision, the goal point\n\
     cannot be reached, or the time limit ran out."
);

pub(crate) fn value_error(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

/// `Scene.plan`'s defaults, as `cspace plan`'s: what a parameter left out is (`resolution` is
/// the step of discrete edges; RRT-Connect's `range`, left out, is 0.2 × the joint space's
/// extent).
fn plan_defaults(py: Python<'_>) -> PyResult<Bound<'_, pyo3::types::PyDict>> {
    let prm = cspace_prm::PrmParams::default();
    let d = pyo3::types::PyDict::new(py);
    d.set_item("samples", prm.samples)?;
    d.set_item("k", prm.k)?;
    d.set_item("seed", 1)?;
    d.set_item("edges", "certified")?;
    d.set_item("resolution", cspace_prm::EdgeMode::DEFAULT_RESOLUTION)?;
    d.set_item("smoothing", cspace_prm::Smoothing::default().iterations)?;
    d.set_item("grid_resolution", plan::DEFAULT_GRID_RESOLUTION)?;
    Ok(d)
}

/// The native part of the `cspace` package (import `cspace`, not this).
#[pymodule]
fn _cspace(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<scene::Scene>()?;
    m.add_class::<checker::Checker>()?;
    m.add_class::<plan::Plan>()?;
    m.add_class::<roadmap::Roadmap>()?;
    m.add_class::<trajectory::Trajectory>()?;
    m.add("SceneError", py.get_type::<SceneError>())?;
    m.add("PlanError", py.get_type::<PlanError>())?;
    m.add("DEFAULT_DEPTH", CircleTree::DEFAULT_DEPTH)?;
    m.add("BACKENDS", Backend::ALL.map(|b| b.name()).to_vec())?;
    m.add("PALETTE", figures::palette_dict(py)?)?;
    m.add("PLAN_DEFAULTS", plan_defaults(py)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
