//! The lane width of the batch path measured: ns per configuration of exact and the tree
//! (depth 4) on the seed and clutter7 scenes, one configuration at a time and by every compiled
//! batch kernel (`wide`'s `f64x2`, `f64x4`, `f64x8`; plain lanes of 4 and 8 compiled for the
//! build's target and for AVX2), timed interleaved (best of the rounds per chunk):
//! `cargo run --release -p cspace-bench --example batch_lanes [SAMPLES] [ROUNDS]`.

use cspace_collision::{BatchKernel, CircleTree, CollisionChecker, Exact};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use std::time::{Duration, Instant};

/// One way of checking a chunk: its verdicts into `out`.
type Way<'a> = Box<dyn Fn(&[f64], &mut [bool]) + 'a>;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let samples: usize = args.next().map_or(Ok(20_000), |s| s.parse())?;
    let rounds: usize = args.next().map_or(Ok(20), |s| s.parse())?;
    // The workspace's scenes (the example runs in the workspace).
    for name in ["seed", "clutter7"] {
        let world = scene_world(name)?;
        let dof = world.arm().dof();
        let space = world.arm().joint_space();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut configs = vec![0.0; samples * dof];
        for q in configs.chunks_exact_mut(dof) {
            space.sample_into(&mut rng, q);
        }
        let exact = Exact::new(world.clone());
        let tree = CircleTree::with_default_depth(world);
        let mut ways: Vec<(String, Way)> = Vec::new();
        for (label, k) in [
            ("exact single", &exact as &dyn CollisionChecker),
            ("tree single", &tree),
        ] {
            ways.push((
                label.into(),
                Box::new(move |q: &[f64], o: &mut [bool]| {
                    for (v, q) in o.iter_mut().zip(q.chunks_exact(dof)) {
                        *v = k.collides(q);
                    }
                }),
            ));
        }
        for kernel in [
            BatchKernel::Wide(2),
            BatchKernel::Wide(4),
            BatchKernel::Wide(8),
            BatchKernel::Flat(4),
            BatchKernel::Flat(8),
            BatchKernel::Avx2(4),
            BatchKernel::Avx2(8),
        ] {
            let (e, t) = (&exact, &tree);
            ways.push((
                format!("exact {kernel:?}"),
                Box::new(move |q, o| e.collides_batch_kernel(q, o, kernel)),
            ));
            ways.push((
                format!("tree {kernel:?}"),
                Box::new(move |q, o| t.collides_batch_kernel(q, o, kernel)),
            ));
        }
        let chunk = 256;
        let chunks: Vec<&[f64]> = configs.chunks(chunk * dof).collect();
        let mut best = vec![vec![Duration::MAX; chunks.len()]; ways.len()];
        let mut out = vec![false; chunk];
        for round in 0..rounds {
            for (j, c) in chunks.iter().enumerate() {
                for k in 0..ways.len() {
                    let i = (k + round + j) % ways.len();
                    let o = &mut out[..c.len() / dof];
                    let t = Instant::now();
                    (ways[i].1)(black_box(c), o);
                    black_box(&o);
                    best[i][j] = best[i][j].min(t.elapsed());
                }
            }
        }
        for (i, (label, _)) in ways.iter().enumerate() {
            let ns = best[i].iter().map(|d| d.as_nanos() as f64).sum::<f64>() / samples as f64;
            println!("{name} {label}: {ns:.1} ns per configuration");
        }
    }
    println!(
        "AVX2 kernel on this processor: {}",
        cspace_collision::avx2_batches()
    );
    Ok(())
}

/// `scenes/{name}.toml` of the workspace, read by the scene crate, as a world.
fn scene_world(name: &str) -> Result<cspace_collision::World, Box<dyn std::error::Error>> {
    let file =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenes/{name}.toml"));
    Ok(cspace_scene::Scene::load(&file)?.world())
}
