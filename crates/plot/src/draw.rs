//! Drawing pieces shared by the figures: obstacles, the arm, markers, the world chart.

use crate::layout::{LABEL_SIZE, PlotFrame, TICK_SIZE, chart_builder, draw_err, font};
use crate::{PlotError, WorkspaceRect, palette};
use cspace_arm::PlanarArm;
use cspace_collision::Obstacle;
use nalgebra::Point2;
use plotters::chart::ChartContext;
use plotters::coord::Shift;
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::types::RangedCoordf64;
use plotters::drawing::DrawingArea;
use plotters::element::{
    Circle as Dot, Cross, EmptyElement, PathElement, Polygon as Poly, Rectangle,
};
use plotters::prelude::DrawingBackend;
use plotters::style::{Color, RGBAColor, RGBColor, ShapeStyle};

/// A plotting area in data coordinates.
pub(crate) type Plot<DB> = DrawingArea<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
/// A chart in data coordinates.
pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Vertices of a regular polygon approximating a disc, fine enough to look round.
pub(crate) fn disc_points(center: Point2<f64>, radius: f64) -> Vec<(f64, f64)> {
    const N: usize = 96;
    (0..N)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / N as f64;
            (center.x + radius * a.cos(), center.y + radius * a.sin())
        })
        .collect()
}

fn obstacle_outline(o: &Obstacle) -> Vec<(f64, f64)> {
    match o {
        Obstacle::Circle(c) => disc_points(c.center, c.radius),
        Obstacle::Polygon(p) => p.vertices().iter().map(|v| (v.x, v.y)).collect(),
    }
}

/// Fills every obstacle in `color` (polygons by their convex parts, so concave ones fill right).
pub(crate) fn fill_obstacles<DB: DrawingBackend>(
    plot: &Plot<DB>,
    obstacles: &[Obstacle],
    color: RGBColor,
) -> Result<(), PlotError> {
    for o in obstacles {
        match o {
            Obstacle::Circle(c) => {
                plot.draw(&Poly::new(disc_points(c.center, c.radius), color.filled()))
            }
            Obstacle::Polygon(p) => {
                for part in p.convex_parts() {
                    let pts: Vec<(f64, f64)> = part.iter().map(|v| (v.x, v.y)).collect();
                    plot.draw(&Poly::new(pts, color.filled()))
                        .map_err(draw_err)?;
                }
                Ok(())
            }
        }
        .map_err(draw_err)?;
    }
    Ok(())
}

/// Outlines every obstacle in `color`.
pub(crate) fn outline_obstacles<DB: DrawingBackend>(
    plot: &Plot<DB>,
    obstacles: &[Obstacle],
    color: RGBColor,
    width: u32,
) -> Result<(), PlotError> {
    for o in obstacles {
        let mut pts = obstacle_outline(o);
        if let Some(&first) = pts.first() {
            pts.push(first);
        }
        plot.draw(&PathElement::new(
            pts,
            ShapeStyle::from(&color).stroke_width(width),
        ))
        .map_err(draw_err)?;
    }
    Ok(())
}

/// Stroke width in pixels of a link: its capsule diameter at this scale, at least 4 px.
pub(crate) fn link_width(arm: &PlanarArm, frame: &PlotFrame) -> u32 {
    ((2.0 * arm.link_radius() * frame.x_scale()).round() as u32).max(4)
}

/// How to draw one arm.
pub(crate) struct ArmStyle<'c> {
    /// Colour of link `i` (may be translucent).
    pub link: &'c dyn Fn(usize) -> RGBAColor,
    /// Link stroke width, pixels.
    pub width: u32,
    /// Whether to mark the joints and the end effector.
    pub markers: bool,
}

/// Draws the arm at `q`: links, then (optionally) the base, the joints and the end effector.
pub(crate) fn draw_arm<DB: DrawingBackend>(
    plot: &Plot<DB>,
    arm: &PlanarArm,
    q: &[f64],
    style: &ArmStyle<'_>,
) -> Result<(), PlotError> {
    for link in arm.link_poses(q) {
        plot.draw(&PathElement::new(
            vec![(link.start.x, link.start.y), (link.end.x, link.end.y)],
            ShapeStyle::from(&(style.link)(link.index)).stroke_width(style.width),
        ))
        .map_err(draw_err)?;
    }
    if style.markers {
        let base = arm.base();
        plot.draw(
            &(EmptyElement::at((base.x, base.y))
                + Rectangle::new([(-6, -6), (7, 7)], palette::JOINT.filled())),
        )
        .map_err(draw_err)?;
        let poses: Vec<_> = arm.link_poses(q).collect();
        for (k, link) in poses.iter().enumerate() {
            if k + 1 < poses.len() {
                plot.draw(&Dot::new(
                    (link.end.x, link.end.y),
                    5,
                    palette::JOINT.filled(),
                ))
                .map_err(draw_err)?;
            } else {
                plot.draw(&Dot::new(
                    (link.end.x, link.end.y),
                    6,
                    palette::END_EFFECTOR.filled(),
                ))
                .map_err(draw_err)?;
            }
        }
    }
    Ok(())
}

/// An X of half-size `size` pixels at `p`.
pub(crate) fn draw_x<DB: DrawingBackend>(
    plot: &Plot<DB>,
    p: Point2<f64>,
    size: i32,
    color: RGBColor,
) -> Result<(), PlotError> {
    plot.draw(&Cross::new(
        (p.x, p.y),
        size,
        ShapeStyle::from(&color).stroke_width(3),
    ))
    .map_err(draw_err)
}

/// The chart of a workspace rectangle (x, y in metres) with its mesh and axis labels drawn.
pub(crate) fn world_chart<'a, DB: DrawingBackend>(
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
pub(crate) fn draw_border<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    frame: &PlotFrame,
) -> Result<(), PlotError> {
    root.draw(&Rectangle::new(
        [(frame.left, frame.top), (frame.right - 1, frame.bottom - 1)],
        ShapeStyle::from(&palette::TEXT).stroke_width(1),
    ))
    .map_err(draw_err)
}
