//! C-space and task-space map benches on the seed scene (issue 3's targets: 1024² under 0.5 ms
//! row-interval and under 2 ms per-cell exact, 4096² row-interval under 3 ms, per-cell tree under
//! 15 ms at 1024²).
//!
//! Also the full 3-D C-space of `scenes/three-link.toml` (issue 11: 256³ under 100 ms).
//!
//! Run: `cargo bench --bench map -- --warm-up-time 1 --measurement-time 3`

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use cspace_collision::{CircleTree, CollisionChecker, Exact, World};
use cspace_map::{MapRequest, Method, Progress, TaskRequest, build_map, cspace_npy, task_map};
use nalgebra::Point2;
use std::hint::black_box;

/// The seed scene (`scenes/seed.toml`, embedded in the binary).
fn seed_world() -> World {
    cspace_scene::Scene::seed().world()
}

/// The three-link scene, `scenes/three-link.toml`.
fn three_link_world() -> World {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/three-link.toml");
    cspace_scene::Scene::load(&path)
        .expect("the three-link scene loads")
        .world()
}

fn bench_group(
    c: &mut Criterion,
    name: &str,
    checker: &dyn CollisionChecker,
    method: Method,
    sizes: &[usize],
) {
    let mut group = c.benchmark_group(name);
    for &n in sizes {
        if n >= 4096 {
            group.sample_size(10);
        }
        let req = MapRequest::new(n).method(method).progress(Progress::Hidden);
        group.bench_with_input(BenchmarkId::from_parameter(n), &req, |b, req| {
            b.iter(|| black_box(build_map(checker, req).expect("map")))
        });
    }
    group.finish();
}

fn maps(c: &mut Criterion) {
    let world = seed_world();
    let exact = Exact::new(world.clone());
    let tree = CircleTree::with_default_depth(world);
    bench_group(
        c,
        "cspace/row-interval",
        &exact,
        Method::RowInterval,
        &[256, 1024, 4096],
    );
    bench_group(
        c,
        "cspace/per-cell-exact",
        &exact,
        Method::PerCell,
        &[256, 1024, 4096],
    );
    bench_group(
        c,
        "cspace/per-cell-tree",
        &tree,
        Method::PerCell,
        &[256, 1024, 4096],
    );

    // The full 3-D C-space of the three-link scene (issue 11: 256³ under 100 ms), alone and
    // with its `.npy` encoding, as `cspace map` writes it.
    let three = three_link_world();
    let exact3 = Exact::new(three);
    let mut group = c.benchmark_group("volume/three-link");
    group.sample_size(10);
    for n in [64, 128, 256] {
        let req = MapRequest::new(n).progress(Progress::Hidden);
        group.bench_with_input(BenchmarkId::new("map", n), &req, |b, req| {
            b.iter(|| black_box(build_map(&exact3, req).expect("volume")))
        });
        group.bench_with_input(BenchmarkId::new("map+npy", n), &req, |b, req| {
            b.iter(|| {
                let map = build_map(&exact3, req).expect("volume");
                black_box(cspace_npy(&map))
            })
        });
    }
    group.finish();

    let mut group = c.benchmark_group("taskspace/exact");
    for w in [256, 512] {
        let req = TaskRequest::new(Point2::new(0.0, 0.0), Point2::new(1.0, 1.0), w)
            .progress(Progress::Hidden);
        group.bench_with_input(BenchmarkId::from_parameter(w), &req, |b, req| {
            b.iter(|| black_box(task_map(&exact, req).expect("task map")))
        });
    }
    group.finish();
}

criterion_group!(benches, maps);
criterion_main!(benches);
