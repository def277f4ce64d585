//! Planning: the planner choice and its arguments, `Scene.plan`'s body, and the `Plan` class.

use crate::args::{count_arg, seed_arg};
use crate::scene::Scene;
use crate::{PlanError, value_error};
use cspace_collision::Exact;
use cspace_map::{MapRequest, Progress};
use cspace_prm::{
    EdgeMode, PathReport, Planner, Planning, PrmParams, RrtParams, Smoothing, Termination,
};
use numpy::{IntoPyArray, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

/// `Scene.plan`'s arguments, as Python gave them.
pub(crate) struct PlanArgs<'a, 'py> {
    pub planner: &'a str,
    pub samples: Option<i64>,
    pub k: Option<i64>,
    pub seed: i128,
    pub edges: Option<&'a str>,
    pub resolution: Option<f64>,
    pub max_draws: Option<i64>,
    pub smoothing: Option<i64>,
    pub grid_resolution: Option<i64>,
    pub range: Option<f64>,
    pub time_limit: Option<f64>,
    pub start: Option<&'a Bound<'py, PyAny>>,
    pub goal: Option<&'a Bound<'py, PyAny>>,
    pub goal_point: Option<(f64, f64)>,
}

/// Plans as `cspace plan` does (see `Scene.plan`'s docs).
pub(crate) fn plan(scene: &Scene, py: Python<'_>, args: PlanArgs<'_, '_>) -> PyResult<Plan> {
    let PlanArgs {
        planner,
        samples,
        k,
        seed,
        edges,
        resolution,
        max_draws,
        smoothing,
        grid_resolution,
        range,
        time_limit,
        start,
        goal,
        goal_point,
    } = args;
    let choice = PlannerChoice::parse(planner)?;
    // Refuse what the chosen planner would silently ignore.
    let given = [
        ("samples", samples.is_some()),
        ("k", k.is_some()),
        ("max_draws", max_draws.is_some()),
        ("edges", edges.is_some()),
        ("resolution", resolution.is_some()),
        ("smoothing", smoothing.is_some()),
        ("grid_resolution", grid_resolution.is_some()),
        ("range", range.is_some()),
    ];
    for (name, is_given) in given {
        if is_given && !choice.takes(name) {
            return Err(value_error(format!(
                "{name}: the {} planner takes no `{name}` (it takes {})",
                choice.name(),
                choice.arguments()
            )));
        }
    }
    let seed = seed_arg(seed, "seed")?;
    let edges = match edges {
        None | Some("certified") => EdgeMode::Certified,
        Some("discrete") => EdgeMode::Discrete {
            resolution: resolution.unwrap_or(EdgeMode::DEFAULT_RESOLUTION),
        },
        Some(other) => {
            return Err(value_error(format!(
                "edges: unknown edge mode `{other}`: expected certified or discrete"
            )));
        }
    };
    let smoothing = Smoothing {
        iterations: smoothing.map_or(Ok(Smoothing::default().iterations), |n| {
            count_arg(n, "smoothing")
        })?,
        seed,
    };
    if smoothing.iterations > MAX_SMOOTHING {
        return Err(value_error(format!(
            "smoothing: {}: at most {MAX_SMOOTHING} shortcut attempts",
            smoothing.iterations
        )));
    }
    let mut termination = Termination::never();
    if let Some(s) = time_limit {
        if !(s.is_finite() && s > 0.0 && s <= MAX_TIME_LIMIT) {
            return Err(value_error(format!(
                "time_limit: {s}: a number of seconds above 0 (at most {MAX_TIME_LIMIT:e})"
            )));
        }
        termination = termination.with_timeout(std::time::Duration::from_secs_f64(s));
    }
    let (start, goal) = scene.query(start, goal, goal_point)?;
    let goal = goal.with_seed(seed);
    // As `cspace plan`: the obstacles out of reach are dropped (they would change the
    // certified steps, so the collision counts).
    let exact = Exact::new(scene.scene.world().within_reach());
    let origin = &scene.scene.origin;
    let planned = match choice {
        PlannerChoice::Roadmap(planner) => {
            let defaults = PrmParams::default();
            let params = PrmParams {
                planner,
                samples: samples.map_or(Ok(defaults.samples), |n| count_arg(n, "samples"))?,
                k: k.map_or(Ok(defaults.k), |n| count_arg(n, "k"))?,
                seed,
                edges,
                max_draws: max_draws.map(|n| count_arg(n, "max_draws")).transpose()?,
                ..defaults
            };
            params.validate().map_err(|e| value_error(e.to_string()))?;
            let planning = Planning::from(params)
                .with_smoothing(smoothing)
                .with_termination(termination.clone());
            py.detach(|| {
                cspace_prm::plan(&exact, &start, &goal, &planning).map(|p| (p.path, p.stats))
            })
        }
        PlannerChoice::RrtConnect => {
            let params = RrtParams {
                range,
                seed,
                edges,
                ..RrtParams::default()
            };
            params.validate().map_err(|e| value_error(e.to_string()))?;
            py.detach(|| {
                cspace_prm::plan_rrt_connect_goal(
                    &exact,
                    &params,
                    &start,
                    &goal,
                    &smoothing,
                    &termination,
                )
                .map(|p| (p.path, p.stats))
            })
        }
        PlannerChoice::Grid => {
            let n = match grid_resolution {
                None => DEFAULT_GRID_RESOLUTION,
                Some(n) => count_arg(n, "grid_resolution")?,
            };
            if !(2..=MAX_GRID_RESOLUTION).contains(&n) {
                return Err(value_error(format!(
                    "grid_resolution: {n}: must be at least 2 and at most {MAX_GRID_RESOLUTION} \
                         (the grid planner needs about 40 bytes of memory per cell)"
                )));
            }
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
            let request = MapRequest::new(n).progress(Progress::Hidden);
            py.detach(|| {
                cspace_prm::plan_grid(&exact, &request, &start, &goal, &termination)
                    .map(|p| (p.path, p.stats))
            })
        }
    };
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
    })
}

/// The planners `Scene.plan` offers, as `cspace plan --planner` names them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum PlannerChoice {
    Roadmap(Planner),
    RrtConnect,
    Grid,
}

impl PlannerChoice {
    const NAMES: &'static str = "prm, prm-star, lazy-prm, rrt-connect or grid";

    fn parse(name: &str) -> PyResult<Self> {
        Ok(match name {
            "prm" => Self::Roadmap(Planner::Prm),
            "prm-star" => Self::Roadmap(Planner::PrmStar),
            "lazy-prm" => Self::Roadmap(Planner::LazyPrm),
            "rrt-connect" => Self::RrtConnect,
            "grid" => Self::Grid,
            other => {
                return Err(value_error(format!(
                    "planner: unknown planner `{other}`: expected {}",
                    Self::NAMES
                )));
            }
        })
    }

    fn name(self) -> &'static str {
        match self {
            Self::Roadmap(p) => p.name(),
            Self::RrtConnect => "rrt-connect",
            Self::Grid => "grid",
        }
    }

    /// The planner-specific arguments of `Scene.plan` this planner takes.
    fn arguments(self) -> &'static str {
        match self {
            Self::Roadmap(_) => "samples, k, edges, resolution, max_draws, smoothing",
            Self::RrtConnect => "range, edges, resolution, smoothing",
            Self::Grid => "grid_resolution",
        }
    }

    fn takes(self, argument: &str) -> bool {
        self.arguments().split(", ").any(|a| a == argument)
    }
}

/// `cspace plan --grid-resolution`'s default.
const DEFAULT_GRID_RESOLUTION: usize = 512;

/// Largest grid: the grid planner's A* keeps about 40 bytes per cell (as the CLI).
const MAX_GRID_RESOLUTION: usize = 4096;

/// Most shortcut attempts (as the CLI's `--smoothing`).
const MAX_SMOOTHING: usize = 1_000_000;

/// Longest time limit, seconds (as the CLI's `--time-limit`).
const MAX_TIME_LIMIT: f64 = 1e7;

/// A planning error: `ValueError` for the caller's arguments, `cspace.PlanError` (prefixed with
/// the scene's origin, as the CLI says it) for a query that cannot be answered.
fn plan_err(e: cspace_prm::PlanError, origin: &str) -> PyErr {
    use cspace_prm::PlanError as E;
    match e {
        E::BadParameter { .. }
        | E::WrongDimension { .. }
        | E::BadConfiguration { .. }
        | E::Map(_) => value_error(e.to_string()),
        e => PlanError::new_err(format!("{origin}: {e}")),
    }
}

/// A planned path, from `Scene.plan`: what `cspace plan` writes to `path.json`.
#[pyclass(frozen, module = "cspace")]
pub(crate) struct Plan {
    report: PathReport,
    dof: usize,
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
