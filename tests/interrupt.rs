//! Nothing lost, nothing half-written: a `cspace map` run killed at different moments leaves
//! every output either as it was or whole, and no command writes over its own inputs.
//!
//! The long run is the seed scene's 8192² C-space by the circle tree (several seconds, most of
//! it before the first file is written, then a 64 MiB `cspace.pgm`), into a folder that already
//! holds an old `cspace.pgm` and `map.json`.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const TARGETS: &[&str] = &[
    "cspace.png",
    "taskspace.png",
    "taskspace-sweep.png",
    "cspace.pgm",
    "taskspace.pgm",
    "map.json",
];

/// An old 3×2 PGM and an old summary: what a previous run left.
const OLD_PGM: &[u8] = b"P5\n3 2\n255\n\x00\xff\x00\xff\x00\xff";
const OLD_JSON: &str = "{\"resolution\": 3, \"old\": true}";

fn cspace(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cspace"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs")
}

fn start_long_map(out: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_cspace"))
        .args([
            "map",
            "scenes/seed.toml",
            "--backend",
            "tree",
            "--resolution",
            "8192",
            "--task-resolution",
            "128",
            "--out",
        ])
        .arg(out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the binary starts")
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("the folder")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// The temporary files of atomic writes ([`cspace::plot::TEMP_PREFIX`]).
fn is_temp(name: &str) -> bool {
    name.starts_with(cspace::plot::TEMP_PREFIX)
}

/// Whether the PGM is whole: a P5 header and exactly width × height bytes after it.
fn pgm_whole(bytes: &[u8]) -> Result<(usize, usize), String> {
    let mut fields = Vec::new();
    let mut i = 0;
    while fields.len() < 4 {
        while i < bytes.len() && bytes[i].is_ascii_whitespace() {
            i += 1;
        }
        let s = i;
        while i < bytes.len() && !bytes[i].is_ascii_whitespace() {
            i += 1;
        }
        if s == i {
            return Err(format!("header cut after {} fields", fields.len()));
        }
        fields.push(String::from_utf8_lossy(&bytes[s..i]).into_owned());
    }
    if fields[0] != "P5" || fields[3] != "255" {
        return Err(format!("not a P5/255 PGM: {fields:?}"));
    }
    let w: usize = fields[1].parse().map_err(|_| "width".to_string())?;
    let h: usize = fields[2].parse().map_err(|_| "height".to_string())?;
    let data = bytes.len().saturating_sub(i + 1);
    if data != w * h {
        return Err(format!("{w}×{h} header, {data} data bytes"));
    }
    Ok((w, h))
}

/// Checks every file in `dir`: targets are old or whole; temporary files (allowed only when
/// `temps_ok`) are never named like a target. Returns the problems.
fn audit(dir: &Path, temps_ok: bool) -> Vec<String> {
    let mut wrong = Vec::new();
    for name in names(dir) {
        let path = dir.join(&name);
        let bytes = std::fs::read(&path).expect("read");
        if is_temp(&name) {
            if !temps_ok {
                wrong.push(format!(
                    "stray temporary file {name} ({} bytes)",
                    bytes.len()
                ));
            }
            if TARGETS.iter().any(|t| name.ends_with(t)) {
                wrong.push(format!("temporary file {name} is named like a target"));
            }
            continue;
        }
        match name.as_str() {
            "cspace.pgm" => match pgm_whole(&bytes) {
                Ok((3, 2)) => {
                    if bytes != OLD_PGM {
                        wrong.push("the old cspace.pgm was changed in place".into());
                    }
                }
                Ok((8192, 8192)) => {}
                Ok(other) => wrong.push(format!("cspace.pgm of size {other:?}")),
                Err(e) => wrong.push(format!("partial cspace.pgm: {e}")),
            },
            "taskspace.pgm" => match pgm_whole(&bytes) {
                Ok((128, 128)) => {}
                Ok(other) => wrong.push(format!("taskspace.pgm of size {other:?}")),
                Err(e) => wrong.push(format!("partial taskspace.pgm: {e}")),
            },
            "map.json" => match serde_json::from_slice::<serde_json::Value>(&bytes) {
                Ok(v) if v.get("old").is_some() => {
                    if bytes != OLD_JSON.as_bytes() {
                        wrong.push("the old map.json was changed in place".into());
                    }
                }
                Ok(v) if v["resolution"] == 8192 => {}
                Ok(v) => wrong.push(format!("map.json of another run: {v}")),
                Err(e) => wrong.push(format!("partial map.json: {e}")),
            },
            n if n.ends_with(".png") => {
                if let Err(e) = image::load_from_memory(&bytes) {
                    wrong.push(format!("partial {n}: {e}"));
                }
            }
            other => wrong.push(format!("unexpected file {other}")),
        }
    }
    wrong
}

/// When to interrupt the run.
#[derive(Clone, Copy, Debug)]
enum Moment {
    /// A fixed time after the start (during the computation).
    After(Duration),
    /// As soon as any new entry (a temporary file) appears in the folder.
    FirstNewEntry,
    /// As soon as this output has been renamed into place (the next one is being written).
    Landed(&'static str),
}

/// Starts the long run into a folder with old outputs, interrupts it at `moment` with
/// `signal` (`None`: `Child::kill`, i.e. SIGKILL), and returns the folder.
fn interrupted_run(moment: Moment, signal: Option<&str>) -> (tempfile::TempDir, PathBuf, bool) {
    let tmp = tempfile::tempdir().expect("tmp");
    let dir = tmp.path().join("out");
    std::fs::create_dir(&dir).expect("mkdir");
    std::fs::write(dir.join("cspace.pgm"), OLD_PGM).expect("old pgm");
    std::fs::write(dir.join("map.json"), OLD_JSON).expect("old json");
    let before = names(&dir);
    let mut child = start_long_map(&dir);
    let started = Instant::now();
    let mut finished = false;
    loop {
        if let Some(_status) = child.try_wait().expect("wait") {
            finished = true;
            break;
        }
        let now = names(&dir);
        let due = match moment {
            Moment::After(d) => started.elapsed() >= d,
            Moment::FirstNewEntry => now != before,
            Moment::Landed(name) => std::fs::metadata(dir.join(name))
                .is_ok_and(|m| m.len() > 0 && !before.contains(&name.to_string())),
        };
        if due {
            break;
        }
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "the run never reached {moment:?}"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
    if !finished {
        match signal {
            None => child.kill().expect("kill"),
            Some(sig) => {
                let ok = Command::new("kill")
                    .args([sig, &child.id().to_string()])
                    .status()
                    .expect("kill(1)");
                assert!(ok.success());
            }
        }
    }
    let _ = child.wait().expect("reaped");
    (tmp, dir, finished)
}

#[test]
fn a_killed_map_run_leaves_old_or_whole_files() {
    let moments = [
        Moment::After(Duration::from_millis(400)),
        Moment::FirstNewEntry,
        Moment::Landed("taskspace-sweep.png"),
    ];
    let mut caught_mid_write = false;
    for moment in moments {
        let (_tmp, dir, finished) = interrupted_run(moment, None);
        let problems = audit(&dir, true);
        assert!(
            problems.is_empty(),
            "killed at {moment:?}: {problems:?} in {:?}",
            names(&dir)
        );
        if let Moment::After(_) = moment {
            // Killed while computing: only the old files, untouched.
            assert!(!finished);
            assert_eq!(
                names(&dir),
                vec!["cspace.pgm".to_string(), "map.json".to_string()]
            );
        }
        caught_mid_write |= names(&dir).iter().any(|n| is_temp(n));
    }
    // Whether a kill lands in the middle of a write depends on the machine's speed; the audit
    // above holds either way, so this is reported rather than required (a required race would
    // make the suite flaky).
    if !caught_mid_write {
        eprintln!("note: no kill landed in the middle of a write this time");
    }
}

#[test]
fn ctrl_c_during_the_writes_leaves_no_partial_output() {
    for moment in [Moment::FirstNewEntry, Moment::Landed("taskspace-sweep.png")] {
        let (_tmp, dir, _) = interrupted_run(moment, Some("-INT"));
        let problems = audit(&dir, false);
        assert!(problems.is_empty(), "Ctrl-C at {moment:?}: {problems:?}");
    }
}

#[test]
fn ctrl_c_during_the_computation_leaves_the_old_files() {
    let (_tmp, dir, finished) =
        interrupted_run(Moment::After(Duration::from_millis(400)), Some("-INT"));
    assert!(!finished);
    assert_eq!(
        names(&dir),
        vec!["cspace.pgm".to_string(), "map.json".to_string()]
    );
    assert!(audit(&dir, false).is_empty());
}

// ---- A command never writes over its own inputs. ----

fn seed_text() -> Vec<u8> {
    std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/seed.toml")).expect("seed")
}

/// A scene file named like an output of the command, in the output folder.
fn scene_named(dir: &Path, name: &str) -> (PathBuf, Vec<u8>) {
    let bytes = if name.ends_with(".json") {
        br#"{"arm": {"base": [0.5, 0.5], "links": [0.25, 0.25]}, "query": {"start": [1.0, 1.0], "goal": [2.0, 2.0]}}"#.to_vec()
    } else {
        seed_text()
    };
    let path = dir.join(name);
    std::fs::write(&path, &bytes).expect("write the scene");
    (path, bytes)
}

fn refused(out: &Output, words: &[&str]) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for w in words {
        assert!(stderr.contains(w), "stderr lacks `{w}`: {stderr}");
    }
}

/// (subcommand and its small-settings arguments, an output name to give the scene).
const OWN_OUTPUT_CASES: &[(&[&str], &str)] = &[
    (
        &["map", "--resolution", "16", "--task-resolution", "16"],
        "cspace.pgm",
    ),
    (
        &["map", "--resolution", "16", "--task-resolution", "16"],
        "map.json",
    ),
    (
        &["map", "--resolution", "16", "--task-resolution", "16"],
        "cspace.png",
    ),
    (
        &["show", "--resolution", "16", "--task-resolution", "16"],
        "explore.png",
    ),
    (
        &[
            "plan",
            "--samples",
            "30",
            "--frames",
            "2",
            "--grid-resolution",
            "16",
        ],
        "path.gif",
    ),
    (
        &["demo", "--samples", "30", "--resolution", "16"],
        "path.json",
    ),
];

#[test]
fn a_command_never_writes_over_its_own_scene() {
    for (args, name) in OWN_OUTPUT_CASES {
        let tmp = tempfile::tempdir().expect("tmp");
        let (scene, bytes) = scene_named(tmp.path(), name);
        // The folder spelled another way, so that only canonical paths can tell.
        let out = tmp.path().join(".").join("sub").join("..");
        std::fs::create_dir_all(tmp.path().join("sub")).expect("mkdir");
        let mut full: Vec<&str> = vec![args[0]];
        let scene_s = scene.to_string_lossy().into_owned();
        let out_s = out.to_string_lossy().into_owned();
        full.push(&scene_s);
        full.extend_from_slice(&args[1..]);
        full.extend_from_slice(&["--out", &out_s]);
        let output = cspace(&full);
        refused(&output, &[name, "input"]);
        assert_eq!(
            std::fs::read(&scene).expect("the scene"),
            bytes,
            "{name} was overwritten by `{}`",
            args[0]
        );
    }
}

#[test]
fn a_refused_own_input_writes_nothing() {
    for (args, name) in OWN_OUTPUT_CASES {
        let tmp = tempfile::tempdir().expect("tmp");
        let (scene, _) = scene_named(tmp.path(), name);
        let scene_s = scene.to_string_lossy().into_owned();
        let out_s = tmp.path().to_string_lossy().into_owned();
        let mut full: Vec<&str> = vec![args[0], &scene_s];
        full.extend_from_slice(&args[1..]);
        full.extend_from_slice(&["--out", &out_s]);
        refused(&cspace(&full), &[name]);
        assert_eq!(
            names(tmp.path()),
            vec![name.to_string()],
            "`{}` with a scene named {name}",
            args[0]
        );
    }
}

fn save_roadmap(dir: &Path) -> PathBuf {
    let r = dir.join("seed.roadmap");
    let out = dir.join("first");
    let o = cspace(&[
        "plan",
        "scenes/seed.toml",
        "--samples",
        "40",
        "--frames",
        "2",
        "--grid-resolution",
        "16",
        "--save-roadmap",
        &r.to_string_lossy(),
        "--out",
        &out.to_string_lossy(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    r
}

#[test]
fn plan_never_saves_a_roadmap_over_its_inputs() {
    let tmp = tempfile::tempdir().expect("tmp");
    let roadmap = save_roadmap(tmp.path());
    let bytes = std::fs::read(&roadmap).expect("roadmap");
    let out = tmp.path().join("out");
    let r = roadmap.to_string_lossy().into_owned();
    let o = out.to_string_lossy().into_owned();
    // --save-roadmap onto its own --roadmap, spelled the same and another way.
    let other_spelling = tmp.path().join("first").join("..").join("seed.roadmap");
    for save in [r.clone(), other_spelling.to_string_lossy().into_owned()] {
        let output = cspace(&[
            "plan",
            "scenes/seed.toml",
            "--roadmap",
            &r,
            "--save-roadmap",
            &save,
            "--frames",
            "2",
            "--grid-resolution",
            "16",
            "--out",
            &o,
        ]);
        refused(&output, &["--save-roadmap", "input"]);
        assert_eq!(std::fs::read(&roadmap).expect("roadmap"), bytes);
        assert!(names_or_none(&out).is_empty(), "{:?}", names_or_none(&out));
    }
    // --save-roadmap onto the scene file.
    let (scene, scene_bytes) = scene_named(tmp.path(), "scene.toml");
    let s = scene.to_string_lossy().into_owned();
    let output = cspace(&[
        "plan",
        &s,
        "--samples",
        "30",
        "--save-roadmap",
        &s,
        "--frames",
        "2",
        "--grid-resolution",
        "16",
        "--out",
        &o,
    ]);
    refused(&output, &["--save-roadmap", "input"]);
    assert_eq!(std::fs::read(&scene).expect("scene"), scene_bytes);
    // --roadmap into the --out folder under an output's name is an input too: refused.
    let inside = out.join("path.json");
    std::fs::create_dir_all(&out).expect("mkdir");
    std::fs::copy(&roadmap, &inside).expect("copy");
    let output = cspace(&[
        "plan",
        "scenes/seed.toml",
        "--roadmap",
        &inside.to_string_lossy(),
        "--frames",
        "2",
        "--grid-resolution",
        "16",
        "--out",
        &o,
    ]);
    refused(&output, &["path.json", "input"]);
    assert_eq!(std::fs::read(&inside).expect("roadmap"), bytes);
}

#[test]
fn a_saved_roadmap_is_never_replaced_by_an_output() {
    let tmp = tempfile::tempdir().expect("tmp");
    let out = tmp.path().join("out");
    let save = out.join("path.json");
    let output = cspace(&[
        "plan",
        "scenes/seed.toml",
        "--samples",
        "30",
        "--frames",
        "2",
        "--grid-resolution",
        "16",
        "--save-roadmap",
        &save.to_string_lossy(),
        "--out",
        &out.to_string_lossy(),
    ]);
    // Either refused up front, or the file holds the roadmap it claims to have saved.
    if output.status.code() == Some(2) {
        assert!(!save.exists());
        return;
    }
    let text = std::fs::read_to_string(&save).expect("the saved file");
    assert!(
        text.contains("cspace-roadmap"),
        "the saved roadmap was replaced by path.json"
    );
}

fn names_or_none(dir: &Path) -> Vec<String> {
    if dir.exists() { names(dir) } else { Vec::new() }
}
