//! Queries: connect a start and goal(s) to the roadmap and search it with A*.

use crate::error::End;
use crate::space::PlanningSpace;
use crate::{
    EdgeMode, MotionValidator, Node, Path, PlanError, Planner, Roadmap, Stats, Termination,
};
use cspace_arm::{DampedLeastSquares, Goal, GoalRegion, PlanarArm};
use nalgebra::Point2;
use petgraph::algo::astar;
use petgraph::graph::NodeIndex;
use petgraph::visit::EdgeRef;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use web_time::Instant;

/// The answer to a query: the path and the statistics of the run so far (the roadmap's build
/// plus this query).
#[derive(Clone, Debug, PartialEq)]
pub struct Answer {
    /// The path, start to goal, not smoothed.
    pub path: Path,
    /// Statistics: the roadmap's build figures, this query's checks and time.
    pub stats: Stats,
}

/// Checks that `q` is a usable start or goal: right length, finite, within the limits, valid.
/// Returns it canonical.
pub(crate) fn check_end(
    v: &mut MotionValidator<'_>,
    end: End,
    q: &[f64],
    clearances: &mut [f64],
) -> Result<Vec<f64>, PlanError> {
    // Borrowed, not cloned (one allocation less per end of a short RRT-Connect solve).
    let space = v.space();
    if q.len() != space.dim() {
        return Err(PlanError::WrongDimension {
            what: match end {
                End::Start => "start configuration",
                End::Goal => "goal configuration",
            },
            expected: space.dim(),
            got: q.len(),
        });
    }
    if let Some((j, x)) = q.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(PlanError::BadConfiguration {
            end,
            config: q.to_vec(),
            reason: format!("joint {j} angle is {x}"),
        });
    }
    if !space.contains(q) {
        return Err(PlanError::BadConfiguration {
            end,
            config: q.to_vec(),
            reason: "an angle lies outside its joint's limits".to_string(),
        });
    }
    let q = space.canonical(q);
    if !v.valid_with_clearances(&q, clearances) {
        if let Some(stop) = v.stopped() {
            return Err(PlanError::Terminated {
                stop,
                during: "checking the query",
            });
        }
        return Err(PlanError::InCollision {
            end,
            config: q.clone(),
            contacts: v
                .checker()
                .map(|c| c.report(&q).contacts)
                .unwrap_or_default(),
        });
    }
    Ok(q)
}

fn check_space(roadmap: &Roadmap, checker: PlanningSpace<'_>) -> Result<(), PlanError> {
    let arm_space = checker.arm().joint_space();
    if arm_space.dim() != roadmap.space.dim() {
        return Err(PlanError::SpaceMismatch {
            reason: format!(
                "the roadmap has {} joints, the arm {}",
                roadmap.space.dim(),
                arm_space.dim()
            ),
        });
    }
    if arm_space != roadmap.space {
        return Err(PlanError::SpaceMismatch {
            reason: "the joint limits differ".to_string(),
        });
    }
    Ok(())
}

/// Answers a query from `start` to `goal` on `roadmap`: to a configuration, or to any
/// configuration that puts the end effector at a point.
///
/// Start and goal are checked (dimension, limits, collision: the error names the link and
/// obstacle), joined to their `k` nearest roadmap nodes (and to each other) by edges valid in
/// the roadmap's edge mode, then a union-find test on the roadmap's components says whether a
/// path can exist before `petgraph::algo::astar` searches with the joint-space distance to the
/// goal as its (admissible) heuristic. Lazy PRM validates the edges of each path A* proposes,
/// removes the invalid ones from the roadmap and searches again.
///
/// An end-effector goal takes every free analytic IK solution for a 2-link arm, a goal region
/// of numerical IK solutions (damped least squares from seeded random starts) otherwise; A* stops at whichever
/// goal it reaches first, with the distance to the nearest goal as its heuristic.
///
/// Edges are validated in the roadmap's query mode ([`Roadmap::query_edges`]: its build mode
/// unless [`Roadmap::set_query_edges`] chose another). On a roadmap read from a file
/// ([`Roadmap::load`]), or one queried in another mode than it was built in, every path is
/// validated so, whatever its edges say: each node and each edge of the path in the query
/// mode, an invalid one removed and the search repeated. A file's checksum detects accidents, not intent (it can be
/// recomputed), so an edited roadmap never yields a colliding path; the cost is the path's
/// edges only. `termination` is checked before every configuration and edge the query
/// validates.
///
/// The path starts at `start` and ends at `goal` as given (not wrapped into `[0, 2π)`).
///
/// # Errors
/// [`PlanError::InCollision`], [`PlanError::WrongDimension`] or
/// [`PlanError::BadConfiguration`] for an unusable end, [`PlanError::GoalUnreachable`] when no
/// goal configuration is found, [`PlanError::NoPath`], [`PlanError::Terminated`] when
/// `termination` fires first.
///
/// # Example
/// ```
/// use cspace_arm::PlanarArm;
/// use cspace_collision::{Circle, Exact, Obstacle, World};
/// use cspace_prm::{Algorithm, Goal, PlanRequest, Termination, build_roadmap, query};
/// use nalgebra::Point2;
///
/// let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?;
/// let disc = Circle::new(Point2::new(0.8486, 0.5216), 0.1002)?;
/// let exact = Exact::new(World::new(arm.clone(), vec![Obstacle::Circle(disc)]));
/// let request = PlanRequest::new(Algorithm::Prm { samples: 300, k: 10 });
/// let mut roadmap = build_roadmap(&exact, &request)?;
/// let never = Termination::never();
/// let goal = Goal::Config(vec![4.0, 0.0]);
/// let answer = query(&mut roadmap, &exact, &[1.5, 0.0], &goal, &never)?;
/// assert_eq!(answer.path.configs.first().map(|q| q[0]), Some(1.5));
/// assert!(answer.path.length >= 2.5 - 1e-9);
///
/// // The same roadmap answers an end-effector goal.
/// let target = Point2::new(0.3, 0.6);
/// let reach = query(&mut roadmap, &exact, &[1.5, 0.0], &Goal::point(target), &never)?;
/// let end = reach.path.configs.last().expect("a path");
/// assert!((arm.end_effector(end)? - target).norm() < 1e-6);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn query<'a>(
    roadmap: &mut Roadmap,
    checker: impl Into<PlanningSpace<'a>>,
    start: &[f64],
    goal: &Goal,
    termination: &Termination,
) -> Result<Answer, PlanError> {
    let checker: PlanningSpace<'a> = checker.into();
    let started = Instant::now();
    check_space(roadmap, checker)?;
    let mut v = MotionValidator::new(checker, roadmap.query_edges)?
        .with_probe_limit(roadmap.params.probe_limit)
        .with_termination(termination.clone());
    let d = v.dim();
    let mut cs = vec![f64::NAN; d];
    let s = check_end(&mut v, End::Start, start, &mut cs)?;
    let goals = match goal {
        Goal::Config(g) => {
            let mut cg = vec![f64::NAN; d];
            let g = check_end(&mut v, End::Goal, g, &mut cg)?;
            vec![(g, cg)]
        }
        Goal::Point { target, region } => {
            let goals = match goal_configurations(&mut v, *target, region) {
                Ok(goals) => goals,
                Err(e) => {
                    return Err(match v.stopped() {
                        Some(stop) => PlanError::Terminated {
                            stop,
                            during: "finding goal configurations",
                        },
                        None => e,
                    });
                }
            };
            goals
                .into_iter()
                .map(|g| {
                    let mut c = vec![f64::NAN; d];
                    v.valid_with_clearances(&g, &mut c);
                    (g, c)
                })
                .collect()
        }
    };
    let configs = search(roadmap, &mut v, (s, cs), goals);
    if let Some(stop) = v.stopped() {
        return Err(PlanError::Terminated {
            stop,
            during: "answering the query",
        });
    }
    let mut configs = configs?;
    let own_goal = match goal {
        Goal::Config(g) => Some(g.as_slice()),
        Goal::Point { .. } => None,
    };
    keep_ends(&mut configs, start, own_goal);
    finish(roadmap, &v, configs, started)
}

/// Puts the query's own start (and goal) at the path's ends, in place of their canonical forms
/// (the same configurations, possibly wrapped differently).
fn keep_ends(configs: &mut [Vec<f64>], start: &[f64], goal: Option<&[f64]>) {
    if let Some(first) = configs.first_mut() {
        *first = start.to_vec();
    }
    if let (Some(goal), Some(last)) = (goal, configs.last_mut()) {
        *last = goal.to_vec();
    }
}

fn finish(
    roadmap: &Roadmap,
    v: &MotionValidator<'_>,
    configs: Vec<Vec<f64>>,
    started: Instant,
) -> Result<Answer, PlanError> {
    let path = Path::new(&roadmap.space, configs);
    let mut stats = roadmap.stats();
    stats.collision_checks += v.checks();
    stats.query_ms = started.elapsed().as_secs_f64() * 1e3;
    Ok(Answer { path, stats })
}

/// The valid configurations (in `v`'s mode) that put the end effector within
/// `region.tolerance` of `target`, canonical and without near-duplicates.
///
/// A 2-link arm takes its analytic IK solutions; other arms run damped-least-squares IK from
/// `region.attempts` seeded random starts. Fails with [`PlanError::GoalUnreachable`] when none
/// is found.
pub(crate) fn goal_configurations(
    v: &mut MotionValidator<'_>,
    target: Point2<f64>,
    region: &GoalRegion,
) -> Result<Vec<Vec<f64>>, PlanError> {
    if !target.x.is_finite() || !target.y.is_finite() {
        return Err(PlanError::GoalUnreachable {
            x: target.x,
            y: target.y,
            reason: "the target point must be finite".to_string(),
        });
    }
    if !region.tolerance.is_finite() || region.tolerance <= 0.0 {
        return Err(PlanError::BadParameter {
            name: "tolerance",
            value: region.tolerance.to_string(),
            rule: "the goal tolerance must be a finite number > 0",
        });
    }
    let arm = v.arm().clone();
    let space = v.space().clone();
    let unreachable = |reason: String| PlanError::GoalUnreachable {
        x: target.x,
        y: target.y,
        reason,
    };
    let dist = (target - arm.base()).norm();
    if dist > arm.reach() + region.tolerance {
        return Err(unreachable(format!(
            "it is {dist:.4} m from the base, the arm reaches {:.4} m",
            arm.reach()
        )));
    }
    let candidates: Vec<Vec<f64>> = if arm.dof() == 2 {
        arm.inverse_kinematics(target)
            .map_err(|e| unreachable(e.to_string()))?
            .into_iter()
            .map(|s| s.angles.to_vec())
            .collect()
    } else {
        let mut rng = ChaCha8Rng::seed_from_u64(region.seed);
        (0..region.attempts)
            .filter_map(|_| {
                let mut q = space.sample(&mut rng);
                dls_ik(&arm, target, &mut q, region).then_some(q)
            })
            .collect()
    };
    if candidates.is_empty() {
        return Err(unreachable(
            "inverse kinematics found no configuration (within the joint limits)".to_string(),
        ));
    }
    let mut out: Vec<Vec<f64>> = Vec::new();
    for q in candidates {
        let q = space.canonical(&q);
        if out.iter().any(|o| space.distance(o, &q) < 1e-3) {
            continue;
        }
        if v.is_valid(&q) {
            out.push(q);
        }
    }
    if out.is_empty() {
        return Err(unreachable(
            "every inverse-kinematics solution found is in collision".to_string(),
        ));
    }
    Ok(out)
}

/// [`PlanarArm::damped_least_squares`] from `q` with the region's tolerance and iteration
/// cap; whether it converged.
fn dls_ik(arm: &PlanarArm, target: Point2<f64>, q: &mut [f64], region: &GoalRegion) -> bool {
    let settings = DampedLeastSquares {
        tolerance: region.tolerance,
        max_iterations: region.max_iterations.max(1),
        ..DampedLeastSquares::default()
    };
    arm.damped_least_squares(q, target, &settings)
}

/// What re-validation found wrong on a proposed path.
enum Bad {
    Edge(petgraph::graph::EdgeIndex),
    Node(NodeIndex),
}

/// The node weights of temporary query nodes.
struct Temp {
    q: Vec<f64>,
    clear: Vec<f64>,
}

fn endpoint(
    roadmap: &mut Roadmap,
    v: &mut MotionValidator<'_>,
    temps: &[Temp],
    n0: usize,
    i: usize,
) -> (Vec<f64>, Vec<f64>) {
    if i >= n0 {
        let t = &temps[i - n0];
        (t.q.clone(), t.clear.clone())
    } else {
        let q = roadmap.graph[NodeIndex::new(i)].q.clone();
        let c = if v.mode() == EdgeMode::Certified {
            roadmap.node_clearances(i, v)
        } else {
            Vec::new()
        };
        (q, c)
    }
}

fn edge_valid(
    roadmap: &mut Roadmap,
    v: &mut MotionValidator<'_>,
    temps: &[Temp],
    n0: usize,
    a: usize,
    b: usize,
) -> bool {
    let (qa, ca) = endpoint(roadmap, v, temps, n0, a);
    let (qb, cb) = endpoint(roadmap, v, temps, n0, b);
    v.motion_valid_between(&qa, &ca, &qb, &cb)
}

/// Adds the query's nodes, searches, and removes them again whatever happens.
fn search(
    roadmap: &mut Roadmap,
    v: &mut MotionValidator<'_>,
    start: (Vec<f64>, Vec<f64>),
    goals: Vec<(Vec<f64>, Vec<f64>)>,
) -> Result<Vec<Vec<f64>>, PlanError> {
    let n0 = roadmap.graph.node_count();
    let edges0 = roadmap.graph.edge_count();
    let mut temps = vec![Temp {
        q: start.0,
        clear: start.1,
    }];
    temps.extend(goals.into_iter().map(|(q, clear)| Temp { q, clear }));
    for t in &temps {
        roadmap.graph.add_node(Node { q: t.q.clone() });
    }
    let result = search_inner(roadmap, v, &temps, n0);
    for i in (n0..n0 + temps.len()).rev() {
        roadmap.graph.remove_node(NodeIndex::new(i));
    }
    if roadmap.graph.edge_count() != edges0 {
        roadmap.recompute_components();
    }
    result
}

fn search_inner(
    roadmap: &mut Roadmap,
    v: &mut MotionValidator<'_>,
    temps: &[Temp],
    n0: usize,
) -> Result<Vec<Vec<f64>>, PlanError> {
    let lazy = roadmap.params.planner == Planner::LazyPrm;
    let k = roadmap.k();
    let roadmap_edges = roadmap.graph.edge_count();
    let s = n0;
    let goals: Vec<usize> = (n0 + 1..n0 + temps.len()).collect();
    let mut start_comps = Vec::new();
    let mut goal_comps = Vec::new();
    let mut direct = false;
    let mut start_connected = false;
    let mut goal_connected = false;
    for (t, temp) in temps.iter().enumerate() {
        let me = n0 + t;
        let near = roadmap.index.nearest(&temp.q, k, None);
        for (_, j) in near {
            if lazy || edge_valid(roadmap, v, temps, n0, me, j) {
                let cost = roadmap
                    .space
                    .distance(&temp.q, &roadmap.graph[NodeIndex::new(j)].q);
                roadmap.graph.add_edge(
                    NodeIndex::new(me),
                    NodeIndex::new(j),
                    crate::Edge {
                        cost,
                        checked: !lazy,
                    },
                );
                if t == 0 {
                    start_connected = true;
                    start_comps.push(roadmap.components[j]);
                } else {
                    goal_connected = true;
                    goal_comps.push(roadmap.components[j]);
                }
            }
        }
    }
    for &g in &goals {
        if lazy || edge_valid(roadmap, v, temps, n0, s, g) {
            let cost = roadmap.space.distance(&temps[0].q, &temps[g - n0].q);
            roadmap.graph.add_edge(
                NodeIndex::new(s),
                NodeIndex::new(g),
                crate::Edge {
                    cost,
                    checked: !lazy,
                },
            );
            direct = true;
        }
    }
    let no_path = |roadmap: &Roadmap, different: bool| PlanError::NoPath {
        start_connected: start_connected || direct,
        goal_connected: goal_connected || direct,
        different_components: different,
        nodes: n0,
        edges: roadmap_edges,
        components: roadmap.component_count,
    };
    // Union-find test on the roadmap's components before any search.
    start_comps.sort_unstable();
    let shared = goal_comps
        .iter()
        .any(|c| start_comps.binary_search(c).is_ok());
    if !direct && !shared {
        return Err(no_path(roadmap, start_connected && goal_connected));
    }
    let goal_qs: Vec<Vec<f64>> = goals.iter().map(|&g| temps[g - n0].q.clone()).collect();
    let max_rounds = roadmap.params.max_lazy_rounds;
    for _round in 0..max_rounds {
        let space = &roadmap.space;
        let graph = &roadmap.graph;
        let found = astar(
            graph,
            NodeIndex::new(s),
            |n| n.index() > s,
            |e| e.weight().cost,
            |n| {
                let q = &graph[n].q;
                goal_qs
                    .iter()
                    .map(|g| space.distance(q, g))
                    .fold(f64::INFINITY, f64::min)
            },
        );
        let Some((_, nodes)) = found else {
            return Err(no_path(roadmap, false));
        };
        let mut bad = None;
        let untrusted = roadmap.revalidates();
        if lazy || untrusted {
            for w in nodes.windows(2) {
                let Some(e) = roadmap.graph.find_edge(w[0], w[1]) else {
                    continue;
                };
                if untrusted {
                    // The file's nodes too: an edge's ends are not checked by discrete edges.
                    if let Some(&n) = w
                        .iter()
                        .find(|n| n.index() < n0 && !v.is_valid(&roadmap.graph[**n].q))
                    {
                        bad = Some(Bad::Node(n));
                        break;
                    }
                } else if roadmap.graph[e].checked {
                    continue;
                }
                if edge_valid(roadmap, v, temps, n0, w[0].index(), w[1].index()) {
                    roadmap.graph[e].checked = true;
                } else {
                    bad = Some(Bad::Edge(e));
                    break;
                }
            }
        }
        match bad {
            Some(Bad::Edge(e)) => {
                roadmap.graph.remove_edge(e);
            }
            Some(Bad::Node(n)) => {
                // Every edge of an invalid node goes, highest index first (removal moves the
                // last edge into the freed index).
                let mut edges: Vec<_> = roadmap.graph.edges(n).map(|e| e.id()).collect();
                edges.sort_unstable_by(|a, b| b.cmp(a));
                for e in edges {
                    roadmap.graph.remove_edge(e);
                }
            }
            None => {
                return Ok(nodes.iter().map(|&n| roadmap.graph[n].q.clone()).collect());
            }
        }
    }
    Err(PlanError::LimitExceeded {
        what: "lazy re-planning rounds (max_lazy_rounds)",
        limit: max_rounds,
    })
}

/// The shortest path between two roadmap nodes by `petgraph::algo::astar` with the
/// joint-space distance heuristic, as `(cost, nodes)`; `None` when they are not connected.
#[cfg(test)]
pub(crate) fn roadmap_path(
    roadmap: &Roadmap,
    from: NodeIndex,
    to: NodeIndex,
) -> Option<(f64, Vec<NodeIndex>)> {
    let graph = &roadmap.graph;
    if from.index() >= graph.node_count() || to.index() >= graph.node_count() {
        return None;
    }
    let goal = &graph[to].q;
    astar(
        graph,
        from,
        |n| n == to,
        |e| e.weight().cost,
        |n| roadmap.space.distance(&graph[n].q, goal),
    )
}
