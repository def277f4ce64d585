//! `cspace-prm` owns sampling-based planning for planar arms: probabilistic roadmaps (PRM,
//! PRM*, lazy PRM) as petgraph graphs over the arm's joint space, exact wrap-aware nearest
//! neighbours, edge validation in two modes (discrete, and certified by conservative
//! advancement), A* queries to a configuration or an end-effector point, shortcut smoothing,
//! roadmap files for multi-query reuse, and the statistics of every run.
//!
//! It plans over a [`PlanningSpace`], not over a scene file: an arm's joint space with a
//! collision checker ([`cspace_collision::CollisionChecker`]; pass `&checker`) or with any
//! [`cspace_collision::Validity`], a closure `Fn(&[f64]) -> bool` included
//! (`examples/closure_checker.rs`). The pieces follow OMPL's decomposition without its weight:
//!
//! - state space: [`cspace_arm::JointSpace`] (torus or box, short-way metric);
//! - validity: [`PlanningSpace`] (a checker, or a [`Validity`](cspace_collision::Validity) of
//!   one method, two for certified edges);
//! - motion checking: [`MotionValidator`] in an [`EdgeMode`] (see [`motion`] for the certified
//!   bound for both angle conventions and capsules);
//! - the request: [`PlanRequest`], one value for a whole run: the planner with its own
//!   parameters ([`Algorithm`]: PRM, PRM*, lazy PRM, RRT-Connect, grid A*), the edge mode, the
//!   smoothing, the time limit, the termination and the progress, validated once
//!   ([`PlanRequest::validate`]) against every limit;
//! - planners, one function each, all taking the request: [`build_roadmap`] then [`query`] (to
//!   a [`Goal`]: a configuration or an end-effector point), [`rrt_connect`] (OMPL's
//!   RRTConnect), [`plan_grid`], and [`plan`] for a whole run with any of them;
//! - termination: [`Termination`] (deadline, iteration cap, cancel flag), checked inside them;
//! - path simplifier: [`smooth`] (the request's), [`shortcut`] (the primitive);
//! - time parameterization: [`time_parameterize`] (blended corners, time-optimal under joint
//!   velocity and acceleration limits, still certified; see [`trajectory`]).
//!
//! # Example
//! ```
//! use cspace_arm::{AngleConvention, PlanarArm};
//! use cspace_collision::{Circle, Exact, Obstacle, World};
//! use cspace_prm::{Algorithm, Goal, PlanRequest, plan};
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
//! let request = PlanRequest::new(Algorithm::Prm { samples: 500, k: 10 }).with_seed(7);
//! let result = plan(&exact, &[FRAC_PI_2, FRAC_PI_2], &Goal::Config(vec![PI, PI]), &request)?;
//! assert!(result.path.length <= result.path.length_before_smoothing);
//! assert_eq!(result.stats.nodes, 500);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod error;
mod grid;
mod io;
mod knn;
pub mod motion;
mod params;
mod path;
mod query;
mod request;
mod roadmap;
mod rrt;
mod smooth;
mod space;
mod stats;
mod termination;
pub mod trajectory;

pub use cspace_arm::{Goal, GoalRegion};
pub use error::{End, PlanError};
pub use grid::plan_grid;
pub use knn::KdTree;
pub use motion::{CERTIFIED_EPSILON, EdgeMode, MAX_DISCRETE_STEPS, MotionValidator};
pub use path::Path;
pub use query::{Answer, query};
pub use request::{Algorithm, PlanRequest};
pub use roadmap::{Edge, Node, Planner, PrmParams, Roadmap, build_roadmap};
pub use rrt::{RrtAnswer, RrtTrees, rrt_connect};
pub use smooth::{Smoothing, shortcut};
pub use space::PlanningSpace;
pub use stats::Stats;
pub use termination::{Stop, Termination};
pub use trajectory::{
    MAX_TRAJECTORY_SAMPLES, Trajectory, TrajectoryParams, TrajectoryReport, TrajectorySample,
    time_parameterize, time_parameterize_in,
};

use cspace_arm::AngleConvention;
use serde::{Deserialize, Serialize};
use web_time::Instant;

/// A planning run's result: the (smoothed) path, the statistics, and what the planner searched
/// (the roadmap, for later queries or saving, or RRT-Connect's trees; the grid planner's grid
/// is not kept).
#[derive(Clone, Debug)]
pub struct Plan {
    /// The path after smoothing (`length_before_smoothing` is the planner's).
    pub path: Path,
    /// Every phase's figures.
    pub stats: Stats,
    /// The roadmap built (PRM, PRM*, lazy PRM).
    pub roadmap: Option<Roadmap>,
    /// The trees grown (RRT-Connect).
    pub trees: Option<RrtTrees>,
}

/// The planning entry point: plans from `start` to `goal` with the request's planner and
/// smooths the path, all as `request` says. For the roadmap planners it checks start and goal
/// first (so that a bad query fails before any sampling), builds a roadmap
/// ([`build_roadmap`]), answers the query on it ([`query`]) and smooths; RRT-Connect grows its
/// trees ([`rrt_connect`]) and smooths; the grid planner searches its grid ([`plan_grid`]). One
/// deadline (the request's time limit, counted from this call) covers every phase.
///
/// # Errors
/// Any [`PlanError`]: a bad request or query, no path, [`PlanError::Terminated`] when the
/// termination condition fires first, [`PlanError::CannotCertify`] for certified edges over a
/// validity test without clearances.
///
/// # Example
/// ```
/// use cspace_collision::{Circle, Exact, Obstacle, World};
/// use cspace_prm::{Algorithm, Goal, PlanRequest, plan};
/// use nalgebra::Point2;
///
/// let arm = cspace_arm::PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?;
/// let disc = Circle::new(Point2::new(0.85, 0.52), 0.1)?;
/// let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
///
/// let result = plan(&exact, &[1.5, 0.0], &Goal::Config(vec![4.5, 0.0]), &PlanRequest::default())?;
/// assert!(result.path.configs.len() >= 2);
/// assert!(result.roadmap.is_some());
///
/// // An end-effector goal, fewer samples, a time limit.
/// let request = PlanRequest::new(Algorithm::Prm { samples: 300, k: 10 }).with_time_limit(60.0);
/// let reach = plan(&exact, &[1.5, 0.0], &Goal::point(Point2::new(0.2, 0.6)), &request)?;
/// assert!(reach.path.length > 0.0);
///
/// // Every planner through the same call.
/// for name in cspace_prm::Algorithm::NAMES {
///     let request = PlanRequest::new(name.parse()?).with_seed(1);
///     let result = plan(&exact, &[1.5, 0.0], &Goal::Config(vec![4.5, 0.0]), &request)?;
///     assert!(result.path.length <= result.path.length_before_smoothing + 1e-12, "{name}");
/// }
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn plan<'a>(
    space: impl Into<PlanningSpace<'a>>,
    start: &[f64],
    goal: &Goal,
    request: &PlanRequest,
) -> Result<Plan, PlanError> {
    let space: PlanningSpace<'a> = space.into();
    request.validate()?;
    let termination = request.stop_condition();
    match request.planner {
        Algorithm::Grid { .. } => plan_grid(space, start, goal, request),
        Algorithm::RrtConnect { .. } => {
            let params = request.rrt_connect_params()?;
            let run = rrt::run(space, &params, start, goal, &termination)?;
            let (path, stats) = smooth_in(space, params.edges, run.answer, request, &termination)?;
            Ok(Plan {
                path,
                stats,
                roadmap: None,
                trees: Some(run.trees),
            })
        }
        Algorithm::Prm { .. } | Algorithm::PrmStar { .. } | Algorithm::LazyPrm { .. } => {
            let params = request.roadmap_params()?;
            {
                let mut v = MotionValidator::new(space, params.edges)?;
                let mut c = vec![0.0; v.dim()];
                query::check_end(&mut v, End::Start, start, &mut c)?;
                if let Goal::Config(goal) = goal {
                    query::check_end(&mut v, End::Goal, goal, &mut c)?;
                }
            }
            let mut roadmap = roadmap::build(space, &params, &termination, &request.progress)?;
            let answer = query(&mut roadmap, space, start, goal, &termination)?;
            let edges = roadmap.query_edges();
            let (path, stats) = smooth_in(space, edges, answer, request, &termination)?;
            Ok(Plan {
                path,
                stats,
                roadmap: Some(roadmap),
                trees: None,
            })
        }
    }
}

/// Smooths any planner's answer as the request says: [`shortcut`] with the request's shortcut
/// attempts (seeded by its seed), every shortcut re-validated in its edge mode, under its
/// termination condition; the checks and time are added to the answer's stats. A request
/// without smoothing gives the answer's path back.
///
/// # Errors
/// [`PlanError::Terminated`] when the termination condition fires first; a bad request.
///
/// # Example
/// ```
/// use cspace_collision::{Exact, World};
/// use cspace_prm::{Algorithm, Goal, PlanRequest, build_roadmap, query, smooth};
/// use nalgebra::Point2;
///
/// let arm = cspace_arm::PlanarArm::new(Point2::new(0.0, 0.0), vec![0.5, 0.5])?;
/// let exact = Exact::new(World::new(arm, vec![]));
/// // A small k and a far goal: the roadmap's path has corners.
/// let request = PlanRequest::new(Algorithm::Prm { samples: 200, k: 3 });
/// let mut roadmap = build_roadmap(&exact, &request)?;
/// let goal = Goal::Config(vec![3.0, 3.0]);
/// let answer = query(&mut roadmap, &exact, &[0.0, 0.0], &goal, &request.termination)?;
/// let (path, stats) = smooth(&exact, answer.clone(), &request)?;
/// // Nothing in the way: the straight motion.
/// assert_eq!(path.configs.len(), 2);
/// assert!(path.length <= answer.path.length);
/// assert!(answer.path.configs.len() == 2 || stats.collision_checks > answer.stats.collision_checks);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn smooth<'a>(
    space: impl Into<PlanningSpace<'a>>,
    answer: Answer,
    request: &PlanRequest,
) -> Result<(Path, Stats), PlanError> {
    request.validate()?;
    let termination = request.stop_condition();
    smooth_in(space.into(), request.edges, answer, request, &termination)
}

/// Smooths `answer` in edge mode `edges` with the request's shortcuts under `termination`.
fn smooth_in(
    space: PlanningSpace<'_>,
    edges: EdgeMode,
    answer: Answer,
    request: &PlanRequest,
    termination: &Termination,
) -> Result<(Path, Stats), PlanError> {
    let Some(smoothing) = request.shortcuts() else {
        return Ok((answer.path, answer.stats));
    };
    let started = Instant::now();
    let mut v = MotionValidator::new(space, edges)?.with_termination(termination.clone());
    let path = shortcut(&answer.path, &mut v, &smoothing);
    if let Some(stop) = v.stopped() {
        return Err(PlanError::Terminated {
            stop,
            during: "smoothing",
        });
    }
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
#[cfg(test)]
mod tests_compat;
#[cfg(test)]
mod tests_rake;
#[cfg(test)]
mod tests_trajectory;
#[cfg(test)]
mod tests_trust;

/// The README's example, run as a doctest so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
