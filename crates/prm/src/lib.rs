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
//! - planners: [`build_roadmap`], [`query_goal`] (to a [`Goal`]: [`query`], [`query_point`]),
//!   [`rrt_connect`], and [`plan`] with [`Planning`]'s defaults for a whole run;
//! - termination: [`Termination`] (deadline, iteration cap, cancel flag), checked inside them;
//!   the single-query [`rrt_connect`] (OMPL's RRTConnect with its defaults);
//! - path simplifier: [`shortcut`];
//! - time parameterization: [`time_parameterize`] (blended corners, time-optimal under joint
//!   velocity and acceleration limits, still certified; see [`trajectory`]).
//!
//! # Example
//! ```
//! use cspace_arm::{AngleConvention, PlanarArm};
//! use cspace_collision::{Circle, Exact, Obstacle, World};
//! use cspace_prm::{Goal, Planning, PrmParams, plan};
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
//! let planning = Planning { params, ..Planning::default() };
//! let result = plan(&exact, &[FRAC_PI_2, FRAC_PI_2], &Goal::Config(vec![PI, PI]), &planning)?;
//! assert!(result.path.length <= result.path.length_before_smoothing);
//! assert_eq!(result.stats.nodes, 500);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod error;
mod grid;
mod io;
mod knn;
pub mod motion;
mod path;
mod query;
mod roadmap;
mod rrt;
mod samples;
mod smooth;
mod space;
mod stats;
mod termination;
pub mod trajectory;

pub use error::{End, PlanError};
pub use grid::{GridPlan, plan_grid};
pub use io::{ROADMAP_FORMAT, ROADMAP_VERSION};
pub use knn::KdTree;
pub use motion::{CERTIFIED_EPSILON, EdgeMode, MAX_DISCRETE_STEPS, MotionValidator, longest_edge};
pub use path::{Path, path_length, point_along, sample_along};
pub use query::{
    Answer, Goal, GoalRegion, goal_configurations, query, query_goal, query_point, roadmap_path,
};
pub use roadmap::{
    Edge, Node, Planner, PrmParams, Roadmap, build_roadmap, build_roadmap_until,
    build_roadmap_with_progress, roadmap_units,
};
pub use rrt::{
    RANGE_FRACTION, RrtAnswer, RrtParams, RrtPlan, RrtTrees, SEGMENT_FRACTION, max_extent,
    plan_rrt_connect, plan_rrt_connect_goal, rrt_connect, rrt_connect_point, rrt_connect_until,
    smooth_rrt, smooth_rrt_until,
};
pub use samples::{free_fraction, sample_verdicts};
pub use smooth::{Smoothing, shortcut};
pub use space::PlanningSpace;
pub use stats::Stats;
pub use termination::{Stop, Termination};
pub use trajectory::{
    MAX_TRAJECTORY_SAMPLES, Trajectory, TrajectoryParams, TrajectoryReport, TrajectorySample,
    time_parameterize, time_parameterize_in,
};

use cspace_arm::AngleConvention;
use cspace_collision::Progress;
use serde::{Deserialize, Serialize};
use web_time::Instant;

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

/// Everything about a planning run but the problem, with a default for each: the roadmap's
/// parameters ([`PrmParams::default`]: PRM, 1000 nodes, 10 neighbours, certified edges), the
/// smoothing ([`Smoothing::default`]), the termination condition (none) and the progress
/// reports (hidden).
///
/// # Example
/// ```
/// use cspace_collision::{Circle, Exact, Obstacle, Progress, ProgressCounter, World};
/// use cspace_prm::{Goal, Planning, PrmParams, plan};
/// use nalgebra::Point2;
///
/// let arm = cspace_arm::PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?;
/// let disc = Circle::new(Point2::new(0.85, 0.52), 0.1)?;
/// let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
/// let counter = ProgressCounter::new();
/// let planning = Planning::from(PrmParams { samples: 300, ..PrmParams::default() })
///     .with_progress(Progress::to(counter.clone()));
/// plan(&exact, &[1.5, 0.0], &Goal::Config(vec![4.5, 0.0]), &planning)?;
/// // The roadmap's milestones and neighbour slots, all done.
/// assert_eq!(counter.length(), Some(300 + 300 * 10));
/// assert_eq!(counter.position(), 300 + 300 * 10);
/// assert_eq!(counter.fraction(), Some(1.0));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug, Default)]
pub struct Planning {
    /// The roadmap planner and its parameters.
    pub params: PrmParams,
    /// How the path is smoothed.
    pub smoothing: Smoothing,
    /// When to give up: checked inside roadmap construction, the query and smoothing.
    pub termination: Termination,
    /// Where roadmap construction reports its progress (see [`build_roadmap_with_progress`]);
    /// the query and smoothing, short next to it, report none. Hidden by default.
    pub progress: Progress,
}

impl From<PrmParams> for Planning {
    /// These roadmap parameters, the default smoothing, no termination condition.
    fn from(params: PrmParams) -> Self {
        Self {
            params,
            ..Self::default()
        }
    }
}

impl Planning {
    /// The same run with another smoothing.
    pub fn with_smoothing(mut self, smoothing: Smoothing) -> Self {
        self.smoothing = smoothing;
        self
    }

    /// The same run under another termination condition.
    pub fn with_termination(mut self, termination: Termination) -> Self {
        self.termination = termination;
        self
    }

    /// The same run reporting its progress to `progress` (the result does not change).
    pub fn with_progress(mut self, progress: Progress) -> Self {
        self.progress = progress;
        self
    }
}

/// The planning entry point: builds a roadmap, answers one query to `goal` on it and smooths
/// the path, all as `planning` says, checking start and goal first so that a bad query fails
/// before any sampling.
///
/// # Errors
/// Any [`PlanError`]: a bad parameter or query, no path, [`PlanError::Terminated`] when the
/// termination condition fires first, [`PlanError::CannotCertify`] for certified edges over a
/// checker without clearances.
///
/// # Example
/// ```
/// use cspace_collision::{Circle, Exact, Obstacle, World};
/// use cspace_prm::{Goal, Planning, plan};
/// use nalgebra::Point2;
///
/// let arm = cspace_arm::PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?;
/// let disc = Circle::new(Point2::new(0.85, 0.52), 0.1)?;
/// let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
///
/// let result = plan(&exact, &[1.5, 0.0], &Goal::Config(vec![4.5, 0.0]), &Planning::default())?;
/// assert!(result.path.configs.len() >= 2);
///
/// // An end-effector goal, fewer samples, a deadline.
/// let planning = Planning {
///     params: cspace_prm::PrmParams { samples: 300, ..Default::default() },
///     termination: cspace_prm::Termination::never()
///         .with_timeout(std::time::Duration::from_secs(60)),
///     ..Planning::default()
/// };
/// let reach = plan(&exact, &[1.5, 0.0], &Goal::point(Point2::new(0.2, 0.6)), &planning)?;
/// assert!(reach.path.length > 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn plan<'a>(
    checker: impl Into<PlanningSpace<'a>>,
    start: &[f64],
    goal: &Goal,
    planning: &Planning,
) -> Result<Plan, PlanError> {
    let checker: PlanningSpace<'a> = checker.into();
    let params = &planning.params;
    params.validate()?;
    {
        let mut v = MotionValidator::new(checker, params.edges)?;
        let mut c = vec![0.0; v.dim()];
        query::check_end(&mut v, End::Start, start, &mut c)?;
        if let Goal::Config(goal) = goal {
            query::check_end(&mut v, End::Goal, goal, &mut c)?;
        }
    }
    let mut roadmap =
        build_roadmap_with_progress(checker, params, &planning.termination, &planning.progress)?;
    let answer = query_goal(&mut roadmap, checker, start, goal, &planning.termination)?;
    let (path, stats) = smooth_answer_until(
        checker,
        &roadmap,
        answer,
        &planning.smoothing,
        &planning.termination,
    )?;
    Ok(Plan {
        roadmap,
        path,
        stats,
    })
}

/// Smooths an answer's path in the roadmap's query edge mode ([`Roadmap::query_edges`]), adding the checks and time to its stats.
pub fn smooth_answer<'a>(
    checker: impl Into<PlanningSpace<'a>>,
    roadmap: &Roadmap,
    answer: Answer,
    smoothing: &Smoothing,
) -> Result<(Path, Stats), PlanError> {
    let checker: PlanningSpace<'a> = checker.into();
    smooth_answer_until(checker, roadmap, answer, smoothing, &Termination::never())
}

/// [`smooth_answer`] under a termination condition, checked before every shortcut's check.
pub fn smooth_answer_until<'a>(
    checker: impl Into<PlanningSpace<'a>>,
    roadmap: &Roadmap,
    answer: Answer,
    smoothing: &Smoothing,
    termination: &Termination,
) -> Result<(Path, Stats), PlanError> {
    let checker: PlanningSpace<'a> = checker.into();
    let params = roadmap.params();
    smooth_path_until(
        checker,
        roadmap.query_edges(),
        params.probe_limit,
        answer,
        smoothing,
        termination,
    )
}

/// Smooths any planner's answer with [`shortcut`] in edge mode `edges` (at most `probe_limit`
/// probes per certified edge), adding the checks and time to its stats.
pub fn smooth_path<'a>(
    checker: impl Into<PlanningSpace<'a>>,
    edges: EdgeMode,
    probe_limit: usize,
    answer: Answer,
    smoothing: &Smoothing,
) -> Result<(Path, Stats), PlanError> {
    let checker: PlanningSpace<'a> = checker.into();
    smooth_path_until(
        checker,
        edges,
        probe_limit,
        answer,
        smoothing,
        &Termination::never(),
    )
}

/// [`smooth_path`] under a termination condition.
pub fn smooth_path_until<'a>(
    checker: impl Into<PlanningSpace<'a>>,
    edges: EdgeMode,
    probe_limit: usize,
    answer: Answer,
    smoothing: &Smoothing,
    termination: &Termination,
) -> Result<(Path, Stats), PlanError> {
    let checker: PlanningSpace<'a> = checker.into();
    let started = Instant::now();
    let mut v = MotionValidator::new(checker, edges)?
        .with_probe_limit(probe_limit)
        .with_termination(termination.clone());
    let path = shortcut(&answer.path, &mut v, smoothing);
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
mod tests_trajectory;
#[cfg(test)]
mod tests_trust;
