//! C-space maps: methods agree, known cases, errors.

use crate::common;

use crate::common::{random_world, seed_world};
use cspace_arm::{AngleConvention, JointLimit, PlanarArm, wrap_angle};
use cspace_collision::{
    Circle, CircleTree, CollisionChecker, Exact, Obstacle, Parry, Verdicts, World,
};
use cspace_map::{CspaceMap, MapError, MapRequest, Method, Progress, build_map};
use nalgebra::Point2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

fn build(checker: &dyn CollisionChecker, n: usize, method: Option<Method>) -> CspaceMap {
    let mut req = MapRequest::new(n).progress(Progress::Hidden);
    req.method = method;
    build_map(checker, &req).expect("map")
}

/// Whether the cell's status changes within `eps` of its last-axis angle (an interval end).
fn near_boundary(checker: &dyn CollisionChecker, map: &CspaceMap, idx: &[usize], eps: f64) -> bool {
    let last = map.dims() - 1;
    let joint = map.axes()[last].joint;
    let q = map.configuration(idx);
    let here = checker.collides(&q);
    [-eps, eps].iter().any(|d| {
        let mut p = q.clone();
        p[joint] += d;
        checker.collides(&p) != here
    })
}

/// Compares two maps cell for cell (word by word, then the differing bits); mismatches are
/// allowed only within 1e-9 rad of an interval end. Returns the number of mismatches.
fn assert_agree(checker: &dyn CollisionChecker, a: &CspaceMap, b: &CspaceMap, what: &str) -> usize {
    assert_eq!(a.len(), b.len());
    let n = a.resolution();
    let mut mismatches = 0;
    for r in 0..a.rows() {
        for (w, (&x, &y)) in a.row_bits(r).iter().zip(b.row_bits(r)).enumerate() {
            let mut diff = x ^ y;
            while diff != 0 {
                let bit = diff.trailing_zeros() as usize;
                diff &= diff - 1;
                let j = w * 64 + bit;
                assert!(j < n, "padding bit set");
                let mut idx = vec![0; a.dims()];
                let mut rest = r;
                for k in (0..a.dims() - 1).rev() {
                    idx[k] = rest % n;
                    rest /= n;
                }
                idx[a.dims() - 1] = j;
                mismatches += 1;
                assert!(
                    near_boundary(checker, a, &idx, 1e-9),
                    "{what}: cell {idx:?} differs ({} vs {}) away from any interval end, q = {:?}",
                    a.collides(&idx),
                    b.collides(&idx),
                    a.configuration(&idx)
                );
            }
        }
    }
    mismatches
}

#[test]
fn row_interval_equals_per_cell_on_the_seed_scene() {
    let exact = Exact::new(seed_world());
    for n in [64, 256, 1000, 4096] {
        let ri = build(&exact, n, None);
        assert_eq!(
            ri.method(),
            Method::RowInterval,
            "the default for 2-link exact"
        );
        let pc = build(&exact, n, Some(Method::PerCell));
        assert_agree(&exact, &ri, &pc, "seed");
        let free = ri.free_fraction();
        assert!(free > 0.2 && free < 0.95, "free fraction {free}");
    }
}

#[test]
fn row_interval_equals_per_cell_on_random_disc_scenes() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..40 {
        let world = random_world(&mut rng, 2, false, false);
        let exact = Exact::new(world);
        let n = rng.random_range(40..200);
        let ri = build(&exact, n, Some(Method::RowInterval));
        let pc = build(&exact, n, Some(Method::PerCell));
        let m = assert_agree(&exact, &ri, &pc, "random discs");
        assert!(m * 10_000 <= n * n, "{m} mismatches of {}", n * n);
    }
}

#[test]
fn row_interval_equals_per_cell_with_polygons_and_limits() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..30 {
        let world = random_world(&mut rng, 2, true, true);
        let exact = Exact::new(world);
        let n = rng.random_range(40..150);
        let ri = build(&exact, n, Some(Method::RowInterval));
        let pc = build(&exact, n, Some(Method::PerCell));
        let m = assert_agree(&exact, &ri, &pc, "polygons and limits");
        assert!(m * 10_000 <= n * n, "{m} mismatches of {}", n * n);
    }
}

#[test]
fn row_interval_handles_polygons_the_second_link_sweeps() {
    // Polygons only, placed where link 2 reaches them but the base does not touch them, so
    // most rows are partly blocked by polygon arcs (edges, and with a link radius the offset
    // edges and vertex discs).
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let mut partial_rows = 0;
    for round in 0..24 {
        let conv = if round % 2 == 0 {
            AngleConvention::Absolute
        } else {
            AngleConvention::Relative
        };
        let radius = if round % 3 == 0 {
            0.0
        } else {
            rng.random_range(0.005..0.03)
        };
        let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.2, 0.25])
            .expect("arm")
            .with_convention(conv)
            .with_link_radius(radius)
            .expect("radius");
        let obstacles = (0..rng.random_range(1..4))
            .map(|_| {
                let a = rng.random_range(0.0..TAU);
                let d = rng.random_range(0.25..0.45);
                let c = Point2::new(0.5 + d * a.cos(), 0.5 + d * a.sin());
                let size = rng.random_range(0.03..0.1);
                Obstacle::Polygon(common::random_polygon(&mut rng, c, size))
            })
            .collect();
        let exact = Exact::new(World::new(arm, obstacles));
        let n = 160;
        let ri = build(&exact, n, Some(Method::RowInterval));
        let pc = build(&exact, n, Some(Method::PerCell));
        let m = assert_agree(&exact, &ri, &pc, "polygons");
        assert!(m * 10_000 <= n * n, "{m} mismatches");
        partial_rows += (0..n)
            .filter(|&i| {
                let c = (0..n).filter(|&j| ri.collides2(i, j)).count();
                c > 0 && c < n
            })
            .count();
    }
    assert!(
        partial_rows > 24 * 40,
        "only {partial_rows} partly blocked rows"
    );
}

#[test]
fn maps_agree_with_direct_checks_of_random_cells() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for round in 0..12 {
        let links = 2 + round % 2;
        let world = random_world(&mut rng, links, round % 3 == 0, round % 4 == 0);
        let exact = Exact::new(world.clone());
        let tree = CircleTree::with_default_depth(world.clone());
        let parry = Parry::new(world);
        let n = if links == 3 { 24 } else { 96 };
        let checkers: [&dyn CollisionChecker; 3] = [&exact, &tree, &parry];
        for checker in checkers {
            for method in [Method::RowInterval, Method::PerCell] {
                let mut req = MapRequest::new(n).progress(Progress::Hidden).method(method);
                req.method = Some(method);
                let map = match build_map(checker, &req) {
                    Ok(m) => m,
                    Err(MapError::MethodUnavailable { .. }) => {
                        assert_ne!(checker.verdicts(), Verdicts::Exact, "{}", checker.name());
                        continue;
                    }
                    Err(e) => panic!("{e}"),
                };
                assert_eq!(map.backend(), checker.name());
                for _ in 0..300 {
                    let idx: Vec<usize> = (0..links).map(|_| rng.random_range(0..n)).collect();
                    let q = map.configuration(&idx);
                    let direct = checker.collides(&q);
                    if map.collides(&idx) != direct {
                        assert!(
                            (method == Method::RowInterval
                                || checker.verdicts() == Verdicts::Exact)
                                && near_boundary(checker, &map, &idx, 1e-9),
                            "{} {method}: cell {idx:?} q {q:?}: map {} direct {direct}",
                            checker.name(),
                            map.collides(&idx)
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn tree_map_is_conservative() {
    let world = seed_world();
    let exact = Exact::new(world.clone());
    let tree = CircleTree::with_default_depth(world);
    let e = build(&exact, 128, None);
    let t = build(&tree, 128, None);
    assert_eq!(t.method(), Method::PerCell);
    for ((idx, ce), (_, ct)) in e.iter().zip(t.iter()) {
        assert!(!ce || ct, "tree misses a real contact at {idx:?}");
    }
    assert!(t.colliding_count() >= e.colliding_count());
}

#[test]
fn no_obstacles_all_free_and_base_covered_all_collide() {
    for conv in [AngleConvention::Absolute, AngleConvention::Relative] {
        let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])
            .expect("arm")
            .with_convention(conv);
        let empty = Exact::new(World::new(arm.clone(), vec![]));
        for m in [Method::RowInterval, Method::PerCell] {
            let map = build(&empty, 100, Some(m));
            assert_eq!(map.colliding_count(), 0);
            assert_eq!(map.free_fraction(), 1.0);
        }
        let disc = Circle::new(Point2::new(0.52, 0.49), 0.05).expect("disc");
        let covered = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
        for m in [Method::RowInterval, Method::PerCell] {
            let map = build(&covered, 100, Some(m));
            assert_eq!(map.colliding_count(), 100 * 100);
            assert_eq!(map.free_fraction(), 0.0);
        }
    }
}

#[test]
fn a_small_disc_blocks_the_rows_geometry_says() {
    // Disc of radius 0.02 at 0.15 from the base along +x: link 1 (length 0.25) touches it iff
    // |θ1| ≤ asin(0.02 / 0.15), and then the whole row collides. Outside that band link 2 hits
    // it only for some θ2, so those rows are never full; a few cells are checked by hand.
    let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])
        .expect("arm")
        .with_convention(AngleConvention::Absolute);
    let disc = Circle::new(Point2::new(0.65, 0.5), 0.02).expect("disc");
    let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
    let n = 720;
    let half = (0.02f64 / 0.15).asin();
    for m in [Method::RowInterval, Method::PerCell] {
        let map = build(&exact, n, Some(m));
        for i in 0..n {
            let t1 = wrap_angle(map.angle(0, i));
            let full = (0..n).all(|j| map.collides2(i, j));
            if t1.abs() < half - 1e-6 {
                assert!(full, "{m}: row {i} (θ1 = {t1}) must be blocked by link 1");
            } else if t1.abs() > half + 1e-6 {
                assert!(!full, "{m}: row {i} (θ1 = {t1}) is free of link 1");
            }
        }
        // θ1 = π/2: the elbow at (0.5, 0.75) is 0.29 from the centre, out of reach (0.27).
        assert!((0..n).all(|j| !map.collides2(n / 4, j)));
        // θ1 = π: the elbow at (0.25, 0.5); link 2 pointing along +x (θ2 = 0) reaches x = 0.5,
        // short of the disc (0.63): free; the tip at 0.5 is 0.13 away.
        assert!(!map.collides2(n / 2, 0));
        // θ1 = −0.3 rad: elbow at 0.5 + 0.25(cos, sin)(−0.3); link 2 direction towards the
        // centre collides.
        let t1 = -0.3f64;
        let i = map.nearest_cell(&[t1, 0.0]).expect("cell")[0];
        let t1 = map.angle(0, i);
        let elbow = Point2::new(0.5 + 0.25 * t1.cos(), 0.5 + 0.25 * t1.sin());
        let to_c = Point2::new(0.65, 0.5) - elbow;
        let j = map
            .nearest_cell(&[0.0, to_c.y.atan2(to_c.x)])
            .expect("cell")[1];
        assert!(
            map.collides2(i, j),
            "{m}: pointing at the disc from {elbow}"
        );
        assert!(!map.collides2(i, (j + n / 2) % n), "{m}: pointing away");
    }
}

#[test]
fn relative_and_absolute_maps_are_shears_of_each_other() {
    // Relative θ2 = absolute θ2 − θ1: with N samples on both, cell (i, j) relative equals cell
    // (i, (i + j) mod N) absolute.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..5 {
        let world = random_world(&mut rng, 2, false, false);
        let abs_arm = world
            .arm()
            .clone()
            .with_convention(AngleConvention::Absolute);
        let rel_arm = world
            .arm()
            .clone()
            .with_convention(AngleConvention::Relative);
        let a = Exact::new(World::new(abs_arm, world.obstacles().to_vec()));
        let r = Exact::new(World::new(rel_arm, world.obstacles().to_vec()));
        let n = 90;
        let ma = build(&a, n, None);
        let mr = build(&r, n, None);
        let mut differ = 0;
        for i in 0..n {
            for j in 0..n {
                if mr.collides2(i, j) != ma.collides2(i, (i + j) % n) {
                    differ += 1;
                    assert!(near_boundary(&r, &mr, &[i, j], 1e-9));
                }
            }
        }
        assert!(differ < 5);
    }
}

#[test]
fn three_joint_full_grid_and_slices_match_direct_checks() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    // 3-D full grid, with self-collision on (generic per-cell path).
    let world = random_world(&mut rng, 3, true, false).with_self_collision(true);
    let exact = Exact::new(world);
    let map = build(&exact, 20, None);
    assert_eq!(map.dims(), 3);
    assert_eq!(map.method(), Method::PerCell);
    for (idx, c) in map.iter() {
        assert_eq!(c, exact.collides(&map.configuration(&idx)), "{idx:?}");
    }
    // Slices of a 5-link arm through various joint pairs.
    let world = random_world(&mut rng, 5, true, true);
    let exact = Exact::new(world);
    let at: Vec<f64> = (0..5).map(|_| rng.random_range(-3.0..3.0)).collect();
    for (a, b) in [(0, 4), (3, 4), (2, 1), (4, 0), (1, 3)] {
        let req = MapRequest::new(48)
            .slice(a, b, at.clone())
            .progress(Progress::Hidden);
        let map = build_map(&exact, &req).expect("slice");
        assert!(map.is_slice());
        assert_eq!(map.dims(), 2);
        assert_eq!(map.axes()[0].joint, a);
        let expected = if b == 4 {
            Method::RowInterval
        } else {
            Method::PerCell
        };
        assert_eq!(map.method(), expected);
        for (idx, c) in map.iter() {
            let q = map.configuration(&idx);
            for (k, &x) in q.iter().enumerate() {
                if k != a && k != b {
                    assert_eq!(x, at[k]);
                }
            }
            if c != exact.collides(&q) {
                assert!(expected == Method::RowInterval && near_boundary(&exact, &map, &idx, 1e-9));
            }
        }
    }
}

#[test]
fn limited_axes_sample_their_ends() {
    let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0])
        .expect("arm")
        .with_limits(vec![None, Some(JointLimit { lo: -1.0, hi: 2.0 })])
        .expect("limits");
    let exact = Exact::new(World::new(arm, vec![]));
    let map = build(&exact, 31, None);
    assert_eq!(map.angle(1, 0), -1.0);
    assert_eq!(map.angle(1, 30), 2.0);
    assert!((map.angle(1, 10) - 0.0).abs() < 1e-12);
    assert!(map.axes()[0].is_periodic() && !map.axes()[1].is_periodic());
    assert!((map.angle(0, 1) - TAU / 31.0).abs() < 1e-15);
    // Nearest cells: wrap on the periodic axis, clamp on the limited one.
    assert_eq!(
        map.nearest_cell(&[TAU - 1e-9, 5.0]).expect("cell"),
        vec![0, 30]
    );
    assert_eq!(
        map.nearest_cell(&[-TAU / 31.0, -7.0]).expect("cell"),
        vec![30, 0]
    );
    assert_eq!(
        map.nearest_cell(&[PI + 0.01, 0.04]).expect("cell"),
        vec![16, 10]
    );
    assert!(map.nearest_cell(&[0.0]).is_err());
    assert!(map.nearest_cell(&[f64::NAN, 0.0]).is_err());
}

#[test]
fn requests_that_cannot_be_met_are_refused() {
    let exact = Exact::new(seed_world());
    let err = build_map(&exact, &MapRequest::new(1)).expect_err("too small");
    assert_eq!(err, MapError::ResolutionTooSmall { resolution: 1 });
    // 65536² bits = 512 MiB fits the default budget only just; 100_000² does not.
    let err = build_map(&exact, &MapRequest::new(100_000)).expect_err("too big");
    match &err {
        MapError::OverBudget { needed, budget } => {
            assert_eq!(*budget, 1 << 30);
            assert_eq!(*needed, CspaceMap::bytes_needed(100_000, 2));
            assert!(*needed > *budget);
        }
        e => panic!("{e}"),
    }
    let msg = err.to_string();
    assert!(msg.contains("GiB") && msg.contains("budget"), "{msg}");
    let err = build_map(&exact, &MapRequest::new(512).memory_budget(1000)).expect_err("budget");
    assert!(
        matches!(
            err,
            MapError::OverBudget {
                needed: 32768,
                budget: 1000
            }
        ),
        "{err}"
    );
    // Too many joints for a full grid, fine as a slice.
    let arm = PlanarArm::new(Point2::origin(), vec![1.0; 4]).expect("arm");
    let four = Exact::new(World::new(arm, vec![]));
    assert_eq!(
        build_map(&four, &MapRequest::new(8)).expect_err("4-D"),
        MapError::TooManyJoints { dof: 4 }
    );
    let slice = MapRequest::new(8)
        .slice(0, 3, vec![0.0; 4])
        .progress(Progress::Hidden);
    assert!(build_map(&four, &slice).is_ok());
    for (a, b, at) in [
        (0, 0, vec![0.0; 4]),
        (0, 4, vec![0.0; 4]),
        (0, 1, vec![0.0; 3]),
    ] {
        let req = MapRequest::new(8).slice(a, b, at);
        assert!(build_map(&four, &req).is_err());
    }
    let req = MapRequest::new(8).slice(0, 1, vec![0.0, 0.0, f64::NAN, 0.0]);
    assert!(matches!(build_map(&four, &req), Err(MapError::Arm(_))));
    // The row-interval method is exact: not with the tree.
    let tree = CircleTree::with_default_depth(seed_world());
    let err = build_map(&tree, &MapRequest::new(8).method(Method::RowInterval)).expect_err("tree");
    assert!(matches!(err, MapError::MethodUnavailable { .. }));
    // Nor on a slice whose last axis is not the last joint.
    let req = MapRequest::new(8)
        .slice(3, 0, vec![0.0; 4])
        .method(Method::RowInterval);
    assert!(matches!(
        build_map(&four, &req),
        Err(MapError::MethodUnavailable { .. })
    ));
}

/// Records what an observer is told.
#[derive(Default)]
struct Recorder {
    events: std::sync::Mutex<Vec<String>>,
    done: std::sync::atomic::AtomicU64,
}

impl cspace_map::Observer for Recorder {
    fn start(&self, what: &str, units: u64, estimate_ns: f64) {
        assert!(estimate_ns > 0.0);
        self.events
            .lock()
            .expect("lock")
            .push(format!("start {what} {units}"));
    }
    fn inc(&self, units: u64) {
        self.done
            .fetch_add(units, std::sync::atomic::Ordering::Relaxed);
    }
    fn finish(&self) {
        let done = self.done.load(std::sync::atomic::Ordering::Relaxed);
        self.events
            .lock()
            .expect("lock")
            .push(format!("finish {done}"));
    }
}

#[test]
fn observers_hear_start_every_unit_and_finish() {
    let exact = Exact::new(seed_world());
    let recorder = std::sync::Arc::new(Recorder::default());
    let progress = Progress::To(recorder.clone());
    assert!(
        matches!(MapRequest::new(8).progress, Progress::Hidden),
        "the default reports nothing"
    );
    build_map(&exact, &MapRequest::new(300).progress(progress.clone())).expect("map");
    let task = cspace_map::TaskRequest::new(Point2::new(0.0, 0.0), Point2::new(1.0, 1.0), 50)
        .progress(progress);
    cspace_map::task_map(&exact, &task).expect("task map");
    let events = recorder.events.lock().expect("lock").clone();
    assert_eq!(
        events,
        [
            "start C-space map 300",
            "finish 300",
            "start task-space map 50",
            "finish 350"
        ]
    );
    // The ready-made counter, as the explorer polls it.
    let counter = cspace_map::ProgressCounter::new();
    build_map(
        &exact,
        &MapRequest::new(64).progress(Progress::to(counter.clone())),
    )
    .expect("map");
    assert_eq!((counter.position(), counter.length()), (64, Some(64)));
    assert_eq!(counter.fraction(), Some(1.0));
}

#[test]
fn row_bits_padding_stays_clear() {
    let disc = Circle::new(Point2::new(0.52, 0.49), 0.05).expect("disc");
    let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25]).expect("arm");
    let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
    for m in [Method::RowInterval, Method::PerCell] {
        let map = build(&exact, 70, Some(m));
        assert_eq!(map.colliding_count(), 4900, "{m}: padding bits must stay 0");
    }
    let _ = FRAC_PI_2;
}

#[test]
fn one_and_three_joint_full_grids_by_both_methods() {
    // One joint: a 1-D map; the disc at distance 0.5 along +y blocks θ near π/2 only.
    let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0]).expect("arm");
    let disc = Circle::new(Point2::new(0.0, 0.5), 0.1).expect("disc");
    let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
    let half = (0.1f64 / 0.5).asin();
    for m in [Method::RowInterval, Method::PerCell] {
        let map = build(&exact, 360, Some(m));
        assert_eq!(map.dims(), 1);
        for (idx, c) in map.iter() {
            let t = map.angle(0, idx[0]);
            if (t - FRAC_PI_2).abs() < half - 1e-6 {
                assert!(c, "{m} {t}");
            } else if (t - FRAC_PI_2).abs() > half + 1e-6 {
                assert!(!c, "{m} {t}");
            }
        }
        assert!(matches!(
            cspace_map::cspace_pgm(&map),
            Err(MapError::NotTwoDimensional { dims: 1, .. })
        ));
    }
    // Three joints, no self-collision: row-interval on the last joint agrees with per-cell.
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    for _ in 0..4 {
        let exact = Exact::new(random_world(&mut rng, 3, true, true));
        let ri = build(&exact, 40, None);
        assert_eq!(ri.method(), Method::RowInterval);
        let pc = build(&exact, 40, Some(Method::PerCell));
        assert_agree(&exact, &ri, &pc, "3-D");
    }
}

/// The leaves of `tree` for the link `(start, end)`: centre and radius (sub-segment half-length
/// plus the link radius).
fn leaves(tree: &CircleTree, start: Point2<f64>, end: Point2<f64>) -> Vec<(Point2<f64>, f64)> {
    tree.circles(start, end, tree.depth())
        .into_iter()
        .map(|c| (c.center, c.radius))
        .collect()
}

#[test]
fn tree_self_collision_map_is_the_trees_leaves() {
    // Three links with self-collision on: the map must be the tree's answer for the self pair
    // (links 0 and 2) too, not an exact segment test. Brute force: some leaf of a link touches a
    // disc, or some leaf of link 0 touches some leaf of link 2 (every circle grown by SLACK).
    let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![0.5, 0.3, 0.45])
        .expect("arm")
        .with_link_radius(0.02)
        .expect("radius");
    let disc = Circle::new(Point2::new(0.55, 0.35), 0.08).expect("disc");
    let world = World::new(arm, vec![Obstacle::Circle(disc)]).with_self_collision(true);
    let tree = CircleTree::new(world.clone(), 3).expect("depth 3");
    let exact = Exact::new(world.clone());
    let n = 28;
    let map = build_map(&tree, &MapRequest::new(n).progress(Progress::Hidden)).expect("tree map");
    let exact_map =
        build_map(&exact, &MapRequest::new(n).progress(Progress::Hidden)).expect("exact map");
    let slack = CircleTree::SLACK;
    let mut tree_only_self = 0;
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let idx = [i, j, k];
                let q = map.configuration(&idx);
                let links: Vec<_> = world
                    .arm()
                    .link_poses(&q)
                    .map(|l| leaves(&tree, l.start, l.end))
                    .collect();
                let on_disc = links
                    .iter()
                    .flatten()
                    .any(|&(c, r)| (c - disc.center).norm() <= r + disc.radius + slack);
                let self_pair = links[0].iter().any(|&(a, ra)| {
                    links[2]
                        .iter()
                        .any(|&(b, rb)| (a - b).norm() <= ra + rb + slack)
                });
                assert_eq!(
                    map.collides(&idx),
                    on_disc || self_pair,
                    "cell {idx:?} q {q:?}: disc {on_disc}, self pair {self_pair}"
                );
                if self_pair && !on_disc && !exact_map.collides(&idx) {
                    tree_only_self += 1;
                }
            }
        }
    }
    // The tree's self-collision picture is coarser than the exact one: the test can tell them
    // apart.
    assert!(
        tree_only_self > 0,
        "no cell where only the tree's self pair collides"
    );
}
