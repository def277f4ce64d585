//! Benchmark figures: the collision back ends' speed against the tree's over-reporting, and the
//! planners' box plots and success rates.

use crate::collision::CollisionBench;
use crate::plan::PlanBench;
use cspace_plot::{FONT_FAMILY as FAMILY, Figure, Panel, PlotError, palette};
use plotters::chart::{ChartBuilder, SeriesLabelPosition};
use plotters::coord::Shift;
use plotters::coord::combinators::BindKeyPoints;
use plotters::drawing::DrawingArea;
use plotters::element::{Circle, DashedPathElement, PathElement, Rectangle, Text, TriangleMarker};
use plotters::prelude::{DrawingBackend, IntoLogRange};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, IntoFont, RGBColor, ShapeStyle, TextStyle};

fn scene_color(i: usize) -> RGBColor {
    palette::link_color(i)
}

fn area<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, panel: Panel) -> DrawingArea<DB, Shift> {
    root.clone().shrink(
        (panel.x.max(0) as u32, panel.y.max(0) as u32),
        (panel.width.max(1) as u32, panel.height.max(1) as u32),
    )
}

/// A logarithmic range around `values` (positive), padded by a fraction of a decade.
fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for v in values.filter(|v| v.is_finite() && *v > 0.0) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.1, 10.0);
    }
    if hi <= lo * 1.5 {
        return (lo / 2.0, hi * 2.0);
    }
    (lo / 1.4, hi * 1.4)
}

/// The figure that tells a user which tree depth to pick: nanoseconds per configuration check
/// (log scale) against the tree's false-positive rate, one curve per scene through the depths
/// (each point labelled with its depth), exact and parry as points at rate 0 (they are exact)
/// in the scene's colour. Where a back end has a batch path (`batch_ns_per_check`), its batched
/// time per configuration is drawn too, hollow: the tree's as a dashed curve through hollow
/// circles, exact's as a hollow square, so that the figure shows where batching a back end
/// changes which is fastest.
#[derive(Clone, Debug)]
pub struct CollisionTradeoffFigure<'a> {
    scenes: &'a [(String, CollisionBench)],
}

impl<'a> CollisionTradeoffFigure<'a> {
    /// The figure of the measured scenes, `(name, figures)`.
    pub fn new(scenes: &'a [(String, CollisionBench)]) -> Result<Self, PlotError> {
        if scenes.is_empty() {
            return Err(PlotError::Draw("no scene measured".into()));
        }
        Ok(Self { scenes })
    }
}

impl Figure for CollisionTradeoffFigure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: Panel,
    ) -> Result<(), PlotError> {
        let area = area(root, panel);
        let max_rate = self
            .scenes
            .iter()
            .flat_map(|(_, b)| b.tree.iter().map(|t| 100.0 * t.false_positive_rate))
            .fold(1.0f64, f64::max);
        let (lo, hi) = log_range(self.scenes.iter().flat_map(|(_, b)| {
            b.tree
                .iter()
                .flat_map(|t| [Some(t.ns_per_check), t.batch_ns_per_check])
                .chain([
                    Some(b.exact.ns_per_check),
                    b.exact.batch_ns_per_check,
                    Some(b.parry.ns_per_check),
                    b.parry.batch_ns_per_check,
                ])
                .flatten()
        }));
        // Room left of rate 0 for the names of the markers there.
        let x_range = (-0.1 * max_rate)..(max_rate * 1.12);
        let mut chart = ChartBuilder::on(&area)
            .caption(
                "Collision back ends: speed against the tree's false positives",
                (FAMILY, 18).into_font(),
            )
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(
                x_range,
                (lo..hi).log_scale().with_key_points(decade_ticks(lo, hi)),
            )
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("tree false positives (% of the collision-free configurations)")
            .y_desc("ns per configuration check (log)")
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .label_style((FAMILY, 13))
            .axis_desc_style((FAMILY, 14))
            .light_line_style(RGBColor(235, 235, 235))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()
            .map_err(draw_err)?;
        let label = TextStyle::from((FAMILY, 12).into_font())
            .pos(Pos::new(HPos::Left, VPos::Bottom))
            .color(&palette::TEXT);
        // The batched times first, so that the single checks' markers and labels stay on top.
        for (i, (name, b)) in self.scenes.iter().enumerate() {
            draw_batched(&mut chart, name, b, scene_color(i))?;
        }
        for (i, (name, b)) in self.scenes.iter().enumerate() {
            let c = scene_color(i);
            let pts: Vec<(f64, f64)> = b
                .tree
                .iter()
                .map(|t| (100.0 * t.false_positive_rate, t.ns_per_check))
                .collect();
            chart
                .draw_series(std::iter::once(PathElement::new(
                    pts.clone(),
                    ShapeStyle::from(&c).stroke_width(2),
                )))
                .map_err(draw_err)?
                .label(format!("{name}: circle tree, depths {}", depth_span(b)))
                .legend(move |(x, y)| {
                    PathElement::new(
                        vec![(x, y), (x + 18, y)],
                        ShapeStyle::from(&c).stroke_width(2),
                    )
                });
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 4, c.filled())))
                .map_err(draw_err)?;
            chart
                .draw_series(b.tree.iter().zip(&pts).map(|(t, &p)| {
                    plotters::element::EmptyElement::at(p)
                        + Text::new(format!("{}", t.depth), (3, -4), label.clone())
                }))
                .map_err(draw_err)?;
            // Exact: a square; parry: a triangle, both at rate 0.
            let e = (0.0, b.exact.ns_per_check);
            let p = (0.0, b.parry.ns_per_check);
            chart
                .draw_series(std::iter::once(
                    plotters::element::EmptyElement::at(e)
                        + Rectangle::new([(-6, -6), (6, 6)], c.filled())
                        + Rectangle::new(
                            [(-6, -6), (6, 6)],
                            ShapeStyle::from(&palette::TEXT).stroke_width(1),
                        ),
                ))
                .map_err(draw_err)?
                .label(format!(
                    "{name}: exact ({:.0} ns) ■, parry ({:.0} ns) ▲",
                    b.exact.ns_per_check, b.parry.ns_per_check
                ))
                .legend(move |(x, y)| {
                    Rectangle::new([(x + 3, y - 5), (x + 13, y + 5)], c.filled())
                });
            chart
                .draw_series(std::iter::once(TriangleMarker::new(p, 8, c.filled())))
                .map_err(draw_err)?;
            // Left of the markers, where nothing else is drawn (the tree's depth labels crowd
            // their right).
            let side = label.clone().pos(Pos::new(HPos::Right, VPos::Center));
            for (text, at) in [("exact", e), ("parry", p)] {
                chart
                    .draw_series(std::iter::once(
                        plotters::element::EmptyElement::at(at)
                            + Text::new(text.to_string(), (-11, 0), side.clone()),
                    ))
                    .map_err(draw_err)?;
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(palette::BACKGROUND.mix(0.9))
            .border_style(RGBColor(180, 180, 180))
            .label_font((FAMILY, 12))
            .draw()
            .map_err(draw_err)?;
        Ok(())
    }
}

/// The chart of [`CollisionTradeoffFigure`]: rate linear, time logarithmic.
type TradeoffChart<'a, DB> = plotters::chart::ChartContext<
    'a,
    DB,
    plotters::coord::cartesian::Cartesian2d<
        plotters::coord::types::RangedCoordf64,
        plotters::coord::combinators::WithKeyPoints<plotters::coord::combinators::LogCoord<f64>>,
    >,
>;

/// The ticks of a log axis over `lo..=hi`: `m · 10^e` for `m` in 1–9, each once. (plotters'
/// own log key points can give one value twice, as `99.99…` and `100`, which drew the decade's
/// label twice over.)
fn decade_ticks(lo: f64, hi: f64) -> Vec<f64> {
    if !(lo > 0.0 && hi >= lo && hi.is_finite()) {
        return Vec::new();
    }
    let first = lo.log10().floor() as i32;
    let last = hi.log10().ceil() as i32;
    (first..=last)
        .flat_map(|e| (1..=9).map(move |m| f64::from(m) * 10f64.powi(e)))
        // A relative tolerance, so that `lo` itself (a power of ten computed by `powf`) counts.
        .filter(|&v| v >= lo * (1.0 - 1e-12) && v <= hi * (1.0 + 1e-12))
        .collect()
}

/// The batched times of a scene (hollow, in its colour `c`): the tree's dashed curve through
/// hollow circles (each depth that has a batch figure), exact's hollow square at rate 0; parry
/// has no batch path. Nothing where no back end has one.
fn draw_batched<DB: DrawingBackend>(
    chart: &mut TradeoffChart<'_, DB>,
    name: &str,
    b: &CollisionBench,
    c: RGBColor,
) -> Result<(), PlotError> {
    let hollow = ShapeStyle::from(&c).stroke_width(2);
    let pts: Vec<(f64, f64)> = b
        .tree
        .iter()
        .filter_map(|t| Some((100.0 * t.false_positive_rate, t.batch_ns_per_check?)))
        .collect();
    if pts.is_empty() && b.exact.batch_ns_per_check.is_none() {
        return Ok(());
    }
    chart
        .draw_series(std::iter::once(DashedPathElement::new(
            pts.clone(),
            6,
            4,
            hollow,
        )))
        .map_err(draw_err)?
        .label(match b.exact.batch_ns_per_check {
            Some(e) => format!("{name}: batched, tree (dashed) and exact ({e:.0} ns) □"),
            None => format!("{name}: batched, tree (dashed)"),
        })
        .legend(move |(x, y)| DashedPathElement::new(vec![(x, y), (x + 18, y)], 5, 3, hollow));
    chart
        .draw_series(
            pts.iter()
                .map(|&p| Circle::new(p, 4, palette::BACKGROUND.filled())),
        )
        .map_err(draw_err)?;
    chart
        .draw_series(pts.iter().map(|&p| Circle::new(p, 4, hollow)))
        .map_err(draw_err)?;
    // Unlabelled (the legend names it): at rate 0 it sits by the tree's batched curve.
    if let Some(e) = b.exact.batch_ns_per_check {
        chart
            .draw_series(std::iter::once(
                plotters::element::EmptyElement::at((0.0, e))
                    + Rectangle::new([(-6, -6), (6, 6)], palette::BACKGROUND.filled())
                    + Rectangle::new([(-6, -6), (6, 6)], hollow),
            ))
            .map_err(draw_err)?;
    }
    Ok(())
}

/// A tick label without trailing zeros: `0.01`, `0.5`, `3`, `1000`.
fn tick(v: &f64) -> String {
    let v = *v;
    if v.abs() >= 100.0 || v == 0.0 {
        return format!("{v:.0}");
    }
    let s = format!("{v:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn depth_span(b: &CollisionBench) -> String {
    match (b.tree.first(), b.tree.last()) {
        (Some(f), Some(l)) if f.depth != l.depth => format!("{}–{}", f.depth, l.depth),
        (Some(f), _) => f.depth.to_string(),
        _ => "–".into(),
    }
}

/// What a planner box plot shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanMeasure {
    /// Planning time to the first solution, seconds (log scale); every run, solved or not.
    Time,
    /// Smoothed solution length, radians; solved runs only.
    Length,
}

/// Box plots of one measure per planner (quartile box, median line, whiskers to the furthest
/// runs within 1.5 IQR, further runs as dots), one panel per scene.
#[derive(Clone, Debug)]
pub struct PlanBoxFigure<'a> {
    scenes: &'a [(String, PlanBench)],
    measure: PlanMeasure,
}

/// Success rates per planner as bars, one panel per scene.
#[derive(Clone, Debug)]
pub struct PlanSuccessFigure<'a> {
    scenes: &'a [(String, PlanBench)],
}

impl<'a> PlanBoxFigure<'a> {
    /// The box plots of `measure` over the experiments `(scene, bench)`.
    pub fn new(scenes: &'a [(String, PlanBench)], measure: PlanMeasure) -> Result<Self, PlotError> {
        if scenes.is_empty() {
            return Err(PlotError::Draw("no experiment".into()));
        }
        Ok(Self { scenes, measure })
    }
}

impl<'a> PlanSuccessFigure<'a> {
    /// The success rates of the experiments `(scene, bench)`.
    pub fn new(scenes: &'a [(String, PlanBench)]) -> Result<Self, PlotError> {
        if scenes.is_empty() {
            return Err(PlotError::Draw("no experiment".into()));
        }
        Ok(Self { scenes })
    }
}

/// Quartiles by linear interpolation of the sorted values.
fn quantile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = p * (sorted.len() - 1) as f64;
    let (i, f) = (h.floor() as usize, h - h.floor());
    if i + 1 < sorted.len() {
        sorted[i] + f * (sorted[i + 1] - sorted[i])
    } else {
        sorted[i]
    }
}

fn planner_columns(panel: Panel, count: usize) -> Vec<Panel> {
    let mut v = Panel::columns(panel.width.max(1) as u32, panel.height.max(1) as u32, count);
    for p in &mut v {
        p.x += panel.x;
        p.y += panel.y;
    }
    v
}

fn names_below<DB: DrawingBackend, Y: plotters::coord::ranged1d::Ranged<ValueType = f64>>(
    chart: &mut plotters::chart::ChartContext<
        '_,
        DB,
        plotters::coord::cartesian::Cartesian2d<plotters::coord::types::RangedCoordf64, Y>,
    >,
    names: &[String],
    y: f64,
) -> Result<(), PlotError> {
    let style = TextStyle::from((FAMILY, 13).into_font())
        .pos(Pos::new(HPos::Center, VPos::Top))
        .color(&palette::TEXT);
    chart
        .draw_series(names.iter().enumerate().map(|(i, n)| {
            plotters::element::EmptyElement::at((i as f64 + 0.5, y))
                + Text::new(n.clone(), (0, 7), style.clone())
        }))
        .map_err(draw_err)?;
    Ok(())
}

impl Figure for PlanBoxFigure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: Panel,
    ) -> Result<(), PlotError> {
        for ((scene, bench), p) in self
            .scenes
            .iter()
            .zip(planner_columns(panel, self.scenes.len()))
        {
            let area = area(root, p);
            let data: Vec<Vec<f64>> = bench
                .planners
                .iter()
                .map(|pl| {
                    let mut v: Vec<f64> = pl
                        .runs
                        .iter()
                        .filter_map(|r| match self.measure {
                            PlanMeasure::Time => Some(r.time_s * 1e3),
                            PlanMeasure::Length => r.simplified_solution_length,
                        })
                        .filter(|v| v.is_finite())
                        .collect();
                    v.sort_by(f64::total_cmp);
                    v
                })
                .collect();
            let names: Vec<String> = bench.planners.iter().map(|p| p.planner.clone()).collect();
            let n = names.len().max(1) as f64;
            let (title, desc) = match self.measure {
                PlanMeasure::Time => (
                    format!("{scene}: time to first solution ({} runs)", bench.runs),
                    "planning time, ms (log)",
                ),
                PlanMeasure::Length => (
                    format!("{scene}: smoothed path length (solved runs)"),
                    "joint-space length, rad",
                ),
            };
            let all = data.iter().flatten().copied();
            match self.measure {
                PlanMeasure::Time => {
                    let (lo, hi) = log_range(all);
                    let mut chart = ChartBuilder::on(&area)
                        .caption(title, (FAMILY, 16).into_font())
                        .margin(12)
                        .x_label_area_size(34)
                        .y_label_area_size(64)
                        .build_cartesian_2d(0.0..n, (lo..hi).log_scale())
                        .map_err(draw_err)?;
                    chart
                        .configure_mesh()
                        .disable_x_mesh()
                        .x_labels(0)
                        .y_desc(desc)
                        .y_label_formatter(&tick)
                        .label_style((FAMILY, 12))
                        .axis_desc_style((FAMILY, 14))
                        .light_line_style(RGBColor(235, 235, 235))
                        .draw()
                        .map_err(draw_err)?;
                    draw_boxes(&mut chart, &data)?;
                    names_below(&mut chart, &names, lo)?;
                }
                PlanMeasure::Length => {
                    let (mut lo, mut hi) =
                        all.fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
                    if !lo.is_finite() {
                        (lo, hi) = (0.0, 1.0);
                    }
                    let pad = ((hi - lo) * 0.1).max(0.05 * hi.max(1e-3));
                    let (lo, hi) = ((lo - pad).max(0.0), hi + pad);
                    let mut chart = ChartBuilder::on(&area)
                        .caption(title, (FAMILY, 16).into_font())
                        .margin(12)
                        .x_label_area_size(34)
                        .y_label_area_size(64)
                        .build_cartesian_2d(0.0..n, lo..hi)
                        .map_err(draw_err)?;
                    chart
                        .configure_mesh()
                        .disable_x_mesh()
                        .x_labels(0)
                        .y_desc(desc)
                        .y_label_formatter(&tick)
                        .label_style((FAMILY, 12))
                        .axis_desc_style((FAMILY, 14))
                        .light_line_style(RGBColor(235, 235, 235))
                        .draw()
                        .map_err(draw_err)?;
                    draw_boxes(&mut chart, &data)?;
                    names_below(&mut chart, &names, lo)?;
                }
            }
        }
        Ok(())
    }
}

fn draw_boxes<DB: DrawingBackend, Y: plotters::coord::ranged1d::Ranged<ValueType = f64>>(
    chart: &mut plotters::chart::ChartContext<
        '_,
        DB,
        plotters::coord::cartesian::Cartesian2d<plotters::coord::types::RangedCoordf64, Y>,
    >,
    data: &[Vec<f64>],
) -> Result<(), PlotError> {
    let edge = ShapeStyle::from(&palette::TEXT).stroke_width(1);
    for (i, v) in data.iter().enumerate() {
        if v.is_empty() {
            continue;
        }
        let c = scene_color(i);
        let x = i as f64 + 0.5;
        let (q1, q2, q3) = (quantile(v, 0.25), quantile(v, 0.5), quantile(v, 0.75));
        let iqr = q3 - q1;
        let lo_w = v
            .iter()
            .copied()
            .find(|&y| y >= q1 - 1.5 * iqr)
            .unwrap_or(q1);
        let hi_w = v
            .iter()
            .rev()
            .copied()
            .find(|&y| y <= q3 + 1.5 * iqr)
            .unwrap_or(q3);
        let w = 0.22;
        chart
            .draw_series([
                PathElement::new(vec![(x, lo_w), (x, q1)], edge),
                PathElement::new(vec![(x, q3), (x, hi_w)], edge),
                PathElement::new(vec![(x - w / 2.0, lo_w), (x + w / 2.0, lo_w)], edge),
                PathElement::new(vec![(x - w / 2.0, hi_w), (x + w / 2.0, hi_w)], edge),
            ])
            .map_err(draw_err)?;
        chart
            .draw_series([
                Rectangle::new([(x - w, q1), (x + w, q3)], c.mix(0.35).filled()),
                Rectangle::new([(x - w, q1), (x + w, q3)], edge),
            ])
            .map_err(draw_err)?;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(x - w, q2), (x + w, q2)],
                ShapeStyle::from(&c).stroke_width(3),
            )))
            .map_err(draw_err)?;
        chart
            .draw_series(
                v.iter()
                    .filter(|&&y| y < lo_w || y > hi_w)
                    .map(|&y| Circle::new((x, y), 3, ShapeStyle::from(&c).stroke_width(1))),
            )
            .map_err(draw_err)?;
    }
    Ok(())
}

impl Figure for PlanSuccessFigure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: Panel,
    ) -> Result<(), PlotError> {
        for ((scene, bench), p) in self
            .scenes
            .iter()
            .zip(planner_columns(panel, self.scenes.len()))
        {
            let area = area(root, p);
            let names: Vec<String> = bench.planners.iter().map(|p| p.planner.clone()).collect();
            let n = names.len().max(1) as f64;
            let mut chart = ChartBuilder::on(&area)
                .caption(
                    format!(
                        "{scene}: solved within {} s ({} runs)",
                        bench.time_limit_s, bench.runs
                    ),
                    (FAMILY, 16).into_font(),
                )
                .margin(12)
                .x_label_area_size(34)
                .y_label_area_size(56)
                .build_cartesian_2d(0.0..n, 0.0..112.0)
                .map_err(draw_err)?;
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(0)
                .y_desc("success rate, %")
                .y_labels(6)
                .y_label_formatter(&tick)
                .label_style((FAMILY, 12))
                .axis_desc_style((FAMILY, 14))
                .light_line_style(palette::BACKGROUND)
                .draw()
                .map_err(draw_err)?;
            let label = TextStyle::from((FAMILY, 13).into_font())
                .pos(Pos::new(HPos::Center, VPos::Bottom))
                .color(&palette::TEXT);
            for (i, pl) in bench.planners.iter().enumerate() {
                let rate = 100.0 * pl.success_rate();
                let x = i as f64 + 0.5;
                chart
                    .draw_series([
                        Rectangle::new([(x - 0.3, 0.0), (x + 0.3, rate)], scene_color(i).filled()),
                        Rectangle::new(
                            [(x - 0.3, 0.0), (x + 0.3, rate)],
                            ShapeStyle::from(&palette::TEXT).stroke_width(1),
                        ),
                    ])
                    .map_err(draw_err)?;
                chart
                    .draw_series(std::iter::once(Text::new(
                        format!("{rate:.0}%"),
                        (x, rate + 1.5),
                        label.clone(),
                    )))
                    .map_err(draw_err)?;
            }
            names_below(&mut chart, &names, 0.0)?;
        }
        Ok(())
    }
}

fn draw_err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Draw(e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::{BackendFigures, TreeFigures};

    /// A scene's figures as `bench_collision` gives them, `batched` or without batch path.
    fn bench(batched: bool) -> CollisionBench {
        let backend = |ns: f64, batch: f64| BackendFigures {
            ns_per_check: ns,
            batch_ns_per_check: batched.then_some(batch),
            collisions: 10,
        };
        let tree = (1..=4)
            .map(|depth| TreeFigures {
                depth,
                ns_per_check: 45.0,
                batch_ns_per_check: batched.then_some(21.0),
                collisions: 10 + 8 / depth as usize,
                false_positives: 8 / depth as usize,
                false_positive_rate: 0.4 / f64::from(depth),
                false_negatives: 0,
                margin_m: 0.25 / f64::from(1u32 << depth),
                worst_excess_m: None,
                beyond_margin: 0,
            })
            .collect();
        CollisionBench {
            samples: 100,
            seed: 1,
            rounds: 3,
            exact: backend(38.0, 23.0),
            parry: BackendFigures {
                batch_ns_per_check: None,
                ..backend(280.0, 0.0)
            },
            tree,
            exact_vs_parry: 0,
        }
    }

    /// The rows of a 960 × 680 figure of `scenes` with a pixel in the first scene's colour.
    fn coloured_rows(scenes: &[(String, CollisionBench)]) -> Vec<u32> {
        let figure = CollisionTradeoffFigure::new(scenes).expect("figure");
        let image = cspace_plot::render_rgb(&figure, 960, 680).expect("render");
        let c = scene_color(0);
        (0..image.height())
            .filter(|&y| {
                (0..image.width()).any(|x| {
                    let p = image.get_pixel(x, y).0;
                    p == [c.0, c.1, c.2]
                })
            })
            .collect()
    }

    /// Each decade's values once, from the range's first power of ten to its end.
    #[test]
    fn decade_ticks_name_each_value_once() {
        let t = decade_ticks(10.0, 700.0);
        assert_eq!(t.len(), 9 + 7);
        assert_eq!(t[0], 10.0);
        assert_eq!(t[9], 100.0);
        assert_eq!(*t.last().expect("ticks"), 700.0);
        let labels: Vec<String> = t.iter().map(tick).collect();
        let mut unique = labels.clone();
        unique.dedup();
        assert_eq!(labels, unique);
        assert!(decade_ticks(0.0, 10.0).is_empty());
        assert!(decade_ticks(f64::NAN, 10.0).is_empty());
    }

    /// The batched times are drawn: the hollow curve and square lie below the single checks'
    /// markers, where nothing is drawn without them.
    #[test]
    fn the_figure_draws_the_batched_times_below_the_single_ones() {
        // A second scene, faster and slower than the first, fixes the time axis's range, so
        // that the two figures' rows compare.
        let mut pin = bench(false);
        pin.exact.ns_per_check = 5.0;
        pin.parry.ns_per_check = 500.0;
        for t in &mut pin.tree {
            t.ns_per_check = 6.0;
        }
        let with = coloured_rows(&[("seed".into(), bench(true)), ("pin".into(), pin.clone())]);
        let without = coloured_rows(&[("seed".into(), bench(false)), ("pin".into(), pin)]);
        let lowest = |rows: &[u32]| rows.iter().copied().max().unwrap_or(0);
        // Legend rows aside, the scene's colour reaches lower rows (faster times) with the
        // batched figures.
        assert!(
            lowest(&with) > lowest(&without) + 20,
            "batched rows down to {}, single down to {}",
            lowest(&with),
            lowest(&without)
        );
        assert!(with.len() > without.len());
    }
}
