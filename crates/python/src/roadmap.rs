//! The `Roadmap` class: a roadmap built once and queried many times, its nodes and edges as
//! NumPy arrays.

use crate::args::{int_arg, opt_count, opt_float, seed_arg};
use crate::parallel::{detach_interruptible_on, threads_arg};
use crate::plan::Plan;
use crate::scene::Scene;
use crate::{PlanError, value_error};
use cspace_collision::{CollisionChecker, Exact};
use cspace_prm::{EdgeMode, PathReport, PlanRequest, Planner, PrmParams, Smoothing, Termination};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods};
use pyo3::IntoPyObjectExt;
use pyo3::prelude::*;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex, MutexGuard};

/// A probabilistic roadmap of a scene, built once (`cspace.Roadmap(scene, ...)`) and queried
/// many times (`roadmap.query(start=, goal=)`), as `cspace plan --save-roadmap` and `--roadmap`
/// do on the command line.
///
/// `nodes` (`(N, dof)` float64) and `edges` (`(E, 2)` int64 node indices) are the graph for
/// plotting (`cspace.plot.cspace(ax, scene, roadmap=roadmap)`); `to_json()` is the CLI's
/// roadmap file. A lazy PRM's queries check the edges they use and drop those that collide, so
/// its roadmap improves as it is queried; the other planners' roadmaps do not change.
/// Roadmaps pickle (as their scene and file) and copy.
#[pyclass(frozen, module = "cspace")]
pub(crate) struct Roadmap {
    scene: Arc<cspace_scene::Scene>,
    /// The scene's exact checker over the obstacles within reach (as `Scene.plan` plans).
    exact: Exact,
    roadmap: Mutex<cspace_prm::Roadmap>,
    threads: Option<usize>,
}

/// The exact checker `Scene.plan` plans with: the obstacles out of reach dropped.
fn exact_of(scene: &cspace_scene::Scene) -> Exact {
    Exact::new(scene.world().within_reach())
}

/// `edges=` and `resolution=` as an edge mode (the default: certified).
fn edge_mode(edges: Option<&str>, resolution: Option<f64>) -> PyResult<EdgeMode> {
    match (edges, resolution) {
        (None | Some("certified"), None) => Ok(EdgeMode::Certified),
        (None | Some("certified"), Some(_)) => Err(value_error(
            "resolution: the step of discrete edges: give it with edges=\"discrete\" \
             (certified edges, the default, take their steps from the clearances)",
        )),
        (Some("discrete"), r) => Ok(EdgeMode::Discrete {
            resolution: r.unwrap_or(EdgeMode::DEFAULT_RESOLUTION),
        }),
        (Some(other), _) => Err(value_error(format!(
            "edges: unknown edge mode `{other}`: expected certified or discrete"
        ))),
    }
}

/// A planning error: `ValueError` for the caller's arguments, `cspace.PlanError` (prefixed with
/// the scene's origin) for a query that cannot be answered or a time limit that ran out.
fn plan_err(e: cspace_prm::PlanError, origin: &str, time_limit: Option<f64>) -> PyErr {
    use cspace_prm::PlanError as E;
    match e {
        E::Terminated { .. } => PlanError::new_err(format!(
            "{origin}: {e} (time limit {} s): raise time_limit, or lower samples",
            time_limit.unwrap_or(f64::INFINITY)
        )),
        E::BadParameter { .. } | E::WrongDimension { .. } | E::BadConfiguration { .. } => {
            value_error(e.to_string())
        }
        e => PlanError::new_err(format!("{origin}: {e}")),
    }
}

/// A termination condition: Ctrl-C's flag, and `time_limit` seconds when given.
fn termination(time_limit: Option<f64>, cancel: &Arc<AtomicBool>) -> PyResult<Termination> {
    let mut t = Termination::never().with_cancel_flag(cancel.clone());
    if let Some(s) = time_limit {
        if !(s.is_finite() && s > 0.0 && s <= 1e7) {
            return Err(value_error(format!(
                "time_limit: {s}: a number of seconds above 0 (at most 1e7)"
            )));
        }
        t = t.with_timeout(std::time::Duration::from_secs_f64(s));
    }
    Ok(t)
}

impl Roadmap {
    fn lock(&self) -> MutexGuard<'_, cspace_prm::Roadmap> {
        // A query that panicked leaves the graph as it was between two edge checks: usable.
        self.roadmap.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The roadmap, locked with the GIL released (a query of another thread may hold it).
    fn locked<T: Send>(
        &self,
        py: Python<'_>,
        f: impl FnOnce(&cspace_prm::Roadmap) -> T + Send,
    ) -> T {
        py.detach(|| f(&self.lock()))
    }

    fn from_file(scene: &Scene, text: &str, threads: Option<usize>) -> PyResult<Self> {
        let roadmap = cspace_prm::Roadmap::load(text.as_bytes(), &scene.scene.fingerprint())
            .map_err(|e| value_error(format!("text: not this scene's roadmap: {e}")))?;
        if roadmap.space().dim() != scene.scene.arm.dof() {
            return Err(value_error(format!(
                "text: the roadmap's nodes have {} angles, the scene's arm {} joints",
                roadmap.space().dim(),
                scene.scene.arm.dof()
            )));
        }
        Ok(Self {
            exact: exact_of(&scene.scene),
            scene: scene.scene.clone(),
            roadmap: Mutex::new(roadmap),
            threads,
        })
    }
}

#[pymethods]
impl Roadmap {
    /// Builds the roadmap of `scene` as `cspace plan --planner PLANNER` builds it: `planner`
    /// `"prm"`, `"prm-star"` or `"lazy-prm"`; `samples` nodes (default 1000), `k` neighbours
    /// each (default 10; PRM* chooses its own), `seed` (default 1); `edges` `"certified"`
    /// (default) or `"discrete"` (checked every `resolution` radians); `max_draws` the most
    /// configurations sampling may draw. `time_limit` (seconds) and Ctrl-C stop the build
    /// (`cspace.PlanError`, `KeyboardInterrupt`). `threads` builds it, and later answers its
    /// queries, on that many threads (default: every core); the roadmap is the same on any
    /// number.
    #[new]
    #[pyo3(signature = (scene, planner = "prm", samples = None, k = None, seed = None, edges = None, resolution = None, max_draws = None, time_limit = None, threads = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        scene: &Scene,
        planner: &str,
        samples: Option<&Bound<'_, PyAny>>,
        k: Option<&Bound<'_, PyAny>>,
        seed: Option<&Bound<'_, PyAny>>,
        edges: Option<&str>,
        resolution: Option<&Bound<'_, PyAny>>,
        max_draws: Option<&Bound<'_, PyAny>>,
        time_limit: Option<&Bound<'_, PyAny>>,
        threads: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let planner: Planner = planner.parse().map_err(|e: String| {
            value_error(format!(
                "planner: {e} (rrt-connect and grid build no roadmap: use Scene.plan)"
            ))
        })?;
        if planner == Planner::PrmStar && k.is_some() {
            return Err(value_error(
                "k: the prm-star planner takes no `k` (it chooses k from the number of nodes)",
            ));
        }
        let seed = match seed {
            None => 1,
            Some(s) => seed_arg(int_arg(s, "seed")?, "seed")?,
        };
        let edges = edge_mode(edges, opt_float(resolution, "resolution")?)?;
        let defaults = PrmParams::default();
        let params = PrmParams {
            planner,
            samples: opt_count(samples, "samples")?.unwrap_or(defaults.samples),
            k: opt_count(k, "k")?.unwrap_or(defaults.k),
            seed,
            edges,
            max_draws: opt_count(max_draws, "max_draws")?,
            ..defaults
        };
        params.validate().map_err(|e| value_error(e.to_string()))?;
        let threads = threads_arg(threads)?;
        let time_limit = opt_float(time_limit, "time_limit")?;
        let cancel = Arc::new(AtomicBool::new(false));
        let termination = termination(time_limit, &cancel)?;
        let exact = exact_of(&scene.scene);
        let checker: &dyn CollisionChecker = &exact;
        let mut roadmap = detach_interruptible_on(py, threads, &cancel, || {
            let request = PlanRequest::from(params.clone()).with_termination(termination.clone());
            cspace_prm::build_roadmap(checker, &request)
        })?
        .map_err(|e| plan_err(e, &scene.scene.origin, time_limit))?;
        roadmap.set_fingerprint(scene.scene.fingerprint());
        Ok(Self {
            scene: scene.scene.clone(),
            exact,
            roadmap: Mutex::new(roadmap),
            threads,
        })
    }

    /// A path on the roadmap, as `cspace plan --roadmap` answers: from `start` to `goal` (a
    /// configuration) or `goal_point` (an end-effector point), by default the scene's query;
    /// then `smoothing` random shortcut attempts (default 200) drawn with `seed` (default 1,
    /// which also seeds the goal region of a long arm's goal point). Returns a `cspace.Plan`
    /// whose `stats` add the query's checks and time to the build's. Raises `cspace.PlanError`
    /// when the roadmap joins no path (more samples help), the start or goal collides, or
    /// `time_limit` (seconds) runs out.
    #[pyo3(signature = (start = None, goal = None, goal_point = None, smoothing = None, seed = None, time_limit = None))]
    #[allow(clippy::too_many_arguments)]
    fn query(
        &self,
        py: Python<'_>,
        start: Option<&Bound<'_, PyAny>>,
        goal: Option<&Bound<'_, PyAny>>,
        goal_point: Option<&Bound<'_, PyAny>>,
        smoothing: Option<&Bound<'_, PyAny>>,
        seed: Option<&Bound<'_, PyAny>>,
        time_limit: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Plan> {
        let scene = Scene {
            scene: self.scene.clone(),
        };
        let (start, goal) = scene.query(start, goal, goal_point)?;
        let seed = match seed {
            None => 1,
            Some(s) => seed_arg(int_arg(s, "seed")?, "seed")?,
        };
        let goal = goal.with_seed(seed);
        let smoothing = Smoothing {
            iterations: opt_count(smoothing, "smoothing")?
                .unwrap_or(Smoothing::default().iterations),
            seed,
        };
        if smoothing.iterations > PlanRequest::MAX_SMOOTHING {
            return Err(value_error(format!(
                "smoothing: {}: at most {} shortcut attempts",
                smoothing.iterations,
                PlanRequest::MAX_SMOOTHING
            )));
        }
        let time_limit = opt_float(time_limit, "time_limit")?;
        let cancel = Arc::new(AtomicBool::new(false));
        let termination = termination(time_limit, &cancel)?;
        let checker: &dyn CollisionChecker = &self.exact;
        let (answered, planner, edges) =
            detach_interruptible_on(py, self.threads, &cancel, || {
                let mut roadmap = self.lock();
                let planner = roadmap.params().planner.name();
                let edges = roadmap.query_edges();
                // Smoothed in the roadmap's query mode, seeded by `seed`.
                let request = PlanRequest::default()
                    .with_edges(edges)
                    .with_seed(smoothing.seed)
                    .with_smoothing(Some(smoothing.iterations))
                    .with_termination(termination.clone());
                let answered =
                    cspace_prm::query(&mut roadmap, checker, &start, &goal, &termination)
                        .and_then(|answer| cspace_prm::smooth(checker, answer, &request));
                (answered, planner, edges)
            })?;
        let (path, stats) = answered.map_err(|e| plan_err(e, &self.scene.origin, time_limit))?;
        let report = PathReport::new(planner, self.scene.arm.convention(), &path, stats);
        Ok(Plan::new(report, self.scene.clone(), edges))
    }

    /// The nodes' configurations, `(N, dof)` float64 (wrapping angles in `[0, 2π)`); row `i`
    /// is node `i` of `edges`.
    #[getter]
    fn nodes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let dof = self.scene.arm.dof();
        let (flat, n) = self.locked(py, |r| {
            let flat: Vec<f64> = r.graph().node_weights().flat_map(|w| w.q.clone()).collect();
            (flat, r.node_count())
        });
        flat.into_pyarray(py).reshape([n, dof])
    }

    /// The edges, `(E, 2)` int64: the indices of their two nodes (each edge is the short-way
    /// motion between them).
    #[getter]
    fn edges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let flat: Vec<i64> = self.locked(py, |r| {
            let g = r.graph();
            g.edge_indices()
                .filter_map(|e| g.edge_endpoints(e))
                .flat_map(|(a, b)| [a.index() as i64, b.index() as i64])
                .collect()
        });
        let e = flat.len() / 2;
        flat.into_pyarray(py).reshape([e, 2])
    }

    /// Each node's connected component, `(N,)` int64 labels `0..component_count` in node order.
    #[getter]
    fn components<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let labels: Vec<i64> =
            self.locked(py, |r| r.components().iter().map(|&c| c as i64).collect());
        labels.into_pyarray(py)
    }

    /// The number of nodes.
    #[getter]
    fn node_count(&self, py: Python<'_>) -> usize {
        self.locked(py, cspace_prm::Roadmap::node_count)
    }

    /// The number of edges.
    #[getter]
    fn edge_count(&self, py: Python<'_>) -> usize {
        self.locked(py, cspace_prm::Roadmap::edge_count)
    }

    /// The number of connected components.
    #[getter]
    fn component_count(&self, py: Python<'_>) -> usize {
        self.locked(py, cspace_prm::Roadmap::component_count)
    }

    /// The build's statistics, as a plan's `stats`: samples (configurations drawn), nodes,
    /// edges, components, collision_checks, build_ms (query_ms and smooth_ms 0).
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self
            .locked(py, |r| serde_json::to_string(&r.stats()))
            .map_err(|e| value_error(e.to_string()))?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// The planner: `"prm"`, `"prm-star"` or `"lazy-prm"`.
    #[getter]
    fn planner(&self, py: Python<'_>) -> &'static str {
        self.locked(py, |r| r.params().planner.name())
    }

    /// The edge mode its edges were checked in: `"certified"` or `"discrete"`.
    #[getter]
    fn edge_mode(&self, py: Python<'_>) -> &'static str {
        match self.locked(py, |r| r.params().edges) {
            EdgeMode::Certified => "certified",
            EdgeMode::Discrete { .. } => "discrete",
        }
    }

    /// The threads it builds and queries on (`None`: every core).
    #[getter]
    fn threads(&self) -> Option<usize> {
        self.threads
    }

    /// The scene it was built in.
    #[getter]
    fn scene(&self) -> Scene {
        Scene {
            scene: self.scene.clone(),
        }
    }

    /// The roadmap file `cspace plan --save-roadmap` writes (JSON with a checksum and the
    /// scene's fingerprint): `cspace plan --roadmap FILE` answers on it, and
    /// `Roadmap.from_json(text, scene)` reads it back.
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        let bytes = self.locked(py, |r| {
            let mut bytes = Vec::new();
            r.save(&mut bytes).map(|()| bytes)
        });
        let bytes = bytes.map_err(|e| value_error(format!("saving the roadmap: {e}")))?;
        String::from_utf8(bytes).map_err(|e| value_error(format!("saving the roadmap: {e}")))
    }

    /// A roadmap from `to_json()`'s text (or a file of `cspace plan --save-roadmap`) over
    /// `scene`, the scene it was built in (its fingerprint is checked). Queries on it
    /// re-validate the paths they return, as for any roadmap read from a file.
    #[staticmethod]
    #[pyo3(signature = (text, scene, threads = None))]
    fn from_json(text: &str, scene: &Scene, threads: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        Self::from_file(scene, text, threads_arg(threads)?)
    }

    /// Pickles as its scene, its file and its thread count.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let me = slf.get();
        let restore = py.get_type::<Roadmap>().getattr("from_json")?;
        let scene = Scene {
            scene: me.scene.clone(),
        };
        (restore, (me.to_json(py)?, scene, me.threads)).into_bound_py_any(py)
    }

    /// A copy: the same graph, queried independently (a lazy PRM's queries change its graph).
    fn __copy__(&self, py: Python<'_>) -> Self {
        Self {
            scene: self.scene.clone(),
            exact: exact_of(&self.scene),
            roadmap: Mutex::new(self.locked(py, Clone::clone)),
            threads: self.threads,
        }
    }

    /// A deep copy is a copy (the scene is immutable and shared).
    fn __deepcopy__(&self, py: Python<'_>, _memo: &Bound<'_, PyAny>) -> Self {
        self.__copy__(py)
    }

    /// The picture a notebook shows: the scene's panes with the roadmap on the C-space (needs
    /// matplotlib; `None` without it).
    fn _repr_png_<'py>(slf: &Bound<'py, Self>) -> PyResult<Option<Bound<'py, PyAny>>> {
        crate::figures::repr_png(slf.as_any())
    }

    /// What a notebook shows: the picture of `_repr_png_` (when matplotlib is installed) above
    /// a table of what this is.
    fn _repr_html_<'py>(slf: &Bound<'py, Self>) -> PyResult<String> {
        crate::figures::repr_html(slf.as_any())
    }

    /// The number of nodes.
    fn __len__(&self, py: Python<'_>) -> usize {
        self.node_count(py)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let (planner, nodes, edges) = self.locked(py, |r| {
            (r.params().planner.name(), r.node_count(), r.edge_count())
        });
        format!(
            "Roadmap(planner={planner:?}, nodes={nodes}, edges={edges}, scene={:?})",
            self.scene.name
        )
    }
}
