//! Which paths may be written: the rule every output of the workspace follows.
//!
//! An output path may name a regular file (replaced whole by a rename), nothing yet (created,
//! with its missing folders), or a symbolic link to either (written through: the file the link
//! points to is replaced and the link stays). Folders, FIFOs, sockets and devices are refused,
//! as are dangling links and paths whose folder is a file: renaming a staged file over
//! `/dev/null` would replace the device with a regular file.

use crate::PlotError;
use std::path::{Path, PathBuf};

/// Whether a metadata error says the path does not exist (or goes through a file).
fn missing(e: &std::io::Error) -> bool {
    matches!(
        e.kind(),
        std::io::ErrorKind::NotFound | std::io::ErrorKind::NotADirectory
    )
}

/// Why a path cannot be an output, or `None` when it can.
fn special_kind(meta: &std::fs::Metadata) -> Option<&'static str> {
    let t = meta.file_type();
    if t.is_dir() {
        return Some("a folder");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return Some("a FIFO (named pipe)");
        }
        if t.is_socket() {
            return Some("a socket");
        }
        if t.is_char_device() || t.is_block_device() {
            return Some("a device");
        }
    }
    if !t.is_file() {
        return Some("not a regular file");
    }
    None
}

/// The file an output written to `path` actually replaces: `path` itself, or the file a
/// symbolic link there points to. Refuses ([`PlotError::Target`]) folders, FIFOs, sockets,
/// devices, dangling links, and paths under something that is not a folder.
///
/// # Example
/// ```
/// let dir = tempfile::tempdir()?;
/// let file = dir.path().join("figure.png");
/// assert_eq!(cspace_plot::output_target(&file)?, file);
/// assert!(cspace_plot::output_target(dir.path()).is_err());
/// # #[cfg(unix)]
/// assert!(cspace_plot::output_target(std::path::Path::new("/dev/null")).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn output_target(path: &Path) -> Result<PathBuf, PlotError> {
    let refuse = |reason: String| PlotError::Target {
        path: path.to_path_buf(),
        reason,
    };
    match std::fs::symlink_metadata(path) {
        Ok(meta) if meta.file_type().is_symlink() => {
            let resolved = std::fs::canonicalize(path).map_err(|_| {
                refuse(
                    "is a symbolic link to nothing (a dangling link): refusing to write through it"
                        .into(),
                )
            })?;
            let meta = std::fs::metadata(&resolved).map_err(|e| refuse(e.to_string()))?;
            if let Some(kind) = special_kind(&meta) {
                return Err(refuse(format!(
                    "is a symbolic link to {}, which is {kind}: only regular files are replaced",
                    resolved.display()
                )));
            }
            Ok(resolved)
        }
        Ok(meta) => match special_kind(&meta) {
            Some(kind) => Err(refuse(format!(
                "is {kind}: only regular files are replaced"
            ))),
            None => Ok(path.to_path_buf()),
        },
        Err(e) if missing(&e) => {
            // A new file: its nearest existing ancestor must be a folder.
            let mut up = path.parent();
            while let Some(dir) = up {
                let dir = if dir.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    dir
                };
                match std::fs::metadata(dir) {
                    Ok(m) if m.is_dir() => return Ok(path.to_path_buf()),
                    Ok(_) => {
                        return Err(refuse(format!("{} is not a folder", dir.display())));
                    }
                    Err(e) if missing(&e) => up = dir.parent(),
                    Err(e) => return Err(refuse(format!("{}: {e}", dir.display()))),
                }
            }
            Ok(path.to_path_buf())
        }
        Err(e) => Err(refuse(e.to_string())),
    }
}

/// Checks that `dir` can be an output folder: a folder, a link to one, or missing with a
/// folder as its nearest existing ancestor.
///
/// # Example
/// ```
/// let dir = tempfile::tempdir()?;
/// assert!(cspace_plot::output_folder(&dir.path().join("new/sub")).is_ok());
/// std::fs::write(dir.path().join("file"), b"x")?;
/// assert!(cspace_plot::output_folder(&dir.path().join("file/sub")).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn output_folder(dir: &Path) -> Result<(), PlotError> {
    let refuse = |reason: String| PlotError::Target {
        path: dir.to_path_buf(),
        reason,
    };
    let mut up = Some(dir);
    while let Some(d) = up {
        let d = if d.as_os_str().is_empty() {
            Path::new(".")
        } else {
            d
        };
        match std::fs::metadata(d) {
            Ok(m) if m.is_dir() => return Ok(()),
            Ok(_) if d == dir => return Err(refuse("exists and is not a folder".into())),
            Ok(_) => return Err(refuse(format!("{} is not a folder", d.display()))),
            Err(e) if missing(&e) => up = d.parent(),
            Err(e) => return Err(refuse(format!("{}: {e}", d.display()))),
        }
    }
    Ok(())
}
