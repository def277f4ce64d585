//! Times the full 3-D C-space volume of `scenes/three-link.toml` (issue 11: 256³ under
//! 100 ms), the map alone and with its `.npy` encoding, best and median of several builds.
//!
//! Run: `cargo run --release --example volume_timing -- [N] [reps]` (prefix
//! `RAYON_NUM_THREADS=1` for one core).

use cspace::collision::Exact;
use cspace::map::{MapRequest, Progress, build_map, cspace_npy};
use cspace::scene::Scene;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).map_or(Ok(256), |s| s.parse())?;
    let reps: usize = args.get(2).map_or(Ok(15), |s| s.parse())?;
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/three-link.toml");
    let exact = Exact::new(Scene::load(&path)?.world());
    let request = MapRequest::new(n).progress(Progress::Hidden);
    let (mut map_ms, mut npy_ms) = (Vec::new(), Vec::new());
    let mut free = 0.0;
    for _ in 0..reps {
        let t = Instant::now();
        let map = build_map(&exact, &request)?;
        map_ms.push(t.elapsed().as_secs_f64() * 1e3);
        let npy = cspace_npy(&map);
        npy_ms.push(t.elapsed().as_secs_f64() * 1e3);
        free = map.free_fraction();
        std::hint::black_box(npy);
    }
    for v in [&mut map_ms, &mut npy_ms] {
        v.sort_by(f64::total_cmp);
    }
    println!(
        "three-link {n}³ ({} threads, {:.1}% free): map best {:.1} ms, median {:.1} ms; map + npy best {:.1} ms, median {:.1} ms",
        rayon_threads(),
        100.0 * free,
        map_ms[0],
        map_ms[reps / 2],
        npy_ms[0],
        npy_ms[reps / 2]
    );
    Ok(())
}

fn rayon_threads() -> String {
    std::env::var("RAYON_NUM_THREADS").unwrap_or_else(|_| "all".to_string())
}
