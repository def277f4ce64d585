//! Closed-form angular intervals: for a segment of length `L` turning about a fixed point `E`,
//! the directions in which it touches a disc or a polygon (grown by the link radius).

use cspace_arm::wrap_angle;
use cspace_collision::{Polygon, geometry::segment_point_distance_squared};
use nalgebra::{Point2, Vector2};

/// A closed interval of directions `[lo, hi]` (radians, `hi − lo < 2π`), or every direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Arc {
    /// Every direction.
    Full,
    /// Directions `lo..=hi` (not wrapped: `hi` may exceed `π`).
    Span(f64, f64),
}

/// Directions `φ` in which the segment `E + t·(cos φ, sin φ)`, `t ∈ [0, L]`, comes within `rho`
/// of `center` (a closed disc of radius `rho > 0`, the link radius already added).
///
/// The distance from the centre to the segment grows with the angle `|α|` between the link and
/// the direction to the centre, so the set is one arc `ψ ± β` around that direction `ψ`:
/// - centre within `rho` of `E`: every direction;
/// - centre farther than `L + rho`: none;
/// - if `d² − rho² ≤ L²` the boundary contact is on the link's side, `sin β = rho / d`;
/// - otherwise it is at the tip: `β` is the angle at `E` of the triangle with sides
///   `d, L, rho`, computed by the numerically stable half-angle formula.
#[inline]
pub fn disc_arc(e: Point2<f64>, len: f64, center: Point2<f64>, rho: f64) -> Option<Arc> {
    let w = center - e;
    let d2 = w.norm_squared();
    if d2 <= rho * rho {
        return Some(Arc::Full);
    }
    let reach = len + rho;
    if d2 > reach * reach {
        return None;
    }
    let d = d2.sqrt();
    let psi = w.y.atan2(w.x);
    let beta = if d2 - rho * rho <= len * len {
        rho.atan2((d2 - rho * rho).sqrt())
    } else {
        // Triangle with sides d, len (adjacent to the angle) and rho (opposite).
        let s = 0.5 * (d + len + rho);
        let num = ((s - d) * (s - len)).max(0.0);
        let den = (s * (s - rho)).max(0.0);
        2.0 * num.sqrt().atan2(den.sqrt())
    };
    Some(Arc::Span(psi - beta, psi + beta))
}

/// Directions in which the segment of length `len` from `e` meets the segment `[a, b]`, for `e`
/// not on `[a, b]`: the part of `[a, b]` within `len` of `e` (a chord of the disc of radius
/// `len`, in closed form) seen from `e`.
#[inline]
pub fn segment_arc(e: Point2<f64>, len: f64, a: Point2<f64>, b: Point2<f64>) -> Option<Arc> {
    let d = b - a;
    let f = a - e;
    let qa = d.norm_squared();
    if qa == 0.0 {
        return None;
    }
    let qb = f.dot(&d);
    let qc = f.norm_squared() - len * len;
    let disc = qb * qb - qa * qc;
    if disc < 0.0 {
        return None;
    }
    let root = disc.sqrt();
    let t0 = ((-qb - root) / qa).max(0.0);
    let t1 = ((-qb + root) / qa).min(1.0);
    if t0 > t1 {
        return None;
    }
    let x0: Vector2<f64> = f + d * t0;
    let x1: Vector2<f64> = f + d * t1;
    let p0 = x0.y.atan2(x0.x);
    let p1 = x1.y.atan2(x1.x);
    let delta = wrap_angle(p1 - p0);
    Some(if delta >= 0.0 {
        Arc::Span(p0, p0 + delta)
    } else {
        Arc::Span(p1, p1 - delta)
    })
}

/// Every arc of directions in which the capsule of radius `radius` around the segment of
/// length `len` from `e` touches the solid polygon, passed to `out`. Returns `true` (and
/// passes nothing) when `e` itself is within `radius` of the polygon: every direction touches.
///
/// With `e` outside the polygon grown by `radius`, the segment touches the grown polygon iff it
/// meets one of its boundary pieces: an edge of the polygon, an edge shifted by `±radius` along
/// its normal, or a disc of radius `radius` about a vertex (the grown polygon is the polygon,
/// the edge rectangles and the vertex discs, and a segment entering one of them from outside
/// crosses its boundary; the rectangles' short sides lie inside the vertex discs).
pub fn polygon_arcs(
    e: Point2<f64>,
    len: f64,
    radius: f64,
    polygon: &Polygon,
    mut out: impl FnMut(Arc),
) -> bool {
    let v = polygon.vertices();
    let n = v.len();
    let r2 = radius * radius;
    if polygon.contains(e)
        || (0..n).any(|i| segment_point_distance_squared(v[i], v[(i + 1) % n], e) <= r2)
    {
        return true;
    }
    for i in 0..n {
        let (a, b) = (v[i], v[(i + 1) % n]);
        if let Some(arc) = segment_arc(e, len, a, b) {
            out(arc);
        }
        if radius > 0.0 {
            let t = b - a;
            let normal = Vector2::new(t.y, -t.x) * (radius / t.norm());
            for s in [normal, -normal] {
                if let Some(arc) = segment_arc(e, len, a + s, b + s) {
                    out(arc);
                }
            }
            if let Some(arc) = disc_arc(e, len, a, radius) {
                out(arc);
            }
        }
    }
    false
}
