//! Files: opening and saving scenes (paths made absolute, so the user sees where a file goes),
//! the unsaved-changes guard in front of anything that would discard edits, and the export.

use super::{Explorer, MapSettings};
use cspace_scene::Scene;
use std::path::{Path, PathBuf};

/// An action waiting for the user's answer because it would discard unsaved changes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Pending {
    /// Open the scene file at this path.
    Open(PathBuf),
    /// Close the window.
    Quit,
}

pub(crate) use super::store::absolute;
#[cfg(target_arch = "wasm32")]
use super::store::page;

/// Whether `path` names a scene file that can be read (in the browser: one kept in [`page`]).
fn is_file(path: &Path) -> bool {
    #[cfg(target_arch = "wasm32")]
    {
        page::is_file(path)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        path.is_file()
    }
}

/// Reads the scene file `path` (TOML, or JSON by extension).
fn load_scene(path: &Path) -> Result<Scene, String> {
    #[cfg(target_arch = "wasm32")]
    {
        let bytes =
            page::get(path).ok_or_else(|| format!("there is no file {}", path.display()))?;
        let text = String::from_utf8(bytes)
            .map_err(|_| format!("{} is not UTF-8 text", path.display()))?;
        let origin = path.display().to_string();
        let json = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"));
        let scene = if json {
            Scene::from_json_str(&text, &origin)
        } else {
            Scene::from_toml_str(&text, &origin)
        };
        scene.map_err(|e| e.to_string())
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        Scene::load(path).map_err(|e| e.to_string())
    }
}

/// Writes `bytes` to `path` atomically (in the browser: kept in [`page`] and downloaded).
fn write_file(path: &Path, bytes: &[u8]) -> Result<(), String> {
    #[cfg(target_arch = "wasm32")]
    {
        page::write(path, bytes)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        cspace_plot::write_atomic(path, bytes).map_err(|e| e.to_string())
    }
}

/// Why `path` cannot be opened when it names no file (`None` when it does): the absolute path
/// and what to do instead. Nothing is changed by a refused Open.
pub(crate) fn missing_file(path: &Path) -> Option<String> {
    if path.to_string_lossy().trim().is_empty() {
        return Some("could not open: type the path of a scene file (.toml or .json)".into());
    }
    let path = absolute(path);
    if is_file(&path) {
        return None;
    }
    Some(if path.is_dir() {
        format!(
            "could not open {}: it is a folder, not a scene file",
            path.display()
        )
    } else {
        format!(
            "could not open: there is no file {} (nothing was changed; Save writes the scene there)",
            path.display()
        )
    })
}

impl Explorer {
    /// The scene as TOML, with the plan's start and goal as its query when both are set.
    pub(crate) fn scene_toml(&self) -> String {
        let mut scene = self.scene().clone();
        if let (Some(start), Some(goal)) = (self.planning.start(), self.planning.goal()) {
            scene.query = Some(cspace_scene::Query {
                start: start.to_vec(),
                goal: goal.clone(),
            });
        }
        scene.to_toml()
    }

    /// Whether the scene (obstacles, start and goal) differs from the one last opened or saved.
    pub fn has_unsaved_changes(&self) -> bool {
        self.scene_toml() != self.saved_toml
    }

    /// The action waiting for the unsaved-changes answer, if any.
    pub(crate) fn pending(&self) -> Option<&Pending> {
        self.pending.as_ref()
    }

    /// Asks to do `action`: done at once when nothing would be lost (returns `true`), otherwise
    /// kept pending until [`Self::discard_and_continue`], [`Self::save_and_continue`] or
    /// [`Self::cancel_pending`] (returns `false`).
    pub(crate) fn request(&mut self, action: Pending) -> bool {
        if self.has_unsaved_changes() {
            self.status = "unsaved changes: save them, discard them, or cancel".into();
            self.pending = Some(action);
            false
        } else {
            self.perform(action);
            true
        }
    }

    /// Opens the scene file at `path`, asking first (see [`Self::request`]) when that would
    /// discard unsaved changes. A path that names no file is refused at once with a message
    /// (nothing asked, nothing discarded): returns `false`.
    pub(crate) fn open(&mut self, path: &Path) -> bool {
        if let Some(message) = missing_file(path) {
            self.status = message;
            return false;
        }
        self.request(Pending::Open(path.to_path_buf()))
    }

    /// Where the scene shown comes from, for the top bar: its file, or (started without one,
    /// as `cspace explore` without a scene file) that it has none yet.
    pub fn scene_source(&self) -> String {
        match &self.file {
            Some(f) => format!("scene file {}", f.display()),
            None => format!(
                "scene `{}` is not from a file yet: Save writes it",
                self.scene().name
            ),
        }
    }

    /// Drops the unsaved changes and does the pending action. Returns it (a [`Pending::Quit`]
    /// is for the window to carry out).
    pub(crate) fn discard_and_continue(&mut self) -> Option<Pending> {
        let action = self.pending.take()?;
        self.perform(action.clone());
        Some(action)
    }

    /// Saves to the scene's file, then does the pending action; keeps it pending when there
    /// is no file or saving failed.
    pub(crate) fn save_and_continue(&mut self) -> Option<Pending> {
        let file = self.file.clone();
        match file {
            Some(f) if self.save(&f) => self.discard_and_continue(),
            Some(_) => None,
            None => {
                self.status = "no scene file to save to: type a path first".into();
                None
            }
        }
    }

    /// Forgets the pending action; nothing changes.
    pub(crate) fn cancel_pending(&mut self) {
        if self.pending.take().is_some() {
            self.status = "cancelled".into();
        }
    }

    fn perform(&mut self, action: Pending) {
        match action {
            Pending::Open(path) => self.open_discarding(&path),
            Pending::Quit => {}
        }
    }

    /// Opens the scene file at `path` (TOML, or JSON by extension), replacing the scene and
    /// its history without asking.
    pub(crate) fn open_discarding(&mut self, path: &Path) {
        if let Some(message) = missing_file(path) {
            self.status = message;
            return;
        }
        let path = absolute(path);
        match load_scene(&path) {
            Ok(scene) => {
                let maps = self.maps.clone();
                let settings = self.planning.settings.clone();
                let generation = self.edit.generation() + 1;
                *self = Self::new(scene, Some(path.clone()));
                self.maps = MapSettings {
                    joints: self.maps.joints,
                    ..maps
                };
                self.planning.settings = settings;
                // A new scene: every cache keyed by the old generation is stale.
                self.edit.set_generation(generation);
                self.status = format!("opened {}", path.display());
            }
            Err(e) => self.status = format!("could not open: {e}"),
        }
    }

    /// Saves the scene as TOML to `path` (made absolute; written atomically), which becomes
    /// the scene's file. Returns whether it was saved.
    pub fn save(&mut self, path: &Path) -> bool {
        let path = absolute(path);
        let toml = self.scene_toml();
        match write_file(&path, toml.as_bytes()) {
            Ok(()) => {
                self.status = format!("saved {}", path.display());
                self.file = Some(path);
                self.saved_toml = toml;
                true
            }
            Err(e) => {
                self.status = format!("could not save: {e}");
                false
            }
        }
    }

    /// Whether an export runs.
    #[cfg_attr(not(all(target_arch = "wasm32", feature = "web")), allow(dead_code))]
    pub(crate) fn exporting(&self) -> bool {
        self.jobs.exporting()
    }

    /// Cancels the running export (the browser's Cancel: its worker is terminated, nothing
    /// more is downloaded).
    #[cfg_attr(not(all(target_arch = "wasm32", feature = "web")), allow(dead_code))]
    pub(crate) fn cancel_export(&mut self) {
        if self.jobs.cancel_export() {
            self.status = "export cancelled".into();
        }
    }

    /// Exports the panes as PNG figures into `dir` (made absolute) on a worker thread (see
    /// [`crate::export::PaneSnapshot::write_pngs`]); the status line reports the files.
    pub(crate) fn export_now(&mut self, dir: &Path) {
        let dir = absolute(dir);
        let snapshot = self.snapshot();
        if self.jobs.export(snapshot, &dir) {
            self.status = format!("exporting to {}…", dir.display());
        }
    }
}
