//! The three panes (workspace, C-space, task space): their layout, reflowed into rows when the
//! window is small, their pointer input, and their painting.

use super::paint::{
    CONFIGURATION_C, END_EFFECTOR_C, FREE_COLOR, GOAL_C, OUTLINE_C, PATH_C, START_C,
    TASK_BLOCKED_C, TASK_FREE_C, TASK_UNREACHABLE_C, angle_label, cross, cspace_segment,
    end_marker, paint_obstacle, paint_workspace, roadmap_side,
};
use super::{ExplorerApp, View, axis_fraction, fraction_cell};
use crate::state::{DragTarget, Drawing, Tool};
use cspace_prm::Goal;
use egui::{Align2, Color32, FontId, Pos2, Rect, Sense, Stroke, Vec2};

/// The smallest side a pane is given.
pub(crate) const MIN_PANE: f32 = 80.0;
/// The height of a pane's title line.
const TITLE: f32 = 20.0;
/// Gap between panes.
const GAP: f32 = 8.0;
/// The height of the legend line under a pane.
const LEGEND: f32 = 16.0;
/// Panes smaller than this leave out their legend line (the room goes to the pane).
const MIN_LEGEND_PANE: f32 = 200.0;
/// The smallest side the stacked arrangement gives the C-space and task-space panes.
const MIN_STACKED: f32 = 150.0;

/// How the three square panes are arranged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Arrangement {
    /// Rows of this many columns (3: one row; 2: two rows, the second half empty, for small
    /// windows only; 1: one column), each pane `side` wide.
    Grid {
        /// Panes per row.
        columns: usize,
        /// Each pane's side.
        side: f32,
    },
    /// The workspace `big` on the left, the C-space and task space `small` stacked on its
    /// right: a tall window's two rows without an empty quadrant.
    Stacked {
        /// The workspace pane's side.
        big: f32,
        /// The other two panes' side.
        small: f32,
    },
}

impl Arrangement {
    /// The smallest pane's side.
    pub(crate) fn smallest(&self) -> f32 {
        match *self {
            Arrangement::Grid { side, .. } => side,
            Arrangement::Stacked { small, .. } => small,
        }
    }
}

/// How to arrange the three square panes in `avail`, and whether they keep their legend
/// lines (not when that would leave a pane under 200 px). The candidates: a row of three, the
/// workspace large beside the other two stacked (when they stay at least 3/4 of a row's size
/// and 150 px), a column, and (scored down by the quadrant it leaves empty) a two-by-two grid;
/// the one covering the most of `avail` wins.
pub(crate) fn arrange(avail: Vec2) -> (Arrangement, bool) {
    let with_legend = arrange_with(avail, TITLE + LEGEND);
    if with_legend.smallest() >= MIN_LEGEND_PANE {
        (with_legend, true)
    } else {
        (arrange_with(avail, TITLE), false)
    }
}

fn arrange_with(avail: Vec2, title: f32) -> Arrangement {
    let row = ((avail.x - 3.0 * GAP) / 3.0).min(avail.y - (title + GAP));
    let column = (avail.x - GAP).min((avail.y - 3.0 * (title + GAP)) / 3.0);
    let grid = ((avail.x - 2.0 * GAP) / 2.0).min((avail.y - 2.0 * (title + GAP)) / 2.0);
    let small = (avail.y - 2.0 * (title + GAP)) / 2.0;
    let big = (avail.y - (title + GAP)).min(avail.x - small - 2.0 * GAP);
    let area = |s: f32| s.max(0.0).powi(2);
    let candidates = [
        (
            3.0 * area(row),
            Arrangement::Grid {
                columns: 3,
                side: row,
            },
        ),
        (
            if big >= small && small >= (0.75 * row).max(MIN_STACKED) {
                area(big) + 2.0 * area(small)
            } else {
                0.0
            },
            Arrangement::Stacked { big, small },
        ),
        (
            3.0 * area(column),
            Arrangement::Grid {
                columns: 1,
                side: column,
            },
        ),
        (
            0.75 * 3.0 * area(grid),
            Arrangement::Grid {
                columns: 2,
                side: grid,
            },
        ),
    ];
    let mut best = candidates[0];
    for c in candidates.into_iter().skip(1) {
        if c.0 > best.0 {
            best = c;
        }
    }
    match best.1 {
        Arrangement::Grid { columns, side } => Arrangement::Grid {
            columns,
            side: side.max(MIN_PANE),
        },
        Arrangement::Stacked { big, small } => Arrangement::Stacked {
            big: big.max(MIN_PANE),
            small: small.max(MIN_PANE),
        },
    }
}

impl ExplorerApp {
    pub(super) fn panes(&mut self, ui: &mut egui::Ui) {
        let area = ui.max_rect();
        ui.spacing_mut().item_spacing = Vec2::splat(GAP / 2.0);
        let (arrangement, legends) = arrange(ui.available_size());
        self.legends = legends;
        match arrangement {
            Arrangement::Grid { columns, side } => {
                let mut order = [0usize, 1, 2].into_iter().peekable();
                while order.peek().is_some() {
                    ui.horizontal(|ui| {
                        for _ in 0..columns {
                            match order.next() {
                                Some(0) => self.workspace_pane(ui, side),
                                Some(1) => self.cspace_pane(ui, side),
                                Some(_) => self.task_pane(ui, side),
                                None => {}
                            }
                        }
                    });
                }
            }
            Arrangement::Stacked { big, small } => {
                ui.horizontal_top(|ui| {
                    self.workspace_pane(ui, big);
                    ui.vertical(|ui| {
                        self.cspace_pane(ui, small);
                        self.task_pane(ui, small);
                    });
                });
            }
        }
        // A click in the pane area but off the workspace pane still finishes a disc being
        // drawn (its rim where the click was, moved onto the workspace's edge).
        if let Some(view) = self.workspace_view
            && let Some(ws) = self.layout.workspace
            && ui.input(|i| i.pointer.primary_clicked())
            && let Some(pos) = ui.input(|i| i.pointer.interact_pos())
            && area.contains(pos)
            && !ws.contains(pos)
        {
            self.state.click_outside_workspace(view.to_world(pos));
        }
    }

    fn workspace_pane(&mut self, ui: &mut egui::Ui, side: f32) {
        ui.vertical(|ui| {
            ui.set_max_width(side);
            ui.add(egui::Label::new("Workspace").truncate());
            let (response, painter) =
                ui.allocate_painter(Vec2::splat(side), Sense::click_and_drag());
            self.layout.workspace = Some(response.rect);
            let ws = self.state.scene().workspace;
            // Inset so markers at the edges stay whole.
            let view = View::fit(response.rect.shrink(8.0), ws.min, ws.max);
            self.state.set_pick_radius(8.0 / view.scale());
            self.workspace_view = Some(view);

            if let Some(pos) = response.hover_pos() {
                let p = view.to_world(pos);
                self.state.move_pointer(p);
                let cursor = match self.state.editor().tool() {
                    Tool::Circle | Tool::Polygon => egui::CursorIcon::Crosshair,
                    Tool::Select if self.state.editor().dragging().is_some() => {
                        egui::CursorIcon::Grabbing
                    }
                    Tool::Select
                        if (p - self.state.end_effector()).norm()
                            <= self.state.editor().pick_radius
                            || self.state.editor().obstacle_at(p).is_some() =>
                    {
                        egui::CursorIcon::Grab
                    }
                    Tool::Select => egui::CursorIcon::Default,
                };
                ui.ctx().set_cursor_icon(cursor);
            }
            let (modifiers, pressed, released) = ui.input(|i| {
                (
                    i.modifiers,
                    i.pointer.primary_pressed(),
                    i.pointer.primary_released(),
                )
            });
            // The select tool grabs on the press itself, so even a drag of a pixel or two
            // moves what was grabbed (egui would otherwise take it for a click).
            if pressed
                && self.state.editor().tool() == Tool::Select
                && !modifiers.shift
                && let Some(pos) = ui.input(|i| i.pointer.press_origin())
                && response.rect.contains(pos)
            {
                self.pressed_on = self.state.begin_drag(view.to_world(pos));
            }
            if self.pressed_on.is_some()
                && self.state.editor().dragging().is_some()
                && response.is_pointer_button_down_on()
                && let Some(pos) = ui.input(|i| i.pointer.interact_pos())
                && ui.input(|i| i.pointer.delta() != Vec2::ZERO)
            {
                self.state.drag_to(view.to_world(pos));
            }
            if response.clicked()
                && let Some(pos) = response.interact_pointer_pos()
            {
                let p = view.to_world(pos);
                if modifiers.shift {
                    self.state.set_goal_point(p);
                } else if !matches!(self.pressed_on, Some(DragTarget::EndEffector)) {
                    self.state.click_workspace(p);
                }
            }
            // Press at a disc's centre, drag, release at the rim: a disc too.
            if response.drag_started()
                && self.state.editor().tool() == Tool::Circle
                && self.state.editor().drawing() == &Drawing::None
                && let Some(pos) = ui
                    .input(|i| i.pointer.press_origin())
                    .or(response.interact_pointer_pos())
            {
                self.state.click_workspace(view.to_world(pos));
            }
            if response.drag_stopped()
                && self.state.editor().tool() == Tool::Circle
                && let Some(pos) = response.interact_pointer_pos()
            {
                self.state.click_workspace(view.to_world(pos));
            }
            if released {
                self.state.end_drag();
                self.pressed_on = None;
            }

            paint_workspace(&self.state, &painter, &view);
            // Below the pane: where the pointer is, in metres, else the angle convention.
            let line = match response.hover_pos() {
                Some(pos) => {
                    let p = view.to_world(pos);
                    let what = match self.state.editor().obstacle_at(p) {
                        Some(i) => format!(", on obstacle {}", i + 1),
                        None => String::new(),
                    };
                    format!("pointer x = {:.3}, y = {:.3} m{what}", p.x, p.y)
                }
                None => match self.state.scene().arm.convention() {
                    cspace_arm::AngleConvention::Relative => {
                        "angles relative: each θ from the link before".to_string()
                    }
                    cspace_arm::AngleConvention::Absolute => {
                        "angles absolute: every θ from the x axis".to_string()
                    }
                },
            };
            if self.legends {
                ui.add(egui::Label::new(egui::RichText::new(line).size(11.5)).truncate());
            }
        });
    }

    fn cspace_pane(&mut self, ui: &mut egui::Ui, side: f32) {
        let [a, b] = self.state.maps.joints;
        ui.vertical(|ui| {
            ui.set_max_width(side);
            let fixed: Vec<String> = self
                .state
                .configuration()
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != a && *j != b)
                .map(|(j, x)| format!("θ{} = {x:.2}", j + 1))
                .collect();
            // Short enough for any pane: the held joints' values are on hover (and in the
            // side panel's sliders).
            let title = format!(
                "C-space: θ{} across, θ{} up{}{}",
                a + 1,
                b + 1,
                match fixed.len() {
                    0 => String::new(),
                    1 => format!(", slice at {}", fixed[0]),
                    n => format!(", slice: {n} joints held"),
                },
                if self.state.cspace_is_stale() {
                    " (updating…)"
                } else {
                    ""
                }
            );
            let hover = if fixed.is_empty() {
                "the whole C-space torus: dark cells collide".to_string()
            } else {
                format!(
                    "a slice of the C-space: the other joints held at {} (move them with the \
                     sliders); dark cells collide",
                    fixed.join(", ")
                )
            };
            ui.add(egui::Label::new(title).truncate())
                .on_hover_text(hover);
            let (response, painter) =
                ui.allocate_painter(Vec2::splat(side), Sense::click_and_drag());
            self.layout.cspace = Some(response.rect);
            // Room for the tick labels on the left and below, and for markers at the edges.
            let outer = response.rect;
            let rect = Rect::from_min_max(
                Pos2::new(outer.left() + 24.0, outer.top() + 8.0),
                Pos2::new(outer.right() - 10.0, outer.bottom() - 18.0),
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
                egui::StrokeKind::Outside,
            );
            let to_screen = |q: &[f64]| {
                Pos2::new(
                    rect.left() + axis_fraction(ka, q[a]) as f32 * rect.width(),
                    rect.bottom() - axis_fraction(kb, q[b]) as f32 * rect.height(),
                )
            };
            // As the exported figure draws them: the roadmap faint, the path bold, start and
            // goal as filled dots, the configuration black ringed in white (so it shows on
            // collision cells too).
            // The roadmap comes from a texture drawn once per plan (and pane size class), so
            // a roadmap of millions of edges costs one textured rectangle a frame.
            let ppp = ui.ctx().pixels_per_point();
            self.update_roadmap_texture(ui.ctx(), [ka, kb], roadmap_side(rect.width() * ppp));
            if let Some((_, tex)) = &self.roadmap_texture {
                painter.image(
                    tex.id(),
                    rect,
                    Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0)),
                    Color32::WHITE,
                );
            }
            if let Some(plan) = self.state.planning().outcome() {
                for w in plan.path.windows(2) {
                    cspace_segment(
                        &painter,
                        &space,
                        [a, b],
                        &w[0],
                        &w[1],
                        &to_screen,
                        PATH_C,
                        2.5,
                    );
                }
            }
            let path_end = self.state.planning().path().and_then(|p| p.last()).cloned();
            if let Some(s) = self.state.planning().start() {
                end_marker(&painter, to_screen(s), START_C);
            }
            match (self.state.planning().goal(), path_end) {
                (Some(Goal::Config(g)), _) => end_marker(&painter, to_screen(g), GOAL_C),
                // A goal point: the pose the path ends in.
                (Some(Goal::Point { .. }), Some(g)) => end_marker(&painter, to_screen(&g), GOAL_C),
                _ => {}
            }
            let q = self.state.configuration().to_vec();
            painter.circle_stroke(to_screen(&q), 6.0, Stroke::new(2.0, Color32::WHITE));
            painter.circle_filled(to_screen(&q), 5.0, CONFIGURATION_C);
            let font = FontId::proportional(11.0);
            let ink = ui.visuals().text_color();
            // Below the pane: the markers' legend, and the angles under the pointer.
            let hover = response
                .hover_pos()
                .filter(|p| rect.contains(*p))
                .map(|pos| {
                    let fx = ((pos.x - rect.left()) / rect.width()) as f64;
                    let fy = ((rect.bottom() - pos.y) / rect.height()) as f64;
                    let angle = |kind: cspace_arm::JointKind, f: f64| {
                        let (lo, hi) = kind.range();
                        lo + (hi - lo) * f.clamp(0.0, 1.0)
                    };
                    format!(
                        "θ{} = {:.3}, θ{} = {:.3}",
                        a + 1,
                        angle(ka, fx),
                        b + 1,
                        angle(kb, fy)
                    )
                });
            if self.legends {
                self.cspace_legend(ui, hover);
            }
            for (kind, horizontal) in [(ka, true), (kb, false)] {
                let (lo, hi) = kind.range();
                for f in [0.0f32, 0.5, 1.0] {
                    let value = lo + (hi - lo) * f as f64;
                    if horizontal {
                        let x = rect.left() + f * rect.width();
                        painter.text(
                            Pos2::new(x, rect.bottom() + 3.0),
                            Align2::CENTER_TOP,
                            angle_label(value),
                            font.clone(),
                            ink,
                        );
                    } else {
                        let y = rect.bottom() - f * rect.height();
                        painter.text(
                            Pos2::new(rect.left() - 4.0, y),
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
            ui.set_max_width(side);
            let sampled = self.state.jobs().task().is_some_and(|t| t.map.sampled());
            let samples = self.state.maps.task_samples;
            ui.add(
                egui::Label::new(if sampled {
                    "Task space, sampled (speckle = pixels few samples reached)".to_string()
                } else {
                    "Task space".to_string()
                })
                .truncate(),
            )
            .on_hover_text(if sampled {
                format!(
                    "drawn from {samples} random configurations: a pixel is free when a sampled \
                     collision-free pose puts the end effector there; pixels no sample reached \
                     look unreachable, so the picture is speckled where poses are rare"
                )
            } else {
                "free: some collision-free pose puts the end effector there (not necessarily \
                 the arm's pose now); blocked: every pose reaching it collides"
                    .to_string()
            });
            let (response, painter) = ui.allocate_painter(Vec2::splat(side), Sense::hover());
            self.layout.task = Some(response.rect);
            let ws = self.state.scene().workspace;
            let view = View::fit(response.rect.shrink(8.0), ws.min, ws.max);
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
                paint_obstacle(&painter, &view, o, None, Stroke::new(1.0, OUTLINE_C));
            }
            let tip = view.to_screen(self.state.end_effector());
            cross(&painter, tip, 6.0, Stroke::new(2.5, END_EFFECTOR_C));
            if let Some(Goal::Point { target, .. }) = self.state.planning().goal() {
                cross(
                    &painter,
                    view.to_screen(*target),
                    6.0,
                    Stroke::new(2.5, GOAL_C),
                );
            }
            let font = FontId::proportional(11.0);
            let mut y = view.rect.bottom() - 4.0;
            // The task map follows the maps' back end; a tree's margin is named.
            let shown = self.state.shown();
            let by = if shown.is_exact() {
                String::new()
            } else {
                format!(" (by the {})", shown.checker().name())
            };
            let mut rows: Vec<(Option<Color32>, String)> = vec![
                (Some(TASK_UNREACHABLE_C), "out of reach".into()),
                (
                    Some(TASK_BLOCKED_C),
                    format!("blocked: every pose collides{by}"),
                ),
                (
                    Some(TASK_FREE_C),
                    format!("free: some pose is collision-free{by}"),
                ),
            ];
            if let Some(line) = self.state.elbows_here() {
                rows.insert(0, (None, line));
            }
            for (c, name) in rows {
                let r = Rect::from_min_size(
                    Pos2::new(view.rect.left() + 4.0, y - 10.0),
                    Vec2::splat(10.0),
                );
                if let Some(c) = c {
                    painter.rect_filled(r, 0.0, c);
                    painter.rect_stroke(
                        r,
                        0.0,
                        Stroke::new(0.5, Color32::BLACK),
                        egui::StrokeKind::Inside,
                    );
                }
                painter.text(
                    Pos2::new(r.right() + 4.0, r.center().y),
                    Align2::LEFT_CENTER,
                    name,
                    font.clone(),
                    Color32::BLACK,
                );
                y -= 14.0;
            }
            let _ = PATH_C;
            if self.legends {
                legend_line(
                    ui,
                    &[
                        (Some(END_EFFECTOR_C), "✕", " end effector   "),
                        (Some(GOAL_C), "✕", " goal point"),
                    ],
                );
            }
        });
    }

    /// The C-space pane's legend line: what the three markers and the lines are, then the
    /// angles under the pointer when it is over the map.
    fn cspace_legend(&self, ui: &mut egui::Ui, hover: Option<String>) {
        let tail = match &hover {
            Some(h) => format!("   {h}"),
            None => "   red: path, grey: roadmap".to_string(),
        };
        legend_line(
            ui,
            &[
                (Some(START_C), "●", " start  "),
                (Some(GOAL_C), "●", " goal  "),
                (Some(CONFIGURATION_C), "●", " arm now"),
                (None, "", tail.as_str()),
            ],
        );
    }

    /// Keeps the roadmap texture in step with the plan, the axes and the texture's size. The
    /// picture is rasterized off the frame (a million-edge roadmap takes a few hundred
    /// milliseconds): a changed roadmap starts a raster job, and a later frame that finds it
    /// done uploads the picture, so the roadmap appears a moment after the plan while every
    /// frame stays short. Meanwhile a picture of the same plan and axes (only its size
    /// changed) stays shown; one of another plan does not. No roadmap to show: texture and job
    /// are dropped.
    fn update_roadmap_texture(
        &mut self,
        ctx: &egui::Context,
        kinds: [cspace_arm::JointKind; 2],
        side: usize,
    ) {
        let joints = self.state.maps.joints;
        let version = self.state.planning().version();
        let plan = self
            .state
            .planning()
            .outcome()
            .filter(|p| self.state.show_roadmap && p.has_roadmap_nodes());
        let Some(plan) = plan else {
            self.roadmap_texture = None;
            self.roadmap_job = None;
            return;
        };
        let key = (version, joints, side);
        let same_roadmap = |k: &super::RoadmapKey| k.0 == version && k.1 == joints;
        if self
            .roadmap_texture
            .as_ref()
            .is_some_and(|(k, _)| !same_roadmap(k))
        {
            self.roadmap_texture = None;
        }
        if self
            .roadmap_texture
            .as_ref()
            .is_some_and(|(k, _)| *k == key)
        {
            self.roadmap_job = None;
            return;
        }
        // A finished picture of this key goes up now; one of an older key is dropped.
        if let Some((k, job)) = &self.roadmap_job
            && let Some(image) = job.poll()
        {
            let k = *k;
            self.roadmap_job = None;
            if let (Some(image), true) = (image, k == key) {
                self.install_roadmap(ctx, key, image);
                return;
            }
        }
        if self.roadmap_job.as_ref().is_some_and(|(k, _)| *k == key) {
            return;
        }
        // The job shares the plan's nodes and edges (no copy in the frame: copying a million
        // edges into fresh memory took tens of milliseconds); the plan may be cleared or
        // replaced meanwhile, the job keeps what it draws alive until it is done.
        let job = crate::background::roadmap_job(kinds, joints, plan, side);
        self.roadmap_job = Some((key, job));
    }

    fn install_roadmap(
        &mut self,
        ctx: &egui::Context,
        key: super::RoadmapKey,
        image: egui::ColorImage,
    ) {
        // Smooth scaling: the texture is a power of two, the pane in between.
        let options = egui::TextureOptions::LINEAR;
        match &mut self.roadmap_texture {
            Some((k, tex)) => {
                tex.set(image, options);
                *k = key;
            }
            None => {
                let tex = ctx.load_texture("roadmap", image, options);
                self.roadmap_texture = Some((key, tex));
            }
        }
    }
}

/// One line of small text under a pane, cut to its width: `(colour, mark, words)` runs, the
/// mark in its colour.
fn legend_line(ui: &mut egui::Ui, runs: &[(Option<Color32>, &str, &str)]) {
    // A little smaller than the body text, larger than egui's "small" (9 pt, hard to read).
    let font = FontId::proportional(11.5);
    let ink = ui.visuals().text_color();
    let mut job = egui::text::LayoutJob::default();
    for (color, mark, words) in runs {
        if let Some(c) = color {
            job.append(mark, 0.0, egui::TextFormat::simple(font.clone(), *c));
        }
        job.append(words, 0.0, egui::TextFormat::simple(font.clone(), ink));
    }
    ui.add(egui::Label::new(job).truncate());
}
