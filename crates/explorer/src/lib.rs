//! `cspace-explorer` owns the interactive desktop explorer (egui/eframe): draw disc and polygon
//! obstacles with the mouse, move the arm by sliders, by dragging its end effector or by
//! clicking the C-space, watch the C-space and task-space maps follow live, plan with a
//! roadmap planner and play the motion back, open and save scene files and export the panes
//! as PNG.
//!
//! The state ([`state::Explorer`]) is plain data with methods, separate from drawing
//! ([`ui::ExplorerApp`]), so it is tested without a window; `run` opens the window (desktop
//! builds; in the browser `web::start` runs the app on a canvas).
//!
//! # Example
//! ```
//! use cspace_explorer::state::{Explorer, Tool};
//! use nalgebra::Point2;
//!
//! let mut app = Explorer::new(cspace_scene::Scene::seed(), None);
//! app.refresh();
//! let before = app.jobs().cspace().expect("computed in the frame").map.free_fraction();
//! // Draw a disc the way the original study did: click the centre, click the rim.
//! app.set_tool(Tool::Circle);
//! app.click_workspace(Point2::new(0.5, 0.8));
//! app.click_workspace(Point2::new(0.5, 0.85));
//! app.refresh();
//! let after = app.jobs().cspace().expect("recomputed").map.free_fraction();
//! assert!(after < before);
//! ```

pub(crate) mod background;
pub(crate) mod export;
#[cfg(feature = "test-support")]
pub mod headless;
pub mod maps;
pub mod plan;
pub(crate) mod raster;
// Only the browser build slices jobs; natively its unit tests use it.
#[cfg(all(target_arch = "wasm32", feature = "web"))]
mod browser;
#[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
pub(crate) mod sliced;
pub mod state;
pub mod ui;
#[cfg(all(target_arch = "wasm32", feature = "web"))]
pub mod web;
// Only the browser build plans in a worker; natively its unit tests use it.
#[cfg_attr(not(all(target_arch = "wasm32", feature = "web")), allow(dead_code))]
pub(crate) mod web_plan;
// Only the browser build draws the roadmap in a worker; natively its unit tests use it.
#[cfg_attr(not(all(target_arch = "wasm32", feature = "web")), allow(dead_code))]
pub(crate) mod web_raster;
// Only the browser build exports in a worker; natively its unit tests use it.
#[cfg_attr(not(all(target_arch = "wasm32", feature = "web")), allow(dead_code))]
pub(crate) mod web_export;

#[cfg(test)]
mod tests;

use std::path::PathBuf;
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
    /// The browser's export worker failed (web build).
    #[error("the export worker failed: {0}")]
    Export(String),
    /// The plan's roadmap, as the browser's planning worker sent it, could not be read back.
    #[error("the plan's roadmap could not be read: {0}")]
    Roadmap(String),
    /// Drawing or writing a figure failed.
    #[error(transparent)]
    Plot(#[from] cspace_plot::PlotError),
}

/// Checks that a display is there before eframe tries (and would panic or fail obscurely):
/// on Linux and the BSDs `DISPLAY` or `WAYLAND_DISPLAY` must be set and non-empty.
#[cfg_attr(target_arch = "wasm32", allow(dead_code))]
pub(crate) fn check_display() -> Result<(), ExplorerError> {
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

/// How long the explorer waits for the X server to answer before it gives up with
/// [`ExplorerError::NoDisplay`] (winit would wait forever on a server that accepts the
/// connection and never answers).
#[cfg_attr(target_arch = "wasm32", allow(dead_code))]
pub(crate) const X_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(5);

/// Where an X display listens, read from `DISPLAY`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum XAddress {
    /// A local socket (`:0` is `/tmp/.X11-unix/X0`).
    Unix(PathBuf),
    /// A TCP address (`host:0` is port 6000 of `host`).
    Tcp(String, u16),
}

/// The address a `DISPLAY` value names (`:0`, `:1.0`, `unix:0`, `host:0`, `host:10.0`), or
/// `None` for forms the explorer does not probe (then the window system decides alone).
///
/// # Example
/// ```
/// use cspace_explorer::{XAddress, x_address};
/// assert_eq!(x_address(":1.0"), Some(XAddress::Unix("/tmp/.X11-unix/X1".into())));
/// assert_eq!(x_address("box:10"), Some(XAddress::Tcp("box".into(), 6010)));
/// assert_eq!(x_address("nonsense"), None);
/// ```
pub fn x_address(display: &str) -> Option<XAddress> {
    let (host, rest) = display.rsplit_once(':')?;
    let number: u16 = rest.split('.').next()?.parse().ok()?;
    match host {
        "" | "unix" => Some(XAddress::Unix(PathBuf::from(format!(
            "/tmp/.X11-unix/X{number}"
        )))),
        // A socket path (macOS launchd) or a DECnet address: not probed.
        h if h.starts_with('/') || h.ends_with(':') => None,
        h => Some(XAddress::Tcp(h.to_string(), 6000u16.checked_add(number)?)),
    }
}

/// Sends the X11 connection setup to `address` and waits up to `timeout` for the server's
/// first byte. `Ok` when it answers (whatever it answers: refusing the client is an answer the
/// window system then reports) and when nothing listens there (the window system reports that
/// too); [`ExplorerError::NoDisplay`] when the server accepted the connection and stayed silent.
#[cfg_attr(target_arch = "wasm32", allow(dead_code))]
pub(crate) fn x_server_answers(
    address: &XAddress,
    timeout: std::time::Duration,
) -> Result<(), ExplorerError> {
    use std::io::{Read, Write};
    // Byte order 'l' (little-endian), protocol 11.0, no authorization: 12 bytes.
    const SETUP: [u8; 12] = [b'l', 0, 11, 0, 0, 0, 0, 0, 0, 0, 0, 0];
    fn probe(mut stream: impl Read + Write) -> std::io::Result<()> {
        stream.write_all(&SETUP)?;
        let mut first = [0u8; 1];
        let _ = stream.read(&mut first)?;
        Ok(())
    }
    let silent = |e: &std::io::Error| {
        matches!(
            e.kind(),
            std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
        )
    };
    let result = match address {
        #[cfg(unix)]
        XAddress::Unix(path) => match std::os::unix::net::UnixStream::connect(path) {
            Ok(s) => s
                .set_read_timeout(Some(timeout))
                .and_then(|()| s.set_write_timeout(Some(timeout)))
                .and_then(|()| probe(s)),
            Err(_) => return Ok(()),
        },
        #[cfg(not(unix))]
        XAddress::Unix(_) => return Ok(()),
        XAddress::Tcp(host, port) => {
            use std::net::ToSocketAddrs;
            let Some(addr) = (host.as_str(), *port)
                .to_socket_addrs()
                .ok()
                .and_then(|mut a| a.next())
            else {
                return Ok(());
            };
            match std::net::TcpStream::connect_timeout(&addr, timeout) {
                Ok(s) => s
                    .set_read_timeout(Some(timeout))
                    .and_then(|()| s.set_write_timeout(Some(timeout)))
                    .and_then(|()| probe(s)),
                Err(e) if silent(&e) => Err(e),
                Err(_) => return Ok(()),
            }
        }
    };
    match result {
        Err(e) if silent(&e) => Err(ExplorerError::NoDisplay {
            reason: format!(
                "the X server at {} accepted the connection but did not answer within {:.1} s",
                match address {
                    XAddress::Unix(p) => p.display().to_string(),
                    XAddress::Tcp(h, port) => format!("{h}:{port}"),
                },
                timeout.as_secs_f64()
            ),
        }),
        _ => Ok(()),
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
    // winit blocks for ever on an X server that accepts and never answers: ask it first.
    if let Some(address) = std::env::var("DISPLAY")
        .ok()
        .filter(|d| !d.is_empty())
        .and_then(|d| x_address(&d))
    {
        x_server_answers(&address, X_TIMEOUT)?;
    }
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
