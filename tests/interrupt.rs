//! Nothing lost, nothing half-written: a `cspace map` run interrupted at chosen points (by
//! SIGKILL, SIGINT, SIGTERM or SIGHUP) leaves every output either as it was or whole, the
//! handled signals leave no temporary file and the set either wholly old or wholly new, two
//! runs into one folder leave one run's set, and no command writes over its own inputs.
//!
//! The points are chosen, not timed: the binary's test hook (`CSPACE_TEST_SIGNAL_AT`, see
//! `src/cli/output.rs`) makes the process signal itself there and wait for the handler, so each
//! case has one outcome on any machine. (The timed kills this suite used before raced the
//! writer on a fast machine.)

use crate::common::cspace;
use std::io::{BufRead, BufReader};
#[cfg(unix)]
use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

const TARGETS: &[&str] = &[
    "cspace.png",
    "taskspace.png",
    "taskspace-sweep.png",
    "cspace.pgm",
    "taskspace.pgm",
    "cspace.npy",
    "map.json",
];

/// An old 3×2 PGM and an old summary: what a previous run left.
const OLD_PGM: &[u8] = b"P5\n3 2\n255\n\x00\xff\x00\xff\x00\xff";
const OLD_JSON: &str = "{\"resolution\": 3, \"old\": true}";

/// The C-space resolution of the interrupted runs.
const N: usize = 96;

fn map_command(out: &Path, resolution: usize) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_cspace"));
    c.args([
        "map",
        "scenes/seed.toml",
        "--backend",
        "tree",
        "--resolution",
        &resolution.to_string(),
        "--task-resolution",
        "64",
        "--out",
    ])
    .arg(out)
    .current_dir(env!("CARGO_MANIFEST_DIR"))
    .env_remove("CSPACE_TEST_SIGNAL_AT");
    c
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

/// Which run each file of a folder comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Origin {
    Old,
    New,
}

/// The shape of a whole uint8 `.npy` (format 1.0) as its header writes it, e.g. `(96, 96)`;
/// `None` if the file is cut short or not such a file.
fn npy_shape(bytes: &[u8]) -> Option<String> {
    if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
        return None;
    }
    let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = std::str::from_utf8(bytes.get(10..10 + header_len)?).ok()?;
    let shape = &header[header.find("'shape': ")? + 9..];
    let shape = &shape[..shape.find(')')? + 1];
    let cells: usize = shape
        .trim_matches(|c| c == '(' || c == ')')
        .split(',')
        .filter(|d| !d.trim().is_empty())
        .map(|d| d.trim().parse::<usize>().ok())
        .product::<Option<usize>>()?;
    (bytes.len() == 10 + header_len + cells).then(|| shape.to_string())
}

/// Checks every file in `dir`: targets are old or whole (a new cspace.pgm and map.json of
/// resolution `n`); temporary files (allowed only when `temps_ok`) are never named like a
/// target. Returns the problems and the origin of each old-or-new target.
fn audit(dir: &Path, n: usize, temps_ok: bool) -> (Vec<String>, Vec<(String, Origin)>) {
    let mut wrong = Vec::new();
    let mut origins = Vec::new();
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
        let origin = match name.as_str() {
            "cspace.pgm" => match pgm_whole(&bytes) {
                Ok((3, 2)) => {
                    if bytes != OLD_PGM {
                        wrong.push("the old cspace.pgm was changed in place".into());
                    }
                    Origin::Old
                }
                Ok((w, h)) if w == n && h == n => Origin::New,
                Ok(other) => {
                    wrong.push(format!("cspace.pgm of size {other:?}"));
                    continue;
                }
                Err(e) => {
                    wrong.push(format!("partial cspace.pgm: {e}"));
                    continue;
                }
            },
            "taskspace.pgm" => match pgm_whole(&bytes) {
                Ok((64, 64)) => Origin::New,
                Ok(other) => {
                    wrong.push(format!("taskspace.pgm of size {other:?}"));
                    continue;
                }
                Err(e) => {
                    wrong.push(format!("partial taskspace.pgm: {e}"));
                    continue;
                }
            },
            "cspace.npy" => match npy_shape(&bytes) {
                Some(shape) if shape == format!("({n}, {n})") => Origin::New,
                Some(shape) => {
                    wrong.push(format!("cspace.npy of shape {shape}"));
                    continue;
                }
                None => {
                    wrong.push("partial cspace.npy".into());
                    continue;
                }
            },
            "map.json" => match serde_json::from_slice::<serde_json::Value>(&bytes) {
                Ok(v) if v.get("old").is_some() => {
                    if bytes != OLD_JSON.as_bytes() {
                        wrong.push("the old map.json was changed in place".into());
                    }
                    Origin::Old
                }
                Ok(v) if v["resolution"] == n => Origin::New,
                Ok(v) => {
                    wrong.push(format!("map.json of another run: {v}"));
                    continue;
                }
                Err(e) => {
                    wrong.push(format!("partial map.json: {e}"));
                    continue;
                }
            },
            other if other.ends_with(".png") => match image::load_from_memory(&bytes) {
                Ok(_) => Origin::New,
                Err(e) => {
                    wrong.push(format!("partial {other}: {e}"));
                    continue;
                }
            },
            other => {
                wrong.push(format!("unexpected file {other}"));
                continue;
            }
        };
        origins.push((name, origin));
    }
    (wrong, origins)
}

/// A folder holding what a previous run left.
fn folder_with_old_outputs() -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().expect("tmp");
    let dir = tmp.path().join("out");
    std::fs::create_dir(&dir).expect("mkdir");
    std::fs::write(dir.join("cspace.pgm"), OLD_PGM).expect("old pgm");
    std::fs::write(dir.join("map.json"), OLD_JSON).expect("old json");
    (tmp, dir)
}

/// Runs the map into a folder with old outputs, the process signalling itself `signal` at
/// `point`; returns the folder and the output.
fn interrupted_run(point: &str, signal: &str) -> (tempfile::TempDir, PathBuf, Output) {
    let (tmp, dir) = folder_with_old_outputs();
    let out = map_command(&dir, N)
        .env("CSPACE_TEST_SIGNAL_AT", format!("{point}:{signal}"))
        .output()
        .expect("the binary runs");
    (tmp, dir, out)
}

const OLD_SET: [&str; 2] = ["cspace.pgm", "map.json"];

#[test]
fn a_killed_map_run_leaves_old_or_whole_files() {
    for point in [
        "start",
        "flush",
        "created-1",
        "created-4",
        "renamed-2",
        "renamed-5",
    ] {
        let (_tmp, dir, out) = interrupted_run(point, "KILL");
        assert_eq!(out.status.code(), None, "killed at {point}: {out:?}");
        let (problems, origins) = audit(&dir, N, true);
        assert!(
            problems.is_empty(),
            "killed at {point}: {problems:?} in {:?}",
            names(&dir)
        );
        if point == "start" || point == "flush" {
            assert_eq!(names(&dir), OLD_SET, "killed at {point}");
        }
        if point.starts_with("created") {
            // Nothing renamed yet: every target is old.
            assert!(
                origins.iter().all(|(_, o)| *o == Origin::Old),
                "{origins:?}"
            );
            assert!(
                names(&dir).iter().any(|n| is_temp(n)),
                "a kill mid-write leaves its temporary file"
            );
        }
    }
}

/// Ctrl-C, SIGTERM and SIGHUP at every kind of point: exit 130, no temporary file, and the set
/// wholly old (before the renames) or wholly new (during them: they finish as a whole).
#[test]
fn each_handled_signal_leaves_the_old_set_or_the_new_one() {
    for signal in ["INT", "TERM", "HUP"] {
        for point in [
            "start",
            "flush",
            "created-1",
            "created-3",
            "created-6",
            "renamed-1",
            "renamed-4",
        ] {
            let (_tmp, dir, out) = interrupted_run(point, signal);
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert_eq!(
                out.status.code(),
                Some(130),
                "SIG{signal} at {point}: {stderr}"
            );
            assert!(stderr.contains("interrupted"), "{stderr}");
            assert!(
                out.stdout.is_empty(),
                "no success printed: {}",
                String::from_utf8_lossy(&out.stdout)
            );
            let (problems, origins) = audit(&dir, N, false);
            assert!(problems.is_empty(), "SIG{signal} at {point}: {problems:?}");
            if point.starts_with("renamed") {
                assert_eq!(origins.len(), TARGETS.len(), "{origins:?}");
                assert!(
                    origins.iter().all(|(_, o)| *o == Origin::New),
                    "SIG{signal} at {point}: {origins:?}"
                );
            } else {
                assert_eq!(names(&dir), OLD_SET, "SIG{signal} at {point}");
            }
        }
    }
}

/// The other terminating signals that can be caught (issue 28.13: each left its temporary
/// files): the same outcome as Ctrl-C, at a point before the renames and one during them.
#[test]
fn the_other_catchable_signals_leave_the_old_set_or_the_new_one() {
    for signal in ["QUIT", "USR1", "USR2", "ALRM", "XCPU", "VTALRM", "PROF"] {
        for point in ["created-2", "renamed-3"] {
            let (_tmp, dir, out) = interrupted_run(point, signal);
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert_eq!(
                out.status.code(),
                Some(130),
                "SIG{signal} at {point}: {stderr}"
            );
            assert!(stderr.contains("interrupted"), "{stderr}");
            let (problems, origins) = audit(&dir, N, false);
            assert!(problems.is_empty(), "SIG{signal} at {point}: {problems:?}");
            if point.starts_with("renamed") {
                assert!(
                    origins.iter().all(|(_, o)| *o == Origin::New),
                    "{origins:?}"
                );
            } else {
                assert_eq!(names(&dir), OLD_SET, "SIG{signal} at {point}");
            }
        }
    }
}

/// SIGXFSZ is not a stop: sent mid-write it changes nothing (the run writes its whole set);
/// a real file-size limit (`ulimit -f`) makes a write fail, and the run fails (exit 1, the
/// error said) with the old set whole and no temporary file.
#[test]
fn the_file_size_limit_fails_the_run_cleanly() {
    let (_tmp, dir, out) = interrupted_run("created-2", "XFSZ");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (problems, origins) = audit(&dir, N, false);
    assert!(problems.is_empty(), "{problems:?}");
    assert_eq!(origins.len(), TARGETS.len());
    let (_tmp, dir) = folder_with_old_outputs();
    let probe = map_command(&dir, N);
    // `ulimit -f` counts 512- or 1024-byte blocks by shell; 4 blocks are below the C-space
    // PGM's 9 kB either way.
    let out = Command::new("sh")
        .arg("-c")
        .arg("ulimit -f 4 && exec \"$0\" \"$@\"")
        .arg(probe.get_program())
        .args(probe.get_args())
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env_remove("CSPACE_TEST_SIGNAL_AT")
        .output()
        .expect("sh runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("File too large"), "{stderr}");
    let (problems, _) = audit(&dir, N, false);
    assert!(problems.is_empty(), "{problems:?}");
    assert_eq!(names(&dir), OLD_SET);
}

/// What a killed run leaves, the next run into the folder removes: with the folder locked,
/// temporary files whose process is gone. Those of a live process, and files merely named
/// like temporary files, stay.
#[test]
fn a_later_run_removes_what_dead_runs_left_and_nothing_else() {
    let (_tmp, dir, out) = interrupted_run("created-4", "KILL");
    assert_eq!(out.status.code(), None);
    let left: Vec<String> = names(&dir).into_iter().filter(|n| is_temp(n)).collect();
    assert!(!left.is_empty(), "a kill mid-write leaves temporary files");
    // A process that is gone (reaped), and one that is alive (this test).
    let mut gone = Command::new("true").spawn().expect("true runs");
    let gone_pid = gone.id();
    gone.wait().expect("reaped");
    let prefix = cspace::plot::TEMP_PREFIX;
    let dead = format!("{prefix}p{gone_pid}-00c0ffee0001");
    let dead_old = format!("{dead}.old");
    let live = format!("{prefix}p{}-00c0ffee0002", std::process::id());
    let foreign = format!("{prefix}Ab3xYz");
    for n in [&dead, &dead_old, &live, &foreign] {
        std::fs::write(dir.join(n), b"left").expect("write");
    }
    let again = map_command(&dir, N).output().expect("runs");
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    let temps: Vec<String> = names(&dir).into_iter().filter(|n| is_temp(n)).collect();
    let mut expected = vec![live.clone(), foreign.clone()];
    expected.sort();
    assert_eq!(temps, expected, "only the dead runs' files are removed");
}

/// Issue 28.11: a target changed into a FIFO, or into a link to a file elsewhere, while the
/// run waited for the folder's lock, is refused after the lock is taken, not replaced or
/// written through. The test holds the folder's lock itself, so the order is fixed: the run's
/// first checks, then the swap, then the lock released.
#[cfg(unix)]
#[test]
fn a_target_swapped_while_the_run_waits_for_the_lock_is_refused() {
    for swap in ["fifo", "link"] {
        let (tmp, dir) = folder_with_old_outputs();
        let victim = tmp.path().join("victim.json");
        std::fs::write(&victim, b"do not touch").expect("victim");
        let lock = std::fs::File::open(&dir).expect("open the folder");
        lock.lock().expect("lock it");
        let mut child = map_command(&dir, N)
            .env("CSPACE_TEST_SIGNAL_AT", "checked:PAUSE")
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("starts");
        let mut lines = BufReader::new(child.stderr.take().expect("stderr")).lines();
        loop {
            let line = lines
                .next()
                .expect("the run checks its targets")
                .expect("line");
            if line.contains("test pause at checked") {
                break;
            }
        }
        let target = dir.join("map.json");
        std::fs::remove_file(&target).expect("rm");
        if swap == "fifo" {
            let made = Command::new("mkfifo")
                .arg(&target)
                .status()
                .expect("mkfifo");
            assert!(made.success());
        } else {
            std::os::unix::fs::symlink(&victim, &target).expect("link");
        }
        drop(lock);
        let rest: Vec<String> = lines.map_while(Result::ok).collect();
        let status = child.wait().expect("reaped");
        assert_eq!(status.code(), Some(2), "{swap}: {rest:?}");
        let said = rest.join("\n");
        let kind = if swap == "fifo" {
            "a FIFO"
        } else {
            "a symbolic link"
        };
        assert!(said.contains("map.json") && said.contains(kind), "{said}");
        assert_eq!(std::fs::read(&victim).expect("victim"), b"do not touch");
        let meta = std::fs::symlink_metadata(&target).expect("still there");
        assert_eq!(meta.file_type().is_fifo(), swap == "fifo", "{swap} kept");
        assert_eq!(meta.file_type().is_symlink(), swap == "link", "{swap} kept");
        assert!(
            !names(&dir).iter().any(|n| is_temp(n)),
            "{swap}: {:?}",
            names(&dir)
        );
    }
}

/// A real SIGTERM from another process in the middle of the computation (between the C-space
/// map and the task-space map, where the hook waits for it): exit 130 and the old files, never
/// a mix. The hook's line says the handler is installed and the run is there, so the signal
/// cannot land before the handler or after the writes, however loaded the machine.
#[test]
fn sigterm_during_the_computation_leaves_the_old_files() {
    let (_tmp, dir) = folder_with_old_outputs();
    let mut child = map_command(&dir, N)
        .env("CSPACE_TEST_SIGNAL_AT", "computing:WAIT")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("starts");
    let mut lines = BufReader::new(child.stderr.take().expect("stderr")).lines();
    loop {
        let line = lines
            .next()
            .expect("the run reaches the computing point")
            .expect("line");
        if line.contains("test wait at computing") {
            break;
        }
    }
    let sent = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(sent.success());
    let rest: Vec<String> = lines.map_while(Result::ok).collect();
    let status = child.wait().expect("reaped");
    assert_eq!(status.code(), Some(130), "stderr after the wait: {rest:?}");
    assert!(
        rest.iter().any(|l| l.contains("interrupted")),
        "stderr after the wait: {rest:?}"
    );
    let mut stdout = String::new();
    std::io::Read::read_to_string(&mut child.stdout.take().expect("stdout"), &mut stdout)
        .expect("stdout");
    assert!(stdout.is_empty(), "no success printed: {stdout}");
    let (problems, _) = audit(&dir, N, false);
    assert!(problems.is_empty(), "{problems:?}");
    assert_eq!(names(&dir), OLD_SET);
}

/// Two runs into one folder: the second starts while the first is between its renames (paused
/// there by the hook) and waits for it; the folder ends with one run's set.
#[test]
fn two_runs_into_one_folder_leave_one_set() {
    let (_tmp, dir) = folder_with_old_outputs();
    let mut first = map_command(&dir, N)
        .env("CSPACE_TEST_SIGNAL_AT", "renamed-3:PAUSE")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("starts");
    let mut lines = BufReader::new(first.stderr.take().expect("stderr")).lines();
    loop {
        let line = lines
            .next()
            .expect("the first run reaches its pause")
            .expect("line");
        if line.contains("test pause at renamed-3") {
            break;
        }
    }
    let second = map_command(&dir, 2 * N).output().expect("second run");
    assert!(second.status.success(), "{second:?}");
    assert!(first.wait().expect("first").success());
    let (problems, origins) = audit(&dir, 2 * N, false);
    assert!(problems.is_empty(), "a mix of the two runs: {problems:?}");
    assert_eq!(origins.len(), TARGETS.len());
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

/// An occupancy map's files are inputs too: `map` into the folder holding a map whose image
/// is `cspace.pgm`, or whose YAML is `map.json`, is refused and leaves both files as they were.
#[test]
fn a_command_never_writes_over_its_occupancy_map() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let scene = std::fs::read_to_string(root.join("occupancy.toml")).expect("scene");
    let yaml = std::fs::read_to_string(root.join("lab.yaml")).expect("yaml");
    let pgm = std::fs::read(root.join("lab.pgm")).expect("pgm");
    // (the YAML's name, the image's name, the output the run would write over)
    for (yaml_name, image_name, hit) in [
        ("lab.yaml", "cspace.pgm", "cspace.pgm"),
        ("map.json", "lab.pgm", "map.json"),
    ] {
        let tmp = tempfile::tempdir().expect("tmp");
        let d = tmp.path();
        let yaml_text = yaml.replace("lab.pgm", image_name);
        std::fs::write(d.join(yaml_name), &yaml_text).expect("yaml");
        std::fs::write(d.join(image_name), &pgm).expect("pgm");
        let scene_path = d.join("scene.toml");
        std::fs::write(&scene_path, scene.replace("lab.yaml", yaml_name)).expect("scene");
        let output = cspace(&[
            "map",
            &scene_path.to_string_lossy(),
            "--resolution",
            "16",
            "--task-resolution",
            "16",
            "--out",
            &d.to_string_lossy(),
        ]);
        refused(&output, &[hit, "input"]);
        assert_eq!(
            std::fs::read_to_string(d.join(yaml_name)).expect("yaml"),
            yaml_text
        );
        assert_eq!(std::fs::read(d.join(image_name)).expect("image"), pgm);
        let mut expected = vec![
            image_name.to_string(),
            yaml_name.to_string(),
            "scene.toml".to_string(),
        ];
        expected.sort();
        assert_eq!(names(d), expected, "{hit}: nothing written");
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

/// A scene's scan and point files are inputs too: `map` into the folder holding a point file
/// named `cspace.npy` or a scan named `map.json` (folder spelled another way) is refused and
/// leaves the file as it was.
#[test]
fn a_command_never_writes_over_its_scan_or_point_files() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let scan = std::fs::read_to_string(root.join("scan-room.yaml")).expect("scan");
    // Two points in a (2, 2) float64 .npy, format 1.0.
    let mut npy = b"\x93NUMPY\x01\x00".to_vec();
    let mut header = "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2), }".to_string();
    while !(10 + header.len() + 1).is_multiple_of(64) {
        header.push(' ');
    }
    header.push('\n');
    npy.extend_from_slice(&(header.len() as u16).to_le_bytes());
    npy.extend_from_slice(header.as_bytes());
    for v in [0.9f64, 0.9, 0.95, 0.9] {
        npy.extend_from_slice(&v.to_le_bytes());
    }
    // (the obstacle entry, the file's name, its bytes)
    let cases: [(&str, &str, Vec<u8>); 2] = [
        (
            "scan = \"map.json\"\npose = [0.3, 0.22, 0.3]\npoint_radius = 0.01",
            "map.json",
            scan.into_bytes(),
        ),
        (
            "points = \"cspace.npy\"\npoint_radius = 0.01",
            "cspace.npy",
            npy,
        ),
    ];
    for (entry, name, bytes) in cases {
        let tmp = tempfile::tempdir().expect("tmp");
        let d = tmp.path();
        std::fs::write(d.join(name), &bytes).expect("input");
        let scene = format!(
            "name = \"points\"\n[arm]\nbase = [0.5, 0.5]\nlinks = [0.25, 0.25]\n\
             [workspace]\nmin = [0.0, 0.0]\nmax = [1.0, 1.0]\n[[obstacles]]\n{entry}\n"
        );
        let scene_path = d.join("scene.toml");
        std::fs::write(&scene_path, scene).expect("scene");
        // First: the scene loads (the refusal below is about the output, not the input).
        let elsewhere = d.join("elsewhere");
        let loads = cspace(&[
            "map",
            &scene_path.to_string_lossy(),
            "--resolution",
            "16",
            "--task-resolution",
            "16",
            "--out",
            &elsewhere.to_string_lossy(),
        ]);
        assert!(
            loads.status.success(),
            "{}",
            String::from_utf8_lossy(&loads.stderr)
        );
        // The folder spelled another way, so that only canonical paths can tell.
        std::fs::create_dir(d.join("sub")).expect("mkdir");
        let output = cspace(&[
            "map",
            &scene_path.to_string_lossy(),
            "--resolution",
            "16",
            "--task-resolution",
            "16",
            "--out",
            &d.join("sub").join("..").to_string_lossy(),
        ]);
        refused(&output, &[name, "input"]);
        assert_eq!(std::fs::read(d.join(name)).expect("input"), bytes, "{name}");
    }
}
