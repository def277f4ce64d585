//! The side panel: one collapsible section per concern, each of a fixed set of rows (a row
//! that does not apply is shown disabled rather than left out), so nothing below jumps when
//! the selection or a setting changes.

use super::ExplorerApp;
use super::paint::{COLLIDING_C, START_C, fmt_q, percent};
use crate::state::{Connectivity, EndState, Explorer, Tool};
use cspace_arm::{AngleConvention, Elbow, JointKind};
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
            let button = ui.selectable_label(st.editor().tool() == tool, name);
            // Where the button is, for scripted input (the browser test clicks it).
            ui.ctx()
                .data_mut(|d| d.insert_temp(egui::Id::unique(("tool-button", name)), button.rect));
            if button.clicked() {
                st.set_tool(tool);
            }
        }
    });
    ui.horizontal(|ui| {
        if ui
            .add_enabled(st.editor().can_undo(), egui::Button::new("Undo"))
            .clicked()
        {
            st.undo();
        }
        if ui
            .add_enabled(st.editor().can_redo(), egui::Button::new("Redo"))
            .clicked()
        {
            st.redo();
        }
        if ui
            .add_enabled(
                st.editor().selected().is_some(),
                egui::Button::new("Delete"),
            )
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
            .editor()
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
        let kind = space.joints()[i];
        let (lo, hi) = kind.range();
        let mut x = st.configuration()[i];
        // What was typed into the value, read on Enter or when the field loses focus: the
        // state parses it (π forms, wrapping, limits) and says when it refuses.
        let typed: std::cell::RefCell<Option<String>> = std::cell::RefCell::new(None);
        ui.horizontal(|ui| {
            let label = ui.label(format!("θ{}", i + 1));
            // The slider for coarse moves; the drag value for fine ones (drag slowly, Shift
            // for finer, or type), arrow keys nudge the C-space axis joints.
            let s = ui
                .add(
                    // No step: a stepped slider snaps the angle it shows (π/2 became 1.571 on
                    // the first frame).
                    egui::Slider::new(&mut x, lo..=hi).show_value(false),
                )
                .labelled_by(label.id);
            let value = egui::DragValue::new(&mut x)
                .speed(0.002)
                .fixed_decimals(3)
                .suffix(" rad")
                .update_while_editing(false)
                .custom_parser(|text| {
                    *typed.borrow_mut() = Some(text.to_string());
                    cspace_arm::parse_angle(text).ok()
                });
            // A wrapping joint's typed value wraps (modulo 2π), it is not clamped.
            let value = match kind {
                JointKind::Limited { .. } => value.range(lo..=hi),
                JointKind::Wrapping => value,
            };
            let d = ui.add(value).labelled_by(label.id).on_hover_text(
                "drag, or type radians or multiples of π (pi/2, -3pi/4); angles wrap modulo 2π",
            );
            if let Some(text) = typed.borrow_mut().take() {
                st.type_joint(i, &text);
            } else if s.changed() || d.changed() {
                st.set_joint(i, x);
            }
        });
    }
    // The angle convention: a student used to relative angles reads an absolute θ2 as a
    // folded arm, so say which it is.
    let convention = match st.scene().arm.convention() {
        AngleConvention::Relative => {
            "angles relative: θ1 from the x axis, each next θ from the link before"
        }
        AngleConvention::Absolute => "angles absolute: every θ from the x axis",
    };
    ui.add(egui::Label::new(egui::RichText::new(convention).weak()).wrap());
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
        // A short slider keeps the side panel narrow (9 levels need no more).
        ui.spacing_mut().slider_width = 70.0;
        ui.checkbox(&mut show_tree, "tree circles")
            .on_hover_text("level k has 2^(k-1) circles per link; circles that hit are red");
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
    let line = match st.jobs().cspace() {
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
    // One line each, whatever the goal (a point's line is longer): cut with … and shown
    // whole on hover, so the rows below never move.
    let end_line = |ui: &mut egui::Ui, what: &str, q: String, state: Option<&EndState>| {
        let (text, color) = match state {
            Some(s) if s.is_free() => (s.describe(), Some(START_C)),
            Some(s) => (s.describe(), Some(COLLIDING_C)),
            None => ("not set".to_string(), None),
        };
        let mut job = egui::text::LayoutJob::default();
        let font = egui::TextStyle::Body.resolve(ui.style());
        let ink = ui.visuals().text_color();
        job.append(
            &format!("{what} {q} "),
            0.0,
            egui::TextFormat::simple(font.clone(), ink),
        );
        job.append(
            &text,
            0.0,
            egui::TextFormat::simple(font, color.unwrap_or(ui.visuals().weak_text_color())),
        );
        let full = format!("{what} {q} {text}");
        ui.add(egui::Label::new(job).truncate()).on_hover_text(full);
    };
    let start = st.planning().start().map(fmt_q).unwrap_or_default();
    end_line(ui, "start", start, check.start.as_ref());
    let goal = match st.planning().goal() {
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
        if ui
            .button("Start here")
            .on_hover_text("the arm's configuration now becomes the start")
            .clicked()
        {
            st.set_start_here();
        }
        if ui
            .button("Goal here")
            .on_hover_text(
                "the arm's configuration now becomes the goal (Shift-click the workspace for a \
                 goal point)",
            )
            .clicked()
        {
            st.set_goal_here();
        }
    });
    let plan = ui
        .horizontal(|ui| {
            // Plan becomes Cancel while a plan runs (same place, same size).
            let plan = if st.planning().running() {
                let b = ui
                    .add(egui::Button::new("Cancel").min_size(egui::vec2(56.0, 0.0)))
                    .on_hover_text("stop the planner now (its result is dropped)");
                if b.clicked() {
                    st.cancel_plan();
                }
                b
            } else {
                let b = ui
                    .add(egui::Button::new("Plan").min_size(egui::vec2(56.0, 0.0)))
                    .on_hover_text(BACKEND_NOTE);
                if b.clicked() {
                    st.plan_now();
                }
                b
            };
            if ui
                .button("Clear")
                .on_hover_text("forget the plan and free its roadmap (cancels a running plan)")
                .clicked()
            {
                st.clear_plan();
            }
            plan.rect
        })
        .inner;
    ui.checkbox(&mut st.show_roadmap, "show the roadmap")
        .on_hover_text("draw the roadmap in the C-space pane and the export (the path always)");
    egui::CollapsingHeader::new("planner settings")
        .default_open(false)
        .show(ui, |ui| {
            let mut samples = st.planning().settings.samples as f64;
            let typed: std::cell::RefCell<Option<f64>> = std::cell::RefCell::new(None);
            let ps = &mut st.planning_mut().settings;
            egui::ComboBox::new("planner", "planner")
                .selected_text(ps.planner)
                .show_ui(ui, |ui| {
                    for p in Algorithm::NAMES {
                        ui.selectable_value(&mut ps.planner, p, p);
                    }
                });
            ui.horizontal(|ui| {
                let r = ui
                    .add(
                        egui::DragValue::new(&mut samples)
                            .range(Explorer::MIN_SAMPLES as f64..=Explorer::MAX_SAMPLES as f64)
                            .fixed_decimals(0)
                            .speed(1.0)
                            .update_while_editing(false)
                            .custom_parser(|text| {
                                let v = text.trim().replace(['_', ' '], "").parse::<f64>().ok();
                                *typed.borrow_mut() = v;
                                v
                            })
                            .prefix("samples "),
                    )
                    .on_hover_text("roadmap nodes, 10 to 100 000 in the explorer");
                if r.changed() && typed.borrow().is_none() {
                    ps.samples = samples as usize;
                }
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
            if let Some(v) = typed.into_inner() {
                st.set_samples(v);
            }
        });
    plan
}
