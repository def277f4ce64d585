//! `cspace-explorer` owns the interactive desktop explorer (egui/eframe): draw disc and polygon
//! obstacles with the mouse, move the arm by sliders, by dragging its end effector or by
//! clicking the C-space, watch the C-space and task-space maps follow live, plan with a
//! roadmap planner and play the motion back, open and save scene files and export the panes
//! as PNG.
//!
//! The state ([`state::Explorer`]) is plain data with methods, separate from drawing
//! ([`ui::ExplorerApp`]), so it is tested without a window; [`run`] opens the window.
//!
//! # Example
//! ```
//! use cspace_explorer::state::{Explorer, Tool};
//! use nalgebra::Point2;
//!
//! let mut app = Explorer::new(cspace_scene::Scene::seed(), None);
//! app.refresh();
//! let before = app.cspace().expect("computed in the frame").map.free_fraction();
//! // Draw a disc the way the original study did: click the centre, click the rim.
//! app.set_tool(Tool::Circle);
//! app.click_workspace(Point2::new(0.5, 0.8));
//! app.click_workspace(Point2::new(0.5, 0.85));
//! app.refresh();
//! let after = app.cspace().expect("recomputed").map.free_fraction();
//! assert!(after < before);
//! ```

pub mod export;
pub mod maps;
pub mod plan;
pub mod sliced;
pub mod state;
pub mod ui;
#[cfg(all(target_arch = "wasm32", feature = "web"))]
pub mod web;

#[cfg(test)]
mod tests;

use thiserror::Error;

/// Why the explorer could not start or finish an action.
#[derive(Debug, Error)]
pub enum ExplorerError {
    /// There is no display to open a window on.
    #[error(
        "the explorer needs a display, and none was found ({reason}); run it on a desktop session, \
         or under a virtual X server (e.g. `xvfb-run cspace explore`)"
    )]
    NoDisplay {
        /// What was checked.
        reason: String,
    },
    /// The window system or the GL context failed.
    #[error("the explorer window could not be opened: {0}")]
    Window(String),
    /// The browser refused a download (web build).
    #[error("the download failed: {0}")]
    Download(String),
    /// Drawing or writing a figure failed.
    #[error(transparent)]
    Plot(#[from] cspace_plot::PlotError),
}

/// Checks that a display is there before eframe tries (and would panic or fail obscurely):
/// on Linux and the BSDs `DISPLAY` or `WAYLAND_DISPLAY` must be set and non-empty.
pub fn check_display() -> Result<(), ExplorerError> {
    if cfg!(any(
        target_os = "linux",
        target_os = "freebsd",
        target_os = "openbsd",
        target_os = "netbsd",
        target_os = "dragonfly"
    )) {
        return display_from(
            std::env::var_os("DISPLAY").as_deref(),
            std::env::var_os("WAYLAND_DISPLAY").as_deref(),
        );
    }
    Ok(())
}

/// The display check on given values of `DISPLAY` and `WAYLAND_DISPLAY`: one of them must be set
/// and non-empty.
///
/// # Example
/// ```
/// use cspace_explorer::{ExplorerError, display_from};
/// use std::ffi::OsStr;
/// assert!(display_from(Some(OsStr::new(":0")), None).is_ok());
/// assert!(matches!(display_from(Some(OsStr::new("")), None), Err(ExplorerError::NoDisplay { .. })));
/// ```
pub fn display_from(
    display: Option<&std::ffi::OsStr>,
    wayland: Option<&std::ffi::OsStr>,
) -> Result<(), ExplorerError> {
    let set = |v: Option<&std::ffi::OsStr>| v.is_some_and(|v| !v.is_empty());
    if set(display) || set(wayland) {
        Ok(())
    } else {
        Err(ExplorerError::NoDisplay {
            reason: "neither DISPLAY nor WAYLAND_DISPLAY is set".into(),
        })
    }
}

#[cfg(not(target_arch = "wasm32"))]
/// Opens the explorer window on `scene` (saved back to `path` when given) and returns when it
/// is closed (desktop builds; the browser's entry point is `web::start`). Fails with [`ExplorerError::NoDisplay`] when there is no display, and with
/// [`ExplorerError::Window`] when the window system refuses; never panics for either.
pub fn run(
    scene: cspace_scene::Scene,
    path: Option<std::path::PathBuf>,
) -> Result<(), ExplorerError> {
    run_state(state::Explorer::new(scene, path))
}

#[cfg(not(target_arch = "wasm32"))]
/// Like [`run`], on a state prepared by the caller (a scripted demo, a restored session).
pub fn run_state(state: state::Explorer) -> Result<(), ExplorerError> {
    check_display()?;
    let title = format!("cspace explorer: {}", state.scene().name);
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1500.0, 640.0])
            .with_title(title.clone()),
        ..eframe::NativeOptions::default()
    };
    // winit panics in some environments without a usable display server; turn that into an
    // error too.
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(move || {
        eframe::run_native(
            &title,
            options,
            Box::new(move |cc| {
                ui::install_fonts(&cc.egui_ctx);
                Ok(Box::new(ui::ExplorerApp::new(state)))
            }),
        )
    }));
    match result {
        Ok(Ok(())) => Ok(()),
        Ok(Err(e)) => Err(window_error(e)),
        Err(panic) => {
            let msg = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "the window system panicked".into());
            Err(ExplorerError::Window(msg))
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
/// Maps eframe's error: a failure to reach the display server becomes
/// [`ExplorerError::NoDisplay`], anything else [`ExplorerError::Window`].
fn window_error(e: eframe::Error) -> ExplorerError {
    let text = e.to_string();
    let lower = text.to_lowercase();
    let display = matches!(e, eframe::Error::WinitEventLoop(_))
        || ["display", "x11", "wayland", "xopendisplay", "connection"]
            .iter()
            .any(|w| lower.contains(w));
    if display {
        ExplorerError::NoDisplay { reason: text }
    } else {
        ExplorerError::Window(text)
    }
}
