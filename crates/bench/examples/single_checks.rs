//! One back end's single checks on the seed scene, with nothing else in the loop: a driver for
//! instruction counts (`valgrind --tool=callgrind`), where the interleaved timing of
//! `seed_checks` would count every back end at once.
//! `cargo run --release -p cspace-bench --example single_checks -- exact|tree|parry [SAMPLES] [ROUNDS]`
//! (`SINGLE_CHECKS_CHAINED=1`: each check waits for the previous one, see `checks`)
//! prints the time per check (each chunk of 256 configurations its best over the rounds) and
//! the hits, so that the loop is not optimized away.

use cspace_collision::{CircleTree, CollisionChecker, Exact, Parry};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let backend = args.next().unwrap_or_else(|| "exact".into());
    let samples: usize = args.next().map(|s| s.parse()).transpose()?.unwrap_or(4096);
    let rounds: usize = args.next().map(|s| s.parse()).transpose()?.unwrap_or(1);
    let world = scene_world("seed")?;
    let space = world.arm().joint_space();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut configs = vec![0.0; samples * 2];
    for q in configs.chunks_exact_mut(2) {
        space.sample_into(&mut rng, q);
    }
    let checker: Box<dyn CollisionChecker> = match backend.as_str() {
        "exact" => Box::new(Exact::new(world)),
        "parry" => Box::new(Parry::new(world)),
        "tree" => Box::new(CircleTree::new(world, 4)?),
        other => return Err(format!("unknown back end {other}: exact, tree or parry").into()),
    };
    // Each chunk of 256 configurations keeps its best time over the rounds (as
    // `bench_collision` times): a preemption spoils one chunk of one round.
    let chunks: Vec<&[f64]> = configs.chunks(512).collect();
    let mut best = vec![u128::MAX; chunks.len()];
    let mut hits = 0usize;
    for _ in 0..rounds {
        for (b, chunk) in best.iter_mut().zip(&chunks) {
            let t = Instant::now();
            hits += checks(&*checker, chunk);
            *b = (*b).min(t.elapsed().as_nanos());
        }
    }
    let ns = best.iter().sum::<u128>() as f64 / samples as f64;
    println!(
        "{backend}: {ns:.2} ns per check ({hits} hits over {samples} configurations x {rounds})"
    );
    Ok(())
}

/// The timed loop of `cspace compare`, out of line so that callgrind names it. With
/// `SINGLE_CHECKS_CHAINED` set, each configuration's address depends on the previous verdict
/// (through a zero the compiler cannot see), so that no two checks overlap: the latency of
/// one check, against the throughput of independent ones.
#[inline(never)]
fn checks(checker: &dyn CollisionChecker, configs: &[f64]) -> usize {
    let mut hits = 0usize;
    if std::env::var_os("SINGLE_CHECKS_CHAINED").is_some() {
        let zero = black_box(0usize);
        let mut last = 0usize;
        for i in 0..configs.len() / 2 {
            let k = 2 * i + (last & zero);
            last = usize::from(checker.collides(&configs[k..k + 2]));
            hits += last;
        }
        return hits;
    }
    for q in configs.chunks_exact(2) {
        hits += usize::from(checker.collides(black_box(q)));
    }
    hits
}

/// `scenes/{name}.toml` of the workspace, read by the scene crate, as a world.
fn scene_world(name: &str) -> Result<cspace_collision::World, Box<dyn std::error::Error>> {
    let file =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenes/{name}.toml"));
    Ok(cspace_scene::Scene::load(&file)?.world())
}
