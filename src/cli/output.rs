//! Writing outputs: every file goes to a temporary file in the output folder and is renamed
//! into place, and no output may replace an input.

use super::error::{CliResult, OrBadInput, bad_input};
use std::path::{Path, PathBuf};

/// An output folder and the input files that must not be overwritten.
pub struct OutDir {
    dir: PathBuf,
    inputs: Vec<PathBuf>,
}

fn canonical_or_same(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf())
}

impl OutDir {
    /// The folder `dir` (created if missing) guarding the given input files.
    pub fn new(dir: &Path, inputs: &[Option<&Path>]) -> CliResult<Self> {
        if dir.exists() && !dir.is_dir() {
            return Err(bad_input(format!(
                "--out {}: exists and is not a folder",
                dir.display()
            )));
        }
        std::fs::create_dir_all(dir)
            .map_err(|e| anyhow::anyhow!("cannot create the output folder {}: {e}", dir.display()))
            .or_bad_input()?;
        Ok(Self {
            dir: dir.to_path_buf(),
            inputs: inputs
                .iter()
                .flatten()
                .map(|p| canonical_or_same(p))
                .collect(),
        })
    }

    /// The path of output `name`, refusing one that is an input of this run.
    pub fn path(&self, name: &str) -> CliResult<PathBuf> {
        let path = self.dir.join(name);
        let canon = canonical_or_same(&path);
        if self.inputs.contains(&canon) {
            return Err(bad_input(format!(
                "refusing to write {}: it is an input of this command",
                path.display()
            )));
        }
        Ok(path)
    }

    /// Writes output `name` atomically and returns its path.
    pub fn write(&self, name: &str, bytes: &[u8]) -> CliResult<PathBuf> {
        let path = self.path(name)?;
        cspace_plot::write_atomic(&path, bytes).map_err(anyhow::Error::from)?;
        Ok(path)
    }
}
