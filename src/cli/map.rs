//! `cspace map`: the C-space and task-space maps, as figures, PGM grids and a JSON summary.

use super::args::{Angles, JointPair, parse_angles, parse_bytes, parse_pair};
use super::check::check_depth;
use super::common::{LoadedScene, fmt_angles, load_scene};
use super::error::{CliResult, OrBadInput};
use super::maps::{
    DEFAULT_VOLUME_RESOLUTION, MAX_RESOLUTION, MAX_VOLUME_RESOLUTION, Maps, SliceChoice,
    build_maps, slice_for, volume_bytes,
};
use super::output::OutDir;
use clap::Args;
use cspace_collision::{Backend, CircleTree};
use cspace_map::{DEFAULT_MEMORY_BUDGET, cspace_npy, cspace_pgm, sweep_task_map, taskspace_pgm};
use cspace_plot::{CspaceFigure, TaskspaceFigure, render_png, render_svg};
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `cspace map`.
#[derive(Args, Debug)]
pub struct MapArgs {
    /// Scene file (TOML, or JSON by extension); the embedded seed scene when omitted.
    pub scene: Option<PathBuf>,
    /// C-space samples per joint (N: the map is N×N).
    #[arg(long, default_value_t = 512)]
    pub resolution: usize,
    /// Task-space pixels per side (W: the raster is W×W).
    #[arg(long, default_value_t = 512)]
    pub task_resolution: usize,
    /// Collision back end for the maps: exact (default), tree (the circle tree's conservative
    /// picture) or parry.
    #[arg(long, default_value = "exact")]
    pub backend: Backend,
    /// Depth of the circle tree (with --backend tree), numbered as the study numbers it: 1 is the
    /// root circle alone, depth d has 2^(d-1) leaves per link (1 to 21; default 4, 8 leaves).
    #[arg(long, default_value_t = CircleTree::DEFAULT_DEPTH)]
    pub depth: u32,
    /// For arms of more than 2 joints: the two joints on the axes (default 0,1).
    #[arg(long, value_parser = parse_pair)]
    pub slice: Option<JointPair>,
    /// With --slice: the configuration the other joints are held at (default: the query start,
    /// or zeros).
    #[arg(long, allow_hyphen_values = true, value_parser = parse_angles)]
    pub at: Option<Angles>,
    /// For 3-joint arms: samples per joint of the full C-space volume written as `cspace.npy`
    /// (N³ bytes: 16 MiB at 256).
    #[arg(long, default_value_t = DEFAULT_VOLUME_RESOLUTION)]
    pub volume_resolution: usize,
    /// Refuse a grid that would need more memory than this (e.g. 512MiB, 2GiB).
    #[arg(long, value_parser = parse_bytes, default_value_t = DEFAULT_MEMORY_BUDGET)]
    pub memory_budget: u128,
    /// Also write SVG versions of the figures.
    #[arg(long)]
    pub svg: bool,
    /// Output folder (created if missing).
    #[arg(long)]
    pub out: PathBuf,
}

/// The files `cspace map` writes (SVGs on request).
pub const MAP_OUTPUTS: [&str; 9] = [
    "cspace.png",
    "taskspace.png",
    "taskspace-sweep.png",
    "cspace.pgm",
    "cspace.npy",
    "taskspace.pgm",
    "map.json",
    "cspace.svg",
    "taskspace.svg",
];

/// Figure size in pixels.
const FIGURE: (u32, u32) = (820, 760);

/// Runs `cspace map`.
pub fn run(args: MapArgs) -> CliResult {
    let loaded = load_scene(args.scene.as_deref())?;
    let scene = &loaded.scene;
    let depth = check_depth(args.depth, "--depth")?;
    let world = scene.world();
    let dof = scene.arm.dof();
    let home = scene
        .query
        .as_ref()
        .map(|q| q.start.clone())
        .unwrap_or_else(|| vec![0.0; dof]);
    let slice = slice_for(
        &loaded,
        args.slice.as_ref().map(|p| p.0.as_slice()),
        args.at.as_ref().map(|a| a.0.as_slice()),
        &home,
    )?;
    let out = OutDir::new(&args.out, &loaded.files(), &MAP_OUTPUTS)?;
    // The guard of the map crate counts the bit grid (and says so when the grid alone is too
    // big); the PGM adds a byte per cell.
    if !(2..=MAX_RESOLUTION).contains(&args.resolution) {
        return Err(super::error::bad_input(format!(
            "--resolution {}: allowed 2 to {MAX_RESOLUTION} samples per joint",
            args.resolution
        )));
    }
    // The map, its PGM and its .npy take a byte per cell each beside the bits.
    let cells = (args.resolution as u128).saturating_mul(args.resolution as u128);
    let bits = cspace_map::CspaceMap::bytes_needed(args.resolution, 2);
    let needed = 2 * cells + bits;
    if bits > args.memory_budget {
        return Err(super::error::bad_input(format!(
            "--memory-budget {}: {}",
            cspace_map::human_bytes(args.memory_budget),
            cspace_map::MapError::OverBudget {
                needed: bits,
                budget: args.memory_budget,
            }
        )));
    }
    if needed > args.memory_budget {
        return Err(super::error::bad_input(format!(
            "--resolution {}: the map and its PGM and .npy would need {}, more than the memory budget of {}: lower --resolution or raise --memory-budget",
            args.resolution,
            cspace_map::human_bytes(needed),
            cspace_map::human_bytes(args.memory_budget)
        )));
    }
    let room = super::memory::room();
    super::memory::check_room(
        room.as_ref(),
        &format!(
            "--resolution {}: the map and its PGM and .npy",
            args.resolution
        ),
        needed,
        "lower --resolution",
    )?;
    // Checked on any arm, also where no volume is made (not 3 joints): a bad value is refused
    // whether or not this run reads it.
    if !(2..=MAX_VOLUME_RESOLUTION).contains(&args.volume_resolution) {
        return Err(super::error::bad_input(format!(
            "--volume-resolution {}: allowed 2 to {MAX_VOLUME_RESOLUTION} samples per joint",
            args.volume_resolution
        )));
    }
    let volume = (dof == 3).then_some(args.volume_resolution);
    if let Some(n) = volume {
        let needed = volume_bytes(n);
        if needed > args.memory_budget {
            return Err(super::error::bad_input(format!(
                "--volume-resolution {n}: the {n}³ volume and its .npy would need {}, more than the memory budget of {}: lower --volume-resolution or raise --memory-budget",
                cspace_map::human_bytes(needed),
                cspace_map::human_bytes(args.memory_budget)
            )));
        }
        super::memory::check_room(
            room.as_ref(),
            &format!("--volume-resolution {n}: the {n}³ volume and its .npy"),
            needed.saturating_add(cspace_map::CspaceMap::bytes_needed(args.resolution, 2)),
            "lower --volume-resolution",
        )?;
    }
    let check = args.backend.with_tree_depth(depth).build(world.clone());
    let maps = build_maps(
        scene,
        check.as_ref(),
        args.resolution,
        args.task_resolution,
        slice.as_ref(),
        args.memory_budget,
        volume,
    )?;
    let written = write_map_outputs(&loaded, &maps, slice.as_ref(), &home, &out, args.svg)?;
    out.flush()?;
    println!(
        "scene `{}` ({}): C-space {}×{} by {} ({}){} in {:.2} ms, {:.1}% free; task space {}×{} ({}) in {:.2} ms",
        scene.name,
        loaded.label(),
        args.resolution,
        args.resolution,
        maps.cspace.backend(),
        maps.cspace.method().name(),
        slice
            .as_ref()
            .map(|s| format!(
                ", slice through joints {} and {} at {}",
                s.joints[0],
                s.joints[1],
                fmt_angles(&s.at)
            ))
            .unwrap_or_default(),
        maps.cspace_ms,
        100.0 * maps.cspace.free_fraction(),
        args.task_resolution,
        args.task_resolution,
        if maps.task.sampled() {
            "sampled"
        } else {
            "exact, from IK"
        },
        maps.task_ms,
    );
    if let Some(v) = &maps.volume {
        println!(
            "  C-space volume {n}×{n}×{n} by {} ({}) in {:.2} ms, {:.1}% free",
            v.backend(),
            v.method().name(),
            maps.volume_ms,
            100.0 * v.free_fraction(),
            n = v.resolution()
        );
    }
    for p in written {
        println!("  wrote {}", p.display());
    }
    Ok(())
}

/// Writes the map outputs: `cspace.png`, `taskspace.png`, `taskspace-sweep.png`, `cspace.pgm`,
/// `cspace.npy` (the 3-D volume when there is one, else the 2-D map of `cspace.pgm`),
/// `taskspace.pgm`, `map.json` (and SVGs when asked), the current configuration `home` marked.
pub fn write_map_outputs(
    loaded: &LoadedScene,
    maps: &Maps,
    slice: Option<&SliceChoice>,
    home: &[f64],
    out: &OutDir,
    svg: bool,
) -> CliResult<Vec<PathBuf>> {
    let scene = &loaded.scene;
    let world = scene.world();
    let task_resolution = maps.task.width();
    let cells = maps.cspace.len() as f64;
    let npy_map = maps.volume.as_ref().unwrap_or(&maps.cspace);

    let cspace_fig = CspaceFigure::new(&maps.cspace)
        .or_bad_input()?
        .with_configuration(home)
        .or_bad_input()?;
    let task_fig = TaskspaceFigure::new(&maps.task, &world)
        .or_bad_input()?
        .with_configuration(home)
        .or_bad_input()?;
    let sweep = sweep_task_map(
        &maps.cspace,
        &scene.arm,
        scene.workspace.min,
        scene.workspace.max,
        task_resolution,
    )
    .or_bad_input()?;
    let sweep_fig = TaskspaceFigure::new(&sweep, &world)
        .or_bad_input()?
        .with_title("End-effector positions of free sweep configurations (the study's picture)");
    let (w, h) = FIGURE;
    let mut written = vec![
        out.write(
            "cspace.png",
            &render_png(&cspace_fig, w, h).map_err(anyhow::Error::from)?,
        )?,
        out.write(
            "taskspace.png",
            &render_png(&task_fig, w, h).map_err(anyhow::Error::from)?,
        )?,
        out.write(
            "taskspace-sweep.png",
            &render_png(&sweep_fig, w, h).map_err(anyhow::Error::from)?,
        )?,
        out.write(
            "cspace.pgm",
            &cspace_pgm(&maps.cspace).map_err(anyhow::Error::from)?,
        )?,
        out.write("cspace.npy", &cspace_npy(npy_map))?,
        out.write("taskspace.pgm", &taskspace_pgm(&maps.task))?,
    ];
    if svg {
        written.push(
            out.write(
                "cspace.svg",
                render_svg(&cspace_fig, w, h)
                    .map_err(anyhow::Error::from)?
                    .as_bytes(),
            )?,
        );
        written.push(
            out.write(
                "taskspace.svg",
                render_svg(&task_fig, w, h)
                    .map_err(anyhow::Error::from)?
                    .as_bytes(),
            )?,
        );
    }
    let summary = json!({
        "scene": scene.name,
        "resolution": maps.cspace.resolution(),
        "task_resolution": task_resolution,
        "free_fraction": maps.cspace.free_fraction(),
        "backend": maps.cspace.backend(),
        "method": maps.cspace.method().name(),
        "slice": slice.map(|s| json!({"joints": s.joints, "at": s.at})),
        "taskspace_sampled": maps.task.sampled(),
        "cspace_ms": maps.cspace_ms,
        "taskspace_ms": maps.task_ms,
        "cells_per_second": cells / (maps.cspace_ms / 1e3).max(1e-9),
        "npy": {
            "shape": vec![npy_map.resolution(); npy_map.dims()],
            "volume": maps.volume.is_some(),
        },
        "volume": maps.volume.as_ref().map(|v| json!({
            "resolution": v.resolution(),
            "free_fraction": v.free_fraction(),
            "method": v.method().name(),
            "ms": maps.volume_ms,
        })),
    });
    let text = serde_json::to_string_pretty(&summary).map_err(anyhow::Error::from)?;
    written.push(out.write("map.json", text.as_bytes())?);

    Ok(written)
}
