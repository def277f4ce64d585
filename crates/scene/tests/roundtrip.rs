//! Writing and fingerprinting: `to_toml` round-trips generated scenes, the fingerprint follows
//! the geometry and nothing else, JSON files load, and no text makes the parser panic.

use cspace_arm::{AngleConvention, JointLimit, PlanarArm};
use cspace_collision::{Circle, Obstacle, Polygon};
use cspace_scene::{Goal, Query, Scene, Workspace};
use nalgebra::Point2;
use proptest::prelude::*;

fn coord() -> impl Strategy<Value = f64> {
    prop_oneof![
        -2.0..2.0f64,
        Just(0.0),
        Just(-0.0),
        Just(1e-7),
        Just(-1e6),
        Just(1e6),
        Just(0.1 + 0.2),
    ]
}

prop_compose! {
    fn arb_obstacle()(kind in 0..3u8, cx in coord(), cy in coord(), x in -2.0..2.0f64, y in -2.0..2.0f64,
        r in 1e-6..0.5f64, s in 0.01..1.0f64)
        -> Obstacle {
        match kind {
            0 => Obstacle::Circle(Circle::new(Point2::new(cx, cy), r).expect("circle")),
            1 => Obstacle::Polygon(Polygon::new(vec![
                Point2::new(x, y), Point2::new(x + s, y), Point2::new(x, y + s),
            ]).expect("triangle")),
            _ => Obstacle::Polygon(Polygon::new(vec![
                Point2::new(x, y), Point2::new(x + 2.0 * s, y), Point2::new(x + 2.0 * s, y + 2.0 * s),
                Point2::new(x + s, y + s), Point2::new(x, y + 2.0 * s),
            ]).expect("notch")),
        }
    }
}

prop_compose! {
    fn arb_scene()(
        name in "[a-zA-Z0-9 \"\\\\\n\t'é#=\\[\\]-]{0,12}",
        links in prop::collection::vec(1e-9..2.0f64, 1..8),
        bx in -2.0..2.0f64, by in prop_oneof![Just(-0.0), -2.0..2.0f64],
        radius in prop_oneof![Just(0.0), 0.0..0.1f64],
        absolute in any::<bool>(),
        limited in any::<bool>(),
        self_collision in any::<bool>(),
        obstacles in prop::collection::vec(arb_obstacle(), 0..6),
        angles in prop::collection::vec(-3.0..3.0f64, 16),
        point_goal in any::<bool>(),
        rates in prop::option::of(prop::collection::vec(1e-3..10.0f64, 8)),
    ) -> Scene {
        let n = links.len();
        let mut arm = PlanarArm::new(Point2::new(bx, by), links).expect("arm")
            .with_link_radius(radius).expect("radius")
            .with_convention(if absolute { AngleConvention::Absolute } else { AngleConvention::Relative });
        if limited {
            arm = arm.with_limits(vec![Some(JointLimit { lo: -3.0, hi: 3.0 }); n]).expect("limits");
        }
        let goal = if point_goal {
            let tip = arm.end_effector(&angles[8..8 + n]).expect("fk");
            Goal::point(tip)
        } else {
            Goal::Config(angles[8..8 + n].to_vec())
        };
        Scene {
            name,
            origin: "gen.toml".into(),
            arm,
            obstacles,
            occupancy: Vec::new(),
            clouds: Vec::new(),
            self_collision,
            workspace: Workspace { min: Point2::new(-1.5, -0.25), max: Point2::new(1.0, 3.0) },
            query: Some(Query { start: angles[..n].to_vec(), goal }),
            max_velocity: rates.as_ref().map(|r| r[..n].to_vec()),
            max_acceleration: rates.as_ref().map(|r| r[8 - n..].to_vec()),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn generated_scenes_round_trip(scene in arb_scene()) {
        let text = scene.to_toml();
        let again = Scene::from_toml_str(&text, "gen.toml").map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert_eq!(&again, &scene);
        prop_assert_eq!(again.fingerprint(), scene.fingerprint());
    }

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
        let _ = Scene::from_toml_str(&text, "any.toml");
        let _ = Scene::from_json_str(&text, "any.json");
    }

    #[test]
    fn mutated_seed_never_panics(cut in 0..Scene::SEED_TOML.len(), insert in "[\\[\\]{}=,.\"0-9a-z\n -]{0,4}") {
        // Truncate or splice the seed text at a random char boundary.
        let seed = Scene::SEED_TOML;
        let cut = (0..=cut).rev().find(|&i| seed.is_char_boundary(i)).unwrap_or(0);
        let text = format!("{}{}{}", &seed[..cut], insert, &seed[cut..]);
        if let Err(e) = Scene::from_toml_str(&text, "m.toml") {
            prop_assert!(e.to_string().starts_with("m.toml: "));
            prop_assert!(!e.field.is_empty());
        }
        let _ = Scene::from_toml_str(&seed[..cut], "t.toml");
    }
}

#[test]
fn fingerprint_follows_geometry_only() {
    let seed = Scene::seed();
    let fp = seed.fingerprint();
    assert_eq!(fp.len(), 64);
    assert!(
        fp.chars()
            .all(|c| c.is_ascii_hexdigit() && !c.is_ascii_uppercase())
    );
    assert_eq!(Scene::seed().fingerprint(), fp, "stable across loads");

    // Not geometry: name, origin, workspace, query.
    let mut other = seed.clone();
    other.name = "renamed".into();
    other.origin = "elsewhere.toml".into();
    other.workspace = Workspace {
        min: Point2::new(-1.0, -1.0),
        max: Point2::new(2.0, 2.0),
    };
    other.query = None;
    assert_eq!(other.fingerprint(), fp);

    // Geometry: any obstacle move, however small, and every arm property.
    let mut moved = seed.clone();
    if let Obstacle::Circle(c) = &mut moved.obstacles[2] {
        c.center.x += 1e-12;
    }
    assert_ne!(moved.fingerprint(), fp);
    let mut grown = seed.clone();
    if let Obstacle::Circle(c) = &mut grown.obstacles[0] {
        c.radius *= 1.0 + 1e-15;
    }
    assert_ne!(grown.fingerprint(), fp);
    let mut fewer = seed.clone();
    fewer.obstacles.pop();
    assert_ne!(fewer.fingerprint(), fp);
    let mut reordered = seed.clone();
    reordered.obstacles.swap(0, 1);
    assert_ne!(
        reordered.fingerprint(),
        fp,
        "contacts refer to obstacles by index"
    );
    let mut relative = seed.clone();
    relative.arm = relative
        .arm
        .clone()
        .with_convention(AngleConvention::Relative);
    assert_ne!(relative.fingerprint(), fp);
    let mut thick = seed.clone();
    thick.arm = thick.arm.clone().with_link_radius(0.01).expect("radius");
    assert_ne!(thick.fingerprint(), fp);
    let mut limited = seed.clone();
    limited.arm = limited
        .arm
        .clone()
        .with_limits(vec![Some(JointLimit { lo: -3.0, hi: 3.0 }), None])
        .expect("limits");
    assert_ne!(limited.fingerprint(), fp);
    let mut selfc = seed.clone();
    selfc.self_collision = true;
    assert_ne!(selfc.fingerprint(), fp);

    // The file seed-relative.toml is the same geometry with another convention: different.
    let rel = Scene::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/seed-relative.toml"
    )))
    .expect("load");
    assert_eq!(rel.obstacles, seed.obstacles);
    assert_ne!(rel.fingerprint(), fp);
}

#[test]
fn json_files_load_like_toml() {
    let dir = tempfile::tempdir().expect("temp dir");
    let json = r#"{
        "name": "seed-json",
        "arm": { "base": [0.5, 0.5], "links": [0.25, 0.25], "angles": "absolute" },
        "obstacles": [
            { "circle": { "center": [0.1913, 0.6968], "radius": 0.0940 } },
            { "circle": { "center": [0.3439, 0.2629], "radius": 0.0619 } },
            { "circle": { "center": [0.8486, 0.5216], "radius": 0.1002 } }
        ],
        "query": { "start": [1.5707963267948966, 1.5707963267948966],
                   "goal": [3.141592653589793, 3.141592653589793] }
    }"#;
    let path = dir.path().join("seed.JSON");
    std::fs::write(&path, json).expect("write");
    let scene = Scene::load(&path).expect("json loads");
    let seed = Scene::seed();
    assert_eq!(scene.name, "seed-json");
    assert_eq!(scene.arm, seed.arm);
    assert_eq!(scene.obstacles, seed.obstacles);
    assert_eq!(scene.query, seed.query);
    assert_eq!(scene.fingerprint(), seed.fingerprint());

    // The same text with a .toml extension is read as TOML, and refused as such.
    let as_toml = dir.path().join("seed.toml");
    std::fs::write(&as_toml, json).expect("write");
    let err = Scene::load(&as_toml).expect_err("JSON is not TOML");
    assert!(err.message.contains("not valid TOML"), "{err}");
    assert_eq!(err.file, as_toml.display().to_string());

    // A polygon and a goal point in JSON.
    let json = r#"{"arm": {"base": [0, 0], "links": [1, 1]},
        "obstacles": [{"polygon": [[2, 0], [3, 0], [3, 1], [2.5, 0.5], [2, 1]]}],
        "query": {"start": [0, 0], "goal_point": [0, 1.5]}}"#;
    let scene = Scene::from_json_str(json, "p.json").expect("json polygon");
    assert!(matches!(&scene.obstacles[0], Obstacle::Polygon(p) if !p.is_convex()));
    assert_eq!(
        scene.query.expect("query").goal,
        Goal::point(Point2::new(0.0, 1.5))
    );
}

#[test]
fn load_refuses_non_utf8_and_folders() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("bin.toml");
    std::fs::write(&path, [0x5b, 0x61, 0xff, 0xfe, 0x5d]).expect("write");
    let err = Scene::load(&path).expect_err("binary");
    assert!(err.message.contains("UTF-8"), "{err}");
    let err = Scene::load(dir.path()).expect_err("folder");
    assert!(err.message.contains("folder"), "{err}");
}
