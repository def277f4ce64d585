//! `cspace plan`: a path from the scene's start to its goal, with its figures.

use super::common::{LoadedScene, fmt_angles, load_scene};
use super::error::{CliError, CliResult, OrBadInput, bad_input};
use super::maps::{SliceChoice, slice_for};
use super::output::{OutDir, check_target, same_path};
use super::request::{plan_error, request_error};
use clap::Args;
use cspace_collision::{CollisionChecker, Exact};
use cspace_map::{CspaceMap, MapRequest, build_map};
use cspace_plot::{
    CspacePathFigure, GifOptions, WorkspacePathFigure, WorkspaceRect, path_gif, render_png,
    timed_path_gif,
};
use cspace_prm::{
    Algorithm, EdgeMode, Goal, Path, PathReport, PlanError, PlanRequest, PrmParams, Roadmap,
    Smoothing, Stats, Termination, Trajectory, build_roadmap, query, smooth,
};
use std::path::PathBuf;

/// `--planner`: a planner name, read by the planning library's own parser.
fn parse_planner(name: &str) -> Result<Algorithm, String> {
    name.parse()
}

/// How roadmap edges are validated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum EdgeChoice {
    /// Configurations along the edge at a fixed step (--resolution).
    Discrete,
    /// Conservative advancement: the whole continuous motion is collision-free.
    Certified,
}

/// Planning options shared by `plan` and `demo`.
#[derive(Args, Debug, Clone)]
pub struct PlanOptions {
    /// The planner: prm, prm-star, lazy-prm, rrt-connect (OMPL's defaults: two trees from
    /// start and goal until they meet) or grid (A* on the C-space grid of a 2-joint arm,
    /// resolution-complete, the reference) [default: prm; with --roadmap, the roadmap's].
    #[arg(long, value_parser = parse_planner)]
    pub planner: Option<Algorithm>,
    /// Collision-free roadmap nodes (OMPL's milestones), not draws.
    #[arg(long, default_value_t = PrmParams::default().samples)]
    pub samples: usize,
    /// Neighbours per node (and for connecting start and goal) [default: 10; with --roadmap,
    /// the roadmap's].
    #[arg(long)]
    pub k: Option<usize>,
    /// Seed of the sampler and the smoother: the same seed gives the same path.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Edge validation [default: certified]. With --roadmap, the path is validated in this
    /// mode whatever the roadmap was built with.
    #[arg(long, value_enum)]
    pub edges: Option<EdgeChoice>,
    /// Step of discrete edge checks, as joint-space (L2) distance in radians.
    #[arg(long, default_value_t = EdgeMode::DEFAULT_RESOLUTION)]
    pub resolution: f64,
    /// The most configurations sampling may draw (default: max(100 × samples, 10 000)).
    #[arg(long)]
    pub max_draws: Option<usize>,
    /// Random shortcut attempts when smoothing (0: only the greedy pass).
    #[arg(long, default_value_t = Smoothing::default().iterations)]
    pub smoothing: usize,
    /// C-space samples per joint of the grid planner and of the path figure.
    #[arg(long, default_value_t = PlanRequest::DEFAULT_GRID_RESOLUTION)]
    pub grid_resolution: usize,
    /// Threads for planning (roadmap construction runs on all of them); default: one per
    /// core. The result is the same on any number of threads.
    #[arg(long)]
    pub threads: Option<usize>,
    /// RRT-Connect's longest extension in radians (default: OMPL's, 0.2 × the joint space's
    /// maximum extent, π√d on the d-torus).
    #[arg(long)]
    pub range: Option<f64>,
}

impl PlanOptions {
    /// The planner asked for (the library's default, PRM, when none is), with the options'
    /// parameters.
    pub fn planner(&self) -> Algorithm {
        self.with_parameters(self.planner.clone().unwrap_or_default())
    }

    /// The planner called `name` (one of [`Algorithm::NAMES`], read by the library's parser)
    /// with the options' parameters.
    fn algorithm(&self, name: &str) -> Algorithm {
        self.with_parameters(name.parse().unwrap_or_default())
    }

    /// `planner` with the parameters of these options that it takes (the command line has one
    /// `--samples`, `--k`, `--range` and `--grid-resolution` for every planner).
    fn with_parameters(&self, planner: Algorithm) -> Algorithm {
        planner.with_parameters(
            Some(self.samples),
            self.k,
            self.range,
            Some(self.grid_resolution),
        )
    }

    /// The planning request these options make for `planner` (no time limit: see
    /// [`plan_bounded`]).
    pub fn request(&self, planner: Algorithm) -> PlanRequest {
        PlanRequest {
            planner,
            seed: self.seed,
            edges: edge_mode(self),
            smoothing: Some(self.smoothing),
            max_draws: self.max_draws,
            ..PlanRequest::default()
        }
    }

    /// The edge validation asked for, or certified.
    pub fn edges(&self) -> EdgeChoice {
        self.edges.unwrap_or(EdgeChoice::Certified)
    }
}

/// The most threads `--threads` may ask for.
pub const MAX_THREADS: usize = 1024;

/// Arguments of `cspace plan`.
#[derive(Args, Debug)]
pub struct PlanArgs {
    /// Scene file with a [query] (TOML, or JSON by extension); the embedded seed scene when
    /// omitted.
    pub scene: Option<PathBuf>,
    /// Planning options.
    #[command(flatten)]
    pub options: PlanOptions,
    /// Answer the query on this saved roadmap instead of building one.
    #[arg(long)]
    pub roadmap: Option<PathBuf>,
    /// Save the roadmap to this file for later queries.
    #[arg(long)]
    pub save_roadmap: Option<PathBuf>,
    /// Give up (exit 1, nothing written) when planning has not finished after this many seconds
    /// (above 0, at most 1e7). It bounds planning: roadmap construction, the query and
    /// smoothing (the grid planner between the rows of its map and during its A*), not loading
    /// the scene nor drawing and writing the figures afterwards.
    #[arg(long)]
    pub time_limit: Option<f64>,
    /// Trajectory options (`--trajectory` writes the timed motion).
    #[command(flatten)]
    pub trajectory: super::trajectory::TrajectoryOptions,
    /// Frames of the animation `path.gif` (2 to 240).
    #[arg(long, default_value_t = 100)]
    pub frames: usize,
    /// Output folder (created if missing).
    #[arg(long)]
    pub out: PathBuf,
}

/// What a planning run produced.
pub struct Planned {
    /// The planner's name.
    pub planner: &'static str,
    /// The path.
    pub path: Path,
    /// The roadmap, for roadmap planners.
    pub roadmap: Option<Roadmap>,
    /// The run's statistics.
    pub stats: Stats,
}

/// The query of the scene: start and goal.
pub fn scene_query(loaded: &LoadedScene) -> CliResult<(Vec<f64>, Goal)> {
    let Some(query) = &loaded.scene.query else {
        return Err(bad_input(format!(
            "{}: no [query]: add `[query]` with `start = [...]` and `goal = [...]` (or `goal_point = [x, y]`)",
            loaded.label()
        )));
    };
    Ok((query.start.clone(), query.goal.clone()))
}

/// The files `cspace plan` writes.
pub const PATH_OUTPUTS: [&str; 4] = [
    "path.json",
    "cspace-path.png",
    "workspace-path.png",
    "path.gif",
];

/// Largest roadmap file `--roadmap` reads (256 MiB: a million-node roadmap of a 2-joint arm
/// with k = 10 takes about 150 MB). Loading takes at most about 15 times the file in memory.
pub const MAX_ROADMAP_BYTES: u64 = 256 << 20;

/// Checks everything about a planning run that can be checked before any work or output: the
/// parameters, the query (start and goal collision-free, named by their field paths), and that
/// the path figures can be drawn for this arm.
pub fn precheck(loaded: &LoadedScene, options: &PlanOptions) -> CliResult<()> {
    let label = loaded.label();
    if let Some(t) = options.threads
        && !(1..=MAX_THREADS).contains(&t)
    {
        return Err(bad_input(format!(
            "--threads {t}: allowed 1 to {MAX_THREADS} (leave it out to use one per core)"
        )));
    }
    // Every option is checked whichever planner and edge mode will use it: a bad value is an
    // error even where it would be ignored (`--range -3` with PRM, `--resolution -3` with
    // certified edges, `--grid-resolution 1` with RRT-Connect): the request of every planner
    // is validated, with discrete edges, then the one asked for.
    let discrete = EdgeMode::Discrete {
        resolution: options.resolution,
    };
    for name in Algorithm::NAMES {
        let mut request = options.request(options.algorithm(name));
        request.edges = discrete;
        request.validate().map_err(request_error)?;
    }
    options
        .request(options.planner())
        .validate()
        .map_err(request_error)?;
    let (start, goal) = scene_query(loaded)?;
    let exact = Exact::new(loaded.scene.world());
    let mut ends = vec![(cspace_prm::End::Start, start.clone())];
    if let Goal::Config(g) = &goal {
        ends.push((cspace_prm::End::Goal, g.clone()));
    }
    for (end, q) in ends {
        let report = exact.report(&q);
        if report.collides() {
            return Err(plan_error(
                PlanError::InCollision {
                    end,
                    config: q,
                    contacts: report.contacts,
                },
                &format!("{label}: query.{end}"),
            ));
        }
    }
    // The figures need a 2-D C-space (a slice for longer arms).
    slice_for(loaded, None, None, &start)?;
    Ok(())
}

/// The edge mode the options ask for.
pub fn edge_mode(options: &PlanOptions) -> EdgeMode {
    match options.edges() {
        EdgeChoice::Certified => EdgeMode::Certified,
        EdgeChoice::Discrete => EdgeMode::Discrete {
            resolution: options.resolution,
        },
    }
}

/// The error of a planner that searched for a goal region: for longer arms it comes from a
/// seeded numerical IK search, so another seed may find one and finding none is a failure,
/// not bad input.
fn query_error(loaded: &LoadedScene, e: PlanError) -> CliError {
    let label = loaded.label();
    match e {
        PlanError::GoalUnreachable { .. } if loaded.scene.arm.dof() != 2 => CliError::Failed(
            anyhow::anyhow!("{label}: query.goal_point: {e} (try another --seed)"),
        ),
        e => plan_error(e, &label),
    }
}

/// How an edge mode reads in a message: `certified` or `discrete (step 0.01 rad)`.
fn describe_edges(edges: EdgeMode) -> String {
    match edges {
        EdgeMode::Certified => "certified".to_string(),
        EdgeMode::Discrete { resolution } => format!("discrete (step {resolution} rad)"),
    }
}

/// Squares a loaded roadmap with the flags: a `--planner` or `--k` other than the roadmap's is
/// refused (the roadmap's own are used when they are left out), and the path is validated in
/// the edge mode asked for now (`--edges`, certified by default), whatever the file says; when
/// that differs from the mode the roadmap was built in, a note says so.
fn reconcile_loaded(
    roadmap: &mut Roadmap,
    options: &PlanOptions,
    file: &std::path::Path,
) -> CliResult<()> {
    let built = roadmap.params().clone();
    let name = file.display();
    if let Some(choice) = &options.planner
        && choice.roadmap_planner() != Some(built.planner)
    {
        let asked = choice.name();
        return Err(bad_input(format!(
            "--planner {asked}: the roadmap {name} was built by {}: leave --planner out to \
             query it, or build a new roadmap",
            built.planner
        )));
    }
    if let Some(k) = options.k
        && k != built.k
    {
        return Err(bad_input(format!(
            "--k {k}: the roadmap {name} was built with k = {}: leave --k out to query it, or \
             build a new roadmap",
            built.k
        )));
    }
    let asked = edge_mode(options);
    if asked != built.edges {
        eprintln!(
            "note: --roadmap {name} was built with {} edges; its path is validated with {} \
             edges, as asked (--edges)",
            describe_edges(built.edges),
            describe_edges(asked)
        );
    }
    roadmap
        .set_query_edges(asked)
        .map_err(|e| plan_error(e, "--resolution"))
}

/// Plans the scene's query with the chosen planner, on a loaded roadmap when one is given.
/// Call [`precheck`] first: it checks the parameters and the query.
pub fn plan_scene(
    loaded: &LoadedScene,
    options: &PlanOptions,
    roadmap_file: Option<&std::path::Path>,
    termination: &Termination,
) -> CliResult<Planned> {
    let label = loaded.label();
    let (start, goal) = scene_query(loaded)?;
    let goal = goal.with_seed(options.seed);
    let exact = Exact::new(loaded.scene.world().within_reach());
    let checker: &dyn CollisionChecker = &exact;
    let request = options
        .request(options.planner())
        .with_termination(termination.clone())
        .with_progress(crate::cli::progress::terminal());
    request.validate().map_err(request_error)?;
    if request.planner.roadmap_planner().is_none() {
        if roadmap_file.is_some() {
            return Err(bad_input(format!(
                "--roadmap goes with a roadmap planner, not --planner {}",
                request.planner
            )));
        }
        let plan = cspace_prm::plan(checker, &start, &goal, &request)
            .map_err(|e| query_error(loaded, e))?;
        return Ok(Planned {
            planner: request.planner.name(),
            path: plan.path,
            roadmap: None,
            stats: plan.stats,
        });
    }
    let mut roadmap = match roadmap_file {
        Some(file) => {
            // A regular file only, its size from the metadata first: a large (or sparse) file
            // is refused unread, a FIFO or a device never opened for reading.
            let bytes = cspace_scene::read_input_file(file, MAX_ROADMAP_BYTES).map_err(|e| {
                bad_input(format!(
                    "--roadmap {}: the roadmap file {e}",
                    file.display()
                ))
            })?;
            let mut roadmap = Roadmap::load(bytes.as_slice(), &loaded.scene.fingerprint())
                .map_err(|e| plan_error(e, &format!("--roadmap {}", file.display())))?;
            reconcile_loaded(&mut roadmap, options, file)?;
            roadmap
        }
        None => {
            // Refused before a node is drawn: a roadmap that cannot fit would abort halfway.
            let params = request.roadmap_params().map_err(request_error)?;
            let k = params.roadmap_k(params.samples, loaded.scene.arm.dof());
            super::memory::check_room(
                super::memory::room().as_ref(),
                &format!("--samples {}: the roadmap", params.samples),
                super::memory::roadmap_bytes(params.samples, k, loaded.scene.arm.dof()),
                "lower --samples (or --k)",
            )?;
            let mut r = build_roadmap(checker, &request).map_err(|e| plan_error(e, &label))?;
            r.set_fingerprint(loaded.scene.fingerprint());
            r
        }
    };
    let answer = query(&mut roadmap, checker, &start, &goal, termination)
        .map_err(|e| query_error(loaded, e))?;
    // Smoothed in the edge mode asked for: the roadmap's query mode.
    let (path, stats) = smooth(checker, answer, &request).map_err(|e| plan_error(e, &label))?;
    Ok(Planned {
        planner: roadmap.params().planner.name(),
        path,
        roadmap: Some(roadmap),
        stats,
    })
}

/// [`plan_scene`] with progress on a terminal while it runs (the bar of a roadmap's construction
/// or of the grid planner's map, a spinner for the planners that report none: RRT-Connect and
/// queries on a loaded roadmap), and a time limit: a deadline in
/// the planner's [`Termination`], checked inside roadmap construction, the query and smoothing,
/// so the planner itself stops (exit 1, nothing written). The grid planner checks it between
/// the rows of its map and during its A*.
pub fn plan_bounded(
    loaded: &LoadedScene,
    options: &PlanOptions,
    roadmap_file: Option<&std::path::Path>,
    time_limit: Option<f64>,
) -> CliResult<Planned> {
    // The limit checked as the request checks it, then one deadline for every phase.
    let limit = time_limit.map(super::request::time_limit).transpose()?;
    let mut termination = Termination::never();
    if let Some(l) = limit {
        termination = termination.with_timeout(l);
    }
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = options.threads {
        pool = pool.num_threads(t);
    }
    let pool = pool
        .build()
        .map_err(|e| CliError::Failed(anyhow::anyhow!("cannot start the planning threads: {e}")))?;
    let reports = match options.planner() {
        Algorithm::RrtConnect { .. } => false,
        Algorithm::Grid { .. } => true,
        _ => roadmap_file.is_none(),
    };
    let spinner = (!reports).then(|| {
        let s =
            indicatif::ProgressBar::with_draw_target(None, indicatif::ProgressDrawTarget::stderr());
        s.set_message(format!("planning ({})", loaded.label()));
        s.enable_steady_tick(std::time::Duration::from_millis(100));
        s
    });
    let result = pool.install(|| plan_scene(loaded, options, roadmap_file, &termination));
    if let Some(s) = spinner {
        s.finish_and_clear();
    }
    match (result, limit) {
        (Err(_), Some(l)) if termination.check().is_err() => {
            Err(CliError::Failed(anyhow::anyhow!(
                "{}: planning did not finish within the time limit of {:?} s: \
                 raise --time-limit, or lower --samples",
                loaded.label(),
                l.as_secs_f64()
            )))
        }
        (result, _) => result,
    }
}

/// The 2-D map a path is drawn on: the full map of a 2-joint arm, or the slice through joints
/// 0 and 1 at the path's start.
pub fn path_map(loaded: &LoadedScene, resolution: usize, start: &[f64]) -> CliResult<CspaceMap> {
    let slice: Option<SliceChoice> = slice_for(loaded, None, None, start)?;
    let mut request = MapRequest::new(resolution).progress(crate::cli::progress::terminal());
    if let Some(s) = slice {
        request = request.slice(s.joints[0], s.joints[1], s.at);
    }
    build_map(&Exact::new(loaded.scene.world().within_reach()), &request).or_bad_input()
}

/// Writes `path.json`, `cspace-path.png`, `workspace-path.png` and `path.gif` (in real time
/// along `trajectory` when there is one).
pub fn write_path_outputs(
    loaded: &LoadedScene,
    planned: &Planned,
    out: &OutDir,
    grid_resolution: usize,
    frames: usize,
    trajectory: Option<&Trajectory>,
) -> CliResult<Vec<PathBuf>> {
    let scene = &loaded.scene;
    let report = PathReport::new(
        planned.planner,
        scene.arm.convention(),
        &planned.path,
        planned.stats,
    );
    let json = serde_json::to_string_pretty(&report).map_err(anyhow::Error::from)?;
    let mut written = vec![out.write("path.json", json.as_bytes())?];
    let world = scene.world();
    let rect = WorkspaceRect::new(scene.workspace.min, scene.workspace.max).or_bad_input()?;
    let start = planned.path.configs.first().cloned().unwrap_or_default();
    // The grid planner's path over the map at its own resolution; the others' over one of at
    // most 1024².
    let shown = if planned.planner == "grid" {
        grid_resolution
    } else {
        grid_resolution.min(1024)
    };
    let map = path_map(loaded, shown, &start)?;
    let mut cfig = CspacePathFigure::new(&map, &planned.path).map_err(anyhow::Error::from)?;
    if let Some(r) = &planned.roadmap {
        cfig = cfig.with_roadmap(r).map_err(anyhow::Error::from)?;
    }
    written.push(out.write(
        "cspace-path.png",
        &render_png(&cfig, 820, 760).map_err(anyhow::Error::from)?,
    )?);
    let wfig =
        WorkspacePathFigure::new(&world, rect, &planned.path).map_err(anyhow::Error::from)?;
    written.push(out.write(
        "workspace-path.png",
        &render_png(&wfig, 800, 800).map_err(anyhow::Error::from)?,
    )?);
    let options = GifOptions {
        frames,
        ..GifOptions::default()
    };
    let gif = match trajectory {
        Some(tr) => {
            let (configs, delays) = super::trajectory::gif_frames(tr, frames);
            timed_path_gif(
                &world,
                rect,
                &map,
                &planned.path,
                &configs,
                &delays,
                &options,
            )
            .or_bad_input()?
        }
        None => path_gif(&world, rect, &map, &planned.path, &options).or_bad_input()?,
    };
    written.push(out.write("path.gif", &gif)?);
    Ok(written)
}

/// Runs `cspace plan`.
pub fn run(args: PlanArgs) -> CliResult {
    let loaded = load_scene(args.scene.as_deref())?;
    if !(2..=cspace_plot::MAX_FRAMES).contains(&args.frames) {
        return Err(bad_input(format!(
            "--frames {}: allowed 2 to {}",
            args.frames,
            cspace_plot::MAX_FRAMES
        )));
    }
    precheck(&loaded, &args.options)?;
    let trajectory_params = super::trajectory::params(&loaded, &args.trajectory)?;
    let mut outputs = PATH_OUTPUTS.to_vec();
    if args.trajectory.trajectory {
        outputs.extend(super::trajectory::TRAJECTORY_OUTPUTS);
    }
    if args.save_roadmap.is_some() && args.options.planner().roadmap_planner().is_none() {
        return Err(bad_input(
            "--save-roadmap needs a roadmap planner (prm, prm-star, lazy-prm)",
        ));
    }
    // Refuse to save a roadmap over an input or over an output before doing any work.
    if let Some(save) = &args.save_roadmap {
        check_target("--save-roadmap", save)?;
        let inputs = [loaded.path.as_deref(), args.roadmap.as_deref()];
        if inputs.iter().flatten().any(|p| same_path(p, save)) {
            return Err(bad_input(format!(
                "--save-roadmap {}: refusing to overwrite an input of this command",
                save.display()
            )));
        }
        if outputs
            .iter()
            .any(|name| same_path(&args.out.join(name), save))
        {
            return Err(bad_input(format!(
                "--save-roadmap {}: that is where an output of this command goes: choose another file",
                save.display()
            )));
        }
    }
    let mut inputs = loaded.files();
    inputs.push(args.roadmap.as_deref());
    let out = OutDir::new(&args.out, &inputs, &outputs)?;
    let planned = plan_bounded(
        &loaded,
        &args.options,
        args.roadmap.as_deref(),
        args.time_limit,
    )?;
    if let (Some(save), Some(roadmap)) = (&args.save_roadmap, &planned.roadmap) {
        let mut bytes = Vec::new();
        roadmap
            .save(&mut bytes)
            .map_err(|e| plan_error(e, "saving the roadmap"))?;
        out.stage_file("--save-roadmap", save.clone(), bytes)?;
    }
    let trajectory = args
        .trajectory
        .trajectory
        .then(|| {
            super::trajectory::compute(
                &loaded,
                &planned.path,
                path_edges(&planned, &args.options),
                &trajectory_params,
            )
        })
        .transpose()?;
    let mut written = write_path_outputs(
        &loaded,
        &planned,
        &out,
        args.options.grid_resolution,
        args.frames,
        trajectory.as_ref(),
    )?;
    if let Some(tr) = &trajectory {
        written.extend(super::trajectory::write_outputs(
            tr,
            args.trajectory.dt,
            &out,
        )?);
    }
    out.flush()?;
    let s = &planned.stats;
    println!(
        "scene `{}` ({}): {} path of {} waypoints from {} to {}, length {:.4} rad (before smoothing {:.4})",
        loaded.scene.name,
        loaded.label(),
        planned.planner,
        planned.path.configs.len(),
        fmt_angles(planned.path.configs.first().map_or(&[][..], |v| v)),
        fmt_angles(planned.path.configs.last().map_or(&[][..], |v| v)),
        planned.path.length,
        planned.path.length_before_smoothing,
    );
    println!(
        "  {} nodes, {} edges, {} components, {} collision checks; build {:.1} ms, query {:.1} ms, smooth {:.1} ms",
        s.nodes, s.edges, s.components, s.collision_checks, s.build_ms, s.query_ms, s.smooth_ms
    );
    if let Some(tr) = &trajectory {
        println!(
            "  trajectory: {:.3} s, {} corners blended, {} stops, {}",
            tr.duration(),
            tr.blends(),
            tr.stops(),
            if tr.certified() {
                "certified collision-free"
            } else {
                "not certified (discrete checks)"
            }
        );
    }
    if let Some(save) = args
        .save_roadmap
        .as_ref()
        .filter(|_| planned.roadmap.is_some())
    {
        println!("  saved the roadmap to {}", save.display());
    }
    for p in written {
        println!("  wrote {}", p.display());
    }
    Ok(())
}

/// The edge mode the planned path was validated in: the roadmap's query mode (the one asked
/// for), the options' for RRT-Connect, and for the grid planner (whose path is cell centres
/// joined by straight lines, not validated edges) the discrete default, checked but not
/// certified.
pub fn path_edges(planned: &Planned, options: &PlanOptions) -> EdgeMode {
    match (&planned.roadmap, options.planner()) {
        (Some(r), _) => r.query_edges(),
        (None, cspace_prm::Algorithm::Grid { .. }) => EdgeMode::discrete(),
        (None, _) => edge_mode(options),
    }
}
