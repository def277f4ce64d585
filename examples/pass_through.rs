//! How often planned paths pass through obstacles when re-checked at 1e-4 rad: discrete edges at
//! OMPL's step against certified edges, on the seed-relative problem and the 7-link clutter
//! problem (loaded from `scenes/`; the scenes' queries; one seeded roadmap per run; paths smoothed).
//!
//! Run: `cargo run --release --example pass_through -- [runs_seed] [runs_clutter7]`

use cspace::collision::geometry::segment_point_distance;
use cspace::collision::{CollisionChecker, Exact, Obstacle, World};
use cspace::prm::{EdgeMode, Path, PlanError, PlanRequest, PrmParams, plan};
use cspace::scene::{Goal, Scene};

/// A planning problem: the world, the query's start and goal.
type Problem = (World, Vec<f64>, Vec<f64>);

/// A problem from its scene file in `scenes/`.
fn problem(file: &str) -> Result<Problem, Box<dyn std::error::Error>> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(file);
    let scene = Scene::load(&path)?;
    let query = scene.query.clone().ok_or("the scene has no query")?;
    let Goal::Config(goal) = query.goal else {
        return Err("the scene's goal is a point, not a configuration".into());
    };
    Ok((scene.world(), query.start, goal))
}

/// The deepest penetration (m) of any link into any disc along the path at 1e-4 rad steps.
fn deepest(world: &World, path: &Path) -> f64 {
    let space = world.arm().joint_space();
    let mut q = vec![0.0; space.dim()];
    let mut depth: f64 = 0.0;
    for w in path.configs.windows(2) {
        let n = (space.distance(&w[0], &w[1]) / 1e-4).ceil().max(1.0) as usize;
        for i in 0..=n {
            space.interpolate_into(&w[0], &w[1], i as f64 / n as f64, &mut q);
            for link in world.arm().link_poses(&q) {
                for o in world.obstacles() {
                    if let Obstacle::Circle(c) = o {
                        let d = segment_point_distance(link.start, link.end, c.center);
                        depth = depth.max(c.radius + world.arm().link_radius() - d);
                    }
                }
            }
        }
    }
    depth
}

/// Whether any configuration along the path at 1e-4 rad steps collides.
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

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let (seed_world, seed_start, seed_goal) = problem("seed-relative.toml")?;
    let (clutter_world, clutter_start, clutter_goal) = problem("clutter7.toml")?;
    let problems = [
        (
            "seed-relative",
            seed_world,
            seed_start,
            seed_goal,
            0.0444,
            1000,
            args.first().copied().unwrap_or(200),
        ),
        (
            "clutter7",
            clutter_world,
            clutter_start,
            clutter_goal,
            0.0831,
            2000,
            args.get(1).copied().unwrap_or(50),
        ),
    ];
    println!("| problem | edges | runs solved | paths through an obstacle | deepest (mm) |");
    println!("| --- | --- | --- | --- | --- |");
    for (name, w, start, goal, step, samples, runs) in problems {
        let exact = Exact::new(w.clone());
        for edges in [EdgeMode::Discrete { resolution: step }, EdgeMode::Certified] {
            let (mut solved, mut through, mut worst) = (0, 0, 0.0f64);
            for seed in 0..runs as u64 {
                let params = PrmParams {
                    samples,
                    seed,
                    edges,
                    ..PrmParams::default()
                };
                match plan(
                    &exact,
                    &start,
                    &Goal::Config(goal.to_vec()),
                    &PlanRequest::from(params.clone()).with_smoothing(Some(200)),
                ) {
                    Ok(p) => {
                        solved += 1;
                        // Touching counts as a collision (closed discs).
                        if touches(&exact, &p.path) {
                            through += 1;
                            worst = worst.max(deepest(&w, &p.path));
                        }
                    }
                    Err(PlanError::NoPath { .. }) => {}
                    Err(e) => return Err(e.into()),
                }
            }
            println!(
                "| {name} | {} | {solved}/{runs} | {through} ({:.1}%) | {:.3} |",
                match edges {
                    EdgeMode::Discrete { resolution } => format!("discrete {resolution}"),
                    EdgeMode::Certified => "certified".to_string(),
                },
                100.0 * through as f64 / solved.max(1) as f64,
                worst * 1e3
            );
        }
    }
    Ok(())
}
