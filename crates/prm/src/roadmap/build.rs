//! The build: sampling, neighbour search and edge checks in sequence, assembled into a
//! [`Roadmap`].

use super::assembly::{Assembly, Piece};
use super::edges::{EdgeProgress, TASK_EDGES, check_edges};
use super::neighbours::{candidate_pairs, neighbour_lists};
use super::sampling::sample_nodes;
use super::validators::Validators;
use super::{Planner, PrmParams, Roadmap};
use crate::{EdgeMode, KdTree, PlanError, PlanRequest, PlanningSpace, Termination};
use cspace_collision::Progress;
use cspace_collision::progress::Work;
use rayon::prelude::*;
use web_time::Instant;

/// Candidate edges per piece of the edge checks: the graph is filled one piece behind them (a
/// whole number of tasks; a build of 5000 nodes at `k = 10` has 14 or so, the last ones
/// smaller, see [`piece_size`]).
const PIECE_EDGES: usize = 64 * TASK_EDGES;

/// The size of the next piece of the edge checks, `left` candidates left: [`PIECE_EDGES`],
/// but the last two pieces' worth halved piece by piece down to two tasks, so that the graph's
/// share of the last piece, which no check overlaps, is small.
fn piece_size(left: usize) -> usize {
    if left >= 2 * PIECE_EDGES {
        return PIECE_EDGES;
    }
    if left <= 2 * TASK_EDGES {
        return left;
    }
    (left / 2).next_multiple_of(TASK_EDGES).min(left)
}

/// Builds a roadmap for the request's roadmap planner (PRM, PRM* or lazy PRM) over the
/// free space of `space`.
///
/// Draws configurations uniformly (the torus for unlimited joints, the box for limited ones)
/// from a `ChaCha8Rng` seeded with the request's seed until `samples` of them are valid, then
/// joins every node to its `k` nearest neighbours (exact, wrap-aware: a grid of cells up to 3
/// joints, a kd-tree search per node for 4 and 5, a blocked all-nearest-neighbours search by
/// symmetric tiles with a SIMD prefilter from 6 on, the same lists every way) by edges
/// validated in the request's edge mode (lazy PRM: left unchecked). The request's termination
/// condition (and time limit) is checked before every configuration and edge validated
/// (discrete edges are checked a task of 32 at a time, their rakes packed into shared lane
/// groups: the condition is checked for each of the task's edges before the task's first
/// batch, so a deadline is noticed within one task's checks).
///
/// Progress goes to the request's [`progress`](PlanRequest::progress): one
/// [`start`](cspace_collision::Observer::start) with one unit per milestone and one per
/// neighbour slot (`samples · k`, the candidate edges before the pairs listed twice are
/// merged), an [`inc`](cspace_collision::Observer::inc) per sampling batch by the milestones
/// it found and per batch of edges checked by its share of the neighbour slots (lazy PRM checks
/// none: its slots count as done once the neighbours are known), and a
/// [`finish`](cspace_collision::Observer::finish) (also after an error). Reports come from
/// rayon's worker threads; the roadmap is the same with progress on or off.
///
/// The three phases (validating the draws, the neighbour searches, the edge checks) run on the
/// current rayon thread pool (all cores by default; run it inside
/// [`rayon::ThreadPool::install`] to choose). The result does not depend on the number of
/// threads: the draws come from one random stream in order, every check is independent of the
/// others, and the results are assembled in draw and node order, so the same request gives
/// the same roadmap, node for node and edge for edge (and the same statistics but the build
/// time) on any thread count.
///
/// # Errors
/// [`PlanError::BadParameter`] for a bad request or one for another planner,
/// [`PlanError::DrawLimit`] when the free space is too small to find the nodes,
/// [`PlanError::Terminated`] when the termination condition fires first.
///
/// # Example
/// ```
/// use cspace_arm::PlanarArm;
/// use cspace_collision::{Circle, Exact, Obstacle, Progress, ProgressCounter, World};
/// use cspace_prm::{Algorithm, PlanError, PlanRequest, Stop, Termination, build_roadmap};
/// use nalgebra::Point2;
///
/// let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?;
/// let disc = Circle::new(Point2::new(0.8486, 0.5216), 0.1002)?;
/// let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
/// let request = PlanRequest::new(Algorithm::Prm { samples: 300, k: 10 });
/// let roadmap = build_roadmap(&exact, &request)?;
/// assert_eq!(roadmap.node_count(), 300);
/// assert!(roadmap.edge_count() > 300);
///
/// // One thread or four: the same roadmap.
/// let one = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
/// let four = rayon::ThreadPoolBuilder::new().num_threads(4).build()?;
/// let a = one.install(|| build_roadmap(&exact, &request))?;
/// let b = four.install(|| build_roadmap(&exact, &request))?;
/// assert!(a.segments().eq(b.segments()));
///
/// // Progress: the milestones and the neighbour slots, all done; the same roadmap.
/// let counter = ProgressCounter::new();
/// let reported = request.clone().with_progress(Progress::to(counter.clone()));
/// assert!(build_roadmap(&exact, &reported)?.segments().eq(roadmap.segments()));
/// assert_eq!(counter.length(), Some(300 + 300 * 10));
/// assert_eq!(counter.position(), 300 + 300 * 10);
///
/// // A termination condition stops it.
/// let capped = request.with_termination(Termination::never().with_max_iterations(50));
/// let err = build_roadmap(&exact, &capped).expect_err("capped");
/// assert!(matches!(err, PlanError::Terminated { stop: Stop::Iterations, .. }));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn build_roadmap<'a>(
    space: impl Into<PlanningSpace<'a>>,
    request: &PlanRequest,
) -> Result<Roadmap, PlanError> {
    request.validate()?;
    let params = request.roadmap_params()?;
    build(
        space.into(),
        &params,
        &request.stop_condition(),
        &request.progress,
    )
}

/// Work units of a roadmap of `params` in `dim` dimensions, as [`build`] reports them: one
/// per milestone and one per neighbour slot (`samples · k`, the candidate edges before the
/// pairs listed twice are merged).
pub(crate) fn roadmap_units(params: &PrmParams, dim: usize) -> u64 {
    let n = params.samples;
    let k = params.roadmap_k(n, dim).min(n.saturating_sub(1));
    (n as u64).saturating_add((n as u64).saturating_mul(k as u64))
}

/// Single-core nanoseconds a roadmap of `params` on `checker` may take, roughly (for a caller
/// deciding whether a bar is worth drawing, see [`cspace_collision::AUTO_BAR_THRESHOLD_NS`]):
/// a collision check costs about 20 ns per link and obstacle, a milestone about ten checks and
/// its neighbour search, a certified edge about eight checks, a discrete edge one per
/// `resolution / 0.3` (measured on the study's problem and a 7-link arm among 30 discs).
fn estimate_ns(space: PlanningSpace<'_>, params: &PrmParams, dim: usize) -> f64 {
    let obstacles = space.checker().map_or(1, |c| c.world().obstacles().len());
    let check = 20.0 * space.arm().dof() as f64 * obstacles.max(1) as f64;
    let per_edge = match params.edges {
        EdgeMode::Certified => 8.0,
        EdgeMode::Discrete { resolution } => (0.3 / resolution.max(1e-6)).min(1e4),
    };
    let edges = match params.planner {
        Planner::LazyPrm => 0.0,
        _ => (roadmap_units(params, dim) - params.samples as u64) as f64 / 2.0,
    };
    params.samples as f64 * (10.0 * check + 3000.0) + edges * per_edge * check
}

/// Builds the roadmap of `params` under `termination`, reporting to `progress`: what
/// [`build_roadmap`] runs (and the benchmark's rounds, and re-validation tests).
pub(crate) fn build(
    checker: PlanningSpace<'_>,
    params: &PrmParams,
    termination: &Termination,
    progress: &Progress,
) -> Result<Roadmap, PlanError> {
    params.validate()?;
    let started = Instant::now();
    let pool = Validators::new(checker, params, termination)?;
    let space = pool.space.clone();
    let d = space.dim();
    let certified = params.edges == EdgeMode::Certified;
    let units = roadmap_units(params, d);
    let slots = units - params.samples as u64;
    let work = Work::start(progress, units, estimate_ns(checker, params, d), "roadmap");
    let bar = work.bar();

    let nodes = sample_nodes(&pool, &space, params, bar)?;
    let n = nodes.count;
    // The phases between sampling and the edge checks make no collision checks, so no
    // validator would notice a cancel or a deadline there: they poll the termination
    // themselves (a big roadmap's neighbour search takes seconds).
    let interrupted = |during| match termination.interrupted() {
        Some(stop) => Err(PlanError::Terminated { stop, during }),
        None => Ok(()),
    };
    let index = KdTree::from_flat_until(&space, nodes.flat.clone(), &|| {
        termination.interrupted().is_some()
    });
    interrupted("finding neighbours")?;
    let k = params.roadmap_k(n, d).min(n.saturating_sub(1));
    let lists = neighbour_lists(&index, k, termination);
    interrupted("finding neighbours")?;
    let lazy = params.planner == Planner::LazyPrm;
    let pairs = candidate_pairs(&lists, n, k, termination);
    // The lists (12 bytes an entry) are done with: freed before the graph and the edge
    // arrays are made, so that the allocator can hand their memory on.
    drop(lists);
    interrupted("finding neighbours")?;
    // Zeroed, not filled: a fresh block of zeroed memory costs no writes on this thread (the
    // checks write every cost they keep; an invalid edge's is never read).
    let mut valid = vec![lazy; pairs.len()];
    let mut costs = vec![0.0; pairs.len()];
    let flat = &nodes.flat;
    let (assembly, edge_checks) = if lazy || pairs.is_empty() {
        if let Some(b) = bar {
            b.inc(slots);
        }
        pairs
            .par_iter()
            .zip(costs.par_iter_mut())
            .for_each(|(&(i, j), cost)| {
                let (i, j) = (i as usize, j as usize);
                *cost = space.distance(&flat[i * d..(i + 1) * d], &flat[j * d..(j + 1) * d]);
            });
        let mut assembly = Assembly::new(flat, d, n, pairs.len(), !lazy);
        assembly.add(&pairs, &valid, &costs);
        (assembly, 0)
    } else {
        // The graph is filled in candidate order, one piece behind the checks: while the
        // threads check a piece's edges, one of them adds the last piece's valid edges (and
        // first the nodes), so that the serial work overlaps the parallel work.
        let progress = EdgeProgress::new(bar, slots, pairs.len());
        let mut assembly = None;
        let mut checks = 0;
        let mut last: Option<Piece<'_>> = None;
        let (mut ps_left, mut ok_left, mut cost_left) =
            (&pairs[..], &mut valid[..], &mut costs[..]);
        while !ps_left.is_empty() {
            let size = piece_size(ps_left.len());
            let (ps, rest) = ps_left.split_at(size);
            ps_left = rest;
            let (ok, rest) = std::mem::take(&mut ok_left).split_at_mut(size);
            ok_left = rest;
            let (cost, rest) = std::mem::take(&mut cost_left).split_at_mut(size);
            cost_left = rest;
            let (piece, ()) = rayon::join(
                || {
                    check_edges(
                        &pool,
                        &nodes,
                        d,
                        certified,
                        ps,
                        (&mut *ok, &mut *cost),
                        &progress,
                    )
                },
                || match (&mut assembly, last) {
                    (None, _) => assembly = Some(Assembly::new(flat, d, n, pairs.len(), true)),
                    (Some(a), Some((p, v, c))) => a.add(p, v, c),
                    (Some(_), None) => {}
                },
            );
            checks += piece;
            last = Some((ps, ok, cost));
        }
        let mut assembly = assembly.unwrap_or_else(|| Assembly::new(flat, d, n, 0, true));
        if let Some((p, v, c)) = last {
            assembly.add(p, v, c);
        }
        (assembly, checks)
    };
    pool.stopped("checking edges")?;
    let (graph, components, component_count) = assembly.finish();
    let mut r = Roadmap {
        graph,
        params: params.clone(),
        space,
        fingerprint: String::new(),
        components,
        component_count,
        index,
        clearances: if certified { nodes.clear } else { Vec::new() },
        draws: nodes.draws,
        build_checks: nodes.checks + edge_checks,
        build_ms: 0.0,
        untrusted: false,
        query_edges: params.edges,
    };
    r.build_ms = started.elapsed().as_secs_f64() * 1e3;
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pieces cover every candidate once, in whole tasks but the very last, full-sized
    /// until the last two pieces' worth, which halve down to two tasks at most.
    #[test]
    fn pieces_cover_the_candidates_and_end_small() {
        for total in [
            0, 1, 31, 32, 64, 65, 2047, 2048, 4095, 4096, 4097, 28555, 50_000,
        ] {
            let mut sizes = Vec::new();
            let mut left = total;
            while left > 0 {
                let size = piece_size(left);
                assert!(size > 0 && size <= left && size <= PIECE_EDGES, "{total}");
                sizes.push(size);
                left -= size;
            }
            assert_eq!(sizes.iter().sum::<usize>(), total);
            if let Some((last, rest)) = sizes.split_last() {
                assert!(*last <= 2 * TASK_EDGES, "{total}: {sizes:?}");
                assert!(
                    rest.iter().all(|s| s % TASK_EDGES == 0),
                    "{total}: {sizes:?}"
                );
            }
            if total >= 4 * PIECE_EDGES {
                assert_eq!(sizes[0], PIECE_EDGES);
            }
        }
    }
}
