//! Planning from the explorer: any planner of `cspace-prm` (PRM, PRM*, lazy PRM, RRT-Connect,
//! grid A*) run through one [`cspace_prm::PlanRequest`] (in the background: see
//! `background::plan_job`), and what it hands back for drawing (roadmap nodes and edges, or RRT-Connect's trees, and the path).

use cspace_collision::{Exact, Progress, ProgressCounter, World};
use cspace_prm::{
    Algorithm, EdgeMode, Goal, MotionValidator, PlanError, Termination, Trajectory,
    TrajectoryParams, build_roadmap, query,
};
use serde::{Deserialize, Serialize};

/// The planner and its parameters, as the side panel edits them. In JSON (the browser's
/// planning requests) an object of these fields, the planner by its name.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanSettings {
    /// The planner's name, one of [`Algorithm::NAMES`] (`prm`, `prm-star`, `lazy-prm`,
    /// `rrt-connect`, `grid`).
    #[serde(deserialize_with = "planner_name")]
    pub planner: PlannerName,
    /// Collision-free roadmap nodes (the roadmap planners).
    pub samples: usize,
    /// Neighbours per node (PRM, lazy PRM).
    pub k: usize,
    /// Samples per joint of the grid planner.
    pub grid_resolution: usize,
    /// The sampler's seed.
    pub seed: u64,
    /// Certified edges (exact along the whole motion) rather than discrete checks.
    pub certified: bool,
    /// The step of discrete edge checks, in radians.
    pub resolution: f64,
    /// Shortcut the path after the search.
    pub smooth: bool,
    /// Seconds the playback of the whole path takes.
    pub playback_seconds: f64,
}

/// The planner's name as [`PlanSettings`] keeps it. (Named, so that serde's derive does not
/// take the `&str` for one to borrow from the input, which a `'static` name cannot: the name is
/// read by [`planner_name`].)
type PlannerName = &'static str;

/// A planner's name read as one of [`Algorithm::NAMES`] (the settings keep the library's own
/// `&'static str`); another name is an error naming it and the names allowed.
fn planner_name<'de, D: serde::Deserializer<'de>>(d: D) -> Result<&'static str, D::Error> {
    let name = String::deserialize(d)?;
    Algorithm::NAMES
        .iter()
        .copied()
        .find(|n| *n == name)
        .ok_or_else(|| {
            serde::de::Error::custom(format!(
                "unknown planner `{name}` (one of {})",
                Algorithm::NAMES.join(", ")
            ))
        })
}

impl Default for PlanSettings {
    fn default() -> Self {
        Self {
            planner: "prm",
            samples: 500,
            k: 10,
            grid_resolution: 256,
            seed: 0,
            certified: true,
            resolution: EdgeMode::DEFAULT_RESOLUTION,
            smooth: true,
            playback_seconds: 4.0,
        }
    }
}

impl PlanSettings {
    /// The planner these settings choose, with their parameters (PRM for a name the library
    /// does not know).
    pub(crate) fn algorithm(&self) -> Algorithm {
        let (samples, k) = (self.samples.max(1), self.k.max(1));
        self.planner
            .parse::<Algorithm>()
            .unwrap_or_default()
            .with_parameters(Some(samples), Some(k), None, Some(self.grid_resolution))
    }

    /// The planning request these settings stand for (smoothing seeded by the seed, as on
    /// the command line).
    pub(crate) fn request(&self) -> cspace_prm::PlanRequest {
        let edges = if self.certified {
            EdgeMode::Certified
        } else {
            EdgeMode::Discrete {
                resolution: self.resolution,
            }
        };
        cspace_prm::PlanRequest::new(self.algorithm())
            .with_seed(self.seed)
            .with_edges(edges)
            .with_smoothing(
                self.smooth
                    .then_some(cspace_prm::Smoothing::default().iterations),
            )
    }
}

/// Everything a planning run needs, owned, so it can move to a worker thread.
#[derive(Clone, Debug)]
pub(crate) struct PlanRequest {
    /// The arm and obstacles.
    pub world: World,
    /// The start configuration.
    pub start: Vec<f64>,
    /// The goal.
    pub goal: Goal,
    /// Planner and parameters.
    pub settings: PlanSettings,
    /// The scene generation planned on.
    pub generation: u64,
    /// Stops the run when the explorer cancels it (Cancel, a newer request, an edited scene,
    /// Clear, the window closing).
    pub termination: Termination,
    /// The joint limits the path is timed under (the scene's `max_velocity` and
    /// `max_acceleration`, or the defaults).
    pub trajectory: TrajectoryParams,
}

/// A roadmap in `cspace_prm`'s file format ([`cspace_prm::Roadmap::save`]) with the
/// fingerprint it was saved under: how the browser's planning worker hands its roadmap to the
/// page. The page draws the plan from the outcome's nodes and edges, and reads this file only
/// when a figure needs the roadmap itself (the export): reading a million-edge roadmap takes
/// seconds, which the page would otherwise spend in one frame as the plan arrives.
#[derive(Clone, Debug)]
pub struct RoadmapFile {
    /// The file's bytes.
    pub bytes: std::sync::Arc<Vec<u8>>,
    /// The fingerprint it was saved under.
    pub fingerprint: String,
}

impl RoadmapFile {
    /// The roadmap `roadmap` saved with its own fingerprint.
    pub fn of(roadmap: &cspace_prm::Roadmap) -> Result<Self, PlanError> {
        let mut bytes = Vec::new();
        roadmap.save(&mut bytes)?;
        Ok(Self {
            bytes: std::sync::Arc::new(bytes),
            fingerprint: roadmap.fingerprint().to_string(),
        })
    }

    /// The roadmap read back (refused when damaged, see [`cspace_prm::Roadmap::load`]).
    pub fn load(&self) -> Result<cspace_prm::Roadmap, PlanError> {
        cspace_prm::Roadmap::load(self.bytes.as_slice(), &self.fingerprint)
    }
}

/// What a planning run produced, ready to draw.
#[derive(Clone, Debug, Default)]
pub struct PlanOutcome {
    /// The roadmap itself, for figures drawn from it (the export).
    pub roadmap: Option<std::sync::Arc<cspace_prm::Roadmap>>,
    /// The roadmap as the browser's planning worker sent it, unread (see [`RoadmapFile`]);
    /// `None` when [`Self::roadmap`] is at hand (the desktop) or there is none.
    pub roadmap_file: Option<RoadmapFile>,
    /// Whether the failure was a search that found no path (rather than a refused query or a
    /// cancelled run).
    pub no_path: bool,
    /// Roadmap node configurations (shared: the roadmap's raster job reads them while the
    /// frames go on).
    pub nodes: std::sync::Arc<Vec<Vec<f64>>>,
    /// Roadmap edges, as node index pairs (shared likewise).
    pub edges: std::sync::Arc<Vec<(usize, usize)>>,
    /// In the browser, the roadmap's nodes and edges as the planning worker sent them, in
    /// place of [`Self::nodes`] and [`Self::edges`] (left empty there): the raster worker
    /// draws from them, the page never walks them (see `crate::web_raster`).
    pub drawing: Option<crate::web_raster::Drawing>,
    /// The path, start first; empty when planning failed.
    pub path: Vec<Vec<f64>>,
    /// Joint-space length of the path.
    pub length: f64,
    /// A sentence for the status line: what was found, or why nothing was.
    pub message: String,
    /// The scene generation planned on.
    pub generation: u64,
    /// The path timed under the request's limits (time-optimal along the smoothed path,
    /// blends checked in the roadmap's edge mode), when timing it succeeded.
    pub trajectory: Option<std::sync::Arc<Trajectory>>,
}

impl PlanOutcome {
    /// Whether it has a roadmap (or tree) to draw: nodes at hand, or a drawing of them.
    pub fn has_roadmap_nodes(&self) -> bool {
        !self.nodes.is_empty() || self.drawing.as_ref().is_some_and(|d| d.node_count() > 0)
    }
}

/// Plans with the settings' planner: a roadmap planner builds the roadmap, answers the query (a
/// configuration or an end-effector point) and smooths the path; RRT-Connect grows its trees
/// and smooths; the grid planner searches its grid. Never panics: a failure comes back as the
/// outcome's message.
///
/// A roadmap's construction reports to `bar` (its milestones and neighbour slots, see
/// [`cspace_prm::build_roadmap`]), so the bar fills as the work is done; the grid planner's
/// grid reports its rows; RRT-Connect reports nothing (its first solution is quick).
// The browser plans in a worker through `run_plan_with` (see `crate::web_plan`).
#[cfg_attr(target_arch = "wasm32", allow(dead_code))]
pub(crate) fn run_plan(request: &PlanRequest, bar: &ProgressCounter) -> PlanOutcome {
    run_plan_with(request, Progress::to(bar.clone()))
}

/// [`run_plan`] reporting to any `progress` (the browser's planning worker posts it to the
/// page).
pub(crate) fn run_plan_with(request: &PlanRequest, progress: Progress) -> PlanOutcome {
    let checker = Exact::new(request.world.clone());
    let planning = request
        .settings
        .request()
        .with_termination(request.termination.clone())
        .with_progress(progress);
    let mut outcome = PlanOutcome {
        generation: request.generation,
        ..PlanOutcome::default()
    };
    let stop = &request.termination;
    let failed = |e: PlanError, what: &str| describe_error(&e, what);
    let name = planning.planner.name();
    if planning.planner.roadmap_planner().is_none() {
        let plan = match cspace_prm::plan(&checker, &request.start, &request.goal, &planning) {
            Ok(p) => p,
            Err(e) => {
                outcome.no_path =
                    matches!(e, PlanError::NoPath { .. } | PlanError::NoGridPath { .. });
                outcome.message = failed(e, "no plan");
                return outcome;
            }
        };
        if let Some(trees) = &plan.trees {
            // Each tree edge as its own two nodes: the drawing joins them.
            let (mut nodes, mut edges) = (Vec::new(), Vec::new());
            for (a, b) in trees.segments() {
                let i = nodes.len();
                nodes.push(a.to_vec());
                nodes.push(b.to_vec());
                edges.push((i, i + 1));
            }
            outcome.nodes = nodes.into();
            outcome.edges = edges.into();
        }
        let timed = time_path(&checker, planning.edges, &plan.path, &request.trajectory);
        let duration = duration_note(&timed);
        outcome.trajectory = timed.ok().map(std::sync::Arc::new);
        outcome.message = format!(
            "{name}: path of {} waypoints, length {:.3} rad{duration} ({} {})",
            plan.path.configs.len(),
            plan.path.length,
            plan.stats.nodes,
            if plan.trees.is_some() {
                "tree nodes"
            } else {
                "free cells"
            },
        );
        outcome.length = plan.path.length;
        outcome.path = plan.path.configs;
        return outcome;
    }
    let mut roadmap = match build_roadmap(&checker, &planning) {
        Ok(r) => r,
        Err(e) => {
            outcome.message = failed(e, "planning failed");
            return outcome;
        }
    };
    let graph = roadmap.graph();
    outcome.nodes = std::sync::Arc::new(graph.node_weights().map(|n| n.q.clone()).collect());
    outcome.edges = std::sync::Arc::new(
        graph
            .edge_indices()
            .filter_map(|e| graph.edge_endpoints(e))
            .map(|(a, b)| (a.index(), b.index()))
            .collect(),
    );
    let answer = query(&mut roadmap, &checker, &request.start, &request.goal, stop);
    let answer = match answer {
        Ok(a) => a,
        Err(e) => {
            outcome.no_path = matches!(e, PlanError::NoPath { .. });
            outcome.message = failed(e, "no plan");
            outcome.roadmap = Some(std::sync::Arc::new(roadmap));
            return outcome;
        }
    };
    let path = match cspace_prm::smooth(&checker, answer.clone(), &planning) {
        Ok((p, _)) => p,
        Err(_) => answer.path,
    };
    let timed = time_path(&checker, roadmap.query_edges(), &path, &request.trajectory);
    let duration = duration_note(&timed);
    outcome.trajectory = timed.ok().map(std::sync::Arc::new);
    outcome.message = format!(
        "{name}: path of {} waypoints, length {:.3} rad{duration} ({} nodes, {} edges)",
        path.configs.len(),
        path.length,
        outcome.nodes.len(),
        outcome.edges.len()
    );
    outcome.length = path.length;
    outcome.path = path.configs;
    outcome.roadmap = Some(std::sync::Arc::new(roadmap));
    outcome
}

/// The time-optimal trajectory along `path` under `params` (see
/// [`cspace_prm::time_parameterize`]), every corner blend checked in `edges`, the mode the path
/// was validated in, so with certified edges the timed motion is certified too.
pub(crate) fn time_path(
    checker: &Exact,
    edges: EdgeMode,
    path: &cspace_prm::Path,
    params: &TrajectoryParams,
) -> Result<Trajectory, PlanError> {
    let mut validator = MotionValidator::new(checker, edges)?;
    cspace_prm::time_parameterize(path, params, Some(&mut validator))
}

/// What the status line says of the timing: the duration, or why the path was not timed.
fn duration_note(timed: &Result<Trajectory, PlanError>) -> String {
    match timed {
        Ok(t) => format!(", {:.2} s at the joint limits", t.duration()),
        Err(e) => format!(" (not timed: {e})"),
    }
}

/// A configuration with two decimals, as the explorer shows angles: `(1.57, 3.14)`.
pub(crate) fn fmt_q(q: &[f64]) -> String {
    let parts: Vec<String> = q.iter().map(|x| format!("{x:.2}")).collect();
    format!("({})", parts.join(", "))
}

/// A planning error as the explorer says it: angles rounded, obstacles numbered from 1 as the
/// workspace pane labels them, `what` before it.
pub(crate) fn describe_error(e: &PlanError, what: &str) -> String {
    match e {
        PlanError::Terminated { .. } => "planning cancelled".to_string(),
        PlanError::InCollision {
            end,
            config,
            contacts,
        } => {
            let mut parts: Vec<String> = contacts
                .iter()
                .filter_map(|c| match c.with {
                    cspace_collision::Hit::Obstacle(o) => {
                        Some(format!("link {} touches obstacle {}", c.link + 1, o + 1))
                    }
                    cspace_collision::Hit::Link(other) if c.link < other => {
                        Some(format!("link {} touches link {}", c.link + 1, other + 1))
                    }
                    cspace_collision::Hit::Link(_) => None,
                })
                .collect();
            if parts.is_empty() {
                parts.push("it lies within the certified clearance margin of an obstacle".into());
            }
            format!(
                "{what}: the {end} {} is in collision: {}",
                fmt_q(config),
                parts.join(", ")
            )
        }
        e => format!("{what}: {e}"),
    }
}

#[cfg(test)]
mod tests {
    use super::{PlanRequest, PlanSettings, run_plan};
    use std::f64::consts::{FRAC_PI_2, PI};

    /// A PRM run through the request fills the bar and returns a timed path; RRT-Connect
    /// through the same request returns its trees as the drawing's edges.
    #[test]
    fn run_plan_plans_with_prm_and_rrt_connect() {
        use cspace_prm::{Goal, Termination};
        let request = PlanRequest {
            world: cspace_scene::Scene::seed().world(),
            start: vec![FRAC_PI_2, FRAC_PI_2],
            goal: Goal::Config(vec![PI, PI]),
            settings: PlanSettings {
                samples: 200,
                ..PlanSettings::default()
            },
            generation: 0,
            termination: Termination::never(),
            trajectory: cspace_prm::TrajectoryParams::defaults(2),
        };
        let bar = cspace_collision::ProgressCounter::new();
        let outcome = run_plan(&request, &bar);
        assert_eq!(outcome.nodes.len(), 200);
        assert_eq!(bar.fraction(), Some(1.0));
        assert!(outcome.path.len() >= 2, "{}", outcome.message);
        // Timed under the default limits (1 rad/s, 2 rad/s²): at least the length at full speed.
        let trajectory = outcome.trajectory.expect("timed");
        assert!(trajectory.duration() >= outcome.length);

        // RRT-Connect through the same request: its trees come back as the drawing's edges.
        let rrt = PlanRequest {
            settings: PlanSettings {
                planner: "rrt-connect",
                ..PlanSettings::default()
            },
            ..request
        };
        let outcome = run_plan(&rrt, &bar);
        assert!(
            outcome.path.len() >= 2 && !outcome.edges.is_empty(),
            "{}",
            outcome.message
        );
        assert!(outcome.trajectory.is_some(), "{}", outcome.message);
    }
}
