//! Exact k-nearest neighbours under the wrap-around metric of a joint space: in one to three
//! dimensions a uniform grid of cells (`knn/grid.rs`), above a static kd-tree whose search
//! prunes cells with wrapped per-axis distances.
//!
//! On a wrapping axis the distance from a query angle `x` to a cell's arc `[lo, hi]` is `0` when
//! `x` lies in it and otherwise the shorter of the two ways round to its ends,
//! `min((lo − x) mod 2π, (x − hi) mod 2π)`; on a limited axis it is the plain distance to the
//! interval. The squared sum of these is a lower bound of the distance from `x` to every point in
//! the cell, so the search stays exact while skipping the cells that cannot hold a neighbour.

mod all;
mod grid;
mod neighbours;
#[cfg(test)]
mod test_support;
mod tiles;

pub(crate) use neighbours::Neighbours;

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

/// Points per leaf at most. A leaf is scanned as one block (every point's distance at once,
/// axis by axis over contiguous columns, which the compiler vectorises), so leaves are larger
/// than a point-at-a-time search would want: fewer nodes to descend and bound, more points
/// measured, each for less.
const LEAF: usize = 32;

/// An index over points of a joint space (wrapping angles canonical in `[0, 2π)`), answering
/// exact k-nearest-neighbour queries under [`JointSpace::distance`]: in one to three
/// dimensions a uniform grid of cells, above a static kd-tree.
///
/// Above three dimensions it is a kd-tree: each node keeps the bounding box of its points; a
/// search visits the child with the smaller wrapped lower bound first and skips every node
/// whose bound exceeds the current `k`-th distance. The points are stored by axis (one column
/// per joint, in tree order), so a leaf's distances are computed together.
///
/// In one to three dimensions no tree is built: the points are sorted into a grid of cells of
/// a couple of points each (`knn/grid.rs`), and a query scans the cells around its own, then
/// those its `k`-th distance still reaches. Its answers are the kd-tree's bit for bit (the
/// same distances, computed by the same operations, ties by index), for less work: the
/// grid is cheaper to build than the tree and a query measures fewer points.
///
/// Either way the index is complete once built: queries only read it, from any thread.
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
    /// Numbers per point (at least 1).
    dim: usize,
    index: Index,
}

/// What a [`KdTree`] holds.
#[derive(Clone, Debug)]
enum Index {
    /// In one to three dimensions: the grid of cells (`knn/grid.rs`).
    Grid(grid::Cells),
    /// Above: the kd-tree.
    Tree(Tree),
}

/// The kd-tree itself: the points in tree order and the nodes' boxes.
#[derive(Clone, Debug)]
struct Tree {
    dim: usize,
    wrap: Vec<bool>,
    torus: bool,
    /// The points in tree order, by axis: axis `a` of the point at tree position `i` is
    /// `columns[a * len + i]`.
    columns: Vec<f64>,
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
    block: Vec<f64>,
    best: Vec<u128>,
}

struct Search<'a> {
    q: &'a [f64],
    k: usize,
    exclude: Option<u32>,
    /// Best so far as keys `(bits of distance², id)`, sorted: for distances ≥ 0 the bits of
    /// an `f64` order as the numbers do, so one integer comparison orders by distance, ties
    /// by id.
    best: Vec<u128>,
    /// The `k`-th distance² so far (`+∞` while fewer than `k` are known).
    worst: f64,
    /// Squared distances of one leaf's points.
    block: Vec<f64>,
}

/// The search key of a point at squared distance `d2` (≥ 0) with index `id`.
#[inline]
fn key(d2: f64, id: u32) -> u128 {
    (u128::from(d2.to_bits()) << 32) | u128::from(id)
}

impl Search<'_> {
    #[inline]
    fn worst(&self) -> f64 {
        self.worst
    }

    /// Takes the point at squared distance `d2` with index `id` if it is among the `k` best
    /// so far (`d2 ≤ worst`, not NaN).
    #[inline]
    fn offer(&mut self, d2: f64, id: u32) {
        let key = key(d2, id);
        if self.best.len() == self.k {
            if key >= self.best[self.k - 1] {
                return;
            }
            self.best.pop();
        }
        // Insertion from the end: a new neighbour usually lands near it.
        let mut pos = self.best.len();
        self.best.push(key);
        while pos > 0 && self.best[pos - 1] > key {
            self.best[pos] = self.best[pos - 1];
            pos -= 1;
        }
        self.best[pos] = key;
        if self.best.len() == self.k {
            self.worst = f64::from_bits((self.best[self.k - 1] >> 32) as u64);
        }
    }
}

impl KdTree {
    /// An index over `points` (one per entry, each with `space.dim()` angles). Wrapping
    /// angles are taken modulo 2π, so any representative works.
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

    /// An index over points given as one flat slice, `space.dim()` numbers per point.
    pub fn from_flat(space: &JointSpace, flat: Vec<f64>) -> Self {
        Self::from_flat_until(space, flat, &|| false)
    }

    /// [`from_flat`](Self::from_flat), giving up once `stop` says so (above
    /// [`GRID_DIM`](grid::GRID_DIM) dimensions, asked at every subtree of more than
    /// [`POLL_BUILD`] points): the tree is then unfinished and only good for discarding.
    /// The grid of fewer dimensions is cheap and built whole.
    pub(crate) fn from_flat_until(
        space: &JointSpace,
        mut flat: Vec<f64>,
        stop: &(dyn Fn() -> bool + Sync),
    ) -> Self {
        let dim = space.dim().max(1);
        let mut wrap: Vec<bool> = space
            .joints()
            .iter()
            .map(|j| *j == JointKind::Wrapping)
            .collect();
        wrap.resize(dim, false);
        flat.truncate(flat.len() / dim * dim);
        for chunk in flat.chunks_mut(dim) {
            canonicalize(chunk, &wrap);
        }
        let index = match grid::Cells::new(&wrap, &flat) {
            Some(cells) => Index::Grid(cells),
            None => Index::Tree(Tree::build(dim, &wrap, &flat, stop, true)),
        };
        Self { dim, index }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        match &self.index {
            Index::Grid(cells) => cells.len(),
            Index::Tree(tree) => tree.ids.len(),
        }
    }

    /// Whether the index holds no point.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The `k` points nearest to `q` (leaving out the point of index `exclude`), as
    /// `(distance, index)` sorted by distance, ties by index. Fewer when there are fewer
    /// points; none when `q` has fewer than the space's dimensions.
    pub fn nearest(&self, q: &[f64], k: usize, exclude: Option<usize>) -> Vec<(f64, usize)> {
        let mut out = Vec::new();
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
        out.clear();
        if q.len() < self.dim {
            return;
        }
        match &self.index {
            Index::Grid(cells) => cells.nearest_into(q, k, exclude, out),
            Index::Tree(tree) => tree.nearest_into(q, k, exclude, out),
        }
    }
}

impl Tree {
    /// The tree over `flat`'s points (canonical, `dim` numbers each), giving up once `stop`
    /// says so; large subtrees are built in parallel where `parallel`.
    fn build(
        dim: usize,
        wrap: &[bool],
        flat: &[f64],
        stop: &(dyn Fn() -> bool + Sync),
        parallel: bool,
    ) -> Self {
        let n = flat.len() / dim;
        let mut order: Vec<u32> = (0..n as u32).collect();
        let mut tree = Subtree::default();
        if n > 0 {
            build(flat, dim, &mut order, 0, &mut tree, stop, parallel);
        }
        let mut columns = vec![0.0; n * dim];
        for (t, &i) in order.iter().enumerate() {
            let i = i as usize;
            for a in 0..dim {
                columns[a * n + t] = flat[i * dim + a];
            }
        }
        Self {
            dim,
            torus: wrap.iter().all(|&w| w),
            wrap: wrap.to_vec(),
            columns,
            ids: order,
            nodes: tree.nodes,
            boxes: tree.boxes,
        }
    }

    /// The tree over `points` in any number of dimensions (where a [`KdTree`] of one to three
    /// would hold a grid), for tests to compare against.
    #[cfg(test)]
    fn over(space: &JointSpace, points: &[Vec<f64>]) -> Self {
        let dim = space.dim().max(1);
        let wrap: Vec<bool> = (0..dim)
            .map(|a| space.joints().get(a) == Some(&JointKind::Wrapping))
            .collect();
        let mut flat = Vec::with_capacity(points.len() * dim);
        for p in points {
            let mut c = p.clone();
            c.resize(dim, 0.0);
            canonicalize(&mut c, &wrap);
            flat.extend_from_slice(&c);
        }
        Self::build(dim, &wrap, &flat, &|| false, false)
    }

    /// The tree of an index above three dimensions, for tests.
    #[cfg(test)]
    fn of(index: &KdTree) -> &Self {
        match &index.index {
            Index::Tree(tree) => tree,
            Index::Grid(_) => panic!("a grid in {} dimensions", index.dim),
        }
    }

    /// See [`KdTree::nearest`].
    #[cfg(test)]
    fn nearest(&self, q: &[f64], k: usize, exclude: Option<usize>) -> Vec<(f64, usize)> {
        let mut out = Vec::new();
        self.nearest_into(q, k, exclude, &mut out);
        out.into_iter()
            .map(|(d2, i)| (d2.sqrt(), i as usize))
            .collect()
    }

    /// See [`KdTree::nearest_into`].
    fn nearest_into(&self, q: &[f64], k: usize, exclude: Option<usize>, out: &mut Vec<(f64, u32)>) {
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
        canonicalize(&mut scratch.q, &self.wrap);
        let mut block = std::mem::take(&mut scratch.block);
        block.resize(LEAF, 0.0);
        let mut best = std::mem::take(&mut scratch.best);
        best.clear();
        let mut s = Search {
            q: &scratch.q,
            k,
            exclude: exclude.map(|e| e as u32),
            best,
            worst: f64::INFINITY,
            block,
        };
        self.search(0, &mut s);
        out.extend(
            s.best
                .iter()
                .map(|&key| (f64::from_bits((key >> 32) as u64), key as u32)),
        );
        scratch.block = s.block;
        scratch.best = s.best;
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
                let e = max0(l - x) + max0(x - h);
                let d = min_finite(e, TAU - (h - l) - e);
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

    /// Offers every point of the leaf `[start, end)` (tree positions) to the search. The
    /// squared distances of the whole leaf are summed axis by axis (the same operations, in
    /// the same order, as one point at a time: `|p − x|`, the short way round on a wrapping
    /// axis, squared and added), then the points within the current `k`-th distance are
    /// offered.
    #[inline]
    fn scan_leaf(&self, start: usize, end: usize, s: &mut Search<'_>) {
        let n = self.ids.len();
        let block = &mut s.block[..end - start];
        block.fill(0.0);
        for (a, (&x, &w)) in s.q.iter().zip(&self.wrap).enumerate() {
            let column = &self.columns[a * n + start..a * n + end];
            if w {
                for (acc, &p) in block.iter_mut().zip(column) {
                    let d = (p - x).abs();
                    let d = min_finite(d, TAU - d);
                    *acc += d * d;
                }
            } else {
                for (acc, &p) in block.iter_mut().zip(column) {
                    let d = (p - x).abs();
                    *acc += d * d;
                }
            }
        }
        for o in 0..end - start {
            let d2 = s.block[o];
            if d2 <= s.worst() {
                let id = self.ids[start + o];
                if Some(id) != s.exclude {
                    s.offer(d2, id);
                }
            }
        }
    }

    fn search(&self, node: usize, s: &mut Search<'_>) {
        let n = self.nodes[node];
        if n.left == u32::MAX {
            self.scan_leaf(n.start as usize, n.end as usize, s);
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

/// The smaller of `a` and `b`, which are numbers here (canonical angles and their differences):
/// a plain comparison, which compiles to one `minpd` where `f64::min`'s NaN rule adds three
/// instructions to every point and axis of a leaf scan. Equal to `a.min(b)` for numbers.
#[inline(always)]
fn min_finite(a: f64, b: f64) -> f64 {
    if b < a { b } else { a }
}

/// `a.max(0.0)` for a number `a`, by a plain comparison (see [`min_finite`]).
#[inline(always)]
fn max0(a: f64) -> f64 {
    if a > 0.0 { a } else { 0.0 }
}

/// Wraps the angles of the wrapping axes into `[0, 2π)`, as [`JointSpace::canonicalize`]
/// does, without its floating-point remainder for angles already there (sampled ones are):
/// for those [`cspace_arm::wrap_angle_positive`] returns the angle itself.
#[inline]
fn canonicalize(q: &mut [f64], wrap: &[bool]) {
    for (x, &w) in q.iter_mut().zip(wrap) {
        if w && !(*x >= 0.0 && *x < TAU) {
            *x = cspace_arm::wrap_angle_positive(*x);
        }
    }
}

/// Subtrees with more points than this are built in parallel (their two halves on the
/// current rayon pool); the layout is the same either way.
const PARALLEL_BUILD: usize = 4096;

/// Subtrees with more points than this ask the build's `stop` first.
const POLL_BUILD: usize = 1024;

/// A subtree: its nodes in preorder (child indices relative to its first node) and their
/// boxes.
#[derive(Default)]
struct Subtree {
    nodes: Vec<KdNode>,
    boxes: Vec<f64>,
}

/// Builds the subtree over `order` (indices into `flat`; `offset` is where it starts in tree
/// order), appending it to `out` in preorder: the node, its left subtree, its right subtree.
/// Large subtrees build their halves in parallel into their own buffers, appended in the
/// same order, so the tree does not depend on the thread count.
fn build(
    flat: &[f64],
    dim: usize,
    order: &mut [u32],
    offset: usize,
    out: &mut Subtree,
    stop: &(dyn Fn() -> bool + Sync),
    parallel: bool,
) {
    let me = out.nodes.len();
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
    out.boxes.extend_from_slice(&lo);
    out.boxes.extend_from_slice(&hi);
    out.nodes.push(KdNode {
        start: offset as u32,
        end: (offset + n) as u32,
        left: u32::MAX,
        right: u32::MAX,
    });
    if n <= LEAF || (n > POLL_BUILD && stop()) {
        return;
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
    if parallel && n > PARALLEL_BUILD {
        let (mut left, mut right) = (Subtree::default(), Subtree::default());
        rayon::join(
            || build(flat, dim, l, offset, &mut left, stop, true),
            || build(flat, dim, r, offset + mid, &mut right, stop, true),
        );
        let base = out.nodes.len() as u32;
        out.nodes[me].left = base;
        out.nodes[me].right = base + left.nodes.len() as u32;
        let right_base = base + left.nodes.len() as u32;
        append(out, left, base);
        append(out, right, right_base);
    } else {
        out.nodes[me].left = out.nodes.len() as u32;
        build(flat, dim, l, offset, out, stop, parallel);
        out.nodes[me].right = out.nodes.len() as u32;
        build(flat, dim, r, offset + mid, out, stop, parallel);
    }
}

/// Appends subtree `sub` (built with child indices from 0) to `out`, where it starts at node
/// `base`.
fn append(out: &mut Subtree, sub: Subtree, base: u32) {
    out.nodes.extend(sub.nodes.into_iter().map(|mut node| {
        if node.left != u32::MAX {
            node.left += base;
            node.right += base;
        }
        node
    }));
    out.boxes.extend_from_slice(&sub.boxes);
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
    fn parallel_build_gives_the_same_tree_and_answers() {
        // Large enough that the top subtrees are built in parallel.
        let space = JointSpace::torus(4);
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let pts: Vec<Vec<f64>> = (0..3 * PARALLEL_BUILD)
            .map(|_| space.sample(&mut rng))
            .collect();
        let on = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("pool")
                .install(|| KdTree::new(&space, &pts))
        };
        let (one, four) = (on(1), on(4));
        assert_eq!(format!("{one:?}"), format!("{four:?}"));
        assert!(Tree::of(&one).nodes.len() > 100);
        assert_eq!(
            format!("{:?}", Tree::of(&one)),
            format!("{:?}", Tree::over(&space, &pts))
        );
        for q in pts.iter().step_by(97) {
            assert_eq!(one.nearest(q, 10, None), four.nearest(q, 10, None));
        }
        check(space, 3 * PARALLEL_BUILD, 100, 10, 5);
    }

    #[test]
    fn the_build_leaves_everything_a_query_needs() {
        use rayon::prelude::*;
        // In up to three dimensions the index is a grid and holds no tree; above, a tree.
        let space = JointSpace::torus(2);
        let mut rng = ChaCha8Rng::seed_from_u64(10);
        let pts: Vec<Vec<f64>> = (0..2 * PARALLEL_BUILD)
            .map(|_| space.sample(&mut rng))
            .collect();
        let flat: Vec<f64> = pts.iter().flatten().copied().collect();
        let index = KdTree::from_flat_until(&space, flat, &|| false);
        assert!(matches!(index.index, Index::Grid(_)));
        assert_eq!(index.len(), pts.len());
        // Many queries at once on a pool: every answer is the kd-tree's.
        let kd = Tree::over(&space, &pts);
        let queries: Vec<&Vec<f64>> = pts.iter().step_by(37).collect();
        let answers: Vec<Vec<(f64, usize)>> = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .expect("pool")
            .install(|| {
                queries
                    .par_iter()
                    .map(|q| index.nearest(q, 8, None))
                    .collect()
            });
        for (q, got) in queries.iter().zip(&answers) {
            assert_eq!(got, &kd.nearest(q, 8, None));
        }
        for d in 1..=3 {
            let space = JointSpace::torus(d);
            let index = KdTree::new(&space, &[vec![0.5; d]]);
            assert!(matches!(index.index, Index::Grid(_)));
        }
        let seven = JointSpace::torus(7);
        let flat7: Vec<f64> = (0..700).map(|i| f64::from(i) * 0.37 % TAU).collect();
        let index = KdTree::from_flat_until(&seven, flat7, &|| false);
        assert!(matches!(index.index, Index::Tree(_)));
        assert_eq!(index.len(), 100);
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
