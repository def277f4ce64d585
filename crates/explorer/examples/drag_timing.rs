//! The native side of the browser's drag budget: the explorer on the seed scene at 1500×760,
//! an obstacle dragged for `FRAMES` frames (as the `ui_frame` bench drags it), and the mean time
//! of `ExplorerApp::ui` (state refresh, layout, shapes) over the frames that showed a new C-space
//! grid, the same quantity the web page's probe reports as `redraw_ui_ms` (see `web/test`).
//! Also the mean whole harness step (input, the app, tessellation; no GPU).
//!
//! `cargo run --release -p cspace-explorer --example drag_timing [FRAMES]`

use cspace_explorer::headless;
use cspace_explorer::state::Explorer;
use cspace_explorer::ui::ExplorerApp;
use egui::{Event, Modifiers, PointerButton};
use nalgebra::Point2;
use std::time::Instant;

#[derive(Default)]
struct Timed {
    version: u64,
    redraws: u64,
    ui_ms: f64,
}

fn main() {
    let frames: u32 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(200);
    let app = ExplorerApp::new(Explorer::new(cspace_scene::Scene::seed(), None));
    let mut h = headless::builder().build_ui_state(
        |ui, (app, t): &mut (ExplorerApp, Timed)| {
            let started = Instant::now();
            app.ui(ui);
            let ms = started.elapsed().as_secs_f64() * 1e3;
            let v = app.state.jobs().cspace_version();
            if v != t.version {
                t.version = v;
                t.redraws += 1;
                t.ui_ms += ms;
            }
        },
        (app, Timed::default()),
    );
    h.step();
    h.step();
    let Some(view) = h.state().0.workspace_view() else {
        eprintln!("the workspace pane was not laid out");
        std::process::exit(1);
    };
    let from = view.to_screen(Point2::new(0.8486, 0.5216));
    h.hover_at(from);
    h.step();
    h.event(Event::PointerButton {
        pos: from,
        button: PointerButton::Primary,
        pressed: true,
        modifiers: Modifiers::NONE,
    });
    h.step();
    let (r0, ms0) = (h.state().1.redraws, h.state().1.ui_ms);
    let started = Instant::now();
    for k in 0..frames {
        let dy = if k % 2 == 0 { 3.0 } else { -3.0 };
        h.hover_at(from + egui::vec2(0.0, dy));
        h.step();
    }
    let step_ms = started.elapsed().as_secs_f64() * 1e3 / f64::from(frames);
    let t = &h.state().1;
    let redraws = t.redraws - r0;
    println!(
        "{frames} drag frames, {redraws} C-space redraws: ExplorerApp::ui {:.2} ms per redraw \
         frame; whole harness step {step_ms:.2} ms",
        (t.ui_ms - ms0) / redraws.max(1) as f64
    );
}
