//! Reading an input file (a scene, an occupancy map's YAML or image, a roadmap) of bounded size,
//! never blocking: only regular files are read.

use std::path::Path;
use thiserror::Error;

/// Why an input file was not read. Displays as a phrase that follows the file's name or role
/// (`the map image … is a FIFO, not a regular file`).
#[derive(Debug, Error)]
pub enum InputFileError {
    /// The file could not be opened or read.
    #[error("cannot be read: {0}")]
    Io(#[from] std::io::Error),
    /// The path names a folder.
    #[error("is a folder, not a file")]
    Folder,
    /// The path names a FIFO, a socket or a device: such a file can block the reader forever
    /// (a FIFO without a writer) or never end (`/dev/zero`), so none is read.
    #[error(
        "is a {0}, not a regular file: give a regular file (a FIFO or a device may block or never end)"
    )]
    NotRegular(&'static str),
    /// The file is larger than the limit, from its metadata (it was not read).
    #[error("has {len} bytes, more than the {limit} bytes allowed")]
    TooLarge {
        /// Its length.
        len: u64,
        /// The limit.
        limit: u64,
    },
    /// The file delivered more than the limit although its metadata said less (it grew while
    /// read); the read stopped one byte past the limit.
    #[error("holds more than the {limit} bytes allowed")]
    Overlong {
        /// The limit.
        limit: u64,
    },
}

/// What kind of non-regular file `meta` describes, for messages.
fn kind(meta: &std::fs::Metadata) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        if t.is_fifo() {
            return "FIFO";
        }
        if t.is_socket() {
            return "socket";
        }
        if t.is_char_device() || t.is_block_device() {
            return "device";
        }
    }
    let _ = meta;
    "special file"
}

pub(crate) fn check(meta: &std::fs::Metadata, limit: u64) -> Result<(), InputFileError> {
    if meta.is_dir() {
        return Err(InputFileError::Folder);
    }
    if !meta.is_file() {
        return Err(InputFileError::NotRegular(kind(meta)));
    }
    if meta.len() > limit {
        return Err(InputFileError::TooLarge {
            len: meta.len(),
            limit,
        });
    }
    Ok(())
}

/// Reads the regular file at `path` (a symbolic link is followed) of at most `limit` bytes.
///
/// Its type and size are checked from the metadata before a byte is read, and again on the
/// opened file: the file is opened without blocking (a FIFO put in its place between the two
/// checks cannot make the open wait for a writer), and a file that grew past the limit meanwhile
/// is cut at one byte past it and refused.
///
/// # Example
/// ```
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("scene.toml");
/// std::fs::write(&path, "[arm]")?;
/// assert_eq!(cspace_scene::read_input_file(&path, 100)?, b"[arm]");
/// assert!(cspace_scene::read_input_file(&path, 2).is_err());
/// assert!(cspace_scene::read_input_file(dir.path(), 100).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn read_input_file(path: &Path, limit: u64) -> Result<Vec<u8>, InputFileError> {
    use std::io::Read;
    check(&std::fs::metadata(path)?, limit)?;
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file = options.open(path)?;
    check(&file.metadata()?, limit)?;
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(InputFileError::Overlong { limit });
    }
    Ok(bytes)
}
