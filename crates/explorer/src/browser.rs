//! The browser glue the page's modules share, below the app: asking for a frame when a worker's
//! reply comes in, and handing files to the browser as downloads. It knows nothing of the
//! explorer's state, so the workers' page sides (`crate::web_raster`, `crate::web_export`) and
//! the web runner (`crate::web`) all sit above it.

use std::cell::RefCell;
use std::path::Path;
use std::thread::LocalKey;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

thread_local! {
    /// The app's egui context, so a call from the page's script can ask for a frame.
    static CONTEXT: RefCell<Option<egui::Context>> = const { RefCell::new(None) };
}

/// Asks for a frame (a worker's reply came in).
pub(crate) fn request_repaint() {
    if let Some(ctx) = CONTEXT.with(|c| c.borrow().clone()) {
        ctx.request_repaint();
    }
}

/// Keeps the app's egui context (the web runner calls this once, when the app starts).
pub(crate) fn set_context(ctx: &egui::Context) {
    CONTEXT.with(|c| *c.borrow_mut() = Some(ctx.clone()));
}

/// Hands `bytes` to the browser as a download named after `path`'s file name.
pub(crate) fn download(path: &Path, bytes: &[u8]) -> Result<(), String> {
    download_array(path, &js_sys::Uint8Array::from(bytes))
}

/// Hands the bytes of `array` to the browser as a download named after `path`'s file name.
fn download_array(path: &Path, array: &js_sys::Uint8Array) -> Result<(), String> {
    let js = |e: JsValue| format!("{e:?}");
    let parts = js_sys::Array::of1(array);
    let options = web_sys::BlobPropertyBag::new();
    let mime = match path.extension().and_then(|e| e.to_str()) {
        Some("png") => "image/png",
        Some("svg") => "image/svg+xml",
        _ => "text/plain",
    };
    options.set_type(mime);
    let blob =
        web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options).map_err(js)?;
    download_blob(path, &blob)
}

/// Hands `blob` (a worker's file: its bytes never enter the page's memory) to the browser as a
/// download named after `path`'s file name.
pub(crate) fn download_blob(path: &Path, blob: &web_sys::Blob) -> Result<(), String> {
    let js = |e: JsValue| format!("{e:?}");
    let name = path
        .file_name()
        .map_or("download".into(), |n| n.to_string_lossy().into_owned());
    let window = web_sys::window().ok_or("no window")?;
    let document = window.document().ok_or("no document")?;
    let url = web_sys::Url::create_object_url_with_blob(blob).map_err(js)?;
    let a = document
        .create_element("a")
        .map_err(js)?
        .dyn_into::<web_sys::HtmlAnchorElement>()
        .map_err(|_| "not an anchor".to_string())?;
    a.set_href(&url);
    a.set_download(&name);
    a.click();
    // The click has started the download; the blob's URL is no longer needed.
    let _ = web_sys::Url::revoke_object_url(&url);
    Ok(())
}

/// Where a page module keeps its worker: none until the first job, dropped on Cancel or failure.
pub(crate) type WorkerSlot = LocalKey<RefCell<Option<web_sys::Worker>>>;

/// The worker kept in `slot`, started when there is none: a module worker of this page's
/// script (`web/worker.js`, handed the page's compiled module so it instantiates the same
/// wasm), its replies going to `on_message` and its failure to `on_error`.
pub(crate) fn worker_in(
    slot: &'static WorkerSlot,
    on_message: fn(web_sys::MessageEvent),
    on_error: fn(web_sys::ErrorEvent),
) -> Result<web_sys::Worker, JsValue> {
    if let Some(w) = slot.with(|w| w.borrow().clone()) {
        return Ok(w);
    }
    let options = web_sys::WorkerOptions::new();
    options.set_type(web_sys::WorkerType::Module);
    let w = web_sys::Worker::new_with_options("./worker.js", &options)?;
    let on_message = Closure::<dyn FnMut(web_sys::MessageEvent)>::new(on_message);
    w.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    on_message.forget();
    let on_error = Closure::<dyn FnMut(web_sys::ErrorEvent)>::new(on_error);
    w.set_onerror(Some(on_error.as_ref().unchecked_ref()));
    on_error.forget();
    let init = js_sys::Object::new();
    js_sys::Reflect::set(&init, &"module".into(), &wasm_bindgen::module())?;
    w.post_message(&init)?;
    slot.with(|s| *s.borrow_mut() = Some(w.clone()));
    Ok(w)
}

/// Terminates the worker kept in `slot`, if any (a Cancel, a picture no longer wanted, a
/// worker that failed); the next job starts a fresh one.
pub(crate) fn stop_worker_in(slot: &'static WorkerSlot) {
    if let Some(w) = slot.with(|w| w.borrow_mut().take()) {
        w.terminate();
    }
}

/// A worker that died (a trap, a script that did not load): the job in progress in `jobs`, if
/// any, gets `"the {what} worker failed: …"` through `fail`, and the worker in `worker` is
/// terminated, so that the next job starts a fresh one.
pub(crate) fn worker_failed<T>(
    event: &web_sys::ErrorEvent,
    what: &str,
    jobs: &'static JobSlot<T>,
    worker: &'static WorkerSlot,
    fail: impl FnOnce(&T, String),
) {
    event.prevent_default();
    let message = format!("the {what} worker failed: {}", event.message());
    jobs.with(|c| {
        if let Some((_, job)) = c.borrow().as_ref() {
            fail(job, message);
        }
    });
    stop_worker_in(worker);
}

/// A field of a JS object (`undefined` when it has none).
pub(crate) fn field(v: &JsValue, name: &str) -> JsValue {
    js_sys::Reflect::get(v, &JsValue::from_str(name)).unwrap_or(JsValue::UNDEFINED)
}

/// What a page module keeps of its job in progress: `(id, state)`; a worker's message
/// carries the id of the job it is about.
pub(crate) type JobSlot<T> = LocalKey<RefCell<Option<(u32, T)>>>;

/// The state of the job a worker's message `data` is about (its `id` field), if that is the
/// job in progress; `None` for a message without an id or about a job since cancelled.
pub(crate) fn current_job<T: Clone>(slot: &'static JobSlot<T>, data: &JsValue) -> Option<T> {
    let id = field(data, "id").as_f64()? as u32;
    slot.with(|c| {
        c.borrow()
            .as_ref()
            .filter(|(i, _)| *i == id)
            .map(|(_, s)| s.clone())
    })
}
