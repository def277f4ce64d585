//! Writing outputs: every file goes to a temporary file in the output folder and is renamed
//! into place, and no output may replace an input.

use super::error::{CliResult, bad_input};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Every output folder of this run, for the Ctrl-C handler.
static OUT_DIRS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Installs the Ctrl-C handler: it removes the temporary files this run may have left in its
/// output folders (a rename never happened, so the old outputs are intact) and exits with 130.
pub fn install_interrupt_handler() {
    let _ = ctrlc::set_handler(|| {
        let dirs = OUT_DIRS.lock().map(|d| d.clone()).unwrap_or_default();
        for dir in dirs {
            remove_temp_files(&dir);
        }
        eprintln!(
            "interrupted: stopped; every output is its old version or complete (temporary files removed)"
        );
        std::process::exit(130);
    });
}

/// Removes the temporary files of atomic writes ([`cspace_plot::TEMP_PREFIX`]) from `dir`.
pub fn remove_temp_files(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        if e.file_name()
            .to_string_lossy()
            .starts_with(cspace_plot::TEMP_PREFIX)
        {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// An output folder, the input files that must not be overwritten, and the outputs rendered so
/// far. Outputs are staged in memory and written together by [`flush`](Self::flush) once every
/// one of them has been computed, so that a command that fails writes nothing.
pub struct OutDir {
    dir: PathBuf,
    inputs: Vec<PathBuf>,
    staged: std::cell::RefCell<Vec<(PathBuf, Vec<u8>)>>,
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

impl OutDir {
    /// The folder `dir` (created when the outputs are flushed) guarding the given input files;
    /// refuses at once,
    /// before any work, when one of the `outputs` this command will write is an input.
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
        if dir.exists() && !dir.is_dir() {
            return Err(bad_input(format!(
                "--out {}: exists and is not a folder",
                dir.display()
            )));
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
        self.stage_file(path.clone(), bytes.to_vec())?;
        Ok(path)
    }

    /// Stages a file outside the folder (a saved roadmap), refusing an input of this run.
    pub fn stage_file(&self, path: PathBuf, bytes: Vec<u8>) -> CliResult<()> {
        if self.inputs.iter().any(|i| same_path(i, &path)) {
            return Err(bad_input(format!(
                "refusing to write {}: it is an input of this command",
                path.display()
            )));
        }
        let mut staged = self.staged.borrow_mut();
        if staged.iter().any(|(p, _)| same_path(p, &path)) {
            return Err(bad_input(format!(
                "{} would be written twice by this command: choose another file",
                path.display()
            )));
        }
        staged.push((path, bytes));
        Ok(())
    }

    /// Writes every staged file atomically (temporary file, then rename), creating folders as
    /// needed. Ctrl-C meanwhile removes the temporary files.
    pub fn flush(&self) -> CliResult<()> {
        let staged = std::mem::take(&mut *self.staged.borrow_mut());
        if let Ok(mut dirs) = OUT_DIRS.lock() {
            for (path, _) in &staged {
                let dir = path
                    .parent()
                    .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
                if !dirs.contains(&dir) {
                    dirs.push(dir);
                }
            }
        }
        for (path, bytes) in staged {
            cspace_plot::write_atomic(&path, &bytes).map_err(anyhow::Error::from)?;
        }
        Ok(())
    }
}
