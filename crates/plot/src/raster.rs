//! Filling a plot pixel by pixel (maps are rasters), within the canvas.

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
pub fn fill_raster<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    frame: &PlotFrame,
    color_at: impl Fn(Point2<f64>) -> Option<RGBColor>,
) -> Result<(), PlotError> {
    // Only the pixels of the canvas are filled, whatever the frame says: a degenerate frame
    // (a workspace 1e-300 m wide) cannot make the raster larger than the picture.
    let (w, h) = root.dim_in_pixel();
    let (left, right) = (frame.left.max(0), frame.right.min(w as i32));
    let (top, bottom) = (frame.top.max(0), frame.bottom.min(h as i32));
    if left >= right || top >= bottom {
        return Ok(());
    }
    // Columns and rows map independently to data: precompute both.
    let xs: Vec<f64> = (left..right).map(|c| frame.to_data(c, top).x).collect();
    for row in top..bottom {
        let y = frame.to_data(left, row).y;
        let mut run: Option<(i32, RGBColor)> = None;
        for (k, &x) in xs.iter().enumerate() {
            let col = left + k as i32;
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
                [(start, row), (right, row + 1)],
                rc.filled(),
            ))
            .map_err(draw_err)?;
        }
    }
    Ok(())
}
