//! Times roadmap builds on the seed-relative and 7-link clutter problems (worlds built in code),
//! for quick comparisons outside criterion.
//!
//! Run: `cargo run --release -p cspace-prm --example build_timing -- [seed|clutter7] [N] [discrete|certified] [reps]`

use cspace_arm::PlanarArm;
use cspace_collision::{Circle, Exact, Obstacle, World};
use cspace_prm::{EdgeMode, PrmParams, build_roadmap};
use nalgebra::Point2;
use std::time::Instant;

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

fn world(name: &str) -> Result<(World, f64), Box<dyn std::error::Error>> {
    let list: Vec<(f64, f64, f64)> = if name == "seed" {
        vec![
            (0.1913, 0.6968, 0.0940),
            (0.3439, 0.2629, 0.0619),
            (0.8486, 0.5216, 0.1002),
        ]
    } else {
        CLUTTER7.to_vec()
    };
    let links = if name == "seed" {
        vec![0.25, 0.25]
    } else {
        vec![0.5 / 7.0; 7]
    };
    let arm = PlanarArm::new(Point2::new(0.5, 0.5), links)?;
    let obstacles = list
        .iter()
        .map(|&(x, y, r)| Circle::new(Point2::new(x, y), r).map(Obstacle::Circle))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((
        World::new(arm, obstacles),
        if name == "seed" { 0.0444 } else { 0.0831 },
    ))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("seed", |s| s.as_str());
    let n: usize = args.get(2).map_or(Ok(5000), |s| s.parse())?;
    let (w, step) = world(name)?;
    let edges = match args.get(3).map(|s| s.as_str()) {
        Some("certified") => EdgeMode::Certified,
        _ => EdgeMode::Discrete { resolution: step },
    };
    let reps: usize = args.get(4).map_or(Ok(5), |s| s.parse())?;
    let exact = Exact::new(w);
    for rep in 0..reps {
        let t = Instant::now();
        let r = build_roadmap(
            &exact,
            &PrmParams {
                samples: n,
                seed: rep as u64,
                edges,
                ..PrmParams::default()
            },
        )?;
        let s = r.stats();
        println!(
            "{name} {} n={n}: {:.1} ms, draws {}, edges {}, components {}, checks {}",
            edges.name(),
            t.elapsed().as_secs_f64() * 1e3,
            s.samples,
            s.edges,
            s.components,
            s.collision_checks
        );
    }
    Ok(())
}
