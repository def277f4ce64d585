//! The egui layer: lays out the panes and controls, turns pointer and key input into calls on
//! [`Explorer`], and paints what the state holds. No logic of its own beyond coordinates.

use crate::state::{Drawing, Explorer, GoalSpec, Tool};
use cspace_arm::{Elbow, JointKind, JointSpace};
use cspace_collision::Obstacle;
use cspace_collision::{Backend, CircleTree};
use cspace_map::TaskClass;
use cspace_prm::Planner;
use egui::{
    Align2, Color32, ColorImage, FontId, Key, Pos2, Rect, Sense, Shape, Stroke, TextureHandle,
    TextureOptions, Vec2,
};
use nalgebra::{Point2, Vector2};
use std::f64::consts::TAU;
use std::path::PathBuf;

const OBSTACLE: Color32 = Color32::from_rgb(110, 110, 120);
const SELECTED: Color32 = Color32::from_rgb(255, 170, 0);
const LINK: Color32 = Color32::from_rgb(30, 90, 200);
const LINK_HIT: Color32 = Color32::from_rgb(220, 30, 30);
/// The colour of free C-space cells.
pub const FREE_COLOR: Color32 = Color32::from_rgb(250, 250, 250);
const COLLIDE: Color32 = Color32::from_rgb(90, 90, 100);
const TASK_FREE: Color32 = Color32::from_rgb(200, 235, 200);
const TASK_BLOCKED: Color32 = Color32::from_rgb(240, 170, 110);
const TASK_UNREACHABLE: Color32 = Color32::from_rgb(215, 215, 215);
const ROADMAP: Color32 = Color32::from_rgba_premultiplied(60, 130, 200, 90);
const PATH: Color32 = Color32::from_rgb(0, 160, 80);
const DRAWING: Color32 = Color32::from_rgb(200, 0, 160);

/// The largest texture side the C-space pane uploads; bigger grids are reduced (a texel
/// collides when any of its cells does).
pub const MAX_TEXTURE: usize = 1024;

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
    pub fn fit(outer: Rect, min: Point2<f64>, max: Point2<f64>) -> Self {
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
    pub fn to_world(&self, p: Pos2) -> Point2<f64> {
        let fx = ((p.x - self.rect.left()) / self.rect.width()) as f64;
        let fy = ((self.rect.bottom() - p.y) / self.rect.height()) as f64;
        Point2::new(
            self.min.x + fx * (self.max.x - self.min.x),
            self.min.y + fy * (self.max.y - self.min.y),
        )
    }

    /// A screen displacement as a world displacement.
    pub fn delta_to_world(&self, d: Vec2) -> Vector2<f64> {
        let s = self.scale();
        Vector2::new(d.x as f64 / s, -d.y as f64 / s)
    }
}

/// Where angle `x` of a joint of kind `kind` lies across its axis, in `[0, 1]`.
fn axis_fraction(kind: JointKind, x: f64) -> f64 {
    match kind {
        JointKind::Wrapping => cspace_arm::wrap_angle_positive(x) / TAU,
        JointKind::Limited { lo, hi } => ((x - lo) / (hi - lo)).clamp(0.0, 1.0),
    }
}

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

/// The explorer window's contents: the state plus the textures and text fields of the UI.
pub struct ExplorerApp {
    /// The state everything acts on.
    pub state: Explorer,
    cspace_texture: Option<(u64, TextureHandle)>,
    task_texture: Option<(u64, TextureHandle)>,
    file_text: String,
    export_text: String,
    workspace_view: Option<View>,
    cspace_rect: Option<Rect>,
}

impl ExplorerApp {
    /// The app over `state`.
    pub fn new(state: Explorer) -> Self {
        let file_text = state
            .file
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| format!("{}.toml", state.scene().name));
        Self {
            state,
            cspace_texture: None,
            task_texture: None,
            file_text,
            export_text: "explorer-export".into(),
            workspace_view: None,
            cspace_rect: None,
        }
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

    /// One frame: refresh the state, lay out controls and panes, handle input, paint.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let dt = ui.input(|i| i.stable_dt) as f64;
        self.state.advance(dt.min(0.1));
        self.state.refresh();
        self.keys(ui);

        egui::Panel::top("explorer-files").show(ui, |ui| self.file_bar(ui));
        egui::Panel::bottom("explorer-timeline").show(ui, |ui| self.timeline(ui));
        egui::Panel::left("explorer-controls")
            .default_size(270.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.controls(ui));
            });
        egui::CentralPanel::default().show(ui, |ui| self.panes(ui));

        if self.state.busy()
            || self.state.playback().playing
            || self.state.dragging().is_some()
            || self.state.drawing() != &Drawing::None
        {
            ui.ctx().request_repaint();
        }
    }

    fn keys(&mut self, ui: &mut egui::Ui) {
        if ui.ctx().egui_wants_keyboard_input() {
            return;
        }
        let (enter, escape, delete, undo, redo) = ui.input(|i| {
            let cmd = i.modifiers.command;
            (
                i.key_pressed(Key::Enter),
                i.key_pressed(Key::Escape),
                i.key_pressed(Key::Delete) || i.key_pressed(Key::Backspace),
                cmd && !i.modifiers.shift && i.key_pressed(Key::Z),
                cmd && (i.key_pressed(Key::Y) || (i.modifiers.shift && i.key_pressed(Key::Z))),
            )
        });
        if enter {
            self.state.press_enter();
        }
        if escape {
            self.state.press_escape();
        }
        if delete {
            self.state.delete_selected();
        }
        if undo {
            self.state.undo();
        }
        if redo {
            self.state.redo();
        }
    }

    fn file_bar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            let label = ui.label("Scene file");
            ui.add(egui::TextEdit::singleline(&mut self.file_text).desired_width(220.0))
                .labelled_by(label.id);
            if ui.button("Open").clicked() {
                let path = PathBuf::from(self.file_text.trim());
                self.state.open(&path);
                self.cspace_texture = None;
                self.task_texture = None;
            }
            if ui.button("Save").clicked() {
                let path = PathBuf::from(self.file_text.trim());
                self.state.save(&path);
            }
            ui.separator();
            let label = ui.label("Export to");
            ui.add(egui::TextEdit::singleline(&mut self.export_text).desired_width(160.0))
                .labelled_by(label.id);
            if ui.button("Export PNG").clicked() {
                let dir = PathBuf::from(self.export_text.trim());
                self.state.export_now(&dir);
            }
            ui.separator();
            for (what, f) in self.state.progress() {
                ui.add(
                    egui::ProgressBar::new(f)
                        .desired_width(90.0)
                        .text(what.to_string()),
                );
            }
            ui.label(self.state.status().to_string());
        });
    }

    fn timeline(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            let has_path = self.state.plan().is_some_and(|p| !p.path.is_empty());
            let label = if self.state.playback().playing {
                "Pause"
            } else {
                "Play"
            };
            if ui.add_enabled(has_path, egui::Button::new(label)).clicked() {
                self.state.toggle_play();
            }
            let mut t = self.state.playback().t;
            let slider = ui.add_enabled(
                has_path,
                egui::Slider::new(&mut t, 0.0..=1.0)
                    .text("timeline")
                    .show_value(true),
            );
            if slider.changed() {
                self.state.set_time(t);
            }
            ui.add(
                egui::DragValue::new(&mut self.state.plan_settings.playback_seconds)
                    .range(0.5..=60.0)
                    .suffix(" s"),
            )
            .on_hover_text("playback duration");
            if let Some(p) = self.state.plan() {
                ui.label(format!("path length {:.3} rad", p.length));
                if self.state.plan_is_stale() {
                    ui.colored_label(LINK_HIT, "obstacles changed since planning");
                }
            }
        });
    }

    fn controls(&mut self, ui: &mut egui::Ui) {
        let st = &mut self.state;
        ui.heading("Tool");
        ui.horizontal(|ui| {
            for (tool, name) in [
                (Tool::Select, "Select"),
                (Tool::Circle, "Circle"),
                (Tool::Polygon, "Polygon"),
            ] {
                if ui.selectable_label(st.tool() == tool, name).clicked() {
                    st.set_tool(tool);
                }
            }
        });
        ui.horizontal(|ui| {
            if ui
                .add_enabled(st.can_undo(), egui::Button::new("Undo"))
                .clicked()
            {
                st.undo();
            }
            if ui
                .add_enabled(st.can_redo(), egui::Button::new("Redo"))
                .clicked()
            {
                st.redo();
            }
            if ui
                .add_enabled(st.selected().is_some(), egui::Button::new("Delete"))
                .clicked()
            {
                st.delete_selected();
            }
        });
        if let Some(i) = st.selected() {
            match st.scene().obstacles.get(i) {
                Some(Obstacle::Circle(c)) => {
                    let mut r = c.radius;
                    let max = st.scene().arm.reach().max(1.0);
                    if ui
                        .add(egui::Slider::new(&mut r, 0.001..=max).text("radius"))
                        .changed()
                    {
                        st.set_radius(i, r);
                    }
                }
                Some(Obstacle::Polygon(_)) => {
                    ui.horizontal(|ui| {
                        ui.label("size");
                        if ui.button("-10%").clicked() {
                            st.resize_obstacle(i, 1.0 / 1.1);
                        }
                        if ui.button("+10%").clicked() {
                            st.resize_obstacle(i, 1.1);
                        }
                    });
                }
                None => {}
            }
        }

        ui.separator();
        ui.heading("Arm");
        let space = st.scene().arm.joint_space();
        let dof = st.scene().arm.dof();
        for i in 0..dof {
            let (lo, hi) = space.joints()[i].range();
            let mut x = st.configuration()[i];
            if ui
                .add(egui::Slider::new(&mut x, lo..=hi).text(format!("θ{i}")))
                .changed()
            {
                st.set_joint(i, x);
            }
        }
        if dof == 2 {
            ui.horizontal(|ui| {
                ui.label("drag elbow");
                ui.radio_value(&mut st.elbow, Elbow::Up, "up");
                ui.radio_value(&mut st.elbow, Elbow::Down, "down");
            });
        }
        let mut show_tree = st.maps.tree_depth.is_some();
        let mut depth = st.maps.tree_depth.unwrap_or(3);
        ui.horizontal(|ui| {
            ui.checkbox(&mut show_tree, "tree circles");
            ui.add_enabled(
                show_tree,
                egui::Slider::new(&mut depth, 1..=9).text("level"),
            );
        });
        st.maps.tree_depth = show_tree.then_some(depth);
        ui.label(if st.collides() {
            "in collision"
        } else {
            "collision-free"
        });

        ui.separator();
        ui.heading("C-space");
        egui::ComboBox::new("cspace-resolution", "resolution")
            .selected_text(format!("{}²", st.maps.resolution))
            .show_ui(ui, |ui| {
                for n in [64, 128, 256, 512, 1024, 2048] {
                    ui.selectable_value(&mut st.maps.resolution, n, format!("{n}²"));
                }
            });
        let mut backend_tree = matches!(st.maps.backend, Backend::Tree { .. });
        let mut tree_map_depth = match st.maps.backend {
            Backend::Tree { depth } => depth,
            _ => CircleTree::DEFAULT_DEPTH,
        };
        ui.horizontal(|ui| {
            ui.radio_value(&mut backend_tree, false, "exact");
            ui.radio_value(&mut backend_tree, true, "tree");
            ui.add_enabled(
                backend_tree,
                egui::DragValue::new(&mut tree_map_depth).range(1..=13),
            )
            .on_hover_text("tree depth");
        });
        st.maps.backend = if backend_tree {
            Backend::Tree {
                depth: tree_map_depth,
            }
        } else {
            Backend::Exact
        };
        if dof > 2 {
            let [mut a, mut b] = st.maps.joints;
            ui.horizontal(|ui| {
                ui.label("slice joints");
                egui::ComboBox::new("slice-a", "")
                    .selected_text(format!("θ{a}"))
                    .show_ui(ui, |ui| {
                        for j in 0..dof {
                            ui.selectable_value(&mut a, j, format!("θ{j}"));
                        }
                    });
                egui::ComboBox::new("slice-b", "")
                    .selected_text(format!("θ{b}"))
                    .show_ui(ui, |ui| {
                        for j in 0..dof {
                            ui.selectable_value(&mut b, j, format!("θ{j}"));
                        }
                    });
            });
            st.set_cspace_joints(a, b);
        }
        egui::ComboBox::new("task-resolution", "task space")
            .selected_text(format!("{}²", st.maps.task_resolution))
            .show_ui(ui, |ui| {
                for n in [64, 128, 256, 512] {
                    ui.selectable_value(&mut st.maps.task_resolution, n, format!("{n}²"));
                }
            });
        if let Some(v) = st.cspace() {
            ui.label(format!(
                "{} free, {} in {:.1} ms",
                percent(v.map.free_fraction()),
                v.map.method(),
                v.millis
            ));
        }

        ui.separator();
        ui.heading("Plan");
        let ps = &mut st.plan_settings;
        egui::ComboBox::new("planner", "planner")
            .selected_text(ps.planner.name())
            .show_ui(ui, |ui| {
                for p in Planner::ALL {
                    ui.selectable_value(&mut ps.planner, p, p.name());
                }
            });
        ui.add(
            egui::DragValue::new(&mut ps.samples)
                .range(10..=100_000)
                .prefix("samples "),
        );
        ui.add(egui::DragValue::new(&mut ps.k).range(1..=100).prefix("k "));
        ui.add(egui::DragValue::new(&mut ps.seed).prefix("seed "));
        ui.checkbox(&mut ps.certified, "certified edges");
        if !ps.certified {
            ui.add(
                egui::DragValue::new(&mut ps.resolution)
                    .range(0.0005..=0.5)
                    .speed(0.001)
                    .prefix("step "),
            );
        }
        ui.checkbox(&mut ps.smooth, "shortcut the path");
        ui.horizontal(|ui| {
            if ui.button("Start here").clicked() {
                st.set_start_here();
            }
            if ui.button("Goal here").clicked() {
                st.set_goal_here();
            }
        });
        ui.label("Shift-click the workspace: goal point");
        ui.horizontal(|ui| {
            if ui
                .add_enabled(!st.planning(), egui::Button::new("Plan"))
                .clicked()
            {
                st.plan_now();
            }
            if ui.button("Clear").clicked() {
                st.clear_plan();
            }
        });
        if let Some(s) = st.start() {
            ui.label(format!("start {}", fmt_q(s)));
        }
        match st.goal() {
            Some(GoalSpec::Config(g)) => {
                ui.label(format!("goal {}", fmt_q(g)));
            }
            Some(GoalSpec::Point(p)) => {
                ui.label(format!("goal point ({:.3}, {:.3})", p.x, p.y));
            }
            None => {}
        }
    }

    fn panes(&mut self, ui: &mut egui::Ui) {
        let avail = ui.available_size();
        let side = ((avail.x - 24.0) / 3.0).min(avail.y - 24.0).max(80.0);
        ui.horizontal(|ui| {
            self.workspace_pane(ui, side);
            self.cspace_pane(ui, side);
            self.task_pane(ui, side);
        });
    }

    fn workspace_pane(&mut self, ui: &mut egui::Ui, side: f32) {
        ui.vertical(|ui| {
            ui.label("Workspace");
            let (response, painter) =
                ui.allocate_painter(Vec2::splat(side), Sense::click_and_drag());
            let ws = self.state.scene().workspace;
            let view = View::fit(response.rect, ws.min, ws.max);
            self.state.pick_radius = 8.0 / view.scale();
            self.workspace_view = Some(view);

            // Input.
            if let Some(pos) = response.hover_pos() {
                let p = view.to_world(pos);
                self.state.move_pointer(p);
                let cursor = match self.state.tool() {
                    Tool::Circle | Tool::Polygon => egui::CursorIcon::Crosshair,
                    Tool::Select if self.state.dragging().is_some() => egui::CursorIcon::Grabbing,
                    Tool::Select
                        if (p - self.state.end_effector()).norm() <= self.state.pick_radius
                            || self.state.obstacle_at(p).is_some() =>
                    {
                        egui::CursorIcon::Grab
                    }
                    Tool::Select => egui::CursorIcon::Default,
                };
                ui.ctx().set_cursor_icon(cursor);
            }
            let modifiers = ui.input(|i| i.modifiers);
            if response.clicked()
                && let Some(pos) = response.interact_pointer_pos()
            {
                let p = view.to_world(pos);
                if modifiers.shift {
                    self.state.set_goal_point(p);
                } else {
                    self.state.click_workspace(p);
                }
            }
            if response.drag_started() {
                let origin = ui
                    .input(|i| i.pointer.press_origin())
                    .or(response.interact_pointer_pos());
                if let Some(pos) = origin {
                    let p = view.to_world(pos);
                    match self.state.tool() {
                        Tool::Select => {
                            self.state.begin_drag(p);
                        }
                        // Press at the centre, drag, release at the rim: a disc too.
                        Tool::Circle if self.state.drawing() == &Drawing::None => {
                            self.state.click_workspace(p)
                        }
                        _ => {}
                    }
                }
            }
            if response.dragged()
                && let Some(pos) = response.interact_pointer_pos()
            {
                self.state.drag_to(view.to_world(pos));
            }
            if response.drag_stopped() {
                if self.state.tool() == Tool::Circle
                    && let Some(pos) = response.interact_pointer_pos()
                {
                    self.state.click_workspace(view.to_world(pos));
                }
                self.state.end_drag();
            }

            paint_workspace(&self.state, &painter, &view);
        });
    }

    fn cspace_pane(&mut self, ui: &mut egui::Ui, side: f32) {
        let [a, b] = self.state.maps.joints;
        ui.vertical(|ui| {
            let fixed: Vec<String> = self
                .state
                .configuration()
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != a && *j != b)
                .map(|(j, x)| format!("θ{j} = {x:.2}"))
                .collect();
            ui.label(format!(
                "C-space: θ{} across, θ{} up{}{}",
                a,
                b,
                if fixed.is_empty() {
                    String::new()
                } else {
                    format!(", slice at {}", fixed.join(", "))
                },
                if self.state.cspace_is_stale() {
                    "  (updating…)"
                } else {
                    ""
                }
            ));
            let (response, painter) =
                ui.allocate_painter(Vec2::splat(side), Sense::click_and_drag());
            // Room for the tick labels on the left and below.
            let outer = response.rect;
            let rect = Rect::from_min_max(
                Pos2::new(outer.left() + 22.0, outer.top() + 8.0),
                Pos2::new(outer.right() - 10.0, outer.bottom() - 16.0),
            );
            self.cspace_rect = Some(rect);
            let space = self.state.scene().arm.joint_space();
            let (Some(&ka), Some(&kb)) = (space.joints().get(a), space.joints().get(b)) else {
                return;
            };
            if (response.clicked() || response.dragged())
                && let Some(pos) = response.interact_pointer_pos()
            {
                let n = self.state.maps.resolution.max(2);
                let fx = ((pos.x - rect.left()) / rect.width()) as f64;
                let fy = ((rect.bottom() - pos.y) / rect.height()) as f64;
                self.state
                    .click_cspace(fraction_cell(ka, fx, n), fraction_cell(kb, fy, n));
            }

            self.update_cspace_texture(ui.ctx());
            painter.rect_filled(rect, 0.0, FREE_COLOR);
            if let Some((_, tex)) = &self.cspace_texture {
                painter.image(
                    tex.id(),
                    rect,
                    Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0)),
                    Color32::WHITE,
                );
            }
            painter.rect_stroke(
                rect,
                0.0,
                Stroke::new(1.0, Color32::DARK_GRAY),
                egui::StrokeKind::Inside,
            );
            let to_screen = |q: &[f64]| {
                Pos2::new(
                    rect.left() + axis_fraction(ka, q[a]) as f32 * rect.width(),
                    rect.bottom() - axis_fraction(kb, q[b]) as f32 * rect.height(),
                )
            };
            if let Some(plan) = self.state.plan() {
                for &(i, j) in &plan.edges {
                    if let (Some(p), Some(q)) = (plan.nodes.get(i), plan.nodes.get(j)) {
                        cspace_segment(&painter, &space, [a, b], p, q, &to_screen, ROADMAP, 1.0);
                    }
                }
                for w in plan.path.windows(2) {
                    cspace_segment(
                        &painter,
                        &space,
                        [a, b],
                        &w[0],
                        &w[1],
                        &to_screen,
                        PATH,
                        2.5,
                    );
                }
            }
            if let Some(s) = self.state.start() {
                painter.circle_filled(to_screen(s), 5.0, PATH);
            }
            if let Some(GoalSpec::Config(g)) = self.state.goal() {
                painter.circle_stroke(to_screen(g), 6.0, Stroke::new(2.0, PATH));
            }
            let q = self.state.configuration().to_vec();
            painter.circle_filled(to_screen(&q), 4.5, Color32::BLACK);
            let font = FontId::proportional(11.0);
            let ink = ui.visuals().text_color();
            for (kind, horizontal) in [(ka, true), (kb, false)] {
                let (lo, hi) = kind.range();
                for f in [0.0f32, 0.5, 1.0] {
                    let value = lo + (hi - lo) * f as f64;
                    if horizontal {
                        let x = rect.left() + f * rect.width();
                        painter.text(
                            Pos2::new(x, rect.bottom() + 2.0),
                            Align2::CENTER_TOP,
                            angle_label(value),
                            font.clone(),
                            ink,
                        );
                    } else {
                        let y = rect.bottom() - f * rect.height();
                        painter.text(
                            Pos2::new(rect.left() - 3.0, y),
                            Align2::RIGHT_CENTER,
                            angle_label(value),
                            font.clone(),
                            ink,
                        );
                    }
                }
            }
        });
    }

    fn task_pane(&mut self, ui: &mut egui::Ui, side: f32) {
        ui.vertical(|ui| {
            let sampled = self.state.task().is_some_and(|t| t.map.sampled());
            ui.label(if sampled {
                "Task space (sampled)"
            } else {
                "Task space"
            });
            let (response, painter) = ui.allocate_painter(Vec2::splat(side), Sense::hover());
            let ws = self.state.scene().workspace;
            let view = View::fit(response.rect, ws.min, ws.max);
            self.update_task_texture(ui.ctx());
            if let Some((_, tex)) = &self.task_texture {
                painter.image(
                    tex.id(),
                    view.rect,
                    Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0)),
                    Color32::WHITE,
                );
            }
            for o in &self.state.scene().obstacles {
                paint_obstacle(&painter, &view, o, None, Stroke::new(1.0, Color32::BLACK));
            }
            let tip = view.to_screen(self.state.end_effector());
            let s = 6.0;
            let stroke = Stroke::new(2.0, Color32::BLACK);
            painter.line_segment([tip + Vec2::new(-s, -s), tip + Vec2::new(s, s)], stroke);
            painter.line_segment([tip + Vec2::new(-s, s), tip + Vec2::new(s, -s)], stroke);
            let font = FontId::proportional(11.0);
            let mut y = view.rect.bottom() - 4.0;
            for (c, name) in [
                (TASK_UNREACHABLE, "unreachable"),
                (TASK_BLOCKED, "blocked"),
                (TASK_FREE, "free"),
            ] {
                let r = Rect::from_min_size(
                    Pos2::new(view.rect.left() + 4.0, y - 10.0),
                    Vec2::splat(10.0),
                );
                painter.rect_filled(r, 0.0, c);
                painter.rect_stroke(
                    r,
                    0.0,
                    Stroke::new(0.5, Color32::BLACK),
                    egui::StrokeKind::Inside,
                );
                painter.text(
                    Pos2::new(r.right() + 4.0, r.center().y),
                    Align2::LEFT_CENTER,
                    name,
                    font.clone(),
                    Color32::BLACK,
                );
                y -= 14.0;
            }
        });
    }

    fn update_cspace_texture(&mut self, ctx: &egui::Context) {
        let version = self.state.cspace_version();
        if self
            .cspace_texture
            .as_ref()
            .is_some_and(|(v, _)| *v == version)
        {
            return;
        }
        let Some(view) = self.state.cspace() else {
            return;
        };
        let image = cspace_image(&view.map);
        match &mut self.cspace_texture {
            Some((v, tex)) => {
                tex.set(image, TextureOptions::NEAREST);
                *v = version;
            }
            None => {
                let tex = ctx.load_texture("cspace", image, TextureOptions::NEAREST);
                self.cspace_texture = Some((version, tex));
            }
        }
    }

    fn update_task_texture(&mut self, ctx: &egui::Context) {
        let version = self.state.task_version();
        if self
            .task_texture
            .as_ref()
            .is_some_and(|(v, _)| *v == version)
        {
            return;
        }
        let Some(view) = self.state.task() else {
            return;
        };
        let image = task_image(&view.map);
        match &mut self.task_texture {
            Some((v, tex)) => {
                tex.set(image, TextureOptions::NEAREST);
                *v = version;
            }
            None => {
                let tex = ctx.load_texture("taskspace", image, TextureOptions::NEAREST);
                self.task_texture = Some((version, tex));
            }
        }
    }
}

impl eframe::App for ExplorerApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        ExplorerApp::ui(self, ui);
    }
}

/// The C-space grid as an image: x along axis 0, y up along axis 1, reduced to at most
/// [`MAX_TEXTURE`] texels a side.
pub fn cspace_image(map: &cspace_map::CspaceMap) -> ColorImage {
    let n = map.resolution();
    let t = n.min(MAX_TEXTURE);
    let mut pixels = vec![FREE_COLOR; t * t];
    if map.dims() == 2 {
        for i in 0..n {
            let x = i * t / n;
            // Walk the set bits of the packed row only.
            for (w, &word) in map.row_bits(i).iter().enumerate() {
                let mut bits = word;
                while bits != 0 {
                    let j = w * 64 + bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    if j < n {
                        let y = t - 1 - j * t / n;
                        pixels[y * t + x] = COLLIDE;
                    }
                }
            }
        }
    }
    ColorImage::new([t, t], pixels)
}

/// The task-space map as an image (row 0 at the top, as the map stores it).
pub fn task_image(map: &cspace_map::TaskMap) -> ColorImage {
    let w = map.width();
    let pixels = map
        .classes()
        .iter()
        .map(|c| match c {
            TaskClass::Free => TASK_FREE,
            TaskClass::Blocked => TASK_BLOCKED,
            TaskClass::Unreachable => TASK_UNREACHABLE,
        })
        .collect();
    ColorImage::new([w, w], pixels)
}

/// Draws the motion from `p` to `q` (the short way round on wrapping joints) projected on
/// joints `[a, b]`, split where it crosses the 0/2π seam.
#[allow(clippy::too_many_arguments)]
fn cspace_segment(
    painter: &egui::Painter,
    space: &JointSpace,
    [a, b]: [usize; 2],
    p: &[f64],
    q: &[f64],
    to_screen: &dyn Fn(&[f64]) -> Pos2,
    color: Color32,
    width: f32,
) {
    let d = space.difference(p, q);
    let (da, db) = (d[a], d[b]);
    // Break into pieces small enough that each stays on one side of a seam.
    let pieces = ((da.abs().max(db.abs())) / 0.2).ceil().max(1.0) as usize;
    let mut prev = p.to_vec();
    let mut prev_s = to_screen(&prev);
    for k in 1..=pieces {
        let cur = space.interpolate(p, q, k as f64 / pieces as f64);
        let cur_s = to_screen(&cur);
        // A jump over more than half the pane means a seam crossing: skip it.
        let jump = (cur_s - prev_s).abs();
        let limit = 0.5 * painter.clip_rect().width();
        if jump.x < limit && jump.y < limit {
            painter.line_segment([prev_s, cur_s], Stroke::new(width, color));
        }
        prev = cur;
        prev_s = cur_s;
    }
    let _ = prev;
}

fn paint_obstacle(
    painter: &egui::Painter,
    view: &View,
    o: &Obstacle,
    fill: Option<Color32>,
    stroke: Stroke,
) {
    match o {
        Obstacle::Circle(c) => {
            let center = view.to_screen(c.center);
            let r = (c.radius * view.scale()) as f32;
            if let Some(f) = fill {
                painter.circle_filled(center, r, f);
            }
            painter.circle_stroke(center, r, stroke);
        }
        Obstacle::Polygon(p) => {
            if let Some(f) = fill {
                for part in p.convex_parts() {
                    let pts = part.iter().map(|v| view.to_screen(*v)).collect();
                    painter.add(Shape::convex_polygon(pts, f, Stroke::new(1.0, f)));
                }
            }
            let mut pts: Vec<Pos2> = p.vertices().iter().map(|v| view.to_screen(*v)).collect();
            if let Some(&first) = pts.first() {
                pts.push(first);
            }
            painter.add(Shape::line(pts, stroke));
        }
    }
}

/// Paints the workspace: frame, obstacles, shape in progress, swept path, arm, tree circles,
/// goal point.
fn paint_workspace(st: &Explorer, painter: &egui::Painter, view: &View) {
    painter.rect_filled(view.rect, 0.0, Color32::WHITE);
    painter.rect_stroke(
        view.rect,
        0.0,
        Stroke::new(1.0, Color32::DARK_GRAY),
        egui::StrokeKind::Inside,
    );
    let arm = &st.scene().arm;
    let base = view.to_screen(arm.base());
    painter.circle_stroke(
        base,
        (arm.reach() * view.scale()) as f32,
        Stroke::new(0.5, Color32::LIGHT_GRAY),
    );
    for (i, o) in st.scene().obstacles.iter().enumerate() {
        let selected = st.selected() == Some(i);
        paint_obstacle(
            painter,
            view,
            o,
            Some(OBSTACLE),
            if selected {
                Stroke::new(2.5, SELECTED)
            } else {
                Stroke::new(1.0, Color32::BLACK)
            },
        );
    }
    // Shape in progress, with the live radius line.
    match st.drawing() {
        Drawing::None => {}
        Drawing::Circle { center } => {
            let c = view.to_screen(*center);
            painter.circle_filled(c, 3.0, DRAWING);
            if let Some(p) = st.pointer() {
                let r = ((p - center).norm() * view.scale()) as f32;
                painter.line_segment([c, view.to_screen(p)], Stroke::new(1.5, DRAWING));
                painter.circle_stroke(c, r, Stroke::new(1.0, DRAWING));
            }
        }
        Drawing::Polygon { vertices } => {
            let mut pts: Vec<Pos2> = vertices.iter().map(|v| view.to_screen(*v)).collect();
            if let Some(first) = pts.first() {
                painter.circle_stroke(*first, 8.0, Stroke::new(1.0, DRAWING));
            }
            if let Some(p) = st.pointer() {
                pts.push(view.to_screen(p));
            }
            painter.add(Shape::line(pts, Stroke::new(1.5, DRAWING)));
        }
    }
    // The swept arm along the plan.
    if let Some(plan) = st.plan()
        && !plan.path.is_empty()
    {
        let ghosts = 16;
        for k in 0..=ghosts {
            if let Some(q) = st.path_at(k as f64 / ghosts as f64)
                && let Ok(joints) = arm.joint_positions(&q)
            {
                let pts = joints.iter().map(|p| view.to_screen(*p)).collect();
                painter.add(Shape::line(
                    pts,
                    Stroke::new(1.0, Color32::from_rgba_unmultiplied(0, 160, 80, 70)),
                ));
            }
        }
    }
    // Tree circles.
    for c in st.tree_circles() {
        painter.circle_stroke(
            view.to_screen(c.center),
            (c.radius * view.scale()) as f32,
            Stroke::new(
                1.0,
                if c.hit {
                    LINK_HIT
                } else {
                    Color32::from_rgb(120, 160, 230)
                },
            ),
        );
    }
    // The arm.
    let hits = st.link_collisions();
    let joints = st.joint_positions();
    let width = ((arm.link_radius() * 2.0 * view.scale()) as f32).max(3.0);
    for (i, w) in joints.windows(2).enumerate() {
        let color = if hits.get(i).copied().unwrap_or(false) {
            LINK_HIT
        } else {
            LINK
        };
        painter.line_segment(
            [view.to_screen(w[0]), view.to_screen(w[1])],
            Stroke::new(width, color),
        );
    }
    for p in &joints {
        painter.circle_filled(view.to_screen(*p), 3.5, Color32::BLACK);
    }
    if let Some(tip) = joints.last() {
        painter.circle_stroke(view.to_screen(*tip), 7.0, Stroke::new(1.5, Color32::BLACK));
    }
    if let Some(GoalSpec::Point(g)) = st.goal() {
        let c = view.to_screen(*g);
        let s = 6.0;
        let stroke = Stroke::new(2.0, PATH);
        painter.line_segment([c + Vec2::new(-s, -s), c + Vec2::new(s, s)], stroke);
        painter.line_segment([c + Vec2::new(-s, s), c + Vec2::new(s, -s)], stroke);
    }
}

fn percent(x: f64) -> String {
    format!("{:.1}%", 100.0 * x)
}

fn fmt_q(q: &[f64]) -> String {
    let parts: Vec<String> = q.iter().map(|x| format!("{x:.2}")).collect();
    format!("({})", parts.join(", "))
}

fn angle_label(x: f64) -> String {
    let turns = x / std::f64::consts::PI;
    if (turns - turns.round()).abs() < 1e-9 {
        match turns.round() as i64 {
            0 => "0".into(),
            1 => "π".into(),
            -1 => "-π".into(),
            k => format!("{k}π"),
        }
    } else {
        format!("{x:.2}")
    }
}
