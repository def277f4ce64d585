//! Drawing pieces shared by the figures: obstacles, the arm, markers, the world chart. Every
//! shape in data coordinates is clipped to the plot first ([`View`]).

use crate::clip::{
    ClipRect, capsule_polygon, circle_outline, clip_polygon, clip_polyline, disc_polygon,
};
use crate::layout::{LABEL_SIZE, PlotFrame, TICK_SIZE, chart_builder, draw_err, font};
use crate::{PlotError, WorkspaceRect, palette};
use cspace_arm::PlanarArm;
use cspace_collision::Obstacle;
use nalgebra::Point2;
use plotters::chart::ChartContext;
use plotters::coord::Shift;
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::drawing::DrawingArea;
use plotters::element::{
    Circle as Dot, Cross, EmptyElement, PathElement, Polygon as Poly, Rectangle,
};
use plotters::prelude::DrawingBackend;
use plotters::style::{Color, RGBAColor, RGBColor, ShapeStyle};

/// A plotting area in data coordinates.
pub type Plot<DB> = DrawingArea<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
/// A chart in data coordinates.
pub type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The longest chord (pixels) of a curve tessellated for drawing: below what anti-aliasing of
/// whole-pixel vertices can show.
const CHORD_PX: f64 = 3.0;

/// What a plot shows, in data units, and how long one pixel is there: every shape is clipped
/// to it before it is drawn.
pub(crate) struct View {
    /// The plot's data rectangle.
    pub rect: ClipRect,
    /// Data units per pixel (the larger of the two axes').
    pub pixel: f64,
}

impl View {
    /// The view of a plotting area; `None` when its ranges are empty or not finite (then
    /// nothing in data coordinates can be drawn).
    pub fn of<DB, X, Y>(plot: &DrawingArea<DB, Cartesian2d<X, Y>>) -> Option<Self>
    where
        DB: DrawingBackend,
        X: Ranged<ValueType = f64>,
        Y: Ranged<ValueType = f64>,
    {
        let (xr, yr) = (plot.get_x_range(), plot.get_y_range());
        let rect = ClipRect::new((xr.start, yr.start), (xr.end, yr.end))?;
        let (px, py) = (plot.get_x_axis_pixel_range(), plot.get_y_axis_pixel_range());
        let npx = (px.end as f64 - px.start as f64).abs().max(1.0);
        let npy = (py.end as f64 - py.start as f64).abs().max(1.0);
        let pixel = ((rect.x1 - rect.x0) / npx).max((rect.y1 - rect.y0) / npy);
        Some(Self { rect, pixel })
    }

    /// The chord length curves are tessellated with.
    pub fn step(&self) -> f64 {
        CHORD_PX * self.pixel
    }

    /// Whether data point `p` is inside the plot.
    pub fn contains(&self, p: Point2<f64>) -> bool {
        self.rect.contains((p.x, p.y))
    }
}

/// Fills polygon `points` (data coordinates), clipped to the view, in `style`.
pub(crate) fn fill_clipped<DB, X, Y>(
    plot: &DrawingArea<DB, Cartesian2d<X, Y>>,
    view: &View,
    points: &[(f64, f64)],
    style: ShapeStyle,
) -> Result<(), PlotError>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let clipped = clip_polygon(points, &view.rect);
    if clipped.len() >= 3 {
        plot.draw(&Poly::new(clipped, style)).map_err(draw_err)?;
    }
    Ok(())
}

/// Draws polyline `points` (data coordinates), clipped to the view, in `style`.
pub(crate) fn stroke_clipped<DB, X, Y>(
    plot: &DrawingArea<DB, Cartesian2d<X, Y>>,
    view: &View,
    points: &[(f64, f64)],
    style: ShapeStyle,
) -> Result<(), PlotError>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for piece in clip_polyline(points, &view.rect) {
        let piece = thin(&piece, MIN_VERTEX_GAP_PX * view.pixel);
        if piece.len() >= 2 {
            plot.draw(&PathElement::new(piece, style))
                .map_err(draw_err)?;
        }
    }
    Ok(())
}

/// The shortest gap (pixels) kept between the vertices of a drawn polyline: plotters places
/// vertices on whole pixels, so denser ones only make an anti-aliased line zigzag.
const MIN_VERTEX_GAP_PX: f64 = 4.0;

/// `points` without the vertices closer than `gap` to the last one kept (the ends are kept).
pub(crate) fn thin(points: &[(f64, f64)], gap: f64) -> Vec<(f64, f64)> {
    let Some((&last, rest)) = points.split_last() else {
        return Vec::new();
    };
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(points.len());
    for &p in rest {
        match out.last() {
            Some(&q) if (p.0 - q.0).hypot(p.1 - q.1) < gap => {}
            _ => out.push(p),
        }
    }
    // The last vertex replaces a kept one too close to it.
    if let Some(&q) = out.last()
        && out.len() > 1
        && (last.0 - q.0).hypot(last.1 - q.1) < gap
    {
        out.pop();
    }
    out.push(last);
    out
}

/// The largest radius (pixels) drawn as one circle element rather than a clipped polygon.
const MAX_ELEMENT_RADIUS_PX: f64 = 4096.0;

/// The pixel radius to draw the circle of `center` and `radius` with as one circle element,
/// when it lies wholly inside the view (nothing to clip); `None` otherwise.
///
/// A polygon's vertices land on whole pixels, so a small circle drawn as one (a tree leaf a few
/// pixels across) shows its facets; a circle element is drawn analytically by the raster
/// backend (and as `<circle>` in SVG), smooth at every size. The backends draw a circle element
/// of radius `k` to `k + ½` pixels (plotters' bitmap circles reach the pixel centres within
/// `k`), so `k` is the radius in pixels less a half, rounded: within half a pixel of the circle.
fn whole_circle_px(view: &View, center: Point2<f64>, radius: f64) -> Option<u32> {
    let r = &view.rect;
    let inside = radius.is_finite()
        && radius >= 0.0
        && center.x - radius >= r.x0
        && center.x + radius <= r.x1
        && center.y - radius >= r.y0
        && center.y + radius <= r.y1;
    let px = radius / view.pixel;
    (inside && px.is_finite() && px <= MAX_ELEMENT_RADIUS_PX)
        .then(|| (px - 0.5).round().max(0.0) as u32)
}

/// Fills the disc of `center` and `radius`, clipped to the view.
pub(crate) fn fill_disc<DB, X, Y>(
    plot: &DrawingArea<DB, Cartesian2d<X, Y>>,
    view: &View,
    center: Point2<f64>,
    radius: f64,
    style: ShapeStyle,
) -> Result<(), PlotError>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    if let Some(px) = whole_circle_px(view, center, radius) {
        plot.draw(&Dot::new((center.x, center.y), px, style))
            .map_err(draw_err)?;
        return Ok(());
    }
    let pts = disc_polygon((center.x, center.y), radius, &view.rect, view.step());
    if pts.len() >= 3 {
        plot.draw(&Poly::new(pts, style)).map_err(draw_err)?;
    }
    Ok(())
}

/// Outlines the circle of `center` and `radius`, clipped to the view.
pub(crate) fn outline_disc<DB, X, Y>(
    plot: &DrawingArea<DB, Cartesian2d<X, Y>>,
    view: &View,
    center: Point2<f64>,
    radius: f64,
    style: ShapeStyle,
) -> Result<(), PlotError>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    if let Some(px) = whole_circle_px(view, center, radius) {
        plot.draw(&Dot::new((center.x, center.y), px, style))
            .map_err(draw_err)?;
        return Ok(());
    }
    for piece in circle_outline((center.x, center.y), radius, &view.rect, view.step()) {
        if piece.len() >= 2 {
            plot.draw(&PathElement::new(piece, style))
                .map_err(draw_err)?;
        }
    }
    Ok(())
}

/// Fills every obstacle in `color` (polygons by their convex parts, so concave ones fill right),
/// each clipped to the plot.
pub fn fill_obstacles<DB: DrawingBackend>(
    plot: &Plot<DB>,
    obstacles: &[Obstacle],
    color: RGBColor,
) -> Result<(), PlotError> {
    let Some(view) = View::of(plot) else {
        return Ok(());
    };
    for o in obstacles {
        match o {
            Obstacle::Circle(c) => fill_disc(plot, &view, c.center, c.radius, color.filled())?,
            Obstacle::Polygon(p) => {
                for part in p.convex_parts() {
                    let pts: Vec<(f64, f64)> = part.iter().map(|v| (v.x, v.y)).collect();
                    fill_clipped(plot, &view, &pts, color.filled())?;
                }
            }
            Obstacle::Points(p) => fill_points(plot, &view, p, color.filled())?,
        }
    }
    Ok(())
}

/// Draws a point set: each point its disc, or a dot of about 1.5 pixels where the disc is
/// smaller than that (a radius-0 point is still seen). Points outside the view are skipped.
fn fill_points<DB, X, Y>(
    plot: &DrawingArea<DB, Cartesian2d<X, Y>>,
    view: &View,
    cloud: &cspace_collision::PointCloud,
    style: ShapeStyle,
) -> Result<(), PlotError>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let r = cloud.radius();
    let dot = 0.75 * view.pixel;
    let grow = r.max(dot);
    let rect = &view.rect;
    for p in cloud.points() {
        if p.x + grow < rect.x0.min(rect.x1)
            || p.x - grow > rect.x0.max(rect.x1)
            || p.y + grow < rect.y0.min(rect.y1)
            || p.y - grow > rect.y0.max(rect.y1)
        {
            continue;
        }
        if r > 2.0 * dot {
            fill_disc(plot, view, *p, r, style)?;
        } else {
            let sq = [
                (p.x - dot, p.y - dot),
                (p.x + dot, p.y - dot),
                (p.x + dot, p.y + dot),
                (p.x - dot, p.y + dot),
            ];
            fill_clipped(plot, view, &sq, style)?;
        }
    }
    Ok(())
}

/// Outlines every obstacle in `color`, clipped to the plot.
pub(crate) fn outline_obstacles<DB: DrawingBackend>(
    plot: &Plot<DB>,
    obstacles: &[Obstacle],
    color: RGBColor,
    width: u32,
) -> Result<(), PlotError> {
    let Some(view) = View::of(plot) else {
        return Ok(());
    };
    let style = ShapeStyle::from(&color).stroke_width(width);
    for o in obstacles {
        match o {
            Obstacle::Circle(c) => outline_disc(plot, &view, c.center, c.radius, style)?,
            Obstacle::Polygon(p) => {
                let mut pts: Vec<(f64, f64)> = p.vertices().iter().map(|v| (v.x, v.y)).collect();
                if let Some(&first) = pts.first() {
                    pts.push(first);
                }
                stroke_clipped(plot, &view, &pts, style)?;
            }
            Obstacle::Points(p) => fill_points(plot, &view, p, color.filled())?,
        }
    }
    Ok(())
}

/// The widest a link is drawn, pixels (wider than any canvas: a link that wide covers it).
const MAX_LINK_WIDTH: f64 = 2.0 * crate::MAX_SIZE as f64;

/// Width in pixels of a link: its capsule diameter at this scale, at least 4 px (and at most
/// twice the largest canvas, which it then covers).
pub fn link_width(arm: &PlanarArm, frame: &PlotFrame) -> u32 {
    let w = (2.0 * arm.link_radius() * frame.x_scale()).round();
    if w.is_nan() {
        4
    } else {
        w.clamp(4.0, MAX_LINK_WIDTH) as u32
    }
}

/// How to draw one arm.
pub struct ArmStyle<'c> {
    /// Colour of link `i` (may be translucent).
    pub link: &'c dyn Fn(usize) -> RGBAColor,
    /// Link width (its capsule's diameter), pixels.
    pub width: u32,
    /// Whether to mark the joints and the end effector.
    pub markers: bool,
}

/// Draws the arm at `q`: each link as its capsule (clipped to the plot), then (optionally) the
/// base, the joints and the end effector where they lie inside the plot.
pub fn draw_arm<DB: DrawingBackend>(
    plot: &Plot<DB>,
    arm: &PlanarArm,
    q: &[f64],
    style: &ArmStyle<'_>,
) -> Result<(), PlotError> {
    let Some(view) = View::of(plot) else {
        return Ok(());
    };
    let radius = style.width as f64 / 2.0 * view.pixel;
    for link in arm.link_poses(q) {
        let pts = capsule_polygon(
            (link.start.x, link.start.y),
            (link.end.x, link.end.y),
            radius,
            &view.rect,
            view.step(),
        );
        if pts.len() >= 3 {
            plot.draw(&Poly::new(pts, (style.link)(link.index).filled()))
                .map_err(draw_err)?;
        }
    }
    if style.markers {
        let base = arm.base();
        if view.contains(base) {
            plot.draw(
                &(EmptyElement::at((base.x, base.y))
                    + Rectangle::new([(-6, -6), (7, 7)], palette::JOINT.filled())),
            )
            .map_err(draw_err)?;
        }
        let poses: Vec<_> = arm.link_poses(q).collect();
        for (k, link) in poses.iter().enumerate() {
            if !view.contains(link.end) {
                continue;
            }
            let (radius, color) = if k + 1 < poses.len() {
                (5, palette::JOINT)
            } else {
                (6, palette::END_EFFECTOR)
            };
            plot.draw(&Dot::new((link.end.x, link.end.y), radius, color.filled()))
                .map_err(draw_err)?;
        }
    }
    Ok(())
}

/// An X of half-size `size` pixels at `p` (nothing when `p` lies outside the plot).
pub fn draw_x<DB: DrawingBackend>(
    plot: &Plot<DB>,
    p: Point2<f64>,
    size: i32,
    color: RGBColor,
) -> Result<(), PlotError> {
    if View::of(plot).is_none_or(|v| !v.contains(p)) {
        return Ok(());
    }
    plot.draw(&Cross::new(
        (p.x, p.y),
        size,
        ShapeStyle::from(&color).stroke_width(3),
    ))
    .map_err(draw_err)
}

/// The chart of a workspace rectangle (x, y in metres) with its mesh and axis labels drawn.
pub fn world_chart<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    frame: &PlotFrame,
    rect: &WorkspaceRect,
) -> Result<Chart<'a, DB>, PlotError> {
    let mut chart = chart_builder(root, frame)
        .build_cartesian_2d(rect.min.x..rect.max.x, rect.min.y..rect.max.y)
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .axis_desc_style(font(LABEL_SIZE))
        .label_style(font(TICK_SIZE))
        .x_labels(6)
        .y_labels(6)
        .max_light_lines(1)
        .bold_line_style(RGBColor(235, 235, 235))
        .light_line_style(RGBColor(245, 245, 245))
        .draw()
        .map_err(draw_err)?;
    Ok(chart)
}

/// A frame around the plotting rectangle, drawn last so it stays on top.
pub fn draw_border<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    frame: &PlotFrame,
) -> Result<(), PlotError> {
    root.draw(&Rectangle::new(
        [(frame.left, frame.top), (frame.right - 1, frame.bottom - 1)],
        ShapeStyle::from(&palette::TEXT).stroke_width(1),
    ))
    .map_err(draw_err)
}
