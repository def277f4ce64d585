//! Collision back ends side by side: per configuration check (tree / exact / parry on the seed
//! scene and on the 7-link clutter scene) and per link-obstacle pair (link vs disc, link vs a
//! convex hexagon, against parry's own queries called directly). Figures and ratios are recorded
//! in BENCHMARKS.md ("Collision").
//!
//! Run: `cargo bench --bench collision -- --warm-up-time 1 --measurement-time 3`

use criterion::{Criterion, criterion_group, criterion_main};
use cspace_collision::convert::{identity, to_parry, translation};
use cspace_collision::parry2d_f64::query::intersection_test;
use cspace_collision::parry2d_f64::shape::{Ball, ConvexPolygon, Segment};
use cspace_collision::{
    Circle, CircleTree, CollisionChecker, Exact, Obstacle, Parry, Polygon, World, link_hits,
};
use nalgebra::Point2;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;

/// How many configurations each bench cycles through.
const SAMPLES: usize = 1024;

/// The original study's scene (`scenes/seed.toml`, embedded): base (0.5, 0.5), two 0.25 m
/// links, absolute angles, 3 discs.
fn seed_world() -> World {
    cspace_scene::Scene::seed().world()
}

/// `scenes/clutter7.toml` (the shared benchmark problem): 7 links of 1/14 m from (0.5, 0.5),
/// relative angles, 30 discs.
fn clutter7_world() -> World {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/clutter7.toml");
    cspace_scene::Scene::load(std::path::Path::new(path))
        .expect("scenes/clutter7.toml loads")
        .world()
}

/// A regular hexagon of circumradius 0.1 about (0.5, 0.78), within reach of the seed arm.
fn hexagon() -> Polygon {
    Polygon::new(
        (0..6)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 6.0;
                Point2::new(0.5 + 0.1 * a.cos(), 0.78 + 0.1 * a.sin())
            })
            .collect(),
    )
    .expect("hexagon")
}

fn configurations(world: &World, seed: u64) -> Vec<Vec<f64>> {
    let space = world.arm().joint_space();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..SAMPLES).map(|_| space.sample(&mut rng)).collect()
}

/// Every link of every configuration, as (start, end).
fn segments(world: &World, qs: &[Vec<f64>]) -> Vec<(Point2<f64>, Point2<f64>)> {
    qs.iter()
        .flat_map(|q| world.arm().link_poses(q).map(|l| (l.start, l.end)))
        .collect()
}

fn per_configuration(c: &mut Criterion) {
    for (scene, world) in [("seed", seed_world()), ("clutter7", clutter7_world())] {
        let qs = configurations(&world, 7);
        let backends: [Box<dyn CollisionChecker>; 3] = [
            Box::new(CircleTree::with_default_depth(world.clone())),
            Box::new(Exact::new(world.clone())),
            Box::new(Parry::new(world.clone())),
        ];
        let mut group = c.benchmark_group(format!("config/{scene}"));
        for b in &backends {
            let collisions = qs.iter().filter(|q| b.collides(q)).count();
            eprintln!(
                "config/{scene}/{}: {collisions} of {SAMPLES} collide",
                b.name()
            );
            let mut i = 0;
            group.bench_function(b.name(), |bench| {
                bench.iter(|| {
                    i = (i + 1) % SAMPLES;
                    b.collides(black_box(&qs[i]))
                })
            });
        }
        group.finish();
    }
}

/// Forward kinematics alone (every link placed, the end points summed), the floor under every
/// per-configuration check: on the seed scene, two `sin_cos` and a few multiply-adds.
fn kinematics(c: &mut Criterion) {
    let world = seed_world();
    let qs = configurations(&world, 7);
    let arm = world.arm();
    let mut i = 0;
    c.bench_function("config/seed/kinematics", |bench| {
        bench.iter(|| {
            i = (i + 1) % SAMPLES;
            arm.link_poses(black_box(&qs[i]))
                .fold(0.0, |acc, l| acc + l.end.x + l.end.y)
        })
    });
}

fn per_pair(c: &mut Criterion) {
    let world = seed_world();
    let qs = configurations(&world, 11);
    let segs = segments(&world, &qs);
    // Every (link, disc) pair of the sampled configurations, cycled through.
    let discs: Vec<Circle> = world
        .obstacles()
        .iter()
        .filter_map(|o| match o {
            Obstacle::Circle(c) => Some(*c),
            Obstacle::Polygon(_) | Obstacle::Points(_) => None,
        })
        .collect();
    let pairs: Vec<(Point2<f64>, Point2<f64>, usize)> = segs
        .iter()
        .flat_map(|&(a, b)| (0..discs.len()).map(move |o| (a, b, o)))
        .collect();
    // A power of two, so that cycling through them costs a mask, not a division.
    let n = pairs.len().next_power_of_two() / 2;
    let pairs = &pairs[..n];
    let tree = CircleTree::with_default_depth(world.clone());
    let exact = Exact::new(world.clone());
    let parry = Parry::new(world.clone());
    let hits = pairs
        .iter()
        .filter(|&&(a, b, o)| exact.link_hits(a, b, o))
        .count();
    let tree_hits = pairs
        .iter()
        .filter(|&&(a, b, o)| tree.link_hits(a, b, o))
        .count();
    let root = CircleTree::new(world.clone(), 1).expect("depth 1");
    let root_hits = pairs
        .iter()
        .filter(|&&(a, b, o)| root.link_hits(a, b, o))
        .count();
    eprintln!(
        "pair/disc: {n} pairs, {hits} touch (exact), tree {tree_hits}, tree root circle {root_hits}"
    );
    let balls: Vec<(Ball, _)> = discs
        .iter()
        .map(|d| (Ball::new(d.radius), translation(d.center)))
        .collect();

    let mut group = c.benchmark_group("pair/link-disc");
    let mut i = 0;
    // The harness alone: step the index, load the pair, return something from it.
    group.bench_function("harness", |bench| {
        bench.iter(|| {
            i = (i + 1) & (n - 1);
            let (a, b, o) = pairs[i];
            black_box(a).x + black_box(b).y + o as f64
        })
    });
    let root_only = CircleTree::new(world.clone(), 1).expect("depth 1");
    group.bench_function("tree-depth1", |bench| {
        bench.iter(|| {
            i = (i + 1) & (n - 1);
            let (a, b, o) = pairs[i];
            root_only.link_hits(black_box(a), black_box(b), o)
        })
    });
    group.bench_function("tree", |bench| {
        bench.iter(|| {
            i = (i + 1) & (n - 1);
            let (a, b, o) = pairs[i];
            tree.link_hits(black_box(a), black_box(b), o)
        })
    });
    group.bench_function("exact-closed-form", |bench| {
        bench.iter(|| {
            i = (i + 1) & (n - 1);
            let (a, b, o) = pairs[i];
            link_hits(black_box(a), black_box(b), 0.0, &discs[o])
        })
    });
    group.bench_function("exact-backend", |bench| {
        bench.iter(|| {
            i = (i + 1) & (n - 1);
            let (a, b, o) = pairs[i];
            exact.link_hits(black_box(a), black_box(b), o)
        })
    });
    group.bench_function("parry-intersection_test", |bench| {
        let id = identity();
        bench.iter(|| {
            i = (i + 1) & (n - 1);
            let (a, b, o) = pairs[i];
            let segment = Segment::new(to_parry(black_box(a)), to_parry(black_box(b)));
            let (ball, pose) = &balls[o];
            intersection_test(&id, &segment, pose, ball).is_ok_and(|r| r.intersecting)
        })
    });
    group.bench_function("parry-backend", |bench| {
        bench.iter(|| {
            i = (i + 1) & (n - 1);
            let (a, b, o) = pairs[i];
            parry.link_hits(black_box(a), black_box(b), o)
        })
    });
    group.finish();

    // Link vs a convex hexagon.
    let hex = hexagon();
    let hex_world = World::new(world.arm().clone(), vec![Obstacle::Polygon(hex.clone())]);
    let tree = CircleTree::with_default_depth(hex_world.clone());
    let exact = Exact::new(hex_world.clone());
    let parry = Parry::new(hex_world);
    let m = segs.len();
    assert!(m.is_power_of_two());
    let hits = segs
        .iter()
        .filter(|&&(a, b)| exact.link_hits(a, b, 0))
        .count();
    let tree_hits = segs
        .iter()
        .filter(|&&(a, b)| tree.link_hits(a, b, 0))
        .count();
    eprintln!("pair/hexagon: {m} links, {hits} touch (exact), tree {tree_hits}");
    let convex =
        ConvexPolygon::from_convex_polyline(hex.vertices().iter().map(|&p| to_parry(p)).collect())
            .expect("convex hexagon");
    let mut group = c.benchmark_group("pair/link-hexagon");
    let mut i = 0;
    group.bench_function("tree", |bench| {
        bench.iter(|| {
            i = (i + 1) & (m - 1);
            let (a, b) = segs[i];
            tree.link_hits(black_box(a), black_box(b), 0)
        })
    });
    group.bench_function("exact-backend", |bench| {
        bench.iter(|| {
            i = (i + 1) & (m - 1);
            let (a, b) = segs[i];
            exact.link_hits(black_box(a), black_box(b), 0)
        })
    });
    group.bench_function("parry-intersection_test", |bench| {
        let id = identity();
        bench.iter(|| {
            i = (i + 1) & (m - 1);
            let (a, b) = segs[i];
            let segment = Segment::new(to_parry(black_box(a)), to_parry(black_box(b)));
            intersection_test(&id, &segment, &id, &convex).is_ok_and(|r| r.intersecting)
        })
    });
    group.bench_function("parry-backend", |bench| {
        bench.iter(|| {
            i = (i + 1) & (m - 1);
            let (a, b) = segs[i];
            parry.link_hits(black_box(a), black_box(b), 0)
        })
    });
    // What the tree pays per circle that reaches the hexagon's edge band: parry's ball vs
    // convex polygon (a GJK point projection), here with the links' level-2 circles.
    let balls: Vec<(Point2<f64>, f64)> = segs
        .iter()
        .map(|&(a, b)| (a + (b - a) * 0.375, 0.25 * 0.125))
        .collect();
    group.bench_function("parry-ball-vs-hexagon", |bench| {
        let id = identity();
        bench.iter(|| {
            i = (i + 1) & (m - 1);
            let (c, r) = balls[i];
            let ball = Ball::new(r);
            intersection_test(&translation(black_box(c)), &ball, &id, &convex)
                .is_ok_and(|r| r.intersecting)
        })
    });
    group.finish();
}

criterion_group!(benches, per_configuration, kinematics, per_pair);
criterion_main!(benches);
