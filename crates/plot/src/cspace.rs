//! The C-space figure: collision cells of a 2-D map, θ of the first axis horizontal, of the
//! second vertical, the current configuration as a black dot; and the marks drawn on it, which
//! the path figures draw too (start and goal markers, a roadmap).

use crate::draw::{View, stroke_clipped};
use crate::layout::{
    LABEL_SIZE, Mark, Panel, PlotFrame, TICK_SIZE, angle_label, chart_builder, draw_err,
    draw_legend, draw_title, font, layout, legend_rows,
};
use crate::raster::fill_raster;
use crate::seam::{Axis as PlotAxis, split_at_seam};
use crate::{Figure, PlotError, palette};
use cspace_map::CspaceMap;
use cspace_prm::Roadmap;
use nalgebra::Point2;
use plotters::chart::ChartContext;
use plotters::coord::Shift;
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::drawing::DrawingArea;
use plotters::element::Circle as Dot;
use plotters::prelude::DrawingBackend;
use plotters::style::{Color, RGBColor, ShapeStyle};
use std::f64::consts::FRAC_PI_2;

/// An angle axis for plotters: maps like a plain `f64` range, ticks at multiples of π/2 over a
/// full turn (labelled 0, π/2, π, 3π/2, 2π) or five values over joint limits.
#[derive(Clone)]
pub struct AngleRange {
    axis: PlotAxis,
    inner: RangedCoordf64,
}

impl AngleRange {
    /// The axis over the range of `axis` (a full turn, or its limits).
    pub fn new(axis: PlotAxis) -> Self {
        Self::padded(axis, 0.0)
    }

    /// The same ticks over the range of `axis` grown by `pad` radians at both ends, so marks
    /// at its ends (the study's crosses at 0 and 2π) are drawn whole instead of half hidden
    /// under the frame.
    pub fn padded(axis: PlotAxis, pad: f64) -> Self {
        let (lo, hi) = axis.range();
        let pad = if pad.is_finite() { pad.max(0.0) } else { 0.0 };
        Self {
            axis,
            inner: (lo - pad..hi + pad).into(),
        }
    }
}

impl Ranged for AngleRange {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            key_points(self.axis)
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

impl ValueFormatter<f64> for AngleRange {
    fn format_ext(&self, value: &f64) -> String {
        tick_label(self.axis, *value)
    }
}

/// A C-space chart: two angle axes.
pub type AngleChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<AngleRange, AngleRange>>;

/// The horizontal and vertical axes of a 2-D map, as the plot shows them.
pub(crate) fn plot_axes(map: &CspaceMap) -> [PlotAxis; 2] {
    [map.axes()[0].kind, map.axes()[1].kind]
}

/// Tick positions: multiples of π/2 over a full turn, five evenly spaced values over limits.
fn key_points(axis: PlotAxis) -> Vec<f64> {
    match axis {
        PlotAxis::Wrapping => (0..=4).map(|k| k as f64 * FRAC_PI_2).collect(),
        PlotAxis::Limited { lo, hi } => (0..=4).map(|k| lo + (hi - lo) * k as f64 / 4.0).collect(),
    }
}

fn tick_label(axis: PlotAxis, v: f64) -> String {
    match axis {
        PlotAxis::Wrapping => angle_label(v),
        PlotAxis::Limited { .. } => format!("{v:.2}"),
    }
}

/// Builds the C-space chart for axes `axes` (joint indices `joints`, 0-based; the labels number
/// joints from 1 as the study does: θ1, θ2, …) on `frame`, and draws its axes, ticks and labels
/// (no grid lines: the cells are the picture).
pub(crate) fn angle_chart<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    frame: &PlotFrame,
    axes: [PlotAxis; 2],
    joints: [usize; 2],
) -> Result<AngleChart<'a, DB>, PlotError> {
    let mut chart = chart_builder(root, frame)
        .build_cartesian_2d(AngleRange::new(axes[0]), AngleRange::new(axes[1]))
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(format!("θ{} (rad)", joints[0] + 1))
        .y_desc(format!("θ{} (rad)", joints[1] + 1))
        .axis_desc_style(font(LABEL_SIZE))
        .label_style(font(TICK_SIZE))
        .draw()
        .map_err(draw_err)?;
    Ok(chart)
}

/// Draws the collision cells of a 2-D `map` into `frame`: every pixel takes the cell of the
/// sample nearest to it (wrapping on periodic axes).
pub(crate) fn draw_cells<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    frame: &PlotFrame,
    map: &CspaceMap,
) -> Result<(), PlotError> {
    let n = map.resolution();
    let [a0, a1] = [map.axes()[0], map.axes()[1]];
    fill_raster(root, frame, |p| {
        let (i, j) = (a0.nearest(p.x, n), a1.nearest(p.y, n));
        map.collides2(i, j).then_some(palette::COLLISION)
    })
}

/// Checks that `map` is 2-D, the only shape a C-space figure draws.
pub(crate) fn check_2d(map: &CspaceMap) -> Result<(), PlotError> {
    if map.dims() != 2 {
        return Err(PlotError::Invalid(format!(
            "a C-space figure needs a 2-D map (a full 2-link map or a slice), got {} axes",
            map.dims()
        )));
    }
    Ok(())
}

/// A configuration's point in the plot: its values at the map's two axis joints, placed in
/// range (wrapped into `[0, 2π)` on periodic axes).
pub(crate) fn plot_point(map: &CspaceMap, q: &[f64]) -> Point2<f64> {
    let axes = plot_axes(map);
    let (j0, j1) = (map.axes()[0].joint, map.axes()[1].joint);
    Point2::new(axes[0].place(q[j0]), axes[1].place(q[j1]))
}

/// Checks that `q` is a full, finite configuration for `map`.
pub(crate) fn check_q(map: &CspaceMap, q: &[f64]) -> Result<(), PlotError> {
    if q.len() != map.fixed().len() || q.iter().any(|v| !v.is_finite()) {
        return Err(PlotError::Invalid(format!(
            "a configuration of {} finite angles is needed, got {q:?}",
            map.fixed().len()
        )));
    }
    Ok(())
}

/// The title of a C-space plot of `map`: back end, resolution, free fraction and, for a slice,
/// the two joints and the fixed values of the others.
pub(crate) fn map_title(map: &CspaceMap, what: &str) -> String {
    let n = map.resolution();
    let base = format!(
        "{what} ({}, {n}×{n}, {:.1}% free)",
        map.backend(),
        100.0 * map.free_fraction()
    );
    if !map.is_slice() {
        return base;
    }
    let axis_joints = [map.axes()[0].joint, map.axes()[1].joint];
    let fixed: Vec<String> = map
        .fixed()
        .iter()
        .enumerate()
        .filter(|(j, _)| !axis_joints.contains(j))
        .map(|(j, v)| format!("θ{} = {v:.2}", j + 1))
        .collect();
    format!(
        "{what} slice θ{}–θ{} at {} ({}, {n}×{n})",
        axis_joints[0] + 1,
        axis_joints[1] + 1,
        fixed.join(", "),
        map.backend()
    )
}

/// The C-space: a 2-D map's collision cells filled, the current configuration (optional) as a
/// black dot. θ of axis 0 runs horizontally, of axis 1 vertically, each over `[0, 2π)` (ticks at
/// multiples of π/2) or its joint limits. For a slice, the title names the two joints and the
/// fixed values of the others.
#[derive(Clone, Debug)]
pub struct CspaceFigure<'a> {
    map: &'a CspaceMap,
    q: Option<Vec<f64>>,
    start: Option<Vec<f64>>,
    goal: Option<Vec<f64>>,
    roadmap: Option<&'a Roadmap>,
    title: Option<String>,
}

impl<'a> CspaceFigure<'a> {
    /// The figure of a 2-D `map` (fails for other dimensions).
    ///
    /// # Example
    /// ```
    /// use cspace_arm::PlanarArm;
    /// use cspace_collision::{Circle, Exact, Obstacle, World};
    /// use cspace_map::{MapRequest, Progress, build_map};
    /// use cspace_plot::{CspaceFigure, palette, render_rgb};
    /// use nalgebra::Point2;
    ///
    /// let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?;
    /// let disc = Circle::new(Point2::new(0.85, 0.5), 0.1)?;
    /// let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
    /// let map = build_map(&exact, &MapRequest::new(64).progress(Progress::Hidden))?;
    /// let figure = CspaceFigure::new(&map)?.with_configuration(&[2.0, 1.0])?;
    /// let image = render_rgb(&figure, 400, 400)?;
    /// // θ = (0, 0) points both links at the disc: a collision cell.
    /// let (x, y) = figure.frame(400, 400)?.to_pixel(Point2::new(0.05, 0.05));
    /// assert_eq!(image.get_pixel(x as u32, y as u32).0, palette::rgb(palette::COLLISION));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(map: &'a CspaceMap) -> Result<Self, PlotError> {
        check_2d(map)?;
        Ok(Self {
            map,
            q: None,
            start: None,
            goal: None,
            roadmap: None,
            title: None,
        })
    }

    /// The same figure with configuration `q` (a full configuration of the arm) marked: a
    /// black dot ringed in white, so it shows on collision cells too.
    pub fn with_configuration(mut self, q: &[f64]) -> Result<Self, PlotError> {
        check_q(self.map, q)?;
        self.q = Some(q.to_vec());
        Ok(self)
    }

    /// The same figure with a query's start configuration marked (a dot in the start's
    /// colour, as on path figures).
    pub fn with_start(mut self, q: &[f64]) -> Result<Self, PlotError> {
        check_q(self.map, q)?;
        self.start = Some(q.to_vec());
        Ok(self)
    }

    /// The same figure with a query's goal configuration marked (a dot in the goal's colour).
    ///
    /// # Example
    /// ```
    /// use cspace_arm::PlanarArm;
    /// use cspace_collision::{Exact, World};
    /// use cspace_map::{MapRequest, Progress, build_map};
    /// use cspace_plot::{CspaceFigure, palette, render_rgb};
    /// use nalgebra::Point2;
    ///
    /// let world = World::new(PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?, vec![]);
    /// let map = build_map(&Exact::new(world), &MapRequest::new(32).progress(Progress::Hidden))?;
    /// let figure = CspaceFigure::new(&map)?.with_start(&[1.0, 1.0])?.with_goal(&[4.0, 2.0])?;
    /// let image = render_rgb(&figure, 400, 400)?;
    /// let (x, y) = figure.frame(400, 400)?.to_pixel(Point2::new(4.0, 2.0));
    /// assert_eq!(image.get_pixel(x as u32, y as u32).0, palette::rgb(palette::GOAL));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_goal(mut self, q: &[f64]) -> Result<Self, PlotError> {
        check_q(self.map, q)?;
        self.goal = Some(q.to_vec());
        Ok(self)
    }

    /// The same figure with `roadmap`'s nodes and edges drawn faint (a roadmap that found no
    /// path; with a path, see [`crate::CspacePathFigure`]).
    pub fn with_roadmap(mut self, roadmap: &'a Roadmap) -> Result<Self, PlotError> {
        check_roadmap(self.map, roadmap)?;
        self.roadmap = Some(roadmap);
        Ok(self)
    }

    /// The same figure with another title.
    pub fn with_title(mut self, title: impl Into<String>) -> Self {
        self.title = Some(title.into());
        self
    }

    /// The title the figure will carry.
    pub fn title(&self) -> String {
        self.title
            .clone()
            .unwrap_or_else(|| map_title(self.map, "C-space"))
    }

    fn legend(&self) -> Vec<(String, Mark)> {
        let mut entries = vec![
            ("collision".to_string(), Mark::Fill(palette::COLLISION)),
            ("free".to_string(), Mark::Fill(palette::BACKGROUND)),
        ];
        if self.roadmap.is_some() {
            entries.push(("roadmap".to_string(), Mark::Line(palette::ROADMAP)));
        }
        if self.start.is_some() {
            entries.push(("start".to_string(), Mark::Dot(palette::START)));
        }
        if self.goal.is_some() {
            entries.push(("goal".to_string(), Mark::Dot(palette::GOAL)));
        }
        if self.q.is_some() {
            entries.push((
                "configuration".to_string(),
                Mark::Dot(palette::CONFIGURATION),
            ));
        }
        entries
    }

    /// Where the plot lies on a `width × height` canvas: the map from (θ of axis 0, θ of
    /// axis 1) to pixels.
    pub fn frame(&self, width: u32, height: u32) -> Result<PlotFrame, PlotError> {
        self.frame_in(Panel::full(width, height))
    }

    /// Where the plot lies within `panel`.
    pub fn frame_in(&self, panel: Panel) -> Result<PlotFrame, PlotError> {
        map_frame(panel, self.map, &self.legend())
    }
}

impl Figure for CspaceFigure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: Panel,
    ) -> Result<(), PlotError> {
        let frame = self.frame_in(panel)?;
        draw_title(root, panel, &self.title())?;
        let joints = [self.map.axes()[0].joint, self.map.axes()[1].joint];
        let chart = angle_chart(root, &frame, plot_axes(self.map), joints)?;
        draw_cells(root, &frame, self.map)?;
        let plot = chart.plotting_area();
        if let (Some(roadmap), Some(view)) = (self.roadmap, crate::draw::View::of(plot)) {
            draw_roadmap(plot, &view, &frame, self.map, roadmap)?;
        }
        if let Some(s) = &self.start {
            draw_marker(plot, plot_point(self.map, s), 6, palette::START)?;
        }
        if let Some(g) = &self.goal {
            draw_marker(plot, plot_point(self.map, g), 6, palette::GOAL)?;
        }
        if let Some(q) = &self.q {
            draw_configuration(plot, plot_point(self.map, q))?;
        }
        crate::draw::draw_border(root, &frame)?;
        draw_legend(root, panel, &self.legend())
    }
}

/// The frame of a figure over a 2-D map inside `panel`, below its title and above `legend`.
pub(crate) fn map_frame(
    panel: Panel,
    map: &CspaceMap,
    legend: &[(String, Mark)],
) -> Result<PlotFrame, PlotError> {
    let axes = plot_axes(map);
    let rows = legend_rows(panel, legend)?;
    Ok(layout(panel, axes[0].range(), axes[1].range(), false, rows))
}

/// A start or goal marker: a dot of `color` ringed in the text colour (nothing when `p` lies
/// outside the plot).
pub(crate) fn draw_marker<DB: DrawingBackend, X, Y>(
    plot: &DrawingArea<DB, plotters::coord::cartesian::Cartesian2d<X, Y>>,
    p: Point2<f64>,
    radius: i32,
    color: RGBColor,
) -> Result<(), PlotError>
where
    X: plotters::coord::ranged1d::Ranged<ValueType = f64>,
    Y: plotters::coord::ranged1d::Ranged<ValueType = f64>,
{
    if View::of(plot).is_none_or(|v| !v.contains(p)) {
        return Ok(());
    }
    plot.draw(&Dot::new((p.x, p.y), radius, color.filled()))
        .map_err(draw_err)?;
    plot.draw(&Dot::new(
        (p.x, p.y),
        radius,
        ShapeStyle::from(&palette::TEXT).stroke_width(1),
    ))
    .map_err(draw_err)
}

/// The configuration's dot: black, ringed in white so it shows on collision cells too
/// (nothing when `p` lies outside the plot).
pub(crate) fn draw_configuration<DB: DrawingBackend, X, Y>(
    plot: &DrawingArea<DB, plotters::coord::cartesian::Cartesian2d<X, Y>>,
    p: Point2<f64>,
) -> Result<(), PlotError>
where
    X: plotters::coord::ranged1d::Ranged<ValueType = f64>,
    Y: plotters::coord::ranged1d::Ranged<ValueType = f64>,
{
    if View::of(plot).is_none_or(|v| !v.contains(p)) {
        return Ok(());
    }
    plot.draw(&Dot::new(
        (p.x, p.y),
        6,
        ShapeStyle::from(&palette::BACKGROUND).stroke_width(2),
    ))
    .map_err(draw_err)?;
    plot.draw(&Dot::new((p.x, p.y), 5, palette::CONFIGURATION.filled()))
        .map_err(draw_err)
}

/// Draws `roadmap`'s edges faint (split at the seams, stopping short of the nodes) and its
/// nodes as small dots, projected on the two axis joints of the 2-D `map`.
pub(crate) fn draw_roadmap<DB: DrawingBackend, X, Y>(
    plot: &DrawingArea<DB, plotters::coord::cartesian::Cartesian2d<X, Y>>,
    view: &View,
    frame: &PlotFrame,
    map: &CspaceMap,
    roadmap: &Roadmap,
) -> Result<(), PlotError>
where
    X: plotters::coord::ranged1d::Ranged<ValueType = f64>,
    Y: plotters::coord::ranged1d::Ranged<ValueType = f64>,
{
    let axes = plot_axes(map);
    let (j0, j1) = (map.axes()[0].joint, map.axes()[1].joint);
    let project = |q: &[f64]| Point2::new(q[j0], q[j1]);
    let graph = roadmap.graph();
    let faint = ShapeStyle::from(&palette::ROADMAP.mix(0.35)).stroke_width(1);
    // Pixels per unit on each axis (the C-space plot is not equal-aspect).
    let scale = (
        frame.x_scale(),
        (frame.bottom as f64 - 1.0 - frame.top as f64) / (view.rect.y1 - view.rect.y0),
    );
    for e in graph.raw_edges() {
        let a = project(&graph[e.source()].q);
        let b = project(&graph[e.target()].q);
        let pieces = split_at_seam(a, b, axes);
        let last = pieces.len().saturating_sub(1);
        for (k, (mut p0, mut p1)) in pieces.into_iter().enumerate() {
            // Edges stop at their nodes' dots instead of piling translucent paint on them: a
            // node of many edges stays a faint dot, not a dark blob.
            if k == 0 {
                p0 = toward(p0, p1, EDGE_GAP_PX, scale);
            }
            if k == last {
                p1 = toward(p1, p0, EDGE_GAP_PX, scale);
            }
            stroke_clipped(plot, view, &[(p0.x, p0.y), (p1.x, p1.y)], faint)?;
        }
    }
    let node = palette::ROADMAP.mix(0.7).filled();
    for n in graph.node_weights() {
        let p = project(&n.q);
        let p = Point2::new(axes[0].place(p.x), axes[1].place(p.y));
        if view.contains(p) {
            plot.draw(&Dot::new((p.x, p.y), 1, node))
                .map_err(draw_err)?;
        }
    }
    Ok(())
}

/// Checks that `roadmap` is over as many joints as `map`'s arm has.
pub(crate) fn check_roadmap(map: &CspaceMap, roadmap: &Roadmap) -> Result<(), PlotError> {
    if roadmap.space().dim() != map.fixed().len() {
        return Err(PlotError::Invalid(format!(
            "a roadmap over {} joints cannot be drawn on a map of a {}-joint arm",
            roadmap.space().dim(),
            map.fixed().len()
        )));
    }
    Ok(())
}

/// How far (pixels) roadmap edges stop short of their nodes: the radius of a node's dot.
const EDGE_GAP_PX: f64 = 1.5;

/// The point `px` pixels from `p` toward `q` (`q` itself when they are closer), with `scale`
/// pixels per unit on each axis.
fn toward(p: Point2<f64>, q: Point2<f64>, px: f64, scale: (f64, f64)) -> Point2<f64> {
    let d = ((q.x - p.x) * scale.0).hypot((q.y - p.y) * scale.1);
    if d.is_nan() || d <= px {
        return q;
    }
    p + (q - p) * (px / d)
}
