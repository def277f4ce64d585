//! `cspace check`: does a configuration collide, by each back end.

use super::args::{Angles, parse_angles};
use super::common::{configuration, fmt_angles, load_scene};
use super::error::{CliResult, bad_input};
use clap::Args;
use cspace_collision::{
    CircleTree, CollisionChecker, CollisionReport, Exact, Hit, Obstacle, Parry, World,
};
use serde_json::{Value, json};
use std::path::PathBuf;

/// Arguments of `cspace check`.
#[derive(Args, Debug)]
pub struct CheckArgs {
    /// Scene file (TOML, or JSON by extension); the embedded seed scene when omitted.
    pub scene: Option<PathBuf>,
    /// The configuration: one angle per joint in radians, comma-separated (`1.57,0.3`,
    /// `pi/2,-pi/4`). Defaults to the scene's query start.
    #[arg(long, allow_hyphen_values = true, value_parser = parse_angles)]
    pub theta: Option<Angles>,
    /// Which back end(s) to ask.
    #[arg(long, default_value = "all", value_parser = ["tree", "exact", "parry", "all"])]
    pub backend: String,
    /// Depth of the circle tree, numbered as the study numbers it: 1 is the root circle alone,
    /// depth d has 2^(d-1) leaves per link (1 to 21; default 4, 8 leaves).
    #[arg(long, default_value_t = CircleTree::DEFAULT_DEPTH)]
    pub depth: u32,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Largest circle-tree depth accepted on the command line (`2^20` leaves per link): the
/// library's [`CircleTree::MAX_USER_DEPTH`], as Python's.
pub const MAX_DEPTH: u32 = CircleTree::MAX_USER_DEPTH;

/// Checks a user-given tree depth: 1 (the root circle alone) to [`MAX_DEPTH`].
pub fn check_depth(depth: u32, flag: &str) -> CliResult<u32> {
    if depth == 0 {
        return Err(bad_input(format!(
            "{flag} 0: there is no depth 0: depth counts the tree's levels from 1 (depth 1 is the root circle alone, depth d has 2^(d-1) leaves per link), allowed 1 to {MAX_DEPTH}"
        )));
    }
    if depth > MAX_DEPTH {
        return Err(bad_input(format!(
            "{flag} {depth} is too deep: allowed 1 to {MAX_DEPTH} (a leaf is then L/2^{MAX_DEPTH} in radius)"
        )));
    }
    Ok(depth)
}

/// The circle tree at a depth [`check_depth`] accepted.
pub fn tree(world: World, depth: u32, flag: &str) -> CliResult<CircleTree> {
    let depth = check_depth(depth, flag)?;
    CircleTree::new(world, depth).map_err(|e| bad_input(format!("{flag}: {e}")))
}

fn contacts_json(report: &CollisionReport) -> Value {
    Value::Array(
        report
            .contacts
            .iter()
            .map(|c| match c.with {
                Hit::Obstacle(o) => json!({"link": c.link, "obstacle": o}),
                Hit::Link(l) => json!({"link": c.link, "other_link": l}),
            })
            .collect(),
    )
}

/// What a contact touches, as people (the study, the figures and the explorer) number things:
/// links and obstacles from 1, obstacles in scene order. The JSON keeps the 0-based indices.
pub fn touched(with: Hit) -> String {
    match with {
        Hit::Obstacle(o) => format!("obstacle {}", o + 1),
        Hit::Link(l) => format!("link {}", l + 1),
    }
}

fn describe(world: &World, report: &CollisionReport) -> String {
    if report.contacts.is_empty() {
        return "free".into();
    }
    let parts: Vec<String> = report
        .contacts
        .iter()
        .map(|c| match c.with {
            Hit::Obstacle(o) => {
                let kind = match &world.obstacles()[o] {
                    Obstacle::Circle(_) => "circle",
                    Obstacle::Polygon(_) => "polygon",
                    Obstacle::Points(_) => "points",
                };
                format!("link {} touches {} ({kind})", c.link + 1, touched(c.with))
            }
            Hit::Link(_) => format!("link {} touches {}", c.link + 1, touched(c.with)),
        })
        .collect();
    format!("collides: {}", parts.join(", "))
}

/// Runs `cspace check`.
pub fn run(args: CheckArgs) -> CliResult {
    let loaded = load_scene(args.scene.as_deref())?;
    let q = configuration(
        &loaded,
        args.theta.as_ref().map(|a| a.0.as_slice()),
        "--theta",
    )?;
    let depth = check_depth(args.depth, "--depth")?;
    let world = loaded.scene.world();
    let exact = Exact::new(world.clone());
    let exact_report = exact.report(&q);
    let mut rows: Vec<(&str, String, CollisionReport)> = Vec::new();
    let want = |name: &str| args.backend == "all" || args.backend == name;
    if want("tree") {
        let tree = tree(world.clone(), depth, "--depth")?;
        rows.push(("tree", format!("tree (depth {depth})"), tree.report(&q)));
    }
    if want("exact") {
        rows.push(("exact", "exact".into(), exact_report.clone()));
    }
    if want("parry") {
        let parry = Parry::new(world.clone());
        rows.push(("parry", "parry".into(), parry.report(&q)));
    }
    if args.json {
        let mut backends = serde_json::Map::new();
        for (key, _, report) in &rows {
            let mut o = serde_json::Map::new();
            o.insert("collides".into(), json!(report.collides()));
            o.insert("contacts".into(), contacts_json(report));
            if let Some(c) = report.clearance {
                // JSON has no infinity: null means there is nothing to touch.
                o.insert("clearance".into(), json!(c.is_finite().then_some(c)));
            }
            backends.insert((*key).into(), Value::Object(o));
        }
        let out = json!({
            "theta": q,
            "collides": exact_report.collides(),
            "backends": backends,
        });
        println!("{out}");
        return Ok(());
    }
    println!(
        "scene `{}` ({}), {} angles, θ = {}",
        loaded.scene.name,
        loaded.label(),
        match world.arm().convention() {
            cspace_arm::AngleConvention::Relative => "relative",
            cspace_arm::AngleConvention::Absolute => "absolute",
        },
        fmt_angles(&q)
    );
    for (_, label, report) in &rows {
        let clearance = match report.clearance {
            Some(c) if c.is_finite() => format!("; clearance {c:.6} m"),
            Some(_) => "; clearance ∞ (nothing to touch)".into(),
            None => String::new(),
        };
        println!("  {label:<16} {}{clearance}", describe(&world, report));
    }
    if !want("exact") {
        println!(
            "  exact verdict: {}",
            if exact_report.collides() {
                "collides"
            } else {
                "free"
            }
        );
    }
    Ok(())
}
