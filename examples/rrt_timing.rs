//! Time to a first solution of RRT-Connect on the two benchmark problems (loaded from
//! `scenes/seed-relative.toml` and `scenes/clutter7.toml`): median, quartiles and range over
//! seeded runs, for both edge modes, with OMPL's defaults (range 0.2 × the space's extent,
//! discrete step 0.01 × the extent).
//!
//! The time of a run is its `build_ms + query_ms`: from the start of RRT-Connect's growing
//! (the validator's set-up and the check of both ends included) to the finished path (the trees'
//! chains copied out and unwrapped, unsmoothed: RRT-Connect alone does not smooth), as OMPL's
//! figure is `RRTConnect::solve` to its first solution; only the request's own validation before
//! it is left out (as OMPL's planner and space are set up before its timer starts).
//!
//! Run: `cargo run --release --example rrt_timing -- [runs] [--first SEED] [--scene NAME]
//! [--edges MODE] [--hash] [--counts] [--warm]`
//!
//! - `--scene seed-relative|clutter7` and `--edges discrete|certified` run one problem or one
//!   edge mode only (for a profiler or an instruction count);
//! - `--first SEED` runs seeds `SEED..SEED + runs` (default 1): `rrt_timing 1 --first S` in a
//!   process of its own per seed is a cold run, as OMPL's are;
//! - `--hash` prints, instead of times, a hash of every seed's path (the bits of each waypoint)
//!   with the summed iterations, tree nodes and collision checks: two builds plan the same
//!   paths for the same seeds when their hashes agree.
//! - `--counts` prints, instead of times, the work per solve: medians (and means) of the
//!   configurations checked, the batches handed to the checker's vectorized path (rake rounds),
//!   the extensions (edges) tried and found valid, and the iterations; and of all the
//!   batched configurations, how many the exact back end's `f32` prefilter left to its `f64`
//!   check (`cspace_collision::f32_filter_counts`).
//! - `--warm` runs each problem once before the timed runs, so that the first timed run does
//!   not pay for cold caches and first page faults (OMPL's figures come from one run per
//!   process, see `benches/ompl/run.py`).

use cspace::collision::Exact;
use cspace::prm::{Algorithm, EdgeMode, Goal, PlanRequest, rrt_connect};
use cspace::scene::Scene;

fn quantile(sorted: &[f64], p: f64) -> f64 {
    let i = (p * (sorted.len() - 1) as f64).round() as usize;
    sorted[i]
}

/// FNV-1a over 64-bit words.
struct Fnv(u64);

impl Fnv {
    fn word(&mut self, w: u64) {
        for b in w.to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut runs: u64 = 200;
    let mut first: u64 = 1;
    let mut only_scene: Option<String> = None;
    let mut only_edges: Option<String> = None;
    let mut hash = false;
    let mut warm = false;
    let mut counts = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--scene" => only_scene = Some(args.next().ok_or("--scene needs a name")?),
            "--edges" => only_edges = Some(args.next().ok_or("--edges needs a mode")?),
            "--first" => {
                let n = args.next().ok_or("--first needs a seed")?;
                first = n.parse().map_err(|e| format!("--first `{n}`: {e}"))?;
            }
            "--hash" => hash = true,
            "--warm" => warm = true,
            "--counts" => counts = true,
            n => runs = n.parse().map_err(|e| format!("runs `{n}`: {e}"))?,
        }
    }
    for name in ["seed-relative", "clutter7"] {
        if only_scene.as_deref().is_some_and(|s| s != name) {
            continue;
        }
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenes")
            .join(format!("{name}.toml"));
        let scene = Scene::load(&path)?;
        let query = scene.query.clone().ok_or("no query")?;
        let cspace::scene::Goal::Config(goal) = query.goal else {
            return Err("the benchmark problems have goal configurations".into());
        };
        let goal = Goal::Config(goal);
        let exact = Exact::new(scene.world());
        let step = 0.01 * scene.arm.joint_space().max_extent();
        for edges in [EdgeMode::Discrete { resolution: step }, EdgeMode::Certified] {
            if only_edges.as_deref().is_some_and(|e| e != edges.name()) {
                continue;
            }
            let request = |seed| {
                PlanRequest::new(Algorithm::RrtConnect { range: None })
                    .with_seed(seed)
                    .with_edges(edges)
            };
            if warm {
                rrt_connect(&exact, &query.start, &goal, &request(0))?;
            }
            let mut ms = Vec::new();
            let mut nodes = Vec::new();
            let mut h = Fnv(0xcbf2_9ce4_8422_2325);
            let (mut iterations, mut node_sum, mut checks) = (0, 0, 0);
            // Per solve: checks, batches, edges tried, edges valid, iterations.
            let mut work: [Vec<f64>; 5] = Default::default();
            cspace::collision::count_f32_filter(counts);
            for seed in first..first + runs {
                let run = rrt_connect(&exact, &query.start, &goal, &request(seed))?;
                let s = &run.answer.stats;
                ms.push(s.build_ms + s.query_ms);
                nodes.push(s.nodes as f64);
                for (w, x) in work.iter_mut().zip([
                    s.collision_checks,
                    run.batches,
                    run.motions_checked,
                    run.motions_valid,
                    s.samples as u64,
                ]) {
                    w.push(x as f64);
                }
                if hash {
                    for q in &run.answer.path.configs {
                        for x in q {
                            h.word(x.to_bits());
                        }
                    }
                    h.word(u64::MAX);
                    iterations += s.samples;
                    node_sum += s.nodes;
                    checks += s.collision_checks;
                }
            }
            if hash {
                println!(
                    "{} {}: paths hash {:016x} over seeds {first}..{}; {iterations} iterations, \
                     {node_sum} tree nodes, {checks} collision checks in all",
                    scene.name,
                    edges.name(),
                    h.0,
                    first + runs,
                );
                continue;
            }
            if counts {
                let mut line = format!("{} {} per solve, median (mean):", scene.name, edges.name());
                for (w, name) in work.iter_mut().zip([
                    "configurations checked",
                    "batches",
                    "edges tried",
                    "edges valid",
                    "iterations",
                ]) {
                    let mean = w.iter().sum::<f64>() / w.len() as f64;
                    w.sort_by(f64::total_cmp);
                    line += &format!(" {name} {} ({mean:.1});", quantile(w, 0.5));
                }
                let (lanes, left) = cspace::collision::f32_filter_counts();
                cspace::collision::count_f32_filter(false);
                println!(
                    "{line} over {runs} seeds; exact's f32 prefilter left {left} of {lanes} \
                     batched configurations to the f64 check"
                );
                continue;
            }
            ms.sort_by(f64::total_cmp);
            nodes.sort_by(f64::total_cmp);
            println!(
                "{} {}: first solution median {:.4} ms (quartiles {:.4}–{:.4}, range {:.3}–{:.3}) over {runs} seeds; median {} tree nodes",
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
