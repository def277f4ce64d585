//! The egui layer: lays out the panes and controls, turns pointer and key input into calls on
//! [`Explorer`], and paints what the state holds. No logic of its own beyond coordinates.
//! By pane:
//! - [`bars`]: the top bar (files, export, progress, the status line) and the bottom timeline,
//!   and the unsaved-changes prompt;
//! - `side`: the side panel, one collapsible section per concern (tool and selection, arm,
//!   maps, plan);
//! - `panes`: the workspace, C-space and task-space panes, their input and their layout
//!   (reflowed into rows on small windows);
//! - [`paint`]: drawing the scene and the maps in the palette of `cspace-plot`, so exported
//!   figures have the screen's colours.

pub mod bars;
pub mod paint;
pub(crate) mod panes;
pub(crate) mod side;

use crate::state::{Explorer, Pending};
use cspace_arm::JointKind;
use egui::{Key, Modifiers, Pos2, Rect, TextureHandle, Vec2};
use nalgebra::Point2;

pub(crate) use paint::{cspace_image, task_image};

/// A map between a world rectangle and a screen rectangle, y up in the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// The screen rectangle.
    pub rect: Rect,
    /// World lower-left corner.
    pub min: Point2<f64>,
    /// World upper-right corner.
    pub max: Point2<f64>,
}

impl View {
    /// The largest rectangle of the world's aspect ratio centred in `outer`.
    pub(crate) fn fit(outer: Rect, min: Point2<f64>, max: Point2<f64>) -> Self {
        let w = (max.x - min.x).max(1e-12);
        let h = (max.y - min.y).max(1e-12);
        let scale = (outer.width() as f64 / w).min(outer.height() as f64 / h);
        let size = Vec2::new((w * scale) as f32, (h * scale) as f32);
        Self {
            rect: Rect::from_center_size(outer.center(), size),
            min,
            max,
        }
    }

    /// Screen pixels per world unit.
    pub fn scale(&self) -> f64 {
        self.rect.width() as f64 / (self.max.x - self.min.x)
    }

    /// World to screen.
    pub fn to_screen(&self, p: Point2<f64>) -> Pos2 {
        let fx = (p.x - self.min.x) / (self.max.x - self.min.x);
        let fy = (p.y - self.min.y) / (self.max.y - self.min.y);
        Pos2::new(
            self.rect.left() + (fx as f32) * self.rect.width(),
            self.rect.bottom() - (fy as f32) * self.rect.height(),
        )
    }

    /// Screen to world.
    pub(crate) fn to_world(self, p: Pos2) -> Point2<f64> {
        let fx = ((p.x - self.rect.left()) / self.rect.width()) as f64;
        let fy = ((self.rect.bottom() - p.y) / self.rect.height()) as f64;
        Point2::new(
            self.min.x + fx * (self.max.x - self.min.x),
            self.min.y + fy * (self.max.y - self.min.y),
        )
    }
}

use crate::raster::axis_fraction;

/// The cell an axis fraction falls in, at `n` cells.
fn fraction_cell(kind: JointKind, f: f64, n: usize) -> usize {
    let f = f.clamp(0.0, 1.0);
    match kind {
        JointKind::Wrapping => ((f * n as f64).floor() as usize).min(n - 1),
        JointKind::Limited { .. } => ((f * (n - 1) as f64).round() as usize).min(n - 1),
    }
}

/// Adds the DejaVu Sans font embedded in `cspace-plot` as a fallback after egui's own fonts, so
/// every symbol the panes use (θ, π, ², arrows) has a glyph. Takes effect from the next frame.
pub fn install_fonts(ctx: &egui::Context) {
    let mut fonts = egui::FontDefinitions::default();
    fonts.font_data.insert(
        "dejavu".into(),
        std::sync::Arc::new(egui::FontData::from_static(cspace_plot::FONT_BYTES)),
    );
    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts
            .families
            .entry(family)
            .or_default()
            .push("dejavu".into());
    }
    ctx.set_fonts(fonts);
}

/// Where each pane was last laid out on screen (for scripted input and layout tests).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Layout {
    /// The workspace pane.
    pub workspace: Option<Rect>,
    /// The C-space pane (its whole allocation, tick labels included).
    pub cspace: Option<Rect>,
    /// The task-space pane.
    pub task: Option<Rect>,
    /// The side panel, when shown.
    pub side: Option<Rect>,
    /// The Export button.
    pub export_button: Option<Rect>,
    /// The Plan button, when the side panel shows it.
    pub plan_button: Option<Rect>,
    /// The status line's fixed rectangle.
    pub status: Option<Rect>,
    /// The screen.
    pub screen: Option<Rect>,
}

/// What a roadmap texture was drawn for: the plan version, the axis joints and its side.
type RoadmapKey = (u64, [usize; 2], usize);

/// The explorer window's contents: the state plus the textures and text fields of the UI.
pub struct ExplorerApp {
    /// The state everything acts on.
    pub state: Explorer,
    cspace_texture: Option<(u64, TextureHandle)>,
    task_texture: Option<(u64, TextureHandle)>,
    /// The roadmap drawn once into a texture: the plan version, the axis joints and the
    /// texture's side it was drawn for.
    roadmap_texture: Option<(RoadmapKey, TextureHandle)>,
    /// The roadmap being rasterized off the frame, for this key (see
    /// `update_roadmap_texture`).
    roadmap_job: Option<(RoadmapKey, crate::background::RoadmapJob)>,
    /// The window title last sent (it marks unsaved changes).
    title: String,
    /// Whether the panes show their legend lines (not in windows too small for them).
    legends: bool,
    file_text: String,
    export_text: String,
    show_side: bool,
    workspace_view: Option<View>,
    cspace_rect: Option<Rect>,
    /// Whether the last press in the workspace grabbed something (so its release is no click).
    pressed_on: Option<crate::state::DragTarget>,
    layout: Layout,
    /// Set when the user confirmed closing the window with unsaved changes.
    closing: bool,
    /// The file dialog, while it is open.
    dialog: Option<bars::FileDialog>,
    /// What shows file dialogs.
    dialogs: Box<dyn bars::Dialogs>,
}

impl ExplorerApp {
    /// The app over `state`.
    pub fn new(mut state: Explorer) -> Self {
        let file_text = bars::file_text(&state);
        if state.file.is_none() && state.status().is_empty() {
            state.set_status(format!("{} to {file_text}", state.scene_source()));
        }
        let export_text = crate::state::files::absolute(std::path::Path::new("explorer-export"))
            .display()
            .to_string();
        Self {
            state,
            cspace_texture: None,
            task_texture: None,
            roadmap_texture: None,
            roadmap_job: None,
            title: String::new(),
            legends: true,
            file_text,
            export_text,
            show_side: true,
            workspace_view: None,
            cspace_rect: None,
            pressed_on: None,
            layout: Layout::default(),
            closing: false,
            dialog: None,
            dialogs: Box::new(bars::NativeDialogs),
        }
    }

    /// The same app with file dialogs shown by `dialogs` instead of the desktop's (scripted
    /// answers in tests, another toolkit's dialogs).
    pub fn with_dialogs(mut self, dialogs: impl bars::Dialogs + 'static) -> Self {
        self.dialogs = Box::new(dialogs);
        self
    }

    /// Whether a file dialog is open.
    pub fn dialog_open(&self) -> bool {
        self.dialog.is_some()
    }

    /// Where the workspace pane was last drawn (screen and world rectangles), for scripted
    /// input.
    pub fn workspace_view(&self) -> Option<View> {
        self.workspace_view
    }

    /// Where the C-space pane's plot was last drawn on screen.
    pub fn cspace_rect(&self) -> Option<Rect> {
        self.cspace_rect
    }

    /// Whether the roadmap is held as a texture (it is freed when the plan is cleared or the
    /// roadmap hidden).
    pub fn has_roadmap_texture(&self) -> bool {
        self.roadmap_texture.is_some()
    }

    /// Whether the roadmap's picture is being rasterized off the frame (it is shown by the
    /// first frame after it is done).
    pub fn roadmap_pending(&self) -> bool {
        self.roadmap_job.is_some()
    }

    /// Whether the roadmap's picture is being drawn on the page's own thread, a slice a frame
    /// (in the browser, for a plan without a drawing from the planning worker).
    pub fn roadmap_on_the_page(&self) -> bool {
        #[cfg(all(target_arch = "wasm32", feature = "web"))]
        {
            self.roadmap_job
                .as_ref()
                .is_some_and(|(_, j)| j.on_the_page())
        }
        #[cfg(all(target_arch = "wasm32", not(feature = "web")))]
        {
            self.roadmap_job.is_some()
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            false
        }
    }

    /// The window title: the scene's name, with a `*` while it has unsaved changes.
    pub fn window_title(&self) -> String {
        format!(
            "cspace explorer: {}{}",
            self.state.scene().name,
            if self.state.has_unsaved_changes() {
                " *"
            } else {
                ""
            }
        )
    }

    /// Where everything was last laid out.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// The text of the scene-file field.
    pub fn file_text(&self) -> &str {
        &self.file_text
    }

    /// The text of the export-folder field.
    pub fn export_text(&self) -> &str {
        &self.export_text
    }

    /// Sets the text of the export-folder field (as typing would).
    pub fn set_export_text(&mut self, text: impl Into<String>) {
        self.export_text = text.into();
    }

    /// Sets the text of the scene-file field (as typing would).
    pub fn set_file_text(&mut self, text: impl Into<String>) {
        self.file_text = text.into();
    }

    /// One frame: refresh the state, lay out controls and panes, handle input, paint.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let dt = ui.input(|i| i.stable_dt) as f64;
        self.state.advance(dt.min(0.1));
        self.state.refresh();
        self.keys(ui);
        self.poll_dialog();
        self.close_guard(ui.ctx());
        self.layout.screen = Some(ui.ctx().content_rect());

        egui::Panel::top("explorer-files").show(ui, |ui| self.top_bar(ui));
        egui::Panel::bottom("explorer-timeline").show(ui, |ui| self.timeline(ui));
        let screen_w = ui.ctx().content_rect().width();
        let mut show_side = self.show_side;
        let side = egui::Panel::left("explorer-controls")
            .resizable(true)
            .default_size((0.3 * screen_w).clamp(200.0, 290.0))
            .min_size(180.0)
            .show_collapsible(ui, &mut show_side, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.controls(ui));
            });
        self.show_side = show_side;
        self.layout.side = side.map(|r| r.response.rect);
        if !self.show_side {
            self.layout.plan_button = None;
        }
        egui::CentralPanel::default().show(ui, |ui| self.panes(ui));
        self.unsaved_prompt(ui.ctx());

        let title = self.window_title();
        if title != self.title {
            ui.ctx()
                .send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.title = title;
        }

        // Repaint on input only (egui repaints on every pointer move and key), except for
        // what moves by itself: the playback every frame; jobs and dialogs are polled a few
        // times a second. A shape being drawn or a drag follows the pointer, so needs nothing.
        // In the browser a roadmap's picture drawn on the page (a plan without a drawing) is
        // drawn a slice per frame: the next frame at once, so it is done in as few frames as
        // it takes (the raster worker's picture asks for its frame when it comes).
        if self.state.planning().playback().playing || self.roadmap_on_the_page() {
            ui.ctx().request_repaint();
        } else if self.state.busy()
            || self.state.planning().has_cancelled()
            || self.roadmap_job.is_some()
        {
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_millis(50));
        } else if self.dialog.is_some() {
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_millis(100));
        }
    }

    /// The window's close button: with unsaved changes, ask first.
    fn close_guard(&mut self, ctx: &egui::Context) {
        if !ctx.input(|i| i.viewport().close_requested()) {
            return;
        }
        if self.closing || self.state.request(Pending::Quit) {
            // Closing: stop the planner now rather than let it hold the process.
            self.state.cancel_plan();
        } else {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
        }
    }

    fn keys(&mut self, ui: &mut egui::Ui) {
        if ui.ctx().egui_wants_keyboard_input() {
            return;
        }
        // Each press is judged by the modifiers it came with, and every press counts: a very
        // fast tap (Ctrl+Z pressed and released, Ctrl included, within one frame, or two taps
        // of Backspace) arrives as several events in one frame, and the frame's end state of
        // the modifiers or a "was it pressed" flag would drop it.
        let (enter, escape, delete, backspace, undo, redo) = ui.input(|i| {
            let any = |_: Modifiers| true;
            (
                presses(i, Key::Enter, any),
                presses(i, Key::Escape, any),
                presses(i, Key::Delete, any),
                presses(i, Key::Backspace, any),
                presses(i, Key::Z, |m| m.command && !m.shift),
                presses(i, Key::Y, |m| m.command) + presses(i, Key::Z, |m| m.command && m.shift),
            )
        });
        if enter > 0 {
            self.state.press_enter();
        }
        if escape > 0 {
            self.state.press_escape();
        }
        for _ in 0..delete {
            self.state.delete_selected();
        }
        for _ in 0..backspace {
            self.state.press_backspace();
        }
        for _ in 0..undo {
            self.state.undo();
        }
        for _ in 0..redo {
            self.state.redo();
        }
        // Arrow keys nudge the C-space axis joints: ←/→ the horizontal one, ↑/↓ the vertical
        // one, by 0.01 rad, 0.001 rad with Shift (each press by its own Shift).
        let nudges = ui.input(|i| {
            [false, true].map(|fine| {
                let shift = |m: Modifiers| m.shift == fine;
                let count = |k: Key| presses(i, k, shift) as f64;
                [
                    count(Key::ArrowRight) - count(Key::ArrowLeft),
                    count(Key::ArrowUp) - count(Key::ArrowDown),
                ]
            })
        });
        let [a, b] = self.state.maps.joints;
        for (steps, fine) in nudges.into_iter().zip([false, true]) {
            for (joint, s) in [(a, steps[0]), (b, steps[1])] {
                if s != 0.0 {
                    self.state.nudge_joint(joint, s, fine);
                }
            }
        }
    }

    fn update_cspace_texture(&mut self, ctx: &egui::Context) {
        let version = self.state.jobs().cspace_version();
        if self
            .cspace_texture
            .as_ref()
            .is_some_and(|(v, _)| *v == version)
        {
            return;
        }
        let Some(view) = self.state.jobs().cspace() else {
            return;
        };
        let image = cspace_image(&view.map);
        upload(ctx, &mut self.cspace_texture, "cspace", version, image);
    }

    fn update_task_texture(&mut self, ctx: &egui::Context) {
        let version = self.state.jobs().task_version();
        if self
            .task_texture
            .as_ref()
            .is_some_and(|(v, _)| *v == version)
        {
            return;
        }
        let Some(view) = self.state.jobs().task() else {
            return;
        };
        let image = task_image(&view.map);
        upload(ctx, &mut self.task_texture, "taskspace", version, image);
    }
}

/// How many times `key` was pressed this frame (key repeats included) with modifiers `want`
/// accepts, each press judged by the modifiers it came with.
fn presses(i: &egui::InputState, key: Key, want: impl Fn(Modifiers) -> bool) -> usize {
    i.events
        .iter()
        .filter(|e| {
            matches!(e, egui::Event::Key { key: k, pressed: true, modifiers, .. }
                if *k == key && want(*modifiers))
        })
        .count()
}

fn upload(
    ctx: &egui::Context,
    slot: &mut Option<(u64, TextureHandle)>,
    name: &str,
    version: u64,
    image: egui::ColorImage,
) {
    match slot {
        Some((v, tex)) => {
            tex.set(image, egui::TextureOptions::NEAREST);
            *v = version;
        }
        None => {
            let tex = ctx.load_texture(name, image, egui::TextureOptions::NEAREST);
            *slot = Some((version, tex));
        }
    }
}

impl eframe::App for ExplorerApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        ExplorerApp::ui(self, ui);
    }
}
