//! All points' `k` nearest neighbours at once: a blocked search, eight queries at a time
//! against four points per SIMD step, with a single-precision prefilter and the exact
//! double-precision distance of the points it lets through.
//!
//! A roadmap needs every node's neighbours, and in many dimensions a kd-tree prunes little (in
//! 7-D with 5000 points the 10-nearest radius is about a third of the torus's side, so a query
//! visits nearly every leaf, and pays for descending and bounding every node on the way). From
//! [`BLOCKED_DIM`] dimensions on, eight queries consecutive in tree order (close together) go
//! together instead: they take the tree's leaves in tree order from their own outwards,
//! skipping a leaf whose box lies farther from the eight's box than their largest `k`-th
//! distance (no descent, one bound per leaf). A leaf is
//! //! measured four points against the eight queries per step, in `f32x4` lanes (four points
//! loaded once per axis for all eight). On a wrapping axis the step measures the chord of the
//! two angles (`(cos p − cos x)² + (sin p − sin x)²`, the squared distance in the plane,
//! never more than the squared angle between them): summed over the axes it is a lower bound
//! of the squared distance on the torus and costs a dot product (two multiplies and two adds
//! per axis, the cosines and sines computed once per point). Only the points within a query's
//! `k`-th distance plus a rounding margin of that bound are measured again, in `f64` exactly
//! as [`KdTree::nearest`] measures them, and offered. The margin bounds the single-precision
//! error (see [`prefilter_margin`]), so no point the exact search would take is filtered out:
//! the lists are those of one [`KdTree::nearest`] per point, bit for bit, ties by index.
//!
//! Below [`BLOCKED_DIM`] the tree prunes well and each point has its own search; up to
//! [`GRID_DIM`](super::grid::GRID_DIM) a grid of cells does better still (`grid.rs`).
//!
//! This is the shape of the "blocked all-kNN" and dual-tree searches (the query side grouped
//! as the reference side is, one bound per pair of groups), and of VAMP's vectorized checks:
//! several configurations per SIMD lane group, advancing together.

use super::{KdTree, Search, min_finite};
use std::f64::consts::TAU;
use wide::f32x4;

/// Queries measured together (their accumulators stay in registers).
const GROUP: usize = 8;

/// Points per SIMD lane group.
const LANES: usize = 4;

/// Groups per parallel task.
const TASK_GROUPS: usize = 8;

/// From this many dimensions on the blocked search runs; below, one tree search per point,
/// which prunes well there (CPU time on uniform points, one thread, loaded machine: in 5-D
/// per point 43 ms against blocked 49 ms for 5000 points, 210 against 298 ms for 20 000; in
/// 6-D 78 against 60 ms for 5000; in 7-D 140 against 75 ms for 5000, 1010 against 790 ms for
/// 20 000).
const BLOCKED_DIM: usize = 6;

/// Points per parallel task of the search one point at a time.
const TASK_POINTS: usize = 64;

/// A bound, above the largest possible error, of the single-precision prefilter's sum against
/// the double-precision value it stands for, over `dim` axes whose coordinates lie within
/// `[−m, m]` (`m ≥ 2π`). With `u = 2⁻²⁴`: on a limited axis each coordinate is off by `m·u`
/// once rounded, their difference by `4m·u`, its square (at most `(2m)²`) by
/// `2·2m·4m·u + 4m²·u = 20m²·u`; on a wrapping axis each cosine and sine by `2u` (rounded from
/// the double-precision one), the two products of the dot product by `6u` each, their sum
/// doubled by `26u`, less than `20m²·u`. The sum of `dim` terms, each at most `4m²` in size,
/// adds at most `dim·4m²·u` per addition: `dim·m²·u·(20 + 4·dim)` in all. Doubled for safety.
fn prefilter_margin(dim: usize, m: f64) -> f64 {
    let u = f64::from(f32::EPSILON) / 2.0;
    let dim = dim as f64;
    2.0 * dim * m * m * u * (20.0 + 4.0 * dim)
}

/// A leaf of the tree: its tree positions `[start, end)`, its node and its lane groups
/// `[chunk, chunk_end)` in the padded columns.
#[derive(Clone, Copy)]
struct Leaf {
    start: usize,
    end: usize,
    node: usize,
    chunk: usize,
    chunk_end: usize,
}

impl KdTree {
    /// The `k` nearest other points of every point of the tree (the caller's indices,
    /// `u32::MAX` where fewer than `k` exist), `k` per point in the caller's index order: the
    /// lists of [`nearest`](Self::nearest)`(point i, k, Some(i))` for every `i`, the same bit
    /// for bit (see the module's docs). Runs on the current rayon pool; the result does not
    /// depend on the thread count. Once `stop` says so the tasks left do nothing and the
    /// lists are unfinished (the caller asks again and discards them).
    pub(crate) fn all_nearest(&self, k: usize, stop: &(dyn Fn() -> bool + Sync)) -> Vec<u32> {
        use rayon::prelude::*;
        let n = self.ids.len();
        let mut lists = vec![u32::MAX; n * k];
        if k == 0 || n == 0 {
            return lists;
        }
        let dim = self.dim;
        if dim <= super::grid::GRID_DIM {
            return self.grid_nearest(k, stop);
        }
        if dim < BLOCKED_DIM {
            return self.each_nearest(k, stop);
        }
        let mut leaves = Vec::new();
        let mut leaf_at = vec![0u32; n];
        let mut chunks = 0;
        for (node, kd) in self.nodes.iter().enumerate() {
            if kd.left == u32::MAX {
                let (start, end) = (kd.start as usize, kd.end as usize);
                let chunk_end = chunks + (end - start).div_ceil(LANES);
                leaf_at[start..end].fill(leaves.len() as u32);
                leaves.push(Leaf {
                    start,
                    end,
                    node,
                    chunk: chunks,
                    chunk_end,
                });
                chunks = chunk_end;
            }
        }
        // The points in single precision, two columns per axis (a wrapping axis: the cosines
        // and the sines; a limited one: the coordinates, and an unused column), each leaf
        // padded to whole lane groups with NaN (a NaN sum passes no filter), and the tree
        // position of every padded slot.
        let mut columns = vec![[f32::NAN; LANES]; 2 * dim * chunks];
        let mut slot_pos = vec![u32::MAX; chunks * LANES];
        let mut m: f64 = TAU;
        for leaf in &leaves {
            for pos in leaf.start..leaf.end {
                let slot = leaf.chunk * LANES + (pos - leaf.start);
                slot_pos[slot] = pos as u32;
                let (c, lane) = (slot / LANES, slot % LANES);
                for a in 0..dim {
                    let x = self.columns[a * n + pos];
                    m = m.max(x.abs());
                    let (first, second) = if self.wrap[a] {
                        (x.cos() as f32, x.sin() as f32)
                    } else {
                        (x as f32, 0.0)
                    };
                    columns[(c * dim + a) * 2][lane] = first;
                    columns[(c * dim + a) * 2 + 1][lane] = second;
                }
            }
        }
        let columns: Vec<f32x4> = columns.into_iter().map(f32x4::from).collect();
        let scan = Scan {
            tree: self,
            k,
            leaves: &leaves,
            leaf_at: &leaf_at,
            columns: &columns,
            slot_pos: &slot_pos,
            margin: prefilter_margin(dim, m),
            wrapping: self.wrap.iter().filter(|&&w| w).count(),
        };
        let rows: Vec<Vec<u32>> = (0..n.div_ceil(GROUP * TASK_GROUPS))
            .into_par_iter()
            .map(|task| {
                if stop() {
                    return Vec::new();
                }
                let first = task * GROUP * TASK_GROUPS;
                let last = (first + GROUP * TASK_GROUPS).min(n);
                let mut out = Vec::with_capacity((last - first) * k);
                let mut buffers = Buffers::default();
                for start in (first..last).step_by(GROUP) {
                    scan.group(start, (start + GROUP).min(last), &mut buffers, &mut out);
                }
                out
            })
            .collect();
        for (task, row) in rows.iter().enumerate() {
            let first = task * GROUP * TASK_GROUPS;
            for (pos, ids) in (first..).zip(row.chunks_exact(k)) {
                let i = self.ids[pos] as usize;
                lists[i * k..(i + 1) * k].copy_from_slice(ids);
            }
        }
        lists
    }

    /// [`all_nearest`](Self::all_nearest) by one [`nearest`](Self::nearest) search per point,
    /// in parallel, in tree order (neighbouring queries visit the same nodes).
    fn each_nearest(&self, k: usize, stop: &(dyn Fn() -> bool + Sync)) -> Vec<u32> {
        use rayon::prelude::*;
        let (n, dim) = (self.ids.len(), self.dim);
        let mut by_tree = vec![u32::MAX; n * k];
        by_tree
            .par_chunks_mut(TASK_POINTS * k)
            .enumerate()
            .for_each_init(
                || {
                    (
                        Vec::with_capacity(k),
                        super::Scratch::default(),
                        vec![0.0; dim],
                    )
                },
                |(buf, scratch, q), (task, rows)| {
                    if stop() {
                        return;
                    }
                    for (row, pos) in rows.chunks_exact_mut(k).zip(task * TASK_POINTS..) {
                        for (a, x) in q.iter_mut().enumerate() {
                            *x = self.columns[a * n + pos];
                        }
                        let id = self.ids[pos] as usize;
                        self.nearest_with(q, k, Some(id), buf, scratch);
                        for (slot, &(_, j)) in row.iter_mut().zip(buf.iter()) {
                            *slot = j;
                        }
                    }
                },
            );
        let mut lists = vec![u32::MAX; n * k];
        for (row, &i) in by_tree.chunks_exact(k).zip(&self.ids) {
            let i = i as usize;
            lists[i * k..(i + 1) * k].copy_from_slice(row);
        }
        lists
    }

    /// Squared wrapped lower bound of the distance between any point of the box `[lo, hi]`
    /// and any point of node `node`'s box: per axis the gap between the two intervals, the
    /// shorter way round on a wrapping axis.
    fn box_distance2_to(&self, lo: &[f64], hi: &[f64], node: usize) -> f64 {
        let d = self.dim;
        let b = &self.boxes[node * 2 * d..(node + 1) * 2 * d];
        let mut s = 0.0;
        for axis in 0..d {
            let (la, ha) = (lo[axis], hi[axis]);
            let (lb, hb) = (b[axis], b[d + axis]);
            let gap = (lb - ha).max(la - hb);
            if gap <= 0.0 {
                continue;
            }
            let gap = if self.wrap[axis] {
                // Both intervals lie in [0, 2π): the other way round spans the rest.
                gap.min(TAU - (ha.max(hb) - la.min(lb))).max(0.0)
            } else {
                gap
            };
            s += gap * gap;
        }
        s
    }

    /// The squared distance from `q` (canonical) to the point at tree position `pos`: the
    /// same operations in the same order as a leaf scan of [`nearest`](Self::nearest).
    #[inline]
    fn point_distance2(&self, q: &[f64], pos: usize) -> f64 {
        let n = self.ids.len();
        let mut acc = 0.0;
        for (a, (&x, &w)) in q.iter().zip(&self.wrap).enumerate() {
            let p = self.columns[a * n + pos];
            let d = (p - x).abs();
            let d = if w { min_finite(d, TAU - d) } else { d };
            acc += d * d;
        }
        acc
    }
}

/// The prefilter sums of one lane group of points (`points`: its axes' two numbers, in
/// order) against a group's queries (`qb`). `TORUS`: every axis wraps (no test per axis).
#[inline(always)]
fn step<const TORUS: bool>(points: &[f32x4], qb: &[f32x4], wrap: &[bool]) -> [f32x4; GROUP] {
    let mut acc = [f32x4::splat(0.0); GROUP];
    for ((p, q), &w) in points
        .chunks_exact(2)
        .zip(qb.chunks_exact(2 * GROUP))
        .zip(wrap)
    {
        let (first, qa) = (p[0], &q[..GROUP]);
        if TORUS || w {
            // The chord less 2: cos p·(−2 cos x) + sin p·(−2 sin x).
            let (second, qs) = (p[1], &q[GROUP..]);
            for ((acc, &qc), &qs) in acc.iter_mut().zip(qa).zip(qs) {
                *acc += first * qc + second * qs;
            }
        } else {
            for (acc, &x) in acc.iter_mut().zip(qa) {
                let d = first - x;
                *acc += d * d;
            }
        }
    }
    acc
}

/// What every group's scan shares.
struct Scan<'a> {
    tree: &'a KdTree,
    k: usize,
    leaves: &'a [Leaf],
    /// The leaf of every tree position.
    leaf_at: &'a [u32],
    /// Lane group `c`, axis `a`, column `j` of the two: `columns[(c·dim + a)·2 + j]` (a
    /// lane group's numbers together, read in order by a step).
    columns: &'a [f32x4],
    slot_pos: &'a [u32],
    margin: f64,
    /// Wrapping axes (the chord sums are kept less `2` per wrapping axis).
    wrapping: usize,
}

/// A task's buffers, reused from group to group.
#[derive(Default)]
struct Buffers {
    /// The group's queries, `dim` numbers each.
    q: Vec<f64>,
    /// Axis by axis, each query's two prefilter numbers in every lane (a wrapping axis:
    /// `−2 cos x`, `−2 sin x`; a limited one: `x` and an unused one).
    qb: Vec<f32x4>,
    best: Vec<Vec<u128>>,
}

/// The running bounds of one group's scan.
struct Bounds {
    /// Each query's `k`-th distance² plus the margin, less `2` per wrapping axis, in single
    /// precision rounded up, in every lane (NaN past the group's queries).
    thresholds: [f32x4; GROUP],
    /// The largest `k`-th distance² of the group (`+∞` while one has fewer than `k`).
    largest: f64,
}

impl Scan<'_> {
    /// The neighbour lists of the points at tree positions `[start, end)` (at most
    /// [`GROUP`]), `k` per point, onto `out`.
    fn group(&self, start: usize, end: usize, buffers: &mut Buffers, out: &mut Vec<u32>) {
        let tree = self.tree;
        let (n, dim, k) = (tree.ids.len(), tree.dim, self.k);
        let count = end - start;
        let Buffers { q, qb, best } = buffers;
        q.clear();
        qb.clear();
        qb.resize(2 * dim * GROUP, f32x4::splat(f32::NAN));
        best.resize_with(GROUP, || Vec::with_capacity(k + 1));
        let mut lo = vec![f64::INFINITY; dim];
        let mut hi = vec![f64::NEG_INFINITY; dim];
        for g in 0..count {
            for a in 0..dim {
                let x = tree.columns[a * n + start + g];
                q.push(x);
                lo[a] = lo[a].min(x);
                hi[a] = hi[a].max(x);
                let (first, second) = if tree.wrap[a] {
                    (-2.0 * x.cos() as f32, -2.0 * x.sin() as f32)
                } else {
                    (x as f32, 0.0)
                };
                qb[(2 * a) * GROUP + g] = f32x4::splat(first);
                qb[(2 * a + 1) * GROUP + g] = f32x4::splat(second);
            }
        }
        let mut searches: Vec<Search<'_>> = (0..count)
            .map(|g| {
                let mut b = std::mem::take(&mut best[g]);
                b.clear();
                Search {
                    q: &q[g * dim..(g + 1) * dim],
                    k,
                    exclude: Some(tree.ids[start + g]),
                    best: b,
                    worst: f64::INFINITY,
                    block: Vec::new(),
                }
            })
            .collect();
        let mut bounds = Bounds {
            thresholds: [f32x4::splat(f32::NAN); GROUP],
            largest: f64::INFINITY,
        };
        self.refresh(&searches, &mut bounds);
        // Own leaf first, then the ones after it in tree order, round to the ones before.
        let own = self.leaf_at[start] as usize;
        let count = self.leaves.len();
        for l in (own..count).chain(0..own) {
            let leaf = &self.leaves[l];
            if tree.box_distance2_to(&lo, &hi, leaf.node) <= bounds.largest + self.margin {
                self.scan(leaf, qb, &mut searches, &mut bounds);
            }
        }
        for (g, s) in searches.into_iter().enumerate() {
            out.extend(s.best.iter().map(|&key| key as u32));
            out.extend(std::iter::repeat_n(u32::MAX, k - s.best.len()));
            best[g] = s.best;
        }
    }

    /// Sets the thresholds and the largest `k`-th distance from the searches.
    fn refresh(&self, searches: &[Search<'_>], bounds: &mut Bounds) {
        let mut largest: f64 = 0.0;
        let offset = 2.0 * self.wrapping as f64;
        for (t, s) in bounds.thresholds.iter_mut().zip(searches) {
            largest = largest.max(s.worst);
            let want = s.worst + self.margin - offset;
            let mut low = want as f32;
            if f64::from(low) < want {
                low = low.next_up();
            }
            *t = f32x4::splat(low);
        }
        bounds.largest = largest;
    }

    /// Measures the points of `leaf` against the group's queries, four at a time, and offers
    /// the ones the prefilter lets through.
    #[inline]
    fn scan(&self, leaf: &Leaf, qb: &[f32x4], searches: &mut [Search<'_>], bounds: &mut Bounds) {
        let tree = self.tree;
        let dim = tree.dim;
        for c in leaf.chunk..leaf.chunk_end {
            let points = &self.columns[c * dim * 2..(c + 1) * dim * 2];
            let acc = if tree.torus {
                step::<true>(points, qb, &tree.wrap)
            } else {
                step::<false>(points, qb, &tree.wrap)
            };
            let mut offered = false;
            for ((s, acc), t) in searches.iter_mut().zip(&acc).zip(&bounds.thresholds) {
                let mut mask = acc.simd_le(*t).to_bitmask();
                while mask != 0 {
                    let lane = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    let pos = self.slot_pos[c * LANES + lane] as usize;
                    let d2 = tree.point_distance2(s.q, pos);
                    if d2 <= s.worst {
                        let id = tree.ids[pos];
                        if Some(id) != s.exclude {
                            s.offer(d2, id);
                            offered = true;
                        }
                    }
                }
            }
            if offered {
                self.refresh(searches, bounds);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cspace_arm::{JointKind, JointSpace};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// `all_nearest` against one `nearest` per point.
    fn check(space: &JointSpace, pts: &[Vec<f64>], k: usize) {
        let tree = KdTree::new(space, pts);
        let all = tree.all_nearest(k, &|| false);
        assert_eq!(all.len(), pts.len() * k);
        for (i, p) in pts.iter().enumerate() {
            let mut want: Vec<u32> = tree
                .nearest(p, k, Some(i))
                .iter()
                .map(|&(_, j)| j as u32)
                .collect();
            want.resize(k, u32::MAX);
            assert_eq!(&all[i * k..(i + 1) * k], &want[..], "point {i}");
        }
    }

    fn random(space: &JointSpace, n: usize, seed: u64) -> Vec<Vec<f64>> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n).map(|_| space.sample(&mut rng)).collect()
    }

    #[test]
    fn matches_one_search_per_point_on_tori() {
        for (d, n, k, seed) in [
            (2, 3000, 10, 1),
            (6, 700, 7, 2),
            (7, 2500, 10, 3),
            (7, 40, 31, 4),
            (9, 900, 10, 10),
        ] {
            let space = JointSpace::torus(d);
            check(&space, &random(&space, n, seed), k);
        }
    }

    #[test]
    fn matches_with_limited_joints_and_wide_ranges() {
        let mut joints = vec![
            JointKind::Wrapping,
            JointKind::Limited {
                lo: -300.0,
                hi: 250.0,
            },
            JointKind::Wrapping,
            JointKind::Limited { lo: -1.0, hi: 1.0 },
        ];
        check(
            &JointSpace::new(joints.clone()),
            &random(&JointSpace::new(joints.clone()), 1500, 5),
            9,
        );
        joints.extend([
            JointKind::Wrapping,
            JointKind::Limited { lo: 0.0, hi: 0.5 },
            JointKind::Wrapping,
        ]);
        let space = JointSpace::new(joints);
        assert!(space.dim() >= BLOCKED_DIM);
        check(&space, &random(&space, 1500, 5), 9);
    }

    #[test]
    fn ties_near_ties_and_fewer_points_than_k() {
        // Many points at the same place, and points a rounding error apart, across the seam.
        let space = JointSpace::torus(7);
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        let mut pts = vec![vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 0.0]; 30];
        for _ in 0..300 {
            let base = [TAU - 1e-9, 0.5, 6.0, 1e-9, 3.0, 3.0, TAU - 1e-12];
            pts.push(
                base.iter()
                    .map(|&x| x + rng.random_range(-1e-7..1e-7))
                    .collect(),
            );
        }
        pts.extend(random(&space, 200, 7));
        check(&space, &pts, 12);
        check(&space, &pts[..5], 10);
        check(&space, &pts[..1], 3);
    }

    #[test]
    fn stops_when_asked() {
        for d in [2, 7] {
            let space = JointSpace::torus(d);
            let tree = KdTree::new(&space, &random(&space, 500, 8));
            let lists = tree.all_nearest(5, &|| true);
            assert_eq!(lists.len(), 500 * 5);
            assert!(lists.iter().all(|&j| j == u32::MAX));
            assert!(
                KdTree::new(&space, &[])
                    .all_nearest(5, &|| false)
                    .is_empty()
            );
            assert!(tree.all_nearest(0, &|| false).is_empty());
        }
    }

    #[test]
    fn the_prefilter_is_a_lower_bound_within_the_margin() {
        // Pairs at every distance, across the seam and near antipodes (where the chord is
        // loosest), in several dimensions: the single-precision sum the scan computes stays
        // within half the margin of the double-precision chord sum, which never exceeds the
        // squared torus distance (both less 2 per axis).
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        for dim in [1, 2, 7, 12] {
            let margin = prefilter_margin(dim, TAU);
            for trial in 0..20_000 {
                let p: Vec<f64> = (0..dim).map(|_| rng.random_range(0.0..TAU)).collect();
                let spread = [1e-6, 0.1, 1.0, std::f64::consts::PI][trial % 4];
                let x: Vec<f64> = p
                    .iter()
                    .map(|&v| (v + rng.random_range(-spread..spread)).rem_euclid(TAU))
                    .collect();
                let (mut s32, mut chord, mut d2) = (0.0f32, 0.0f64, 0.0f64);
                for a in 0..dim {
                    let (qc, qs) = (-2.0 * x[a].cos() as f32, -2.0 * x[a].sin() as f32);
                    s32 += p[a].cos() as f32 * qc + p[a].sin() as f32 * qs;
                    chord -= 2.0 * (p[a] - x[a]).cos();
                    let d = (p[a] - x[a]).abs();
                    let d = d.min(TAU - d);
                    d2 += d * d;
                }
                assert!(
                    (f64::from(s32) - chord).abs() <= margin / 2.0,
                    "{dim}: {s32} {chord}"
                );
                assert!(
                    chord <= d2 - 2.0 * dim as f64 + 1e-12,
                    "{dim}: {chord} {d2}"
                );
            }
        }
    }
}

#[cfg(test)]
mod timing {
    use super::*;
    use cspace_arm::JointSpace;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// `KNN_TIMING="d n all|one"`: one variant, for `perf stat`.
    #[test]
    #[ignore = "timing, run by hand"]
    fn time_all_nearest() {
        let spec = std::env::var("KNN_TIMING").unwrap_or_else(|_| "7 5000 all".into());
        let w: Vec<&str> = spec.split_whitespace().collect();
        let (d, n): (usize, usize) = (w[0].parse().unwrap_or(7), w[1].parse().unwrap_or(5000));
        let space = JointSpace::torus(d);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let pts: Vec<Vec<f64>> = (0..n).map(|_| space.sample(&mut rng)).collect();
        let tree = KdTree::new(&space, &pts);
        let t = std::time::Instant::now();
        if w[2] == "none" {
        } else if w[2] == "one" {
            let mut out = Vec::new();
            for (i, p) in pts.iter().enumerate() {
                tree.nearest_into(p, 10, Some(i), &mut out);
            }
        } else {
            tree.all_nearest(10, &|| false);
        }
        println!(
            "d={d} n={n} {}: {:.1} ms",
            w[2],
            t.elapsed().as_secs_f64() * 1e3
        );
    }
}
