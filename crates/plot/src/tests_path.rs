//! Tests of the path figures and the animation.

use crate::tests::{count, decode, near, p, pixel, rect, scene};
use crate::*;
use cspace_collision::{CollisionChecker, Exact, World};
use cspace_map::{CspaceMap, MapRequest, Progress, build_map};
use cspace_prm::{Goal, Path, PlanRequest, PrmParams, plan};
use image::AnimationDecoder;
use nalgebra::Point2;
use std::f64::consts::{PI, TAU};

fn map(world: &World, n: usize) -> CspaceMap {
    build_map(
        &Exact::new(world.clone()),
        &MapRequest::new(n).progress(Progress::Hidden),
    )
    .expect("map")
}

#[test]
fn the_path_is_split_at_the_seam_and_never_crosses_the_plot() {
    let world = scene();
    let cmap = map(&world, 32);
    let space = world.arm().joint_space();
    // From θ1 = 5.6 to 0.8: the short way crosses θ1 = 2π.
    let path = Path::new(&space, vec![vec![5.6, 3.0], vec![0.8, 3.2]]);
    let figure = CspacePathFigure::new(&cmap, &path).expect("figure");
    let pieces = figure.path_pieces();
    assert_eq!(pieces.len(), 2);
    for piece in &pieces {
        for w in piece.windows(2) {
            assert!((w[1].x - w[0].x).abs() <= PI && (w[1].y - w[0].y).abs() <= PI);
        }
    }
    let img = decode(&render_png(&figure, 400, 400).expect("png"));
    assert_eq!(img.dimensions(), (400, 400));
    let frame = figure.frame(400, 400).expect("frame");
    let path_color = palette::rgb(palette::PATH);
    // On the line near the right border, and again near the left one.
    let t = |x: f64| (x - 5.6) / (0.8 + TAU - 5.6);
    assert!(near(
        &img,
        frame.to_pixel(p(6.2, 3.0 + 0.2 * t(6.2))),
        1,
        path_color
    ));
    assert!(near(
        &img,
        frame.to_pixel(p(0.2, 3.0 + 0.2 * t(0.2 + TAU))),
        1,
        path_color
    ));
    // Nowhere in the middle of the plot: an unsplit line would run across it.
    let (x0, _) = frame.to_pixel(p(1.5, 0.0));
    let (x1, _) = frame.to_pixel(p(4.8, 0.0));
    for x in x0..x1 {
        for y in frame.top..frame.bottom {
            assert_ne!(pixel(&img, (x, y)), path_color, "path pixel at ({x}, {y})");
        }
    }
    // Start and goal are marked.
    assert_eq!(
        pixel(&img, frame.to_pixel(p(5.6, 3.0))),
        palette::rgb(palette::START)
    );
    assert_eq!(
        pixel(&img, frame.to_pixel(p(0.8, 3.2))),
        palette::rgb(palette::GOAL)
    );
}

fn planned(world: &World) -> cspace_prm::Plan {
    let params = PrmParams {
        samples: 150,
        seed: 11,
        ..PrmParams::default()
    };
    plan(
        &Exact::new(world.clone()),
        &[0.3, 0.2],
        &Goal::Config(vec![3.0, 5.5]),
        &PlanRequest::from(params),
    )
    .expect("a plan")
}

#[test]
fn the_roadmap_is_drawn_faint_under_the_path() {
    let world = scene();
    let cmap = map(&world, 48);
    let result = planned(&world);
    let plain = CspacePathFigure::new(&cmap, &result.path).expect("figure");
    let with = plain
        .clone()
        .with_roadmap(result.roadmap.as_ref().expect("a roadmap"))
        .expect("roadmap");
    assert!(with.title().contains("150 nodes"));
    let img = render_rgb(&with, 400, 400).expect("render");
    let frame = with.frame(400, 400).expect("frame");
    let bare = render_rgb(&plain, 400, 400).expect("render");
    let mut checked = 0;
    let path_px: Vec<(i32, i32)> = result
        .path
        .configs
        .iter()
        .map(|q| frame.to_pixel(p(q[0], q[1])))
        .collect();
    for n in result
        .roadmap
        .as_ref()
        .expect("a roadmap")
        .graph()
        .node_weights()
    {
        let at = frame.to_pixel(p(n.q[0], n.q[1]));
        let clear = frame.contains_pixel(at.0 - 2, at.1 - 2)
            && frame.contains_pixel(at.0 + 2, at.1 + 2)
            && path_px
                .iter()
                .all(|s| (s.0 - at.0).abs() > 8 || (s.1 - at.1).abs() > 8);
        if !clear || bare.get_pixel(at.0 as u32, at.1 as u32).0 != palette::rgb(palette::BACKGROUND)
        {
            continue;
        }
        // Faint: not the background, not the full roadmap colour, bluish.
        let c = pixel(&img, at);
        assert_ne!(c, palette::rgb(palette::BACKGROUND), "node at {at:?}");
        assert_ne!(c, palette::rgb(palette::ROADMAP));
        assert!(c[2] > c[0], "{c:?}");
        checked += 1;
    }
    assert!(checked > 20, "{checked} nodes checked");
}

#[test]
fn workspace_path_shows_the_goal_arm_opaque_ghosts_faint_and_the_trace() {
    let world = scene();
    let result = planned(&world);
    let exact = Exact::new(world.clone());
    let figure = WorkspacePathFigure::new(&world, rect(), &result.path).expect("figure");
    assert!(!figure.ghosts_collide());
    let img = decode(&render_png(&figure, 400, 400).expect("png"));
    let frame = figure.frame(400, 400).expect("frame");
    let ghosts = figure.ghost_configurations();
    assert_eq!(ghosts.len(), WorkspacePathFigure::DEFAULT_GHOSTS);
    let goal = ghosts.last().expect("goal");
    assert!(!exact.collides(goal));
    let poses: Vec<_> = world.arm().link_poses(goal).collect();
    for l in &poses {
        let mid = Point2::from((l.start.coords + l.end.coords) / 2.0);
        assert!(near(
            &img,
            frame.to_pixel(mid),
            1,
            palette::rgb(palette::link_color(l.index))
        ));
    }
    // The first ghost is faint: neither background nor the opaque link colour.
    let first: Vec<_> = world.arm().link_poses(&ghosts[0]).collect();
    let mid = Point2::from(first[0].start.coords * 0.3 + first[0].end.coords * 0.7);
    let c = pixel(&img, frame.to_pixel(mid));
    assert_ne!(c, palette::rgb(palette::BACKGROUND));
    assert_ne!(c, palette::rgb(palette::LINKS[0]));
    // The trace runs through the end-effector positions along the path.
    let px = 1.0 / frame.x_scale();
    let mut checked = 0;
    for (k, t) in figure.trace().iter().enumerate().step_by(7) {
        let far_from_goal_arm = poses.iter().all(|l| {
            cspace_collision::geometry::segment_point_distance(l.start, l.end, *t) > 6.0 * px
        });
        let far_from_ends = k > 0
            && (t - figure.trace()[0]).norm() > 9.0 * px
            && (t - figure.trace()[figure.trace().len() - 1]).norm() > 9.0 * px;
        if far_from_goal_arm && far_from_ends {
            assert!(
                near(&img, frame.to_pixel(*t), 1, palette::rgb(palette::PATH)),
                "{t}"
            );
            checked += 1;
        }
    }
    assert!(checked > 5);
    assert_eq!(count(&img, palette::rgb(palette::COLLIDING)), 0);
}

#[test]
fn the_gif_has_the_frames_asked_for_and_the_marker_moves_along_the_path() {
    let world = scene();
    let cmap = map(&world, 48);
    let result = planned(&world);
    let options = GifOptions {
        width: 480,
        height: 240,
        frames: 6,
        frame_ms: 40,
    };
    let bytes = path_gif(&world, rect(), &cmap, &result.path, &options).expect("gif");
    let decoder = image::codecs::gif::GifDecoder::new(std::io::Cursor::new(&bytes)).expect("gif");
    let frames = decoder.into_frames().collect_frames().expect("frames");
    assert_eq!(frames.len(), 6);
    let configs = animation_configurations(&world, &result.path, 6);
    assert_eq!(configs.first(), result.path.configs.first());
    assert_eq!(configs.last(), result.path.configs.last());
    for (frame, q) in frames.iter().zip(&configs) {
        let img = frame.buffer();
        assert_eq!(img.dimensions(), (480, 240));
        let (num, den) = frame.delay().numer_denom_ms();
        assert_eq!(num / den, 40);
        let rgb = image::DynamicImage::ImageRgba8(img.clone()).to_rgb8();
        let figure = animation_frame(&world, rect(), &cmap, &result.path, q).expect("frame");
        let [ws, cs] = figure.frames(480, 240).expect("frames");
        let ee = world.arm().end_effector(q).expect("ee");
        assert_eq!(
            pixel(&rgb, ws.to_pixel(ee)),
            palette::rgb(palette::END_EFFECTOR)
        );
        let dot = cs.to_pixel(p(q[0].rem_euclid(TAU), q[1].rem_euclid(TAU)));
        assert_eq!(pixel(&rgb, dot), palette::rgb(palette::CONFIGURATION));
    }
    let bad = GifOptions {
        frames: MAX_FRAMES + 1,
        ..options
    };
    assert!(path_gif(&world, rect(), &cmap, &result.path, &bad).is_err());
}

#[test]
fn tiny_and_odd_canvases_and_one_point_paths_still_render() {
    let world = scene();
    let cmap = map(&world, 16);
    let space = world.arm().joint_space();
    let one = Path::new(&space, vec![vec![2.0, 1.0]]);
    let two = Path::new(&space, vec![vec![2.0, 1.0], vec![2.5, 0.5]]);
    for path in [&one, &two] {
        let cp = CspacePathFigure::new(&cmap, path).expect("figure");
        let wp = WorkspacePathFigure::new(&world, rect(), path).expect("figure");
        for (w, h) in [(MIN_SIZE, MIN_SIZE), (MIN_SIZE, 900), (900, MIN_SIZE)] {
            render_rgb(&cp, w, h).expect("cspace path");
            render_rgb(&wp, w, h).expect("workspace path");
            let ws = WorkspaceFigure::new(&world, rect(), &path.configs[0]).expect("figure");
            render_rgb(&ws, w, h).expect("workspace");
        }
        let options = GifOptions {
            width: MIN_SIZE,
            height: MIN_SIZE,
            frames: 3,
            frame_ms: 20,
        };
        let bytes = path_gif(&world, rect(), &cmap, path, &options).expect("gif");
        let decoder =
            image::codecs::gif::GifDecoder::new(std::io::Cursor::new(&bytes)).expect("gif");
        assert_eq!(
            decoder
                .into_frames()
                .collect_frames()
                .expect("frames")
                .len(),
            3
        );
    }
    let empty = Path::new(&space, vec![]);
    assert!(CspacePathFigure::new(&cmap, &empty).is_err());
    assert!(WorkspacePathFigure::new(&world, rect(), &empty).is_err());
    let wrong = Path::new(&space, vec![vec![1.0]]);
    assert!(CspacePathFigure::new(&cmap, &wrong).is_err());
}

/// A point on the rim of a tree circle of link `link` that lies beside the link (at right
/// angles to it), where neither the arm nor another circle of the link covers it.
fn rim_beside(
    world: &World,
    q: &[f64],
    c: &cspace_collision::TreeCircle,
    link: usize,
) -> Point2<f64> {
    let pose = world.arm().link_poses(q).nth(link).expect("link");
    let d = (pose.end - pose.start).normalize();
    c.center + nalgebra::Vector2::new(-d.y, d.x) * c.radius
}

#[test]
fn the_swept_path_figure_shows_the_arm_now_the_tree_circles_and_the_goal_point() {
    use crate::tests::near_tint;
    let world = scene();
    let space = world.arm().joint_space();
    let path = Path::new(&space, vec![vec![0.0, 0.3], vec![1.2, 0.8], vec![2.0, 0.4]]);
    let q = vec![0.9, 0.6];
    let tree = cspace_collision::CircleTree::new(world.clone(), 3).expect("tree");
    let overlay = CircleOverlay::from_tree(&tree, &q, 3);
    let goal = p(0.15, 0.75);
    let plain = WorkspacePathFigure::new(&world, rect(), &path)
        .expect("figure")
        .with_ghosts(6);
    let figure = plain
        .clone()
        .with_arm(&q)
        .expect("q")
        .with_circles(overlay.clone())
        .with_goal_point(goal)
        .expect("goal");
    let (w, h) = (600, 600);
    let img = decode(&render_png(&figure, w, h).expect("png"));
    let frame = figure.frame(w, h).expect("frame");
    // The arm where the playback has it: its end effector's dot.
    let tip = world.arm().end_effector(&q).expect("tip");
    assert_eq!(
        pixel(&img, frame.to_pixel(tip)),
        palette::rgb(palette::END_EFFECTOR)
    );
    // The goal point's X: at its centre and along an arm of the X.
    let (gx, gy) = frame.to_pixel(goal);
    assert_eq!(pixel(&img, (gx, gy)), palette::rgb(palette::GOAL));
    assert!(near(&img, (gx + 5, gy + 5), 1, palette::rgb(palette::GOAL)));
    // The tree circles: a faint ring beside each link, where no ring is drawn without them.
    let bare = plain.with_arm(&q).expect("q");
    let without = decode(&render_png(&bare, w, h).expect("png"));
    let bare_frame = bare.frame(w, h).expect("frame");
    let per_link = overlay.circles.len() / 2;
    let ring = palette::rgb(palette::TREE_CIRCLE);
    for (k, c) in overlay.circles.iter().enumerate().filter(|(_, c)| !c.hit) {
        let at = rim_beside(&world, &q, c, k / per_link);
        let rim = frame.to_pixel(at);
        assert!(
            near_tint(&img, rim, 1, ring, 0.5),
            "circle {k}: no ring at {rim:?}"
        );
        assert!(
            !near_tint(&without, bare_frame.to_pixel(at), 1, ring, 0.5),
            "circle {k}"
        );
    }
}

#[test]
fn the_cspace_figure_marks_start_goal_a_failed_roadmap_and_rings_the_configuration() {
    use crate::tests::near_tint;
    // A large disc beside the base: a wide collision region to put the configuration on.
    let big = cspace_collision::Circle::new(p(0.78, 0.5), 0.12).expect("disc");
    let world = World::new(
        scene().arm().clone(),
        vec![cspace_collision::Obstacle::Circle(big)],
    );
    let cmap = map(&world, 64);
    let (start, goal) = (vec![2.0, 1.0], vec![4.0, 2.0]);
    let roadmap = cspace_prm::build_roadmap(
        &Exact::new(world.clone()),
        &PrmParams {
            samples: 60,
            ..PrmParams::default()
        }
        .into(),
    )
    .expect("roadmap");
    // The configuration on a collision cell.
    let n = cmap.resolution();
    let cell = (0..n * n)
        .map(|k| (k / n, k % n))
        .find(|&(i, j)| {
            (i.saturating_sub(3)..(i + 4).min(n))
                .all(|a| (j.saturating_sub(3)..(j + 4).min(n)).all(|b| cmap.collides2(a, b)))
        })
        .expect("a patch of collision cells");
    let q = cmap.configuration(&[cell.0, cell.1]);
    let figure = CspaceFigure::new(&cmap)
        .expect("figure")
        .with_start(&start)
        .expect("start")
        .with_goal(&goal)
        .expect("goal")
        .with_roadmap(&roadmap)
        .expect("roadmap")
        .with_configuration(&q)
        .expect("q");
    let (w, h) = (500, 500);
    let img = decode(&render_png(&figure, w, h).expect("png"));
    let frame = figure.frame(w, h).expect("frame");
    let at = |q: &[f64]| frame.to_pixel(p(q[0], q[1]));
    assert_eq!(pixel(&img, at(&start)), palette::rgb(palette::START));
    assert_eq!(pixel(&img, at(&goal)), palette::rgb(palette::GOAL));
    let (x, y) = at(&q);
    assert_eq!(pixel(&img, (x, y)), palette::rgb(palette::CONFIGURATION));
    // The white ring around it, on collision cells.
    assert!(near(&img, (x + 6, y), 1, palette::rgb(palette::BACKGROUND)));
    // The roadmap's nodes, faint.
    let graph = roadmap.graph();
    let shown = graph
        .node_weights()
        .filter(|n| {
            let (x, y) = at(&n.q);
            near_tint(&img, (x, y), 0, palette::rgb(palette::ROADMAP), 0.4)
        })
        .count();
    assert!(
        shown * 2 > graph.node_count(),
        "{shown} of {} nodes",
        graph.node_count()
    );
    // A roadmap over other joints is refused.
    let three = cspace_prm::build_roadmap(
        &Exact::new(World::new(
            cspace_arm::PlanarArm::new(p(0.5, 0.5), vec![0.2, 0.2, 0.1]).expect("arm"),
            vec![],
        )),
        &PrmParams {
            samples: 10,
            ..PrmParams::default()
        }
        .into(),
    )
    .expect("roadmap");
    assert!(
        CspaceFigure::new(&cmap)
            .expect("figure")
            .with_roadmap(&three)
            .is_err()
    );
    assert!(
        CspaceFigure::new(&cmap)
            .expect("figure")
            .with_goal(&[1.0])
            .is_err()
    );
}

#[test]
fn workspace_figures_number_the_obstacles_and_mark_a_goal_point() {
    let world = scene();
    let (w, h) = (500, 500);
    let base = WorkspaceFigure::new(&world, rect(), &[0.0, 0.0]).expect("figure");
    let numbered = base.clone().with_obstacle_numbers().with_reach();
    let img = decode(&render_png(&numbered, w, h).expect("png"));
    let plain = decode(&render_png(&base, w, h).expect("png"));
    let frame = numbered.frame(w, h).expect("frame");
    // White digits inside each (filled) obstacle, none without the numbers: the lightest
    // pixel near the label point.
    let lightest = |img: &image::RgbImage, (x, y): (i32, i32)| {
        (-5..=5)
            .flat_map(|dx| (-5..=5).map(move |dy| (x + dx, y + dy)))
            .map(|q| pixel(img, q).into_iter().min().unwrap_or(0))
            .max()
            .unwrap_or(0)
    };
    for o in world.obstacles() {
        let c = frame.to_pixel(obstacle_label_point(o));
        assert!(lightest(&img, c) > 220, "no number at {c:?}");
        let c = base
            .frame(w, h)
            .expect("frame")
            .to_pixel(obstacle_label_point(o));
        assert!(lightest(&plain, c) < 140);
    }
    // The reach circle, faint, left of the base.
    let reach = world.arm().reach();
    let left = frame.to_pixel(world.arm().base() - nalgebra::Vector2::new(reach, 0.0));
    assert!(crate::tests::near_tint(
        &img,
        left,
        1,
        palette::rgb(palette::REACH),
        0.6
    ));
    // The task space marks the goal point too.
    let task = cspace_map::task_map(
        &Exact::new(world.clone()),
        &cspace_map::TaskRequest::new(p(-0.1, -0.1), p(1.1, 1.1), 64).progress(Progress::Hidden),
    )
    .expect("task map");
    let goal = p(0.7, 0.3);
    let figure = TaskspaceFigure::new(&task, &world)
        .expect("figure")
        .with_goal_point(goal)
        .expect("goal");
    let img = decode(&render_png(&figure, w, h).expect("png"));
    let (x, y) = figure.frame(w, h).expect("frame").to_pixel(goal);
    assert!(near(&img, (x, y), 1, palette::rgb(palette::GOAL)));
    assert!(
        TaskspaceFigure::new(&task, &world)
            .expect("figure")
            .with_goal_point(p(f64::NAN, 0.0))
            .is_err()
    );
}

#[test]
fn a_workspace_path_figure_draws_the_links_red_that_its_checker_finds_in_contact() {
    use crate::tests::{assert_link_colours, margin_scene};
    use cspace_collision::CircleTree;
    let world = margin_scene();
    let q = [0.0, 0.0];
    let tree = CircleTree::new(world.clone(), 1).expect("tree");
    // A path on the far side, pointing left, clear of the disc by both checkers; the arm is
    // drawn at q (inside the tree's margin, free by exact).
    let path = Path::new(
        &world.arm().joint_space(),
        vec![vec![PI, 0.0], vec![PI, 0.3]],
    );
    let figure = WorkspacePathFigure::new(&world, rect(), &path)
        .expect("figure")
        .with_arm(&q)
        .expect("arm");
    let exact = Exact::new(world.clone());
    let red = palette::rgb(palette::COLLIDING);
    let (w, h) = (500, 500);
    for (figure, link2_red) in [
        (figure.clone(), false),
        (figure.clone().colliding_by(&exact), false),
        (figure.clone().colliding_by(&tree), true),
    ] {
        assert!(!figure.ghosts_collide());
        let img = decode(&render_png(&figure, w, h).expect("png"));
        let frame = figure.frame(w, h).expect("frame");
        assert_link_colours(&img, &frame, link2_red);
        assert_eq!(count(&img, red) > 0, link2_red);
    }
    // The ghosts follow the checker too: with the path through the margin, the tree's ghosts
    // collide and the exact ones do not.
    let through = Path::new(
        &world.arm().joint_space(),
        vec![vec![0.0, 0.0], vec![0.0, 0.1]],
    );
    let ghosts = WorkspacePathFigure::new(&world, rect(), &through).expect("figure");
    assert!(!ghosts.ghosts_collide());
    assert!(ghosts.colliding_by(&tree).ghosts_collide());
}
