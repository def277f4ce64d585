//! The `cspace` Python module (its native part, `cspace._cspace`): scenes, collision checks on
//! NumPy arrays, C-space and task-space maps, and planning, as thin wrappers over the cspace
//! crates.
//!
//! Everything here converts arguments, releases the GIL around the work and converts results;
//! the work itself (validation, back ends, map building, planning and its defaults) is the
//! crates'. Bad arguments raise `ValueError` naming the argument, a bad scene raises
//! `cspace.SceneError`, a planning failure `cspace.PlanError` (both `ValueError` subclasses).

use cspace_collision::{
    Backend, CircleTree, Clearances, CollisionChecker, CollisionReport, Exact, Hit, Verdicts,
};
use cspace_map::{MapRequest, Progress, TaskRequest};
use cspace_prm::{
    EdgeMode, PathReport, Planner, Planning, PrmParams, RrtParams, Smoothing, Termination,
};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;

mod points;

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

fn value_error(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

/// The back end called `name`, the tree at `depth`.
fn parse_backend(backend: &str, depth: Option<i64>) -> PyResult<Backend> {
    let depth = match depth {
        None => CircleTree::DEFAULT_DEPTH,
        Some(d) => u32::try_from(d)
            .map_err(|_| value_error(format!("depth: {d}: allowed 1 to {MAX_DEPTH}")))?,
    };
    let kind: Backend = backend
        .parse()
        .map_err(|e: String| value_error(format!("backend: {e}")))?;
    if depth == 0 || depth > MAX_DEPTH {
        return Err(value_error(format!(
            "depth: {depth}: allowed 1 to {MAX_DEPTH} (depth 1 is the root circle alone, depth d has 2^(d-1) leaves per link)"
        )));
    }
    Ok(kind.with_tree_depth(depth))
}

/// The back end called `name` over the scene's world, the tree at `depth`.
fn build_checker(
    scene: &cspace_scene::Scene,
    backend: &str,
    depth: Option<i64>,
) -> PyResult<Box<dyn CollisionChecker>> {
    Ok(parse_backend(backend, depth)?.build(scene.world()))
}

/// A count or size argument: a non-negative integer that fits `usize`.
fn count_arg(value: i64, arg: &str) -> PyResult<usize> {
    usize::try_from(value)
        .map_err(|_| value_error(format!("{arg}: {value}: must be a non-negative integer")))
}

/// A seed argument: an integer from 0 to 2^64 - 1.
fn seed_arg(value: i128, arg: &str) -> PyResult<u64> {
    u64::try_from(value).map_err(|_| {
        value_error(format!(
            "{arg}: {value}: a seed is an integer from 0 to 2^64 - 1"
        ))
    })
}

/// Most angles `Scene.sample` draws at once (1 GiB of float64).
const MAX_SAMPLE_ANGLES: usize = 1 << 27;

/// Largest circle-tree depth accepted (`2^20` leaves per link), as on the command line.
const MAX_DEPTH: u32 = 21;

/// Rows `collides_many` gives one rayon task: large enough that splitting costs nothing per
/// row, small enough (10^6 rows make 245 tasks) to balance two or more threads.
const ROWS_PER_TASK: usize = 4096;

/// Largest C-space map resolution accepted per axis: the map crate's, as the CLI's.
const MAX_RESOLUTION: usize = cspace_map::MAX_MAP_RESOLUTION;

/// Reads a 1-D configuration: a float64 NumPy array, or any sequence of numbers.
fn read_configuration(q: &Bound<'_, PyAny>, arg: &str, dof: usize) -> PyResult<Vec<f64>> {
    let v: Vec<f64> = if q.is_instance_of::<pyo3::types::PyList>()
        || q.is_instance_of::<pyo3::types::PyTuple>()
    {
        q.extract::<Vec<f64>>().map_err(|_| {
            value_error(format!(
                "{arg}: expected a 1-D sequence of {dof} angles (radians), got {}",
                describe_type(q)
            ))
        })?
    } else if let Ok(a) = q.extract::<PyReadonlyArray1<'_, f64>>() {
        a.as_array().to_vec()
    } else if q.is_instance_of::<pyo3::types::PyString>() {
        return Err(value_error(format!(
            "{arg}: expected a 1-D sequence of {dof} angles (radians), got a string"
        )));
    } else {
        q.extract::<Vec<f64>>().map_err(|_| {
            value_error(format!(
                "{arg}: expected a 1-D sequence of {dof} angles (radians), got {}",
                describe_type(q)
            ))
        })?
    };
    Ok(v)
}

fn describe_type(obj: &Bound<'_, PyAny>) -> String {
    let ty = obj
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "an object".into());
    match obj.getattr("shape") {
        Ok(shape) => format!("a {ty} of shape {shape}"),
        Err(_) => format!("a {ty}"),
    }
}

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
struct Scene {
    scene: Arc<cspace_scene::Scene>,
}

fn scene_err(e: cspace_scene::SceneError) -> PyErr {
    SceneError::new_err(e.to_string())
}

impl Scene {
    fn wrap(scene: cspace_scene::Scene) -> Self {
        Self {
            scene: Arc::new(scene),
        }
    }

    /// A configuration argument, checked as the CLI checks `--theta`: one finite angle per joint,
    /// within the joint limits.
    fn configuration(&self, q: &Bound<'_, PyAny>, arg: &str) -> PyResult<Vec<f64>> {
        let dof = self.scene.arm.dof();
        let v = read_configuration(q, arg, dof)?;
        self.check(&v, arg)?;
        Ok(v)
    }

    fn check(&self, q: &[f64], arg: &str) -> PyResult<()> {
        self.scene
            .check_configuration(arg, q)
            .map_err(|e| value_error(format!("{}: {}", e.field, e.message)))
    }

    /// The start and goal of a plan: the arguments given, else the scene's query.
    fn query(
        &self,
        start: Option<&Bound<'_, PyAny>>,
        goal: Option<&Bound<'_, PyAny>>,
        goal_point: Option<(f64, f64)>,
    ) -> PyResult<(Vec<f64>, cspace_prm::Goal)> {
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
    fn home(&self) -> Vec<f64> {
        self.scene
            .query
            .as_ref()
            .map(|q| q.start.clone())
            .unwrap_or_else(|| vec![0.0; self.scene.arm.dof()])
    }
}

#[pymethods]
impl Scene {
    /// Scenes come from files or text: `Scene.load(path)`, `Scene.seed()`,
    /// `Scene.from_toml(text)` or `Scene.from_json(text)`.
    #[new]
    #[pyo3(signature = (*_args, **_kwargs))]
    fn new(_args: &Bound<'_, PyTuple>, _kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Err(pyo3::exceptions::PyTypeError::new_err(
            "Scene() takes no arguments: load a scene with Scene.load(path), Scene.seed(), \
             Scene.from_toml(text) or Scene.from_json(text)",
        ))
    }

    /// Loads a scene file: TOML, or JSON when the name ends in `.json`.
    ///
    /// Raises `cspace.SceneError` (a `ValueError`) naming the file, the field and the rule.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        py.detach(|| cspace_scene::Scene::load(&path))
            .map(Self::wrap)
            .map_err(scene_err)
    }

    /// The study's scene (`scenes/seed.toml`, embedded): the default of every CLI command.
    #[staticmethod]
    fn seed() -> Self {
        Self::wrap(cspace_scene::Scene::seed())
    }

    /// A scene from TOML text; `origin` names it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, origin = "<string>"))]
    fn from_toml(text: &str, origin: &str) -> PyResult<Self> {
        cspace_scene::Scene::from_toml_str(text, origin)
            .map(Self::wrap)
            .map_err(scene_err)
    }

    /// A scene from JSON text; `origin` names it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, origin = "<string>"))]
    fn from_json(text: &str, origin: &str) -> PyResult<Self> {
        cspace_scene::Scene::from_json_str(text, origin)
            .map(Self::wrap)
            .map_err(scene_err)
    }

    /// The same scene with one more obstacle: `points`, an `(N, 2)` array of x, y in metres
    /// (float32 or float64), each point a closed disc of `radius` metres (0 allowed), as a
    /// laser scan or a point cloud gives them. Returns a new scene; raises `ValueError` for a
    /// wrong shape, a NaN or infinite coordinate (naming its row) or a bad radius.
    fn with_points(
        &self,
        py: Python<'_>,
        points: &Bound<'_, PyAny>,
        radius: f64,
    ) -> PyResult<Self> {
        points::with_points(py, &self.scene, points, radius).map(Self::wrap)
    }

    /// The scene's name.
    #[getter]
    fn name(&self) -> &str {
        &self.scene.name
    }

    /// Where the scene came from (a path, or a name such as `seed.toml`), as errors name it.
    #[getter]
    fn origin(&self) -> &str {
        &self.scene.origin
    }

    /// The number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.scene.arm.dof()
    }

    /// The link lengths, metres, base first.
    #[getter]
    fn links<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.scene.arm.links().to_vec().into_pyarray(py)
    }

    /// The arm's base point `(x, y)`.
    #[getter]
    fn base(&self) -> (f64, f64) {
        let b = self.scene.arm.base();
        (b.x, b.y)
    }

    /// `"relative"` (each angle from the previous link) or `"absolute"` (each angle in the world
    /// frame, as the study reads them).
    #[getter]
    fn convention(&self) -> &'static str {
        match self.scene.arm.convention() {
            cspace_arm::AngleConvention::Relative => "relative",
            cspace_arm::AngleConvention::Absolute => "absolute",
        }
    }

    /// Each joint's limits `(lo, hi)` in radians, or `None` for a joint that wraps round.
    #[getter]
    fn limits(&self) -> Vec<Option<(f64, f64)>> {
        self.scene
            .arm
            .limits()
            .iter()
            .map(|l| l.map(|l| (l.lo, l.hi)))
            .collect()
    }

    /// `n` configurations drawn uniformly from the joint space (each joint over its limits, or
    /// a full turn), shape `(n, dof)`: the same draws as `cspace compare --samples n --seed
    /// seed`.
    #[pyo3(signature = (n, seed = 1))]
    fn sample<'py>(
        &self,
        py: Python<'py>,
        n: i64,
        seed: i128,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = count_arg(n, "n")?;
        let seed = seed_arg(seed, "seed")?;
        let dof = self.scene.arm.dof();
        if n.saturating_mul(dof) > MAX_SAMPLE_ANGLES {
            return Err(value_error(format!(
                "n: {n}: at most {} configurations of {dof} joints",
                MAX_SAMPLE_ANGLES / dof.max(1)
            )));
        }
        let space = self.scene.arm.joint_space();
        let flat = py.detach(|| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut flat = vec![0.0; n * dof];
            for q in flat.chunks_exact_mut(dof.max(1)) {
                space.sample_into(&mut rng, q);
            }
            flat
        });
        flat.into_pyarray(py).reshape([n, dof])
    }

    /// The number of obstacles (contacts refer to them by index, 0-based, in file order).
    #[getter]
    fn obstacle_count(&self) -> usize {
        self.scene.obstacles.len()
    }

    /// Whether non-adjacent links may collide with each other.
    #[getter]
    fn self_collision(&self) -> bool {
        self.scene.self_collision
    }

    /// The plotting frame `((xmin, ymin), (xmax, ymax))`.
    #[getter]
    fn workspace(&self) -> ((f64, f64), (f64, f64)) {
        let w = &self.scene.workspace;
        ((w.min.x, w.min.y), (w.max.x, w.max.y))
    }

    /// The query start, shape `(dof,)`, or `None` when the scene has no query.
    #[getter]
    fn start<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.scene
            .query
            .as_ref()
            .map(|q| q.start.clone().into_pyarray(py))
    }

    /// The query's goal configuration, shape `(dof,)`, or `None` (no query, or a goal point).
    #[getter]
    fn goal<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        match self.scene.query.as_ref().map(|q| &q.goal) {
            Some(cspace_scene::Goal::Config(g)) => Some(g.clone().into_pyarray(py)),
            _ => None,
        }
    }

    /// The query's goal point `(x, y)` for the end effector, or `None` (no query, or a goal
    /// configuration).
    #[getter]
    fn goal_point(&self) -> Option<(f64, f64)> {
        match self.scene.query.as_ref().map(|q| &q.goal) {
            Some(cspace_scene::Goal::Point { target: p, .. }) => Some((p.x, p.y)),
            _ => None,
        }
    }

    /// A digest of everything that decides collisions (arm, obstacles, self-collision).
    #[getter]
    fn fingerprint(&self) -> String {
        self.scene.fingerprint()
    }

    /// The scene as TOML text (loads back to the same scene).
    fn to_toml(&self) -> String {
        self.scene.to_toml()
    }

    /// The base and every joint position and the end effector at configuration `q`: shape
    /// `(dof + 1, 2)`, for drawing the arm.
    fn joint_positions<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.configuration(q, "q")?;
        let points = self
            .scene
            .arm
            .joint_positions(&q)
            .map_err(|e| value_error(format!("q: {e}")))?;
        let flat: Vec<f64> = points.iter().flat_map(|p| [p.x, p.y]).collect();
        flat.into_pyarray(py).reshape([points.len(), 2])
    }

    /// A collision checker over this scene: `"tree"` (the bounding-circle tree, conservative,
    /// at `depth` in the study's numbering: depth 1 is the root circle alone; `None` takes
    /// `cspace.DEFAULT_DEPTH`), `"exact"` (closed form) or `"parry"` (the parry2d oracle).
    #[pyo3(signature = (backend = "exact", depth = None))]
    fn checker(&self, backend: &str, depth: Option<i64>) -> PyResult<Checker> {
        let kind = parse_backend(backend, depth)?;
        let checker = kind.build(self.scene.world());
        let depth = match kind {
            Backend::Tree { depth } => Some(depth),
            _ => None,
        };
        Ok(Checker {
            scene: Scene {
                scene: self.scene.clone(),
            },
            checker,
            depth,
        })
    }

    /// The C-space map as a `uint8` array `(N, N)`, `N = resolution`: 255 free, 0 collision;
    /// row `i` is the index of the first axis (θ1 for a 2-joint arm), column `j` the second,
    /// exactly as `cspace map` writes `cspace.pgm`.
    ///
    /// Arms of more than two joints get a slice through `joints` (default `(0, 1)`) with the
    /// other joints at `at` (default: the query start, or zeros), as the CLI's `--slice`/`--at`.
    ///
    /// `resolution` is 2 to 65 536, as the CLI's; the map and the array it returns must fit
    /// the default memory budget of 1 GiB together (about 30 000 at most).
    #[pyo3(signature = (resolution = 512, backend = "exact", depth = None, joints = None, at = None))]
    fn cspace_map<'py>(
        &self,
        py: Python<'py>,
        resolution: i64,
        backend: &str,
        depth: Option<i64>,
        joints: Option<(i64, i64)>,
        at: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<u8>>> {
        let resolution = count_arg(resolution, "resolution")?;
        if !(2..=MAX_RESOLUTION).contains(&resolution) {
            return Err(value_error(format!(
                "resolution: {resolution}: allowed 2 to {MAX_RESOLUTION} samples per joint"
            )));
        }
        // The bit grid and the byte array returned, both held at the end.
        let needed = cspace_map::CspaceMap::bytes_needed(resolution, 2)
            .saturating_add((resolution as u128).saturating_mul(resolution as u128));
        if needed > cspace_map::DEFAULT_MEMORY_BUDGET {
            return Err(value_error(format!(
                "resolution: {resolution}: the map and its array would need {}, more than the memory budget of {}",
                cspace_map::human_bytes(needed),
                cspace_map::human_bytes(cspace_map::DEFAULT_MEMORY_BUDGET)
            )));
        }
        let dof = self.scene.arm.dof();
        let checker = build_checker(&self.scene, backend, depth)?;
        let mut request = MapRequest::new(resolution).progress(Progress::Hidden);
        if joints.is_some() || at.is_some() || dof != 2 {
            if dof < 2 {
                return Err(value_error(format!(
                    "a {dof}-joint arm has no 2-D C-space map"
                )));
            }
            let (a, b) = joints.unwrap_or((0, 1));
            let (a, b) = (count_arg(a, "joints")?, count_arg(b, "joints")?);
            let at = match at {
                Some(at) => self.configuration(at, "at")?,
                None => self.home(),
            };
            request = request.slice(a, b, at);
        }
        let map = py
            .detach(|| cspace_map::build_map(checker.as_ref(), &request))
            .map_err(|e| value_error(e.to_string()))?;
        let grey = cspace_map::cspace_grey(&map).map_err(|e| value_error(e.to_string()))?;
        grey.into_pyarray(py).reshape([resolution, resolution])
    }

    /// The task-space map as a `uint8` array `(W, W)`, `W = resolution`, over the scene's
    /// workspace rectangle: 255 free (some collision-free configuration puts the end effector
    /// there), 128 blocked (reachable, but only in collision), 0 unreachable; row 0 is the
    /// largest y, column 0 the smallest x, as `taskspace.pgm`. Exact (inverse kinematics) for
    /// 2-joint arms, sampled (`samples` seeded configurations, default 10^6, as the CLI) for
    /// longer ones.
    #[pyo3(signature = (resolution = 512, backend = "exact", depth = None, samples = None, seed = 0))]
    fn task_map<'py>(
        &self,
        py: Python<'py>,
        resolution: i64,
        backend: &str,
        depth: Option<i64>,
        samples: Option<i64>,
        seed: i128,
    ) -> PyResult<Bound<'py, PyArray2<u8>>> {
        let resolution = count_arg(resolution, "resolution")?;
        let samples = match samples {
            None => TaskRequest::DEFAULT_SAMPLES,
            Some(n) => count_arg(n, "samples")?,
        };
        let seed = seed_arg(seed, "seed")?;
        let checker = build_checker(&self.scene, backend, depth)?;
        let w = &self.scene.workspace;
        let request = TaskRequest::new(w.min, w.max, resolution)
            .samples(samples)
            .seed(seed)
            .progress(Progress::Hidden);
        let map = py
            .detach(|| cspace_map::task_map(checker.as_ref(), &request))
            .map_err(|e| value_error(format!("resolution: {e}")))?;
        let grey = cspace_map::taskspace_grey(&map);
        grey.into_pyarray(py).reshape([resolution, resolution])
    }

    /// Plans a path over the exact back end, as `cspace plan` does: the same arguments give
    /// the same path as `cspace plan --seed SEED ...` (its `path.json`).
    ///
    /// `planner`:
    ///
    /// - `"prm"`, `"prm-star"`, `"lazy-prm"`: a probabilistic roadmap of `samples` nodes
    ///   (`k` neighbours; PRM* chooses its own and ignores `k`, as the CLI), answered by A* and
    ///   smoothed;
    /// - `"rrt-connect"`: RRT-Connect (OMPL's defaults; `range` is its longest extension in
    ///   radians), smoothed the same way;
    /// - `"grid"`: A* on the `grid_resolution`² C-space map (2-joint arms and a goal
    ///   configuration only): resolution-complete, the reference.
    ///
    /// `edges` is `"certified"` (the whole motion is collision-free) or `"discrete"` (checked
    /// every `resolution` radians; ignored with certified edges, as by the CLI). `smoothing` is
    /// the number of random shortcut attempts. Arguments left `None` take `cspace plan`'s
    /// defaults (1000 samples, k = 10, certified edges, 200 shortcut attempts, a 512² grid);
    /// an argument the chosen planner does not take raises `ValueError`. `start` and `goal` (a configuration) or `goal_point` (an
    /// end-effector point `(x, y)`) replace the scene's query. `time_limit` (seconds) stops the
    /// planner itself once it has run that long (checked inside roadmap construction, the
    /// query, RRT-Connect's iterations and smoothing; the grid planner checks it after its map).
    ///
    /// Raises `cspace.PlanError` when there is no path, the start or goal is in collision, the
    /// goal point cannot be reached or the time limit ran out; `ValueError` for a bad argument.
    #[pyo3(signature = (planner = "prm", samples = None, k = None, seed = 1, edges = None, resolution = None, max_draws = None, smoothing = None, grid_resolution = None, range = None, time_limit = None, start = None, goal = None, goal_point = None))]
    #[allow(clippy::too_many_arguments)]
    fn plan(
        &self,
        py: Python<'_>,
        planner: &str,
        samples: Option<i64>,
        k: Option<i64>,
        seed: i128,
        edges: Option<&str>,
        resolution: Option<f64>,
        max_draws: Option<i64>,
        smoothing: Option<i64>,
        grid_resolution: Option<i64>,
        range: Option<f64>,
        time_limit: Option<f64>,
        start: Option<&Bound<'_, PyAny>>,
        goal: Option<&Bound<'_, PyAny>>,
        goal_point: Option<(f64, f64)>,
    ) -> PyResult<Plan> {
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
        let (start, goal) = self.query(start, goal, goal_point)?;
        let goal = goal.with_seed(seed);
        // As `cspace plan`: the obstacles out of reach are dropped (they would change the
        // certified steps, so the collision counts).
        let exact = Exact::new(self.scene.world().within_reach());
        let origin = &self.scene.origin;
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
                if self.scene.arm.dof() != 2 {
                    return Err(value_error(format!(
                        "planner: the grid planner plans on the 2-D C-space map of a 2-joint arm; \
                         this arm has {} joints: use planner=\"prm\"",
                        self.scene.arm.dof()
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
            report: PathReport::new(choice.name(), self.scene.arm.convention(), &path, stats),
            dof: self.scene.arm.dof(),
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "Scene(name={:?}, dof={}, obstacles={}, origin={:?})",
            self.scene.name,
            self.scene.arm.dof(),
            self.scene.obstacles.len(),
            self.scene.origin
        )
    }
}

/// A collision checker over a scene, from `Scene.checker(backend, depth)`.
///
/// `collides(q)` answers one configuration, `collides_many(Q)` an `(N, dof)` array of them in
/// parallel without holding the GIL; `contacts(q)` lists what touches, `clearance(q)` gives the
/// distance to the nearest obstacle (exact back ends). Configurations are checked as the CLI
/// checks `--theta`: one finite angle per joint, within the joint limits.
#[pyclass(frozen, module = "cspace")]
struct Checker {
    scene: Scene,
    checker: Box<dyn CollisionChecker>,
    depth: Option<u32>,
}

impl Checker {
    fn report(&self, q: &Bound<'_, PyAny>) -> PyResult<CollisionReport> {
        let q = self.scene.configuration(q, "q")?;
        Ok(self.checker.report(&q))
    }
}

#[pymethods]
impl Checker {
    /// The back end: `"tree"`, `"exact"` or `"parry"`.
    #[getter]
    fn backend(&self) -> &'static str {
        self.checker.name()
    }

    /// The circle tree's depth (study numbering), or `None` for the other back ends.
    #[getter]
    fn depth(&self) -> Option<u32> {
        self.depth
    }

    /// The number of joints a configuration has.
    #[getter]
    fn dof(&self) -> usize {
        self.scene.scene.arm.dof()
    }

    /// What the verdicts guarantee: `"exact"` (a contact is reported exactly when a link
    /// touches), `"conservative"` (no contact is ever missed; a reported one lies within the
    /// back end's margin, as the circle tree's) or `"approximate"`.
    #[getter]
    fn verdicts(&self) -> &'static str {
        match self.checker.verdicts() {
            Verdicts::Exact => "exact",
            Verdicts::Conservative(_) => "conservative",
            Verdicts::Approximate => "approximate",
        }
    }

    /// What distances the back end computes: `"exact"`, `"lower-bound"` or `"none"` (then
    /// `clearance` raises).
    #[getter]
    fn clearances(&self) -> &'static str {
        match self.checker.clearances() {
            Clearances::Exact => "exact",
            Clearances::LowerBound => "lower-bound",
            Clearances::None => "none",
        }
    }

    /// Whether the arm at configuration `q` (any 1-D sequence of `dof` angles, radians)
    /// touches an obstacle (or itself, with self-collision on).
    fn collides(&self, q: &Bound<'_, PyAny>) -> PyResult<bool> {
        let q = self.scene.configuration(q, "q")?;
        Ok(self.checker.collides(&q))
    }

    /// The verdicts for every row of `Q`, an `(N, dof)` array of configurations: a `bool` array
    /// `(N,)`. Other numeric dtypes and non-contiguous arrays are converted to contiguous
    /// float64; the rows are checked in parallel with the GIL released.
    #[allow(non_snake_case)]
    fn collides_many<'py>(
        &self,
        py: Python<'py>,
        Q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let dof = self.dof();
        let np = py.import("numpy")?;
        let arr = np.call_method1("asarray", (Q,)).map_err(|e| {
            value_error(format!(
                "Q: expected an (N, {dof}) array of angles, got {}: {e}",
                describe_type(Q)
            ))
        })?;
        let kind: String = arr.getattr("dtype")?.getattr("kind")?.extract()?;
        if !matches!(kind.as_str(), "f" | "i" | "u") {
            return Err(value_error(format!(
                "Q: expected an (N, {dof}) array of real numbers, got dtype {}",
                arr.getattr("dtype")?
            )));
        }
        let ndim: usize = arr.getattr("ndim")?.extract()?;
        let shape: Vec<usize> = arr.getattr("shape")?.extract()?;
        if ndim != 2 || shape[1] != dof {
            return Err(value_error(format!(
                "Q: expected shape (N, {dof}) (one row per configuration), got {:?}",
                PyTuple::new(py, &shape)?.to_string()
            )));
        }
        let kwargs = PyDict::new(py);
        kwargs.set_item("dtype", np.getattr("float64")?)?;
        let arr = np.call_method("ascontiguousarray", (arr,), Some(&kwargs))?;
        let arr: PyReadonlyArray2<'py, f64> = arr.extract()?;
        let flat = arr.as_slice().map_err(|e| value_error(format!("Q: {e}")))?;
        let scene = &self.scene.scene;
        let checker = self.checker.as_ref();
        let n = flat.len() / dof.max(1);
        let verdicts = py.detach(|| -> Result<Vec<bool>, usize> {
            // One pass: each row is checked as `--theta` is checked (finite, within limits)
            // and then for collisions, in blocks of rows per task so that rayon's splitting
            // costs nothing per row. A bad row marks its block; the first bad row is then
            // found in order, so the error names the same row on any thread count.
            let mut out = vec![false; n];
            let any_bad = out
                .par_chunks_mut(ROWS_PER_TASK)
                .zip(flat.par_chunks(ROWS_PER_TASK * dof.max(1)))
                .map(|(verdicts, rows)| {
                    let mut bad = false;
                    for (v, q) in verdicts.iter_mut().zip(rows.chunks_exact(dof.max(1))) {
                        if scene.check_configuration("Q", q).is_err() {
                            bad = true;
                        } else {
                            *v = checker.collides(q);
                        }
                    }
                    bad
                })
                .reduce(|| false, |a, b| a | b);
            if any_bad {
                let row = flat
                    .chunks_exact(dof.max(1))
                    .position(|q| scene.check_configuration("Q", q).is_err())
                    .unwrap_or(0);
                return Err(row);
            }
            Ok(out)
        });
        match verdicts {
            Ok(v) => Ok(v.into_pyarray(py)),
            Err(row) => {
                let q = &flat[row * dof..(row + 1) * dof];
                Err(self
                    .scene
                    .check(q, &format!("Q[{row}]"))
                    .err()
                    .unwrap_or_else(|| value_error(format!("Q[{row}]: not a configuration"))))
            }
        }
    }

    /// Every obstacle contact at `q` as `(link, obstacle)` pairs, 0-based, sorted (links from
    /// the base; obstacles in file order). Empty when `q` is free of obstacles.
    fn contacts(&self, q: &Bound<'_, PyAny>) -> PyResult<Vec<(usize, usize)>> {
        Ok(self
            .report(q)?
            .contacts
            .iter()
            .filter_map(|c| match c.with {
                Hit::Obstacle(o) => Some((c.link, o)),
                Hit::Link(_) => None,
            })
            .collect())
    }

    /// Every self-collision at `q` as `(link, other_link)` pairs with `link < other_link`.
    fn self_contacts(&self, q: &Bound<'_, PyAny>) -> PyResult<Vec<(usize, usize)>> {
        Ok(self
            .report(q)?
            .contacts
            .iter()
            .filter_map(|c| match c.with {
                Hit::Link(l) if c.link < l => Some((c.link, l)),
                _ => None,
            })
            .collect())
    }

    /// The smallest distance (metres) between the arm at `q` and anything it could touch, `0`
    /// in contact; `None` when there is nothing to touch. Exact back ends only: the circle tree
    /// computes no distances and raises `ValueError`.
    fn clearance(&self, q: &Bound<'_, PyAny>) -> PyResult<Option<f64>> {
        let report = self.report(q)?;
        if self.checker.clearances() == Clearances::None {
            return Err(value_error(format!(
                "clearance: the {} back end computes no distances: use \"exact\" or \"parry\"",
                self.checker.name()
            )));
        }
        match report.clearance {
            Some(c) if c.is_finite() => Ok(Some(c)),
            Some(_) => Ok(None),
            None => Err(value_error(format!(
                "clearance: the {} back end computes no distances: use \"exact\" or \"parry\"",
                self.checker.name()
            ))),
        }
    }

    fn __repr__(&self) -> String {
        match self.depth {
            Some(d) => format!(
                "Checker(backend=\"tree\", depth={d}, scene={:?})",
                self.scene.scene.name
            ),
            None => format!(
                "Checker(backend={:?}, scene={:?})",
                self.checker.name(),
                self.scene.scene.name
            ),
        }
    }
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
struct Plan {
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

/// The native part of the `cspace` package (import `cspace`, not this).
#[pymodule]
fn _cspace(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<Scene>()?;
    m.add_class::<Checker>()?;
    m.add_class::<Plan>()?;
    m.add("SceneError", py.get_type::<SceneError>())?;
    m.add("PlanError", py.get_type::<PlanError>())?;
    m.add("DEFAULT_DEPTH", CircleTree::DEFAULT_DEPTH)?;
    m.add("BACKENDS", Backend::ALL.map(|b| b.name()).to_vec())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
