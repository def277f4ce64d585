//! Quick timing of one configuration check on the scale bench's generated scenes (see
//! `benches/scale.rs`), robust to a loaded machine: the best of many short rounds (256
//! configurations each), the scenes interleaved round by round so that every count sees the
//! same load. Each round runs its 256 configurations twice and times the second pass: like the
//! criterion bench, which measures one scene at a time, it times a check whose scene is in the
//! caches, not one that the other scenes of the round (100 000 discs take some 20 MB) have just
//! evicted. For tuning; the figures to quote come from the criterion bench.
//!
//! `cargo run --release --example scale_timing -- [ROUNDS] [COUNT...]`

#[path = "../benches/common/scale_scene.rs"]
mod scale_scene;

use cspace_collision::{CircleTree, CollisionChecker, Exact, Parry};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let rounds: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(200);
    let counts: Vec<usize> = if args.len() > 1 {
        args[1..].iter().filter_map(|a| a.parse().ok()).collect()
    } else {
        vec![10, 100, 1_000, 10_000, 100_000]
    };
    let mut rows = Vec::new();
    for &n in &counts {
        let world = scale_scene::scene(n, n as u64);
        let space = world.arm().joint_space();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let qs: Vec<Vec<f64>> = (0..256).map(|_| space.sample(&mut rng)).collect();
        let checkers: Vec<Box<dyn CollisionChecker>> = vec![
            Box::new(Exact::new(world.clone())),
            Box::new(CircleTree::with_default_depth(world.clone())),
            Box::new(Parry::new(world)),
        ];
        rows.push((n, qs, checkers, [f64::INFINITY; 3]));
    }
    for _ in 0..rounds {
        for (_, qs, checkers, best) in rows.iter_mut() {
            for (b, c) in best.iter_mut().zip(checkers.iter()) {
                // The warm-up pass.
                let mut hits = 0usize;
                for q in qs.iter() {
                    hits += usize::from(c.collides(black_box(q)));
                }
                black_box(hits);
                let t = Instant::now();
                let mut hits = 0usize;
                for q in qs.iter() {
                    hits += usize::from(c.collides(black_box(q)));
                }
                black_box(hits);
                *b = b.min(t.elapsed().as_nanos() as f64 / qs.len() as f64);
            }
        }
    }
    println!(
        "{:>8} {:>10} {:>10} {:>10}",
        "n", "exact ns", "tree ns", "parry ns"
    );
    let base = rows.first().map(|r| r.3[0]).unwrap_or(1.0);
    for (n, _, _, best) in &rows {
        println!(
            "{n:>8} {:>10.1} {:>10.1} {:>10.1}   exact / exact@{}: {:.2}x",
            best[0],
            best[1],
            best[2],
            counts[0],
            best[0] / base
        );
    }
}
