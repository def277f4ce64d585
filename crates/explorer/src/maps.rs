//! The two raster maps the explorer shows (a 2-D C-space grid: the whole C-space of a 2-link arm
//! or a slice through two joints; and the task-space map) and how they are requested from
//! `cspace-map` (on the UI thread when they are cheap, as a background job otherwise: see
//! `background`).

use cspace_collision::{Backend, CircleTree, CollisionChecker, World};
use cspace_map::{
    CspaceMap, MapError, MapRequest, Progress, ProgressCounter, TaskMap, TaskRequest,
};
use nalgebra::Point2;
use std::sync::Arc;
use web_time::Instant;

/// What a C-space grid is a picture of: everything that changes its cells.
#[derive(Clone, Debug, PartialEq)]
pub struct CspaceKey {
    /// The scene generation (bumped on every obstacle edit).
    pub generation: u64,
    /// Cells per axis.
    pub resolution: usize,
    /// The two joints on the axes: `joints[0]` horizontal (map rows), `joints[1]` vertical.
    pub joints: [usize; 2],
    /// The values the other joints are held at (a full configuration; the axis joints' entries
    /// are stored as 0, so a 2-link arm's key does not depend on the configuration).
    pub fixed: Vec<f64>,
    /// The back end: exact (the default, the true C-space, by closed-form row intervals on
    /// 2-link arms), the circle tree at some depth (its conservative picture), or parry.
    pub backend: Backend,
}

impl CspaceKey {
    /// Whether the whole C-space is on the two axes (a 2-link arm with joints 0 and 1 in order).
    pub(crate) fn is_full(&self) -> bool {
        self.fixed.len() == 2 && self.joints == [0, 1]
    }

    /// A rough cost of the computation in nanoseconds of one core, to decide whether it can run
    /// inside a frame.
    pub(crate) fn estimated_ns(&self, obstacles: usize) -> f64 {
        let cells = (self.resolution * self.resolution) as f64;
        let per_cell = match self.backend {
            Backend::Exact if self.is_full() => 0.05 + 0.01 * obstacles as f64,
            Backend::Exact => 3.0 + 3.0 * obstacles as f64 * self.fixed.len() as f64,
            Backend::Parry if self.is_full() => 0.5 + 0.1 * obstacles as f64,
            Backend::Parry => 30.0 + 30.0 * obstacles as f64 * self.fixed.len() as f64,
            Backend::Tree { depth } => 5.0 + 2.0 * obstacles as f64 * depth as f64,
        };
        cells * per_cell
    }
}

/// A computed C-space grid with the key it answers.
#[derive(Clone, Debug)]
pub struct CspaceView {
    /// What it shows.
    pub key: CspaceKey,
    /// The grid: row `i` is joint `key.joints[0]` at its `i`-th sample, column `j` joint
    /// `key.joints[1]`.
    pub map: CspaceMap,
    /// Milliseconds the computation took.
    pub millis: f64,
}

/// What a task-space map is a picture of.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskKey {
    /// The scene generation.
    pub generation: u64,
    /// Pixels per side.
    pub resolution: usize,
    /// Lower-left corner.
    pub min: Point2<f64>,
    /// Upper-right corner.
    pub max: Point2<f64>,
    /// The back end (the one the C-space pane uses: a point is free when some pose reaching
    /// it is free by this back end).
    pub backend: Backend,
}

/// A computed task-space map with its key.
#[derive(Clone, Debug)]
pub struct TaskView {
    /// What it shows.
    pub key: TaskKey,
    /// The raster.
    pub map: TaskMap,
    /// Milliseconds the computation took.
    pub millis: f64,
}

/// The circle tree at `depth`, clamped into `1..=`[`CircleTree::MAX_DEPTH`] (the explorer's
/// controls only offer depths inside it).
pub(crate) fn tree_at(world: World, depth: u32) -> CircleTree {
    match CircleTree::new(world.clone(), depth.clamp(1, CircleTree::MAX_DEPTH)) {
        Ok(tree) => tree,
        Err(_) => CircleTree::with_default_depth(world),
    }
}

/// The checker of back end `backend` over `world`, a tree's depth clamped into
/// `1..=`[`CircleTree::MAX_DEPTH`] as in [`tree_at`] (never panics): the one factory the explorer's
/// maps, arm colouring and exported figures use, so all of them show one back end's answer.
pub(crate) fn build_checker(world: &World, backend: Backend) -> Box<dyn CollisionChecker> {
    match backend {
        Backend::Tree { depth } => Box::new(tree_at(world.clone(), depth)),
        other => other.build(world.clone()),
    }
}

/// The checker of the back end the explorer's panes show, shared (cheap to clone into a
/// snapshot for the export), with the back end it was built for.
#[derive(Clone)]
pub(crate) struct Shown {
    backend: Backend,
    checker: Arc<dyn CollisionChecker>,
}

impl Shown {
    /// The checker of `backend` over `world` (see [`build_checker`]).
    pub(crate) fn new(world: &World, backend: Backend) -> Self {
        Self {
            backend,
            checker: Arc::from(build_checker(world, backend)),
        }
    }

    /// The back end it was built for.
    pub(crate) fn backend(&self) -> Backend {
        self.backend
    }

    /// The checker.
    pub(crate) fn checker(&self) -> &dyn CollisionChecker {
        self.checker.as_ref()
    }

    /// Whether its verdicts are not the true geometry's (a tree's margin): the panes then say
    /// which back end coloured the arm.
    pub(crate) fn is_exact(&self) -> bool {
        self.checker.verdicts() == cspace_collision::Verdicts::Exact
    }
}

impl std::fmt::Debug for Shown {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Shown")
            .field("backend", &self.backend)
            .finish_non_exhaustive()
    }
}

/// Computes the C-space grid `key` of `world` with `cspace-map`'s fastest method for it
/// (row intervals for the exact back end where they apply), advancing `bar`.
///
/// # Example
/// ```
/// use cspace_collision::Backend;
/// use cspace_explorer::maps::{CspaceKey, compute_cspace};
/// let world = cspace_scene::Scene::seed().world();
/// let key = CspaceKey {
///     generation: 0, resolution: 64, joints: [0, 1], fixed: vec![0.0, 0.0],
///     backend: Backend::Exact,
/// };
/// let view = compute_cspace(&world, &key, &cspace_map::ProgressCounter::new())?;
/// assert!(view.map.free_fraction() > 0.3 && view.map.free_fraction() < 1.0);
/// # Ok::<(), cspace_map::MapError>(())
/// ```
pub fn compute_cspace(
    world: &World,
    key: &CspaceKey,
    bar: &ProgressCounter,
) -> Result<CspaceView, MapError> {
    let started = Instant::now();
    let checker = build_checker(world, key.backend);
    let mut request = MapRequest::new(key.resolution).progress(Progress::to(bar.clone()));
    if !key.is_full() {
        request = request.slice(key.joints[0], key.joints[1], key.fixed.clone());
    }
    let map = cspace_map::build_map(checker.as_ref(), &request)?;
    Ok(CspaceView {
        key: key.clone(),
        map,
        millis: started.elapsed().as_secs_f64() * 1e3,
    })
}

/// Computes the task-space map `key` of `world` by the key's back end (by inverse kinematics
/// for 2-link arms, from `samples` seeded samples otherwise), advancing `bar`.
pub(crate) fn compute_task(
    world: &World,
    key: &TaskKey,
    samples: usize,
    bar: &ProgressCounter,
) -> Result<TaskView, MapError> {
    let started = Instant::now();
    let checker = build_checker(world, key.backend);
    let request = TaskRequest::new(key.min, key.max, key.resolution)
        .samples(samples)
        .seed(0)
        .progress(Progress::to(bar.clone()));
    let map = cspace_map::task_map(checker.as_ref(), &request)?;
    Ok(TaskView {
        key: key.clone(),
        map,
        millis: started.elapsed().as_secs_f64() * 1e3,
    })
}
