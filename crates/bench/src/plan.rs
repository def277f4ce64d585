//! Benchmarking planners the way OMPL's `Benchmark` class does: each planner solves one query
//! `runs` times with seeds `1..=runs` under a time limit, each run's figures are recorded, and
//! the whole can be written as an OMPL benchmark log ([`ompl_log`]) that OMPL's
//! `ompl_benchmark_statistics.py` loads into a Planner Arena database.
//!
//! What a run is, per planner:
//! - **rrt-connect**: [`rrt_connect`] with OMPL's defaults, stopped at the time limit;
//!   `time` is the time until the trees meet plus path extraction.
//! - **prm, prm-star, lazy-prm**: OMPL's PRMs grow their roadmap until the query is solved or
//!   time runs out. Here, fresh seeded roadmaps of [`PlanBenchRequest::initial_samples`],
//!   twice as many, four times … nodes are built and queried until one answers (every failed
//!   attempt counted in `time`) or the time limit is reached (status *Timeout*): the deadline
//!   stops construction and query inside an attempt, as `plan --time-limit` does.
//!
//! Every solved run is then smoothed ([`smooth`], in the run's edge mode), timed separately as
//! OMPL times its path simplification.
//!
//! Each run is a [`PlanRequest`]: the planner as `bench plan --planners` names it (parsed by
//! [`Algorithm`]'s `FromStr`, with its own parameters: RRT-Connect's range, PRM's `k`), the
//! run's seed, the edge mode, the smoothing and the deadline.

use cspace_collision::CollisionChecker;
use cspace_prm::{
    Algorithm, EdgeMode, Goal, PlanError, PlanRequest, Termination, build_roadmap, query,
    rrt_connect, smooth,
};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::time::{Duration, Instant};

/// The planners a benchmark runs, in the order benchmarks list them, with their defaults:
/// PRM, PRM*, lazy PRM and RRT-Connect (the grid planner is the reference, not benchmarked).
pub fn bench_planners() -> Vec<Algorithm> {
    ["prm", "prm-star", "lazy-prm", "rrt-connect"]
        .iter()
        .filter_map(|name| name.parse().ok())
        .collect()
}

/// A planner name of `--planners`: one the request parses that benchmarks run.
///
/// # Errors
/// The parser's message for an unknown name; for the grid planner, that it is not benchmarked.
pub fn parse_bench_planner(name: &str) -> Result<Algorithm, String> {
    let planner: Algorithm = name.parse().map_err(|e: String| {
        e.replace(
            "expected prm, prm-star, lazy-prm, rrt-connect or grid",
            "expected prm, prm-star, lazy-prm or rrt-connect",
        )
    })?;
    if matches!(planner, Algorithm::Grid { .. }) {
        return Err(
            "the grid planner is the reference, not benchmarked: expected prm, prm-star, \
             lazy-prm or rrt-connect"
                .to_string(),
        );
    }
    Ok(planner)
}

/// OMPL's planner status values (`ompl::base::PlannerStatus`), in the order of its enum: the
/// `status ENUM` of a benchmark log is an index into [`Status::NAMES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The start configuration is not valid.
    InvalidStart = 1,
    /// The goal configuration is not valid.
    InvalidGoal = 2,
    /// Out of time.
    Timeout = 4,
    /// Solved.
    ExactSolution = 6,
    /// Stopped by an error that is neither of the above.
    Abort = 8,
}

impl Status {
    /// The descriptions of OMPL's status values, index = value.
    pub const NAMES: [&'static str; 10] = [
        "Unknown status",
        "Invalid start",
        "Invalid goal",
        "Unrecognized goal type",
        "Timeout",
        "Approximate solution",
        "Exact solution",
        "Crash",
        "Abort",
        "Infeasible",
    ];

    /// The value in the log.
    pub fn value(self) -> usize {
        self as usize
    }

    /// The description.
    pub fn name(self) -> &'static str {
        Self::NAMES[self.value()]
    }
}

/// What to run.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanBenchRequest {
    /// The planners, in order, with their own parameters (a roadmap planner's `samples` is not
    /// used: its attempts grow from [`initial_samples`](Self::initial_samples)).
    pub planners: Vec<Algorithm>,
    /// Runs per planner; run `r` uses seed `r` (1-based).
    pub runs: usize,
    /// Time limit of one run.
    pub time_limit: Duration,
    /// Edge validation of every planner.
    pub edges: EdgeMode,
    /// Nodes of a roadmap planner's first attempt (doubled on every further attempt).
    pub initial_samples: usize,
    /// Random shortcut attempts of the smoothing.
    pub smoothing: usize,
}

impl Default for PlanBenchRequest {
    fn default() -> Self {
        Self {
            planners: bench_planners(),
            runs: 10,
            time_limit: Duration::from_secs(5),
            edges: EdgeMode::Certified,
            initial_samples: 100,
            smoothing: 200,
        }
    }
}

/// One run's figures: the per-run properties of an OMPL benchmark log.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// The seed.
    pub seed: u64,
    /// OMPL status.
    pub status: Status,
    /// Whether a path was found.
    pub solved: bool,
    /// Planning time (to the first solution), seconds.
    pub time_s: f64,
    /// Length of the path found (joint-space, radians).
    pub solution_length: Option<f64>,
    /// Its segments.
    pub solution_segments: Option<usize>,
    /// Time spent smoothing, seconds.
    pub simplification_time_s: Option<f64>,
    /// Length after smoothing.
    pub simplified_solution_length: Option<f64>,
    /// Its segments.
    pub simplified_solution_segments: Option<usize>,
    /// Nodes of the roadmap or trees.
    pub graph_states: usize,
    /// Edges of the roadmap or trees.
    pub graph_motions: usize,
    /// Configurations evaluated, smoothing included.
    pub collision_checks: u64,
    /// Share of the motions checked that were valid (RRT-Connect's extensions).
    pub valid_segment_fraction: Option<f64>,
}

/// A planner's runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlannerRuns {
    /// The planner's name.
    pub planner: String,
    /// Whether its runs measure the valid segment fraction (the per-run property OMPL's
    /// RRT-Connect reports; the roadmap planners have none).
    #[serde(default)]
    pub reports_valid_segment_fraction: bool,
    /// Its settings, as `(name, value)`: the common properties of the log.
    pub settings: Vec<(String, String)>,
    /// The runs, seed 1 first.
    pub runs: Vec<RunRecord>,
}

impl PlannerRuns {
    /// Solved runs over runs.
    pub fn success_rate(&self) -> f64 {
        if self.runs.is_empty() {
            return 0.0;
        }
        self.runs.iter().filter(|r| r.solved).count() as f64 / self.runs.len() as f64
    }
}

/// One benchmark experiment: one query, every planner's runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanBench {
    /// Runs per planner.
    pub runs: usize,
    /// The time limit of one run, seconds.
    pub time_limit_s: f64,
    /// Edge mode name.
    pub edges: String,
    /// Every planner's runs.
    pub planners: Vec<PlannerRuns>,
    /// Wall time of the whole experiment, seconds.
    pub total_time_s: f64,
}

/// The settings a benchmark log records for `planner`; `rrt_range` is RRT-Connect's range in
/// force ([`Algorithm::rrt_range_in`]).
fn settings(
    planner: &Algorithm,
    request: &PlanBenchRequest,
    rrt_range: Option<f64>,
) -> Vec<(String, String)> {
    let mut s = vec![("edges".to_string(), request.edges.name().to_string())];
    if let EdgeMode::Discrete { resolution } = request.edges {
        s.push(("resolution".into(), resolution.to_string()));
    }
    match *planner {
        Algorithm::RrtConnect { .. } => {
            let range = rrt_range.unwrap_or_default();
            s.push(("range".into(), range.to_string()));
            s.push(("intermediate_states".into(), "0".into()));
        }
        _ => {
            s.push((
                "initial_samples".into(),
                request.initial_samples.to_string(),
            ));
            if let Algorithm::Prm { k, .. } | Algorithm::LazyPrm { k, .. } = *planner {
                s.push(("k".into(), k.to_string()));
            }
        }
    }
    s.push(("smoothing".into(), request.smoothing.to_string()));
    s
}

fn failed(
    seed: u64,
    status: Status,
    time_s: f64,
    states: usize,
    motions: usize,
    checks: u64,
) -> RunRecord {
    RunRecord {
        seed,
        status,
        solved: false,
        time_s,
        solution_length: None,
        solution_segments: None,
        simplification_time_s: None,
        simplified_solution_length: None,
        simplified_solution_segments: None,
        graph_states: states,
        graph_motions: motions,
        collision_checks: checks,
        valid_segment_fraction: None,
    }
}

fn error_status(e: &PlanError) -> Status {
    match e {
        PlanError::InCollision { end, .. } | PlanError::BadConfiguration { end, .. } => match end {
            cspace_prm::End::Start => Status::InvalidStart,
            cspace_prm::End::Goal => Status::InvalidGoal,
        },
        PlanError::Terminated { .. } => Status::Timeout,
        _ => Status::Abort,
    }
}

fn one_run(
    checker: &dyn CollisionChecker,
    planner: &Algorithm,
    request: &PlanBenchRequest,
    start: &[f64],
    goal: &[f64],
    seed: u64,
) -> RunRecord {
    let started = Instant::now();
    let limit = request.time_limit;
    // One deadline for every round: construction and query stop at it, inside a round, as
    // `plan --time-limit` does (checked only between rounds, a round of millions of nodes
    // would run on long past the limit).
    let stop = Termination::never().with_deadline(started + limit);
    let run = PlanRequest::new(planner.clone())
        .with_seed(seed)
        .with_edges(request.edges)
        .with_smoothing(Some(request.smoothing))
        .with_termination(stop.clone());
    let goal = Goal::Config(goal.to_vec());
    let (answer, extra) = match planner.roadmap_planner() {
        None => match rrt_connect(checker, start, &goal, &run) {
            Ok(trees) => {
                let fraction = if trees.motions_checked == 0 {
                    None
                } else {
                    Some(trees.motions_valid as f64 / trees.motions_checked as f64)
                };
                (trees.answer, fraction)
            }
            Err(e) => {
                // A failed run's trees are not returned: their size is not known here.
                let nodes = 0;
                let t = started.elapsed().as_secs_f64();
                return failed(seed, error_status(&e), t, nodes, nodes.saturating_sub(2), 0);
            }
        },
        Some(p) => {
            let mut samples = request.initial_samples.max(1);
            let mut checks = 0;
            let k = match *planner {
                Algorithm::Prm { k, .. } | Algorithm::LazyPrm { k, .. } => k,
                _ => 10,
            };
            loop {
                let round = PlanRequest {
                    planner: Algorithm::roadmap(p, samples, k),
                    ..run.clone()
                };
                let mut roadmap = match build_roadmap(checker, &round) {
                    Ok(r) => r,
                    Err(e) => {
                        let t = started.elapsed().as_secs_f64();
                        return failed(seed, error_status(&e), t, 0, 0, checks);
                    }
                };
                let built = roadmap.stats().collision_checks;
                match query(&mut roadmap, checker, start, &goal, &stop) {
                    Ok(mut a) => {
                        a.stats.collision_checks += checks;
                        break (a, None);
                    }
                    Err(PlanError::NoPath { .. } | PlanError::LimitExceeded { .. }) => {
                        checks += built;
                        if started.elapsed() >= limit {
                            let t = started.elapsed().as_secs_f64();
                            let (n, m) = (roadmap.node_count(), roadmap.edge_count());
                            return failed(seed, Status::Timeout, t, n, m, checks);
                        }
                        samples = samples.saturating_mul(2).min(PlanRequest::MAX_SAMPLES);
                    }
                    Err(e) => {
                        let t = started.elapsed().as_secs_f64();
                        return failed(seed, error_status(&e), t, 0, 0, checks + built);
                    }
                }
            }
        }
    };
    let time_s = started.elapsed().as_secs_f64();
    let length = answer.path.length;
    let segments = answer.path.configs.len().saturating_sub(1);
    let graph_states = answer.stats.nodes;
    let graph_motions = answer.stats.edges;
    let smoothed = Instant::now();
    // Smoothing is timed on its own, past the planning deadline (OMPL's simplification).
    let unbounded = run.with_termination(Termination::never());
    let (path, stats) = match smooth(checker, answer.clone(), &unbounded) {
        Ok(x) => x,
        Err(_) => (answer.path.clone(), answer.stats),
    };
    RunRecord {
        seed,
        status: Status::ExactSolution,
        solved: true,
        time_s,
        solution_length: Some(length),
        solution_segments: Some(segments),
        simplification_time_s: Some(smoothed.elapsed().as_secs_f64()),
        simplified_solution_length: Some(path.length),
        simplified_solution_segments: Some(path.configs.len().saturating_sub(1)),
        graph_states,
        graph_motions,
        collision_checks: stats.collision_checks,
        valid_segment_fraction: extra,
    }
}

/// Runs every planner of `request` on the query `start → goal`, seeds `1..=runs`, calling
/// `on_run(planner, run)` before each run (for progress).
pub fn bench_plan(
    checker: &dyn CollisionChecker,
    start: &[f64],
    goal: &[f64],
    request: &PlanBenchRequest,
    on_run: &mut dyn FnMut(&str, usize),
) -> PlanBench {
    let started = Instant::now();
    let space = checker.world().arm().joint_space();
    let planners = request
        .planners
        .iter()
        .map(|p| PlannerRuns {
            planner: p.name().to_string(),
            reports_valid_segment_fraction: matches!(p, Algorithm::RrtConnect { .. }),
            settings: settings(p, request, p.rrt_range_in(&space)),
            runs: (1..=request.runs as u64)
                .map(|seed| {
                    on_run(p.name(), seed as usize);
                    one_run(checker, p, request, start, goal, seed)
                })
                .collect(),
        })
        .collect();
    PlanBench {
        runs: request.runs,
        time_limit_s: request.time_limit.as_secs_f64(),
        edges: request.edges.name().to_string(),
        planners,
        total_time_s: started.elapsed().as_secs_f64(),
    }
}

/// The per-run properties of the log, in order, as `(name, type)`.
pub fn run_properties(with_valid_fraction: bool) -> Vec<(&'static str, &'static str)> {
    let mut p = vec![
        ("time", "REAL"),
        ("solved", "BOOLEAN"),
        ("status", "ENUM"),
        ("approximate solution", "BOOLEAN"),
        ("solution length", "REAL"),
        ("solution segments", "INTEGER"),
        ("simplification time", "REAL"),
        ("simplified solution length", "REAL"),
        ("simplified solution segments", "INTEGER"),
        ("graph states", "INTEGER"),
        ("graph motions", "INTEGER"),
        ("collision checks", "INTEGER"),
    ];
    if with_valid_fraction {
        p.push(("valid segment fraction", "REAL"));
    }
    p
}

fn opt<T: std::fmt::Display>(v: Option<T>) -> String {
    v.map_or_else(String::new, |x| x.to_string())
}

/// The facts of the experiment's preamble that come from outside the run.
#[derive(Clone, Debug, PartialEq)]
pub struct LogHeader {
    /// Experiment name (whitespace becomes `_`: OMPL's reader takes the line's last word).
    pub experiment: String,
    /// Host name.
    pub host: String,
    /// Start date and time, e.g. `2026-12-16 17:40:00`.
    pub date: String,
    /// The setup: free text (the scene, the query), one or more lines.
    pub setup: String,
    /// CPU information: free text.
    pub cpuinfo: String,
}

fn one_word(s: &str) -> String {
    let w: String = s.split_whitespace().collect::<Vec<_>>().join("_");
    if w.is_empty() { "unnamed".into() } else { w }
}

/// The experiment as an OMPL benchmark log, following the grammar of OMPL's benchmarking
/// documentation ("The benchmark logfile format"): version, experiment, host, date, setup and
/// cpu info blocks, seed, time and memory limits (no memory limit is enforced: written as 0),
/// runs per planner, total time, the `status` enum, then per planner its common properties,
/// its per-run properties (`time REAL`, `solved BOOLEAN`, `status ENUM`, …, `valid segment
/// fraction REAL` for RRT-Connect) and one line per run of `value; ` fields, ended by `.`.
pub fn ompl_log(bench: &PlanBench, header: &LogHeader) -> String {
    let mut s = String::new();
    let block = |s: &mut String, text: &str| {
        s.push_str("<<<|\n");
        for line in text.lines() {
            // A line starting with the block's end would end it early.
            let line = line.strip_prefix("|>>>").unwrap_or(line);
            s.push_str(line);
            s.push('\n');
        }
        s.push_str("|>>>\n");
    };
    let _ = writeln!(s, "cspace version {}", env!("CARGO_PKG_VERSION"));
    let _ = writeln!(s, "Experiment {}", one_word(&header.experiment));
    let _ = writeln!(s, "Running on {}", one_word(&header.host));
    let _ = writeln!(s, "Starting at {}", header.date.trim());
    block(&mut s, &header.setup);
    block(&mut s, &header.cpuinfo);
    let _ = writeln!(s, "1 is the random seed");
    let _ = writeln!(s, "{} seconds per run", bench.time_limit_s);
    let _ = writeln!(s, "0 MB per run");
    let _ = writeln!(s, "{} runs per planner", bench.runs);
    let _ = writeln!(
        s,
        "{} seconds spent to collect the data",
        bench.total_time_s
    );
    let _ = writeln!(s, "1 enum types");
    let _ = writeln!(s, "status|{}", Status::NAMES.join("|"));
    let _ = writeln!(s, "{} planners", bench.planners.len());
    for p in &bench.planners {
        let _ = writeln!(s, "{}", one_word(&p.planner));
        let _ = writeln!(s, "{} common properties", p.settings.len());
        for (k, v) in &p.settings {
            let _ = writeln!(s, "{k} = {v}");
        }
        let with_fraction = p.reports_valid_segment_fraction;
        let props = run_properties(with_fraction);
        let _ = writeln!(s, "{} properties for each run", props.len());
        for (name, ty) in &props {
            let _ = writeln!(s, "{name} {ty}");
        }
        let _ = writeln!(s, "{} runs", p.runs.len());
        for r in &p.runs {
            let mut fields = vec![
                r.time_s.to_string(),
                u8::from(r.solved).to_string(),
                r.status.value().to_string(),
                "0".to_string(),
                opt(r.solution_length),
                opt(r.solution_segments),
                opt(r.simplification_time_s),
                opt(r.simplified_solution_length),
                opt(r.simplified_solution_segments),
                r.graph_states.to_string(),
                r.graph_motions.to_string(),
                r.collision_checks.to_string(),
            ];
            if with_fraction {
                fields.push(opt(r.valid_segment_fraction));
            }
            for f in fields {
                s.push_str(&f);
                s.push_str("; ");
            }
            s.push('\n');
        }
        s.push_str(".\n");
    }
    s
}

/// The header of `plan.csv`.
pub const CSV_HEADER: &str = "scene,planner,seed,status,solved,time_s,solution_length,solution_segments,simplification_time_s,simplified_solution_length,simplified_solution_segments,graph_states,graph_motions,collision_checks,valid_segment_fraction";

/// The rows of `plan.csv` for one scene's experiment (no header).
pub fn csv_rows(scene: &str, bench: &PlanBench) -> String {
    let mut s = String::new();
    for p in &bench.planners {
        for r in &p.runs {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                scene,
                p.planner,
                r.seed,
                r.status.name(),
                r.solved,
                r.time_s,
                opt(r.solution_length),
                opt(r.solution_segments),
                opt(r.simplification_time_s),
                opt(r.simplified_solution_length),
                opt(r.simplified_solution_segments),
                r.graph_states,
                r.graph_motions,
                r.collision_checks,
                opt(r.valid_segment_fraction),
            );
        }
    }
    s
}

#[cfg(test)]
mod deadline_tests {
    use super::*;

    /// `bench plan`'s roadmap planners stop at the time limit inside an attempt: a first attempt
    /// of a million certified nodes (tens of seconds and gigabytes to build whole) ends at the
    /// deadline as a timeout. Not a timing test: the bound is 200 times the limit.
    #[test]
    fn bench_roadmap_runs_stop_at_the_time_limit_inside_an_attempt() {
        use cspace_arm::PlanarArm;
        use cspace_collision::{Circle, Exact, Obstacle, World};
        use nalgebra::Point2;
        use std::f64::consts::{FRAC_PI_2, PI};
        let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25]).expect("arm");
        let discs = [
            (0.1913, 0.6968, 0.0940),
            (0.3439, 0.2629, 0.0619),
            (0.8486, 0.5216, 0.1002),
        ]
        .map(|(x, y, r)| Obstacle::Circle(Circle::new(Point2::new(x, y), r).expect("disc")));
        let exact = Exact::new(World::new(arm, discs.to_vec()));
        const SEED_START: [f64; 2] = [FRAC_PI_2, FRAC_PI_2];
        const SEED_GOAL: [f64; 2] = [PI, PI];
        let request = PlanBenchRequest {
            planners: vec![Algorithm::Prm {
                samples: 100,
                k: 10,
            }],
            runs: 1,
            time_limit: std::time::Duration::from_millis(50),
            initial_samples: 1_000_000,
            ..PlanBenchRequest::default()
        };
        let started = std::time::Instant::now();
        let bench = bench_plan(&exact, &SEED_START, &SEED_GOAL, &request, &mut |_, _| {});
        let run = &bench.planners[0].runs[0];
        assert_eq!(run.status, Status::Timeout, "{run:?}");
        assert!(!run.solved);
        assert!(
            started.elapsed() < std::time::Duration::from_secs(10),
            "ran {:?} for a 50 ms limit",
            started.elapsed()
        );
    }
}
