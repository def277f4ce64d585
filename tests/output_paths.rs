//! What an output path may be: a regular file (replaced whole), nothing yet, or a link to a
//! regular file (written through, the link kept). Folders, FIFOs, sockets, devices and dangling
//! links are refused with exit 2 naming the flag, before any work and before any file of the
//! set is replaced; success is printed only once everything is written.

#![cfg(unix)]

use crate::common;
use crate::common::cspace;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn s(p: &Path) -> String {
    p.to_string_lossy().into_owned()
}

/// Exit 2, the words in stderr, the OS error at most once, nothing on stdout.
fn refused(out: &Output, words: &[&str]) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for w in words {
        assert!(stderr.contains(w), "stderr lacks `{w}`: {stderr}");
    }
    for os in ["os error", "Not a directory", "Is a directory"] {
        assert!(stderr.matches(os).count() <= 1, "`{os}` twice: {stderr}");
    }
    assert!(
        out.stdout.is_empty(),
        "success printed: {}",
        String::from_utf8_lossy(&out.stdout)
    );
}

fn map(out: &Path) -> Output {
    cspace(&[
        "map",
        "--resolution",
        "16",
        "--task-resolution",
        "16",
        "--out",
        &s(out),
    ])
}

fn plan(out: &Path, save: Option<&Path>) -> Output {
    let mut args = vec![
        "plan".to_string(),
        "--samples".into(),
        "30".into(),
        "--frames".into(),
        "2".into(),
        "--grid-resolution".into(),
        "16".into(),
        "--out".into(),
        s(out),
    ];
    if let Some(p) = save {
        args.push("--save-roadmap".into());
        args.push(s(p));
    }
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    cspace(&refs)
}

fn mkfifo(path: &Path) {
    let ok = Command::new("mkfifo").arg(path).status().expect("mkfifo");
    assert!(ok.success());
}

fn is_fifo(path: &Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_fifo())
}

/// Every file of `dir` with its bytes.
fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .expect("list")
        .map(|e| {
            let p = e.expect("entry").path();
            let bytes = std::fs::read(&p).unwrap_or_default();
            (p, bytes)
        })
        .collect();
    v.sort();
    v
}

#[test]
fn special_files_are_never_replaced() {
    let tmp = tempfile::tempdir().expect("tmp");
    // A FIFO as the saved roadmap: refused, still a FIFO, no output written.
    let fifo = tmp.path().join("roadmap.fifo");
    mkfifo(&fifo);
    let out = tmp.path().join("out");
    refused(&plan(&out, Some(&fifo)), &["--save-roadmap", "FIFO"]);
    assert!(is_fifo(&fifo));
    assert!(!out.exists(), "an output folder was made");
    // A FIFO and a socket named like outputs in the folder.
    std::fs::create_dir(&out).expect("mkdir");
    let pgm = out.join("cspace.pgm");
    mkfifo(&pgm);
    refused(&map(&out), &["--out", "cspace.pgm", "FIFO"]);
    assert!(is_fifo(&pgm));
    std::fs::remove_file(&pgm).expect("rm");
    let sock = out.join("map.json");
    let _listener = std::os::unix::net::UnixListener::bind(&sock).expect("socket");
    refused(&map(&out), &["map.json", "socket"]);
    assert!(std::fs::symlink_metadata(&sock).is_ok_and(|m| {
        use std::os::unix::fs::FileTypeExt;
        m.file_type().is_socket()
    }));
}

#[test]
fn links_are_written_through_or_refused_never_replaced() {
    let tmp = tempfile::tempdir().expect("tmp");
    let elsewhere = tmp.path().join("elsewhere");
    std::fs::create_dir(&elsewhere).expect("mkdir");
    let real = elsewhere.join("real.json");
    std::fs::write(&real, b"old").expect("write");
    let out = tmp.path().join("out");
    std::fs::create_dir(&out).expect("mkdir");
    std::os::unix::fs::symlink(&real, out.join("map.json")).expect("link");
    let o = map(&out);
    assert!(o.status.success(), "{o:?}");
    assert!(
        std::fs::symlink_metadata(out.join("map.json"))
            .expect("stat")
            .file_type()
            .is_symlink(),
        "the link itself was replaced"
    );
    let text = std::fs::read_to_string(&real).expect("read");
    assert!(text.contains("\"resolution\": 16"), "{text}");
    // A link to a FIFO and a dangling link are refused.
    let fifo = elsewhere.join("p");
    mkfifo(&fifo);
    std::fs::remove_file(out.join("map.json")).expect("rm");
    std::os::unix::fs::symlink(&fifo, out.join("map.json")).expect("link");
    refused(&map(&out), &["map.json", "FIFO"]);
    assert!(is_fifo(&fifo));
    std::fs::remove_file(out.join("map.json")).expect("rm");
    std::os::unix::fs::symlink(elsewhere.join("missing"), out.join("map.json")).expect("link");
    refused(&map(&out), &["map.json", "dangling"]);
    // A saved roadmap through a link.
    let saved = elsewhere.join("saved.roadmap");
    std::fs::write(&saved, b"old").expect("write");
    let link = tmp.path().join("link.roadmap");
    std::os::unix::fs::symlink(&saved, &link).expect("link");
    let o = plan(&tmp.path().join("plan"), Some(&link));
    assert!(o.status.success(), "{o:?}");
    assert!(
        std::fs::symlink_metadata(&link)
            .expect("stat")
            .file_type()
            .is_symlink()
    );
    assert!(
        std::fs::read_to_string(&saved)
            .expect("read")
            .contains("cspace-roadmap")
    );
}

/// `mkdir -p X/map.json; cspace map --out X`: refused before any of the other outputs is
/// replaced.
#[test]
fn a_folder_where_an_output_goes_leaves_the_old_set_whole() {
    let tmp = tempfile::tempdir().expect("tmp");
    let out = tmp.path().join("X");
    std::fs::create_dir_all(out.join("map.json")).expect("mkdir");
    for name in ["cspace.png", "cspace.pgm", "taskspace.pgm"] {
        std::fs::write(out.join(name), b"old").expect("old");
    }
    let before = snapshot(&out);
    refused(&map(&out), &["--out", "map.json", "folder"]);
    assert_eq!(snapshot(&out), before);
}

/// `--save-roadmap .` and `--out file/sub`: bad input (exit 2) naming the flag, the OS error
/// once, nothing written (not the roadmap either), no success printed.
#[test]
fn unwritable_outputs_are_bad_input_and_write_nothing() {
    let tmp = tempfile::tempdir().expect("tmp");
    let out = tmp.path().join("out");
    refused(
        &plan(&out, Some(Path::new("."))),
        &["--save-roadmap", "folder"],
    );
    assert!(!out.exists());
    let file = tmp.path().join("regular-file");
    std::fs::write(&file, b"x").expect("write");
    let save = tmp.path().join("saved.roadmap");
    refused(
        &plan(&file.join("sub"), Some(&save)),
        &["--out", "regular-file", "not a folder"],
    );
    assert!(
        !save.exists(),
        "the roadmap was written although --out fails"
    );
    refused(&map(&file.join("sub")), &["--out", "not a folder"]);
    refused(
        &plan(&out, Some(&file.join("sub.roadmap"))),
        &["--save-roadmap", "not a folder"],
    );
    assert!(!out.exists());
}

/// A device named as a target (issue 15: as root, `--save-roadmap /dev/null` once replaced
/// `/dev/null` with a regular file) is refused, exit 2, and stays a device: for the saved
/// roadmap and for an output of `--out`. The device is a copy of `/dev/null` made in a
/// temporary folder (root only: elsewhere the test says so and skips), so a regression
/// replaces nothing that matters.
#[test]
fn devices_are_never_replaced() {
    use std::os::unix::fs::FileTypeExt;
    let tmp = tempfile::tempdir().expect("tmp");
    let device = tmp.path().join("null");
    let made = Command::new("mknod")
        .arg(&device)
        .args(["c", "1", "3"])
        .stderr(std::process::Stdio::null())
        .status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("mknod needs root here: the device test is skipped");
        return;
    }
    let is_device =
        |p: &Path| std::fs::symlink_metadata(p).is_ok_and(|m| m.file_type().is_char_device());
    assert!(is_device(&device));
    let out = tmp.path().join("out");
    refused(&plan(&out, Some(&device)), &["--save-roadmap", "device"]);
    assert!(is_device(&device), "the device was replaced");
    assert!(!out.exists(), "an output folder was made");
    std::fs::create_dir(&out).expect("mkdir");
    let json = out.join("map.json");
    std::fs::rename(&device, &json).expect("move the device");
    refused(&map(&out), &["--out", "map.json", "device"]);
    assert!(is_device(&json), "the device was replaced");
    assert_eq!(
        std::fs::read_dir(&out).expect("list").count(),
        1,
        "something was written beside the device"
    );
}

/// One folder reached by two spellings is one folder: locked once, never waited for by its own
/// run (a second lock on it would wait forever). A run that hangs is killed and fails here.
#[test]
fn one_folder_by_two_spellings_is_locked_once() {
    use common::cspace_within;
    use std::time::Duration;
    let limit = Duration::from_secs(120);
    let tmp = tempfile::tempdir().expect("tmp");
    // A link in the output folder to a file beside it (the link's folder and its target's are
    // the same folder, spelt `d` and through the link).
    let d = tmp.path().join("d");
    std::fs::create_dir(&d).expect("mkdir");
    std::fs::write(d.join("real.json"), b"old").expect("real");
    std::os::unix::fs::symlink("real.json", d.join("map.json")).expect("link");
    let out = cspace_within(
        &[
            "map",
            "--resolution",
            "16",
            "--task-resolution",
            "16",
            "--out",
            &s(&d),
        ],
        limit,
    );
    common::ok(&out);
    let json = std::fs::read_to_string(d.join("real.json")).expect("written through");
    assert!(json.contains("free_fraction"), "{json}");
    // `--save-roadmap` into the output folder by a relative spelling of it.
    let o = tmp.path().join("o");
    let via_dot = tmp.path().join("o").join(".").join("r.json");
    for save in [via_dot, o.join("sub").join("..").join("r2.json")] {
        std::fs::create_dir_all(o.join("sub")).expect("mkdir");
        let args = [
            "plan",
            "--samples",
            "30",
            "--frames",
            "2",
            "--grid-resolution",
            "16",
            "--out",
            &s(&o),
            "--save-roadmap",
            &s(&save),
        ];
        let out = cspace_within(&args, limit);
        common::ok(&out);
        assert!(save.is_file(), "{}", save.display());
    }
    // The output folder by an absolute path and a relative one (from the package root, the
    // binary's working directory) in one command: the roadmap beside the outputs.
    let root = std::fs::canonicalize(env!("CARGO_MANIFEST_DIR")).expect("root");
    let local = tempfile::Builder::new()
        .prefix(".cspace-test-")
        .tempdir_in(&root)
        .expect("tmp in the package root");
    let rel = local.path().strip_prefix(&root).expect("under the root");
    let args = [
        "plan",
        "--samples",
        "30",
        "--frames",
        "2",
        "--grid-resolution",
        "16",
        "--out",
        &s(rel),
        "--save-roadmap",
        &s(&local.path().join("r.json")),
    ];
    let out = cspace_within(&args, limit);
    common::ok(&out);
    assert!(local.path().join("path.json").is_file());
    assert!(local.path().join("r.json").is_file());
}

/// A reader that stops early (`cspace check … | head -c1`) closes stdout under the writer:
/// the run ends quietly with exit 0, as `ripgrep` does, never with a panic (exit 101).
#[test]
fn a_closed_stdout_ends_the_run_quietly() {
    for args in [
        &["check", "scenes/seed.toml"][..],
        &["check", "scenes/seed.toml", "--json"][..],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_cspace"))
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env_remove("CSPACE_TEST_SIGNAL_AT")
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("the binary starts");
        // Closed before the binary has written anything: every write it makes fails (EPIPE).
        drop(child.stdout.take());
        let out = child.wait_with_output().expect("the run ends");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

/// A write that fails after the run created its `--out` folder (here the roadmap cannot be
/// written into /proc) leaves no folder behind: the new folders it made are removed again.
#[test]
#[cfg(target_os = "linux")]
fn a_failed_write_leaves_no_folder_it_created() {
    let tmp = tempfile::tempdir().expect("tmp");
    let out = tmp.path().join("new").join("run");
    let o = cspace(&[
        "plan",
        "--samples",
        "40",
        "--frames",
        "2",
        "--grid-resolution",
        "16",
        "--save-roadmap",
        "/proc/cspace-test.roadmap",
        "--out",
        &s(&out),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{stderr}");
    assert!(stderr.contains("--save-roadmap"), "{stderr}");
    assert!(
        !tmp.path().join("new").exists(),
        "the run left {}",
        out.display()
    );
}
