//! Planning from the explorer: a roadmap planner of `cspace-prm` run on a worker thread, and
//! what it hands back for drawing (roadmap nodes and edges, the path).

use crate::state::GoalSpec;
use cspace_collision::{Exact, World};
use cspace_map::ProgressBar;
use cspace_prm::{
    EdgeMode, GoalRegion, Planner, PrmParams, Smoothing, build_roadmap, query, query_point,
    smooth_answer,
};

/// The planner and its parameters, as the side panel edits them.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanSettings {
    /// The roadmap planner.
    pub planner: Planner,
    /// Collision-free roadmap nodes.
    pub samples: usize,
    /// Neighbours per node.
    pub k: usize,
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

impl Default for PlanSettings {
    fn default() -> Self {
        Self {
            planner: Planner::Prm,
            samples: 500,
            k: 10,
            seed: 0,
            certified: true,
            resolution: EdgeMode::DEFAULT_RESOLUTION,
            smooth: true,
            playback_seconds: 4.0,
        }
    }
}

impl PlanSettings {
    /// The `cspace-prm` parameters these settings stand for.
    pub fn params(&self) -> PrmParams {
        PrmParams {
            planner: self.planner,
            samples: self.samples.max(1),
            k: self.k.max(1),
            seed: self.seed,
            edges: if self.certified {
                EdgeMode::Certified
            } else {
                EdgeMode::Discrete {
                    resolution: self.resolution,
                }
            },
            ..PrmParams::default()
        }
    }
}

/// Everything a planning run needs, owned, so it can move to a worker thread.
#[derive(Clone, Debug)]
pub struct PlanRequest {
    /// The arm and obstacles.
    pub world: World,
    /// The start configuration.
    pub start: Vec<f64>,
    /// The goal.
    pub goal: GoalSpec,
    /// Planner and parameters.
    pub settings: PlanSettings,
    /// The scene generation planned on.
    pub generation: u64,
}

/// What a planning run produced, ready to draw.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlanOutcome {
    /// Roadmap node configurations.
    pub nodes: Vec<Vec<f64>>,
    /// Roadmap edges, as node index pairs.
    pub edges: Vec<(usize, usize)>,
    /// The path, start first; empty when planning failed.
    pub path: Vec<Vec<f64>>,
    /// Joint-space length of the path.
    pub length: f64,
    /// A sentence for the status line: what was found, or why nothing was.
    pub message: String,
    /// The scene generation planned on.
    pub generation: u64,
}

/// Builds the roadmap, answers the query (a configuration or an end-effector point) and
/// smooths the path. Never panics: a failure comes back as the outcome's message.
///
/// # Example
/// ```
/// use cspace_explorer::plan::{PlanRequest, PlanSettings, run_plan};
/// use cspace_explorer::state::GoalSpec;
/// let request = PlanRequest {
///     world: cspace_scene::Scene::seed().world(),
///     start: vec![1.5707963267948966, 1.5707963267948966],
///     goal: GoalSpec::Config(vec![3.141592653589793, 3.141592653589793]),
///     settings: PlanSettings { samples: 200, ..PlanSettings::default() },
///     generation: 0,
/// };
/// let outcome = run_plan(&request, &cspace_map::ProgressBar::hidden());
/// assert_eq!(outcome.nodes.len(), 200);
/// assert!(outcome.path.len() >= 2, "{}", outcome.message);
/// ```
pub fn run_plan(request: &PlanRequest, bar: &ProgressBar) -> PlanOutcome {
    bar.set_length(3);
    let checker = Exact::new(request.world.clone());
    let params = request.settings.params();
    let mut outcome = PlanOutcome {
        generation: request.generation,
        ..PlanOutcome::default()
    };
    let mut roadmap = match build_roadmap(&checker, &params) {
        Ok(r) => r,
        Err(e) => {
            outcome.message = format!("planning failed: {e}");
            return outcome;
        }
    };
    bar.inc(1);
    let graph = roadmap.graph();
    outcome.nodes = graph.node_weights().map(|n| n.q.clone()).collect();
    outcome.edges = graph
        .edge_indices()
        .filter_map(|e| graph.edge_endpoints(e))
        .map(|(a, b)| (a.index(), b.index()))
        .collect();
    let answer = match &request.goal {
        GoalSpec::Config(g) => query(&mut roadmap, &checker, &request.start, g),
        GoalSpec::Point(p) => query_point(
            &mut roadmap,
            &checker,
            &request.start,
            *p,
            &GoalRegion::default(),
        ),
    };
    bar.inc(1);
    let answer = match answer {
        Ok(a) => a,
        Err(e) => {
            outcome.message = format!("no plan: {e}");
            return outcome;
        }
    };
    let path = if request.settings.smooth {
        match smooth_answer(&checker, &roadmap, answer.clone(), &Smoothing::default()) {
            Ok((p, _)) => p,
            Err(_) => answer.path,
        }
    } else {
        answer.path
    };
    bar.inc(1);
    outcome.message = format!(
        "{}: path of {} waypoints, length {:.3} rad ({} nodes, {} edges)",
        request.settings.planner,
        path.configs.len(),
        path.length,
        outcome.nodes.len(),
        outcome.edges.len()
    );
    outcome.length = path.length;
    outcome.path = path.configs;
    outcome
}
