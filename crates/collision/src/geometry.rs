//! Closed-form planar primitives shared by the back ends.

use nalgebra::Point2;

/// The point of segment `[a, b]` closest to `p`.
#[inline]
pub fn closest_point_on_segment(a: Point2<f64>, b: Point2<f64>, p: Point2<f64>) -> Point2<f64> {
    let ab = b - a;
    let len2 = ab.norm_squared();
    if len2 == 0.0 {
        return a;
    }
    let t = ((p - a).dot(&ab) / len2).clamp(0.0, 1.0);
    a + ab * t
}

/// Squared distance from `p` to segment `[a, b]`.
#[inline]
pub fn segment_point_distance_squared(a: Point2<f64>, b: Point2<f64>, p: Point2<f64>) -> f64 {
    (closest_point_on_segment(a, b, p) - p).norm_squared()
}

/// Distance from `p` to segment `[a, b]`.
#[inline]
pub fn segment_point_distance(a: Point2<f64>, b: Point2<f64>, p: Point2<f64>) -> f64 {
    segment_point_distance_squared(a, b, p).sqrt()
}

#[inline]
fn cross(o: Point2<f64>, a: Point2<f64>, b: Point2<f64>) -> f64 {
    (a - o).perp(&(b - o))
}

/// Whether segments `[a, b]` and `[c, d]` share a point (touching counts).
pub fn segments_intersect(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>, d: Point2<f64>) -> bool {
    let d1 = cross(c, d, a);
    let d2 = cross(c, d, b);
    let d3 = cross(a, b, c);
    let d4 = cross(a, b, d);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |p: Point2<f64>, q: Point2<f64>, r: Point2<f64>, o: f64| {
        o == 0.0
            && r.x >= p.x.min(q.x)
            && r.x <= p.x.max(q.x)
            && r.y >= p.y.min(q.y)
            && r.y <= p.y.max(q.y)
    };
    on(c, d, a, d1) || on(c, d, b, d2) || on(a, b, c, d3) || on(a, b, d, d4)
}

/// Distance between segments `[a, b]` and `[c, d]` (0 when they cross or touch).
pub fn segment_segment_distance(
    a: Point2<f64>,
    b: Point2<f64>,
    c: Point2<f64>,
    d: Point2<f64>,
) -> f64 {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    segment_point_distance_squared(a, b, c)
        .min(segment_point_distance_squared(a, b, d))
        .min(segment_point_distance_squared(c, d, a))
        .min(segment_point_distance_squared(c, d, b))
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_segment_distance_cases() {
        let a = Point2::new(0.0, 0.0);
        let b = Point2::new(2.0, 0.0);
        assert_eq!(segment_point_distance(a, b, Point2::new(1.0, 1.0)), 1.0);
        assert_eq!(segment_point_distance(a, b, Point2::new(3.0, 0.0)), 1.0);
        assert_eq!(segment_point_distance(a, b, Point2::new(-3.0, 4.0)), 5.0);
        assert_eq!(segment_point_distance(a, a, Point2::new(0.0, 2.0)), 2.0);
    }

    #[test]
    fn segment_segment_cases() {
        let o = Point2::origin;
        assert_eq!(
            segment_segment_distance(
                o(),
                Point2::new(1.0, 1.0),
                Point2::new(0.0, 1.0),
                Point2::new(1.0, 0.0)
            ),
            0.0
        );
        assert_eq!(
            segment_segment_distance(
                o(),
                Point2::new(1.0, 0.0),
                Point2::new(0.0, 1.0),
                Point2::new(1.0, 1.0)
            ),
            1.0
        );
        // Collinear, touching end to end.
        assert!(segments_intersect(
            o(),
            Point2::new(1.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(2.0, 0.0)
        ));
        // Collinear, apart.
        assert_eq!(
            segment_segment_distance(
                o(),
                Point2::new(1.0, 0.0),
                Point2::new(2.0, 0.0),
                Point2::new(3.0, 0.0)
            ),
            1.0
        );
    }
}
