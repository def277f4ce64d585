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

/// A text's layout box as plotters lays text out: from the origin, the advance width (with
/// kerning) across and `size / 1.24` down (plotters' `ab_glyph` text path, reproduced).
pub(crate) type LayoutBox = ((i32, i32), (i32, i32));

/// The embedded font parsed for drawing text directly with `ab_glyph` (see [`draw_text`]).
fn face() -> Result<&'static ab_glyph::FontRef<'static>, PlotError> {
    static FACE: std::sync::OnceLock<Option<ab_glyph::FontRef<'static>>> =
        std::sync::OnceLock::new();
    FACE.get_or_init(|| ab_glyph::FontRef::try_from_slice(FONT_BYTES).ok())
        .as_ref()
        .ok_or(PlotError::Font)
}

/// The layout box of `text` at `size` pixels in the embedded font, the box plotters' own text
/// path (the `ab_glyph` feature, native builds only) gives: so a figure is laid out alike
/// natively and in a browser.
pub(crate) fn layout_box(size: f64, text: &str) -> Result<LayoutBox, PlotError> {
    use ab_glyph::{Font, ScaleFont};
    let font = face()?.as_scaled(size as f32);
    let mut width = 0f32;
    let mut prev = None;
    for c in text.chars() {
        let id = font.glyph_id(c);
        width += font.h_advance(id);
        if let Some(p) = prev {
            width += font.kern(p, id);
        }
        prev = Some(id);
    }
    Ok(((0, 0), (width as i32, (size / 1.24) as i32)))
}

/// Draws `text` at `size` pixels in the embedded font, handing each covered pixel (relative to
/// the text's origin) and its coverage in `(0, 1]` to `pixel`, glyph by glyph exactly as
/// plotters' `ab_glyph` text path places them. plotters draws no text into a bitmap in a
/// browser (its wasm32 font layer only measures text through the page), so the anti-aliased
/// backend draws through this there.
pub(crate) fn draw_text(
    size: f64,
    text: &str,
    mut pixel: impl FnMut(i32, i32, f32),
) -> Result<(), PlotError> {
    use ab_glyph::{Font, ScaleFont};
    let font = face()?.as_scaled(size as f32);
    let mut x_shift = 0f32;
    let mut prev = None;
    for c in text.chars() {
        let id = font.glyph_id(c);
        if let Some(p) = prev {
            x_shift += font.kern(p, id);
        }
        prev = Some(id);
        if let Some(outline) = font.outline_glyph(font.scaled_glyph(c)) {
            let bounds = outline.px_bounds();
            let dy = ((size as f32) / 2.0 + bounds.min.y) as i32;
            let dx = x_shift as i32;
            outline.draw(|x, y, coverage| pixel(x as i32 + dx, y as i32 + dy, coverage));
        }
        x_shift += font.h_advance(id);
    }
    Ok(())
}
