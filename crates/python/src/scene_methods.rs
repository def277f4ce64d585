//! The `Scene` class's Python methods: construction and loading, properties, checkers, maps,
//! and the entry to planning (the type itself is `scene.rs`'s).

use crate::args::{
    MAX_RESOLUTION, MAX_SAMPLE_ANGLES, build_checker, count_arg, floats_arg, parse_backend,
    seed_arg,
};
use crate::checker::Checker;
use crate::plan::{Plan, PlanArgs};
use crate::scene::{Scene, scene_err};
use crate::value_error;
use crate::values;
use cspace_collision::Backend;
use cspace_map::{MapRequest, Progress, TaskRequest};
use cspace_scene::{ArmSpec, SceneSpec};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods};
use pyo3::IntoPyObjectExt;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::PathBuf;

#[pymethods]
impl Scene {
    /// A scene from Python values, validated as a scene file is (the same rules and messages,
    /// naming the argument: `Scene(): links[1]: link length -0.2 is not allowed: ...`).
    ///
    /// `links` are the link lengths (metres), `base` the base point `(x, y)`; `circles` an
    /// `(N, 3)` array of discs `[x, y, r]`, `polygons` a sequence of `(M, 2)` vertex arrays
    /// (obstacle indices count the circles first, then the polygons); `convention` is
    /// `"relative"` or `"absolute"`; `limits` one `(lo, hi)` per joint (all joints limited, or
    /// `None`); `workspace` the plotting frame `((xmin, ymin), (xmax, ymax))` (default the unit
    /// square, as in files); `start` with `goal` (a configuration) or `goal_point` (an
    /// end-effector point) the query. Raises `cspace.SceneError`.
    #[new]
    #[pyo3(signature = (links, base, circles = None, polygons = None, link_radius = None, convention = "relative", limits = None, self_collision = false, workspace = None, start = None, goal = None, goal_point = None, name = "scene"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        links: &Bound<'_, PyAny>,
        base: &Bound<'_, PyAny>,
        circles: Option<&Bound<'_, PyAny>>,
        polygons: Option<&Bound<'_, PyAny>>,
        link_radius: Option<&Bound<'_, PyAny>>,
        convention: &str,
        limits: Option<&Bound<'_, PyAny>>,
        self_collision: bool,
        workspace: Option<&Bound<'_, PyAny>>,
        start: Option<&Bound<'_, PyAny>>,
        goal: Option<&Bound<'_, PyAny>>,
        goal_point: Option<&Bound<'_, PyAny>>,
        name: &str,
    ) -> PyResult<Self> {
        let (obstacles, n_circles) = values::obstacles_arg(circles, polygons)?;
        let spec = SceneSpec {
            name: Some(name.to_owned()),
            arm: ArmSpec {
                base: floats_arg(base, "base", None, "numbers (x, y)")?,
                links: floats_arg(links, "links", None, "link lengths (metres)")?,
                link_radius: link_radius.map_or(Ok(0.0), values::link_radius_arg)?,
                angles: values::convention_arg(convention)?,
                limits: values::limits_arg(limits)?,
                self_collision,
                max_velocity: None,
                max_acceleration: None,
            },
            workspace: values::workspace_arg(workspace)?,
            obstacles,
            query: values::query_arg(start, goal, goal_point, None)?,
        };
        cspace_scene::Scene::from_spec(&spec, values::CONSTRUCTED)
            .map(Self::wrap)
            .map_err(|e| values::argument_error(e, 0, n_circles))
    }

    /// A new scene with these obstacles added after the scene's own (`circles` an `(N, 3)`
    /// array of `[x, y, r]`, then `polygons` a sequence of `(M, 2)` arrays); validated as the
    /// constructor validates. The scene itself is unchanged.
    #[pyo3(signature = (circles = None, polygons = None))]
    fn with_obstacles(
        &self,
        circles: Option<&Bound<'_, PyAny>>,
        polygons: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let (added, n_circles) = values::obstacles_arg(circles, polygons)?;
        let mut spec = self.scene.to_spec();
        let first = spec.obstacles.len();
        spec.obstacles.extend(added);
        cspace_scene::Scene::from_spec(&spec, &self.scene.origin)
            .map(Self::wrap)
            .map_err(|e| values::argument_error(e, first, n_circles))
    }

    /// A new scene without obstacles (the arm, frame and query kept).
    fn without_obstacles(&self) -> Self {
        let mut scene = (*self.scene).clone();
        scene.obstacles.clear();
        scene.occupancy.clear();
        Self::wrap(scene)
    }

    /// A new scene with its query changed: `start` replaces the start, `goal` (a configuration)
    /// or `goal_point` (an end-effector point) the goal; what is not given is kept. Validated
    /// as the constructor validates.
    #[pyo3(signature = (start = None, goal = None, goal_point = None))]
    fn with_query(
        &self,
        start: Option<&Bound<'_, PyAny>>,
        goal: Option<&Bound<'_, PyAny>>,
        goal_point: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let mut spec = self.scene.to_spec();
        let query = values::query_arg(start, goal, goal_point, spec.query.as_ref())?;
        spec.query = Some(query.unwrap_or_default());
        cspace_scene::Scene::from_spec(&spec, &self.scene.origin)
            .map(Self::wrap)
            .map_err(|e| values::argument_error(e, usize::MAX, 0))
    }

    /// The obstacles as arrays: `{"circles": (N, 3) array of [x, y, r], "polygons": [(M, 2)
    /// array, ...]}` (an occupancy map's rectangles among the polygons), so that
    /// `Scene(links, base, **scene.obstacles())` rebuilds them. Contacts number obstacles in the
    /// scene's order, which for a file mixing both kinds is not circles-then-polygons.
    fn obstacles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        values::obstacles_dict(py, &self.scene.obstacles)
    }

    /// Scenes are equal when they are the same scene as values (name, arm, frame, obstacles,
    /// query); where they came from does not count.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Scene>()
            .is_ok_and(|o| o.get().scene.to_spec() == self.scene.to_spec())
    }

    /// Pickles as its values (occupancy maps with their cells, so that a worker process that
    /// cannot read the map files gets the same obstacles) and its origin.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let restore = py.get_type::<Scene>().getattr("_restore")?;
        let state = values::spec_to_state(py, &self.scene.to_spec())?;
        (restore, (state, self.scene.origin.clone())).into_bound_py_any(py)
    }

    /// Rebuilds a pickled scene (see `__reduce__`).
    #[staticmethod]
    fn _restore(state: &Bound<'_, PyAny>, origin: &str) -> PyResult<Self> {
        let spec = values::state_to_spec(state)?;
        cspace_scene::Scene::from_spec(&spec, origin)
            .map(Self::wrap)
            .map_err(scene_err)
    }

    /// Scenes are immutable: a copy is the scene itself.
    fn __copy__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    /// Scenes are immutable: a deep copy is the scene itself.
    fn __deepcopy__<'py>(slf: PyRef<'py, Self>, _memo: &Bound<'py, PyAny>) -> PyRef<'py, Self> {
        slf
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
        crate::points::with_points(py, &self.scene, points, radius).map(Self::wrap)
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
    /// `(dof + 1, 2)`, for drawing the arm. Given an `(N, dof)` array of configurations, all
    /// of them at once: shape `(N, dof + 1, 2)`.
    fn joint_positions<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let dof = self.scene.arm.dof();
        let batch = q
            .getattr("ndim")
            .ok()
            .and_then(|n| n.extract::<usize>().ok())
            == Some(2)
            || (q.is_instance_of::<pyo3::types::PyList>()
                && q.get_item(0).is_ok_and(|r| {
                    r.is_instance_of::<pyo3::types::PyList>() || r.getattr("ndim").is_ok()
                }));
        let rows: Vec<Vec<f64>> = if batch {
            let (flat, _) = crate::args::rows_arg(q, "q", dof, "configurations")?;
            flat.chunks_exact(dof.max(1)).map(<[f64]>::to_vec).collect()
        } else {
            vec![self.configuration(q, "q")?]
        };
        let mut flat = Vec::with_capacity(rows.len() * (dof + 1) * 2);
        for (i, row) in rows.iter().enumerate() {
            let arg = if batch {
                format!("q[{i}]")
            } else {
                "q".to_owned()
            };
            self.check(row, &arg)?;
            let points = self
                .scene
                .arm
                .joint_positions(row)
                .map_err(|e| value_error(format!("{arg}: {e}")))?;
            flat.extend(points.iter().flat_map(|p| [p.x, p.y]));
        }
        let array = flat.into_pyarray(py);
        if batch {
            Ok(array.reshape([rows.len(), dof + 1, 2])?.into_any())
        } else {
            Ok(array.reshape([dof + 1, 2])?.into_any())
        }
    }

    /// A collision checker over this scene: `"tree"` (the bounding-circle tree, conservative,
    /// at `depth` in the study's numbering: depth 1 is the root circle alone; `None` takes
    /// `cspace.DEFAULT_DEPTH`), `"exact"` (closed form) or `"parry"` (the parry2d oracle).
    #[pyo3(signature = (backend = "exact", depth = None))]
    fn checker(&self, backend: &str, depth: Option<i64>) -> PyResult<Checker> {
        Checker::new(self, backend, depth)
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
        joints: Option<&Bound<'py, PyAny>>,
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
            let (a, b) = crate::args::joints_arg(joints)?.unwrap_or((0, 1));
            let at = match at {
                Some(at) => self.configuration(at, "at")?,
                None => self.home(),
            };
            request = request.slice(a, b, at);
        }
        let map =
            crate::parallel::detach(py, || cspace_map::build_map(checker.as_ref(), &request))?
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
        let map = crate::parallel::detach(py, || cspace_map::task_map(checker.as_ref(), &request))?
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
    ///   (`k` neighbours; PRM* chooses its own and takes no `k`), answered by A* and smoothed;
    /// - `"rrt-connect"`: RRT-Connect (OMPL's defaults; `range` is its longest extension in
    ///   radians), smoothed the same way;
    /// - `"grid"`: A* on the `grid_resolution`² C-space map (2-joint arms and a goal
    ///   configuration only): resolution-complete, the reference.
    ///
    /// `edges` is `"certified"` (the whole motion is collision-free) or `"discrete"` (checked
    /// every `resolution` radians; `resolution` is refused with certified edges). `smoothing` is
    /// the number of random shortcut attempts. Arguments left `None` take `cspace plan`'s
    /// defaults (seed 1, 1000 samples, k = 10, certified edges, 200 shortcut attempts, a 512²
    /// grid); an argument the chosen planner does not take raises `ValueError`. `start` and
    /// `goal` (a configuration) or `goal_point` (an end-effector point `(x, y)`) replace the
    /// scene's query. `time_limit` (seconds) stops the planner itself once it has run that long
    /// (checked inside roadmap construction, the query, RRT-Connect's iterations and smoothing;
    /// the grid planner between the rows of its map and during its A*). Ctrl-C (any signal whose Python handler
    /// raises) stops a plan within about 50 ms and raises `KeyboardInterrupt`. `threads` (an
    /// integer) plans on that many threads of the calling thread's own (default: every core);
    /// the plan is the same on any number.
    ///
    /// `validity` is the user's own test, `validity(q) -> bool` for a configuration `q` (a
    /// float64 array `(dof,)`), or with `vectorized=True` `validity(Q) -> bool array` for an
    /// `(N, dof)` array: a configuration is free when the scene's exact checker and the test
    /// both say so. Discrete edges only (`edges="discrete"`: certified edges need clearance
    /// bounds a yes/no test cannot give). The GIL is taken only around each call; an exception
    /// the test raises stops the plan and is raised as itself.
    ///
    /// Raises `cspace.PlanError` when there is no path, the start or goal is in collision, the
    /// goal point cannot be reached or the time limit ran out; `ValueError` for a bad argument.
    #[pyo3(signature = (planner = "prm", samples = None, k = None, seed = None, edges = None, resolution = None, max_draws = None, smoothing = None, grid_resolution = None, range = None, time_limit = None, start = None, goal = None, goal_point = None, validity = None, vectorized = false, threads = None))]
    #[allow(clippy::too_many_arguments)]
    fn plan(
        &self,
        py: Python<'_>,
        planner: &str,
        samples: Option<&Bound<'_, PyAny>>,
        k: Option<&Bound<'_, PyAny>>,
        seed: Option<&Bound<'_, PyAny>>,
        edges: Option<&str>,
        resolution: Option<&Bound<'_, PyAny>>,
        max_draws: Option<&Bound<'_, PyAny>>,
        smoothing: Option<&Bound<'_, PyAny>>,
        grid_resolution: Option<&Bound<'_, PyAny>>,
        range: Option<&Bound<'_, PyAny>>,
        time_limit: Option<&Bound<'_, PyAny>>,
        start: Option<&Bound<'_, PyAny>>,
        goal: Option<&Bound<'_, PyAny>>,
        goal_point: Option<&Bound<'_, PyAny>>,
        validity: Option<&Bound<'_, PyAny>>,
        vectorized: bool,
        threads: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Plan> {
        crate::plan::plan(
            self,
            py,
            PlanArgs {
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
                validity,
                vectorized,
                threads,
            },
        )
    }

    /// `imshow`'s `extent` `(left, right, bottom, top)` for `cspace_map(resolution)` of
    /// `joints` (default `(0, 1)`) drawn as `grid.T` with `origin="lower"`: θa across, θb up,
    /// each cell centred on its sample angle (a wrapping joint's samples are `2πk/N`, a limited
    /// joint's run from `lo` to `hi`), so the extent is half a cell wider than the samples.
    #[pyo3(signature = (resolution = None, joints = None))]
    fn map_extent(
        &self,
        resolution: Option<&Bound<'_, PyAny>>,
        joints: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<(f64, f64, f64, f64)> {
        let n = crate::args::opt_count(resolution, "resolution")?.unwrap_or(512);
        if !(2..=MAX_RESOLUTION).contains(&n) {
            return Err(value_error(format!(
                "resolution: {n}: allowed 2 to {MAX_RESOLUTION} samples per joint"
            )));
        }
        let joints = crate::args::joints_arg(joints)?;
        let joints = crate::figures::plot_joints(&self.scene.arm, joints)?;
        Ok(crate::figures::map_extent(&self.scene.arm, n, joints))
    }

    /// The waypoints `configs` (`(M, dof)`, consecutive ones joined the short way round) on
    /// `joints` (default `(0, 1)`), cut where they cross the 0/2π seam of a wrapping joint as
    /// the CLI's figures cut them: a list of `(K, 2)` arrays that stay inside `[0, 2π]`.
    #[pyo3(signature = (configs, joints = None))]
    fn split_path<'py>(
        &self,
        py: Python<'py>,
        configs: &Bound<'py, PyAny>,
        joints: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, pyo3::types::PyList>> {
        let dof = self.scene.arm.dof();
        let (flat, n) = crate::args::rows_arg(configs, "configs", dof, "configurations")?;
        let rows: Vec<Vec<f64>> = flat.chunks_exact(dof).map(<[f64]>::to_vec).collect();
        debug_assert_eq!(rows.len(), n);
        let joints = crate::args::joints_arg(joints)?;
        let joints = crate::figures::plot_joints(&self.scene.arm, joints)?;
        crate::figures::split_path(py, &self.scene.arm, &rows, joints)
    }

    /// The circle tree's circles at level `depth` (1 = the root circle of each link) with the
    /// arm at `q`: an `(N, 3)` array of `[x, y, r]` and a bool array, whether each touches an
    /// obstacle (the study's figure of the tree).
    fn tree_circles<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        depth: &Bound<'py, PyAny>,
    ) -> PyResult<crate::figures::Circles<'py>> {
        let q = self.configuration(q, "q")?;
        let d = crate::args::count_of(depth, "depth")?;
        let Backend::Tree { depth } = parse_backend("tree", Some(d.min(u32::MAX as usize) as i64))?
        else {
            return Err(value_error("depth: not a circle-tree depth"));
        };
        crate::figures::tree_circles(py, &self.scene, &q, depth)
    }

    /// The picture a notebook shows: `cspace.plot`'s workspace and C-space panes (needs
    /// matplotlib; `None` without it, and the notebook shows the repr).
    fn _repr_png_<'py>(slf: &Bound<'py, Self>) -> PyResult<Option<Bound<'py, PyAny>>> {
        crate::figures::repr_png(slf.as_any())
    }

    /// What a notebook shows: the picture of `_repr_png_` (when matplotlib is installed) above
    /// a table of what this is.
    fn _repr_html_<'py>(slf: &Bound<'py, Self>) -> PyResult<String> {
        crate::figures::repr_html(slf.as_any())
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
