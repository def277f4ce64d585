//! Fuzzing, as a proptest-driven harness that runs on the stable toolchain in the ordinary test
//! suite (fixed seeds, a bounded number of cases: a few seconds in `--release`).
//!
//! - `parser_*`: arbitrary bytes, and mutated copies of every real scene file (TOML, and the
//!   same scenes as JSON), into `Scene::from_toml_str` / `Scene::from_json_str`: never a panic;
//!   an accepted scene writes back to TOML that reads back equal; a refusal is a `SceneError`
//!   naming the origin and a field.
//! - `pipeline_*`: structured random scenes (1–5 links, capsules, limits, discs, convex and
//!   non-convex polygons, start/goal configurations or goal points, some values out of range)
//!   through validate → check (all three back ends) → map (N = 16) → plan (30 samples) end to
//!   end: never a panic, every error one of the expected typed errors, and every path returned
//!   re-checked collision-free with the `Exact` back end at steps of 1e-4 rad.
//! - `corpus_replays`: every file in `tests/fuzz-corpus/` through both (regression cases).
//!
//! Run it longer (the case counts scale with the variable; the seed changes with
//! `CSPACE_FUZZ_SEED`):
//!
//! ```text
//! CSPACE_FUZZ_CASES=100000 cargo test --release --test fuzz
//! CSPACE_FUZZ_CASES=20000 CSPACE_FUZZ_SEED=7 cargo test --release --test fuzz pipeline
//! ```
//!
//! A failure prints the shrunk input. Save it into `tests/fuzz-corpus/` (a `.toml` or `.json`
//! file holding the scene text; or set `CSPACE_FUZZ_SAVE=1` to have the harness write it there)
//! and it is replayed by `corpus_replays` from then on.

use cspace::collision::{CircleTree, CollisionChecker, Exact, Parry};
use cspace::map::{MapRequest, Method, Progress, TaskRequest, build_map, task_map};
use cspace::prm::{
    CERTIFIED_EPSILON, GoalRegion, PlanError, PrmParams, Smoothing, build_roadmap, plan,
    query_point, smooth_answer,
};
use cspace::scene::{Goal, Scene};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestError, TestRng, TestRunner};
use std::path::{Path, PathBuf};

/// Cases per harness: `CSPACE_FUZZ_CASES`, else `default`.
fn cases(default: u32) -> u32 {
    std::env::var("CSPACE_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// A runner with a fixed seed (`CSPACE_FUZZ_SEED` changes it), no failure files.
fn runner(default_cases: u32, salt: u8) -> TestRunner {
    let seed: u64 = std::env::var("CSPACE_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0);
    let mut bytes = [salt; 32];
    bytes[..8].copy_from_slice(&seed.to_le_bytes());
    let config = Config {
        cases: cases(default_cases),
        failure_persistence: None,
        max_shrink_iters: 2000,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &bytes))
}

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz-corpus")
}

/// Runs the harness; on failure optionally saves the shrunk input into the corpus, then fails.
fn finish<T: std::fmt::Debug>(
    name: &str,
    result: Result<(), TestError<T>>,
    text: impl Fn(&T) -> (String, &'static str),
) {
    if let Err(e) = result {
        if let TestError::Fail(_, value) = &e
            && std::env::var_os("CSPACE_FUZZ_SAVE").is_some()
        {
            let (body, ext) = text(value);
            let path = corpus_dir().join(format!("{name}-{:016x}.{ext}", fxhash(&body)));
            std::fs::write(&path, body).expect("write the corpus file");
            eprintln!("saved the failing input to {}", path.display());
        }
        panic!("{name}: {e}");
    }
}

fn fxhash(s: &str) -> u64 {
    s.bytes().fold(0xcbf29ce484222325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x100000001b3)
    })
}

// ---------------------------------------------------------------------------------------------
// (a) The parser.

/// Parses `text` both ways and checks the outcome; a panic inside is caught by proptest.
fn parse_checks(text: &str) -> Result<(), TestCaseError> {
    for json in [false, true] {
        let origin = if json { "fuzz.json" } else { "fuzz.toml" };
        let result = if json {
            Scene::from_json_str(text, origin)
        } else {
            Scene::from_toml_str(text, origin)
        };
        match result {
            Ok(scene) => {
                let again = Scene::from_toml_str(&scene.to_toml(), origin).map_err(|e| {
                    TestCaseError::fail(format!("an accepted scene does not read back: {e}"))
                })?;
                prop_assert_eq!(&again, &scene);
                prop_assert_eq!(again.fingerprint(), scene.fingerprint());
            }
            Err(e) => {
                prop_assert_eq!(&e.file, origin);
                prop_assert!(!e.field.is_empty() && !e.message.is_empty());
                let prefix = format!("{origin}: {}: ", e.field);
                prop_assert!(e.to_string().starts_with(&prefix));
            }
        }
    }
    Ok(())
}

/// Every scene file's text, and the same scenes as JSON.
fn seeds() -> Vec<String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("scenes/")
        .map(|e| e.expect("entry").path())
        .collect();
    files.sort();
    let mut out = Vec::new();
    for f in files {
        let Ok(text) = std::fs::read_to_string(&f) else {
            continue;
        };
        if let Ok(scene) = Scene::from_toml_str(&text, "seed.toml") {
            out.push(scene_json(&scene));
        }
        out.push(text);
    }
    assert!(out.len() >= 12, "too few seed texts: {}", out.len());
    out
}

/// A scene as JSON text (the same schema as TOML).
fn scene_json(scene: &Scene) -> String {
    use cspace::collision::Obstacle;
    use serde_json::json;
    let arm = &scene.arm;
    let obstacles: Vec<serde_json::Value> = scene
        .obstacles
        .iter()
        .map(|o| match o {
            Obstacle::Circle(c) => {
                json!({"circle": {"center": [c.center.x, c.center.y], "radius": c.radius}})
            }
            Obstacle::Polygon(p) => {
                let v: Vec<[f64; 2]> = p.vertices().iter().map(|v| [v.x, v.y]).collect();
                json!({ "polygon": v })
            }
        })
        .collect();
    let mut arm_json = json!({
        "base": [arm.base().x, arm.base().y],
        "links": arm.links(),
        "link_radius": arm.link_radius(),
        "angles": match arm.convention() {
            cspace::arm::AngleConvention::Relative => "relative",
            cspace::arm::AngleConvention::Absolute => "absolute",
        },
        "self_collision": scene.self_collision,
    });
    if arm.limits().iter().all(Option::is_some) {
        let limits: Vec<[f64; 2]> = arm
            .limits()
            .iter()
            .flatten()
            .map(|l| [l.lo, l.hi])
            .collect();
        arm_json["limits"] = json!(limits);
    }
    let mut doc = json!({
        "name": scene.name,
        "arm": arm_json,
        "workspace": {"min": [scene.workspace.min.x, scene.workspace.min.y],
                      "max": [scene.workspace.max.x, scene.workspace.max.y]},
        "obstacles": obstacles,
    });
    if let Some(q) = &scene.query {
        doc["query"] = match &q.goal {
            Goal::Config(g) => json!({"start": q.start, "goal": g}),
            Goal::Point(p) => json!({"start": q.start, "goal_point": [p.x, p.y]}),
        };
    }
    serde_json::to_string_pretty(&doc).expect("JSON")
}

/// Tokens a mutation may splice in: numbers at the edges of the rules, syntax, tables.
const TOKENS: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "1e300",
    "-1e300",
    "0",
    "-0.0",
    "1e-320",
    "1e6",
    "1000000.0001",
    "[",
    "]",
    "{",
    "}",
    ",",
    "=",
    "\"",
    "\n",
    "[arm]",
    "[[obstacles]]",
    "[query]",
    "[workspace]",
    "links = []",
    "polygon = [[0, 0], [1, 1], [1, 0], [0, 1]]",
    "radius = -1",
    "\u{0}",
    "\u{feff}",
    "é",
    "null",
    "true",
    "[[0.5, 0.5], [0.5, 0.5], [0.6, 0.6]]",
    "limits = [[1, 1]]",
    "goal_point = [9, 9]",
    "start = []",
    "9999999999999999999999",
    "0x10",
    "1_0",
    "'''",
];

#[derive(Clone, Debug)]
enum Mutation {
    Delete { at: usize, len: usize },
    Insert { at: usize, token: usize },
    Replace { at: usize, len: usize, token: usize },
    Duplicate { at: usize, len: usize },
    Byte { at: usize, value: u8 },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let at = any::<usize>();
    prop_oneof![
        (at, 1..40usize).prop_map(|(at, len)| Mutation::Delete { at, len }),
        (at, any::<usize>()).prop_map(|(at, token)| Mutation::Insert { at, token }),
        (at, 1..12usize, any::<usize>()).prop_map(|(at, len, token)| Mutation::Replace {
            at,
            len,
            token
        }),
        (at, 1..200usize).prop_map(|(at, len)| Mutation::Duplicate { at, len }),
        (at, any::<u8>()).prop_map(|(at, value)| Mutation::Byte { at, value }),
    ]
}

fn mutate(text: &str, mutations: &[Mutation]) -> String {
    let mut b = text.as_bytes().to_vec();
    for m in mutations {
        let n = b.len().max(1);
        match *m {
            Mutation::Delete { at, len } => {
                let s = at % n;
                let e = (s + len).min(b.len());
                if s < e {
                    b.drain(s..e);
                }
            }
            Mutation::Insert { at, token } => {
                let s = (at % n).min(b.len());
                let t = TOKENS[token % TOKENS.len()].as_bytes();
                b.splice(s..s, t.iter().copied());
            }
            Mutation::Replace { at, len, token } => {
                let s = (at % n).min(b.len());
                let e = (s + len).min(b.len());
                let t = TOKENS[token % TOKENS.len()].as_bytes();
                b.splice(s..e, t.iter().copied());
            }
            Mutation::Duplicate { at, len } => {
                let s = (at % n).min(b.len());
                let e = (s + len).min(b.len());
                let copy = b[s..e].to_vec();
                b.splice(e..e, copy);
            }
            Mutation::Byte { at, value } => {
                if !b.is_empty() {
                    let i = at % b.len();
                    b[i] = value;
                }
            }
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

#[test]
fn parser_never_panics_on_arbitrary_bytes() {
    let mut r = runner(2000, 1);
    let result = r.run(&proptest::collection::vec(any::<u8>(), 0..600), |bytes| {
        parse_checks(&String::from_utf8_lossy(&bytes))
    });
    finish("bytes", result, |b| {
        (String::from_utf8_lossy(b).into_owned(), "toml")
    });
}

#[test]
fn parser_never_panics_on_mutated_scene_files() {
    let seeds = seeds();
    let n = seeds.len();
    let mut r = runner(3000, 2);
    let strategy = (0..n, proptest::collection::vec(mutation(), 1..6));
    let result = r.run(&strategy, |(i, ms)| parse_checks(&mutate(&seeds[i], &ms)));
    finish("mutated", result, |(i, ms)| {
        let ext = if seeds[*i].trim_start().starts_with('{') {
            "json"
        } else {
            "toml"
        };
        (mutate(&seeds[*i], ms), ext)
    });
}

// ---------------------------------------------------------------------------------------------
// (b) Structured scenes through the whole pipeline.

#[derive(Clone, Debug)]
enum Obs {
    Circle {
        x: f64,
        y: f64,
        r: f64,
    },
    /// A star-shaped polygon: centre, radii and angles of the vertices (sorted unless
    /// `scrambled`, which may make it self-intersecting).
    Polygon {
        x: f64,
        y: f64,
        radii: Vec<f64>,
        angles: Vec<f64>,
        scrambled: bool,
    },
}

#[derive(Clone, Debug)]
struct Gen {
    base: (f64, f64),
    links: Vec<f64>,
    radius: f64,
    absolute: bool,
    self_collision: bool,
    limits: Option<Vec<(f64, f64)>>,
    obstacles: Vec<Obs>,
    start: Vec<f64>,
    goal: Vec<f64>,
    goal_point: Option<(f64, f64)>,
    seed: u64,
}

/// A number in a sane range mostly, now and then one that breaks a rule.
fn num(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        300 => lo..hi,
        1 => Just(0.0),
        1 => Just(-1.0),
        1 => Just(f64::NAN),
        1 => Just(1e300),
    ]
}

fn obstacle() -> impl Strategy<Value = Obs> {
    prop_oneof![
        3 => (num(0.0, 1.0), num(0.0, 1.0), num(0.005, 0.2))
            .prop_map(|(x, y, r)| Obs::Circle { x, y, r }),
        2 => (3..9usize).prop_flat_map(|n| (
                0.0..1.0f64,
                0.0..1.0f64,
                proptest::collection::vec(0.02..0.2f64, n),
                proptest::collection::vec(0.0..std::f64::consts::TAU, n),
                proptest::bool::weighted(0.1),
            ))
            .prop_map(|(x, y, radii, angles, scrambled)| Obs::Polygon { x, y, radii, angles, scrambled }),
    ]
}

fn scene_gen() -> impl Strategy<Value = Gen> {
    (1..=5usize)
        .prop_flat_map(|n| {
            let dof = prop_oneof![40 => Just(n), 1 => Just(n + 1), 1 => Just(n.saturating_sub(1))];
            (
                (0.2..0.8f64, 0.2..0.8f64),
                proptest::collection::vec(num(0.02, 0.35), n),
                prop_oneof![3 => Just(0.0), 1 => 0.0..0.03f64],
                any::<bool>(),
                proptest::bool::weighted(0.15),
                proptest::option::weighted(
                    0.25,
                    proptest::collection::vec((-4.0..3.0f64, 0.2..6.4f64), n)
                        .prop_map(|v| v.into_iter().map(|(lo, span)| (lo, lo + span)).collect()),
                ),
                proptest::collection::vec(obstacle(), 0..7),
                dof.clone()
                    .prop_flat_map(|d| proptest::collection::vec(-7.0..7.0f64, d)),
                dof.prop_flat_map(|d| proptest::collection::vec(-7.0..7.0f64, d)),
                proptest::option::weighted(0.2, (-0.5..1.5f64, -0.5..1.5f64)),
                any::<u64>(),
            )
        })
        .prop_map(
            |(
                base,
                links,
                radius,
                absolute,
                self_collision,
                limits,
                obstacles,
                start,
                goal,
                goal_point,
                seed,
            )| Gen {
                base,
                links,
                radius,
                absolute,
                self_collision,
                limits,
                obstacles,
                start,
                goal,
                goal_point,
                seed,
            },
        )
}

/// A number as TOML writes it.
fn t(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{x:?}")
    }
}

fn list(v: &[f64]) -> String {
    format!(
        "[{}]",
        v.iter().map(|&x| t(x)).collect::<Vec<_>>().join(", ")
    )
}

fn toml_of(g: &Gen) -> String {
    let mut s = String::from("name = \"fuzz\"\n[arm]\n");
    s += &format!(
        "base = {}\nlinks = {}\n",
        list(&[g.base.0, g.base.1]),
        list(&g.links)
    );
    s += &format!("link_radius = {}\n", t(g.radius));
    s += &format!(
        "angles = \"{}\"\n",
        if g.absolute { "absolute" } else { "relative" }
    );
    s += &format!("self_collision = {}\n", g.self_collision);
    if let Some(l) = &g.limits {
        let pairs: Vec<String> = l.iter().map(|&(lo, hi)| list(&[lo, hi])).collect();
        s += &format!("limits = [{}]\n", pairs.join(", "));
    }
    for o in &g.obstacles {
        s += "[[obstacles]]\n";
        match o {
            Obs::Circle { x, y, r } => {
                s += &format!(
                    "circle = {{ center = {}, radius = {} }}\n",
                    list(&[*x, *y]),
                    t(*r)
                );
            }
            Obs::Polygon {
                x,
                y,
                radii,
                angles,
                scrambled,
            } => {
                let mut order: Vec<usize> = (0..angles.len()).collect();
                if !scrambled {
                    order.sort_by(|&a, &b| angles[a].total_cmp(&angles[b]));
                }
                let v: Vec<String> = order
                    .iter()
                    .map(|&k| {
                        list(&[
                            x + radii[k] * angles[k].cos(),
                            y + radii[k] * angles[k].sin(),
                        ])
                    })
                    .collect();
                s += &format!("polygon = [{}]\n", v.join(", "));
            }
        }
    }
    // Angles drawn in [-7, 7]; with limits they are mapped into them, except when the seed
    // says to keep them raw (1 in 10: out-of-limit refusals).
    let fit = |q: &[f64]| -> Vec<f64> {
        match &g.limits {
            Some(l) if !g.seed.is_multiple_of(10) => q
                .iter()
                .zip(l.iter().cycle())
                .map(|(&a, &(lo, hi))| lo + (a + 7.0) / 14.0 * (hi - lo))
                .collect(),
            _ => q.to_vec(),
        }
    };
    s += &format!("[query]\nstart = {}\n", list(&fit(&g.start)));
    match g.goal_point {
        // (x, y) in [-0.5, 1.5)²: a distance of 0 to 1.1 times the reach, and a direction.
        Some((x, y)) => {
            let reach: f64 = g.links.iter().filter(|l| l.is_finite()).sum();
            let d = (x + 0.5) / 2.0 * 1.1 * reach;
            let a = y * std::f64::consts::TAU;
            let p = [g.base.0 + d * a.cos(), g.base.1 + d * a.sin()];
            s += &format!("goal_point = {}\n", list(&p));
        }
        None => s += &format!("goal = {}\n", list(&fit(&g.goal))),
    }
    s
}

/// Whether `exact` flips its verdict within 1e-9 rad of `q` (a boundary configuration).
fn on_boundary(exact: &Exact, q: &[f64]) -> bool {
    let here = exact.collides(q);
    (0..q.len()).any(|j| {
        [-1e-9, 1e-9].iter().any(|d| {
            let mut p = q.to_vec();
            p[j] += d;
            exact.collides(&p) != here
        })
    })
}

/// check → map → plan on a validated scene.
fn pipeline(scene: &Scene, seed: u64) -> Result<(), TestCaseError> {
    let world = scene.world();
    let exact = Exact::new(world.clone());
    let tree = CircleTree::with_default_depth(world.clone());
    let parry = Parry::new(world.clone());
    let dof = scene.arm.dof();
    let space = scene.arm.joint_space();
    let Some(query) = &scene.query else {
        return Ok(());
    };
    let start = &query.start;

    // Check.
    let e = exact.collides(start);
    prop_assert!(
        tree.collides(start) || !e,
        "the tree misses a contact at the start"
    );
    prop_assert!(
        e == parry.collides(start) || exact.clearance(start) <= 1e-9 || on_boundary(&exact, start)
    );
    prop_assert_eq!(exact.report(start).collides(), e);
    let c = exact.clearance(start);
    prop_assert!(c >= 0.0 && !c.is_nan());

    // Maps: the full grid for up to 3 joints (a slice through 0, 1 beyond), N = 16.
    let request = MapRequest::new(16).progress(Progress::Hidden);
    let request = if dof > 3 {
        request.slice(0, 1, space.canonical(start))
    } else {
        request
    };
    for checker in [&exact as &dyn CollisionChecker, &tree] {
        let map = build_map(checker, &request)
            .map_err(|e| TestCaseError::fail(format!("map of a valid scene failed: {e}")))?;
        prop_assert_eq!(map.len(), 16usize.pow(map.dims() as u32));
    }
    let per_cell = build_map(&exact, &request.clone().method(Method::PerCell))
        .map_err(|e| TestCaseError::fail(format!("per-cell map failed: {e}")))?;
    for (idx, colliding) in per_cell.iter().step_by(13) {
        let q = per_cell.configuration(&idx);
        prop_assert!(
            colliding == exact.collides(&q) || on_boundary(&exact, &q),
            "cell {:?}",
            idx
        );
    }
    if dof >= 2 {
        let task = task_map(
            &exact,
            &TaskRequest::new(scene.workspace.min, scene.workspace.max, 16)
                .samples(3000)
                .seed(seed)
                .progress(Progress::Hidden),
        )
        .map_err(|e| TestCaseError::fail(format!("task map of a valid scene failed: {e}")))?;
        prop_assert_eq!(task.width(), 16);
    }

    // Plan: 30 samples, certified edges.
    let params = PrmParams {
        samples: 30,
        k: 6,
        seed,
        ..PrmParams::default()
    };
    let smoothing = Smoothing {
        iterations: 20,
        seed,
    };
    let result = match &query.goal {
        Goal::Config(goal) => plan(&exact, &params, start, goal, &smoothing).map(|p| p.path),
        Goal::Point(target) => build_roadmap(&exact, &params).and_then(|mut roadmap| {
            let answer = query_point(
                &mut roadmap,
                &exact,
                start,
                *target,
                &GoalRegion {
                    seed,
                    attempts: 16,
                    ..GoalRegion::default()
                },
            )?;
            smooth_answer(&exact, &roadmap, answer, &smoothing).map(|(p, _)| p)
        }),
    };
    match result {
        Ok(path) => {
            prop_assert!(!path.configs.is_empty());
            prop_assert!(space.distance(&path.configs[0], start) < 1e-9);
            if let Goal::Config(goal) = &query.goal {
                prop_assert!(space.distance(path.configs.last().expect("end"), goal) < 1e-9);
            }
            prop_assert!(
                path.length.is_finite() && path.length <= path.length_before_smoothing + 1e-9
            );
            for q in path.densify(&space, 1e-4) {
                prop_assert!(
                    !exact.collides(&q),
                    "a certified path passes through an obstacle at {:?}",
                    q
                );
            }
        }
        Err(PlanError::InCollision { end, config, .. }) => {
            // Colliding, or within the certified margin of an obstacle.
            prop_assert!(
                exact.collides(&config) || exact.clearance(&config) <= 1e3 * CERTIFIED_EPSILON,
                "{} refused as in collision, but its clearance is {}",
                end,
                exact.clearance(&config)
            );
        }
        Err(
            PlanError::NoPath { .. }
            | PlanError::DrawLimit { .. }
            | PlanError::LimitExceeded { .. }
            | PlanError::GoalUnreachable { .. },
        ) => {}
        Err(other) => {
            return Err(TestCaseError::fail(format!(
                "unexpected error on a valid scene: {other}"
            )));
        }
    }
    Ok(())
}

fn pipeline_case(g: &Gen) -> Result<(), TestCaseError> {
    let text = toml_of(g);
    match Scene::from_toml_str(&text, "fuzz.toml") {
        Ok(scene) => pipeline(&scene, g.seed),
        Err(e) => {
            prop_assert_eq!(&e.file, "fuzz.toml");
            prop_assert!(!e.field.is_empty() && !e.message.is_empty());
            Ok(())
        }
    }
}

#[test]
fn pipeline_never_panics_and_paths_are_free() {
    let mut r = runner(150, 3);
    let result = r.run(&scene_gen(), |g| pipeline_case(&g));
    finish("pipeline", result, |g| (toml_of(g), "toml"));
}

#[test]
fn pipeline_validates_often_enough_to_mean_something() {
    // The generator is tuned so that most scenes validate and many plans succeed; this keeps
    // it from drifting into testing only the refusals.
    let mut rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[9; 32]);
    let strategy = scene_gen();
    let (mut valid, mut planned) = (0, 0);
    for _ in 0..200 {
        let g = strategy
            .new_tree(&mut TestRunner::new_with_rng(
                Config::default(),
                rng.clone(),
            ))
            .expect("a value")
            .current();
        let _ = rng.next_u64();
        if let Ok(scene) = Scene::from_toml_str(&toml_of(&g), "fuzz.toml") {
            valid += 1;
            let q = scene.query.clone().expect("a query");
            if let Goal::Config(goal) = &q.goal {
                let exact = Exact::new(scene.world());
                let params = PrmParams {
                    samples: 30,
                    k: 6,
                    seed: g.seed,
                    ..PrmParams::default()
                };
                if plan(&exact, &params, &q.start, goal, &Smoothing::default()).is_ok() {
                    planned += 1;
                }
            }
        }
    }
    eprintln!("{valid} of 200 generated scenes validate, {planned} plan");
    assert!(valid >= 60, "only {valid} of 200 generated scenes validate");
    assert!(planned >= 10, "only {planned} of 200 generated scenes plan");
}

// ---------------------------------------------------------------------------------------------
// The corpus of regression inputs.

#[test]
fn corpus_replays() {
    let mut files: Vec<PathBuf> = std::fs::read_dir(corpus_dir())
        .expect("tests/fuzz-corpus/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.is_file() && p.extension().is_some_and(|e| e != "md"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "the corpus is empty");
    for f in files {
        let text = String::from_utf8_lossy(&std::fs::read(&f).expect("read")).into_owned();
        let name = f.display().to_string();
        if let Err(e) = parse_checks(&text) {
            panic!("{name}: {e}");
        }
        let parsed = if name.ends_with(".json") {
            Scene::from_json_str(&text, &name)
        } else {
            Scene::from_toml_str(&text, &name)
        };
        if let Ok(scene) = parsed
            && let Err(e) = pipeline(&scene, 1)
        {
            panic!("{name}: {e}");
        }
        // The file through `Scene::load` as well (size and UTF-8 checks, extension dispatch).
        let _ = Scene::load(&f);
    }
}
