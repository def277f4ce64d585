//! Every subcommand on every file in `scenes/`, run as a user would: exit 0 and well-formed
//! outputs (PNGs and the GIF decode at their stated sizes, PGM headers match their sizes and
//! the JSON summaries, JSON has the documented keys and agrees with the library).
//!
//! Small settings keep it to a few seconds in `--release`; `demo` runs on the seed scene only.

use crate::common::cspace;
use cspace::collision::{CollisionChecker, Exact};
use cspace::scene::{Goal, Scene};
use serde_json::Value;
use std::path::{Path, PathBuf};

fn scene_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("scenes/")
        .map(|e| e.expect("entry").path())
        .filter(|p| {
            p.extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("toml") || e.eq_ignore_ascii_case("json"))
        })
        .collect();
    files.sort();
    assert!(
        files.len() >= 6,
        "scenes/ has only {} scene files",
        files.len()
    );
    files
}

fn ok(args: &[&str]) -> String {
    let out = cspace(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "`cspace {}` exited {:?}\nstdout: {}\nstderr: {stderr}",
        args.join(" "),
        out.status.code(),
        String::from_utf8_lossy(&out.stdout),
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    String::from_utf8(out.stdout).expect("UTF-8 stdout")
}

fn has_keys(v: &Value, keys: &[&str], what: &str) {
    for k in keys {
        assert!(v.get(k).is_some(), "{what} lacks `{k}`: {v}");
    }
}

fn read_json(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).expect("json file")).expect("valid JSON")
}

/// A binary PGM (P5, maxval 255): width, height, pixels; the data length must match the header.
fn read_pgm(path: &Path) -> (usize, usize, Vec<u8>) {
    let bytes = std::fs::read(path).expect("pgm");
    let mut fields = Vec::new();
    let mut i = 0;
    while fields.len() < 4 {
        while bytes[i].is_ascii_whitespace() {
            i += 1;
        }
        let s = i;
        while !bytes[i].is_ascii_whitespace() {
            i += 1;
        }
        fields.push(String::from_utf8_lossy(&bytes[s..i]).into_owned());
    }
    assert_eq!(fields[0], "P5", "{}", path.display());
    assert_eq!(fields[3], "255", "{}", path.display());
    let w: usize = fields[1].parse().expect("width");
    let h: usize = fields[2].parse().expect("height");
    let data = bytes[i + 1..].to_vec();
    assert_eq!(
        data.len(),
        w * h,
        "{}: data does not match the header",
        path.display()
    );
    (w, h, data)
}

fn png(path: &Path, size: Option<(u32, u32)>) {
    let img = image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        img.width() > 100 && img.height() > 100,
        "{}",
        path.display()
    );
    if let Some(s) = size {
        assert_eq!((img.width(), img.height()), s, "{}", path.display());
    }
}

fn gif_frames(path: &Path) -> usize {
    use image::AnimationDecoder;
    let f = std::io::BufReader::new(std::fs::File::open(path).expect("gif"));
    let decoder = image::codecs::gif::GifDecoder::new(f).expect("a GIF");
    let mut n = 0;
    for frame in decoder.into_frames() {
        frame.expect("a decodable frame");
        n += 1;
    }
    n
}

fn load(file: &Path) -> Scene {
    Scene::load(file).expect("scenes/ files load")
}

#[test]
fn check_on_every_scene() {
    for file in scene_files() {
        let f = file.to_string_lossy();
        let scene = load(&file);
        let exact = Exact::new(scene.world());
        let text = ok(&[
            "check",
            &f,
            "--theta",
            &vec!["0.3"; scene.arm.dof()].join(","),
        ]);
        assert!(text.contains(&scene.name), "{text}");
        // The query start (default configuration) as JSON, with every back end.
        if let Some(q) = &scene.query {
            let v: Value = serde_json::from_str(&ok(&["check", &f, "--json"])).expect("JSON");
            has_keys(&v, &["theta", "collides", "backends"], "check --json");
            assert_eq!(v["collides"], Value::Bool(exact.collides(&q.start)));
            let theta: Vec<f64> = serde_json::from_value(v["theta"].clone()).expect("theta");
            assert_eq!(theta, q.start);
            for b in ["tree", "exact", "parry"] {
                has_keys(&v["backends"][b], &["collides", "contacts"], b);
            }
            let clearance = v["backends"]["exact"]["clearance"].as_f64();
            if let Some(c) = clearance {
                assert!((c - exact.clearance(&q.start)).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn compare_on_every_scene() {
    for file in scene_files() {
        let f = file.to_string_lossy();
        let v: Value = serde_json::from_str(&ok(&["compare", &f, "--samples", "300", "--json"]))
            .expect("JSON");
        has_keys(
            &v,
            &["samples", "backends", "disagreements"],
            "compare --json",
        );
        assert_eq!(v["samples"], 300);
        for b in ["tree", "exact", "parry"] {
            has_keys(&v["backends"][b], &["ns_per_check", "collisions"], b);
            assert!(v["backends"][b]["ns_per_check"].as_f64().expect("ns") > 0.0);
        }
        assert_eq!(v["disagreements"]["tree_false_negative"], 0, "{f}");
        assert_eq!(v["disagreements"]["exact_vs_parry"], 0, "{f}");
        // The tree is conservative: it never finds fewer collisions than the exact back end.
        assert!(
            v["backends"]["tree"]["collisions"].as_u64()
                >= v["backends"]["exact"]["collisions"].as_u64()
        );
    }
}

#[test]
#[rustfmt::skip]
fn map_on_every_scene() {
    for file in scene_files() {
        let f = file.to_string_lossy();
        let scene = load(&file);
        let dir = tempfile::tempdir().expect("tmp");
        let d = dir.path().to_string_lossy();
        ok(&["map", &f, "--resolution", "40", "--task-resolution", "24", "--svg", "--out", &d]);
        let (w, h, cells) = read_pgm(&dir.path().join("cspace.pgm"));
        assert_eq!((w, h), (40, 40));
        assert!(cells.iter().all(|&v| v == 0 || v == 255));
        let (tw, th, px) = read_pgm(&dir.path().join("taskspace.pgm"));
        assert_eq!((tw, th), (24, 24));
        assert!(px.iter().all(|&v| v == 0 || v == 128 || v == 255));
        let summary = read_json(&dir.path().join("map.json"));
        has_keys(
            &summary,
            &["resolution", "free_fraction", "backend", "method", "cspace_ms", "taskspace_ms", "cells_per_second"],
            "map.json",
        );
        assert_eq!(summary["resolution"], 40);
        let free = cells.iter().filter(|&&v| v == 255).count() as f64 / 1600.0;
        let said = summary["free_fraction"].as_f64().expect("free_fraction");
        assert!((free - said).abs() < 1e-12, "{f}: PGM {free} vs map.json {said}");
        assert_eq!(summary["backend"], "exact");
        assert_eq!(summary["slice"].is_null(), scene.arm.dof() == 2, "{f}");
        for name in ["cspace.png", "taskspace.png", "taskspace-sweep.png"] {
            png(&dir.path().join(name), None);
        }
        for name in ["cspace.svg", "taskspace.svg"] {
            let svg = std::fs::read_to_string(dir.path().join(name)).expect("svg");
            assert!(svg.contains("<svg") && svg.trim_end().ends_with("</svg>"), "{name}");
        }
    }
}

#[test]
#[rustfmt::skip]
fn show_on_every_scene() {
    for file in scene_files() {
        let f = file.to_string_lossy();
        let dir = tempfile::tempdir().expect("tmp");
        let d = dir.path().to_string_lossy();
        let text = ok(&[
            "show", &f, "--circles", "2", "--resolution", "32", "--task-resolution", "32", "--out", &d,
        ]);
        assert!(text.contains("wrote"), "{text}");
        png(&dir.path().join("workspace.png"), Some((800, 800)));
        png(&dir.path().join("explore.png"), Some((1800, 640)));
    }
}

#[test]
#[rustfmt::skip]
fn plan_on_every_scene() {
    for file in scene_files() {
        let f = file.to_string_lossy();
        let scene = load(&file);
        let Some(query) = &scene.query else { continue };
        let exact = Exact::new(scene.world());
        let dir = tempfile::tempdir().expect("tmp");
        let d = dir.path().to_string_lossy();
        let roadmap = dir.path().join("roadmap.json");
        ok(&[
            "plan", &f, "--samples", "150", "--frames", "2", "--grid-resolution", "48",
            "--save-roadmap", &roadmap.to_string_lossy(), "--out", &d,
        ]);
        let report = read_json(&dir.path().join("path.json"));
        has_keys(&report, &["planner", "angles", "configs", "length", "length_before_smoothing", "stats"], "path.json");
        has_keys(
            &report["stats"],
            &["samples", "nodes", "edges", "components", "collision_checks", "build_ms", "query_ms", "smooth_ms"],
            "path.json stats",
        );
        assert_eq!(report["stats"]["nodes"], 150, "{f}");
        let configs: Vec<Vec<f64>> = serde_json::from_value(report["configs"].clone()).expect("configs");
        assert!(configs.len() >= 2);
        assert!(configs.iter().all(|q| q.len() == scene.arm.dof() && !exact.collides(q)), "{f}");
        let space = scene.arm.joint_space();
        assert!(space.distance(&configs[0], &query.start) < 1e-9, "{f}: the path starts at the start");
        if let Goal::Config(g) = &query.goal {
            assert!(space.distance(configs.last().expect("end"), g) < 1e-9, "{f}: the path ends at the goal");
        }
        let length = report["length"].as_f64().expect("length");
        assert!(length <= report["length_before_smoothing"].as_f64().expect("before") + 1e-9);
        png(&dir.path().join("cspace-path.png"), None);
        png(&dir.path().join("workspace-path.png"), None);
        assert_eq!(gif_frames(&dir.path().join("path.gif")), 2, "{f}: --frames 2");
        // The saved roadmap answers the query again.
        let again = tempfile::tempdir().expect("tmp");
        ok(&[
            "plan", &f, "--roadmap", &roadmap.to_string_lossy(), "--frames", "2", "--grid-resolution", "48",
            "--out", &again.path().to_string_lossy(),
        ]);
        assert!(again.path().join("path.json").is_file());
    }
}

#[test]
#[rustfmt::skip]
fn demo_on_the_seed_scene() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = dir.path().to_string_lossy();
    let text = ok(&["demo", "scenes/seed.toml", "--samples", "200", "--resolution", "64", "--out", &d]);
    assert!(text.contains("path length") && text.contains("grid A*"), "{text}");
    let (w, h, _) = read_pgm(&dir.path().join("cspace.pgm"));
    assert_eq!((w, h), (64, 64));
    let (tw, th, _) = read_pgm(&dir.path().join("taskspace.pgm"));
    assert_eq!((tw, th), (512, 512));
    for name in [
        "cspace.png", "taskspace.png", "taskspace-sweep.png", "workspace.png", "explore.png",
        "cspace-path.png", "workspace-path.png",
    ] {
        png(&dir.path().join(name), None);
    }
    assert!(gif_frames(&dir.path().join("path.gif")) >= 2);
    let report = read_json(&dir.path().join("path.json"));
    assert_eq!(report["planner"], "prm");
    assert_eq!(report["angles"], "absolute");
    has_keys(&read_json(&dir.path().join("map.json")), &["free_fraction", "method"], "map.json");
}
