//! Simple polygons (convex or not) as solid obstacles, and their convex decomposition.

use crate::convert::{from_parry, to_parry};
use crate::geometry::segments_intersect;
use crate::shapes::ShapeError;
use nalgebra::Point2;
use parry2d_f64::shape::TriMesh;
use parry2d_f64::transformation::hertel_mehlhorn;

/// A solid simple polygon: its boundary and everything inside it. Convex or not.
///
/// The vertices are kept counter-clockwise (a clockwise input is reversed). Because parry's
/// polylines are only boundaries, the solid is split once, at construction, into convex parts
/// (a convex polygon is its own part): spade's constrained Delaunay triangulation, then a
/// linear Hertel–Mehlhorn merge, O(n log n) in all; the union of the parts is exactly the
/// polygon.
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
    /// vertices coincide, the area is zero, or two non-adjacent edges touch or cross (and, in
    /// principle, when no triangulation is found: [`ShapeError::Untriangulable`]).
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
        if let Some((first, second)) = first_crossing(&vertices) {
            return Err(ShapeError::SelfIntersecting { first, second });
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
        // A convex polygon is its own single part: the decomposition is skipped (with parry's
        // quadratic one, 195 convex 512-gons took 17 s to load).
        let parts = if is_convex_ccw(&vertices) {
            vec![vertices.clone()]
        } else {
            convex_decomposition(&vertices).ok_or(ShapeError::Untriangulable)?
        };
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

/// The first pair `(i, j)`, `i < j`, in lexicographic order, of non-adjacent edges that touch
/// or cross (edge `i` runs from vertex `i` to the next), as the plain double loop finds it; by
/// sort and sweep on the edges' x-extents, so only pairs whose boxes overlap are tested (near
/// linear for the usual polygon rather than n²/2 tests). Coordinates are finite.
fn first_crossing(v: &[Point2<f64>]) -> Option<(usize, usize)> {
    let n = v.len();
    let ends = |i: usize| (v[i], v[(i + 1) % n]);
    let lo = |i: usize| v[i].x.min(v[(i + 1) % n].x);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| lo(a).total_cmp(&lo(b)));
    let mut best: Option<(usize, usize)> = None;
    for (k, &e) in order.iter().enumerate() {
        let (a, b) = ends(e);
        let (hi_x, lo_y, hi_y) = (a.x.max(b.x), a.y.min(b.y), a.y.max(b.y));
        for &f in &order[k + 1..] {
            if lo(f) > hi_x {
                break;
            }
            let (i, j) = (e.min(f), e.max(f));
            // Adjacent edges share a vertex by construction.
            if j == i + 1 || (i == 0 && j == n - 1) {
                continue;
            }
            let (c, d) = ends(f);
            if c.y.max(d.y) < lo_y || c.y.min(d.y) > hi_y {
                continue;
            }
            if best.is_none_or(|p| (i, j) < p) && segments_intersect(a, b, c, d) {
                best = Some((i, j));
            }
        }
    }
    best
}

/// Whether the simple counter-clockwise polygon `v` is convex: no vertex turns right
/// (collinear vertices allowed). For a simple polygon that is enough: left turns only and no
/// crossing edges make the boundary wind once around a convex region.
fn is_convex_ccw(v: &[Point2<f64>]) -> bool {
    let n = v.len();
    (0..n).all(|i| cross(v[(i + n - 1) % n], v[i], v[(i + 1) % n]) >= 0.0)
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

/// Convex parts whose union is the simple counter-clockwise polygon `v`, each
/// counter-clockwise, in O(n log n): spade's constrained Delaunay triangulation of the
/// polygon ([`triangulate`]), then the Hertel–Mehlhorn merge over its adjacency
/// ([`merge_convex`], linear). Hertel–Mehlhorn gives at most four times the fewest convex
/// parts. Should spade refuse the polygon (a coordinate outside its range, below about 1.8e-43
/// in magnitude and not zero), parry's ear clipping and merge, quadratic, decompose it instead.
/// The test `decomposes_random_polygons` checks the parts on random simple polygons (collinear
/// vertices included): convex, the areas adding up, and containment equal to a crossing-number
/// test. `None` when no triangulation is found.
fn convex_decomposition(v: &[Point2<f64>]) -> Option<Vec<Vec<Point2<f64>>>> {
    match triangulate(v) {
        Some(triangles) => Some(merge_convex(v, &triangles)),
        None => parry_decomposition(v),
    }
}

/// The decomposition by parry's ear clipping (`TriMesh::from_polygon`) and Hertel–Mehlhorn
/// merge (`hertel_mehlhorn`): both quadratic in the vertex count (about 20 ms for a 512-gon).
fn parry_decomposition(v: &[Point2<f64>]) -> Option<Vec<Vec<Point2<f64>>>> {
    let mesh = TriMesh::from_polygon(v.iter().map(|p| to_parry(*p)).collect())?;
    Some(
        hertel_mehlhorn(mesh.vertices(), mesh.indices())
            .into_iter()
            .map(|part| part.into_iter().map(from_parry).collect())
            .collect(),
    )
}

/// Marks a half-edge without a twin (a boundary edge) in [`merge_convex`].
const NO_TWIN: usize = usize::MAX;

/// The triangles (vertex indices, counter-clockwise) that tile the simple counter-clockwise
/// polygon `v`, and for each triangle's edge `k` (from corner `k` to corner `k + 1`) the
/// half-edge `3 t + k` of the neighbouring triangle `t` across it, or [`NO_TWIN`] on the
/// boundary. From spade's constrained Delaunay triangulation with the polygon's edges as
/// constraints (O(n log n), exact predicates): its faces inside the polygon are those
/// reached from a boundary edge's left side without crossing a constraint. `None` when spade
/// refuses the input or disagrees with the simplicity check (it drops a duplicate vertex or
/// finds crossing constraints).
fn triangulate(v: &[Point2<f64>]) -> Option<(Vec<[usize; 3]>, Vec<usize>)> {
    use spade::{ConstrainedDelaunayTriangulation, Triangulation};
    let n = v.len();
    let points = v.iter().map(|p| spade::Point2::new(p.x, p.y)).collect();
    let edges = (0..n).map(|i| [i, (i + 1) % n]).collect();
    let mut conflict = false;
    let cdt: ConstrainedDelaunayTriangulation<spade::Point2<f64>> =
        ConstrainedDelaunayTriangulation::try_bulk_load_cdt(points, edges, |_| conflict = true)
            .ok()?;
    // Vertex order is kept, so spade's vertex index is the polygon's, unless one was dropped.
    if conflict || cdt.num_vertices() != n || cdt.num_constraints() != n {
        return None;
    }
    // Flood fill over the faces (index 0 is spade's outer face): a face left of a boundary
    // edge taken counter-clockwise is inside; so is any face reached from one across an edge
    // that is not a constraint.
    let mut inside = vec![false; cdt.num_all_faces()];
    let mut stack = Vec::new();
    for face in cdt.inner_faces() {
        let seeded = face.adjacent_edges().iter().any(|e| {
            e.as_undirected().data().is_constraint_edge()
                && e.to().fix().index() == (e.from().fix().index() + 1) % n
        });
        if seeded && !inside[face.fix().index()] {
            inside[face.fix().index()] = true;
            stack.push(face);
        }
    }
    while let Some(face) = stack.pop() {
        for e in face.adjacent_edges() {
            if e.as_undirected().data().is_constraint_edge() {
                continue;
            }
            if let Some(other) = e.rev().face().as_inner()
                && !inside[other.fix().index()]
            {
                inside[other.fix().index()] = true;
                stack.push(other);
            }
        }
    }
    // Number the inside faces 0.. and give each edge its twin.
    let mut number = vec![usize::MAX; inside.len()];
    let mut triangles = Vec::with_capacity(n.saturating_sub(2));
    for face in cdt.inner_faces() {
        if inside[face.fix().index()] {
            number[face.fix().index()] = triangles.len();
            triangles.push(face.vertices().map(|p| p.fix().index()));
        }
    }
    let mut twins = vec![NO_TWIN; 3 * triangles.len()];
    for face in cdt.inner_faces().filter(|f| inside[f.fix().index()]) {
        let t = number[face.fix().index()];
        // `adjacent_edges` starts at the edge leaving `vertices()[0]`, counter-clockwise.
        for (k, e) in face.adjacent_edges().iter().enumerate() {
            if e.as_undirected().data().is_constraint_edge() {
                continue;
            }
            let Some(other) = e.rev().face().as_inner() else {
                continue;
            };
            let u = number[other.fix().index()];
            if u == usize::MAX {
                continue;
            }
            let back = e.rev().from().fix().index();
            let j = triangles[u].iter().position(|&c| c == back)?;
            twins[3 * t + k] = 3 * u + j;
        }
    }
    Some((triangles, twins))
}

/// Hertel–Mehlhorn: merge the triangles of a simple counter-clockwise polygon `v` (from
/// [`triangulate`]) into convex parts by removing every diagonal whose removal leaves both of
/// its ends convex (a straight angle counts as convex, by exact orientation). Linear: each
/// merged part's boundary is a doubly linked list of half-edges, so a removal and its two
/// convexity tests are O(1).
fn merge_convex(
    v: &[Point2<f64>],
    (triangles, twins): &(Vec<[usize; 3]>, Vec<usize>),
) -> Vec<Vec<Point2<f64>>> {
    let m = 3 * triangles.len();
    let from = |h: usize| triangles[h / 3][h % 3];
    let to = |h: usize| triangles[h / 3][(h % 3 + 1) % 3];
    let mut next: Vec<usize> = (0..m).map(|h| h - h % 3 + (h % 3 + 1) % 3).collect();
    let mut prev: Vec<usize> = (0..m).map(|h| h - h % 3 + (h % 3 + 2) % 3).collect();
    let mut removed = vec![false; m];
    // Exact: the sign of the turn p -> q -> r is never rounded the wrong way, so every part
    // is exactly convex.
    let left_or_straight = |p: usize, q: usize, r: usize| {
        let c = |i: usize| robust::Coord {
            x: v[i].x,
            y: v[i].y,
        };
        robust::orient2d(c(p), c(q), c(r)) >= 0.0
    };
    for h in 0..m {
        let t = twins[h];
        if t == NO_TWIN || t < h {
            continue;
        }
        // h runs u -> v in part A, t runs v -> u in part B. Without the diagonal, A's boundary
        // enters u along prev[h] and leaves it along next[t]; it enters v along prev[t] and
        // leaves along next[h].
        let (a, b, c, d) = (prev[h], next[h], prev[t], next[t]);
        let (u, w) = (from(h), to(h));
        if left_or_straight(from(a), u, to(d)) && left_or_straight(from(c), w, to(b)) {
            next[a] = d;
            prev[d] = a;
            next[c] = b;
            prev[b] = c;
            removed[h] = true;
            removed[t] = true;
        }
    }
    let mut seen = removed;
    let mut parts = Vec::new();
    for h in 0..m {
        if seen[h] {
            continue;
        }
        let mut part = Vec::new();
        let mut g = h;
        while !seen[g] {
            seen[g] = true;
            part.push(v[from(g)]);
            g = next[g];
        }
        parts.push(part);
    }
    parts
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

    /// A regular `n`-gon of radius `r` about `(cx, cy)`, every `dent`-th vertex (if any)
    /// pulled half-way in, which makes it non-convex.
    fn regular(n: usize, r: f64, dent: Option<usize>) -> Vec<Point2<f64>> {
        (0..n)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / n as f64;
                let r = match dent {
                    Some(d) if i % d == 0 => r / 2.0,
                    _ => r,
                };
                Point2::new(0.5 + r * t.cos(), 0.5 + r * t.sin())
            })
            .collect()
    }

    /// Issue 28.15: a convex polygon is its own single part, its vertices as given (the
    /// decomposition is skipped), also at the largest vertex count and with collinear
    /// vertices; one dent makes it non-convex and decomposed.
    #[test]
    fn a_convex_polygon_is_one_part_without_decomposition() {
        let v = regular(512, 0.02, None);
        let p = Polygon::new(v.clone()).expect("512-gon");
        assert_eq!(p.convex_parts(), std::slice::from_ref(&v));
        assert!(p.is_convex());
        // Clockwise input: one part, counter-clockwise.
        let mut cw = v.clone();
        cw.reverse();
        let p = Polygon::new(cw).expect("clockwise");
        assert_eq!(p.convex_parts().len(), 1);
        assert!(signed_area2(&p.convex_parts()[0]) > 0.0);
        // Collinear vertices (edge midpoints) keep it one part.
        let square = pts(&[(0., 0.), (0.5, 0.), (1., 0.), (1., 1.), (0.5, 1.), (0., 1.)]);
        assert_eq!(
            Polygon::new(square).expect("square").convex_parts().len(),
            1
        );
        // One vertex pulled in: decomposed, and the parts still cover it exactly.
        let dented = regular(512, 0.02, Some(512));
        let p = Polygon::new(dented.clone()).expect("dented");
        assert!(p.convex_parts().len() >= 2);
        check_parts(&p).expect("parts");
        assert!(
            !p.contains(Point2::new(0.5 + 0.015, 0.5)),
            "inside the dent"
        );
        assert!(p.contains(Point2::new(0.5 - 0.015, 0.5)));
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

    /// Crossing-number point-in-polygon, for points off the boundary.
    fn inside(v: &[Point2<f64>], p: Point2<f64>) -> bool {
        let n = v.len();
        let mut c = false;
        for i in 0..n {
            let (a, b) = (v[i], v[(i + 1) % n]);
            if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y) {
                c = !c;
            }
        }
        c
    }

    fn check_parts(poly: &Polygon) -> Result<(), String> {
        let v = poly.vertices();
        // Hertel–Mehlhorn's bound: a kept diagonal is needed by a reflex end, and a reflex
        // vertex needs at most two, so at most 2 r + 1 parts for r reflex vertices.
        let n = v.len();
        // Exactly reflex: a rounded midpoint a hair inside counts, as it does for the merge.
        let c = |p: Point2<f64>| robust::Coord { x: p.x, y: p.y };
        let reflex = (0..n)
            .filter(|&i| robust::orient2d(c(v[(i + n - 1) % n]), c(v[i]), c(v[(i + 1) % n])) < 0.0)
            .count();
        if poly.convex_parts().len() > 2 * reflex + 1 {
            return Err(format!(
                "{} parts for {reflex} reflex vertices: diagonals left unmerged",
                poly.convex_parts().len()
            ));
        }
        let area = signed_area2(v) / 2.0;
        let sum = area_of_parts(poly);
        if (sum - area).abs() > 1e-9 * area.abs().max(1.0) {
            return Err(format!("parts' area {sum} vs polygon's {area}"));
        }
        for part in poly.convex_parts() {
            let n = part.len();
            if n < 3 || signed_area2(part) <= 0.0 {
                return Err(format!("degenerate or clockwise part {part:?}"));
            }
            if !(0..n).all(|i| cross(part[i], part[(i + 1) % n], part[(i + 2) % n]) >= -1e-12) {
                return Err(format!("non-convex part {part:?}"));
            }
        }
        Ok(())
    }

    /// A star-shaped polygon about the origin: angles sorted, radii given, coordinates rounded
    /// to `grid` (which makes collinear and near-degenerate vertices common), with edge
    /// midpoints inserted where `mids` says (collinear vertices).
    fn star(angles: &[f64], radii: &[f64], grid: f64, mids: &[bool]) -> Vec<Point2<f64>> {
        let mut a = angles.to_vec();
        a.sort_by(f64::total_cmp);
        let snap = |x: f64| {
            if grid > 0.0 {
                (x / grid).round() * grid
            } else {
                x
            }
        };
        let corners: Vec<Point2<f64>> = a
            .iter()
            .zip(radii)
            .map(|(t, r)| Point2::new(snap(r * t.cos()), snap(r * t.sin())))
            .collect();
        let n = corners.len();
        let mut out = Vec::new();
        for i in 0..n {
            out.push(corners[i]);
            if mids[i % mids.len()] {
                out.push(nalgebra::center(&corners[i], &corners[(i + 1) % n]));
            }
        }
        out
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(2000))]
        #[test]
        fn decomposes_random_polygons(
            angles in proptest::collection::vec(0.0..std::f64::consts::TAU, 3..14),
            radii in proptest::collection::vec(0.2..3.0f64, 14),
            grid in proptest::sample::select(vec![0.0, 0.25, 0.5]),
            mids in proptest::collection::vec(proptest::bool::weighted(0.3), 14),
            probes in proptest::collection::vec((-3.0..3.0f64, -3.0..3.0f64), 40),
        ) {
            let v = star(&angles, &radii, grid, &mids);
            // Snapping may make it non-simple or flat: those are refused, not decomposed.
            let Ok(poly) = Polygon::new(v) else { return Ok(()) };
            // spade triangulates every polygon the checks accept (parry's fallback is for
            // coordinates out of spade's range only).
            proptest::prop_assert!(poly.is_convex() || triangulate(poly.vertices()).is_some());
            if let Err(e) = check_parts(&poly) {
                return Err(proptest::test_runner::TestCaseError::fail(format!("{e}: {:?}", poly.vertices())));
            }
            for (x, y) in probes {
                let p = Point2::new(x, y);
                let near_edge = {
                    let w = poly.vertices();
                    (0..w.len()).any(|i| crate::geometry::segment_point_distance(w[i], w[(i + 1) % w.len()], p) < 1e-9)
                };
                if !near_edge {
                    proptest::prop_assert_eq!(poly.contains(p), inside(poly.vertices(), p), "{:?}", p);
                }
            }
        }
    }

    /// A comb of `teeth` teeth (4 `teeth` + 4 vertices, two of them collinear on its base):
    /// teeth `[2k, 2k + 1]` up to `y = 5`, slots `[2k + 1, 2k + 2]` down to `y = 1`.
    fn comb(teeth: usize) -> Vec<Point2<f64>> {
        let w = 2.0 * teeth as f64;
        let mut v = vec![(0.0, 0.0), (w / 3.0, 0.0), (2.0 * w / 3.0, 0.0), (w, 0.0)];
        for k in (0..teeth).rev() {
            let x = 2.0 * k as f64;
            v.extend([(x + 2.0, 1.0), (x + 1.0, 1.0), (x + 1.0, 5.0), (x, 5.0)]);
        }
        pts(&v)
    }

    /// Every probe of a grid over the bounding box (off the boundary) is in the parts exactly
    /// when the crossing-number test puts it in the polygon: the parts cover the polygon and
    /// nothing else.
    fn parts_cover(poly: &Polygon, steps: usize) {
        let v = poly.vertices();
        let (mut lo, mut hi) = (v[0], v[0]);
        for p in v {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        // Irrational-ish offsets keep the probes off the comb's integer edges.
        for i in 0..steps {
            for j in 0..steps {
                let p = Point2::new(
                    lo.x + (hi.x - lo.x) * (i as f64 + 0.5 + 0.1234) / steps as f64,
                    lo.y + (hi.y - lo.y) * (j as f64 + 0.5 - 0.2718) / steps as f64,
                );
                let near = (0..v.len()).any(|k| {
                    crate::geometry::segment_point_distance(v[k], v[(k + 1) % v.len()], p) < 1e-9
                });
                if !near {
                    assert_eq!(poly.contains(p), inside(v, p), "probe {p:?}");
                }
            }
        }
    }

    /// Issue 28.15: large non-convex polygons decompose (with the quadratic decomposition a
    /// 4096-gon took seconds): a 4096-vertex comb and a 4096-vertex star, their parts
    /// convex, their areas adding up, and containment matching the crossing-number test.
    #[test]
    fn large_non_convex_polygons_decompose() {
        let v = comb(1023);
        assert_eq!(v.len(), 4096);
        let p = Polygon::new(v).expect("comb");
        check_parts(&p).expect("comb's parts");
        // A tooth and its slot alternate: at least one part per tooth.
        assert!(p.convex_parts().len() >= 1023, "{}", p.convex_parts().len());
        assert!(p.convex_parts().len() <= 2 * 2 * 1023 + 1);
        parts_cover(&p, 80);
        assert!(p.contains(Point2::new(0.5, 3.0)), "in the first tooth");
        assert!(!p.contains(Point2::new(1.5, 3.0)), "in the first slot");

        let star = regular(4096, 1.0, Some(2));
        let p = Polygon::new(star).expect("star");
        check_parts(&p).expect("star's parts");
        assert!(
            p.convex_parts().len() >= 2048 / 2,
            "{}",
            p.convex_parts().len()
        );
        parts_cover(&p, 60);
    }

    /// A coordinate spade cannot take (non-zero, below 2^-142 in magnitude) falls back to
    /// parry's decomposition, which covers the polygon as well.
    #[test]
    fn spade_refusals_fall_back_to_parry() {
        let notch = pts(&[(0., 0.), (4., 0.), (4., 3.), (2., 1.), (0., 3.)]);
        assert!(triangulate(&notch).is_some());
        let mut tiny = notch;
        tiny[0] = Point2::new(1e-300, 0.0);
        assert!(triangulate(&tiny).is_none(), "spade refuses 1e-300");
        let p = Polygon::new(tiny.clone()).expect("decomposed by parry");
        assert_eq!(Some(p.convex_parts().to_vec()), parry_decomposition(&tiny));
        check_parts(&p).expect("parts");
        parts_cover(&p, 40);
    }

    /// The plain double loop the sweep replaced.
    fn first_crossing_by_all_pairs(v: &[Point2<f64>]) -> Option<(usize, usize)> {
        let n = v.len();
        for i in 0..n {
            for j in i + 1..n {
                if j == i + 1 || (i == 0 && j == n - 1) {
                    continue;
                }
                if segments_intersect(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]) {
                    return Some((i, j));
                }
            }
        }
        None
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(3000))]
        /// The sweep finds the same first pair as all pairs, on random vertex lists (mostly
        /// self-intersecting; on a coarse grid, touching vertices and overlapping collinear
        /// edges are common).
        #[test]
        fn the_sweep_finds_the_first_crossing_of_all_pairs(
            raw in proptest::collection::vec((0u8..6, 0u8..6, -1.0..1.0f64, -1.0..1.0f64), 3..24),
            snap in proptest::bool::ANY,
        ) {
            let v: Vec<Point2<f64>> = raw
                .iter()
                .map(|&(a, b, x, y)| if snap { Point2::new(a as f64, b as f64) } else { Point2::new(x, y) })
                .collect();
            proptest::prop_assert_eq!(first_crossing(&v), first_crossing_by_all_pairs(&v), "{:?}", v);
        }
    }
}
