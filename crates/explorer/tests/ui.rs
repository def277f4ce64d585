//! Drives the real explorer UI with simulated pointer events (egui_kittest, no window).

use cspace_explorer::headless;
use cspace_explorer::state::Explorer;
use cspace_explorer::ui::ExplorerApp;
use egui::{Event, Modifiers, PointerButton, Pos2};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use nalgebra::Point2;

fn harness() -> Harness<'static, ExplorerApp> {
    let app = ExplorerApp::new(Explorer::new(cspace_scene::Scene::seed(), None));
    headless::harness(app)
}

fn press(h: &Harness<'_, ExplorerApp>, pos: Pos2, pressed: bool) {
    h.event(Event::PointerButton {
        pos,
        button: PointerButton::Primary,
        pressed,
        modifiers: Modifiers::NONE,
    });
}

fn click(h: &mut Harness<'_, ExplorerApp>, pos: Pos2) {
    h.hover_at(pos);
    h.step();
    press(h, pos, true);
    h.step();
    press(h, pos, false);
    h.step();
}

fn cells(app: &ExplorerApp) -> Vec<bool> {
    let view = app.state.jobs().cspace().expect("a C-space map");
    let n = view.map.resolution();
    (0..n * n)
        .map(|k| view.map.collides2(k / n, k % n))
        .collect()
}

#[test]
fn drawing_a_circle_with_the_mouse_changes_the_cspace() {
    let mut h = harness();
    h.run_steps(2);
    let before = cells(h.state());
    let obstacles = h.state().state.scene().obstacles.len();

    h.get_by_label("Circle").click();
    h.run_steps(2);
    let view = h
        .state()
        .workspace_view()
        .expect("the workspace pane is laid out");
    let center = view.to_screen(Point2::new(0.5, 0.8));
    let rim = view.to_screen(Point2::new(0.5, 0.86));

    click(&mut h, center);
    // Moving shows the live radius: the state follows the pointer.
    let mid = view.to_screen(Point2::new(0.5, 0.83));
    h.hover_at(mid);
    h.step();
    let pointer = h.state().state.editor().pointer().expect("pointer tracked");
    assert!((pointer - Point2::new(0.5, 0.83)).norm() < 0.01);
    click(&mut h, rim);
    h.run_steps(2);

    let app = h.state();
    assert_eq!(app.state.scene().obstacles.len(), obstacles + 1);
    match app.state.scene().obstacles.last() {
        Some(cspace_collision::Obstacle::Circle(c)) => {
            assert!((c.center - Point2::new(0.5, 0.8)).norm() < 0.01);
            assert!((c.radius - 0.06).abs() < 0.01, "radius {}", c.radius);
        }
        other => panic!("expected a disc, got {other:?}"),
    }
    assert!(!app.state.cspace_is_stale());
    let after = cells(app);
    assert_ne!(before, after, "the C-space must change");
    let added = before
        .iter()
        .zip(&after)
        .filter(|(b, a)| !**b && **a)
        .count();
    assert!(added > 100, "{added} cells became colliding");
}

#[test]
fn dragging_an_obstacle_updates_the_cspace_every_frame_and_clicking_it_moves_the_arm() {
    let mut h = harness();
    h.run_steps(2);
    let view = h.state().workspace_view().expect("laid out");
    // The right-hand disc of the seed scene.
    let from = view.to_screen(Point2::new(0.8486, 0.5216));
    h.hover_at(from);
    h.step();
    press(&h, from, true);
    h.step();
    let mut versions = vec![h.state().state.jobs().cspace_version()];
    for k in 1..=6 {
        let p = from + egui::vec2(0.0, -8.0 * k as f32);
        h.hover_at(p);
        h.step();
        versions.push(h.state().state.jobs().cspace_version());
    }
    press(&h, from + egui::vec2(0.0, -48.0), false);
    h.step();
    let moved = match &h.state().state.scene().obstacles[2] {
        cspace_collision::Obstacle::Circle(c) => c.center,
        other => panic!("{other:?}"),
    };
    // Screen y grows downwards: the disc moved up by 48 px.
    let expected = 0.5216 + 48.0 / view.scale();
    assert!(
        (moved.y - expected).abs() < 1e-4,
        "the disc follows the pointer: {moved:?}, expected y {expected}"
    );
    assert!((moved.x - 0.8486).abs() < 1e-9);
    // A new map in each frame of the drag (after egui recognises the drag).
    let fresh = versions.windows(2).filter(|w| w[1] > w[0]).count();
    assert!(fresh >= 4, "map versions during the drag: {versions:?}");

    // Clicking the C-space pane sets the configuration.
    let rect = h.state().cspace_rect().expect("laid out");
    let target = rect.left_bottom() + egui::vec2(rect.width() * 0.25, -rect.height() * 0.75);
    click(&mut h, target);
    let q = h.state().state.configuration().to_vec();
    assert!((q[0] - std::f64::consts::FRAC_PI_2).abs() < 0.05, "{q:?}");
    assert!((q[1] - 1.5 * std::f64::consts::PI).abs() < 0.05, "{q:?}");
}

fn scene_with(arm: cspace_arm::PlanarArm) -> cspace_scene::Scene {
    let mut scene = cspace_scene::Scene::seed();
    scene.name = "other".into();
    scene.arm = arm;
    scene.query = None;
    scene
}

/// Runs a few frames of scripted input (a drag from the end effector, a click in the C-space
/// pane, a circle drawn) on an arm other than the seed's, waiting for background work.
fn exercise(scene: cspace_scene::Scene) -> Harness<'static, ExplorerApp> {
    let app = ExplorerApp::new(Explorer::new(scene, None));
    let mut h = headless::harness(app);
    h.run_steps(2);
    let view = h.state().workspace_view().expect("laid out");
    let tip = view.to_screen(h.state().state.end_effector());
    h.hover_at(tip);
    h.step();
    press(&h, tip, true);
    h.step();
    for k in 1..=5 {
        h.hover_at(tip + egui::vec2(-6.0 * k as f32, -4.0 * k as f32));
        h.step();
    }
    press(&h, tip + egui::vec2(-30.0, -20.0), false);
    h.step();
    if let Some(rect) = h.state().cspace_rect() {
        click(&mut h, rect.center());
    }
    h.get_by_label("Circle").click();
    h.step();
    click(&mut h, view.to_screen(Point2::new(0.2, 0.2)));
    click(&mut h, view.to_screen(Point2::new(0.25, 0.2)));
    h.state_mut().state.finish_jobs();
    h.run_steps(2);
    h
}

#[test]
fn a_three_link_arm_with_limits_works_through_the_ui() {
    use cspace_arm::{JointLimit, PlanarArm};
    let limit = Some(JointLimit { lo: -2.0, hi: 2.0 });
    let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.2, 0.15, 0.1])
        .and_then(|a| a.with_limits(vec![None, limit, limit]))
        .expect("valid arm");
    let h = exercise(scene_with(arm));
    let app = h.state();
    // The end-effector drag moved the arm by damped least squares.
    assert!(app.state.configuration().iter().any(|&x| x != 0.0));
    assert_eq!(app.state.scene().obstacles.len(), 4);
    let view = app.state.jobs().cspace().expect("a slice");
    assert!(view.map.is_slice());
    assert!(!app.state.cspace_is_stale());
    assert!(app.state.jobs().task().expect("task map").map.sampled());
}

#[test]
fn a_one_link_arm_does_not_break_the_ui() {
    let arm = cspace_arm::PlanarArm::new(Point2::new(0.5, 0.5), vec![0.3]).expect("arm");
    let h = exercise(scene_with(arm));
    let app = h.state();
    assert_eq!(app.state.scene().obstacles.len(), 4);
    assert!(
        app.state.jobs().cspace().is_none(),
        "no 2-D C-space of one joint"
    );
    assert!(!app.state.status().is_empty());
}

#[test]
fn keys_close_polygons_and_undo_and_shift_click_sets_a_goal_point() {
    let mut h = harness();
    h.run_steps(2);
    let obstacles = h.state().state.scene().obstacles.len();
    h.get_by_label("Polygon").click();
    h.step();
    let view = h.state().workspace_view().expect("laid out");
    for (x, y) in [(0.6, 0.1), (0.85, 0.12), (0.75, 0.3)] {
        click(&mut h, view.to_screen(Point2::new(x, y)));
    }
    h.key_press(egui::Key::Enter);
    h.step();
    assert_eq!(h.state().state.scene().obstacles.len(), obstacles + 1);
    assert!(matches!(
        h.state().state.scene().obstacles.last(),
        Some(cspace_collision::Obstacle::Polygon(p)) if p.vertices().len() == 3
    ));
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
    h.step();
    assert_eq!(h.state().state.scene().obstacles.len(), obstacles);
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, egui::Key::Z);
    h.step();
    assert_eq!(h.state().state.scene().obstacles.len(), obstacles + 1);

    // Shift-click: a goal point, not an edit.
    h.get_by_label("Select").click();
    h.step();
    // Where the pane is now (the status line above it may have changed height).
    let view = h.state().workspace_view().expect("laid out");
    let target = view.to_screen(Point2::new(0.3, 0.5));
    h.hover_at(target);
    h.step();
    for pressed in [true, false] {
        h.event_modifiers(
            Event::PointerButton {
                pos: target,
                button: PointerButton::Primary,
                pressed,
                modifiers: Modifiers::SHIFT,
            },
            Modifiers::SHIFT,
        );
        h.step();
    }
    match h.state().state.planning().goal() {
        Some(cspace_prm::Goal::Point { target: p, .. }) => {
            assert!((p - Point2::new(0.3, 0.5)).norm() < 0.01, "{p:?}")
        }
        other => panic!("expected a goal point, got {other:?}"),
    }
    // Selecting the polygon and pressing Delete removes it.
    click(&mut h, view.to_screen(Point2::new(0.73, 0.17)));
    assert_eq!(h.state().state.editor().selected(), Some(obstacles));
    h.key_press(egui::Key::Delete);
    h.step();
    assert_eq!(h.state().state.scene().obstacles.len(), obstacles);
}

#[test]
fn pressing_at_a_centre_and_dragging_to_the_rim_also_draws_a_disc() {
    let mut h = harness();
    h.run_steps(2);
    let obstacles = h.state().state.scene().obstacles.len();
    h.get_by_label("Circle").click();
    h.step();
    let view = h.state().workspace_view().expect("laid out");
    let center = view.to_screen(Point2::new(0.5, 0.2));
    h.hover_at(center);
    h.step();
    press(&h, center, true);
    h.step();
    for k in 1..=5 {
        h.hover_at(center + egui::vec2(6.0 * k as f32, 0.0));
        h.step();
    }
    let rim = center + egui::vec2(30.0, 0.0);
    press(&h, rim, false);
    h.step();
    h.step();
    let app = h.state();
    assert_eq!(app.state.scene().obstacles.len(), obstacles + 1);
    match app.state.scene().obstacles.last() {
        Some(cspace_collision::Obstacle::Circle(c)) => {
            assert!((c.center - Point2::new(0.5, 0.2)).norm() < 1e-4);
            assert!(
                (c.radius - 30.0 / view.scale()).abs() < 1e-4,
                "radius {}",
                c.radius
            );
        }
        other => panic!("expected a disc, got {other:?}"),
    }
}

#[test]
fn the_study_obstacles_button_loads_the_three_discs() {
    let mut scene = cspace_scene::Scene::seed();
    scene.obstacles.clear();
    let app = ExplorerApp::new(Explorer::new(scene, None));
    let mut h = headless::harness(app);
    h.run_steps(2);
    assert!(h.state().state.scene().obstacles.is_empty());
    h.get_by_label("Study obstacles").click();
    h.run_steps(2);
    assert_eq!(
        h.state().state.scene().obstacles,
        cspace_scene::Scene::seed().obstacles
    );
}

fn harness_sized(state: Explorer, size: [f32; 2]) -> Harness<'static, ExplorerApp> {
    headless::builder().with_size(size).build_ui_state(
        |ui, app: &mut ExplorerApp| app.ui(ui),
        ExplorerApp::new(state),
    )
}

#[test]
fn a_700_by_450_window_keeps_every_pane_and_the_export_button_visible() {
    let mut h = harness_sized(
        Explorer::new(cspace_scene::Scene::seed(), None),
        [700.0, 450.0],
    );
    h.run_steps(3);
    let layout = h.state().layout();
    let screen = layout.screen.expect("a screen");
    assert!(
        screen.width() <= 700.5 && screen.height() <= 450.5,
        "{screen:?}"
    );
    let side = layout.side.expect("the side panel is shown");
    for (name, rect) in [
        ("workspace", layout.workspace),
        ("C-space", layout.cspace),
        ("task space", layout.task),
        ("Export button", layout.export_button),
    ] {
        let rect = rect.unwrap_or_else(|| panic!("{name} not laid out"));
        assert!(
            screen.contains_rect(rect),
            "{name} at {rect:?} is cut off by the {screen:?} window"
        );
        assert!(
            !rect.intersects(side.shrink(1.0)),
            "{name} at {rect:?} is under the side panel {side:?}"
        );
    }
    for (name, rect) in [
        ("workspace", layout.workspace),
        ("C-space", layout.cspace),
        ("task space", layout.task),
    ] {
        let rect = rect.expect("laid out");
        assert!(
            rect.width() >= 120.0 && rect.height() >= 120.0,
            "{name} shrank to {rect:?}"
        );
    }
    // Hiding the side panel gives the panes the room.
    let before = layout.workspace.expect("laid out").width();
    h.get_by_label("◀ controls").click();
    h.run_steps(10);
    let layout = h.state().layout();
    assert!(layout.side.is_none());
    assert!(layout.workspace.expect("laid out").width() > before + 20.0);
}

#[test]
fn a_two_pixel_drag_of_the_end_effector_moves_the_arm() {
    let mut h = harness();
    h.run_steps(2);
    let before = h.state().state.end_effector();
    let view = h.state().workspace_view().expect("laid out");
    let tip = view.to_screen(before);
    h.hover_at(tip);
    h.step();
    press(&h, tip, true);
    h.step();
    let to = tip + egui::vec2(2.0, 0.0);
    h.hover_at(to);
    h.step();
    press(&h, to, false);
    h.step();
    let after = h.state().state.end_effector();
    let moved = (after - before).norm() * view.scale();
    assert!(
        (moved - 2.0).abs() < 0.5,
        "the tip follows a 2-px drag: moved {moved} px"
    );
    assert_eq!(
        h.state().state.editor().selected(),
        None,
        "not taken for a click"
    );
}

#[test]
fn open_with_unsaved_changes_asks_and_cancel_keeps_the_edits() {
    let dir = tempfile::tempdir().expect("tempdir");
    let other = dir.path().join("other.toml");
    let mut scene = cspace_scene::Scene::seed();
    scene.obstacles.truncate(1);
    std::fs::write(&other, scene.to_toml()).expect("write");
    let mut h = harness_sized(
        Explorer::new(cspace_scene::Scene::seed(), None),
        [1500.0, 760.0],
    );
    h.run_steps(2);
    h.state_mut().state.delete_obstacle(0);
    h.state_mut().set_file_text(other.display().to_string());
    h.run_steps(1);
    h.get_by_label("Open").click();
    h.run_steps(2);
    // The prompt is up, nothing is opened yet.
    assert!(h.query_by_label("Unsaved changes").is_some());
    assert_eq!(h.state().state.scene().obstacles.len(), 2);
    h.get_by_label("Cancel").click();
    h.run_steps(2);
    assert!(h.query_by_label("Unsaved changes").is_none());
    assert_eq!(h.state().state.scene().obstacles.len(), 2);
    assert!(h.state().state.editor().can_undo(), "the history survives");
    // Again, and discard: the file opens.
    h.get_by_label("Open").click();
    h.run_steps(2);
    h.get_by_label("Discard").click();
    h.run_steps(2);
    assert_eq!(h.state().state.scene().obstacles.len(), 1);
    assert_eq!(h.state().file_text(), other.display().to_string());
}

#[test]
fn the_side_panel_shows_start_and_goal_and_flags_a_colliding_start() {
    let mut h = harness();
    h.run_steps(2);
    assert!(h.query_by_label_contains("start (").is_some());
    assert!(h.query_by_label_contains("goal (").is_some());
    // Put the arm on an obstacle's C-space region and make it the start.
    let collide = {
        let map = &h.state().state.jobs().cspace().expect("map").map;
        let n = map.resolution();
        let (i, j) = (0..n * n)
            .map(|k| (k / n, k % n))
            .find(|&(i, j)| map.collides2(i, j))
            .expect("a colliding cell");
        map.configuration(&[i, j])
    };
    h.state_mut().state.set_configuration(&collide);
    h.get_by_label("Start here").click();
    h.run_steps(2);
    // In the panel beside the start, and on the status line.
    assert_eq!(
        h.query_all_by_label_contains("in collision (hits obstacle")
            .count(),
        2,
        "flagged before planning"
    );
}

#[test]
fn joints_are_numbered_from_one_as_the_study_numbers_them() {
    // Sliders θ1, θ2 and the C-space pane's title, as in the study and the figures.
    let mut h = harness();
    h.run();
    for label in ["θ1", "θ2"] {
        assert!(
            h.query_all_by_label(label).next().is_some(),
            "no label {label}"
        );
    }
    assert!(
        h.query_all_by_label("θ0").next().is_none(),
        "no joint 0 in the UI"
    );
    assert!(
        h.query_by_label_contains("C-space: θ1 across, θ2 up")
            .is_some(),
        "the C-space pane names its axes θ1 and θ2"
    );
}

#[test]
fn selecting_an_obstacle_does_not_move_the_plan_button() {
    let mut h = harness();
    h.run_steps(2);
    let before = h
        .state()
        .layout()
        .plan_button
        .expect("the Plan button is shown");
    let view = h.state().workspace_view().expect("laid out");
    // Select the seed's second disc (its selection row shows a radius slider), then nothing.
    click(&mut h, view.to_screen(Point2::new(0.3439, 0.2629)));
    h.run_steps(2);
    assert!(
        h.state().state.editor().selected().is_some(),
        "a disc is selected"
    );
    let selected = h.state().layout().plan_button.expect("shown");
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    assert_eq!(h.state().state.editor().selected(), None);
    let after = h.state().layout().plan_button.expect("shown");
    assert_eq!(before, selected, "selecting moved the Plan button");
    assert_eq!(before, after);
}

/// Asks the window to close, as the window system's close button does (eframe turns it into
/// this viewport event), and runs the frame.
fn request_close(h: &mut Harness<'_, ExplorerApp>) {
    h.input_mut()
        .viewports
        .entry(egui::ViewportId::ROOT)
        .or_default()
        .events
        .push(egui::ViewportEvent::Close);
    h.step();
}

/// The viewport commands the last frame sent.
fn commands(h: &Harness<'_, ExplorerApp>) -> Vec<egui::ViewportCommand> {
    h.output()
        .viewport_output
        .get(&egui::ViewportId::ROOT)
        .map(|v| v.commands.clone())
        .unwrap_or_default()
}

#[test]
fn closing_the_window_with_unsaved_changes_is_held_until_the_user_answers() {
    use egui::ViewportCommand::{CancelClose, Close};
    let mut h = harness();
    h.run_steps(2);
    // Nothing to lose: the window closes.
    request_close(&mut h);
    assert!(!commands(&h).contains(&CancelClose));
    assert!(h.query_by_label("Unsaved changes").is_none());
    // An edit: the close is cancelled and the prompt asks.
    h.state_mut().state.delete_obstacle(0);
    request_close(&mut h);
    assert!(commands(&h).contains(&CancelClose), "{:?}", commands(&h));
    h.step();
    assert!(
        h.query_by_label_contains("Closing the window discards them")
            .is_some()
    );
    // Cancel: the window stays, the edit too.
    h.get_by_label("Cancel").click();
    h.step();
    assert!(!commands(&h).contains(&Close));
    h.step();
    assert!(h.query_by_label("Unsaved changes").is_none());
    assert_eq!(h.state().state.scene().obstacles.len(), 2);
    // Asked again, Save (to the scene's file) closes after saving.
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("mine.toml");
    h.state_mut().state.file = Some(file.clone());
    request_close(&mut h);
    assert!(commands(&h).contains(&CancelClose));
    h.step();
    h.get_by_label("Save and close").click();
    h.step();
    assert!(commands(&h).contains(&Close), "{:?}", commands(&h));
    let saved = cspace_scene::Scene::load(&file).expect("saved before closing");
    assert_eq!(saved.obstacles.len(), 2);
    // The close that follows goes through.
    request_close(&mut h);
    assert!(!commands(&h).contains(&CancelClose));
}

#[test]
fn discard_in_the_close_prompt_closes_without_saving() {
    use egui::ViewportCommand::{CancelClose, Close};
    let mut h = harness();
    h.run_steps(2);
    h.state_mut().state.delete_obstacle(0);
    request_close(&mut h);
    assert!(commands(&h).contains(&CancelClose));
    h.step();
    // No file yet: saving is not offered, discarding is.
    assert!(
        h.get_by_label("Save and close")
            .accesskit_node()
            .is_disabled(),
        "nowhere to save to"
    );
    h.get_by_label("Discard").click();
    h.step();
    assert!(commands(&h).contains(&Close));
    request_close(&mut h);
    assert!(!commands(&h).contains(&CancelClose));
}

/// File dialogs that answer at once with `answer`, keeping the requests they were given.
struct Scripted {
    answer: cspace_explorer::ui::bars::DialogAnswer,
    requests: std::sync::Arc<std::sync::Mutex<Vec<cspace_explorer::ui::bars::DialogRequest>>>,
}

impl cspace_explorer::ui::bars::Dialogs for Scripted {
    fn show(
        &self,
        request: cspace_explorer::ui::bars::DialogRequest,
    ) -> std::sync::mpsc::Receiver<cspace_explorer::ui::bars::DialogAnswer> {
        self.requests.lock().expect("lock").push(request);
        let (tx, rx) = std::sync::mpsc::channel();
        tx.send(self.answer.clone()).expect("send");
        rx
    }
}

type Requests = std::sync::Arc<std::sync::Mutex<Vec<cspace_explorer::ui::bars::DialogRequest>>>;

fn with_dialog(
    state: Explorer,
    answer: cspace_explorer::ui::bars::DialogAnswer,
) -> (Harness<'static, ExplorerApp>, Requests) {
    let requests = Requests::default();
    let app = ExplorerApp::new(state).with_dialogs(Scripted {
        answer,
        requests: requests.clone(),
    });
    let h = headless::harness(app);
    (h, requests)
}

#[test]
fn browse_opens_the_picked_file_asking_first_about_unsaved_changes() {
    use cspace_explorer::ui::bars::DialogAnswer;
    let dir = tempfile::tempdir().expect("tempdir");
    let mine = dir.path().join("mine.toml");
    let other = dir.path().join("other.toml");
    let mut one = cspace_scene::Scene::seed();
    one.obstacles.truncate(1);
    std::fs::write(&other, one.to_toml()).expect("write");
    let mut state = Explorer::new(cspace_scene::Scene::seed(), None);
    assert!(state.save(&mine));
    let (mut h, requests) = with_dialog(state, DialogAnswer::Picked(other.clone()));
    h.run_steps(2);
    h.get_by_label("Browse…").click();
    h.run_steps(2);
    // The dialog started beside the scene's file, to open one.
    {
        let requests = requests.lock().expect("lock");
        assert_eq!(requests.len(), 1);
        assert!(!requests[0].saving);
        assert_eq!(requests[0].directory.as_deref(), Some(dir.path()));
        assert_eq!(requests[0].file_name.as_deref(), Some("mine.toml"));
    }
    // Nothing unsaved: the picked file is open.
    assert!(!h.state().dialog_open());
    assert_eq!(h.state().state.scene().obstacles.len(), 1);
    assert_eq!(h.state().file_text(), other.display().to_string());
    // With an unsaved edit, the pick waits for the answer; Discard opens it.
    h.state_mut().state.delete_obstacle(0);
    h.get_by_label("Browse…").click();
    // A frame for the click, one for the answer, one for the prompt to appear.
    h.run_steps(3);
    assert!(h.query_by_label("Unsaved changes").is_some());
    assert!(h.state().state.scene().obstacles.is_empty());
    h.get_by_label("Discard").click();
    h.run_steps(2);
    assert_eq!(h.state().state.scene().obstacles.len(), 1);
}

#[test]
fn save_as_saves_where_the_dialog_says_and_a_missing_dialog_is_reported() {
    use cspace_explorer::ui::bars::DialogAnswer;
    let dir = tempfile::tempdir().expect("tempdir");
    let target = dir.path().join("new.toml");
    let (mut h, requests) = with_dialog(
        Explorer::new(cspace_scene::Scene::seed(), None),
        DialogAnswer::Picked(target.clone()),
    );
    h.run_steps(2);
    h.state_mut().state.delete_obstacle(0);
    h.get_by_label("Save as…").click();
    h.run_steps(2);
    assert!(requests.lock().expect("lock")[0].saving);
    let saved = cspace_scene::Scene::load(&target).expect("saved there");
    assert_eq!(saved.obstacles.len(), 2);
    assert_eq!(h.state().state.file.as_deref(), Some(target.as_path()));
    assert_eq!(h.state().file_text(), target.display().to_string());
    assert!(!h.state().state.has_unsaved_changes());

    // No dialog on this desktop: said on the status line, the path field still works.
    let (mut h, _) = with_dialog(
        Explorer::new(cspace_scene::Scene::seed(), None),
        DialogAnswer::Unavailable,
    );
    h.run_steps(2);
    h.get_by_label("Browse…").click();
    h.run_steps(2);
    assert!(
        h.state().state.status().contains("no file dialog"),
        "{}",
        h.state().state.status()
    );
    assert!(!h.state().dialog_open());
    // Cancelled: nothing happens.
    let (mut h, _) = with_dialog(
        Explorer::new(cspace_scene::Scene::seed(), None),
        DialogAnswer::Cancelled,
    );
    h.run_steps(2);
    let before = h.state().state.status().to_string();
    h.get_by_label("Save as…").click();
    h.run_steps(2);
    assert_eq!(h.state().state.status(), before);
    assert!(h.state().state.file.is_none());
}

#[test]
fn the_native_dialog_tells_a_missing_dialog_from_a_cancelled_one() {
    use cspace_explorer::ui::bars::{DialogAnswer, native_answer};
    use std::time::Duration;
    let p = std::path::PathBuf::from("/tmp/x.toml");
    assert_eq!(
        native_answer(Some(p.clone()), Duration::from_millis(5)),
        DialogAnswer::Picked(p)
    );
    assert_eq!(
        native_answer(None, Duration::from_millis(20)),
        DialogAnswer::Unavailable
    );
    assert_eq!(
        native_answer(None, Duration::from_secs(3)),
        DialogAnswer::Cancelled
    );
}

/// Every text the last frame painted, with where it was painted.
fn painted_texts(h: &Harness<'_, ExplorerApp>) -> Vec<(String, egui::Rect)> {
    fn walk(s: &egui::Shape, out: &mut Vec<(String, egui::Rect)>) {
        match s {
            egui::Shape::Vec(v) => v.iter().for_each(|s| walk(s, out)),
            egui::Shape::Text(t) => out.push((
                t.galley.text().to_string(),
                t.galley.rect.translate(t.pos.to_vec2()),
            )),
            _ => {}
        }
    }
    let mut out = Vec::new();
    for c in &h.output().shapes {
        walk(&c.shape, &mut out);
    }
    out
}

/// Every circle the last frame painted.
fn painted_circles(h: &Harness<'_, ExplorerApp>) -> Vec<egui::epaint::CircleShape> {
    fn walk(s: &egui::Shape, out: &mut Vec<egui::epaint::CircleShape>) {
        match s {
            egui::Shape::Vec(v) => v.iter().for_each(|s| walk(s, out)),
            egui::Shape::Circle(c) => out.push(*c),
            _ => {}
        }
    }
    let mut out = Vec::new();
    for c in &h.output().shapes {
        walk(&c.shape, &mut out);
    }
    out
}

#[test]
fn obstacles_are_numbered_on_screen_and_the_configuration_dot_is_ringed_in_white() {
    let mut h = harness();
    h.run_steps(3);
    let view = h.state().workspace_view().expect("laid out");
    let texts = painted_texts(&h);
    for (i, o) in h.state().state.scene().obstacles.iter().enumerate() {
        let at = view.to_screen(cspace_plot::obstacle_label_point(o));
        assert!(
            texts
                .iter()
                .any(|(t, r)| *t == (i + 1).to_string() && r.center().distance(at) < 3.0),
            "no number {} at {at:?}",
            i + 1
        );
    }
    // The configuration in the C-space pane: a dot with a white ring around it, so it shows
    // on collision cells too.
    let rect = h.state().cspace_rect().expect("laid out");
    let q = h.state().state.configuration().to_vec();
    let tau = std::f32::consts::TAU;
    let at = Pos2::new(
        rect.left() + q[0] as f32 / tau * rect.width(),
        rect.bottom() - q[1] as f32 / tau * rect.height(),
    );
    let circles = painted_circles(&h);
    assert!(
        circles
            .iter()
            .any(|c| c.center.distance(at) < 1.0 && c.stroke.color == egui::Color32::WHITE),
        "no white ring at {at:?}"
    );
    assert!(
        circles.iter().any(|c| c.center.distance(at) < 1.0
            && c.fill == cspace_explorer::ui::paint::CONFIGURATION_C)
    );
}

#[test]
fn the_task_legend_says_what_free_means_and_which_elbow_is_free_here() {
    let mut h = harness();
    // Bent (the seed's start has the arm straight, where both elbows are one pose).
    h.state_mut().state.set_configuration(&[1.2, 2.4]);
    h.run_steps(3);
    let texts: Vec<String> = painted_texts(&h).into_iter().map(|(t, _)| t).collect();
    assert!(
        texts
            .iter()
            .any(|t| t == "free: some pose is collision-free"),
        "{texts:?}"
    );
    let here = h.state().state.elbows_here().expect("a 2-link arm");
    assert!(texts.contains(&here), "{here} is not in the legend");
    assert!(
        here.contains("elbow up") && here.contains("elbow down"),
        "{here}"
    );
}

#[test]
fn long_status_messages_wrap_inside_the_window() {
    let mut h = harness_sized(
        Explorer::new(cspace_scene::Scene::seed(), None),
        [700.0, 450.0],
    );
    h.run_steps(2);
    let long = format!("a long message, {}the end", "word ".repeat(60));
    h.state_mut().state.set_status(long.clone());
    h.run_steps(2);
    let node = h.get_by_label(&long);
    let rect = node.rect();
    let screen = h.state().layout().screen.expect("a screen");
    assert!(
        rect.right() <= screen.right() + 0.5,
        "{rect:?} in {screen:?}"
    );
    assert!(rect.height() > 25.0, "on more than one line: {rect:?}");
}

#[test]
fn the_prefilled_scene_file_is_shown_absolute_and_opens() {
    // The integration tests run in the crate's folder: the repository's seed scene, relative.
    let relative = std::path::PathBuf::from("../../scenes/seed.toml");
    assert!(relative.exists());
    let mut h = harness_sized(
        Explorer::new(cspace_scene::Scene::seed(), Some(relative.clone())),
        [1500.0, 760.0],
    );
    h.run_steps(2);
    let text = std::path::PathBuf::from(h.state().file_text());
    assert!(text.is_absolute(), "{}", text.display());
    assert!(text.exists());
    h.get_by_label("Open").click();
    h.run_steps(2);
    let status = h.state().state.status().to_string();
    assert!(status.starts_with("opened /"), "{status}");
    assert!(h.query_by_label("Unsaved changes").is_none());
    assert_eq!(
        h.state().state.scene().obstacles,
        cspace_scene::Scene::load(&relative)
            .expect("loads")
            .obstacles
    );
}

#[test]
fn arrow_keys_move_the_cspace_axis_joints_and_shift_moves_them_finely() {
    let mut h = harness();
    h.run_steps(2);
    let before = h.state().state.configuration().to_vec();
    h.key_press(egui::Key::ArrowRight);
    h.step();
    h.key_press_modifiers(Modifiers::SHIFT, egui::Key::ArrowUp);
    h.step();
    let after = h.state().state.configuration().to_vec();
    assert!(
        (after[0] - before[0] - 0.01).abs() < 1e-9,
        "{before:?} → {after:?}"
    );
    assert!(
        (after[1] - before[1] - 0.001).abs() < 1e-9,
        "{before:?} → {after:?}"
    );
}

#[test]
fn markers_stay_inside_the_panes() {
    // The largest marker, the end effector's ring (7 px), fits between any point of the
    // plotted area and the pane's edge.
    for size in [[1500.0, 760.0], [700.0, 450.0]] {
        let mut h = harness_sized(Explorer::new(cspace_scene::Scene::seed(), None), size);
        h.run_steps(3);
        let layout = h.state().layout();
        let view = h.state().workspace_view().expect("laid out");
        let pane = layout.workspace.expect("laid out");
        assert!(
            pane.shrink(7.0).contains_rect(view.rect),
            "{view:?} in {pane:?}"
        );
        let plot = h.state().cspace_rect().expect("laid out");
        let pane = layout.cspace.expect("laid out");
        assert!(pane.shrink(6.0).contains_rect(plot), "{plot:?} in {pane:?}");
    }
}

#[test]
fn a_failed_plan_shows_no_path_and_no_length() {
    // Two discs under the first link's sweep at θ1 = 0 and π cut the C-space into two bands.
    let mut scene = cspace_scene::Scene::seed();
    scene.query = None;
    scene.arm = cspace_arm::PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25]).expect("arm");
    scene.obstacles = [0.65, 0.35]
        .iter()
        .map(|&x| {
            cspace_collision::Obstacle::Circle(
                cspace_collision::Circle::new(Point2::new(x, 0.5), 0.03).expect("disc"),
            )
        })
        .collect();
    let mut state = Explorer::new(scene, None);
    state.maps.resolution = 128;
    state.refresh();
    state.set_configuration(&[std::f64::consts::FRAC_PI_2, 1.0]);
    state.set_start_here();
    state.set_configuration(&[3.0 * std::f64::consts::FRAC_PI_2, 1.0]);
    state.set_goal_here();
    state.planning_mut().settings.samples = 100;
    state.plan_now();
    state.finish_jobs();
    let mut h = harness_sized(state, [1500.0, 760.0]);
    h.run_steps(2);
    assert!(h.query_by_label("no path").is_some());
    assert!(h.query_by_label_contains("0.000 rad").is_none());
    // Why, on the status line and in the side panel.
    assert_eq!(
        h.query_all_by_label_contains("different free regions")
            .count(),
        2
    );
}

#[test]
fn the_export_button_writes_into_the_absolute_folder_it_shows() {
    let mut h = harness();
    h.run_steps(2);
    assert!(
        std::path::Path::new(h.state().export_text()).is_absolute(),
        "{}",
        h.state().export_text()
    );
    let dir = tempfile::tempdir().expect("tempdir");
    h.state_mut()
        .set_export_text(dir.path().display().to_string());
    // The field grows to show the whole path: the button is where the next frame puts it.
    h.step();
    h.get_by_label("Export PNG").click();
    h.step();
    h.state_mut().state.finish_jobs();
    h.step();
    for name in [
        "workspace.png",
        "cspace.png",
        "taskspace.png",
        "workspace.svg",
        "cspace.svg",
        "taskspace.svg",
    ] {
        assert!(dir.path().join(name).exists(), "{name}");
    }
    assert!(h.state().state.status().starts_with("exported"));
}

#[test]
fn the_joint_drag_value_gives_fine_control() {
    let mut h = harness();
    h.run_steps(2);
    let before = h.state().state.configuration()[0];
    // The drag value beside θ1's slider shows the angle to a thousandth of a radian.
    let shown = format!("{before:.3} rad");
    let rect = h
        .query_all_by_label("θ1")
        .find(|n| n.value().is_some_and(|v| v.contains("rad")))
        .map(|n| n.rect())
        .unwrap_or_else(|| h.get_by_label(&shown).rect());
    // Once dragging, 20 pixels move the joint by 0.04 rad (0.002 rad a pixel), where the
    // slider covers 2π in about 100 px.
    let from = rect.center();
    h.hover_at(from);
    h.step();
    press(&h, from, true);
    h.step();
    let at = |h: &mut Harness<'_, ExplorerApp>, dx: f32| {
        h.hover_at(from + egui::vec2(dx, 0.0));
        h.step();
        h.state().state.configuration()[0]
    };
    for dx in [4.0, 8.0, 12.0, 16.0] {
        at(&mut h, dx);
    }
    let mid = at(&mut h, 20.0);
    for dx in [24.0, 28.0, 32.0, 36.0] {
        at(&mut h, dx);
    }
    let end = at(&mut h, 40.0);
    press(&h, from + egui::vec2(40.0, 0.0), false);
    h.step();
    assert!(mid > before, "the drag moved the joint");
    assert!(
        (end - mid - 0.04).abs() < 1e-6,
        "20 px moved {} rad",
        end - mid
    );
}

#[test]
fn started_without_a_scene_file_the_bar_says_so_and_open_waits_for_a_real_file() {
    // As `cspace explore` without a scene starts: the embedded seed scene, no file. The tests
    // run in the crate's folder, which has no seed.toml: the prefilled Save target is missing.
    let mut h = harness_sized(
        Explorer::new(cspace_scene::Scene::seed(), None),
        [1500.0, 760.0],
    );
    h.run_steps(2);
    let prefilled = std::path::PathBuf::from(h.state().file_text());
    assert!(prefilled.is_absolute(), "{}", prefilled.display());
    assert!(
        !prefilled.exists(),
        "{} should not exist here",
        prefilled.display()
    );
    // The bar says the scene is from no file, and the status line where Save writes it.
    assert!(h.query_by_label("Scene").is_some());
    let status = h.state().state.status().to_string();
    assert!(status.contains("not from a file yet"), "{status}");
    assert!(status.contains("`seed`"), "{status}");
    assert!(
        status.contains(&prefilled.display().to_string()),
        "{status}"
    );
    // Open cannot be pressed on the missing file: nothing is asked, nothing discarded.
    h.state_mut().state.delete_obstacle(0);
    h.run_steps(1);
    assert!(h.get_by_label("Open").accesskit_node().is_disabled());
    h.get_by_label("Open").click();
    h.run_steps(2);
    assert!(h.query_by_label("Unsaved changes").is_none());
    assert_eq!(h.state().state.scene().obstacles.len(), 2);
    assert!(h.state().state.editor().can_undo());
    // A path that names a file enables it; it opens (after the unsaved-changes question).
    let seed = std::path::absolute("../../scenes/seed.toml").expect("absolute");
    h.state_mut().set_file_text(seed.display().to_string());
    h.run_steps(1);
    assert!(!h.get_by_label("Open").accesskit_node().is_disabled());
    h.get_by_label("Open").click();
    h.run_steps(2);
    h.get_by_label("Discard").click();
    h.run_steps(2);
    assert_eq!(h.state().state.scene().obstacles.len(), 3);
    assert_eq!(h.state().state.file.as_deref(), Some(seed.as_path()));
    assert!(h.state().state.scene_source().starts_with("scene file"));
}

/// A scene with a laser scan opens, and the workspace pane paints its points: hundreds of
/// filled dots of the obstacle colour, where the scene without the scan paints none.
#[test]
fn a_scan_scene_opens_and_its_points_are_painted() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let scene = cspace_scene::Scene::load(&dir.join("scan-room.toml")).expect("the scan scene");
    let points = match &scene.obstacles[0] {
        cspace_collision::Obstacle::Points(p) => p.len(),
        other => panic!("a point set, got {other:?}"),
    };
    let dots = |scene: cspace_scene::Scene| {
        let app = ExplorerApp::new(Explorer::new(scene, None));
        let mut h = headless::harness(app);
        h.run();
        h.output()
            .shapes
            .iter()
            .filter(|s| match &s.shape {
                egui::Shape::Circle(c) => c.fill != egui::Color32::TRANSPARENT && c.radius < 8.0,
                _ => false,
            })
            .count()
    };
    let mut empty = scene.clone();
    empty.obstacles.clear();
    empty.clouds.clear();
    let (with, without) = (dots(scene), dots(empty));
    assert!(
        with >= without + points * 9 / 10,
        "{with} dots with the scan's {points} points, {without} without"
    );
}

// ----- issue 25 -----

#[test]
fn plan_becomes_cancel_while_running_and_cancel_stops_it() {
    let mut h = harness();
    h.run_steps(2);
    let plan = h.state().layout().plan_button.expect("the Plan button");
    h.state_mut().state.planning_mut().settings.samples = Explorer::MAX_SAMPLES;
    click(&mut h, plan.center());
    h.step();
    assert!(h.state().state.planning().running());
    let cancel = h.get_by_label("Cancel");
    assert_eq!(cancel.rect(), plan, "Cancel sits where Plan was");
    cancel.click();
    h.step();
    assert!(!h.state().state.planning().running());
    assert_eq!(h.state().state.status(), "planning cancelled");
    h.step();
    assert!(h.query_by_label("Cancel").is_none(), "Plan is back");
    let outcome = h
        .state_mut()
        .state
        .planning_mut()
        .wait_cancelled()
        .expect("the worker stopped");
    assert_eq!(outcome.message, "planning cancelled");
}

#[test]
fn closing_the_window_cancels_a_running_plan_at_once() {
    let mut h = harness();
    h.run_steps(2);
    h.state_mut().state.planning_mut().settings.samples = Explorer::MAX_SAMPLES;
    h.state_mut().state.plan_now();
    assert!(h.state().state.planning().running());
    request_close(&mut h);
    assert!(
        !commands(&h).contains(&egui::ViewportCommand::CancelClose),
        "nothing unsaved: the window closes"
    );
    assert!(
        !h.state().state.planning().running(),
        "and the planner is stopped"
    );
    let outcome = h
        .state_mut()
        .state
        .planning_mut()
        .wait_cancelled()
        .expect("the worker stopped");
    assert_eq!(outcome.message, "planning cancelled");
}

#[test]
fn a_disc_being_drawn_repaints_on_input_only() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("Circle").click();
    h.run_steps(2);
    let view = h.state().workspace_view().expect("laid out");
    click(&mut h, view.to_screen(Point2::new(0.5, 0.8)));
    assert!(matches!(
        h.state().state.editor().drawing(),
        cspace_explorer::state::Drawing::Circle { .. }
    ));
    // With no input the harness settles: no frame asks for the next one.
    assert!(h.try_run().is_ok(), "the half-drawn disc keeps repainting");
    // A pointer move still redraws the live radius.
    h.hover_at(view.to_screen(Point2::new(0.5, 0.85)));
    h.step();
    let p = h.state().state.editor().pointer().expect("pointer");
    assert!((p - Point2::new(0.5, 0.85)).norm() < 0.01);
}

#[test]
fn a_status_message_or_a_goal_point_does_not_move_the_panel_or_the_panes() {
    let mut h = harness();
    h.run_steps(2);
    let layout = h.state().layout();
    let plan = layout.plan_button.expect("Plan");
    let workspace = layout.workspace.expect("workspace");
    for message in [
        "short".to_string(),
        format!("a long message, {}the end", "word ".repeat(80)),
    ] {
        h.state_mut().state.set_status(message);
        h.run_steps(2);
        let layout = h.state().layout();
        assert_eq!(layout.plan_button, Some(plan), "the Plan button moved");
        assert_eq!(layout.workspace, Some(workspace), "the panes moved");
    }
    // A goal point's line is longer than a configuration's: still one line.
    h.state_mut()
        .state
        .set_goal_point(Point2::new(0.123456, 0.654321));
    h.run_steps(2);
    assert_eq!(h.state().layout().plan_button, Some(plan));
}

#[test]
fn a_typed_angle_wraps_and_takes_pi_forms() {
    let mut h = harness();
    h.run_steps(2);
    // Drawing the joint rows does not move the arm (a stepped slider used to snap π/2 to
    // 1.571 on the first frame).
    let start = cspace_scene::Scene::seed().query.expect("a query").start;
    assert_eq!(h.state().state.configuration(), start.as_slice());
    let field = |h: &Harness<'_, ExplorerApp>| {
        h.query_all_by_label("θ1")
            .find(|n| n.value().is_some_and(|v| v.contains("rad")))
            .map(|n| n.rect())
            .expect("θ1's value")
    };
    for (text, want) in [
        ("pi/2", std::f64::consts::FRAC_PI_2),
        ("7", 7.0 - std::f64::consts::TAU),
    ] {
        let rect = field(&h);
        click(&mut h, rect.center());
        h.step();
        // Editing: select everything typed before and replace it.
        h.key_press_modifiers(Modifiers::COMMAND, egui::Key::A);
        h.event(Event::Text(text.to_string()));
        h.step();
        h.key_press(egui::Key::Enter);
        h.run_steps(2);
        let q = h.state().state.configuration()[0];
        assert!((q - want).abs() < 1e-9, "{text}: θ1 = {q}");
    }
    let rect = field(&h);
    click(&mut h, rect.center());
    h.step();
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::A);
    h.event(Event::Text("abc".into()));
    h.step();
    h.key_press(egui::Key::Enter);
    h.run_steps(2);
    assert!(
        h.state().state.status().contains("`abc` is not an angle"),
        "{}",
        h.state().state.status()
    );
}

/// A key event as the window delivers it, with the modifiers held at that moment.
fn key(key: egui::Key, pressed: bool, modifiers: Modifiers) -> Event {
    Event::Key {
        key,
        pressed,
        modifiers,
        repeat: false,
        physical_key: None,
    }
}

/// Runs one frame with all of `events` in it, as a very fast typist's taps arrive (kittest's
/// own `key_press` gives each event a frame of its own).
fn one_frame(h: &mut Harness<'_, ExplorerApp>, events: Vec<Event>) {
    h.input_mut().events.extend(events);
    h.step();
}

#[test]
fn backspace_in_the_workspace_removes_the_last_vertex_and_a_same_frame_tap_counts() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("Polygon").click();
    h.step();
    let view = h.state().workspace_view().expect("laid out");
    for (x, y) in [
        (0.6, 0.1),
        (0.85, 0.12),
        (0.75, 0.3),
        (0.7, 0.35),
        (0.65, 0.33),
    ] {
        click(&mut h, view.to_screen(Point2::new(x, y)));
    }
    // Two taps, each pressed and released, inside one frame: both count.
    let none = Modifiers::NONE;
    one_frame(
        &mut h,
        vec![
            key(egui::Key::Backspace, true, none),
            key(egui::Key::Backspace, false, none),
            key(egui::Key::Backspace, true, none),
            key(egui::Key::Backspace, false, none),
        ],
    );
    match h.state().state.editor().drawing() {
        cspace_explorer::state::Drawing::Polygon { vertices } => assert_eq!(vertices.len(), 3),
        other => panic!("{other:?}"),
    }
    let obstacles = h.state().state.scene().obstacles.len();
    one_frame(
        &mut h,
        vec![
            key(egui::Key::Enter, true, none),
            key(egui::Key::Enter, false, none),
        ],
    );
    assert_eq!(h.state().state.scene().obstacles.len(), obstacles + 1);
}

/// Ctrl+Z tapped so fast that Ctrl is released within the same frame still undoes (the
/// frame's end state has no Ctrl: each press is judged by its own modifiers), twice for two
/// taps; Ctrl+Y likewise redoes. Shift+arrow pressed and released with Shift inside one frame
/// nudges by the fine step.
#[test]
fn fast_shortcut_taps_within_one_frame_are_not_dropped() {
    let mut h = harness();
    h.run_steps(2);
    let obstacles = h.state().state.scene().obstacles.len();
    for k in 0..2 {
        h.state_mut()
            .state
            .add_obstacle(cspace_collision::Obstacle::Circle(
                cspace_collision::Circle {
                    center: Point2::new(0.2 + 0.1 * k as f64, 0.85),
                    radius: 0.03,
                },
            ));
    }
    h.step();
    assert_eq!(h.state().state.scene().obstacles.len(), obstacles + 2);
    let cmd = Modifiers::COMMAND;
    let tap = |k: egui::Key, m: Modifiers| {
        vec![
            Event::ModifiersChanged(m),
            key(k, true, m),
            key(k, false, m),
            Event::ModifiersChanged(Modifiers::NONE),
        ]
    };
    let mut events = tap(egui::Key::Z, cmd);
    events.extend(tap(egui::Key::Z, cmd));
    one_frame(&mut h, events);
    assert_eq!(
        h.state().state.scene().obstacles.len(),
        obstacles,
        "both undone"
    );
    one_frame(&mut h, tap(egui::Key::Y, cmd));
    assert_eq!(
        h.state().state.scene().obstacles.len(),
        obstacles + 1,
        "one redone"
    );

    let before = h.state().state.configuration()[0];
    one_frame(&mut h, tap(egui::Key::ArrowRight, Modifiers::SHIFT));
    let after = h.state().state.configuration()[0];
    assert!(
        ((after - before) - 0.001).abs() < 1e-9,
        "the fine step: {before} -> {after}"
    );
}

#[test]
fn a_click_off_the_workspace_pane_finishes_a_disc() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("Circle").click();
    h.run_steps(2);
    let view = h.state().workspace_view().expect("laid out");
    let obstacles = h.state().state.scene().obstacles.len();
    click(&mut h, view.to_screen(Point2::new(0.5, 0.8)));
    // In the C-space pane, to the right of the workspace.
    let cspace = h.state().layout().cspace.expect("C-space");
    click(&mut h, cspace.center());
    assert_eq!(h.state().state.scene().obstacles.len(), obstacles + 1);
    assert_eq!(
        h.state().state.editor().drawing(),
        &cspace_explorer::state::Drawing::None
    );
}

#[test]
fn a_tall_window_has_no_empty_quadrant() {
    for size in [[1600.0, 1000.0], [1024.0, 640.0]] {
        let mut h = harness_sized(Explorer::new(cspace_scene::Scene::seed(), None), size);
        h.run_steps(3);
        let l = h.state().layout();
        let (w, c, t) = (
            l.workspace.expect("workspace"),
            l.cspace.expect("C-space"),
            l.task.expect("task"),
        );
        // The workspace large on the left, the other two stacked on its right.
        assert!(
            c.left() > w.right() && t.left() > w.right(),
            "{w:?} {c:?} {t:?}"
        );
        assert!(t.top() > c.bottom(), "{c:?} {t:?}");
        assert!(w.height() > 1.5 * c.height(), "{w:?} {c:?}");
        let screen = l.screen.expect("screen");
        for r in [w, c, t] {
            assert!(screen.contains_rect(r), "{r:?} cut off in {size:?}");
        }
    }
}

#[test]
fn the_title_marks_unsaved_changes() {
    let mut h = harness();
    h.run_steps(2);
    assert_eq!(h.state().window_title(), "cspace explorer: seed");
    h.state_mut().state.delete_obstacle(0);
    h.step();
    let title = h.state().window_title();
    assert_eq!(title, "cspace explorer: seed *");
    assert!(
        commands(&h).contains(&egui::ViewportCommand::Title(title)),
        "{:?}",
        commands(&h)
    );
}

#[test]
fn a_seven_link_slice_title_fits_and_a_big_roadmap_is_one_texture() {
    let arm = cspace_arm::PlanarArm::new(Point2::new(0.5, 0.5), vec![0.06; 7]).expect("arm");
    let mut h = exercise(scene_with(arm));
    fn walk(s: &egui::Shape, out: &mut Vec<(String, bool)>) {
        match s {
            egui::Shape::Vec(v) => v.iter().for_each(|s| walk(s, out)),
            egui::Shape::Text(t) => out.push((t.galley.text().to_string(), t.galley.elided)),
            _ => {}
        }
    }
    let mut texts = Vec::new();
    for c in &h.output().shapes {
        walk(&c.shape, &mut texts);
    }
    let title = texts
        .iter()
        .find(|(t, _)| t.starts_with("C-space:"))
        .expect("the C-space title");
    assert!(
        title
            .0
            .starts_with("C-space: θ1 across, θ2 up, slice: 5 joints held")
            && !title.1,
        "{title:?}"
    );
    assert!(!h.state().has_roadmap_texture());
    // A roadmap is drawn into one texture, freed by Clear.
    let st = &mut h.state_mut().state;
    st.set_configuration(&[0.3; 7]);
    st.set_start_here();
    st.set_configuration(&[0.5; 7]);
    st.set_goal_here();
    h.state_mut().state.planning_mut().settings.samples = 100;
    h.state_mut().state.plan_now();
    h.state_mut().state.finish_jobs();
    h.run_steps(2);
    assert!(
        h.state()
            .state
            .planning()
            .outcome()
            .is_some_and(|p| !p.edges.is_empty())
    );
    wait_for_roadmap(&mut h);
    h.get_by_label("Clear").click();
    h.run_steps(2);
    assert!(!h.state().has_roadmap_texture(), "Clear frees the texture");
}

/// `scenes/scan-room.toml` (a lidar scan as the obstacle) opened from its file: its points are
/// one obstacle, every point inside the workspace pane is painted as a dot exactly where it
/// lies, and the C-space map has both colliding and free cells (the points are obstacles).
#[test]
fn a_scan_scene_opens_and_its_points_are_drawn() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/scan-room.toml");
    let scene = cspace_scene::Scene::load(&path).expect("the scan scene loads");
    let cloud = match scene.obstacles.as_slice() {
        [cspace_collision::Obstacle::Points(p)] => p.clone(),
        other => panic!("one point set expected, got {} obstacles", other.len()),
    };
    assert!(cloud.len() > 300, "{} points", cloud.len());
    let mut h = harness_sized(Explorer::new(scene, Some(path)), [1500.0, 760.0]);
    h.run_steps(2);
    h.state_mut().state.finish_jobs();
    h.run_steps(2);
    let view = h.state().workspace_view().expect("laid out");
    let dots = painted_circles(&h);
    let mut shown = 0;
    for &p in cloud.points() {
        let at = view.to_screen(p);
        if !view.rect.contains(at) {
            continue;
        }
        shown += 1;
        assert!(
            dots.iter()
                .any(|c| (c.center - at).length() < 0.01 && c.radius >= 1.5),
            "no dot painted at the point {p} ({at:?})"
        );
    }
    assert!(shown > 300, "{shown} points in the pane");
    // The C-space has colliding and free cells: the points are obstacles.
    let cells = cells(h.state());
    assert!(cells.iter().any(|&c| c) && cells.iter().any(|&c| !c));
}

/// Steps frames until the roadmap's raster job has handed its picture to a frame (a few
/// seconds at most: the job runs on a worker thread).
fn wait_for_roadmap(h: &mut Harness<'_, ExplorerApp>) {
    for _ in 0..2000 {
        if h.state().has_roadmap_texture() && !h.state().roadmap_pending() {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
        h.step();
    }
    panic!("the roadmap's picture never arrived");
}

/// A roadmap of `side`² nodes on a jittered grid of the 2-link torus, each joined to its 4
/// next neighbours: big enough that rasterizing it takes a while.
fn grid_roadmap(side: usize, seed: u64) -> cspace_explorer::plan::PlanOutcome {
    let step = std::f64::consts::TAU / side as f64;
    let jitter = |k: usize| ((k as u64 * 2654435761 + seed) % 1000) as f64 / 1000.0;
    let nodes: Vec<Vec<f64>> = (0..side * side)
        .map(|k| {
            let (i, j) = (k / side, k % side);
            vec![
                (i as f64 + jitter(k)) * step,
                (j as f64 + jitter(k + 7)) * step,
            ]
        })
        .collect();
    let mut edges = Vec::new();
    for i in 0..side {
        for j in 0..side {
            for (di, dj) in [(1, 0), (0, 1), (1, 1), (1, side - 1)] {
                edges.push((i * side + j, ((i + di) % side) * side + (j + dj) % side));
            }
        }
    }
    let path = vec![nodes[0].clone(), nodes[side * side / 2].clone()];
    cspace_explorer::plan::PlanOutcome {
        nodes: nodes.into(),
        edges: edges.into(),
        path,
        length: 1.0,
        ..Default::default()
    }
}

/// The frame that first shows a plan does not rasterize its roadmap (a million edges took
/// 0.33 to 0.47 s inside that frame): it starts a raster job and returns without the picture,
/// which a later frame uploads. A plan replaced while its picture is drawn gets its own
/// picture, not the old one; Clear while a picture is drawn drops the job.
#[test]
fn the_roadmap_is_rasterized_off_the_frame() {
    let mut h = harness();
    h.run_steps(2);
    h.state_mut().state.finish_jobs();
    h.state_mut().state.show_plan(grid_roadmap(200, 1));
    h.step();
    assert!(
        h.state().roadmap_pending(),
        "the frame started the raster job"
    );
    assert!(
        !h.state().has_roadmap_texture(),
        "and returned without the picture"
    );
    wait_for_roadmap(&mut h);
    let first = h.state().state.planning().version();

    // Another plan: its own job, and the old picture is not shown meanwhile.
    h.state_mut().state.show_plan(grid_roadmap(200, 2));
    h.step();
    assert!(h.state().roadmap_pending());
    assert!(!h.state().has_roadmap_texture(), "no stale roadmap shown");
    assert_ne!(h.state().state.planning().version(), first);
    wait_for_roadmap(&mut h);

    // Clear while a picture is being drawn: job and texture go.
    h.state_mut().state.show_plan(grid_roadmap(200, 3));
    h.step();
    assert!(h.state().roadmap_pending());
    h.state_mut().state.clear_plan();
    h.step();
    assert!(!h.state().roadmap_pending(), "Clear drops the raster job");
    assert!(!h.state().has_roadmap_texture());
    // Hiding the roadmap drops it too.
    h.state_mut().state.show_plan(grid_roadmap(50, 4));
    wait_for_roadmap(&mut h);
    h.state_mut().state.show_roadmap = false;
    h.step();
    assert!(!h.state().has_roadmap_texture() && !h.state().roadmap_pending());
}
