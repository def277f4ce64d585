//! Per-configuration time of the three back ends on the seed scene (built in code: the same
//! arm and discs as `scenes/seed.toml`), timed interleaved by [`bench_collision`], without the
//! CLI: `cargo run --release -p cspace-bench --example seed_checks [SAMPLES]`.

use cspace_arm::{AngleConvention, PlanarArm};
use cspace_bench::{CollisionBenchRequest, bench_collision};
use cspace_collision::{Circle, Obstacle, World};
use nalgebra::Point2;
use std::time::Duration;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let samples = match std::env::args().nth(1) {
        Some(s) => s.parse()?,
        None => 20_000,
    };
    let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?
        .with_convention(AngleConvention::Absolute);
    let discs = [
        ((0.1913, 0.6968), 0.0940),
        ((0.3439, 0.2629), 0.0619),
        ((0.8486, 0.5216), 0.1002),
    ];
    let mut obstacles = Vec::new();
    for ((x, y), r) in discs {
        obstacles.push(Obstacle::Circle(Circle::new(Point2::new(x, y), r)?));
    }
    let world = World::new(arm, obstacles);
    let request = CollisionBenchRequest {
        depths: vec![1, 4],
        samples,
        seed: 1,
        min_rounds: 3,
        min_time: Duration::from_millis(500),
    };
    let bench = bench_collision(&world, &request);
    println!(
        "seed, {samples} configurations, {} rounds: exact {:.1} ns ({} hits), parry {:.1} ns ({} hits)",
        bench.rounds,
        bench.exact.ns_per_check,
        bench.exact.collisions,
        bench.parry.ns_per_check,
        bench.parry.collisions
    );
    for t in &bench.tree {
        println!(
            "  tree depth {}: {:.1} ns ({} hits, {} false negatives)",
            t.depth, t.ns_per_check, t.collisions, t.false_negatives
        );
    }
    println!(
        "  parry / exact {:.2}×, parry / tree(depth 4) {:.2}×",
        bench.parry.ns_per_check / bench.exact.ns_per_check,
        bench.parry.ns_per_check / bench.tree[1].ns_per_check
    );
    if !bench.guarantees_hold() {
        return Err("guarantees broken".into());
    }
    Ok(())
}
