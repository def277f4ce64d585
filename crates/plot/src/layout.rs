//! Where things go on the canvas: panels, their plotting rectangles, and the data → pixel map.
//!
//! Every figure is laid out by hand with fixed pixel sizes (title strip, label areas, legend
//! strip), and plotters' chart is then built with exactly those margins. So the map from data to
//! pixels is known without rendering: [`PlotFrame::to_pixel`] reproduces plotters' own mapping
//! (tested against it), which lets tests find the pixel where a piece of geometry must appear.

use crate::font::FAMILY;
use crate::{PlotError, palette};
use nalgebra::Point2;
use plotters::chart::ChartBuilder;
use plotters::coord::Shift;
use plotters::drawing::DrawingArea;
use plotters::element::{Circle as Dot, Cross, PathElement, Rectangle, Text};
use plotters::prelude::DrawingBackend;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, IntoFont, RGBColor, ShapeStyle, TextStyle};

/// The rectangle of the plane a figure shows, in metres: `min` is the lower-left corner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorkspaceRect {
    /// Lower-left corner.
    pub min: Point2<f64>,
    /// Upper-right corner.
    pub max: Point2<f64>,
}

impl WorkspaceRect {
    /// The rectangle from `min` to `max`; fails unless both are finite and `min < max` on both
    /// axes.
    pub fn new(min: Point2<f64>, max: Point2<f64>) -> Result<Self, PlotError> {
        let finite = min.iter().chain(max.iter()).all(|v| v.is_finite());
        if !finite || min.x >= max.x || min.y >= max.y {
            return Err(PlotError::BadRect {
                min: (min.x, min.y),
                max: (max.x, max.y),
            });
        }
        Ok(Self { min, max })
    }

    /// Width, metres.
    pub fn width(&self) -> f64 {
        self.max.x - self.min.x
    }

    /// Height, metres.
    pub fn height(&self) -> f64 {
        self.max.y - self.min.y
    }
}

/// Height of the title strip at the top of a panel, pixels.
pub const TITLE_HEIGHT: i32 = 30;
/// Space below the plot for tick labels and the x-axis description, pixels.
pub const X_LABEL_AREA: i32 = 40;
/// Space left of the plot for tick labels and the y-axis description, pixels.
pub const Y_LABEL_AREA: i32 = 56;
/// Outer margin on the right and bottom, pixels.
pub const MARGIN: i32 = 10;
/// Outer margin on the left (the rotated y-axis description sits against it), pixels.
pub const LEFT_MARGIN: i32 = 8;
/// Height of one row of the legend strip, pixels.
pub const LEGEND_ROW: i32 = 18;

pub(crate) const TITLE_SIZE: f64 = 16.0;
/// Font size of axis descriptions, pixels.
pub const LABEL_SIZE: f64 = 14.0;
/// Font size of tick labels, pixels.
pub const TICK_SIZE: f64 = 12.0;
/// Font size of legend entries, pixels.
pub const LEGEND_SIZE: f64 = 12.0;

/// A rectangle of the canvas, in pixels: `x, y` is its top-left corner.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Panel {
    /// Left edge.
    pub x: i32,
    /// Top edge.
    pub y: i32,
    /// Width.
    pub width: i32,
    /// Height.
    pub height: i32,
}

impl Panel {
    /// The whole canvas of the given size.
    pub fn full(width: u32, height: u32) -> Self {
        Self {
            x: 0,
            y: 0,
            width: width as i32,
            height: height as i32,
        }
    }

    /// `count` panels of equal width side by side across the canvas.
    pub fn columns(width: u32, height: u32, count: usize) -> Vec<Panel> {
        let count = count.max(1) as i32;
        let w = width as i32 / count;
        (0..count)
            .map(|i| Panel {
                x: i * w,
                y: 0,
                width: if i == count - 1 {
                    width as i32 - i * w
                } else {
                    w
                },
                height: height as i32,
            })
            .collect()
    }
}

/// The plotting rectangle of one panel and the data ranges it shows: the map from data
/// coordinates to canvas pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlotFrame {
    /// Data range shown horizontally, left to right.
    pub x_range: (f64, f64),
    /// Data range shown vertically, bottom to top.
    pub y_range: (f64, f64),
    /// First pixel column of the plotting rectangle.
    pub left: i32,
    /// One past the last pixel column.
    pub right: i32,
    /// First pixel row (top).
    pub top: i32,
    /// One past the last pixel row (bottom).
    pub bottom: i32,
}

impl PlotFrame {
    /// The canvas pixel `(column, row)` where data point `p` is drawn (plotters' own rounding).
    pub fn to_pixel(&self, p: Point2<f64>) -> (i32, i32) {
        (
            map_axis(p.x, self.x_range, (self.left, self.right - 1)),
            map_axis(p.y, self.y_range, (self.bottom - 1, self.top)),
        )
    }

    /// The data point at the centre of canvas pixel `(column, row)`; the inverse of
    /// [`to_pixel`](Self::to_pixel) up to rounding.
    pub fn to_data(&self, column: i32, row: i32) -> Point2<f64> {
        // In f64: a frame's fields are public, and any i32 difference may overflow.
        let (left, right, top, bottom) = (
            self.left as f64,
            self.right as f64,
            self.top as f64,
            self.bottom as f64,
        );
        let fx = (column as f64 - left) / (right - 1.0 - left).max(1.0);
        let fy = (bottom - 1.0 - row as f64) / (bottom - 1.0 - top).max(1.0);
        Point2::new(
            self.x_range.0 + fx * (self.x_range.1 - self.x_range.0),
            self.y_range.0 + fy * (self.y_range.1 - self.y_range.0),
        )
    }

    /// Pixels per data unit horizontally.
    pub fn x_scale(&self) -> f64 {
        (self.right as f64 - 1.0 - self.left as f64) / (self.x_range.1 - self.x_range.0)
    }

    /// Whether canvas pixel `(column, row)` lies inside the plotting rectangle.
    pub fn contains_pixel(&self, column: i32, row: i32) -> bool {
        column >= self.left && column < self.right && row >= self.top && row < self.bottom
    }
}

/// plotters' numeric axis map (`Ranged::map` for `f64`), saturating where plotters' would
/// overflow.
fn map_axis(v: f64, range: (f64, f64), limit: (i32, i32)) -> i32 {
    if range.1 == range.0 {
        return limit.1.saturating_sub(limit.0) / 2;
    }
    let logic = (v - range.0) / (range.1 - range.0);
    let actual = limit.1.saturating_sub(limit.0);
    if actual == 0 {
        return limit.1;
    }
    if logic.is_infinite() {
        return if logic.is_sign_positive() {
            limit.1
        } else {
            limit.0
        };
    }
    // `as` saturates from f64.
    if actual > 0 {
        limit
            .0
            .saturating_add((actual as f64 * logic + 1e-3).floor() as i32)
    } else {
        limit
            .0
            .saturating_add((actual as f64 * logic - 1e-3).ceil() as i32)
    }
}

/// Lays out one panel: a title strip on top, a legend strip of `legend_rows` rows at the
/// bottom, label areas left and below, and the plotting rectangle in between; with
/// `equal_aspect` the rectangle is shrunk (and centred) so one data unit has the same length on
/// both axes.
pub fn layout(
    panel: Panel,
    x_range: (f64, f64),
    y_range: (f64, f64),
    equal_aspect: bool,
    legend_rows: usize,
) -> PlotFrame {
    let legend = legend_height(legend_rows);
    let mut left = panel.x + LEFT_MARGIN + Y_LABEL_AREA;
    let mut right = panel.x + panel.width - MARGIN;
    let mut top = panel.y + TITLE_HEIGHT;
    let mut bottom = panel.y + panel.height - MARGIN - legend - X_LABEL_AREA;
    if right <= left + 2 {
        right = left + 2;
    }
    if bottom <= top + 2 {
        bottom = top + 2;
    }
    if equal_aspect {
        let (aw, ah) = ((right - left) as f64, (bottom - top) as f64);
        let (dx, dy) = (x_range.1 - x_range.0, y_range.1 - y_range.0);
        if dx > 0.0 && dy > 0.0 && dx.is_finite() && dy.is_finite() {
            // Scale by the larger extent first: pixels per unit may overflow (extents of
            // 1e-300 m), the ratio of the extents may not.
            let m = dx.max(dy);
            let (dx, dy) = (dx / m, dy / m);
            let s = (aw / dx).min(ah / dy);
            let w = ((dx * s).round()).clamp(2.0, aw) as i32;
            let h = ((dy * s).round()).clamp(2.0, ah) as i32;
            left += (right - left - w) / 2;
            top += (bottom - top - h) / 2;
            right = left + w;
            bottom = top + h;
        }
    }
    PlotFrame {
        x_range,
        y_range,
        left,
        right,
        top,
        bottom,
    }
}

pub(crate) fn legend_height(rows: usize) -> i32 {
    if rows == 0 {
        0
    } else {
        rows as i32 * LEGEND_ROW + 4
    }
}

/// A chart builder on `root` whose plotting area is exactly `frame`'s rectangle.
pub fn chart_builder<'a, 'b, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    frame: &PlotFrame,
) -> ChartBuilder<'a, 'b, DB> {
    let (w, h) = root.dim_in_pixel();
    let mut builder = ChartBuilder::on(root);
    builder
        .margin_left((frame.left - Y_LABEL_AREA).max(0))
        .margin_top(frame.top.max(0))
        .margin_right((w as i32 - frame.right).max(0))
        .margin_bottom((h as i32 - frame.bottom - X_LABEL_AREA).max(0))
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA);
    builder
}

/// The embedded font at `size` pixels, in the text colour.
pub fn font(size: f64) -> TextStyle<'static> {
    (FAMILY, size).into_font().color(&palette::TEXT)
}

/// A plotters drawing error as a [`PlotError::Draw`].
pub fn draw_err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Draw(e.to_string())
}

/// Draws `title` centred in the panel's title strip, shrinking the font until it fits.
pub fn draw_title<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panel: Panel,
    title: &str,
) -> Result<(), PlotError> {
    let available = (panel.width - 8).max(10);
    let cx = panel.x + panel.width / 2;
    let one_line = fitting_size(title, available, TITLE_SIZE, 12.0)?;
    let lines: Vec<(String, f64, i32)> = match (one_line, split_title(title)) {
        (Some(_), _) | (None, None) => vec![(
            title.to_string(),
            one_line.unwrap_or(8.0),
            panel.y + TITLE_HEIGHT / 2,
        )],
        (None, Some((first, second))) => {
            let size = fitting_size(&first, available, 13.0, 8.0)?
                .unwrap_or(8.0)
                .min(fitting_size(&second, available, 13.0, 8.0)?.unwrap_or(8.0));
            vec![
                (first, size, panel.y + TITLE_HEIGHT / 4 + 1),
                (second, size, panel.y + 3 * TITLE_HEIGHT / 4),
            ]
        }
    };
    for (text, size, y) in lines {
        let style = font(size).pos(Pos::new(HPos::Center, VPos::Center));
        root.draw(&Text::new(text, (cx, y), style))
            .map_err(draw_err)?;
    }
    Ok(())
}

/// The largest font size from `max` down to `min` (whole pixels) at which `text` fits in
/// `available` pixels, or `None`.
fn fitting_size(text: &str, available: i32, max: f64, min: f64) -> Result<Option<f64>, PlotError> {
    let mut size = max;
    while size >= min {
        if text_width(text, size)? <= available {
            return Ok(Some(size));
        }
        size -= 1.0;
    }
    Ok(None)
}

/// Splits a long title into two lines at the space nearest its middle (after a colon or
/// before " at " when there is one near).
pub(crate) fn split_title(title: &str) -> Option<(String, String)> {
    let chars: Vec<char> = title.chars().collect();
    let mid = chars.len() / 2;
    // A space after a comma or colon, or before "at" or "(", is a good break.
    let good = |i: usize| {
        (i > 0 && matches!(chars[i - 1], ',' | ':'))
            || chars.get(i + 1) == Some(&'(')
            || chars[i + 1..].starts_with(&['a', 't', ' '])
    };
    let spaces = || chars.iter().enumerate().filter(|(_, c)| **c == ' ');
    let best = spaces()
        .filter(|(i, _)| good(*i))
        .min_by_key(|(i, _)| i.abs_diff(mid))
        .filter(|(i, _)| i.abs_diff(mid) <= chars.len() / 4)
        .or_else(|| spaces().min_by_key(|(i, _)| i.abs_diff(mid)))?
        .0;
    let first: String = chars[..best].iter().collect();
    let second: String = chars[best + 1..].iter().collect();
    Some((first, second))
}

/// How a legend entry shows its colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mark {
    /// A filled square.
    Fill(RGBColor),
    /// A thick line.
    Line(RGBColor),
    /// A circle outline.
    Ring(RGBColor),
    /// A square outline.
    Box(RGBColor),
    /// A filled dot.
    Dot(RGBColor),
    /// An X.
    Cross(RGBColor),
}

const SWATCH: i32 = 14;
const ENTRY_GAP: i32 = 14;

/// The width of `text` in pixels at `size`, from the embedded font's metrics.
pub fn text_width(text: &str, size: f64) -> Result<i32, PlotError> {
    // The layout plotters' own text path gives (natively), computed from the font directly so
    // that a browser, whose plotters would measure the page's fonts instead, lays figures out
    // alike.
    let ((x0, _), (x1, _)) = crate::font::layout_box(size, text)?;
    Ok(x1 - x0)
}

fn entry_width(label: &str) -> Result<i32, PlotError> {
    Ok(SWATCH + 4 + text_width(label, LEGEND_SIZE)? + ENTRY_GAP)
}

/// How many rows the legend needs in a panel of this width (estimated from the font).
pub fn legend_rows(panel: Panel, entries: &[(String, Mark)]) -> Result<usize, PlotError> {
    if entries.is_empty() {
        return Ok(0);
    }
    let available = panel.width - 2 * MARGIN;
    let mut rows = 1;
    let mut x = 0;
    for (label, _) in entries {
        let w = entry_width(label)?;
        if x > 0 && x + w > available {
            rows += 1;
            x = 0;
        }
        x += w;
    }
    Ok(rows)
}

/// Draws the legend strip at the bottom of the panel.
pub fn draw_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panel: Panel,
    entries: &[(String, Mark)],
) -> Result<(), PlotError> {
    let rows = legend_rows(panel, entries)?;
    if rows == 0 {
        return Ok(());
    }
    let available = panel.width - 2 * MARGIN;
    let top = panel.y + panel.height - MARGIN - legend_height(rows) + 2;
    let mut row = 0;
    let mut x = 0;
    for (label, mark) in entries {
        let w = entry_width(label)?;
        if x > 0 && x + w > available {
            row += 1;
            x = 0;
        }
        let sx = panel.x + MARGIN + x;
        let cy = top + row * LEGEND_ROW + LEGEND_ROW / 2;
        let h = SWATCH / 2;
        match *mark {
            Mark::Fill(c) => root
                .draw(&Rectangle::new(
                    [(sx, cy - h + 1), (sx + SWATCH, cy + h - 1)],
                    c.filled(),
                ))
                .and_then(|_| {
                    root.draw(&Rectangle::new(
                        [(sx, cy - h + 1), (sx + SWATCH, cy + h - 1)],
                        ShapeStyle::from(&palette::TEXT).stroke_width(1),
                    ))
                }),
            Mark::Line(c) => root.draw(&PathElement::new(
                vec![(sx, cy), (sx + SWATCH, cy)],
                ShapeStyle::from(&c).stroke_width(3),
            )),
            Mark::Ring(c) => root.draw(&Dot::new(
                (sx + h, cy),
                h - 1,
                ShapeStyle::from(&c).stroke_width(2),
            )),
            Mark::Box(c) => root.draw(&Rectangle::new(
                [(sx + 1, cy - h + 2), (sx + SWATCH - 1, cy + h - 2)],
                ShapeStyle::from(&c).stroke_width(2),
            )),
            Mark::Dot(c) => root.draw(&Dot::new((sx + h, cy), h - 2, c.filled())),
            Mark::Cross(c) => root.draw(&Cross::new(
                (sx + h, cy),
                h - 2,
                ShapeStyle::from(&c).stroke_width(2),
            )),
        }
        .map_err(draw_err)?;
        root.draw(&Text::new(
            label.clone(),
            (sx + SWATCH + 4, cy),
            font(LEGEND_SIZE).pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(draw_err)?;
        x += w;
    }
    Ok(())
}

/// Tick labels for an angle axis: multiples of π/2 for a full turn `[0, 2π]`.
pub(crate) fn angle_label(v: f64) -> String {
    let halves = v / std::f64::consts::FRAC_PI_2;
    let k = halves.round();
    if (halves - k).abs() > 1e-9 {
        return format!("{v:.2}");
    }
    match k as i64 {
        0 => "0".to_string(),
        1 => "π/2".to_string(),
        2 => "π".to_string(),
        -1 => "−π/2".to_string(),
        -2 => "−π".to_string(),
        k if k % 2 == 0 => format!("{}π", k / 2).replace('-', "−"),
        k => format!("{k}π/2").replace('-', "−"),
    }
}
