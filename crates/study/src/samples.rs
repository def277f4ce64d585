//! The study's "rough picture of the configuration space": uniformly random configurations and
//! their collision verdicts, the first step of PRM on its own, which the study credits PRM with.

use cspace_collision::CollisionChecker;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// `count` uniformly random configurations of `checker`'s arm (drawn as the roadmap's
/// milestones are: `ChaCha8Rng` from `seed`, [`JointSpace::sample`](cspace_arm::JointSpace)),
/// each with whether it collides. Colliding ones are kept: the fraction of free samples
/// estimates the free fraction of the C-space. The same seed gives the same samples.
pub(crate) fn sample_verdicts(
    checker: &dyn CollisionChecker,
    count: usize,
    seed: u64,
) -> Vec<(Vec<f64>, bool)> {
    let space = checker.world().arm().joint_space();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let q = space.sample(&mut rng);
            let colliding = checker.collides(&q);
            (q, colliding)
        })
        .collect()
}

/// The fraction of `samples` that are free (0 for none).
pub(crate) fn free_fraction(samples: &[(Vec<f64>, bool)]) -> f64 {
    if samples.is_empty() {
        return 0.0;
    }
    samples.iter().filter(|(_, c)| !c).count() as f64 / samples.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use cspace_arm::PlanarArm;
    use cspace_collision::{Circle, Exact, Obstacle, World};
    use nalgebra::Point2;

    #[test]
    fn samples_estimate_the_free_fraction_and_repeat_with_their_seed() {
        let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0]).expect("an arm");
        // A disc blocking a quarter of the directions or so.
        let disc = Circle::new(Point2::new(2.0, 0.0), 1.5).expect("a disc");
        let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
        let samples = sample_verdicts(&exact, 2000, 7);
        assert_eq!(samples.len(), 2000);
        let f = free_fraction(&samples);
        assert!(f > 0.5 && f < 0.95, "{f}");
        assert_eq!(samples, sample_verdicts(&exact, 2000, 7));
        assert_eq!(free_fraction(&[]), 0.0);
    }
}
