//! `cspace-study` owns the original study (*Week 9: Configuration Space*, a MATLAB exploration
//! of a 2-link planar arm), reproduced:
//!
//! - [`study_sweep`]: its sweep, configuration by configuration, as it swept (MATLAB's
//!   inclusive `0:(2*pi)/resolution:2*pi`, both 0 and 2π);
//! - [`figures`]: its figures at its own settings (the circle tree level by level, the arm with
//!   its circles, the sweep's task-space dots and C-space crosses, random samples over the
//!   swept C-space) and the figure of its argument for PRM ([`CostFigure`]);
//! - [`cost_growth`]: that argument measured on both sides: the cost of a full sweep of n
//!   joints against PRM solving one query (every attempt of its retry loop counted, over
//!   several seeds) and against the accuracy of a randomly sampled map as the samples grow;
//! - [`run_study`]: everything above, with the exact pictures beside the ones the study got
//!   wrong or left ambiguous, and the report `study.md` and its data `study.json`, in memory
//!   (the caller writes the files: `cspace study` does).
//!
//! It builds on `cspace-plot` for drawing ([`cspace_plot::kit`]) and prints nothing.
//!
//! # Example
//! ```
//! use cspace_study::{LinkCirclesFigure, study_world};
//! // The study's world without obstacles, and its Figure 1 at depth 2.
//! let world = study_world(vec![])?;
//! assert_eq!(world.arm().links(), &[0.25, 0.25]);
//! let figure = LinkCirclesFigure::new(0.25, 2)?;
//! assert_eq!(figure.circles().len(), 1 + 2);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod cost;
pub mod figures;
mod report;
mod run;
mod samples;
mod setup;
mod sweep;

pub use cost::{
    CostRow, PrmAttempt, PrmRun, SampledMap, cost_growth, heldout_accuracy, prm_until_solved,
};
pub use figures::{
    Columns, CostFigure, LinkCirclesFigure, SamplesFigure, StudyArmFigure, SweepCspaceFigure,
    SweepTaskFigure,
};
pub use report::StudyData;
pub use run::{FIGURES, StudyOutput, run_study};
pub use setup::{
    COLLIDING_EXAMPLE, EXACT_RESOLUTION, EXAMPLE, PRM_SAMPLES, RESOLUTIONS, START, StudyOptions,
    StudySetup, study_world,
};
pub use sweep::{MAX_STUDY_SWEEP, StudySweep, SweepSample, study_sweep};

use thiserror::Error;

/// What went wrong running the study.
#[derive(Debug, Error)]
pub enum StudyError {
    /// Drawing a figure failed.
    #[error(transparent)]
    Plot(#[from] cspace_plot::PlotError),
    /// Building a map or a sweep failed.
    #[error(transparent)]
    Map(#[from] cspace_map::MapError),
    /// Planning failed for a reason other than not finding a path.
    #[error(transparent)]
    Plan(#[from] cspace_prm::PlanError),
    /// The arm could not place a configuration.
    #[error(transparent)]
    Arm(#[from] cspace_arm::ArmError),
    /// The setup or the options do not fit the study.
    #[error("{0}")]
    Setup(String),
}

/// The README's example, run as a doctest so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
