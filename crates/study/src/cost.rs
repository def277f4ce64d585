//! The study's argument for PRM, measured on both of its sides. The study says that a sweep
//! costs resolution^n checks and becomes unfeasible as joints are added, while randomly sampled
//! configurations give a map that is "good enough" and "generated far quicker". For chains of
//! n = 2, 3, … equal links in a cluttered scene this measures
//!
//! - the full sweep at the study's resolution (measured where it is predicted to take under a
//!   limit, extrapolated beyond and marked so);
//! - PRM solving one fixed query, from the first sample to the answer: every roadmap of its
//!   retry loop counted (250 nodes, then 500, … until one solves), over several seeds (median
//!   and min–max), with how many seeds solved;
//! - the accuracy of a randomly sampled map as its samples grow: the error of the free
//!   fraction it estimates, and the share of a held-out set of random configurations that the
//!   nearest sample classifies correctly (the sweep's own grid scored the same way where it
//!   was measured).

use crate::StudyError;
use crate::samples::{free_fraction, sample_verdicts};
use crate::setup::{StudyOptions, StudySetup};
use cspace_arm::{AngleConvention, JointSpace, PlanarArm};
use cspace_collision::{CollisionChecker, Exact, World};
use cspace_map::{FullSweep, full_sweep, full_sweep_bytes};
use cspace_prm::{Algorithm, Goal, KdTree, PlanError, PlanRequest, plan};
use serde::Serialize;
use std::f64::consts::TAU;
use std::time::Instant;

/// One roadmap of PRM's retry loop.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PrmAttempt {
    /// Collision-free roadmap nodes asked for.
    pub nodes: usize,
    /// Milliseconds this attempt took (building the roadmap and answering the query).
    pub ms: f64,
    /// Whether it solved the query.
    pub solved: bool,
}

/// PRM solving one query with one seed: roadmaps of growing size until one solves.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PrmRun {
    /// The seed of every attempt.
    pub seed: u64,
    /// Milliseconds from the first sample to the answer: every attempt, failed ones included.
    pub ms: f64,
    /// Whether the last attempt solved the query.
    pub solved: bool,
    /// Roadmap nodes of the last attempt.
    pub nodes: usize,
    /// Every attempt, in order.
    pub attempts: Vec<PrmAttempt>,
}

/// A randomly sampled map of a chain's C-space and how well it describes it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SampledMap {
    /// Uniform random configurations drawn and checked.
    pub samples: usize,
    /// Milliseconds drawing and checking them took (one thread, the fastest of 3 draws).
    pub ms: f64,
    /// The free fraction they estimate.
    pub free_fraction: f64,
    /// Its error: |estimate − the held-out set's free fraction|.
    pub free_fraction_error: f64,
    /// The share of the held-out configurations whose nearest sample (wrap-around joint
    /// distance) has their verdict.
    pub nearest_correct: f64,
}

/// One row of the cost growth: a chain of `joints` equal links in the cluttered scene, its full
/// sweep, PRM on a fixed query (the straight arm from pointing right to turned by
/// [`query_turn_rad`](Self::query_turn_rad), see [`cost_growth`]) and sampled maps. Everything
/// uses the exact back end, so the differences are the methods'.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CostRow {
    /// Joints (links) of the chain.
    pub joints: usize,
    /// Samples per joint of the sweep.
    pub resolution: usize,
    /// Configurations the sweep checks: `resolution^joints`.
    pub cells: u128,
    /// Milliseconds of the full sweep (one thread), measured or extrapolated.
    pub sweep_ms: f64,
    /// Whether `sweep_ms` was measured; else it is `cells` × the per-cell time of the largest
    /// measured chain × `joints / joints_measured`.
    pub sweep_measured: bool,
    /// Nanoseconds per configuration the sweep took (or was extrapolated at).
    pub sweep_ns_per_cell: f64,
    /// Colliding configurations found, when measured.
    pub sweep_colliding: Option<u128>,
    /// The free fraction of the measured sweep.
    pub sweep_free_fraction: Option<f64>,
    /// The share of the held-out configurations the measured sweep classifies correctly by
    /// their nearest grid point (every joint rounded to the nearest of its `resolution` values).
    pub sweep_nearest_correct: Option<f64>,
    /// Whether the measured sweep's free cells join the query's two ends (moving one joint one
    /// cell at a time, every joint wrapping): `Some(false)` says no path exists at the sweep's
    /// resolution; `None` when the sweep was extrapolated, not run.
    pub sweep_joins: Option<bool>,
    /// The query's goal: the straight arm turned by this angle (joint 1; every other joint 0),
    /// the same for every chain. The start is the straight arm pointing right (all zeros).
    pub query_turn_rad: f64,
    /// Seeds PRM ran with (0 when an end of the query collides in this chain).
    pub prm_runs: usize,
    /// Of those, how many solved the query.
    pub prm_solved: usize,
    /// The median over the seeds of the milliseconds from the first sample to the answer,
    /// every attempt counted (a seed that never solved counts with the time it took to give
    /// up); `None` when PRM did not run.
    pub prm_ms_median: Option<f64>,
    /// The fastest seed's milliseconds.
    pub prm_ms_min: Option<f64>,
    /// The slowest seed's milliseconds.
    pub prm_ms_max: Option<f64>,
    /// Every seed's run.
    pub prm: Vec<PrmRun>,
    /// Size of the held-out set of uniform random configurations the maps are scored on.
    pub heldout: usize,
    /// Its free fraction: the reference the sampled maps' estimates are compared with.
    pub heldout_free_fraction: f64,
    /// Randomly sampled maps of growing size.
    pub sampled: Vec<SampledMap>,
}

/// How often a sampled map is drawn for its time (the fastest counts).
const SAMPLE_REPEATS: usize = 3;

/// The seed of the held-out set is the study's seed plus this (the maps' samples use the
/// study's seed itself, so the two sets are independent draws).
const HELDOUT_SEED_OFFSET: u64 = 1_000_003;

/// PRM (certified edges, k = 10, no smoothing) from `start` to `goal` over `checker`'s world:
/// roadmaps of `first_nodes`, twice as many, … up to `max_nodes` collision-free nodes, each
/// with `seed`, until one solves. The time is the whole loop's, from the first sample.
///
/// # Errors
/// [`StudyError::Setup`] when `first_nodes` is 0 or above `max_nodes`; [`StudyError::Plan`]
/// when planning fails for another reason than finding no path (an end collides).
///
/// # Example
/// ```
/// use cspace_arm::PlanarArm;
/// use cspace_collision::{Exact, World};
/// use cspace_study::prm_until_solved;
/// use nalgebra::Point2;
/// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0])?;
/// let exact = Exact::new(World::new(arm, vec![]));
/// let run = prm_until_solved(&exact, &[0.0], &[3.0], 1, 10, 40)?;
/// assert!(run.solved && run.ms >= run.attempts.iter().map(|a| a.ms).sum::<f64>());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn prm_until_solved(
    checker: &Exact,
    start: &[f64],
    goal: &[f64],
    seed: u64,
    first_nodes: usize,
    max_nodes: usize,
) -> Result<PrmRun, StudyError> {
    if first_nodes == 0 || first_nodes > max_nodes {
        return Err(StudyError::Setup(format!(
            "PRM's first roadmap must have 1 to max_nodes ({max_nodes}) nodes, got {first_nodes}"
        )));
    }
    // The greedy shortcut pass only.
    let planning = |samples| {
        PlanRequest::new(Algorithm::Prm { samples, k: 10 })
            .with_seed(seed)
            .with_smoothing(Some(0))
    };
    let goal = Goal::Config(goal.to_vec());
    let mut attempts = Vec::new();
    let mut nodes = first_nodes;
    // One clock for the whole loop: a failed roadmap is time spent reaching the answer.
    let started = Instant::now();
    loop {
        let attempt = Instant::now();
        let result = plan(checker, start, &goal, &planning(nodes));
        let ms = attempt.elapsed().as_secs_f64() * 1e3;
        let solved = match result {
            Ok(_) => true,
            Err(PlanError::NoPath { .. }) => false,
            Err(e) => return Err(e.into()),
        };
        attempts.push(PrmAttempt { nodes, ms, solved });
        if solved || nodes >= max_nodes {
            return Ok(PrmRun {
                seed,
                ms: started.elapsed().as_secs_f64() * 1e3,
                solved,
                nodes,
                attempts,
            });
        }
        nodes = nodes.saturating_mul(2).min(max_nodes);
    }
}

/// The share of `heldout` (configurations with their verdicts) whose nearest neighbour among
/// `samples` (joint distance in `space`, wrapping) has the same verdict; 0 for no samples or
/// no held-out configurations.
pub fn heldout_accuracy(
    space: &JointSpace,
    samples: &[(Vec<f64>, bool)],
    heldout: &[(Vec<f64>, bool)],
) -> f64 {
    if samples.is_empty() || heldout.is_empty() {
        return 0.0;
    }
    let points: Vec<Vec<f64>> = samples.iter().map(|(q, _)| q.clone()).collect();
    let tree = KdTree::new(space, &points);
    let correct = heldout
        .iter()
        .filter(|(q, colliding)| {
            tree.nearest(q, 1, None)
                .first()
                .is_some_and(|&(_, i)| samples[i].1 == *colliding)
        })
        .count();
    correct as f64 / heldout.len() as f64
}

/// The share of `heldout` that the sweep `s` (of `r` values per joint, `2πk/r`) classifies
/// correctly by each configuration's nearest grid point.
fn sweep_accuracy(s: &FullSweep, r: usize, heldout: &[(Vec<f64>, bool)]) -> f64 {
    let step = TAU / r as f64;
    let correct = heldout
        .iter()
        .filter(|(q, colliding)| {
            let idx: Vec<usize> = q
                .iter()
                .map(|v| ((v.rem_euclid(TAU) / step).round() as usize) % r)
                .collect();
            s.collides_at(&idx) == Some(*colliding)
        })
        .count();
    correct as f64 / heldout.len().max(1) as f64
}

/// The median of `v` (the mean of the middle two for an even count); `None` when empty.
fn median(v: &[f64]) -> Option<f64> {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(v[n / 2]),
        _ => Some(0.5 * (v[n / 2 - 1] + v[n / 2])),
    }
}

/// The cost growth: for each chain length, a full sweep (measured when predicted under the
/// limit and within the memory budget, else extrapolated), PRM on a fixed query over
/// `options.prm_seeds` seeds, and sampled maps of `options.sample_counts` samples scored on a
/// held-out set of `options.heldout` configurations.
///
/// The query is the same for every chain: from the straight arm pointing right (all joints 0)
/// to the straight arm turned about the base, by the largest turn (one of the sweep's cells of
/// joint 1, nearest to straight left first) that the first chain's sweep joins to the start.
/// All chains have the same total length, so the straight arm is the same segment in each and
/// both ends are free in every chain; the first chain, the shortest, is the most constrained.
/// (Straight left would be the natural goal, but in a cluttered scene a chain of few long links
/// may not be able to swing its first link past the discs beside the base: then no planner
/// could join the ends, and the comparison would say nothing about PRM.)
///
/// # Errors
/// [`StudyError::Setup`] for a chain of 0 joints, options that do not fit (no seeds, no
/// held-out configurations) or a first chain too large to sweep; the errors of the sweep and
/// of [`prm_until_solved`].
pub fn cost_growth(
    setup: &StudySetup,
    options: &StudyOptions,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<CostRow>, StudyError> {
    let r = options.cost_resolution;
    if options.prm_seeds == 0 || options.heldout == 0 {
        return Err(StudyError::Setup(format!(
            "the cost growth needs at least one PRM seed and one held-out configuration, got \
             prm_seeds = {} and heldout = {}",
            options.prm_seeds, options.heldout
        )));
    }
    let mut rows = Vec::new();
    // (joints, ns per cell) of the largest measured chain.
    let mut last: Option<(usize, f64)> = None;
    // The goal's cell of joint 1, chosen from the first sweep.
    let mut turn: Option<usize> = None;
    for n in options.cost_joints.clone() {
        if n == 0 {
            return Err(StudyError::Setup("a chain needs at least one joint".into()));
        }
        let arm = PlanarArm::new(setup.clutter_base, vec![setup.chain_length / n as f64; n])?
            .with_convention(AngleConvention::Relative);
        let space = arm.joint_space();
        let world = World::new(arm, setup.clutter.clone());
        let exact = Exact::new(world.clone());
        let heldout = sample_verdicts(
            &exact,
            options.heldout,
            options.seed.wrapping_add(HELDOUT_SEED_OFFSET),
        );
        let heldout_free = free_fraction(&heldout);
        let cells = (r as u128).checked_pow(n as u32).unwrap_or(u128::MAX);
        let bytes = full_sweep_bytes(r, n).unwrap_or(u128::MAX);
        let predicted_ns = last.map(|(m, ns)| ns * n as f64 / m as f64);
        let predicted_ms = predicted_ns.map_or(0.0, |ns| ns * cells as f64 / 1e6);
        // The first chain is always measured (there is nothing to extrapolate from yet).
        let measure = bytes <= options.memory_budget
            && (last.is_none() || predicted_ms < options.measure_limit_ms);
        let mut sweep_free = None;
        let mut sweep_correct = None;
        let (sweep_ms, ns_per_cell, colliding, sweep_joins) = if measure {
            progress(&format!("  sweep of {n} joints: {cells} configurations"));
            let s = full_sweep(&exact, r, options.memory_budget)?;
            last = Some((n, s.ns_per_cell()));
            // The query's ends as cells: all joints at 0, and the first at the chosen turn.
            let start = vec![0; n];
            let k = *turn.get_or_insert_with(|| farthest_joined_turn(&s, n, r));
            let mut goal = vec![0; n];
            goal[0] = k;
            let joins = s.joins(&start, &goal);
            sweep_free = Some(1.0 - s.colliding as f64 / cells as f64);
            sweep_correct = Some(sweep_accuracy(&s, r, &heldout));
            (s.millis, s.ns_per_cell(), Some(s.colliding), joins)
        } else {
            let ns = predicted_ns.ok_or_else(|| {
                StudyError::Setup(format!(
                    "the first chain ({n} joints) is too large to measure: nothing to extrapolate from"
                ))
            })?;
            (ns * cells as f64 / 1e6, ns, None, None)
        };
        // The first chain is always measured, so the turn is chosen by now; straight left
        // (cell r/2) only if nothing was.
        let turn_rad = turn.unwrap_or(r / 2) as f64 * TAU / r as f64;
        progress(&format!("  PRM on {n} joints, {} seeds", options.prm_seeds));
        let start = vec![0.0; n];
        let mut goal = vec![0.0; n];
        goal[0] = turn_rad;
        let runs: Vec<PrmRun> = if exact.collides(&start) || exact.collides(&goal) {
            Vec::new()
        } else {
            (0..options.prm_seeds as u64)
                .map(|k| {
                    prm_until_solved(
                        &exact,
                        &start,
                        &goal,
                        options.seed.wrapping_add(k),
                        options.prm_first_nodes,
                        options.prm_max_nodes,
                    )
                })
                .collect::<Result<_, _>>()?
        };
        let times: Vec<f64> = runs.iter().map(|run| run.ms).collect();
        progress(&format!("  sampled maps of {n} joints"));
        let sampled = options
            .sample_counts
            .iter()
            .map(|&count| {
                // The best of a few draws (the same samples each time): a map of 10 000
                // checks takes milliseconds, less than one time slice another process may
                // take from it on a shared machine.
                let mut samples = Vec::new();
                let mut ms = f64::INFINITY;
                for _ in 0..SAMPLE_REPEATS {
                    let started = Instant::now();
                    samples = sample_verdicts(&exact, count, options.seed);
                    ms = ms.min(started.elapsed().as_secs_f64() * 1e3);
                }
                let estimate = free_fraction(&samples);
                SampledMap {
                    samples: count,
                    ms,
                    free_fraction: estimate,
                    free_fraction_error: (estimate - heldout_free).abs(),
                    nearest_correct: heldout_accuracy(&space, &samples, &heldout),
                }
            })
            .collect();
        rows.push(CostRow {
            joints: n,
            resolution: r,
            cells,
            sweep_ms,
            sweep_measured: measure,
            sweep_ns_per_cell: ns_per_cell,
            sweep_colliding: colliding,
            sweep_free_fraction: sweep_free,
            sweep_nearest_correct: sweep_correct,
            sweep_joins,
            query_turn_rad: turn_rad,
            prm_runs: runs.len(),
            prm_solved: runs.iter().filter(|run| run.solved).count(),
            prm_ms_median: median(&times),
            prm_ms_min: times.iter().copied().reduce(f64::min),
            prm_ms_max: times.iter().copied().reduce(f64::max),
            prm: runs,
            heldout: heldout.len(),
            heldout_free_fraction: heldout_free,
            sampled,
        });
    }
    Ok(rows)
}

/// The cell of joint 1 farthest round from 0 (straight left, cell `r/2`, first; then its
/// neighbours either side, and so on) whose straight arm the sweep `s` of `n` joints joins to
/// the straight arm pointing right; `0` (no turn) when none is.
fn farthest_joined_turn(s: &FullSweep, n: usize, r: usize) -> usize {
    let start = vec![0; n];
    let mut cells: Vec<usize> = (1..r).collect();
    // Circular distance from cell 0, largest first; ties (k and r − k) counter-clockwise first.
    cells.sort_by_key(|&k| (std::cmp::Reverse(k.min(r - k)), k));
    cells
        .into_iter()
        .find(|&k| {
            let mut goal = vec![0; n];
            goal[0] = k;
            s.joins(&start, &goal) == Some(true)
        })
        .unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use cspace_collision::{Circle, Obstacle};
    use nalgebra::Point2;

    #[test]
    fn the_median_is_the_middle_value_or_the_mean_of_the_middle_two() {
        assert_eq!(median(&[]), None);
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), Some(2.5));
    }

    /// A one-link arm between two discs that block it pointing up and pointing down: the
    /// query from pointing right to pointing left has no path, so every attempt of the retry
    /// loop fails and each is counted.
    #[test]
    fn prm_time_counts_every_failed_attempt() {
        let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0]).expect("arm");
        let disc = |y| Obstacle::Circle(Circle::new(Point2::new(0.0, y), 0.2).expect("disc"));
        let exact = Exact::new(World::new(arm, vec![disc(0.8), disc(-0.8)]));
        let run =
            prm_until_solved(&exact, &[0.0], &[std::f64::consts::PI], 7, 10, 40).expect("PRM runs");
        assert!(!run.solved);
        let nodes: Vec<usize> = run.attempts.iter().map(|a| a.nodes).collect();
        assert_eq!(nodes, [10, 20, 40]);
        assert!(run.attempts.iter().all(|a| !a.solved && a.ms > 0.0));
        let sum: f64 = run.attempts.iter().map(|a| a.ms).sum();
        // The total holds every attempt, not only the last one.
        assert!(run.ms >= sum, "total {} < sum of attempts {sum}", run.ms);
        assert!(run.ms > run.attempts[2].ms + run.attempts[0].ms);
    }

    /// With one disc blocking only the upper half, the first roadmap of a single node rarely
    /// joins the ends; whichever attempt solves, the time includes the ones before it.
    #[test]
    fn prm_time_of_a_solved_query_includes_the_retries_before_it() {
        let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0]).expect("arm");
        let disc = Obstacle::Circle(Circle::new(Point2::new(0.0, 0.8), 0.2).expect("disc"));
        let exact = Exact::new(World::new(arm, vec![disc]));
        // Pointing right to nearly left, the short way round passes the disc: a path exists
        // only the long way round, through the lower half.
        let needed_retry = (1..=20u64).any(|seed| {
            let run = prm_until_solved(&exact, &[0.0], &[3.0], seed, 1, 64).expect("PRM runs");
            assert!(run.solved, "seed {seed}: {run:?}");
            let sum: f64 = run.attempts.iter().map(|a| a.ms).sum();
            assert!(run.ms >= sum);
            assert_eq!(run.nodes, run.attempts.last().map_or(0, |a| a.nodes));
            run.attempts.len() > 1
        });
        assert!(needed_retry, "no seed needed a second roadmap");
    }

    #[test]
    fn a_sampled_map_classifies_by_its_nearest_sample() {
        let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0]).expect("arm");
        let space = arm.joint_space();
        // Free below π, colliding above; the held-out points sit next to samples of their kind
        // except the last, which is nearest to a free sample across the 0/2π seam.
        let samples = vec![(vec![1.0], false), (vec![4.0], true), (vec![6.2], false)];
        let heldout = vec![
            (vec![1.1], false),
            (vec![3.9], true),
            (vec![0.05], true),
            (vec![6.0], false),
        ];
        assert_eq!(heldout_accuracy(&space, &samples, &heldout), 0.75);
        assert_eq!(heldout_accuracy(&space, &[], &heldout), 0.0);
    }
}
