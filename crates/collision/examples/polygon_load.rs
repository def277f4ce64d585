//! How long polygons take to build (their checks and convex decomposition), for issue 28.15.
//!
//! First 195 convex and 195 non-convex (every 8th vertex pulled in) 512-vertex polygons: the
//! scene's total vertex limit, 100 000, in the largest polygons allowed. Convex ones skip the
//! decomposition (with parry's ear clipping and merge they took 17 s); non-convex ones took
//! 4.0 s with it (20.6 ms each), about 35 ms with spade's triangulation and the linear merge.
//! Then the time per non-convex polygon (dented, and a comb) at 64, 512 and 4096 vertices,
//! which shows the scaling.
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

/// A comb with 4 `teeth` + 4 vertices: teeth one unit wide, slots one unit wide between them.
fn comb(teeth: usize) -> Vec<Point2<f64>> {
    let w = 2.0 * teeth as f64;
    let mut v = vec![(0.0, 0.0), (w / 3.0, 0.0), (2.0 * w / 3.0, 0.0), (w, 0.0)];
    for k in (0..teeth).rev() {
        let x = 2.0 * k as f64;
        v.extend([(x + 2.0, 1.0), (x + 1.0, 1.0), (x + 1.0, 5.0), (x, 5.0)]);
    }
    v.into_iter().map(|(x, y)| Point2::new(x, y)).collect()
}

/// Seconds per `Polygon::new` of `v`, the best of `repeats` rounds, and the part count.
fn time_one(
    v: &[Point2<f64>],
    repeats: usize,
) -> Result<(f64, usize), cspace_collision::ShapeError> {
    let mut best = f64::INFINITY;
    let mut parts = 0;
    for _ in 0..repeats {
        let input = v.to_vec();
        let t = Instant::now();
        let p = Polygon::new(input)?;
        best = best.min(t.elapsed().as_secs_f64());
        parts = p.convex_parts().len();
    }
    Ok((best, parts))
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
    println!("per non-convex polygon (best of 3):");
    for n in [64, 512, 4096] {
        let (dented, dented_parts) = time_one(&polygon(n, 0.0, 0.0, 1.0, Some(8)), 3)?;
        let (combed, comb_parts) = time_one(&comb((n - 4) / 4), 3)?;
        println!(
            "  n = {n:4}: dented {:8.3} ms ({dented_parts} parts), comb {:8.3} ms ({comb_parts} parts)",
            1e3 * dented,
            1e3 * combed
        );
    }
    Ok(())
}
