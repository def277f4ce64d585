//! The bad-input corpus, run through the `cspace` binary as a user would.
//!
//! Every file in `tests/bad-scenes/` has at least one row in [`SCENE_CASES`]: which
//! subcommands to run it through, and the words stderr must hold (the file name is always
//! required, plus the field path and the rule). Every run must exit with code 2, print no
//! "panicked", and leave its `--out` folder absent or empty. [`FLAG_CASES`] does the same for
//! bad command-line values on a valid scene, and the roadmap cases build their files in a
//! temporary folder with `cspace plan --save-roadmap` first.
//!
//! Rows with `bug: Some(..)` were bugs when the corpus was written (the text says what went
//! wrong); each has its own regression test below, named `bug_…`, which must stay green.

use crate::common;
use crate::common::cspace;
#[cfg(target_os = "linux")]
use crate::common::peak_rss;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Which subcommands a case runs through.
#[derive(Clone, Copy, Debug)]
enum Runs {
    /// Every subcommand that reads a scene (check, compare, map, show, plan, demo, explore):
    /// for files that must be refused at load time.
    Every,
    /// `plan` with the PRM.
    Plan,
    /// `plan --planner grid`.
    PlanGrid,
    /// `demo`.
    Demo,
    /// `map` and `show`.
    Figures,
}

/// One row: a file of `tests/bad-scenes/`, how to run it, the words stderr must hold besides
/// the file name, and a known bug (skipped by the green test).
struct SceneCase {
    file: &'static str,
    runs: Runs,
    words: &'static [&'static str],
    bug: Option<&'static str>,
}

const fn case(file: &'static str, runs: Runs, words: &'static [&'static str]) -> SceneCase {
    SceneCase {
        file,
        runs,
        words,
        bug: None,
    }
}

const fn bug(
    file: &'static str,
    runs: Runs,
    words: &'static [&'static str],
    bug: &'static str,
) -> SceneCase {
    SceneCase {
        file,
        runs,
        words,
        bug: Some(bug),
    }
}

use Runs::{Demo, Every, Figures, Plan, PlanGrid};

/// The table: file → runs → words (field path, then the rule).
#[rustfmt::skip]
const SCENE_CASES: &[SceneCase] = &[
    case("empty.toml", Every, &["arm", "missing", "[arm]"]),
    case("empty.json", Every, &["(document)", "empty", "arm"]),
    case("not-toml.toml", Every, &["(document)", "not valid TOML", "line 1"]),
    case("not-json.json", Every, &["not valid JSON", "EOF"]),
    case("unknown-field.toml", Every, &["arm.colour", "unknown field `colour`", "link_radius", "line 5"]),
    case("unknown-top-level-table.toml", Every, &["wrkspace", "unknown field `wrkspace`", "workspace"]),
    case("unknown-field.json", Every, &["obstacle", "unknown field `obstacle`", "obstacles"]),
    case("missing-arm.toml", Every, &["arm", "missing", "base", "links"]),
    case("zero-links.toml", Every, &["arm.links", "at least one link", "got none"]),
    case("link-length-zero.toml", Every, &["arm.links[1]", "link length 0", "> 0"]),
    case("link-length-negative.toml", Every, &["arm.links[0]", "-0.25", "> 0"]),
    case("link-length-negative.json", Every, &["arm.links[1]", "-0.25", "> 0"]),
    case("link-length-nan.toml", Every, &["arm.links[1]", "NaN", "finite"]),
    case("link-length-inf.toml", Every, &["arm.links[0]", "inf", "finite"]),
    case("link-radius-negative.toml", Every, &["arm.link_radius", "-0.01", ">= 0"]),
    case("base-three-numbers.toml", Every, &["arm.base", "expected 2 numbers", "got 3"]),
    case("circle-radius-zero.toml", Every, &["obstacles[0].circle.radius", "0.0", "> 0"]),
    case("circle-radius-negative.toml", Every, &["obstacles[1].circle.radius", "-0.1", "> 0"]),
    case("circle-radius-nan.toml", Every, &["obstacles[0].circle.radius", "NaN", "finite"]),
    case("circle-radius-string.json", Every, &["obstacles[0].circle.radius", "invalid type", "string"]),
    case("polygon-two-vertices.toml", Every, &["obstacles[0].polygon", "at least 3 vertices", "got 2"]),
    case("polygon-repeated-vertices.toml", Every, &["obstacles[0].polygon", "vertices 0 and 2", "distinct"]),
    case("polygon-collinear.toml", Every, &["obstacles[0].polygon", "zero area", "collinear"]),
    case("scan-truncated.toml", Every, &["truncated-scan.yaml", "ranges[128]", "truncated", "--full-length", "obstacles[0].scan"]),
    case("scan-not-a-laserscan.toml", Every, &["odometry.yaml", "sensor_msgs/LaserScan", "unknown field `child_frame_id`"]),
    case("scan-missing-pose.toml", Every, &["obstacles[0].pose", "missing", "[x, y, yaw]"]),
    case("points-missing-radius.toml", Every, &["obstacles[0].point_radius", "missing", "0 allowed"]),
    case("points-csv-nan.toml", Every, &["nan-row.csv", "line 3", "NaN", "finite", "obstacles[0].points"]),
    case("points-npy-inf.toml", Every, &["inf-row.npy", "row 1", "inf", "finite"]),
    case("points-npy-three-columns.toml", Every, &["three-columns.npy", "(2, 3)", "(N, 2)"]),
    case("points-npy-too-many.toml", Every, &["too-many.npy", "2000000 points", "1000000"]),
    case("polygon-bowtie.toml", Every, &["obstacles[0].polygon", "self-intersecting", "simple"]),
    case("polygon-bowtie.json", Every, &["obstacles[0].polygon", "self-intersecting", "simple"]),
    case("coordinate-1e300.toml", Every, &["obstacles[0].circle.center", "1e300", "±1e6"]),
    case("polygon-vertex-1e300.toml", Every, &["obstacles[0].polygon[2]", "1e300", "±1e6"]),
    case("limits-lo-above-hi.toml", Every, &["arm.limits[1]", "lo must be below hi", "[2, -2]"]),
    case("limits-lo-equals-hi.toml", Every, &["arm.limits[0]", "lo must be below hi", "[1, 1]"]),
    case("limits-outside-bound.toml", Every, &["arm.limits[1]", "within [-4π, 4π]", "[13, 14]"]),
    case("limits-span-over-a-turn.toml", Every, &["arm.limits[0]", "at most one turn", "8.0000"]),
    case("limits-wrong-count.toml", Every, &["arm.limits", "1 limits given", "one [lo, hi] pair per joint"]),
    case("start-wrong-length.toml", Every, &["query.start", "3 angles", "2 joints"]),
    case("goal-wrong-length.toml", Every, &["query.goal", "1 angles", "2 joints"]),
    case("start-outside-limits.toml", Every, &["query.start[0]", "1.5", "outside joint 0's limits"]),
    case("goal-point-out-of-reach.toml", Every, &["query.goal_point", "out of reach", "0.500000 m"]),
    // Valid files whose query collides: only planning refuses them.
    // Links and obstacles counted from 1, as `check` counts them.
    case("start-in-collision.toml", Plan, &["start", "in collision", "link 2 touches obstacle 2"]),
    case("goal-in-collision.toml", Plan, &["goal", "in collision", "link 2 touches obstacle 1"]),
    case("start-in-collision.toml", PlanGrid, &["start", "in collision", "link 2 touches obstacle 2"]),
    case("goal-in-collision.toml", PlanGrid, &["goal", "in collision", "link 2 touches obstacle 1"]),
    bug(
        "start-in-collision.toml",
        Plan,
        &["query.start"],
        "plan's in-collision error names `the start configuration`, not the field path query.start",
    ),
    bug(
        "goal-in-collision.toml",
        Plan,
        &["query.goal"],
        "plan's in-collision error names `the goal configuration`, not the field path query.goal",
    ),
    bug(
        "start-in-collision.toml",
        Demo,
        &["start", "in collision"],
        "demo writes 8 map files into --out before it finds the start in collision",
    ),
    bug(
        "goal-in-collision.toml",
        Demo,
        &["goal", "in collision"],
        "demo writes 8 map files into --out before it finds the goal in collision",
    ),
    // A valid 1-link arm: no 2-D figures. The refusal itself is in FLAG_CASES (green).
    bug(
        "one-link-arm.toml",
        Figures,
        &["1-joint", "2 or more joints"],
        "map and show refuse a 1-link arm without naming the scene file",
    ),
    bug(
        "one-link-arm.toml",
        Plan,
        &["1-joint"],
        "plan on a 1-link arm plans, writes path.json, then refuses the figures (exit 2, half the outputs)",
    ),
    // Issue 15: a degenerate frame made map, show and demo allocate 17 GB; long arms hung.
    case("workspace-degenerate.toml", Every, &["workspace.max", "at least 1e-6 m"]),
    case("workspace-sliver.toml", Every, &["workspace.max", "of the other side"]),
    case("too-many-links.toml", Every, &["arm.links", "at most 64 links", "got 65"]),
];

/// A bad command-line value on a valid scene: the arguments (`{out}` is replaced by the output
/// folder), the words stderr must hold (the flag, then the rule), and a known bug.
struct FlagCase {
    args: &'static [&'static str],
    words: &'static [&'static str],
    bug: Option<&'static str>,
}

const SEED: &str = "scenes/seed.toml";
const THREE: &str = "scenes/three-link.toml";
const LIMITS: &str = "scenes/limits.toml";
const ONE: &str = "tests/bad-scenes/one-link-arm.toml";

const fn flag(args: &'static [&'static str], words: &'static [&'static str]) -> FlagCase {
    FlagCase {
        args,
        words,
        bug: None,
    }
}

#[rustfmt::skip]
const FLAG_CASES: &[FlagCase] = &[
    flag(&["map", SEED, "--resolution", "0", "--out", "{out}"], &["--resolution 0", "allowed 2 to 65536"]),
    flag(&["map", SEED, "--resolution", "1", "--out", "{out}"], &["--resolution 1", "allowed 2 to 65536"]),
    flag(&["map", SEED, "--resolution", "65537", "--out", "{out}"], &["--resolution 65537", "allowed 2 to 65536"]),
    // The memory guard: a 4096² bit grid takes 2 MiB.
    flag(
        &["map", SEED, "--resolution", "4096", "--memory-budget", "1MiB", "--out", "{out}"],
        &["2.0 MiB", "memory budget of 1.0 MiB", "lower the resolution"],
    ),
    flag(&["map", SEED, "--memory-budget", "0", "--out", "{out}"], &["0", "positive size"]),
    // The circles drawn are bounded over all links: 3 × 2^20 is too many.
    flag(
        &["show", THREE, "--circles", "21", "--resolution", "16", "--task-resolution", "16", "--out", "{out}"],
        &["--circles 21", "3 links", "65536"],
    ),
    flag(&["map", SEED, "--memory-budget", "1", "--out", "{out}"], &["--memory-budget 1 B", "memory budget"]),
    // `plan` and `bench plan` check a request alike: one bound, one message.
    flag(&["plan", SEED, "--time-limit", "1e300", "--out", "{out}"], &["--time-limit 1e300:", "at most 1e7"]),
    flag(&["bench", "plan", SEED, "--time-limit", "1e300", "--out", "{out}"], &["--time-limit 1e300:", "at most 1e7"]),
    flag(
        &["bench", "plan", SEED, "--edges", "discrete", "--resolution", "1e-9", "--runs", "1", "--out", "{out}"],
        &["--resolution", "MAX_DISCRETE_STEPS"],
    ),
    flag(&["map", SEED, "--task-resolution", "0", "--out", "{out}"], &["--task-resolution 0", "allowed 1 to 8192"]),
    flag(
        &["map", SEED, "--backend", "tree", "--depth", "22", "--resolution", "16", "--out", "{out}"],
        &["--depth 22", "allowed 1 to 21"],
    ),
    flag(
        &["map", SEED, "--backend", "tree", "--depth", "0", "--resolution", "16", "--out", "{out}"],
        &["--depth 0", "no depth 0", "allowed 1 to 21"],
    ),
    flag(&["map", SEED, "--backend", "quantum", "--out", "{out}"], &["--backend", "quantum"]),
    flag(&["map", THREE, "--slice", "0,3", "--resolution", "16", "--out", "{out}"], &["--slice", "joint 3 does not exist"]),
    flag(&["map", THREE, "--slice", "1,1", "--resolution", "16", "--out", "{out}"], &["--slice", "must differ"]),
    flag(&["map", SEED, "--at", "0,0", "--resolution", "16", "--out", "{out}"], &["--at", "needs --slice"]),
    flag(
        &["map", THREE, "--slice", "0,1", "--at", "0,0", "--resolution", "16", "--out", "{out}"],
        &["--at", "2 angle(s)", "3 joints"],
    ),
    flag(&["map", SEED, "--out", SEED], &["--out", "seed.toml", "not a folder"]),
    flag(&["plan", SEED, "--samples", "0", "--out", "{out}"], &["--samples 0:", "at least one sample"]),
    flag(&["plan", SEED, "--k", "0", "--out", "{out}"], &["--k 0:", "at least one neighbour"]),
    flag(&["plan", SEED, "--max-draws", "0", "--out", "{out}"], &["--max-draws 0:", "at least 1"]),
    flag(&["plan", SEED, "--frames", "1", "--out", "{out}"], &["--frames 1", "allowed 2 to 240"]),
    flag(&["plan", SEED, "--frames", "100000", "--out", "{out}"], &["--frames 100000", "allowed 2 to 240"]),
    flag(
        &["plan", SEED, "--edges", "discrete", "--resolution", "0", "--out", "{out}"],
        &["--resolution 0:", "finite number > 0"],
    ),
    flag(
        &["plan", SEED, "--edges", "discrete", "--resolution=-1", "--out", "{out}"],
        &["--resolution -1:", "finite number > 0"],
    ),
    flag(
        &["plan", SEED, "--edges", "discrete", "--resolution", "nan", "--out", "{out}"],
        &["--resolution NaN:", "finite number > 0"],
    ),
    flag(
        &["plan", SEED, "--edges", "discrete", "--resolution", "100", "--out", "{out}"],
        &["--resolution 100:", "at most π/16"],
    ),
    flag(
        &["plan", SEED, "--edges", "discrete", "--resolution", "1e300", "--out", "{out}"],
        &["--resolution 1e300:", "at most π/16"],
    ),
    // Certified edges do not read the step, but a bad one is still refused.
    flag(&["plan", SEED, "--resolution", "0.5", "--out", "{out}"], &["--resolution 0.5:", "at most π/16"]),
    flag(
        &["bench", "plan", SEED, "--runs", "1", "--edges", "discrete", "--resolution", "100", "--out", "{out}"],
        &["--resolution", "at most π/16"],
    ),
    flag(&["plan", THREE, "--planner", "grid", "--out", "{out}"], &["three-link.toml", "2-joint arm", "3 joints"]),
    FlagCase {
        args: &["plan", SEED, "--planner", "grid", "--grid-resolution", "1", "--out", "{out}"],
        words: &["--grid-resolution", "at least 2"],
        bug: Some("plan --planner grid --grid-resolution 1 says `resolution 1 is too small` without naming the flag --grid-resolution"),
    },
    flag(&["plan", SEED, "--roadmap", "no-such-roadmap.json", "--out", "{out}"], &["--roadmap", "no-such-roadmap.json", "cannot be read"]),
    flag(&["check", SEED, "--theta", "1,2,3"], &["--theta", "3 angle(s)", "2 joints"]),
    flag(&["check", SEED, "--theta", "1,nan"], &["--theta", "not a finite angle"]),
    flag(&["check", SEED, "--theta", "1,abc"], &["--theta", "`abc` is not an angle"]),
    flag(&["check", SEED, "--theta", "1,pi/0"], &["--theta", "pi/0"]),
    flag(&["check", SEED, "--theta", "1,1", "--depth", "99"], &["--depth 99", "allowed 1 to 21"]),
    flag(&["check", SEED, "--theta", "1,1", "--depth", "0"], &["--depth 0", "root circle alone", "allowed 1 to 21"]),
    flag(&["compare", SEED, "--samples", "10", "--depth", "0"], &["--depth 0", "allowed 1 to 21"]),
    flag(
        &["show", SEED, "--circles", "0", "--resolution", "16", "--task-resolution", "16", "--out", "{out}"],
        &["--circles 0", "allowed 1 to 21"],
    ),
    flag(&["check", "tests/bad-scenes/no-such-file.toml"], &["no-such-file.toml", "(file)", "cannot read"]),
    flag(&["check", "tests/bad-scenes"], &["bad-scenes", "(file)", "folder"]),
    flag(&["compare", SEED, "--samples", "0"], &["--samples 0", "allowed 1 to 10000000"]),
    flag(&["compare", SEED, "--samples", "10000001"], &["--samples 10000001", "allowed 1 to 10000000"]),
    flag(&["show", SEED, "--theta", "1", "--out", "{out}"], &["--theta", "1 angle(s)", "2 joints"]),
    flag(&["show", SEED, "--resolution", "0", "--out", "{out}"], &["--resolution 0", "allowed 2"]),
    FlagCase {
        args: &["show", SEED, "--circles", "50", "--resolution", "16", "--task-resolution", "16", "--out", "{out}"],
        words: &["--circles 50", "allowed 1 to 21"],
        bug: Some("show --circles 50 is refused as `--depth 50 is too deep`: it names a flag show does not have"),
    },
    flag(&["demo", SEED, "--resolution", "1", "--out", "{out}"], &["--resolution 1", "allowed 2"]),
    FlagCase {
        args: &["check", LIMITS, "--theta", "3,0"],
        words: &["--theta", "3", "outside joint 0's limits"],
        bug: Some("check --theta outside the joint limits is answered as if the arm could get there"),
    },
    FlagCase {
        args: &["show", LIMITS, "--theta", "3,0", "--resolution", "16", "--task-resolution", "16", "--out", "{out}"],
        words: &["--theta", "3", "outside joint 0's limits"],
        bug: Some("show --theta outside the joint limits draws the arm where it cannot go"),
    },
    flag(&["map", ONE, "--resolution", "16", "--out", "{out}"], &["1-joint arm", "2 or more joints"]),
    flag(&["show", ONE, "--resolution", "16", "--out", "{out}"], &["1-joint arm", "2 or more joints"]),
    flag(&["demo", ONE, "--samples", "20", "--resolution", "16", "--out", "{out}"], &["1-joint arm", "2 or more joints"]),
    // Issue 15: a discrete step so fine that one edge needed gigabytes of queue.
    flag(
        &["plan", SEED, "--edges", "discrete", "--resolution", "1e-9", "--frames", "2", "--grid-resolution", "16", "--out", "{out}"],
        &["resolution", "1e-9", "MAX_DISCRETE_STEPS"],
    ),
    // A negative value is read as the value it is, not as a flag (no "use -- -1" tip).
    flag(
        &["plan", SEED, "--edges", "discrete", "--resolution", "-1", "--frames", "2", "--grid-resolution", "16", "--out", "{out}"],
        &["resolution", "-1", "> 0"],
    ),
    flag(&["map", SEED, "--resolution", "-1", "--out", "{out}"], &["--resolution", "-1", "invalid value"]),
    FlagCase {
        args: &["demo", SEED, "--samples", "0", "--resolution", "16", "--out", "{out}"],
        words: &["--samples 0:", "at least one sample"],
        bug: Some("demo --samples 0 writes 8 map files into --out before it validates the planning parameters"),
    },
];

/// The argument lists a scene case runs, `{file}` and `{out}` filled in.
fn runs_for(runs: Runs, file: &str, out: &str) -> Vec<Vec<String>> {
    #[rustfmt::skip]
    let lists: &[&[&str]] = match runs {
        Every => &[
            &["check", "{file}"],
            &["check", "{file}", "--theta", "0.1,0.2", "--json"],
            &["compare", "{file}", "--samples", "10"],
            &["map", "{file}", "--resolution", "16", "--task-resolution", "16", "--out", "{out}"],
            &["show", "{file}", "--resolution", "16", "--task-resolution", "16", "--out", "{out}"],
            &["plan", "{file}", "--samples", "20", "--frames", "2", "--grid-resolution", "16", "--out", "{out}"],
            &["demo", "{file}", "--samples", "20", "--resolution", "16", "--out", "{out}"],
            &["explore", "{file}"],
        ],
        Plan => &[&["plan", "{file}", "--samples", "20", "--frames", "2", "--grid-resolution", "16", "--out", "{out}"]],
        PlanGrid => &[&["plan", "{file}", "--planner", "grid", "--grid-resolution", "32", "--frames", "2", "--out", "{out}"]],
        Demo => &[&["demo", "{file}", "--samples", "20", "--resolution", "16", "--out", "{out}"]],
        Figures => &[
            &["map", "{file}", "--resolution", "16", "--task-resolution", "16", "--out", "{out}"],
            &["show", "{file}", "--resolution", "16", "--task-resolution", "16", "--out", "{out}"],
        ],
    };
    lists
        .iter()
        .map(|l| {
            l.iter()
                .map(|a| a.replace("{file}", file).replace("{out}", out))
                .collect()
        })
        .collect()
}

/// Files left in `dir` (none when it does not exist).
fn files_in(dir: &Path) -> Vec<String> {
    match std::fs::read_dir(dir) {
        Err(_) => Vec::new(),
        Ok(entries) => entries
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect(),
    }
}

/// Runs `args` and returns what is wrong with the outcome (empty when it is right): exit code
/// 2, every word in stderr, no panic, nothing written into `out`.
fn problems(args: &[String], words: &[&str], out: &Path) -> Vec<String> {
    let _ = std::fs::remove_dir_all(out);
    let output = cspace(args);
    let stderr = String::from_utf8_lossy(&output.stderr);
    let mut wrong = Vec::new();
    if output.status.code() != Some(2) {
        wrong.push(format!("exit code {:?}, want 2", output.status.code()));
    }
    if stderr.contains("panicked") {
        wrong.push("stderr says `panicked`".into());
    }
    for w in words {
        if !stderr.contains(w) {
            wrong.push(format!("stderr lacks `{w}`"));
        }
    }
    let left = files_in(out);
    if !left.is_empty() {
        wrong.push(format!("files written into --out: {left:?}"));
    }
    if wrong.is_empty() {
        Vec::new()
    } else {
        vec![format!(
            "`cspace {}`: {}\n    stderr: {}",
            args.join(" "),
            wrong.join("; "),
            stderr.trim()
        )]
    }
}

fn scene_case_problems(c: &SceneCase) -> Vec<String> {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("out");
    let file = format!("tests/bad-scenes/{}", c.file);
    let mut words = vec![c.file];
    words.extend_from_slice(c.words);
    runs_for(c.runs, &file, &out.to_string_lossy())
        .iter()
        .flat_map(|args| problems(args, &words, &out))
        .collect()
}

fn flag_case_problems(c: &FlagCase) -> Vec<String> {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("out");
    let args: Vec<String> = c
        .args
        .iter()
        .map(|a| a.replace("{out}", &out.to_string_lossy()))
        .collect();
    problems(&args, c.words, &out)
}

fn assert_no_problems(problems: Vec<String>) {
    assert!(
        problems.is_empty(),
        "{} problem(s):\n{}",
        problems.len(),
        problems.join("\n")
    );
}

#[test]
fn every_bad_scene_gives_its_error() {
    let problems: Vec<String> = SCENE_CASES
        .iter()
        .filter(|c| c.bug.is_none())
        .flat_map(scene_case_problems)
        .collect();
    assert_no_problems(problems);
}

#[test]
fn every_bad_flag_gives_its_error() {
    let problems: Vec<String> = FLAG_CASES
        .iter()
        .filter(|c| c.bug.is_none())
        .flat_map(flag_case_problems)
        .collect();
    assert_no_problems(problems);
}

#[test]
fn every_file_in_the_corpus_has_a_row_and_every_row_a_file() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad-scenes");
    // `data/` holds the scan and point files the scenes refer to: not cases themselves.
    let mut on_disk: Vec<String> = files_in(&dir).into_iter().filter(|f| f != "data").collect();
    on_disk.sort();
    for f in &on_disk {
        assert!(
            SCENE_CASES.iter().any(|c| c.file == f),
            "tests/bad-scenes/{f} has no row in SCENE_CASES"
        );
    }
    for c in SCENE_CASES {
        assert!(
            on_disk.iter().any(|f| f == c.file),
            "SCENE_CASES names {}, not in tests/bad-scenes/",
            c.file
        );
    }
    assert!(
        on_disk.len() >= 38,
        "the corpus shrank to {} files",
        on_disk.len()
    );
}

/// The known bugs, each on its own so it can be un-ignored when fixed.
fn scene_bug(file: &str, runs: fn(&Runs) -> bool) {
    let rows: Vec<&SceneCase> = SCENE_CASES
        .iter()
        .filter(|c| c.file == file && c.bug.is_some() && runs(&c.runs))
        .collect();
    assert!(!rows.is_empty(), "no bug row for {file}");
    assert_no_problems(rows.into_iter().flat_map(scene_case_problems).collect());
}

fn flag_bug(first_args: &[&str]) {
    let rows: Vec<&FlagCase> = FLAG_CASES
        .iter()
        .filter(|c| c.bug.is_some() && c.args.starts_with(first_args))
        .collect();
    assert!(!rows.is_empty(), "no bug row for {first_args:?}");
    assert_no_problems(rows.into_iter().flat_map(flag_case_problems).collect());
}

#[test]
fn bug_plan_start_in_collision_names_query_start() {
    scene_bug("start-in-collision.toml", |r| matches!(r, Plan));
}

#[test]
fn bug_plan_goal_in_collision_names_query_goal() {
    scene_bug("goal-in-collision.toml", |r| matches!(r, Plan));
}

#[test]
fn bug_demo_start_in_collision_writes_nothing() {
    scene_bug("start-in-collision.toml", |r| matches!(r, Demo));
}

#[test]
fn bug_demo_goal_in_collision_writes_nothing() {
    scene_bug("goal-in-collision.toml", |r| matches!(r, Demo));
}

#[test]
fn bug_theta_outside_the_limits_is_refused() {
    flag_bug(&["check", LIMITS, "--theta"]);
    flag_bug(&["show", LIMITS, "--theta"]);
}

#[test]
fn bug_one_link_figures_error_names_the_file() {
    scene_bug("one-link-arm.toml", |r| matches!(r, Figures));
}

#[test]
fn bug_one_link_plan_writes_nothing_or_everything() {
    scene_bug("one-link-arm.toml", |r| matches!(r, Plan));
}

#[test]
fn bug_demo_samples_zero_writes_nothing() {
    flag_bug(&["demo", SEED, "--samples", "0"]);
}

#[test]
fn bug_grid_resolution_error_names_the_flag() {
    flag_bug(&["plan", SEED, "--planner", "grid", "--grid-resolution"]);
}

#[test]
fn bug_show_circles_error_names_the_flag() {
    flag_bug(&["show", SEED, "--circles"]);
}

// ---- Roadmap files: made by `cspace plan --save-roadmap`, then damaged or reused. ----

fn s(v: &[&str]) -> Vec<String> {
    v.iter().map(|a| a.to_string()).collect()
}

/// Saves a roadmap for `scene` into `dir/name` and returns its path.
fn saved_roadmap(dir: &Path, scene: &str, name: &str) -> PathBuf {
    let path = dir.join(name);
    let out = dir.join(format!("{name}-out"));
    let output = cspace(&s(&[
        "plan",
        scene,
        "--samples",
        "60",
        "--frames",
        "2",
        "--grid-resolution",
        "32",
        "--save-roadmap",
        &path.to_string_lossy(),
        "--out",
        &out.to_string_lossy(),
    ]));
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(path.is_file());
    path
}

fn plan_on(scene: &str, roadmap: &Path, out: &Path) -> Vec<String> {
    s(&[
        "plan",
        scene,
        "--roadmap",
        &roadmap.to_string_lossy(),
        "--frames",
        "2",
        "--grid-resolution",
        "32",
        "--out",
        &out.to_string_lossy(),
    ])
}

#[test]
fn roadmap_of_another_scene_is_refused() {
    let dir = tempfile::tempdir().expect("tmp");
    let roadmap = saved_roadmap(
        dir.path(),
        "scenes/seed-relative.toml",
        "relative.roadmap.json",
    );
    let out = dir.path().join("out");
    // The same arm and obstacles in another convention, and another arm altogether.
    for scene in [SEED, "scenes/wrap.toml", "scenes/limits.toml"] {
        assert_no_problems(problems(
            &plan_on(scene, &roadmap, &out),
            &[
                "--roadmap",
                "relative.roadmap.json",
                "built for scene",
                "build a new roadmap",
            ],
            &out,
        ));
    }
    // A roadmap of a 3-link arm on a 2-link scene.
    let three = saved_roadmap(dir.path(), THREE, "three.roadmap.json");
    assert_no_problems(problems(
        &plan_on(SEED, &three, &out),
        &["three.roadmap.json", "built for scene"],
        &out,
    ));
}

#[test]
fn truncated_or_damaged_roadmaps_are_refused() {
    let dir = tempfile::tempdir().expect("tmp");
    let roadmap = saved_roadmap(dir.path(), SEED, "seed.roadmap.json");
    let bytes = std::fs::read(&roadmap).expect("read");
    assert!(bytes.len() > 1000);
    let out = dir.path().join("out");
    let mut variants: Vec<(String, Vec<u8>)> = Vec::new();
    for keep in [
        0,
        1,
        bytes.len() / 3,
        bytes.len() / 2,
        bytes.len() - 2,
        bytes.len() - 1,
    ] {
        variants.push((format!("truncated to {keep} bytes"), bytes[..keep].to_vec()));
    }
    // One digit changed in the middle: still JSON, still the right length.
    let mut flipped = bytes.clone();
    let mid = (bytes.len() / 2..bytes.len())
        .find(|&i| bytes[i].is_ascii_digit() && bytes[i] != b'7')
        .expect("a digit");
    flipped[mid] = b'7';
    variants.push(("one digit changed".into(), flipped));
    variants.push(("not JSON".into(), b"this is not a roadmap".to_vec()));
    variants.push(("another JSON document".into(), b"{\"nodes\": []}".to_vec()));
    for (what, content) in variants {
        let bad = dir.path().join("bad.roadmap.json");
        std::fs::write(&bad, &content).expect("write");
        let p = problems(
            &plan_on(SEED, &bad, &out),
            &["--roadmap", "bad.roadmap.json", "corrupt"],
            &out,
        );
        assert!(p.is_empty(), "{what}: {}", p.join("\n"));
    }
    // The intact file still works, so the refusals above are about the damage.
    let ok = cspace(&plan_on(SEED, &roadmap, &out));
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
}

/// A roadmap saved with coarse discrete edges and queried with certified ones (the default)
/// answers with a path validated certified: free along its whole motion, which the straight
/// path the coarse edges allow is not. The file's parameters that the flags contradict are
/// refused, and the note says which mode validated the path.
#[test]
fn a_loaded_roadmap_answers_in_the_edge_mode_asked_for_now() {
    use cspace_collision::{CollisionChecker, Exact};
    let dir = tempfile::tempdir().expect("tmp");
    let roadmap = dir.path().join("coarse.roadmap.json");
    let out = dir.path().join("out");
    let save = cspace(&s(&[
        "plan",
        SEED,
        "--samples",
        "60",
        "--edges",
        "discrete",
        "--resolution",
        "0.19",
        "--frames",
        "2",
        "--grid-resolution",
        "32",
        "--save-roadmap",
        &roadmap.to_string_lossy(),
        "--out",
        &out.to_string_lossy(),
    ]));
    assert!(
        save.status.success(),
        "{}",
        String::from_utf8_lossy(&save.stderr)
    );
    let planned = cspace(&plan_on(SEED, &roadmap, &out));
    let stderr = String::from_utf8_lossy(&planned.stderr);
    assert!(planned.status.success(), "{stderr}");
    assert!(
        stderr.contains("discrete (step 0.19 rad)") && stderr.contains("validated with certified"),
        "{stderr}"
    );
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("path.json")).expect("path.json"))
            .expect("json");
    assert_eq!(report["planner"], "prm", "the roadmap's planner");
    let configs: Vec<Vec<f64>> =
        serde_json::from_value(report["configs"].clone()).expect("configs");
    let scene = cspace_scene::Scene::load(Path::new(SEED)).expect("seed");
    let exact = Exact::new(scene.world());
    for w in configs.windows(2) {
        for i in 0..=2000 {
            let t = f64::from(i) / 2000.0;
            let q: Vec<f64> = w[0]
                .iter()
                .zip(&w[1])
                .map(|(a, b)| a + t * (b - a))
                .collect();
            assert!(!exact.collides(&q), "the path collides at {q:?}");
        }
    }
    // The roadmap's own planner and k, or nothing: a contradiction is bad input.
    for (extra, words) in [
        (
            ["--planner", "lazy-prm"],
            ["--planner lazy-prm", "built by prm"],
        ),
        (["--k", "4"], ["--k 4", "built with k = 10"]),
    ] {
        let mut args = plan_on(SEED, &roadmap, &out);
        args.extend(extra.iter().map(|a| a.to_string()));
        let p = problems(&args, &words, &out);
        assert!(p.is_empty(), "{extra:?}: {}", p.join("\n"));
    }
}

#[test]
#[cfg(target_os = "linux")]
fn bug_memory_budget_bounds_the_whole_run() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("out");
    let budget: u64 = 64 << 20;
    let (peak, code) = peak_rss(&s(&[
        "map",
        SEED,
        "--resolution",
        "16384",
        "--task-resolution",
        "64",
        "--memory-budget",
        "64MiB",
        "--out",
        &out.to_string_lossy(),
    ]));
    // Refused (exit 2, nothing written), or done within the budget plus the program itself.
    if code == Some(2) {
        assert!(files_in(&out).is_empty());
        return;
    }
    assert_eq!(code, Some(0));
    assert!(
        peak <= budget + (64 << 20),
        "peak resident memory {} MiB with a budget of {} MiB",
        peak >> 20,
        budget >> 20
    );
}

/// Runs `cspace args` under `sh` with the address space capped at `vmem_mib` MiB (so that a
/// runaway allocation fails instead of swapping the machine) and kills it after `limit`.
/// Returns the exit code (`None` when killed by a signal or by the time limit) and stderr.
#[cfg(target_os = "linux")]
fn run_capped(
    args: &[&str],
    limit: std::time::Duration,
    vmem_mib: u64,
) -> (Option<i32>, String, bool) {
    use std::io::Read;
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {}; exec \"$0\" \"$@\"", vmem_mib * 1024))
        .arg(env!("CARGO_BIN_EXE_cspace"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("sh runs");
    let started = std::time::Instant::now();
    let mut timed_out = false;
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if started.elapsed() > limit {
            child.kill().expect("kill");
            timed_out = true;
            break child.wait().expect("reaped");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    let mut stderr = String::new();
    if let Some(mut e) = child.stderr.take() {
        let _ = e.read_to_string(&mut stderr);
    }
    (status.code(), stderr, timed_out)
}

/// A flag value far beyond any sensible bound must be refused up front (exit 2, the flag and
/// its limit named), not crash, abort or run for ever.
#[cfg(target_os = "linux")]
fn refused_up_front(args: &[&str], words: &[&str]) {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("out");
    let mut full: Vec<&str> = args.to_vec();
    let o = out.to_string_lossy().into_owned();
    full.extend_from_slice(&["--out", &o]);
    let (code, stderr, timed_out) = run_capped(&full, std::time::Duration::from_secs(60), 4096);
    assert!(
        !timed_out,
        "`cspace {}` still ran after 60 s",
        full.join(" ")
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(code, Some(2), "exit {code:?}: {stderr}");
    for w in words {
        assert!(stderr.contains(w), "stderr lacks `{w}`: {stderr}");
    }
    assert!(files_in(&out).is_empty());
}

#[test]
#[cfg(target_os = "linux")]
fn bug_huge_k_is_refused() {
    refused_up_front(
        &[
            "plan",
            SEED,
            "--k",
            "18446744073709551615",
            "--samples",
            "50",
            "--frames",
            "2",
        ],
        &["k", "at most"],
    );
}

#[test]
#[cfg(target_os = "linux")]
fn bug_huge_smoothing_is_refused() {
    refused_up_front(
        &[
            "plan",
            SEED,
            "--samples",
            "50",
            "--smoothing",
            "18446744073709551615",
            "--frames",
            "2",
        ],
        &["--smoothing", "at most"],
    );
}

#[test]
#[cfg(target_os = "linux")]
fn bug_huge_grid_planner_is_refused() {
    refused_up_front(
        &[
            "plan",
            SEED,
            "--planner",
            "grid",
            "--grid-resolution",
            "65536",
            "--frames",
            "2",
        ],
        &["--grid-resolution", "memory"],
    );
}

#[test]
#[cfg(target_os = "linux")]
fn bug_endless_scene_file_is_refused_unread() {
    // /dev/zero reports a length of 0 and never ends: a device is not a scene file, and is
    // refused before a byte is read.
    let (code, stderr, timed_out) = run_capped(
        &["check", "/dev/zero"],
        std::time::Duration::from_secs(60),
        1024,
    );
    assert!(!timed_out, "still reading after 60 s");
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("/dev/zero") && stderr.contains("(file)"),
        "{stderr}"
    );
    assert!(
        stderr.contains("device, not a regular file"),
        "the refusal should say why: {stderr}"
    );
}

/// A FIFO (or a link to one) where an input file goes (the scene, `--roadmap`, an occupancy
/// map's YAML or its image) is refused at once with exit 2 naming it, never opened for reading
/// (which would wait for a writer forever).
#[test]
#[cfg(target_os = "linux")]
fn bug_a_fifo_as_an_input_is_refused_without_blocking() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = dir.path();
    let mkfifo = |p: &Path| {
        let ok = Command::new("mkfifo").arg(p).status().expect("mkfifo runs");
        assert!(ok.success());
    };
    let fifo = d.join("fifo");
    mkfifo(&fifo);
    std::os::unix::fs::symlink(&fifo, d.join("link-to-fifo.toml")).expect("link");
    // A scene whose map's image is a FIFO, and one whose map's YAML is one.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let scene = std::fs::read_to_string(root.join("occupancy.toml")).expect("scene");
    let yaml = std::fs::read_to_string(root.join("lab.yaml")).expect("yaml");
    std::fs::write(d.join("image.yaml"), yaml.replace("lab.pgm", "fifo")).expect("yaml");
    std::fs::write(
        d.join("image.toml"),
        scene.replace("lab.yaml", "image.yaml"),
    )
    .expect("toml");
    std::fs::write(d.join("yaml.toml"), scene.replace("lab.yaml", "fifo")).expect("toml");
    let out = d.join("out");
    let p = |name: &str| d.join(name).to_string_lossy().into_owned();
    let o = out.to_string_lossy().into_owned();
    let cases: Vec<Vec<String>> = vec![
        s(&["check", &p("fifo")]),
        s(&["check", &p("link-to-fifo.toml")]),
        s(&["map", &p("fifo"), "--out", &o]),
        s(&["check", &p("image.toml")]),
        s(&["check", &p("yaml.toml")]),
        s(&["plan", SEED, "--roadmap", &p("fifo"), "--out", &o]),
    ];
    for args in cases {
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = common::cspace_within(&refs, std::time::Duration::from_secs(60));
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains("FIFO, not a regular file") && stderr.contains("fifo"),
            "{args:?}: {stderr}"
        );
    }
    assert!(files_in(&out).is_empty());
}
