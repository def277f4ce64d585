//! `cspace show`: the arm at one configuration, in the workspace and in all three spaces.

use super::args::{Angles, JointPair, parse_angles, parse_pair};
use super::check::{check_depth, tree};
use super::common::{LoadedScene, configuration, fmt_angles, load_scene};
use super::error::{CliResult, OrBadInput};
use super::maps::{Maps, build_maps, slice_for};
use super::output::OutDir;
use clap::Args;
use cspace_collision::{Backend, CircleTree, CollisionChecker};
use cspace_map::DEFAULT_MEMORY_BUDGET;
use cspace_plot::{
    CircleOverlay, CspaceFigure, ExploreFigure, TaskspaceFigure, WorkspaceFigure, WorkspaceRect,
    render_png,
};
use std::path::PathBuf;

/// The files `cspace show` writes.
pub const SHOW_OUTPUTS: [&str; 2] = ["workspace.png", "explore.png"];

/// Arguments of `cspace show`.
#[derive(Args, Debug)]
pub struct ShowArgs {
    /// Scene file (TOML, or JSON by extension); the embedded seed scene when omitted.
    pub scene: Option<PathBuf>,
    /// The configuration, one angle per joint (`1.57,0.3`, `pi/2,pi`); default: the query start.
    #[arg(long, allow_hyphen_values = true, value_parser = parse_angles)]
    pub theta: Option<Angles>,
    /// Collision back end for the figures and the maps: exact (default), tree (the circle tree's
    /// conservative picture: links within its margin of an obstacle are drawn red) or parry.
    #[arg(long, default_value = "exact")]
    pub backend: Backend,
    /// Depth of the circle tree (with --backend tree), numbered as the study numbers it: 1 is the
    /// root circle alone, depth d has 2^(d-1) leaves per link (1 to 21; default 4, 8 leaves).
    #[arg(long, default_value_t = CircleTree::DEFAULT_DEPTH)]
    pub depth: u32,
    /// Overlay the collision-tree circles of every link at this depth (1 = the root circles,
    /// depth d: 2^(d-1) circles per link, up to 21), circles that touch an obstacle highlighted.
    #[arg(long)]
    pub circles: Option<u32>,
    /// C-space samples per joint for the explore figure.
    #[arg(long, default_value_t = 256)]
    pub resolution: usize,
    /// Task-space pixels per side for the explore figure.
    #[arg(long, default_value_t = 256)]
    pub task_resolution: usize,
    /// For arms of more than 2 joints: the two joints of the C-space panel (default 0,1), the
    /// others held at --theta.
    #[arg(long, value_parser = parse_pair)]
    pub slice: Option<JointPair>,
    /// Output folder (created if missing).
    #[arg(long)]
    pub out: PathBuf,
}

/// The most tree circles `show --circles` draws, over all links (a figure of 800 × 800 pixels
/// shows no more; 64 links at depth 21 would be 67 million).
pub const MAX_CIRCLES_DRAWN: u64 = 1 << 16;

/// Checks `--circles depth` for an arm of `links` links: a depth [`check_depth`] accepts, and
/// at most [`MAX_CIRCLES_DRAWN`] circles in all (`links × 2^(depth-1)`).
fn check_circles(depth: u32, links: usize) -> CliResult<u32> {
    let depth = check_depth(depth, "--circles")?;
    let drawn = (links as u64).saturating_mul(1 << (depth - 1));
    if drawn > MAX_CIRCLES_DRAWN {
        return Err(super::error::bad_input(format!(
            "--circles {depth}: {links} links × 2^{} circles = {drawn} circles to draw, more than the {MAX_CIRCLES_DRAWN} allowed: choose a lower depth",
            depth - 1
        )));
    }
    Ok(depth)
}

/// Runs `cspace show`.
pub fn run(args: ShowArgs) -> CliResult {
    let loaded = load_scene(args.scene.as_deref())?;
    let scene = &loaded.scene;
    let q = configuration(
        &loaded,
        args.theta.as_ref().map(|a| a.0.as_slice()),
        "--theta",
    )?;
    if let Some(depth) = args.circles {
        check_circles(depth, scene.arm.dof())?;
    }
    let depth = check_depth(args.depth, "--depth")?;
    let world = scene.world();
    let out = OutDir::new(&args.out, &loaded.files(), &SHOW_OUTPUTS)?;

    let slice = slice_for(
        &loaded,
        args.slice.as_ref().map(|p| p.0.as_slice()),
        None,
        &q,
    )?;
    let check = args
        .backend
        .with_tree_depth(depth)
        .try_build(world.clone())
        .map_err(|e| super::error::bad_input(format!("--depth: {e}")))?;
    let maps = build_maps(
        scene,
        check.as_ref(),
        args.resolution,
        args.task_resolution,
        slice.as_ref(),
        DEFAULT_MEMORY_BUDGET,
        None,
    )?;
    let (written, colliding) =
        write_show_outputs(&loaded, &q, args.circles, &maps, check.as_ref(), &out)?;
    out.flush()?;
    println!(
        "scene `{}` ({}), θ = {} by {}: {}",
        scene.name,
        loaded.label(),
        fmt_angles(&q),
        check.name(),
        if colliding.is_empty() {
            "free".to_string()
        } else {
            // Numbered from 1, as the figures and the study number links.
            let numbers: Vec<String> = colliding.iter().map(|i| (i + 1).to_string()).collect();
            let (noun, verb) = if numbers.len() == 1 {
                ("link", "collides")
            } else {
                ("links", "collide")
            };
            format!("{noun} {} {verb} (drawn red)", numbers.join(", "))
        }
    );
    for p in written {
        println!("  wrote {}", p.display());
    }
    Ok(())
}

/// Writes `workspace.png` (the arm at `q`, tree circles at depth `circles` when given) and
/// `explore.png` (workspace, task space and C-space side by side), the links drawn red that
/// `checker` (the maps' back end) finds in contact. Returns the files and the colliding links.
pub fn write_show_outputs(
    loaded: &LoadedScene,
    q: &[f64],
    circles: Option<u32>,
    maps: &Maps,
    checker: &dyn CollisionChecker,
    out: &OutDir,
) -> CliResult<(Vec<PathBuf>, Vec<usize>)> {
    let world = loaded.scene.world();
    let rect = WorkspaceRect::new(loaded.scene.workspace.min, loaded.scene.workspace.max)
        .or_bad_input()?;
    let mut workspace = WorkspaceFigure::new(&world, rect, q)
        .or_bad_input()?
        .colliding_by(checker);
    if let Some(depth) = circles {
        let depth = check_depth(depth, "--circles")?;
        let tree = tree(
            world.clone(),
            depth.max(CircleTree::DEFAULT_DEPTH),
            "--circles",
        )?;
        workspace = workspace.with_circles(CircleOverlay::from_tree(&tree, q, depth));
    }
    let colliding: Vec<usize> = workspace
        .colliding_links()
        .iter()
        .enumerate()
        .filter(|(_, c)| **c)
        .map(|(i, _)| i)
        .collect();
    let ws_png = render_png(&workspace, 800, 800).map_err(anyhow::Error::from)?;
    let explore = ExploreFigure::new(
        workspace.clone(),
        TaskspaceFigure::new(&maps.task, &world)
            .or_bad_input()?
            .with_configuration(q)
            .or_bad_input()?,
        CspaceFigure::new(&maps.cspace)
            .or_bad_input()?
            .with_configuration(q)
            .or_bad_input()?,
    );
    let ex_png = render_png(&explore, 1800, 640).map_err(anyhow::Error::from)?;
    let written = vec![
        out.write("workspace.png", &ws_png)?,
        out.write("explore.png", &ex_png)?,
    ];
    Ok((written, colliding))
}
