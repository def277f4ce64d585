//! Inputs bigger than they should be, and values users type: each refused or accepted plainly,
//! with bounded time and memory (issue 15's classes that are not scene-file rules).

#[cfg(target_os = "linux")]
use crate::common::peak_rss;
use crate::common::{cspace, cspace_within};
use std::path::Path;
use std::process::Output;
use std::time::Duration;

fn s(p: &Path) -> String {
    p.to_string_lossy().into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "exit {:?}: {}",
        o.status.code(),
        stderr(o)
    );
}

fn refused(o: &Output, code: i32, words: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(code), "{e}");
    assert!(!e.contains("panicked"), "{e}");
    for w in words {
        assert!(e.contains(w), "stderr lacks `{w}`: {e}");
    }
}

/// A scene of `n` discs (JSON), all far out of the seed arm's reach.
fn far_discs_json(n: usize) -> String {
    let discs: Vec<String> = (0..n)
        .map(|i| {
            format!(
                "{{\"circle\": {{\"center\": [{}, 50.0], \"radius\": 0.001}}}}",
                10.0 + i as f64 * 1e-3
            )
        })
        .collect();
    format!(
        "{{\"arm\": {{\"base\": [0.5, 0.5], \"links\": [0.25, 0.25]}}, \"obstacles\": [{}]}}",
        discs.join(", ")
    )
}

#[test]
fn obstacles_are_counted_while_parsing() {
    let tmp = tempfile::tempdir().expect("tmp");
    let path = tmp.path().join("many.json");
    std::fs::write(&path, far_discs_json(cspace::scene::MAX_OBSTACLES + 1)).expect("write");
    refused(
        &cspace(&["check", &s(&path), "--theta", "0,0"]),
        2,
        &["many.json", "obstacles", "more than the 100000 obstacles"],
    );
}

/// The most obstacles a scene may have, as TOML (7 MB, under `MAX_TOML_BYTES`) and as JSON
/// (6 MB): they load, and the peak memory stays within README's figures for the parsers (TOML
/// about 60× the file, JSON about 10×), plus the program itself. A 63 MB scene once took
/// 4.1 GB; the size limits are what keep the absolute peak small.
#[cfg(target_os = "linux")]
#[test]
fn a_maximal_scene_file_stays_within_its_documented_memory() {
    let tmp = tempfile::tempdir().expect("tmp");
    let n = cspace::scene::MAX_OBSTACLES;
    let mut toml = String::from("[arm]\nbase = [0.5, 0.5]\nlinks = [0.25, 0.25]\n");
    for i in 0..n {
        toml.push_str(&format!(
            "[[obstacles]]\ncircle = {{ center = [{:.6}, 50.0], radius = 0.001 }}\n",
            10.0 + i as f64 * 1e-4
        ));
    }
    assert!(toml.len() as u64 <= cspace::scene::MAX_TOML_BYTES);
    let json = far_discs_json(n);
    let baseline = 64u64 << 20;
    for (name, text, factor) in [("max.toml", toml, 70), ("max.json", json, 15)] {
        let path = tmp.path().join(name);
        std::fs::write(&path, &text).expect("write");
        let (peak, code) = peak_rss(&["check", &s(&path), "--theta", "0,0"]);
        assert_eq!(code, Some(0), "{name}");
        let bytes = text.len() as u64;
        assert!(
            peak <= factor * bytes + baseline,
            "{name}: {} MiB peak for a {} MiB file (more than {factor}× the file + 64 MiB)",
            peak >> 20,
            bytes >> 20
        );
    }
}

/// Large files are refused from their metadata, unread: a sparse file of 4 GiB costs nothing
/// to make and would take seconds and gigabytes to read.
#[test]
fn large_files_are_refused_before_they_are_read() {
    let tmp = tempfile::tempdir().expect("tmp");
    for (name, limit) in [
        ("big.toml", cspace::scene::MAX_TOML_BYTES),
        ("big.json", cspace::scene::MAX_FILE_BYTES),
    ] {
        let path = tmp.path().join(name);
        let f = std::fs::File::create(&path).expect("create");
        f.set_len(4 << 30).expect("sparse");
        refused(
            &cspace(&["check", &s(&path), "--theta", "0,0"]),
            2,
            &[name, "4294967296 bytes", &limit.to_string()],
        );
    }
    let roadmap = tmp.path().join("big.roadmap");
    std::fs::File::create(&roadmap)
        .expect("create")
        .set_len(4 << 30)
        .expect("sparse");
    refused(
        &cspace(&[
            "plan",
            "--roadmap",
            &s(&roadmap),
            "--frames",
            "2",
            "--grid-resolution",
            "16",
            "--out",
            &s(&tmp.path().join("out")),
        ]),
        2,
        &["--roadmap", "4294967296 bytes", "268435456"],
    );
    assert!(!tmp.path().join("out").exists());
}

/// Obstacles out of reach are culled for the maps: the map is the one of the scene without
/// them (and is drawn with them). The most obstacles a scene may have, all out of reach, map
/// in about the time of none (the task map alone once took 105 s for 100 000 of them; the
/// deadline only turns a hang into a failure).
#[test]
fn maps_ignore_obstacles_out_of_reach() {
    let tmp = tempfile::tempdir().expect("tmp");
    let far = tmp.path().join("far.json");
    std::fs::write(&far, far_discs_json(cspace::scene::MAX_OBSTACLES)).expect("write");
    let none = tmp.path().join("none.json");
    std::fs::write(&none, far_discs_json(0)).expect("write");
    let mut fractions = Vec::new();
    for scene in [&far, &none] {
        let out = tmp.path().join(scene.file_stem().expect("stem"));
        ok(&cspace_within(
            &[
                "map",
                &s(scene),
                "--resolution",
                "64",
                "--task-resolution",
                "64",
                "--out",
                &s(&out),
            ],
            Duration::from_secs(60),
        ));
        let json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("map.json")).expect("json"))
                .expect("parse");
        fractions.push(json["free_fraction"].as_f64().expect("fraction"));
        let pgm = std::fs::read(out.join("taskspace.pgm")).expect("pgm");
        fractions.push(pgm.iter().map(|&b| f64::from(b)).sum::<f64>());
    }
    assert_eq!(fractions[0], fractions[2]);
    assert_eq!(fractions[1], fractions[3]);
}

#[test]
fn a_time_limit_is_honoured_however_short() {
    let tmp = tempfile::tempdir().expect("tmp");
    let out = tmp.path().join("out");
    let o = cspace(&[
        "plan",
        "--samples",
        "200",
        "--time-limit",
        "1e-9",
        "--frames",
        "2",
        "--grid-resolution",
        "16",
        "--out",
        &s(&out),
    ]);
    refused(&o, 1, &["time limit of 1e-9 s"]);
    assert!(!out.exists());
}

#[test]
fn values_users_type_are_read_plainly() {
    let tmp = tempfile::tempdir().expect("tmp");
    // An exponent is a number, not a unit.
    ok(&cspace(&[
        "map",
        "--resolution",
        "16",
        "--task-resolution",
        "16",
        "--memory-budget",
        "1e9",
        "--out",
        &s(&tmp.path().join("a")),
    ]));
    // A JSON scene with a byte order mark loads, as a TOML one does.
    for (name, text) in [
        (
            "bom.json",
            "\u{feff}{\"arm\": {\"base\": [0.5, 0.5], \"links\": [0.25, 0.25]}}",
        ),
        (
            "bom.toml",
            "\u{feff}[arm]\nbase = [0.5, 0.5]\nlinks = [0.25, 0.25]\n",
        ),
    ] {
        let p = tmp.path().join(name);
        std::fs::write(&p, text).expect("write");
        ok(&cspace(&["check", &s(&p), "--theta", "0,0"]));
    }
    // A negative number is a value: the rule is said, not clap's `-- -1` tip.
    let o = cspace(&[
        "plan",
        "--edges",
        "discrete",
        "--resolution",
        "-1",
        "--out",
        &s(&tmp.path().join("b")),
    ]);
    refused(&o, 2, &["resolution", "-1"]);
    assert!(!stderr(&o).contains("-- -1"), "{}", stderr(&o));
}

/// The PRM path starts at the query's own start, as the grid planner's does, not at its
/// wrapped form.
#[test]
fn paths_start_at_the_querys_own_values() {
    let tmp = tempfile::tempdir().expect("tmp");
    let text = cspace::scene::Scene::SEED_TOML.to_string();
    let start_line = text
        .lines()
        .find(|l| l.trim_start().starts_with("start"))
        .expect("a start line")
        .to_string();
    let scene = tmp.path().join("wrapped.toml");
    // The seed start plus 2π on joint 0 and −2π on joint 1: the same configuration.
    let seed = cspace::scene::Scene::seed();
    let q = seed.query.as_ref().expect("query").start.clone();
    let wrapped = [q[0] + std::f64::consts::TAU, q[1] - std::f64::consts::TAU];
    std::fs::write(
        &scene,
        text.replace(
            &start_line,
            &format!("start = [{:?}, {:?}]", wrapped[0], wrapped[1]),
        ),
    )
    .expect("write");
    for planner in ["prm", "grid"] {
        let out = tmp.path().join(planner);
        ok(&cspace(&[
            "plan",
            &s(&scene),
            "--planner",
            planner,
            "--samples",
            "200",
            "--frames",
            "2",
            "--grid-resolution",
            "64",
            "--out",
            &s(&out),
        ]));
        let json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("path.json")).expect("path.json"))
                .expect("parse");
        let first: Vec<f64> =
            serde_json::from_value(json["configs"][0].clone()).expect("the first configuration");
        assert_eq!(first, wrapped, "{planner}");
    }
}

/// A valid but huge link radius (10⁶ m, the coordinate bound) with nothing to hit: `show`
/// (tree circles included) and `plan` draw every figure, since every shape is clipped to its
/// frame (plotters' polygon fill once took time growing with the radius and hung both).
#[test]
fn a_link_radius_of_a_million_metres_is_drawn_and_planned() {
    let tmp = tempfile::tempdir().expect("tmp");
    let scene = tmp.path().join("fat.toml");
    std::fs::write(
        &scene,
        "[arm]\nbase = [0.5, 0.5]\nlinks = [0.25, 0.25]\nlink_radius = 1e6\n\
         [query]\nstart = [0.0, 0.0]\ngoal = [3.0, 1.0]\n",
    )
    .expect("write");
    let shown = tmp.path().join("show");
    ok(&cspace_within(
        &[
            "show",
            &s(&scene),
            "--theta",
            "0.3,0.6",
            "--circles",
            "4",
            "--out",
            &s(&shown),
        ],
        Duration::from_secs(120),
    ));
    let planned = tmp.path().join("plan");
    ok(&cspace_within(
        &[
            "plan",
            &s(&scene),
            "--samples",
            "50",
            "--frames",
            "2",
            "--grid-resolution",
            "16",
            "--out",
            &s(&planned),
        ],
        Duration::from_secs(120),
    ));
    for png in [
        shown.join("workspace.png"),
        shown.join("explore.png"),
        planned.join("cspace-path.png"),
        planned.join("workspace-path.png"),
    ] {
        let img = image::open(&png).unwrap_or_else(|e| panic!("{}: {e}", png.display()));
        assert!(img.width() >= 120, "{}", png.display());
    }
    assert!(planned.join("path.gif").is_file());
}

/// `compare` shows its progress on a terminal (a pseudo-terminal from util-linux `script`; the
/// test is skipped where there is none), and nothing of it when stderr is not a terminal.
#[cfg(unix)]
#[test]
fn compare_shows_progress_on_a_terminal_only() {
    let args = ["compare", "--samples", "300000"];
    let piped = cspace(&args);
    ok(&piped);
    assert!(
        !stderr(&piped).contains("compare:"),
        "progress on a pipe: {}",
        stderr(&piped)
    );
    let command = format!("'{}' {}", env!("CARGO_BIN_EXE_cspace"), args.join(" "));
    let Ok(tty) = std::process::Command::new("script")
        .args(["-q", "-e", "-c", &command, "/dev/null"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env_remove("CSPACE_TEST_SIGNAL_AT")
        .output()
    else {
        eprintln!("no `script` here: the terminal half of this test is skipped");
        return;
    };
    let text = String::from_utf8_lossy(&tty.stdout);
    assert!(tty.status.success(), "{text}");
    // The bar names what it is doing (each timing phase lasts at least 0.2 s, long enough to be
    // drawn), before the table.
    for step in ["compare: ", "verdicts", "compare: timing"] {
        assert!(text.contains(step), "no `{step}` on the terminal: {text}");
    }
    assert!(text.contains("ns/check"), "{text}");
}

/// `cspace args` under a 3 GB address-space limit (`ulimit -v`, as a user or a batch system
/// sets it), from the package root.
#[cfg(target_os = "linux")]
fn cspace_capped(args: &[&str]) -> Output {
    std::process::Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 3000000 && exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_cspace"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env_remove("CSPACE_TEST_SIGNAL_AT")
        .output()
        .expect("sh runs")
}

/// Sizes within the option limits that cannot fit the address space are refused before
/// anything is allocated (a failed allocation would abort the process: exit by SIGABRT, no
/// message), and nothing is written.
#[cfg(target_os = "linux")]
#[test]
fn sizes_that_cannot_fit_the_address_space_are_refused_up_front() {
    let tmp = tempfile::tempdir().expect("tmp");
    let out = tmp.path().join("out");
    let o = s(&out);
    let plan = cspace_capped(&[
        "plan",
        "scenes/seed.toml",
        "--samples",
        "10000000",
        "--out",
        &o,
    ]);
    refused(&plan, 2, &["--samples 10000000", "ulimit -v", "GiB"]);
    let map = cspace_capped(&[
        "map",
        "scenes/three-link.toml",
        "--volume-resolution",
        "2048",
        "--memory-budget",
        "1e99",
        "--out",
        &o,
    ]);
    refused(&map, 2, &["--volume-resolution 2048", "ulimit -v"]);
    assert!(!out.exists(), "a refused run writes nothing");
    // What fits is not refused by the estimate.
    ok(&cspace_capped(&[
        "plan",
        "scenes/seed.toml",
        "--samples",
        "200",
        "--frames",
        "2",
        "--grid-resolution",
        "16",
        "--out",
        &o,
    ]));
}
