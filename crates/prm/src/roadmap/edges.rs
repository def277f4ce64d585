//! Checking the candidate edges in parallel.

use super::sampling::Samples;
use super::validators::Validators;
use cspace_collision::Observer;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};

/// Edges per parallel edge-check task.
const TASK_EDGES: usize = 32;

/// Validates every candidate edge in parallel: whether each is valid, in order, and the
/// collision checks spent. Discrete edges go a task at a time through
/// `MotionValidator::motions_valid_packed` (the task's rakes packed
/// into shared lane groups), certified ones one at a time. Each batch checked advances `bar` by its share of `slots` units
/// (the shares of all batches add up to `slots` exactly, in whatever order they finish).
pub(super) fn check_edges(
    pool: &Validators<'_>,
    nodes: &Samples,
    d: usize,
    certified: bool,
    pairs: &[(u32, u32)],
    (bar, slots): (Option<&dyn Observer>, u64),
) -> (Vec<bool>, u64) {
    let done = AtomicU64::new(0);
    let total = pairs.len().max(1) as u128;
    let share = |pairs_done: u64| (slots as u128 * pairs_done as u128 / total) as u64;
    let flat = &nodes.flat;
    let clear = &nodes.clear;
    let mut valid = vec![false; pairs.len()];
    let checks: u64 = pairs
        .par_chunks(TASK_EDGES)
        .zip(valid.par_chunks_mut(TASK_EDGES))
        .map(|(ps, ok)| {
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
                        for (pair, ok) in ps.iter().zip(ok.iter_mut()) {
                            let (i, j, a, b) = ends(pair);
                            *ok = v.motion_valid_between(
                                a,
                                &clear[i * d..(i + 1) * d],
                                b,
                                &clear[j * d..(j + 1) * d],
                            );
                        }
                    } else {
                        // The task's edges together, their rakes packed into shared lane
                        // groups: the same verdicts and checks as one edge at a time.
                        let pairs = ps.iter().map(|pair| {
                            let (_, _, a, b) = ends(pair);
                            (a, b)
                        });
                        v.motions_valid_packed(pairs, ok);
                    }
                })
                .1;
            // A batch cut short by the termination condition is not done.
            if let Some(b) = bar
                && pool.stopped("").is_ok()
            {
                let len = ps.len() as u64;
                let after = done.fetch_add(len, Ordering::Relaxed) + len;
                let units = share(after) - share(after - len);
                if units > 0 {
                    b.inc(units);
                }
            }
            checks
        })
        .sum();
    (valid, checks)
}
