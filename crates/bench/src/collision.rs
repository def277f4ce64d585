//! Measuring the back ends on one world: the speed of each (exact, parry, the circle tree at
//! every depth asked for) and the tree's over-reporting against exact, on the same seeded
//! random configurations.
//!
//! Timing is interleaved: the configurations are cut into chunks of 256, and every round times
//! each chunk with each back end in turn (the order rotated), so that whatever else the machine
//! does hits all of them alike; each (back end, chunk) keeps its best time, and a back end's
//! figure is the sum of its chunks' best times per configuration. Rounds repeat until at least
//! [`CollisionBenchRequest::min_rounds`] have run and [`CollisionBenchRequest::min_time`] has
//! passed. Back ends with a vectorized batch path ([`CollisionChecker::batches`]: exact and the
//! tree in small worlds of discs; parry has none) are timed a second way in the same rounds,
//! each chunk through [`CollisionChecker::collides_batch`] (`batch_ns_per_check`).
//!
//! Agreement is counted once per configuration: a **false positive** is a configuration the
//! tree calls colliding and exact calls free; its rate is over the configurations exact calls
//! free (how often a free configuration is lost). Every contact the tree reports at a false
//! positive is measured with parry's exact distance, and its **excess** over the tree's margin
//! ([`CircleTree::margin`], both margins for a pair of links) must be `≤ 0` (the tree's
//! guarantee). A **false negative** (tree free, exact colliding) must never happen.

use cspace_collision::{CircleTree, CollisionChecker, Exact, Hit, Parry, World};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::hint::black_box;
use std::time::{Duration, Instant};

/// What to measure.
#[derive(Clone, Debug, PartialEq)]
pub struct CollisionBenchRequest {
    /// Tree depths, study numbering (depth 1 = the root circle alone, `2^(d-1)` leaves), each
    /// clamped into `1..=`[`CircleTree::MAX_DEPTH`].
    pub depths: Vec<u32>,
    /// Random configurations (uniform over the joint space).
    pub samples: usize,
    /// Seed of the configurations.
    pub seed: u64,
    /// Fewest timing rounds.
    pub min_rounds: usize,
    /// Least total timing time.
    pub min_time: Duration,
}

impl Default for CollisionBenchRequest {
    fn default() -> Self {
        Self {
            depths: (1..=8).collect(),
            samples: 10_000,
            seed: 1,
            min_rounds: 3,
            min_time: Duration::from_millis(500),
        }
    }
}

/// One exact back end's figures.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BackendFigures {
    /// Time of one `collides(q)`, nanoseconds (see the module docs).
    pub ns_per_check: f64,
    /// Time per configuration of `collides_batch` over each chunk, nanoseconds, timed in the
    /// same rounds; `None` for a back end without a vectorized batch path on this world.
    #[serde(default)]
    pub batch_ns_per_check: Option<f64>,
    /// Configurations it calls colliding.
    pub collisions: usize,
}

/// The circle tree's figures at one depth.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TreeFigures {
    /// Depth, study numbering.
    pub depth: u32,
    /// Time of one `collides(q)`, nanoseconds (see the module docs).
    pub ns_per_check: f64,
    /// Time per configuration of `collides_batch`, nanoseconds, timed in the same rounds;
    /// `None` without a vectorized batch path on this world.
    #[serde(default)]
    pub batch_ns_per_check: Option<f64>,
    /// Configurations it calls colliding.
    pub collisions: usize,
    /// Configurations it calls colliding that exact calls free.
    pub false_positives: usize,
    /// `false_positives` over the configurations exact calls free (0 when none is free).
    pub false_positive_rate: f64,
    /// Configurations it calls free that exact calls colliding: always 0 unless a bug.
    pub false_negatives: usize,
    /// The tree's margin for the longest link, metres (`L / 2^depth`).
    pub margin_m: f64,
    /// The largest (distance − margin) over every contact reported at a false positive, metres:
    /// `≤ 0` when every one lies within the margin; `None` without false positives.
    pub worst_excess_m: Option<f64>,
    /// False positives with a contact beyond the margin: always 0 unless a bug.
    pub beyond_margin: usize,
}

/// Everything measured on one world.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CollisionBench {
    /// Random configurations used.
    pub samples: usize,
    /// Their seed.
    pub seed: u64,
    /// Timing rounds run.
    pub rounds: usize,
    /// The hand-written exact back end.
    pub exact: BackendFigures,
    /// The parry back end.
    pub parry: BackendFigures,
    /// The tree at every depth asked for.
    pub tree: Vec<TreeFigures>,
    /// Configurations where exact and parry disagree: always 0 unless a bug.
    pub exact_vs_parry: usize,
}

impl CollisionBench {
    /// Whether every guarantee held: no tree false negative, every tree contact within the
    /// margin, exact and parry agreeing.
    pub fn guarantees_hold(&self) -> bool {
        self.exact_vs_parry == 0
            && self
                .tree
                .iter()
                .all(|t| t.false_negatives == 0 && t.beyond_margin == 0)
    }
}

/// A tree at `depth` (1 = root alone), clamped into `1..=`[`CircleTree::MAX_DEPTH`].
fn tree_at(world: World, depth: u32) -> CircleTree {
    match CircleTree::new(world.clone(), depth.clamp(1, CircleTree::MAX_DEPTH)) {
        Ok(tree) => tree,
        Err(_) => CircleTree::with_default_depth(world),
    }
}

/// Configurations per timed chunk.
const CHUNK: usize = 256;

/// ns per check of every (checker, batched) entry, interleaved: every round times each chunk
/// of configurations with each entry (the order rotated), one configuration at a time by
/// `collides` or, batched, the whole chunk by `collides_batch`; each (entry, chunk) keeps its
/// best time, and an entry's figure is the sum of its chunks' best times over the
/// configurations. A preemption spoils one chunk of one round, not a whole pass.
fn time_interleaved(
    checkers: &[(&dyn CollisionChecker, bool)],
    configs: &[f64],
    dof: usize,
    request: &CollisionBenchRequest,
) -> (Vec<f64>, usize) {
    let mut verdicts = vec![false; CHUNK];
    let n = (configs.len() / dof).max(1);
    let chunks: Vec<&[f64]> = configs.chunks(CHUNK * dof).collect();
    let mut best = vec![vec![Duration::MAX; chunks.len()]; checkers.len()];
    let started = Instant::now();
    let mut rounds = 0;
    while rounds < request.min_rounds.max(1)
        || (started.elapsed() < request.min_time && rounds < 10_000)
    {
        for (j, chunk) in chunks.iter().enumerate() {
            for k in 0..checkers.len() {
                let i = (k + rounds + j) % checkers.len();
                let (c, batched) = checkers[i];
                let t = Instant::now();
                let mut hits = 0usize;
                if batched {
                    let out = &mut verdicts[..chunk.len() / dof];
                    c.collides_batch(black_box(chunk), out);
                    hits = out.iter().filter(|&&h| h).count();
                } else {
                    for q in chunk.chunks_exact(dof) {
                        hits += usize::from(c.collides(black_box(q)));
                    }
                }
                black_box(hits);
                best[i][j] = best[i][j].min(t.elapsed());
            }
        }
        rounds += 1;
    }
    (
        best.iter()
            .map(|b| b.iter().map(|d| d.as_nanos() as f64).sum::<f64>() / n as f64)
            .collect(),
        rounds,
    )
}

/// Measures exact, parry and the tree at every requested depth on `world` (see the
/// [module docs](self)).
///
/// # Example
/// ```
/// use cspace_arm::PlanarArm;
/// use cspace_bench::{CollisionBenchRequest, bench_collision};
/// use cspace_collision::{Circle, Obstacle, World};
/// use nalgebra::Point2;
/// use std::time::Duration;
///
/// let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?;
/// let world = World::new(arm, vec![Obstacle::Circle(Circle::new(Point2::new(0.8, 0.5), 0.1)?)]);
/// let request = CollisionBenchRequest {
///     depths: vec![1, 4],
///     samples: 500,
///     min_time: Duration::ZERO,
///     ..CollisionBenchRequest::default()
/// };
/// let bench = bench_collision(&world, &request);
/// assert!(bench.guarantees_hold());
/// // Deeper trees over-report less.
/// assert!(bench.tree[1].false_positive_rate <= bench.tree[0].false_positive_rate);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn bench_collision(world: &World, request: &CollisionBenchRequest) -> CollisionBench {
    let arm = world.arm();
    let dof = arm.dof();
    let space = arm.joint_space();
    let mut rng = ChaCha8Rng::seed_from_u64(request.seed);
    let mut configs = vec![0.0; request.samples * dof];
    for q in configs.chunks_exact_mut(dof) {
        space.sample_into(&mut rng, q);
    }
    let exact = Exact::new(world.clone());
    let parry = Parry::new(world.clone());
    let trees: Vec<CircleTree> = request
        .depths
        .iter()
        .map(|&d| tree_at(world.clone(), d))
        .collect();

    let e: Vec<bool> = configs
        .chunks_exact(dof)
        .map(|q| exact.collides(q))
        .collect();
    let p: Vec<bool> = configs
        .chunks_exact(dof)
        .map(|q| parry.collides(q))
        .collect();
    let exact_vs_parry = e.iter().zip(&p).filter(|(a, b)| a != b).count();
    let free = e.iter().filter(|c| !**c).count();
    let max_link = arm.links().iter().copied().fold(0.0, f64::max);

    let mut singles: Vec<&dyn CollisionChecker> = vec![&exact, &parry];
    singles.extend(trees.iter().map(|t| t as &dyn CollisionChecker));
    // Every checker one at a time, then the batch path of those that have one.
    let mut entries: Vec<(&dyn CollisionChecker, bool)> =
        singles.iter().map(|&c| (c, false)).collect();
    let batched: Vec<Option<usize>> = singles
        .iter()
        .map(|&c| {
            c.batches().then(|| {
                entries.push((c, true));
                entries.len() - 1
            })
        })
        .collect();
    let (timed, rounds) = time_interleaved(&entries, &configs, dof, request);
    let ns = &timed[..singles.len()];
    let batch_ns: Vec<Option<f64>> = batched.iter().map(|b| b.map(|i| timed[i])).collect();

    let tree = trees
        .iter()
        .zip(&request.depths)
        .enumerate()
        .map(|(k, (t, &depth))| {
            let mut collisions = 0;
            let mut false_positives = 0;
            let mut false_negatives = 0;
            let mut beyond_margin = 0;
            let mut worst: Option<f64> = None;
            for (i, q) in configs.chunks_exact(dof).enumerate() {
                let hit = t.collides(q);
                collisions += usize::from(hit);
                if hit && !e[i] {
                    false_positives += 1;
                    let poses: Vec<_> = arm.link_poses(q).collect();
                    let mut beyond = false;
                    for c in t.report(q).contacts {
                        let link = &poses[c.link];
                        let (margin, distance) = match c.with {
                            Hit::Obstacle(o) => (
                                t.margin(arm.links()[c.link]),
                                parry.link_distance(link.start, link.end, o),
                            ),
                            Hit::Link(o) => (
                                t.margin(arm.links()[c.link]) + t.margin(arm.links()[o]),
                                parry.links_distance(
                                    (link.start, link.end),
                                    (poses[o].start, poses[o].end),
                                ),
                            ),
                        };
                        let excess = distance - margin;
                        worst = Some(worst.map_or(excess, |w| w.max(excess)));
                        beyond |= excess > 1e-12;
                    }
                    beyond_margin += usize::from(beyond);
                }
                if !hit && e[i] {
                    false_negatives += 1;
                }
            }
            TreeFigures {
                depth,
                ns_per_check: ns[2 + k],
                batch_ns_per_check: batch_ns[2 + k],
                collisions,
                false_positives,
                false_positive_rate: if free == 0 {
                    0.0
                } else {
                    false_positives as f64 / free as f64
                },
                false_negatives,
                margin_m: t.margin(max_link),
                worst_excess_m: worst,
                beyond_margin,
            }
        })
        .collect();
    CollisionBench {
        samples: request.samples,
        seed: request.seed,
        rounds,
        exact: BackendFigures {
            ns_per_check: ns[0],
            batch_ns_per_check: batch_ns[0],
            collisions: e.iter().filter(|c| **c).count(),
        },
        parry: BackendFigures {
            ns_per_check: ns[1],
            batch_ns_per_check: batch_ns[1],
            collisions: p.iter().filter(|c| **c).count(),
        },
        tree,
        exact_vs_parry,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cspace_arm::PlanarArm;
    use cspace_collision::{Circle, Obstacle};
    use nalgebra::Point2;

    /// A real bench on a two-link arm beside a disc: the tree over-reports (false positives),
    /// within its margin.
    fn measured() -> CollisionBench {
        let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![0.5, 0.4])
            .expect("arm")
            .with_link_radius(0.02)
            .expect("radius");
        let disc = Circle::new(Point2::new(0.6, 0.2), 0.15).expect("disc");
        let world = World::new(arm, vec![Obstacle::Circle(disc)]);
        bench_collision(
            &world,
            &CollisionBenchRequest {
                depths: vec![1, 2, 4],
                samples: 600,
                seed: 3,
                min_rounds: 1,
                min_time: Duration::ZERO,
            },
        )
    }

    #[test]
    fn guarantees_hold_only_without_false_negatives_excess_or_disagreement() {
        let good = measured();
        assert!(good.guarantees_hold(), "{good:?}");
        assert!(
            good.tree.iter().any(|t| t.false_positives > 0),
            "the tree should over-report at depth 1: {good:?}"
        );
        assert_eq!(good.tree.len(), 3);

        for depth in 0..good.tree.len() {
            let mut b = good.clone();
            b.tree[depth].false_negatives = 1;
            assert!(
                !b.guarantees_hold(),
                "a false negative at depth index {depth}"
            );

            let mut b = good.clone();
            b.tree[depth].beyond_margin = 1;
            b.tree[depth].worst_excess_m = Some(1e-3);
            assert!(!b.guarantees_hold(), "an excess at depth index {depth}");
        }

        let mut b = good.clone();
        b.exact_vs_parry = 1;
        assert!(!b.guarantees_hold(), "exact and parry disagreeing");

        // Over-reporting within the margin is allowed: more false positives still hold.
        let mut b = good;
        b.tree[0].false_positives += 10;
        assert!(b.guarantees_hold());
    }
}
