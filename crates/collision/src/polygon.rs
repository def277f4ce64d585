//! Simple polygons (convex or not) as solid obstacles, and their convex decomposition.

use crate::geometry::segments_intersect;
use crate::shapes::ShapeError;
use nalgebra::Point2;

/// A solid simple polygon: its boundary and everything inside it. Convex or not.
///
/// The vertices are kept counter-clockwise (a clockwise input is reversed). Because parry's
/// polylines are only boundaries, the solid is split once, at construction, into convex parts
/// (ear-clipping, then Hertel–Mehlhorn merging of triangles across diagonals that keep the union
/// convex); the union of the parts is exactly the polygon.
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    vertices: Vec<Point2<f64>>,
    parts: Vec<Vec<Point2<f64>>>,
    center: Point2<f64>,
    radius: f64,
}

/// Twice the signed area (positive when counter-clockwise).
fn signed_area2(v: &[Point2<f64>]) -> f64 {
    let n = v.len();
    (0..n)
        .map(|i| {
            let a = v[i];
            let b = v[(i + 1) % n];
            a.x * b.y - b.x * a.y
        })
        .sum()
}

#[inline]
fn cross(o: Point2<f64>, a: Point2<f64>, b: Point2<f64>) -> f64 {
    (a - o).perp(&(b - o))
}

impl Polygon {
    /// A polygon with these vertices, in either orientation.
    ///
    /// Fails when there are fewer than 3 vertices, a coordinate is not finite, two consecutive
    /// vertices coincide, the area is zero, or two non-adjacent edges touch or cross.
    ///
    /// # Example
    /// ```
    /// use cspace_collision::Polygon;
    /// use nalgebra::Point2;
    /// let notch = Polygon::new(vec![
    ///     Point2::new(0.0, 0.0), Point2::new(2.0, 0.0), Point2::new(2.0, 2.0),
    ///     Point2::new(1.0, 1.0), Point2::new(0.0, 2.0),
    /// ])?;
    /// assert!(notch.contains(Point2::new(0.5, 1.2)));
    /// assert!(!notch.contains(Point2::new(1.0, 1.5))); // inside the notch
    /// assert!(notch.convex_parts().len() >= 2);
    /// # Ok::<(), cspace_collision::ShapeError>(())
    /// ```
    pub fn new(mut vertices: Vec<Point2<f64>>) -> Result<Self, ShapeError> {
        let n = vertices.len();
        if n < 3 {
            return Err(ShapeError::TooFewVertices { count: n });
        }
        if vertices
            .iter()
            .any(|p| !p.x.is_finite() || !p.y.is_finite())
        {
            return Err(ShapeError::NonFinite);
        }
        for i in 0..n {
            let j = (i + 1) % n;
            if vertices[i] == vertices[j] {
                return Err(ShapeError::RepeatedVertex {
                    first: i.min(j),
                    second: i.max(j),
                });
            }
        }
        for i in 0..n {
            for j in i + 1..n {
                // Adjacent edges share a vertex by construction.
                if j == i + 1 || (i == 0 && j == n - 1) {
                    continue;
                }
                let (a, b) = (vertices[i], vertices[(i + 1) % n]);
                let (c, d) = (vertices[j], vertices[(j + 1) % n]);
                if segments_intersect(a, b, c, d) {
                    return Err(ShapeError::SelfIntersecting {
                        first: i,
                        second: j,
                    });
                }
            }
        }
        let area2 = signed_area2(&vertices);
        let scale = vertices
            .iter()
            .map(|p| p.coords.norm_squared())
            .fold(0.0f64, f64::max)
            .max(f64::MIN_POSITIVE);
        if !area2.is_finite() || area2.abs() <= 1e-14 * scale {
            return Err(ShapeError::ZeroArea);
        }
        // Adjacent edges that fold back onto each other (a spike of zero width) also make the
        // polygon non-simple.
        for i in 0..n {
            let (p, v, q) = (
                vertices[(i + n - 1) % n],
                vertices[i],
                vertices[(i + 1) % n],
            );
            if cross(p, v, q) == 0.0 && (v - p).dot(&(q - v)) < 0.0 {
                return Err(ShapeError::SelfIntersecting {
                    first: (i + n - 1) % n,
                    second: i,
                });
            }
        }
        if area2 < 0.0 {
            vertices.reverse();
        }
        let parts = merge_convex(&vertices, ear_clip(&vertices));
        let (center, radius) = bounding_circle(&vertices);
        Ok(Self {
            vertices,
            parts,
            center,
            radius,
        })
    }

    /// The vertices, counter-clockwise.
    pub fn vertices(&self) -> &[Point2<f64>] {
        &self.vertices
    }

    /// Convex pieces whose union is the polygon, each counter-clockwise.
    pub fn convex_parts(&self) -> &[Vec<Point2<f64>>] {
        &self.parts
    }

    /// Whether the polygon is convex (it is then its own single part).
    pub fn is_convex(&self) -> bool {
        self.parts.len() == 1
    }

    /// A circle enclosing the polygon (centre of the bounding box, farthest vertex), for culling.
    pub fn bounding_circle(&self) -> (Point2<f64>, f64) {
        (self.center, self.radius)
    }

    /// Whether `p` lies in the closed polygon (boundary included).
    pub fn contains(&self, p: Point2<f64>) -> bool {
        self.parts.iter().any(|part| {
            let n = part.len();
            (0..n).all(|i| cross(part[i], part[(i + 1) % n], p) >= 0.0)
        })
    }
}

fn bounding_circle(v: &[Point2<f64>]) -> (Point2<f64>, f64) {
    let (mut lo, mut hi) = (v[0], v[0]);
    for p in v {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let c = nalgebra::center(&lo, &hi);
    let r = v.iter().map(|p| (p - c).norm()).fold(0.0, f64::max);
    (c, r)
}

/// Ear-clipping triangulation of a simple counter-clockwise polygon. Returns triangles as index
/// triples. Collinear vertices are kept (they become degenerate-free ears later or stay as
/// vertices of merged parts).
fn ear_clip(v: &[Point2<f64>]) -> Vec<[usize; 3]> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    let mut tris = Vec::with_capacity(v.len().saturating_sub(2));
    let mut guard = 0usize;
    while idx.len() > 3 && guard < 10 * v.len() * v.len() + 10 {
        guard += 1;
        let m = idx.len();
        let mut clipped = false;
        for k in 0..m {
            let (ia, ib, ic) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
            let (a, b, c) = (v[ia], v[ib], v[ic]);
            if cross(a, b, c) <= 0.0 {
                continue; // reflex or collinear: not an ear tip
            }
            let blocked = idx.iter().any(|&j| {
                if j == ia || j == ib || j == ic {
                    return false;
                }
                let p = v[j];
                cross(a, b, p) >= 0.0 && cross(b, c, p) >= 0.0 && cross(c, a, p) >= 0.0
            });
            if !blocked {
                tris.push([ia, ib, ic]);
                idx.remove(k);
                clipped = true;
                break;
            }
        }
        if !clipped {
            // Only collinear runs are left: drop a collinear vertex (it adds no area).
            let m = idx.len();
            if let Some(k) = (0..m).find(|&k| {
                let (a, b, c) = (v[idx[(k + m - 1) % m]], v[idx[k]], v[idx[(k + 1) % m]]);
                cross(a, b, c) == 0.0
            }) {
                idx.remove(k);
            } else {
                break;
            }
        }
    }
    if idx.len() == 3 && cross(v[idx[0]], v[idx[1]], v[idx[2]]) > 0.0 {
        tris.push([idx[0], idx[1], idx[2]]);
    }
    tris
}

/// Hertel–Mehlhorn: merge neighbouring pieces across a shared edge while the union stays convex.
fn merge_convex(v: &[Point2<f64>], tris: Vec<[usize; 3]>) -> Vec<Vec<Point2<f64>>> {
    let mut parts: Vec<Vec<usize>> = tris.into_iter().map(|t| t.to_vec()).collect();
    let is_convex = |p: &[usize]| {
        let n = p.len();
        (0..n).all(|i| cross(v[p[i]], v[p[(i + 1) % n]], v[p[(i + 2) % n]]) >= 0.0)
    };
    let mut merged = true;
    while merged {
        merged = false;
        'outer: for i in 0..parts.len() {
            for j in i + 1..parts.len() {
                if let Some(u) = union_across_edge(&parts[i], &parts[j])
                    && is_convex(&u)
                {
                    parts[i] = u;
                    parts.swap_remove(j);
                    merged = true;
                    break 'outer;
                }
            }
        }
    }
    parts
        .into_iter()
        .map(|p| p.into_iter().map(|i| v[i]).collect())
        .collect()
}

/// The union of two counter-clockwise index polygons sharing an edge (a→b in `p`, b→a in `q`).
fn union_across_edge(p: &[usize], q: &[usize]) -> Option<Vec<usize>> {
    let (n, m) = (p.len(), q.len());
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        for j in 0..m {
            if q[j] == b && q[(j + 1) % m] == a {
                // Walk p from b round to a, then q from a round to b (exclusive ends).
                let mut out = Vec::with_capacity(n + m - 2);
                for k in 0..n {
                    out.push(p[(i + 1 + k) % n]);
                }
                for k in 2..m {
                    out.push(q[(j + k) % m]);
                }
                // `out` now starts at b, runs through p to a, then q's vertices strictly between.
                return Some(out);
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(v: &[(f64, f64)]) -> Vec<Point2<f64>> {
        v.iter().map(|&(x, y)| Point2::new(x, y)).collect()
    }

    fn area_of_parts(p: &Polygon) -> f64 {
        p.convex_parts().iter().map(|q| signed_area2(q) / 2.0).sum()
    }

    #[test]
    fn square_is_one_convex_part() {
        let p = Polygon::new(pts(&[(0., 0.), (1., 0.), (1., 1.), (0., 1.)])).expect("square");
        assert!(p.is_convex());
        assert!((area_of_parts(&p) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn clockwise_input_is_reversed() {
        let p = Polygon::new(pts(&[(0., 0.), (0., 1.), (1., 1.), (1., 0.)])).expect("square");
        assert!(signed_area2(p.vertices()) > 0.0);
    }

    #[test]
    fn non_convex_parts_cover_exactly() {
        let v = pts(&[(0., 0.), (4., 0.), (4., 3.), (2., 1.), (0., 3.)]);
        let p = Polygon::new(v.clone()).expect("notch");
        assert!(p.convex_parts().len() >= 2);
        assert!((area_of_parts(&p) - signed_area2(&v) / 2.0).abs() < 1e-12);
        assert!(p.contains(Point2::new(0.5, 2.0)));
        assert!(!p.contains(Point2::new(2.0, 2.0)));
        assert!(
            p.contains(Point2::new(2.0, 1.0)),
            "notch vertex is on the boundary"
        );
    }

    #[test]
    fn comb_polygon_decomposes() {
        // A comb with 5 teeth: strongly non-convex.
        let mut v = vec![(0.0, 0.0), (10.0, 0.0)];
        for k in (0..5).rev() {
            let x = 2.0 * k as f64;
            v.push((x + 2.0, 5.0));
            v.push((x + 1.0, 5.0));
            v.push((x + 1.0, 1.0));
            v.push((x, 1.0));
        }
        v.pop();
        v.push((0.0, 5.0));
        let poly = pts(&v);
        let p = Polygon::new(poly.clone()).expect("comb");
        assert!((area_of_parts(&p) - signed_area2(&poly) / 2.0).abs() < 1e-9);
        for part in p.convex_parts() {
            let n = part.len();
            assert!((0..n).all(|i| cross(part[i], part[(i + 1) % n], part[(i + 2) % n]) >= 0.0));
        }
    }

    #[test]
    fn bad_polygons_are_refused() {
        assert_eq!(
            Polygon::new(pts(&[(0., 0.), (1., 0.)])),
            Err(ShapeError::TooFewVertices { count: 2 })
        );
        assert!(matches!(
            Polygon::new(pts(&[(0., 0.), (1., 0.), (1., 0.), (0., 1.)])),
            Err(ShapeError::RepeatedVertex { .. })
        ));
        assert_eq!(
            Polygon::new(pts(&[(0., 0.), (1., 1.), (2., 2.)])),
            Err(ShapeError::ZeroArea)
        );
        assert!(matches!(
            Polygon::new(pts(&[(0., 0.), (1., 1.), (1., 0.), (0., 1.)])),
            Err(ShapeError::SelfIntersecting { .. })
        ));
        assert_eq!(
            Polygon::new(pts(&[(0., 0.), (f64::NAN, 0.), (0., 1.)])),
            Err(ShapeError::NonFinite)
        );
    }
}
