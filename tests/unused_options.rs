//! Options a run would ignore are still checked: a bad value is bad input (exit 2, the option
//! named), never silently accepted because this planner or edge mode does not read it.

use crate::common::cspace;

fn refused(args: &[&str], names: &str) {
    let out = cspace(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(
        stderr.contains(names),
        "{args:?} should name {names}: {stderr}"
    );
    assert!(out.stdout.is_empty(), "{args:?} printed a result");
}

#[test]
fn options_the_run_does_not_use_are_checked_too() {
    let out = tempfile::tempdir().expect("temp dir");
    let dir = out.path().join("run");
    let dir = dir.to_str().expect("utf-8 path");
    let scene = "scenes/seed-relative.toml";
    // PRM does not read --range; certified edges do not read --resolution.
    refused(&["plan", scene, "--range", "-3", "--out", dir], "range");
    refused(
        &[
            "plan",
            scene,
            "--range",
            "0",
            "--planner",
            "grid",
            "--out",
            dir,
        ],
        "range",
    );
    refused(
        &[
            "plan",
            scene,
            "--edges",
            "certified",
            "--resolution",
            "-3",
            "--out",
            dir,
        ],
        "resolution",
    );
    refused(
        &[
            "bench",
            "plan",
            scene,
            "--edges",
            "certified",
            "--resolution",
            "-3",
            "--runs",
            "1",
            "--out",
            dir,
        ],
        "resolution",
    );
    // A 2-joint arm has no volume: --volume-resolution is checked all the same.
    for bad in ["2049", "1"] {
        refused(
            &[
                "map",
                scene,
                "--resolution",
                "8",
                "--volume-resolution",
                bad,
                "--out",
                dir,
            ],
            "--volume-resolution",
        );
    }
    assert!(
        !out.path().join("run").exists(),
        "a refused run wrote its folder"
    );
}
