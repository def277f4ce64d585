//! `cspace-bench` holds cspace's benchmark harnesses, kept out of the libraries' API: what the
//! `cspace bench` command and `benches/goals.sh` run, and the figures they draw.
//!
//! - [`collision`]: the collision back ends (exact, parry, the circle tree at every depth) timed
//!   interleaved on the same seeded configurations, and the tree's over-reporting against exact
//!   ([`bench_collision`]);
//! - [`plan`]: planners run the way OMPL's `Benchmark` class runs them, seeds `1..=runs` under a
//!   time limit ([`bench_plan`]), written as an OMPL benchmark log ([`ompl_log`]) that
//!   `ompl_benchmark_statistics.py` and Planner Arena read;
//! - [`figures`]: the collision trade-off figure and the planners' box plots and success rates.
//!
//! # Example
//! ```
//! use cspace_bench::{CollisionBenchRequest, bench_collision};
//! use cspace_collision::{Circle, Obstacle, World};
//! use nalgebra::Point2;
//!
//! let arm = cspace_arm::PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?;
//! let disc = Circle::new(Point2::new(0.85, 0.52), 0.1)?;
//! let world = World::new(arm, vec![Obstacle::Circle(disc)]);
//! let request = CollisionBenchRequest {
//!     samples: 2000,
//!     depths: vec![2, 4],
//!     min_rounds: 1,
//!     min_time: std::time::Duration::ZERO,
//!     ..CollisionBenchRequest::default()
//! };
//! let bench = bench_collision(&world, &request);
//! // The tree never misses a contact.
//! assert!(bench.tree.iter().all(|t| t.false_negatives == 0));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod collision;
pub mod figures;
pub mod plan;

pub use collision::{
    BackendFigures, CollisionBench, CollisionBenchRequest, TreeFigures, bench_collision,
};
pub use figures::{CollisionTradeoffFigure, PlanBoxFigure, PlanMeasure, PlanSuccessFigure};
pub use plan::{
    LogHeader, PlanBench, PlanBenchRequest, PlannerRuns, RunRecord, Status, bench_plan,
    bench_planners, ompl_log, parse_bench_planner,
};

/// The README's example, run as a doctest so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
