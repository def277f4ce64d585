//! Time to a first solution of RRT-Connect on the two benchmark problems (loaded from
//! `scenes/seed-relative.toml` and `scenes/clutter7.toml`): median, quartiles and range over
//! seeded runs, for both edge modes, with OMPL's defaults (range 0.2 × the space's extent,
//! discrete step 0.01 × the extent).
//!
//! Run: `cargo run --release --example rrt_timing -- [runs]`

use cspace::collision::Exact;
use cspace::prm::{Algorithm, EdgeMode, Goal, PlanRequest, rrt_connect};
use cspace::scene::Scene;

fn quantile(sorted: &[f64], p: f64) -> f64 {
    let i = (p * (sorted.len() - 1) as f64).round() as usize;
    sorted[i]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let runs: u64 = args.get(1).map_or(Ok(200), |s| s.parse())?;
    for file in ["seed-relative.toml", "clutter7.toml"] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenes")
            .join(file);
        let scene = Scene::load(&path)?;
        let query = scene.query.clone().ok_or("no query")?;
        let cspace::scene::Goal::Config(goal) = query.goal else {
            return Err("the benchmark problems have goal configurations".into());
        };
        let exact = Exact::new(scene.world());
        let step = 0.01 * scene.arm.joint_space().max_extent();
        for edges in [EdgeMode::Discrete { resolution: step }, EdgeMode::Certified] {
            let mut ms = Vec::new();
            let mut nodes = Vec::new();
            for seed in 1..=runs {
                let request = PlanRequest::new(Algorithm::RrtConnect { range: None })
                    .with_seed(seed)
                    .with_edges(edges);
                let run = rrt_connect(&exact, &query.start, &Goal::Config(goal.clone()), &request)?;
                let s = run.answer.stats;
                ms.push(s.build_ms + s.query_ms);
                nodes.push(s.nodes as f64);
            }
            ms.sort_by(f64::total_cmp);
            nodes.sort_by(f64::total_cmp);
            println!(
                "{} {}: first solution median {:.3} ms (quartiles {:.3}–{:.3}, range {:.3}–{:.3}) over {runs} seeds; median {} tree nodes",
                scene.name,
                edges.name(),
                quantile(&ms, 0.5),
                quantile(&ms, 0.25),
                quantile(&ms, 0.75),
                ms[0],
                ms[ms.len() - 1],
                quantile(&nodes, 0.5),
            );
        }
    }
    Ok(())
}
