//! The anti-aliased raster backend: plotters draws, tiny-skia rasterises.
//!
//! plotters' own bitmap backend fills shapes without anti-aliasing (jagged disc edges, stair-step
//! traces). [`AaBackend`] implements plotters' `DrawingBackend` on a tiny-skia pixmap instead:
//! lines, paths, polygons and circles become anti-aliased paths, while
//!
//! - filled rectangles stay pixel-exact (maps are rasters of rectangles: their cells keep the
//!   exact palette colour, and their edges stay crisp),
//! - text keeps plotters' own glyph rendering with the embedded font (its coverage is blended
//!   pixel by pixel, as the bitmap backend does),
//! - one-pixel horizontal and vertical lines (axes, ticks, frames) land on whole pixels: a
//!   plotters coordinate names a pixel, so it is drawn through that pixel's centre.
//!
//! Every shape is clipped to the canvas (grown by its stroke) before it is rasterised, so no
//! coordinate handed to tiny-skia is far outside the picture.

use crate::PlotError;
use crate::clip::{ClipRect, circle_outline, clip_polygon, clip_polyline, disc_polygon};
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};
use tiny_skia::{
    Color, FillRule, LineCap, LineJoin, Paint, PathBuilder, Pixmap, PremultipliedColorU8, Stroke,
    Transform,
};

/// The error type of [`AaBackend`] (it never fails; plotters needs a type).
#[derive(Debug)]
pub(crate) struct AaError;

impl std::fmt::Display for AaError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("anti-aliased backend error")
    }
}

impl std::error::Error for AaError {}

/// A plotters backend drawing anti-aliased into a tiny-skia pixmap.
///
/// Consecutive strokes of one style, and consecutive fills of one colour, are gathered into one
/// path and rasterised together when anything else is drawn (or at `present` / drop): a
/// roadmap's thousands of edges and nodes cost two rasterisations instead of thousands. Within
/// such a batch, translucent shapes that overlap are painted once there, not once per shape.
pub(crate) struct AaBackend<'a> {
    pixmap: &'a mut Pixmap,
    batch: Option<Batch>,
    /// Text drawn by [`crate::font::draw_text`] rather than plotters' font layer: in a browser,
    /// where plotters draws no bitmap text (natively the two give the same pixels, tested).
    own_text: bool,
}

/// Shapes waiting to be rasterised together.
struct Batch {
    color: BackendColor,
    /// `None` for fills, else the stroke's width and cap.
    stroke: Option<(f64, LineCap)>,
    path: PathBuilder,
    pieces: usize,
}

impl Batch {
    fn takes(&self, color: BackendColor, stroke: Option<(f64, LineCap)>) -> bool {
        self.color.rgb == color.rgb
            && self.color.alpha == color.alpha
            && self.stroke == stroke
            && self.pieces < MAX_BATCH
    }
}

/// The most shapes gathered before they are rasterised (tiny-skia sorts a path's edges: huge
/// batches cost more than they save).
const MAX_BATCH: usize = 256;

/// Circles up to this radius (pixels) are drawn pixel by pixel, larger ones as paths.
const MAX_DIRECT_RADIUS: f64 = 64.0;

impl Drop for AaBackend<'_> {
    fn drop(&mut self) {
        self.flush();
    }
}

impl<'a> AaBackend<'a> {
    /// A backend drawing into `pixmap`.
    pub fn new(pixmap: &'a mut Pixmap) -> Self {
        Self {
            pixmap,
            batch: None,
            own_text: cfg!(target_arch = "wasm32"),
        }
    }

    /// The backend drawing its text through [`crate::font::draw_text`] (or plotters' font
    /// layer), whatever the target: for the test that the two agree.
    #[cfg(test)]
    pub(crate) fn with_own_text(mut self, own: bool) -> Self {
        self.own_text = own;
        self
    }

    /// Rasterises the gathered shapes.
    fn flush(&mut self) {
        let Some(batch) = self.batch.take() else {
            return;
        };
        let Some(path) = batch.path.finish() else {
            return;
        };
        let paint = paint(batch.color);
        match batch.stroke {
            None => self.pixmap.fill_path(
                &path,
                &paint,
                FillRule::Winding,
                Transform::identity(),
                None,
            ),
            Some((width, cap)) => {
                let stroke = Stroke {
                    width: width as f32,
                    line_cap: cap,
                    line_join: LineJoin::Round,
                    ..Stroke::default()
                };
                self.pixmap
                    .stroke_path(&path, &paint, &stroke, Transform::identity(), None);
            }
        }
    }

    /// The batch that takes shapes of `color` and `stroke`, flushing the current one if it
    /// does not.
    fn batch_for(&mut self, color: BackendColor, stroke: Option<(f64, LineCap)>) -> &mut Batch {
        if !self.batch.as_ref().is_some_and(|b| b.takes(color, stroke)) {
            self.flush();
        }
        self.batch.get_or_insert_with(|| Batch {
            color,
            stroke,
            path: PathBuilder::new(),
            pieces: 0,
        })
    }

    /// The canvas in pixel-centre coordinates, grown by `m` pixels.
    fn canvas(&self, m: f64) -> ClipRect {
        ClipRect {
            x0: -m,
            y0: -m,
            x1: self.pixmap.width() as f64 + m,
            y1: self.pixmap.height() as f64 + m,
        }
    }

    /// Blends `color` at `coverage` over pixel `(x, y)` (ignored outside the canvas).
    fn blend(&mut self, x: i32, y: i32, color: BackendColor) {
        let (w, h) = (self.pixmap.width() as i32, self.pixmap.height() as i32);
        if x < 0 || y < 0 || x >= w || y >= h {
            return;
        }
        let a = color.alpha.clamp(0.0, 1.0);
        if a <= 0.0 {
            return;
        }
        let i = (y as usize * w as usize + x as usize) * 4;
        let px = &mut self.pixmap.data_mut()[i..i + 4];
        let (r, g, b) = color.rgb;
        if a >= 1.0 {
            px.copy_from_slice(&[r, g, b, 255]);
            return;
        }
        // Source-over on premultiplied bytes.
        let keep = 1.0 - a;
        for (d, s) in px.iter_mut().zip([r, g, b, 255]) {
            *d = (s as f64 * a + *d as f64 * keep).round().clamp(0.0, 255.0) as u8;
        }
    }

    /// Fills the pixels `[x0, x1) × [y0, y1)` (clamped to the canvas).
    fn fill_pixels(&mut self, (x0, y0): (i32, i32), (x1, y1): (i32, i32), color: BackendColor) {
        self.flush();
        let (w, h) = (self.pixmap.width() as i32, self.pixmap.height() as i32);
        let (x0, x1) = (x0.clamp(0, w), x1.clamp(0, w));
        let (y0, y1) = (y0.clamp(0, h), y1.clamp(0, h));
        if x0 >= x1 || y0 >= y1 {
            return;
        }
        let (r, g, b) = color.rgb;
        if let (true, Some(px)) = (
            color.alpha >= 1.0,
            PremultipliedColorU8::from_rgba(r, g, b, 255),
        ) {
            let pixels = self.pixmap.pixels_mut();
            for y in y0..y1 {
                let row = y as usize * w as usize;
                pixels[row + x0 as usize..row + x1 as usize].fill(px);
            }
        } else {
            for y in y0..y1 {
                for x in x0..x1 {
                    self.blend(x, y, color);
                }
            }
        }
    }

    fn fill(&mut self, points: &[(f64, f64)], color: BackendColor) {
        if color.alpha <= 0.0 {
            return;
        }
        let mut points = clip_polygon(points, &self.canvas(2.0));
        if points.len() < 3 {
            return;
        }
        // One orientation for all, so that overlapping shapes of a batch add up, never cancel,
        // under the non-zero rule.
        if signed_area(&points) < 0.0 {
            points.reverse();
        }
        let batch = self.batch_for(color, None);
        batch.path.move_to(points[0].0 as f32, points[0].1 as f32);
        for p in &points[1..] {
            batch.path.line_to(p.0 as f32, p.1 as f32);
        }
        batch.path.close();
        batch.pieces += 1;
    }

    /// Draws a disc (or with `ring = Some(width)` a circle) of centre `c` and radius `r`
    /// straight into the pixels, each covered by how far inside the shape its centre lies (one
    /// pixel of blending at the edge): exact and far cheaper than a path for the many small
    /// markers and roadmap nodes.
    fn circle_directly(&mut self, c: (f64, f64), r: f64, ring: Option<f64>, color: BackendColor) {
        self.flush();
        if color.alpha <= 0.0 {
            return;
        }
        let reach = r + ring.unwrap_or(0.0) / 2.0 + 1.0;
        let (w, h) = (self.pixmap.width() as f64, self.pixmap.height() as f64);
        let x0 = (c.0 - reach).floor().max(0.0) as i32;
        let x1 = (c.0 + reach).ceil().min(w) as i32;
        let y0 = (c.1 - reach).floor().max(0.0) as i32;
        let y1 = (c.1 + reach).ceil().min(h) as i32;
        for y in y0..y1 {
            for x in x0..x1 {
                let d = (x as f64 + 0.5 - c.0).hypot(y as f64 + 0.5 - c.1);
                let inside = match ring {
                    None => r - d,
                    Some(width) => width / 2.0 - (d - r).abs(),
                };
                let coverage = (inside + 0.5).clamp(0.0, 1.0);
                if coverage > 0.0 {
                    let mut c = color;
                    c.alpha *= coverage;
                    self.blend(x, y, c);
                }
            }
        }
    }

    /// An anti-aliased line one pixel wide from `a` to `b` (pixel-centre coordinates, as
    /// [`center`] gives), by Wu's algorithm: along the major axis every pixel column (or row)
    /// gets the two pixels the line passes between, weighted by how near it passes. With
    /// `skip_start` the pixel at `a` is left alone (it ends the previous segment).
    fn wu_line(&mut self, a: (f64, f64), b: (f64, f64), color: BackendColor, skip_start: bool) {
        // Pixel i has its centre at i + 0.5: work in pixel indices.
        let (mut a, mut b) = ((a.0 - 0.5, a.1 - 0.5), (b.0 - 0.5, b.1 - 0.5));
        let steep = (b.1 - a.1).abs() > (b.0 - a.0).abs();
        if steep {
            a = (a.1, a.0);
            b = (b.1, b.0);
        }
        let mut skip = skip_start.then_some(a.0);
        if a.0 > b.0 {
            std::mem::swap(&mut a, &mut b);
        }
        let dx = b.0 - a.0;
        let gradient = if dx > 0.0 { (b.1 - a.1) / dx } else { 0.0 };
        let (start, end) = (a.0.ceil() as i64, b.0.floor() as i64);
        for x in start..=end {
            if skip.is_some_and(|s| (s - x as f64).abs() < 1e-9) {
                skip = None;
                continue;
            }
            let y = a.1 + gradient * (x as f64 - a.0);
            let yi = y.floor();
            let f = y - yi;
            for (yy, cover) in [(yi as i64, 1.0 - f), (yi as i64 + 1, f)] {
                if cover <= 0.0 {
                    continue;
                }
                let (px, py) = if steep { (yy, x) } else { (x, yy) };
                let (px, py) = (
                    px.clamp(-1, i32::MAX as i64) as i32,
                    py.clamp(-1, i32::MAX as i64) as i32,
                );
                let mut c = color;
                c.alpha *= cover;
                self.blend(px, py, c);
            }
        }
    }

    /// Draws a horizontal or vertical line between pixels `from` and `to` (both included),
    /// `width` pixels across, on whole pixels; `false` (nothing drawn) for any other line.
    fn axis_line(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        width: u32,
        color: BackendColor,
    ) -> bool {
        if from.0 != to.0 && from.1 != to.1 {
            return false;
        }
        let w = width.min(i32::MAX as u32) as i32;
        let lo = |v: i32| v.saturating_sub(w / 2);
        let hi = |v: i32| lo(v).saturating_add(w);
        let (x0, x1) = (from.0.min(to.0), from.0.max(to.0));
        let (y0, y1) = (from.1.min(to.1), from.1.max(to.1));
        if y0 == y1 {
            self.fill_pixels((x0, lo(y0)), (x1.saturating_add(1), hi(y0)), color);
        } else {
            self.fill_pixels((lo(x0), y0), (hi(x0), y1.saturating_add(1)), color);
        }
        true
    }

    fn stroke(&mut self, points: &[(f64, f64)], color: BackendColor, width: u32, cap: LineCap) {
        if width == 0 || color.alpha <= 0.0 {
            return;
        }
        // A stroke wider than twice the canvas's diagonal covers as much of it as any wider one.
        let (w, h) = (self.pixmap.width() as f64, self.pixmap.height() as f64);
        let width = (width as f64).min(2.0 * w.hypot(h) + 4.0);
        let canvas = self.canvas(width + 2.0);
        if width <= 1.0 {
            // One-pixel lines (roadmap edges by the thousand): Wu's algorithm, straight into
            // the pixels; each joint pixel of a polyline is painted once.
            self.flush();
            for piece in clip_polyline(points, &canvas) {
                for (k, w) in piece.windows(2).enumerate() {
                    self.wu_line(w[0], w[1], color, k > 0);
                }
            }
            return;
        }
        let batch = self.batch_for(color, Some((width, cap)));
        for piece in clip_polyline(points, &canvas) {
            if piece.len() < 2 {
                continue;
            }
            batch.path.move_to(piece[0].0 as f32, piece[0].1 as f32);
            for p in &piece[1..] {
                batch.path.line_to(p.0 as f32, p.1 as f32);
            }
            batch.pieces += 1;
        }
    }
}

/// The centre of pixel `p`.
fn center(p: BackendCoord) -> (f64, f64) {
    (p.0 as f64 + 0.5, p.1 as f64 + 0.5)
}

fn paint(color: BackendColor) -> Paint<'static> {
    let (r, g, b) = color.rgb;
    let a = (color.alpha.clamp(0.0, 1.0) * 255.0).round() as u8;
    let mut paint = Paint::default();
    paint.set_color(Color::from_rgba8(r, g, b, a));
    paint.anti_alias = true;
    paint
}

/// Twice the signed area of a polygon (shoelace).
fn signed_area(points: &[(f64, f64)]) -> f64 {
    let n = points.len();
    (0..n)
        .map(|i| {
            let (a, b) = (points[i], points[(i + 1) % n]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum()
}

impl DrawingBackend for AaBackend<'_> {
    type ErrorType = AaError;

    fn get_size(&self) -> (u32, u32) {
        (self.pixmap.width(), self.pixmap.height())
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<AaError>> {
        Ok(())
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<AaError>> {
        self.flush();
        Ok(())
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<AaError>> {
        self.flush();
        self.blend(point.0, point.1, color);
        Ok(())
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<AaError>> {
        let (color, width) = (style.color(), style.stroke_width());
        if from == to {
            let half = width as i32 / 2;
            let lo = (from.0.saturating_sub(half), from.1.saturating_sub(half));
            let w = width.max(1) as i32;
            self.fill_pixels(lo, (lo.0.saturating_add(w), lo.1.saturating_add(w)), color);
            return Ok(());
        }
        if self.axis_line(from, to, width, color) {
            return Ok(());
        }
        // Square caps: a line covers both its end pixels, as plotters' bitmap lines do.
        self.stroke(&[center(from), center(to)], color, width, LineCap::Square);
        Ok(())
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<AaError>> {
        let (x0, x1) = (
            upper_left.0.min(bottom_right.0),
            upper_left.0.max(bottom_right.0),
        );
        let (y0, y1) = (
            upper_left.1.min(bottom_right.1),
            upper_left.1.max(bottom_right.1),
        );
        let color = style.color();
        if fill {
            // As plotters' bitmap backend: the bottom-right corner is exclusive.
            self.fill_pixels((x0, y0), (x1, y1), color);
        } else {
            let w = style.stroke_width();
            for (a, b) in [
                ((x0, y0), (x1, y0)),
                ((x1, y0), (x1, y1)),
                ((x1, y1), (x0, y1)),
                ((x0, y1), (x0, y0)),
            ] {
                self.axis_line(a, b, w, color);
            }
        }
        Ok(())
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<AaError>> {
        let path: Vec<BackendCoord> = path.into_iter().collect();
        let (color, width) = (style.color(), style.stroke_width());
        if let [from, to] = path[..]
            && from != to
            && self.axis_line(from, to, width, color)
        {
            return Ok(());
        }
        let points: Vec<(f64, f64)> = path.into_iter().map(center).collect();
        self.stroke(&points, color, width, LineCap::Round);
        Ok(())
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center_px: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<AaError>> {
        let (c, color) = (center(center_px), style.color());
        // plotters' bitmap circles reach the pixels whose centres lie within the radius: the
        // same extent, anti-aliased, is half a pixel more.
        let r = radius as f64 + 0.5;
        let width = style.stroke_width() as f64;
        if r <= MAX_DIRECT_RADIUS {
            self.circle_directly(c, r, (!fill).then_some(width), color);
            return Ok(());
        }
        let canvas = self.canvas(width + 2.0);
        if fill {
            let pts = disc_polygon(c, r, &canvas, 1.0);
            self.fill(&pts, color);
        } else {
            for piece in circle_outline(c, r, &canvas, 1.0) {
                self.stroke(&piece, color, style.stroke_width(), LineCap::Round);
            }
        }
        Ok(())
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<AaError>> {
        let points: Vec<(f64, f64)> = vert.into_iter().map(center).collect();
        self.fill(&points, style.color());
        Ok(())
    }

    /// plotters' own text drawing (anchor, rotation, clipping to the canvas), with the glyphs
    /// from [`crate::font`] when `own_text` is set.
    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<AaError>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let font_error = |e: PlotError| DrawingErrorKind::FontError(Box::new(e));
        let ((min_x, min_y), (max_x, max_y)) = if self.own_text {
            crate::font::layout_box(style.size(), text).map_err(font_error)?
        } else {
            style
                .layout_box(text)
                .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?
        };
        let (width, height) = (max_x - min_x, max_y - min_y);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0,
            HPos::Right => -width,
            HPos::Center => -width / 2,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0,
            VPos::Center => -height / 2,
            VPos::Bottom => -height,
        };
        let trans = style.transform();
        let (w, h) = self.get_size();
        let own = self.own_text;
        self.flush();
        let mut put = |x: i32, y: i32, c: BackendColor| {
            let (x, y) = trans.transform(x + dx - min_x, y + dy - min_y);
            let (x, y) = (pos.0 + x, pos.1 + y);
            if x >= 0 && x < w as i32 && y >= 0 && y < h as i32 {
                self.blend(x, y, c);
            }
        };
        if own {
            crate::font::draw_text(style.size(), text, |x, y, a| {
                put(x, y, color.mix(f64::from(a)))
            })
            .map_err(font_error)
        } else {
            match style.draw(text, (0, 0), |x, y, c| {
                put(x, y, c);
                Ok::<(), AaError>(())
            }) {
                Ok(drawn) => drawn.map_err(DrawingErrorKind::DrawingError),
                Err(e) => Err(DrawingErrorKind::FontError(Box::new(e))),
            }
        }
    }

    /// The text's size from the layout [`Self::draw_text`] uses.
    fn estimate_text_size<TStyle: BackendTextStyle>(
        &self,
        text: &str,
        style: &TStyle,
    ) -> Result<(u32, u32), DrawingErrorKind<AaError>> {
        let ((x0, y0), (x1, y1)) = if self.own_text {
            crate::font::layout_box(style.size(), text)
                .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?
        } else {
            style
                .layout_box(text)
                .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?
        };
        Ok(((x1 - x0) as u32, (y1 - y0) as u32))
    }
}

/// The RGB bytes of an opaque pixmap.
pub(crate) fn rgb_bytes(pixmap: &Pixmap) -> Vec<u8> {
    let mut out = vec![0u8; pixmap.width() as usize * pixmap.height() as usize * 3];
    for (o, px) in out.chunks_exact_mut(3).zip(pixmap.data().chunks_exact(4)) {
        o.copy_from_slice(&px[..3]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::drawing::IntoDrawingArea;
    use plotters::element::{Circle, PathElement, Polygon, Rectangle};
    use plotters::style::{Color as _, RGBColor, ShapeStyle};

    fn canvas(
        f: impl FnOnce(&plotters::drawing::DrawingArea<AaBackend<'_>, plotters::coord::Shift>),
    ) -> Pixmap {
        let mut pixmap = Pixmap::new(60, 40).expect("pixmap");
        {
            let root = AaBackend::new(&mut pixmap).into_drawing_area();
            root.fill(&RGBColor(255, 255, 255)).expect("fill");
            f(&root);
        }
        pixmap
    }

    fn at(p: &Pixmap, x: u32, y: u32) -> [u8; 3] {
        let i = (y * p.width() + x) as usize * 4;
        [p.data()[i], p.data()[i + 1], p.data()[i + 2]]
    }

    const RED: RGBColor = RGBColor(200, 0, 0);

    #[test]
    fn rectangles_are_pixel_exact() {
        let p = canvas(|root| {
            root.draw(&Rectangle::new([(10, 5), (20, 15)], RED.filled()))
                .expect("rect");
        });
        assert_eq!(at(&p, 10, 5), [200, 0, 0]);
        assert_eq!(at(&p, 19, 14), [200, 0, 0]);
        // The bottom-right corner is exclusive, as in plotters' bitmap backend.
        assert_eq!(at(&p, 20, 10), [255, 255, 255]);
        assert_eq!(at(&p, 15, 15), [255, 255, 255]);
        assert_eq!(at(&p, 9, 10), [255, 255, 255]);
    }

    #[test]
    fn one_pixel_axis_lines_land_on_whole_pixels() {
        let p = canvas(|root| {
            root.draw(&PathElement::new(
                vec![(5, 10), (50, 10)],
                ShapeStyle::from(&RED),
            ))
            .expect("line");
            root.draw(&Rectangle::new(
                [(30, 20), (40, 30)],
                ShapeStyle::from(&RED),
            ))
            .expect("frame");
        });
        for x in [5, 20, 50] {
            assert_eq!(at(&p, x, 10), [200, 0, 0], "x = {x}");
        }
        assert_eq!(at(&p, 20, 9), [255, 255, 255]);
        assert_eq!(at(&p, 20, 11), [255, 255, 255]);
        for (x, y) in [(30, 20), (40, 30), (35, 20), (30, 25), (40, 25)] {
            assert_eq!(at(&p, x, y), [200, 0, 0], "({x}, {y})");
        }
        assert_eq!(at(&p, 35, 25), [255, 255, 255]);
    }

    #[test]
    fn disc_edges_blend_and_interiors_stay_exact() {
        let p = canvas(|root| {
            root.draw(&Circle::new((30, 20), 12, RED.filled()))
                .expect("disc");
        });
        assert_eq!(at(&p, 30, 20), [200, 0, 0]);
        assert_eq!(at(&p, 30, 12), [200, 0, 0]);
        assert_eq!(at(&p, 30, 2), [255, 255, 255]);
        // Along the rim some pixels are partly covered: neither colour.
        let blended = (0..60)
            .flat_map(|x| (0..40).map(move |y| (x, y)))
            .filter(|&(x, y)| {
                let c = at(&p, x, y);
                c != [200, 0, 0] && c != [255, 255, 255]
            })
            .count();
        assert!(blended > 30, "{blended} blended pixels");
    }

    #[test]
    fn huge_shapes_are_clipped_not_dropped() {
        // plotters clamps element vertices to the drawing area; the backend itself must also
        // cope with coordinates, radii and widths far beyond the canvas.
        let white = RGBColor(255, 255, 255).to_backend_color();
        let red = RED.to_backend_color();
        let mut pixmap = Pixmap::new(60, 40).expect("pixmap");
        let mut b = AaBackend::new(&mut pixmap);
        b.draw_rect((0, 0), (60, 40), &white, true).expect("fill");
        // A triangle with vertices a billion pixels away covers the canvas.
        b.fill_polygon(
            [
                (-1_000_000_000, -1_000_000_000),
                (2_000_000_000, 0),
                (0, 2_000_000_000),
            ],
            &red,
        )
        .expect("polygon");
        b.present().expect("present");
        assert_eq!(at(b.pixmap, 0, 0), [200, 0, 0]);
        assert_eq!(at(b.pixmap, 59, 39), [200, 0, 0]);
        b.draw_rect((0, 0), (60, 40), &white, true).expect("fill");
        // A line from far left to far right, 3 px wide, and a disc whose top edge is at row 10.
        let wide = ShapeStyle::from(&RED).stroke_width(3);
        b.draw_path([(-2_000_000_000, 30), (2_000_000_000, 30)], &wide)
            .expect("line");
        b.draw_circle((30, 2_000_000_000), 1_999_999_990, &red, true)
            .expect("disc");
        b.present().expect("present");
        assert_eq!(at(b.pixmap, 0, 30), [200, 0, 0]);
        assert_eq!(at(b.pixmap, 59, 31), [200, 0, 0]);
        assert_eq!(at(b.pixmap, 30, 5), [255, 255, 255]);
        assert_eq!(at(b.pixmap, 30, 15), [200, 0, 0]);
        // A stroke billions of pixels wide covers everything.
        b.draw_rect((0, 0), (60, 40), &white, true).expect("fill");
        let huge = ShapeStyle::from(&RED).stroke_width(u32::MAX);
        b.draw_line((30, -5), (30, 100), &huge).expect("line");
        b.present().expect("present");
        assert_eq!(at(b.pixmap, 0, 0), [200, 0, 0]);
        assert_eq!(at(b.pixmap, 59, 39), [200, 0, 0]);
    }

    #[test]
    fn one_pixel_diagonals_blend_between_pixels_and_joints_are_painted_once() {
        let blue = RGBColor(0, 0, 200);
        let p = canvas(|root| {
            // A shallow line: from (5, 10) to (45, 20), a quarter pixel down per column.
            root.draw(&PathElement::new(
                vec![(5, 10), (45, 20)],
                ShapeStyle::from(&blue),
            ))
            .expect("line");
            // A translucent polyline with a joint at (30, 30).
            root.draw(&PathElement::new(
                vec![(10, 30), (30, 30), (50, 35)],
                ShapeStyle::from(&RED.mix(0.5)),
            ))
            .expect("polyline");
        });
        // Whole pixels where the line passes through a centre, split between two elsewhere.
        assert_eq!(at(&p, 5, 10), [0, 0, 200]);
        assert_eq!(at(&p, 25, 15), [0, 0, 200]);
        let (a, b) = (at(&p, 7, 10), at(&p, 7, 11)); // y = 10.5 at x = 7
        assert!(
            a[0] > 100 && a[0] < 155 && b[0] > 100 && b[0] < 155,
            "{a:?} {b:?}"
        );
        // The joint is no darker than the rest of the line.
        assert_eq!(at(&p, 30, 30), at(&p, 20, 30));
    }

    #[test]
    fn batched_shapes_keep_their_order() {
        let blue = RGBColor(0, 0, 200);
        let square = |x: i32| vec![(x, 5), (x + 20, 5), (x + 20, 25), (x, 25)];
        let p = canvas(|root| {
            root.draw(&Polygon::new(square(5), RED.filled()))
                .expect("square");
            root.draw(&PathElement::new(
                vec![(0, 15), (59, 16)],
                ShapeStyle::from(&blue).stroke_width(3),
            ))
            .expect("line");
            root.draw(&Polygon::new(square(30), RED.filled()))
                .expect("square");
            // Two translucent squares of one colour overlap: painted once there.
            root.draw(&Polygon::new(
                vec![(5, 30), (25, 30), (25, 38), (5, 38)],
                RED.mix(0.5).filled(),
            ))
            .expect("square");
            root.draw(&Polygon::new(
                vec![(15, 30), (35, 30), (35, 38), (15, 38)],
                RED.mix(0.5).filled(),
            ))
            .expect("square");
        });
        assert_eq!(
            at(&p, 15, 15),
            [0, 0, 200],
            "the line is over the first square"
        );
        assert_eq!(
            at(&p, 40, 15),
            [200, 0, 0],
            "the second square is over the line"
        );
        assert_eq!(at(&p, 20, 34), at(&p, 10, 34));
        assert_ne!(at(&p, 10, 34), [255, 255, 255]);
    }

    /// The text the backend draws itself (in a browser, where plotters draws no bitmap text)
    /// is plotters' own text natively, pixel for pixel: a C-space figure (title, tick labels,
    /// the rotated axis names, the legend) drawn both ways is the same picture, and a line of
    /// text on its own covers pixels.
    #[test]
    fn own_text_is_plotters_text() {
        use crate::render::Figure as _;
        use cspace_collision::{Circle as Disc, Exact, Obstacle, World};
        crate::font::ensure_font().expect("font registered");
        let arm = cspace_arm::PlanarArm::new(nalgebra::Point2::new(0.5, 0.5), vec![0.25, 0.25])
            .expect("arm");
        let disc = Disc::new(nalgebra::Point2::new(0.85, 0.5), 0.1).expect("disc");
        let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
        let request = cspace_map::MapRequest::new(64).progress(cspace_map::Progress::Hidden);
        let map = cspace_map::build_map(&exact, &request).expect("map");
        let figure = crate::CspaceFigure::new(&map)
            .and_then(|f| f.with_configuration(&[2.0, 1.0]))
            .expect("figure");
        let draw = |own: bool| {
            let mut pixmap = Pixmap::new(400, 400).expect("pixmap");
            {
                let root = AaBackend::new(&mut pixmap)
                    .with_own_text(own)
                    .into_drawing_area();
                root.fill(&crate::palette::BACKGROUND).expect("fill");
                figure
                    .draw(&root, crate::layout::Panel::full(400, 400))
                    .expect("drawn");
                root.present().expect("presented");
            }
            pixmap
        };
        let (ours, theirs) = (draw(true), draw(false));
        assert!(ours.data() == theirs.data(), "the figures' text differs");
        let text = canvas(|root| {
            root.draw_text("θ1 = 2.0", &crate::layout::font(14.0), (2, 10))
                .expect("text");
        });
        let inked = (0..text.height())
            .flat_map(|y| (0..text.width()).map(move |x| (x, y)))
            .filter(|&(x, y)| at(&text, x, y) != [255, 255, 255])
            .count();
        assert!(inked > 40, "{inked} pixels of text");
    }
}
