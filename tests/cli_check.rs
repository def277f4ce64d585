//! The `check` and `compare` subcommands, run as a user would.

use crate::common::cspace;
use std::process::Output;

fn json(out: &Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON object")
}

#[test]
fn check_json_has_the_documented_shape() {
    // Seed scene, absolute angles: (π/2, π/2) is straight up and free.
    let out = cspace(&["check", "--theta", "pi/2,pi/2", "--json"]);
    assert!(out.status.success());
    let v = json(&out);
    assert_eq!(v["collides"], false);
    assert_eq!(v["theta"].as_array().map(Vec::len), Some(2));
    for b in ["tree", "exact", "parry"] {
        assert_eq!(v["backends"][b]["collides"], false, "{b}");
        assert_eq!(
            v["backends"][b]["contacts"].as_array().map(Vec::len),
            Some(0)
        );
    }
    let c = v["backends"]["exact"]["clearance"]
        .as_f64()
        .expect("clearance");
    let p = v["backends"]["parry"]["clearance"]
        .as_f64()
        .expect("clearance");
    assert!(c > 0.0 && (c - p).abs() < 1e-9);
    assert!(v["backends"]["tree"].get("clearance").is_none());
}

#[test]
fn check_names_the_link_and_obstacle() {
    // Absolute angles, both links pointing at obstacle 2 (centre (0.8486, 0.5216), r 0.1002),
    // about 0.06 rad above the x axis from the base: along that ray the disc spans 0.249 m to
    // 0.449 m from the base, so link 0's tip (at 0.25 m) just reaches it and link 1 runs
    // through it.
    let out = cspace(&[
        "check",
        "--theta",
        "0.06,0.06",
        "--backend",
        "exact",
        "--json",
    ]);
    assert!(out.status.success());
    let v = json(&out);
    assert_eq!(v["collides"], true);
    let contacts = v["backends"]["exact"]["contacts"]
        .as_array()
        .expect("contacts");
    assert!(
        contacts
            .iter()
            .any(|c| c["link"] == 1 && c["obstacle"] == 2),
        "{contacts:?}"
    );
    assert!(
        v["backends"].get("tree").is_none(),
        "only the asked back end"
    );
    assert_eq!(v["backends"]["exact"]["clearance"].as_f64(), Some(0.0));
}

/// The text numbers links and obstacles from 1, as the study, the figures and the explorer
/// do (obstacles in scene order, as the figures' labels); the JSON keeps 0-based indices.
#[test]
fn check_text_numbers_links_and_obstacles_from_one() {
    let args = ["check", "--theta", "0.06,0.06", "--backend", "exact"];
    let text = cspace(&args);
    assert!(text.status.success());
    let text = String::from_utf8_lossy(&text.stdout).into_owned();
    let mut with_json = args.to_vec();
    with_json.push("--json");
    let v = json(&cspace(&with_json));
    let contacts = v["backends"]["exact"]["contacts"]
        .as_array()
        .expect("contacts")
        .clone();
    // Both links of the seed arm touch its third disc (index 2).
    assert_eq!(contacts.len(), 2, "{contacts:?}");
    for c in &contacts {
        let (l, o) = (
            c["link"].as_u64().expect("link"),
            c["obstacle"].as_u64().expect("obstacle"),
        );
        assert_eq!(o, 2);
        let said = format!("link {} touches obstacle {} (circle)", l + 1, o + 1);
        assert!(text.contains(&said), "`{said}` missing from: {text}");
    }
    assert!(
        !text.contains("link 0") && !text.contains("obstacle 2"),
        "{text}"
    );

    // Self-collision: the first and third links of a folded arm (JSON link 0, other_link 2).
    let dir = tempfile::tempdir().expect("tmp");
    let scene = dir.path().join("folded.toml");
    std::fs::write(
        &scene,
        "[arm]\nbase = [0.0, 0.0]\nlinks = [0.3, 0.2, 0.2]\nangles = \"relative\"\nself_collision = true\n",
    )
    .expect("scene");
    let scene = scene.to_string_lossy().into_owned();
    let args = [
        "check",
        &scene,
        "--theta",
        "0,2.5,2.5",
        "--backend",
        "exact",
    ];
    let out = cspace(&args);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let mut with_json = args.to_vec();
    with_json.push("--json");
    let v = json(&cspace(&with_json));
    let contacts = &v["backends"]["exact"]["contacts"];
    assert!(
        contacts
            .as_array()
            .expect("contacts")
            .iter()
            .any(|c| c["link"] == 0 && c["other_link"] == 2),
        "{contacts}"
    );
    assert!(text.contains("link 1 touches link 3"), "{text}");
    assert!(!text.contains("link 0"), "{text}");
}

#[test]
fn bad_input_exits_2_with_a_clear_message() {
    let out = cspace(&["check", "--theta", "1"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--theta") && err.contains("2 joints"), "{err}");
    assert!(!err.contains("panicked"));

    let out = cspace(&["check", "--theta", "1,zz"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("zz"));

    let out = cspace(&["check", "no-such-scene.toml", "--theta", "1,1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no-such-scene.toml"));

    let out = cspace(&["compare", "--samples", "0"]);
    assert_eq!(out.status.code(), Some(2));
    let out = cspace(&["check", "--theta", "1,1", "--depth", "99"]);
    assert_eq!(out.status.code(), Some(2));
    // Depth counts levels from 1, as the study does: there is no depth 0.
    let out = cspace(&["check", "--theta", "1,1", "--depth", "0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no depth 0"));
}

#[test]
fn compare_reports_consistent_counts() {
    let out = cspace(&["compare", "--samples", "3000", "--seed", "7", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json(&out);
    assert_eq!(v["samples"], 3000);
    // The study's default tree: depth 4, 8 leaves per 0.25 m link, margin L/16.
    assert_eq!(v["depth"], 4);
    let margin = v["tree_margin_m"].as_f64().expect("margin");
    assert!((margin - 0.015625).abs() < 1e-9, "{margin}");
    let tree = v["backends"]["tree"]["collisions"].as_u64().expect("n");
    let exact = v["backends"]["exact"]["collisions"].as_u64().expect("n");
    let parry = v["backends"]["parry"]["collisions"].as_u64().expect("n");
    let fp = v["disagreements"]["tree_false_positive"]
        .as_u64()
        .expect("n");
    assert_eq!(v["disagreements"]["tree_false_negative"], 0);
    assert_eq!(v["disagreements"]["exact_vs_parry"], 0);
    assert_eq!(exact, parry);
    // The tree only ever adds false positives on top of the exact collisions.
    assert_eq!(tree, exact + fp);
    assert!(exact > 0 && exact < 3000);
    for b in ["tree", "exact", "parry"] {
        assert!(v["backends"][b]["ns_per_check"].as_f64().expect("ns") > 0.0);
    }
    // Same seed, same verdicts.
    let again = json(&cspace(&[
        "compare",
        "--samples",
        "3000",
        "--seed",
        "7",
        "--json",
    ]));
    assert_eq!(
        again["backends"]["tree"]["collisions"],
        v["backends"]["tree"]["collisions"]
    );
}

#[test]
fn compare_runs_on_every_scene_file() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).expect("scenes/") {
        let path = entry.expect("entry").path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let p = path.to_string_lossy().to_string();
        let out = cspace(&["compare", &p, "--samples", "500", "--json"]);
        assert!(
            out.status.success(),
            "{p}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v = json(&out);
        assert_eq!(v["disagreements"]["tree_false_negative"], 0, "{p}");
        n += 1;
    }
    assert!(n >= 5, "expected the scene collection, found {n} files");
}

#[test]
fn explore_without_a_display_says_so() {
    // `--empty` (the study's start: no obstacles) is accepted, with or without a scene: the
    // run gets as far as looking for a display (exit 1), not a bad-flag error (exit 2).
    for args in [
        &["explore"][..],
        &["explore", "--empty"],
        &["explore", "scenes/seed.toml", "--empty"],
    ] {
        let out = cspace(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.contains("display") && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
}

/// Ctrl-C while the outputs are being written: exit 130, no temporary file left, the message
/// says so. The signal comes at a chosen point (the binary's test hook, after the second
/// temporary file is written), not after a chosen time, so the test has one outcome on any
/// machine (`tests/interrupt.rs` does the same for every signal and point).
#[cfg(feature = "test-hooks")]
#[test]
fn ctrl_c_stops_cleanly_and_leaves_no_temporary_file() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cspace"))
        .args([
            "map",
            "scenes/three-link.toml",
            "--resolution",
            "64",
            "--task-resolution",
            "64",
            "--out",
        ])
        .arg(dir.path())
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("CSPACE_TEST_SIGNAL_AT", "created-2:INT")
        .output()
        .expect("the binary runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("temporary files"), "{stderr}");
    assert!(out.stdout.is_empty(), "success printed after Ctrl-C");
    let left: Vec<String> = std::fs::read_dir(dir.path())
        .expect("dir")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    // Nothing was renamed into place yet, and nothing temporary is left.
    assert!(left.is_empty(), "left behind: {left:?}");
}
