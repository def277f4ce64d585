//! The embedded font: DejaVu Sans (Bitstream Vera licence, see `assets/DejaVuSans-LICENSE.txt`),
//! registered with plotters' pure-Rust `ab_glyph` text path so text renders without system fonts.

use crate::PlotError;
use plotters::style::{FontStyle, register_font};
use std::sync::OnceLock;

/// The font family name figures use.
pub const FAMILY: &str = "sans-serif";

/// The bytes of DejaVu Sans.
pub const FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

static REGISTERED: OnceLock<bool> = OnceLock::new();

/// Registers the embedded font with plotters once per process. Every render calls it first.
pub(crate) fn ensure_font() -> Result<(), PlotError> {
    let ok = *REGISTERED.get_or_init(|| {
        let normal = register_font(FAMILY, FontStyle::Normal, FONT_BYTES).is_ok();
        // Bold and the others fall back to the normal face.
        normal
    });
    if ok { Ok(()) } else { Err(PlotError::Font) }
}
