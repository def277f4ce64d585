//! The embedded font: DejaVu Sans (Bitstream Vera licence, see `assets/DejaVuSans-LICENSE.txt`),
//! registered with plotters' pure-Rust `ab_glyph` text path so text renders without system fonts.

use crate::PlotError;
#[cfg(not(target_arch = "wasm32"))]
use plotters::style::{FontStyle, register_font};
#[cfg(not(target_arch = "wasm32"))]
use std::sync::OnceLock;

/// The font family name figures use.
pub const FAMILY: &str = "sans-serif";

/// The bytes of DejaVu Sans.
pub const FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

#[cfg(not(target_arch = "wasm32"))]
static REGISTERED: OnceLock<bool> = OnceLock::new();

/// In a browser (wasm32) plotters lays text out with the page's own fonts and registers none;
/// it draws text only into SVG documents there (a bitmap's text would panic), so the web
/// explorer exports SVG figures only.
#[cfg(target_arch = "wasm32")]
pub(crate) fn ensure_font() -> Result<(), PlotError> {
    Ok(())
}

/// Registers the embedded font with plotters once per process. Every render calls it first.
#[cfg(not(target_arch = "wasm32"))]
pub(crate) fn ensure_font() -> Result<(), PlotError> {
    let ok = *REGISTERED.get_or_init(|| {
        let normal = register_font(FAMILY, FontStyle::Normal, FONT_BYTES).is_ok();
        // Bold and the others fall back to the normal face.
        normal
    });
    if ok { Ok(()) } else { Err(PlotError::Font) }
}
