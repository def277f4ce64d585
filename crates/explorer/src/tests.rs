//! Tests of the state layer, without a window.

use crate::state::edit::round_coordinate;
use crate::state::{Connectivity, DragTarget, Drawing, EndState, Explorer, Pending, Tool};
use crate::{ExplorerError, display_from};
use cspace_arm::{Elbow, PlanarArm};
use cspace_collision::Backend;
use cspace_collision::{Circle, CollisionChecker, Exact, Obstacle};
use cspace_prm::Goal;
use cspace_scene::{Scene, Workspace};
use nalgebra::{Point2, Vector2};
use std::f64::consts::{FRAC_PI_2, TAU};

fn seed() -> Explorer {
    Explorer::new(Scene::seed(), None)
}

fn empty_scene(links: Vec<f64>) -> Scene {
    let arm = PlanarArm::new(Point2::new(0.5, 0.5), links).expect("valid arm");
    Scene {
        name: "test".into(),
        origin: "test".into(),
        arm,
        obstacles: Vec::new(),
        occupancy: Vec::new(),
        clouds: Vec::new(),
        self_collision: false,
        workspace: Workspace::default(),
        query: None,
        max_velocity: None,
        max_acceleration: None,
    }
}

/// The map's cells as a plain vector, to compare two maps.
fn cells(app: &Explorer) -> Vec<bool> {
    let view = app.jobs().cspace().expect("a map");
    let n = view.map.resolution();
    (0..n * n)
        .map(|k| view.map.collides2(k / n, k % n))
        .collect()
}

#[test]
fn circle_from_two_clicks_with_live_radius() {
    let mut app = seed();
    let before = app.scene().obstacles.len();
    app.set_tool(Tool::Circle);
    app.click_workspace(Point2::new(0.7, 0.8));
    assert_eq!(
        app.editor().drawing(),
        &Drawing::Circle {
            center: Point2::new(0.7, 0.8)
        }
    );
    // The live radius follows the pointer.
    app.move_pointer(Point2::new(0.75, 0.8));
    assert_eq!(app.editor().pointer(), Some(Point2::new(0.75, 0.8)));
    assert_eq!(
        app.scene().obstacles.len(),
        before,
        "not added before the 2nd click"
    );
    app.click_workspace(Point2::new(0.7, 0.86));
    assert_eq!(app.scene().obstacles.len(), before + 1);
    assert_eq!(app.editor().drawing(), &Drawing::None);
    match app.scene().obstacles.last() {
        Some(Obstacle::Circle(c)) => {
            assert_eq!(c.center, Point2::new(0.7, 0.8));
            assert!((c.radius - 0.06).abs() < 1e-12);
        }
        other => panic!("expected a circle, got {other:?}"),
    }
    assert_eq!(app.editor().selected(), Some(before));
}

#[test]
fn zero_radius_circle_is_refused_and_drawing_continues() {
    let mut app = seed();
    let before = app.scene().obstacles.len();
    app.set_tool(Tool::Circle);
    app.click_workspace(Point2::new(0.7, 0.8));
    app.click_workspace(Point2::new(0.7, 0.8));
    assert_eq!(app.scene().obstacles.len(), before);
    assert!(matches!(app.editor().drawing(), Drawing::Circle { .. }));
    assert!(!app.status().is_empty());
}

#[test]
fn polygon_closes_on_first_vertex_click() {
    let mut app = seed();
    let before = app.scene().obstacles.len();
    app.set_tool(Tool::Polygon);
    let square = [
        Point2::new(0.6, 0.1),
        Point2::new(0.8, 0.1),
        Point2::new(0.8, 0.3),
        Point2::new(0.6, 0.3),
    ];
    for p in square {
        app.click_workspace(p);
    }
    assert_eq!(app.scene().obstacles.len(), before);
    // Near (not exactly on) the first vertex closes it.
    app.click_workspace(Point2::new(0.601, 0.101));
    assert_eq!(app.scene().obstacles.len(), before + 1);
    assert_eq!(app.editor().drawing(), &Drawing::None);
    match app.scene().obstacles.last() {
        Some(Obstacle::Polygon(p)) => {
            assert_eq!(p.vertices().len(), 4);
            assert!(p.contains(Point2::new(0.7, 0.2)));
        }
        other => panic!("expected a polygon, got {other:?}"),
    }
}

#[test]
fn polygon_closes_on_enter_only_with_three_vertices() {
    let mut app = seed();
    let before = app.scene().obstacles.len();
    app.set_tool(Tool::Polygon);
    app.click_workspace(Point2::new(0.6, 0.1));
    app.click_workspace(Point2::new(0.9, 0.1));
    app.press_enter();
    assert_eq!(
        app.scene().obstacles.len(),
        before,
        "two vertices are not a polygon"
    );
    assert!(matches!(app.editor().drawing(), Drawing::Polygon { vertices } if vertices.len() == 2));
    app.click_workspace(Point2::new(0.75, 0.3));
    app.press_enter();
    assert_eq!(app.scene().obstacles.len(), before + 1);
    assert!(
        matches!(app.scene().obstacles.last(), Some(Obstacle::Polygon(p)) if p.vertices().len() == 3)
    );
}

#[test]
fn bow_tie_polygon_is_refused() {
    let mut app = seed();
    let before = app.scene().obstacles.len();
    app.set_tool(Tool::Polygon);
    for p in [(0.6, 0.1), (0.8, 0.3), (0.8, 0.1), (0.6, 0.3)] {
        app.click_workspace(Point2::new(p.0, p.1));
    }
    app.press_enter();
    assert_eq!(app.scene().obstacles.len(), before);
    assert!(app.status().contains("refused"), "{}", app.status());
}

#[test]
fn undo_and_redo_walk_the_history() {
    let mut app = seed();
    let original = app.scene().obstacles.clone();
    assert!(!app.editor().can_undo());
    app.set_tool(Tool::Circle);
    app.click_workspace(Point2::new(0.7, 0.8));
    app.click_workspace(Point2::new(0.7, 0.85));
    let with_circle = app.scene().obstacles.clone();
    app.delete_obstacle(0);
    assert_eq!(app.scene().obstacles.len(), original.len());
    app.undo();
    assert_eq!(app.scene().obstacles, with_circle);
    app.undo();
    assert_eq!(app.scene().obstacles, original);
    assert!(!app.editor().can_undo());
    app.redo();
    assert_eq!(app.scene().obstacles, with_circle);
    // A new edit drops the redo branch.
    app.resize_obstacle(0, 2.0);
    assert!(!app.editor().can_redo());
    app.undo();
    assert_eq!(app.scene().obstacles, with_circle);
}

#[test]
fn dragging_an_obstacle_invalidates_and_recomputes_the_map() {
    let mut app = seed();
    app.refresh();
    assert!(!app.cspace_is_stale());
    let before = cells(&app);
    let generation = app.editor().generation();
    // Press inside the upper-left disc and drag it right, in several moves.
    let Some(Obstacle::Circle(c)) = app.scene().obstacles.first().cloned() else {
        panic!("the seed scene starts with a disc");
    };
    assert_eq!(app.begin_drag(c.center), Some(DragTarget::Obstacle(0)));
    for k in 1..=5 {
        let p = c.center + Vector2::new(0.02 * k as f64, 0.0);
        app.drag_to(p);
    }
    app.end_drag();
    assert!(app.editor().generation() > generation);
    assert!(app.cspace_is_stale());
    match &app.scene().obstacles[0] {
        Obstacle::Circle(moved) => {
            assert!((moved.center - (c.center + Vector2::new(0.1, 0.0))).norm() < 1e-12)
        }
        other => panic!("{other:?}"),
    }
    app.refresh();
    assert!(!app.cspace_is_stale());
    let after = cells(&app);
    assert_ne!(before, after, "the map must change when an obstacle moves");
    // The new map is the moved scene's: spot-check cells against the exact checker.
    let exact = Exact::new(app.scene().world());
    let view = app.jobs().cspace().expect("map");
    for &(i, j) in &[(0, 0), (40, 200), (128, 128), (100, 30), (255, 7)] {
        let q = view.map.configuration(&[i, j]);
        assert_eq!(
            view.map.collides2(i, j),
            exact.collides(&q),
            "cell ({i}, {j})"
        );
    }
    // The whole drag is one undo step.
    app.undo();
    assert_eq!(app.scene().obstacles, Scene::seed().obstacles);
    app.refresh();
    assert_eq!(cells(&app), before);
}

#[test]
fn clicking_cspace_sets_the_configuration() {
    let mut app = seed();
    app.refresh();
    let n = app.maps.resolution;
    app.click_cspace(64, 192);
    let q = app.configuration().to_vec();
    assert!((q[0] - TAU * 64.0 / n as f64).abs() < 1e-12);
    assert!((q[1] - TAU * 192.0 / n as f64).abs() < 1e-12);
    // The collision state shown for the arm agrees with the clicked cell, for free and
    // colliding cells alike.
    let view = app.jobs().cspace().expect("map").clone();
    let mut seen = [false; 2];
    for (i, j) in [
        (0, 0),
        (64, 192),
        (64, 64),
        (128, 128),
        (20, 100),
        (230, 240),
    ] {
        app.click_cspace(i, j);
        let c = view.map.collides2(i, j);
        assert_eq!(app.collides(), c, "cell ({i}, {j})");
        seen[c as usize] = true;
    }
    assert_eq!(seen, [true, true], "test both kinds of cell");
}

#[test]
fn dragging_the_end_effector_runs_ik_with_the_chosen_elbow() {
    let mut app = Explorer::new(empty_scene(vec![0.25, 0.25]), None);
    let target = Point2::new(0.75, 0.65);
    app.drag_end_effector(target, Elbow::Up);
    let up = app.configuration().to_vec();
    assert!((app.end_effector() - target).norm() < 1e-9);
    app.drag_end_effector(target, Elbow::Down);
    let down = app.configuration().to_vec();
    assert!((app.end_effector() - target).norm() < 1e-9);
    assert!(
        (up[1] - down[1]).abs() > 0.1,
        "the two elbows differ: {up:?} {down:?}"
    );
    // Out of reach: the arm stretches towards it.
    app.drag_end_effector(Point2::new(1.5, 0.5), Elbow::Up);
    assert!((app.end_effector() - Point2::new(1.0, 0.5)).norm() < 1e-6);
    // By the pointer: press on the end effector and drag.
    let tip = app.end_effector();
    assert_eq!(app.begin_drag(tip), Some(DragTarget::EndEffector));
    app.drag_to(Point2::new(0.5, 0.9));
    app.end_drag();
    assert!((app.end_effector() - Point2::new(0.5, 0.9)).norm() < 1e-9);
}

#[test]
fn dragging_the_end_effector_of_a_three_link_arm_uses_damped_least_squares() {
    let mut app = Explorer::new(empty_scene(vec![0.2, 0.15, 0.1]), None);
    app.set_configuration(&[0.3, 0.4, 0.5]);
    // Small steps, as a drag makes them.
    let start = app.end_effector();
    let goal = Point2::new(0.5, 0.85);
    for k in 1..=20 {
        let p = start + (goal - start) * (k as f64 / 20.0);
        app.drag_end_effector(p, Elbow::Up);
    }
    assert!((app.end_effector() - goal).norm() < 1e-6);
}

#[test]
fn joint_setters_wrap_and_ignore_bad_input() {
    let mut app = seed();
    app.set_joint(0, -0.5);
    assert!((app.configuration()[0] - (TAU - 0.5)).abs() < 1e-12);
    let q = app.configuration().to_vec();
    app.set_joint(1, f64::NAN);
    app.set_joint(7, 1.0);
    app.set_configuration(&[1.0]);
    assert_eq!(app.configuration(), q.as_slice());
}

#[test]
fn colliding_links_are_reported() {
    let mut app = seed();
    // Both links along +x run into the right-hand disc at (0.85, 0.52): only link 1 reaches it.
    app.set_configuration(&[0.0, 0.0]);
    assert_eq!(app.link_collisions(), vec![false, true]);
    app.set_configuration(&[FRAC_PI_2, FRAC_PI_2]);
    assert_eq!(app.link_collisions(), vec![false, false]);
}

#[test]
fn tree_circles_follow_the_chosen_level() {
    let mut app = seed();
    assert!(app.tree_circles().is_empty());
    app.maps.tree_depth = Some(3);
    let circles = app.tree_circles();
    assert_eq!(circles.len(), 2 * 4, "4 circles per link at level 3");
    assert!(circles.iter().all(|c| c.level == 3));
    app.set_configuration(&[0.0, 0.0]);
    assert!(app.tree_circles().iter().any(|c| c.hit));
}

#[test]
fn big_maps_run_in_the_background_and_arrive() {
    let mut app = Explorer::new(empty_scene(vec![0.2, 0.15, 0.1]), None);
    app.add_obstacle(Obstacle::Circle(
        Circle::new(Point2::new(0.5, 0.85), 0.05).expect("disc"),
    ));
    app.maps.resolution = 512;
    app.maps.backend = Backend::Exact;
    app.refresh();
    // A 512² slice of a 3-link arm per cell is over the frame budget.
    assert!(app.busy(), "expected a background job");
    app.finish_jobs();
    assert!(!app.busy());
    assert!(!app.cspace_is_stale());
    let view = app.jobs().cspace().expect("map");
    assert_eq!(view.map.resolution(), 512);
    assert!(view.map.is_slice());
    assert!(view.map.free_fraction() < 1.0 && view.map.free_fraction() > 0.5);
    // Moving the third joint changes the slice: stale again.
    app.set_joint(2, 1.0);
    assert!(app.cspace_is_stale());
    let task = app.jobs().task().expect("task map");
    assert!(task.map.sampled());
}

#[test]
fn planning_finds_a_path_and_playback_follows_it() {
    let mut app = seed();
    app.planning_mut().settings.samples = 300;
    let start = app
        .planning()
        .start()
        .expect("the seed scene has a query")
        .to_vec();
    let Some(Goal::Config(goal)) = app.planning().goal().cloned() else {
        panic!("the seed scene has a configuration goal");
    };
    app.plan_now();
    assert!(app.busy());
    app.finish_jobs();
    let plan = app.planning().outcome().expect("a plan").clone();
    assert!(plan.path.len() >= 2, "{}", plan.message);
    assert_eq!(plan.nodes.len(), 300);
    assert!(!plan.edges.is_empty());
    let space = app.scene().arm.joint_space();
    assert!(space.distance(&plan.path[0], &start) < 1e-9);
    assert!(space.distance(plan.path.last().expect("end"), &goal) < 1e-9);
    // Playback: half way is between, the end is the goal, and every step is collision-free.
    let exact = Exact::new(app.scene().world());
    app.planning_mut().toggle_play();
    assert!(app.planning().playback().playing);
    let mut steps = 0;
    while app.planning().playback().playing && steps < 1000 {
        app.advance(0.05);
        assert!(!exact.collides(app.configuration()));
        steps += 1;
    }
    assert!(steps > 10);
    assert!(space.distance(app.configuration(), &goal) < 1e-9);
    app.set_time(0.0);
    assert!(space.distance(app.configuration(), &start) < 1e-9);
    // Editing the scene marks the plan stale.
    app.resize_obstacle(0, 1.1);
    assert!(app.plan_is_stale());
}

#[test]
fn rrt_connect_and_the_grid_planner_plan_through_the_request() {
    for planner in ["rrt-connect", "grid"] {
        let mut app = seed();
        app.planning_mut().settings.planner = planner;
        app.planning_mut().settings.seed = 4;
        let start = app
            .planning()
            .start()
            .expect("the seed scene has a query")
            .to_vec();
        let Some(Goal::Config(goal)) = app.planning().goal().cloned() else {
            panic!("the seed scene has a configuration goal");
        };
        app.plan_now();
        assert!(app.status().contains(planner), "{}", app.status());
        app.finish_jobs();
        let plan = app.planning().outcome().expect("a plan").clone();
        assert!(plan.path.len() >= 2, "{planner}: {}", plan.message);
        assert!(plan.message.starts_with(planner), "{}", plan.message);
        let space = app.scene().arm.joint_space();
        assert!(space.distance(&plan.path[0], &start) < 1e-9, "{planner}");
        assert!(space.distance(plan.path.last().expect("end"), &goal) < 1e-9);
        let exact = Exact::new(app.scene().world());
        assert!(plan.path.iter().all(|q| !exact.collides(q)), "{planner}");
        // The library's own answer to the same request: the explorer adds nothing to it.
        let request = app.planning().settings.request();
        let direct =
            cspace_prm::plan(&exact, &start, &Goal::Config(goal.clone()), &request).expect("plan");
        assert_eq!(plan.path, direct.path.configs, "{planner}");
        // RRT-Connect's trees are drawn as edges; the grid planner has none.
        assert_eq!(plan.edges.is_empty(), planner == "grid", "{planner}");
        assert!(plan.roadmap.is_none());
    }
    // The grid planner needs a configuration goal: it says so.
    let mut app = seed();
    app.planning_mut().settings.planner = "grid";
    app.set_goal_point(Point2::new(0.3, 0.5));
    app.plan_now();
    app.finish_jobs();
    let plan = app.planning().outcome().expect("an outcome");
    assert!(plan.path.is_empty());
    assert!(
        plan.message.contains("goal configuration"),
        "{}",
        plan.message
    );
}

#[test]
fn goal_point_plans_to_an_end_effector_position() {
    let mut app = seed();
    app.planning_mut().settings.samples = 300;
    app.set_configuration(&[FRAC_PI_2, FRAC_PI_2]);
    app.set_start_here();
    let target = Point2::new(0.3, 0.5);
    app.set_goal_point(target);
    app.plan_now();
    app.finish_jobs();
    let plan = app.planning().outcome().expect("plan");
    let last = plan.path.last().expect("a path");
    let tip = app.scene().arm.end_effector(last).expect("fk");
    assert!((tip - target).norm() < 1e-6, "{}", plan.message);
}

#[test]
fn planning_without_a_goal_says_so() {
    let mut app = Explorer::new(empty_scene(vec![0.25, 0.25]), None);
    app.plan_now();
    assert!(!app.busy());
    assert!(app.status().contains("goal"));
}

#[test]
fn save_and_open_round_trip() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("edited.toml");
    let mut app = seed();
    app.set_tool(Tool::Circle);
    app.click_workspace(Point2::new(0.7, 0.8));
    app.click_workspace(Point2::new(0.7, 0.85));
    app.save(&path);
    assert!(app.status().starts_with("saved"), "{}", app.status());
    let saved = app.scene().obstacles.clone();
    let mut other = seed();
    other.open(&path);
    assert_eq!(other.scene().obstacles, saved);
    assert_eq!(other.file.as_deref(), Some(path.as_path()));
    other.open(&dir.path().join("missing.toml"));
    assert!(other.status().starts_with("could not open"));
    assert_eq!(
        other.scene().obstacles,
        saved,
        "a failed open keeps the scene"
    );
}

#[test]
fn export_writes_three_pngs_of_the_right_size() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut app = seed();
    app.refresh();
    let files = app.snapshot().write_pngs(dir.path()).expect("export");
    assert_eq!(files.len(), 3);
    for f in files {
        let img = image::open(&f).expect("decodes");
        assert_eq!(img.width(), crate::export::EXPORT_SIZE);
    }
}

#[test]
fn no_display_is_a_typed_error() {
    assert!(matches!(
        display_from(None, None),
        Err(ExplorerError::NoDisplay { .. })
    ));
    assert!(display_from(None, Some(std::ffi::OsStr::new("wayland-0"))).is_ok());
    let msg = display_from(None, None)
        .expect_err("no display")
        .to_string();
    assert!(msg.contains("display"), "{msg}");
}

#[test]
fn dragging_the_rim_of_a_selected_disc_resizes_it_in_one_undo_step() {
    let mut app = seed();
    app.set_pick_radius(0.01);
    let Some(Obstacle::Circle(c)) = app.scene().obstacles.get(2).cloned() else {
        panic!("disc");
    };
    // Not selected yet: a press on the rim moves the disc.
    let rim = c.center + Vector2::new(c.radius, 0.0);
    assert_eq!(app.begin_drag(rim), Some(DragTarget::Obstacle(2)));
    app.end_drag();
    assert_eq!(app.editor().selected(), Some(2));
    // Selected: the rim resizes.
    assert_eq!(app.begin_drag(rim), Some(DragTarget::Rim(2)));
    for k in 1..=4 {
        let p = rim + Vector2::new(0.01 * k as f64, 0.0);
        app.drag_to(p);
    }
    app.end_drag();
    match &app.scene().obstacles[2] {
        Obstacle::Circle(r) => {
            assert!((r.radius - (c.radius + 0.04)).abs() < 1e-12);
            assert_eq!(r.center, c.center);
        }
        other => panic!("{other:?}"),
    }
    app.undo();
    assert_eq!(app.scene().obstacles, Scene::seed().obstacles);
}

#[test]
fn dragging_a_polygon_vertex_reshapes_it_and_refuses_a_bow_tie() {
    let mut app = seed();
    app.set_tool(Tool::Polygon);
    let square = [(0.6, 0.1), (0.8, 0.1), (0.8, 0.3), (0.6, 0.3)];
    for (x, y) in square {
        app.click_workspace(Point2::new(x, y));
    }
    app.press_enter();
    app.set_tool(Tool::Select);
    let i = app.scene().obstacles.len() - 1;
    assert_eq!(app.editor().selected(), Some(i));
    let corner = Point2::new(0.8, 0.3);
    assert_eq!(app.begin_drag(corner), Some(DragTarget::Vertex(i, 2)));
    app.drag_to(Point2::new(0.9, 0.4));
    // Across the opposite edge would make a bow tie: refused, the shape stays.
    app.drag_to(Point2::new(0.5, 0.2));
    app.end_drag();
    let Some(Obstacle::Polygon(p)) = app.scene().obstacles.get(i) else {
        panic!("polygon");
    };
    assert_eq!(p.vertices()[2], Point2::new(0.9, 0.4));
    assert!(p.contains(Point2::new(0.85, 0.3)));
    app.undo();
    let Some(Obstacle::Polygon(p)) = app.scene().obstacles.get(i) else {
        panic!("polygon");
    };
    assert_eq!(p.vertices()[2], corner);
}

#[test]
fn radius_slider_edits_coalesce_into_one_undo_step() {
    let mut app = seed();
    for r in [0.11, 0.12, 0.13] {
        app.set_radius(0, r);
    }
    app.undo();
    assert_eq!(app.scene().obstacles, Scene::seed().obstacles);
}

#[test]
fn cspace_texture_matches_the_map_cell_for_cell() {
    let mut app = seed();
    app.refresh();
    let map = &app.jobs().cspace().expect("map").map;
    let n = map.resolution();
    let img = crate::ui::cspace_image(map);
    assert_eq!(img.size, [n, n]);
    let mut mismatches = 0;
    for i in 0..n {
        for j in 0..n {
            let px = img.pixels[(n - 1 - j) * n + i];
            if (px != crate::ui::paint::FREE_COLOR) != map.collides2(i, j) {
                mismatches += 1;
            }
        }
    }
    assert_eq!(mismatches, 0);
    assert!(map.colliding_count() > 0);
}

#[test]
fn export_on_a_worker_reports_the_files() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut app = seed();
    app.refresh();
    app.export_now(dir.path());
    app.finish_jobs();
    assert!(app.status().starts_with("exported"), "{}", app.status());
    for name in ["workspace.png", "cspace.png", "taskspace.png"] {
        let img = image::open(dir.path().join(name)).expect("decodes");
        assert_eq!(img.height(), crate::export::EXPORT_SIZE);
    }
    // And the same figures as SVG, for print.
    for name in ["workspace.svg", "cspace.svg", "taskspace.svg"] {
        let svg = std::fs::read_to_string(dir.path().join(name)).expect("written");
        assert!(
            svg.contains("<svg") && svg.trim_end().ends_with("</svg>"),
            "{name}"
        );
        assert!(app.status().contains(name), "{}", app.status());
    }
}

/// A palette colour as an SVG document writes it, lower-case: `#e6007e`.
fn svg_hex(c: [u8; 3]) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

#[test]
fn the_svg_export_draws_what_the_png_does() {
    use cspace_plot::palette;
    let mut app = seed();
    app.refresh();
    app.planning_mut().settings.samples = 200;
    app.set_configuration(&[FRAC_PI_2, FRAC_PI_2]);
    app.set_start_here();
    app.set_goal_point(Point2::new(0.3, 0.5));
    app.plan_now();
    app.finish_jobs();
    assert!(app.planning().path().is_some(), "{}", app.status());
    app.maps.tree_depth = Some(3);
    let dir = tempfile::tempdir().expect("tempdir");
    let files = app.snapshot().write_svgs(dir.path()).expect("svgs");
    assert_eq!(files.len(), 3);
    let read = |name: &str| {
        std::fs::read_to_string(dir.path().join(name))
            .expect("written")
            .to_lowercase()
    };
    let ws = read("workspace.svg");
    for c in [
        palette::PATH,
        palette::GOAL,
        palette::START,
        palette::TREE_CIRCLE,
        palette::OBSTACLE,
        palette::END_EFFECTOR,
    ] {
        let c = svg_hex(palette::rgb(c));
        assert!(ws.contains(&c), "workspace.svg lacks {c}");
    }
    assert!(ws.contains("width=\"800\""), "{}", &ws[..200.min(ws.len())]);
    let cs = read("cspace.svg");
    for c in [palette::PATH, palette::COLLISION, palette::ROADMAP] {
        let c = svg_hex(palette::rgb(c));
        assert!(cs.contains(&c), "cspace.svg lacks {c}");
    }
    assert!(read("taskspace.svg").contains(&svg_hex(palette::rgb(palette::GOAL))));
}

#[test]
fn jobs_report_progress_while_running() {
    use crate::background::Job;
    let (go_tx, go_rx) = std::sync::mpsc::channel::<()>();
    let (half_tx, half_rx) = std::sync::mpsc::channel::<()>();
    let job = Job::spawn(move |bar| {
        bar.set_length(4);
        bar.inc(2);
        let _ = half_tx.send(());
        let _ = go_rx.recv();
        bar.inc(2);
        42
    });
    half_rx.recv().expect("worker reached half way");
    assert!((job.fraction() - 0.5).abs() < 1e-6);
    assert!(job.poll().is_none(), "not finished yet");
    go_tx.send(()).expect("worker waiting");
    assert_eq!(job.wait(), Some(42));
}

#[test]
fn the_study_obstacles_load_as_one_undo_step() {
    // `cspace explore --empty`: the seed scene without obstacles, the arm straight up.
    let mut scene = cspace_scene::Scene::seed();
    scene.obstacles.clear();
    let mut app = Explorer::new(scene, None);
    assert!(app.scene().obstacles.is_empty());
    assert_eq!(app.configuration(), &[FRAC_PI_2, FRAC_PI_2]);
    app.load_study_obstacles();
    assert_eq!(app.scene().obstacles, cspace_scene::Scene::seed().obstacles);
    app.undo();
    assert!(app.scene().obstacles.is_empty());
}

/// A 2-link arm at (0.5, 0.5) with two small discs under its first link's sweep at θ0 = 0 and
/// θ0 = π: the C-space torus is cut into two bands, θ0 ∈ (0, π) and θ0 ∈ (π, 2π).
fn two_bands() -> Explorer {
    let mut scene = empty_scene(vec![0.25, 0.25]);
    for x in [0.65, 0.35] {
        let disc = Circle::new(Point2::new(x, 0.5), 0.03).expect("disc");
        scene.obstacles.push(Obstacle::Circle(disc));
    }
    let mut app = Explorer::new(scene, None);
    app.maps.resolution = 128;
    app.refresh();
    app
}

#[test]
fn a_start_in_collision_is_flagged_as_soon_as_it_is_set_and_planning_refuses() {
    let mut app = two_bands();
    // θ0 = 0 puts the first link through disc 1 (index 0).
    app.set_configuration(&[0.0, 0.0]);
    app.set_start_here();
    let check = app.query_check();
    match &check.start {
        Some(EndState::Colliding(hits)) => {
            assert!(
                hits.contains(&cspace_collision::Hit::Obstacle(0)),
                "{hits:?}"
            )
        }
        other => panic!("the start must be flagged: {other:?}"),
    }
    assert!(
        app.status().contains("start is in collision") && app.status().contains("obstacle 1"),
        "flagged before planning, numbered as drawn: {}",
        app.status()
    );
    app.set_configuration(&[FRAC_PI_2, 0.0]);
    app.set_goal_here();
    app.plan_now();
    assert!(
        !app.planning().running(),
        "no planning from a colliding start"
    );
    assert!(app.status().contains("start"), "{}", app.status());
    // Angles are rounded where they are shown.
    assert!(!app.status().contains("1.5707963"), "{}", app.status());
    // A free start clears the flag.
    app.set_configuration(&[FRAC_PI_2 + 0.2, 0.0]);
    app.set_start_here();
    assert_eq!(app.query_check().start, Some(EndState::Free));
}

#[test]
fn an_unreachable_goal_is_reported_from_the_map_before_and_after_planning() {
    let mut app = two_bands();
    app.set_configuration(&[FRAC_PI_2, 0.0]);
    app.set_start_here();
    // The same band: the map joins them.
    app.set_configuration(&[FRAC_PI_2 + 0.8, 1.0]);
    app.set_goal_here();
    assert_eq!(app.query_check().connectivity, Connectivity::Connected);
    assert!(app.query_problem().is_none());
    // The other band: no path at any number of samples.
    app.set_configuration(&[3.0 * FRAC_PI_2, 0.0]);
    app.set_goal_here();
    let check = app.query_check();
    assert_eq!(check.start, Some(EndState::Free));
    assert_eq!(check.goal, Some(EndState::Free));
    assert_eq!(check.connectivity, Connectivity::Separate);
    assert!(
        app.status().contains("different free regions"),
        "said when the goal is set: {}",
        app.status()
    );
    // Planning still runs (the map is a sampling), fails, and says why without advising more
    // samples.
    app.planning_mut().settings.samples = 200;
    app.plan_now();
    app.finish_jobs();
    let plan = app.planning().outcome().expect("an outcome");
    assert!(plan.path.is_empty());
    assert!(
        app.status().contains("different free regions") && !app.status().contains("more samples"),
        "{}",
        app.status()
    );
}

#[test]
fn opening_with_unsaved_changes_asks_first() {
    let dir = tempfile::tempdir().expect("tempdir");
    let other = dir.path().join("other.toml");
    std::fs::write(&other, Scene::seed().to_toml()).expect("write");
    let mut app = Explorer::new(empty_scene(vec![0.25, 0.25]), None);
    assert!(!app.has_unsaved_changes());
    app.add_obstacle(Obstacle::Circle(
        Circle::new(Point2::new(0.8, 0.8), 0.05).expect("disc"),
    ));
    assert!(app.has_unsaved_changes());
    // Open asks instead of discarding.
    assert!(!app.open(&other));
    assert_eq!(app.pending(), Some(&Pending::Open(other.clone())));
    assert_eq!(app.scene().obstacles.len(), 1, "nothing discarded yet");
    assert!(app.editor().can_undo());
    app.cancel_pending();
    assert_eq!(app.pending(), None);
    assert_eq!(app.scene().obstacles.len(), 1);
    // Save and continue: saved first, then opened.
    let mine = dir.path().join("mine.toml");
    app.file = Some(mine.clone());
    assert!(!app.open(&other));
    assert_eq!(app.save_and_continue(), Some(Pending::Open(other.clone())));
    let saved = Scene::load(&mine).expect("saved before opening");
    assert_eq!(saved.obstacles.len(), 1);
    assert_eq!(app.scene().obstacles, Scene::seed().obstacles);
    assert!(!app.has_unsaved_changes() && !app.editor().can_undo());
    // Discard: the edits go.
    app.delete_obstacle(0);
    assert!(!app.open(&mine));
    assert_eq!(
        app.discard_and_continue(),
        Some(Pending::Open(mine.clone()))
    );
    assert_eq!(app.scene().obstacles.len(), 1);
    // Without changes, Open opens at once.
    assert!(app.open(&other));
    assert_eq!(app.scene().obstacles.len(), 3);
}

#[test]
fn paths_are_shown_absolute_and_new_obstacles_are_rounded() {
    let mut app = seed();
    app.set_tool(Tool::Circle);
    app.click_workspace(Point2::new(0.712_345_678, 0.8));
    app.click_workspace(Point2::new(0.712_345_678, 0.856_789_012));
    match app.scene().obstacles.last() {
        Some(Obstacle::Circle(c)) => {
            assert_eq!(c.center.x, 0.7123);
            assert_eq!(c.radius, 0.0568);
        }
        other => panic!("{other:?}"),
    }
    let toml = app.scene_toml();
    assert!(
        toml.contains("0.7123") && !toml.contains("0.712345"),
        "{toml}"
    );
    let dir = tempfile::tempdir().expect("tempdir");
    let cwd = std::env::current_dir().expect("cwd");
    let relative = pathdiff_like(dir.path(), &cwd).join("rel.toml");
    assert!(relative.is_relative());
    assert!(app.save(&relative));
    let file = app.file.clone().expect("a file");
    assert!(file.is_absolute(), "{}", file.display());
    assert!(app.status().contains(&file.display().to_string()));
    assert!(!app.has_unsaved_changes());
}

/// `target` (absolute) written relative to `base` (absolute) by climbing to the root.
fn pathdiff_like(target: &std::path::Path, base: &std::path::Path) -> std::path::PathBuf {
    let mut p = std::path::PathBuf::new();
    for _ in base.components().skip(1) {
        p.push("..");
    }
    p.join(target.strip_prefix("/").unwrap_or(target))
}

#[test]
fn arrow_keys_nudge_joints_finely() {
    let mut app = seed();
    app.set_configuration(&[1.0, 2.0]);
    app.nudge_joint(0, 3.0, false);
    app.nudge_joint(1, -2.0, true);
    assert!((app.configuration()[0] - 1.03).abs() < 1e-12);
    assert!((app.configuration()[1] - 1.998).abs() < 1e-12);
}

/// Pixels of exactly `color` in the PNG at `path`.
fn count_color(path: &std::path::Path, color: [u8; 3]) -> usize {
    let img = image::open(path).expect("decodes").to_rgb8();
    img.pixels().filter(|p| p.0 == color).count()
}

#[test]
fn the_export_shows_the_plan_in_the_screen_colours() {
    let path_rgb = cspace_plot::palette::rgb(cspace_plot::palette::PATH);
    let start_rgb = cspace_plot::palette::rgb(cspace_plot::palette::START);
    let mut app = seed();
    app.refresh();
    let before = tempfile::tempdir().expect("tempdir");
    app.snapshot().write_pngs(before.path()).expect("export");
    let cspace_before = count_color(&before.path().join("cspace.png"), path_rgb);
    let workspace_before = count_color(&before.path().join("workspace.png"), path_rgb);

    app.planning_mut().settings.samples = 200;
    app.plan_now();
    app.finish_jobs();
    assert!(app.planning().path().is_some(), "{}", app.status());
    let after = tempfile::tempdir().expect("tempdir");
    app.export_now(after.path());
    app.finish_jobs();
    assert!(app.status().starts_with("exported"), "{}", app.status());
    let cspace = after.path().join("cspace.png");
    let img = image::open(&cspace).expect("decodes");
    assert_eq!(img.width(), crate::export::EXPORT_SIZE);
    // The path is drawn in the C-space (the screen's path colour), with its start marker.
    let cspace_after = count_color(&cspace, path_rgb);
    assert!(
        cspace_after > cspace_before + 1000,
        "path pixels in cspace.png: {cspace_before} without a plan, {cspace_after} with one"
    );
    assert!(count_color(&cspace, start_rgb) > 50);
    // The workspace gets the end-effector trace.
    let workspace_after = count_color(&after.path().join("workspace.png"), path_rgb);
    assert!(
        workspace_after > workspace_before + 500,
        "trace pixels in workspace.png: {workspace_before} → {workspace_after}"
    );
    // Screen and figure share the palette.
    assert_eq!(
        crate::ui::paint::PATH_C,
        egui::Color32::from_rgb(path_rgb[0], path_rgb[1], path_rgb[2])
    );
}

#[test]
fn exported_pngs_have_the_screens_colours() {
    // Every colour the C-space and task-space textures use appears in the exported figure of
    // the same pane: the screen and the figures share one palette.
    let dir = tempfile::tempdir().expect("tempdir");
    let mut app = seed();
    app.refresh();
    let files = app.snapshot().write_pngs(dir.path()).expect("exports");
    assert_eq!(files.len(), 3);
    let colours = |name: &str| -> std::collections::HashSet<[u8; 3]> {
        let img = image::open(dir.path().join(name))
            .expect("decodes")
            .to_rgb8();
        img.pixels().map(|p| p.0).collect()
    };
    let screen = |img: egui::ColorImage| -> std::collections::HashSet<[u8; 3]> {
        img.pixels.iter().map(|c| [c.r(), c.g(), c.b()]).collect()
    };
    let cspace = screen(crate::ui::cspace_image(
        &app.jobs().cspace().expect("map").map,
    ));
    assert!(cspace.len() >= 2, "free and colliding cells: {cspace:?}");
    let exported = colours("cspace.png");
    for c in &cspace {
        assert!(
            exported.contains(c),
            "C-space colour {c:?} is not in cspace.png"
        );
    }
    let task = screen(crate::ui::task_image(
        &app.jobs().task().expect("task map").map,
    ));
    assert!(task.len() >= 2, "{task:?}");
    let exported = colours("taskspace.png");
    for c in &task {
        assert!(
            exported.contains(c),
            "task colour {c:?} is not in taskspace.png"
        );
    }
}

#[test]
fn closing_with_unsaved_changes_waits_for_an_answer() {
    let mut app = seed();
    assert!(app.request(Pending::Quit), "nothing to lose: close at once");
    app.drag_obstacle(0, Vector2::new(0.01, 0.0));
    assert!(!app.request(Pending::Quit));
    assert_eq!(app.pending(), Some(&Pending::Quit));
    app.cancel_pending();
    assert!(!app.request(Pending::Quit));
    assert_eq!(app.discard_and_continue(), Some(Pending::Quit));
    assert_eq!(app.pending(), None);
}

#[test]
fn a_dragged_obstacle_is_rounded_when_released() {
    let mut app = seed();
    let Obstacle::Circle(c) = app.scene().obstacles[2].clone() else {
        panic!("the seed's third obstacle is a disc");
    };
    app.begin_drag(c.center);
    app.drag_to(c.center + Vector2::new(0.012_345_67, -0.000_123_4));
    let mid = match &app.scene().obstacles[2] {
        Obstacle::Circle(d) => d.center,
        other => panic!("{other:?}"),
    };
    assert!(
        (mid.x - (c.center.x + 0.012_345_67)).abs() < 1e-12,
        "exact while dragging"
    );
    app.end_drag();
    match &app.scene().obstacles[2] {
        Obstacle::Circle(d) => {
            assert_eq!(d.center.x, round_coordinate(c.center.x + 0.012_345_67));
            assert_eq!(d.center.y, round_coordinate(c.center.y - 0.000_123_4));
        }
        other => panic!("{other:?}"),
    }
    assert!(app.editor().can_undo());
}

/// Whether a pixel within `radius` of `(x, y)` shows `color` over white at least `frac` opaque
/// (how a thin anti-aliased stroke is found).
fn near_tint(
    img: &image::RgbImage,
    (x, y): (i32, i32),
    radius: i32,
    color: [u8; 3],
    frac: f64,
) -> bool {
    let tinted = |px: [u8; 3]| {
        (0..3).all(|k| {
            let span = 255.0 - color[k] as f64;
            (px[k] as f64 - color[k] as f64).abs() <= (1.0 - frac) * span + 2.0
        })
    };
    (-radius..=radius).any(|dx| {
        (-radius..=radius).any(|dy| {
            let (px, py) = (x + dx, y + dy);
            px >= 0
                && py >= 0
                && (px as u32) < img.width()
                && (py as u32) < img.height()
                && tinted(img.get_pixel(px as u32, py as u32).0)
        })
    })
}

#[test]
fn the_export_with_a_plan_has_the_goal_point_the_tree_circles_and_the_arm_where_the_geometry_puts_them()
 {
    use cspace_plot::palette::{self, rgb};
    let mut app = seed();
    app.refresh();
    app.planning_mut().settings.samples = 300;
    app.set_configuration(&[FRAC_PI_2, FRAC_PI_2]);
    app.set_start_here();
    let goal = Point2::new(0.3, 0.5);
    app.set_goal_point(goal);
    app.plan_now();
    app.finish_jobs();
    assert!(app.planning().path().is_some(), "{}", app.status());
    // Part way along, the tree circles shown at level 3.
    app.set_time(0.4);
    app.maps.tree_depth = Some(3);
    let snapshot = app.snapshot();
    let dir = tempfile::tempdir().expect("tempdir");
    snapshot.write_pngs(dir.path()).expect("export");
    let img = image::open(dir.path().join("workspace.png"))
        .expect("decodes")
        .to_rgb8();
    let size = crate::export::EXPORT_SIZE;
    assert_eq!(img.dimensions(), (size, size));
    let path = snapshot.path().expect("the path");
    let frame = snapshot
        .workspace_figure(Some(&path))
        .expect("figure")
        .frame(size, size)
        .expect("frame");
    let px = |p: Point2<f64>| frame.to_pixel(p);
    let at = |(x, y): (i32, i32)| img.get_pixel(x as u32, y as u32).0;
    // The goal point's X: along its arms, beyond the goal-end dot of the trace under it.
    let (gx, gy) = px(goal);
    for (dx, dy) in [(7, 7), (-7, 7), (7, -7), (-7, -7)] {
        assert!(
            near_tint(&img, (gx + dx, gy + dy), 1, rgb(palette::GOAL), 0.8),
            "no goal X at ({dx}, {dy}) from {:?}",
            (gx, gy)
        );
    }
    // The arm where the playback has it (not at the goal): its end-effector dot.
    let q = app.configuration().to_vec();
    let tip = app.scene().arm.end_effector(&q).expect("tip");
    assert!((tip - goal).norm() > 0.05, "the arm is part way");
    assert_eq!(at(px(tip)), rgb(palette::END_EFFECTOR));
    // The tree circles: a ring beside each link at each circle not hitting anything (the
    // screen's circles, `tree_circles`), in the tree-circle colour.
    let circles = app.tree_circles();
    assert!(!circles.is_empty());
    let poses: Vec<_> = app.scene().arm.link_poses(&q).collect();
    let per_link = circles.len() / poses.len();
    let mut rings = 0;
    for (k, c) in circles.iter().enumerate().filter(|(_, c)| !c.hit) {
        let l = &poses[k / per_link];
        let d = (l.end - l.start).normalize();
        for side in [1.0, -1.0] {
            let rim = c.center + Vector2::new(-d.y, d.x) * (side * c.radius);
            if near_tint(&img, px(rim), 1, rgb(palette::TREE_CIRCLE), 0.5) {
                rings += 1;
            }
        }
    }
    let free = circles.iter().filter(|c| !c.hit).count();
    assert!(
        rings + 2 >= 2 * free,
        "{rings} of {} ring points found",
        2 * free
    );
    // Without the circles shown, those points are not ringed.
    app.maps.tree_depth = None;
    let bare = app.snapshot();
    let dir2 = tempfile::tempdir().expect("tempdir");
    bare.write_pngs(dir2.path()).expect("export");
    let img2 = image::open(dir2.path().join("workspace.png"))
        .expect("decodes")
        .to_rgb8();
    let frame2 = bare
        .workspace_figure(Some(&path))
        .expect("figure")
        .frame(size, size)
        .expect("frame");
    let ringed = circles
        .iter()
        .enumerate()
        .filter(|(_, c)| !c.hit)
        .filter(|(k, c)| {
            let l = &poses[k / per_link];
            let d = (l.end - l.start).normalize();
            let rim = c.center + Vector2::new(-d.y, d.x) * c.radius;
            near_tint(
                &img2,
                frame2.to_pixel(rim),
                1,
                rgb(palette::TREE_CIRCLE),
                0.5,
            )
        })
        .count();
    assert_eq!(ringed, 0);
    // The task space marks the goal point as well.
    let task = image::open(dir.path().join("taskspace.png"))
        .expect("decodes")
        .to_rgb8();
    let tframe = snapshot
        .task_figure()
        .expect("figure")
        .expect("a task map")
        .frame(size, size)
        .expect("frame");
    let (tx, ty) = tframe.to_pixel(goal);
    assert!(near_tint(
        &task,
        (tx + 5, ty + 5),
        1,
        rgb(palette::GOAL),
        0.8
    ));
}

#[test]
fn the_export_without_a_path_marks_start_goal_and_a_failed_roadmap_in_the_cspace() {
    use cspace_plot::palette::{self, rgb};
    let mut app = two_bands();
    // Off the plot's borders (θ2 = 0 lies on one).
    app.set_configuration(&[FRAC_PI_2, 1.0]);
    app.set_start_here();
    let goal = vec![3.0 * FRAC_PI_2, 1.0];
    app.set_configuration(&goal);
    app.set_goal_here();
    app.planning_mut().settings.samples = 100;
    app.plan_now();
    app.finish_jobs();
    let plan = app.planning().outcome().expect("an outcome");
    assert!(plan.path.is_empty(), "the bands do not connect");
    app.set_configuration(&[2.0, 3.0]);
    let snapshot = app.snapshot();
    let dir = tempfile::tempdir().expect("tempdir");
    snapshot.write_pngs(dir.path()).expect("export");
    let img = image::open(dir.path().join("cspace.png"))
        .expect("decodes")
        .to_rgb8();
    let size = crate::export::EXPORT_SIZE;
    let frame = snapshot
        .cspace_figure(None)
        .expect("figure")
        .expect("a map")
        .frame(size, size)
        .expect("frame");
    let at = |q: &[f64]| {
        let (x, y) = frame.to_pixel(Point2::new(q[0], q[1]));
        img.get_pixel(x as u32, y as u32).0
    };
    assert_eq!(
        at(app.planning().start().expect("start")),
        rgb(palette::START)
    );
    assert_eq!(at(&goal), rgb(palette::GOAL));
    assert_eq!(at(&[2.0, 3.0]), rgb(palette::CONFIGURATION));
    // The roadmap's nodes, faint, where they are.
    let plan = app.planning().outcome().expect("an outcome");
    let shown = plan
        .nodes
        .iter()
        .filter(|n| {
            let (x, y) = frame.to_pixel(Point2::new(n[0], n[1]));
            near_tint(&img, (x, y), 0, rgb(palette::ROADMAP), 0.4)
        })
        .count();
    assert!(
        shown * 2 > plan.nodes.len(),
        "{shown} of {} nodes",
        plan.nodes.len()
    );
}

#[test]
fn the_task_legend_line_says_which_elbow_reaches_the_end_effector_without_collision() {
    let mut scene = empty_scene(vec![0.25, 0.25]);
    // θ = (0, π/2): elbow at (0.75, 0.5), tip at (0.75, 0.75); the other pose to that tip has
    // its elbow at (0.5, 0.75). A small disc on the first elbow only.
    let disc = Circle::new(Point2::new(0.75, 0.5), 0.02).expect("disc");
    scene.obstacles.push(Obstacle::Circle(disc));
    let mut app = Explorer::new(scene, None);
    app.set_configuration(&[0.0, FRAC_PI_2]);
    let line = app.elbows_here().expect("a 2-link arm");
    let poses = app
        .scene()
        .arm
        .inverse_kinematics(app.end_effector())
        .expect("reachable");
    let name = |e: Elbow| if e == Elbow::Up { "up" } else { "down" };
    for p in &poses {
        let joints = app.scene().arm.joint_positions(&p.angles).expect("fk");
        let on_disc = (joints[1] - Point2::new(0.75, 0.5)).norm() < 1e-6;
        let expected = format!(
            "elbow {} {}",
            name(p.elbow),
            if on_disc { "collides" } else { "free" }
        );
        assert!(line.contains(&expected), "{line} lacks {expected}");
    }
    assert!(
        app.collides(),
        "the arm itself is red while the point is free"
    );
    // Longer arms: no line (the poses are not two).
    let three = Explorer::new(empty_scene(vec![0.2, 0.2, 0.1]), None);
    assert_eq!(three.elbows_here(), None);
}

#[test]
fn the_timeline_is_in_seconds() {
    let mut app = seed();
    app.planning_mut().settings.samples = 200;
    app.plan_now();
    app.finish_jobs();
    assert!(app.planning().path().is_some(), "{}", app.status());
    // The trajectory's seconds.
    let d = app.planning().trajectory().expect("timed").duration();
    app.set_time(0.5);
    assert_eq!(app.playback_seconds(), (0.5 * d, d));
    app.planning_mut().toggle_play();
    app.advance(0.25 * d);
    let (now, total) = app.playback_seconds();
    assert!(
        (now - 0.75 * d).abs() < 1e-9 && total == d,
        "{now} of {total} s"
    );
    // A path without a trajectory plays over the chosen seconds.
    let mut untimed = app.planning().outcome().cloned().expect("a plan");
    untimed.trajectory = None;
    app.show_plan(untimed);
    app.set_time(0.5);
    assert_eq!(app.playback_seconds(), (2.0, 4.0));
    app.planning_mut().settings.playback_seconds = 8.0;
    assert_eq!(app.playback_seconds(), (4.0, 8.0));
    app.planning_mut().toggle_play();
    app.advance(1.0);
    let (now, total) = app.playback_seconds();
    assert!(
        (now - 5.0).abs() < 1e-9 && total == 8.0,
        "{now} of {total} s"
    );
}

#[test]
fn the_swept_path_is_the_exported_figures_ghosts_and_trace() {
    let mut app = seed();
    assert!(app.swept().is_none(), "no path, nothing swept");
    app.planning_mut().settings.samples = 200;
    app.plan_now();
    app.finish_jobs();
    let path = app.planning().path().expect("a path").to_vec();
    let swept = app.swept().expect("swept");
    assert_eq!(swept.ghosts.len(), crate::export::GHOSTS);
    let space = app.scene().arm.joint_space();
    assert!(space.distance(&swept.ghosts[0].q, &path[0]) < 1e-9);
    assert!(space.distance(&swept.ghosts[15].q, path.last().expect("end")) < 1e-9);
    // The same ghosts and trace as the exported figure's.
    let world = app.scene().world();
    let ws = app.scene().workspace;
    let rect = cspace_plot::WorkspaceRect::new(ws.min, ws.max).expect("rect");
    let p = cspace_prm::Path::new(&space, path.clone());
    let figure = cspace_plot::WorkspacePathFigure::new(&world, rect, &p)
        .expect("figure")
        .with_ghosts(crate::export::GHOSTS);
    let qs: Vec<Vec<f64>> = swept.ghosts.iter().map(|g| g.q.clone()).collect();
    assert_eq!(qs, figure.ghost_configurations());
    assert_eq!(swept.trace, figure.trace());
    // A certified path: no ghost link is red.
    assert!(swept.ghosts.iter().all(|g| g.colliding.iter().all(|c| !c)));
}

#[test]
fn a_relative_export_folder_is_resolved_and_reported_absolute() {
    let dir = tempfile::tempdir().expect("tempdir");
    let cwd = std::env::current_dir().expect("cwd");
    let relative = pathdiff_like(dir.path(), &cwd).join("out");
    assert!(relative.is_relative());
    let mut app = seed();
    app.refresh();
    app.export_now(&relative);
    let absolute = crate::state::files::absolute(&relative);
    assert!(
        app.status().contains(&absolute.display().to_string()),
        "{}",
        app.status()
    );
    app.finish_jobs();
    assert!(dir.path().join("out").join("workspace.png").exists());
    assert!(app.status().starts_with("exported"), "{}", app.status());
}

/// The study's arm straight along +x with a small disc 0.1 m above the middle of link 2: free by
/// the exact back end, in contact by the tree at depth 1 (link 2's root circle, 0.125 m about
/// its middle, reaches the disc).
fn margin_scene() -> Scene {
    let mut scene = empty_scene(vec![0.25, 0.25]);
    scene.obstacles.push(Obstacle::Circle(
        Circle::new(Point2::new(0.875, 0.6), 0.02).expect("disc"),
    ));
    scene.query = Some(cspace_scene::Query {
        start: vec![0.0, 0.0],
        goal: Goal::Config(vec![FRAC_PI_2, 0.0]),
    });
    scene
}

#[test]
fn the_arm_task_map_and_export_follow_the_chosen_back_end_and_planning_stays_exact() {
    let mut app = Explorer::new(margin_scene(), None);
    app.set_configuration(&[0.0, 0.0]);
    app.refresh();
    app.finish_jobs();
    let tip = Point2::new(1.0, 0.5);
    let task_class = |app: &Explorer| {
        let map = &app.jobs().task().expect("task map").map;
        let (r, c) = map.pixel_of(Point2::new(0.99, 0.5)).expect("inside");
        map.class(r, c)
    };
    let exported = |app: &Explorer| {
        let snap = app.snapshot();
        match snap.workspace_figure(None).expect("figure") {
            crate::export::WorkspaceExport::Arm(f) => f.colliding_links().to_vec(),
            crate::export::WorkspaceExport::Path(_) => panic!("no path was planned"),
        }
    };
    // Exact: the arm is free, the point its tip reaches is free.
    assert!((app.end_effector() - tip).norm() < 1e-9);
    assert_eq!(app.link_collisions(), vec![false, false]);
    assert!(!app.collides());
    assert_eq!(task_class(&app), cspace_map::TaskClass::Free);
    assert_eq!(exported(&app), vec![false, false]);
    assert!(app.shown().is_exact());

    // The tree at depth 1: link 2 is red, on screen and in the export; the task map there is
    // blocked (the only pose reaching it is inside the margin) and says so.
    app.set_backend(Backend::Tree { depth: 1 });
    app.refresh();
    app.finish_jobs();
    assert!(!app.shown().is_exact());
    assert_eq!(app.link_collisions(), vec![false, true]);
    assert!(app.collides());
    let map = &app.jobs().cspace().expect("map").map;
    assert!(map.collides(&map.nearest_cell(&[0.0, 0.0]).expect("cell")));
    assert_eq!(task_class(&app), cspace_map::TaskClass::Blocked);
    assert_eq!(exported(&app), vec![false, true]);
    // Start and goal are flagged by what the planner checks: the exact back end.
    let check = app.query_check();
    assert_eq!(check.start, Some(EndState::Free));
    assert_eq!(check.goal, Some(EndState::Free));

    // Setting the field directly (as older code may) is followed too.
    app.maps.backend = Backend::Exact;
    assert_eq!(app.link_collisions(), vec![false, false]);
    app.refresh();
    assert!(app.shown().is_exact());
}

#[test]
fn opening_a_missing_file_says_so_at_once_and_discards_nothing() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut app = seed();
    assert!(app.file.is_none());
    assert!(
        app.scene_source().contains("not from a file"),
        "{}",
        app.scene_source()
    );
    app.delete_obstacle(0); // an unsaved edit
    let missing = dir.path().join("seed.toml");
    assert!(!app.open(&missing));
    assert!(
        app.pending().is_none(),
        "nothing asked: there is nothing to open"
    );
    let status = app.status().to_string();
    assert!(status.contains("there is no file"), "{status}");
    assert!(status.contains(&missing.display().to_string()), "{status}");
    assert!(status.contains("nothing was changed"), "{status}");
    assert_eq!(app.scene().obstacles.len(), 2);
    assert!(app.editor().can_undo() && app.has_unsaved_changes());
    // A folder and an empty field are refused as clearly.
    assert!(!app.open(dir.path()));
    assert!(app.status().contains("a folder"), "{}", app.status());
    assert!(!app.open(std::path::Path::new("  ")));
    assert!(app.status().contains("type the path"), "{}", app.status());
    assert_eq!(app.scene().obstacles.len(), 2);
    // Saved there, the path then opens, and the source is that file.
    assert!(app.save(&missing));
    assert!(app.scene_source().contains(&missing.display().to_string()));
    assert!(app.open(&missing));
    assert_eq!(app.scene().obstacles.len(), 2);
}

/// The seed scene's query planned with `samples` nodes under `termination`.
fn seed_plan_request(
    samples: usize,
    termination: cspace_prm::Termination,
) -> crate::plan::PlanRequest {
    let scene = Scene::seed();
    let (start, goal) = match &scene.query {
        Some(q) => (q.start.clone(), q.goal.clone()),
        None => panic!("the seed scene has a query"),
    };
    crate::plan::PlanRequest {
        world: scene.world(),
        start,
        goal,
        settings: crate::plan::PlanSettings {
            samples,
            ..crate::plan::PlanSettings::default()
        },
        generation: 0,
        termination,
        trajectory: cspace_prm::TrajectoryParams::new(scene.rate_limits()),
    }
}

/// Runs a plan job to its end, polling its fraction: the fractions seen and the outcome.
fn poll_plan_job(request: crate::plan::PlanRequest) -> (Vec<f32>, f32, crate::plan::PlanOutcome) {
    let job = crate::background::Job::spawn(move |bar| crate::plan::run_plan(&request, bar));
    let mut seen = Vec::new();
    loop {
        seen.push(job.fraction());
        if let Some(outcome) = job.poll() {
            return (seen, job.fraction(), outcome.expect("an outcome"));
        }
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
}

#[test]
fn the_plan_job_progress_follows_the_roadmap_and_stops_where_the_run_stopped() {
    use cspace_prm::Termination;
    // A whole run: the fraction never goes back, stays in [0, 1] and ends at 1.
    let (seen, end, outcome) = poll_plan_job(seed_plan_request(600, Termination::never()));
    assert!(outcome.path.len() >= 2, "{}", outcome.message);
    assert!(seen.windows(2).all(|w| w[0] <= w[1]), "{seen:?}");
    assert!(seen.iter().all(|f| (0.0..=1.0).contains(f)), "{seen:?}");
    assert_eq!(end, 1.0);

    // A run stopped half way through its roadmap's checks: the bar stops part-way, neither
    // empty nor full (it counts work done, not phases).
    let request = seed_plan_request(600, Termination::never());
    let counted = Termination::never().with_max_iterations(u64::MAX);
    let exact = Exact::new(request.world.clone());
    let planning = request.settings.request().with_termination(counted.clone());
    cspace_prm::build_roadmap(&exact, &planning).expect("roadmap");
    let half = counted.iterations() / 2;
    let capped = Termination::never().with_max_iterations(half);
    let (seen, end, outcome) = poll_plan_job(seed_plan_request(600, capped));
    assert_eq!(outcome.message, "planning cancelled");
    assert!(
        end > 0.0 && end < 1.0,
        "stopped at {end} after {half} iterations"
    );
    assert!(seen.windows(2).all(|w| w[0] <= w[1]), "{seen:?}");

    // Through the explorer's state: the planning entry of its progress, while it runs.
    let mut app = seed();
    app.planning_mut().settings.samples = 600;
    app.plan_now();
    let mut fractions = Vec::new();
    while app.busy() {
        fractions.extend(
            app.progress()
                .iter()
                .filter(|p| p.0 == "planning")
                .map(|p| p.1),
        );
        std::thread::sleep(std::time::Duration::from_millis(1));
        app.refresh();
    }
    assert!(app.planning().outcome().is_some_and(|p| p.path.len() >= 2));
    assert!(fractions.windows(2).all(|w| w[0] <= w[1]), "{fractions:?}");
}

// ----- issue 25: cancel, big roadmaps, messages that follow their cause, typed angles, mouse
// edge cases; the timed playback (issue 21); the silent X server (issue 28) -----

#[test]
fn cancel_reaches_the_worker_and_frees_the_plan_button_at_once() {
    let mut app = seed();
    // A run far too long to finish while the test looks: 100 000 certified nodes.
    app.planning_mut().settings.samples = Explorer::MAX_SAMPLES;
    app.plan_now();
    assert!(app.planning().running());
    std::thread::sleep(std::time::Duration::from_millis(50));
    let asked = std::time::Instant::now();
    app.cancel_plan();
    assert!(!app.planning().running(), "Plan is available again at once");
    assert_eq!(app.status(), "planning cancelled");
    assert!(app.planning().has_cancelled());
    let outcome = app
        .planning_mut()
        .wait_cancelled()
        .expect("the worker handed back its outcome");
    let took = asked.elapsed();
    assert_eq!(outcome.message, "planning cancelled", "stopped by the flag");
    assert!(outcome.path.is_empty() && outcome.nodes.len() < Explorer::MAX_SAMPLES);
    // The cancelled result is never installed.
    app.refresh();
    assert!(app.planning().outcome().is_none());
    eprintln!("the cancelled worker stopped {took:?} after Cancel");
}

#[test]
fn clear_cancels_a_running_plan_and_frees_the_roadmap() {
    let mut app = seed();
    app.planning_mut().settings.samples = 300;
    app.plan_now();
    app.finish_jobs();
    let roadmap = app
        .planning()
        .outcome()
        .and_then(|p| p.roadmap.as_ref())
        .map(std::sync::Arc::downgrade)
        .expect("a roadmap");
    assert!(roadmap.upgrade().is_some());
    app.clear_plan();
    assert!(app.planning().outcome().is_none());
    assert!(roadmap.upgrade().is_none(), "Clear frees the roadmap");
    // Clear while planning cancels the run.
    app.planning_mut().settings.samples = Explorer::MAX_SAMPLES;
    app.plan_now();
    app.clear_plan();
    assert!(!app.planning().running());
    assert_eq!(app.status(), "planning cancelled");
    let outcome = app
        .planning_mut()
        .wait_cancelled()
        .expect("the worker stopped");
    assert_eq!(outcome.message, "planning cancelled");
    // An edit cancels too, and says why.
    app.plan_now();
    app.drag_obstacle(0, Vector2::new(0.01, 0.0));
    assert!(!app.planning().running());
    assert!(app.status().contains("cancelled"), "{}", app.status());
}

#[test]
fn a_query_message_goes_when_its_cause_does() {
    let mut app = two_bands();
    app.set_configuration(&[0.0, 0.0]);
    app.set_start_here();
    assert!(app.status().contains("obstacle 1"), "{}", app.status());
    // Fixing the start clears the message on the next frame.
    app.set_configuration(&[FRAC_PI_2, 0.0]);
    app.set_start_here();
    app.refresh();
    assert_eq!(app.status(), "", "the start is free now");

    // A start made to collide by a new obstacle, then the obstacle undone.
    app.add_obstacle(Obstacle::Circle(
        Circle::new(Point2::new(0.5, 0.7), 0.05).expect("disc"),
    ));
    app.set_start_here();
    assert!(app.status().contains("obstacle 3"), "{}", app.status());
    app.undo();
    app.refresh();
    assert_eq!(
        app.status(),
        "",
        "obstacle 3 is gone, and so is the message"
    );

    // Another cause takes the message's place when the first is fixed but a second remains.
    app.set_configuration(&[0.0, 0.0]);
    app.set_goal_here();
    assert!(
        app.status().starts_with("the goal is in collision"),
        "{}",
        app.status()
    );
}

#[test]
fn a_failed_plan_message_goes_when_the_scene_or_the_query_changes() {
    let mut app = two_bands();
    app.set_configuration(&[FRAC_PI_2, 0.0]);
    app.set_start_here();
    app.set_configuration(&[3.0 * FRAC_PI_2, 0.0]);
    app.set_goal_here();
    app.planning_mut().settings.samples = 100;
    app.plan_now();
    app.finish_jobs();
    assert!(app.planning().outcome().is_some_and(|p| p.path.is_empty()));
    assert!(app.status().starts_with("no plan"), "{}", app.status());
    // The blocker deleted: the "no path" is about a scene that is gone.
    app.delete_obstacle(0);
    app.refresh();
    assert_eq!(app.status(), "");
    assert!(app.plan_is_stale());
}

#[test]
fn messages_are_sentences_and_count_from_one() {
    assert_eq!(
        EndState::NoFreePose.sentence("goal point"),
        "every pose reaching the goal point collides"
    );
    assert_eq!(
        EndState::OutOfReach.sentence("goal"),
        "the goal is out of reach"
    );
    let mut app = seed();
    app.set_tool(Tool::Polygon);
    // A bow tie: edge 1 (first to second vertex) crosses edge 3.
    for (x, y) in [(0.1, 0.1), (0.3, 0.3), (0.3, 0.1), (0.1, 0.3)] {
        app.click_workspace(Point2::new(x, y));
    }
    app.press_enter();
    assert!(
        app.status().contains("edges 1 and 3 cross"),
        "{}",
        app.status()
    );
    // The refusal goes with the drawing.
    app.press_escape();
    app.refresh();
    assert_eq!(app.status(), "");
}

#[test]
fn typed_angles_wrap_accept_pi_forms_and_say_when_refused() {
    let mut app = seed();
    for (text, want) in [
        ("7", 7.0 - TAU),
        ("10", 10.0 - TAU),
        ("6.5", 6.5 - TAU),
        ("-1", TAU - 1.0),
        ("-7.5", 2.0 * TAU - 7.5),
        ("pi/2", FRAC_PI_2),
        ("-3pi/4", TAU - 0.75 * std::f64::consts::PI),
        ("π", std::f64::consts::PI),
    ] {
        assert!(app.type_joint(0, text), "{text}");
        assert!(
            (app.configuration()[0] - want).abs() < 1e-12,
            "{text}: {} not {want}",
            app.configuration()[0]
        );
    }
    let before = app.configuration().to_vec();
    assert!(!app.type_joint(1, "abc"));
    assert_eq!(
        app.configuration(),
        before.as_slice(),
        "refused text moves nothing"
    );
    assert!(
        app.status().contains("θ2") && app.status().contains("`abc` is not an angle"),
        "{}",
        app.status()
    );
    // A limited joint is clamped, and says so.
    let mut scene = empty_scene(vec![0.2, 0.2]);
    scene.arm = scene
        .arm
        .clone()
        .with_limits(vec![
            None,
            Some(cspace_arm::JointLimit { lo: -1.0, hi: 1.0 }),
        ])
        .expect("limits");
    let mut limited = Explorer::new(scene, None);
    assert!(limited.type_joint(1, "pi"));
    assert_eq!(limited.configuration()[1], 1.0);
    assert!(
        limited.status().contains("outside the joint's limits"),
        "{}",
        limited.status()
    );
    // Samples above the explorer's cap are capped, and said to be.
    app.set_samples(250_000.0);
    assert_eq!(app.planning().settings.samples, Explorer::MAX_SAMPLES);
    assert!(app.status().contains("100000"), "{}", app.status());
}

#[test]
fn a_dragged_disc_stays_in_the_workspace() {
    let mut app = seed();
    let c = match &app.scene().obstacles[2] {
        Obstacle::Circle(c) => c.center,
        other => panic!("{other:?}"),
    };
    assert_eq!(app.begin_drag(c), Some(DragTarget::Obstacle(2)));
    app.drag_to(Point2::new(5.0, -3.0));
    app.end_drag();
    let ws = app.scene().workspace;
    match &app.scene().obstacles[2] {
        Obstacle::Circle(c) => {
            assert!(
                (ws.min.x..=ws.max.x).contains(&c.center.x)
                    && (ws.min.y..=ws.max.y).contains(&c.center.y),
                "{:?} left the workspace",
                c.center
            );
            assert!((c.center.x - ws.max.x).abs() < 1e-3 && (c.center.y - ws.min.y).abs() < 1e-3);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn backspace_removes_the_last_vertex_and_a_click_off_the_pane_finishes_a_disc() {
    let mut app = seed();
    app.set_tool(Tool::Polygon);
    app.click_workspace(Point2::new(0.1, 0.1));
    app.click_workspace(Point2::new(0.2, 0.1));
    let obstacles = app.scene().obstacles.len();
    app.press_backspace();
    assert_eq!(
        app.editor().drawing(),
        &Drawing::Polygon {
            vertices: vec![Point2::new(0.1, 0.1)]
        }
    );
    app.press_backspace();
    assert_eq!(app.editor().drawing(), &Drawing::None);
    assert_eq!(app.scene().obstacles.len(), obstacles, "nothing deleted");
    // With nothing drawn, Backspace deletes the selection as before.
    app.set_tool(Tool::Select);
    app.click_workspace(Point2::new(0.8486, 0.5216));
    assert!(app.editor().selected().is_some());
    app.press_backspace();
    assert_eq!(app.scene().obstacles.len(), obstacles - 1);

    app.set_tool(Tool::Circle);
    app.click_workspace(Point2::new(0.9, 0.5));
    // A click to the right of the pane: the rim goes onto the workspace's edge.
    app.click_outside_workspace(Point2::new(1.4, 0.5));
    assert_eq!(app.editor().drawing(), &Drawing::None);
    match app.scene().obstacles.last() {
        Some(Obstacle::Circle(c)) => {
            let edge = app.scene().workspace.max.x;
            assert!((c.radius - (edge - 0.9)).abs() < 1e-3, "{}", c.radius);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_playback_follows_the_trajectory_time_and_shows_its_duration() {
    let mut app = seed();
    app.planning_mut().settings.samples = 300;
    app.plan_now();
    app.finish_jobs();
    let trajectory = app
        .planning()
        .trajectory()
        .expect("the path is timed")
        .clone();
    assert!(
        trajectory.certified(),
        "certified edges give a certified trajectory"
    );
    let (now, total) = app.playback_seconds();
    assert_eq!(now, 0.0);
    assert_eq!(total, trajectory.duration());
    assert!(
        app.status()
            .contains(&format!("{:.2} s", trajectory.duration())),
        "{}",
        app.status()
    );
    // The scene's limits set the time: halve them and the motion takes longer.
    app.planning_mut().toggle_play();
    let quarter = 0.25 * total;
    app.advance(quarter);
    let want: Vec<f64> = trajectory
        .at(quarter)
        .q
        .iter()
        .map(|&x| cspace_arm::wrap_angle_positive(x))
        .collect();
    for (a, b) in app.configuration().iter().zip(&want) {
        assert!(
            (a - b).abs() < 1e-9,
            "{:?} vs {want:?}",
            app.configuration()
        );
    }
    // Time, not path length: the first quarter of the time covers less than a quarter of the
    // path (the arm starts at rest and accelerates).
    let space = app.scene().arm.joint_space();
    let path = app.planning().path().expect("a path").to_vec();
    let start = &path[0];
    let by_length = cspace_prm::Path::new(&space, path.clone())
        .at(&space, 0.25)
        .expect("a point");
    assert!(space.distance(start, app.configuration()) < space.distance(start, &by_length));
    app.advance(total);
    assert_eq!(app.planning().playback().t, 1.0);
    assert!(!app.planning().playback().playing);

    let mut slow = Scene::seed();
    slow.max_velocity = Some(vec![0.5, 0.5]);
    let mut slow = Explorer::new(slow, None);
    slow.planning_mut().settings.samples = 300;
    slow.plan_now();
    slow.finish_jobs();
    let slower = slow.playback_seconds().1;
    assert!(
        slower > total * 1.3,
        "{slower} s at 0.5 rad/s vs {total} s at 1 rad/s"
    );
}

#[test]
fn a_hidden_roadmap_is_not_exported() {
    let mut app = seed();
    app.planning_mut().settings.samples = 200;
    app.plan_now();
    app.finish_jobs();
    assert!(
        app.snapshot()
            .plan
            .is_some_and(|p| p.roadmap.is_some() && !p.edges.is_empty())
    );
    app.show_roadmap = false;
    let plan = app.snapshot().plan.expect("the path is still exported");
    assert!(plan.roadmap.is_none() && plan.edges.is_empty() && !plan.path.is_empty());
}

#[test]
fn started_without_a_file_the_source_does_not_claim_the_seed_scene() {
    let mut scene = Scene::seed();
    scene.name = "seed-empty".into();
    scene.obstacles.clear();
    let app = Explorer::new(scene, None);
    let source = app.scene_source();
    assert!(
        source.contains("`seed-empty`") && !source.contains("embedded"),
        "{source}"
    );
}

#[test]
fn the_roadmap_picture_composites_edges_and_breaks_at_the_seam() {
    use crate::raster::roadmap_image;
    let kinds = [cspace_arm::JointKind::Wrapping; 2];
    let alpha = |img: &egui::ColorImage, x: usize, y: usize| img.pixels[y * img.size[0] + x].a();
    let nodes = vec![
        vec![1.0, 1.0],
        vec![3.0, 1.0],
        vec![0.2, 5.0],
        vec![6.0, 5.0],
    ];
    // One horizontal edge at θ2 = 1: pixels along it are drawn, others not.
    let one = roadmap_image(kinds, [0, 1], &nodes, &[(0, 1)], 256);
    let row = ((1.0 - 1.0 / TAU) * 255.0).round() as usize;
    let mid = ((2.0 / TAU) * 255.0).round() as usize;
    assert!(alpha(&one, mid, row) > 0);
    assert_eq!(alpha(&one, mid, row - 20), 0);
    // The same edge twice is darker where it runs: composited, not overwritten.
    let two = roadmap_image(kinds, [0, 1], &nodes, &[(0, 1), (1, 0)], 256);
    assert!(alpha(&two, mid, row) > alpha(&one, mid, row));
    // An edge from θ1 = 0.2 to 6.0 goes the short way, across the seam: nothing is drawn
    // through the middle of the picture.
    let seam = roadmap_image(kinds, [0, 1], &nodes, &[(2, 3)], 256);
    let row = ((1.0 - 5.0 / TAU) * 255.0).round() as usize;
    assert_eq!(alpha(&seam, 128, row), 0);
    assert!(alpha(&seam, 4, row) > 0 && alpha(&seam, 247, row) > 0);
}

#[test]
fn arrange_fills_tall_windows_without_an_empty_quadrant() {
    use crate::ui::panes::{Arrangement, arrange};
    // The default window: a row of three, with legends.
    assert!(matches!(
        arrange(egui::vec2(1180.0, 517.0)),
        (Arrangement::Grid { columns: 3, .. }, true)
    ));
    // 1600×1000 and 1024×640 once the side panel and bars are taken: the workspace large,
    // the other two stacked beside it.
    for avail in [egui::vec2(1280.0, 877.0), egui::vec2(700.0, 520.0)] {
        match arrange(avail) {
            (Arrangement::Stacked { big, small }, true) => {
                assert!(
                    big > small && big + small <= avail.x,
                    "{big} {small} in {avail:?}"
                )
            }
            other => panic!("{avail:?}: {other:?}"),
        }
    }
    // A 700×450 window: two rows of panes too small for legends.
    let (small, legends) = arrange(egui::vec2(370.0, 328.0));
    assert!(!legends && small.smallest() >= 120.0, "{small:?}");
}

#[test]
fn a_silent_x_server_times_out_with_a_message() {
    use crate::{XAddress, x_server_answers};
    use std::io::{Read, Write};
    use std::time::Duration;
    let dir = tempfile::tempdir().expect("tempdir");
    // Accepts and never answers.
    let silent = dir.path().join("X98");
    let listener = std::os::unix::net::UnixListener::bind(&silent).expect("bind");
    let held = std::thread::spawn(move || listener.accept().map(|(s, _)| s));
    let r = x_server_answers(&XAddress::Unix(silent), Duration::from_millis(200));
    match r {
        Err(ExplorerError::NoDisplay { reason }) => {
            assert!(reason.contains("did not answer within 0.2 s"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
    drop(held.join());
    // Answers: fine.
    let talking = dir.path().join("X99");
    let listener = std::os::unix::net::UnixListener::bind(&talking).expect("bind");
    let server = std::thread::spawn(move || {
        let (mut s, _) = listener.accept().expect("accept");
        let mut setup = [0u8; 12];
        s.read_exact(&mut setup).expect("setup");
        s.write_all(&[0]).expect("answer");
    });
    assert!(x_server_answers(&XAddress::Unix(talking), Duration::from_secs(5)).is_ok());
    server.join().expect("server");
    // Nothing there: left to the window system, which says so itself.
    let none = dir.path().join("X97");
    assert!(x_server_answers(&XAddress::Unix(none), Duration::from_millis(200)).is_ok());
}
