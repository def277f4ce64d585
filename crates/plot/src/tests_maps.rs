//! Tests of the map figures: C-space cells, task-space classes, the explore composite.

use crate::tests::{count, near, p, pixel, rect, scene};
use crate::*;
use cspace_arm::{JointLimit, PlanarArm};
use cspace_collision::{Exact, Obstacle, World};
use cspace_map::{
    CspaceMap, MapRequest, Progress, TaskClass, TaskMap, TaskRequest, build_map, task_map,
    task_map_from_configurations,
};
use image::RgbImage;
use nalgebra::Point2;

fn cspace_map(world: &World, n: usize) -> CspaceMap {
    build_map(
        &Exact::new(world.clone()),
        &MapRequest::new(n).progress(Progress::Hidden),
    )
    .expect("map")
}

/// Every interior cell of a 2-D map is drawn in the collision colour exactly when the map says
/// it collides (the cells on the left and bottom borders lie under the frame).
fn check_cells(img: &RgbImage, frame: &PlotFrame, map: &CspaceMap, skip: Option<Point2<f64>>) {
    let n = map.resolution();
    let (mut colliding, mut free) = (0, 0);
    for i in 1..n {
        for j in 1..n {
            let at = p(map.angle(0, i), map.angle(1, j));
            let px = frame.to_pixel(at);
            if !frame.contains_pixel(px.0, px.1) || px.0 >= frame.right - 1 || px.1 <= frame.top {
                continue;
            }
            if let Some(s) = skip {
                let sp = frame.to_pixel(s);
                if (sp.0 - px.0).abs() <= 7 && (sp.1 - px.1).abs() <= 7 {
                    continue;
                }
            }
            let want = if map.collides2(i, j) {
                colliding += 1;
                palette::COLLISION
            } else {
                free += 1;
                palette::BACKGROUND
            };
            assert_eq!(pixel(img, px), palette::rgb(want), "cell ({i}, {j})");
        }
    }
    assert!(
        colliding > 10 && free > 10,
        "{colliding} colliding, {free} free"
    );
}

#[test]
fn cspace_figure_fills_exactly_the_collision_cells() {
    let world = scene();
    let map = cspace_map(&world, 32);
    let q = [2.0, 1.0];
    let figure = CspaceFigure::new(&map)
        .expect("2-D")
        .with_configuration(&q)
        .expect("q");
    let img = crate::tests::decode(&render_png(&figure, 400, 400).expect("png"));
    assert_eq!(img.dimensions(), (400, 400));
    let frame = figure.frame(400, 400).expect("frame");
    assert_eq!(frame.x_range, (0.0, std::f64::consts::TAU));
    check_cells(&img, &frame, &map, Some(p(2.0, 1.0)));
    // The configuration's dot.
    assert_eq!(
        pixel(&img, frame.to_pixel(p(2.0, 1.0))),
        palette::rgb(palette::CONFIGURATION)
    );
    assert!(figure.title().contains("exact") && figure.title().contains("32×32"));
}

#[test]
fn cspace_figure_wraps_configurations_and_draws_limited_axes() {
    let world = scene();
    let map = cspace_map(&world, 24);
    // 2π + 2 is drawn where 2 is.
    let figure = CspaceFigure::new(&map)
        .expect("2-D")
        .with_configuration(&[2.0 + std::f64::consts::TAU, -5.0])
        .expect("q");
    let img = render_rgb(&figure, 400, 400).expect("render");
    let frame = figure.frame(400, 400).expect("frame");
    let at = p(2.0, -5.0 + std::f64::consts::TAU);
    assert_eq!(
        pixel(&img, frame.to_pixel(at)),
        palette::rgb(palette::CONFIGURATION)
    );

    // Limited joints: the axes show the limits.
    let limits = vec![
        Some(JointLimit { lo: -1.0, hi: 2.5 }),
        Some(JointLimit { lo: -2.0, hi: 2.0 }),
    ];
    let arm = world.arm().clone().with_limits(limits).expect("limits");
    let limited = World::new(arm, world.obstacles().to_vec());
    let map = cspace_map(&limited, 24);
    let figure = CspaceFigure::new(&map).expect("2-D");
    let img = render_rgb(&figure, 400, 400).expect("render");
    let frame = figure.frame(400, 400).expect("frame");
    assert_eq!((frame.x_range, frame.y_range), ((-1.0, 2.5), (-2.0, 2.0)));
    check_cells(&img, &frame, &map, None);
}

#[test]
fn cspace_slices_name_their_joints_and_full_3d_maps_are_refused() {
    let arm = PlanarArm::new(p(0.5, 0.5), vec![0.2, 0.15, 0.1]).expect("arm");
    let world = World::new(arm, scene().obstacles().to_vec());
    let exact = Exact::new(world.clone());
    let full = build_map(&exact, &MapRequest::new(8).progress(Progress::Hidden)).expect("3-D");
    assert!(matches!(
        CspaceFigure::new(&full),
        Err(PlotError::Invalid(_))
    ));
    let slice = build_map(
        &exact,
        &MapRequest::new(24)
            .slice(0, 2, vec![0.0, 0.75, 0.0])
            .progress(Progress::Hidden),
    )
    .expect("slice");
    let figure = CspaceFigure::new(&slice).expect("2-D slice");
    let title = figure.title();
    assert!(
        title.contains("θ1–θ3") && title.contains("θ2 = 0.75"),
        "{title}"
    );
    let img = render_rgb(&figure, 400, 400).expect("render");
    check_cells(&img, &figure.frame(400, 400).expect("frame"), &slice, None);
    // A configuration of the wrong length is refused.
    assert!(figure.with_configuration(&[0.0, 0.0]).is_err());
}

/// Distance from `q` to the boundary of obstacle `o`.
fn boundary_distance(o: &Obstacle, q: Point2<f64>) -> f64 {
    match o {
        Obstacle::Circle(c) => ((q - c.center).norm() - c.radius).abs(),
        Obstacle::Points(s) => s
            .points()
            .iter()
            .map(|&c| ((q - c).norm() - s.radius()).abs())
            .fold(f64::INFINITY, f64::min),
        Obstacle::Polygon(poly) => {
            let v = poly.vertices();
            (0..v.len())
                .map(|i| {
                    cspace_collision::geometry::segment_point_distance(
                        v[i],
                        v[(i + 1) % v.len()],
                        q,
                    )
                })
                .fold(f64::INFINITY, f64::min)
        }
    }
}

/// Every map pixel whose centre is clear of the outlines and the X is drawn in its class colour.
fn check_classes(img: &RgbImage, frame: &PlotFrame, map: &TaskMap, world: &World, ee: Point2<f64>) {
    let px_size = 1.0 / frame.x_scale();
    let mut seen = [0usize; 3];
    for r in 0..map.width() {
        for c in 0..map.width() {
            let centre = map.pixel_center(r, c);
            let px = frame.to_pixel(centre);
            let clear = world
                .obstacles()
                .iter()
                .all(|o| boundary_distance(o, centre) > 4.0 * px_size)
                && (centre - ee).norm() > 12.0 * px_size
                && px.0 > frame.left + 1
                && px.0 < frame.right - 2
                && px.1 > frame.top + 1
                && px.1 < frame.bottom - 2;
            if !clear {
                continue;
            }
            let class = map.class(r, c);
            seen[class as usize] += 1;
            assert_eq!(
                pixel(img, px),
                palette::rgb(class_color(class)),
                "pixel ({r}, {c}) of class {class:?}"
            );
        }
    }
    assert!(seen.iter().all(|&s| s > 20), "{seen:?}");
}

#[test]
fn taskspace_figure_colours_each_class_and_marks_the_end_effector() {
    let world = scene();
    let r = rect();
    let map = task_map(
        &Exact::new(world.clone()),
        &TaskRequest::new(r.min, r.max, 60).progress(Progress::Hidden),
    )
    .expect("task map");
    assert!(!map.sampled());
    let q = [0.4, 0.9];
    let ee = world.arm().end_effector(&q).expect("ee");
    let figure = TaskspaceFigure::new(&map, &world)
        .expect("figure")
        .with_configuration(&q)
        .expect("q");
    let img = crate::tests::decode(&render_png(&figure, 400, 400).expect("png"));
    let frame = figure.frame(400, 400).expect("frame");
    check_classes(&img, &frame, &map, &world, ee);
    assert_eq!(
        pixel(&img, frame.to_pixel(ee)),
        palette::rgb(palette::END_EFFECTOR)
    );
    // The disc is outlined: its rim is drawn in the outline colour.
    let outline = palette::rgb(palette::OBSTACLE_OUTLINE);
    assert!(near(&img, frame.to_pixel(p(0.58, 0.9)), 1, outline));
    assert!(near(&img, frame.to_pixel(p(0.175, 0.1)), 1, outline));
    assert!(!figure.title().contains("sampled"));
}

#[test]
fn sampled_task_maps_say_so_in_the_title() {
    let world = scene();
    let r = rect();
    let configs = (0..2000).map(|k| {
        let a = k as f64 * 0.0031;
        let q = vec![a * 7.0, a * 13.0];
        let hit = cspace_collision::CollisionChecker::collides(&Exact::new(world.clone()), &q);
        (q, hit)
    });
    let map = task_map_from_configurations(world.arm(), r.min, r.max, 40, configs).expect("map");
    assert!(map.sampled() && map.count(TaskClass::Free) > 0);
    let figure = TaskspaceFigure::new(&map, &world).expect("figure");
    assert!(figure.title().contains("sampled"));
    let img = render_rgb(&figure, 400, 400).expect("render");
    assert!(count(&img, palette::rgb(palette::FREE)) > 0);
}

#[test]
fn explore_figure_puts_the_three_panels_side_by_side() {
    let world = scene();
    let r = rect();
    let q = [2.0, 1.0];
    let cmap = cspace_map(&world, 32);
    let tmap = task_map(
        &Exact::new(world.clone()),
        &TaskRequest::new(r.min, r.max, 48).progress(Progress::Hidden),
    )
    .expect("task map");
    let figure = ExploreFigure::new(
        WorkspaceFigure::new(&world, r, &q).expect("workspace"),
        TaskspaceFigure::new(&tmap, &world)
            .expect("task")
            .with_configuration(&q)
            .expect("q"),
        CspaceFigure::new(&cmap)
            .expect("cspace")
            .with_configuration(&q)
            .expect("q"),
    );
    let (w, h) = (1200, 420);
    let img = crate::tests::decode(&render_png(&figure, w, h).expect("png"));
    assert_eq!(img.dimensions(), (w, h));
    let [fw, ft, fc] = figure.frames(w, h).expect("frames");
    assert!(fw.right <= ft.left && ft.right <= fc.left, "panels overlap");
    let ee = world.arm().end_effector(&q).expect("ee");
    assert_eq!(
        pixel(&img, fw.to_pixel(p(0.175, 0.175))),
        palette::rgb(palette::OBSTACLE)
    );
    assert_eq!(
        pixel(&img, fw.to_pixel(ee)),
        palette::rgb(palette::END_EFFECTOR)
    );
    assert_eq!(
        pixel(&img, ft.to_pixel(ee)),
        palette::rgb(palette::END_EFFECTOR)
    );
    check_classes(&img, &ft, &tmap, &world, ee);
    assert_eq!(
        pixel(&img, fc.to_pixel(p(2.0, 1.0))),
        palette::rgb(palette::CONFIGURATION)
    );
    check_cells(&img, &fc, &cmap, Some(p(2.0, 1.0)));
}

#[test]
fn cspace_svg_merges_cells_into_runs() {
    let world = scene();
    let map = cspace_map(&world, 64);
    let figure = CspaceFigure::new(&map).expect("2-D");
    let svg = render_svg(&figure, 400, 400).expect("svg");
    let c = palette::COLLISION;
    let fill = format!("fill=\"#{:02X}{:02X}{:02X}\"", c.0, c.1, c.2);
    let rects = svg
        .lines()
        .filter(|l| l.contains("<rect") && l.contains(&fill))
        .count();
    let frame = figure.frame(400, 400).expect("frame");
    let rows = (frame.bottom - frame.top) as usize;
    // Several runs per pixel row at most (plus the legend swatch), not one per pixel.
    assert!(rects > rows / 2, "{rects} collision rects for {rows} rows");
    assert!(rects < 8 * rows, "{rects} collision rects for {rows} rows");
}
