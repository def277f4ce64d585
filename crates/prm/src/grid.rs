//! The grid planner: A* over the 2-D C-space map of a 2-joint arm, the resolution-complete
//! reference the sampling planners are measured against.

use crate::query::check_end;
use crate::{EdgeMode, End, Goal, MotionValidator, Path, PlanError, Stats, Termination};
use cspace_collision::CollisionChecker;
use cspace_map::{CspaceMap, MapError, MapRequest, StopCheck, build_map, grid_astar_until};
use std::time::Instant;

/// What [`plan_grid`] found: the path, its statistics and the map it searched.
#[derive(Clone, Debug)]
pub struct GridPlan {
    /// The exact start, the cells' configurations, the exact goal.
    pub path: Path,
    /// `samples` = cells of the map, `nodes` = its free cells, `collision_checks` = one per
    /// cell, `build_ms` = the map, `query_ms` = the A* search; no edges, no smoothing.
    pub stats: Stats,
    /// The C-space map A* searched (drawn under the path in `path.png`).
    pub map: CspaceMap,
}

/// Plans from `start` to a configuration `goal` with A* on the `request.resolution`² C-space map
/// of `checker`'s 2-joint arm (8-connected cells, across the seam of wrapping joints): if the
/// free cells join the ends' cells, it finds the shortest such chain; if they do not, no path
/// exists at that resolution. The path runs from the exact start through the cells' centres to
/// the exact goal. `termination` is asked before every row of the map and every thousand cells
/// A* expands (without counting iterations), so a time limit or a cancel stops either.
///
/// # Errors
/// [`PlanError::BadParameter`] for an end-effector goal or an arm without two joints;
/// [`PlanError::WrongDimension`], [`PlanError::BadConfiguration`] or
/// [`PlanError::InCollision`] for an unusable start or goal; [`PlanError::Map`] when the map
/// cannot be built (e.g. over its memory budget); [`PlanError::NoGridPath`] when the cells are
/// not joined; [`PlanError::Terminated`] when `termination` has fired.
///
/// # Example
/// ```
/// use cspace_arm::PlanarArm;
/// use cspace_collision::{Circle, Exact, Obstacle, World};
/// use cspace_map::{MapRequest, Progress};
/// use cspace_prm::{Goal, Termination, plan_grid};
/// use nalgebra::Point2;
///
/// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![0.5, 0.5])?;
/// let disc = Circle::new(Point2::new(0.0, 0.8), 0.1)?;
/// let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
/// let request = MapRequest::new(64).progress(Progress::Hidden);
/// let goal = Goal::Config(vec![3.0, 0.0]);
/// let plan = plan_grid(&exact, &request, &[0.0, 0.0], &goal, &Termination::never())?;
/// assert_eq!(plan.path.configs.first().unwrap(), &vec![0.0, 0.0]);
/// // The disc above the base closes the way through π/2: the path turns the other way,
/// // continuously through 0, and ends at 3 − 2π, the goal's angle one turn down.
/// let end = plan.path.configs.last().unwrap();
/// assert!((end[0] - (3.0 - std::f64::consts::TAU)).abs() < 1e-12 && end[1] == 0.0);
/// assert_eq!(plan.stats.collision_checks, 64 * 64);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn plan_grid(
    checker: &dyn CollisionChecker,
    request: &MapRequest,
    start: &[f64],
    goal: &Goal,
    termination: &Termination,
) -> Result<GridPlan, PlanError> {
    let Goal::Config(goal) = goal else {
        return Err(PlanError::BadParameter {
            name: "goal",
            value: "an end-effector point".into(),
            rule: "the grid planner needs a goal configuration",
        });
    };
    let dof = checker.world().arm().dof();
    if dof != 2 {
        return Err(PlanError::BadParameter {
            name: "planner",
            value: format!("grid, on an arm of {dof} joints"),
            rule: "the grid planner plans on the 2-D C-space map of a 2-joint arm",
        });
    }
    {
        // The ends' checks and messages are the roadmap planners' (discrete: the verdict alone).
        let mut v = MotionValidator::new(checker, EdgeMode::Discrete { resolution: 0.01 })?;
        let mut c = vec![f64::NAN; dof];
        check_end(&mut v, End::Start, start, &mut c)?;
        check_end(&mut v, End::Goal, goal, &mut c)?;
    }
    let t = Instant::now();
    let watch = termination.clone();
    let stop = StopCheck::new(move || watch.fired().is_some());
    let stopped = |during| PlanError::Terminated {
        // The condition stays fired once it has (a deadline passed, a flag set).
        stop: termination.fired().unwrap_or(crate::Stop::Cancelled),
        during,
    };
    let mut request = request.clone();
    request.stop = Some(stop.clone());
    let map = match build_map(checker, &request) {
        Err(MapError::Stopped) => return Err(stopped("building the grid map")),
        other => other?,
    };
    let build_ms = t.elapsed().as_secs_f64() * 1e3;
    let t = Instant::now();
    let s = map.nearest_cell(start)?;
    let g = map.nearest_cell(goal)?;
    let found = match grid_astar_until(&map, [s[0], s[1]], [g[0], g[1]], Some(&stop)) {
        Err(MapError::Stopped) => return Err(stopped("searching the grid map")),
        other => other?,
    };
    let query_ms = t.elapsed().as_secs_f64() * 1e3;
    let Some(grid_path) = found else {
        return Err(PlanError::NoGridPath {
            resolution: request.resolution,
        });
    };
    // The grid path runs between cell centres; keep the exact start and goal at its ends.
    let mut configs = grid_path.configurations;
    configs.insert(0, start.to_vec());
    configs.push(goal.clone());
    // A start or goal at a cell centre would repeat it: no zero-length steps.
    let space = checker.world().arm().joint_space();
    if configs.len() > 2 && space.distance(&configs[0], &configs[1]) == 0.0 {
        configs.remove(1);
    }
    let n = configs.len();
    if n > 2 && space.distance(&configs[n - 2], &configs[n - 1]) == 0.0 {
        configs.remove(n - 2);
    }
    let path = Path::new(&space, configs);
    let stats = Stats {
        samples: map.len(),
        nodes: map.len() - map.colliding_count(),
        edges: 0,
        components: 0,
        collision_checks: map.len() as u64,
        build_ms,
        query_ms,
        smooth_ms: 0.0,
    };
    Ok(GridPlan { path, stats, map })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Stop;
    use cspace_collision::{Circle, Exact, Obstacle, World};
    use nalgebra::Point2;
    use std::time::Duration;

    fn disc_world() -> Exact {
        let arm =
            cspace_arm::PlanarArm::new(Point2::new(0.0, 0.0), vec![0.5, 0.5]).expect("an arm");
        let disc = Circle::new(Point2::new(0.0, 0.8), 0.1).expect("a disc");
        Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]))
    }

    #[test]
    fn a_cancelled_or_expired_run_stops_in_the_map_or_the_search() {
        let exact = disc_world();
        let goal = Goal::Config(vec![3.0, 0.0]);
        let request = MapRequest::new(256);
        let cancelled = Termination::never();
        cancelled.cancel();
        let err = plan_grid(&exact, &request, &[0.0, 0.0], &goal, &cancelled).expect_err("stop");
        assert!(matches!(
            err,
            PlanError::Terminated {
                stop: Stop::Cancelled,
                during: "building the grid map"
            }
        ));
        // A deadline that passes during the search: this map is built in about 0.5 ms, an A*
        // over its 2048² cells takes 0.1 to 0.3 s.
        let soon = Termination::never().with_timeout(Duration::from_millis(5));
        let big = MapRequest::new(2048);
        let err = plan_grid(&exact, &big, &[0.0, 0.0], &goal, &soon).expect_err("stop");
        assert!(matches!(
            err,
            PlanError::Terminated {
                stop: Stop::Deadline,
                ..
            }
        ));
        // Not counted as iterations: a cap the map's rows would exceed does not fire.
        let capped = Termination::never().with_max_iterations(10);
        assert!(plan_grid(&exact, &request, &[0.0, 0.0], &goal, &capped).is_ok());
        assert_eq!(capped.iterations(), 0);
    }
}
