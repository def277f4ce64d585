//! Times roadmap builds on the seed-relative and 7-link clutter problems (loaded from `scenes/seed-relative.toml` and `scenes/clutter7.toml`),
//! for quick comparisons outside criterion.
//!
//! Run: `cargo run --release --example build_timing -- [seed|clutter7] [N] [discrete|certified|lazy] [reps]`
//!
//! `lazy` builds lazy PRM's roadmap (discrete edges, none checked): the sampling and the
//! neighbour search alone, without the edge checks.

use cspace::collision::{Exact, World};
use cspace::prm::{EdgeMode, Planner, PrmParams, build_roadmap};
use cspace::scene::Scene;
use std::time::Instant;

/// The problem `name` (`seed` or `clutter7`) from its scene file in `scenes/`, and OMPL's
/// discrete step on it.
fn world(name: &str) -> Result<(World, f64), Box<dyn std::error::Error>> {
    let (file, step) = match name {
        "seed" => ("seed-relative.toml", 0.0444),
        "clutter7" => ("clutter7.toml", 0.0831),
        other => return Err(format!("unknown problem `{other}`: seed or clutter7").into()),
    };
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(file);
    Ok((Scene::load(&path)?.world(), step))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("seed", |s| s.as_str());
    let n: usize = args.get(2).map_or(Ok(5000), |s| s.parse())?;
    let (w, step) = world(name)?;
    let mode = args.get(3).map_or("discrete", |s| s.as_str());
    let edges = match mode {
        "certified" => EdgeMode::Certified,
        _ => EdgeMode::Discrete { resolution: step },
    };
    let planner = if mode == "lazy" {
        Planner::LazyPrm
    } else {
        Planner::Prm
    };
    let reps: usize = args.get(4).map_or(Ok(5), |s| s.parse())?;
    let exact = Exact::new(w);
    for rep in 0..reps {
        let t = Instant::now();
        let r = build_roadmap(
            &exact,
            &PrmParams {
                planner,
                samples: n,
                seed: rep as u64,
                edges,
                ..PrmParams::default()
            }
            .into(),
        )?;
        let s = r.stats();
        println!(
            "{name} {} n={n}: {:.1} ms, draws {}, edges {}, components {}, checks {}",
            if mode == "lazy" { "lazy" } else { edges.name() },
            t.elapsed().as_secs_f64() * 1e3,
            s.samples,
            s.edges,
            s.components,
            s.collision_checks
        );
    }
    Ok(())
}
