//! Draws the broad-phase curve (`docs/scale.png` in the repository): time per configuration
//! check against the number of obstacles, per back end, from the criterion estimates of
//! `benches/scale.rs` (the mean of each bench), on log-log axes, with the 10× goal for the exact
//! back end and, when a second directory is given, the same bench before the broad phase
//! (dashed).
//!
//! ```text
//! cargo bench --bench scale -- --warm-up-time 1 --measurement-time 2
//! cargo run --release --example scale_figure -- target/criterion docs/scale.png [BEFORE_DIR]
//! ```

use cspace_plot::FONT_BYTES;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};
use std::path::{Path, PathBuf};

const COUNTS: [usize; 5] = [10, 100, 1_000, 10_000, 100_000];
const BACKENDS: [(&str, RGBColor); 3] = [
    ("exact", RGBColor(0, 114, 178)),
    ("tree", RGBColor(0, 158, 115)),
    ("parry", RGBColor(213, 94, 0)),
];

/// The mean (ns) of bench `scale/<backend>/<n>` under a criterion directory, if it ran.
fn mean_ns(dir: &Path, backend: &str, n: usize) -> Option<f64> {
    let path = dir
        .join(format!("scale_{backend}"))
        .join(n.to_string())
        .join("new/estimates.json");
    let text = std::fs::read_to_string(path).ok()?;
    let json: serde_json::Value = serde_json::from_str(&text).ok()?;
    json["mean"]["point_estimate"].as_f64()
}

fn curve(dir: &Path, backend: &str) -> Vec<(f64, f64)> {
    COUNTS
        .iter()
        .filter_map(|&n| mean_ns(dir, backend, n).map(|t| (n as f64, t)))
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [now, out, rest @ ..] = args.as_slice() else {
        return Err("usage: scale_figure CRITERION_DIR OUT.png [BEFORE_CRITERION_DIR]".into());
    };
    let before = rest.first().map(PathBuf::from);
    register_font("sans-serif", FontStyle::Normal, FONT_BYTES)
        .map_err(|_| "cannot register the embedded font")?;
    let now = PathBuf::from(now);
    let curves: Vec<_> = BACKENDS
        .iter()
        .map(|&(b, c)| (b, c, curve(&now, b)))
        .collect();
    let old: Vec<_> = match &before {
        Some(dir) => BACKENDS
            .iter()
            .map(|&(b, c)| (b, c, curve(dir, b)))
            .collect(),
        None => Vec::new(),
    };
    let all = curves
        .iter()
        .chain(&old)
        .flat_map(|(_, _, v)| v.iter().map(|p| p.1));
    let (lo, hi) = all.fold((f64::INFINITY, 0.0f64), |(l, h), t| (l.min(t), h.max(t)));
    if !lo.is_finite() {
        return Err(format!("no estimates under {}", now.display()).into());
    }

    let root = BitMapBackend::new(out, (900, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Time per configuration check vs obstacles (2 links of 0.5 m, discs of r = 0.5/n m)",
            ("sans-serif", 20),
        )
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(
            (5.0f64..200_000.0).log_scale(),
            (lo / 2.0..hi * 2.0).log_scale(),
        )?;
    chart
        .configure_mesh()
        .x_desc("obstacles in reach")
        .y_desc("ns per check (criterion mean)")
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| {
            if *y >= 1e6 {
                format!("{:.0} ms", y / 1e6)
            } else if *y >= 1e3 {
                format!("{:.0} µs", y / 1e3)
            } else {
                format!("{y:.0} ns")
            }
        })
        .label_style(("sans-serif", 14))
        .draw()?;
    for (name, color, points) in &old {
        chart
            .draw_series(DashedLineSeries::new(
                points.iter().copied(),
                6,
                4,
                color.mix(0.6).stroke_width(2),
            ))?
            .label(format!("{name}, before (every obstacle tested)"))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.mix(0.6).stroke_width(2))
            });
    }
    for (name, color, points) in &curves {
        chart
            .draw_series(LineSeries::new(
                points.iter().copied(),
                color.stroke_width(3),
            ))?
            .label(format!("{name}, broad phase"))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(3))
            });
        chart.draw_series(points.iter().map(|&p| Circle::new(p, 4, color.filled())))?;
    }
    // The goal: exact at 10 000 within 10× of exact at 10.
    if let Some(&(_, t10)) = curves[0].2.first() {
        let goal = RGBColor(120, 120, 120);
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(10.0, 10.0 * t10), (10_000.0, 10.0 * t10)],
                goal.stroke_width(1),
            )))?
            .label("goal: exact at 10 000 ≤ 10 × exact at 10")
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], goal.stroke_width(1))
            });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()?;
    root.present()?;
    for (name, _, points) in &curves {
        let row: Vec<String> = points
            .iter()
            .map(|(n, t)| format!("{n:.0}: {t:.0} ns"))
            .collect();
        println!("{name}: {}", row.join(", "));
    }
    println!("wrote {out}");
    Ok(())
}
