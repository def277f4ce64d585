//! The circle tree's depth, numbered as the study numbers it: depth 1 is the root circle alone,
//! depth `d` has `2^(d-1)` leaves of radius `L/2^d` (plus the link radius); and the tree's verdict
//! is exactly "some leaf touches", checked against leaves built by hand.

use cspace_arm::PlanarArm;
use cspace_collision::{Circle, CircleTree, CollisionChecker, DepthError, Obstacle, World};
use nalgebra::Point2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

fn world(link: f64, radius: f64, obstacles: Vec<Obstacle>) -> World {
    let arm = PlanarArm::new(p(0.0, 0.0), vec![link])
        .expect("arm")
        .with_link_radius(radius)
        .expect("radius");
    World::new(arm, obstacles)
}

#[test]
fn leaf_counts_and_radii_at_depths_one_to_five() {
    let (length, r) = (0.25, 0.01);
    let w = world(length, r, vec![]);
    let (a, b) = (p(0.0, 0.0), p(length, 0.0));
    for (depth, leaves) in [(1u32, 1usize), (2, 2), (3, 4), (4, 8), (5, 16)] {
        let tree = CircleTree::new(w.clone(), depth).expect("valid depth");
        assert_eq!(tree.depth(), depth);
        let circles = tree.circles(a, b, depth);
        assert_eq!(circles.len(), leaves, "depth {depth}");
        let bare = length / f64::from(1u32 << depth);
        for (i, c) in circles.iter().enumerate() {
            assert_eq!(c.level, depth);
            assert!((c.radius - (bare + r)).abs() < 1e-15, "depth {depth}");
            let x = (2 * i + 1) as f64 * bare;
            assert!(
                (c.center - p(x, 0.0)).norm() < 1e-15,
                "depth {depth} leaf {i}"
            );
        }
        // The margin is the leaves' bare radius, L/2^d.
        assert!((tree.margin(length) - bare).abs() < 1e-11, "depth {depth}");
        // Every level above the leaves is there too: level k has 2^(k-1) circles.
        for level in 1..=depth {
            assert_eq!(tree.circles(a, b, level).len(), 1 << (level - 1));
        }
    }
    // The study's default: 4 levels, 8 leaves of L/16.
    let default = CircleTree::with_default_depth(w.clone());
    assert_eq!(default.depth(), 4);
    assert_eq!(default.circles(a, b, 4).len(), 8);
    assert!((default.margin(length) - 0.015625).abs() < 1e-11);
}

#[test]
fn depth_zero_and_too_deep_are_refused() {
    let w = world(1.0, 0.0, vec![]);
    assert_eq!(
        CircleTree::new(w.clone(), 0).err(),
        Some(DepthError { depth: 0 })
    );
    let too_deep = CircleTree::MAX_DEPTH + 1;
    assert_eq!(
        CircleTree::new(w.clone(), too_deep).err(),
        Some(DepthError { depth: too_deep })
    );
    assert!(CircleTree::new(w.clone(), CircleTree::MAX_DEPTH).is_ok());
    let message = DepthError { depth: 0 }.to_string();
    assert!(
        message.contains("depth 0") && message.contains("allowed 1 to"),
        "{message}"
    );
}

/// Whether the leaf circle of centre `c` and radius `leaf` touches the disc, with the touching
/// band of ±1e-9 m left undecided (`None`).
fn brute_touch(c: Point2<f64>, leaf: f64, disc: &Circle) -> Option<bool> {
    let gap = (c - disc.center).norm() - leaf - disc.radius;
    if gap.abs() < 1e-9 {
        None
    } else {
        Some(gap < 0.0)
    }
}

#[test]
fn the_tree_says_collides_exactly_when_a_hand_built_leaf_touches() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x1eaf);
    let mut decided = [0usize; 2];
    for _ in 0..4000 {
        let length = rng.random_range(0.05..1.0);
        let r = if rng.random_bool(0.5) {
            0.0
        } else {
            rng.random_range(0.0..0.03)
        };
        let disc = Circle::new(
            p(rng.random_range(-0.5..1.5), rng.random_range(-0.6..0.6)),
            rng.random_range(0.01..0.4),
        )
        .expect("disc");
        let depth = rng.random_range(1..=6u32);
        let angle: f64 = rng.random_range(-3.2..3.2);
        let (a, b) = (p(0.0, 0.0), p(length * angle.cos(), length * angle.sin()));
        let w = world(length, r, vec![Obstacle::Circle(disc)]);
        let tree = CircleTree::new(w, depth).expect("depth");
        // The leaves by hand: 2^(d-1) equal sub-segments, each the diameter of a circle, grown
        // by the link radius.
        let n = 1u32 << (depth - 1);
        let half = length / f64::from(2 * n);
        let mut verdict = Some(false);
        for i in 0..n {
            let t = f64::from(2 * i + 1) / f64::from(2 * n);
            let c = a + (b - a) * t;
            match brute_touch(c, half + r, &disc) {
                Some(true) => {
                    verdict = Some(true);
                    break;
                }
                Some(false) => {}
                None => verdict = None,
            }
        }
        let Some(expected) = verdict else { continue };
        decided[usize::from(expected)] += 1;
        assert_eq!(
            tree.link_hits(a, b, 0),
            expected,
            "depth {depth}, link {a} to {b}, radius {r}, disc {disc:?}"
        );
        assert_eq!(tree.collides(&[angle]), expected);
    }
    // Both verdicts were exercised many times.
    assert!(decided[0] > 500 && decided[1] > 500, "{decided:?}");
}
