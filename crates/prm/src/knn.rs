//! Exact k-nearest neighbours under the wrap-around metric of a joint space: a static kd-tree
//! whose search prunes cells with wrapped per-axis distances.
//!
//! On a wrapping axis the distance from a query angle `x` to a cell's arc `[lo, hi]` is `0` when
//! `x` lies in it and otherwise the shorter of the two ways round to its ends,
//! `min((lo − x) mod 2π, (x − hi) mod 2π)`; on a limited axis it is the plain distance to the
//! interval. The squared sum of these is a lower bound of the distance from `x` to every point in
//! the cell, so the search stays exact while skipping the cells that cannot hold a neighbour.

use cspace_arm::{JointKind, JointSpace};
use std::f64::consts::TAU;

#[derive(Clone, Copy, Debug)]
struct KdNode {
    /// Range of the node's points in tree order.
    start: u32,
    end: u32,
    /// Children (`u32::MAX` for a leaf).
    left: u32,
    right: u32,
}

/// A static kd-tree over points of a joint space (wrapping angles canonical in `[0, 2π)`),
/// answering exact k-nearest-neighbour queries under [`JointSpace::distance`].
///
/// Each node keeps the bounding box of its points; a search visits the child with the smaller
/// wrapped lower bound first and skips every node whose bound exceeds the current `k`-th
/// distance.
///
/// # Example
/// ```
/// use cspace_arm::JointSpace;
/// use cspace_prm::KdTree;
/// use std::f64::consts::TAU;
///
/// let space = JointSpace::torus(2);
/// let points = vec![vec![0.1, 0.0], vec![3.0, 3.0], vec![TAU - 0.1, 0.0]];
/// let tree = KdTree::new(&space, &points);
/// // Across the seam, 0.05 is 0.05 from 0.1 and 0.15 from 2π − 0.1.
/// let near = tree.nearest(&[0.05, 0.0], 2, None);
/// assert_eq!(near.iter().map(|n| n.1).collect::<Vec<_>>(), vec![0, 2]);
/// ```
#[derive(Clone, Debug)]
pub struct KdTree {
    dim: usize,
    wrap: Vec<bool>,
    torus: bool,
    /// Points in tree order, `dim` numbers each.
    points: Vec<f64>,
    /// The caller's index of each point in tree order.
    ids: Vec<u32>,
    nodes: Vec<KdNode>,
    /// Per node: the lower corners then the upper corners of its box (`2·dim` numbers).
    boxes: Vec<f64>,
}

/// Reusable buffers of a search.
#[derive(Default)]
pub(crate) struct Scratch {
    q: Vec<f64>,
}

struct Search<'a> {
    q: &'a [f64],
    k: usize,
    exclude: Option<u32>,
    /// Best so far, sorted by (distance², id).
    best: Vec<(f64, u32)>,
}

impl Search<'_> {
    #[inline]
    fn worst(&self) -> f64 {
        if self.best.len() < self.k {
            f64::INFINITY
        } else {
            self.best[self.k - 1].0
        }
    }

    #[inline]
    fn offer(&mut self, d2: f64, id: u32) {
        if self.best.len() == self.k {
            let last = self.best[self.k - 1];
            if (d2, id) >= last {
                return;
            }
            self.best.pop();
        }
        let pos = self.best.partition_point(|&(d, i)| (d, i) < (d2, id));
        self.best.insert(pos, (d2, id));
    }
}

impl KdTree {
    /// A tree over `points` (one per entry, each with `space.dim()` angles). Wrapping angles
    /// are taken modulo 2π, so any representative works.
    pub fn new(space: &JointSpace, points: &[Vec<f64>]) -> Self {
        let dim = space.dim();
        let mut flat = Vec::with_capacity(points.len() * dim);
        for p in points {
            let mut c = p.clone();
            c.resize(dim, 0.0);
            flat.extend_from_slice(&c);
        }
        Self::from_flat(space, flat)
    }

    /// A tree over points given as one flat slice, `space.dim()` numbers per point.
    pub fn from_flat(space: &JointSpace, mut flat: Vec<f64>) -> Self {
        let dim = space.dim().max(1);
        for chunk in flat.chunks_mut(dim) {
            space.canonicalize(chunk);
        }
        let n = flat.len() / dim;
        let wrap: Vec<bool> = space
            .joints()
            .iter()
            .map(|j| *j == JointKind::Wrapping)
            .collect();
        let mut order: Vec<u32> = (0..n as u32).collect();
        let mut nodes = Vec::new();
        let mut boxes = Vec::new();
        if n > 0 {
            let leaf = 4 + 2 * dim;
            build(&flat, dim, leaf, &mut order, 0, &mut nodes, &mut boxes);
        }
        let mut points = Vec::with_capacity(n * dim);
        for &i in &order {
            let i = i as usize;
            points.extend_from_slice(&flat[i * dim..(i + 1) * dim]);
        }
        Self {
            dim,
            torus: wrap.iter().all(|&w| w),
            wrap,
            points,
            ids: order,
            nodes,
            boxes,
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// Whether the tree holds no point.
    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }

    /// The `k` points nearest to `q` (leaving out the point of index `exclude`), as
    /// `(distance, index)` sorted by distance, ties by index.
    pub fn nearest(&self, q: &[f64], k: usize, exclude: Option<usize>) -> Vec<(f64, usize)> {
        let mut out = Vec::with_capacity(k);
        self.nearest_into(q, k, exclude, &mut out);
        out.into_iter()
            .map(|(d2, i)| (d2.sqrt(), i as usize))
            .collect()
    }

    /// Like [`nearest`](Self::nearest), into `out` as `(distance², index)`.
    pub fn nearest_into(
        &self,
        q: &[f64],
        k: usize,
        exclude: Option<usize>,
        out: &mut Vec<(f64, u32)>,
    ) {
        let mut scratch = Scratch::default();
        self.nearest_with(q, k, exclude, out, &mut scratch);
    }

    /// Like [`nearest_into`](Self::nearest_into), reusing `scratch` between calls.
    pub(crate) fn nearest_with(
        &self,
        q: &[f64],
        k: usize,
        exclude: Option<usize>,
        out: &mut Vec<(f64, u32)>,
        scratch: &mut Scratch,
    ) {
        out.clear();
        if k == 0 || self.nodes.is_empty() || q.len() < self.dim {
            return;
        }
        scratch.q.clear();
        scratch.q.extend_from_slice(&q[..self.dim]);
        for (x, &w) in scratch.q.iter_mut().zip(&self.wrap) {
            if w {
                *x = cspace_arm::wrap_angle_positive(*x);
            }
        }
        let mut s = Search {
            q: &scratch.q,
            k,
            exclude: exclude.map(|e| e as u32),
            best: std::mem::take(out),
        };
        self.search(0, &mut s);
        *out = s.best;
    }

    /// Squared wrapped distance from `q` to node `node`'s box, stopping early above `limit`.
    #[inline]
    fn box_distance2(&self, node: usize, q: &[f64], limit: f64) -> f64 {
        let b = &self.boxes[node * 2 * self.dim..(node + 1) * 2 * self.dim];
        let (lo, hi) = b.split_at(self.dim);
        if self.torus {
            // Branch-free: e is how far x lies outside [l, h] on the line; the other way round
            // is 2π − (h − l) − e.
            let mut s = 0.0;
            for ((&x, &l), &h) in q.iter().zip(lo).zip(hi) {
                let e = (l - x).max(0.0) + (x - h).max(0.0);
                let d = e.min(TAU - (h - l) - e);
                s += d * d;
            }
            return s;
        }
        let mut s = 0.0;
        for a in 0..self.dim {
            let x = q[a];
            let (l, h) = (lo[a], hi[a]);
            let d = if x >= l && x <= h {
                continue;
            } else if self.wrap[a] {
                // Everything lies in [0, 2π): the two ways round without a modulo.
                if x < l {
                    (l - x).min(x + TAU - h)
                } else {
                    (x - h).min(l + TAU - x)
                }
            } else if x < l {
                l - x
            } else {
                x - h
            };
            s += d * d;
            if s > limit {
                return s;
            }
        }
        s
    }

    #[inline]
    fn point_distance2(&self, p: &[f64], q: &[f64], limit: f64) -> f64 {
        if self.torus {
            // Branch-free on the torus: every axis wraps.
            let mut s = 0.0;
            for (x, y) in p.iter().zip(q) {
                let d = (x - y).abs();
                let d = d.min(TAU - d);
                s += d * d;
            }
            return s;
        }
        let mut s = 0.0;
        for a in 0..self.dim {
            let mut d = (p[a] - q[a]).abs();
            if self.wrap[a] && d > std::f64::consts::PI {
                d = TAU - d;
            }
            s += d * d;
            if s > limit {
                return s;
            }
        }
        s
    }

    fn search(&self, node: usize, s: &mut Search<'_>) {
        let n = self.nodes[node];
        if n.left == u32::MAX {
            for i in n.start as usize..n.end as usize {
                let id = self.ids[i];
                if Some(id) == s.exclude {
                    continue;
                }
                let p = &self.points[i * self.dim..(i + 1) * self.dim];
                let worst = s.worst();
                let d2 = self.point_distance2(p, s.q, worst);
                if d2 <= worst {
                    s.offer(d2, id);
                }
            }
            return;
        }
        let (l, r) = (n.left as usize, n.right as usize);
        let worst = s.worst();
        let dl = self.box_distance2(l, s.q, worst);
        let dr = self.box_distance2(r, s.q, worst);
        let (first, df, second, ds) = if dl <= dr {
            (l, dl, r, dr)
        } else {
            (r, dr, l, dl)
        };
        if df <= s.worst() {
            self.search(first, s);
        }
        if ds <= s.worst() {
            self.search(second, s);
        }
    }
}

/// Builds the subtree over `order` (indices into `flat`), returns its node index.
fn build(
    flat: &[f64],
    dim: usize,
    leaf: usize,
    order: &mut [u32],
    offset: usize,
    nodes: &mut Vec<KdNode>,
    boxes: &mut Vec<f64>,
) -> u32 {
    let me = nodes.len();
    let n = order.len();
    let mut lo = vec![f64::INFINITY; dim];
    let mut hi = vec![f64::NEG_INFINITY; dim];
    for &i in order.iter() {
        let p = &flat[i as usize * dim..(i as usize + 1) * dim];
        for a in 0..dim {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    boxes.extend_from_slice(&lo);
    boxes.extend_from_slice(&hi);
    nodes.push(KdNode {
        start: offset as u32,
        end: (offset + n) as u32,
        left: u32::MAX,
        right: u32::MAX,
    });
    if n <= leaf {
        return me as u32;
    }
    // Split the widest axis at the median.
    let axis = (0..dim)
        .max_by(|&a, &b| {
            (hi[a] - lo[a])
                .partial_cmp(&(hi[b] - lo[b]))
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .unwrap_or(0);
    let mid = n / 2;
    let key = |i: &u32| (flat[*i as usize * dim + axis], *i);
    order.select_nth_unstable_by(mid, |x, y| {
        key(x)
            .partial_cmp(&key(y))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let (l, r) = order.split_at_mut(mid);
    let left = build(flat, dim, leaf, l, offset, nodes, boxes);
    let right = build(flat, dim, leaf, r, offset + mid, nodes, boxes);
    nodes[me].left = left;
    nodes[me].right = right;
    me as u32
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn brute(
        space: &JointSpace,
        pts: &[Vec<f64>],
        q: &[f64],
        k: usize,
        ex: Option<usize>,
    ) -> Vec<(f64, usize)> {
        let mut all: Vec<(f64, usize)> = pts
            .iter()
            .enumerate()
            .filter(|(i, _)| Some(*i) != ex)
            .map(|(i, p)| (space.distance_squared(p, q), i))
            .collect();
        all.sort_by(|a, b| a.partial_cmp(b).expect("finite"));
        all.truncate(k);
        all.into_iter().map(|(d, i)| (d.sqrt(), i)).collect()
    }

    fn check(space: JointSpace, n: usize, queries: usize, k: usize, seed: u64) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let pts: Vec<Vec<f64>> = (0..n).map(|_| space.sample(&mut rng)).collect();
        let tree = KdTree::new(&space, &pts);
        for qi in 0..queries {
            // Queries near the seam too, and in non-canonical form.
            let mut q = space.sample(&mut rng);
            if qi % 3 == 0 {
                for (x, j) in q.iter_mut().zip(space.joints()) {
                    if *j == JointKind::Wrapping {
                        *x = if rng.random::<bool>() {
                            0.01 * rng.random::<f64>()
                        } else {
                            TAU - 0.01 * rng.random::<f64>() - 4.0 * TAU
                        };
                    }
                }
            }
            let ex = if qi % 2 == 0 { Some(qi % n) } else { None };
            let got = tree.nearest(&q, k, ex);
            let want = brute(&space, &pts, &q, k, ex);
            assert_eq!(got.len(), want.len());
            for (g, w) in got.iter().zip(&want) {
                assert!((g.0 - w.0).abs() < 1e-12, "{g:?} vs {w:?}");
                assert_eq!(g.1, w.1, "{got:?} vs {want:?}");
            }
        }
    }

    #[test]
    fn matches_brute_force_on_the_2_torus() {
        check(JointSpace::torus(2), 2000, 300, 10, 1);
    }

    #[test]
    fn matches_brute_force_on_the_7_torus() {
        check(JointSpace::torus(7), 3000, 200, 10, 2);
        check(JointSpace::torus(7), 50, 50, 31, 3);
    }

    #[test]
    fn matches_brute_force_with_limited_joints() {
        let space = JointSpace::new(vec![
            JointKind::Wrapping,
            JointKind::Limited { lo: -2.0, hi: 1.5 },
            JointKind::Wrapping,
        ]);
        check(space, 1500, 200, 7, 4);
    }

    #[test]
    fn small_and_degenerate_inputs() {
        let space = JointSpace::torus(2);
        let empty = KdTree::new(&space, &[]);
        assert!(empty.nearest(&[0.0, 0.0], 3, None).is_empty());
        let same = vec![vec![1.0, 1.0]; 40];
        let tree = KdTree::new(&space, &same);
        let got = tree.nearest(&[1.0, 1.0], 5, Some(0));
        assert_eq!(
            got.iter().map(|g| g.1).collect::<Vec<_>>(),
            vec![1, 2, 3, 4, 5]
        );
        assert_eq!(tree.nearest(&[0.0, 0.0], 100, None).len(), 40);
    }
}
