//! What the study runs on and how it measures: its poses and resolutions, the scenes
//! ([`StudySetup`]) and the options ([`StudyOptions`]), shared by the run, the cost growth and
//! the report.

use crate::StudyError;
use cspace_arm::{AngleConvention, PlanarArm};
use cspace_collision::{Obstacle, World};
use cspace_map::DEFAULT_MEMORY_BUDGET;
use cspace_plot::WorkspaceRect;
use cspace_scene::Scene;
use nalgebra::Point2;
use std::f64::consts::{FRAC_PI_2, PI};

/// The study's start pose (its Figure 2): both links straight up.
pub const START: [f64; 2] = [FRAC_PI_2, FRAC_PI_2];
/// The study's example pose (its Figures 8–10): `(0.5π, 1.55π)`.
pub const EXAMPLE: [f64; 2] = [0.5 * PI, 1.55 * PI];
/// The colliding pose beside the example in Figure 8: `(0.5π, π)`, the second link pointing
/// left into the upper-left disc of the study's default obstacles.
pub const COLLIDING_EXAMPLE: [f64; 2] = [0.5 * PI, PI];
/// The study's two resolutions.
pub const RESOLUTIONS: [usize; 2] = [25, 100];
/// The exact maps' resolution.
pub const EXACT_RESOLUTION: usize = 512;
/// Sample counts of the PRM-vs-sweep figure.
pub const PRM_SAMPLES: [usize; 3] = [100, 1_000, 10_000];

/// The scenes the study runs on.
#[derive(Clone, Debug)]
pub struct StudySetup {
    /// The study's world: its arm (base (0.5, 0.5), two 0.25 m links, absolute angles) and its
    /// default obstacles.
    pub world: World,
    /// The workspace rectangle of its figures (the unit square).
    pub rect: WorkspaceRect,
    /// The obstacles of the cluttered scene the cost growth runs in.
    pub clutter: Vec<Obstacle>,
    /// Where the chains of the cost growth stand.
    pub clutter_base: Point2<f64>,
    /// The total length of every chain (n equal links of `chain_length / n`).
    pub chain_length: f64,
}

impl StudySetup {
    /// The study's setup from two scenes: the study's world from `seed`'s obstacles (on the
    /// study's own arm, [`study_world`]) in `seed`'s workspace, and the cost growth among
    /// `clutter`'s obstacles, from its base, with its arm's total length.
    ///
    /// # Errors
    /// [`StudyError::Plot`] when `seed`'s workspace is not a valid figure rectangle.
    pub fn from_scenes(seed: &Scene, clutter: &Scene) -> Result<Self, StudyError> {
        Ok(Self {
            world: study_world(seed.world().obstacles().to_vec())?,
            rect: WorkspaceRect::new(seed.workspace.min, seed.workspace.max)?,
            clutter: clutter.world().obstacles().to_vec(),
            clutter_base: clutter.arm.base(),
            chain_length: clutter.arm.links().iter().sum(),
        })
    }
}

/// How the study measures.
#[derive(Clone, Debug)]
pub struct StudyOptions {
    /// Samples per joint of the cost-growth sweeps (25, the study's resolution).
    pub cost_resolution: usize,
    /// The chain lengths of the cost growth, in joints (2 to 7).
    pub cost_joints: std::ops::RangeInclusive<usize>,
    /// A sweep after the first is measured only when it is predicted to take under this many
    /// milliseconds (15 000), else extrapolated.
    pub measure_limit_ms: f64,
    /// A sweep is measured only when its bit grid fits this many bytes.
    pub memory_budget: u128,
    /// Seed of the random samples (PRM's seeds are `seed`, `seed + 1`, …).
    pub seed: u64,
    /// Seeds PRM solves the cost growth's query with (5).
    pub prm_seeds: usize,
    /// Nodes of PRM's first roadmap (250); each retry doubles them.
    pub prm_first_nodes: usize,
    /// The largest roadmap PRM tries (32 000 nodes).
    pub prm_max_nodes: usize,
    /// Sizes of the randomly sampled maps scored against the held-out set (100, 1 000, 10 000).
    pub sample_counts: Vec<usize>,
    /// Size of the held-out set of random configurations the maps are scored on (20 000).
    pub heldout: usize,
}

impl Default for StudyOptions {
    fn default() -> Self {
        Self {
            cost_resolution: RESOLUTIONS[0],
            cost_joints: 2..=7,
            measure_limit_ms: 15_000.0,
            memory_budget: DEFAULT_MEMORY_BUDGET,
            seed: 1,
            prm_seeds: 5,
            prm_first_nodes: 250,
            prm_max_nodes: 32_000,
            sample_counts: vec![100, 1_000, 10_000],
            heldout: 20_000,
        }
    }
}

/// The study's own world: base (0.5, 0.5), two 0.25 m links, ABSOLUTE angles (its code places
/// the second link with `cos(theta2)`), no link radius, and `obstacles`.
pub fn study_world(obstacles: Vec<Obstacle>) -> Result<World, StudyError> {
    let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?
        .with_convention(AngleConvention::Absolute);
    Ok(World::new(arm, obstacles))
}

pub(crate) fn pct(f: f64) -> String {
    format!("{:.1} %", 100.0 * f)
}
