//! Planning: the planner choice and its arguments, `Scene.plan`'s body, and the `Plan` class.

use crate::args::{int_arg, opt_count, opt_float, seed_arg};
use crate::parallel::{detach_interruptible_on, threads_arg};
use crate::scene::Scene;
use crate::validity::WithValidity;
use crate::{PlanError, value_error};
use cspace_collision::{CollisionChecker, Exact};
use cspace_prm::{Algorithm, EdgeMode, PathReport, PlanRequest, Termination};
use numpy::{IntoPyArray, PyArray2, PyArrayMethods};
use pyo3::IntoPyObjectExt;
use pyo3::prelude::*;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// `Scene.plan`'s arguments, as Python gave them.
pub(crate) struct PlanArgs<'a, 'py> {
    pub planner: &'a str,
    pub samples: Option<&'a Bound<'py, PyAny>>,
    pub k: Option<&'a Bound<'py, PyAny>>,
    pub seed: Option<&'a Bound<'py, PyAny>>,
    pub edges: Option<&'a str>,
    pub resolution: Option<&'a Bound<'py, PyAny>>,
    pub max_draws: Option<&'a Bound<'py, PyAny>>,
    pub smoothing: Option<&'a Bound<'py, PyAny>>,
    pub grid_resolution: Option<&'a Bound<'py, PyAny>>,
    pub range: Option<&'a Bound<'py, PyAny>>,
    pub time_limit: Option<&'a Bound<'py, PyAny>>,
    pub start: Option<&'a Bound<'py, PyAny>>,
    pub goal: Option<&'a Bound<'py, PyAny>>,
    pub goal_point: Option<&'a Bound<'py, PyAny>>,
    pub validity: Option<&'a Bound<'py, PyAny>>,
    pub vectorized: bool,
    pub threads: Option<&'a Bound<'py, PyAny>>,
}

/// Plans as `cspace plan` does (see `Scene.plan`'s docs): the arguments become one
/// [`PlanRequest`], checked by the library's own [`PlanRequest::validate`].
pub(crate) fn plan(scene: &Scene, py: Python<'_>, args: PlanArgs<'_, '_>) -> PyResult<Plan> {
    let choice: Algorithm = args
        .planner
        .parse()
        .map_err(|e: String| value_error(format!("planner: {e}")))?;
    // Refuse what the chosen planner would silently ignore.
    let given = [
        ("samples", args.samples.is_some()),
        ("k", args.k.is_some()),
        ("max_draws", args.max_draws.is_some()),
        ("edges", args.edges.is_some()),
        ("resolution", args.resolution.is_some()),
        ("smoothing", args.smoothing.is_some()),
        ("grid_resolution", args.grid_resolution.is_some()),
        ("range", args.range.is_some()),
    ];
    for (name, is_given) in given {
        if is_given && !takes(&choice, name) {
            return Err(value_error(format!(
                "{name}: the {} planner takes no `{name}` (it takes {})",
                choice.name(),
                arguments(&choice)
            )));
        }
    }
    let grid = matches!(choice, Algorithm::Grid { .. });
    let seed = match args.seed {
        None => 1,
        Some(s) => seed_arg(int_arg(s, "seed")?, "seed")?,
    };
    let resolution = opt_float(args.resolution, "resolution")?;
    let edges = match args.edges {
        Some("discrete") => EdgeMode::Discrete {
            resolution: resolution.unwrap_or(EdgeMode::DEFAULT_RESOLUTION),
        },
        None | Some("certified") if args.validity.is_some() && !grid => {
            // (The grid planner refuses a validity test below, whatever the edges.)
            return Err(value_error(
                "validity: a validity test plans with edges=\"discrete\" only: certified edges \
                 need clearance bounds, which a yes/no test cannot give",
            ));
        }
        None | Some("certified") if resolution.is_some() => {
            return Err(value_error(
                "resolution: the step of discrete edges: give it with edges=\"discrete\" \
                 (certified edges, the default, take their steps from the clearances)",
            ));
        }
        None | Some("certified") => EdgeMode::Certified,
        Some(other) => {
            return Err(value_error(format!(
                "edges: unknown edge mode `{other}`: expected certified or discrete"
            )));
        }
    };
    let samples = opt_count(args.samples, "samples")?;
    let k = opt_count(args.k, "k")?;
    let planner = choice.clone().with_parameters(
        samples,
        k,
        opt_float(args.range, "range")?,
        opt_count(args.grid_resolution, "grid_resolution")?,
    );
    let threads = threads_arg(args.threads)?;
    let cancel = Arc::new(AtomicBool::new(false));
    let time_limit = opt_float(args.time_limit, "time_limit")?;
    let request = PlanRequest {
        planner,
        seed,
        edges,
        smoothing: Some(
            opt_count(args.smoothing, "smoothing")?
                .unwrap_or(cspace_prm::Smoothing::default().iterations),
        ),
        max_draws: opt_count(args.max_draws, "max_draws")?,
        time_limit,
        ..PlanRequest::default()
    }
    .with_termination(Termination::never().with_cancel_flag(cancel.clone()));
    request.validate().map_err(|e| match e {
        cspace_prm::PlanError::BadParameter { name, value, rule } => {
            value_error(format!("{name}: {value}: {rule}"))
        }
        e => value_error(e.to_string()),
    })?;
    let (start, goal) = scene.query(args.start, args.goal, args.goal_point)?;
    let goal = goal.with_seed(seed);
    // As `cspace plan`: the obstacles out of reach are dropped (they would change the
    // certified steps, so the collision counts).
    let exact = Exact::new(scene.scene.world().within_reach());
    let validity = match args.validity {
        None => None,
        Some(_) if grid => {
            return Err(value_error(
                "validity: the grid planner plans on the C-space map, which is built from \
                 link-obstacle tests a configuration test cannot answer: use prm, lazy-prm or \
                 rrt-connect with edges=\"discrete\"",
            ));
        }
        Some(f) if !f.is_callable() => {
            return Err(value_error(format!(
                "validity: expected a callable q -> bool, got a {}",
                f.get_type().name()?
            )));
        }
        Some(f) => Some(WithValidity::new(
            &exact,
            f.clone().unbind(),
            args.vectorized,
            cancel.clone(),
        )),
    };
    if args.vectorized && validity.is_none() {
        return Err(value_error(
            "vectorized: says how `validity` is called: give it with validity=",
        ));
    }
    if grid {
        let cspace_prm::Goal::Config(_) = &goal else {
            return Err(value_error(
                "goal_point: the grid planner needs a goal configuration (`goal`), not a goal point",
            ));
        };
        if scene.scene.arm.dof() != 2 {
            return Err(value_error(format!(
                "planner: the grid planner plans on the 2-D C-space map of a 2-joint arm; \
                 this arm has {} joints: use planner=\"prm\"",
                scene.scene.arm.dof()
            )));
        }
    }
    let checker: &dyn CollisionChecker = match &validity {
        Some(v) => v,
        None => &exact,
    };
    let origin = &scene.scene.origin;
    let planned = detach_interruptible_on(py, threads, &cancel, || {
        cspace_prm::plan(checker, &start, &goal, &request).map(|p| (p.path, p.stats))
    })?;
    if let Some(e) = validity.as_ref().and_then(WithValidity::take_error) {
        return Err(e);
    }
    let (path, stats) = planned.map_err(|e| match e {
        cspace_prm::PlanError::Terminated { .. } => PlanError::new_err(format!(
            "{origin}: planning did not finish within the time limit of {:?} s: raise \
             time_limit, or lower samples",
            time_limit.unwrap_or(f64::INFINITY)
        )),
        e => plan_err(e, origin),
    })?;
    Ok(Plan {
        report: PathReport::new(choice.name(), scene.scene.arm.convention(), &path, stats),
        dof: scene.scene.arm.dof(),
        scene: Some(scene.scene.clone()),
        // The grid planner's path is not validated edge by edge: its blends are checked
        // discretely, and not certified.
        edges: if grid { EdgeMode::discrete() } else { edges },
    })
}

/// The planner-specific arguments of `Scene.plan` this planner takes.
fn arguments(planner: &Algorithm) -> &'static str {
    match planner {
        Algorithm::PrmStar { .. } => "samples, edges, resolution, max_draws, smoothing",
        Algorithm::Prm { .. } | Algorithm::LazyPrm { .. } => {
            "samples, k, edges, resolution, max_draws, smoothing"
        }
        Algorithm::RrtConnect { .. } => "range, edges, resolution, smoothing",
        Algorithm::Grid { .. } => "grid_resolution",
    }
}

fn takes(planner: &Algorithm, argument: &str) -> bool {
    arguments(planner).split(", ").any(|a| a == argument)
}

/// `cspace plan --grid-resolution`'s default: the request's.
pub(crate) const DEFAULT_GRID_RESOLUTION: usize = PlanRequest::DEFAULT_GRID_RESOLUTION;

/// A planning error: `ValueError` for the caller's arguments, `cspace.PlanError` (prefixed with
/// the scene's origin, as the CLI says it) for a query that cannot be answered.
fn plan_err(e: cspace_prm::PlanError, origin: &str) -> PyErr {
    use cspace_prm::PlanError as E;
    match e {
        E::BadParameter { .. } | E::WrongDimension { .. } | E::BadConfiguration { .. } => {
            value_error(e.to_string())
        }
        e => PlanError::new_err(format!("{origin}: {e}")),
    }
}

/// A planned path, from `Scene.plan`: what `cspace plan` writes to `path.json`.
#[pyclass(frozen, module = "cspace")]
pub(crate) struct Plan {
    report: PathReport,
    dof: usize,
    /// The scene planned in (for figures and trajectories), when known.
    scene: Option<Arc<cspace_scene::Scene>>,
    /// The edge mode its path was validated in (a trajectory's blends are checked in it).
    edges: EdgeMode,
}

impl Plan {
    /// A plan of `report` made in `scene`, its path validated in edge mode `edges`.
    pub(crate) fn new(
        report: PathReport,
        scene: Arc<cspace_scene::Scene>,
        edges: EdgeMode,
    ) -> Self {
        Self {
            report,
            dof: scene.arm.dof(),
            scene: Some(scene),
            edges,
        }
    }
}

#[pymethods]
impl Plan {
    /// The planner: `"prm"`, `"prm-star"`, `"lazy-prm"`, `"rrt-connect"` or `"grid"`.
    #[getter]
    fn planner(&self) -> &str {
        &self.report.planner
    }

    /// The angle convention of `configs`: `"relative"` or `"absolute"`.
    #[getter]
    fn angles(&self) -> &'static str {
        match self.report.angles {
            cspace_arm::AngleConvention::Relative => "relative",
            cspace_arm::AngleConvention::Absolute => "absolute",
        }
    }

    /// The waypoints, shape `(M, dof)`, from start to goal; consecutive ones are joined the
    /// short way round each wrapping joint.
    #[getter]
    fn configs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let flat: Vec<f64> = self.report.configs.iter().flatten().copied().collect();
        flat.into_pyarray(py)
            .reshape([self.report.configs.len(), self.dof])
    }

    /// The path's length in joint space (radians, L2 per segment, the short way round).
    #[getter]
    fn length(&self) -> f64 {
        self.report.length
    }

    /// The length of A*'s path before smoothing.
    #[getter]
    fn length_before_smoothing(&self) -> f64 {
        self.report.length_before_smoothing
    }

    /// The run's statistics, as `path.json`'s `"stats"`: samples, nodes, edges, components,
    /// collision_checks, build_ms, query_ms, smooth_ms.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &serde_json::to_string(&self.report.stats))
    }

    /// The whole report as a dict with the keys and values of `path.json`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &serde_json::to_string(&self.report))
    }

    /// The report as JSON text, as `cspace plan` writes `path.json`.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string_pretty(&self.report).map_err(|e| value_error(e.to_string()))
    }

    /// The number of waypoints.
    fn __len__(&self) -> usize {
        self.report.configs.len()
    }

    /// The time-optimal motion along this path (`cspace plan --trajectory`): corners blended
    /// (at most `blend` rad from the corner; checked in the plan's edge mode), within
    /// `max_velocity` (rad/s) and `max_acceleration` (rad/s²), each one number or one per joint
    /// (default: the scene's, else 1 and 2), sampled every `dt` seconds. Raises `ValueError`
    /// for a bad argument, or for a plan read from JSON without its scene.
    #[pyo3(signature = (max_velocity = None, max_acceleration = None, dt = 0.01, blend = 0.1))]
    fn trajectory(
        &self,
        py: Python<'_>,
        max_velocity: Option<&Bound<'_, PyAny>>,
        max_acceleration: Option<&Bound<'_, PyAny>>,
        dt: f64,
        blend: f64,
    ) -> PyResult<crate::trajectory::Trajectory> {
        let Some(scene) = &self.scene else {
            return Err(value_error(
                "trajectory: this plan was read from JSON without its scene: give \
                 Plan.from_json(text, scene) the scene to check the motion in",
            ));
        };
        crate::trajectory::of_plan(
            py,
            scene,
            &self.report,
            self.edges,
            max_velocity,
            max_acceleration,
            dt,
            blend,
        )
    }

    /// The scene this plan was made in (`None` for a plan read from JSON alone).
    #[getter]
    fn scene(&self) -> Option<Scene> {
        self.scene.clone().map(|scene| Scene { scene })
    }

    /// A plan from `to_json()`'s text (`path.json`), in `scene` when given (then its
    /// configurations must fit the scene's arm).
    #[staticmethod]
    #[pyo3(signature = (text, scene = None))]
    fn from_json(text: &str, scene: Option<&Scene>) -> PyResult<Plan> {
        let report: PathReport = serde_json::from_str(text)
            .map_err(|e| value_error(format!("text: not a plan's JSON (path.json): {e}")))?;
        let dof = report.configs.first().map_or(0, Vec::len);
        if report.configs.iter().any(|q| q.len() != dof) {
            return Err(value_error("text: the waypoints have different lengths"));
        }
        if let Some(s) = scene
            && !report.configs.is_empty()
            && s.scene.arm.dof() != dof
        {
            return Err(value_error(format!(
                "scene: the plan's waypoints have {dof} angles, the scene's arm {} joints",
                s.scene.arm.dof()
            )));
        }
        Ok(Plan {
            report,
            dof,
            scene: scene.map(|s| s.scene.clone()),
            // What validated the path is not in its JSON: a trajectory of it is checked
            // discretely (and not certified).
            edges: EdgeMode::discrete(),
        })
    }

    /// Pickles as its JSON and its scene.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let me = slf.get();
        let restore = py.get_type::<Plan>().getattr("from_json")?;
        let scene = me.scene.clone().map(|scene| Scene { scene });
        (restore, (me.to_json()?, scene)).into_bound_py_any(py)
    }

    /// Plans are immutable: a copy is the plan itself.
    fn __copy__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    /// Plans are immutable: a deep copy is the plan itself.
    fn __deepcopy__<'py>(slf: PyRef<'py, Self>, _memo: &Bound<'py, PyAny>) -> PyRef<'py, Self> {
        slf
    }

    /// The picture a notebook shows: `cspace.plot`'s panes with the path (needs matplotlib
    /// and the plan's scene; `None` otherwise).
    fn _repr_png_<'py>(slf: &Bound<'py, Self>) -> PyResult<Option<Bound<'py, PyAny>>> {
        if slf.get().scene.is_none() {
            return Ok(None);
        }
        crate::figures::repr_png(slf.as_any())
    }

    /// What a notebook shows: the picture of `_repr_png_` (when matplotlib is installed) above
    /// a table of what this is.
    fn _repr_html_<'py>(slf: &Bound<'py, Self>) -> PyResult<String> {
        crate::figures::repr_html(slf.as_any())
    }

    fn __repr__(&self) -> String {
        format!(
            "Plan(planner={:?}, waypoints={}, length={:.4})",
            self.report.planner,
            self.report.configs.len(),
            self.report.length
        )
    }
}

fn json_to_py<'py>(
    py: Python<'py>,
    text: &Result<String, serde_json::Error>,
) -> PyResult<Bound<'py, PyAny>> {
    let text = text.as_ref().map_err(|e| value_error(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text.as_str(),))
}
