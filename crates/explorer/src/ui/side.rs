//! The side panel: one collapsible section per concern, each of a fixed set of rows (a row
//! that does not apply is shown disabled rather than left out), so nothing below jumps when
//! the selection or a setting changes.

use super::ExplorerApp;
use super::paint::{COLLIDING_C, START_C, fmt_q, percent};
use crate::state::{Connectivity, EndState, Explorer, Tool};
use cspace_arm::Elbow;
use cspace_collision::{Backend, CircleTree, Obstacle};
use cspace_prm::{Algorithm, Goal};

impl ExplorerApp {
    pub(super) fn controls(&mut self, ui: &mut egui::Ui) {
        let st = &mut self.state;
        egui::CollapsingHeader::new("Obstacles")
            .default_open(true)
            .show(ui, |ui| tool_section(st, ui));
        egui::CollapsingHeader::new("Arm")
            .default_open(true)
            .show(ui, |ui| arm_section(st, ui));
        egui::CollapsingHeader::new("Plan")
            .default_open(true)
            .show(ui, |ui| {
                let plan = plan_section(st, ui);
                self.layout.plan_button = Some(plan);
            });
        let st = &mut self.state;
        egui::CollapsingHeader::new("Maps")
            .default_open(false)
            .show(ui, |ui| maps_section(st, ui));
    }
}

fn tool_section(st: &mut Explorer, ui: &mut egui::Ui) {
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
        if ui
            .button("Study obstacles")
            .on_hover_text("replace the obstacles by the original study's three default discs")
            .clicked()
        {
            st.load_study_obstacles();
        }
    });
    // The selection row: always one row, whatever is selected.
    ui.horizontal(|ui| {
        match st
            .selected()
            .and_then(|i| Some((i, st.scene().obstacles.get(i)?.clone())))
        {
            Some((i, Obstacle::Circle(c))) => {
                ui.label(format!("disc {}", i + 1));
                let mut r = c.radius;
                let max = st.scene().arm.reach().max(1.0);
                if ui
                    .add(
                        egui::Slider::new(&mut r, 0.001..=max)
                            .text("radius")
                            .fixed_decimals(4),
                    )
                    .changed()
                {
                    st.set_radius(i, r);
                }
            }
            Some((i, Obstacle::Points(p))) => {
                ui.label(format!(
                    "point set {}: {} points of radius {:.4} m (read from its file; not editable)",
                    i + 1,
                    p.len(),
                    p.radius()
                ));
            }
            Some((i, Obstacle::Polygon(_))) => {
                ui.label(format!("polygon {}: size", i + 1));
                if ui.button("-10%").clicked() {
                    st.resize_obstacle(i, 1.0 / 1.1);
                }
                if ui.button("+10%").clicked() {
                    st.resize_obstacle(i, 1.1);
                }
            }
            None => {
                ui.add_enabled(false, egui::Label::new("no obstacle selected"));
            }
        }
    });
}

fn arm_section(st: &mut Explorer, ui: &mut egui::Ui) {
    let space = st.scene().arm.joint_space();
    let dof = st.scene().arm.dof();
    for i in 0..dof {
        let (lo, hi) = space.joints()[i].range();
        let mut x = st.configuration()[i];
        ui.horizontal(|ui| {
            let label = ui.label(format!("θ{}", i + 1));
            // The slider for coarse moves; the drag value for fine ones (drag slowly, Shift
            // for finer, or type), arrow keys nudge the C-space axis joints.
            let s = ui
                .add(
                    egui::Slider::new(&mut x, lo..=hi)
                        .show_value(false)
                        .step_by(0.001),
                )
                .labelled_by(label.id);
            let d = ui
                .add(
                    egui::DragValue::new(&mut x)
                        .range(lo..=hi)
                        .speed(0.002)
                        .fixed_decimals(3)
                        .suffix(" rad"),
                )
                .labelled_by(label.id);
            if s.changed() || d.changed() {
                st.set_joint(i, x);
            }
        });
    }
    ui.horizontal(|ui| {
        ui.add_enabled_ui(dof == 2, |ui| {
            ui.label("drag elbow");
            ui.radio_value(&mut st.elbow, Elbow::Up, "up");
            ui.radio_value(&mut st.elbow, Elbow::Down, "down");
        });
    });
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
    // By the back end the panes show; a tree's margin is named, as it is not the geometry.
    let by = st.shown();
    let by = if by.is_exact() {
        String::new()
    } else {
        format!(" (by the {})", by.checker().name())
    };
    if st.collides() {
        ui.colored_label(COLLIDING_C, format!("in collision{by}"));
    } else {
        ui.colored_label(START_C, format!("collision-free{by}"));
    }
}

fn maps_section(st: &mut Explorer, ui: &mut egui::Ui) {
    let dof = st.scene().arm.dof();
    egui::ComboBox::new("cspace-resolution", "C-space")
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
    st.set_backend(if backend_tree {
        Backend::Tree {
            depth: tree_map_depth,
        }
    } else {
        Backend::Exact
    });
    ui.weak(BACKEND_NOTE);
    let [mut a, mut b] = st.maps.joints;
    ui.add_enabled_ui(dof > 2, |ui| {
        ui.horizontal(|ui| {
            ui.label("slice joints");
            egui::ComboBox::new("slice-a", "")
                .selected_text(format!("θ{}", a + 1))
                .show_ui(ui, |ui| {
                    for j in 0..dof {
                        ui.selectable_value(&mut a, j, format!("θ{}", j + 1));
                    }
                });
            egui::ComboBox::new("slice-b", "")
                .selected_text(format!("θ{}", b + 1))
                .show_ui(ui, |ui| {
                    for j in 0..dof {
                        ui.selectable_value(&mut b, j, format!("θ{}", j + 1));
                    }
                });
        });
    });
    st.set_cspace_joints(a, b);
    egui::ComboBox::new("task-resolution", "task space")
        .selected_text(format!("{}²", st.maps.task_resolution))
        .show_ui(ui, |ui| {
            for n in [64, 128, 256, 512] {
                ui.selectable_value(&mut st.maps.task_resolution, n, format!("{n}²"));
            }
        });
    let line = match st.cspace() {
        Some(v) => format!(
            "{} free, {} in {:.1} ms",
            percent(v.map.free_fraction()),
            v.map.method(),
            v.millis
        ),
        None => "computing…".into(),
    };
    ui.label(line);
}

/// What the maps' back end decides and what it does not, under its choice (and on the Plan
/// button): see [`Explorer::shown`] for why planning stays exact.
pub const BACKEND_NOTE: &str = "The maps, the arm's red links, the task space and exports follow \
    this back end. Planning, and the start and goal flags, always check exactly: certified edges \
    need exact clearances, and a plan is judged by the true geometry.";

/// The plan section; returns the Plan button's rectangle.
fn plan_section(st: &mut Explorer, ui: &mut egui::Ui) -> egui::Rect {
    let check = st.query_check();
    let end_line = |ui: &mut egui::Ui, what: &str, q: String, state: Option<&EndState>| {
        ui.horizontal_wrapped(|ui| {
            ui.label(format!("{what} {q}"));
            match state {
                Some(s) if s.is_free() => {
                    ui.colored_label(START_C, s.describe());
                }
                Some(s) => {
                    ui.colored_label(COLLIDING_C, s.describe());
                }
                None => {
                    ui.weak("not set");
                }
            }
        });
    };
    let start = st.start().map(fmt_q).unwrap_or_default();
    end_line(ui, "start", start, check.start.as_ref());
    let goal = match st.goal() {
        Some(Goal::Config(g)) => fmt_q(g),
        Some(Goal::Point { target: p, .. }) => format!("point ({:.3}, {:.3})", p.x, p.y),
        None => String::new(),
    };
    end_line(ui, "goal", goal, check.goal.as_ref());
    match check.connectivity {
        Connectivity::Separate => {
            ui.add(egui::Label::new(
                egui::RichText::new(
                    "start and goal lie in different free regions of the map: no path",
                )
                .color(COLLIDING_C),
            ));
        }
        Connectivity::Connected => {
            ui.label("the map joins start and goal");
        }
        Connectivity::Unknown => {
            ui.weak("the map cannot tell whether they connect");
        }
    }
    ui.horizontal(|ui| {
        if ui.button("Start here").clicked() {
            st.set_start_here();
        }
        if ui.button("Goal here").clicked() {
            st.set_goal_here();
        }
    })
    .response
    .on_hover_text("Shift-click the workspace: goal point");
    let plan = ui
        .horizontal(|ui| {
            let plan = ui
                .add_enabled(!st.is_planning(), egui::Button::new("Plan"))
                .on_hover_text(BACKEND_NOTE);
            if plan.clicked() {
                st.plan_now();
            }
            if ui.button("Clear").clicked() {
                st.clear_plan();
            }
            plan.rect
        })
        .inner;
    egui::CollapsingHeader::new("planner settings")
        .default_open(false)
        .show(ui, |ui| {
            let ps = st.plan_settings_mut();
            egui::ComboBox::new("planner", "planner")
                .selected_text(ps.planner)
                .show_ui(ui, |ui| {
                    for p in Algorithm::NAMES {
                        ui.selectable_value(&mut ps.planner, p, p);
                    }
                });
            ui.horizontal(|ui| {
                ui.add(
                    egui::DragValue::new(&mut ps.samples)
                        .range(10..=100_000)
                        .prefix("samples "),
                );
                ui.add(egui::DragValue::new(&mut ps.k).range(1..=100).prefix("k "));
                ui.add(egui::DragValue::new(&mut ps.seed).prefix("seed "));
            });
            ui.add(
                egui::DragValue::new(&mut ps.grid_resolution)
                    .range(16..=2048)
                    .prefix("grid "),
            );
            ui.horizontal(|ui| {
                ui.checkbox(&mut ps.certified, "certified edges");
                ui.add_enabled(
                    !ps.certified,
                    egui::DragValue::new(&mut ps.resolution)
                        .range(0.0005..=0.5)
                        .speed(0.001)
                        .prefix("step "),
                );
            });
            ui.checkbox(&mut ps.smooth, "shortcut the path");
        });
    plan
}
