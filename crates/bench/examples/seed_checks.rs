//! Per-configuration time of the three back ends on the seed scene (`scenes/seed.toml`, read by
//! the scene crate), timed interleaved by [`bench_collision`], without the
//! CLI: `cargo run --release -p cspace-bench --example seed_checks [SAMPLES]`.

use cspace_bench::{CollisionBenchRequest, bench_collision};
use std::time::Duration;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let samples = match std::env::args().nth(1) {
        Some(s) => s.parse()?,
        None => 20_000,
    };
    let world = scene_world("seed")?;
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

/// `scenes/{name}.toml` of the workspace, read by the scene crate, as a world.
fn scene_world(name: &str) -> Result<cspace_collision::World, Box<dyn std::error::Error>> {
    let file =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenes/{name}.toml"));
    Ok(cspace_scene::Scene::load(&file)?.world())
}
