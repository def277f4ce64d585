//! The seed scene: its values, the embedded copy, and its query.

use cspace_arm::AngleConvention;
use cspace_collision::{CollisionChecker, Exact, Obstacle};
use cspace_scene::{Goal, Scene, Workspace};
use nalgebra::Point2;
use std::f64::consts::{FRAC_PI_2, PI};

const SEED_FILE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/seed.toml");

#[test]
fn seed_values_are_the_studys() {
    let s = Scene::seed();
    assert_eq!(s.name, "seed");
    assert_eq!(s.arm.base(), Point2::new(0.5, 0.5));
    assert_eq!(s.arm.links(), &[0.25, 0.25]);
    assert_eq!(s.arm.link_radius(), 0.0);
    assert_eq!(s.arm.convention(), AngleConvention::Absolute);
    assert!(s.arm.limits().iter().all(Option::is_none));
    assert!(!s.self_collision);
    assert_eq!(s.workspace, Workspace::default());
    let expected = [
        ((0.1913, 0.6968), 0.0940),
        ((0.3439, 0.2629), 0.0619),
        ((0.8486, 0.5216), 0.1002),
    ];
    assert_eq!(s.obstacles.len(), 3);
    for (o, ((x, y), r)) in s.obstacles.iter().zip(expected) {
        let Obstacle::Circle(c) = o else {
            panic!("seed obstacles are circles, got {o:?}");
        };
        assert_eq!(c.center, Point2::new(x, y));
        assert_eq!(c.radius, r);
    }
    let q = s.query.as_ref().expect("seed has a query");
    assert_eq!(q.start, vec![FRAC_PI_2, FRAC_PI_2]);
    assert_eq!(q.goal, Goal::Config(vec![PI, PI]));
}

#[test]
fn embedded_seed_equals_the_file() {
    let text = std::fs::read_to_string(SEED_FILE).expect("read scenes/seed.toml");
    assert_eq!(text, Scene::SEED_TOML);
    let loaded = Scene::load(std::path::Path::new(SEED_FILE)).expect("load seed file");
    let seed = Scene::seed();
    assert_eq!(loaded.arm, seed.arm);
    assert_eq!(loaded.obstacles, seed.obstacles);
    assert_eq!(loaded.query, seed.query);
    assert_eq!(loaded.fingerprint(), seed.fingerprint());
}

#[test]
fn seed_query_is_free_but_the_straight_motion_is_not() {
    let s = Scene::seed();
    s.check_query_free().expect("seed start and goal are free");
    let exact = Exact::new(s.world());
    let space = s.arm.joint_space();
    let q = s.query.expect("query");
    let Goal::Config(goal) = q.goal else {
        panic!("config goal")
    };
    let blocked = (0..=100).any(|i| {
        let p = space.interpolate(&q.start, &goal, f64::from(i) / 100.0);
        exact.collides(&p)
    });
    assert!(
        blocked,
        "the straight motion from up to left should hit the upper-left disc"
    );
}
