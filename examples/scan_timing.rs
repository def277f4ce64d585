//! The goals of laser scans as obstacles, measured: the seed arm in a generated room seen by a
//! lidar (`benches/common/scan_room.rs`).
//!
//! ```sh
//! cargo run --release --example scan_timing [-- CONFIGS]        # default 100000
//! cargo run --release --example scan_timing -- --write-scene scenes   # scenes/scan-room.yaml
//! ```
//!
//! 1. the exact check per configuration with 100 000 points within the arm's reach against
//!    100 points (same room, fewer returns), interleaved in one run, and the ratio;
//! 2. the exact verdicts with 100 000 points against the plain all-points reference (every
//!    point of the set tested per link) on `CONFIGS` random configurations;
//! 3. the 256² C-space map with the 100 000-point scan;
//! 4. loading a 100 000-return scan YAML (ROS 2 echo style) and building the tree.

#[path = "../benches/common/scan_room.rs"]
mod scan_room;

use cspace_arm::{AngleConvention, PlanarArm};
use cspace_collision::{CollisionChecker, Exact, Obstacle, PointCloud, World};
use cspace_map::{MapRequest, Progress, build_map};
use nalgebra::Point2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::time::Instant;

const POINT_RADIUS: f64 = 0.01;

fn arm() -> PlanarArm {
    PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])
        .expect("arm")
        .with_convention(AngleConvention::Absolute)
}

/// The room's points for `returns` rays.
fn room(returns: usize) -> Vec<Point2<f64>> {
    let text = scan_room::scan_yaml(returns, false);
    let scan = cspace_scene::parse_scan(&text, "room.yaml").expect("scan");
    scan.points(scan_room::SENSOR)
}

/// The smallest ray count (a multiple of 8) whose points within the arm's reach number at
/// least `n`, and those points (all of them, in and out of reach).
fn room_with_in_reach(n: usize) -> (usize, Vec<Point2<f64>>, usize) {
    let arm = arm();
    let reach = arm.reach() + POINT_RADIUS;
    let count = |pts: &[Point2<f64>]| {
        pts.iter()
            .filter(|p| (*p - arm.base()).norm() <= reach)
            .count()
    };
    let mut returns = 8 * n.max(8);
    // Grow, then shrink to the first count that suffices.
    loop {
        let pts = room(returns);
        if count(&pts) >= n {
            break;
        }
        returns *= 2;
    }
    let (mut lo, mut hi) = (returns / 16, returns);
    while hi - lo > 8 {
        let mid = (lo + hi) / 2 / 8 * 8;
        if count(&room(mid)) >= n {
            hi = mid
        } else {
            lo = mid
        }
    }
    let pts = room(hi);
    let c = count(&pts);
    (hi, pts, c)
}

fn world(points: Vec<Point2<f64>>) -> World {
    World::new(
        arm(),
        vec![Obstacle::Points(
            PointCloud::new(points, POINT_RADIUS).expect("cloud"),
        )],
    )
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let Some(i) = args.iter().position(|a| a == "--write-scene") {
        let dir = std::path::PathBuf::from(args.get(i + 1).map_or("scenes", String::as_str));
        let path = dir.join("scan-room.yaml");
        std::fs::write(&path, scan_room::scan_yaml(720, false)).expect("write");
        println!("wrote {}", path.display());
        return;
    }
    let configs: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(100_000);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let qs: Vec<[f64; 2]> = (0..configs)
        .map(|_| {
            [
                rng.random::<f64>() * std::f64::consts::TAU,
                rng.random::<f64>() * std::f64::consts::TAU,
            ]
        })
        .collect();

    let (r_big, big_pts, big_reach) = room_with_in_reach(100_000);
    let (r_small, small_pts, small_reach) = room_with_in_reach(100);
    println!(
        "room: {r_big} rays -> {} points, {big_reach} within reach; {r_small} rays -> {} points, {small_reach} within reach",
        big_pts.len(),
        small_pts.len()
    );
    let big = Exact::new(world(big_pts.clone()));
    let small = Exact::new(world(small_pts));

    // 1. Per check, interleaved: five rounds of each over the same configurations.
    let timed = |chk: &Exact| {
        let t = Instant::now();
        let mut hits = 0usize;
        for q in &qs {
            hits += usize::from(chk.collides(q));
        }
        (t.elapsed().as_secs_f64() * 1e9 / qs.len() as f64, hits)
    };
    let (mut tb, mut ts) = (Vec::new(), Vec::new());
    let (mut hb, mut hs) = (0, 0);
    for _ in 0..5 {
        let (t, h) = timed(&small);
        ts.push(t);
        hs = h;
        let (t, h) = timed(&big);
        tb.push(t);
        hb = h;
    }
    let (mb, ms) = (median(tb), median(ts));
    println!(
        "exact check: {mb:.0} ns with {big_reach} points in reach ({:.1}% collide), {ms:.0} ns with {small_reach} ({:.1}% collide): ratio {:.2}",
        100.0 * hb as f64 / qs.len() as f64,
        100.0 * hs as f64 / qs.len() as f64,
        mb / ms
    );

    // 2. Verdicts against every point tested.
    let Obstacle::Points(cloud) = &big.world().obstacles()[0] else {
        unreachable!("the world is one point set")
    };
    let arm = arm();
    let t = Instant::now();
    let differ = qs
        .par_iter()
        .filter(|q| {
            let plain = arm
                .link_poses(&q[..])
                .any(|l| cloud.segment_hits_brute(l.start, l.end, 0.0));
            plain != big.collides(&q[..])
        })
        .count();
    println!(
        "verdicts: {differ} of {} configurations differ from the all-points reference ({:.1} s)",
        qs.len(),
        t.elapsed().as_secs_f64()
    );

    // 3. The 256² map.
    let mut ms_map = Vec::new();
    let mut free = 0.0;
    for _ in 0..5 {
        let t = Instant::now();
        let map = build_map(&big, &MapRequest::new(256).progress(Progress::Hidden)).expect("map");
        ms_map.push(t.elapsed().as_secs_f64() * 1e3);
        free = map.free_fraction();
    }
    println!(
        "256² map with {} points: {:.1} ms (median of 5, {:.1}% free)",
        big_pts.len(),
        median(ms_map),
        100.0 * free
    );

    // 4. Loading a 100 000-return scan and building the tree.
    let dir = std::env::temp_dir().join(format!("cspace-scan-timing-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let yaml = dir.join("scan.yaml");
    std::fs::write(&yaml, scan_room::scan_yaml(100_000, false)).expect("write");
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, scan_room::scene_toml("scan.yaml", POINT_RADIUS)).expect("write");
    let (mut load, mut tree, mut whole) = (Vec::new(), Vec::new(), Vec::new());
    let mut n = 0;
    for _ in 0..5 {
        let t = Instant::now();
        let scan = cspace_scene::load_scan(&yaml).expect("scan");
        let pts = scan.points(scan_room::SENSOR);
        load.push(t.elapsed().as_secs_f64() * 1e3);
        let t = Instant::now();
        n = pts.len();
        let cloud = PointCloud::new(pts, POINT_RADIUS).expect("cloud");
        tree.push(t.elapsed().as_secs_f64() * 1e3);
        drop(cloud);
        let t = Instant::now();
        let s = cspace_scene::Scene::load(&scene).expect("scene");
        let _ = Exact::new(s.world());
        whole.push(t.elapsed().as_secs_f64() * 1e3);
    }
    println!(
        "100 000-return scan ({} bytes, {n} points): read {:.1} ms + tree {:.1} ms; the whole scene loaded and checker built {:.1} ms (medians of 5)",
        std::fs::metadata(&yaml).map_or(0, |m| m.len()),
        median(load),
        median(tree),
        median(whole)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
