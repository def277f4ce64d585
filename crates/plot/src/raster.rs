//! Filling a plot pixel by pixel (maps are rasters).

use crate::PlotError;
use crate::layout::{PlotFrame, draw_err};
use nalgebra::Point2;
use plotters::coord::Shift;
use plotters::drawing::DrawingArea;
use plotters::element::Rectangle;
use plotters::prelude::DrawingBackend;
use plotters::style::{Color, RGBColor};

/// Fills the plotting rectangle pixel by pixel from `color_at(data point)` (`None` leaves the
/// background), as runs of equal colour per pixel row so SVG output stays small.
pub(crate) fn fill_raster<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    frame: &PlotFrame,
    color_at: impl Fn(Point2<f64>) -> Option<RGBColor>,
) -> Result<(), PlotError> {
    // Columns and rows map independently to data: precompute both.
    let xs: Vec<f64> = (frame.left..frame.right)
        .map(|c| frame.to_data(c, frame.top).x)
        .collect();
    for row in frame.top..frame.bottom {
        let y = frame.to_data(frame.left, row).y;
        let mut run: Option<(i32, RGBColor)> = None;
        for (k, &x) in xs.iter().enumerate() {
            let col = frame.left + k as i32;
            let c = color_at(Point2::new(x, y));
            match (run, c) {
                (Some((_, rc)), Some(cc)) if rc == cc => {}
                _ => {
                    if let Some((start, rc)) = run {
                        root.draw(&Rectangle::new([(start, row), (col, row + 1)], rc.filled()))
                            .map_err(draw_err)?;
                    }
                    run = c.map(|cc| (col, cc));
                }
            }
        }
        if let Some((start, rc)) = run {
            root.draw(&Rectangle::new(
                [(start, row), (frame.right, row + 1)],
                rc.filled(),
            ))
            .map_err(draw_err)?;
        }
    }
    Ok(())
}
