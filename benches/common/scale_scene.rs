//! The generated scenes of the scale bench (`benches/scale.rs`), shared with
//! `examples/scale_timing.rs`.

use cspace_arm::{AngleConvention, PlanarArm};
use cspace_collision::{Circle, Obstacle, World};
use nalgebra::Point2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `n` discs of radius `0.5 / n` with centres uniform in the annulus `0.05 + r ≤ |c| ≤ 1` about
/// the base (the origin): every disc is within reach of the arm, none touches the base.
pub fn scene(n: usize, seed: u64) -> World {
    let arm = PlanarArm::new(Point2::origin(), vec![0.5, 0.5])
        .expect("arm")
        .with_convention(AngleConvention::Absolute);
    let radius = 0.5 / n as f64;
    let inner: f64 = 0.05 + radius;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let obstacles = (0..n)
        .map(|_| {
            // Uniform in area: the square root of a uniform radius squared.
            let rho = (inner * inner + (1.0 - inner * inner) * rng.random::<f64>()).sqrt();
            let a = std::f64::consts::TAU * rng.random::<f64>();
            let c = Point2::new(rho * a.cos(), rho * a.sin());
            Obstacle::Circle(Circle::new(c, radius).expect("disc"))
        })
        .collect();
    World::new(arm, obstacles)
}
