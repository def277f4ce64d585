//! The `Scene` class: the scene it wraps (and the class's docs), and what the other classes
//! ask of a scene argument (a configuration checked, the query of a plan).
//!
//! Its Python methods are in `scene_methods.rs`: they hand out the classes (`Checker`, `Plan`)
//! that take and return a `Scene`, and PyO3 allows one `#[pymethods]` block a class, so the
//! type lives here, below both, and no module imports one that imports it.

use crate::args::read_configuration;
use crate::{SceneError, value_error};
use pyo3::prelude::*;
use std::sync::Arc;

/// A scene: a planar arm among obstacles, a plotting frame and an optional query.
///
/// Load one with `Scene.load(path)` (TOML, or JSON by extension), `Scene.seed()` (the study's
/// scene), `Scene.from_toml(text)` or `Scene.from_json(text)`. A refused scene raises
/// `cspace.SceneError` with the CLI's `file: field: rule` message.
///
/// Then ask it for a collision checker (`scene.checker("exact")`), maps
/// (`scene.cspace_map()`, `scene.task_map()`) or a plan (`scene.plan()`):
///
/// ```text
/// >>> import cspace
/// >>> scene = cspace.Scene.seed()
/// >>> scene.name, scene.dof, scene.obstacle_count
/// ('seed', 2, 3)
/// >>> chk = scene.checker("exact")
/// >>> chk.collides(scene.start), chk.contacts([0.0, 0.0])
/// (False, [(1, 2)])
/// >>> Q = scene.sample(1000, seed=1)          # (1000, 2) float64
/// >>> int(chk.collides_many(Q).sum()) > 0     # in parallel, the GIL released
/// True
/// >>> scene.cspace_map(resolution=64).shape   # uint8: 255 free, 0 collision
/// (64, 64)
/// >>> plan = scene.plan(samples=300, seed=1)  # = `cspace plan --samples 300 --seed 1`
/// >>> plan.planner, plan.configs.shape[1]
/// ('prm', 2)
///
/// ```
#[pyclass(frozen, module = "cspace")]
pub(crate) struct Scene {
    pub(crate) scene: Arc<cspace_scene::Scene>,
}

/// A refused scene as Python sees it: `cspace.SceneError` with the library's message.
pub(crate) fn scene_err(e: cspace_scene::SceneError) -> PyErr {
    SceneError::new_err(e.to_string())
}

impl Scene {
    pub(crate) fn wrap(scene: cspace_scene::Scene) -> Self {
        Self {
            scene: Arc::new(scene),
        }
    }

    /// A configuration argument, checked as the CLI checks `--theta`: one finite angle per joint,
    /// within the joint limits.
    pub(crate) fn configuration(&self, q: &Bound<'_, PyAny>, arg: &str) -> PyResult<Vec<f64>> {
        let dof = self.scene.arm.dof();
        let v = read_configuration(q, arg, dof)?;
        self.check(&v, arg)?;
        Ok(v)
    }

    pub(crate) fn check(&self, q: &[f64], arg: &str) -> PyResult<()> {
        self.scene
            .check_configuration(arg, q)
            .map_err(|e| value_error(format!("{}: {}", e.field, e.message)))
    }

    /// The start and goal of a plan: the arguments given, else the scene's query.
    pub(crate) fn query(
        &self,
        start: Option<&Bound<'_, PyAny>>,
        goal: Option<&Bound<'_, PyAny>>,
        goal_point: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<(Vec<f64>, cspace_prm::Goal)> {
        let goal_point = goal_point
            .map(|p| crate::args::point_arg(p, "goal_point"))
            .transpose()?;
        let query = self.scene.query.as_ref();
        let start = match (start, query) {
            (Some(q), _) => self.configuration(q, "start")?,
            (None, Some(query)) => query.start.clone(),
            (None, None) => {
                return Err(value_error(format!(
                    "start: the scene `{}` has no [query]: give start= and goal= (or goal_point=)",
                    self.scene.name
                )));
            }
        };
        let goal = match (goal, goal_point, query) {
            (Some(_), Some(_), _) => {
                return Err(value_error("goal, goal_point: give one of them, not both"));
            }
            (Some(g), None, _) => cspace_prm::Goal::Config(self.configuration(g, "goal")?),
            (None, Some((x, y)), _) => {
                if !(x.is_finite() && y.is_finite()) {
                    return Err(value_error(format!(
                        "goal_point: ({x:?}, {y:?}): the coordinates must be finite numbers (metres)"
                    )));
                }
                cspace_prm::Goal::point(nalgebra::Point2::new(x, y))
            }
            (None, None, Some(query)) => query.goal.clone(),
            (None, None, None) => {
                return Err(value_error(format!(
                    "goal: the scene `{}` has no [query]: give goal= or goal_point=",
                    self.scene.name
                )));
            }
        };
        Ok((start, goal))
    }

    /// Where the CLI holds the joints a 2-D map does not show: the query start, or zeros.
    pub(crate) fn home(&self) -> Vec<f64> {
        self.scene
            .query
            .as_ref()
            .map(|q| q.start.clone())
            .unwrap_or_else(|| vec![0.0; self.scene.arm.dof()])
    }
}
