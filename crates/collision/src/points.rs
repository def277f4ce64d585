//! Point sets (laser scans, point clouds) as one obstacle: every point a closed disc of one
//! radius, kept in a tree made for exact link queries.
//!
//! # Why a structure of its own
//! A scan holds tens of thousands of points; as disc obstacles each would be an entry of the
//! broad phase, a contact index and a line of a scene file. A [`PointCloud`] is one obstacle
//! whose points live in a bounding-box tree over the points alone, answering the three
//! questions the back ends ask, exactly:
//!
//! - does the link `[a, b]` grown by `r` touch a point's disc ([`PointCloud::segment_hits`],
//!   the exact back end's verdict);
//! - how far is the link from the nearest disc ([`PointCloud::segment_distance`], its
//!   clearance, which certifies motions);
//! - does a circle touch a disc, or contain a point of the link that does
//!   ([`PointCloud::circle_touch`], the circle tree's per-circle test).
//!
//! # CAPT, and why not the `capt` crate
//! Collision-affording point trees (Ramsey, Kingston, Thomason, Kavraki, RSS 2024; the `capt`
//! crate) answer "is any point within `r` of this sphere" by a branch-free descent of an
//! implicit k-d tree to one leaf cell that stores every point within the largest query radius
//! of the cell (its *affordance set*), then one flat SIMD pass. It is made for robots modelled
//! as many small spheres, with the query radius fixed in a range at build time. A planar arm's
//! links are long capsules: covering a 0.25 m link with spheres of the range's radius needs
//! tens of queries, each an affordance set that grows with the point density near walls (a
//! 100 000-return scan of a room puts ~30 000 points on each metre of wall, so a cell's
//! affordance set is hundreds of points for a 1 cm radius); the crate answers no distance
//! query (certified motion needs clearances), its fast path needs nightly Rust, and its
//! build reserves 100 points of buffer per input point. What is taken from it: leaves whose
//! points are stored coordinate by coordinate (`xs`, `ys`) and tested in one branch-free pass,
//! and a tree over the points alone, built once per scan.
//!
//! # The tree
//! Median splits along the longer side of each node's bounding box, down to leaves of at most
//! [`LEAF`] points; every node keeps the tight box of its points. A segment query prunes a node
//! when the separating-axis lower bound of the distance between the segment and the box
//! (along x, y and the segment's normal) exceeds the reach; points are tested with the same
//! closed form as [`link_hits`](crate::link_hits) for a disc, so a point set answers exactly
//! what the same points as discs would. Children are entered nearest first. Boxes are compared
//! with a hair (`1e-9` m, scaled with the coordinates) so rounding in the bound never prunes a
//! point the closed form would find. Point sets of a real scan lie along walls: the boxes of a
//! wall are thin, and a link that misses the wall rules it out a few levels down.
//!
//! # Filtering
//! [`PointCloud::thinned`] merges points conservatively into a smaller cloud: the points of each
//! cell of a grid of side `cell` become one point at the centre of their box, every new point a
//! disc whose radius covers every disc it replaces. Everything the original set touches, the
//! thinned one touches too (no contact is lost, clearances only shrink, so certificates stay
//! valid); it may touch up to `cell·√2` farther out. Scenes ask for it with `thin = cell` beside a
//! `scan` or `points` entry.

use crate::geometry::segment_point_distance_squared;
use crate::shapes::ShapeError;
use nalgebra::{Point2, Vector2};
use std::sync::Arc;

/// Most points per leaf of a [`PointCloud`]'s tree.
pub const LEAF: usize = 8;

/// A node: its points' box; a leaf (`count > 0`) holds points `first..first + count` of the
/// leaf order, an inner node's children are the next node and node `first`.
#[derive(Clone, Copy, Debug)]
struct Node {
    lo: [f64; 2],
    hi: [f64; 2],
    first: u32,
    count: u32,
}

/// The tree of a [`PointCloud`]: nodes in depth-first order, points in leaf order.
#[derive(Debug)]
struct Tree {
    nodes: Vec<Node>,
    xs: Vec<f64>,
    ys: Vec<f64>,
    /// The hair every box bound is grown by.
    eps: f64,
}

/// A set of points, each a closed disc of one radius (≥ 0): the obstacle a laser scan or a
/// point cloud gives. Cheap to clone (the tree is shared).
///
/// # Example
/// ```
/// use cspace_collision::PointCloud;
/// use nalgebra::Point2;
/// let wall: Vec<_> = (0..1000).map(|k| Point2::new(1.0, -0.5 + k as f64 / 1000.0)).collect();
/// let cloud = PointCloud::new(wall, 0.01)?;
/// // A link from the origin to x = 0.985 stops 5 mm before the discs' edge.
/// assert!(!cloud.segment_hits(Point2::new(0.0, 0.0), Point2::new(0.985, 0.0), 0.0));
/// assert!(cloud.segment_hits(Point2::new(0.0, 0.0), Point2::new(0.985, 0.0), 0.006));
/// let d = cloud.segment_distance(Point2::new(0.0, 0.0), Point2::new(0.985, 0.0), 0.0);
/// assert!((d - 0.005).abs() < 1e-12);
/// # Ok::<(), cspace_collision::ShapeError>(())
/// ```
#[derive(Clone, Debug)]
pub struct PointCloud {
    points: Arc<[Point2<f64>]>,
    radius: f64,
    tree: Arc<Tree>,
}

impl PartialEq for PointCloud {
    /// Equal when the points (in order) and the radius are.
    fn eq(&self, other: &Self) -> bool {
        self.radius == other.radius
            && (Arc::ptr_eq(&self.points, &other.points) || self.points == other.points)
    }
}

/// Squared distance from `(x, y)` to the box `[lo, hi]`.
#[inline(always)]
fn box_distance_squared(n: &Node, x: f64, y: f64) -> f64 {
    let dx = (n.lo[0] - x).max(x - n.hi[0]).max(0.0);
    let dy = (n.lo[1] - y).max(y - n.hi[1]).max(0.0);
    dx * dx + dy * dy
}

/// A segment query: `a`, `ab`, `|ab|²`, and for the box bound the midpoint, the half vector's
/// absolute value and the unit normal (zero for a point-like segment).
#[derive(Clone, Copy)]
struct Seg {
    a: Point2<f64>,
    ab: Vector2<f64>,
    len2: f64,
    mid: Point2<f64>,
    abs_half: Vector2<f64>,
    normal: Vector2<f64>,
    abs_normal: Vector2<f64>,
}

impl Seg {
    #[inline(always)]
    fn new(a: Point2<f64>, b: Point2<f64>) -> Self {
        let ab = b - a;
        let len2 = ab.norm_squared();
        let len = len2.sqrt();
        let normal = if len > 0.0 {
            Vector2::new(-ab.y, ab.x) / len
        } else {
            Vector2::zeros()
        };
        Self {
            a,
            ab,
            len2,
            mid: nalgebra::center(&a, &b),
            abs_half: (ab * 0.5).abs(),
            normal,
            abs_normal: normal.abs(),
        }
    }

    /// A lower bound of the distance between the segment and the node's box: the largest gap
    /// between their projections on x, y and the segment's normal.
    #[inline(always)]
    fn separation(&self, n: &Node) -> f64 {
        let (cx, cy) = (0.5 * (n.lo[0] + n.hi[0]), 0.5 * (n.lo[1] + n.hi[1]));
        let (hx, hy) = (0.5 * (n.hi[0] - n.lo[0]), 0.5 * (n.hi[1] - n.lo[1]));
        let (dx, dy) = (self.mid.x - cx, self.mid.y - cy);
        let gx = dx.abs() - hx - self.abs_half.x;
        let gy = dy.abs() - hy - self.abs_half.y;
        let gn = (self.normal.x * dx + self.normal.y * dy).abs()
            - (hx * self.abs_normal.x + hy * self.abs_normal.y);
        gx.max(gy).max(gn)
    }

    /// The squared distance from the point `(x, y)` to the segment: the operations of
    /// [`segment_point_distance_squared`], so the verdicts are the same bit for bit.
    #[inline(always)]
    fn d2(&self, x: f64, y: f64) -> f64 {
        let p = Point2::new(x, y);
        if self.len2 == 0.0 {
            return (self.a - p).norm_squared();
        }
        let t = ((p - self.a).dot(&self.ab) / self.len2).clamp(0.0, 1.0);
        ((self.a + self.ab * t) - p).norm_squared()
    }
}

/// Deepest stack a walk needs (two per level, 40 levels: far beyond the count limit).
const STACK: usize = 96;

impl Tree {
    fn new(points: &[Point2<f64>]) -> Self {
        let scale = points
            .iter()
            .flat_map(|p| [p.x.abs(), p.y.abs()])
            .fold(1.0f64, f64::max);
        let mut idx: Vec<u32> = (0..points.len() as u32).collect();
        let mut tree = Tree {
            nodes: Vec::with_capacity(2 * points.len() / LEAF + 2),
            xs: Vec::with_capacity(points.len()),
            ys: Vec::with_capacity(points.len()),
            eps: 1e-9 * scale,
        };
        if !points.is_empty() {
            tree.build(points, &mut idx);
        }
        tree
    }

    /// Appends the subtree over `idx` (depth first); returns its node index.
    fn build(&mut self, points: &[Point2<f64>], idx: &mut [u32]) -> usize {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for &i in idx.iter() {
            let p = points[i as usize];
            lo = [lo[0].min(p.x), lo[1].min(p.y)];
            hi = [hi[0].max(p.x), hi[1].max(p.y)];
        }
        let me = self.nodes.len();
        self.nodes.push(Node {
            lo,
            hi,
            first: 0,
            count: 0,
        });
        if idx.len() <= LEAF {
            self.nodes[me].first = self.xs.len() as u32;
            self.nodes[me].count = idx.len() as u32;
            for &i in idx.iter() {
                self.xs.push(points[i as usize].x);
                self.ys.push(points[i as usize].y);
            }
            return me;
        }
        let axis = usize::from(hi[1] - lo[1] > hi[0] - lo[0]);
        let mid = idx.len() / 2;
        idx.select_nth_unstable_by(mid, |&a, &b| {
            points[a as usize][axis]
                .total_cmp(&points[b as usize][axis])
                .then(a.cmp(&b))
        });
        let (left, right) = idx.split_at_mut(mid);
        self.build(points, left);
        let r = self.build(points, right);
        self.nodes[me].first = r as u32;
        me
    }

    /// Whether some point is within `reach` of the segment (squared distance `≤ reach²`).
    #[inline]
    fn segment_hits(&self, q: &Seg, reach: f64) -> bool {
        let Some(root) = self.nodes.first() else {
            return false;
        };
        let prune = reach + self.eps;
        let r2 = reach * reach;
        if q.separation(root) > prune {
            return false;
        }
        let mut stack = [0u32; STACK];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let i = stack[top] as usize;
            let n = &self.nodes[i];
            if n.count > 0 {
                let (f, c) = (n.first as usize, n.count as usize);
                let mut hit = false;
                for (&x, &y) in self.xs[f..f + c].iter().zip(&self.ys[f..f + c]) {
                    hit |= q.d2(x, y) <= r2;
                }
                if hit {
                    return true;
                }
                continue;
            }
            let (l, r) = (i + 1, n.first as usize);
            let (sl, sr) = (q.separation(&self.nodes[l]), q.separation(&self.nodes[r]));
            // The nearer child on top, walked first: a link that touches finds it sooner.
            let (near, s_near, far, s_far) = if sl <= sr {
                (l, sl, r, sr)
            } else {
                (r, sr, l, sl)
            };
            if s_far <= prune && top < STACK {
                stack[top] = far as u32;
                top += 1;
            }
            if s_near <= prune && top < STACK {
                stack[top] = near as u32;
                top += 1;
            }
        }
        false
    }

    /// The smallest distance from the segment to a point, if below `cutoff` (else some value
    /// `≥ cutoff`); `+∞` when empty.
    #[inline]
    fn segment_distance(&self, q: &Seg, cutoff: f64) -> f64 {
        let Some(root) = self.nodes.first() else {
            return f64::INFINITY;
        };
        let mut best = cutoff;
        let mut best2 = if cutoff.is_finite() {
            cutoff * cutoff
        } else {
            f64::INFINITY
        };
        let lower = |n: &Node| (q.separation(n) - self.eps).max(0.0);
        let mut stack = [(0u32, 0.0f64); STACK];
        stack[0] = (0, lower(root));
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let (i, bound) = stack[top];
            if bound >= best {
                continue;
            }
            let n = &self.nodes[i as usize];
            if n.count > 0 {
                let (f, c) = (n.first as usize, n.count as usize);
                for (&x, &y) in self.xs[f..f + c].iter().zip(&self.ys[f..f + c]) {
                    best2 = best2.min(q.d2(x, y));
                }
                best = best.min(best2.sqrt());
                continue;
            }
            let (l, r) = (i as usize + 1, n.first as usize);
            let (bl, br) = (lower(&self.nodes[l]), lower(&self.nodes[r]));
            let (near, b_near, far, b_far) = if bl <= br {
                (l, bl, r, br)
            } else {
                (r, br, l, bl)
            };
            if b_far < best && top < STACK {
                stack[top] = (far as u32, b_far);
                top += 1;
            }
            if b_near < best && top < STACK {
                stack[top] = (near as u32, b_near);
                top += 1;
            }
        }
        best
    }

    /// The circle test of the circle tree: `2` when some point lies within `s` of `c` (the
    /// squared distance `≤ s²`), else `1` when some point lies within `h + s` of `c` (by the
    /// tree's square-root-free test), else `0`.
    #[inline]
    fn circle_touch(&self, c: Point2<f64>, h2: f64, s: f64) -> u8 {
        let Some(root) = self.nodes.first() else {
            return 0;
        };
        let s2 = s * s;
        let outer = h2.sqrt() + s + self.eps;
        let outer2 = outer * outer;
        if box_distance_squared(root, c.x, c.y) > outer2 {
            return 0;
        }
        let mut found = 0u8;
        let mut stack = [0u32; STACK];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let i = stack[top] as usize;
            let n = &self.nodes[i];
            if n.count > 0 {
                let (f, k) = (n.first as usize, n.count as usize);
                for (&x, &y) in self.xs[f..f + k].iter().zip(&self.ys[f..f + k]) {
                    let d2 = (c - Point2::new(x, y)).norm_squared();
                    let t = d2 - h2 - s2;
                    let touch = (t <= 0.0) | (t * t <= 4.0 * h2 * s2);
                    let certain = d2 <= s2;
                    found = found.max(u8::from(touch) + u8::from(certain));
                }
                if found == 2 {
                    return 2;
                }
                continue;
            }
            for child in [n.first as usize, i + 1] {
                if box_distance_squared(&self.nodes[child], c.x, c.y) <= outer2 && top < STACK {
                    stack[top] = child as u32;
                    top += 1;
                }
            }
        }
        found
    }
}

impl PointCloud {
    /// The most points one cloud may hold (the tree indexes them with `u32`).
    pub const MAX_POINTS: usize = 1 << 30;

    /// A point set whose every point is a closed disc of `radius`; fails unless every
    /// coordinate is finite and the radius is a finite number `≥ 0`. An empty set touches
    /// nothing. Builds the tree (`O(n log n)`).
    pub fn new(points: Vec<Point2<f64>>, radius: f64) -> Result<Self, ShapeError> {
        if points.iter().any(|p| !p.x.is_finite() || !p.y.is_finite()) {
            return Err(ShapeError::NonFinite);
        }
        if !radius.is_finite() || radius < 0.0 {
            return Err(ShapeError::BadPointRadius { radius });
        }
        if points.len() > Self::MAX_POINTS {
            return Err(ShapeError::TooManyPoints {
                count: points.len(),
                max: Self::MAX_POINTS,
            });
        }
        let tree = Arc::new(Tree::new(&points));
        Ok(Self {
            points: points.into(),
            radius,
            tree,
        })
    }

    /// The points, in the order given.
    pub fn points(&self) -> &[Point2<f64>] {
        &self.points
    }

    /// The radius of every point's disc.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// How many points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether there are no points.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The box of the points' discs (`min`, `max`); a point at the origin for an empty set.
    pub fn bounding_box(&self) -> (Point2<f64>, Point2<f64>) {
        match self.tree.nodes.first() {
            Some(root) => {
                let r = self.radius;
                (
                    Point2::new(root.lo[0] - r, root.lo[1] - r),
                    Point2::new(root.hi[0] + r, root.hi[1] + r),
                )
            }
            None => (Point2::origin(), Point2::origin()),
        }
    }

    /// A circle enclosing every disc (the box's circumcircle).
    pub fn bounding_circle(&self) -> (Point2<f64>, f64) {
        let (lo, hi) = self.bounding_box();
        (nalgebra::center(&lo, &hi), 0.5 * (hi - lo).norm())
    }

    /// Whether the capsule of radius `link_radius` around `[a, b]` touches some point's disc:
    /// exactly [`link_hits`](crate::link_hits) against each point as a disc, without testing
    /// every point.
    #[inline]
    pub fn segment_hits(&self, a: Point2<f64>, b: Point2<f64>, link_radius: f64) -> bool {
        self.tree
            .segment_hits(&Seg::new(a, b), self.radius + link_radius)
    }

    /// The distance between the capsule of radius `link_radius` around `[a, b]` and the
    /// nearest point's disc: `0` when they touch, `+∞` for an empty set. Exactly the smallest
    /// [`link_distance`](crate::link_distance) over the points as discs.
    #[inline]
    pub fn segment_distance(&self, a: Point2<f64>, b: Point2<f64>, link_radius: f64) -> f64 {
        self.segment_distance_below(a, b, link_radius, f64::INFINITY)
    }

    /// [`segment_distance`](Self::segment_distance) when it is below `cutoff`; otherwise some
    /// value `≥ cutoff` (the search stops early). For nearest-obstacle searches that already
    /// know a distance.
    #[inline]
    pub fn segment_distance_below(
        &self,
        a: Point2<f64>,
        b: Point2<f64>,
        link_radius: f64,
        cutoff: f64,
    ) -> f64 {
        let grow = self.radius + link_radius;
        let centre = self.tree.segment_distance(&Seg::new(a, b), cutoff + grow);
        // The operations of `link_distance` (the disc's radius, then the link's).
        (centre - self.radius - link_radius).max(0.0)
    }

    /// The circle tree's test of a circle of centre `c` and radius `h + s` (`h2 = h²`) against
    /// the discs, whose radius is added to `s` here: `2` when some disc contains a point within
    /// `s` of `c`, i.e. some disc centre lies within `s + radius` of `c` (the circle's centre,
    /// a point of the link, is then in contact); `1` when the circle touches some disc; `0`
    /// when it touches none. The same arithmetic as the tree's disc test, point by point.
    #[inline]
    pub fn circle_touch(&self, c: Point2<f64>, h2: f64, s: f64) -> u8 {
        self.tree.circle_touch(c, h2, s + self.radius)
    }

    /// The points within `reach` of `center` (plus the radius), as a new cloud of the same
    /// radius, in the same order: what an arm based at `center` with that reach can touch.
    pub fn within(&self, center: Point2<f64>, reach: f64) -> PointCloud {
        let r = reach + self.radius + self.tree.eps;
        let kept: Vec<_> = self
            .points
            .iter()
            .copied()
            .filter(|p| (p - center).norm_squared() <= r * r)
            .collect();
        if kept.len() == self.points.len() {
            return self.clone();
        }
        let tree = Arc::new(Tree::new(&kept));
        PointCloud {
            points: kept.into(),
            radius: self.radius,
            tree,
        }
    }

    /// The plain reference: every point tested, no tree (for tests and benches).
    pub fn segment_hits_brute(&self, a: Point2<f64>, b: Point2<f64>, link_radius: f64) -> bool {
        let reach = self.radius + link_radius;
        self.points
            .iter()
            .any(|&p| segment_point_distance_squared(a, b, p) <= reach * reach)
    }

    /// A conservative thinning, as a new cloud: the points of each cell of a `cell`-metre grid
    /// (anchored at the origin) become one point at the centre of their bounding box, and every
    /// point of the new cloud is a disc of radius `R = radius + f`, `f` the farthest any original
    /// point lies from its cell's new point (at most `cell·√2/2`, grown by a hair against
    /// rounding). So:
    ///
    /// - **no contact is lost**: every disc of this cloud lies inside the disc of its cell's
    ///   point, so whatever touches this cloud touches the thinned one (verdicts can only turn
    ///   from free to colliding, clearances only shrink, and a motion certified against the
    ///   thinned cloud is certified against this one);
    /// - **the over-approximation is bounded**: every point of a thinned disc lies within
    ///   `cell·√2` of some original disc.
    ///
    /// The new points are in cell order (by x index, then y); at most one per occupied cell.
    ///
    /// # Errors
    /// [`ShapeError::BadThinCell`] unless `cell` is finite and `> 0`.
    ///
    /// # Example
    /// ```
    /// use cspace_collision::PointCloud;
    /// use nalgebra::Point2;
    /// let wall: Vec<_> = (0..1000).map(|k| Point2::new(1.0, k as f64 / 1000.0)).collect();
    /// let cloud = PointCloud::new(wall, 0.01)?;
    /// let thin = cloud.thinned(0.05)?;
    /// assert_eq!(thin.len(), 20);
    /// assert!(thin.radius() > 0.01 && thin.radius() <= 0.01 + 0.05 * 0.5f64.sqrt() + 1e-9);
    /// # Ok::<(), cspace_collision::ShapeError>(())
    /// ```
    pub fn thinned(&self, cell: f64) -> Result<PointCloud, ShapeError> {
        if !(cell.is_finite() && cell > 0.0) {
            return Err(ShapeError::BadThinCell { cell });
        }
        let mut keyed: Vec<((i64, i64), Point2<f64>)> = self
            .points
            .iter()
            .map(|&p| {
                (
                    ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64),
                    p,
                )
            })
            .collect();
        keyed.sort_unstable_by_key(|a| a.0);
        let mut centres = Vec::new();
        let mut far: f64 = 0.0;
        for group in keyed.chunk_by(|a, b| a.0 == b.0) {
            let (mut lo, mut hi) = (group[0].1, group[0].1);
            for (_, p) in group {
                lo = lo.inf(p);
                hi = hi.sup(p);
            }
            let c = nalgebra::center(&lo, &hi);
            for (_, p) in group {
                far = far.max((p - c).norm());
            }
            centres.push(c);
        }
        // Grown by a hair: the centres and the norms are rounded.
        let scale = centres
            .iter()
            .map(|c| c.coords.abs().max())
            .fold(1.0, f64::max);
        let radius = self.radius + far * (1.0 + 1e-12) + 1e-12 * scale;
        PointCloud::new(centres, radius)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rng(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed.max(1);
        move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Points on walls and a box, a few scattered: the tree's verdicts, distances and circle
    /// tests equal the all-points reference on random links.
    #[test]
    fn tree_answers_equal_every_point_tested() {
        let mut rnd = rng(7);
        let mut pts = Vec::new();
        for k in 0..3000 {
            let t = k as f64 / 3000.0;
            pts.push(Point2::new(t, 0.05));
            pts.push(Point2::new(0.95, t));
            pts.push(Point2::new(
                0.6 + 0.1 * (t * 4.0).fract(),
                0.3 + 0.1 * (t * 4.0).floor() / 4.0,
            ));
        }
        for _ in 0..200 {
            pts.push(Point2::new(rnd(), rnd()));
        }
        for radius in [0.0, 0.004] {
            let cloud = PointCloud::new(pts.clone(), radius).expect("finite");
            for _ in 0..4000 {
                let a = Point2::new(rnd(), rnd());
                let ang = std::f64::consts::TAU * rnd();
                let len = 0.3 * rnd();
                let b = a + Vector2::new(ang.cos(), ang.sin()) * len;
                let lr = 0.003 * rnd();
                assert_eq!(
                    cloud.segment_hits(a, b, lr),
                    cloud.segment_hits_brute(a, b, lr),
                    "{a} {b} {lr}"
                );
                let want = pts
                    .iter()
                    .map(|&p| {
                        (segment_point_distance_squared(a, b, p).sqrt() - radius - lr).max(0.0)
                    })
                    .fold(f64::INFINITY, f64::min);
                assert_eq!(cloud.segment_distance(a, b, lr), want);
                let h = 0.05 * rnd();
                let s = lr;
                let want_touch = pts
                    .iter()
                    .map(|&p| {
                        let d2 = (a - p).norm_squared();
                        let s = s + radius;
                        let t = d2 - h * h - s * s;
                        let touch = (t <= 0.0) | (t * t <= 4.0 * h * h * s * s);
                        u8::from(touch) + u8::from(d2 <= s * s)
                    })
                    .max()
                    .unwrap_or(0);
                assert_eq!(cloud.circle_touch(a, h * h, s), want_touch);
            }
        }
    }

    #[test]
    fn degenerate_links_and_empty_sets() {
        let cloud = PointCloud::new(vec![Point2::new(1.0, 1.0)], 0.0).expect("finite");
        let p = Point2::new(1.0, 1.0);
        assert!(cloud.segment_hits(p, p, 0.0));
        assert!(!cloud.segment_hits(Point2::new(1.0, 1.1), Point2::new(1.0, 1.1), 0.0999));
        let empty = PointCloud::new(Vec::new(), 0.1).expect("empty is fine");
        assert!(!empty.segment_hits(p, p, 1.0));
        assert_eq!(empty.segment_distance(p, p, 1.0), f64::INFINITY);
        assert_eq!(empty.circle_touch(p, 1.0, 1.0), 0);
        assert!(PointCloud::new(vec![Point2::new(f64::NAN, 0.0)], 0.0).is_err());
        assert!(PointCloud::new(vec![p], -1.0).is_err());
        assert!(PointCloud::new(vec![p], f64::INFINITY).is_err());
    }

    /// Thinning never loses a contact: on random links every contact of the original cloud is
    /// one of the thinned cloud, its clearance never larger and at most `cell·√2` smaller; the
    /// thinned discs cover the original ones; far fewer points.
    #[test]
    fn thinning_never_loses_a_contact() {
        let mut rnd = rng(3);
        let mut pts: Vec<_> = (0..5000).map(|_| Point2::new(rnd(), rnd() * 0.2)).collect();
        // A wall of dense returns too, as a scan gives.
        pts.extend((0..3000).map(|k| Point2::new(0.3 + 0.4 * k as f64 / 3000.0, 0.6)));
        let cloud = PointCloud::new(pts.clone(), 0.002).expect("finite");
        let cell = 0.02;
        let thin = cloud.thinned(cell).expect("a cell");
        assert!(thin.len() < 700, "{} points", thin.len());
        assert!(thin.radius() <= 0.002 + cell * std::f64::consts::FRAC_1_SQRT_2 + 1e-9);
        for &p in &pts {
            assert!(
                thin.points()
                    .iter()
                    .any(|&c| (p - c).norm() + 0.002 <= thin.radius())
            );
        }
        let (mut contacts, mut extra) = (0, 0);
        for _ in 0..20_000 {
            let a = Point2::new(rnd(), rnd() * 0.8);
            let ang = std::f64::consts::TAU * rnd();
            let b = a + Vector2::new(ang.cos(), ang.sin()) * 0.3 * rnd();
            let lr = 0.004 * rnd();
            let (orig, thinned) = (cloud.segment_hits(a, b, lr), thin.segment_hits(a, b, lr));
            assert!(!orig || thinned, "a contact lost: {a} {b} {lr}");
            contacts += usize::from(orig);
            extra += usize::from(thinned && !orig);
            let (d, dt) = (
                cloud.segment_distance(a, b, lr),
                thin.segment_distance(a, b, lr),
            );
            assert!(dt <= d, "clearance grew: {d} -> {dt}");
            assert!(
                dt >= d - cell * std::f64::consts::SQRT_2 - 1e-9,
                "{d} -> {dt}"
            );
        }
        assert!(contacts > 1000, "{contacts}");
        assert!(extra > 0, "the thinned discs are larger");
        assert!(cloud.thinned(0.0).is_err() && cloud.thinned(f64::NAN).is_err());
    }

    /// A room of points with a 2-link capsule arm: exact and parry give the same verdicts and
    /// clearances (1e-9 m); the same points as discs give exact's verdicts and clearances bit
    /// for bit; the circle tree never misses a contact and reports one only within its margin.
    #[test]
    fn back_ends_agree_on_point_sets() {
        use crate::{Circle, CircleTree, CollisionChecker, Exact, Hit, Obstacle, Parry, World};
        use cspace_arm::{AngleConvention, PlanarArm};
        let mut rnd = rng(11);
        let mut pts = Vec::new();
        for k in 0..800 {
            let t = k as f64 / 800.0;
            pts.push(Point2::new(0.05 + 0.9 * t, 0.08));
            pts.push(Point2::new(0.93, 0.05 + 0.9 * t));
            pts.push(Point2::new(0.7 + 0.1 * rnd(), 0.62 + 0.1 * rnd()));
        }
        for (radius, link_radius) in [(0.0, 0.0), (0.01, 0.0), (0.0, 0.02), (0.006, 0.01)] {
            let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])
                .expect("arm")
                .with_convention(AngleConvention::Absolute)
                .with_link_radius(link_radius)
                .expect("radius");
            let cloud = PointCloud::new(pts.clone(), radius).expect("finite");
            let disc = Circle::new(Point2::new(0.2, 0.75), 0.05).expect("disc");
            let world = World::new(
                arm.clone(),
                vec![Obstacle::Circle(disc), Obstacle::Points(cloud)],
            );
            let exact = Exact::new(world.clone());
            let parry = Parry::new(world.clone());
            let tree = CircleTree::new(world.clone(), 4).expect("depth");
            let as_discs = (radius > 0.0).then(|| {
                let mut obs = vec![Obstacle::Circle(disc)];
                obs.extend(
                    pts.iter()
                        .map(|&c| Obstacle::Circle(Circle::new(c, radius).expect("disc"))),
                );
                Exact::new(World::new(arm.clone(), obs))
            });
            let mut hits = 0;
            for _ in 0..3000 {
                let q = [std::f64::consts::TAU * rnd(), std::f64::consts::TAU * rnd()];
                let e = exact.report(&q);
                let p = parry.report(&q);
                assert_eq!(e.contacts, p.contacts, "{q:?}");
                let (ce, cp) = (e.clearance.unwrap_or(0.0), p.clearance.unwrap_or(0.0));
                assert!((ce - cp).abs() < 1e-9, "{q:?}: exact {ce} parry {cp}");
                assert_eq!(exact.collides(&q), e.collides());
                if let Some(d) = &as_discs {
                    assert_eq!(d.collides(&q), e.collides(), "{q:?}");
                    assert_eq!(d.clearance(&q), ce, "{q:?}");
                }
                let t = tree.report(&q);
                for c in &e.contacts {
                    assert!(t.contacts.contains(c), "tree missed {c:?} at {q:?}");
                }
                for c in &t.contacts {
                    if let Hit::Obstacle(o) = c.with {
                        let link = arm.link_poses(&q).nth(c.link).expect("link");
                        let d = match &world.obstacles()[o] {
                            Obstacle::Points(p) => {
                                p.segment_distance(link.start, link.end, link_radius)
                            }
                            Obstacle::Circle(c) => {
                                crate::link_distance(link.start, link.end, link_radius, c)
                            }
                            Obstacle::Polygon(_) => 0.0,
                        };
                        assert!(
                            d <= tree.margin(0.25) + 1e-12,
                            "tree contact {d} m away at {q:?}"
                        );
                    }
                }
                assert_eq!(tree.collides(&q), t.collides());
                hits += usize::from(e.collides());
            }
            // Radius-0 points on a segment arm are touched only by exact alignment (the disc
            // at 0.2, 0.75 is): walls of them let most links through.
            if radius + link_radius > 0.0 {
                assert!(hits > 300 && hits < 2700, "{hits} of 3000 collide");
            }
            // Out of reach points are dropped by `within_reach`, verdicts unchanged.
            let near = World::new(arm.clone(), world.obstacles().to_vec()).within_reach();
            let near = Exact::new(near);
            for _ in 0..500 {
                let q = [std::f64::consts::TAU * rnd(), std::f64::consts::TAU * rnd()];
                assert_eq!(near.collides(&q), exact.collides(&q));
            }
        }
    }
}
