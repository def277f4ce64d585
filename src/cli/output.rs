//! Writing outputs: all of a command's files or none, never over an input, never over anything
//! but a regular file.
//!
//! A command stages its outputs in memory ([`OutDir::write`], [`OutDir::stage_file`]) and
//! writes them together at the end ([`OutDir::flush`]):
//!
//! 1. every target is checked again ([`cspace_plot::output_target`]: folders, FIFOs, sockets,
//!    devices and dangling links are refused; a symbolic link is written through);
//! 2. the folders are locked (an advisory `flock` on each folder), so that two runs into one
//!    folder write their sets one after the other, never interleaved;
//! 3. every file goes to a temporary file ([`cspace_plot::TEMP_PREFIX`]) next to its target;
//! 4. only when all are written, each is renamed over its target, the old target kept as a
//!    hard link until the end; if a rename fails, the renamed ones are put back, so a failure
//!    leaves the old set whole.
//!
//! Ctrl-C, SIGTERM and SIGHUP stop the writer first (it creates no temporary file and starts
//! no rename after the signal: the renames, quick, finish as a whole), then remove this run's
//! temporary files, and exit with 130. Only SIGKILL can leave temporary files, and each target
//! is still either old or whole.
//!
//! For tests, built with the `test-hooks` feature only, `CSPACE_TEST_SIGNAL_AT=POINT:SIGNAL` makes the process send itself `SIGNAL`
//! (`INT`, `TERM`, `HUP` or `KILL`) at `POINT`: `start` (before any work), `flush` (before the
//! first file), `computing` (between the C-space map and the task-space map of the commands
//! that draw both), `created-N` (after the N-th temporary file is written) or `renamed-N`
//! (after the N-th rename), and wait until the handler has taken over, so that a test
//! interrupts at a chosen point rather than a chosen time. `PAUSE` instead of a signal says
//! `cspace: test pause at POINT` on stderr and sleeps for a second there. `WAIT` says
//! `cspace: test wait at POINT` on stderr and waits there (up to a minute) for a signal from
//! outside, so that a test can send a real signal at a known point.

use super::error::{CliError, CliResult, bad_input};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

/// Set by the signal handler before it cleans up; the writer checks it before every step.
static STOP: AtomicBool = AtomicBool::new(false);

/// The temporary files (staged outputs and kept old versions) of this run that exist now.
/// The writer holds the lock while it creates them and while it renames, the handler while it
/// removes them, so the two never interleave.
static TEMPS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn temps() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    TEMPS.lock().unwrap_or_else(|p| p.into_inner())
}

/// Installs the handler of Ctrl-C, SIGTERM and SIGHUP: it stops the writer, removes the
/// temporary files of this run (a rename never happened, so the old outputs are intact, or
/// every rename did) and exits with 130.
pub fn install_interrupt_handler() {
    let _ = ctrlc::set_handler(|| {
        STOP.store(true, Ordering::SeqCst);
        // Waits for the writer to finish its current step; it takes no further step.
        let guard = temps();
        for t in guard.iter() {
            let _ = std::fs::remove_file(t);
        }
        eprintln!(
            "interrupted: stopped; every output is its old version or complete (temporary files removed)"
        );
        std::process::exit(130);
    });
}

/// Once the handler has taken over, the writer waits for it to end the process.
fn park() -> ! {
    loop {
        std::thread::park();
    }
}

fn park_if_stopped() {
    if STOP.load(Ordering::SeqCst) {
        park();
    }
}

/// The test hook of the module docs; without the `test-hooks` feature, nothing.
#[cfg(not(feature = "test-hooks"))]
pub fn signal_point(_point: &str) {}

/// The test hook of the module docs.
#[cfg(feature = "test-hooks")]
pub fn signal_point(point: &str) {
    let Ok(spec) = std::env::var("CSPACE_TEST_SIGNAL_AT") else {
        return;
    };
    let Some((at, sig)) = spec.split_once(':') else {
        return;
    };
    if at != point {
        return;
    }
    if sig == "PAUSE" {
        eprintln!("cspace: test pause at {point}");
        std::thread::sleep(std::time::Duration::from_secs(1));
        return;
    }
    if sig == "WAIT" {
        // The handler is installed before the first point (main), so the signal the test sends
        // on reading this line is handled.
        eprintln!("cspace: test wait at {point}");
        let t = std::time::Instant::now();
        while !STOP.load(Ordering::SeqCst) && t.elapsed() < std::time::Duration::from_secs(60) {
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        return;
    }
    #[cfg(unix)]
    {
        use nix::sys::signal::{Signal, raise};
        let sig = match sig {
            "INT" => Signal::SIGINT,
            "TERM" => Signal::SIGTERM,
            "HUP" => Signal::SIGHUP,
            "KILL" => Signal::SIGKILL,
            _ => return,
        };
        if raise(sig).is_err() {
            return;
        }
        let t = std::time::Instant::now();
        while !STOP.load(Ordering::SeqCst) && t.elapsed() < std::time::Duration::from_secs(20) {
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
    }
    #[cfg(not(unix))]
    let _ = sig;
}

/// The canonical form of `p`, also for a file that does not exist yet (its folder
/// canonicalised, its name kept).
fn canonical_or_same(p: &Path) -> PathBuf {
    if let Ok(c) = std::fs::canonicalize(p) {
        return c;
    }
    match (p.parent(), p.file_name()) {
        (Some(dir), Some(name)) => {
            let dir = if dir.as_os_str().is_empty() {
                Path::new(".")
            } else {
                dir
            };
            std::fs::canonicalize(dir)
                .map(|d| d.join(name))
                .unwrap_or_else(|_| p.to_path_buf())
        }
        _ => p.to_path_buf(),
    }
}

/// Whether `a` and `b` name the same file (existing or not).
pub fn same_path(a: &Path, b: &Path) -> bool {
    canonical_or_same(a) == canonical_or_same(b)
}

/// `flag path: reason` for a refused output path, as bad input.
fn target_error(flag: &str, e: cspace_plot::PlotError) -> CliError {
    match e {
        cspace_plot::PlotError::Target { path, reason } => {
            bad_input(format!("{flag} {}: {reason}", path.display()))
        }
        other => bad_input(format!("{flag}: {other}")),
    }
}

/// Checks that `path` may be written by the output named by `flag` (`--out`,
/// `--save-roadmap`) and returns the file it will replace (the target of a link).
pub fn check_target(flag: &str, path: &Path) -> CliResult<PathBuf> {
    cspace_plot::output_target(path).map_err(|e| target_error(flag, e))
}

/// An I/O error while writing `path` for `flag`: bad input when the user named a place that
/// cannot be written (permissions, a read-only file system), a failure otherwise. The OS error
/// is said once.
fn io_error(flag: &str, path: &Path, what: &str, e: std::io::Error) -> CliError {
    use std::io::ErrorKind::*;
    let msg = format!("{flag} {}: cannot {what}: {e}", path.display());
    match e.kind() {
        PermissionDenied | ReadOnlyFilesystem | NotADirectory | IsADirectory | NotFound => {
            bad_input(msg)
        }
        _ => CliError::Failed(anyhow::anyhow!("{msg}")),
    }
}

/// One staged output.
struct Staged {
    /// The flag that named it, for messages.
    flag: &'static str,
    /// The path as named.
    path: PathBuf,
    bytes: Vec<u8>,
}

/// An output folder, the input files that must not be overwritten, and the outputs rendered so
/// far. Outputs are staged in memory and written together by [`flush`](Self::flush) once every
/// one of them has been computed, so that a command that fails writes nothing.
pub struct OutDir {
    dir: PathBuf,
    inputs: Vec<PathBuf>,
    staged: std::cell::RefCell<Vec<Staged>>,
}

impl OutDir {
    /// The folder `dir` (created when the outputs are flushed) guarding the given input files;
    /// refuses at once, before any work, a folder that cannot be one (a file, or under a file),
    /// and any of the `outputs` this command will write that is an input or cannot be written
    /// (a folder, a FIFO, a device, a dangling link).
    pub fn new(dir: &Path, inputs: &[Option<&Path>], outputs: &[&str]) -> CliResult<Self> {
        for name in outputs {
            let path = dir.join(name);
            if inputs.iter().flatten().any(|i| same_path(i, &path)) {
                return Err(bad_input(format!(
                    "refusing to write {}: it is an input of this command (choose another --out)",
                    path.display()
                )));
            }
        }
        cspace_plot::output_folder(dir).map_err(|e| target_error("--out", e))?;
        for name in outputs {
            check_target("--out", &dir.join(name))?;
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            inputs: inputs.iter().flatten().map(|p| p.to_path_buf()).collect(),
            staged: std::cell::RefCell::new(Vec::new()),
        })
    }

    /// The path of output `name`, refusing one that is an input of this run.
    pub fn path(&self, name: &str) -> CliResult<PathBuf> {
        let path = self.dir.join(name);
        if self.inputs.iter().any(|i| same_path(i, &path)) {
            return Err(bad_input(format!(
                "refusing to write {}: it is an input of this command",
                path.display()
            )));
        }
        Ok(path)
    }

    /// Stages output `name` (written by [`flush`](Self::flush)) and returns its path.
    pub fn write(&self, name: &str, bytes: &[u8]) -> CliResult<PathBuf> {
        let path = self.path(name)?;
        self.stage(Staged {
            flag: "--out",
            path: path.clone(),
            bytes: bytes.to_vec(),
        })?;
        Ok(path)
    }

    /// Stages a file outside the folder named by `flag` (a saved roadmap), refusing an input of
    /// this run.
    pub fn stage_file(&self, flag: &'static str, path: PathBuf, bytes: Vec<u8>) -> CliResult<()> {
        if self.inputs.iter().any(|i| same_path(i, &path)) {
            return Err(bad_input(format!(
                "{flag} {}: refusing to write an input of this command",
                path.display()
            )));
        }
        self.stage(Staged { flag, path, bytes })
    }

    fn stage(&self, file: Staged) -> CliResult<()> {
        let mut staged = self.staged.borrow_mut();
        if staged.iter().any(|s| same_path(&s.path, &file.path)) {
            return Err(bad_input(format!(
                "{} would be written twice by this command: choose another file",
                file.path.display()
            )));
        }
        staged.push(file);
        Ok(())
    }

    /// Writes every staged file, all or none (see the module docs).
    pub fn flush(&self) -> CliResult<()> {
        let staged = std::mem::take(&mut *self.staged.borrow_mut());
        write_set(staged)
    }
}

/// A staged file on its way: its temporary file, written, next to the file it replaces.
struct Pending {
    flag: &'static str,
    target: PathBuf,
    temp: tempfile::TempPath,
}

fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// What makes two folder paths one folder: its device and inode where the platform has them,
/// else its canonical path.
#[derive(Clone, PartialEq, Eq, Hash)]
enum FolderId {
    #[cfg(unix)]
    Inode(u64, u64),
    #[cfg_attr(unix, allow(dead_code))]
    Path(PathBuf),
}

fn folder_id(dir: &Path) -> FolderId {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let Ok(m) = std::fs::metadata(dir) {
            return FolderId::Inode(m.dev(), m.ino());
        }
    }
    FolderId::Path(dir.to_path_buf())
}

/// Forgets the temporary files in `done` (removed or renamed).
fn forget(done: &[PathBuf]) {
    temps().retain(|t| !done.contains(t));
}

/// [`write_set_in`], and on a failure the folders it created removed again (those left empty:
/// a failed run leaves no empty `--out` folder behind).
fn write_set(staged: Vec<Staged>) -> CliResult<()> {
    let mut created = Vec::new();
    let result = write_set_in(staged, &mut created);
    if result.is_err() {
        // Deepest first; `remove_dir` removes only an empty folder.
        for dir in created.iter().rev() {
            let _ = std::fs::remove_dir(dir);
        }
    }
    result
}

/// The folders of `dir` and its ancestors that do not exist yet, outermost first.
fn missing_folders(dir: &Path) -> Vec<PathBuf> {
    let mut missing: Vec<PathBuf> = dir
        .ancestors()
        .filter(|d| !d.as_os_str().is_empty())
        .take_while(|d| std::fs::symlink_metadata(d).is_err())
        .map(Path::to_path_buf)
        .collect();
    missing.reverse();
    missing
}

/// Writes the set (see the module docs), recording in `created` each folder it creates.
fn write_set_in(staged: Vec<Staged>, created: &mut Vec<PathBuf>) -> CliResult<()> {
    signal_point("flush");
    // 1. Every target checked before anything is written.
    let mut targets = Vec::with_capacity(staged.len());
    for s in &staged {
        targets.push(check_target(s.flag, &s.path)?);
    }
    // 2. The folders, created and locked in a fixed order (no two runs wait for each other
    // in a cycle). One folder reached by two spellings (`d` and `/abs/d`, a link into `d`, a
    // bind mount) is one folder, locked once: a second `flock` on another descriptor of the
    // same folder would wait for the first forever.
    let mut folders: Vec<(FolderId, PathBuf, &'static str)> = Vec::with_capacity(targets.len());
    for (t, s) in targets.iter().zip(&staged) {
        let dir = folder_of(t);
        let missing = missing_folders(&dir);
        let made = std::fs::create_dir_all(&dir);
        created.extend(missing.into_iter().filter(|d| d.is_dir()));
        made.map_err(|e| io_error(s.flag, &dir, "create the folder", e))?;
        let dir = std::fs::canonicalize(&dir).unwrap_or(dir);
        folders.push((folder_id(&dir), dir, s.flag));
    }
    folders.sort_by(|a, b| a.1.cmp(&b.1));
    let mut seen = std::collections::HashSet::new();
    folders.retain(|f| seen.insert(f.0.clone()));
    let mut locks = Vec::new();
    for (_, dir, _) in &folders {
        if let Ok(f) = std::fs::File::open(dir)
            && f.lock().is_ok()
        {
            locks.push(f);
        }
    }
    // 3. Every file to its temporary file.
    let mut pending: Vec<Pending> = Vec::with_capacity(staged.len());
    for (n, (s, target)) in staged.into_iter().zip(targets).enumerate() {
        let dir = folder_of(&target);
        let file = {
            let mut t = temps();
            if STOP.load(Ordering::SeqCst) {
                drop(t);
                park();
            }
            let file = tempfile::Builder::new()
                .prefix(cspace_plot::TEMP_PREFIX)
                .tempfile_in(&dir)
                .map_err(|e| io_error(s.flag, &s.path, "create a file in its folder", e))?;
            t.push(file.path().to_path_buf());
            file
        };
        let result = write_temp(&file, &target, &s.bytes);
        let temp = file.into_temp_path();
        if let Err(e) = result {
            forget(&[temp.to_path_buf()]);
            return Err(io_error(s.flag, &s.path, "write", e));
        }
        pending.push(Pending {
            flag: s.flag,
            target,
            temp,
        });
        signal_point(&format!("created-{}", n + 1));
    }
    // 4. The renames, as a whole: no signal handler cleans up in between.
    let mut t = temps();
    if STOP.load(Ordering::SeqCst) {
        drop(t);
        park();
    }
    let result = rename_all(pending, &mut t);
    drop(t);
    drop(locks);
    park_if_stopped();
    result
}

fn write_temp(file: &tempfile::NamedTempFile, target: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let mut f = file.as_file();
    f.write_all(bytes)?;
    f.sync_all()?;
    // Temporary files are private (0600); an output is an ordinary file, or keeps the mode of
    // the file it replaces.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(target)
            .map(|m| m.permissions().mode() & 0o777)
            .unwrap_or(0o644);
        f.set_permissions(std::fs::Permissions::from_mode(mode))?;
    }
    #[cfg(not(unix))]
    let _ = target;
    Ok(())
}

/// A rename the test of the rollback makes fail (its index), never set otherwise.
#[cfg(test)]
static FAIL_RENAME: std::sync::atomic::AtomicUsize =
    std::sync::atomic::AtomicUsize::new(usize::MAX);

/// Renames every temporary file over its target; on a failure puts the old files back.
/// `temps` is the locked list of this run's temporary files.
fn rename_all(pending: Vec<Pending>, temps: &mut Vec<PathBuf>) -> CliResult<()> {
    // (target, the old version kept as a hard link, if there was one)
    let mut done: Vec<(PathBuf, Option<PathBuf>)> = Vec::new();
    let mut failure = None;
    let mut rest = pending.into_iter().enumerate();
    for (n, p) in rest.by_ref() {
        let keep = {
            let mut name = p.temp.as_os_str().to_owned();
            name.push(".old");
            PathBuf::from(name)
        };
        let kept = if p.target.exists() {
            match std::fs::hard_link(&p.target, &keep) {
                Ok(()) => {
                    temps.push(keep.clone());
                    Some(keep)
                }
                Err(_) => None,
            }
        } else {
            None
        };
        let temp_path = p.temp.to_path_buf();
        #[cfg(test)]
        let injected = FAIL_RENAME.load(Ordering::SeqCst) == n;
        #[cfg(not(test))]
        let injected = false;
        let renamed = if injected {
            Err(std::io::Error::other("injected failure"))
        } else {
            p.temp.persist(&p.target).map_err(|e| e.error)
        };
        match renamed {
            Ok(()) => {
                temps.retain(|t| *t != temp_path);
                done.push((p.target, kept));
                signal_point(&format!("renamed-{}", n + 1));
            }
            Err(e) => {
                if let Some(k) = kept {
                    let _ = std::fs::remove_file(&k);
                    temps.retain(|t| *t != k);
                }
                let _ = std::fs::remove_file(&temp_path);
                temps.retain(|t| *t != temp_path);
                failure = Some(io_error(p.flag, &p.target, "replace it", e));
                break;
            }
        }
    }
    // Temporary files not renamed are removed when their `TempPath` drops.
    for (_, p) in rest {
        let path = p.temp.to_path_buf();
        drop(p);
        temps.retain(|t| *t != path);
    }
    for (target, kept) in &done {
        match (&failure, kept) {
            (Some(_), Some(k)) => {
                let _ = std::fs::rename(k, target);
            }
            (Some(_), None) => {
                let _ = std::fs::remove_file(target);
            }
            (None, Some(k)) => {
                let _ = std::fs::remove_file(k);
            }
            (None, None) => {}
        }
        if let Some(k) = kept {
            temps.retain(|t| t != k);
        }
    }
    match failure {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn listing(dir: &Path) -> Vec<(String, Vec<u8>)> {
        let mut v: Vec<_> = std::fs::read_dir(dir)
            .expect("list")
            .map(|e| {
                let e = e.expect("entry");
                (
                    e.file_name().to_string_lossy().into_owned(),
                    std::fs::read(e.path()).expect("read"),
                )
            })
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_failed_rename_puts_the_old_set_back() {
        let tmp = tempfile::tempdir().expect("tmp");
        let dir = tmp.path();
        std::fs::write(dir.join("a.txt"), b"old a").expect("a");
        std::fs::write(dir.join("b.txt"), b"old b").expect("b");
        let before = listing(dir);
        let out = OutDir::new(dir, &[], &["a.txt", "b.txt", "c.txt"]).expect("out");
        for name in ["a.txt", "c.txt", "b.txt"] {
            out.write(name, format!("new {name}").as_bytes())
                .expect("stage");
        }
        // The third rename (b.txt) fails after a.txt and c.txt were replaced or created.
        FAIL_RENAME.store(2, Ordering::SeqCst);
        let result = out.flush();
        FAIL_RENAME.store(usize::MAX, Ordering::SeqCst);
        assert!(result.is_err());
        assert_eq!(listing(dir), before, "the old set, and nothing else");
        // Without the failure the whole new set lands.
        for name in ["a.txt", "c.txt", "b.txt"] {
            out.write(name, format!("new {name}").as_bytes())
                .expect("stage");
        }
        out.flush().expect("flush");
        let names: Vec<String> = listing(dir).into_iter().map(|(n, _)| n).collect();
        assert_eq!(names, ["a.txt", "b.txt", "c.txt"]);
        assert_eq!(std::fs::read(dir.join("b.txt")).expect("b"), b"new b.txt");
    }

    #[test]
    fn a_link_is_written_through_and_kept() {
        let tmp = tempfile::tempdir().expect("tmp");
        let real = tmp.path().join("real");
        std::fs::create_dir(&real).expect("mkdir");
        std::fs::write(real.join("target.json"), b"old").expect("old");
        let out_dir = tmp.path().join("out");
        std::fs::create_dir(&out_dir).expect("mkdir");
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(real.join("target.json"), out_dir.join("map.json"))
                .expect("link");
            let out = OutDir::new(&out_dir, &[], &["map.json"]).expect("out");
            out.write("map.json", b"new").expect("stage");
            out.flush().expect("flush");
            let meta = std::fs::symlink_metadata(out_dir.join("map.json")).expect("stat");
            assert!(meta.file_type().is_symlink(), "the link was replaced");
            assert_eq!(
                std::fs::read(real.join("target.json")).expect("read"),
                b"new"
            );
            // A dangling link is refused.
            std::os::unix::fs::symlink(tmp.path().join("nowhere"), out_dir.join("x.json"))
                .expect("link");
            assert!(OutDir::new(&out_dir, &[], &["x.json"]).is_err());
        }
    }
}
