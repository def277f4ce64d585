//! Writing outputs: all of a command's files or none, never over an input, never over anything
//! but a regular file.
//!
//! A command stages its outputs in memory ([`OutDir::write`], [`OutDir::stage_file`]) and
//! writes them together at the end ([`OutDir::flush`]):
//!
//! 1. every target is checked again ([`cspace_plot::output_target`]: folders, FIFOs, sockets,
//!    devices and dangling links are refused; a symbolic link is written through);
//! 2. the folders are opened and locked (an advisory `flock` on each folder's descriptor), so
//!    that two runs into one folder write their sets one after the other, never interleaved;
//! 3. with the lock held, the temporary files that dead runs left there are removed, and every
//!    target is checked once more, through the folder's descriptor, as it is now: a FIFO or a
//!    link put in its place while this run waited for the lock is refused;
//! 4. every file goes to a temporary file next to its target (`.cspace-tmp-p<PID>-…`,
//!    created with `openat` in the folder's descriptor, never through a link);
//! 5. only when all are written, each is renamed over its target (`renameat` in the same
//!    descriptor: a folder or a link swapped onto the path since cannot redirect it), the old
//!    target kept as a hard link until the end; if a rename fails, the renamed ones are put
//!    back, so a failure leaves the old set whole.
//!
//! Ctrl-C, SIGTERM, SIGHUP and the other terminating signals that can be caught (SIGQUIT,
//! SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU, and on Linux SIGIO, SIGPWR,
//! SIGSTKFLT) stop the writer first (it creates no temporary file and starts no rename after
//! the signal: the renames, quick, finish as a whole), then remove this run's temporary files,
//! and exit with 130. SIGXFSZ is blocked: a write past the file-size limit fails (EFBIG) and
//! the run fails with exit 1, its temporary files removed. A run killed otherwise (SIGKILL, a
//! fault, a power cut) can leave temporary files, each target still either old or whole; the
//! next run into that folder removes them: with the folder locked, those whose process is
//! gone.
//!
//! For tests, in a build with the `test-hooks` feature only, `CSPACE_TEST_SIGNAL_AT=POINT:SIGNAL`
//! makes the process send itself `SIGNAL`
//! (a signal's name without `SIG`: `INT`, `TERM`, `HUP`, `KILL`, `QUIT`, `XFSZ`, …) at
//! `POINT`: `start` (before any work), `flush` (before the first file), `checked` (the
//! targets checked, the folders not yet locked), `computing` (between the C-space map and the
//! task-space map of the commands
//! that draw both), `created-N` (after the N-th temporary file is written) or `renamed-N`
//! (after the N-th rename), and wait until the handler has taken over, so that a test
//! interrupts at a chosen point rather than a chosen time. `PAUSE` instead of a signal says
//! `cspace: test pause at POINT` on stderr and sleeps for a second there. `WAIT` says
//! `cspace: test wait at POINT` on stderr and waits there (up to a minute) for a signal from
//! outside, so that a test can send a real signal at a known point.

use super::error::{CliError, CliResult, bad_input};
use std::ffi::{OsStr, OsString};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

/// Set by the signal handler before it cleans up; the writer checks it before every step.
static STOP: AtomicBool = AtomicBool::new(false);

/// The temporary files (staged outputs and kept old versions) of this run that exist now, by
/// folder and name.
type TempList = Vec<(Arc<Folder>, OsString)>;

/// This run's [`TempList`]. The writer holds the lock while it creates the files and while it
/// renames, the handler while it removes them, so the two never interleave.
static TEMPS: Mutex<TempList> = Mutex::new(Vec::new());

fn temps() -> std::sync::MutexGuard<'static, TempList> {
    TEMPS.lock().unwrap_or_else(|p| p.into_inner())
}

/// The terminating signals, besides SIGINT, SIGTERM and SIGHUP (`ctrlc`'s), that the handler
/// takes: waited for by a thread of their own, blocked in every other thread. SIGXFSZ is
/// blocked but not waited for: a write past the file-size limit then fails (EFBIG) and the
/// run fails as for a full disk, its temporary files removed. The fault signals (SIGSEGV,
/// SIGBUS, SIGILL, SIGFPE, SIGABRT, SIGTRAP, SIGSYS) cannot be handled this way; the
/// real-time signals are not handled.
#[cfg(unix)]
fn handled_signals() -> Vec<nix::sys::signal::Signal> {
    use nix::sys::signal::Signal::*;
    #[allow(unused_mut)]
    let mut v = vec![
        SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU,
    ];
    #[cfg(any(target_os = "linux", target_os = "android"))]
    v.extend([SIGIO, SIGPWR, SIGSTKFLT]);
    v
}

/// Stops the writer, removes this run's temporary files and exits with 130. The removal
/// waits for the writer to finish its current step (it holds the list's lock while it
/// creates a file and while it renames); the writer takes no further step.
fn stop_and_exit(what: &str) -> ! {
    STOP.store(true, Ordering::SeqCst);
    let guard = temps();
    for (folder, name) in guard.iter() {
        let _ = folder.unlink(name);
    }
    eprintln!(
        "interrupted ({what}): stopped; every output is its old version or complete (temporary files removed)"
    );
    std::process::exit(130);
}

/// Installs the handlers of the terminating signals that can be caught (Ctrl-C, SIGTERM,
/// SIGHUP and those of [`handled_signals`]): each stops the writer, removes the temporary files
/// of this run (a rename never happened, so the old outputs are intact, or every rename did)
/// and exits with 130. Called first in `main`, before any other thread starts, so that every
/// thread inherits the blocked set.
pub fn install_interrupt_handler() {
    #[cfg(unix)]
    {
        use nix::sys::signal::{SigSet, Signal};
        let mut waited = SigSet::empty();
        for s in handled_signals() {
            waited.add(s);
        }
        let mut blocked = waited;
        blocked.add(Signal::SIGXFSZ);
        if blocked.thread_block().is_ok() {
            std::thread::spawn(move || {
                loop {
                    if let Ok(sig) = waited.wait() {
                        stop_and_exit(sig.as_str());
                    }
                }
            });
        }
    }
    let _ = ctrlc::set_handler(|| stop_and_exit("SIGINT, SIGTERM or SIGHUP"));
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
        use nix::sys::signal::{Signal, kill};
        let Ok(sig) = format!("SIG{sig}").parse::<Signal>() else {
            return;
        };
        // To the process, not this thread: the handled signals are blocked in every thread
        // but the one that waits for them.
        if kill(nix::unistd::Pid::this(), sig).is_err() || sig == Signal::SIGXFSZ {
            // SIGXFSZ is blocked and never taken: the run goes on.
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

/// An output folder opened once. Its descriptor is what is locked, and every check after the
/// lock, temporary file, kept old version and rename goes through it (`openat`, `linkat`,
/// `renameat`), so that a folder or a link swapped onto the path after the checks cannot
/// redirect a write: a link swapped in for a target is replaced (rename does not follow it),
/// never written through.
struct Folder {
    /// Its canonical path, for messages.
    path: PathBuf,
    #[cfg(unix)]
    fd: std::fs::File,
}

/// What a name in a folder is now (not following a link).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum EntryKind {
    Missing,
    File,
    Other(&'static str),
}

#[cfg(unix)]
impl Folder {
    fn open(path: &Path) -> std::io::Result<Self> {
        use rustix::fs::{Mode, OFlags};
        // The canonical path has no link in it; one swapped in since is refused (ELOOP).
        let fd = rustix::fs::open(
            path,
            OFlags::RDONLY | OFlags::DIRECTORY | OFlags::NOFOLLOW | OFlags::CLOEXEC,
            Mode::empty(),
        )?;
        Ok(Self {
            path: path.to_path_buf(),
            fd: std::fs::File::from(fd),
        })
    }

    fn id(&self) -> FolderId {
        use std::os::unix::fs::MetadataExt;
        match self.fd.metadata() {
            Ok(m) => FolderId::Inode(m.dev(), m.ino()),
            Err(_) => FolderId::Path(self.path.clone()),
        }
    }

    fn lock(&self) -> std::io::Result<()> {
        self.fd.lock()
    }

    fn kind(&self, name: &OsStr) -> std::io::Result<EntryKind> {
        use rustix::fs::{AtFlags, FileType};
        match rustix::fs::statat(&self.fd, name, AtFlags::SYMLINK_NOFOLLOW) {
            Ok(st) => Ok(match FileType::from_raw_mode(st.st_mode) {
                FileType::RegularFile => EntryKind::File,
                FileType::Directory => EntryKind::Other("a folder"),
                FileType::Symlink => EntryKind::Other("a symbolic link"),
                FileType::Fifo => EntryKind::Other("a FIFO"),
                FileType::Socket => EntryKind::Other("a socket"),
                FileType::CharacterDevice | FileType::BlockDevice => EntryKind::Other("a device"),
                FileType::Unknown => EntryKind::Other("not a regular file"),
            }),
            Err(rustix::io::Errno::NOENT) => Ok(EntryKind::Missing),
            Err(e) => Err(e.into()),
        }
    }

    /// The permission bits of `name`, if it is there.
    fn mode(&self, name: &OsStr) -> Option<u32> {
        rustix::fs::statat(&self.fd, name, rustix::fs::AtFlags::SYMLINK_NOFOLLOW)
            .ok()
            .map(|st| st.st_mode & 0o777)
    }

    /// A new private file `name` (it must not exist, nor be a link).
    fn create(&self, name: &OsStr) -> std::io::Result<std::fs::File> {
        use rustix::fs::{Mode, OFlags};
        let fd = rustix::fs::openat(
            &self.fd,
            name,
            OFlags::WRONLY | OFlags::CREATE | OFlags::EXCL | OFlags::NOFOLLOW | OFlags::CLOEXEC,
            Mode::from_raw_mode(0o600),
        )?;
        Ok(std::fs::File::from(fd))
    }

    fn link(&self, from: &OsStr, to: &OsStr) -> std::io::Result<()> {
        rustix::fs::linkat(&self.fd, from, &self.fd, to, rustix::fs::AtFlags::empty())
            .map_err(Into::into)
    }

    fn rename(&self, from: &OsStr, to: &OsStr) -> std::io::Result<()> {
        rustix::fs::renameat(&self.fd, from, &self.fd, to).map_err(Into::into)
    }

    fn unlink(&self, name: &OsStr) -> std::io::Result<()> {
        rustix::fs::unlinkat(&self.fd, name, rustix::fs::AtFlags::empty()).map_err(Into::into)
    }

    /// The names in the folder (unreadable entries skipped).
    fn names(&self) -> Vec<OsString> {
        use std::os::unix::ffi::OsStrExt;
        let Ok(dir) = rustix::fs::Dir::read_from(&self.fd) else {
            return Vec::new();
        };
        dir.filter_map(Result::ok)
            .map(|e| OsStr::from_bytes(e.file_name().to_bytes()).to_owned())
            .filter(|n| n != "." && n != "..")
            .collect()
    }
}

/// Elsewhere the same steps by path (no descriptor-relative calls, no lock).
#[cfg(not(unix))]
impl Folder {
    fn open(path: &Path) -> std::io::Result<Self> {
        if !std::fs::metadata(path)?.is_dir() {
            return Err(std::io::Error::other("not a folder"));
        }
        Ok(Self {
            path: path.to_path_buf(),
        })
    }

    fn id(&self) -> FolderId {
        FolderId::Path(self.path.clone())
    }

    fn lock(&self) -> std::io::Result<()> {
        Ok(())
    }

    fn kind(&self, name: &OsStr) -> std::io::Result<EntryKind> {
        match std::fs::symlink_metadata(self.path.join(name)) {
            Ok(m) if m.is_file() => Ok(EntryKind::File),
            Ok(m) if m.is_dir() => Ok(EntryKind::Other("a folder")),
            Ok(_) => Ok(EntryKind::Other("not a regular file")),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(EntryKind::Missing),
            Err(e) => Err(e),
        }
    }

    fn mode(&self, _name: &OsStr) -> Option<u32> {
        None
    }

    fn create(&self, name: &OsStr) -> std::io::Result<std::fs::File> {
        std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(self.path.join(name))
    }

    fn link(&self, from: &OsStr, to: &OsStr) -> std::io::Result<()> {
        std::fs::hard_link(self.path.join(from), self.path.join(to))
    }

    fn rename(&self, from: &OsStr, to: &OsStr) -> std::io::Result<()> {
        std::fs::rename(self.path.join(from), self.path.join(to))
    }

    fn unlink(&self, name: &OsStr) -> std::io::Result<()> {
        std::fs::remove_file(self.path.join(name))
    }

    fn names(&self) -> Vec<OsString> {
        std::fs::read_dir(&self.path)
            .map(|d| d.filter_map(Result::ok).map(|e| e.file_name()).collect())
            .unwrap_or_default()
    }
}

/// The name of a new temporary file of this run: [`cspace_plot::TEMP_PREFIX`], `p`, the
/// process id, `-`, and a unique suffix. The process id is what lets a later run tell a
/// leftover of a dead run (see [`remove_stale`]) from the file of a live one.
fn temp_name(attempt: u32) -> OsString {
    use std::sync::atomic::AtomicU64;
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.subsec_nanos())
        .unwrap_or(0);
    OsString::from(format!(
        "{}p{}-{:08x}{:04x}{:02x}",
        cspace_plot::TEMP_PREFIX,
        std::process::id(),
        nanos,
        n & 0xffff,
        attempt & 0xff
    ))
}

/// The process that wrote temporary file `name` (named by [`temp_name`], or its kept old
/// version `….old`); `None` for any other name.
fn temp_owner(name: &OsStr) -> Option<u32> {
    let rest = name.to_str()?.strip_prefix(cspace_plot::TEMP_PREFIX)?;
    let rest = rest.strip_prefix('p')?;
    let (pid, suffix) = rest.split_once('-')?;
    let well_formed = !pid.is_empty()
        && pid.bytes().all(|b| b.is_ascii_digit())
        && !suffix.is_empty()
        && suffix
            .trim_end_matches(".old")
            .bytes()
            .all(|b| b.is_ascii_hexdigit());
    if !well_formed {
        return None;
    }
    pid.parse().ok()
}

/// Whether process `pid` is known to be gone (a process of another user counts as alive).
fn process_gone(pid: u32) -> bool {
    #[cfg(unix)]
    {
        let Some(p) = i32::try_from(pid)
            .ok()
            .and_then(rustix::process::Pid::from_raw)
        else {
            return false;
        };
        matches!(
            rustix::process::test_kill_process(p),
            Err(rustix::io::Errno::SRCH)
        )
    }
    #[cfg(not(unix))]
    {
        let _ = pid;
        false
    }
}

/// Removes the temporary files that runs which died (SIGKILL, a power cut) left in `folder`.
/// Called with the folder locked: no live run is writing there then, since a run holds the
/// lock from its first temporary file to its last rename. On top of that, a file is removed
/// only when its name is this writer's ([`temp_name`]) and its process is gone, so a file
/// of a live process (one that does not lock, another user's) is never touched. Returns the
/// names removed.
fn remove_stale(folder: &Folder) -> Vec<OsString> {
    let me = std::process::id();
    let mut removed = Vec::new();
    for name in folder.names() {
        if let Some(pid) = temp_owner(&name)
            && pid != me
            && process_gone(pid)
            && folder.kind(&name).ok() == Some(EntryKind::File)
            && folder.unlink(&name).is_ok()
        {
            removed.push(name);
        }
    }
    removed
}

/// A staged file on its way: its temporary file, written, next to the file it replaces.
struct Pending {
    flag: &'static str,
    /// The file it replaces, for messages.
    target: PathBuf,
    folder: Arc<Folder>,
    /// The target's name in `folder`.
    name: OsString,
    temp: OsString,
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

/// Removes temporary file `temp` of `folder` and forgets it, under the lock of the list (so
/// that the signal handler never exits between the two and leaves it behind).
fn discard(folder: &Arc<Folder>, temp: &OsStr) {
    let mut t = temps();
    let _ = folder.unlink(temp);
    t.retain(|(f, n)| !(Arc::ptr_eq(f, folder) && n == temp));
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
    signal_point("checked");
    // 2. The folders, created, opened and locked in a fixed order (no two runs wait for each
    // other in a cycle). One folder reached by two spellings (`d` and `/abs/d`, a link into
    // `d`, a bind mount) is one folder, locked once: a second `flock` on another descriptor
    // of the same folder would wait for the first forever.
    let mut folders: Vec<Arc<Folder>> = Vec::new();
    let mut ids: Vec<FolderId> = Vec::new();
    // (index into `folders`, the target's name there) for each staged file.
    let mut places: Vec<(usize, OsString)> = Vec::with_capacity(targets.len());
    for (t, s) in targets.iter().zip(&staged) {
        let dir = folder_of(t);
        let missing = missing_folders(&dir);
        let made = std::fs::create_dir_all(&dir);
        created.extend(missing.into_iter().filter(|d| d.is_dir()));
        made.map_err(|e| io_error(s.flag, &dir, "create the folder", e))?;
        let dir = std::fs::canonicalize(&dir).unwrap_or(dir);
        let name = t
            .file_name()
            .ok_or_else(|| bad_input(format!("{} {}: not a file name", s.flag, t.display())))?
            .to_owned();
        let folder =
            Folder::open(&dir).map_err(|e| io_error(s.flag, &dir, "open the folder", e))?;
        let id = folder.id();
        let index = match ids.iter().position(|i| *i == id) {
            Some(i) => i,
            None => {
                ids.push(id);
                folders.push(Arc::new(folder));
                folders.len() - 1
            }
        };
        places.push((index, name));
    }
    let mut order: Vec<usize> = (0..folders.len()).collect();
    order.sort_by(|&a, &b| folders[a].path.cmp(&folders[b].path));
    for &i in &order {
        // Without a lock (a file system that has none) the set is still all or nothing.
        let _ = folders[i].lock();
    }
    // 3. With the folders locked: leftovers of dead runs removed, and every target checked
    // again, through the folder, as it is now (it may have changed while this run waited for
    // the lock: a FIFO or a link put in its place is refused, not replaced).
    for f in &folders {
        remove_stale(f);
    }
    for ((index, name), (s, target)) in places.iter().zip(staged.iter().zip(&targets)) {
        match folders[*index].kind(name) {
            Ok(EntryKind::Missing | EntryKind::File) => {}
            Ok(EntryKind::Other(kind)) => {
                return Err(bad_input(format!(
                    "{} {}: became {kind} while this run waited to write: only regular files are replaced",
                    s.flag,
                    target.display()
                )));
            }
            Err(e) => return Err(io_error(s.flag, target, "check it", e)),
        }
    }
    // 4. Every file to its temporary file.
    let mut pending: Vec<Pending> = Vec::with_capacity(staged.len());
    let mut result = Ok(());
    for (n, ((s, target), (index, name))) in staged.into_iter().zip(targets).zip(places).enumerate()
    {
        let folder = Arc::clone(&folders[index]);
        let created = {
            let mut t = temps();
            if STOP.load(Ordering::SeqCst) {
                drop(t);
                park();
            }
            let mut made = Err(std::io::Error::other("no name left"));
            for attempt in 0..64 {
                let temp = temp_name(attempt);
                match folder.create(&temp) {
                    Ok(file) => {
                        t.push((Arc::clone(&folder), temp.clone()));
                        made = Ok((file, temp));
                        break;
                    }
                    Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
                    Err(e) => {
                        made = Err(e);
                        break;
                    }
                }
            }
            made
        };
        let (file, temp) = match created {
            Ok(c) => c,
            Err(e) => {
                result = Err(io_error(s.flag, &s.path, "create a file in its folder", e));
                break;
            }
        };
        if let Err(e) = write_temp(&file, folder.mode(&name), &s.bytes) {
            discard(&folder, &temp);
            result = Err(io_error(s.flag, &s.path, "write", e));
            break;
        }
        pending.push(Pending {
            flag: s.flag,
            target,
            folder,
            name,
            temp,
        });
        signal_point(&format!("created-{}", n + 1));
    }
    if let Err(e) = result {
        for p in &pending {
            discard(&p.folder, &p.temp);
        }
        return Err(e);
    }
    // 5. The renames, as a whole: no signal handler cleans up in between.
    let mut t = temps();
    if STOP.load(Ordering::SeqCst) {
        drop(t);
        park();
    }
    let result = rename_all(pending, &mut t);
    drop(t);
    drop(folders);
    park_if_stopped();
    result
}

/// Writes `bytes` to the temporary file, durably, with the mode of the file it replaces (or
/// an ordinary file's; temporary files are created private, 0600).
fn write_temp(file: &std::fs::File, mode: Option<u32>, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let mut f = file;
    f.write_all(bytes)?;
    f.sync_all()?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        f.set_permissions(std::fs::Permissions::from_mode(mode.unwrap_or(0o644)))?;
    }
    #[cfg(not(unix))]
    let _ = mode;
    Ok(())
}

/// A rename the test of the rollback makes fail (its index), never set otherwise.
#[cfg(test)]
static FAIL_RENAME: std::sync::atomic::AtomicUsize =
    std::sync::atomic::AtomicUsize::new(usize::MAX);

/// Forgets `name` of `folder` in the locked list.
fn forget_in(temps: &mut TempList, folder: &Arc<Folder>, name: &OsStr) {
    temps.retain(|(f, n)| !(Arc::ptr_eq(f, folder) && n == name));
}

/// Renames every temporary file over its target; on a failure puts the old files back.
/// `temps` is the locked list of this run's temporary files.
fn rename_all(pending: Vec<Pending>, temps: &mut TempList) -> CliResult<()> {
    // (folder, target name, the old version kept as a hard link, if there was one)
    let mut done: Vec<(Arc<Folder>, OsString, Option<OsString>)> = Vec::new();
    let mut failure = None;
    let mut rest = pending.into_iter().enumerate();
    for (n, p) in rest.by_ref() {
        let keep = {
            let mut name = p.temp.clone();
            name.push(".old");
            name
        };
        let kept = if p.folder.kind(&p.name).ok() == Some(EntryKind::File) {
            match p.folder.link(&p.name, &keep) {
                Ok(()) => {
                    temps.push((Arc::clone(&p.folder), keep.clone()));
                    Some(keep)
                }
                Err(_) => None,
            }
        } else {
            None
        };
        #[cfg(test)]
        let injected = FAIL_RENAME.load(Ordering::SeqCst) == n;
        #[cfg(not(test))]
        let injected = false;
        let renamed = if injected {
            Err(std::io::Error::other("injected failure"))
        } else {
            p.folder.rename(&p.temp, &p.name)
        };
        match renamed {
            Ok(()) => {
                forget_in(temps, &p.folder, &p.temp);
                done.push((p.folder, p.name, kept));
                signal_point(&format!("renamed-{}", n + 1));
            }
            Err(e) => {
                if let Some(k) = kept {
                    let _ = p.folder.unlink(&k);
                    forget_in(temps, &p.folder, &k);
                }
                let _ = p.folder.unlink(&p.temp);
                forget_in(temps, &p.folder, &p.temp);
                failure = Some(io_error(p.flag, &p.target, "replace it", e));
                break;
            }
        }
    }
    // Temporary files not renamed are removed.
    for (_, p) in rest {
        let _ = p.folder.unlink(&p.temp);
        forget_in(temps, &p.folder, &p.temp);
    }
    for (folder, name, kept) in &done {
        match (&failure, kept) {
            (Some(_), Some(k)) => {
                let _ = folder.rename(k, name);
            }
            (Some(_), None) => {
                let _ = folder.unlink(name);
            }
            (None, Some(k)) => {
                let _ = folder.unlink(k);
            }
            (None, None) => {}
        }
        if let Some(k) = kept {
            forget_in(temps, folder, k);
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
    fn temporary_names_carry_their_process() {
        let name = temp_name(3);
        assert_eq!(temp_owner(&name), Some(std::process::id()));
        let mut old = name.clone();
        old.push(".old");
        assert_eq!(temp_owner(&old), Some(std::process::id()));
        let p = cspace_plot::TEMP_PREFIX;
        for other in [
            format!("{p}Ab3xYz"),
            format!("{p}p-00ff"),
            format!("{p}p12-"),
            format!("{p}p12-xyz"),
            format!("{p}p1x2-00ff"),
            "map.json".to_string(),
        ] {
            assert_eq!(temp_owner(OsStr::new(&other)), None, "{other}");
        }
        assert_eq!(temp_owner(OsStr::new(&format!("{p}p42-00ff"))), Some(42));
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
