//! Rendering times of the figures at the sizes the CLI writes them.
//!
//! `cargo bench -p cspace-plot --bench figures`

use criterion::{Criterion, criterion_group, criterion_main};
use cspace_arm::{AngleConvention, PlanarArm};
use cspace_collision::{Circle, Exact, Obstacle, World};
use cspace_map::{MapRequest, Progress, TaskRequest, build_map, task_map};
use cspace_plot::{
    CspaceFigure, CspacePathFigure, GifOptions, TaskspaceFigure, WorkspaceFigure,
    WorkspacePathFigure, WorkspaceRect, path_gif, render_png, render_svg,
};
use cspace_prm::{Goal, PlanRequest, PrmParams, plan};
use nalgebra::Point2;
use std::f64::consts::{FRAC_PI_2, PI};
use std::hint::black_box;

fn world() -> World {
    let p = Point2::new;
    // The original study's problem (absolute angles, three discs).
    let arm = PlanarArm::new(p(0.5, 0.5), vec![0.25, 0.25])
        .expect("arm")
        .with_convention(AngleConvention::Absolute);
    let discs = [
        ((0.1913, 0.6968), 0.0940),
        ((0.3439, 0.2629), 0.0619),
        ((0.8486, 0.5216), 0.1002),
    ];
    let obstacles = discs
        .iter()
        .map(|&((x, y), r)| Obstacle::Circle(Circle::new(p(x, y), r).expect("disc")))
        .collect();
    World::new(arm, obstacles)
}

fn figures(c: &mut Criterion) {
    let world = world();
    let exact = Exact::new(world.clone());
    let rect = WorkspaceRect::new(Point2::new(0.0, 0.0), Point2::new(1.0, 1.0)).expect("rect");
    let q = [1.0, 2.0];
    let map = build_map(&exact, &MapRequest::new(1024).progress(Progress::Hidden)).expect("map");
    let task = task_map(
        &exact,
        &TaskRequest::new(rect.min, rect.max, 512).progress(Progress::Hidden),
    )
    .expect("task map");
    let params = PrmParams {
        samples: 5000,
        seed: 1,
        ..PrmParams::default()
    };
    let planned = plan(
        &exact,
        &[FRAC_PI_2, FRAC_PI_2],
        &Goal::Config(vec![PI, PI]),
        &PlanRequest::from(params),
    )
    .expect("plan");

    let mut g = c.benchmark_group("figures");
    g.sample_size(10);
    let ws = WorkspaceFigure::new(&world, rect, &q).expect("figure");
    g.bench_function("workspace png 800²", |b| {
        b.iter(|| render_png(black_box(&ws), 800, 800).expect("png"))
    });
    let cs = CspaceFigure::new(&map)
        .expect("figure")
        .with_configuration(&q)
        .expect("q");
    g.bench_function("cspace png 800² (1024² map)", |b| {
        b.iter(|| render_png(black_box(&cs), 800, 800).expect("png"))
    });
    g.bench_function("cspace svg 800² (1024² map)", |b| {
        b.iter(|| render_svg(black_box(&cs), 800, 800).expect("svg"))
    });
    let ts = TaskspaceFigure::new(&task, &world)
        .expect("figure")
        .with_configuration(&q)
        .expect("q");
    g.bench_function("taskspace png 800² (512² map)", |b| {
        b.iter(|| render_png(black_box(&ts), 800, 800).expect("png"))
    });
    let cp = CspacePathFigure::new(&map, &planned.path)
        .expect("figure")
        .with_roadmap(planned.roadmap.as_ref().expect("a roadmap"))
        .expect("roadmap");
    g.bench_function("cspace-path png 820×760 (5000-node roadmap)", |b| {
        b.iter(|| render_png(black_box(&cp), 820, 760).expect("png"))
    });
    let wp = WorkspacePathFigure::new(&world, rect, &planned.path).expect("figure");
    g.bench_function("workspace-path png 800²", |b| {
        b.iter(|| render_png(black_box(&wp), 800, 800).expect("png"))
    });
    g.bench_function("path gif 640×320, 100 frames", |b| {
        b.iter(|| path_gif(&world, rect, &map, &planned.path, &GifOptions::default()).expect("gif"))
    });
    g.finish();
}

criterion_group!(benches, figures);
criterion_main!(benches);
