//! `cspace-prm` owns sampling-based planning for planar arms: probabilistic roadmaps (PRM,
//! PRM*, lazy PRM) as petgraph graphs over the arm's joint space, exact wrap-aware nearest
//! neighbours, edge validation in two modes (discrete, and certified by conservative
//! advancement), A* queries to a configuration or an end-effector point, shortcut smoothing,
//! roadmap files for multi-query reuse, and the statistics of every run.
//!
//! It plans over a collision checker ([`cspace_collision::CollisionChecker`]), not over a scene
//! file. The pieces follow OMPL's decomposition without its weight:
//!
//! - state space: [`cspace_arm::JointSpace`] (torus or box, short-way metric);
//! - validity and motion checking: [`MotionValidator`] in an [`EdgeMode`] (see [`motion`] for
//!   the certified bound for both angle conventions and capsules);
//! - planners: [`build_roadmap`], [`query`], [`query_point`], and [`plan`] for both at once;
//!   the single-query [`rrt_connect`] (OMPL's RRTConnect with its defaults);
//! - path simplifier: [`shortcut`].
//!
//! # Example
//! ```
//! use cspace_arm::{AngleConvention, PlanarArm};
//! use cspace_collision::{Circle, Exact, Obstacle, World};
//! use cspace_prm::{PrmParams, Smoothing, plan};
//! use nalgebra::Point2;
//! use std::f64::consts::{FRAC_PI_2, PI};
//!
//! // The original study's problem: absolute angles, three discs.
//! let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?
//!     .with_convention(AngleConvention::Absolute);
//! let discs = [((0.1913, 0.6968), 0.0940), ((0.3439, 0.2629), 0.0619), ((0.8486, 0.5216), 0.1002)];
//! let obstacles = discs
//!     .iter()
//!     .map(|&((x, y), r)| Circle::new(Point2::new(x, y), r).map(Obstacle::Circle))
//!     .collect::<Result<Vec<_>, _>>()?;
//! let exact = Exact::new(World::new(arm, obstacles));
//! let params = PrmParams { samples: 500, seed: 7, ..PrmParams::default() };
//! let result = plan(&exact, &params, &[FRAC_PI_2, FRAC_PI_2], &[PI, PI], &Smoothing::default())?;
//! assert!(result.path.length <= result.path.length_before_smoothing);
//! assert_eq!(result.stats.nodes, 500);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod bench;
mod error;
mod io;
mod knn;
pub mod motion;
mod path;
mod query;
mod roadmap;
mod rrt;
mod smooth;
mod stats;

pub use bench::{
    BenchPlanner, LogHeader, PlanBench, PlanBenchRequest, PlannerRuns, RunRecord, Status,
    bench_plan, ompl_log,
};
pub use error::{End, PlanError};
pub use io::{ROADMAP_FORMAT, ROADMAP_VERSION};
pub use knn::KdTree;
pub use motion::{CERTIFIED_EPSILON, EdgeMode, MotionValidator};
pub use path::{Path, path_length};
pub use query::{Answer, GoalRegion, goal_configurations, query, query_point, roadmap_path};
pub use roadmap::{Edge, Node, Planner, PrmParams, Roadmap, build_roadmap};
pub use rrt::{
    RANGE_FRACTION, RrtAnswer, RrtParams, RrtPlan, RrtTrees, SEGMENT_FRACTION, max_extent,
    plan_rrt_connect, rrt_connect, rrt_connect_point, rrt_connect_until, smooth_rrt,
};
pub use smooth::{Smoothing, shortcut};
pub use stats::Stats;

use cspace_arm::AngleConvention;
use cspace_collision::CollisionChecker;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// A planning run: the roadmap (for later queries or saving), the smoothed path and the stats.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The roadmap built.
    pub roadmap: Roadmap,
    /// The path after smoothing (`length_before_smoothing` is A*'s).
    pub path: Path,
    /// Every phase's figures.
    pub stats: Stats,
}

/// Builds a roadmap, answers one query on it and smooths the path, checking start and goal
/// first so that a bad query fails before any sampling.
pub fn plan(
    checker: &dyn CollisionChecker,
    params: &PrmParams,
    start: &[f64],
    goal: &[f64],
    smoothing: &Smoothing,
) -> Result<Plan, PlanError> {
    params.validate()?;
    {
        let mut v = MotionValidator::new(checker, params.edges)?;
        let mut c = vec![0.0; v.dim()];
        query::check_end(&mut v, End::Start, start, &mut c)?;
        query::check_end(&mut v, End::Goal, goal, &mut c)?;
    }
    let mut roadmap = build_roadmap(checker, params)?;
    let answer = query(&mut roadmap, checker, start, goal)?;
    let (path, stats) = smooth_answer(checker, &roadmap, answer, smoothing)?;
    Ok(Plan {
        roadmap,
        path,
        stats,
    })
}

/// Smooths an answer's path in the roadmap's edge mode, adding the checks and time to its stats.
pub fn smooth_answer(
    checker: &dyn CollisionChecker,
    roadmap: &Roadmap,
    answer: Answer,
    smoothing: &Smoothing,
) -> Result<(Path, Stats), PlanError> {
    let params = roadmap.params();
    smooth_path(checker, params.edges, params.probe_limit, answer, smoothing)
}

/// Smooths any planner's answer with [`shortcut`] in edge mode `edges` (at most `probe_limit`
/// probes per certified edge), adding the checks and time to its stats.
pub fn smooth_path(
    checker: &dyn CollisionChecker,
    edges: EdgeMode,
    probe_limit: usize,
    answer: Answer,
    smoothing: &Smoothing,
) -> Result<(Path, Stats), PlanError> {
    let started = Instant::now();
    let mut v = MotionValidator::new(checker, edges)?.with_probe_limit(probe_limit);
    let path = shortcut(&answer.path, &mut v, smoothing);
    let mut stats = answer.stats;
    stats.collision_checks += v.checks();
    stats.smooth_ms = started.elapsed().as_secs_f64() * 1e3;
    Ok((path, stats))
}

/// The content of `path.json`: `{"planner", "angles", "configs", "length",
/// "length_before_smoothing", "stats"}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PathReport {
    /// The planner's name (`"prm"`, `"prm-star"`, `"lazy-prm"`, or another planner's).
    pub planner: String,
    /// The convention of the angles in `configs`.
    pub angles: AngleConvention,
    /// The waypoints; consecutive ones joined the short way round.
    pub configs: Vec<Vec<f64>>,
    /// Length of the path.
    pub length: f64,
    /// Length before smoothing.
    pub length_before_smoothing: f64,
    /// The run's statistics.
    pub stats: Stats,
}

impl PathReport {
    /// The report of a path planned by `planner` for an arm reading angles by `angles`.
    pub fn new(planner: &str, angles: AngleConvention, path: &Path, stats: Stats) -> Self {
        Self {
            planner: planner.to_string(),
            angles,
            configs: path.configs.clone(),
            length: path.length,
            length_before_smoothing: path.length_before_smoothing,
            stats,
        }
    }
}

#[cfg(test)]
mod tests;
