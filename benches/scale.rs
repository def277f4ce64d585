//! How the cost of one configuration check grows with the number of obstacles: generated scenes
//! of 10, 100, 1 000, 10 000 and 100 000 small discs spread inside the reach of a 2-link arm
//! (two links of 0.5 m from the origin, absolute angles), every back end, one `collides(q)` per
//! iteration over 1024 random configurations. Figures, the curve and its figure are in
//! BENCHMARKS.md ("Broad phase"); `examples/scale_figure.rs` draws the curve from this bench's
//! criterion estimates.
//!
//! The disc radius shrinks as the count grows, `r = 0.5 / n` m, so that the expected number of
//! discs an arm touches stays the same (about 0.3 per configuration: some 70 % of the
//! configurations are free at every count) while the scene grows: what grows is the scene, not
//! what is near the arm. The free fraction is printed per scene.
//!
//! Run: `cargo bench --bench scale -- --warm-up-time 1 --measurement-time 2`
//! (a filter such as `scale/exact` runs one back end).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use cspace_collision::{CircleTree, CollisionChecker, Exact, Parry, World};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;

/// How many configurations each bench cycles through (a power of two).
const SAMPLES: usize = 1024;

/// The obstacle counts of the curve.
const COUNTS: [usize; 5] = [10, 100, 1_000, 10_000, 100_000];

#[path = "common/scale_scene.rs"]
mod scale_scene;
use scale_scene::scene;

fn configurations(world: &World, seed: u64) -> Vec<Vec<f64>> {
    let space = world.arm().joint_space();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..SAMPLES).map(|_| space.sample(&mut rng)).collect()
}

fn per_configuration(c: &mut Criterion) {
    for name in ["exact", "tree", "parry"] {
        let mut group = c.benchmark_group(format!("scale/{name}"));
        for n in COUNTS {
            // A check costs up to ~10 ms with parry at 100 000 discs before the broad phase:
            // keep the sample count small for the large scenes.
            group.sample_size(if n >= 10_000 { 10 } else { 50 });
            let world = scene(n, n as u64);
            let qs = configurations(&world, 7);
            let checker: Box<dyn CollisionChecker> = match name {
                "exact" => Box::new(Exact::new(world)),
                "tree" => Box::new(CircleTree::with_default_depth(world)),
                _ => Box::new(Parry::new(world)),
            };
            let collisions = qs.iter().filter(|q| checker.collides(q)).count();
            eprintln!("scale/{name}/{n}: {collisions} of {SAMPLES} collide");
            let mut i = 0;
            group.bench_with_input(BenchmarkId::from_parameter(n), &n, |bench, _| {
                bench.iter(|| {
                    i = (i + 1) & (SAMPLES - 1);
                    checker.collides(black_box(&qs[i]))
                })
            });
        }
        group.finish();
    }
}

criterion_group!(benches, per_configuration);
criterion_main!(benches);
