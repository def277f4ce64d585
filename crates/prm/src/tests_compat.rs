//! The crate tests' short forms of the planners: each the public function of the request API
//! (or the crate-internal step it runs) with the parameters the tests vary spelled out, so the
//! tests read as before the request type (`build_roadmap(&checker, &params)`,
//! `query(&mut roadmap, &checker, &start, &goal)`).

use crate::params::RrtParams;
use crate::*;
use nalgebra::Point2;

/// A request for the roadmap of `params` (its seed, edges and draw limit), smoothing `smoothing`
/// times. Fields a request does not carry must be at their defaults.
pub(crate) fn request_of(params: &PrmParams, smoothing: usize) -> PlanRequest {
    let defaults = PrmParams::default();
    assert_eq!(params.max_lazy_rounds, defaults.max_lazy_rounds);
    assert_eq!(params.probe_limit, defaults.probe_limit);
    PlanRequest {
        planner: Algorithm::roadmap(params.planner, params.samples, params.k),
        seed: params.seed,
        edges: params.edges,
        smoothing: Some(smoothing),
        max_draws: params.max_draws,
        ..PlanRequest::default()
    }
}

/// A request for RRT-Connect with the range, seed and edges of `params`.
pub(crate) fn rrt_request(params: &RrtParams) -> PlanRequest {
    let defaults = RrtParams::default();
    assert_eq!(params.intermediate_states, defaults.intermediate_states);
    assert_eq!(params.max_iterations, defaults.max_iterations);
    PlanRequest {
        planner: Algorithm::RrtConnect {
            range: params.range,
        },
        seed: params.seed,
        edges: params.edges,
        ..PlanRequest::default()
    }
}

pub(crate) fn build_roadmap<'a>(
    checker: impl Into<PlanningSpace<'a>>,
    params: &PrmParams,
) -> Result<Roadmap, PlanError> {
    build_roadmap_until(checker, params, &Termination::never())
}

pub(crate) fn build_roadmap_until<'a>(
    checker: impl Into<PlanningSpace<'a>>,
    params: &PrmParams,
    termination: &Termination,
) -> Result<Roadmap, PlanError> {
    build_roadmap_with_progress(
        checker,
        params,
        termination,
        &cspace_collision::Progress::Hidden,
    )
}

pub(crate) fn build_roadmap_with_progress<'a>(
    checker: impl Into<PlanningSpace<'a>>,
    params: &PrmParams,
    termination: &Termination,
    progress: &cspace_collision::Progress,
) -> Result<Roadmap, PlanError> {
    params.validate()?;
    crate::roadmap::build(checker.into(), params, termination, progress)
}

pub(crate) fn query<'a>(
    roadmap: &mut Roadmap,
    checker: impl Into<PlanningSpace<'a>>,
    start: &[f64],
    goal: &[f64],
) -> Result<Answer, PlanError> {
    let goal = Goal::Config(goal.to_vec());
    crate::query(roadmap, checker, start, &goal, &Termination::never())
}

pub(crate) fn query_point<'a>(
    roadmap: &mut Roadmap,
    checker: impl Into<PlanningSpace<'a>>,
    start: &[f64],
    target: Point2<f64>,
    region: &GoalRegion,
) -> Result<Answer, PlanError> {
    let goal = Goal::Point {
        target,
        region: *region,
    };
    crate::query(roadmap, checker, start, &goal, &Termination::never())
}

pub(crate) fn query_goal<'a>(
    roadmap: &mut Roadmap,
    checker: impl Into<PlanningSpace<'a>>,
    start: &[f64],
    goal: &Goal,
    termination: &Termination,
) -> Result<Answer, PlanError> {
    crate::query(roadmap, checker, start, goal, termination)
}

pub(crate) fn rrt_connect<'a>(
    checker: impl Into<PlanningSpace<'a>>,
    params: &RrtParams,
    start: &[f64],
    goal: &[f64],
) -> Result<RrtAnswer, PlanError> {
    rrt_connect_until(
        checker,
        params,
        start,
        &[goal.to_vec()],
        &Termination::never(),
    )
}

pub(crate) fn rrt_connect_until<'a>(
    checker: impl Into<PlanningSpace<'a>>,
    params: &RrtParams,
    start: &[f64],
    goals: &[Vec<f64>],
    termination: &Termination,
) -> Result<RrtAnswer, PlanError> {
    params.validate()?;
    crate::rrt::grow(checker.into(), params, start, goals, termination)
}

pub(crate) fn rrt_connect_point<'a>(
    checker: impl Into<PlanningSpace<'a>>,
    params: &RrtParams,
    start: &[f64],
    target: Point2<f64>,
    region: &GoalRegion,
    termination: &Termination,
) -> Result<RrtAnswer, PlanError> {
    params.validate()?;
    let goal = Goal::Point {
        target,
        region: *region,
    };
    crate::rrt::run(checker.into(), params, start, &goal, termination)
}

/// RRT-Connect then smoothing, through [`plan`].
pub(crate) fn plan_rrt_connect<'a>(
    checker: impl Into<PlanningSpace<'a>>,
    params: &RrtParams,
    start: &[f64],
    goal: &[f64],
    smoothing: &Smoothing,
) -> Result<Plan, PlanError> {
    let mut request = rrt_request(params).with_smoothing(Some(smoothing.iterations));
    request.seed = params.seed;
    plan(checker, start, &Goal::Config(goal.to_vec()), &request)
}

/// Smooths a roadmap's answer in its query edge mode, `smoothing` as given.
pub(crate) fn smooth_answer<'a>(
    checker: impl Into<PlanningSpace<'a>>,
    roadmap: &Roadmap,
    answer: Answer,
    smoothing: &Smoothing,
) -> Result<(Path, Stats), PlanError> {
    let started = std::time::Instant::now();
    let mut v = MotionValidator::new(checker.into(), roadmap.query_edges())?;
    let path = shortcut(&answer.path, &mut v, smoothing);
    let mut stats = answer.stats;
    stats.collision_checks += v.checks();
    stats.smooth_ms = started.elapsed().as_secs_f64() * 1e3;
    Ok((path, stats))
}

/// Work units of a roadmap, as its progress reports them.
pub(crate) fn roadmap_units(params: &PrmParams, dim: usize) -> u64 {
    crate::roadmap::roadmap_units(params, dim)
}
