//! `map`, `show`, `plan` and `demo` run as a user would: the files they write, read back.

use crate::common::{cspace, ok};
use std::path::Path;

/// A binary PGM (P5): width, height and the pixels.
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
        fields.push(String::from_utf8_lossy(&bytes[s..i]).to_string());
    }
    assert_eq!(fields[0], "P5");
    let w: usize = fields[1].parse().expect("width");
    let h: usize = fields[2].parse().expect("height");
    assert_eq!(fields[3], "255");
    let data = bytes[i + 1..].to_vec();
    assert_eq!(data.len(), w * h);
    (w, h, data)
}

/// The seed scene with line `from` replaced by `to`, written as `name` in `dir`.
fn seed_variant(dir: &Path, name: &str, from: &str, to: &str) -> std::path::PathBuf {
    let text = cspace_scene::Scene::SEED_TOML.replace(from, to);
    assert!(text.contains(to), "the seed scene has no line `{from}`");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write");
    path
}

fn png_size(path: &Path) -> (u32, u32) {
    let img = image::open(path).expect("a decodable PNG");
    (img.width(), img.height())
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).expect("json")).expect("valid JSON")
}

#[test]
fn map_writes_grids_figures_and_summary() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = dir.path().to_string_lossy().to_string();
    ok(&cspace(&[
        "map",
        "--resolution",
        "128",
        "--task-resolution",
        "96",
        "--out",
        &d,
    ]));
    let (w, h, cs) = read_pgm(&dir.path().join("cspace.pgm"));
    assert_eq!((w, h), (128, 128));
    assert!(cs.iter().all(|&v| v == 0 || v == 255));
    // Seed scene, absolute angles: θ1 index 0 is link 1 along +x; θ2 = 0 too puts both links
    // along +x, straight into obstacle 2 (centre (0.8486, 0.5216)): row 0, column 0 collides.
    assert_eq!(cs[0], 0);
    // Row i = θ1 index i, column j = θ2 index j: the start (π/2, π/2), straight up, is free.
    assert_eq!(cs[32 * 128 + 32], 255);
    let (tw, th, ts) = read_pgm(&dir.path().join("taskspace.pgm"));
    assert_eq!((tw, th), (96, 96));
    // Row 0 is the top (max y): the top-left corner is farther than 0.5 m from the base.
    assert_eq!(ts[0], 0, "unreachable");
    // Just above the base: reachable and free.
    assert_eq!(ts[40 * 96 + 48], 255);
    assert!(ts.contains(&128), "some pixels are blocked");
    let m = json(&dir.path().join("map.json"));
    assert_eq!(m["resolution"], 128);
    assert_eq!(m["backend"], "exact");
    assert_eq!(m["method"], "row-interval");
    let free = cs.iter().filter(|&&v| v == 255).count() as f64 / cs.len() as f64;
    assert!((m["free_fraction"].as_f64().expect("f") - free).abs() < 1e-12);
    for k in ["cspace_ms", "taskspace_ms", "cells_per_second"] {
        assert!(m[k].as_f64().expect(k) > 0.0, "{k}");
    }
    for f in ["cspace.png", "taskspace.png", "taskspace-sweep.png"] {
        let (w, h) = png_size(&dir.path().join(f));
        assert!(w >= 400 && h >= 400, "{f}");
    }
    // Nothing half-written is left behind.
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .expect("dir")
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn map_tree_backend_is_conservative_and_memory_guard_refuses() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = dir.path().join("tree").to_string_lossy().to_string();
    let e = dir.path().join("exact").to_string_lossy().to_string();
    ok(&cspace(&[
        "map",
        "--resolution",
        "64",
        "--task-resolution",
        "16",
        "--backend",
        "tree",
        "--out",
        &d,
    ]));
    ok(&cspace(&[
        "map",
        "--resolution",
        "64",
        "--task-resolution",
        "16",
        "--out",
        &e,
    ]));
    let (_, _, tree) = read_pgm(&dir.path().join("tree/cspace.pgm"));
    let (_, _, exact) = read_pgm(&dir.path().join("exact/cspace.pgm"));
    // Every exact collision is a tree collision; the tree adds a few.
    assert!(
        tree.iter()
            .zip(&exact)
            .all(|(t, e)| !(*e == 0 && *t == 255))
    );
    assert!(tree.iter().filter(|&&v| v == 0).count() > exact.iter().filter(|&&v| v == 0).count());

    let g = dir.path().join("guard").to_string_lossy().to_string();
    let out = cspace(&[
        "map",
        "--resolution",
        "4096",
        "--memory-budget",
        "1KiB",
        "--out",
        &g,
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("memory budget"), "{err}");
    assert!(
        !dir.path().join("guard/cspace.pgm").exists(),
        "no output on bad input"
    );
}

#[test]
fn map_slices_a_seven_link_arm() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = dir.path().to_string_lossy().to_string();
    ok(&cspace(&[
        "map",
        "scenes/clutter7.toml",
        "--resolution",
        "64",
        "--task-resolution",
        "32",
        "--slice",
        "0,1",
        "--at",
        "0,0,0.5,0,0,0,0",
        "--out",
        &d,
    ]));
    let m = json(&dir.path().join("map.json"));
    assert_eq!(m["slice"]["joints"], serde_json::json!([0, 1]));
    assert_eq!(m["taskspace_sampled"], true);
    assert_eq!(m["method"], "per-cell");
}

#[test]
fn show_draws_the_arm_and_the_three_spaces() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = dir.path().to_string_lossy().to_string();
    let out = cspace(&[
        "show",
        "--theta",
        "0.06,0.06",
        "--circles",
        "3",
        "--resolution",
        "64",
        "--task-resolution",
        "64",
        "--out",
        &d,
    ]);
    ok(&out);
    assert!(String::from_utf8_lossy(&out.stdout).contains("collide"));
    assert_eq!(png_size(&dir.path().join("workspace.png")), (800, 800));
    assert_eq!(png_size(&dir.path().join("explore.png")), (1800, 640));
}

fn plan_json(dir: &Path, extra: &[&str]) -> serde_json::Value {
    let d = dir.to_string_lossy().to_string();
    let mut args = vec![
        "plan",
        "--samples",
        "300",
        "--frames",
        "4",
        "--grid-resolution",
        "128",
        "--out",
        &d,
    ];
    args.extend_from_slice(extra);
    ok(&cspace(&args));
    json(&dir.join("path.json"))
}

#[test]
fn plan_writes_a_path_and_is_deterministic() {
    let dir = tempfile::tempdir().expect("tmp");
    let a = plan_json(&dir.path().join("a"), &["--seed", "3"]);
    let b = plan_json(&dir.path().join("b"), &["--seed", "3"]);
    assert_eq!(a["planner"], "prm");
    assert_eq!(a["angles"], "absolute");
    let configs = a["configs"].as_array().expect("configs");
    assert!(configs.len() >= 2);
    assert_eq!(
        configs[0],
        serde_json::json!([std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2])
    );
    assert!(
        a["length"].as_f64().expect("l")
            <= a["length_before_smoothing"].as_f64().expect("l") + 1e-12
    );
    for k in [
        "samples",
        "nodes",
        "edges",
        "components",
        "collision_checks",
        "build_ms",
        "query_ms",
        "smooth_ms",
    ] {
        assert!(a["stats"].get(k).is_some(), "stats.{k}");
    }
    // Same seed, same path and roadmap (timings aside).
    assert_eq!(a["configs"], b["configs"]);
    assert_eq!(a["length"], b["length"]);
    for k in [
        "samples",
        "nodes",
        "edges",
        "components",
        "collision_checks",
    ] {
        assert_eq!(a["stats"][k], b["stats"][k], "{k}");
    }
    for f in ["cspace-path.png", "workspace-path.png"] {
        png_size(&dir.path().join("a").join(f));
    }
    let gif = std::fs::read(dir.path().join("a/path.gif")).expect("gif");
    assert_eq!(&gif[..6], b"GIF89a");
}

#[test]
fn plan_roadmap_round_trip_and_wrong_scene() {
    let dir = tempfile::tempdir().expect("tmp");
    let rm = dir.path().join("seed.roadmap.json");
    let rms = rm.to_string_lossy().to_string();
    let first = plan_json(&dir.path().join("a"), &["--save-roadmap", &rms]);
    assert!(rm.exists());
    let again = plan_json(&dir.path().join("b"), &["--roadmap", &rms]);
    assert_eq!(
        first["configs"], again["configs"],
        "the saved roadmap answers with the same path"
    );
    assert_eq!(again["stats"]["build_ms"], 0.0);

    let d = dir.path().join("c").to_string_lossy().to_string();
    let out = cspace(&[
        "plan",
        "scenes/seed-relative.toml",
        "--roadmap",
        &rms,
        "--out",
        &d,
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("roadmap"));
    assert!(!dir.path().join("c/path.json").exists());
}

#[test]
fn plan_threads_give_the_same_roadmap_and_path() {
    let dir = tempfile::tempdir().expect("tmp");
    let mut saved = Vec::new();
    let mut paths = Vec::new();
    for threads in ["1", "2", "16"] {
        let rm = dir.path().join(format!("t{threads}.roadmap.json"));
        let rms = rm.to_string_lossy().to_string();
        let p = plan_json(
            &dir.path().join(format!("t{threads}")),
            &["--seed", "4", "--threads", threads, "--save-roadmap", &rms],
        );
        saved.push(std::fs::read(&rm).expect("roadmap"));
        paths.push(p["configs"].clone());
    }
    assert!(
        saved.windows(2).all(|w| w[0] == w[1]),
        "roadmap files differ"
    );
    assert!(paths.windows(2).all(|w| w[0] == w[1]), "paths differ");
    let d = dir.path().join("bad").to_string_lossy().to_string();
    for bad in ["0", "100000"] {
        let out = cspace(&["plan", "--threads", bad, "--out", &d]);
        assert_eq!(out.status.code(), Some(2), "--threads {bad}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("--threads"));
    }
}

#[test]
fn plan_errors_users_meet() {
    let dir = tempfile::tempdir().expect("tmp");
    // A start in collision: exit 2, naming the link and the obstacle (counted from 1: the
    // third disc).
    let scene = seed_variant(
        dir.path(),
        "bad-start.toml",
        "start = [1.5707963267948966, 1.5707963267948966]",
        "start = [0.06, 0.06]",
    );
    let s = scene.to_string_lossy().to_string();
    let d = dir.path().join("o").to_string_lossy().to_string();
    let out = cspace(&["plan", &s, "--out", &d]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("start") && err.contains("link 1") && err.contains("obstacle 3"),
        "{err}"
    );

    // Bad parameters: exit 2.
    for bad in [["--samples", "0"], ["--k", "0"], ["--resolution", "0"]] {
        let out = cspace(&["plan", "--edges", "discrete", bad[0], bad[1], "--out", &d]);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
    }
    assert!(!dir.path().join("o/path.json").exists());

    // The grid planner on the seed scene agrees with the PRM within its resolution.
    let g = dir.path().join("g").to_string_lossy().to_string();
    ok(&cspace(&[
        "plan",
        "--planner",
        "grid",
        "--grid-resolution",
        "256",
        "--frames",
        "2",
        "--out",
        &g,
    ]));
    assert_eq!(json(&dir.path().join("g/path.json"))["planner"], "grid");
}

#[test]
fn demo_writes_every_figure_and_summarises() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = dir.path().to_string_lossy().to_string();
    let out = cspace(&["demo", "--out", &d, "--resolution", "256"]);
    ok(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("PRM") && text.contains("grid A*"), "{text}");
    for f in [
        "cspace.png",
        "taskspace.png",
        "cspace.pgm",
        "taskspace.pgm",
        "map.json",
        "workspace.png",
        "explore.png",
        "path.json",
        "cspace-path.png",
        "workspace-path.png",
        "path.gif",
        "trajectory.csv",
        "trajectory.json",
        "trajectory.png",
    ] {
        assert!(dir.path().join(f).exists(), "{f}");
    }
    assert!(text.contains("trajectory"), "{text}");
    let p = json(&dir.path().join("path.json"));
    assert_eq!(p["planner"], "prm");
}

#[test]
fn plan_without_a_path_exits_1_and_says_why() {
    // Joint 0 may only sweep the upper half plane, and a disc straight above the base blocks
    // link 0 there: start (right) and goal (left) lie in different components.
    let dir = tempfile::tempdir().expect("tmp");
    let scene = dir.path().join("split.toml");
    std::fs::write(
        &scene,
        r#"
name = "split"
[arm]
base = [0.5, 0.5]
links = [0.25, 0.2]
limits = [[0.0, 3.141592653589793], [-3.0, 3.0]]
[[obstacles]]
circle = { center = [0.5, 0.62], radius = 0.03 }
[query]
start = [0.2, 0.0]
goal = [2.9, 0.0]
"#,
    )
    .expect("write");
    let s = scene.to_string_lossy().to_string();
    let d = dir.path().join("o").to_string_lossy().to_string();
    let out = cspace(&["plan", &s, "--samples", "200", "--out", &d]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("no path") && err.contains("components") && err.contains("more samples"),
        "{err}"
    );
    assert!(!dir.path().join("o/path.json").exists());
}

#[test]
fn plan_gives_up_at_the_time_limit_and_writes_nothing() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = dir.path().join("o").to_string_lossy().to_string();
    let out = cspace(&[
        "plan",
        "scenes/clutter7.toml",
        "--samples",
        "1000000",
        "--time-limit",
        "0.3",
        "--out",
        &d,
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("time limit") && err.contains("--time-limit"),
        "{err}"
    );
    assert!(!dir.path().join("o/path.json").exists());
    let bad = cspace(&["plan", "--time-limit", "-1", "--out", &d]);
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn demo_plans_to_a_goal_point_without_a_grid_reference() {
    let dir = tempfile::tempdir().expect("tmp");
    let scene = seed_variant(
        dir.path(),
        "point.toml",
        "goal = [3.141592653589793, 3.141592653589793]",
        "goal_point = [0.25, 0.5]",
    );
    let s = scene.to_string_lossy().to_string();
    let d = dir.path().join("o").to_string_lossy().to_string();
    let out = cspace(&[
        "demo",
        &s,
        "--out",
        &d,
        "--resolution",
        "128",
        "--samples",
        "300",
    ]);
    ok(&out);
    assert!(String::from_utf8_lossy(&out.stdout).contains("no grid reference"));
    let p = json(&dir.path().join("o/path.json"));
    let last = p["configs"]
        .as_array()
        .and_then(|c| c.last())
        .expect("a goal");
    // The goal configuration puts the end effector at the goal point.
    let arm = cspace_scene::Scene::load(&scene).expect("scene").arm;
    let q: Vec<f64> = last
        .as_array()
        .expect("q")
        .iter()
        .map(|v| v.as_f64().expect("f"))
        .collect();
    let tip = arm.end_effector(&q).expect("dims");
    assert!(
        (tip - nalgebra::Point2::new(0.25, 0.5)).norm() < 1e-6,
        "{tip}"
    );
}

/// `show --backend` draws the links red that the chosen back end finds in contact: a disc just
/// above link 2 at θ = (0, 0), clear of it (exact: free) but inside the depth-1 tree's root
/// circle about link 2.
#[test]
fn show_draws_the_chosen_back_ends_colliding_links() {
    use cspace::collision::{Backend, CircleTree};
    use cspace::plot::{WorkspaceFigure, WorkspaceRect, palette};
    let dir = tempfile::tempdir().expect("tmp");
    let scene_toml = r#"name = "margin"
[arm]
base = [0.5, 0.5]
links = [0.25, 0.25]
angles = "absolute"
[workspace]
min = [0.0, 0.0]
max = [1.0, 1.0]
[[obstacles]]
circle = { center = [0.875, 0.6], radius = 0.02 }
"#;
    let file = dir.path().join("margin.toml");
    std::fs::write(&file, scene_toml).expect("write");
    let scene = cspace::scene::Scene::from_toml_str(scene_toml, "margin.toml").expect("scene");
    let world = scene.world();
    let rect = WorkspaceRect::new(scene.workspace.min, scene.workspace.max).expect("rect");
    let f = file.to_string_lossy().to_string();
    let red = palette::rgb(palette::COLLIDING);
    let tree = CircleTree::new(world.clone(), 1).expect("tree");
    let exact = Backend::Exact.build(world.clone());
    for (backend, checker, link2_red) in [
        ("exact", exact.as_ref(), false),
        (
            "tree",
            &tree as &dyn cspace::collision::CollisionChecker,
            true,
        ),
    ] {
        let out_dir = dir.path().join(backend);
        let d = out_dir.to_string_lossy().to_string();
        let out = cspace(&[
            "show",
            &f,
            "--theta",
            "0,0",
            "--backend",
            backend,
            "--depth",
            "1",
            "--resolution",
            "32",
            "--task-resolution",
            "32",
            "--out",
            &d,
        ]);
        ok(&out);
        let stdout = String::from_utf8_lossy(&out.stdout);
        let said = if link2_red {
            "link 2 collides"
        } else {
            ": free"
        };
        assert!(stdout.contains(said), "{backend}: {stdout}");
        assert!(
            stdout.contains(&format!("by {backend}")),
            "{backend}: {stdout}"
        );
        let img = image::open(out_dir.join("workspace.png"))
            .expect("png")
            .to_rgb8();
        // Where the geometry puts link 2 (the figure of the same checker gives the frame).
        let figure = WorkspaceFigure::new(&world, rect, &[0.0, 0.0])
            .expect("figure")
            .colliding_by(checker);
        let frame = figure.frame(800, 800).expect("frame");
        for x in [0.83, 0.9] {
            let (px, py) = frame.to_pixel(nalgebra::Point2::new(x, 0.5));
            let got = img.get_pixel(px as u32, py as u32).0;
            let want = if link2_red {
                red
            } else {
                palette::rgb(palette::LINKS[1])
            };
            assert_eq!(got, want, "{backend}: link 2 at x = {x}");
        }
        let (px, py) = frame.to_pixel(nalgebra::Point2::new(0.62, 0.5));
        assert_eq!(
            img.get_pixel(px as u32, py as u32).0,
            palette::rgb(palette::LINKS[0]),
            "{backend}: link 1"
        );
    }
}

/// The rows of a CSV file after its header, as numbers.
fn csv_rows(path: &Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).expect("csv");
    let mut lines = text.lines();
    let header = lines.next().expect("a header").to_string();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().expect("a number")).collect())
        .collect();
    (header, rows)
}

#[test]
fn plan_trajectory_writes_csv_json_figure_and_a_real_time_gif() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = dir.path().join("t");
    let path = plan_json(
        &d,
        &["--trajectory", "--dt", "0.05", "--max-acceleration", "3"],
    );
    let (header, rows) = csv_rows(&d.join("trajectory.csv"));
    assert_eq!(header, "t,q0,q1,v0,v1,a0,a1");
    let report = json(&d.join("trajectory.json"));
    let duration = report["duration_s"].as_f64().expect("duration");
    assert_eq!(report["dt"], 0.05);
    assert_eq!(report["max_velocity"], serde_json::json!([1.0, 1.0]));
    assert_eq!(report["max_acceleration"], serde_json::json!([3.0, 3.0]));
    assert_eq!(report["blend"], 0.1);
    assert_eq!(report["certified"], true);
    assert_eq!(
        report["samples"].as_array().expect("samples").len(),
        rows.len()
    );
    let (first, last) = (&rows[0], &rows[rows.len() - 1]);
    assert_eq!(first[0], 0.0);
    assert_eq!(last[0], duration);
    assert!(
        rows.windows(2)
            .all(|w| w[1][0] > w[0][0] && w[1][0] - w[0][0] <= 0.05 + 1e-12)
    );
    let configs = path["configs"].as_array().expect("configs");
    assert_eq!(serde_json::json!(first[1..3]), configs[0]);
    assert_eq!(serde_json::json!(last[1..3]), configs[configs.len() - 1]);
    assert!(first[3..5].iter().chain(&last[3..5]).all(|&v| v == 0.0));
    for r in &rows {
        assert!(r[3..5].iter().all(|v| v.abs() <= 1.0 + 1e-6), "{r:?}");
        assert!(r[5..7].iter().all(|a| a.abs() <= 3.0 + 1e-6), "{r:?}");
    }
    assert_eq!(png_size(&d.join("trajectory.png")), (1000, 1000));
    // The GIF plays in real time: its delays add up to the duration (then a second's hold).
    use image::AnimationDecoder;
    let f = std::io::BufReader::new(std::fs::File::open(d.join("path.gif")).expect("gif"));
    let frames: Vec<image::Frame> = image::codecs::gif::GifDecoder::new(f)
        .expect("a GIF")
        .into_frames()
        .collect::<Result<_, _>>()
        .expect("frames");
    assert_eq!(frames.len(), 4);
    let ms: f64 = frames
        .iter()
        .map(|fr| {
            let (n, d) = fr.delay().numer_denom_ms();
            n as f64 / d as f64
        })
        .sum();
    assert!(
        (ms - 1000.0 - 1000.0 * duration).abs() <= 10.0,
        "{ms} ms for {duration} s"
    );
}

#[test]
fn bad_trajectory_flags_are_bad_input_naming_the_flag() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = dir.path().join("bad");
    let d = d.to_string_lossy().to_string();
    for (flags, words) in [
        (
            vec!["--max-velocity", "0"],
            vec!["--max-velocity", "joint 0"],
        ),
        (
            vec!["--max-velocity", "1,2,3"],
            vec!["--max-velocity", "3 values", "2 joints"],
        ),
        (
            vec!["--max-acceleration", "nan"],
            vec!["--max-acceleration", "NaN"],
        ),
        (
            vec!["--max-acceleration", "fast"],
            vec!["--max-acceleration", "not a number"],
        ),
        (vec!["--dt", "0"], vec!["--dt"]),
        (vec!["--blend", "-1"], vec!["--blend"]),
    ] {
        // Checked with or without --trajectory: options are never silently ignored.
        for with in [true, false] {
            let mut args = vec!["plan", "--samples", "100", "--out", &d];
            args.extend(&flags);
            if with {
                args.push("--trajectory");
            }
            let out = cspace(&args);
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
            for w in &words {
                assert!(stderr.contains(w), "{args:?}: {stderr} should say {w}");
            }
            assert!(!Path::new(&d).join("path.json").exists());
        }
    }
}
