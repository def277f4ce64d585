#![allow(dead_code)]

use cspace_arm::{AngleConvention, JointLimit, PlanarArm};
use cspace_collision::{Circle, Obstacle, Polygon, World};
use nalgebra::Point2;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// The original study's scene: base (0.5, 0.5), links 0.25 and 0.25, absolute angles, 3 discs.
pub fn seed_world() -> World {
    let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])
        .expect("arm")
        .with_convention(AngleConvention::Absolute);
    let discs = [
        ((0.1913, 0.6968), 0.0940),
        ((0.3439, 0.2629), 0.0619),
        ((0.8486, 0.5216), 0.1002),
    ];
    let obstacles = discs
        .iter()
        .map(|&((x, y), r)| Obstacle::Circle(Circle::new(Point2::new(x, y), r).expect("disc")))
        .collect();
    World::new(arm, obstacles)
}

pub fn random_polygon(rng: &mut ChaCha8Rng, center: Point2<f64>, size: f64) -> Polygon {
    // A star-shaped polygon: sorted angles, random radii (often non-convex).
    let k = rng.random_range(3..8);
    let mut angles: Vec<f64> = (0..k)
        .map(|_| rng.random_range(0.0..std::f64::consts::TAU))
        .collect();
    angles.sort_by(f64::total_cmp);
    angles.dedup_by(|a, b| (*a - *b).abs() < 0.3);
    loop {
        let pts: Vec<Point2<f64>> = angles
            .iter()
            .map(|&a| {
                let r = size * rng.random_range(0.4..1.0);
                center + nalgebra::Vector2::new(a.cos(), a.sin()) * r
            })
            .collect();
        if let Ok(p) = Polygon::new(pts) {
            return p;
        }
        angles = (0..3)
            .map(|i| 2.0 * i as f64 + rng.random_range(0.0..0.5))
            .collect();
    }
}

/// A random scene for a `links`-link arm: discs (and polygons if asked), random convention,
/// link radius and, optionally, limits.
pub fn random_world(rng: &mut ChaCha8Rng, links: usize, polygons: bool, limits: bool) -> World {
    let lengths: Vec<f64> = (0..links).map(|_| rng.random_range(0.1..0.35)).collect();
    let convention = if rng.random_bool(0.5) {
        AngleConvention::Absolute
    } else {
        AngleConvention::Relative
    };
    let radius = if rng.random_bool(0.5) {
        0.0
    } else {
        rng.random_range(0.0..0.03)
    };
    let mut arm = PlanarArm::new(Point2::new(0.5, 0.5), lengths)
        .expect("arm")
        .with_convention(convention)
        .with_link_radius(radius)
        .expect("radius");
    if limits {
        let l: Vec<Option<JointLimit>> = (0..links)
            .map(|_| {
                if rng.random_bool(0.5) {
                    let lo = rng.random_range(-3.0..0.0);
                    Some(JointLimit {
                        lo,
                        hi: lo + rng.random_range(0.5..6.2),
                    })
                } else {
                    None
                }
            })
            .collect();
        arm = arm.with_limits(l).expect("limits");
    }
    let count = rng.random_range(1..6);
    let mut obstacles = Vec::new();
    for _ in 0..count {
        let c = Point2::new(rng.random_range(0.0..1.0), rng.random_range(0.0..1.0));
        if polygons && rng.random_bool(0.5) {
            let size = rng.random_range(0.03..0.15);
            obstacles.push(Obstacle::Polygon(random_polygon(rng, c, size)));
        } else {
            obstacles.push(Obstacle::Circle(
                Circle::new(c, rng.random_range(0.01..0.12)).expect("disc"),
            ));
        }
    }
    World::new(arm, obstacles)
}
