//! `cspace-map` owns the maps of an arm's spaces:
//!
//! - [`CspaceMap`]: a bit-packed grid over the joint space (full grids for arms of up to 3
//!   joints, 2-D slices through any two joints), built by [`build_map`] with any collision back
//!   end, in parallel, per cell ([`Method::PerCell`]) or, for the last link, exactly by
//!   closed-form row intervals ([`Method::RowInterval`], the default with an exact back end);
//! - [`TaskMap`]: a raster of the workspace, each pixel free, blocked or unreachable, exact from
//!   inverse kinematics for 2-link arms ([`task_map`]), sampled for longer ones, and the
//!   original study's sweep picture ([`sweep_task_map`]);
//! - PGM encoders of both ([`cspace_pgm`], [`taskspace_pgm`]) and a NumPy `.npy` encoder of
//!   C-space maps and volumes ([`cspace_npy`]);
//! - [`FreeComponents`]: the connected regions of a 2-D map's free cells, 8-connected and
//!   wrapping on periodic axes (whether any path through free cells can exist at that
//!   resolution).
//!
//! It does not read scene files and writes no files: the encoders return bytes. It does not
//! plan either: the grid planner, A* on the same grid, is `cspace-prm`'s `plan_grid`.
//!
//! # Example
//! ```
//! use cspace_arm::{AngleConvention, PlanarArm};
//! use cspace_collision::{Circle, Exact, Obstacle, World};
//! use cspace_map::{FreeComponents, MapRequest, Progress, build_map};
//! use nalgebra::Point2;
//!
//! let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?
//!     .with_convention(AngleConvention::Absolute);
//! let disc = Circle::new(Point2::new(0.19, 0.70), 0.094)?;
//! let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
//! let map = build_map(&exact, &MapRequest::new(128).progress(Progress::Hidden))?;
//! let start = map.nearest_cell(&[1.5, 1.5])?;
//! let goal = map.nearest_cell(&[4.5, 4.5])?;
//! // One free region joins them: a path through free cells exists at this resolution.
//! let regions = FreeComponents::of(&map)?;
//! assert!(regions.connected([start[0], start[1]], [goal[0], goal[1]]));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod build;
mod components;
mod error;
mod grid;
pub mod interval;
mod npy;
mod pgm;
mod sweep;
mod task;

pub use build::{
    DEFAULT_MEMORY_BUDGET, MAX_MAP_RESOLUTION, MapBuild, MapRequest, Slice, StopCheck, build_map,
};
pub use components::FreeComponents;
/// Progress reporting, at home in `cspace-collision` (shared with `cspace-prm`'s planners),
/// re-exported here for the map builders' callers.
pub use cspace_collision::progress::{AUTO_BAR_THRESHOLD_NS, Observer, Progress, ProgressCounter};
pub use error::{MapError, human_bytes};
pub use grid::{Axis, CspaceMap, Method};
pub use npy::{cspace_npy, cspace_npy_len, npy_u8_header};
pub use pgm::{cspace_grey, cspace_pgm, task_class_grey, taskspace_grey, taskspace_pgm};
pub use sweep::{FullSweep, full_sweep, full_sweep_bytes};
pub use task::{
    TaskClass, TaskMap, TaskRequest, classify_point, sweep_task_map, task_map,
    task_map_from_configurations,
};

/// The README's example, run as a doctest so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
