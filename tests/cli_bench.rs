//! `plan --planner rrt-connect` and `bench collision|plan` run as a user would, on every scene
//! of `scenes/`: the files they write, read back and checked against each other.

use crate::common::{cspace, ok};
use std::path::{Path, PathBuf};

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).expect("file")).expect("JSON")
}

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

/// One planner block of an OMPL benchmark log.
#[derive(Debug)]
struct LogPlanner {
    name: String,
    common: Vec<(String, String)>,
    properties: Vec<(String, String)>,
    runs: Vec<Vec<Option<f64>>>,
}

/// An OMPL benchmark log, parsed.
#[derive(Debug)]
struct Log {
    experiment: String,
    runs_per_planner: Option<usize>,
    enums: Vec<(String, Vec<String>)>,
    planners: Vec<LogPlanner>,
}

/// A strict parser written from the grammar of OMPL's "The benchmark logfile format" (EBNF):
/// `preamble planners_data`, every line in order, counts checked against what follows.
fn parse_ompl_log(text: &str) -> Result<Log, String> {
    let all: Vec<&str> = text.split('\n').collect();
    let mut i = 0;
    let mut line = |what: &str| -> Result<String, String> {
        let l = all
            .get(i)
            .ok_or_else(|| format!("the log ends before {what}"))?;
        i += 1;
        Ok(l.to_string())
    };
    let int_before = |l: &str, suffix: &str| -> Result<usize, String> {
        l.strip_suffix(suffix)
            .ok_or_else(|| format!("`{l}`: expected `<int>{suffix}`"))?
            .parse::<usize>()
            .map_err(|e| format!("`{l}`: {e}"))
    };
    let float_before = |l: &str, suffix: &str| -> Result<f64, String> {
        l.strip_suffix(suffix)
            .ok_or_else(|| format!("`{l}`: expected `<float>{suffix}`"))?
            .parse::<f64>()
            .map_err(|e| format!("`{l}`: {e}"))
    };
    // [version] experiment
    let mut l = line("the experiment")?;
    if l.split(' ').nth(1) == Some("version") {
        l = line("the experiment")?;
    }
    let experiment = l
        .strip_prefix("Experiment ")
        .ok_or_else(|| format!("`{l}`: expected `Experiment <name>`"))?
        .to_string();
    if experiment.contains(char::is_whitespace) || experiment.is_empty() {
        return Err(format!("experiment name `{experiment}` must be one word"));
    }
    // [exp_property_count exp_properties]
    let mut l = line("the host")?;
    if l.ends_with(" experiment properties") {
        let n = int_before(&l, " experiment properties")?;
        for _ in 0..n {
            let p = line("an experiment property")?;
            if !p.contains('=') {
                return Err(format!("`{p}`: expected `name type=num`"));
            }
        }
        l = line("the host")?;
    }
    l.strip_prefix("Running on ")
        .ok_or_else(|| format!("`{l}`: expected `Running on <host>`"))?;
    let l = line("the date")?;
    l.strip_prefix("Starting at ")
        .ok_or_else(|| format!("`{l}`: expected `Starting at <date>`"))?;
    // setup [cpuinfo]: multi-line strings
    let mut blocks = 0;
    let mut l = line("the setup")?;
    while l == "<<<|" {
        loop {
            let s = line("the end of a multi-line string")?;
            if s == "|>>>" {
                break;
            }
        }
        blocks += 1;
        l = line("the random seed")?;
    }
    if !(1..=2).contains(&blocks) {
        return Err(format!(
            "{blocks} multi-line blocks: expected setup [cpuinfo]"
        ));
    }
    int_before(&l, " is the random seed")?;
    float_before(&line("the time limit")?, " seconds per run")?;
    float_before(&line("the memory limit")?, " MB per run")?;
    let mut l = line("the total time")?;
    let mut runs_per_planner = None;
    if l.ends_with(" runs per planner") {
        runs_per_planner = Some(int_before(&l, " runs per planner")?);
        l = line("the total time")?;
    }
    float_before(&l, " seconds spent to collect the data")?;
    let mut l = line("the planner count")?;
    let mut enums = Vec::new();
    if l.ends_with(" enum type") || l.ends_with(" enum types") {
        let n = l
            .split(' ')
            .next()
            .and_then(|x| x.parse::<usize>().ok())
            .ok_or_else(|| format!("`{l}`: expected `<num> enum type`"))?;
        for _ in 0..n {
            let e = line("an enum")?;
            let mut parts = e.split('|');
            let name = parts.next().unwrap_or_default().to_string();
            let values: Vec<String> = parts.map(str::to_string).collect();
            if name.is_empty() || values.is_empty() {
                return Err(format!("`{e}`: expected `name|value|value...`"));
            }
            enums.push((name, values));
        }
        l = line("the planner count")?;
    }
    let count = int_before(&l, " planners")?;
    let mut planners = Vec::new();
    for _ in 0..count {
        let name = line("a planner name")?;
        if name.is_empty() || name.contains(char::is_whitespace) {
            return Err(format!("planner name `{name}` must be one word"));
        }
        let n = int_before(&line("the common properties")?, " common properties")?;
        let mut common = Vec::new();
        for _ in 0..n {
            let p = line("a common property")?;
            let (k, v) = p
                .split_once(" = ")
                .ok_or_else(|| format!("`{p}`: expected `name = value`"))?;
            common.push((k.to_string(), v.to_string()));
        }
        let n = int_before(&line("the run properties")?, " properties for each run")?;
        let mut properties = Vec::new();
        for _ in 0..n {
            let p = line("a run property")?;
            let (k, ty) = p
                .rsplit_once(' ')
                .ok_or_else(|| format!("`{p}`: expected `name TYPE`"))?;
            // The grammar lists BOOLEAN, INTEGER, REAL; OMPL also writes ENUM for the enums
            // declared in the preamble (`status ENUM`).
            let ok = matches!(ty, "BOOLEAN" | "INTEGER" | "REAL")
                || (ty == "ENUM" && enums.iter().any(|(e, _)| e == k));
            if !ok {
                return Err(format!("`{p}`: unknown property type `{ty}`"));
            }
            properties.push((k.to_string(), ty.to_string()));
        }
        let n = int_before(&line("the run count")?, " runs")?;
        let mut runs = Vec::new();
        for _ in 0..n {
            let r = line("a run")?;
            let body = r
                .strip_suffix("; ")
                .ok_or_else(|| format!("`{r}`: every value ends with `; `"))?;
            let fields: Vec<&str> = body.split("; ").collect();
            if fields.len() != properties.len() {
                return Err(format!(
                    "`{r}`: {} values for {} properties",
                    fields.len(),
                    properties.len()
                ));
            }
            let mut values = Vec::new();
            for (f, (k, ty)) in fields.iter().zip(&properties) {
                let v = match *f {
                    "" | "nan" | "inf" => None,
                    x => Some(x.parse::<f64>().map_err(|e| format!("{k} = `{x}`: {e}"))?),
                };
                match (ty.as_str(), v) {
                    ("BOOLEAN", Some(b)) if b != 0.0 && b != 1.0 => {
                        return Err(format!("{k} = {b}: not a boolean"));
                    }
                    ("INTEGER" | "ENUM", Some(x)) if x.fract() != 0.0 || x < 0.0 => {
                        return Err(format!("{k} = {x}: not an integer"));
                    }
                    ("ENUM", Some(x)) => {
                        let size = enums.iter().find(|(e, _)| e == k).map_or(0, |e| e.1.len());
                        if x as usize >= size {
                            return Err(format!("{k} = {x}: beyond the {size} values"));
                        }
                    }
                    _ => {}
                }
                values.push(v);
            }
            runs.push(values);
        }
        let end = line("the end of the planner")?;
        if end != "." {
            return Err(format!(
                "`{end}`: expected `.` (progress properties are not written)"
            ));
        }
        planners.push(LogPlanner {
            name,
            common,
            properties,
            runs,
        });
    }
    if all[i..].iter().any(|l| !l.is_empty()) {
        return Err(format!("text after the last planner: `{}`", all[i]));
    }
    Ok(Log {
        experiment,
        runs_per_planner,
        enums,
        planners,
    })
}

#[test]
fn bench_collision_on_every_scene_writes_consistent_json_csv_and_figure() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().to_str().expect("utf-8");
    let files = scene_files();
    let mut args: Vec<&str> = vec!["bench", "collision"];
    let names: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
    args.extend(names.iter().map(String::as_str));
    args.extend([
        "--depths",
        "1-3,5",
        "--samples",
        "300",
        "--seed",
        "2",
        "--out",
        out,
    ]);
    let o = cspace(&args);
    ok(&o);
    let j = json(&dir.path().join("collision.json"));
    let scenes = j["scenes"].as_array().expect("scenes");
    assert_eq!(scenes.len(), files.len());
    let csv = std::fs::read_to_string(dir.path().join("collision.csv")).expect("csv");
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), files.len() * (2 + 4));
    for s in scenes {
        let name = s["scene"].as_str().expect("name");
        assert_eq!(s["samples"], 300);
        let tree = s["tree"].as_array().expect("tree");
        let depths: Vec<u64> = tree
            .iter()
            .map(|t| t["depth"].as_u64().expect("d"))
            .collect();
        assert_eq!(depths, [1, 2, 3, 5]);
        let mut last_rate = f64::INFINITY;
        for t in tree {
            assert_eq!(t["false_negatives"], 0, "{name}");
            assert_eq!(t["beyond_margin"], 0, "{name}");
            let rate = t["false_positive_rate"].as_f64().expect("rate");
            assert!((0.0..=1.0).contains(&rate));
            // A deeper tree's leaves lie inside its parent's: it never reports more.
            assert!(
                rate <= last_rate + 1e-12,
                "{name}: {rate} after {last_rate}"
            );
            last_rate = rate;
            if let Some(w) = t["worst_excess_m"].as_f64() {
                assert!(w <= 1e-12, "{name}: excess {w}");
            }
            assert!(t["ns_per_check"].as_f64().expect("ns") > 0.0);
            // The CSV row says the same.
            let d = t["depth"].to_string();
            let row = rows
                .iter()
                .find(|r| r[0] == name && r[1] == "tree" && r[2] == d)
                .expect("csv row");
            assert_eq!(row[3], "300");
            assert_eq!(row[4].parse::<f64>().ok(), t["ns_per_check"].as_f64());
            assert_eq!(row[5].parse::<u64>().ok(), t["collisions"].as_u64());
            assert_eq!(row[6].parse::<u64>().ok(), t["false_positives"].as_u64());
            assert_eq!(row[7].parse::<f64>().ok(), Some(rate));
            assert_eq!(row[8], "0");
        }
        for backend in ["exact", "parry"] {
            let row = rows
                .iter()
                .find(|r| r[0] == name && r[1] == backend)
                .expect("csv row");
            assert_eq!(
                row[4].parse::<f64>().ok(),
                s[backend]["ns_per_check"].as_f64()
            );
            assert_eq!(
                row[5].parse::<u64>().ok(),
                s[backend]["collisions"].as_u64()
            );
        }
        assert_eq!(s["exact"]["collisions"], s["parry"]["collisions"], "{name}");
    }
    let png = image::open(dir.path().join("collision.png")).expect("png");
    assert!(png.width() >= 600 && png.height() >= 400);
    // Bad depths.
    for bad in ["0-3", "3-1", "x", "1-99"] {
        let o = cspace(&["bench", "collision", "--depths", bad, "--out", out]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert!(String::from_utf8_lossy(&o.stderr).contains("--depths"));
    }
}

/// Every planner `bench plan` knows, in the order it runs them by default.
const EVERY_PLANNER: [&str; 4] = ["prm", "prm-star", "lazy-prm", "rrt-connect"];

#[test]
fn bench_plan_on_every_scene_writes_logs_ompl_can_read() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().to_str().expect("utf-8");
    let files = scene_files();
    let mut args: Vec<&str> = vec!["bench", "plan"];
    let names: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
    args.extend(names.iter().map(String::as_str));
    // No --planners: the default list, every planner (prm-star included).
    args.extend(["--runs", "3"]);
    args.extend(["--time-limit", "20", "--out", out]);
    let o = cspace(&args);
    ok(&o);
    let j = json(&dir.path().join("plan.json"));
    let scenes = j["scenes"].as_array().expect("scenes");
    assert_eq!(scenes.len(), files.len());
    let csv = std::fs::read_to_string(dir.path().join("plan.csv")).expect("csv");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), files.len() * EVERY_PLANNER.len() * 3);
    let col = |name: &str| header.iter().position(|h| *h == name).expect("column");
    for s in scenes {
        let name = s["scene"].as_str().expect("scene");
        let log_text =
            std::fs::read_to_string(dir.path().join(format!("{name}.log"))).expect("log");
        let log = parse_ompl_log(&log_text).unwrap_or_else(|e| panic!("{name}.log: {e}"));
        assert_eq!(log.experiment, name);
        assert_eq!(log.runs_per_planner, Some(3));
        assert_eq!(log.enums.len(), 1);
        assert_eq!(log.enums[0].0, "status");
        let planners = s["planners"].as_array().expect("planners");
        let names: Vec<&str> = log.planners.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, EVERY_PLANNER, "{name}.log");
        assert_eq!(planners.len(), EVERY_PLANNER.len());
        for (lp, jp) in log.planners.iter().zip(planners) {
            assert_eq!(lp.name, jp["planner"].as_str().expect("name"));
            assert_eq!(lp.runs.len(), 3);
            assert_eq!(
                lp.common.len(),
                jp["settings"].as_object().expect("settings").len()
            );
            let expected = if lp.name == "rrt-connect" { 13 } else { 12 };
            assert_eq!(lp.properties.len(), expected, "{}", lp.name);
            for required in [
                ("time", "REAL"),
                ("solved", "BOOLEAN"),
                ("status", "ENUM"),
                ("solution length", "REAL"),
                ("simplification time", "REAL"),
                ("simplified solution length", "REAL"),
                ("graph states", "INTEGER"),
                ("graph motions", "INTEGER"),
                ("collision checks", "INTEGER"),
            ] {
                assert!(
                    lp.properties
                        .iter()
                        .any(|(k, t)| k == required.0 && t == required.1),
                    "{}: {required:?}",
                    lp.name
                );
            }
            let prop = |k: &str| lp.properties.iter().position(|p| p.0 == k).expect("prop");
            let runs = jp["runs"].as_array().expect("runs");
            for (seed, (lr, jr)) in lp.runs.iter().zip(runs).enumerate() {
                // Every scene's query is solvable in 20 s.
                assert_eq!(jr["solved"], true, "{name} {} seed {}", lp.name, seed + 1);
                assert_eq!(lr[prop("solved")], Some(1.0));
                assert_eq!(lr[prop("status")], Some(6.0));
                assert_eq!(lr[prop("time")], jr["time_s"].as_f64());
                assert_eq!(lr[prop("solution length")], jr["solution_length"].as_f64());
                assert_eq!(
                    lr[prop("simplified solution length")],
                    jr["simplified_solution_length"].as_f64()
                );
                assert!(lr[prop("simplified solution length")] <= lr[prop("solution length")]);
                assert_eq!(
                    lr[prop("collision checks")],
                    jr["collision_checks"].as_f64()
                );
                // The CSV row of this run.
                let row = rows
                    .iter()
                    .find(|r| {
                        r[col("scene")] == name
                            && r[col("planner")] == lp.name
                            && r[col("seed")] == (seed + 1).to_string()
                    })
                    .expect("csv row");
                assert_eq!(
                    row[col("time_s")].parse::<f64>().ok(),
                    jr["time_s"].as_f64()
                );
                assert_eq!(row[col("status")], "Exact solution");
                assert_eq!(
                    row[col("graph_states")].parse::<f64>().ok(),
                    lr[prop("graph states")]
                );
            }
            if lp.name == "rrt-connect" {
                let f = lp.runs[0][prop("valid segment fraction")].expect("fraction");
                assert!(f > 0.0 && f <= 1.0);
            }
        }
    }
    for f in ["time.png", "length.png", "success.png"] {
        let png = image::open(dir.path().join(f)).expect("png");
        assert!(png.width() >= 600, "{f}");
    }
    // Bad input.
    for bad in [
        &["--planners", "prm,rrt"][..],
        &["--planners", "prm,prm"],
        &["--runs", "0"],
        &["--time-limit", "0"],
    ] {
        let mut a = vec!["bench", "plan"];
        a.extend_from_slice(bad);
        a.extend(["--out", out]);
        let o = cspace(&a);
        assert_eq!(o.status.code(), Some(2), "{bad:?}");
    }
}

#[test]
fn the_parser_refuses_what_the_grammar_does_not_allow() {
    let good = "Experiment e\nRunning on h\nStarting at 2026-01-01 00:00:00\n<<<|\nsetup\n|>>>\n\
                1 is the random seed\n1 seconds per run\n0 MB per run\n2 runs per planner\n\
                0.5 seconds spent to collect the data\n1 enum types\nstatus|a|b\n1 planners\np\n\
                1 common properties\nk = 1\n2 properties for each run\ntime REAL\nstatus ENUM\n\
                2 runs\n0.1; 1; \n0.2; ; \n.\n";
    let log = parse_ompl_log(good).expect("parses");
    assert_eq!(log.planners[0].runs.len(), 2);
    assert_eq!(log.planners[0].runs[1][1], None);
    for (from, to) in [
        ("0.1; 1; \n", "0.1; 1\n"),
        ("0.1; 1; \n", "0.1; 2; \n"),
        ("2 runs\n", "3 runs\n"),
        ("\n.\n", "\n"),
        ("status ENUM", "status TEXT"),
        ("1 planners", "2 planners"),
    ] {
        let bad = good.replacen(from, to, 1);
        assert!(parse_ompl_log(&bad).is_err(), "{from:?} -> {to:?}");
    }
}
