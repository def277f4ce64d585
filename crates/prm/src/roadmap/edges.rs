//! Checking the candidate edges in parallel.

use super::sampling::Samples;
use super::validators::Validators;
use cspace_collision::Observer;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};

/// Edges per parallel edge-check task.
pub(super) const TASK_EDGES: usize = 32;

/// The edge checks' share of a build's progress: `slots` units over `total` candidate edges,
/// each batch checked advancing `bar` by its share (the shares of all batches add up to
/// `slots` exactly, in whatever order and in however many calls of [`check_edges`] they
/// finish).
pub(super) struct EdgeProgress<'b> {
    bar: Option<&'b dyn Observer>,
    slots: u64,
    total: u128,
    done: AtomicU64,
}

impl<'b> EdgeProgress<'b> {
    /// `slots` units of `bar` over `total` candidate edges.
    pub(super) fn new(bar: Option<&'b dyn Observer>, slots: u64, total: usize) -> Self {
        Self {
            bar,
            slots,
            total: total.max(1) as u128,
            done: AtomicU64::new(0),
        }
    }

    fn share(&self, pairs_done: u64) -> u64 {
        (self.slots as u128 * pairs_done as u128 / self.total) as u64
    }

    /// `len` more edges checked.
    fn advance(&self, len: usize) {
        if let Some(b) = self.bar {
            let len = len as u64;
            let after = self.done.fetch_add(len, Ordering::Relaxed) + len;
            let units = self.share(after) - self.share(after - len);
            if units > 0 {
                b.inc(units);
            }
        }
    }
}

/// Validates the candidate edges `pairs` in parallel: whether each is valid into `valid` and
/// the cost of each valid one (the joint-space distance between its ends) into `costs`, in
/// order; returns the collision checks spent. Discrete edges go a task at a time through
/// `MotionValidator::motions_valid_packed` (the task's rakes packed into shared lane groups,
/// the lengths their step counts came from as the costs), certified ones one at a time. Each
/// batch checked advances `progress`.
pub(super) fn check_edges(
    pool: &Validators<'_>,
    nodes: &Samples,
    d: usize,
    certified: bool,
    pairs: &[(u32, u32)],
    (valid, costs): (&mut [bool], &mut [f64]),
    progress: &EdgeProgress<'_>,
) -> u64 {
    let flat = &nodes.flat;
    let clear = &nodes.clear;
    pairs
        .par_chunks(TASK_EDGES)
        .zip(valid.par_chunks_mut(TASK_EDGES))
        .zip(costs.par_chunks_mut(TASK_EDGES))
        .map(|((ps, ok), cost)| {
            // Once stopped, the batches left are not looked at (their edges stay invalid).
            if pool.stopped("").is_err() {
                return 0;
            }
            let checks = pool
                .with(|v| {
                    let ends = |&(i, j): &(u32, u32)| {
                        let (i, j) = (i as usize, j as usize);
                        (i, j, &flat[i * d..(i + 1) * d], &flat[j * d..(j + 1) * d])
                    };
                    if certified {
                        for ((pair, ok), cost) in ps.iter().zip(ok.iter_mut()).zip(cost) {
                            let (i, j, a, b) = ends(pair);
                            *ok = v.motion_valid_between(
                                a,
                                &clear[i * d..(i + 1) * d],
                                b,
                                &clear[j * d..(j + 1) * d],
                            );
                            if *ok {
                                *cost = v.space().distance(a, b);
                            }
                        }
                    } else {
                        // The task's edges together, their rakes packed into shared lane
                        // groups: the same verdicts and checks as one edge at a time, and
                        // the lengths the step counts came from as the costs.
                        // The nodes and their length copied into the iterator (not
                        // reached through the closure's references at every edge).
                        let (nodes, d): (&[f64], usize) = (flat, d);
                        let pairs = ps.iter().map(move |&(i, j)| {
                            let (i, j) = (i as usize * d, j as usize * d);
                            (&nodes[i..i + d], &nodes[j..j + d])
                        });
                        v.motions_valid_packed(pairs, ok, cost);
                    }
                })
                .1;
            // A batch cut short by the termination condition is not done.
            if pool.stopped("").is_ok() {
                progress.advance(ps.len());
            }
            checks
        })
        .sum()
}
