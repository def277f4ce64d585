//! The top bar (scene file, export, progress, the status line), the bottom timeline and the
//! unsaved-changes prompt.

use super::ExplorerApp;
use super::paint::COLLIDING_C;
use crate::state::{Explorer, Pending};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, TryRecvError, channel};

/// Lines the status line always takes.
pub(crate) const STATUS_LINES: usize = 2;

/// A text field's width for `text`: wide enough to show it whole, from `min` up to a third of
/// the bar.
fn field_width(ui: &egui::Ui, text: &str, min: f32) -> f32 {
    let font = egui::TextStyle::Body.resolve(ui.style());
    let w = ui.ctx().fonts_mut(|f| {
        f.layout_no_wrap(text.to_string(), font, egui::Color32::WHITE)
            .size()
            .x
    });
    // The field's own margins and cursor need room too.
    (w + 24.0).clamp(min, (ui.ctx().content_rect().width() / 3.0).max(min))
}

/// The scene-file field's first text: the scene's file as an absolute path, or where Save
/// would write a scene that came from no file.
pub(crate) fn file_text(state: &Explorer) -> String {
    match &state.file {
        Some(p) => p.display().to_string(),
        None => {
            crate::state::files::absolute(&PathBuf::from(format!("{}.toml", state.scene().name)))
                .display()
                .to_string()
        }
    }
}

impl ExplorerApp {
    pub(super) fn top_bar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            let toggle = if self.show_side {
                "◀ controls"
            } else {
                "▶ controls"
            };
            if ui
                .selectable_label(self.show_side, toggle)
                .on_hover_text("show or hide the side panel")
                .clicked()
            {
                self.show_side = !self.show_side;
            }
            ui.separator();
            // Where the scene comes from: a file, or none yet (the embedded seed scene of
            // `cspace explore` without a scene), in which case the field is where Save writes.
            let source = self.state.scene_source();
            let label = ui.label("Scene").on_hover_text(source.clone());
            let width = field_width(ui, &self.file_text, 220.0);
            ui.add(egui::TextEdit::singleline(&mut self.file_text).desired_width(width))
                .labelled_by(label.id)
                .on_hover_text(format!(
                    "{source}\n{}\n(absolute, or relative to the folder the explorer runs in)",
                    self.file_text
                ));
            // Open only reads a file that exists; the reason shows on the disabled button.
            let missing = crate::state::files::missing_file(Path::new(self.file_text.trim()));
            let open = ui.add_enabled(missing.is_none(), egui::Button::new("Open"));
            let open = match &missing {
                Some(why) => open.on_disabled_hover_text(why.as_str()),
                None => open.on_hover_text("open this scene file"),
            };
            if open.clicked() {
                let path = PathBuf::from(self.file_text.trim());
                self.open(&path, false);
            }
            if ui.button("Save").clicked() {
                let path = PathBuf::from(self.file_text.trim());
                self.save(&path);
            }
            let idle = self.dialog.is_none();
            if ui
                .add_enabled(idle, egui::Button::new("Browse…"))
                .on_hover_text(
                    "the desktop's file dialog, where there is one (the path field works anywhere)",
                )
                .clicked()
            {
                let request = DialogRequest::new(&self.file_text, false);
                self.dialog = Some(FileDialog::show(self.dialogs.as_ref(), request));
            }
            if ui
                .add_enabled(idle, egui::Button::new("Save as…"))
                .clicked()
            {
                let request = DialogRequest::new(&self.file_text, true);
                self.dialog = Some(FileDialog::show(self.dialogs.as_ref(), request));
            }
            ui.separator();
            let label = ui.label("Export to");
            let width = field_width(ui, &self.export_text, 160.0);
            ui.add(egui::TextEdit::singleline(&mut self.export_text).desired_width(width))
                .labelled_by(label.id)
                .on_hover_text(self.export_text.clone());
            // In the browser the export runs in a worker, which Cancel terminates.
            let cancel =
                cfg!(all(target_arch = "wasm32", feature = "web")) && self.state.exporting();
            let export = ui.button(if cancel {
                "Cancel export"
            } else {
                "Export PNG"
            });
            self.layout.export_button = Some(export.rect);
            if export.clicked() && cancel {
                self.state.cancel_export();
            } else if export.clicked() {
                let dir = PathBuf::from(self.export_text.trim());
                self.state.export_now(&dir);
            }
            for (what, f) in self.state.progress() {
                ui.add(
                    egui::ProgressBar::new(f)
                        .desired_width(90.0)
                        .text(what.to_string()),
                );
            }
        });
        // The status line always takes two lines, empty or not, so a message never moves the
        // panes or the side panel's buttons; a longer one is cut with … and shown whole on
        // hover.
        let status = self.state.status().to_string();
        let row = ui.text_style_height(&egui::TextStyle::Body);
        let height = STATUS_LINES as f32 * row + ui.spacing().item_spacing.y;
        let width = ui.available_width();
        let (rect, _) = ui.allocate_exact_size(egui::vec2(width, height), egui::Sense::hover());
        if !status.is_empty() {
            let mut job = egui::text::LayoutJob::simple(
                status.clone(),
                egui::TextStyle::Body.resolve(ui.style()),
                ui.visuals().text_color(),
                width,
            );
            job.wrap.max_rows = STATUS_LINES;
            job.wrap.break_anywhere = false;
            let mut child = ui.new_child(egui::UiBuilder::new().max_rect(rect));
            child
                .add(egui::Label::new(job))
                .on_hover_text(status.as_str());
        }
        self.layout.status = Some(rect);
    }

    fn save(&mut self, path: &std::path::Path) {
        if self.state.save(path) {
            self.file_text = file_text(&self.state);
        }
    }

    /// Collects the native dialog's answer, if it gave one.
    pub(super) fn poll_dialog(&mut self) {
        let Some(d) = &self.dialog else {
            return;
        };
        let Some(answer) = d.poll() else {
            return;
        };
        let saving = d.saving;
        self.dialog = None;
        match answer {
            DialogAnswer::Picked(path) => {
                self.file_text = path.display().to_string();
                if saving {
                    self.save(&path);
                } else {
                    self.open(&path, false);
                }
            }
            DialogAnswer::Cancelled => {}
            DialogAnswer::Unavailable => self.state.set_status(
                "no file dialog on this desktop (no XDG portal or zenity): type the path instead",
            ),
        }
    }

    /// Opens `path` (asking first about unsaved changes unless `discard`).
    fn open(&mut self, path: &std::path::Path, discard: bool) {
        let generation = self.state.editor().generation();
        if discard {
            self.state.open_discarding(path);
        } else {
            self.state.open(path);
        }
        if self.state.editor().generation() != generation {
            self.cspace_texture = None;
            self.task_texture = None;
            self.file_text = file_text(&self.state);
        }
    }

    pub(super) fn timeline(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            let has_path = self.state.planning().path().is_some();
            let label = if self.state.planning().playback().playing {
                "Pause"
            } else {
                "Play"
            };
            if ui.add_enabled(has_path, egui::Button::new(label)).clicked() {
                self.state.planning_mut().toggle_play();
            }
            let (mut now, total) = self.state.playback_seconds();
            let label = ui.label("time");
            let slider = ui
                .add_enabled(
                    has_path,
                    egui::Slider::new(&mut now, 0.0..=total)
                        .suffix(" s")
                        .fixed_decimals(2),
                )
                .labelled_by(label.id)
                .on_hover_text("playback position");
            if slider.changed() && total > 0.0 {
                self.state.set_time(now / total);
            }
            match self.state.planning().trajectory() {
                Some(t) => {
                    let p = &t.params().limits;
                    let limits = if p.max_velocity.windows(2).all(|w| w[0] == w[1])
                        && p.max_acceleration.windows(2).all(|w| w[0] == w[1])
                    {
                        format!(
                            "{} rad/s, {} rad/s²",
                            p.max_velocity.first().copied().unwrap_or_default(),
                            p.max_acceleration.first().copied().unwrap_or_default()
                        )
                    } else {
                        "the scene's per-joint limits".to_string()
                    };
                    ui.label(format!("of {total:.2} s")).on_hover_text(format!(
                        "the motion's duration: time-optimal along the path at {limits} \
                             (the scene's [arm] max_velocity and max_acceleration), starting and \
                             ending at rest, corners blended{}",
                        if t.certified() {
                            "; certified collision-free"
                        } else {
                            ""
                        }
                    ));
                }
                None => {
                    ui.add(
                        egui::DragValue::new(
                            &mut self.state.planning_mut().settings.playback_seconds,
                        )
                        .range(0.5..=60.0)
                        .prefix("of ")
                        .suffix(" s"),
                    )
                    .on_hover_text("playback duration (the path has no timed trajectory)");
                }
            }
            if let Some(p) = self
                .state
                .planning()
                .outcome()
                .filter(|p| !p.path.is_empty())
            {
                ui.label(format!(
                    "path: {} waypoints, {:.3} rad",
                    p.path.len(),
                    p.length
                ));
            } else if self.state.planning().outcome().is_some() {
                ui.label("no path");
            }
            if self.state.plan_is_stale() {
                ui.colored_label(COLLIDING_C, "obstacles changed since planning");
            }
        });
    }

    /// The prompt in front of an action that would discard unsaved changes.
    pub(super) fn unsaved_prompt(&mut self, ctx: &egui::Context) {
        let Some(pending) = self.state.pending().cloned() else {
            return;
        };
        let what = match &pending {
            Pending::Open(p) => format!("Opening {} discards them.", p.display()),
            Pending::Quit => "Closing the window discards them.".into(),
        };
        let mut done: Option<Option<Pending>> = None;
        egui::Modal::new(egui::Id::unique("unsaved-changes")).show(ctx, |ui| {
            ui.heading("Unsaved changes");
            ui.label(format!(
                "The scene has changes that are not saved. {what} Save them to {} first?",
                self.state
                    .file
                    .as_ref()
                    .map_or("(no file yet)".to_string(), |f| f.display().to_string())
            ));
            ui.horizontal(|ui| {
                let save = match &pending {
                    Pending::Open(_) => "Save and open",
                    Pending::Quit => "Save and close",
                };
                if ui
                    .add_enabled(self.state.file.is_some(), egui::Button::new(save))
                    .clicked()
                {
                    done = Some(self.state.save_and_continue());
                }
                if ui.button("Discard").clicked() {
                    done = Some(self.state.discard_and_continue());
                }
                if ui.button("Cancel").clicked() {
                    self.state.cancel_pending();
                }
            });
        });
        if let Some(action) = done.flatten() {
            match action {
                Pending::Quit => {
                    self.closing = true;
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
                Pending::Open(_) => {
                    self.cspace_texture = None;
                    self.task_texture = None;
                    self.file_text = file_text(&self.state);
                }
            }
        }
    }
}

/// What a file dialog answered.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum DialogAnswer {
    /// A file was chosen.
    Picked(PathBuf),
    /// The user closed the dialog.
    Cancelled,
    /// The dialog could not be shown (or its thread died).
    Unavailable,
}

/// What the Browse… and Save as… buttons ask a file dialog for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DialogRequest {
    /// Whether it picks a file to save to (else one to open).
    pub saving: bool,
    /// The folder to start in: that of the scene-file field's path, when it exists.
    pub directory: Option<PathBuf>,
    /// The file name to propose: that of the scene-file field's path.
    pub file_name: Option<String>,
}

impl DialogRequest {
    /// The request starting at the scene-file field's text `current`.
    ///
    /// # Example
    /// ```
    /// use cspace_explorer::ui::bars::DialogRequest;
    /// let dir = std::env::temp_dir();
    /// let current = dir.join("seed.toml");
    /// let request = DialogRequest::new(&current.display().to_string(), false);
    /// assert_eq!(request.directory.as_deref(), Some(dir.as_path()));
    /// assert_eq!(request.file_name.as_deref(), Some("seed.toml"));
    /// ```
    pub fn new(current: &str, saving: bool) -> Self {
        let current = Path::new(current.trim());
        Self {
            saving,
            directory: current
                .parent()
                .filter(|d| d.is_dir())
                .map(Path::to_path_buf),
            file_name: current
                .file_name()
                .map(|n| n.to_string_lossy().into_owned()),
        }
    }
}

/// Shows file dialogs for the explorer: answers a request on the returned channel, without
/// blocking the window (a test gives its own, scripted answers).
pub trait Dialogs {
    /// Starts a dialog for `request`; its answer comes on the receiver.
    fn show(&self, request: DialogRequest) -> Receiver<DialogAnswer>;
}

/// The desktop's file dialog through rfd's XDG-portal back end (falling back to zenity), on
/// its own thread.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct NativeDialogs;

#[cfg(target_arch = "wasm32")]
impl Dialogs for NativeDialogs {
    /// There is no desktop dialog in a page (the web build gives its own, `web::WebDialogs`).
    fn show(&self, _request: DialogRequest) -> Receiver<DialogAnswer> {
        let (tx, rx) = channel();
        let _ = tx.send(DialogAnswer::Unavailable);
        rx
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl Dialogs for NativeDialogs {
    fn show(&self, request: DialogRequest) -> Receiver<DialogAnswer> {
        let (tx, rx) = channel();
        std::thread::spawn(move || {
            let opened = std::time::Instant::now();
            let mut d = rfd::FileDialog::new()
                .add_filter("scene", &["toml", "json"])
                .set_title(if request.saving {
                    "Save scene"
                } else {
                    "Open scene"
                });
            if let Some(dir) = request.directory {
                d = d.set_directory(dir);
            }
            let picked = if request.saving {
                if let Some(name) = request.file_name {
                    d = d.set_file_name(name);
                }
                d.save_file()
            } else {
                d.pick_file()
            };
            let _ = tx.send(native_answer(picked, opened.elapsed()));
        });
        rx
    }
}

/// rfd answers `None` both for a cancelled dialog and for none being available; one that came
/// back within 0.3 s is taken for the latter (no person closes a dialog that fast).
pub fn native_answer(picked: Option<PathBuf>, after: std::time::Duration) -> DialogAnswer {
    match picked {
        Some(p) => DialogAnswer::Picked(p),
        None if after.as_secs_f64() < 0.3 => DialogAnswer::Unavailable,
        None => DialogAnswer::Cancelled,
    }
}

/// A file dialog that is open: where its answer will come, and what it was for.
pub(crate) struct FileDialog {
    rx: Receiver<DialogAnswer>,
    /// Whether it picks a file to save to (else one to open).
    pub saving: bool,
}

impl FileDialog {
    /// Opens a dialog for `request` with `dialogs`.
    pub(crate) fn show(dialogs: &dyn Dialogs, request: DialogRequest) -> Self {
        let saving = request.saving;
        Self {
            rx: dialogs.show(request),
            saving,
        }
    }

    /// The answer, once there is one.
    fn poll(&self) -> Option<DialogAnswer> {
        match self.rx.try_recv() {
            Ok(answer) => Some(answer),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => Some(DialogAnswer::Unavailable),
        }
    }
}
