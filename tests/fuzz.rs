//! Fuzzing, as a proptest-driven harness that runs on the stable toolchain in the ordinary test
//! suite (fixed seeds, a bounded number of cases: a few seconds in `--release`).
//!
//! - `parser_*`: arbitrary bytes, and mutated copies of every real scene file (TOML, and the
//!   same scenes as JSON), into `Scene::from_toml_str` / `Scene::from_json_str`: never a panic;
//!   an accepted scene writes back to TOML that reads back equal; a refusal is a `SceneError`
//!   naming the origin and a field.
//! - `parser_never_panics_on_structured_scene_documents`: scene documents built from the schema's
//!   own tables and fields by the `toml` crate (every case lexes), values mostly of the right
//!   type at the edges of the rules, sometimes of the wrong type, missing or beside an unknown
//!   field: they reach the schema and the validation rules (`structured_documents_get_past_the_
//!   lexer_and_the_schema` counts how far they get), through TOML and the same document as JSON.
//! - `pipeline_*`: structured random scenes (1–5 links, capsules, limits, discs, convex and
//!   non-convex polygons, start/goal configurations or goal points, some values out of range)
//!   through validate → check (all three back ends) → map (N = 16) → plan (30 samples) end to
//!   end: never a panic, every error one of the expected typed errors, and every path returned
//!   re-checked collision-free with the `Exact` back end at steps of 1e-4 rad.
//! - `extremes_*`: scenes at the edges of the limits (degenerate workspace extents down to
//!   1e-330, link radii up to 1e7, arms of up to 200 links with self-collision) through the
//!   binary's `check`: exit 0 or the refusal naming the right field, never a panic or a hang;
//!   and special files (FIFOs, sockets, folders, dangling links, links to FIFOs, paths under a
//!   file) as `map` and `plan --save-roadmap` targets: refused with exit 2, left as they were.
//! - `corpus_replays`: every file in `tests/fuzz-corpus/` through both (regression cases).
//!
//! Run it longer (the case counts scale with the variable; the seed changes with
//! `CSPACE_FUZZ_SEED`):
//!
//! ```text
//! CSPACE_FUZZ_CASES=100000 cargo test --release --test integration fuzz::
//! CSPACE_FUZZ_CASES=20000 CSPACE_FUZZ_SEED=7 cargo test --release --test integration fuzz::pipeline
//! ```
//!
//! A failure prints the shrunk input. Save it into `tests/fuzz-corpus/` (a `.toml` or `.json`
//! file holding the scene text; or set `CSPACE_FUZZ_SAVE=1` to have the harness write it there)
//! and it is replayed by `corpus_replays` from then on.

use cspace::collision::{CircleTree, CollisionChecker, Exact, Parry};
use cspace::map::{MapRequest, Method, Progress, TaskRequest, build_map, task_map};
use cspace::prm::{
    CERTIFIED_EPSILON, GoalRegion, PlanError, PlanRequest, PrmParams, Termination, build_roadmap,
    plan, smooth,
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
            Obstacle::Points(s) => {
                let v: Vec<[f64; 2]> = s.points().iter().map(|v| [v.x, v.y]).collect();
                json!({ "points": v, "point_radius": s.radius() })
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
            Goal::Point { target: p, .. } => json!({"start": q.start, "goal_point": [p.x, p.y]}),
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
// (a') Structure-aware scene documents: the schema's own tables and fields, written by the
// `toml` crate (so every case lexes), with values mostly of the right type at the edges of the
// rules, now and then of the wrong type, missing, or an unknown field beside them. These get
// past the lexer into the schema and the validation, where the byte mutations rarely go.

use toml::Value;

/// A number at or near the edges of the rules, as a float or an integer.
fn edge_number() -> impl Strategy<Value = Value> {
    prop_oneof![
        6 => (-1.5..1.5f64).prop_map(Value::Float),
        3 => (0.01..0.4f64).prop_map(Value::Float),
        1 => proptest::sample::select(vec![
            0.0, -0.0, 1e-300, -1e-300, 1e300, f64::INFINITY, f64::NEG_INFINITY, f64::NAN,
            std::f64::consts::TAU, -std::f64::consts::PI,
        ])
        .prop_map(Value::Float),
        1 => (-3i64..4).prop_map(Value::Integer),
    ]
}

/// A value of some other type than the schema asks for.
fn wrong_value() -> impl Strategy<Value = Value> {
    prop_oneof![
        Just(Value::String("x".into())),
        any::<bool>().prop_map(Value::Boolean),
        Just(Value::Array(vec![Value::String("1".into())])),
        Just(Value::Array(vec![Value::Array(vec![])])),
        Just(Value::Table(toml::Table::from_iter([(
            "x".to_string(),
            Value::Integer(1)
        )]))),
        Just(Value::Array(vec![])),
    ]
}

/// The right shape 39 times in 40, another type otherwise.
fn or_wrong(right: impl Strategy<Value = Value> + 'static) -> BoxedStrategy<Value> {
    prop_oneof![39 => right, 1 => wrong_value()].boxed()
}

fn numbers(len: std::ops::Range<usize>) -> impl Strategy<Value = Value> {
    proptest::collection::vec(edge_number(), len).prop_map(Value::Array)
}

/// A table of the given fields, each present with its probability; sometimes an unknown field.
fn table(fields: Vec<(&'static str, f64, BoxedStrategy<Value>)>) -> BoxedStrategy<Value> {
    let parts: Vec<BoxedStrategy<Option<(String, Value)>>> = fields
        .into_iter()
        .map(|(name, p, value)| {
            let field = if p >= 1.0 {
                value.prop_map(Some).boxed()
            } else {
                proptest::option::weighted(p, value).boxed()
            };
            field
                .prop_map(move |v| v.map(|v| (name.to_string(), v)))
                .boxed()
        })
        .collect();
    (parts, proptest::bool::weighted(0.01))
        .prop_map(|(entries, unknown)| {
            let mut t: toml::Table = entries.into_iter().flatten().collect();
            if unknown {
                t.insert("colour".into(), Value::String("red".into()));
            }
            Value::Table(t)
        })
        .boxed()
}

/// A point: two numbers mostly, one or three now and then.
fn point() -> impl Strategy<Value = Value> {
    prop_oneof![12 => numbers(2..3), 1 => numbers(1..2), 1 => numbers(3..4)]
}

fn polygon_value() -> impl Strategy<Value = Value> {
    (
        3..8usize,
        0.2..0.8f64,
        0.2..0.8f64,
        proptest::bool::weighted(0.15),
    )
        .prop_flat_map(|(n, x, y, scrambled)| {
            (
                proptest::collection::vec((0.0..std::f64::consts::TAU, 0.03..0.2f64), n),
                proptest::collection::vec(proptest::bool::weighted(0.05), n),
            )
                .prop_map(move |(mut polar, odd)| {
                    if !scrambled {
                        polar.sort_by(|a, b| a.0.total_cmp(&b.0));
                    }
                    let vertices = polar
                        .iter()
                        .zip(odd)
                        .map(|(&(a, r), odd)| {
                            let mut v =
                                vec![Value::Float(x + r * a.cos()), Value::Float(y + r * a.sin())];
                            if odd {
                                v.pop(); // a vertex of one coordinate
                            }
                            Value::Array(v)
                        })
                        .collect();
                    Value::Array(vertices)
                })
        })
}

fn obstacle_value() -> BoxedStrategy<Value> {
    let circle = table(vec![
        ("center", 0.95, or_wrong(point())),
        ("radius", 0.95, or_wrong(edge_number())),
    ]);
    prop_oneof![
        5 => table(vec![("circle", 1.0, circle.clone())]),
        3 => table(vec![("polygon", 1.0, or_wrong(polygon_value()))]),
        1 => table(vec![
            ("occupancy", 1.0, Just(Value::String("missing.yaml".into())).boxed()),
            ("unknown", 0.5, proptest::sample::select(vec!["free", "obstacle", "maybe"])
                .prop_map(|s| Value::String(s.into())).boxed()),
        ]),
        1 => table(vec![("circle", 1.0, circle), ("polygon", 1.0, polygon_value().boxed())]),
    ]
    .boxed()
}

/// A whole scene document: `name`, `[arm]`, `[workspace]`, `[[obstacles]]`, `[query]`.
fn scene_document() -> impl Strategy<Value = String> {
    let arm =
        table(vec![
        ("base", 0.95, or_wrong(point())),
        (
            "links",
            0.95,
            or_wrong(proptest::collection::vec(
                prop_oneof![8 => (0.05..0.4f64).prop_map(Value::Float), 1 => edge_number()],
                1..4,
            )
            .prop_map(Value::Array)),
        ),
        ("link_radius", 0.3, or_wrong(edge_number())),
        (
            "angles",
            0.5,
            or_wrong(
                prop_oneof![10 => Just("absolute"), 10 => Just("relative"), 1 => Just("degrees")]
                    .prop_map(|s| Value::String(s.into())),
            ),
        ),
        (
            "limits",
            0.2,
            or_wrong(
                proptest::collection::vec(numbers(1..4), 0..5).prop_map(Value::Array),
            ),
        ),
        ("self_collision", 0.3, or_wrong(any::<bool>().prop_map(Value::Boolean))),
    ]);
    let workspace = table(vec![
        ("min", 0.9, or_wrong(point())),
        ("max", 0.9, or_wrong(point())),
    ]);
    let query = table(vec![
        ("start", 0.9, or_wrong(numbers(1..4))),
        ("goal", 0.7, or_wrong(numbers(1..4))),
        ("goal_point", 0.2, or_wrong(point())),
    ]);
    let root = table(vec![
        ("name", 0.5, or_wrong(Just(Value::String("fuzz".into())))),
        ("arm", 0.95, arm),
        ("workspace", 0.3, workspace),
        (
            "obstacles",
            0.8,
            or_wrong(proptest::collection::vec(obstacle_value(), 0..6).prop_map(Value::Array)),
        ),
        ("query", 0.6, query),
    ]);
    root.prop_map(|v| toml::to_string(&v).unwrap_or_default())
}

/// How far a document got: 0 refused by the lexer, 1 by the schema, 2 by validation, 3
/// accepted.
fn depth_reached(text: &str) -> usize {
    match Scene::from_toml_str(text, "fuzz.toml") {
        Ok(_) => 3,
        Err(e) if e.message.starts_with("not valid TOML") => 0,
        Err(e) if e.kind == cspace::scene::ErrorKind::Syntax => 1,
        Err(_) => 2,
    }
}

#[test]
fn parser_never_panics_on_structured_scene_documents() {
    let mut r = runner(3000, 4);
    let result = r.run(&scene_document(), |text| {
        parse_checks(&text)?;
        // The same document as JSON takes the same road.
        let value: toml::Value = text
            .parse::<toml::Table>()
            .map(Value::Table)
            .map_err(|e| TestCaseError::fail(format!("the generated document is not TOML: {e}")))?;
        if let Ok(json) = serde_json::to_string(&value) {
            parse_checks(&json)?;
        }
        Ok(())
    });
    finish("structured", result, |text| (text.clone(), "toml"));
}

#[test]
fn structured_documents_get_past_the_lexer_and_the_schema() {
    // The structured generator exists to reach the schema and the validation rules: count
    // how far its documents get (fixed seed), so that it cannot drift back into syntax errors.
    let mut runner = TestRunner::new_with_rng(
        Config::default(),
        TestRng::from_seed(RngAlgorithm::ChaCha, &[5; 32]),
    );
    let strategy = scene_document();
    let mut reached = [0usize; 4];
    for _ in 0..1000 {
        let text = strategy.new_tree(&mut runner).expect("a value").current();
        reached[depth_reached(&text)] += 1;
    }
    eprintln!("lexer / schema / validation / accepted: {reached:?}");
    assert_eq!(reached[0], 0, "every generated document lexes");
    assert!(
        reached[2] + reached[3] >= 400,
        "{reached:?}: too few reach validation"
    );
    assert!(
        reached[2] >= 200,
        "{reached:?}: too few refused by a validation rule"
    );
    assert!(reached[3] >= 30, "{reached:?}: too few accepted");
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
    let request = PlanRequest::from(params.clone()).with_smoothing(Some(20));
    let result = match &query.goal {
        Goal::Config(goal) => {
            plan(&exact, start, &Goal::Config(goal.to_vec()), &request).map(|p| p.path)
        }
        Goal::Point { target, .. } => build_roadmap(&exact, &request).and_then(|mut roadmap| {
            let goal = Goal::Point {
                target: *target,
                region: GoalRegion {
                    seed,
                    attempts: 16,
                    ..GoalRegion::default()
                },
            };
            let answer =
                cspace::prm::query(&mut roadmap, &exact, start, &goal, &Termination::never())?;
            smooth(&exact, answer, &request).map(|(p, _)| p)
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
                if plan(
                    &exact,
                    &q.start,
                    &Goal::Config(goal.to_vec()),
                    &PlanRequest::from(params.clone()).with_smoothing(Some(200)),
                )
                .is_ok()
                {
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

// ---------------------------------------------------------------------------------------------
// (d) Extremes through the binary: long arms, huge radii, degenerate extents; special files as
// output targets.

/// Runs the binary with a deadline: a hang is a failure, not a stuck suite.
fn run_binary(args: &[String]) -> Result<std::process::Output, TestCaseError> {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_cspace"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env_remove("CSPACE_TEST_SIGNAL_AT")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .map_err(|e| TestCaseError::fail(format!("spawn: {e}")))?;
    // Read both pipes meanwhile: a full pipe would stall the child and look like a hang.
    let mut out = child.stdout.take().expect("stdout");
    let mut err = child.stderr.take().expect("stderr");
    let read_out = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = std::io::Read::read_to_end(&mut out, &mut v);
        v
    });
    let read_err = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = std::io::Read::read_to_end(&mut err, &mut v);
        v
    });
    let started = std::time::Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().ok().flatten() {
            break status;
        }
        if started.elapsed() > std::time::Duration::from_secs(60) {
            let _ = child.kill();
            let _ = child.wait();
            return Err(TestCaseError::fail(format!("hang: {args:?}")));
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    };
    Ok(std::process::Output {
        status,
        stdout: read_out.join().unwrap_or_default(),
        stderr: read_err.join().unwrap_or_default(),
    })
}

/// A scene at the limits: `links` links with self-collision, link radius `10^radius_exp`
/// (none below 1e-3), a square workspace of side `10^extent_exp`.
fn extreme_toml(links: usize, radius_exp: i32, extent_exp: i32) -> String {
    let lengths = vec![format!("{:?}", 0.5 / links as f64); links].join(", ");
    let radius = if radius_exp < -2 {
        "0.0".to_string()
    } else {
        format!("1e{radius_exp}")
    };
    format!(
        "[arm]\nbase = [0.0, 0.0]\nlinks = [{lengths}]\nlink_radius = {radius}\nself_collision = true\n\
         [workspace]\nmin = [0.0, 0.0]\nmax = [1e{extent_exp}, 1e{extent_exp}]\n\
         [[obstacles]]\ncircle = {{ center = [0.3, 0.3], radius = 0.05 }}\n"
    )
}

/// The longest arm [`extremes_are_refused_by_their_field_or_checked_and_drawn`] also draws.
const SHOWN_LINKS: usize = 8;

#[test]
fn extremes_are_refused_by_their_field_or_checked_and_drawn() {
    let tmp = tempfile::tempdir().expect("tmp");
    let mut r = runner(24, 5);
    let strategy = (
        prop_oneof![1usize..8, 60usize..70, 100usize..200],
        -4i32..8,
        prop_oneof![-330i32..-300, -8i32..-5, -5i32..3],
    );
    let result = r.run(&strategy, |(links, radius_exp, extent_exp)| {
        let text = extreme_toml(links, radius_exp, extent_exp);
        let path = tmp.path().join("extreme.toml");
        std::fs::write(&path, &text).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let theta = vec!["0.1"; links].join(",");
        let out = run_binary(&[
            "check".into(),
            path.to_string_lossy().into_owned(),
            "--theta".into(),
            theta,
        ])?;
        let stderr = String::from_utf8_lossy(&out.stderr);
        prop_assert!(!stderr.contains("panicked"), "{stderr}");
        let expected = if links > cspace::scene::MAX_LINKS {
            Some("arm.links")
        } else if 10f64.powi(radius_exp) > cspace::scene::MAX_COORDINATE {
            Some("arm.link_radius")
        } else if 10f64.powi(extent_exp) < cspace::scene::MIN_WORKSPACE_EXTENT {
            Some("workspace.max")
        } else {
            None
        };
        match expected {
            Some(field) => {
                prop_assert_eq!(out.status.code(), Some(2), "{}", stderr);
                prop_assert!(stderr.contains(field), "expected {}: {}", field, stderr);
            }
            None => prop_assert_eq!(out.status.code(), Some(0), "{}", stderr),
        }
        // The crashes and hangs of these extremes were in the figures, which `check` does not
        // draw: `show` draws the workspace, the C-space and the task space, at a small
        // resolution. Arms of more than SHOWN_LINKS links are left out: their sampled task
        // map (a million draws) takes seconds, and their limit is the link count above.
        if links <= SHOWN_LINKS {
            let out_dir = tmp.path().join("show");
            let _ = std::fs::remove_dir_all(&out_dir);
            let shown = run_binary(&[
                "show".into(),
                path.to_string_lossy().into_owned(),
                "--theta".into(),
                vec!["0.1"; links].join(","),
                "--resolution".into(),
                "8".into(),
                "--task-resolution".into(),
                "8".into(),
                "--out".into(),
                out_dir.to_string_lossy().into_owned(),
            ])?;
            let stderr = String::from_utf8_lossy(&shown.stderr);
            prop_assert!(!stderr.contains("panicked"), "show: {}", stderr);
            match expected {
                Some(field) => {
                    prop_assert_eq!(shown.status.code(), Some(2), "show: {}", stderr);
                    prop_assert!(
                        stderr.contains(field),
                        "show, expected {}: {}",
                        field,
                        stderr
                    );
                }
                None => {
                    prop_assert_eq!(shown.status.code(), Some(0), "show: {}", stderr);
                    prop_assert!(
                        out_dir.join("explore.png").is_file(),
                        "show wrote no figure"
                    );
                }
            }
            for dir in [tmp.path(), out_dir.as_path()] {
                let stray: Vec<String> = std::fs::read_dir(dir)
                    .map(|entries| {
                        entries
                            .flatten()
                            .map(|e| e.file_name().to_string_lossy().into_owned())
                            .filter(|n| n.starts_with(cspace::plot::TEMP_PREFIX))
                            .collect()
                    })
                    .unwrap_or_default();
                prop_assert!(
                    stray.is_empty(),
                    "show left {:?} in {}",
                    stray,
                    dir.display()
                );
            }
        }
        Ok(())
    });
    finish("extremes", result, |(l, r, e)| {
        (extreme_toml(*l, *r, *e), "toml")
    });
}

/// What an output target is made into before the run.
fn make_target(kind: u8, path: &Path, aside: &Path) -> Result<&'static str, String> {
    use std::process::Command;
    let e = |e: std::io::Error| e.to_string();
    Ok(match kind {
        0 => {
            Command::new("mkfifo").arg(path).status().map_err(e)?;
            "fifo"
        }
        1 => {
            // The listener may drop: the socket file stays.
            std::os::unix::net::UnixListener::bind(path).map_err(e)?;
            "socket"
        }
        2 => {
            std::fs::create_dir(path).map_err(e)?;
            "folder"
        }
        3 => {
            std::os::unix::fs::symlink(aside.join("missing"), path).map_err(e)?;
            "dangling link"
        }
        4 => {
            Command::new("mkfifo")
                .arg(aside.join("fifo"))
                .status()
                .map_err(e)?;
            std::os::unix::fs::symlink(aside.join("fifo"), path).map_err(e)?;
            "link to a fifo"
        }
        5 => {
            std::fs::write(aside.join("file"), b"old").map_err(e)?;
            std::os::unix::fs::symlink(aside.join("file"), path).map_err(e)?;
            "link to a file"
        }
        _ => {
            std::fs::write(path, b"old").map_err(e)?;
            "file"
        }
    })
}

/// The type of what `path` is now, without following a link.
fn kind_now(path: &Path) -> String {
    use std::os::unix::fs::FileTypeExt;
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_fifo() => "fifo".into(),
        Ok(m) if m.file_type().is_socket() => "socket".into(),
        Ok(m) if m.file_type().is_dir() => "folder".into(),
        Ok(m) if m.file_type().is_symlink() => "link".into(),
        Ok(_) => "file".into(),
        Err(_) => "nothing".into(),
    }
}

#[cfg(unix)]
#[test]
fn extremes_special_files_are_never_replaced() {
    let mut r = runner(14, 6);
    let strategy = (0u8..7, 0u8..3);
    let result = r.run(&strategy, |(kind, which)| {
        let tmp = tempfile::tempdir().map_err(|e| TestCaseError::fail(e.to_string()))?;
        let out = tmp.path().join("out");
        let aside = tmp.path().join("aside");
        std::fs::create_dir_all(&out).map_err(|e| TestCaseError::fail(e.to_string()))?;
        std::fs::create_dir_all(&aside).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let (target, args): (PathBuf, Vec<String>) = match which {
            0 | 1 => {
                let name = if which == 0 { "map.json" } else { "cspace.pgm" };
                let args = [
                    "map",
                    "--resolution",
                    "8",
                    "--task-resolution",
                    "8",
                    "--out",
                ]
                .iter()
                .map(|s| s.to_string())
                .chain([out.to_string_lossy().into_owned()])
                .collect();
                (out.join(name), args)
            }
            _ => {
                let save = tmp.path().join("saved.roadmap");
                let args = [
                    "plan",
                    "--samples",
                    "20",
                    "--frames",
                    "2",
                    "--grid-resolution",
                    "8",
                    "--out",
                ]
                .iter()
                .map(|s| s.to_string())
                .chain([
                    out.to_string_lossy().into_owned(),
                    "--save-roadmap".into(),
                    save.to_string_lossy().into_owned(),
                ])
                .collect();
                (save, args)
            }
        };
        let made = make_target(kind, &target, &aside).map_err(TestCaseError::fail)?;
        let before = kind_now(&target);
        let o = run_binary(&args)?;
        let stderr = String::from_utf8_lossy(&o.stderr);
        prop_assert!(!stderr.contains("panicked"), "{stderr}");
        let writable = matches!(made, "file" | "link to a file");
        if writable {
            prop_assert_eq!(o.status.code(), Some(0), "{}: {}", made, stderr);
        } else {
            prop_assert_eq!(o.status.code(), Some(2), "{}: {}", made, stderr);
            prop_assert!(
                o.stdout.is_empty(),
                "success printed for a refused {}",
                made
            );
        }
        prop_assert_eq!(kind_now(&target), before, "the {} was replaced", made);
        Ok(())
    });
    finish("special-files", result, |v| (format!("{v:?}"), "txt"));
}
