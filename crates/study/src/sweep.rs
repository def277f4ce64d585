//! The original study's sweep of its 2-link arm, kept configuration by configuration (its
//! Figures 6, 7, 9 and 10 are drawn from it): every joint through MATLAB's
//! `0:(2*pi)/resolution:2*pi`, both 0 and 2π.

use crate::StudyError;
use cspace_collision::CollisionChecker;
use nalgebra::Point2;
use std::f64::consts::TAU;
use std::time::Instant;

/// One configuration of a [`study_sweep`].
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSample {
    /// The configuration, one angle per joint.
    pub q: Vec<f64>,
    /// Where it puts the end effector.
    pub end_effector: Point2<f64>,
    /// Whether the checker says it collides.
    pub colliding: bool,
}

/// The original study's sweep: every joint through `θ = 0, 2π/r, 2·2π/r, …, 2π` (MATLAB's
/// `0:(2*pi)/resolution:2*pi`), so `r + 1` values per joint with both ends, `0` and `2π`, the
/// same angle sampled twice; `(r + 1)^n` configurations, the last joint varying fastest, each
/// with its end-effector position and the checker's verdict.
#[derive(Clone, Debug, PartialEq)]
pub struct StudySweep {
    /// The study's "resolution" `r`: the number of steps between `0` and `2π`.
    pub resolution: usize,
    /// Every configuration, in the study's order (joint 0 outermost).
    pub samples: Vec<SweepSample>,
    /// Milliseconds the sweep took (collision checks and forward kinematics).
    pub millis: f64,
}

impl StudySweep {
    /// The angle values every joint takes: `k·2π/r` for `k = 0..=r`.
    pub fn values(resolution: usize) -> Vec<f64> {
        (0..=resolution)
            .map(|k| TAU * k as f64 / resolution as f64)
            .collect()
    }

    /// The fraction of the swept configurations that are free.
    pub fn free_fraction(&self) -> f64 {
        let free = self.samples.iter().filter(|s| !s.colliding).count();
        free as f64 / self.samples.len().max(1) as f64
    }
}

/// The most configurations a [`study_sweep`] will visit (it keeps every one).
pub const MAX_STUDY_SWEEP: u128 = 10_000_000;

/// Runs the original study's sweep (see [`StudySweep`]) over `checker`'s arm at study resolution
/// `resolution` (`≥ 1`).
///
/// # Errors
/// [`StudyError::Setup`] for resolution 0, or when the sweep would visit more than
/// [`MAX_STUDY_SWEEP`] configurations; [`StudyError::Arm`] when the checker's arm cannot place
/// a configuration.
///
/// # Example
/// ```
/// use cspace_arm::{AngleConvention, PlanarArm};
/// use cspace_collision::{CircleTree, World};
/// use cspace_study::study_sweep;
/// use nalgebra::Point2;
/// let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?
///     .with_convention(AngleConvention::Absolute);
/// let tree = CircleTree::with_default_depth(World::new(arm, vec![]));
/// let sweep = study_sweep(&tree, 25)?;
/// assert_eq!(sweep.samples.len(), 26 * 26); // 0 and 2π both sampled
/// assert_eq!(sweep.free_fraction(), 1.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn study_sweep(
    checker: &dyn CollisionChecker,
    resolution: usize,
) -> Result<StudySweep, StudyError> {
    if resolution == 0 {
        return Err(StudyError::Setup(
            "the study's sweep needs a resolution of at least 1, got 0".to_string(),
        ));
    }
    let arm = checker.world().arm();
    let n = arm.dof();
    let per_joint = resolution as u128 + 1;
    let total = per_joint.checked_pow(n as u32).unwrap_or(u128::MAX);
    if total > MAX_STUDY_SWEEP {
        return Err(StudyError::Setup(format!(
            "the study's sweep at resolution {resolution} of {n} joints visits {total} \
             configurations, more than the {MAX_STUDY_SWEEP} it keeps"
        )));
    }
    let values = StudySweep::values(resolution);
    let started = Instant::now();
    let mut samples = Vec::with_capacity(total as usize);
    let mut idx = vec![0usize; n];
    let mut q = vec![0.0; n];
    for _ in 0..total {
        for (v, &k) in q.iter_mut().zip(&idx) {
            *v = values[k];
        }
        let colliding = checker.collides(&q);
        let end_effector = arm.end_effector(&q)?;
        samples.push(SweepSample {
            q: q.clone(),
            end_effector,
            colliding,
        });
        // Odometer, the last joint fastest.
        for k in (0..n).rev() {
            idx[k] += 1;
            if idx[k] <= resolution {
                break;
            }
            idx[k] = 0;
        }
    }
    Ok(StudySweep {
        resolution,
        samples,
        millis: started.elapsed().as_secs_f64() * 1e3,
    })
}
