//! The drawing pieces the crate's own figures are made of, for figures built in other crates
//! (the study's, in `cspace-study`): the panel layout (title strip, legend strip, plotting
//! frame), the charts (a workspace in metres, a C-space in angles), obstacles, the arm, circles
//! and markers, each clipped to its plot, in the [`palette`](crate::palette)'s colours.
//!
//! A figure built from them implements [`Figure`](crate::Figure) and renders through
//! [`render_png`](crate::render_png) like every figure of this crate.

pub use crate::cspace::{AngleChart, AngleRange};
pub use crate::draw::{
    ArmStyle, Chart, Plot, draw_arm, draw_border, draw_x, fill_obstacles, link_width, world_chart,
};
pub use crate::layout::{
    LABEL_SIZE, LEGEND_SIZE, Mark, TICK_SIZE, chart_builder, draw_err, draw_legend, draw_title,
    font, layout, legend_rows, text_width,
};
pub use crate::raster::fill_raster;
pub use crate::workspace::{colliding_links, world_frame};

use crate::PlotError;
use crate::draw::{View, fill_disc, outline_disc};
use nalgebra::Point2;
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::ranged1d::Ranged;
use plotters::drawing::DrawingArea;
use plotters::prelude::DrawingBackend;
use plotters::style::ShapeStyle;

/// Outlines the circle of `center` and `radius` (data units) in `style`: smooth at every size
/// (one circle element when it lies wholly inside the plot), clipped to the plot otherwise.
pub fn outline_circle<DB, X, Y>(
    plot: &DrawingArea<DB, Cartesian2d<X, Y>>,
    center: Point2<f64>,
    radius: f64,
    style: ShapeStyle,
) -> Result<(), PlotError>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    match View::of(plot) {
        Some(view) => outline_disc(plot, &view, center, radius, style),
        None => Ok(()),
    }
}

/// Fills the disc of `center` and `radius` (data units) in `style`, as [`outline_circle`]
/// outlines it.
pub fn fill_circle<DB, X, Y>(
    plot: &DrawingArea<DB, Cartesian2d<X, Y>>,
    center: Point2<f64>,
    radius: f64,
    style: ShapeStyle,
) -> Result<(), PlotError>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    match View::of(plot) {
        Some(view) => fill_disc(plot, &view, center, radius, style),
        None => Ok(()),
    }
}
