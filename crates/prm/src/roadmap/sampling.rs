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
    let mut q = vec![0.0; d];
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
        batch.clear();
        for _ in 0..size {
            space.sample_into(&mut rng, &mut q);
            batch.extend_from_slice(&q);
        }
        let mut valid = vec![false; size];
        let mut checks = vec![0u64; size];
        let mut clear = vec![f64::NAN; size * d];
        batch
            .par_chunks(TASK_DRAWS * d)
            .zip(valid.par_chunks_mut(TASK_DRAWS))
            .zip(checks.par_chunks_mut(TASK_DRAWS))
            .zip(clear.par_chunks_mut(TASK_DRAWS * d))
            .for_each(|(((qs, ok), ch), cl)| {
                pool.with(|v| {
                    for (((q, ok), ch), c) in qs
                        .chunks_exact(d)
                        .zip(ok.iter_mut())
                        .zip(ch.iter_mut())
                        .zip(cl.chunks_exact_mut(d))
                    {
                        let before = v.checks();
                        *ok = v.valid_with_clearances(q, c);
                        *ch = v.checks() - before;
                    }
                });
            });
        let found = out.count;
        for t in 0..size {
            out.draws += 1;
            out.checks += checks[t];
            if valid[t] {
                out.flat.extend_from_slice(&batch[t * d..(t + 1) * d]);
                if certified {
                    out.clear.extend_from_slice(&clear[t * d..(t + 1) * d]);
                }
                out.count += 1;
                if out.count == params.samples {
                    break;
                }
            }
        }
        if let Some(b) = bar {
            b.inc((out.count - found) as u64);
        }
    }
    pool.stopped("sampling")?;
    Ok(out)
}
