//! The properties of `properties.rs` on generated scenes of 1 000 and 10 000 obstacles, where
//! every back end answers through the broad phase's hierarchy: the answers must be those of
//! testing every obstacle one by one (brute force over the per-pair primitives, which do not use
//! the broad phase), and exact and parry must still agree with each other.

use cspace_arm::{AngleConvention, PlanarArm};
use cspace_collision::{
    BroadPhase, Circle, CircleTree, CollisionChecker, Contact, Exact, Hit, Obstacle, Parry,
    Polygon, World,
};
use nalgebra::Point2;
use proptest::prelude::*;
use proptest::test_runner::{Config as ProptestConfig, RngSeed};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{PI, TAU};

const TOL: f64 = 1e-9;

fn config(cases: u32, seed: u64) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// The size of the obstacles of an `n`-obstacle scene (and of the links' radii).
fn obstacle_size(n: usize) -> f64 {
    0.03 / (n as f64).sqrt()
}

/// `n` small obstacles over `[-0.1, 1.1]²`: discs, and every fourth a star-shaped polygon
/// (often non-convex), sizes scaled so that the scene is neither empty nor solid.
fn obstacles(n: usize, seed: u64) -> Vec<Obstacle> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let size = obstacle_size(n);
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let c = Point2::new(rng.random_range(-0.1..1.1), rng.random_range(-0.1..1.1));
        if out.len() % 4 == 3 {
            let spokes = rng.random_range(4..9);
            let vertices = (0..spokes)
                .map(|k| {
                    let a = TAU * (k as f64 + rng.random_range(0.1..0.9)) / spokes as f64;
                    let rho = size * rng.random_range(0.3..1.5);
                    Point2::new(c.x + rho * a.cos(), c.y + rho * a.sin())
                })
                .collect();
            if let Ok(p) = Polygon::new(vertices) {
                out.push(Obstacle::Polygon(p));
            }
        } else {
            let r = size * rng.random_range(0.2..1.0);
            out.push(Obstacle::Circle(Circle::new(c, r).expect("disc")));
        }
    }
    out
}

#[derive(Debug, Clone)]
struct Case {
    world: World,
    depth: u32,
    configurations: Vec<Vec<f64>>,
}

fn case(n: usize) -> impl Strategy<Value = Case> {
    (1usize..=4)
        .prop_flat_map(|links| {
            (
                (0.3..0.7f64, 0.3..0.7f64),
                prop::collection::vec(0.05..0.35f64, links),
                prop_oneof![Just(0.0), 0.1..1.0f64],
                any::<bool>(),
                any::<bool>(),
                any::<u64>(),
                1u32..=7,
                prop::collection::vec(prop::collection::vec(-PI..PI, links), 8),
            )
        })
        .prop_map(
            move |(base, links, radius, absolute, self_collision, seed, depth, configurations)| {
                let arm = PlanarArm::new(Point2::new(base.0, base.1), links)
                    .expect("valid arm")
                    .with_link_radius(radius * obstacle_size(n))
                    .expect("valid radius")
                    .with_convention(if absolute {
                        AngleConvention::Absolute
                    } else {
                        AngleConvention::Relative
                    });
                Case {
                    world: World::new(arm, obstacles(n, seed)).with_self_collision(self_collision),
                    depth,
                    configurations,
                }
            },
        )
}

/// Every link-obstacle contact at `q` by the per-pair primitive over every obstacle, sorted,
/// without self-collision pairs.
fn brute_contacts(checker: &dyn CollisionChecker, q: &[f64]) -> Vec<Contact> {
    let world = checker.world();
    let mut out = Vec::new();
    for link in world.arm().link_poses(q) {
        for o in 0..world.obstacles().len() {
            if checker.link_hits(link.start, link.end, o) {
                out.push(Contact {
                    link: link.index,
                    with: Hit::Obstacle(o),
                });
            }
        }
    }
    out
}

fn obstacle_contacts(contacts: &[Contact]) -> Vec<Contact> {
    contacts
        .iter()
        .copied()
        .filter(|c| matches!(c.with, Hit::Obstacle(_)))
        .collect()
}

/// Checks every property on one case; returns how many configurations collide.
fn check_case(case: &Case) -> Result<usize, TestCaseError> {
    let Case {
        world,
        depth,
        configurations,
    } = case;
    prop_assert!(world.broad_phase().uses_hierarchy());
    let tree = CircleTree::new(world.clone(), *depth).expect("depth in range");
    let exact = Exact::new(world.clone());
    let parry = Parry::new(world.clone());
    let arm = world.arm();
    let mut per_link = vec![0.0; arm.dof()];
    let mut colliding = 0;
    for q in configurations {
        let truth = brute_contacts(&parry, q);
        // Exact and parry: same verdicts, same contacts as every pair tested one by one.
        let (e, p) = (exact.report(q), parry.report(q));
        prop_assert_eq!(&e.contacts, &p.contacts);
        prop_assert_eq!(obstacle_contacts(&p.contacts), truth.clone());
        prop_assert_eq!(brute_contacts(&exact, q), truth.clone());
        prop_assert_eq!(exact.collides(q), parry.collides(q));
        prop_assert_eq!(exact.collides(q), e.collides());
        colliding += usize::from(e.collides());
        // Clearances: the nearest obstacle found through the hierarchy is the nearest of all.
        let (ec, pc) = (e.clearance.expect("exact"), p.clearance.expect("parry"));
        prop_assert!((ec - pc).abs() <= TOL, "clearance exact {ec} parry {pc}");
        exact.link_clearances_into(q, &mut per_link);
        for link in arm.link_poses(q) {
            let brute = (0..world.obstacles().len())
                .map(|o| parry.link_distance(link.start, link.end, o))
                .fold(f64::INFINITY, f64::min);
            if !world.self_collision() {
                prop_assert!(
                    (per_link[link.index] - brute).abs() <= TOL,
                    "link {} clearance {} brute {brute}",
                    link.index,
                    per_link[link.index]
                );
            } else {
                prop_assert!(per_link[link.index] <= brute + TOL);
            }
            // Per link: the link-level query through the broad phase is the brute-force any.
            for b in [&tree as &dyn CollisionChecker, &exact, &parry] {
                let any =
                    (0..world.obstacles().len()).any(|o| b.link_hits(link.start, link.end, o));
                prop_assert_eq!(b.link_collides(link.start, link.end), any, "{}", b.name());
            }
        }
        if !world.self_collision() {
            let brute = arm
                .link_poses(q)
                .map(|l| {
                    (0..world.obstacles().len())
                        .map(|o| parry.link_distance(l.start, l.end, o))
                        .fold(f64::INFINITY, f64::min)
                })
                .fold(f64::INFINITY, f64::min);
            prop_assert!((ec - brute).abs() <= TOL, "clearance {ec} brute {brute}");
        }
        // The tree: exactly its own per-pair answers, which include every true contact.
        let t = tree.report(q);
        let tree_pairs = brute_contacts(&tree, q);
        prop_assert_eq!(obstacle_contacts(&t.contacts), tree_pairs.clone());
        prop_assert_eq!(tree.collides(q), t.collides());
        for c in &truth {
            prop_assert!(tree_pairs.contains(c), "tree misses {c:?} at {q:?}");
        }
    }
    Ok(colliding)
}

proptest! {
    #![proptest_config(config(12, 0x0b1c_1000))]

    /// 1 000 obstacles: every back end's answers through the hierarchy are the brute-force ones.
    #[test]
    fn thousand_obstacles_same_answers(case in case(1_000)) {
        check_case(&case)?;
    }
}

proptest! {
    #![proptest_config(config(4, 0x0b1c_10000))]

    /// 10 000 obstacles, the same properties.
    #[test]
    fn ten_thousand_obstacles_same_answers(case in case(10_000)) {
        check_case(&case)?;
    }
}

/// The generated scenes exercise both outcomes (otherwise the properties would hold
/// vacuously): some configurations collide, some are free.
#[test]
fn generated_scenes_have_contacts_and_free_configurations() {
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::new(config(6, 0x0c0e_0b1c));
    let (mut colliding, mut total) = (0, 0);
    for _ in 0..6 {
        let case = case(1_000).new_tree(&mut runner).expect("a case").current();
        colliding += check_case(&case).expect("properties hold");
        total += case.configurations.len();
    }
    assert!(
        colliding > 5 && colliding < total - 5,
        "{colliding} of {total}"
    );
}

/// The broad phase itself: a segment visits a superset of the obstacles it touches, a disc
/// query returns every box within reach, and the nearest search finds the true minimum, on a
/// scene of 10 000 discs.
#[test]
fn broad_phase_queries_are_supersets_and_minima() {
    let obstacles = obstacles(10_000, 99);
    let broad = BroadPhase::new(Point2::new(0.5, 0.5), &obstacles);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let dist = |o: usize, a: Point2<f64>, b: Point2<f64>, r: f64| -> f64 {
        let arm = PlanarArm::new(a, vec![(b - a).norm().max(1e-9)])
            .expect("arm")
            .with_link_radius(r)
            .expect("radius");
        Parry::new(World::new(arm, vec![obstacles[o].clone()])).link_distance(a, b, 0)
    };
    let mut near = Vec::new();
    for _ in 0..40 {
        let a = Point2::new(rng.random_range(0.0..1.0), rng.random_range(0.0..1.0));
        let b = Point2::new(rng.random_range(0.0..1.0), rng.random_range(0.0..1.0));
        let r = rng.random_range(0.0..0.01);
        let mut visited = vec![false; obstacles.len()];
        broad.for_each_near_segment(a, b, r, |o| {
            assert!(!visited[o], "obstacle {o} visited twice");
            visited[o] = true;
            false
        });
        let mut best = f64::INFINITY;
        for (o, &seen) in visited.iter().enumerate() {
            let d = dist(o, a, b, r);
            best = best.min(d);
            if d == 0.0 {
                assert!(seen, "obstacle {o} touches the segment but was not visited");
            }
        }
        assert!(visited.iter().filter(|&&v| v).count() < obstacles.len() / 10);
        let nearest = broad.nearest_to_segment(a, b, r, |o, _| dist(o, a, b, r));
        assert!(
            (nearest - best).abs() <= TOL,
            "nearest {nearest} brute {best}"
        );
        broad.near_disc(a, 0.05, &mut near);
        for (o, ob) in obstacles.iter().enumerate() {
            let (lo, hi) = ob.bounding_box();
            let d = ((lo.x - a.x).max(a.x - hi.x).max(0.0))
                .hypot((lo.y - a.y).max(a.y - hi.y).max(0.0));
            if d <= 0.05 {
                assert!(
                    near.binary_search(&o).is_ok(),
                    "obstacle {o} at {d} missing"
                );
            }
        }
    }
}
