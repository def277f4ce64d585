//! The batch entry point against one configuration at a time: `collides_batch` gives the
//! verdicts of `collides` bit for bit, on random configurations and on configurations within
//! a hair (far below 1e-9 m) of contact, for every back end with a batch path and every lane
//! width, and the back ends without one (polygons, point sets, self-collision, parry) still
//! answer through the scalar fallback.

use crate::{
    BatchKernel, Circle, CircleTree, CollisionChecker, Exact, Obstacle, Parry, Polygon, World,
};
use cspace_arm::{AngleConvention, PlanarArm};
use nalgebra::Point2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// A scene file of `scenes/` as a world (arm and discs only, as the benchmark scenes are).
fn scene(text: &str) -> World {
    let v: toml::Table = text.parse().expect("scene TOML");
    let arm = &v["arm"];
    let base = arm["base"].as_array().expect("base");
    let base = Point2::new(
        base[0].as_float().expect("x"),
        base[1].as_float().expect("y"),
    );
    let links: Vec<f64> = arm["links"]
        .as_array()
        .expect("links")
        .iter()
        .map(|l| l.as_float().expect("length"))
        .collect();
    let mut a = PlanarArm::new(base, links).expect("arm");
    if arm.get("angles").and_then(|s| s.as_str()) == Some("absolute") {
        a = a.with_convention(AngleConvention::Absolute);
    }
    let obstacles = v["obstacles"]
        .as_array()
        .expect("obstacles")
        .iter()
        .map(|o| {
            let c = &o["circle"];
            let center = c["center"].as_array().expect("center");
            Obstacle::Circle(
                Circle::new(
                    Point2::new(
                        center[0].as_float().expect("x"),
                        center[1].as_float().expect("y"),
                    ),
                    c["radius"].as_float().expect("radius"),
                )
                .expect("disc"),
            )
        })
        .collect();
    World::new(a, obstacles)
}

/// The benchmark scenes, read from the workspace's `scenes/` (this unit test runs in the
/// workspace; the published crate does not carry them).
fn scenes() -> Vec<(&'static str, World)> {
    ["seed", "seed-relative", "clutter7"]
        .into_iter()
        .map(|name| {
            let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join(format!("../../scenes/{name}.toml"));
            let text = std::fs::read_to_string(&file)
                .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
            (name, scene(&text))
        })
        .collect()
}

/// A random world of discs: 1 to 12 links (past `FAST_LINKS` too), 1 to 32 discs, either
/// convention, segments or capsules.
fn random_world(rng: &mut ChaCha8Rng) -> World {
    let dof = rng.random_range(1..=12);
    let base = Point2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
    let links: Vec<f64> = (0..dof).map(|_| rng.random_range(0.05..0.5)).collect();
    let reach: f64 = links.iter().sum();
    let mut arm = PlanarArm::new(base, links).expect("arm");
    if rng.random_bool(0.5) {
        arm = arm.with_convention(AngleConvention::Absolute);
    }
    if rng.random_bool(0.3) {
        arm = arm
            .with_link_radius(rng.random_range(0.0..0.05))
            .expect("radius");
    }
    let discs = (0..rng.random_range(1..=32))
        .map(|_| {
            let r = rng.random_range(0.3..1.2) * reach;
            let a = rng.random_range(0.0..2.0 * PI);
            let center = base + nalgebra::Vector2::new(a.cos(), a.sin()) * r;
            Obstacle::Circle(Circle::new(center, rng.random_range(0.01..0.2)).expect("disc"))
        })
        .collect();
    World::new(arm, discs)
}

/// `count` configurations of `checker`'s arm, row-major: about half uniform in `[−2π, 2π]`,
/// the rest on the checker's own contact boundary (a bisection between a free and a colliding
/// configuration down to 1e-15 of the segment, both sides kept, some nudged by ±1e-13 rad), a
/// few with huge or non-finite angles.
fn configs(checker: &dyn CollisionChecker, count: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let dof = checker.world().arm().dof();
    let mut out = Vec::with_capacity(count * dof);
    let random = |rng: &mut ChaCha8Rng| -> Vec<f64> {
        (0..dof)
            .map(|_| rng.random_range(-2.0 * PI..2.0 * PI))
            .collect()
    };
    let mut n = 0;
    while n < count {
        let roll = rng.random_range(0..100);
        if roll < 2 {
            let mut q = random(rng);
            let k = rng.random_range(0..dof);
            q[k] = [1.0e7, -3.0e9, f64::NAN, f64::INFINITY][rng.random_range(0..4)];
            out.extend(q);
            n += 1;
            continue;
        }
        let a = random(rng);
        if roll < 50 {
            out.extend(a);
            n += 1;
            continue;
        }
        let b = random(rng);
        let at = |t: f64| -> Vec<f64> { a.iter().zip(&b).map(|(x, y)| x + t * (y - x)).collect() };
        let (ha, hb) = (checker.collides(&a), checker.collides(&b));
        if ha == hb {
            out.extend(a);
            n += 1;
            continue;
        }
        let (lo, hi) = contact_bisection(checker, &at, ha);
        for t in [lo, hi] {
            let mut q = at(t);
            if rng.random_bool(0.3) {
                let k = rng.random_range(0..dof);
                q[k] += if rng.random_bool(0.5) { 1e-13 } else { -1e-13 };
            }
            out.extend(q);
            n += 1;
        }
    }
    out.truncate(count * dof);
    out
}

/// A back end's batch path by a given compiled kernel: configurations, verdicts, kernel.
type ByLanes<'a> = &'a dyn Fn(&[f64], &mut [bool], BatchKernel);

/// Every compiled kernel: `wide` lanes of 2, 4, 8, plain lanes of 4 and 8 compiled for the
/// build's target and for AVX2 (the AVX2 copy runs where the processor has it, as
/// `collides_batch` does; elsewhere it is the portable copy), and the dispatched one.
const KERNELS: [BatchKernel; 8] = [
    BatchKernel::Wide(2),
    BatchKernel::Wide(4),
    BatchKernel::Wide(8),
    BatchKernel::Flat(4),
    BatchKernel::Flat(8),
    BatchKernel::Avx2(4),
    BatchKernel::Avx2(8),
    BatchKernel::Best,
];

/// Asserts that `collides_batch` (and every compiled kernel) gives `collides` on `qs`, naming
/// the first disagreement.
fn agree(checker: &dyn CollisionChecker, lanes: ByLanes, qs: &[f64]) {
    let dof = checker.world().arm().dof();
    let n = qs.len() / dof;
    let scalar: Vec<bool> = qs.chunks_exact(dof).map(|q| checker.collides(q)).collect();
    let mut batch = vec![false; n];
    checker.collides_batch(qs, &mut batch);
    for w in KERNELS {
        let mut by_w = vec![false; n];
        lanes(qs, &mut by_w, w);
        if let Some(i) = (0..n).find(|&i| by_w[i] != scalar[i]) {
            panic!(
                "{}: kernel {w:?} says {} for {:?}, collides says {}",
                checker.name(),
                by_w[i],
                &qs[i * dof..(i + 1) * dof],
                scalar[i]
            );
        }
    }
    if let Some(i) = (0..n).find(|&i| batch[i] != scalar[i]) {
        panic!(
            "{}: collides_batch says {} for {:?}, collides says {}",
            checker.name(),
            batch[i],
            &qs[i * dof..(i + 1) * dof],
            scalar[i]
        );
    }
}

/// Every batch back end of `world`: exact and the tree at depths 1, 2, 4 (the default), 5 and
/// 7 (past the scan of leaves: the descent).
fn check_world(world: &World, count: usize, rng: &mut ChaCha8Rng) -> usize {
    let exact = Exact::new(world.clone());
    assert!(exact.batches());
    let qs = configs(&exact, count, rng);
    agree(&exact, &|q, o, w| exact.collides_batch_kernel(q, o, w), &qs);
    let mut compared = qs.len() / world.arm().dof();
    for depth in [1, 2, 4, 5, 7] {
        let tree = CircleTree::new(world.clone(), depth).expect("depth");
        assert!(tree.batches());
        let qs = configs(&tree, count, rng);
        agree(&tree, &|q, o, w| tree.collides_batch_kernel(q, o, w), &qs);
        compared += qs.len() / world.arm().dof();
    }
    compared
}

#[test]
fn batch_verdicts_are_the_scalar_ones_on_the_benchmark_scenes() {
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    for (_, world) in scenes() {
        check_world(&world, 4_000, &mut rng);
    }
}

#[test]
fn batch_verdicts_are_the_scalar_ones_in_random_worlds() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..60 {
        let world = random_world(&mut rng);
        check_world(&world, 300, &mut rng);
    }
}

/// The contact boundary along `at(t)`, `t` in `[0, 1]`, from an end whose verdict is `ha` (the
/// other end's differs), by bisection down to 1e-15: `(lo, hi)`, `at(lo)` with verdict `ha`
/// and `at(hi)` with the other one.
fn contact_bisection(
    checker: &dyn CollisionChecker,
    at: &dyn Fn(f64) -> Vec<f64>,
    ha: bool,
) -> (f64, f64) {
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    while hi - lo > 1e-15 {
        let m = 0.5 * (lo + hi);
        if checker.collides(&at(m)) == ha {
            lo = m;
        } else {
            hi = m;
        }
    }
    (lo, hi)
}

/// A random segment of configuration space, `(start, displacement)`: the start's angles in
/// (−2π, 2π), the displacement `span · u` with `u` uniform in (−1, 1) per joint and spans of
/// every length from 1e-12 rad to 4 rad (half of them 0.05 to 4 rad).
fn random_segment(dof: usize, rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>) {
    let a: Vec<f64> = (0..dof)
        .map(|_| rng.random_range(-2.0 * PI..2.0 * PI))
        .collect();
    let span = if rng.random_bool(0.5) {
        rng.random_range(0.05..4.0)
    } else {
        10f64.powf(rng.random_range(-12.0..0.6))
    };
    let d = (0..dof)
        .map(|_| span * rng.random_range(-1.0..1.0))
        .collect();
    (a, d)
}

/// `count` configurations in lane groups of [`crate::LANES`] that each lie along one edge, as
/// a rake's rounds do (the case the batch kernels' box culling is tight for: the lanes of a
/// group are close, and a disc sits at the edge of their box): edges of every length from
/// 1e-12 rad to 4 rad (half of them 0.05 to 4 rad), the lanes at bisection points (½, ¼, ¾,
/// ⅛, …) or, for about half the edges, packed around the edge's contact boundary (found by
/// [`contact_bisection`], the lanes 1e-15 to 1e-9 of the edge apart on both sides of it).
fn edge_configs(checker: &dyn CollisionChecker, count: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let dof = checker.world().arm().dof();
    let lanes = crate::LANES;
    let mut out = Vec::with_capacity(count * dof);
    while out.len() < count * dof {
        let (a, d) = random_segment(dof, rng);
        let b: Vec<f64> = a.iter().zip(&d).map(|(x, dx)| x + dx).collect();
        let at = |t: f64| -> Vec<f64> { a.iter().zip(&b).map(|(x, y)| x + t * (y - x)).collect() };
        let (ha, hb) = (checker.collides(&a), checker.collides(&b));
        if ha != hb && rng.random_bool(0.8) {
            let (lo, _) = contact_bisection(checker, &at, ha);
            let gap = 10f64.powf(rng.random_range(-15.0..-9.0));
            for lane in 0..lanes {
                let k = lane as f64 - (lanes / 2) as f64;
                out.extend(at(lo + k * gap));
            }
            continue;
        }
        let mut t = vec![0.5];
        let mut step = 0.25;
        while t.len() < lanes {
            let mut k = step;
            while k < 1.0 && t.len() < lanes {
                t.push(k);
                k += 2.0 * step;
            }
            step /= 2.0;
        }
        for t in t {
            out.extend(at(t));
        }
    }
    out.truncate(count * dof);
    out
}

/// Rake-like batches (see [`edge_configs`]) agree with `collides` on every kernel, exact and
/// the tree, on the benchmark scenes and in random worlds.
#[test]
fn batch_verdicts_are_the_scalar_ones_along_edges() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    let mut worlds: Vec<(World, usize)> = scenes().into_iter().map(|(_, w)| (w, 4_000)).collect();
    worlds.extend((0..40).map(|_| (random_world(&mut rng), 400)));
    let mut near = 0;
    for (world, count) in &worlds {
        let count = *count;
        let exact = Exact::new(world.clone());
        let qs = edge_configs(&exact, count, &mut rng);
        near += qs
            .chunks_exact(world.arm().dof())
            .filter(|q| !exact.collides(q) && exact.clearance(q) < 1e-9)
            .count();
        agree(&exact, &|q, o, w| exact.collides_batch_kernel(q, o, w), &qs);
        let tree = CircleTree::with_default_depth(world.clone());
        let qs = edge_configs(&tree, count / 2, &mut rng);
        agree(&tree, &|q, o, w| tree.collides_batch_kernel(q, o, w), &qs);
    }
    // The near-contact lanes are there: free configurations within a nanometre of contact.
    assert!(near > 500, "{near}");
}

/// Near-contact configurations really are near contact: the exact clearance of the free side
/// of a bisected pair is below 1e-9 m.
#[test]
fn near_contact_configurations_are_within_a_nanometre() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let world = scenes().remove(2).1;
    let exact = Exact::new(world);
    let qs = configs(&exact, 2_000, &mut rng);
    let near = qs
        .chunks_exact(7)
        .filter(|q| q.iter().all(|x| x.is_finite()) && !exact.collides(q))
        .filter(|q| exact.clearance(q) < 1e-9)
        .count();
    assert!(near > 200, "{near} of 2000 within 1e-9 m of contact");
}

/// Worlds without a batch path answer through the scalar fallback, the same verdicts.
#[test]
fn worlds_without_a_batch_path_fall_back() {
    let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.2, 0.15]).expect("arm");
    let square = Polygon::new(vec![
        Point2::new(0.7, 0.7),
        Point2::new(0.9, 0.7),
        Point2::new(0.9, 0.9),
        Point2::new(0.7, 0.9),
    ])
    .expect("square");
    let disc = Obstacle::Circle(Circle::new(Point2::new(0.2, 0.5), 0.1).expect("disc"));
    let polygons = World::new(arm.clone(), vec![Obstacle::Polygon(square), disc.clone()]);
    let selfish = World::new(arm.clone(), vec![disc.clone()]).with_self_collision(true);
    let many = World::new(
        arm,
        (0..40)
            .map(|i| {
                let a = i as f64 * 0.157;
                Obstacle::Circle(
                    Circle::new(Point2::new(0.5 + 0.5 * a.cos(), 0.5 + 0.5 * a.sin()), 0.02)
                        .expect("disc"),
                )
            })
            .collect(),
    );
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for world in [polygons, selfish, many] {
        let checkers: Vec<Box<dyn CollisionChecker>> = vec![
            Box::new(Exact::new(world.clone())),
            Box::new(CircleTree::with_default_depth(world.clone())),
            Box::new(Parry::new(world.clone())),
        ];
        for c in &checkers {
            assert!(!c.batches(), "{}", c.name());
            let qs = configs(c.as_ref(), 500, &mut rng);
            agree(c.as_ref(), &|q, o, _| c.collides_batch(q, o), &qs);
        }
    }
}

/// The entry point's contract at the edges: a partial last group, fewer verdicts than
/// configurations, a ragged tail of angles.
#[test]
fn batch_sizes_and_leftovers() {
    let world = scenes().remove(0).1;
    let exact = Exact::new(world);
    let qs: Vec<f64> = (0..11)
        .flat_map(|i| [i as f64 * 0.6, 1.0 - i as f64])
        .collect();
    let want: Vec<bool> = qs.chunks_exact(2).map(|q| exact.collides(q)).collect();
    assert!(want.iter().any(|&h| h) && want.iter().any(|&h| !h));
    for n in 0..=11 {
        let mut out = vec![false; n];
        exact.collides_batch(&qs, &mut out);
        assert_eq!(out, want[..n]);
    }
    // 5.5 configurations: the half is ignored; the extra verdict slots are left alone.
    let mut out = vec![true; 8];
    exact.collides_batch(&qs[..11], &mut out);
    assert_eq!(out[..5], want[..5]);
    assert!(out[5..].iter().all(|&v| v));
}

/// 10⁶ configurations per benchmark scene (half of them on the contact boundary) on every
/// batch back end: `cargo test --release -p cspace-collide batch_million -- --ignored
/// --nocapture`.
#[test]
#[ignore = "10^6 configurations per scene and back end: run by hand"]
fn batch_million_per_scene() {
    let mut rng = ChaCha8Rng::seed_from_u64(1_000_000);
    for (name, world) in scenes() {
        let n = check_world(&world, 1_000_000, &mut rng);
        println!("{name}: {n} configurations agree (exact and the tree at depths 1, 2, 4, 5, 7)");
    }
}

/// The AVX2 kernel is chosen exactly where the processor has x86-64-v3's AVX2 and FMA (std's
/// own detection agrees with pulp's), and the dispatched kernel gives the same verdicts as the
/// portable one on a mixed batch whatever was chosen.
#[test]
fn the_avx2_kernel_is_chosen_by_the_processor() {
    #[cfg(target_arch = "x86_64")]
    if crate::avx2_batches() {
        assert!(std::arch::is_x86_feature_detected!("avx2"));
        assert!(std::arch::is_x86_feature_detected!("fma"));
    } else {
        assert!(
            !(std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
                && std::arch::is_x86_feature_detected!("bmi2")
                && std::arch::is_x86_feature_detected!("lzcnt")
                && std::arch::is_x86_feature_detected!("movbe"))
        );
    }
    #[cfg(not(target_arch = "x86_64"))]
    assert!(!crate::avx2_batches());
    let world = scenes().remove(2).1;
    let exact = Exact::new(world);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let qs = configs(&exact, 1_000, &mut rng);
    let n = qs.len() / 7;
    let (mut best, mut portable) = (vec![false; n], vec![true; n]);
    exact.collides_batch_kernel(&qs, &mut best, BatchKernel::Best);
    exact.collides_batch_kernel(&qs, &mut portable, BatchKernel::Wide(8));
    assert_eq!(best, portable);
    assert!(best.iter().any(|&h| h) && best.iter().any(|&h| !h));
}

/// The `f32` prefilter's operations to test: the arrays, and the explicit AVX2 ones where the
/// processor has them.
fn filter_ops() -> (crate::filter::Plain, Option<crate::filter::Avx>) {
    #[cfg(target_arch = "x86_64")]
    let avx = pulp::x86::V3::try_new().map(crate::filter::Avx);
    #[cfg(not(target_arch = "x86_64"))]
    let avx = None;
    (crate::filter::Plain, avx)
}

/// `world` moved by `shift` (base and discs): the same problem at large coordinates.
fn shifted(world: &World, shift: f64) -> World {
    let arm = world.arm();
    let mut moved = PlanarArm::new(
        arm.base() + nalgebra::Vector2::new(shift, shift),
        arm.links().to_vec(),
    )
    .expect("arm")
    .with_convention(arm.convention());
    if arm.link_radius() > 0.0 {
        moved = moved.with_link_radius(arm.link_radius()).expect("radius");
    }
    let discs = world
        .obstacles()
        .iter()
        .map(|o| match o {
            Obstacle::Circle(c) => Obstacle::Circle(
                Circle::new(c.center + nalgebra::Vector2::new(shift, shift), c.radius)
                    .expect("disc"),
            ),
            other => other.clone(),
        })
        .collect();
    World::new(moved, discs)
}

/// The worlds the filter's bound is tested on: the benchmark scenes, the seed scene moved to
/// coordinates near 1000, and a few random worlds.
fn filter_worlds() -> Vec<(String, World)> {
    let mut worlds: Vec<(String, World)> = scenes()
        .into_iter()
        .map(|(n, w)| (n.to_string(), w))
        .collect();
    worlds.push(("seed at 1000".into(), shifted(&worlds[0].1, 1000.0)));
    worlds.push(("clutter7 at -700".into(), shifted(&worlds[2].1, -700.0)));
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    worlds.extend((0..6).map(|i| (format!("random {i}"), random_world(&mut rng))));
    worlds
}

/// The signed `f64` distances `d − ρ` of every (link, disc) pair of `q`: `(link, disc, d − ρ)`.
fn pair_distances(world: &World, q: &[f64]) -> Vec<(usize, usize, f64)> {
    let arm = world.arm();
    let mut out = Vec::new();
    for link in arm.link_poses(q) {
        for (i, o) in world.obstacles().iter().enumerate() {
            if let Obstacle::Circle(c) = o {
                let d2 =
                    crate::geometry::segment_point_distance_squared(link.start, link.end, c.center);
                out.push((link.index, i, d2.sqrt() - c.radius - arm.link_radius()));
            }
        }
    }
    out
}

/// The bound is conservative with room: over random and near-contact configurations (the
/// angles the filter takes), the largest difference between the `f32` distance of a (link,
/// disc) pair and the `f64` one stays below `B / 4` (so a bound four times too tight fails),
/// with both kernels' operations, and at large coordinates too.
#[test]
fn the_f32_filter_bound_holds_with_room() {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let (plain, avx) = filter_ops();
    for (name, world) in filter_worlds() {
        let exact = Exact::new(world.clone());
        let filter = exact.filter().expect("the filter applies");
        let bound = filter.bound();
        let dof = world.arm().dof();
        let arm = world.arm();
        let reaches: Vec<f64> = world
            .obstacles()
            .iter()
            .map(|o| match o {
                Obstacle::Circle(c) => c.radius + arm.link_radius(),
                _ => f64::NAN,
            })
            .collect();
        let qs = configs(&exact, 3_000, &mut rng);
        let (mut worst, mut pairs) = (0.0f64, 0usize);
        for q in qs.chunks_exact(dof) {
            if !q.iter().all(|x| x.abs() < crate::filter::ANGLE_MAX) {
                continue;
            }
            let group: Vec<f64> = (0..8).flat_map(|_| q.iter().copied()).collect();
            let exact_pairs = pair_distances(&world, q);
            let mut check = |found: Vec<(usize, usize, f32)>| {
                assert!(!found.is_empty() || world.obstacles().is_empty());
                for (link, disc, d2) in found {
                    let (_, _, want) = exact_pairs
                        .iter()
                        .find(|p| p.0 == link && p.1 == disc)
                        .copied()
                        .expect("pair");
                    let got = f64::from(d2).sqrt() - reaches[disc];
                    worst = worst.max((got - want).abs());
                    pairs += 1;
                }
            };
            check(filter.pairs(plain, dof, &group));
            if let Some(avx) = avx {
                check(filter.pairs(avx, dof, &group));
            }
        }
        assert!(pairs > 1000, "{name}: {pairs} pairs");
        println!(
            "{name}: worst |f32 − f64| {worst:.2e} m = B / {:.0} over {pairs} pairs",
            bound / worst
        );
        assert!(
            worst < bound / 4.0,
            "{name}: worst |f32 − f64| {worst:e} m against B = {bound:e} m"
        );
        // And the bound is not absurdly loose either (it is 2x the derived one).
        assert!(worst > bound / 1e4, "{name}: worst {worst:e}, B {bound:e}");
    }
}

/// The smallest signed `f64` distance of `world`'s pairs at `q`.
fn signed_clearance(world: &World, q: &[f64]) -> f64 {
    pair_distances(world, q)
        .iter()
        .map(|p| p.2)
        .fold(f64::INFINITY, f64::min)
}

/// Along a segment from a configuration `a` whose [`signed_clearance`] exceeds `target` to a
/// colliding one `b`, the point where it is `target` (bisection).
fn at_clearance(world: &World, a: &[f64], b: &[f64], target: f64) -> Vec<f64> {
    let at = |t: f64| -> Vec<f64> { a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect() };
    let s = |q: &[f64]| signed_clearance(world, q);
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..80 {
        let m = 0.5 * (lo + hi);
        if s(&at(m)) > target {
            lo = m;
        } else {
            hi = m;
        }
    }
    at(lo)
}

/// Lanes placed within the band `(−B, B)` of contact (at `±B/2`) are left to the `f64` path;
/// lanes beyond it (at `±3B/2`) are decided, and as `collides` decides them; both kernels'
/// operations, on the benchmark scenes and at large coordinates.
#[test]
fn the_f32_filter_leaves_the_band_to_f64() {
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    let (plain, avx) = filter_ops();
    let (mut inside, mut outside) = (0, 0);
    for (name, world) in filter_worlds() {
        let exact = Exact::new(world.clone());
        let filter = exact.filter().expect("the filter applies");
        let bound = filter.bound();
        let dof = world.arm().dof();
        let (mut placed, mut tries) = (0, 0);
        // Pairs of a configuration at least 2B free and one at least 2B deep (not every world
        // has many: the tries are bounded).
        while placed < 30 && tries < 20_000 {
            tries += 1;
            let a: Vec<f64> = (0..dof).map(|_| rng.random_range(-PI..PI)).collect();
            let b: Vec<f64> = (0..dof).map(|_| rng.random_range(-PI..PI)).collect();
            if signed_clearance(&world, &a) < 2.0 * bound
                || signed_clearance(&world, &b) > -2.0 * bound
            {
                continue;
            }
            placed += 1;
            for (k, undecided) in [(0.5, true), (-0.5, true), (1.5, false), (-1.5, false)] {
                let q = at_clearance(&world, &a, &b, k * bound);
                let placed_at = signed_clearance(&world, &q);
                assert!(
                    (placed_at - k * bound).abs() < bound / 100.0,
                    "{name}: {placed_at:e}"
                );
                let group: Vec<f64> = (0..8).flat_map(|_| q.iter().copied()).collect();
                let mut decide = |bits: (u32, u32)| {
                    let (hit, unsure) = (bits.0 & 1 == 1, bits.1 & 1 == 1);
                    if undecided {
                        assert!(unsure, "{name}: {q:?} at {k} B decided");
                        inside += 1;
                    } else if k > 0.0 {
                        // Free of every pair by more than B: decided free.
                        assert!(!unsure && !hit, "{name}: {q:?} at {k} B not decided free");
                        assert!(!exact.collides(&q));
                        outside += 1;
                    } else {
                        // Some pair is deeper than B: a certain contact, as collides says.
                        assert!(hit && !unsure, "{name}: {q:?} at {k} B not a certain hit");
                        assert!(exact.collides(&q));
                        outside += 1;
                    }
                };
                decide(filter.decide(plain, dof, &group));
                if let Some(avx) = avx {
                    decide(filter.decide(avx, dof, &group));
                }
            }
        }
    }
    assert!(inside > 500 && outside > 500, "{inside} {outside}");
}

/// The filtered batch and the `f64` kernel (the filter off) give the same verdicts as
/// `collides` on every kernel, so the tests above that run `collides_batch_kernel` test both.
#[test]
fn batch_verdicts_with_and_without_the_f32_filter() {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    for (_, world) in filter_worlds() {
        let exact = Exact::new(world.clone());
        assert!(exact.f32_filter_bound().is_some());
        let off = Exact::new(world.clone()).without_f32_filter();
        assert!(off.f32_filter_bound().is_none());
        let qs = configs(&exact, 1_500, &mut rng);
        agree(&exact, &|q, o, w| exact.collides_batch_kernel(q, o, w), &qs);
        agree(&off, &|q, o, w| off.collides_batch_kernel(q, o, w), &qs);
        let qs = edge_configs(&exact, 1_500, &mut rng);
        agree(&exact, &|q, o, w| exact.collides_batch_kernel(q, o, w), &qs);
        agree(&off, &|q, o, w| off.collides_batch_kernel(q, o, w), &qs);
    }
}

/// A line of configuration space and the `t` of a rake along it, as the validators' rakes
/// make them: `(a, d, t)`. Spans of every length from 1e-12 rad to 4 rad; `t` the bisection
/// points of 1 to 40 steps (partial last groups), or, for about half the lines, packed
/// around the line's contact boundary (1e-15 to 1e-9 apart on both sides), or a few random
/// ones in `[0, 1]`; and about one line in twenty with an angle past the filter's range
/// (`1e7`, non-finite) or a `t` far outside `[0, 1]`, which the filter must leave alone.
fn rake_line(
    checker: &dyn CollisionChecker,
    rng: &mut ChaCha8Rng,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let dof = checker.world().arm().dof();
    let (mut a, mut d) = random_segment(dof, rng);
    let at = |t: f64| -> Vec<f64> { a.iter().zip(&d).map(|(x, y)| x + t * y).collect() };
    let (ha, hb) = (checker.collides(&a), checker.collides(&at(1.0)));
    let mut t: Vec<f64> = if ha != hb && rng.random_bool(0.6) {
        let (lo, _) = contact_bisection(checker, &at, ha);
        let gap = 10f64.powf(rng.random_range(-15.0..-9.0));
        let n = rng.random_range(1..=24);
        (0..n)
            .map(|k| lo + (k as f64 - (n / 2) as f64) * gap)
            .collect()
    } else if rng.random_bool(0.8) {
        let n = rng.random_range(2..=41u32);
        let mut order: Vec<u32> = (1..n).collect();
        // Coarse to fine, as bisection order is (the exact order does not matter here).
        order.sort_by_key(|k| (std::cmp::Reverse(k.trailing_zeros()), *k));
        order.iter().map(|&k| f64::from(k) / f64::from(n)).collect()
    } else {
        let n = rng.random_range(1..=20);
        (0..n).map(|_| rng.random_range(0.0..1.0)).collect()
    };
    if rng.random_bool(0.05) {
        match rng.random_range(0..4) {
            0 => a[rng.random_range(0..dof)] = 1.0e7,
            1 => d[rng.random_range(0..dof)] = f64::NAN,
            2 => a[rng.random_range(0..dof)] = f64::INFINITY,
            _ => {
                let k = rng.random_range(0..t.len());
                t[k] = 3.0e5;
            }
        }
    }
    (a, d, t)
}

/// The rake along a line agrees with `collides` of every configuration `a + t·d`: every
/// verdict of every compiled kernel (the `f32` filter's line entry at eight lanes, the
/// row-major path at the others and for lines outside the filter's range), the first
/// colliding group of `first_colliding_group_along`, and the trait's default (the tree's,
/// rows through `collides_batch`); the benchmark scenes, the filter's worlds at large
/// coordinates, and random worlds.
#[test]
fn rakes_along_lines_are_the_scalar_verdicts() {
    let mut rng = ChaCha8Rng::seed_from_u64(2212);
    let mut worlds: Vec<(World, usize)> =
        filter_worlds().into_iter().map(|(_, w)| (w, 150)).collect();
    worlds.extend((0..30).map(|_| (random_world(&mut rng), 40)));
    let (mut lanes, mut hits, mut near) = (0, 0, 0);
    for (world, lines) in &worlds {
        let exact = Exact::new(world.clone());
        let tree = CircleTree::with_default_depth(world.clone());
        for _ in 0..*lines {
            let (a, d, t) = rake_line(&exact, &mut rng);
            let q = |t: f64| -> Vec<f64> { a.iter().zip(&d).map(|(&a, &d)| a + t * d).collect() };
            let want: Vec<bool> = t.iter().map(|&t| exact.collides(&q(t))).collect();
            near += t
                .iter()
                .filter(|&&t| {
                    let q = q(t);
                    q.iter().all(|x| x.is_finite())
                        && !exact.collides(&q)
                        && exact.clearance(&q) < 1e-9
                })
                .count();
            for w in KERNELS {
                let mut got = vec![false; t.len()];
                exact.collides_along_kernel((&a, &d), &t, &mut got, w);
                assert_eq!(got, want, "kernel {w:?}: a {a:?} d {d:?} t {t:?}");
            }
            let first = want.chunks(crate::LANES).position(|g| g.iter().any(|&h| h));
            assert_eq!(exact.first_colliding_group_along(&a, &d, &t), first);
            let tree_want: Vec<bool> = t.iter().map(|&t| tree.collides(&q(t))).collect();
            let tree_first = tree_want
                .chunks(crate::LANES)
                .position(|g| g.iter().any(|&h| h));
            assert_eq!(tree.first_colliding_group_along(&a, &d, &t), tree_first);
            lanes += t.len();
            hits += usize::from(first.is_some());
        }
    }
    assert!(
        lanes > 10_000 && hits > 300 && near > 300,
        "{lanes} {hits} {near}"
    );
}

/// The filter's line entry itself, with both kernels' operations, against `collides`
/// (padding lanes included: copies of the last point), on lines packed around contact.
#[test]
fn the_f32_filter_line_entry_is_the_scalar_verdicts() {
    let mut rng = ChaCha8Rng::seed_from_u64(314);
    let (plain, avx) = filter_ops();
    let mut lines = 0;
    for (name, world) in filter_worlds() {
        let exact = Exact::new(world.clone());
        let filter = exact.filter().expect("the filter applies");
        let single = |q: &[f64]| exact.collides(q);
        let mut here = 0;
        while here < 200 {
            let (a, d, t) = rake_line(&exact, &mut rng);
            if !crate::batch::line_within(&a, &d, &t, crate::filter::ANGLE_MAX) {
                continue;
            }
            here += 1;
            lines += 1;
            let want: Vec<bool> = (0..t.len().div_ceil(8) * 8)
                .map(|i| {
                    let t = t[i.min(t.len() - 1)];
                    let q: Vec<f64> = a.iter().zip(&d).map(|(&a, &d)| a + t * d).collect();
                    exact.collides(&q)
                })
                .collect();
            assert_eq!(
                filter.along_verdicts(plain, (&a, &d), &t, single),
                want,
                "{name}"
            );
            if let Some(avx) = avx {
                assert_eq!(
                    filter.along_verdicts(avx, (&a, &d), &t, single),
                    want,
                    "{name}"
                );
            }
        }
    }
    assert!(lines >= 2_000, "{lines}");
}

/// The bound over a line sends a line to the filter only when every angle of it is within
/// range, and is not so loose that ordinary rakes miss the filter.
#[test]
fn a_line_goes_to_the_filter_only_within_its_range() {
    use crate::batch::line_within;
    let limit = crate::filter::ANGLE_MAX;
    let t: Vec<f64> = (1..20).map(|k| k as f64 / 20.0).collect();
    assert!(line_within(&[3.0, -6.2], &[-4.0, 2.5], &t, limit));
    assert!(line_within(&[9_999.0], &[0.5], &t, limit));
    assert!(!line_within(&[9_999.0], &[1.5], &t, limit));
    assert!(!line_within(&[1.0e7, 0.0], &[0.1, 0.1], &t, limit));
    assert!(!line_within(&[0.0, f64::NAN], &[0.1, 0.1], &t, limit));
    assert!(!line_within(&[0.0, 0.0], &[0.1, f64::INFINITY], &t, limit));
    assert!(!line_within(&[0.0], &[0.1], &[0.5, f64::NAN], limit));
    assert!(!line_within(&[0.0], &[0.0], &[0.5, 2.0e4], limit));
    assert!(!line_within(&[0.0], &[0.1], &[0.5, -0.25], limit));
    assert!(!line_within(&[0.0], &[0.1], &[1.5], limit));
    assert!(line_within(&[0.0], &[0.1], &[0.0, 1.0], limit));
    // Past the bound the angles really can reach the limit.
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    for _ in 0..10_000 {
        let a: [f64; 1] = [rng.random_range(-2.0e4..2.0e4)];
        let d: [f64; 1] = [rng.random_range(-2.0e4..2.0e4)];
        let t: [f64; 2] = [rng.random_range(-1.5..1.5), rng.random_range(0.0..1.0)];
        let every = t.iter().all(|&t| (a[0] + t * d[0]).abs() < limit);
        if line_within(&a, &d, &t, limit) {
            assert!(every, "{a:?} {d:?} {t:?}");
        }
    }
}
