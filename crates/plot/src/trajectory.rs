//! The trajectory figure: joint positions, velocities and accelerations against time, one
//! panel each, the limits dashed.

use crate::font::FAMILY;
use crate::layout::{Panel, draw_err};
use crate::{Figure, PlotError, palette};
use cspace_prm::{Trajectory, TrajectorySample};
use plotters::chart::{ChartBuilder, SeriesLabelPosition};
use plotters::coord::Shift;
use plotters::drawing::DrawingArea;
use plotters::element::{DashedPathElement, PathElement};
use plotters::prelude::DrawingBackend;
use plotters::style::{Color, IntoFont, RGBColor, ShapeStyle};

/// Samples drawn per curve.
const CURVE_SAMPLES: usize = 1500;

/// Grey of limits shared by every joint.
const LIMIT: RGBColor = RGBColor(90, 90, 90);

/// Joint positions, velocities and accelerations of a [`Trajectory`] against time, stacked in
/// three panels sharing the time axis, one colour per joint (the links' colours), velocity and
/// acceleration limits as dashed lines at ±the limit (grey when every joint has the same limit,
/// in the joint's colour otherwise).
///
/// # Example
/// ```
/// use cspace_arm::JointSpace;
/// use cspace_plot::{TrajectoryFigure, render_png};
/// use cspace_prm::{Path, TrajectoryParams, time_parameterize_in};
///
/// let space = JointSpace::torus(2);
/// let path = Path::new(&space, vec![vec![0.0, 0.0], vec![1.0, 0.5], vec![2.0, 0.0]]);
/// let trajectory = time_parameterize_in(&space, &path, &TrajectoryParams::defaults(2))?;
/// let png = render_png(&TrajectoryFigure::new(&trajectory), 900, 900)?;
/// assert_eq!(&png[1..4], b"PNG");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct TrajectoryFigure<'a> {
    trajectory: &'a Trajectory,
    samples: Vec<TrajectorySample>,
}

impl<'a> TrajectoryFigure<'a> {
    /// The figure of `trajectory`.
    pub fn new(trajectory: &'a Trajectory) -> Self {
        let n = CURVE_SAMPLES;
        let t = trajectory.duration();
        let samples = (0..n)
            .map(|k| trajectory.at(t * k as f64 / (n - 1) as f64))
            .collect();
        Self {
            trajectory,
            samples,
        }
    }

    /// The figure's title.
    pub fn title(&self) -> String {
        let tr = self.trajectory;
        format!(
            "Trajectory: {:.3} s, {} blend{} and {} stop{} at corners, {}",
            tr.duration(),
            tr.blends(),
            if tr.blends() == 1 { "" } else { "s" },
            tr.stops(),
            if tr.stops() == 1 { "" } else { "s" },
            if tr.certified() {
                "certified collision-free"
            } else {
                "not certified"
            }
        )
    }
}

/// Which quantity a panel shows.
#[derive(Clone, Copy)]
enum Quantity {
    Position,
    Velocity,
    Acceleration,
}

impl TrajectoryFigure<'_> {
    fn panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        what: Quantity,
        caption: Option<String>,
    ) -> Result<(), PlotError> {
        let dof = self.trajectory.dof();
        let params = self.trajectory.params();
        let value = |s: &TrajectorySample, j: usize| match what {
            Quantity::Position => s.q[j],
            Quantity::Velocity => s.v[j],
            Quantity::Acceleration => s.a[j],
        };
        let limits: Option<&[f64]> = match what {
            Quantity::Position => None,
            Quantity::Velocity => Some(&params.limits.max_velocity),
            Quantity::Acceleration => Some(&params.limits.max_acceleration),
        };
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for s in &self.samples {
            for j in 0..dof {
                lo = lo.min(value(s, j));
                hi = hi.max(value(s, j));
            }
        }
        if let Some(l) = limits {
            let top = l.iter().copied().fold(0.0, f64::max);
            lo = lo.min(-top);
            hi = hi.max(top);
        }
        if !(lo.is_finite() && hi.is_finite()) {
            (lo, hi) = (-1.0, 1.0);
        }
        let pad = 0.06 * (hi - lo).max(1e-9);
        let duration = self.trajectory.duration().max(1e-9);
        let (name, unit) = match what {
            Quantity::Position => ("position", "rad"),
            Quantity::Velocity => ("velocity", "rad/s"),
            Quantity::Acceleration => ("acceleration", "rad/s²"),
        };
        let mut builder = ChartBuilder::on(area);
        builder
            .margin(10)
            .x_label_area_size(38)
            .y_label_area_size(64);
        if let Some(c) = caption {
            builder.caption(c, (FAMILY, 18).into_font());
        }
        let mut chart = builder
            .build_cartesian_2d(0.0..duration, (lo - pad)..(hi + pad))
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(format!("{name} ({unit})"))
            .y_label_formatter(&|v: &f64| {
                // No "-0.0" tick.
                let v = if v.abs() < 1e-9 { 0.0 } else { *v };
                let s = format!("{v:.3}");
                s.trim_end_matches('0').trim_end_matches('.').to_string()
            })
            .label_style((FAMILY, 13))
            .axis_desc_style((FAMILY, 14))
            .light_line_style(RGBColor(238, 238, 238))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()
            .map_err(draw_err)?;
        if let Some(l) = limits {
            let shared = l.windows(2).all(|w| w[0] == w[1]);
            for (j, &limit) in l.iter().enumerate() {
                if shared && j > 0 {
                    break;
                }
                let color = if shared {
                    LIMIT
                } else {
                    palette::link_color(j)
                };
                for sign in [1.0, -1.0] {
                    let series = chart
                        .draw_series(std::iter::once(DashedPathElement::new(
                            vec![(0.0, sign * limit), (duration, sign * limit)],
                            8,
                            6,
                            ShapeStyle::from(&color).stroke_width(2),
                        )))
                        .map_err(draw_err)?;
                    if sign > 0.0 {
                        let label = if shared {
                            format!("limit ±{limit} {unit}")
                        } else {
                            format!("θ{} limit ±{limit} {unit}", j + 1)
                        };
                        series.label(label).legend(move |(x, y)| {
                            DashedPathElement::new(
                                vec![(x, y), (x + 18, y)],
                                5,
                                3,
                                ShapeStyle::from(&color).stroke_width(2),
                            )
                        });
                    }
                }
            }
        }
        for j in 0..dof {
            let color = palette::link_color(j);
            let points: Vec<(f64, f64)> = self.samples.iter().map(|s| (s.t, value(s, j))).collect();
            let series = chart
                .draw_series(std::iter::once(PathElement::new(
                    points,
                    ShapeStyle::from(&color).stroke_width(2),
                )))
                .map_err(draw_err)?;
            if matches!(what, Quantity::Position) {
                series.label(format!("θ{}", j + 1)).legend(move |(x, y)| {
                    PathElement::new(
                        vec![(x, y), (x + 18, y)],
                        ShapeStyle::from(&color).stroke_width(2),
                    )
                });
            }
        }
        let labelled = matches!(what, Quantity::Position) || limits.is_some();
        if labelled {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(palette::BACKGROUND.mix(0.85))
                .border_style(RGBColor(180, 180, 180))
                .label_font((FAMILY, 12))
                .draw()
                .map_err(draw_err)?;
        }
        Ok(())
    }
}

impl Figure for TrajectoryFigure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: Panel,
    ) -> Result<(), PlotError> {
        let area = root.clone().shrink(
            (panel.x.max(0) as u32, panel.y.max(0) as u32),
            (panel.width.max(1) as u32, panel.height.max(1) as u32),
        );
        let (w, h) = area.dim_in_pixel();
        // The first panel also carries the title.
        let first = (h as f64 * 0.36) as u32;
        let (top, rest) = area.split_vertically(first.min(h));
        let (middle, bottom) = rest.split_vertically(((h - first.min(h)) / 2).min(h));
        let _ = w;
        self.panel(&top, Quantity::Position, Some(self.title()))?;
        self.panel(&middle, Quantity::Velocity, None)?;
        self.panel(&bottom, Quantity::Acceleration, None)?;
        Ok(())
    }
}
