//! How long polygons take to build (their checks and convex decomposition), for issue 28.15:
//! 195 convex 512-vertex polygons (the scene's total vertex limit, 100 000, in the largest
//! polygons allowed) took 17 s before convex polygons skipped the decomposition. Also the
//! same count of non-convex ones (every 8th vertex pulled in), which are decomposed.
//!
//! `cargo run --release -p cspace-collide --example polygon_load`

use cspace_collision::Polygon;
use nalgebra::Point2;
use std::time::Instant;

/// A regular `n`-gon about `(cx, cy)`, every `dent`-th vertex pulled half-way in.
fn polygon(n: usize, cx: f64, cy: f64, r: f64, dent: Option<usize>) -> Vec<Point2<f64>> {
    (0..n)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            let r = match dent {
                Some(d) if i % d == 0 => r / 2.0,
                _ => r,
            };
            Point2::new(cx + r * t.cos(), cy + r * t.sin())
        })
        .collect()
}

fn main() -> Result<(), cspace_collision::ShapeError> {
    const COUNT: usize = 195;
    const VERTICES: usize = 512;
    for (label, dent) in [("convex", None), ("non-convex", Some(8))] {
        let inputs: Vec<_> = (0..COUNT)
            .map(|k| {
                let (cx, cy) = (0.05 + (k % 15) as f64 * 0.06, 0.05 + (k / 15) as f64 * 0.07);
                polygon(VERTICES, cx, cy, 0.02, dent)
            })
            .collect();
        let t = Instant::now();
        let mut parts = 0;
        for v in inputs {
            parts += Polygon::new(v)?.convex_parts().len();
        }
        let s = t.elapsed().as_secs_f64();
        println!(
            "{COUNT} {label} {VERTICES}-vertex polygons: {s:.3} s ({:.2} ms each), {parts} convex parts",
            1e3 * s / COUNT as f64
        );
    }
    Ok(())
}
