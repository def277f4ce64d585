//! `cspace-plot` owns the figures of the three spaces a planar arm lives in, drawn with plotters
//! into PNG bytes (anti-aliased, through a tiny-skia backend, and `image`) or SVG strings:
//!
//! - [`WorkspaceFigure`]: obstacles, the arm at a configuration (colliding links red, by the
//!   exact back end), joints and end effector, optionally the collision-tree circles
//!   ([`CircleOverlay`]);
//! - [`TaskspaceFigure`]: a task-space map's free / blocked / unreachable pixels, obstacles
//!   outlined, the end effector as an X;
//! - [`CspaceFigure`]: a 2-D C-space map (full 2-link grid or slice), angle ticks in multiples
//!   of π, the configuration as a black dot;
//! - [`ExploreFigure`]: the three side by side for one configuration;
//! - path figures: [`CspacePathFigure`] (roadmap faint, path bold, split at the 0/2π seam by
//!   [`split_at_seam`]), [`WorkspacePathFigure`] (arm ghosts along the path, end-effector trace)
//!   and the animated GIF of [`path_gif`] (frames are [`AnimationFrame`]s; [`timed_path_gif`]
//!   plays a trajectory in real time);
//! - [`TrajectoryFigure`]: a trajectory's joint positions, velocities and accelerations against
//!   time, the limits dashed.
//!
//! Figures built in other crates (the study's, in `cspace-study`) are made of the same pieces,
//! public in [`kit`]: the panel layout, the workspace and C-space charts, obstacles, the arm,
//! smooth circles and markers.
//!
//! Every figure implements [`Figure`] and is rendered by [`render_png`], [`render_svg`] or
//! [`render_rgb`] at any size from [`MIN_SIZE`] to [`MAX_SIZE`] pixels a side. Raster output is
//! anti-aliased: plotters draws onto a tiny-skia pixmap, shapes get smooth edges, while map
//! cells (filled rectangles) keep their exact colours and crisp borders. Every shape is clipped
//! to its plot before it is drawn, and every pixel computation saturates, so a huge shape (a
//! link radius of 10⁶ m) or a degenerate extent (a workspace 10⁻³⁰⁰ m wide) costs no more than
//! an ordinary figure.
//!
//! Text is drawn with an embedded font (DejaVu Sans) through plotters' pure-Rust `ab_glyph`
//! path: no system fonts, no C libraries. Colours come from the fixed [`palette`], and each
//! figure can say where its plot lies on the canvas ([`PlotFrame::to_pixel`]), so tests can look
//! for exact colours at the pixels the geometry predicts (inside shapes: their edges blend).
//!
//! Labels number joints and links from 1, as the study does (θ1, θ2, link 1, link 2); the
//! library's indices, and the JSON the CLI writes, stay 0-based.
//!
//! Render functions return bytes or strings; [`write_atomic`] is the only place that writes
//! files.
//!
//! # Example
//! ```
//! use cspace_arm::PlanarArm;
//! use cspace_collision::{Circle, Obstacle, World};
//! use cspace_plot::{WorkspaceFigure, WorkspaceRect, palette, render_rgb};
//! use nalgebra::Point2;
//!
//! let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?;
//! let disc = Circle::new(Point2::new(0.2, 0.8), 0.1)?;
//! let world = World::new(arm, vec![Obstacle::Circle(disc)]);
//! let rect = WorkspaceRect::new(Point2::new(0.0, 0.0), Point2::new(1.0, 1.0))?;
//! let figure = WorkspaceFigure::new(&world, rect, &[0.0, 0.0])?;
//! let image = render_rgb(&figure, 400, 400)?;
//! // The disc's centre is drawn in the obstacle colour.
//! let (x, y) = figure.frame(400, 400)?.to_pixel(Point2::new(0.2, 0.8));
//! assert_eq!(image.get_pixel(x as u32, y as u32).0, palette::rgb(palette::OBSTACLE));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod backend;
mod clip;
mod cspace;
mod draw;
mod explore;
mod font;
mod gif;
pub mod kit;
mod layout;
pub mod palette;
mod path;
mod raster;
mod render;
mod seam;
mod target;
mod taskspace;
mod trajectory;
mod workspace;

pub use cspace::CspaceFigure;
pub use explore::ExploreFigure;
pub use font::{FAMILY as FONT_FAMILY, FONT_BYTES};
pub use gif::{
    GifOptions, MAX_FRAMES, animation_configurations, animation_frame, path_gif, timed_path_gif,
};
pub use layout::{Panel, PlotFrame, WorkspaceRect};
pub use path::{AnimationFrame, CspacePathFigure, WorkspacePathFigure};
pub use render::{Figure, MAX_SIZE, MIN_SIZE, encode_png, render_png, render_rgb, render_svg};
pub use seam::{Axis, split_at_seam, split_polyline};
pub use target::{output_folder, output_target};
pub use taskspace::{TaskspaceFigure, class_color};
pub use trajectory::TrajectoryFigure;
pub use workspace::{CircleOverlay, WorkspaceFigure, obstacle_label_point};

use std::io::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// What can go wrong drawing or writing a figure.
#[derive(Debug, Error)]
pub enum PlotError {
    /// The embedded font could not be registered (it would be a broken build).
    #[error("the embedded font could not be loaded")]
    Font,
    /// plotters failed while drawing.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// Encoding PNG or GIF bytes failed.
    #[error("encoding the image failed: {0}")]
    Encode(String),
    /// A canvas size outside [`MIN_SIZE`]..=[`MAX_SIZE`].
    #[error(
        "a figure of {width}×{height} pixels is not allowed: each side must be {MIN_SIZE}–{MAX_SIZE}"
    )]
    BadSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// A workspace rectangle that is empty or not finite.
    #[error("the workspace rectangle from {min:?} to {max:?} is empty or not finite")]
    BadRect {
        /// Lower-left corner.
        min: (f64, f64),
        /// Upper-right corner.
        max: (f64, f64),
    },
    /// A configuration that does not fit the arm.
    #[error(transparent)]
    Arm(#[from] cspace_arm::ArmError),
    /// Something else the caller supplied does not fit (a slice, a path, a map).
    #[error("{0}")]
    Invalid(String),
    /// An output path that must not be written (a folder, a FIFO, a device, a dangling link):
    /// see [`output_target`].
    #[error("{path}: {reason}")]
    Target {
        /// The path as given.
        path: PathBuf,
        /// Why it is refused.
        reason: String,
    },
    /// Writing a file failed.
    #[error("could not write {path}: {source}")]
    Io {
        /// The file (or folder) being written.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

/// The name prefix of the temporary files [`write_atomic`] writes before renaming them, so that
/// an interrupted program (Ctrl-C) can find and remove its leftovers.
pub const TEMP_PREFIX: &str = ".cspace-tmp-";

/// Writes `bytes` to `path` atomically: into a temporary file in the same folder, then renamed
/// over `path`, so readers never see a half-written file. Creates the folder if missing.
/// `path` must be a valid output ([`output_target`]): a symbolic link is written through,
/// folders, FIFOs, sockets and devices are refused.
///
/// # Example
/// ```
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("out/figure.svg");
/// cspace_plot::write_atomic(&path, b"<svg/>")?;
/// assert_eq!(std::fs::read(&path)?, b"<svg/>");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| PlotError::Io { path, source }
    };
    let path = &output_target(path)?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).map_err(io(&dir))?;
    let mut file = tempfile::Builder::new()
        .prefix(TEMP_PREFIX)
        .tempfile_in(&dir)
        .map_err(io(&dir))?;
    file.write_all(bytes).map_err(io(path))?;
    file.as_file().sync_all().map_err(io(path))?;
    // Temporary files are private (0600); a figure is an ordinary file.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(path)
            .map(|m| m.permissions().mode() & 0o777)
            .unwrap_or(0o644);
        file.as_file()
            .set_permissions(std::fs::Permissions::from_mode(mode))
            .map_err(io(path))?;
    }
    file.persist(path).map_err(|e| PlotError::Io {
        path: path.to_path_buf(),
        source: e.error,
    })?;
    Ok(())
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_maps;
#[cfg(test)]
mod tests_path;
#[cfg(test)]
mod tests_safety;

/// The README's example, run as a doctest so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
