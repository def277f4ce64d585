//! All points' `k` nearest neighbours in few dimensions by a uniform grid of cells (a cell
//! list): every query scans its own cell, then the rings of cells around it, until the ring's
//! lower bound exceeds its `k`-th distance.
//!
//! In two or three dimensions a cell holds a couple of points and a query's `k` nearest lie
//! within two or three rings, so a query measures a few dozen points and bounds a few rings,
//! where a kd-tree search descends and bounds a dozen nodes and scans whole leaves. A wrapping
//! axis's cells wrap round (the ring at offset `r` is `r` cells away the short way round); a
//! limited axis's cells span the points' range and stop at its ends.
//!
//! The lists are those of one [`KdTree::nearest`] per point, bit for bit: every point is
//! measured with the same operations in the same order as a leaf scan
//! ([`KdTree::point_distance2`]), offered to the same [`Search`] (ordered by distance, ties by
//! index), and a ring is skipped only when its bound, less a margin far above any rounding of
//! the cell arithmetic, lies above the `k`-th distance: no point the exact search would take
//! is left out, and the `k` best keys of a set do not depend on the order they are offered in.

use super::{KdTree, Search};
use std::f64::consts::TAU;

/// Up to this many dimensions the grid search runs (above, cells multiply and rings thicken).
pub(super) const GRID_DIM: usize = 3;

/// Points per cell wanted, on average.
const PER_CELL: f64 = 2.0;

/// Queries per parallel task (consecutive in cell order: they visit the same cells).
const TASK_POINTS: usize = 128;

/// The grid: the points sorted by cell, by axis, and each cell's range in that order.
struct Grid<'a> {
    tree: &'a KdTree,
    /// Cells per axis (the last axis varies fastest in a cell's index).
    cells: Vec<usize>,
    /// Lower end and width of the cells of each axis.
    origin: Vec<f64>,
    width: Vec<f64>,
    /// Axis `a` of the point at sorted position `s`: `columns[a * n + s]`.
    columns: Vec<f64>,
    /// The caller's index of each sorted position.
    ids: Vec<u32>,
    /// Cell `c`'s points are the sorted positions `starts[c]..starts[c + 1]`.
    starts: Vec<u32>,
    /// Slack taken off every ring's bound: far above the rounding of the cell arithmetic.
    slack: f64,
}

impl Grid<'_> {
    /// The cell of coordinate `x` on axis `a`.
    #[inline]
    fn cell_of(&self, a: usize, x: f64) -> usize {
        let c = ((x - self.origin[a]) / self.width[a]).max(0.0) as usize;
        c.min(self.cells[a] - 1)
    }

    /// The offsets a ring may take on axis `a` from cell `c`: `[-below, above]`, each cell of
    /// the axis once (a wrapping axis: as near the short way round as it can be).
    #[inline]
    fn reach(&self, a: usize, c: usize) -> (usize, usize) {
        let g = self.cells[a];
        if self.tree.wrap[a] {
            let below = (g - 1) / 2;
            (below, g - 1 - below)
        } else {
            (c, g - 1 - c)
        }
    }
}

impl KdTree {
    /// [`all_nearest`](Self::all_nearest) by the grid search (see the module's docs), for at
    /// most [`GRID_DIM`] dimensions.
    pub(super) fn grid_nearest(&self, k: usize, stop: &(dyn Fn() -> bool + Sync)) -> Vec<u32> {
        use rayon::prelude::*;
        let (n, dim) = (self.ids.len(), self.dim);
        let grid = self.grid();
        let mut by_grid = vec![u32::MAX; n * k];
        by_grid
            .par_chunks_mut(TASK_POINTS * k)
            .enumerate()
            .for_each_init(
                || (vec![0.0; dim], Vec::with_capacity(k + 1)),
                |(q, best), (task, rows)| {
                    if stop() {
                        return;
                    }
                    for (row, s) in rows.chunks_exact_mut(k).zip(task * TASK_POINTS..) {
                        for (a, x) in q.iter_mut().enumerate() {
                            *x = grid.columns[a * n + s];
                        }
                        let mut search = Search {
                            q,
                            k,
                            exclude: Some(grid.ids[s]),
                            best: std::mem::take(best),
                            worst: f64::INFINITY,
                            block: Vec::new(),
                        };
                        search.best.clear();
                        grid.search(&mut search);
                        for (slot, &key) in row.iter_mut().zip(&search.best) {
                            *slot = key as u32;
                        }
                        *best = search.best;
                    }
                },
            );
        let mut lists = vec![u32::MAX; n * k];
        for (row, &i) in by_grid.chunks_exact(k).zip(&grid.ids) {
            let i = i as usize;
            lists[i * k..(i + 1) * k].copy_from_slice(row);
        }
        lists
    }

    /// The grid over the tree's points: about [`PER_CELL`] points per cell, cells about as
    /// wide on every axis.
    fn grid(&self) -> Grid<'_> {
        let (n, dim) = (self.ids.len(), self.dim);
        let mut origin = vec![0.0; dim];
        let mut extent = vec![TAU; dim];
        let mut largest: f64 = TAU;
        for a in 0..dim {
            let column = &self.columns[a * n..(a + 1) * n];
            if !self.wrap[a] {
                let lo = column.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = column.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                origin[a] = lo;
                extent[a] = hi - lo;
                largest = largest.max(lo.abs()).max(hi.abs());
            }
        }
        // The side of a cube holding PER_CELL points on average, over the axes that spread.
        let spread: Vec<f64> = extent.iter().copied().filter(|&e| e > 0.0).collect();
        let volume: f64 = spread.iter().product();
        let side = if spread.is_empty() {
            1.0
        } else {
            (volume * PER_CELL / n as f64).powf(1.0 / spread.len() as f64)
        };
        // At most about 4n cells in all, however lopsided the extents.
        let cap = (4.0 * n as f64).powf(1.0 / dim as f64).max(1.0);
        let cells: Vec<usize> = extent
            .iter()
            .map(|&e| {
                if e > 0.0 && side > 0.0 {
                    ((e / side).floor().min(cap) as usize).max(1)
                } else {
                    1
                }
            })
            .collect();
        let width: Vec<f64> = extent
            .iter()
            .zip(&cells)
            .map(|(&e, &g)| if e > 0.0 { e / g as f64 } else { 1.0 })
            .collect();
        let mut grid = Grid {
            tree: self,
            cells,
            origin,
            width,
            columns: Vec::new(),
            ids: Vec::new(),
            starts: Vec::new(),
            slack: 1e-9 * (1.0 + largest),
        };
        // Counting sort by cell, stable in tree order.
        let total: usize = grid.cells.iter().product();
        let cell: Vec<u32> = (0..n)
            .map(|pos| {
                (0..dim).fold(0, |c, a| {
                    c * grid.cells[a] + grid.cell_of(a, self.columns[a * n + pos])
                }) as u32
            })
            .collect();
        let mut starts = vec![0u32; total + 1];
        for &c in &cell {
            starts[c as usize + 1] += 1;
        }
        for c in 0..total {
            starts[c + 1] += starts[c];
        }
        let mut next = starts.clone();
        let mut order = vec![0usize; n];
        for (pos, &c) in cell.iter().enumerate() {
            order[next[c as usize] as usize] = pos;
            next[c as usize] += 1;
        }
        grid.columns = (0..dim)
            .flat_map(|a| order.iter().map(move |&pos| self.columns[a * n + pos]))
            .collect();
        grid.ids = order.iter().map(|&pos| self.ids[pos]).collect();
        grid.starts = starts;
        grid
    }
}

impl Grid<'_> {
    /// Offers the points at sorted positions `[from, to)` to the search.
    #[inline]
    fn scan(&self, from: usize, to: usize, s: &mut Search<'_>) {
        match self.cells.len() {
            1 => self.scan_in::<1>(from, to, s),
            2 => self.scan_in::<2>(from, to, s),
            _ => self.scan_in::<GRID_DIM>(from, to, s),
        }
    }

    /// [`scan`](Self::scan) in `D` dimensions (known at compile time: the axes unrolled).
    #[inline(always)]
    fn scan_in<const D: usize>(&self, from: usize, to: usize, s: &mut Search<'_>) {
        let n = self.ids.len();
        let ids = &self.ids[from..to];
        let q: [f64; D] = std::array::from_fn(|a| s.q[a]);
        let wrap: [bool; D] = std::array::from_fn(|a| self.tree.wrap[a]);
        let columns: [&[f64]; D] =
            std::array::from_fn(|a| &self.columns[a * n + from..a * n + from + ids.len()]);
        for (i, &id) in ids.iter().enumerate() {
            // The operations of KdTree::point_distance2, in its order.
            let mut d2 = 0.0;
            for a in 0..D {
                let d = (columns[a][i] - q[a]).abs();
                let d = if wrap[a] {
                    super::min_finite(d, TAU - d)
                } else {
                    d
                };
                d2 += d * d;
            }
            if d2 <= s.worst && Some(id) != s.exclude {
                s.offer(d2, id);
            }
        }
    }

    /// The search of one query (canonical, `s.q`): its cell, then ring after ring while a
    /// ring may hold a point within the `k`-th distance.
    fn search(&self, s: &mut Search<'_>) {
        let dim = self.cells.len();
        let mut near = Near {
            home: [0; GRID_DIM],
            to_lo: [0.0; GRID_DIM],
            to_hi: [0.0; GRID_DIM],
            below: [0; GRID_DIM],
            above: [0; GRID_DIM],
        };
        for a in 0..dim {
            let c = self.cell_of(a, s.q[a]);
            near.home[a] = c;
            let lo = self.origin[a] + c as f64 * self.width[a];
            near.to_lo[a] = (s.q[a] - lo).max(0.0);
            near.to_hi[a] = (lo + self.width[a] - s.q[a]).max(0.0);
            (near.below[a], near.above[a]) = self.reach(a, near.home[a]);
        }
        let last = (0..dim)
            .map(|a| near.below[a].max(near.above[a]))
            .max()
            .unwrap_or(0);
        for r in 0..=last {
            if r > 0 {
                // A point of ring r lies r cells off on some axis that reaches that far.
                let bound = (0..dim)
                    .filter(|&a| near.below[a].max(near.above[a]) >= r)
                    .map(|a| {
                        let o = r as isize;
                        self.off(&near, a, o).min(self.off(&near, a, -o))
                    })
                    .fold(f64::INFINITY, f64::min);
                if bound * bound > s.worst {
                    return;
                }
            }
            self.ring(r, &near, s);
        }
    }

    /// A lower bound, less the slack, of how far along axis `a` a point of the cell `o`
    /// cells off the query's lies from it.
    #[inline]
    fn off(&self, near: &Near, a: usize, o: isize) -> f64 {
        if o == 0 {
            return 0.0;
        }
        let m = o.unsigned_abs();
        let side = if o > 0 { near.to_hi[a] } else { near.to_lo[a] };
        // Half way round a wrapping axis the other way is as short.
        let side = if self.tree.wrap[a] && 2 * m >= self.cells[a] {
            near.to_lo[a].min(near.to_hi[a])
        } else {
            side
        };
        ((m - 1) as f64 * self.width[a] + side - self.slack).max(0.0)
    }

    /// Scans the cells of ring `r`: offsets within `[-below, above]` on every axis, `r` on at
    /// least one; by rows along the last axis (contiguous in cell order), each skipped when
    /// its cells' lower bound lies above the `k`-th distance.
    fn ring(&self, r: usize, near: &Near, s: &mut Search<'_>) {
        let dim = self.cells.len();
        let l = dim - 1;
        let ri = r as isize;
        let lo: [isize; GRID_DIM] = std::array::from_fn(|a| -(near.below[a].min(r) as isize));
        let hi: [isize; GRID_DIM] = std::array::from_fn(|a| near.above[a].min(r) as isize);
        let mut o = lo;
        loop {
            let mut row = 0;
            let mut lead = 0.0;
            let mut on_ring = false;
            for (a, &oa) in o.iter().enumerate().take(l) {
                let g = self.cells[a] as isize;
                row = row * self.cells[a] + (near.home[a] as isize + oa).rem_euclid(g) as usize;
                let d = self.off(near, a, oa);
                lead += d * d;
                on_ring |= oa.abs() == ri;
            }
            if lead <= s.worst {
                if on_ring {
                    self.segment(row, lo[l], hi[l], near, s);
                } else {
                    // Inside the ring on every other axis: only the last axis's two ends.
                    for end in [-ri, ri] {
                        if end >= lo[l] && end <= hi[l] && (end != 0 || ri == 0) {
                            let d = self.off(near, l, end);
                            if lead + d * d <= s.worst {
                                self.segment(row, end, end, near, s);
                            }
                        }
                        if ri == 0 {
                            break;
                        }
                    }
                }
            }
            // The next offsets of the axes before the last.
            let mut a = l;
            loop {
                if a == 0 {
                    return;
                }
                a -= 1;
                if o[a] < hi[a] {
                    o[a] += 1;
                    break;
                }
                o[a] = lo[a];
            }
        }
    }

    /// Scans the cells of row `row` at offsets `[from, to]` along the last axis: one range of
    /// sorted positions, or two where it wraps round.
    #[inline]
    fn segment(&self, row: usize, from: isize, to: isize, near: &Near, s: &mut Search<'_>) {
        let l = self.cells.len() - 1;
        let g = self.cells[l] as isize;
        let base = row * self.cells[l];
        let (first, last) = (near.home[l] as isize + from, near.home[l] as isize + to);
        let span = |a: isize, b: isize, s: &mut Search<'_>| {
            let (a, b) = (base + a as usize, base + b as usize);
            self.scan(self.starts[a] as usize, self.starts[b + 1] as usize, s);
        };
        if last < 0 {
            span(first + g, last + g, s);
        } else if first >= g {
            span(first - g, last - g, s);
        } else if first < 0 {
            span(first + g, g - 1, s);
            span(0, last, s);
        } else if last >= g {
            span(first, g - 1, s);
            span(0, last - g, s);
        } else {
            span(first, last, s);
        }
    }
}

/// Where a query lies in the grid: its cell, how far from the cell's lower and upper sides on
/// each axis, and how many cells rings may go below and above it on each.
struct Near {
    home: [usize; GRID_DIM],
    to_lo: [f64; GRID_DIM],
    to_hi: [f64; GRID_DIM],
    below: [usize; GRID_DIM],
    above: [usize; GRID_DIM],
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{check_lists, check_on_one_thread_and_three, random};
    use super::*;
    use cspace_arm::{JointKind, JointSpace};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The grid's lists: those of `all_nearest`, of one `nearest` per point and of brute
    /// force.
    fn check(space: &JointSpace, pts: &[Vec<f64>], k: usize) {
        let tree = KdTree::new(space, pts);
        assert!(tree.dim <= GRID_DIM);
        let grid = tree.grid_nearest(k, &|| false);
        assert_eq!(grid, tree.all_nearest(k, &|| false));
        check_lists(space, &tree, pts, k, &grid, 1);
    }

    #[test]
    fn matches_one_search_per_point_on_2_and_3_tori() {
        for (d, n, k, seed) in [
            (1, 500, 6, 11),
            (2, 5000, 10, 1),
            (2, 300, 25, 2),
            (3, 3000, 10, 3),
            (2, 7, 3, 4),
            (3, 12, 20, 5),
        ] {
            let space = JointSpace::torus(d);
            check(&space, &random(&space, n, seed), k);
        }
    }

    #[test]
    fn matches_with_limited_joints() {
        for joints in [
            vec![
                JointKind::Wrapping,
                JointKind::Limited {
                    lo: -300.0,
                    hi: 250.0,
                },
            ],
            vec![
                JointKind::Limited { lo: -1.0, hi: 1.0 },
                JointKind::Limited { lo: 0.0, hi: 0.01 },
            ],
            vec![
                JointKind::Limited { lo: -2.0, hi: 1.5 },
                JointKind::Wrapping,
                JointKind::Limited { lo: 0.0, hi: 3.0 },
            ],
        ] {
            let space = JointSpace::new(joints);
            check(&space, &random(&space, 1500, 6), 9);
        }
    }

    #[test]
    fn ties_seams_clusters_and_degenerate_spreads() {
        let space = JointSpace::torus(2);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        // Many points at one place, points a rounding error apart across the seam, points on
        // cell sides (multiples of 2π/g), a line of points (no spread on one axis).
        let mut pts = vec![vec![1.0, 2.0]; 30];
        for _ in 0..200 {
            let base = [TAU - 1e-12, 1e-12];
            pts.push(
                base.iter()
                    .map(|&x| (x + rng.random_range(-1e-9..1e-9)).rem_euclid(TAU))
                    .collect(),
            );
        }
        for i in 0..50 {
            pts.push(vec![
                TAU * f64::from(i) / 50.0,
                TAU * f64::from(i % 7) / 7.0,
            ]);
        }
        pts.extend(random(&space, 300, 8));
        check(&space, &pts, 12);
        check(&space, &pts[..30], 10);
        check(&space, &pts[..1], 3);
        let line: Vec<Vec<f64>> = (0..400).map(|i| vec![0.5, f64::from(i) * 0.01]).collect();
        check(&space, &line, 8);
        let limited = JointSpace::new(vec![
            JointKind::Limited { lo: 0.0, hi: 1.0 },
            JointKind::Limited { lo: 0.0, hi: 1.0 },
        ]);
        let same = vec![vec![0.25, 0.75]; 40];
        check(&limited, &same, 5);
        // A square lattice: every distance ties many times.
        let lattice: Vec<Vec<f64>> = (0..900)
            .map(|i| vec![f64::from(i % 30) * 0.02, f64::from(i / 30) * 0.02])
            .collect();
        check(&limited, &lattice, 10);
        check(&space, &lattice, 10);
    }

    #[test]
    fn a_large_roadmap_on_the_2_torus_on_one_thread_and_three() {
        let space = JointSpace::torus(2);
        let pts = random(&space, 40_000, 9);
        check_on_one_thread_and_three(&space, &pts, 10, 97, |tree| {
            tree.grid_nearest(10, &|| false)
        });
    }
}
