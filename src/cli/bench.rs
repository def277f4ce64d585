//! `cspace bench collision|plan`: the back ends and the planners measured the way benchmark
//! users expect (the measuring and its figures live in `cspace_bench`).

use super::common::{LoadedScene, load_scene};
use super::error::{CliResult, bad_input, failed};
use super::output::OutDir;
use super::plan::{EdgeChoice, scene_query};
use clap::{Args, Subcommand};
use cspace_bench::plan::{CSV_HEADER, csv_rows};
use cspace_bench::{
    CollisionBench, CollisionBenchRequest, CollisionTradeoffFigure, LogHeader, PlanBench,
    PlanBenchRequest, PlanBoxFigure, PlanMeasure, PlanSuccessFigure, bench_collision, bench_plan,
    ompl_log,
};
use cspace_collision::CircleTree;
use cspace_plot::render_png;
use cspace_prm::EdgeMode;
use cspace_scene::Goal;
use serde_json::json;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `cspace bench`.
#[derive(Args, Debug)]
pub struct BenchArgs {
    /// What to measure.
    #[command(subcommand)]
    pub what: BenchCommand,
}

/// The two benchmarks.
#[derive(Subcommand, Debug)]
pub enum BenchCommand {
    /// Collision back ends per scene: ns per check of exact, parry and the circle tree at every
    /// depth, and the tree's false positives; collision.json, collision.csv, collision.png.
    Collision(CollisionArgs),
    /// Planners per scene, R seeded runs each under a time limit: an OMPL benchmark log per
    /// scene, plan.json, plan.csv and box plots (time.png, length.png, success.png).
    Plan(PlanBenchArgs),
}

/// Arguments of `cspace bench collision`.
#[derive(Args, Debug)]
pub struct CollisionArgs {
    /// Scene files (TOML, or JSON by extension); the embedded seed scene when none is given.
    pub scenes: Vec<PathBuf>,
    /// Tree depths, study numbering (1 = the root circle alone): a range `1-8` or a list `1,2,4`.
    #[arg(long, default_value = "1-8")]
    pub depths: String,
    /// Random configurations per scene (1 to 10 000 000).
    #[arg(long, default_value_t = 10_000)]
    pub samples: usize,
    /// Seed of the random configurations.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output folder (created if missing).
    #[arg(long)]
    pub out: PathBuf,
}

/// Arguments of `cspace bench plan`.
#[derive(Args, Debug)]
pub struct PlanBenchArgs {
    /// Scene files with a [query] (TOML, or JSON by extension); the embedded seed scene when
    /// none is given.
    pub scenes: Vec<PathBuf>,
    /// Planners, comma-separated: prm, prm-star, lazy-prm, rrt-connect.
    #[arg(long, default_value = "prm,prm-star,lazy-prm,rrt-connect")]
    pub planners: String,
    /// Runs per planner (seeds 1..R).
    #[arg(long, default_value_t = 10)]
    pub runs: usize,
    /// Time limit of one run, seconds.
    #[arg(long, default_value_t = 5.0)]
    pub time_limit: f64,
    /// Edge validation of every planner.
    #[arg(long, value_enum, default_value = "certified")]
    pub edges: EdgeChoice,
    /// Step of discrete edge checks, radians (default: OMPL's, 1 % of the joint space's extent).
    #[arg(long)]
    pub resolution: Option<f64>,
    /// Output folder (created if missing).
    #[arg(long)]
    pub out: PathBuf,
}

/// Most random configurations of `bench collision`.
pub const MAX_SAMPLES: usize = 10_000_000;
/// Most runs per planner of `bench plan`.
pub const MAX_RUNS: usize = 100_000;

/// Parses `1-8` or `1,2,4` into depths within the tree's limits.
pub fn parse_depths(text: &str) -> CliResult<Vec<u32>> {
    let bad = |why: String| {
        bad_input(format!(
            "--depths {text}: {why}; write a range like 1-8 or a list like 1,2,4 (depth 1 is the \
             root circle alone, allowed 1 to {})",
            CircleTree::MAX_DEPTH
        ))
    };
    let num = |s: &str| {
        s.trim()
            .parse::<u32>()
            .map_err(|_| bad(format!("`{}` is not a depth", s.trim())))
    };
    let mut depths: Vec<u32> = Vec::new();
    for part in text.split(',') {
        if let Some((a, b)) = part.split_once('-') {
            let (a, b) = (num(a)?, num(b)?);
            if a > b {
                return Err(bad(format!("the range {a}-{b} runs backwards")));
            }
            depths.extend(a..=b);
        } else {
            depths.push(num(part)?);
        }
    }
    if let Some(d) = depths
        .iter()
        .find(|&&d| d == 0 || d > CircleTree::MAX_DEPTH)
    {
        return Err(bad(format!("depth {d} is out of range")));
    }
    depths.sort_unstable();
    depths.dedup();
    Ok(depths)
}

fn load_all(paths: &[PathBuf]) -> CliResult<Vec<LoadedScene>> {
    let scenes: Vec<LoadedScene> = if paths.is_empty() {
        vec![load_scene(None)?]
    } else {
        paths
            .iter()
            .map(|p| load_scene(Some(p)))
            .collect::<CliResult<_>>()?
    };
    for (i, a) in scenes.iter().enumerate() {
        if let Some(b) = scenes[..i].iter().find(|b| b.scene.name == a.scene.name) {
            return Err(bad_input(format!(
                "{} and {} are both named `{}`: the outputs are named after the scene, so give \
                 each scene once (or rename one)",
                b.label(),
                a.label(),
                a.scene.name
            )));
        }
    }
    Ok(scenes)
}

fn inputs(scenes: &[LoadedScene]) -> Vec<Option<&std::path::Path>> {
    scenes.iter().flat_map(LoadedScene::files).collect()
}

/// Runs `cspace bench`.
pub fn run(args: BenchArgs) -> CliResult {
    match args.what {
        BenchCommand::Collision(a) => run_collision(a),
        BenchCommand::Plan(a) => run_plan(a),
    }
}

fn run_collision(args: CollisionArgs) -> CliResult {
    let depths = parse_depths(&args.depths)?;
    if args.samples == 0 || args.samples > MAX_SAMPLES {
        return Err(bad_input(format!(
            "--samples {}: allowed 1 to {MAX_SAMPLES}",
            args.samples
        )));
    }
    let scenes = load_all(&args.scenes)?;
    for s in &scenes {
        let bytes = args.samples as u128 * (s.scene.arm.dof() as u128 * 8 + 2);
        if bytes > super::compare::MAX_SAMPLE_BYTES {
            return Err(bad_input(format!(
                "--samples {}: {} configurations of {} joints need more than the {} MiB allowed",
                args.samples,
                args.samples,
                s.scene.arm.dof(),
                super::compare::MAX_SAMPLE_BYTES >> 20
            )));
        }
    }
    let names = ["collision.json", "collision.csv", "collision.png"];
    let out = OutDir::new(&args.out, &inputs(&scenes), &names)?;
    let request = CollisionBenchRequest {
        depths,
        samples: args.samples,
        seed: args.seed,
        ..CollisionBenchRequest::default()
    };
    let mut results: Vec<(String, CollisionBench)> = Vec::new();
    for s in &scenes {
        eprintln!("measuring {} ({})", s.scene.name, s.label());
        results.push((
            s.scene.name.clone(),
            bench_collision(&s.scene.world(), &request),
        ));
    }
    let json = json!({
        "scenes": results.iter().map(|(name, b)| {
            let mut v = serde_json::to_value(b).unwrap_or_default();
            if let Some(o) = v.as_object_mut() {
                o.shift_insert(0, "scene".into(), json!(name));
            }
            v
        }).collect::<Vec<_>>()
    });
    let mut csv = String::from(
        "scene,backend,depth,samples,ns_per_check,collisions,false_positives,false_positive_rate,false_negatives,margin_m,worst_excess_m,batch_ns_per_check\n",
    );
    for (name, b) in &results {
        for (backend, f) in [("exact", b.exact), ("parry", b.parry)] {
            let _ = writeln!(
                csv,
                "{name},{backend},,{},{},{},0,0,0,,,{}",
                b.samples,
                f.ns_per_check,
                f.collisions,
                f.batch_ns_per_check
                    .map_or_else(String::new, |x| x.to_string())
            );
        }
        for t in &b.tree {
            let _ = writeln!(
                csv,
                "{name},tree,{},{},{},{},{},{},{},{},{},{}",
                t.depth,
                b.samples,
                t.ns_per_check,
                t.collisions,
                t.false_positives,
                t.false_positive_rate,
                t.false_negatives,
                t.margin_m,
                t.worst_excess_m.map_or_else(String::new, |x| x.to_string()),
                t.batch_ns_per_check
                    .map_or_else(String::new, |x| x.to_string())
            );
        }
    }
    let figure = CollisionTradeoffFigure::new(&results).map_err(anyhow::Error::from)?;
    let png = render_png(&figure, 960, 680).map_err(anyhow::Error::from)?;
    let json = serde_json::to_string_pretty(&json).map_err(anyhow::Error::from)?;
    let written = [
        out.write("collision.json", json.as_bytes())?,
        out.write("collision.csv", csv.as_bytes())?,
        out.write("collision.png", &png)?,
    ];
    for (name, b) in &results {
        println!(
            "scene `{name}`: {} configurations; exact {:.1} ns (batched {}), parry {:.1} ns per check",
            b.samples,
            b.exact.ns_per_check,
            batched(b.exact.batch_ns_per_check),
            b.parry.ns_per_check
        );
        for t in &b.tree {
            println!(
                "  tree depth {}: {:.1} ns (batched {}), {:.2} % false positives (margin {:.2e} m), {} false negatives",
                t.depth,
                t.ns_per_check,
                batched(t.batch_ns_per_check),
                100.0 * t.false_positive_rate,
                t.margin_m,
                t.false_negatives
            );
        }
    }
    out.flush()?;
    for p in written {
        println!("  wrote {}", p.display());
    }
    guarantees(&results)
}

/// A batch figure as the summary prints it: `12.3 ns`, or `none` without a batch path.
fn batched(ns: Option<f64>) -> String {
    ns.map_or_else(|| "none".to_string(), |x| format!("{x:.1} ns"))
}

/// A failure (exit 1) naming the first scene whose guarantees did not hold (a tree false
/// negative, a tree contact beyond the margin, exact and parry disagreeing), with its counts.
fn guarantees(results: &[(String, CollisionBench)]) -> CliResult {
    if let Some((name, b)) = results.iter().find(|(_, b)| !b.guarantees_hold()) {
        let fn_total: usize = b.tree.iter().map(|t| t.false_negatives).sum();
        let beyond: usize = b.tree.iter().map(|t| t.beyond_margin).sum();
        return Err(failed(format!(
            "BUG on scene `{name}`: {fn_total} tree false negatives, {beyond} tree contacts beyond \
             the margin, {} exact-vs-parry differences (the figures are written for inspection)",
            b.exact_vs_parry
        )));
    }
    Ok(())
}

fn host_name() -> String {
    std::fs::read_to_string("/etc/hostname")
        .ok()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "unknown-host".into())
}

fn cpu_info() -> String {
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    format!(
        "{model}, {cores} hardware threads, {}",
        std::env::consts::OS
    )
}

/// The current UTC date and time as `YYYY-MM-DD HH:MM:SS`.
fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let (days, rem) = (secs / 86_400, secs % 86_400);
    // Civil from days (Howard Hinnant's algorithm).
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02}",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// The longest file stem [`file_stem`] makes, in bytes: with `.log` far below the 255 bytes a
/// file name may have on common file systems.
const MAX_FILE_STEM: usize = 100;

/// A scene name as a file name: letters, digits, `-`, `_` and `.` kept, the rest `_`; a name
/// longer than [`MAX_FILE_STEM`] is cut and ends with a hash of the whole name instead, so that
/// two long names sharing a beginning still name two files.
fn file_stem(name: &str) -> String {
    let s = plain_file_stem(name);
    if s.len() <= MAX_FILE_STEM {
        return s;
    }
    // FNV-1a: stable across platforms and Rust versions, unlike the standard hasher.
    let hash = name.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    let hash = format!("-{hash:016x}");
    // Every character of `s` is ASCII, so any byte index is a character boundary.
    format!("{}{hash}", &s[..MAX_FILE_STEM - hash.len()])
}

fn plain_file_stem(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with('.') {
        format!("scene{s}")
    } else {
        s
    }
}

fn run_plan(args: PlanBenchArgs) -> CliResult {
    let planners: Vec<cspace_prm::Algorithm> = args
        .planners
        .split(',')
        .map(|p| cspace_bench::parse_bench_planner(p.trim()))
        .collect::<Result<_, _>>()
        .map_err(|e| bad_input(format!("--planners {}: {e}", args.planners)))?;
    let mut seen = Vec::new();
    for p in &planners {
        if seen.contains(&p.name()) {
            return Err(bad_input(format!(
                "--planners {}: `{}` is listed twice",
                args.planners,
                p.name()
            )));
        }
        seen.push(p.name());
    }
    if args.runs == 0 || args.runs > MAX_RUNS {
        return Err(bad_input(format!(
            "--runs {}: allowed 1 to {MAX_RUNS}",
            args.runs
        )));
    }
    let time_limit = super::request::time_limit(args.time_limit)?;
    let scenes = load_all(&args.scenes)?;
    let mut queries = Vec::new();
    for s in &scenes {
        let (start, goal) = scene_query(s)?;
        let Goal::Config(goal) = goal else {
            return Err(bad_input(format!(
                "{}: bench plan needs a goal configuration (`goal`), not a `goal_point`",
                s.label()
            )));
        };
        queries.push((start, goal));
    }
    let mut names: Vec<String> = scenes
        .iter()
        .map(|s| format!("{}.log", file_stem(&s.scene.name)))
        .collect();
    for (i, n) in names.iter().enumerate() {
        if names[..i].contains(n) {
            return Err(bad_input(format!(
                "two scenes would both write {n}: rename one"
            )));
        }
    }
    names.extend(
        [
            "plan.json",
            "plan.csv",
            "time.png",
            "length.png",
            "success.png",
        ]
        .map(String::from),
    );
    let name_refs: Vec<&str> = names.iter().map(String::as_str).collect();
    // A given step is checked even where certified edges ignore it: a bad value is an error.
    if let Some(resolution) = args.resolution {
        EdgeMode::Discrete { resolution }
            .validate()
            .map_err(|e| bad_input(format!("--resolution: {e}")))?;
    }
    let out = OutDir::new(&args.out, &inputs(&scenes), &name_refs)?;
    let date = utc_now();
    let host = host_name();
    let cpu = cpu_info();
    let mut results: Vec<(String, PlanBench)> = Vec::new();
    let mut written = Vec::new();
    let mut csv = format!("{CSV_HEADER}\n");
    // Every scene's edge mode checked as `plan` checks it, before the first run.
    let modes = scenes
        .iter()
        .map(|s| {
            let space = s.scene.arm.joint_space();
            let edges = match args.edges {
                EdgeChoice::Certified => EdgeMode::Certified,
                EdgeChoice::Discrete => EdgeMode::Discrete {
                    resolution: args.resolution.unwrap_or(0.01 * space.max_extent()),
                },
            };
            super::request::edges(&cspace_collision::Exact::new(s.scene.world()), edges)
        })
        .collect::<CliResult<Vec<EdgeMode>>>()?;
    for ((s, (start, goal)), &edges) in scenes.iter().zip(&queries).zip(&modes) {
        let exact = cspace_collision::Exact::new(s.scene.world());
        let request = PlanBenchRequest {
            planners: planners.clone(),
            runs: args.runs,
            time_limit,
            edges,
            ..PlanBenchRequest::default()
        };
        let label = s.label();
        let bench = bench_plan(&exact, start, goal, &request, &mut |p, r| {
            if r == 1 {
                eprintln!("{label}: {p}, {} runs", args.runs);
            }
        });
        let header = LogHeader {
            experiment: s.scene.name.clone(),
            host: host.clone(),
            date: date.clone(),
            setup: format!(
                "cspace bench plan: scene `{}` ({label}), {} joints, {} obstacles, exact collision checker\n\
                 query from {start:?} to {goal:?}\n\
                 edges {}; run r uses seed r (1..{}); smoothing {} shortcuts",
                s.scene.name,
                s.scene.arm.dof(),
                s.scene.obstacles.len(),
                edges.name(),
                args.runs,
                request.smoothing
            ),
            cpuinfo: cpu.clone(),
        };
        let log = ompl_log(&bench, &header);
        written.push(out.write(&format!("{}.log", file_stem(&s.scene.name)), log.as_bytes())?);
        csv.push_str(&csv_rows(&s.scene.name, &bench));
        results.push((s.scene.name.clone(), bench));
    }
    let json = json!({
        "host": host,
        "date": date,
        "scenes": results.iter().map(|(name, b)| {
            json!({
                "scene": name,
                "runs": b.runs,
                "time_limit_s": b.time_limit_s,
                "edges": b.edges,
                "total_time_s": b.total_time_s,
                "planners": b.planners.iter().map(|p| json!({
                    "planner": p.planner,
                    "settings": p.settings.iter()
                        .map(|(k, v)| (k.clone(), json!(v)))
                        .collect::<serde_json::Map<String, serde_json::Value>>(),
                    "success_rate": p.success_rate(),
                    "runs": p.runs,
                })).collect::<Vec<_>>(),
            })
        }).collect::<Vec<_>>(),
    });
    let json = serde_json::to_string_pretty(&json).map_err(anyhow::Error::from)?;
    written.push(out.write("plan.json", json.as_bytes())?);
    written.push(out.write("plan.csv", csv.as_bytes())?);
    let w = (520 * results.len() as u32).clamp(640, 2600);
    for (file, png) in [
        (
            "time.png",
            render_png(
                &PlanBoxFigure::new(&results, PlanMeasure::Time).map_err(anyhow::Error::from)?,
                w,
                520,
            ),
        ),
        (
            "length.png",
            render_png(
                &PlanBoxFigure::new(&results, PlanMeasure::Length).map_err(anyhow::Error::from)?,
                w,
                520,
            ),
        ),
        (
            "success.png",
            render_png(
                &PlanSuccessFigure::new(&results).map_err(anyhow::Error::from)?,
                w,
                440,
            ),
        ),
    ] {
        written.push(out.write(file, &png.map_err(anyhow::Error::from)?)?);
    }
    for (name, b) in &results {
        println!(
            "scene `{name}`: {} runs per planner, limit {} s",
            b.runs, b.time_limit_s
        );
        for p in &b.planners {
            let mut t: Vec<f64> = p
                .runs
                .iter()
                .filter(|r| r.solved)
                .map(|r| r.time_s)
                .collect();
            t.sort_by(f64::total_cmp);
            let median = t
                .get(t.len() / 2)
                .map_or("–".to_string(), |m| format!("{:.3} ms", m * 1e3));
            println!(
                "  {:<12} solved {:>5.1} %, median time {median}",
                p.planner,
                100.0 * p.success_rate()
            );
        }
    }
    out.flush()?;
    for p in written {
        println!("  wrote {}", p.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use cspace_bench::{BackendFigures, TreeFigures};

    #[test]
    fn a_long_scene_name_makes_a_short_file_name() {
        assert_eq!(file_stem("seed"), "seed");
        assert_eq!(file_stem("a b/c"), "a_b_c");
        let long = "é".repeat(300);
        let stem = file_stem(&long);
        assert_eq!(stem.len(), MAX_FILE_STEM, "{stem}");
        assert!(stem.is_ascii());
        // Two long names with one beginning: two files.
        let other = format!("{}x", "é".repeat(299));
        assert_ne!(file_stem(&other), stem);
        assert_eq!(file_stem(&long), stem, "the same name, the same file");
    }

    fn bench(
        false_negatives: usize,
        beyond_margin: usize,
        exact_vs_parry: usize,
    ) -> CollisionBench {
        let exact = BackendFigures {
            ns_per_check: 500.0,
            batch_ns_per_check: Some(200.0),
            collisions: 40,
        };
        let tree = |depth: u32, fp: usize| TreeFigures {
            depth,
            ns_per_check: 300.0,
            batch_ns_per_check: None,
            collisions: 40 + fp,
            false_positives: fp,
            false_positive_rate: fp as f64 / 60.0,
            false_negatives: 0,
            margin_m: 0.5 / f64::from(1u32 << depth),
            worst_excess_m: (fp > 0).then_some(-1e-3),
            beyond_margin: 0,
        };
        let mut deep = tree(4, 2);
        deep.false_negatives = false_negatives;
        deep.beyond_margin = beyond_margin;
        if beyond_margin > 0 {
            deep.worst_excess_m = Some(2e-3);
        }
        CollisionBench {
            samples: 100,
            seed: 1,
            rounds: 3,
            exact,
            parry: exact,
            tree: vec![tree(1, 20), deep],
            exact_vs_parry,
        }
    }

    #[test]
    fn a_broken_guarantee_is_a_failure_naming_the_scene_and_the_counts() {
        let good = ("seed".to_string(), bench(0, 0, 0));
        assert!(guarantees(std::slice::from_ref(&good)).is_ok());
        for (b, words) in [
            (
                bench(1, 0, 0),
                "1 tree false negatives, 0 tree contacts beyond the margin, 0",
            ),
            (
                bench(0, 3, 0),
                "0 tree false negatives, 3 tree contacts beyond the margin, 0",
            ),
            (
                bench(0, 0, 2),
                "0 tree contacts beyond the margin, 2 exact-vs-parry",
            ),
        ] {
            let results = vec![good.clone(), ("clutter".to_string(), b)];
            let Err(e) = guarantees(&results) else {
                panic!("a broken guarantee passed: {words}");
            };
            assert_eq!(e.exit_code(), super::super::error::EXIT_FAILURE);
            let text = e.to_string();
            assert!(text.contains("BUG on scene `clutter`"), "{text}");
            assert!(text.contains(words), "{text}");
        }
    }
}
