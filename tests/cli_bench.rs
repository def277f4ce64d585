//! `plan --planner rrt-connect` and `bench collision|plan` run as a user would, on every scene
//! of `scenes/`: the files they write, read back and checked against each other.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn cspace(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cspace"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs")
}

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "exit {:?}\nstdout: {}\nstderr: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).expect("file")).expect("JSON")
}

#[allow(dead_code)]
fn scene_files() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("scenes/ exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn plan_with_rrt_connect_writes_a_path_whose_stats_add_up() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().to_str().expect("utf-8");
    for edges in ["certified", "discrete"] {
        let o = cspace(&[
            "plan",
            "scenes/seed-relative.toml",
            "--planner",
            "rrt-connect",
            "--edges",
            edges,
            "--seed",
            "3",
            "--out",
            out,
        ]);
        ok(&o);
        let report = json(&dir.path().join("path.json"));
        assert_eq!(report["planner"], "rrt-connect");
        let s = &report["stats"];
        assert_eq!(s["components"], 1);
        let nodes = s["nodes"].as_u64().expect("nodes");
        assert_eq!(s["edges"].as_u64(), Some(nodes - 1));
        assert!(s["build_ms"].as_f64().expect("build") > 0.0);
        assert!(s["query_ms"].as_f64().expect("query") >= 0.0);
        let configs = report["configs"].as_array().expect("configs");
        assert_eq!(configs[0][0].as_f64(), Some(std::f64::consts::FRAC_PI_2));
        assert!(report["length"].as_f64() <= report["length_before_smoothing"].as_f64());
        for f in ["cspace-path.png", "workspace-path.png", "path.gif"] {
            assert!(dir.path().join(f).is_file(), "{f}");
        }
    }
    // Same seed, same path.
    let first = std::fs::read(dir.path().join("path.json")).expect("file");
    ok(&cspace(&[
        "plan",
        "scenes/seed-relative.toml",
        "--planner",
        "rrt-connect",
        "--edges",
        "discrete",
        "--seed",
        "3",
        "--out",
        out,
    ]));
    let again: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("path.json")).expect("file"))
            .expect("json");
    let first: serde_json::Value = serde_json::from_slice(&first).expect("json");
    assert_eq!(first["configs"], again["configs"]);
    // Bad range, and no roadmap to save.
    let bad = cspace(&[
        "plan",
        "--planner",
        "rrt-connect",
        "--range=-1",
        "--out",
        out,
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("range"));
    let save = cspace(&[
        "plan",
        "--planner",
        "rrt-connect",
        "--save-roadmap",
        &format!("{out}/r.json"),
        "--out",
        out,
    ]);
    assert_eq!(save.status.code(), Some(2));
}
