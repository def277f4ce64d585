//! Task-space maps and the PGM encoders.

use crate::common::{random_world, seed_world};
use cspace_arm::PlanarArm;
use cspace_collision::{Circle, CollisionChecker, Exact, Obstacle, World};
use cspace_map::{
    MapRequest, Progress, TaskClass, TaskRequest, build_map, classify_point, cspace_pgm,
    sweep_task_map, task_map, taskspace_pgm,
};
use nalgebra::Point2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A tiny binary PGM (P5, maxval 255) parser: (width, height, pixels).
fn parse_pgm(bytes: &[u8]) -> (usize, usize, Vec<u8>) {
    let mut fields = Vec::new();
    let mut pos = 0;
    while fields.len() < 4 {
        while bytes[pos].is_ascii_whitespace() {
            pos += 1;
        }
        if bytes[pos] == b'#' {
            while bytes[pos] != b'\n' {
                pos += 1;
            }
            continue;
        }
        let start = pos;
        while !bytes[pos].is_ascii_whitespace() {
            pos += 1;
        }
        fields.push(String::from_utf8(bytes[start..pos].to_vec()).expect("ascii"));
    }
    pos += 1; // the single whitespace byte after maxval
    assert_eq!(fields[0], "P5");
    assert_eq!(fields[3], "255");
    let w: usize = fields[1].parse().expect("width");
    let h: usize = fields[2].parse().expect("height");
    let pixels = bytes[pos..].to_vec();
    assert_eq!(pixels.len(), w * h, "pixel bytes");
    (w, h, pixels)
}

fn unit() -> (Point2<f64>, Point2<f64>) {
    (Point2::new(0.0, 0.0), Point2::new(1.0, 1.0))
}

#[test]
fn exact_classes_agree_with_direct_ik_checks() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let (min, max) = unit();
    for round in 0..6 {
        let world = if round == 0 {
            seed_world()
        } else {
            random_world(&mut rng, 2, round % 2 == 0, round % 3 == 0)
        };
        let exact = Exact::new(world.clone());
        let w = 96;
        let map = task_map(
            &exact,
            &TaskRequest::new(min, max, w).progress(Progress::Hidden),
        )
        .expect("map");
        assert!(!map.sampled());
        let arm = world.arm();
        for _ in 0..400 {
            let (r, c) = (rng.random_range(0..w), rng.random_range(0..w));
            let p = map.pixel_center(r, c);
            let sols = arm.inverse_kinematics(p).expect("2 links");
            let expected = if sols.is_empty() {
                TaskClass::Unreachable
            } else if sols.iter().any(|s| !exact.collides(&s.angles)) {
                TaskClass::Free
            } else {
                TaskClass::Blocked
            };
            assert_eq!(map.class(r, c), expected, "pixel ({r}, {c}) at {p}");
            assert_eq!(classify_point(&exact, arm, p), expected);
            // Every free pixel has a free configuration whose tip is at the centre.
            if expected == TaskClass::Free {
                let s = sols
                    .iter()
                    .find(|s| !exact.collides(&s.angles))
                    .expect("free");
                assert!((arm.end_effector(&s.angles).expect("dims") - p).norm() < 1e-9);
            }
        }
        // All three classes appear for the seed scene.
        if round == 0 {
            for class in [TaskClass::Free, TaskClass::Blocked, TaskClass::Unreachable] {
                assert!(map.count(class) > 0, "{class:?}");
            }
        }
    }
}

#[test]
fn the_sweep_picture_has_no_free_pixel_the_exact_map_calls_unreachable() {
    let world = seed_world();
    let exact = Exact::new(world.clone());
    let (min, max) = unit();
    let w = 128;
    let exact_map = task_map(
        &exact,
        &TaskRequest::new(min, max, w).progress(Progress::Hidden),
    )
    .expect("map");
    let cmap = build_map(&exact, &MapRequest::new(400).progress(Progress::Hidden)).expect("c");
    let sweep = sweep_task_map(&cmap, world.arm(), min, max, w).expect("sweep");
    assert!(sweep.sampled());
    let (dx, dy) = sweep.pixel_size();
    let half_diag = 0.5 * (dx * dx + dy * dy).sqrt();
    let arm = world.arm();
    let (inner, outer) = (0.0, arm.reach());
    let mut boundary = 0;
    for r in 0..w {
        for c in 0..w {
            if sweep.class(r, c) == TaskClass::Free
                && exact_map.class(r, c) == TaskClass::Unreachable
            {
                // Only where the pixel straddles the edge of the reachable annulus can a free
                // configuration's tip land in a pixel whose centre is out of reach.
                let d = (sweep.pixel_center(r, c) - arm.base()).norm();
                assert!(
                    (d - outer).abs() <= half_diag || (d - inner).abs() <= half_diag,
                    "pixel ({r}, {c}) free in the sweep, unreachable exactly, {d} from the base"
                );
                boundary += 1;
            }
        }
    }
    // The annulus edge crosses about 2π·reach/dx pixels; only some of those can be exceptions.
    let edge_pixels = std::f64::consts::TAU * outer / dx;
    assert!(
        (boundary as f64) < edge_pixels,
        "{boundary} of {edge_pixels} edge pixels"
    );
    // The sweep sees free space the exact map also sees as free.
    let both = (0..w * w)
        .filter(|&k| {
            sweep.classes()[k] == TaskClass::Free && exact_map.classes()[k] == TaskClass::Free
        })
        .count();
    assert!(both > sweep.count(TaskClass::Free) / 2);
}

#[test]
fn longer_arms_get_a_sampled_map() {
    let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.2, 0.15, 0.1]).expect("arm");
    let disc = Circle::new(Point2::new(0.75, 0.5), 0.05).expect("disc");
    let exact = Exact::new(World::new(arm.clone(), vec![Obstacle::Circle(disc)]));
    let (min, max) = unit();
    let req = TaskRequest::new(min, max, 64)
        .samples(200_000)
        .seed(9)
        .progress(Progress::Hidden);
    let map = task_map(&exact, &req).expect("sampled");
    assert!(map.sampled());
    assert_eq!(map, task_map(&exact, &req).expect("again"), "deterministic");
    // Free pixels hold a free configuration somewhere; none lie beyond the reach.
    for r in 0..64 {
        for c in 0..64 {
            let d = (map.pixel_center(r, c) - arm.base()).norm();
            if d > arm.reach() + 0.02 {
                assert_eq!(map.class(r, c), TaskClass::Unreachable);
            }
        }
    }
    let (r, c) = map.pixel_of(Point2::new(0.5, 0.8)).expect("in");
    assert_eq!(map.class(r, c), TaskClass::Free);
    // The disc's centre: the end effector inside the disc always collides.
    let (r, c) = map.pixel_of(Point2::new(0.75, 0.5)).expect("in");
    assert_ne!(map.class(r, c), TaskClass::Free);
}

#[test]
fn bad_rasters_are_refused() {
    let exact = Exact::new(seed_world());
    let (min, max) = unit();
    assert!(task_map(&exact, &TaskRequest::new(min, max, 0)).is_err());
    assert!(task_map(&exact, &TaskRequest::new(max, min, 8)).is_err());
    assert!(
        task_map(
            &exact,
            &TaskRequest::new(min, Point2::new(f64::NAN, 1.0), 8)
        )
        .is_err()
    );
}

#[test]
fn cspace_pgm_has_the_stated_size_and_orientation() {
    // A disc straight up from the base at height 0.85 to 0.95 (seed arm, absolute angles):
    // link 1 misses it for θ1 = 0 (pointing right), link 2 pointing up (θ2 = π/2) from the
    // elbow (0.75, 0.5) misses too, but from θ1 = π/2 (elbow (0.5, 0.75)) θ2 = π/2 hits.
    let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])
        .expect("arm")
        .with_convention(cspace_arm::AngleConvention::Absolute);
    let disc = Circle::new(Point2::new(0.5, 0.9), 0.05).expect("disc");
    let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
    let n = 64;
    let map = build_map(&exact, &MapRequest::new(n).progress(Progress::Hidden)).expect("map");
    let bytes = cspace_pgm(&map).expect("2-D");
    let (w, h, px) = parse_pgm(&bytes);
    assert_eq!((w, h), (n, n));
    let at = |i: usize, j: usize| px[i * w + j];
    // Row i = θ1 index, column j = θ2 index.
    assert_eq!(at(n / 4, n / 4), 0, "θ1 = θ2 = π/2 collides");
    assert_eq!(at(0, n / 4), 255, "θ1 = 0, θ2 = π/2 is free");
    // The transposed cell (θ1 = π/2 from row, θ2 = 0): link 2 points right from (0.5, 0.75).
    assert_eq!(at(n / 4, 0), 255);
    for (idx, c) in map.iter() {
        assert_eq!(at(idx[0], idx[1]) == 0, c);
    }
    assert!(px.iter().all(|&v| v == 0 || v == 255));
}

#[test]
fn taskspace_pgm_has_the_stated_size_and_orientation() {
    // A disc in the upper right of the workspace: its pixels are near the top right of the
    // image (row 0 = largest y).
    let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25]).expect("arm");
    let disc = Circle::new(Point2::new(0.75, 0.75), 0.05).expect("disc");
    let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
    let (min, max) = unit();
    let w = 40;
    let map = task_map(
        &exact,
        &TaskRequest::new(min, max, w).progress(Progress::Hidden),
    )
    .expect("map");
    let bytes = taskspace_pgm(&map);
    let (pw, ph, px) = parse_pgm(&bytes);
    assert_eq!((pw, ph), (w, w));
    let at = |r: usize, c: usize| px[r * w + c];
    // The disc centre (0.75, 0.75) is pixel column 30, row 10 (from the top): blocked.
    assert_eq!(at(10, 30), 128);
    // Its mirror below (0.75, 0.25), row 30: free.
    assert_eq!(at(30, 30), 255);
    // The corner (0.01, 0.99): unreachable.
    assert_eq!(at(0, 0), 0);
    // Straight up from the base, (0.5, 0.95): row 2, column 20: free.
    assert_eq!(at(2, 20), 255);
    for r in 0..w {
        for c in 0..w {
            let v = cspace_map::task_class_grey(map.class(r, c));
            assert_eq!(at(r, c), v);
        }
    }
}

#[test]
fn every_pixel_matches_inverse_kinematics() {
    // The raster classifies pixels from the two elbow points without trigonometry; every pixel
    // must agree with the inverse-kinematics classification.
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    let (min, max) = unit();
    for round in 0..4 {
        let world = if round == 0 {
            seed_world()
        } else {
            random_world(&mut rng, 2, true, false)
        };
        let exact = Exact::new(world.clone());
        let w = 128;
        let map = task_map(
            &exact,
            &TaskRequest::new(min, max, w).progress(Progress::Hidden),
        )
        .expect("map");
        for r in 0..w {
            for c in 0..w {
                let p = map.pixel_center(r, c);
                assert_eq!(
                    map.class(r, c),
                    classify_point(&exact, world.arm(), p),
                    "({r}, {c})"
                );
            }
        }
    }
}
