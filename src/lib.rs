//! `cspace` explores and plans in the configuration space of planar robot arms.
//!
//! This package is the command-line tool `cspace` and a thin facade over the workspace's crates,
//! each owning one concern:
//!
//! - [`arm`]: the planar arm, forward and inverse kinematics, the joint space as a metric space;
//! - [`collision`]: obstacles and the collision back ends (circle tree, exact, parry);
//! - [`scene`]: scene files (TOML/JSON) and their validation;
//! - [`map`]: C-space and task-space maps, and the grid planner;
//! - [`prm`]: probabilistic roadmaps, A* queries, certified edges, smoothing;
//! - [`plot`]: figures (PNG, SVG, GIF);
//! - [`study`]: the original study reproduced (its figures, its sweep, its argument for PRM
//!   measured, the report `cspace study` writes);
//! - `explorer`: the interactive egui app (with the default feature `gui`).
//!
//! It re-exports [`nalgebra`], whose types every public geometry API takes. Depend on it with
//! `default-features = false` to leave out the explorer and its GUI dependencies (egui, eframe).
//!
//! # Example
//! ```
//! use cspace::collision::{CollisionChecker, Exact};
//! use cspace::scene::Scene;
//!
//! let scene = Scene::seed();
//! let exact = Exact::new(scene.world());
//! let start = &scene.query.as_ref().expect("the seed scene has a query").start;
//! assert!(!exact.collides(start));
//! ```

pub use cspace_arm as arm;
pub use cspace_collision as collision;
#[cfg(feature = "gui")]
pub use cspace_explorer as explorer;
pub use cspace_map as map;
pub use cspace_plot as plot;
pub use cspace_prm as prm;
pub use cspace_scene as scene;
pub use cspace_study as study;
pub use nalgebra;

/// The README's Rust example, run as a doctest so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
