//! Where files live: paths made absolute as the user will see them, and in the browser, which
//! cannot read or write the disk, the page's own files.

use std::path::{Path, PathBuf};

/// `path` made absolute against the current directory (unchanged when it already is, or when
/// the current directory cannot be read). Not canonicalised: the file need not exist yet.
pub(crate) fn absolute(path: &Path) -> PathBuf {
    #[cfg(target_arch = "wasm32")]
    {
        // A page has no current directory: its files (see [`page`]) live under `/`.
        Path::new("/").join(path)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
    }
}

/// The files of the browser build. A page cannot read or write the disk: a scene picked in
/// the browser's file input is kept here under `/` and its name, opened from here, and a file
/// written here (a saved scene) is handed to the hook [`page::on_write`] sets (the page's
/// download).
#[cfg(target_arch = "wasm32")]
pub(crate) mod page {
    use std::cell::RefCell;
    use std::collections::BTreeMap;
    use std::path::{Path, PathBuf};

    type Hook = Box<dyn Fn(&Path, &[u8]) -> Result<(), String>>;

    thread_local! {
        static FILES: RefCell<BTreeMap<PathBuf, Vec<u8>>> = const { RefCell::new(BTreeMap::new()) };
        static ON_WRITE: RefCell<Option<Hook>> = const { RefCell::new(None) };
    }

    /// Keeps `bytes` as the file `path` (made absolute), without calling the hook.
    pub(crate) fn put(path: &Path, bytes: Vec<u8>) {
        FILES.with(|f| f.borrow_mut().insert(super::absolute(path), bytes));
    }

    /// The file `path`, if kept.
    pub(crate) fn get(path: &Path) -> Option<Vec<u8>> {
        FILES.with(|f| f.borrow().get(&super::absolute(path)).cloned())
    }

    /// Whether `path` is kept.
    pub(crate) fn is_file(path: &Path) -> bool {
        FILES.with(|f| f.borrow().contains_key(&super::absolute(path)))
    }

    /// Keeps `bytes` as `path` and hands them to the hook (the download).
    pub(crate) fn write(path: &Path, bytes: &[u8]) -> Result<(), String> {
        put(path, bytes.to_vec());
        ON_WRITE.with(|h| match h.borrow().as_ref() {
            Some(hook) => hook(path, bytes),
            None => Ok(()),
        })
    }

    /// Sets what happens to every file written.
    pub(crate) fn on_write(hook: impl Fn(&Path, &[u8]) -> Result<(), String> + 'static) {
        ON_WRITE.with(|h| *h.borrow_mut() = Some(Box::new(hook)));
    }
}
