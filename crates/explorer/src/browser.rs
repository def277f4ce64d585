//! The browser glue the page's modules share, below the app: asking for a frame when a worker's
//! reply comes in, and handing files to the browser as downloads. It knows nothing of the
//! explorer's state, so the workers' page sides (`crate::web_raster`, `crate::web_export`) and
//! the web runner (`crate::web`) all sit above it.

use std::cell::RefCell;
use std::path::Path;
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
