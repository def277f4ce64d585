//! Trajectories for `cspace plan --trajectory` and `cspace demo`: the time-optimal motion along
//! the planned path under the joint limits (`cspace_prm::trajectory`), its CSV, JSON and
//! figure, and the frames of a `path.gif` that plays in real time.

use super::common::LoadedScene;
use super::error::{CliResult, bad_input};
use super::output::OutDir;
use super::request::plan_error;
use clap::Args;
use cspace_collision::Exact;
use cspace_plot::{TrajectoryFigure, render_png};
use cspace_prm::trajectory::trajectory_csv;
use cspace_prm::{
    EdgeMode, MotionValidator, Trajectory, TrajectoryParams, TrajectoryReport, time_parameterize,
};
use std::path::PathBuf;

/// The files a trajectory adds (beside `path.json`).
pub const TRAJECTORY_OUTPUTS: [&str; 3] = ["trajectory.csv", "trajectory.json", "trajectory.png"];

/// The default `--dt`, seconds.
pub const DEFAULT_DT: f64 = 0.01;

/// The shortest GIF frame delay, hundredths of a second: viewers show shorter ones slower.
const MIN_GIF_DELAY: f64 = 2.0;

/// Trajectory options of `cspace plan`.
#[derive(Args, Debug, Clone)]
pub struct TrajectoryOptions {
    /// Also write trajectory.csv, trajectory.json and trajectory.png: the time-optimal motion
    /// along the path under the joint limits, corners blended (and still certified with
    /// certified edges); path.gif then plays in real time.
    #[arg(long)]
    pub trajectory: bool,
    /// Joint speed limits in rad/s: one value for every joint, or one per joint (a,b,...);
    /// default: the scene's `[arm] max_velocity`, else 1.
    #[arg(long)]
    pub max_velocity: Option<String>,
    /// Joint acceleration limits in rad/s²: one value for every joint, or one per joint;
    /// default: the scene's `[arm] max_acceleration`, else 2.
    #[arg(long)]
    pub max_acceleration: Option<String>,
    /// Seconds between the rows of trajectory.csv (the last row is at the end time exactly).
    #[arg(long, default_value_t = DEFAULT_DT)]
    pub dt: f64,
    /// Largest deviation of a corner's blend from the corner, in radians of joint-space
    /// distance (0: stop at every corner).
    #[arg(long, default_value_t = TrajectoryParams::DEFAULT_BLEND)]
    pub blend: f64,
}

impl Default for TrajectoryOptions {
    fn default() -> Self {
        Self {
            trajectory: false,
            max_velocity: None,
            max_acceleration: None,
            dt: DEFAULT_DT,
            blend: TrajectoryParams::DEFAULT_BLEND,
        }
    }
}

/// Parses `--max-velocity` / `--max-acceleration`: one number for every joint, or one per joint.
fn rates(flag: &str, text: &str, dof: usize, unit: &str) -> CliResult<Vec<f64>> {
    let values: Vec<f64> = text
        .split(',')
        .map(|v| {
            v.trim().parse::<f64>().map_err(|_| {
                bad_input(format!(
                    "{flag} {text}: `{}` is not a number: give one limit in {unit} for every \
                     joint, or one per joint (a,b,...)",
                    v.trim()
                ))
            })
        })
        .collect::<CliResult<_>>()?;
    match values.len() {
        1 => Ok(vec![values[0]; dof]),
        n if n == dof => Ok(values),
        n => Err(bad_input(format!(
            "{flag} {text}: {n} values for an arm of {dof} joints: give one limit in {unit} for \
             every joint, or one per joint"
        ))),
    }
}

/// The trajectory parameters of a run: the scene's limits (or the defaults), overridden by the
/// flags, all checked (whether or not `--trajectory` is given: options are never silently
/// ignored). Bad values are bad input naming the flag or the scene field.
pub fn params(loaded: &LoadedScene, options: &TrajectoryOptions) -> CliResult<TrajectoryParams> {
    let dof = loaded.scene.arm.dof();
    let mut params = TrajectoryParams::new(loaded.scene.rate_limits());
    params.blend = options.blend;
    let flag_of = |name: &str| match name {
        "max_velocity" => "--max-velocity",
        "max_acceleration" => "--max-acceleration",
        _ => "--blend",
    };
    if let Some(text) = &options.max_velocity {
        params.limits.max_velocity = rates("--max-velocity", text, dof, "rad/s")?;
    }
    if let Some(text) = &options.max_acceleration {
        params.limits.max_acceleration = rates("--max-acceleration", text, dof, "rad/s²")?;
    }
    if let Err(e) = params.validate(dof) {
        let name = match &e {
            cspace_prm::PlanError::BadParameter { name, .. } => *name,
            cspace_prm::PlanError::WrongDimension { what, .. } => *what,
            _ => "",
        };
        // A limit from the scene file was checked when the file was read: a bad one here
        // comes from a flag.
        return Err(bad_input(format!("{}: {e}", flag_of(name))));
    }
    if !(options.dt.is_finite() && options.dt > 0.0) {
        return Err(bad_input(format!(
            "--dt {}: the step between trajectory rows must be a finite number of seconds > 0",
            options.dt
        )));
    }
    Ok(params)
}

/// The trajectory along a planned path, every blend checked in `edges`, the mode the path was
/// validated in ([`super::plan::path_edges`]).
pub fn compute(
    loaded: &LoadedScene,
    path: &cspace_prm::Path,
    edges: EdgeMode,
    params: &TrajectoryParams,
) -> CliResult<Trajectory> {
    let exact = Exact::new(loaded.scene.world().within_reach());
    let mut v = MotionValidator::new(&exact, edges).map_err(|e| plan_error(e, "trajectory"))?;
    time_parameterize(path, params, Some(&mut v))
        .map_err(|e| plan_error(e, &format!("{}: trajectory", loaded.label())))
}

/// Writes `trajectory.csv`, `trajectory.json` and `trajectory.png`.
pub fn write_outputs(trajectory: &Trajectory, dt: f64, out: &OutDir) -> CliResult<Vec<PathBuf>> {
    let samples = trajectory
        .sample(dt)
        .map_err(|e| bad_input(format!("--dt: {e}")))?;
    let csv = trajectory_csv(trajectory.dof(), &samples);
    let mut written = vec![out.write("trajectory.csv", csv.as_bytes())?];
    let report = TrajectoryReport::of_samples(trajectory, dt, &samples);
    let json = serde_json::to_string_pretty(&report).map_err(anyhow::Error::from)?;
    written.push(out.write("trajectory.json", json.as_bytes())?);
    let png =
        render_png(&TrajectoryFigure::new(trajectory), 1000, 1000).map_err(anyhow::Error::from)?;
    written.push(out.write("trajectory.png", &png)?);
    Ok(written)
}

/// The frames of a real-time `path.gif`: at most `frames` configurations equally spaced in time
/// from start to end, each shown until the next one's time (delays in hundredths of a second,
/// rounded so that they add up to the duration; the last frame holds for a second before the
/// loop). Fewer frames when the motion is short, so no delay falls under 2/100 s (viewers slow
/// those down).
pub fn gif_frames(trajectory: &Trajectory, frames: usize) -> (Vec<Vec<f64>>, Vec<u16>) {
    let centis = 100.0 * trajectory.duration();
    let most = (centis / MIN_GIF_DELAY).floor() as usize + 1;
    let n = frames.min(most).max(2);
    let times: Vec<f64> = (0..n)
        .map(|k| trajectory.duration() * k as f64 / (n - 1) as f64)
        .collect();
    let configs = times.iter().map(|&t| trajectory.at(t).q).collect();
    let mut delays: Vec<u16> = times
        .windows(2)
        .map(|w| {
            let d = (100.0 * w[1]).round() - (100.0 * w[0]).round();
            d.clamp(1.0, u16::MAX as f64) as u16
        })
        .collect();
    delays.push(100);
    (configs, delays)
}
