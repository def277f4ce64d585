//! [`run_study`]: every figure of the original study at the study's own settings, the corrected
//! versions beside them, the measurements of its argument for PRM, a report and its data.

use crate::StudyError;
use crate::cost::cost_growth;
use crate::figures::{
    Columns, CostFigure, LinkCirclesFigure, SamplesFigure, StudyArmFigure, SweepCspaceFigure,
    SweepTaskFigure,
};
use crate::report::{Facts, StudyData, report};
use crate::samples::{free_fraction, sample_verdicts};
use crate::setup::{
    COLLIDING_EXAMPLE, EXACT_RESOLUTION, EXAMPLE, PRM_SAMPLES, RESOLUTIONS, START, StudyOptions,
    StudySetup, pct,
};
use crate::sweep::{StudySweep, study_sweep};
use cspace_collision::{CircleTree, Exact, Obstacle, World};
use cspace_map::{MapRequest, Method, Progress, TaskClass, TaskRequest, build_map, task_map};
use cspace_plot::{CspaceFigure, Figure, TaskspaceFigure, WorkspaceRect, render_png};
use std::f64::consts::PI;
use std::time::Instant;

/// The file names `run_study` writes, in the study's order (`study.md` and `study.json` last).
pub const FIGURES: [&str; 13] = [
    "fig1-circles.png",
    "fig2-start.png",
    "fig3-obstacles.png",
    "fig5-detectors.png",
    "fig6-taskspace-sweep.png",
    "fig6-taskspace-exact.png",
    "fig7-cspace-sweep.png",
    "fig7-cspace-exact.png",
    "fig8-workspace.png",
    "fig9-taskspace.png",
    "fig10-cspace.png",
    "prm-vs-sweep.png",
    "sweep-cost.png",
];

/// The study's outputs: every file's name and bytes (figures, `study.md`, `study.json`) and the
/// data.
#[derive(Clone, Debug)]
pub struct StudyOutput {
    /// `(file name, bytes)`, figures first in the study's order, then `study.md` and
    /// `study.json`.
    pub files: Vec<(String, Vec<u8>)>,
    /// The data `study.json` holds.
    pub data: StudyData,
}

fn png(figure: &impl Figure, w: u32, h: u32) -> Result<Vec<u8>, StudyError> {
    Ok(render_png(figure, w, h)?)
}

/// Runs the study: the figures, the measurements, `study.md` and `study.json`, all in memory
/// (the caller writes them). `progress` hears one line per step.
///
/// # Errors
/// [`StudyError::Setup`] when the world's arm is not a 2-link arm, or the options do not fit;
/// the errors of the maps, sweeps, planners and figures it runs.
pub fn run_study(
    setup: &StudySetup,
    options: &StudyOptions,
    progress: &mut dyn FnMut(&str),
) -> Result<StudyOutput, StudyError> {
    let world = &setup.world;
    let arm = world.arm();
    if arm.dof() != 2 {
        return Err(StudyError::Setup(format!(
            "the study's figures need its 2-link arm, this world's arm has {} links",
            arm.dof()
        )));
    }
    let rect = setup.rect;
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    let mut sweep_ms = std::collections::BTreeMap::new();
    let mut fractions = std::collections::BTreeMap::new();
    let tree = CircleTree::with_default_depth(world.clone());
    let exact = Exact::new(world.clone());
    let empty = World::new(arm.clone(), vec![]);
    let link = arm.links()[0];

    progress("figures 1-5: the circle tree, the start, the obstacles");
    let fig1 = Columns {
        figures: (1..=CircleTree::DEFAULT_DEPTH)
            .map(|d| LinkCirclesFigure::new(link, d))
            .collect::<Result<Vec<_>, _>>()?,
    };
    files.push(("fig1-circles.png".into(), png(&fig1, 1600, 470)?));
    let fig2 = StudyArmFigure::new(
        &empty,
        rect,
        &START,
        "Figure 2: the start, θ = (π/2, π/2), no obstacles",
    )?;
    files.push(("fig2-start.png".into(), png(&fig2, 640, 700)?));
    files.push(("fig3-obstacles.png".into(), fig3(world, rect, &tree)?));
    let fig5 = StudyArmFigure::new(
        world,
        rect,
        &START,
        "Figure 5: the collision circles, depths 1–4, on the arm",
    )?
    .with_tree_levels(&tree, CircleTree::DEFAULT_DEPTH);
    files.push(("fig5-detectors.png".into(), png(&fig5, 720, 760)?));

    progress("figures 6-7: the study's sweeps at resolutions 25 and 100, the exact maps");
    let sweeps: Vec<StudySweep> = RESOLUTIONS
        .iter()
        .map(|&r| study_sweep(&tree, r))
        .collect::<Result<_, _>>()?;
    for s in &sweeps {
        sweep_ms.insert(s.resolution.to_string(), s.millis);
        fractions.insert(format!("sweep_{}", s.resolution), s.free_fraction());
    }
    let empty_sweep = study_sweep(
        &CircleTree::with_default_depth(empty.clone()),
        RESOLUTIONS[0],
    )?;
    let fig6 = Columns {
        figures: sweeps
            .iter()
            .map(|s| {
                SweepTaskFigure::new(
                    world,
                    rect,
                    s,
                    format!(
                        "Figure 6: task space, resolution {} ({} configurations)",
                        s.resolution,
                        s.samples.len()
                    ),
                )
            })
            .collect(),
    };
    files.push(("fig6-taskspace-sweep.png".into(), png(&fig6, 1300, 720)?));
    let request = TaskRequest::new(rect.min, rect.max, EXACT_RESOLUTION).progress(Progress::Hidden);
    let task = task_map(&exact, &request)?;
    let fig6x = TaskspaceFigure::new(&task, world)?
        .with_title("Task space, exact (512²): free, blocked, unreachable");
    files.push(("fig6-taskspace-exact.png".into(), png(&fig6x, 680, 740)?));
    let fig7 = Columns {
        figures: sweeps
            .iter()
            .map(|s| {
                SweepCspaceFigure::new(
                    s,
                    format!(
                        "Figure 7: C-space, resolution {}, a cross per collision",
                        s.resolution
                    ),
                )
            })
            .collect::<Result<Vec<_>, _>>()?,
    };
    files.push(("fig7-cspace-sweep.png".into(), png(&fig7, 1300, 700)?));
    let started = Instant::now();
    let exact_map = build_map(
        &exact,
        &MapRequest::new(EXACT_RESOLUTION).progress(Progress::Hidden),
    )?;
    sweep_ms.insert(
        EXACT_RESOLUTION.to_string(),
        started.elapsed().as_secs_f64() * 1e3,
    );
    fractions.insert("exact_512".into(), exact_map.free_fraction());
    let fig7x =
        CspaceFigure::new(&exact_map)?.with_title("C-space, exact (512²), θ1 across, θ2 up");
    files.push(("fig7-cspace-exact.png".into(), png(&fig7x, 680, 720)?));

    progress("figures 8-10: the example pose (0.5π, 1.55π) in the three spaces");
    let fig8 = Columns {
        figures: vec![
            StudyArmFigure::new(
                world,
                rect,
                &EXAMPLE,
                "Figure 8: θ = (0.5π, 1.55π) in the workspace",
            )?
            .colliding_by(&tree),
            StudyArmFigure::new(
                world,
                rect,
                &COLLIDING_EXAMPLE,
                "A colliding pose: θ = (0.5π, π)",
            )?
            .colliding_by(&tree),
        ],
    };
    let example_colliding = fig8.figures[0].colliding_links().to_vec();
    let other_colliding = fig8.figures[1].colliding_links().to_vec();
    files.push(("fig8-workspace.png".into(), png(&fig8, 1280, 700)?));
    let fig9 = SweepTaskFigure::new(
        world,
        rect,
        &sweeps[0],
        "Figure 9: the end effector in the task space (resolution 25)",
    )
    .with_configuration(&EXAMPLE)?;
    files.push(("fig9-taskspace.png".into(), png(&fig9, 640, 700)?));
    let fig10 = SweepCspaceFigure::new(
        &sweeps[0],
        "Figure 10: the configuration in the C-space (resolution 25)",
    )?
    .with_configuration(&EXAMPLE)?;
    files.push(("fig10-cspace.png".into(), png(&fig10, 640, 700)?));

    progress("section 3: random samples against the sweep");
    let tree_map = build_map(
        &tree,
        &MapRequest::new(EXACT_RESOLUTION)
            .method(Method::PerCell)
            .progress(Progress::Hidden),
    )?;
    fractions.insert("tree_512".into(), tree_map.free_fraction());
    let sample_sets: Vec<Vec<(Vec<f64>, bool)>> = PRM_SAMPLES
        .iter()
        .map(|&n| sample_verdicts(&tree, n, options.seed))
        .collect();
    for (n, s) in PRM_SAMPLES.iter().zip(&sample_sets) {
        fractions.insert(format!("prm_{n}"), free_fraction(s));
    }
    let prm_fig = Columns {
        figures: PRM_SAMPLES
            .iter()
            .zip(&sample_sets)
            .map(|(n, s)| {
                SamplesFigure::new(
                    &tree_map,
                    s,
                    format!(
                        "{n} samples: {} free (sweep {})",
                        pct(free_fraction(s)),
                        pct(tree_map.free_fraction())
                    ),
                )
            })
            .collect::<Result<Vec<_>, _>>()?,
    };
    files.push(("prm-vs-sweep.png".into(), png(&prm_fig, 1800, 680)?));

    progress("section 3: the cost of sweeping n joints against PRM and sampled maps");
    let cost = cost_growth(setup, options, progress)?;
    let cost_fig = CostFigure::new(
        &cost,
        format!(
            "Chains of n equal links among the {} discs of the cluttered scene \
             (scenes/clutter7.toml), exact back end, sweep at {} per joint",
            setup.clutter.len(),
            options.cost_resolution
        ),
    )?;
    files.push(("sweep-cost.png".into(), png(&cost_fig, 1650, 660)?));

    let data = StudyData {
        figures: files.iter().map(|(n, _)| n.clone()).collect(),
        sweep_ms,
        cost_growth: cost,
        free_fraction: fractions,
    };
    let facts = Facts {
        sweeps: &sweeps,
        empty_free: empty_sweep.free_fraction(),
        task_free: task.count(TaskClass::Free),
        task_blocked: task.count(TaskClass::Blocked),
        example_colliding,
        other_colliding,
    };
    let markdown = report(&data, &facts, setup, options);
    let json = serde_json::to_string_pretty(&data)
        .map_err(|e| StudyError::Setup(format!("study.json could not be encoded: {e}")))?;
    files.push(("study.md".into(), markdown.into_bytes()));
    files.push(("study.json".into(), (json + "\n").into_bytes()));
    Ok(StudyOutput { files, data })
}

/// Figure 3, as the study makes it: obstacles added with the mouse, one disc at a time (click
/// the centre, move to set the radius, click), then the three default discs.
fn fig3(world: &World, rect: WorkspaceRect, tree: &CircleTree) -> Result<Vec<u8>, StudyError> {
    let discs = world.obstacles();
    let Some((last, before)) = discs.split_last() else {
        return Err(StudyError::Setup(
            "Figure 3 adds obstacles: the study's world has none".to_string(),
        ));
    };
    let Obstacle::Circle(disc) = last else {
        return Err(StudyError::Setup(
            "Figure 3 draws discs the way the study does: the last obstacle must be a disc"
                .to_string(),
        ));
    };
    let placing = World::new(world.arm().clone(), before.to_vec());
    // Where the pointer is while the radius is set: on the rim, up and to the left.
    let angle = 0.75 * PI;
    let pointer = disc.center + disc.radius * nalgebra::Vector2::new(angle.cos(), angle.sin());
    let figure = Columns {
        figures: vec![
            StudyArmFigure::new(
                &placing,
                rect,
                &START,
                "Figure 3, adding obstacles: 1. click the centre",
            )?
            .placing(disc.center, None),
            StudyArmFigure::new(&placing, rect, &START, "2. move to set the radius, click")?
                .placing(disc.center, Some(pointer)),
            StudyArmFigure::new(world, rect, &START, "3. the study's three default discs")?
                .colliding_by(tree),
        ],
    };
    png(&figure, 1650, 640)
}
