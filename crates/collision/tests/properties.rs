//! Property tests over random arms, obstacles and configurations: the circle tree against the
//! parry oracle (no false negatives; free beyond its margin; exactly its leaf definition), and the
//! exact back end against parry (same verdicts, same contacts, same clearances to 1e-9 m).

use cspace_arm::{AngleConvention, PlanarArm};
use cspace_collision::geometry::{
    segment_point_distance, segment_segment_distance, segments_intersect,
};
use cspace_collision::{
    Circle, CircleTree, CollisionChecker, Exact, Hit, Obstacle, Parry, Polygon, World,
};
use nalgebra::Point2;
use proptest::prelude::*;
use proptest::test_runner::{Config as ProptestConfig, RngSeed};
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

fn circle() -> impl Strategy<Value = Obstacle> {
    (-0.1..1.1f64, -0.1..1.1f64, 0.01..0.2f64).prop_map(|(x, y, r)| {
        Obstacle::Circle(Circle::new(Point2::new(x, y), r).expect("valid disc"))
    })
}

/// A star-shaped polygon around a centre: vertex `k` at angle `2π(k + u_k)/n` (`u_k ∈ [0.1,
/// 0.9]`) and distance `ρ_k`; for `n ≥ 4` every angular gap is below π, so the centre sees the
/// whole boundary and the polygon is simple. Often non-convex.
fn star() -> impl Strategy<Value = Obstacle> {
    (
        -0.1..1.1f64,
        -0.1..1.1f64,
        prop::collection::vec((0.1..0.9f64, 0.02..0.25f64), 3..10),
    )
        .prop_filter_map("degenerate polygon", |(x, y, spokes)| {
            let n = spokes.len() as f64;
            let vertices = spokes
                .iter()
                .enumerate()
                .map(|(k, &(u, rho))| {
                    let a = TAU * (k as f64 + u) / n;
                    Point2::new(x + rho * a.cos(), y + rho * a.sin())
                })
                .collect();
            Polygon::new(vertices).ok().map(Obstacle::Polygon)
        })
}

#[derive(Debug, Clone)]
struct Case {
    world: World,
    depth: u32,
    configurations: Vec<Vec<f64>>,
}

fn case() -> impl Strategy<Value = Case> {
    (1usize..=7)
        .prop_flat_map(|n| {
            (
                (0.3..0.7f64, 0.3..0.7f64),
                prop::collection::vec(0.03..0.3f64, n),
                prop_oneof![Just(0.0), 0.001..0.03f64],
                any::<bool>(),
                any::<bool>(),
                prop::collection::vec(prop_oneof![circle(), star()], 1..7),
                1u32..=7,
                prop::collection::vec(prop::collection::vec(-PI..PI, n), 6),
            )
        })
        .prop_map(
            |(base, links, radius, absolute, self_collision, obstacles, depth, configurations)| {
                let arm = PlanarArm::new(Point2::new(base.0, base.1), links)
                    .expect("valid arm")
                    .with_link_radius(radius)
                    .expect("valid radius")
                    .with_convention(if absolute {
                        AngleConvention::Absolute
                    } else {
                        AngleConvention::Relative
                    });
                Case {
                    world: World::new(arm, obstacles).with_self_collision(self_collision),
                    depth,
                    configurations,
                }
            },
        )
}

/// Distance from the capsule `[a, b]` of radius `r` to a solid polygon, by brute force over
/// its edges (independent of parry and of the convex decomposition).
fn brute_polygon_distance(a: Point2<f64>, b: Point2<f64>, r: f64, p: &Polygon) -> f64 {
    let v = p.vertices();
    let n = v.len();
    if p.contains(a) || p.contains(b) {
        return 0.0;
    }
    let mut best = f64::INFINITY;
    for i in 0..n {
        let (c, d) = (v[i], v[(i + 1) % n]);
        if segments_intersect(a, b, c, d) {
            return 0.0;
        }
        best = best.min(segment_segment_distance(a, b, c, d));
    }
    (best - r).max(0.0)
}

fn brute_obstacle_distance(a: Point2<f64>, b: Point2<f64>, r: f64, o: &Obstacle) -> f64 {
    match o {
        Obstacle::Circle(c) => (segment_point_distance(a, b, c.center) - c.radius - r).max(0.0),
        Obstacle::Polygon(p) => brute_polygon_distance(a, b, r, p),
        Obstacle::Points(s) => s
            .points()
            .iter()
            .map(|&c| (segment_point_distance(a, b, c) - s.radius() - r).max(0.0))
            .fold(f64::INFINITY, f64::min),
    }
}

proptest! {
    #![proptest_config(config(3000, 0x5eed_c011))]

    /// The tree never reports free where parry finds a contact, per link-obstacle pair and per
    /// configuration; beyond its margin it reports free; and it is exactly "some leaf touches".
    #[test]
    fn tree_is_conservative_and_tight(case in case()) {
        let Case { world, depth, configurations } = case;
        let tree = CircleTree::new(world.clone(), depth).expect("depth in range");
        let default_tree = CircleTree::with_default_depth(world.clone());
        let parry = Parry::new(world.clone());
        let arm = world.arm();
        for q in &configurations {
            for link in arm.link_poses(q) {
                let length = arm.links()[link.index];
                for o in 0..world.obstacles().len() {
                    let truth = parry.link_hits(link.start, link.end, o);
                    let d = parry.link_distance(link.start, link.end, o);
                    for t in [&tree, &default_tree] {
                        let hit = t.link_hits(link.start, link.end, o);
                        prop_assert!(!truth || hit, "tree false negative: link {} obstacle {o} q {q:?}", link.index);
                        if d > t.margin(length) + TOL {
                            prop_assert!(!hit, "tree hit at distance {d} > margin {}", t.margin(length));
                        }
                    }
                }
                // Exactly the definition: the link hits iff some leaf circle touches (`circles`
                // flags a leaf touching any obstacle).
                let leaves = tree.circles(link.start, link.end, tree.depth());
                prop_assert_eq!(leaves.len(), 1usize << (tree.depth() - 1));
                prop_assert_eq!(
                    leaves.iter().any(|c| c.hit),
                    tree.link_collides(link.start, link.end)
                );
            }
            let truth = parry.report(q);
            for t in [&tree, &default_tree] {
                let report = t.report(q);
                prop_assert_eq!(report.clearance, None);
                prop_assert_eq!(t.collides(q), report.collides());
                for c in &truth.contacts {
                    prop_assert!(report.contacts.contains(c), "tree misses {c:?} at {q:?}");
                }
                // Self-collision pairs beyond both margins are free.
                if world.self_collision() {
                    let poses: Vec<_> = arm.link_poses(q).collect();
                    for c in &report.contacts {
                        if let Hit::Link(j) = c.with {
                            let (a, b) = (poses[c.link], poses[j]);
                            let d = parry.links_distance((a.start, a.end), (b.start, b.end));
                            let m = t.margin(arm.links()[c.link]) + t.margin(arm.links()[j]);
                            prop_assert!(d <= m + TOL, "self hit {c:?} at distance {d} > {m}");
                        }
                    }
                }
            }
        }
    }

    /// Exact and parry agree on every verdict, every contact and the clearance (1e-9 m), and
    /// both agree with a brute-force distance that uses neither parry nor the decomposition.
    #[test]
    fn exact_matches_parry(case in case()) {
        let Case { world, configurations, .. } = case;
        let exact = Exact::new(world.clone());
        let parry = Parry::new(world.clone());
        let arm = world.arm();
        let r = arm.link_radius();
        let mut per_link = vec![0.0; arm.dof()];
        for q in &configurations {
            prop_assert_eq!(exact.collides(q), parry.collides(q));
            let (e, p) = (exact.report(q), parry.report(q));
            prop_assert_eq!(&e.contacts, &p.contacts);
            prop_assert_eq!(e.collides(), exact.collides(q));
            let (ec, pc) = (e.clearance.expect("exact clearance"), p.clearance.expect("parry clearance"));
            prop_assert!((ec - pc).abs() <= TOL, "clearance exact {ec} parry {pc}");
            prop_assert_eq!(ec == 0.0, e.collides());
            exact.link_clearances_into(q, &mut per_link);
            let min = per_link.iter().copied().fold(f64::INFINITY, f64::min);
            prop_assert!((min - ec).abs() <= TOL);
            for link in arm.link_poses(q) {
                let mut best = f64::INFINITY;
                for (o, obstacle) in world.obstacles().iter().enumerate() {
                    let hit = exact.link_hits(link.start, link.end, o);
                    prop_assert_eq!(hit, parry.link_hits(link.start, link.end, o));
                    let d = parry.link_distance(link.start, link.end, o);
                    let brute = brute_obstacle_distance(link.start, link.end, r, obstacle);
                    prop_assert!((d - brute).abs() <= TOL, "parry {d} brute {brute} for {obstacle:?}");
                    prop_assert_eq!(hit, d == 0.0);
                    best = best.min(d);
                }
                if !world.self_collision() {
                    prop_assert!((per_link[link.index] - best).abs() <= TOL);
                }
            }
        }
    }
}

/// The generator really exercises every outcome the properties talk about: contacts, free
/// configurations, and tree false positives inside the margin (otherwise the properties above
/// would hold vacuously).
#[test]
fn random_cases_cover_every_outcome() {
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::new(config(500, 0x0c0e_7a6e));
    let (mut contacts, mut free, mut near_misses, mut polygon_contacts) = (0, 0, 0, 0);
    for _ in 0..500 {
        let Case {
            world,
            configurations,
            ..
        } = case().new_tree(&mut runner).expect("a case").current();
        let tree = CircleTree::with_default_depth(world.clone());
        let parry = Parry::new(world.clone());
        for q in &configurations {
            for link in world.arm().link_poses(q) {
                for (o, obstacle) in world.obstacles().iter().enumerate() {
                    let truth = parry.link_hits(link.start, link.end, o);
                    let hit = tree.link_hits(link.start, link.end, o);
                    match (truth, hit) {
                        (true, _) => {
                            contacts += 1;
                            polygon_contacts +=
                                usize::from(matches!(obstacle, Obstacle::Polygon(_)));
                        }
                        (false, true) => near_misses += 1,
                        (false, false) => free += 1,
                    }
                }
            }
        }
    }
    eprintln!(
        "contacts {contacts} (polygons {polygon_contacts}), tree near misses {near_misses}, free {free}"
    );
    assert!(
        contacts > 500 && polygon_contacts > 200,
        "{contacts} {polygon_contacts}"
    );
    assert!(near_misses > 50, "{near_misses}");
    assert!(free > 5000, "{free}");
}
