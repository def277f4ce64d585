//! The README's claim about discrete and certified edges, measured over seeded runs: on the seed
//! problem at OMPL's step, discrete paths (smoothed) pass through an obstacle when re-checked at
//! 1e-4 rad in about one run in eight; certified paths never do. The same runs as
//! `examples/pass_through.rs` (one seeded roadmap of 1000 milestones per run, 200 shortcuts).

use cspace::collision::{CollisionChecker, Exact};
use cspace::prm::{EdgeMode, Path, PlanRequest, PrmParams, plan};
use cspace::scene::{Goal, Scene};

/// Whether any configuration along the path at steps of at most 1e-4 rad collides (touching
/// counts).
fn touches(exact: &Exact, path: &Path) -> bool {
    let s = exact.world().arm().joint_space();
    let mut q = vec![0.0; s.dim()];
    path.configs.windows(2).any(|seg| {
        let n = (s.distance(&seg[0], &seg[1]) / 1e-4).ceil().max(1.0) as usize;
        (0..=n).any(|i| {
            s.interpolate_into(&seg[0], &seg[1], i as f64 / n as f64, &mut q);
            exact.collides(&q)
        })
    })
}

/// Runs the seed problem `runs` times with `edges`: (solved, paths through an obstacle).
fn runs(edges: EdgeMode, runs: u64) -> (u64, u64) {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/seed-relative.toml");
    let scene = Scene::load(&file).expect("seed-relative.toml loads");
    let query = scene.query.clone().expect("the scene has a query");
    let Goal::Config(goal) = query.goal else {
        panic!("the seed-relative query's goal is a configuration");
    };
    let exact = Exact::new(scene.world());
    let (mut solved, mut through) = (0, 0);
    for seed in 0..runs {
        let params = PrmParams {
            samples: 1000,
            seed,
            edges,
            ..PrmParams::default()
        };
        let planning = PlanRequest::from(params).with_smoothing(Some(200));
        if let Ok(p) = plan(&exact, &query.start, &Goal::Config(goal.clone()), &planning) {
            solved += 1;
            through += u64::from(touches(&exact, &p.path));
        }
    }
    (solved, through)
}

#[test]
fn discrete_paths_pass_through_obstacles_about_one_run_in_eight_certified_never() {
    const RUNS: u64 = 200;
    let (solved, through) = runs(EdgeMode::Discrete { resolution: 0.0444 }, RUNS);
    assert!(
        solved >= RUNS * 9 / 10,
        "discrete solved {solved} of {RUNS}"
    );
    let rate = through as f64 / solved as f64;
    eprintln!("discrete: {through} of {solved} solved runs pass through an obstacle");
    // "About one in eight": between one in twelve and one in five.
    assert!(
        (1.0 / 12.0..=1.0 / 5.0).contains(&rate),
        "discrete: {through} of {solved} solved runs pass through an obstacle ({:.1} %)",
        100.0 * rate
    );
    let (solved, through) = runs(EdgeMode::Certified, RUNS);
    assert!(
        solved >= RUNS * 9 / 10,
        "certified solved {solved} of {RUNS}"
    );
    assert_eq!(through, 0, "certified paths through an obstacle");
}
