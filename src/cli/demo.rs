//! `cspace demo`: the main job on one scene: both maps, a certified PRM plan, the grid planner
//! as the reference, every figure, and a summary table.

use super::common::{fmt_angles, load_scene};
use super::error::CliResult;
use super::map::{MAP_OUTPUTS, write_map_outputs};
use super::maps::{DEFAULT_VOLUME_RESOLUTION, build_maps, slice_for};
use super::output::OutDir;
use super::plan::{
    EdgeChoice, PATH_OUTPUTS, PlanOptions, plan_bounded, precheck, scene_query, write_path_outputs,
};
use super::show::{SHOW_OUTPUTS, write_show_outputs};
use clap::Args;
use cspace_collision::{Backend, CircleTree};
use cspace_map::DEFAULT_MEMORY_BUDGET;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `cspace demo`.
#[derive(Args, Debug)]
pub struct DemoArgs {
    /// Scene file with a [query]; the embedded seed scene (the original study's) when omitted.
    pub scene: Option<PathBuf>,
    /// Output folder (created if missing).
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Collision-free roadmap nodes of the PRM.
    #[arg(long, default_value_t = 1000)]
    pub samples: usize,
    /// Seed of the PRM.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// C-space samples per joint (maps and grid planner).
    #[arg(long, default_value_t = 512)]
    pub resolution: usize,
}

/// Runs `cspace demo`.
pub fn run(args: DemoArgs) -> CliResult {
    let total = Instant::now();
    let loaded = load_scene(args.scene.as_deref())?;
    let scene = &loaded.scene;
    let (start, _) = scene_query(&loaded)?;
    if !(2..=cspace_prm::PlanRequest::MAX_GRID_RESOLUTION).contains(&args.resolution) {
        return Err(super::error::bad_input(format!(
            "--resolution {}: allowed 2 to {} samples per joint",
            args.resolution,
            cspace_prm::PlanRequest::MAX_GRID_RESOLUTION
        )));
    }
    let options = PlanOptions {
        planner: Some(cspace_prm::Algorithm::Prm {
            samples: args.samples,
            k: 10,
        }),
        samples: args.samples,
        k: Some(10),
        seed: args.seed,
        edges: Some(EdgeChoice::Certified),
        resolution: cspace_prm::EdgeMode::DEFAULT_RESOLUTION,
        max_draws: None,
        smoothing: 200,
        grid_resolution: args.resolution,
        threads: None,
        range: None,
    };
    precheck(&loaded, &options)?;
    let trajectory_options = super::trajectory::TrajectoryOptions::default();
    let trajectory_params = super::trajectory::params(&loaded, &trajectory_options)?;
    let outputs: Vec<&str> = MAP_OUTPUTS
        .iter()
        .chain(&SHOW_OUTPUTS)
        .chain(&PATH_OUTPUTS)
        .chain(&super::trajectory::TRAJECTORY_OUTPUTS)
        .copied()
        .collect();
    let out = OutDir::new(&args.out, &loaded.files(), &outputs)?;
    let world = scene.world();
    let mut rows: Vec<(String, String, f64)> = Vec::new();

    // Maps.
    let slice = slice_for(&loaded, None, None, &start)?;
    let exact = Backend::Exact.build(world.clone());
    let maps = build_maps(
        scene,
        exact.as_ref(),
        args.resolution,
        512,
        slice.as_ref(),
        DEFAULT_MEMORY_BUDGET,
        Some(DEFAULT_VOLUME_RESOLUTION),
    )?;
    rows.push((
        "C-space map".into(),
        format!(
            "{n}×{n}, {} ({}), {:.1}% free",
            maps.cspace.backend(),
            maps.cspace.method().name(),
            100.0 * maps.cspace.free_fraction(),
            n = args.resolution
        ),
        maps.cspace_ms,
    ));
    rows.push((
        "task-space map".into(),
        format!(
            "512×512, {}",
            if maps.task.sampled() {
                "sampled"
            } else {
                "exact from IK"
            }
        ),
        maps.task_ms,
    ));
    if let Some(v) = &maps.volume {
        rows.push((
            "C-space volume".into(),
            format!(
                "{n}×{n}×{n}, {} ({}), {:.1}% free",
                v.backend(),
                v.method().name(),
                100.0 * v.free_fraction(),
                n = v.resolution()
            ),
            maps.volume_ms,
        ));
    }
    let t = Instant::now();
    let mut written = write_map_outputs(&loaded, &maps, slice.as_ref(), &start, &out, false)?;
    let (w, _) = write_show_outputs(
        &loaded,
        &start,
        Some(CircleTree::DEFAULT_DEPTH),
        &maps,
        exact.as_ref(),
        &out,
    )?;
    written.extend(w);
    rows.push((
        "map figures".into(),
        "PNG, PGM, JSON rendered in memory".into(),
        t.elapsed().as_secs_f64() * 1e3,
    ));

    // The PRM plan, certified edges.
    let planned = plan_bounded(&loaded, &options, None, None)?;
    let s = planned.stats;
    rows.push((
        "PRM roadmap".into(),
        format!(
            "{} nodes, {} edges, {} components, certified edges",
            s.nodes, s.edges, s.components
        ),
        s.build_ms,
    ));
    rows.push((
        "PRM query (A*)".into(),
        format!(
            "{} waypoints, {:.4} rad",
            planned.path.configs.len(),
            planned.path.length_before_smoothing
        ),
        s.query_ms,
    ));
    rows.push((
        "smoothing".into(),
        format!("{:.4} rad after shortcuts", planned.path.length),
        s.smooth_ms,
    ));

    // The grid planner as the reference (2-joint arms, goal configurations); its failure is a
    // line of the table, not the end of the demo.
    let has_goal_config = matches!(
        scene.query.as_ref().map(|q| &q.goal),
        Some(cspace_scene::Goal::Config(_))
    );
    let grid = if scene.arm.dof() == 2 && has_goal_config {
        let grid_options = PlanOptions {
            planner: Some(cspace_prm::Algorithm::Grid {
                resolution: args.resolution,
            }),
            ..options.clone()
        };
        match plan_bounded(&loaded, &grid_options, None, None) {
            Ok(g) => {
                rows.push((
                    "grid A*".into(),
                    format!(
                        "{n}×{n} grid, {:.4} rad",
                        g.path.length,
                        n = args.resolution
                    ),
                    g.stats.build_ms + g.stats.query_ms,
                ));
                Some(g.path.length)
            }
            Err(e) => {
                rows.push(("grid A*".into(), format!("no reference: {e}"), 0.0));
                None
            }
        }
    } else {
        None
    };

    // The time-optimal motion along the path, still certified.
    let t = Instant::now();
    let trajectory = super::trajectory::compute(
        &loaded,
        &planned.path,
        super::plan::path_edges(&planned, &options),
        &trajectory_params,
    )?;
    rows.push((
        "trajectory".into(),
        format!(
            "{:.3} s, {} blends, {} stops, {}",
            trajectory.duration(),
            trajectory.blends(),
            trajectory.stops(),
            if trajectory.certified() {
                "certified"
            } else {
                "not certified"
            }
        ),
        t.elapsed().as_secs_f64() * 1e3,
    ));

    let t = Instant::now();
    written.extend(write_path_outputs(
        &loaded,
        &planned,
        &out,
        args.resolution,
        100,
        Some(&trajectory),
    )?);
    written.extend(super::trajectory::write_outputs(
        &trajectory,
        trajectory_options.dt,
        &out,
    )?);
    out.flush()?;
    rows.push((
        "path figures".into(),
        "C-space, workspace, GIF; then every file written".into(),
        t.elapsed().as_secs_f64() * 1e3,
    ));

    println!(
        "cspace demo: scene `{}` ({}), {} joints, {} obstacles, from {} to the goal",
        scene.name,
        loaded.label(),
        scene.arm.dof(),
        scene.obstacles.len(),
        fmt_angles(&start)
    );
    println!();
    println!("  {:<16} {:<52} {:>10}", "stage", "result", "ms");
    println!("  {:-<16} {:-<52} {:->10}", "", "", "");
    for (stage, result, ms) in &rows {
        println!("  {stage:<16} {result:<52} {ms:>10.2}");
    }
    println!();
    match grid {
        Some(g) => println!(
            "  path length: PRM {:.4} rad (smoothed) vs grid A* {:.4} rad: ratio {:.3}",
            planned.path.length,
            g,
            planned.path.length / g
        ),
        None => println!(
            "  path length: PRM {:.4} rad (smoothed); no grid reference (it needs a 2-joint arm \
             and a goal configuration, and a grid path)",
            planned.path.length,
        ),
    }
    println!(
        "  total {:.2} s; {} files in {}",
        total.elapsed().as_secs_f64(),
        written.len(),
        args.out.display()
    );
    Ok(())
}
