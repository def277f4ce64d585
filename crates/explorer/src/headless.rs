//! The explorer's real UI driven without a window or a GPU (`egui_kittest`), for tests,
//! benchmarks and timing examples: one place that says what window it runs in.
//!
//! Only with the `test-support` feature (which brings `egui_kittest`); the crate's own tests,
//! benches and examples enable it through its dev-dependency on itself.
//!
//! # Example
//! ```
//! use cspace_explorer::headless;
//! use cspace_explorer::state::Explorer;
//! use cspace_explorer::ui::ExplorerApp;
//!
//! let mut h = headless::harness(ExplorerApp::new(Explorer::new(
//!     cspace_scene::Scene::seed(),
//!     None,
//! )));
//! h.run_steps(2);
//! assert!(h.state().workspace_view().is_some(), "the workspace pane is laid out");
//! ```

use crate::ui::{ExplorerApp, install_fonts};
use egui_kittest::{Harness, HarnessBuilder};

/// The window size (logical pixels) a headless explorer runs in: wide enough for the three panes
/// side by side and the side panel, as the screenshots and the frame benchmarks have it.
pub const WINDOW: [f32; 2] = [1500.0, 760.0];

/// A harness builder for any state that holds an [`ExplorerApp`]: the [`WINDOW`] size and the
/// explorer's fonts ([`install_fonts`]), as a desktop window starts. egui_kittest's checks are
/// left as it has them (its accessibility check runs in `Harness::run`, not in `step`).
pub fn builder<State>() -> HarnessBuilder<State> {
    Harness::builder()
        .with_size(WINDOW)
        .with_context_setup(install_fonts)
}

/// The explorer UI of `app` in a headless harness ([`builder`]): each `step` is one frame of
/// [`ExplorerApp::ui`]; `h.state()` is the app.
pub fn harness(app: ExplorerApp) -> Harness<'static, ExplorerApp> {
    builder().build_ui_state(|ui, app: &mut ExplorerApp| app.ui(ui), app)
}
