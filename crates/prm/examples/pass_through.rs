//! How often planned paths pass through obstacles when re-checked at 1e-4 rad: discrete edges at
//! OMPL's step against certified edges, on the seed-relative problem and the 7-link clutter
//! problem (worlds built in code; reference queries; one seeded roadmap per run; paths smoothed).
//!
//! Run: `cargo run --release -p cspace-prm --example pass_through -- [runs_seed] [runs_clutter7]`

use cspace_arm::PlanarArm;
use cspace_collision::geometry::segment_point_distance;
use cspace_collision::{Circle, Obstacle, World};
use cspace_collision::{CollisionChecker, Exact};
use cspace_prm::{EdgeMode, Path, PlanError, PrmParams, Smoothing, plan};
use nalgebra::Point2;
use std::f64::consts::{FRAC_PI_2, PI};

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

fn world(links: Vec<f64>, discs: &[(f64, f64, f64)]) -> Result<World, Box<dyn std::error::Error>> {
    let arm = PlanarArm::new(Point2::new(0.5, 0.5), links)?;
    let obstacles = discs
        .iter()
        .map(|&(x, y, r)| Circle::new(Point2::new(x, y), r).map(Obstacle::Circle))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(World::new(arm, obstacles))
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
    let problems = [
        (
            "seed-relative",
            world(
                vec![0.25, 0.25],
                &[
                    (0.1913, 0.6968, 0.0940),
                    (0.3439, 0.2629, 0.0619),
                    (0.8486, 0.5216, 0.1002),
                ],
            )?,
            vec![FRAC_PI_2, 0.0],
            vec![PI, 0.0],
            0.0444,
            1000,
            args.first().copied().unwrap_or(200),
        ),
        (
            "clutter7",
            world(vec![0.5 / 7.0; 7], &CLUTTER7)?,
            vec![0.0; 7],
            vec![PI, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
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
                let smoothing = Smoothing {
                    iterations: 200,
                    seed,
                };
                match plan(&exact, &params, &start, &goal, &smoothing) {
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
