//! All points' `k` nearest neighbours at once: a blocked search, eight queries at a time
//! against eight points, with a single-precision prefilter and the exact double-precision
//! distance of the points it lets through.
//!
//! A roadmap needs every node's neighbours, and in many dimensions a kd-tree prunes little (in
//! 7-D with 5000 points the 10-nearest radius is about a third of the torus's side, so a query
//! visits nearly every leaf, and pays for descending and bounding every node on the way). From
//! [`BLOCKED_DIM`] dimensions on, the points go in groups of eight consecutive in tree order
//! (close together), and every pair of groups is measured once as an 8 × 8 tile serving both
//! ways (`tiles.rs`), skipped when the two groups' boxes lie farther apart than both groups'
//! largest `k`-th distances. A tile's 64 squared distances are computed in single-precision
//! SIMD lanes (eight points loaded once per axis for all eight queries) by the operations of
//! the exact distance (`|p − x|`, on a wrapping axis the shorter of it and `2π` less it,
//! squared and added); only the points within a query's `k`-th distance plus a rounding
//! margin are measured again, in `f64` exactly as [`KdTree::nearest`] measures them, and
//! offered. The margin bounds the single-precision error (see [`prefilter_margin`](super::tiles::prefilter_margin)), so no
//! point the exact search would take is filtered out: the lists are those of one
//! [`KdTree::nearest`] per point, bit for bit, ties by index.
//!
//! Below [`BLOCKED_DIM`] the tree prunes well and each point has its own search; up to
//! [`GRID_DIM`](super::grid::GRID_DIM) a grid of cells does better still (`grid.rs`).
//!
//! This is the shape of the "blocked all-kNN" and dual-tree searches (the query side grouped
//! as the reference side is, one bound per pair of groups), and of VAMP's vectorized checks:
//! several configurations per SIMD lane group, advancing together.

use super::tiles::TileKernel;
use super::{Index, KdTree, Neighbours, Tree, min_finite};
use std::f64::consts::TAU;

/// From this many dimensions on the blocked search runs; below, one tree search per point,
/// which prunes well there (CPU time on uniform points, one thread, loaded machine: in 5-D
/// per point 43 ms against blocked 49 ms for 5000 points, 210 against 298 ms for 20 000; in
/// 6-D 78 against 60 ms for 5000; in 7-D 140 against 75 ms for 5000, 1010 against 790 ms for
/// 20 000).
const BLOCKED_DIM: usize = 6;

/// Points per parallel task of the search one point at a time.
const TASK_POINTS: usize = 64;

impl KdTree {
    /// The indices of [`all_neighbours`](Self::all_neighbours)'s lists, for tests.
    #[cfg(test)]
    pub(crate) fn all_nearest(&self, k: usize, stop: &(dyn Fn() -> bool + Sync)) -> Vec<u32> {
        self.all_neighbours(k, stop).ids
    }

    /// The `k` nearest other points of every point of the tree (the caller's indices,
    /// `u32::MAX` where fewer than `k` exist), `k` per point in the caller's index order,
    /// with their squared distances: the lists of [`nearest_into`](Self::nearest_into)`(point
    /// i, k, Some(i))` for every `i`, the same bit for bit (see the module's docs). Runs on
    /// the current rayon pool; the result does not depend on the thread count. Once `stop`
    /// says so the tasks left do nothing and the lists are unfinished (the caller asks again
    /// and discards them).
    pub(crate) fn all_neighbours(&self, k: usize, stop: &(dyn Fn() -> bool + Sync)) -> Neighbours {
        let n = self.len();
        if k == 0 || n == 0 {
            return Neighbours::unknown(n, k);
        }
        match &self.index {
            Index::Grid(cells) => cells.all_nearest(k, stop),
            Index::Tree(tree) if tree.dim < BLOCKED_DIM => tree.each_nearest(k, stop),
            Index::Tree(tree) => tree.tile_nearest(k, stop, TileKernel::Best),
        }
    }
}

impl Tree {
    /// [`KdTree::all_neighbours`] by one [`KdTree::nearest`] search per point,
    /// in parallel, in tree order (neighbouring queries visit the same nodes).
    fn each_nearest(&self, k: usize, stop: &(dyn Fn() -> bool + Sync)) -> Neighbours {
        use rayon::prelude::*;
        let (n, dim) = (self.ids.len(), self.dim);
        let mut by_tree = vec![u32::MAX; n * k];
        let mut d2_by_tree = vec![f64::INFINITY; n * k];
        by_tree
            .par_chunks_mut(TASK_POINTS * k)
            .zip(d2_by_tree.par_chunks_mut(TASK_POINTS * k))
            .enumerate()
            .for_each_init(
                || {
                    (
                        Vec::with_capacity(k),
                        super::Scratch::default(),
                        vec![0.0; dim],
                    )
                },
                |(buf, scratch, q), (task, (rows, d2_rows))| {
                    if stop() {
                        return;
                    }
                    for ((row, d2_row), pos) in rows
                        .chunks_exact_mut(k)
                        .zip(d2_rows.chunks_exact_mut(k))
                        .zip(task * TASK_POINTS..)
                    {
                        for (a, x) in q.iter_mut().enumerate() {
                            *x = self.columns[a * n + pos];
                        }
                        let id = self.ids[pos] as usize;
                        self.nearest_with(q, k, Some(id), buf, scratch);
                        for ((slot, d2), &(e, j)) in
                            row.iter_mut().zip(d2_row.iter_mut()).zip(buf.iter())
                        {
                            (*slot, *d2) = (j, e);
                        }
                    }
                },
            );
        Neighbours {
            k,
            ids: by_tree,
            d2: d2_by_tree,
        }
        .into_caller_order(&self.ids)
    }

    /// The squared distance from `q` (canonical) to the point at tree position `pos`: the
    /// same operations in the same order as a leaf scan of [`KdTree::nearest`].
    #[inline]
    pub(super) fn point_distance2(&self, q: &[f64], pos: usize) -> f64 {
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

#[cfg(test)]
mod tests {
    use super::super::test_support::{check_lists, check_on_one_thread_and_three, random};
    use super::*;
    use cspace_arm::{JointKind, JointSpace};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// `all_nearest` against one `nearest` per point and brute force; from [`BLOCKED_DIM`]
    /// on, the portable tiles against the dispatched ones too.
    fn check(space: &JointSpace, pts: &[Vec<f64>], k: usize) {
        let tree = KdTree::new(space, pts);
        let all = tree.all_neighbours(k, &|| false);
        assert_eq!(tree.all_nearest(k, &|| false), all.ids);
        check_lists(space, &tree, pts, k, &all, 1);
        if space.dim() >= BLOCKED_DIM {
            let portable = Tree::of(&tree).tile_nearest(k, &|| false, TileKernel::Portable);
            assert_eq!(portable, all, "portable tiles");
        }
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
    fn the_same_lists_on_one_thread_and_three() {
        // The tiles' searches are offered points from several tasks at once: the lists must
        // not depend on which comes first, nor on the compiled copy. 12 000 points: many
        // tasks, every tile size.
        let space = JointSpace::torus(7);
        let pts = random(&space, 12_000, 12);
        let best = check_on_one_thread_and_three(&space, &pts, 10, 101, |tree| {
            tree.all_neighbours(10, &|| false)
        });
        let portable = check_on_one_thread_and_three(&space, &pts, 10, 1009, |tree| {
            Tree::of(tree).tile_nearest(10, &|| false, TileKernel::Portable)
        });
        assert_eq!(best, portable);
        for n in 1..=17 {
            check(&space, &pts[..n], 4);
        }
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
}

#[cfg(test)]
mod timing {
    use super::*;
    use cspace_arm::JointSpace;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// `KNN_TIMING="d n all|portable|one|none"`: one variant, for `perf stat` or callgrind
    /// (`portable`: the tiles' portable copy where `all` runs the AVX2 one).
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
        } else if w[2] == "portable" {
            Tree::of(&tree).tile_nearest(10, &|| false, TileKernel::Portable);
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
