//! Hand-made edge cases, each checked on all three back ends.

use cspace_arm::{AngleConvention, PlanarArm};
use cspace_collision::{
    Backend, Circle, CircleTree, CollisionChecker, Contact, Exact, Hit, Obstacle, Parry, Polygon,
    World,
};
use nalgebra::Point2;
use std::f64::consts::{FRAC_PI_2, PI};

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

fn disc(x: f64, y: f64, r: f64) -> Obstacle {
    Obstacle::Circle(Circle::new(p(x, y), r).expect("valid disc"))
}

fn polygon(v: &[(f64, f64)]) -> Obstacle {
    Obstacle::Polygon(Polygon::new(v.iter().map(|&(x, y)| p(x, y)).collect()).expect("valid"))
}

/// One link of length `length` from the origin (absolute angle = its direction).
fn one_link(length: f64, radius: f64, obstacles: Vec<Obstacle>) -> World {
    let arm = PlanarArm::new(p(0.0, 0.0), vec![length])
        .expect("arm")
        .with_link_radius(radius)
        .expect("radius");
    World::new(arm, obstacles)
}

fn backends(world: &World) -> [Box<dyn CollisionChecker>; 3] {
    Backend::ALL.map(|b| b.build(world.clone()))
}

/// Every back end reports exactly `contacts` at `q`, and the exact ones the given clearance.
fn assert_all(world: &World, q: &[f64], contacts: &[Contact], clearance: f64) {
    for b in backends(world) {
        let report = b.report(q);
        assert_eq!(report.contacts, contacts, "{} at {q:?}", b.name());
        assert_eq!(b.collides(q), !contacts.is_empty(), "{}", b.name());
        if let Some(c) = report.clearance {
            assert!(
                c == clearance || (c - clearance).abs() <= 1e-12,
                "{} clearance {c}, expected {clearance}",
                b.name()
            );
        }
    }
}

fn hits(link: usize, obstacle: usize) -> Contact {
    Contact {
        link,
        with: Hit::Obstacle(obstacle),
    }
}

#[test]
fn tangent_contact_counts_and_a_hair_off_is_free_except_for_the_tree() {
    // The link along +x from 0 to 2, the unit disc about (1, 1) touches it at (1, 0).
    let world = one_link(2.0, 0.0, vec![disc(1.0, 1.0, 1.0)]);
    assert_all(&world, &[0.0], &[hits(0, 0)], 0.0);
    // 1 µm above: free and 1 µm of clearance for the exact back ends; the tree (margin 2/16 m)
    // reports the near miss, as documented.
    let world = one_link(2.0, 0.0, vec![disc(1.0, 1.0 + 1e-6, 1.0)]);
    let exact = Exact::new(world.clone());
    let parry = Parry::new(world.clone());
    let tree = CircleTree::with_default_depth(world.clone());
    assert!(!exact.collides(&[0.0]) && !parry.collides(&[0.0]));
    assert!((exact.clearance(&[0.0]) - 1e-6).abs() < 1e-12);
    assert!((parry.clearance(&[0.0]) - 1e-6).abs() < 1e-12);
    assert!(tree.collides(&[0.0]));
    assert!(tree.margin(2.0) > 1e-6);
    // A tangent point exactly at a leaf boundary (the link's midpoint) is found too.
    let world = one_link(2.0, 0.0, vec![disc(1.0, -0.5, 0.5)]);
    assert_all(&world, &[0.0], &[hits(0, 0)], 0.0);
}

#[test]
fn link_endpoint_exactly_on_an_obstacle() {
    // Radially outward: the circle and the link meet only at the link's end (1, 0).
    let world = one_link(1.0, 0.0, vec![disc(1.5, 0.0, 0.5)]);
    assert_all(&world, &[0.0], &[hits(0, 0)], 0.0);
    // The end on a polygon's edge.
    let world = one_link(
        1.0,
        0.0,
        vec![polygon(&[(1.0, -0.5), (2.0, -0.5), (2.0, 0.5), (1.0, 0.5)])],
    );
    assert_all(&world, &[0.0], &[hits(0, 0)], 0.0);
    // The end on a polygon's vertex, the link along the diagonal towards it.
    let world = one_link(
        2f64.sqrt(),
        0.0,
        vec![polygon(&[(1.0, 1.0), (2.0, 1.0), (2.0, 2.0), (1.0, 2.0)])],
    );
    assert_all(&world, &[PI / 4.0], &[hits(0, 0)], 0.0);
}

#[test]
fn link_wholly_inside_a_polygon() {
    // No edge crossing: the solid counts, not its boundary.
    let world = one_link(
        1.0,
        0.0,
        vec![polygon(&[
            (-1.0, -1.0),
            (3.0, -1.0),
            (3.0, 1.0),
            (-1.0, 1.0),
        ])],
    );
    assert_all(&world, &[0.0], &[hits(0, 0)], 0.0);
    assert_all(&world, &[2.0], &[hits(0, 0)], 0.0);
    // Inside a non-convex (L-shaped) polygon, across the diagonal between its convex parts.
    let l_shape = polygon(&[
        (-0.5, -0.5),
        (2.0, -0.5),
        (2.0, 0.5),
        (0.5, 0.5),
        (0.5, 2.0),
        (-0.5, 2.0),
    ]);
    let world = one_link(1.2, 0.0, vec![l_shape]);
    if let Obstacle::Polygon(poly) = &world.obstacles()[0] {
        assert!(poly.convex_parts().len() >= 2);
    }
    for q in [0.0, FRAC_PI_2, PI / 4.0] {
        assert_all(&world, &[q], &[hits(0, 0)], 0.0);
    }
}

#[test]
fn zero_clearance_polygon_vertex() {
    // A triangle whose apex touches the link's interior.
    let tri = |lift: f64| polygon(&[(0.5, lift), (0.7, 0.5), (0.3, 0.5)]);
    let world = one_link(1.0, 0.0, vec![tri(0.0)]);
    assert_all(&world, &[0.0], &[hits(0, 0)], 0.0);
    // Lifted by 0.1 µm: free for the exact back ends, a near miss for the tree.
    let world = one_link(1.0, 0.0, vec![tri(1e-7)]);
    let exact = Exact::new(world.clone());
    assert!(!exact.collides(&[0.0]) && !Parry::new(world.clone()).collides(&[0.0]));
    assert!((exact.clearance(&[0.0]) - 1e-7).abs() < 1e-12);
    assert!(
        CircleTree::new(world.clone(), 5)
            .expect("depth 5")
            .collides(&[0.0])
    );
    // Far enough (beyond the default tree's 1/16 m margin): free everywhere.
    let world = one_link(1.0, 0.0, vec![tri(0.07)]);
    assert_all(&world, &[0.0], &[], 0.07);
}

#[test]
fn non_convex_notch_is_not_its_hull() {
    // A "W"-free notch: the V above vertex (2, 1) is outside the polygon.
    let notch = polygon(&[(0.0, 0.0), (4.0, 0.0), (4.0, 3.0), (2.0, 1.0), (0.0, 3.0)]);
    // A vertical link from (2, 1.5) up, through the notch: clearance to the notch's walls.
    let arm = PlanarArm::new(p(2.0, 1.5), vec![3.5]).expect("arm");
    let world = World::new(arm, vec![notch.clone()]);
    let wall = 0.5 / 2f64.sqrt();
    assert_all(&world, &[FRAC_PI_2], &[], wall);
    // A horizontal link across the notch at y = 2.5 from x = 1 to 3 (the hull contains it).
    let arm = PlanarArm::new(p(1.0, 2.5), vec![2.0]).expect("arm");
    let world = World::new(arm, vec![notch.clone()]);
    assert_all(&world, &[0.0], &[], wall);
    // Longer, it reaches into the walls.
    let arm = PlanarArm::new(p(0.2, 2.5), vec![3.6]).expect("arm");
    let world = World::new(arm, vec![notch]);
    assert_all(&world, &[0.0], &[hits(0, 0)], 0.0);
}

#[test]
fn self_collision_on_and_off() {
    // Three unit links folded so that link 2 crosses link 0.
    let arm = PlanarArm::new(p(0.0, 0.0), vec![1.0, 1.0, 1.0]).expect("arm");
    let q = [0.0, 2.5, 2.5];
    let off = World::new(arm.clone(), vec![]);
    assert_all(&off, &q, &[], f64::INFINITY);
    let on = off.clone().with_self_collision(true);
    let pair = [
        Contact {
            link: 0,
            with: Hit::Link(2),
        },
        Contact {
            link: 2,
            with: Hit::Link(0),
        },
    ];
    assert_all(&on, &q, &pair, 0.0);
    // Adjacent links never count, even folded back onto each other.
    let two = World::new(
        PlanarArm::new(p(0.0, 0.0), vec![1.0, 1.0]).expect("arm"),
        vec![],
    )
    .with_self_collision(true);
    assert_all(&two, &[0.0, PI], &[], f64::INFINITY);
    // Unfolded: free with the distance between links 0 and 2 as the clearance.
    let straight = [0.0, FRAC_PI_2, FRAC_PI_2];
    // Link 0 (0,0)-(1,0), link 2 from (1,1) to (0,1): 1 m apart.
    assert_all(&on, &straight, &[], 1.0);
}

#[test]
fn capsule_links() {
    // Radius 0.1 around (0,0)-(1,0).
    let world = one_link(1.0, 0.1, vec![disc(0.5, 0.3, 0.2)]);
    assert_all(&world, &[0.0], &[hits(0, 0)], 0.0); // exactly tangent: 0.3 = 0.1 + 0.2
    let world = one_link(1.0, 0.1, vec![disc(0.5, 0.31, 0.2)]);
    let exact = Exact::new(world.clone());
    assert!(!exact.collides(&[0.0]));
    assert!((exact.clearance(&[0.0]) - 0.01).abs() < 1e-12);
    // A rounded end cap touching a disc beyond the link's end.
    let world = one_link(1.0, 0.1, vec![disc(1.3, 0.0, 0.2)]);
    assert_all(&world, &[0.0], &[hits(0, 0)], 0.0);
    // A square 0.07 above the capsule: free everywhere (default tree margin 1/16 < 0.07).
    let world = one_link(
        1.0,
        0.1,
        vec![polygon(&[(0.2, 0.17), (0.8, 0.17), (0.8, 0.5), (0.2, 0.5)])],
    );
    assert_all(&world, &[0.0], &[], 0.07);
    // Lowered to touch the capsule's side.
    let world = one_link(
        1.0,
        0.1,
        vec![polygon(&[(0.2, 0.1), (0.8, 0.1), (0.8, 0.5), (0.2, 0.5)])],
    );
    assert_all(&world, &[0.0], &[hits(0, 0)], 0.0);
    // Capsule self-collision: links 0 and 2 parallel, 0.2 apart = twice the radius.
    let arm = PlanarArm::new(p(0.0, 0.0), vec![1.0, 0.2, 1.0])
        .expect("arm")
        .with_link_radius(0.1)
        .expect("radius")
        .with_convention(AngleConvention::Absolute);
    let world = World::new(arm, vec![]).with_self_collision(true);
    let pair = [
        Contact {
            link: 0,
            with: Hit::Link(2),
        },
        Contact {
            link: 2,
            with: Hit::Link(0),
        },
    ];
    assert_all(&world, &[0.0, FRAC_PI_2, PI], &pair, 0.0);
}

#[test]
fn seed_scene_start_and_goal() {
    // The original study's scene: straight up and straight left are both free.
    let arm = PlanarArm::new(p(0.5, 0.5), vec![0.25, 0.25])
        .expect("arm")
        .with_convention(AngleConvention::Absolute);
    let world = World::new(
        arm,
        vec![
            disc(0.1913, 0.6968, 0.0940),
            disc(0.3439, 0.2629, 0.0619),
            disc(0.8486, 0.5216, 0.1002),
        ],
    );
    for b in backends(&world) {
        assert!(!b.collides(&[FRAC_PI_2, FRAC_PI_2]), "{}", b.name());
        assert!(!b.collides(&[PI, PI]), "{}", b.name());
        // Straight right: the outer link runs through the third disc; the inner link ends
        // 0.7 mm short of it, inside the tree's margin (0.25/32 m), so the tree may add it.
        let contacts = b.report(&[0.0, 0.0]).contacts;
        assert!(contacts.contains(&hits(1, 2)), "{}", b.name());
        let expected: &[Contact] = if b.verdicts() != cspace_collision::Verdicts::Exact {
            &contacts
        } else {
            &[hits(1, 2)]
        };
        assert_eq!(contacts, expected, "{}", b.name());
    }
}

#[test]
fn tree_circles_nest_and_cover_the_link() {
    let world = one_link(1.0, 0.05, vec![disc(0.95, 0.2, 0.16)]);
    let tree = CircleTree::new(world, 5).expect("depth 5");
    let (a, b) = (p(0.0, 0.0), p(1.0, 0.0));
    let root = tree.circles(a, b, 1);
    assert_eq!(root.len(), 1);
    assert!((root[0].center - p(0.5, 0.0)).norm() < 1e-15);
    assert!((root[0].radius - 0.55).abs() < 1e-15);
    assert!(root[0].hit);
    assert_eq!(root[0].level, 1);
    for level in 2..=5 {
        let parents = tree.circles(a, b, level - 1);
        let children = tree.circles(a, b, level);
        assert_eq!(children.len(), 1 << (level - 1));
        for (i, c) in children.iter().enumerate() {
            assert_eq!(c.level, level);
            let parent = parents[i / 2];
            // Nested (the link radius grows both alike, so compare the bare diameters).
            let inner = c.radius - 0.05;
            let outer = parent.radius - 0.05;
            assert!((c.center - parent.center).norm() + inner <= outer + 1e-15);
            // A touching child has a touching parent.
            assert!(!c.hit || parent.hit);
        }
    }
    // Levels beyond the depth are clamped to the leaves.
    assert_eq!(tree.circles(a, b, 9).len(), 16);
    // Only the last leaves touch the disc near the link's end.
    let leaves = tree.circles(a, b, 5);
    assert!(!leaves[0].hit && leaves[15].hit);
    // Depth 1: the root is the leaf.
    let root_only = CircleTree::new(tree.world().clone(), 1).expect("depth 1");
    assert!(root_only.link_hits(a, b, 0));
    assert!((root_only.margin(1.0) - 0.5).abs() < 1e-9);
}

/// Mutation testing (docs/mutants.md): the exact back end's box pre-filter of self-collision
/// pairs must not drop a pair whose boxes, grown by the two radii, just touch. Links 0 and 2
/// lie on the x axis (directions 0 and π: their x coordinates are exact), link 2 ends
/// 2 r left of link 0's start, so the capsules are tangent: a contact, the boxes' x-extents
/// exactly meeting (`>` → `==` in the box test would skip the pair).
#[test]
fn tangent_self_contact_at_the_box_edge_counts() {
    let arm = PlanarArm::new(p(0.0, 0.0), vec![1.0, 1.25, 1.0])
        .expect("arm")
        .with_link_radius(0.125)
        .expect("radius")
        .with_convention(AngleConvention::Absolute);
    let world = World::new(arm, vec![]).with_self_collision(true);
    let exact = Exact::new(world.clone());
    let q = [0.0, PI, PI];
    assert!(exact.collides(&q), "tangent capsules touch");
    assert_eq!(
        exact.report(&q).contacts,
        [
            Contact {
                link: 0,
                with: Hit::Link(2)
            },
            Contact {
                link: 2,
                with: Hit::Link(0)
            }
        ]
    );
    // A hair further apart (link 1 longer by 1e-9): free.
    let arm = PlanarArm::new(p(0.0, 0.0), vec![1.0, 1.25 + 1e-9, 1.0])
        .expect("arm")
        .with_link_radius(0.125)
        .expect("radius")
        .with_convention(AngleConvention::Absolute);
    let apart = Exact::new(World::new(arm, vec![]).with_self_collision(true));
    assert!(!apart.collides(&q));
}

/// Two links whose bounding boxes overlap but whose segments are 0.42 m apart (link 0 along the
/// diagonal, link 2 parallel to it below, folded back by link 1): far beyond the tree's
/// margins, so the tree must not report them touching. Mutation testing found the reach of the
/// joint descent (`2ρ + slack`) unpinned: grown by 2 m it passed every test, because the
/// random cases' boxes rarely overlap at such a distance.
#[test]
fn links_with_overlapping_boxes_far_apart_do_not_touch() {
    let s = 2f64.sqrt();
    let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![s, 0.6, 0.4 * s])
        .expect("arm")
        .with_convention(AngleConvention::Absolute);
    let world = World::new(arm, vec![]).with_self_collision(true);
    let q = [PI / 4.0, -FRAC_PI_2, -3.0 * PI / 4.0];
    let exact = Exact::new(world.clone());
    assert!(!exact.collides(&q), "the links are 0.42 m apart");
    // From the default depth on, the margins are below the gap.
    for depth in 4..=8 {
        let tree = CircleTree::new(world.clone(), depth).expect("depth");
        let m = tree.margin(s) + tree.margin(0.4 * s);
        assert!(m < 0.42, "depth {depth}: margins {m} must be below the gap");
        assert!(
            !tree.collides(&q),
            "depth {depth}: a self-contact 0.42 m apart"
        );
    }
}
