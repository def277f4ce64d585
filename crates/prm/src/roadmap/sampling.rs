//! Sampling the milestones: seeded draws in order, validated in parallel batches.

use super::PrmParams;
use super::validators::Validators;
use crate::{EdgeMode, PlanError};
use cspace_collision::Observer;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// The valid draws of a roadmap: configurations (flat, `d` numbers each), their per-link
/// clearances (certified mode, else empty), how many draws it took and the checks spent.
pub(super) struct Samples {
    pub(super) flat: Vec<f64>,
    pub(super) clear: Vec<f64>,
    pub(super) count: usize,
    pub(super) draws: usize,
    pub(super) checks: u64,
}

/// Draws in one parallel batch at most (bounds the memory of a batch).
const MAX_BATCH: usize = 1 << 16;

/// Draws per parallel task: enough work to be worth a task, few enough to balance.
const TASK_DRAWS: usize = 64;

/// Samples `params.samples` valid configurations. The draws come from one seeded stream in
/// order, in batches; each batch is validated in parallel and its results are taken in draw
/// order up to the one that completes the roadmap, exactly as drawing and checking them one by
/// one would (the draws after it are checked but do not count, in the draws or in the checks).
pub(super) fn sample_nodes(
    pool: &Validators<'_>,
    space: &cspace_arm::JointSpace,
    params: &PrmParams,
    bar: Option<&dyn Observer>,
) -> Result<Samples, PlanError> {
    let d = space.dim();
    let certified = params.edges == EdgeMode::Certified;
    let limit = params.draw_limit();
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let mut out = Samples {
        flat: Vec::with_capacity(params.samples * d),
        clear: Vec::with_capacity(if certified { params.samples * d } else { 0 }),
        count: 0,
        draws: 0,
        checks: 0,
    };
    let mut batch: Vec<f64> = Vec::new();
    // Numbers of the stream per draw: one `u64` (two words) per joint (`random::<f64>`;
    // tested).
    let words = 2 * d as u128;
    while out.count < params.samples {
        pool.stopped("sampling")?;
        if out.draws >= limit {
            return Err(PlanError::DrawLimit {
                draws: out.draws,
                found: out.count,
                wanted: params.samples,
            });
        }
        // Enough draws for the nodes still missing at the free fraction seen so far, plus a
        // margin; the size depends only on what came before, never on the thread count.
        let wanted = params.samples - out.count;
        let rate = if out.count == 0 {
            1.0
        } else {
            out.count as f64 / out.draws as f64
        };
        let size = ((wanted as f64 / rate * 1.1) as usize + TASK_DRAWS)
            .clamp(TASK_DRAWS, MAX_BATCH)
            .min(limit - out.draws);
        // Each task draws its own configurations from the stream at their place in it (the
        // draws of one batch are `size` consecutive runs of `words` numbers), so that drawing
        // is parallel too, then checks them.
        let base = rng.get_word_pos();
        // A fresh zeroed block when it must grow (no writes to fill it on this thread).
        if batch.len() < size * d {
            batch = vec![0.0; size * d];
        }
        let batch = &mut batch[..size * d];
        let mut valid = vec![false; size];
        let mut checks = vec![0u64; size];
        // The clearances only in certified mode (else every task gets an empty slice, and
        // the batch neither fills nor pages in `size · d` numbers nobody reads).
        let mut clear = if certified {
            vec![f64::NAN; size * d]
        } else {
            Vec::new()
        };
        let mut clear_tasks: Vec<&mut [f64]> = if certified {
            clear.chunks_mut(TASK_DRAWS * d).collect()
        } else {
            (0..size.div_ceil(TASK_DRAWS))
                .map(|_| &mut [][..])
                .collect()
        };
        // Per task: its valid draws moved to the front of its rows (and their clearances),
        // in draw order, how many there are and the checks spent on its draws.
        let tasks: Vec<(usize, u64)> = batch
            .par_chunks_mut(TASK_DRAWS * d)
            .zip(valid.par_chunks_mut(TASK_DRAWS))
            .zip(checks.par_chunks_mut(TASK_DRAWS))
            .zip(clear_tasks.par_iter_mut())
            .enumerate()
            .map(|(t, (((qs, ok), ch), cl))| {
                let mut draws = rng.clone();
                draws.set_word_pos(base + (t * TASK_DRAWS) as u128 * words);
                for q in qs.chunks_exact_mut(d) {
                    space.sample_into(&mut draws, q);
                }
                pool.with(|v| v.valid_many(qs, ok, ch, cl));
                let mut found = 0;
                for (r, &valid) in ok.iter().enumerate() {
                    if valid {
                        if found != r {
                            qs.copy_within(r * d..(r + 1) * d, found * d);
                            if !cl.is_empty() {
                                cl.copy_within(r * d..(r + 1) * d, found * d);
                            }
                        }
                        found += 1;
                    }
                }
                (found, ch.iter().sum())
            })
            .collect();
        rng.set_word_pos(base + size as u128 * words);
        let found = out.count;
        // The tasks' valid draws in order, whole tasks while they do not complete the
        // roadmap, then the draws of the one that does up to the draw that completes it (the
        // draws after it do not count, in the draws or in the checks).
        for (t, &(valid_rows, task_checks)) in tasks.iter().enumerate() {
            let from = t * TASK_DRAWS;
            let rows = TASK_DRAWS.min(size - from);
            let need = params.samples - out.count;
            let take = valid_rows.min(need);
            if valid_rows < need {
                out.draws += rows;
                out.checks += task_checks;
            } else {
                let mut taken = 0;
                for (&ok, &ch) in valid[from..from + rows].iter().zip(&checks[from..]) {
                    out.draws += 1;
                    out.checks += ch;
                    taken += usize::from(ok);
                    if taken == need {
                        break;
                    }
                }
            }
            out.flat
                .extend_from_slice(&batch[from * d..(from + take) * d]);
            if certified {
                out.clear
                    .extend_from_slice(&clear[from * d..(from + take) * d]);
            }
            out.count += take;
            if out.count == params.samples {
                break;
            }
        }
        if let Some(b) = bar {
            b.inc((out.count - found) as u64);
        }
    }
    pool.stopped("sampling")?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use cspace_arm::{JointKind, JointSpace};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// The tasks' draws from the stream at their word position are the draws one after the
    /// other: `2 · dim` words each, on circles and intervals, from any position (odd ones and
    /// those across the generator's buffer included).
    #[test]
    fn draws_from_their_place_in_the_stream_are_the_draws_in_order() {
        for d in 1..=7 {
            for space in [
                JointSpace::torus(d),
                JointSpace::new(vec![JointKind::Limited { lo: -1.0, hi: 2.5 }; d]),
            ] {
                let mut rng = ChaCha8Rng::seed_from_u64(7 + d as u64);
                let words = 2 * d as u128;
                let in_order: Vec<Vec<f64>> = (0..300).map(|_| space.sample(&mut rng)).collect();
                assert_eq!(rng.get_word_pos(), 300 * words, "{d} joints");
                let fresh = ChaCha8Rng::seed_from_u64(7 + d as u64);
                for at in [0usize, 1, 5, 31, 32, 33, 64, 127, 200, 299] {
                    let mut draws = fresh.clone();
                    draws.set_word_pos(at as u128 * words);
                    for want in &in_order[at..(at + 5).min(300)] {
                        assert_eq!(&space.sample(&mut draws), want, "{d} joints, draw {at}");
                    }
                }
            }
        }
    }
}
