//! The explorer in a web browser (`--features web` on `wasm32-unknown-unknown`; `web/build.sh`
//! builds the page): eframe's web runner on a canvas, the scene from the page's URL, the
//! browser's file input for Browse… and downloads for Save and Export.
//!
//! What differs from the desktop is listed in the crate's README: no threads (background jobs
//! run a slice per frame, `crate::sliced`; planning, the roadmap's picture and the export run
//! in web workers, `crate::web_plan`, `crate::web_raster` and `crate::web_export`), no file
//! system (a file picked is kept in the page, `crate::state::store::page`, and every file
//! written is downloaded).

use crate::state::Explorer;
use crate::state::store::page;
use crate::ui::ExplorerApp;
use crate::ui::bars::{DialogAnswer, DialogRequest, Dialogs};
use cspace_scene::Scene;
use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, channel};
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

thread_local! {
    /// What the last frame showed, for [`probe`].
    static PROBE: RefCell<String> = const { RefCell::new(String::new()) };
    /// Roadmap samples and neighbours set from the page's script ([`set_plan_size`]),
    /// applied next frame.
    static PLAN_SIZE: std::cell::Cell<Option<(f64, usize)>> = const { std::cell::Cell::new(None) };
}

/// Sets the planner's roadmap samples (as the side panel's field does: clamped to the
/// explorer's range, the status line saying so) and neighbours per node, from the page's
/// script: the browser test makes a plan long enough to watch the page draw while it runs.
#[wasm_bindgen]
pub fn set_plan_size(samples: f64, k: usize) {
    PLAN_SIZE.with(|s| s.set(Some((samples, k.max(1)))));
    crate::browser::request_repaint();
}

thread_local! {
    /// The planner chosen from the page's script ([`set_planner`]), applied next frame.
    static PLANNER: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// Chooses the planner by its name (one of `cspace_prm::Algorithm::NAMES`; another name is
/// ignored), from the page's script: the browser test plans with PRM*.
#[wasm_bindgen]
pub fn set_planner(name: String) {
    PLANNER.with(|p| *p.borrow_mut() = Some(name));
    crate::browser::request_repaint();
}

/// The scene the page's URL asks for: `?scene=seed` (or none) is the embedded seed scene; any
/// other value is the scene itself as TOML (URL-encoded). A scene that does not parse gives
/// the seed scene and the reason, for the status line.
pub fn scene_from_query(value: Option<&str>) -> (Scene, Option<String>) {
    match value.map(str::trim) {
        None | Some("") | Some("seed") => (Scene::seed(), None),
        Some(text) => match Scene::from_toml_str(text, "the page's URL (?scene=)") {
            Ok(scene) => (scene, None),
            Err(e) => (
                Scene::seed(),
                Some(format!(
                    "the scene in the URL was not used: {e}; showing the seed scene"
                )),
            ),
        },
    }
}

/// Starts the explorer on the canvas with id `canvas_id` (called by the page's script).
#[wasm_bindgen]
pub async fn start(canvas_id: String) -> Result<(), JsValue> {
    let window = web_sys::window().ok_or("no window")?;
    let document = window.document().ok_or("no document")?;
    let canvas = document
        .get_element_by_id(&canvas_id)
        .ok_or_else(|| format!("no element #{canvas_id}"))?
        .dyn_into::<web_sys::HtmlCanvasElement>()?;
    let search = window.location().search()?;
    let params = web_sys::UrlSearchParams::new_with_str(&search)?;
    let (scene, problem) = scene_from_query(params.get("scene").as_deref());
    let name = format!("{}.toml", scene.name);
    let mut state = Explorer::new(scene, None);
    // The scene's file in the page, so Save and Open name it.
    state.file = Some(crate::state::files::absolute(Path::new(&name)));
    if let Some(problem) = problem {
        state.set_status(problem);
    }
    page::on_write(crate::browser::download);
    let app = WebApp {
        app: ExplorerApp::new(state).with_dialogs(WebDialogs),
        timing: Timing::default(),
    };
    eframe::WebRunner::new()
        .start(
            canvas,
            eframe::WebOptions::default(),
            Box::new(move |cc| {
                crate::ui::install_fonts(&cc.egui_ctx);
                crate::browser::set_context(&cc.egui_ctx);
                Ok(Box::new(app))
            }),
        )
        .await
}

/// What the last frame showed, as JSON, for the browser test: the panes' screen rectangles
/// (CSS pixels: `[left, top, right, bottom]`), the tool buttons, the status line, whether a
/// plan with a path is shown, the C-space version, the frames drawn, the frames that showed a
/// new C-space grid with their summed times (see `Timing`), and how the last plan's reply was
/// taken in and its roadmap drawn (`[start ms, end ms, slices]` each; a raster's "slices" are
/// the frames it was pending), and in how many of those frames the page drew a slice of the
/// raster itself (none when the raster worker drew it) and the longest of those frames' own work
/// (`ExplorerApp::ui`, ms; the frame that uploads the picture included).
#[wasm_bindgen]
pub fn probe() -> String {
    PROBE.with(|p| p.borrow().clone())
}

/// The app plus the probe.
struct WebApp {
    app: ExplorerApp,
    timing: Timing,
}

/// Frame times of the frames that showed a new C-space grid (a live redraw while dragging).
#[derive(Default)]
struct Timing {
    version: u64,
    redraws: u64,
    /// Milliseconds of `ExplorerApp::ui` (state refresh, layout, shapes) over those frames.
    ui_ms: f64,
    /// eframe's CPU time of the whole frame before (tessellation and WebGL calls included).
    cpu_ms: f64,
    last_was_redraw: bool,
    /// When the first frame showing a C-space ended (ms of the page's clock, from its start).
    first_frame_at: Option<f64>,
    /// The last roadmap raster: the frame it was started in, the frame that showed it (ms of
    /// the page's clock) and the frames it took.
    raster: Option<(f64, Option<f64>, u32)>,
    /// Frames of the last roadmap raster in which the page drew a slice of it itself (none
    /// when the raster worker drew it).
    raster_page_frames: u32,
    /// The longest `ExplorerApp::ui` of the frames while the last roadmap raster was pending
    /// or was installed (ms: the page's own work in those frames).
    raster_max_ui_ms: f64,
    /// The last frames: when each started (ms of the page's clock), its `ExplorerApp::ui`
    /// time and eframe's CPU time of the whole frame (ms), for the browser test to see where a
    /// long frame's time went.
    recent: std::collections::VecDeque<[f64; 3]>,
    /// When the last frame started (ms of the page's clock).
    last_frame_at: Option<f64>,
}

/// The page's clock (ms from its start).
fn page_now() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

/// `[start, end, count]` of a timed run as JSON (`null` for what is missing).
fn span_json(span: Option<(f64, Option<f64>, u32)>) -> String {
    match span {
        Some((start, end, n)) => format!(
            "[{start},{},{n}]",
            end.map_or("null".into(), |e| e.to_string())
        ),
        None => "null".into(),
    }
}

impl eframe::App for WebApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        // eframe reports the previous frame's CPU time: book it to that frame.
        if self.timing.last_was_redraw
            && let Some(cpu) = frame.info().cpu_usage
        {
            self.timing.cpu_ms += f64::from(cpu) * 1e3;
        }
        if let Some((n, k)) = PLAN_SIZE.with(|s| s.take()) {
            self.app.state.set_samples(n);
            self.app.state.planning_mut().settings.k = k;
        }
        if let Some(name) = PLANNER.with(|p| p.borrow_mut().take())
            && let Some(planner) = cspace_prm::Algorithm::NAMES
                .iter()
                .copied()
                .find(|n| *n == name)
        {
            self.app.state.planning_mut().settings.planner = planner;
        }
        let now = page_now();
        if let Some(last) = self.timing.last_frame_at {
            crate::sliced::note_frame_interval(now - last);
        }
        self.timing.last_frame_at = Some(now);
        let started = web_time::Instant::now();
        self.app.ui(ui);
        let ms = started.elapsed().as_secs_f64() * 1e3;
        let version = self.app.state.jobs().cspace_version();
        self.timing.last_was_redraw = version != self.timing.version;
        if self.timing.last_was_redraw {
            self.timing.version = version;
            self.timing.redraws += 1;
            self.timing.ui_ms += ms;
        }
        if self.timing.first_frame_at.is_none() && version > 0 {
            self.timing.first_frame_at = web_sys::window()
                .and_then(|w| w.performance())
                .map(|p| p.now());
        }
        // The roadmap's raster job: when the last one started and ended, in how many frames.
        let pending = self.app.roadmap_pending();
        let running = matches!(self.timing.raster, Some((_, None, _)));
        match (running, pending) {
            (true, true) => {
                if let Some((_, _, frames)) = &mut self.timing.raster {
                    *frames += 1;
                }
                self.timing.raster_max_ui_ms = self.timing.raster_max_ui_ms.max(ms);
            }
            (true, false) => {
                if let Some((_, end, _)) = &mut self.timing.raster {
                    *end = Some(page_now());
                }
                self.timing.raster_max_ui_ms = self.timing.raster_max_ui_ms.max(ms);
            }
            (false, true) => {
                self.timing.raster = Some((page_now(), None, 1));
                self.timing.raster_page_frames = 0;
                self.timing.raster_max_ui_ms = ms;
            }
            (false, false) => {}
        }
        if self.app.roadmap_on_the_page() {
            self.timing.raster_page_frames += 1;
        }
        if self.timing.recent.len() == 40 {
            self.timing.recent.pop_front();
        }
        if let Some(last) = self.timing.recent.back_mut() {
            last[2] = frame.info().cpu_usage.map_or(-1.0, |c| f64::from(c) * 1e3);
        }
        self.timing.recent.push_back([now, ms, -1.0]);
        let ctx = ui.ctx().clone();
        PROBE.with(|p| *p.borrow_mut() = probe_json(&self.app, &self.timing, &ctx));
    }
}

fn rect_json(r: Option<egui::Rect>) -> String {
    match r {
        Some(r) => format!("[{},{},{},{}]", r.left(), r.top(), r.right(), r.bottom()),
        None => "null".into(),
    }
}

fn string_json(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn probe_json(app: &ExplorerApp, timing: &Timing, ctx: &egui::Context) -> String {
    let layout = app.layout();
    let tool = |name: &str| {
        ctx.data(|d| d.get_temp::<egui::Rect>(egui::Id::unique(("tool-button", name))))
    };
    let frames = ctx.cumulative_frame_nr();
    let st = &app.state;
    format!(
        "{{\"workspace\":{},\"cspace\":{},\"cspace_plot\":{},\"task\":{},\"plan_button\":{},\
         \"circle_button\":{},\"select_button\":{},\"status\":{},\"has_path\":{},\
         \"cspace_version\":{},\"busy\":{},\"obstacles\":{},\"frames\":{},\
         \"redraws\":{},\"redraw_ui_ms\":{},\"redraw_cpu_ms\":{},\"first_frame_at\":{},\"planning\":{},\"export_button\":{},\
         \"exporting\":{},\"roadmap_pending\":{},\"has_roadmap\":{},\"arrival\":{},\"raster\":{},\"raster_page_frames\":{},\"raster_max_ui_ms\":{},\"recent\":{:?}}}",
        rect_json(layout.workspace),
        rect_json(layout.cspace),
        rect_json(app.cspace_rect()),
        rect_json(layout.task),
        rect_json(layout.plan_button),
        rect_json(tool("Circle")),
        rect_json(tool("Select")),
        string_json(st.status()),
        st.planning().path().is_some(),
        st.jobs().cspace_version(),
        st.busy(),
        st.scene().obstacles.len(),
        frames,
        timing.redraws,
        timing.ui_ms,
        timing.cpu_ms,
        timing
            .first_frame_at
            .map_or("null".into(), |t| t.to_string()),
        st.planning().running(),
        rect_json(layout.export_button),
        st.exporting(),
        app.roadmap_pending(),
        app.has_roadmap_texture(),
        span_json(crate::web_plan::last_arrival()),
        span_json(timing.raster),
        timing.raster_page_frames,
        timing.raster_max_ui_ms,
        timing
            .recent
            .iter()
            .map(|f| f.map(|x| (x * 10.0).round() / 10.0))
            .collect::<Vec<_>>(),
    )
}

/// The page's file dialogs: Browse… is the browser's file input (the file is read into the
/// page's files and opened from there); Save as… asks for a name (`window.prompt`) and the
/// scene is downloaded under it.
#[derive(Clone, Copy, Debug, Default)]
pub struct WebDialogs;

impl Dialogs for WebDialogs {
    fn show(&self, request: DialogRequest) -> Receiver<DialogAnswer> {
        let (tx, rx) = channel();
        let answer = if request.saving {
            Some(save_name(&request))
        } else {
            pick_file(tx.clone())
                .err()
                .map(|_| DialogAnswer::Unavailable)
        };
        if let Some(answer) = answer {
            let _ = tx.send(answer);
        }
        rx
    }
}

fn save_name(request: &DialogRequest) -> DialogAnswer {
    let proposed = request
        .file_name
        .clone()
        .unwrap_or_else(|| "scene.toml".into());
    let Some(window) = web_sys::window() else {
        return DialogAnswer::Unavailable;
    };
    match window.prompt_with_message_and_default("Save the scene (downloaded) as", &proposed) {
        Ok(Some(name)) if !name.trim().is_empty() => {
            DialogAnswer::Picked(crate::state::files::absolute(Path::new(name.trim())))
        }
        Ok(_) => DialogAnswer::Cancelled,
        Err(_) => DialogAnswer::Unavailable,
    }
}

/// Opens the browser's file chooser; the answer comes on `tx` once a file is read (or the
/// chooser is cancelled).
fn pick_file(tx: std::sync::mpsc::Sender<DialogAnswer>) -> Result<(), JsValue> {
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let input = document
        .create_element("input")?
        .dyn_into::<web_sys::HtmlInputElement>()?;
    input.set_type("file");
    input.set_accept(".toml,.json");
    let chosen = input.clone();
    let cancelled = tx.clone();
    let on_cancel = Closure::once_into_js(move || {
        let _ = cancelled.send(DialogAnswer::Cancelled);
    });
    input.add_event_listener_with_callback("cancel", on_cancel.unchecked_ref())?;
    let on_change = Closure::once_into_js(move || {
        let Some(file) = chosen.files().and_then(|f| f.get(0)) else {
            let _ = tx.send(DialogAnswer::Cancelled);
            return;
        };
        let name = file.name();
        wasm_bindgen_futures::spawn_local(async move {
            let text = wasm_bindgen_futures::JsFuture::from(file.text()).await;
            let answer = match text.ok().and_then(|t| t.as_string()) {
                Some(text) => {
                    let path: PathBuf = crate::state::files::absolute(Path::new(&name));
                    page::put(&path, text.into_bytes());
                    DialogAnswer::Picked(path)
                }
                None => DialogAnswer::Unavailable,
            };
            let _ = tx.send(answer);
        });
    });
    input.add_event_listener_with_callback("change", on_change.unchecked_ref())?;
    input.click();
    Ok(())
}
