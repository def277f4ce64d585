//! Crate tests: worlds built in code, every path re-checked densely by an independent exact
//! checker.

use crate::params::RrtParams;
use crate::path::{path_length, point_along, sample_along};
use crate::query::{goal_configurations, roadmap_path};
use crate::rrt::SEGMENT_FRACTION;
#[allow(unused_imports)]
use crate::tests_compat::{
    build_roadmap, build_roadmap_until, build_roadmap_with_progress, plan_rrt_connect, query,
    query_goal, query_point, request_of, roadmap_units, rrt_connect, rrt_connect_point,
    rrt_connect_until, smooth_answer,
};
use crate::*;

/// The whole run to a configuration goal, the parameters and smoothing given.
fn plan5(
    checker: &dyn CollisionChecker,
    params: &PrmParams,
    start: &[f64],
    goal: &[f64],
    smoothing: &Smoothing,
) -> Result<Plan, PlanError> {
    let mut request = request_of(params, smoothing.iterations);
    request.seed = params.seed;
    plan(checker, start, &Goal::Config(goal.to_vec()), &request)
}

use cspace_arm::{AngleConvention, JointSpace, PlanarArm};
use cspace_collision::{Circle, CollisionChecker, Exact, Hit, Obstacle, World};
use nalgebra::Point2;
use petgraph::graph::NodeIndex;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, TAU};

const CLUTTER7: [(f64, f64, f64); 30] = [
    (0.2837, 0.286, 0.041),
    (0.47, 0.7808, 0.0549),
    (0.5934, 0.1197, 0.0338),
    (0.2094, 0.7826, 0.0246),
    (0.0089, 0.0567, 0.0241),
    (0.6944, 0.8753, 0.0284),
    (0.9124, 0.036, 0.051),
    (0.068, 0.0113, 0.0529),
    (0.7984, 0.4163, 0.0336),
    (0.2287, 0.015, 0.0276),
    (0.209, 0.1148, 0.0587),
    (0.0182, 0.0621, 0.0587),
    (0.7629, 0.9356, 0.0304),
    (0.5922, 0.0043, 0.0239),
    (0.8432, 0.066, 0.0235),
    (0.8837, 0.9051, 0.037),
    (0.7893, 0.1971, 0.0415),
    (0.8025, 0.4348, 0.0217),
    (0.4604, 0.6727, 0.0527),
    (0.2387, 0.701, 0.0409),
    (0.6218, 0.8753, 0.044),
    (0.4945, 0.3538, 0.0557),
    (0.1852, 0.9732, 0.0292),
    (0.0924, 0.2876, 0.0259),
    (0.1958, 0.1, 0.0597),
    (0.0714, 0.7019, 0.0477),
    (0.4298, 0.9109, 0.0237),
    (0.0022, 0.6155, 0.035),
    (0.7903, 0.1241, 0.0505),
    (0.6766, 0.235, 0.0235),
];

fn discs(list: &[(f64, f64, f64)]) -> Vec<Obstacle> {
    list.iter()
        .map(|&(x, y, r)| Obstacle::Circle(Circle::new(Point2::new(x, y), r).expect("disc")))
        .collect()
}

/// The original study's problem: absolute angles.
pub(crate) fn seed_world(convention: AngleConvention, radius: f64) -> World {
    let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])
        .expect("arm")
        .with_convention(convention)
        .with_link_radius(radius)
        .expect("radius");
    World::new(
        arm,
        discs(&[
            (0.1913, 0.6968, 0.0940),
            (0.3439, 0.2629, 0.0619),
            (0.8486, 0.5216, 0.1002),
        ]),
    )
}

pub(crate) fn clutter7_world() -> World {
    let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.5 / 7.0; 7]).expect("arm");
    World::new(arm, discs(&CLUTTER7))
}

const SEED_START: [f64; 2] = [FRAC_PI_2, FRAC_PI_2];
const SEED_GOAL: [f64; 2] = [PI, PI];

/// Re-checks a path at steps of at most 1e-4 rad along each segment (the short way round):
/// returns (colliding waypoints, colliding segments).
pub(crate) fn dense_collisions(world: &World, path: &Path) -> (usize, usize) {
    let exact = Exact::new(world.clone());
    let space = world.arm().joint_space();
    let bad_points = path.configs.iter().filter(|q| exact.collides(q)).count();
    let mut bad_segments = 0;
    let mut q = vec![0.0; space.dim()];
    for w in path.configs.windows(2) {
        let n = (space.distance(&w[0], &w[1]) / 1e-4).ceil().max(1.0) as usize;
        for i in 0..=n {
            space.interpolate_into(&w[0], &w[1], i as f64 / n as f64, &mut q);
            if exact.collides(&q) {
                bad_segments += 1;
                break;
            }
        }
    }
    (bad_points, bad_segments)
}

fn check_path_shape(space: &JointSpace, path: &Path, start: &[f64], goal: &[f64]) {
    assert!(path.configs.len() >= 2);
    assert!(space.distance(&path.configs[0], start) < 1e-12);
    assert!(space.distance(path.configs.last().expect("goal"), goal) < 1e-12);
    assert!((path.length - path_length(space, &path.configs)).abs() < 1e-9);
    assert!(path.length <= path.length_before_smoothing + 1e-12);
    assert!(path.length + 1e-9 >= space.distance(start, goal));
    for q in &path.configs {
        assert!(space.contains(q));
    }
}

fn random_free(exact: &Exact, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let space = exact.world().arm().joint_space();
    loop {
        let q = space.sample(rng);
        if exact.clearance(&q) > 1e-3 {
            return q;
        }
    }
}

/// Plans many seeded queries with every planner in both modes; returns, per mode, the number
/// of paths and of paths with a colliding segment.
fn sweep(
    world: &World,
    samples: usize,
    roadmap_seeds: u64,
    queries: usize,
    resolution: f64,
    fixed: Option<(&[f64], &[f64])>,
) -> [(usize, usize); 2] {
    let exact = Exact::new(world.clone());
    let space = world.arm().joint_space();
    let mut out = [(0, 0); 2];
    for (m, mode) in [EdgeMode::Discrete { resolution }, EdgeMode::Certified]
        .into_iter()
        .enumerate()
    {
        for planner in Planner::ALL {
            for seed in 0..roadmap_seeds {
                let params = PrmParams {
                    planner,
                    samples,
                    seed,
                    edges: mode,
                    ..PrmParams::default()
                };
                let mut roadmap = build_roadmap(&exact, &params).expect("roadmap");
                let mut rng = ChaCha8Rng::seed_from_u64(1000 + seed);
                for qi in 0..queries {
                    let (s, g) = if let (0, Some((s, g))) = (qi, fixed) {
                        (s.to_vec(), g.to_vec())
                    } else {
                        (random_free(&exact, &mut rng), random_free(&exact, &mut rng))
                    };
                    let answer = match query(&mut roadmap, &exact, &s, &g) {
                        Ok(a) => a,
                        Err(PlanError::NoPath { .. }) => continue,
                        Err(e) => panic!("{e}"),
                    };
                    let smoothing = Smoothing {
                        iterations: 50,
                        seed: qi as u64,
                    };
                    let (smoothed, _) = smooth_answer(&exact, &roadmap, answer.clone(), &smoothing)
                        .expect("smooth");
                    for path in [&answer.path, &smoothed] {
                        check_path_shape(&space, path, &s, &g);
                        let (bad_points, bad_segments) = dense_collisions(world, path);
                        assert_eq!(bad_points, 0, "{planner} {mode:?}: a waypoint collides");
                        if mode == EdgeMode::Certified {
                            assert_eq!(
                                bad_segments, 0,
                                "{planner} certified seed {seed} query {qi}: a segment collides"
                            );
                        }
                    }
                    out[m].0 += 1;
                    out[m].1 += usize::from(dense_collisions(world, &smoothed).1 > 0);
                }
            }
        }
    }
    out
}

#[test]
fn seed_problem_every_planner_both_modes_dense_rechecked() {
    let world = seed_world(AngleConvention::Absolute, 0.0);
    let [discrete, certified] = sweep(&world, 300, 4, 15, 0.0444, Some((&SEED_START, &SEED_GOAL)));
    // 3 planners × 4 roadmaps × 15 queries per mode, minus those between components.
    assert!(certified.0 >= 80, "{certified:?}");
    assert!(discrete.0 >= 80, "{discrete:?}");
    assert_eq!(certified.1, 0);
    eprintln!(
        "seed: discrete paths through obstacles {}/{}",
        discrete.1, discrete.0
    );
}

#[test]
fn seed_problem_with_capsules_and_relative_angles() {
    let world = seed_world(AngleConvention::Relative, 0.01);
    let [_, certified] = sweep(
        &world,
        300,
        2,
        10,
        0.01,
        Some((&[FRAC_PI_2, 0.0], &[PI, 0.0])),
    );
    assert!(certified.0 >= 30, "{certified:?}");
    assert_eq!(certified.1, 0);
}

#[test]
fn clutter7_every_planner_both_modes_dense_rechecked() {
    let world = clutter7_world();
    let zero = [0.0; 7];
    let goal = [PI, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let [discrete, certified] = sweep(&world, 400, 2, 4, 0.0831, Some((&zero, &goal)));
    assert!(certified.0 >= 12, "{certified:?}");
    assert!(discrete.0 >= 12, "{discrete:?}");
    assert_eq!(certified.1, 0);
}

#[test]
fn clutter7_reference_query_is_solved() {
    let world = clutter7_world();
    let exact = Exact::new(world.clone());
    let mut start = vec![0.0; 7];
    let mut goal = vec![0.0; 7];
    goal[0] = PI;
    let params = PrmParams {
        samples: 2000,
        seed: 1,
        ..PrmParams::default()
    };
    let result = plan5(&exact, &params, &start, &goal, &Smoothing::default()).expect("plan");
    assert_eq!(dense_collisions(&world, &result.path), (0, 0));
    start[0] = 0.0;
    goal[0] = PI;
    check_path_shape(&world.arm().joint_space(), &result.path, &start, &goal);
}

#[test]
fn certified_edges_respect_self_collision() {
    // A 5-link arm folding over itself, no obstacles: only self-collision constrains it.
    let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![0.3, 0.3, 0.3, 0.3, 0.3])
        .expect("arm")
        .with_link_radius(0.02)
        .expect("radius");
    let world = World::new(arm, vec![]).with_self_collision(true);
    let exact = Exact::new(world.clone());
    let space = world.arm().joint_space();
    let mut v = MotionValidator::new(&exact, EdgeMode::Certified).expect("validator");
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut accepted = 0;
    for _ in 0..300 {
        let a = space.sample(&mut rng);
        let mut b = a.clone();
        for x in &mut b {
            *x += 1.5 * (rng.random::<f64>() - 0.5);
        }
        if v.motion_valid(&a, &b) {
            accepted += 1;
            let path = Path::new(&space, vec![a, space.canonical(&b)]);
            assert_eq!(dense_collisions(&world, &path), (0, 0));
        }
    }
    assert!(accepted > 20, "{accepted}");
}

#[test]
fn certified_refuses_what_discrete_misses() {
    // A thin disc swept through between two discrete checks.
    let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0]).expect("arm");
    let world = World::new(arm, discs(&[(0.0, 1.0, 0.001)]));
    let exact = Exact::new(world);
    let (a, b) = ([FRAC_PI_2 - 0.05], [FRAC_PI_2 + 0.05]);
    let mut discrete =
        MotionValidator::new(&exact, EdgeMode::Discrete { resolution: 0.04 }).expect("validator");
    assert!(
        discrete.motion_valid(&a, &b),
        "the coarse step jumps over it"
    );
    let mut certified = MotionValidator::new(&exact, EdgeMode::Certified).expect("validator");
    assert!(!certified.motion_valid(&a, &b));
    assert!(certified.motion_valid(&[0.0], &[1.5]));
    // Tangent at the end of the motion: refused, and it terminates.
    let touch = FRAC_PI_2 - (0.001f64).asin();
    assert!(!certified.motion_valid(&[0.0], &[touch]));
}

#[test]
fn discrete_checks_ends_first_and_stops_at_first_collision() {
    let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0]).expect("arm");
    let world = World::new(arm, discs(&[(0.0, 1.0, 0.01)]));
    let exact = Exact::new(world);
    let mut v = MotionValidator::new(&exact, EdgeMode::discrete()).expect("validator");
    // The end collides: found by the first checks, not after the whole edge.
    assert!(!v.motion_valid(&[0.0], &[FRAC_PI_2]));
    assert!(v.checks() <= 2, "{}", v.checks());
    let before = v.checks();
    // The middle collides: the rake's first round (the middle of each of its blocks, one
    // batch) finds it right after the ends.
    assert!(!v.motion_valid(&[FRAC_PI_2 - 1.0], &[FRAC_PI_2 + 1.0]));
    let first_round = 2 + cspace_collision::LANES as u64;
    assert!(
        v.checks() - before <= first_round,
        "{}",
        v.checks() - before
    );
}

/// The discrete edge check one configuration at a time, as it was before points were placed
/// in batches: the interior points in bisection order, each through the checker's own
/// `collides`, to the first collision. Its verdict and the number of configurations checked.
fn discrete_reference(
    checker: &dyn CollisionChecker,
    a: &[f64],
    b: &[f64],
    resolution: f64,
) -> (bool, u64) {
    let space = checker.world().arm().joint_space();
    let delta = space.difference(a, b);
    let n = (delta.iter().map(|d| d * d).sum::<f64>().sqrt() / resolution).ceil() as u32;
    if n < 2 {
        return (true, 0);
    }
    let mut intervals = std::collections::VecDeque::from([(0u32, n)]);
    let mut checks = 0;
    let mut q = vec![0.0; a.len()];
    while let Some((lo, hi)) = intervals.pop_front() {
        if hi - lo < 2 {
            continue;
        }
        let mid = lo + (hi - lo) / 2;
        let t = mid as f64 * (1.0 / n as f64);
        for ((q, &x), &d) in q.iter_mut().zip(a).zip(&delta) {
            *q = x + t * d;
        }
        checks += 1;
        if checker.collides(&q) {
            return (false, checks);
        }
        intervals.push_back((lo, mid));
        intervals.push_back((mid, hi));
    }
    (true, checks)
}

#[test]
fn batched_discrete_edges_match_one_configuration_at_a_time() {
    // Rakes over the batch path: the same verdict as one configuration at a time in bisection
    // order (and the same count of checks on a free edge), for exact and conservative
    // checkers, both angle conventions, segments and capsules, short and long edges.
    let mut worlds = vec![
        seed_world(AngleConvention::Absolute, 0.0),
        seed_world(AngleConvention::Relative, 0.0),
        seed_world(AngleConvention::Relative, 0.02),
        clutter7_world(),
    ];
    let clutter_abs = clutter7_world();
    let arm = clutter_abs
        .arm()
        .clone()
        .with_convention(AngleConvention::Absolute);
    worlds.push(World::new(arm, clutter_abs.obstacles().to_vec()));
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut edges, mut refused) = (0, 0);
    for world in &worlds {
        let checkers: Vec<Box<dyn CollisionChecker>> = vec![
            Box::new(Exact::new(world.clone())),
            Box::new(cspace_collision::CircleTree::new(world.clone(), 4).expect("depth 4")),
        ];
        let space = world.arm().joint_space();
        for checker in &checkers {
            for resolution in [0.0444, 0.0831, 0.01] {
                let mut v =
                    MotionValidator::new(checker.as_ref(), EdgeMode::Discrete { resolution })
                        .expect("validator");
                for _ in 0..300 {
                    let a = space.sample(&mut rng);
                    let b: Vec<f64> = if rng.random::<bool>() {
                        space.sample(&mut rng)
                    } else {
                        a.iter().map(|x| x + rng.random_range(-0.3..0.3)).collect()
                    };
                    let before = v.checks();
                    let ok = v.motion_valid_between(&a, &[], &b, &[]);
                    let (want, checks) = discrete_reference(checker.as_ref(), &a, &b, resolution);
                    // Rakes take the bisection order a round of LANES points at a time: the
                    // same verdict; a free edge checks every interior point either way, a
                    // colliding one finishes the round of its first collision.
                    assert_eq!(ok, want, "{a:?} → {b:?}");
                    let counted = v.checks() - before;
                    if ok {
                        assert_eq!(counted, checks, "{a:?} → {b:?}");
                    } else {
                        let lanes = cspace_collision::LANES as u64;
                        assert!(
                            counted >= checks && counted < checks + lanes,
                            "{a:?} → {b:?}: {counted} checks, {checks} one at a time"
                        );
                    }
                    edges += 1;
                    refused += usize::from(!ok);
                }
            }
        }
    }
    assert!(
        refused > edges / 10 && refused < edges * 9 / 10,
        "{refused} of {edges}"
    );
}

#[test]
fn paths_cross_the_seam_the_short_way() {
    // Link 0 can't point left (a disc at (−0.35, 0) sits on it), so from θ0 = 0.5 to
    // θ0 = 2π − 0.5 the only way crosses 0.
    let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![0.5, 0.3]).expect("arm");
    let world = World::new(arm, discs(&[(-0.35, 0.0, 0.05)]));
    let exact = Exact::new(world.clone());
    let space = world.arm().joint_space();
    let (s, g) = ([0.5, 0.0], [TAU - 0.5, 0.0]);
    for planner in Planner::ALL {
        for mode in [EdgeMode::Certified, EdgeMode::discrete()] {
            let params = PrmParams {
                planner,
                samples: 300,
                seed: 3,
                edges: mode,
                ..PrmParams::default()
            };
            let result = plan5(&exact, &params, &s, &g, &Smoothing::default()).expect("plan");
            let p = &result.path;
            check_path_shape(&space, p, &s, &g);
            if mode == EdgeMode::Certified {
                assert_eq!(dense_collisions(&world, p), (0, 0));
            }
            // Crossing 0 the short way, continuously: joint 0 runs on below 0 (no step of more
            // than π on any joint) and ends at the goal's angle written as −0.5.
            for w in p.configs.windows(2) {
                for (a, b) in w[0].iter().zip(&w[1]) {
                    assert!((b - a).abs() <= PI, "{planner}: a jump in {:?}", p.configs);
                }
            }
            let end = p.configs.last().expect("an end");
            assert!((end[0] - (g[0] - TAU)).abs() < 1e-12, "{planner}: {end:?}");
            // Joint 0 never goes the long way: its total travel is about 1 rad, not 2π − 1.
            let travel: f64 = p
                .configs
                .windows(2)
                .map(|w| cspace_arm::wrap_angle(w[1][0] - w[0][0]).abs())
                .sum();
            assert!(travel < PI, "{planner}: travel {travel}");
        }
    }
}

#[test]
fn astar_on_the_roadmap_equals_dijkstra() {
    let world = seed_world(AngleConvention::Absolute, 0.0);
    let exact = Exact::new(world);
    for planner in [Planner::Prm, Planner::PrmStar] {
        let params = PrmParams {
            planner,
            samples: 400,
            seed: 11,
            ..PrmParams::default()
        };
        let roadmap = build_roadmap(&exact, &params).expect("roadmap");
        let g = roadmap.graph();
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let mut compared = 0;
        for t in 0..60 {
            let a = NodeIndex::new(rng.random_range(0..roadmap.node_count()));
            let mut b = NodeIndex::new(rng.random_range(0..roadmap.node_count()));
            if t % 4 != 0 {
                // Mostly pairs that are connected.
                let same: Vec<usize> = (0..roadmap.node_count())
                    .filter(|&i| roadmap.components()[i] == roadmap.components()[a.index()])
                    .collect();
                b = NodeIndex::new(same[rng.random_range(0..same.len())]);
            }
            let dist = petgraph::algo::dijkstra(g, a, Some(b), |e| e.weight().cost);
            match (roadmap_path(&roadmap, a, b), dist.get(&b)) {
                (Some((cost, nodes)), Some(&d)) => {
                    assert!((cost - d).abs() < 1e-9, "{cost} vs {d}");
                    assert_eq!(nodes.first(), Some(&a));
                    assert_eq!(nodes.last(), Some(&b));
                    compared += 1;
                }
                (None, None) => {
                    assert_ne!(
                        roadmap.components()[a.index()],
                        roadmap.components()[b.index()]
                    );
                }
                (x, y) => panic!("A* {x:?} vs Dijkstra {y:?}"),
            }
        }
        assert!(compared > 30);
    }
}

fn seed_plan_json(seed: u64, planner: Planner) -> (Vec<u8>, Vec<u8>) {
    let world = seed_world(AngleConvention::Absolute, 0.0);
    let exact = Exact::new(world);
    let params = PrmParams {
        planner,
        samples: 400,
        seed,
        ..PrmParams::default()
    };
    let result = plan5(
        &exact,
        &params,
        &SEED_START,
        &SEED_GOAL,
        &Smoothing::default(),
    )
    .expect("plan");
    let (roadmap, report) = timeless_bytes(&result, planner.name(), AngleConvention::Absolute);
    (report, roadmap)
}

/// A plan's saved roadmap bytes and its path report (JSON) with the times zeroed: times differ
/// run to run, everything else must not.
fn timeless_bytes(result: &Plan, planner: &str, convention: AngleConvention) -> (Vec<u8>, Vec<u8>) {
    let mut roadmap = Vec::new();
    result
        .roadmap
        .as_ref()
        .expect("a roadmap planner")
        .save(&mut roadmap)
        .expect("save");
    let mut report = PathReport::new(planner, convention, &result.path, result.stats);
    report.stats.build_ms = 0.0;
    report.stats.query_ms = 0.0;
    report.stats.smooth_ms = 0.0;
    (roadmap, serde_json::to_vec(&report).expect("json"))
}

#[test]
fn same_seed_gives_identical_output() {
    for planner in Planner::ALL {
        let a = seed_plan_json(5, planner);
        let b = seed_plan_json(5, planner);
        assert_eq!(a, b, "{planner}");
        let c = seed_plan_json(6, planner);
        assert_ne!(a.1, c.1, "another seed gives another roadmap");
    }
}

/// A plan on `world` in a rayon pool of `threads` threads: the saved roadmap bytes and the
/// path report without its times.
fn plan_bytes_on(
    threads: usize,
    world: &World,
    params: &PrmParams,
    start: &[f64],
    goal: &[f64],
) -> (Vec<u8>, Vec<u8>) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    assert_eq!(pool.current_num_threads(), threads);
    let exact = Exact::new(world.clone());
    let result = pool
        .install(|| plan5(&exact, params, start, goal, &Smoothing::default()))
        .expect("plan");
    timeless_bytes(&result, params.planner.name(), world.arm().convention())
}

#[test]
fn roadmaps_and_paths_do_not_depend_on_the_thread_count() {
    let seed = seed_world(AngleConvention::Absolute, 0.0);
    let clutter = clutter7_world();
    let clutter_start = vec![0.0; 7];
    let mut clutter_goal = vec![0.0; 7];
    clutter_goal[0] = PI;
    let cases: [(&World, &[f64], &[f64], usize); 2] = [
        (&seed, &SEED_START, &SEED_GOAL, 700),
        (&clutter, &clutter_start, &clutter_goal, 1500),
    ];
    for (world, start, goal, samples) in cases {
        for planner in Planner::ALL {
            for edges in [EdgeMode::Certified, EdgeMode::discrete()] {
                let params = PrmParams {
                    planner,
                    samples,
                    seed: 1,
                    edges,
                    ..PrmParams::default()
                };
                let one = plan_bytes_on(1, world, &params, start, goal);
                let many = plan_bytes_on(16, world, &params, start, goal);
                let what = format!("{} links, {planner}, {}", world.arm().dof(), edges.name());
                assert!(one.0 == many.0, "roadmap files differ: {what}");
                assert!(one.1 == many.1, "paths differ: {what}");
                assert!(one.0.len() > 10_000, "{what}: a real roadmap");
            }
        }
    }
}

#[test]
fn large_roadmaps_do_not_depend_on_the_thread_count() {
    // Past the sizes where the kd-tree's halves are built in parallel (clutter7) and the
    // grid's searches run in many tasks (seed).
    let seed = seed_world(AngleConvention::Relative, 0.0);
    let clutter = clutter7_world();
    let mut clutter_goal = vec![0.0; 7];
    clutter_goal[0] = PI;
    let seed_start = [PI / 2.0, 0.0];
    let seed_goal = [PI, 0.0];
    let cases: [(&World, &[f64], &[f64], f64); 2] = [
        (&seed, &seed_start, &seed_goal, 0.0444),
        (&clutter, &[0.0; 7], &clutter_goal, 0.0831),
    ];
    for (world, start, goal, resolution) in cases {
        for edges in [EdgeMode::Certified, EdgeMode::Discrete { resolution }] {
            let params = PrmParams {
                samples: 6000,
                seed: 3,
                edges,
                ..PrmParams::default()
            };
            let one = plan_bytes_on(1, world, &params, start, goal);
            let three = plan_bytes_on(3, world, &params, start, goal);
            let what = format!("{} links, {}", world.arm().dof(), edges.name());
            assert!(one.0 == three.0, "roadmap files differ: {what}");
            assert!(one.1 == three.1, "paths differ: {what}");
        }
    }
}

#[test]
fn save_load_query_round_trip() {
    let world = seed_world(AngleConvention::Absolute, 0.0);
    let exact = Exact::new(world);
    for planner in Planner::ALL {
        for mode in [EdgeMode::Certified, EdgeMode::discrete()] {
            let params = PrmParams {
                planner,
                samples: 300,
                seed: 9,
                edges: mode,
                ..PrmParams::default()
            };
            let mut built = build_roadmap(&exact, &params).expect("roadmap");
            built.set_fingerprint("seed-absolute");
            let mut bytes = Vec::new();
            built.save(&mut bytes).expect("save");
            let mut loaded = Roadmap::load(bytes.as_slice(), "seed-absolute").expect("load");
            assert_eq!(loaded.node_count(), built.node_count());
            assert_eq!(loaded.edge_count(), built.edge_count());
            assert_eq!(loaded.components(), built.components());
            let a = query(&mut built, &exact, &SEED_START, &SEED_GOAL).expect("query built");
            let b = query(&mut loaded, &exact, &SEED_START, &SEED_GOAL).expect("query loaded");
            assert_eq!(a.path, b.path, "{planner} {mode:?}");
        }
    }
}

#[test]
fn loading_checks_fingerprint_and_integrity() {
    let world = seed_world(AngleConvention::Absolute, 0.0);
    let exact = Exact::new(world);
    let mut roadmap = build_roadmap(
        &exact,
        &PrmParams {
            samples: 200,
            ..PrmParams::default()
        },
    )
    .expect("roadmap");
    roadmap.set_fingerprint("scene-a");
    let mut bytes = Vec::new();
    roadmap.save(&mut bytes).expect("save");
    let err = Roadmap::load(bytes.as_slice(), "scene-b").expect_err("other scene");
    assert!(
        matches!(err, PlanError::FingerprintMismatch { .. }),
        "{err}"
    );
    assert!(err.to_string().contains("scene-a"));
    // Truncated anywhere: refused, never a smaller roadmap.
    for cut in [1, bytes.len() / 3, bytes.len() / 2, bytes.len() - 1] {
        let err = Roadmap::load(&bytes[..cut], "scene-a").expect_err("truncated");
        assert!(matches!(err, PlanError::CorruptRoadmap { .. }), "{err}");
    }
    // One digit changed inside the nodes.
    let text = String::from_utf8(bytes.clone()).expect("utf8");
    let at = text.find("\"nodes\":[[").expect("nodes") + 12;
    let mut changed = text.clone().into_bytes();
    let pos = (at..changed.len())
        .find(|&i| changed[i].is_ascii_digit() && changed[i] != b'9')
        .expect("digit");
    changed[pos] += 1;
    let err = Roadmap::load(changed.as_slice(), "scene-a").expect_err("changed");
    assert!(matches!(err, PlanError::CorruptRoadmap { .. }), "{err}");
    // An edge dropped from the list (still valid JSON).
    let dropped = text
        .replacen("\"edges\":[[", "\"edges\":[", 1)
        .replacen("],[", "[", 0);
    assert!(Roadmap::load(dropped.as_bytes(), "scene-a").is_err());
    assert!(Roadmap::load(&b"not json"[..], "scene-a").is_err());
}

#[test]
fn errors_users_meet() {
    let world = seed_world(AngleConvention::Absolute, 0.0);
    let exact = Exact::new(world);
    let ok = PrmParams {
        samples: 100,
        ..PrmParams::default()
    };
    // Start in collision: names the link and obstacle.
    let inside = [PI - 0.55, PI - 0.3]; // pointing left-up into the first disc
    assert!(exact.collides(&inside));
    let err = plan5(&exact, &ok, &inside, &SEED_GOAL, &Smoothing::default()).expect_err("start");
    match &err {
        PlanError::InCollision { end, contacts, .. } => {
            assert_eq!(*end, End::Start);
            assert!(contacts.iter().any(|c| c.with == Hit::Obstacle(0)));
        }
        e => panic!("{e}"),
    }
    assert!(err.to_string().contains("touches obstacle 1"), "{err}");
    let err = plan5(&exact, &ok, &SEED_START, &inside, &Smoothing::default()).expect_err("goal");
    assert!(matches!(err, PlanError::InCollision { end: End::Goal, .. }));
    // Wrong dimension and non-finite angles.
    let err = plan5(&exact, &ok, &[0.0], &SEED_GOAL, &Smoothing::default()).expect_err("dim");
    assert!(matches!(
        err,
        PlanError::WrongDimension {
            expected: 2,
            got: 1,
            ..
        }
    ));
    let err = plan5(
        &exact,
        &ok,
        &[f64::NAN, 0.0],
        &SEED_GOAL,
        &Smoothing::default(),
    )
    .expect_err("nan");
    assert!(matches!(err, PlanError::BadConfiguration { .. }));
    // Bad parameters.
    for bad in [
        PrmParams {
            samples: 0,
            ..ok.clone()
        },
        PrmParams { k: 0, ..ok.clone() },
        PrmParams {
            edges: EdgeMode::Discrete { resolution: 0.0 },
            ..ok.clone()
        },
        PrmParams {
            edges: EdgeMode::Discrete { resolution: -1.0 },
            ..ok.clone()
        },
        PrmParams {
            edges: EdgeMode::Discrete {
                resolution: f64::NAN,
            },
            ..ok.clone()
        },
        PrmParams {
            edges: EdgeMode::Discrete {
                resolution: f64::INFINITY,
            },
            ..ok.clone()
        },
        PrmParams {
            max_draws: Some(0),
            ..ok.clone()
        },
        PrmParams {
            samples: usize::MAX,
            ..ok.clone()
        },
    ] {
        let err = build_roadmap(&exact, &bad).expect_err("bad parameter");
        assert!(matches!(err, PlanError::BadParameter { .. }), "{err}");
    }
    // The draw limit.
    let err = build_roadmap(
        &exact,
        &PrmParams {
            samples: 100,
            max_draws: Some(50),
            ..ok.clone()
        },
    )
    .expect_err("draws");
    assert!(
        matches!(
            err,
            PlanError::DrawLimit {
                draws: 50,
                wanted: 100,
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn no_path_says_why() {
    // A 1-link arm between two discs: two free arcs, start in one, goal in the other.
    let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0]).expect("arm");
    let world = World::new(arm, discs(&[(0.0, 0.8, 0.1), (0.0, -0.8, 0.1)]));
    let exact = Exact::new(world);
    for planner in Planner::ALL {
        let params = PrmParams {
            planner,
            samples: 100,
            ..PrmParams::default()
        };
        let err =
            plan5(&exact, &params, &[0.0], &[PI], &Smoothing::default()).expect_err("no path");
        match err {
            PlanError::NoPath {
                different_components,
                nodes,
                components,
                ..
            } => {
                assert_eq!(nodes, 100);
                if planner != Planner::LazyPrm {
                    assert!(different_components, "{planner}");
                    assert_eq!(components, 2);
                }
            }
            e => panic!("{planner}: {e}"),
        }
        let msg = plan5(&exact, &params, &[0.0], &[PI], &Smoothing::default())
            .expect_err("no path")
            .to_string();
        assert!(
            msg.contains("100 nodes") && msg.contains("more samples"),
            "{msg}"
        );
    }
}

#[test]
fn goal_as_end_effector_point() {
    // 2-link: plans to whichever IK solution it reaches.
    let world = seed_world(AngleConvention::Absolute, 0.0);
    let exact = Exact::new(world.clone());
    let target = Point2::new(0.2, 0.45);
    for planner in Planner::ALL {
        let mut roadmap = build_roadmap(
            &exact,
            &PrmParams {
                planner,
                samples: 300,
                ..PrmParams::default()
            },
        )
        .expect("roadmap");
        let answer = query_point(
            &mut roadmap,
            &exact,
            &SEED_START,
            target,
            &GoalRegion::default(),
        )
        .expect("query");
        let end = answer.path.configs.last().expect("goal");
        let tip = world.arm().end_effector(end).expect("dims");
        assert!((tip - target).norm() < 1e-9, "{tip}");
        assert_eq!(dense_collisions(&world, &answer.path), (0, 0));
    }
    // Out of reach: a typed error.
    let mut roadmap = build_roadmap(
        &exact,
        &PrmParams {
            samples: 50,
            ..PrmParams::default()
        },
    )
    .expect("roadmap");
    let err = query_point(
        &mut roadmap,
        &exact,
        &SEED_START,
        Point2::new(2.0, 2.0),
        &GoalRegion::default(),
    )
    .expect_err("unreachable");
    assert!(matches!(err, PlanError::GoalUnreachable { .. }));

    // 7-link: a goal region of numerical IK solutions.
    let world = clutter7_world();
    let exact = Exact::new(world.clone());
    let mut v = MotionValidator::new(&exact, EdgeMode::Certified).expect("validator");
    let target = Point2::new(0.8, 0.6);
    let goals = goal_configurations(&mut v, target, &GoalRegion::default()).expect("goals");
    assert!(goals.len() > 3);
    for g in &goals {
        assert!((world.arm().end_effector(g).expect("dims") - target).norm() <= 1e-6);
        assert!(!exact.collides(g));
    }
    let mut roadmap = build_roadmap(
        &exact,
        &PrmParams {
            samples: 1500,
            ..PrmParams::default()
        },
    )
    .expect("roadmap");
    let answer = query_point(
        &mut roadmap,
        &exact,
        &[0.0; 7],
        target,
        &GoalRegion::default(),
    )
    .expect("query");
    let end = answer.path.configs.last().expect("goal");
    assert!((world.arm().end_effector(end).expect("dims") - target).norm() <= 1e-6);
    assert_eq!(dense_collisions(&world, &answer.path), (0, 0));
}

#[test]
fn smoothing_never_lengthens_and_reports_both_lengths() {
    let world = seed_world(AngleConvention::Absolute, 0.0);
    let exact = Exact::new(world.clone());
    let mut roadmap = build_roadmap(
        &exact,
        &PrmParams {
            samples: 500,
            ..PrmParams::default()
        },
    )
    .expect("roadmap");
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut shortened = 0;
    let mut paths = 0;
    for i in 0..60 {
        let (s, g) = (random_free(&exact, &mut rng), random_free(&exact, &mut rng));
        let Ok(answer) = query(&mut roadmap, &exact, &s, &g) else {
            continue;
        };
        let before = answer.path.length;
        // A direct start–goal edge can't get shorter.
        paths += usize::from(answer.path.configs.len() > 2);
        let (p, stats) = smooth_answer(
            &exact,
            &roadmap,
            answer,
            &Smoothing {
                iterations: 100,
                seed: i,
            },
        )
        .expect("smooth");
        assert!(p.length <= before + 1e-12);
        assert_eq!(p.length_before_smoothing, before);
        assert!(stats.smooth_ms >= 0.0);
        shortened += usize::from(p.length < before - 1e-9);
        assert_eq!(dense_collisions(&world, &p), (0, 0));
    }
    assert!(shortened * 4 >= paths * 3, "{shortened} of {paths}");
    assert!(paths >= 3, "{paths}");
}

#[test]
fn stats_have_exactly_the_path_json_fields() {
    let world = seed_world(AngleConvention::Absolute, 0.0);
    let exact = Exact::new(world);
    let result = plan5(
        &exact,
        &PrmParams {
            samples: 200,
            ..PrmParams::default()
        },
        &SEED_START,
        &SEED_GOAL,
        &Smoothing::default(),
    )
    .expect("plan");
    let v = serde_json::to_value(result.stats).expect("json");
    let mut keys: Vec<&String> = v.as_object().expect("object").keys().collect();
    keys.sort();
    assert_eq!(
        keys,
        [
            "build_ms",
            "collision_checks",
            "components",
            "edges",
            "nodes",
            "query_ms",
            "samples",
            "smooth_ms"
        ]
    );
    assert_eq!(result.stats.nodes, 200);
    assert!(result.stats.samples >= 200);
    assert_eq!(
        Some(result.stats.edges),
        result.roadmap.as_ref().map(Roadmap::edge_count)
    );
    assert!(result.stats.collision_checks > result.stats.samples as u64);
    let report = PathReport::new("prm", AngleConvention::Absolute, &result.path, result.stats);
    let v = serde_json::to_value(&report).expect("json");
    assert_eq!(v["angles"], "absolute");
    assert_eq!(v["planner"], "prm");
}

#[test]
fn prm_star_k_and_lazy_edges() {
    let p = PrmParams {
        planner: Planner::PrmStar,
        ..PrmParams::default()
    };
    // ⌈e (1 + 1/2) ln 1000⌉ = ⌈28.17⌉
    assert_eq!(p.roadmap_k(1000, 2), 29);
    assert_eq!(p.roadmap_k(20000, 7), 31);
    let world = seed_world(AngleConvention::Absolute, 0.0);
    let exact = Exact::new(world);
    let lazy = build_roadmap(
        &exact,
        &PrmParams {
            planner: Planner::LazyPrm,
            samples: 300,
            ..PrmParams::default()
        },
    )
    .expect("lazy");
    let eager = build_roadmap(
        &exact,
        &PrmParams {
            samples: 300,
            ..PrmParams::default()
        },
    )
    .expect("eager");
    assert!(lazy.edge_count() > eager.edge_count());
    assert!(lazy.graph().edge_weights().all(|e| !e.checked));
    assert!(lazy.stats().collision_checks < eager.stats().collision_checks);
    assert_eq!(eager.segments().count(), eager.edge_count());
    let space = eager.space().clone();
    for ((a, b), e) in eager.segments().zip(eager.graph().edge_weights()) {
        assert!((space.distance(a, b) - e.cost).abs() < 1e-12);
    }
}

#[test]
fn culled_clearances_are_lower_bounds_and_culled_answers_equal_the_checker() {
    for world in [
        clutter7_world(),
        seed_world(AngleConvention::Relative, 0.01),
    ] {
        let exact = Exact::new(world.clone());
        let space = world.arm().joint_space();
        let mut v = MotionValidator::new(&exact, EdgeMode::Certified).expect("validator");
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let d = space.dim();
        let (mut mine, mut theirs) = (vec![0.0; d], vec![0.0; d]);
        let mut equal = 0;
        for _ in 0..2000 {
            let q = space.sample(&mut rng);
            let valid = v.valid_with_clearances(&q, &mut mine);
            exact.link_clearances_into(&q, &mut theirs);
            assert_eq!(valid, theirs.iter().all(|&c| c >= CERTIFIED_EPSILON));
            for (m, t) in mine.iter().zip(&theirs) {
                assert!(*m <= *t + 1e-15, "{m} > {t}");
                equal += usize::from((m - t).abs() < 1e-12);
            }
        }
        // Mostly exact: the lower bound only stands in for obstacles out of a link's reach.
        assert!(equal * 2 > 2000 * d, "{equal}");
    }
}

#[test]
fn tiny_roadmaps_and_mismatched_arms() {
    let world = seed_world(AngleConvention::Absolute, 0.0);
    let exact = Exact::new(world);
    for samples in [1, 2, 5] {
        let mut roadmap = build_roadmap(
            &exact,
            &PrmParams {
                samples,
                k: 10,
                ..PrmParams::default()
            },
        )
        .expect("roadmap");
        assert_eq!(roadmap.node_count(), samples);
        assert!(roadmap.edge_count() <= samples * (samples - 1) / 2);
        match query(&mut roadmap, &exact, &SEED_START, &SEED_GOAL) {
            Ok(a) => assert_eq!(dense_collisions(exact.world(), &a.path), (0, 0)),
            Err(PlanError::NoPath { nodes, .. }) => assert_eq!(nodes, samples),
            Err(e) => panic!("{e}"),
        }
        assert_eq!(
            roadmap.node_count(),
            samples,
            "query nodes are removed again"
        );
    }
    let mut roadmap = build_roadmap(
        &exact,
        &PrmParams {
            samples: 50,
            ..PrmParams::default()
        },
    )
    .expect("roadmap");
    let seven = Exact::new(clutter7_world());
    let err = query(&mut roadmap, &seven, &[0.0; 7], &[1.0; 7]).expect_err("7 joints");
    assert!(matches!(err, PlanError::SpaceMismatch { .. }), "{err}");
    assert_eq!(err.exit_code(), 2);
}

/// A checker that answers like `Exact` but reports only lower bounds of its clearances (half
/// the true distance), and counts the clearance computations it makes.
struct HalfClearance {
    exact: Exact,
    clearance_calls: std::sync::atomic::AtomicU64,
}

impl CollisionChecker for HalfClearance {
    fn name(&self) -> &'static str {
        "half-clearance"
    }
    fn world(&self) -> &World {
        self.exact.world()
    }
    fn verdicts(&self) -> cspace_collision::Verdicts {
        cspace_collision::Verdicts::Exact
    }
    fn link_hits(&self, a: Point2<f64>, b: Point2<f64>, o: usize) -> bool {
        self.exact.link_hits(a, b, o)
    }
    fn links_touch(&self, a: (Point2<f64>, Point2<f64>), b: (Point2<f64>, Point2<f64>)) -> bool {
        self.exact.links_touch(a, b)
    }
    fn clearances(&self) -> cspace_collision::Clearances {
        cspace_collision::Clearances::LowerBound
    }
    fn link_clearances_into(&self, q: &[f64], out: &mut [f64]) {
        self.clearance_calls
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        self.exact.link_clearances_into(q, out);
        out.iter_mut().for_each(|c| *c *= 0.5);
    }
}

#[test]
fn certified_edges_use_the_checkers_own_clearances() {
    let world = seed_world(AngleConvention::Absolute, 0.0);
    let exact = Exact::new(world.clone());
    let half = HalfClearance {
        exact: exact.clone(),
        clearance_calls: Default::default(),
    };
    let params = PrmParams {
        samples: 200,
        seed: 4,
        ..PrmParams::default()
    };
    let r_exact = build_roadmap(&exact, &params).expect("exact roadmap");
    let r_half = build_roadmap(&half, &params).expect("lower-bound roadmap");
    // The checker's clearances were asked, and the smaller steps cost more probes.
    assert!(
        half.clearance_calls
            .load(std::sync::atomic::Ordering::Relaxed)
            > 0
    );
    assert!(r_half.stats().collision_checks > r_exact.stats().collision_checks);
    for (a, b) in r_half.segments() {
        let path = Path::new(r_half.space(), vec![a.to_vec(), b.to_vec()]);
        assert_eq!(dense_collisions(&world, &path), (0, 0));
    }
}

#[test]
fn a_checker_without_clearances_cannot_certify() {
    let world = seed_world(AngleConvention::Absolute, 0.0);
    let tree = cspace_collision::CircleTree::with_default_depth(world);
    let err = MotionValidator::new(&tree, EdgeMode::Certified)
        .err()
        .expect("the tree has no clearances");
    assert!(matches!(err, PlanError::CannotCertify { .. }), "{err}");
    assert!(err.to_string().contains("`tree`"), "{err}");
    let err = build_roadmap(&tree, &PrmParams::default()).expect_err("certified by default");
    assert!(matches!(err, PlanError::CannotCertify { .. }));
    // Discrete edges work with it.
    let params = PrmParams {
        samples: 100,
        edges: EdgeMode::discrete(),
        ..PrmParams::default()
    };
    assert_eq!(
        build_roadmap(&tree, &params)
            .expect("discrete")
            .node_count(),
        100
    );
}

mod rrt {
    use super::*;

    fn seed_relative() -> World {
        seed_world(AngleConvention::Relative, 0.0)
    }

    #[test]
    fn range_is_a_fifth_of_the_extent_and_matches_omplsteps() {
        // OMPL's discrete step on the benchmark problems is 1 % of the extent: 0.0444 and 0.0831.
        let two = JointSpace::torus(2).max_extent();
        let seven = JointSpace::torus(7).max_extent();
        assert!((0.01 * two - 0.0444).abs() < 1e-4);
        assert!((0.01 * seven - 0.0831).abs() < 1e-4);
        let p = RrtParams::default();
        assert!((p.range_in(&JointSpace::torus(2)) - 0.2 * two).abs() < 1e-15);
        let limited = JointSpace::new(vec![cspace_arm::JointKind::Limited { lo: -1.0, hi: 2.0 }]);
        assert!((limited.max_extent() - 3.0).abs() < 1e-15);
    }

    #[test]
    fn same_seed_same_path_other_seed_other_trees() {
        let exact = Exact::new(seed_relative());
        let (s, g) = ([FRAC_PI_2, 0.0], [PI, 0.0]);
        let run = |seed| {
            let p = RrtParams {
                seed,
                ..RrtParams::default()
            };
            rrt_connect(&exact, &p, &s, &g).expect("solved")
        };
        let (a, b, c) = (run(4), run(4), run(5));
        assert_eq!(a.answer.path, b.answer.path);
        assert_eq!(a.answer.stats.nodes, b.answer.stats.nodes);
        assert_eq!(
            a.answer.stats.collision_checks,
            b.answer.stats.collision_checks
        );
        assert!(a.answer.path != c.answer.path || a.answer.stats.nodes != c.answer.stats.nodes);
        // Stats describe the trees: edges = nodes − roots + the connection.
        let st = a.answer.stats;
        assert_eq!(st.nodes, a.trees.start_nodes() + a.trees.goal_nodes());
        assert_eq!(st.edges, st.nodes - 2 + 1);
        assert_eq!(a.trees.segments().count(), st.nodes - 2);
        assert!(st.build_ms >= 0.0 && st.query_ms >= 0.0 && st.samples >= 1);
    }

    #[test]
    fn edges_respect_the_range_and_paths_cross_the_seam_the_short_way() {
        let exact = Exact::new(seed_relative());
        let space = exact.world().arm().joint_space();
        for seed in 0..20 {
            let p = RrtParams {
                seed,
                range: Some(0.3),
                ..RrtParams::default()
            };
            let run = rrt_connect(&exact, &p, &[FRAC_PI_2, 0.0], &[PI, 0.0]).expect("solved");
            for (a, b) in run.trees.segments() {
                assert!(space.distance(a, b) <= 0.3 + 1e-9);
            }
            for w in run.answer.path.configs.windows(2) {
                assert!(space.distance(&w[0], &w[1]) <= 0.3 + 1e-9);
            }
        }
        // Start and goal either side of θ = 0: the direct short way crosses the seam.
        let free = Exact::new(World::new(seed_relative().arm().clone(), vec![]));
        let plan = plan_rrt_connect(
            &free,
            &RrtParams::default(),
            &[0.1, 0.0],
            &[TAU - 0.1, 0.0],
            &Smoothing::default(),
        )
        .expect("solved");
        assert!(
            (plan.path.length - 0.2).abs() < 1e-9,
            "{}",
            plan.path.length
        );
        assert!(plan.path.length_before_smoothing >= plan.path.length);
    }

    #[test]
    fn intermediate_states_add_nodes_at_the_validity_step() {
        let exact = Exact::new(seed_relative());
        let space = exact.world().arm().joint_space();
        let step = SEGMENT_FRACTION * space.max_extent();
        for edges in [EdgeMode::Certified, EdgeMode::discrete()] {
            let p = RrtParams {
                seed: 2,
                intermediate_states: true,
                edges,
                ..RrtParams::default()
            };
            let run = rrt_connect(&exact, &p, &[FRAC_PI_2, 0.0], &[PI, 0.0]).expect("solved");
            for (a, b) in run.trees.segments() {
                assert!(space.distance(a, b) <= step + 1e-9);
            }
            let (_, bad) = dense_collisions(exact.world(), &run.answer.path);
            assert!(edges != EdgeMode::Certified || bad == 0);
        }
    }

    #[test]
    fn goal_regions_root_the_goal_tree_and_errors_are_typed() {
        let exact = Exact::new(seed_relative());
        let arm = exact.world().arm().clone();
        let target = arm.end_effector(&[PI, 0.0]).expect("tip");
        let run = rrt_connect_point(
            &exact,
            &RrtParams::default(),
            &[FRAC_PI_2, 0.0],
            target,
            &GoalRegion::default(),
            &Termination::never(),
        )
        .expect("solved");
        let end = run.answer.path.configs.last().expect("end");
        assert!((arm.end_effector(end).expect("tip") - target).norm() < 1e-6);
        assert_eq!(
            run.answer.stats.edges,
            run.answer.stats.nodes - 1 - run.trees.goal_roots() + 1
        );

        // Start in collision, bad range, no iterations, and a stop condition.
        let inside = [PI - 0.3, 0.0];
        let hit = (0..628)
            .map(|i| [i as f64 * 0.01, 0.0])
            .find(|q| exact.collides(q))
            .unwrap_or(inside);
        assert!(matches!(
            rrt_connect(&exact, &RrtParams::default(), &hit, &[PI, 0.0]),
            Err(PlanError::InCollision { .. })
        ));
        let bad = RrtParams {
            range: Some(-1.0),
            ..RrtParams::default()
        };
        assert!(matches!(
            rrt_connect(&exact, &bad, &[FRAC_PI_2, 0.0], &[PI, 0.0]),
            Err(PlanError::BadParameter { name: "range", .. })
        ));
        let once = Termination::never().with_max_iterations(1);
        let e = rrt_connect_until(
            &exact,
            &RrtParams::default(),
            &[FRAC_PI_2, 0.0],
            &[vec![PI, 0.0]],
            &once,
        )
        .expect_err("stopped after one iteration");
        match e {
            PlanError::Terminated { stop, .. } => assert_eq!(stop, Stop::Iterations),
            // One iteration may already connect the trees on this easy problem.
            other => panic!("{other}"),
        }
        assert_eq!(once.iterations(), 2);
        assert_eq!(
            PlanError::Terminated {
                stop: Stop::Deadline,
                during: "growing the trees"
            }
            .exit_code(),
            1
        );
        // A goal no path reaches: the iteration limit.
        // Four small discs at mid-length of link 1, a quarter turn apart, wall it into its
        // quadrant: the goal in the opposite quadrant is out of reach.
        let c = 0.125;
        let walled = Exact::new(World::new(
            arm.clone(),
            discs(&[
                (0.5 + c, 0.5, 0.01),
                (0.5, 0.5 + c, 0.01),
                (0.5 - c, 0.5, 0.01),
                (0.5, 0.5 - c, 0.01),
            ]),
        ));
        let few = RrtParams {
            max_iterations: 50,
            ..RrtParams::default()
        };
        let r = rrt_connect(&walled, &few, &[FRAC_PI_4, 0.0], &[FRAC_PI_4 + PI, 0.0]);
        assert!(matches!(r, Err(PlanError::LimitExceeded { .. })), "{r:?}");
    }
}

/// A progress observer that sets a cancel flag at the first units reported done.
struct CancelOnFirstReport {
    flag: std::sync::Arc<std::sync::atomic::AtomicBool>,
    units: std::sync::atomic::AtomicU64,
    done: std::sync::atomic::AtomicU64,
}

impl CancelOnFirstReport {
    fn units(&self) -> u64 {
        self.units.load(std::sync::atomic::Ordering::Relaxed)
    }

    fn done(&self) -> u64 {
        self.done.load(std::sync::atomic::Ordering::Relaxed)
    }
}

impl cspace_collision::Observer for CancelOnFirstReport {
    fn start(&self, _: &str, units: u64, _: f64) {
        self.units
            .store(units, std::sync::atomic::Ordering::Relaxed);
    }

    fn inc(&self, units: u64) {
        self.done
            .fetch_add(units, std::sync::atomic::Ordering::Relaxed);
        self.flag.store(true, std::sync::atomic::Ordering::Relaxed);
    }
}

#[test]
fn termination_stops_roadmaps_queries_and_whole_runs() {
    let world = seed_world(AngleConvention::Absolute, 0.0);
    let exact = Exact::new(world);
    let params = PrmParams {
        samples: 300,
        seed: 2,
        ..PrmParams::default()
    };
    // An iteration cap fires inside construction: during sampling or during the edges.
    let capped = Termination::never().with_max_iterations(100);
    let err = build_roadmap_until(&exact, &params, &capped).expect_err("capped while sampling");
    assert!(
        matches!(
            err,
            PlanError::Terminated {
                stop: Stop::Iterations,
                during: "sampling"
            }
        ),
        "{err}"
    );
    let capped = Termination::never().with_max_iterations(1500);
    let err = build_roadmap_until(&exact, &params, &capped).expect_err("capped at the edges");
    assert!(
        matches!(
            err,
            PlanError::Terminated {
                during: "checking edges",
                ..
            }
        ),
        "{err}"
    );
    // A deadline already passed.
    let late = Termination::never().with_deadline(std::time::Instant::now());
    let err = build_roadmap_until(&exact, &params, &late).expect_err("late");
    assert!(
        matches!(
            err,
            PlanError::Terminated {
                stop: Stop::Deadline,
                ..
            }
        ),
        "{err}"
    );
    // A cancel flag set while the build runs (by its first progress report, as a user's
    // Ctrl-C would: no clock involved) stops it before its work is done. Were the flag ignored,
    // the build would complete and return a roadmap.
    let big = PrmParams {
        samples: 20_000,
        ..params.clone()
    };
    let flag = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let cancel = Termination::never().with_cancel_flag(flag.clone());
    let reports = std::sync::Arc::new(CancelOnFirstReport {
        flag,
        units: std::sync::atomic::AtomicU64::new(0),
        done: std::sync::atomic::AtomicU64::new(0),
    });
    let progress = cspace_collision::Progress::To(reports.clone());
    let err = build_roadmap_with_progress(&exact, &big, &cancel, &progress).expect_err("cancelled");
    assert!(
        matches!(
            err,
            PlanError::Terminated {
                stop: Stop::Cancelled,
                ..
            }
        ),
        "{err}"
    );
    let (done, units) = (reports.done(), reports.units());
    assert!(done > 0 && done < units, "{done} of {units} units done");
    // Queries: a terminated query is not reported as a collision or as no path.
    let mut roadmap = build_roadmap(&exact, &params).expect("roadmap");
    let stopped = Termination::never();
    stopped.cancel();
    let goal = Goal::Config(SEED_GOAL.to_vec());
    let err = query_goal(&mut roadmap, &exact, &SEED_START, &goal, &stopped).expect_err("query");
    assert!(
        matches!(
            err,
            PlanError::Terminated {
                during: "checking the query",
                ..
            }
        ),
        "{err}"
    );
    let ok = query_goal(
        &mut roadmap,
        &exact,
        &SEED_START,
        &goal,
        &Termination::never(),
    );
    assert!(ok.is_ok());
    // The whole run.
    let request = request_of(&params, Smoothing::default().iterations)
        .with_termination(Termination::never().with_max_iterations(1000));
    let err = plan(&exact, &SEED_START, &goal, &request).expect_err("whole run capped");
    assert!(matches!(err, PlanError::Terminated { .. }), "{err}");
    assert_eq!(err.exit_code(), 1);
}

#[test]
fn sample_along_spaces_samples_equally_and_goes_the_short_way() {
    let space = JointSpace::torus(2);
    let configs = vec![vec![5.8, 0.1], vec![0.5, 6.0], vec![1.0, 5.0]];
    let samples = sample_along(&space, &configs, 37);
    assert_eq!(samples.len(), 37);
    assert_eq!(samples[0], configs[0]);
    assert_eq!(samples[36], configs[2]);
    let total = path_length(&space, &configs);
    // Equal arc length between samples: a chord is shorter only where it cuts the corner at a
    // waypoint (two such here), never longer.
    let step = total / 36.0;
    let mut equal = 0;
    for w in samples.windows(2) {
        let d = space.distance(&w[0], &w[1]);
        assert!(d <= step + 1e-9, "{d} vs {step}");
        // No sample pair goes the long way round.
        assert!(d < 1.0);
        if (d - step).abs() < 1e-9 {
            equal += 1;
        }
    }
    assert!(equal >= 34, "{equal} of 36 steps equal");
}

#[test]
fn point_along_agrees_with_sample_along_and_skips_repeated_waypoints() {
    let space = JointSpace::torus(2);
    // A repeated waypoint (a segment of length 0) and a wrap across 0.
    let configs = vec![
        vec![5.8, 0.1],
        vec![0.5, 6.0],
        vec![0.5, 6.0],
        vec![1.0, 5.0],
    ];
    let path = Path::new(&space, configs.clone());
    let samples = path.sample(&space, 9);
    for (k, s) in samples.iter().enumerate() {
        let q = path.at(&space, k as f64 / 8.0).expect("non-empty");
        assert!(space.distance(&q, s) < 1e-12, "{k}: {q:?} vs {s:?}");
    }
    // The arc length from the start grows linearly with t.
    for k in 0..=8 {
        let t = k as f64 / 8.0;
        let q = point_along(&space, &configs, t).expect("non-empty");
        let mut upto: Vec<Vec<f64>> = Vec::new();
        let mut left = t * path.length;
        for w in configs.windows(2) {
            upto.push(w[0].clone());
            let d = space.distance(&w[0], &w[1]);
            if left <= d {
                break;
            }
            left -= d;
        }
        upto.push(q.clone());
        assert!(
            (path_length(&space, &upto) - t * path.length).abs() < 1e-9,
            "t = {t}"
        );
    }
    assert_eq!(
        point_along(&space, &configs, -1.0),
        Some(configs[0].clone())
    );
    assert_eq!(point_along(&space, &configs, 2.0).as_ref(), configs.last());
    assert_eq!(point_along(&space, &[], 0.5), None);
    assert_eq!(
        point_along(&space, &configs[1..3], 0.5),
        Some(configs[1].clone())
    );
    assert!(sample_along(&space, &[], 4).is_empty());
}

/// An observer recording every call, for the progress tests.
#[derive(Default)]
struct Recorder {
    calls: std::sync::Mutex<Vec<(&'static str, u64)>>,
}

impl cspace_collision::Observer for Recorder {
    fn start(&self, _what: &str, units: u64, _estimate_ns: f64) {
        self.calls.lock().expect("lock").push(("start", units));
    }
    fn inc(&self, units: u64) {
        self.calls.lock().expect("lock").push(("inc", units));
    }
    fn finish(&self) {
        self.calls.lock().expect("lock").push(("finish", 0));
    }
}

/// A whole plan on the seed problem with `progress`, in a pool of `threads`: the roadmap file
/// and the path report without its times.
fn seed_plan_with(
    params: &PrmParams,
    progress: cspace_collision::Progress,
    threads: usize,
) -> (Vec<u8>, Vec<u8>) {
    let exact = Exact::new(seed_world(AngleConvention::Absolute, 0.0));
    let planning = request_of(params, Smoothing::default().iterations).with_progress(progress);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    let goal = Goal::Config(SEED_GOAL.to_vec());
    let result = pool
        .install(|| plan(&exact, &SEED_START, &goal, &planning))
        .expect("plan");
    timeless_bytes(&result, params.planner.name(), AngleConvention::Absolute)
}

#[test]
fn roadmap_progress_reaches_its_length_and_changes_nothing() {
    use cspace_collision::{Progress, ProgressCounter};
    for planner in Planner::ALL {
        for edges in [EdgeMode::Certified, EdgeMode::discrete()] {
            let params = PrmParams {
                planner,
                samples: 700,
                seed: 2,
                edges,
                ..PrmParams::default()
            };
            let what = format!("{planner}, {}", edges.name());
            let hidden = seed_plan_with(&params, Progress::Hidden, 4);
            let counter = ProgressCounter::new();
            let counted = seed_plan_with(&params, Progress::to(counter.clone()), 4);
            assert!(
                hidden.0 == counted.0,
                "roadmaps differ with progress on: {what}"
            );
            assert!(
                hidden.1 == counted.1,
                "paths differ with progress on: {what}"
            );
            let k = params.roadmap_k(700, 2) as u64;
            assert_eq!(counter.length(), Some(700 + 700 * k), "{what}");
            assert_eq!(counter.position(), 700 + 700 * k, "{what}");

            // Every call in order: one start, increments adding up to the length, one finish.
            let recorder = std::sync::Arc::new(Recorder::default());
            let recorded = seed_plan_with(&params, Progress::To(recorder.clone()), 3);
            assert!(hidden.0 == recorded.0, "{what}");
            let calls = recorder.calls.lock().expect("lock").clone();
            let units = roadmap_units(&params, 2);
            assert_eq!(calls.first(), Some(&("start", units)), "{what}");
            assert_eq!(calls.last(), Some(&("finish", 0)), "{what}");
            let incs: Vec<u64> = calls[1..calls.len() - 1]
                .iter()
                .map(|&(call, n)| {
                    assert_eq!(call, "inc", "{what}: {calls:?}");
                    n
                })
                .collect();
            assert_eq!(incs.iter().sum::<u64>(), units, "{what}");
            if planner != Planner::LazyPrm {
                // Edges are reported batch by batch, not all at the end.
                assert!(incs.len() > 10, "{what}: {} increments", incs.len());
                assert!(incs.iter().all(|&n| n < units / 5), "{what}: {incs:?}");
            }
        }
    }
}

#[test]
fn a_terminated_build_finishes_its_progress_short_of_the_length() {
    use cspace_collision::Progress;
    let exact = Exact::new(seed_world(AngleConvention::Absolute, 0.0));
    let params = PrmParams {
        samples: 2000,
        ..PrmParams::default()
    };
    let recorder = std::sync::Arc::new(Recorder::default());
    let capped = Termination::never().with_max_iterations(3000);
    let err =
        build_roadmap_with_progress(&exact, &params, &capped, &Progress::To(recorder.clone()))
            .expect_err("capped");
    assert!(matches!(err, PlanError::Terminated { .. }), "{err}");
    let calls = recorder.calls.lock().expect("lock").clone();
    assert_eq!(
        calls.last(),
        Some(&("finish", 0)),
        "finished after the error"
    );
    let done: u64 = calls.iter().filter(|c| c.0 == "inc").map(|c| c.1).sum();
    assert!(done < roadmap_units(&params, 2), "{done}");
}

#[test]
fn an_end_and_its_motion_get_the_answer_of_the_two_checks() {
    // `end_and_motion_valid` (RRT-Connect's extension check) against `valid_with_clearances`
    // of the end then `motion_valid_between` on a validator of its own: the same answer, the
    // same configurations counted, the same clearances in certified mode; over batching
    // checkers (exact and the tree in small worlds, where the end goes through the checker's
    // own test on the seed worlds) and a non-batching one (exact past the small worlds).
    let mut worlds = vec![
        seed_world(AngleConvention::Absolute, 0.0),
        seed_world(AngleConvention::Relative, 0.02),
        clutter7_world(),
    ];
    let big = clutter7_world();
    let mut many = big.obstacles().to_vec();
    // Past 32 discs: no batch path.
    many.extend(discs(&[(2.0, 2.0, 0.01); 40]));
    worlds.push(World::new(big.arm().clone(), many));
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (mut edges, mut refused, mut batched) = (0, 0, 0);
    for world in &worlds {
        let checkers: Vec<Box<dyn CollisionChecker>> = vec![
            Box::new(Exact::new(world.clone())),
            Box::new(cspace_collision::CircleTree::new(world.clone(), 4).expect("depth 4")),
        ];
        let space = world.arm().joint_space();
        let d = space.dim();
        for checker in &checkers {
            let modes = [
                EdgeMode::Discrete { resolution: 0.0444 },
                EdgeMode::Certified,
            ];
            for mode in modes {
                let (Ok(mut v), Ok(mut w)) = (
                    MotionValidator::new(checker.as_ref(), mode),
                    MotionValidator::new(checker.as_ref(), mode),
                ) else {
                    continue;
                };
                for _ in 0..300 {
                    let a = space.sample(&mut rng);
                    let mut ca = vec![f64::NAN; d];
                    if !w.valid_with_clearances(&a, &mut ca) {
                        continue;
                    }
                    let b: Vec<f64> = if rng.random::<bool>() {
                        space.sample(&mut rng)
                    } else {
                        a.iter().map(|x| x + rng.random_range(-0.5..0.5)).collect()
                    };
                    let (mut cb, mut cw) = (vec![f64::NAN; d], vec![f64::NAN; d]);
                    let (before_v, before_w) = (v.checks(), w.checks());
                    let batches = v.batches();
                    let ok = v.end_and_motion_valid(&a, &ca, &b, &mut cb);
                    let want = w.valid_with_clearances(&b, &mut cw)
                        && w.motion_valid_between(&a, &ca, &b, &cw);
                    assert_eq!(
                        ok,
                        want,
                        "{} {}: {a:?} → {b:?}",
                        checker.name(),
                        mode.name()
                    );
                    assert_eq!(v.checks() - before_v, w.checks() - before_w);
                    if ok && mode == EdgeMode::Certified {
                        let bits = |c: &[f64]| c.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                        assert_eq!(bits(&cb), bits(&cw));
                    }
                    if let (true, EdgeMode::Discrete { resolution }) = (ok, mode) {
                        // A free edge of n steps: its n − 1 interior points in whole rounds.
                        let len = space.distance(&a, &b);
                        let n = (len / resolution).ceil() as u64;
                        let rounds = if checker.batches() && n >= 2 {
                            (n - 1).div_ceil(cspace_collision::LANES as u64)
                        } else {
                            0
                        };
                        assert_eq!(v.batches() - batches, rounds, "{a:?} → {b:?}");
                        batched += rounds;
                    }
                    edges += 1;
                    refused += usize::from(!ok);
                }
            }
        }
    }
    assert!(batched > 100, "{batched}");
    assert!(
        refused > edges / 10 && refused < edges * 9 / 10,
        "{refused} of {edges}"
    );
}
