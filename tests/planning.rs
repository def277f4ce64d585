//! Planning across crates on the scene files of `scenes/`: every scene's query planned with
//! every PRM variant in both edge modes, each path re-checked densely by the exact back end;
//! roadmaps saved and loaded against scene fingerprints; PRM against the grid planner; the grid
//! planner against `cspace-map`'s maps and free regions of the same grid.

use cspace_collision::{CollisionChecker, Exact, World};
use cspace_map::{Axis, CspaceMap, FreeComponents, MapRequest, Progress, build_map};
use cspace_prm::{
    Algorithm, EdgeMode, Path, PlanError, PlanRequest, Planner, PrmParams, Roadmap, Termination,
    build_roadmap, query, smooth,
};
use cspace_scene::{Goal, Scene};
use std::path::PathBuf;

fn scene_files() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("scenes/ exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
}

fn load(name: &str) -> Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name);
    Scene::load(&path).expect("scene loads")
}

/// Colliding configurations along the path at steps of at most 1e-4 rad, consecutive
/// configurations joined by the plain straight line `a + t·(b − a)`, as a controller or a plot
/// interpolates `path.json`: for a continuous path that is the validated short-way motion.
fn dense_collisions(world: &World, path: &Path) -> usize {
    let exact = Exact::new(world.clone());
    let mut q = vec![0.0; world.arm().dof()];
    let mut bad = 0;
    for w in path.configs.windows(2) {
        let d = w[0]
            .iter()
            .zip(&w[1])
            .map(|(a, b)| (b - a) * (b - a))
            .sum::<f64>()
            .sqrt();
        let n = (d / 1e-4).ceil().max(1.0) as usize;
        for i in 0..=n {
            let t = i as f64 / n as f64;
            for ((o, a), b) in q.iter_mut().zip(&w[0]).zip(&w[1]) {
                *o = a + t * (b - a);
            }
            bad += usize::from(exact.collides(&q));
        }
    }
    bad
}

/// A path is continuous (no step of more than π on a joint: the straight line between
/// consecutive configurations is the short way), starts at the query's own start and ends at
/// its own goal up to whole turns (exactly when it does not wind round).
fn assert_continuous(label: &str, path: &Path, start: &[f64], goal: Option<&[f64]>) {
    for w in path.configs.windows(2) {
        for (a, b) in w[0].iter().zip(&w[1]) {
            assert!(
                (b - a).abs() <= std::f64::consts::PI + 1e-9,
                "{label}: a step of {} rad from {:?} to {:?}",
                b - a,
                w[0],
                w[1]
            );
        }
    }
    assert_eq!(
        path.configs.first().map(Vec::as_slice),
        Some(start),
        "{label}"
    );
    if let Some(goal) = goal {
        let end = path.configs.last().expect("an end");
        for (e, g) in end.iter().zip(goal) {
            let turns = (e - g) / std::f64::consts::TAU;
            assert!(
                (turns - turns.round()).abs() < 1e-9,
                "{label}: ends at {end:?}, the goal is {goal:?}"
            );
            if turns.round() == 0.0 {
                assert_eq!(e, g, "{label}: the goal's own value");
            }
        }
    }
}

/// Plans the scene's query, growing the roadmap until it is solved (at most 8000 nodes).
fn solve(
    scene: &Scene,
    checker: &dyn CollisionChecker,
    planner: Planner,
    edges: EdgeMode,
) -> Result<Path, PlanError> {
    let q = scene.query.as_ref().expect("a query");
    let mut samples = 500;
    loop {
        let params = PrmParams {
            planner,
            samples,
            seed: 1,
            edges,
            ..PrmParams::default()
        };
        let request = PlanRequest::from(params);
        let mut roadmap = build_roadmap(checker, &request)?;
        let answer = query(
            &mut roadmap,
            checker,
            &q.start,
            &q.goal,
            &Termination::never(),
        );
        match answer {
            Ok(a) => {
                let (path, _) = smooth(checker, a, &request)?;
                return Ok(path);
            }
            Err(PlanError::NoPath { .. }) if samples < 8000 => samples *= 2,
            Err(e) => return Err(e),
        }
    }
}

#[test]
fn every_scene_query_every_planner_both_modes() {
    let mut planned = 0;
    for file in scene_files() {
        let scene = Scene::load(&file).expect("scene loads");
        if scene.query.is_none() {
            continue;
        }
        let world = scene.world();
        let exact = Exact::new(world.clone());
        let space = world.arm().joint_space();
        for planner in Planner::ALL {
            for edges in [EdgeMode::Certified, EdgeMode::discrete()] {
                let path = solve(&scene, &exact, planner, edges)
                    .unwrap_or_else(|e| panic!("{}: {planner} {edges:?}: {e}", file.display()));
                let label = format!("{}: {planner} {}", file.display(), edges.name());
                let goal = match &scene.query.as_ref().expect("a query").goal {
                    Goal::Config(g) => Some(g.as_slice()),
                    Goal::Point { .. } => None,
                };
                let start = &scene.query.as_ref().expect("a query").start;
                assert_continuous(&label, &path, start, goal);
                for q in &path.configs {
                    assert!(
                        space.contains(q),
                        "{}: {q:?} outside the joint space",
                        file.display()
                    );
                    assert!(!exact.collides(q));
                }
                if edges == EdgeMode::Certified {
                    assert_eq!(
                        dense_collisions(&world, &path),
                        0,
                        "{}: {planner} certified path touches an obstacle",
                        file.display()
                    );
                }
                assert!(path.length <= path.length_before_smoothing + 1e-12);
                planned += 1;
            }
        }
    }
    assert!(planned >= 6 * 6, "{planned} plans");
}

#[test]
fn roadmap_files_follow_the_scene_fingerprint() {
    let seed = load("seed.toml");
    let other = load("seed-relative.toml");
    let exact = Exact::new(seed.world());
    let params = PrmParams {
        samples: 400,
        ..PrmParams::default()
    };
    let mut roadmap = build_roadmap(&exact, &params.into()).expect("roadmap");
    roadmap.set_fingerprint(seed.fingerprint());
    let mut bytes = Vec::new();
    roadmap.save(&mut bytes).expect("save");
    let err = Roadmap::load(bytes.as_slice(), &other.fingerprint()).expect_err("another scene");
    assert!(
        matches!(err, PlanError::FingerprintMismatch { .. }),
        "{err}"
    );
    let mut loaded = Roadmap::load(bytes.as_slice(), &seed.fingerprint()).expect("same scene");
    let q = seed.query.as_ref().expect("query");
    let Goal::Config(goal) = &q.goal else {
        panic!("the seed scene has a configuration goal")
    };
    let never = Termination::never();
    let goal = Goal::Config(goal.clone());
    let a = query(&mut roadmap, &exact, &q.start, &goal, &never).expect("built");
    let b = query(&mut loaded, &exact, &q.start, &goal, &never).expect("loaded");
    assert_eq!(a.path, b.path);
}

#[test]
fn smoothed_prm_is_within_5_percent_of_the_grid_planner_on_the_seed_scene() {
    let scene = load("seed.toml");
    let exact = Exact::new(scene.world());
    let q = scene.query.as_ref().expect("query");
    let Goal::Config(goal) = &q.goal else {
        panic!("the seed scene has a configuration goal")
    };
    let grid = cspace_prm::plan_grid(
        &exact,
        &q.start,
        &q.goal,
        &PlanRequest::new(Algorithm::Grid { resolution: 512 }),
    )
    .expect("the grid planner solves the seed query")
    .path;
    let params = PrmParams {
        samples: 2000,
        seed: 3,
        ..PrmParams::default()
    };
    let request = PlanRequest::from(params).with_smoothing(Some(500));
    let mut roadmap = build_roadmap(&exact, &request).expect("roadmap");
    let goal_config = Goal::Config(goal.clone());
    let answer = query(
        &mut roadmap,
        &exact,
        &q.start,
        &goal_config,
        &Termination::never(),
    )
    .expect("path");
    let (path, _) = smooth(&exact, answer, &request).expect("smooth");
    eprintln!(
        "seed scene: PRM {:.4} rad, grid (512²) {:.4} rad",
        path.length, grid.length
    );
    assert!(
        path.length <= 1.05 * grid.length,
        "PRM {} vs grid {}",
        path.length,
        grid.length
    );
    assert_eq!(dense_collisions(&scene.world(), &path), 0);
}

/// The grid planner's grid is `cspace-map`'s: on the seed scene at 256² its path runs through
/// cells the map finds free, every waypoint free under the exact checker, and no shorter than
/// the straight motion.
#[test]
fn the_grid_planner_plans_through_free_cells_of_the_map_on_the_seed_scene() {
    use std::f64::consts::{FRAC_PI_2, PI};
    let world = load("seed.toml").world();
    let exact = Exact::new(world.clone());
    let map = build_map(&exact, &MapRequest::new(256).progress(Progress::Hidden)).expect("map");
    let (start, goal) = ([FRAC_PI_2; 2], [PI; 2]);
    let request = PlanRequest::new(Algorithm::Grid { resolution: 256 });
    let plan = cspace_prm::plan_grid(&exact, &start, &Goal::Config(goal.to_vec()), &request)
        .expect("the seed scene's start and goal connect");
    for q in &plan.path.configs {
        assert!(!exact.collides(q), "{q:?}");
        let cell = map.nearest_cell(q).expect("a cell");
        assert!(!map.collides(&cell), "{q:?} in a colliding cell {cell:?}");
    }
    let space = world.arm().joint_space();
    assert!(plan.path.length >= space.distance(&start, &goal));
}

/// Two cells of a random map lie in one of `cspace-map`'s free regions exactly when the grid
/// planner, on the same grid, finds a path between them.
#[test]
fn free_components_agree_with_the_grid_planner_on_random_maps() {
    use cspace_arm::{JointKind, JointLimit, PlanarArm};
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for trial in 0..20 {
        let kinds = if trial % 2 == 0 {
            [JointKind::Wrapping, JointKind::Wrapping]
        } else {
            [JointKind::Wrapping, JointKind::Limited { lo: 0.0, hi: 2.0 }]
        };
        let n = 12;
        let axes = vec![
            Axis {
                joint: 0,
                kind: kinds[0],
            },
            Axis {
                joint: 1,
                kind: kinds[1],
            },
        ];
        let mut m = CspaceMap::new_free(n, axes, vec![0.0, 0.0]);
        for i in 0..n {
            for j in 0..n {
                if rng.random_bool(0.45) {
                    m.set(&[i, j], true);
                }
            }
        }
        let limits = kinds
            .iter()
            .map(|k| match *k {
                JointKind::Wrapping => None,
                JointKind::Limited { lo, hi } => Some(JointLimit { lo, hi }),
            })
            .collect();
        let arm = PlanarArm::new(nalgebra::Point2::new(0.0, 0.0), vec![0.5, 0.5])
            .and_then(|a| a.with_limits(limits))
            .expect("an arm");
        // The map's verdict at the cell of `q`: the grid planner checks the cells' centres.
        let verdict = |q: &[f64]| m.nearest_cell(q).is_ok_and(|c| !m.collides(&c));
        let space = cspace_prm::PlanningSpace::new(&arm, &verdict);
        let request = PlanRequest::new(Algorithm::Grid { resolution: n });
        let c = FreeComponents::of(&m).expect("2-D");
        for _ in 0..30 {
            let a = [rng.random_range(0..n), rng.random_range(0..n)];
            let b = [rng.random_range(0..n), rng.random_range(0..n)];
            let goal = Goal::Config(m.configuration(&b));
            let path = match cspace_prm::plan_grid(space, &m.configuration(&a), &goal, &request) {
                Ok(_) => true,
                Err(PlanError::NoGridPath { .. } | PlanError::InCollision { .. }) => false,
                Err(e) => panic!("trial {trial}: {a:?} -> {b:?}: {e}"),
            };
            assert_eq!(c.connected(a, b), path, "trial {trial}: {a:?} -> {b:?}");
        }
    }
}

/// RRT-Connect in certified mode never leaves a path through an obstacle on the two benchmark
/// problems: every segment of the tree path and of the smoothed path re-checked by the exact
/// back end at 1e-4 rad, over many seeds; discrete mode at OMPL's step solves them too.
#[test]
fn rrt_connect_certified_paths_never_collide_on_the_benchmark_problems() {
    use cspace_prm::plan;
    for (file, seeds) in [("seed-relative.toml", 40), ("clutter7.toml", 12)] {
        let scene = load(file);
        let world = scene.world();
        let exact = Exact::new(world.clone());
        let q = scene.query.as_ref().expect("a query");
        let Goal::Config(goal) = &q.goal else {
            panic!("{file}: the benchmark problems have goal configurations");
        };
        let space = world.arm().joint_space();
        let step = 0.01 * space.max_extent();
        for seed in 1..=seeds {
            for edges in [EdgeMode::Certified, EdgeMode::Discrete { resolution: step }] {
                let request = PlanRequest::new(Algorithm::RrtConnect { range: None })
                    .with_seed(seed)
                    .with_edges(edges)
                    .with_smoothing(Some(50));
                let plan = plan(&exact, &q.start, &q.goal, &request)
                    .unwrap_or_else(|e| panic!("{file} seed {seed} {}: {e}", edges.name()));
                let p = &plan.path;
                assert_continuous(&format!("{file} seed {seed}"), p, &q.start, Some(goal));
                assert!(p.length <= p.length_before_smoothing + 1e-12);
                assert_eq!(plan.stats.components, 1);
                assert!(plan.stats.nodes >= 2 && plan.stats.collision_checks > 0);
                if edges == EdgeMode::Certified {
                    assert_eq!(
                        dense_collisions(&world, p),
                        0,
                        "{file} seed {seed}: certified smoothed path collides"
                    );
                    // Every tree edge too (on the 2-joint problem: cheap enough there).
                    assert!(plan.trees.is_some(), "RRT-Connect returns its trees");
                    for (a, b) in plan
                        .trees
                        .iter()
                        .flat_map(|t| t.segments())
                        .filter(|_| space.dim() == 2)
                    {
                        let seg = Path::new(&space, vec![a.to_vec(), b.to_vec()]);
                        assert_eq!(dense_collisions(&world, &seg), 0, "{file} seed {seed}");
                    }
                }
            }
        }
    }
}

#[path = "../benches/common/scan_room.rs"]
mod scan_room;

/// A generated room seen by a lidar (walls and a box from a pose, `inf` where no wall is within
/// range): both echo styles give the same points, the scene plans a certified path that the
/// dense re-check finds free, and the same points as `.npy` (float32 and float64) and CSV give
/// the same verdicts.
#[test]
fn a_generated_scan_plans_certified_and_its_points_as_files_agree() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = dir.path();
    let returns = 4000;
    std::fs::write(d.join("ros2.yaml"), scan_room::scan_yaml(returns, false)).expect("write");
    std::fs::write(d.join("ros1.yaml"), scan_room::scan_yaml(returns, true)).expect("write");
    assert!(scan_room::ranges(returns).2.iter().any(|r| r.is_infinite()));
    std::fs::write(
        d.join("room.toml"),
        scan_room::scene_toml("ros2.yaml", 0.01),
    )
    .expect("write");
    std::fs::write(
        d.join("room1.toml"),
        scan_room::scene_toml("ros1.yaml", 0.01),
    )
    .expect("write");
    let scene = Scene::load(&d.join("room.toml")).expect("the scan scene loads");
    let ros1 = Scene::load(&d.join("room1.toml")).expect("the ROS 1 echo loads");
    assert_eq!(
        scene.obstacles, ros1.obstacles,
        "both echo styles, the same points"
    );
    let cspace_collision::Obstacle::Points(cloud) = &scene.obstacles[0] else {
        panic!("a scan is one point-set obstacle");
    };
    assert!(
        cloud.len() > 1000 && cloud.len() < returns,
        "{} points",
        cloud.len()
    );

    let world = scene.world();
    let exact = Exact::new(world.clone());
    let path = solve(&scene, &exact, Planner::Prm, EdgeMode::Certified).expect("a certified path");
    assert_eq!(dense_collisions(&world, &path), 0);

    // The same points as files.
    let pts = cloud.points();
    std::fs::write(d.join("room.npy"), scan_room::npy_bytes(pts)).expect("write");
    let csv: String = pts
        .iter()
        .map(|p| format!("{:?},{:?}\n", p.x, p.y))
        .collect();
    std::fs::write(d.join("room.csv"), format!("x,y\n{csv}")).expect("write");
    let as_file = |file: &str| {
        let text = scan_room::scene_toml("x", 0.01).replace(
            &format!(
                "scan = \"x\"\npose = [{:?}, {:?}, {:?}]",
                scan_room::SENSOR[0],
                scan_room::SENSOR[1],
                scan_room::SENSOR[2]
            ),
            &format!("points = \"{file}\""),
        );
        let path = d.join(format!("{file}.toml"));
        std::fs::write(&path, text).expect("write");
        Scene::load(&path).expect("the point file scene loads")
    };
    let npy = as_file("room.npy");
    let csv = as_file("room.csv");
    assert_eq!(
        npy.obstacles, scene.obstacles,
        ".npy float64 holds the same points"
    );
    assert_eq!(
        csv.obstacles, scene.obstacles,
        "CSV with round-trip digits, the same points"
    );
    let from_npy = Exact::new(npy.world());
    let space = world.arm().joint_space();
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(5);
    let mut q = vec![0.0; 2];
    let mut hits = 0;
    for _ in 0..20_000 {
        space.sample_into(&mut rng, &mut q);
        let v = exact.collides(&q);
        assert_eq!(v, from_npy.collides(&q), "{q:?}");
        hits += usize::from(v);
    }
    assert!(hits > 1000, "{hits} of 20000 collide");
    // Written back, the scene keeps its reference.
    let text = scene.to_toml();
    assert!(
        text.contains("scan = \"ros2.yaml\"") && text.contains("point_radius = 0.01"),
        "{text}"
    );
}

/// On the wrap scene, whose only way crosses θ1 = 0, every planner's path is continuous (its
/// straight-line interpolation is the validated motion, free of the obstacles). It starts at
/// the start's own `[5.8, 0.4]` and ends at the goal `[0.5, -0.4]` as continuity writes it:
/// θ2 at its own −0.4 (not a wrapped 5.88), θ1 at 0.5 + 2π, one turn on from 5.8 through 2π
/// (the same angle; a path cannot both be continuous and jump back to 0.5).
#[test]
fn paths_across_the_seam_are_continuous_and_end_at_the_goal_as_given() {
    use cspace_prm::plan;
    let scene = load("wrap.toml");
    let world = scene.world();
    let exact = Exact::new(world.clone());
    let q = scene.query.as_ref().expect("a query");
    let Goal::Config(goal) = &q.goal else {
        panic!("the wrap scene has a goal configuration");
    };
    assert!(goal.iter().any(|g| *g < 0.0), "the goal is written below 0");
    for seed in 1..=5 {
        for edges in [EdgeMode::Certified, EdgeMode::discrete()] {
            let request = PlanRequest::new(Algorithm::RrtConnect { range: None })
                .with_seed(seed)
                .with_edges(edges)
                .with_smoothing(Some(50));
            let plan = plan(&exact, &q.start, &q.goal, &request)
                .unwrap_or_else(|e| panic!("rrt seed {seed}: {e}"));
            let label = format!("rrt-connect seed {seed} {}", edges.name());
            assert_continuous(&label, &plan.path, &q.start, Some(goal));
            assert_wrap_end(&label, &plan.path, goal);
            if edges == EdgeMode::Certified {
                assert_eq!(dense_collisions(&world, &plan.path), 0, "{label}");
            }
        }
    }
    for planner in Planner::ALL {
        let path = solve(&scene, &exact, planner, EdgeMode::Certified).expect("solved");
        assert_continuous(&format!("{planner}"), &path, &q.start, Some(goal));
        assert_wrap_end(&format!("{planner}"), &path, goal);
        assert_eq!(dense_collisions(&world, &path), 0, "{planner}");
    }
}

fn assert_wrap_end(label: &str, path: &Path, goal: &[f64]) {
    let end = path.configs.last().expect("an end");
    assert!(
        (end[0] - (goal[0] + std::f64::consts::TAU)).abs() < 1e-12,
        "{label}: {end:?}"
    );
    assert_eq!(end[1], goal[1], "{label}: {end:?}");
}

/// On every scene (2 to 7 links, segments and capsules, limits, polygons), the trajectory of
/// the certified PRM path, sampled at 1 kHz: within the limits (1e-6 relative), at rest at the
/// query's own start and at the path's goal, and no sample in collision; `certified` true.
#[test]
fn certified_trajectories_keep_their_limits_and_never_collide_on_every_scene() {
    let mut links_seen = std::collections::BTreeSet::new();
    for file in scene_files() {
        let scene = Scene::load(&file).expect("scene loads");
        let Some(q) = scene.query.clone() else {
            continue;
        };
        let exact = Exact::new(scene.world());
        let path = solve(&scene, &exact, Planner::Prm, EdgeMode::Certified).expect("a path");
        let dof = scene.arm.dof();
        links_seen.insert(dof);
        let params = cspace_prm::TrajectoryParams {
            limits: cspace_arm::JointRateLimits {
                max_velocity: (0..dof).map(|j| 1.0 + 0.3 * j as f64).collect(),
                max_acceleration: (0..dof).map(|j| 3.0 - 0.25 * j as f64).collect(),
            },
            blend: 0.15,
        };
        let mut v = cspace_prm::MotionValidator::new(&exact, EdgeMode::Certified).expect("v");
        let tr = cspace_prm::time_parameterize(&path, &params, Some(&mut v)).expect("trajectory");
        let name = file.display();
        assert!(tr.certified(), "{name}");
        let samples = tr.sample(1e-3).expect("samples");
        for s in &samples {
            for j in 0..dof {
                assert!(
                    s.v[j].abs() <= params.limits.max_velocity[j] * (1.0 + 1e-6),
                    "{name} {s:?}"
                );
                assert!(
                    s.a[j].abs() <= params.limits.max_acceleration[j] * (1.0 + 1e-6),
                    "{name} {s:?}"
                );
            }
            assert!(!exact.collides(&s.q), "{name}: t = {} collides", s.t);
        }
        let (first, last) = (&samples[0], &samples[samples.len() - 1]);
        assert_eq!(first.q, q.start, "{name}");
        // The path's goal (the same angles, or whole turns away on a wrapping joint when the
        // path's waypoints are wrapped into [0, 2π): the motion is continuous).
        let space = scene.arm.joint_space();
        let goal = path.configs.last().expect("goal");
        assert!(space.distance(&last.q, goal) < 1e-12, "{name}");
        if let Goal::Config(g) = &q.goal {
            assert!(space.distance(&last.q, g) < 1e-12, "{name}");
        }
        assert!(first.v.iter().chain(&last.v).all(|&v| v == 0.0), "{name}");
        assert_eq!(last.t, tr.duration());
    }
    assert!(
        links_seen.contains(&2) && links_seen.contains(&7),
        "{links_seen:?}"
    );
}

/// The trajectory bench's problem (`benches/trajectory.rs`: clutter7, PRM of 1000 nodes, seed 1,
/// certified edges): every blend certified in few collision checks (before speed-sized blends
/// and the probe budget one grazing blend alone took 19 235), none left a stop, and no slower
/// than the same blends unchecked.
#[test]
fn the_clutter7_trajectory_is_certified_in_few_checks() {
    let scene = load("clutter7.toml");
    let q = scene.query.clone().expect("a query");
    let exact = Exact::new(scene.world().within_reach());
    let planning = PlanRequest::from(PrmParams {
        samples: 1000,
        k: 10,
        seed: 1,
        edges: EdgeMode::Certified,
        ..PrmParams::default()
    });
    let planned =
        cspace_prm::plan(&exact, &q.start, &q.goal.with_seed(1), &planning).expect("plan");
    let params = cspace_prm::TrajectoryParams::defaults(scene.arm.dof());
    let mut v = cspace_prm::MotionValidator::new(&exact, EdgeMode::Certified).expect("validator");
    let tr =
        cspace_prm::time_parameterize(&planned.path, &params, Some(&mut v)).expect("trajectory");
    let unchecked =
        cspace_prm::time_parameterize_in(&scene.arm.joint_space(), &planned.path, &params)
            .expect("trajectory");
    assert!(tr.certified());
    assert_eq!(tr.stops(), 0);
    assert_eq!(tr.blends(), unchecked.blends());
    assert!(v.checks() < 2000, "{} checks", v.checks());
    assert!(
        tr.duration() <= unchecked.duration() * (1.0 + 1e-3),
        "{} vs {}",
        tr.duration(),
        unchecked.duration()
    );
    let samples = tr.sample(1e-3).expect("samples");
    assert!(samples.iter().all(|s| !exact.collides(&s.q)));
}

/// With 100 000 points of the generated room within the seed arm's reach, the exact back end's
/// verdicts equal the plain reference that tests every point of the set against each link, on
/// 1000 random configurations (`examples/scan_timing.rs` runs the same on 10⁵).
#[test]
fn verdicts_with_100_000_points_in_reach_equal_the_all_points_reference() {
    use cspace_collision::{Obstacle, PointCloud};
    let arm = cspace_arm::PlanarArm::new(nalgebra::Point2::new(0.5, 0.5), vec![0.25, 0.25])
        .expect("arm")
        .with_convention(cspace_arm::AngleConvention::Absolute);
    let points = scan_room::points(250_000);
    let in_reach = points
        .iter()
        .filter(|p| (*p - arm.base()).norm() <= arm.reach() + 0.01)
        .count();
    assert!(in_reach >= 100_000, "{in_reach} points in reach");
    let cloud = PointCloud::new(points, 0.01).expect("cloud");
    let exact = Exact::new(World::new(
        arm.clone(),
        vec![Obstacle::Points(cloud.clone())],
    ));
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(9);
    let space = arm.joint_space();
    let mut q = vec![0.0; 2];
    let mut hits = 0;
    for _ in 0..1000 {
        space.sample_into(&mut rng, &mut q);
        let plain = arm
            .link_poses(&q)
            .any(|l| cloud.segment_hits_brute(l.start, l.end, 0.0));
        assert_eq!(exact.collides(&q), plain, "{q:?}");
        hits += usize::from(plain);
    }
    assert!(hits > 100 && hits < 900, "{hits} of 1000 collide");
}

/// `thin = 0.02` on the scan scene: far fewer points, no contact lost (every configuration the
/// scan's points block is blocked by the thinned ones, clearances never larger), a certified
/// path still found and free of the original points, and the scene written back keeps its
/// reference, its radius and its thinning.
#[test]
fn a_thinned_scan_keeps_every_contact() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = dir.path();
    std::fs::write(d.join("scan.yaml"), scan_room::scan_yaml(20_000, false)).expect("write");
    let plain = scan_room::scene_toml("scan.yaml", 0.01);
    let thin = plain.replace("point_radius = 0.01", "point_radius = 0.01\nthin = 0.02");
    std::fs::write(d.join("room.toml"), &plain).expect("write");
    std::fs::write(d.join("thin.toml"), &thin).expect("write");
    let scene = Scene::load(&d.join("room.toml")).expect("loads");
    let thinned = Scene::load(&d.join("thin.toml")).expect("loads thinned");
    let ([cspace_collision::Obstacle::Points(a)], [cspace_collision::Obstacle::Points(b)]) =
        (scene.obstacles.as_slice(), thinned.obstacles.as_slice())
    else {
        panic!("one point set each");
    };
    assert!(b.len() * 10 < a.len(), "{} -> {} points", a.len(), b.len());
    let (exact, coarse) = (Exact::new(scene.world()), Exact::new(thinned.world()));
    let space = scene.arm.joint_space();
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(3);
    let mut q = vec![0.0; 2];
    let (mut hits, mut extra) = (0, 0);
    for _ in 0..20_000 {
        space.sample_into(&mut rng, &mut q);
        let (orig, thin) = (exact.collides(&q), coarse.collides(&q));
        assert!(!orig || thin, "a contact lost at {q:?}");
        hits += usize::from(orig);
        extra += usize::from(thin && !orig);
        let (c, ct) = (exact.clearance(&q), coarse.clearance(&q));
        assert!(ct <= c, "{q:?}: clearance {c:?} -> {ct:?}");
    }
    assert!(hits > 1000 && extra > 0, "{hits} {extra}");
    let path = solve(&thinned, &coarse, Planner::Prm, EdgeMode::Certified).expect("a path");
    assert_eq!(dense_collisions(&scene.world(), &path), 0);
    let text = thinned.to_toml();
    assert!(
        text.contains("scan = \"scan.yaml\"")
            && text.contains("point_radius = 0.01")
            && text.contains("thin = 0.02"),
        "{text}"
    );
    std::fs::write(d.join("again.toml"), text).expect("write");
    let again = Scene::load(&d.join("again.toml")).expect("loads");
    assert_eq!(again.obstacles, thinned.obstacles);
    // Bad thinning cells name the field.
    for bad in ["thin = 0.0", "thin = -0.1"] {
        let text = plain.replace(
            "point_radius = 0.01",
            &format!("point_radius = 0.01\n{bad}"),
        );
        let e = Scene::from_toml_str(&text, &d.join("bad.toml").display().to_string())
            .expect_err("refused");
        assert!(e.to_string().contains("obstacles[0].thin"), "{e}");
    }
    let circle = "name = \"c\"\n[arm]\nbase = [0.5, 0.5]\nlinks = [0.25, 0.25]\n[[obstacles]]\ncircle = { center = [0.1, 0.1], radius = 0.05 }\nthin = 0.02\n";
    let e = Scene::from_toml_str(circle, "c.toml").expect_err("refused");
    assert!(e.to_string().contains("obstacles[0].thin"), "{e}");
}
