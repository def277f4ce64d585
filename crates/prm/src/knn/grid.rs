//! `k` nearest neighbours in few dimensions by a uniform grid of cells (a cell list), for all
//! points at once (a roadmap's build) and for single queries (a start or goal): every query
//! scans the block of cells around its own, then the cells its `k`-th distance still reaches.
//! The grid is the whole index of a [`KdTree`](super::KdTree) in one to [`GRID_DIM`]
//! dimensions, built with it; no kd-tree is built there.
//!
//! In two or three dimensions a cell holds a couple of points and a query's `k` nearest lie
//! within a cell or two of its own, so a query measures a few dozen points, where a kd-tree
//! search descends and bounds a dozen nodes and scans whole leaves. A wrapping axis's cells
//! wrap round (offset `o` is `|o|` cells away the short way round); a limited axis's cells
//! span the points' range and stop at its ends (a query beyond them is taken as in the end
//! cell, and how far it lies past it counts in the bounds of the other cells).
//!
//! The points are sorted by cell, the last axis varying fastest, so a row of cells along the
//! last axis is one contiguous range of sorted positions (two where it wraps round): a query
//! measures whole rows at once, with no per-cell step. Its search runs in two phases:
//! 1. the block of cells at most one off on every axis, grown ring by ring while fewer than
//!    `k` points are known, so that a `k`-th distance is known;
//! 2. the rest of the box of cells whose lower bound lies within that distance, row by row
//!    (nearest rows first), each row's cells trimmed at both ends to those its bound, with the
//!    row's lead on the other axes, keeps within the current `k`-th distance.
//!
//! The lists are those of one [`KdTree::nearest`](super::KdTree::nearest) per point, bit for
//! bit: every point is measured with the same operations in the same order as a leaf scan
//! (`|p − x|`, the short way round on a wrapping axis, squared and summed axis by axis from
//! the first), kept as the `k` smallest keys `(distance², index)` (ties by index), and a cell
//! is skipped only when its bound, less a margin far above any rounding of the cell
//! arithmetic, lies above the `k`-th distance so far (which only shrinks): no point the exact
//! search would take is left out, and the `k` best keys of a set do not depend on the order
//! they are offered in.

use super::{Neighbours, min_finite};
use std::f64::consts::TAU;

/// Up to this many dimensions the grid search runs (above, cells multiply and rings thicken).
pub(super) const GRID_DIM: usize = 3;

/// Points per cell wanted, on average.
const PER_CELL: f64 = 2.0;

/// Queries per parallel task (consecutive in cell order: they visit the same cells).
const TASK_POINTS: usize = 128;

/// The grid of a [`KdTree`](super::KdTree) in one to [`GRID_DIM`] dimensions.
#[derive(Clone, Debug)]
pub(super) enum Cells {
    One(Grid<1>),
    Two(Grid<2>),
    Three(Grid<3>),
}

/// `$body` with `$g` the grid of `$cells`, whatever its dimension.
macro_rules! on_grid {
    ($cells:expr, $g:ident => $body:expr) => {
        match $cells {
            Cells::One($g) => $body,
            Cells::Two($g) => $body,
            Cells::Three($g) => $body,
        }
    };
}

impl Cells {
    /// The grid over the points `flat` (canonical, `wrap.len()` numbers each), if they have
    /// `1..=`[`GRID_DIM`] dimensions.
    pub(super) fn new(wrap: &[bool], flat: &[f64]) -> Option<Self> {
        if !(1..=GRID_DIM).contains(&wrap.len()) {
            return None;
        }
        Some(match wrap.len() {
            1 => Self::One(Grid::new(wrap, flat)),
            2 => Self::Two(Grid::new(wrap, flat)),
            _ => Self::Three(Grid::new(wrap, flat)),
        })
    }

    /// Number of points.
    pub(super) fn len(&self) -> usize {
        on_grid!(self, g => g.ids.len())
    }

    /// [`KdTree::all_neighbours`](super::KdTree::all_neighbours) by the grid search (see the
    /// module's docs): the `k` nearest others of every point (`u32::MAX` where fewer than `k`
    /// exist), `k` per point in the caller's order. Runs on the current rayon pool; the
    /// lists do not depend on the thread count. Once `stop` says so the tasks left do
    /// nothing.
    pub(super) fn all_nearest(&self, k: usize, stop: &(dyn Fn() -> bool + Sync)) -> Neighbours {
        on_grid!(self, g => g.all_nearest(k, stop))
    }

    /// [`KdTree::nearest_into`](super::KdTree::nearest_into) by the grid search, into an
    /// empty `out`; `q` has at least the grid's dimensions, in any representative.
    pub(super) fn nearest_into(
        &self,
        q: &[f64],
        k: usize,
        exclude: Option<usize>,
        out: &mut Vec<(f64, u32)>,
    ) {
        on_grid!(self, g => g.nearest_into(q, k, exclude, out));
    }
}

/// The grid in `D` dimensions: the points sorted by cell and each cell's range in that order.
#[derive(Clone, Debug)]
pub(super) struct Grid<const D: usize> {
    wrap: [bool; D],
    /// Per axis what a difference `d` is taken from for the other way round: `2π` on a
    /// wrapping axis, `+∞` on a limited one (where `min(d, ∞ − d)` is `d`), so that every axis
    /// is measured by the same branch-free operations.
    alt: [f64; D],
    /// Cells per axis (the last axis varies fastest in a cell's index).
    cells: [usize; D],
    /// Lower end and width of the cells of each axis.
    origin: [f64; D],
    width: [f64; D],
    /// The points sorted by cell (stably: within a cell in the order given).
    points: Vec<[f64; D]>,
    /// The caller's index of each sorted position.
    ids: Vec<u32>,
    /// The sorted position of each caller's index (the inverse of `ids`).
    slots: Vec<u32>,
    /// Cell `c`'s points are the sorted positions `starts[c]..starts[c + 1]`.
    starts: Vec<u32>,
    /// Slack taken off every cell's bound: far above the rounding of the cell arithmetic
    /// for a query among the points (a query farther out takes a larger one).
    slack: f64,
}

/// The cell of coordinate `x` on an axis of `cells` cells of width `width` from `origin`.
#[inline]
fn cell_index(x: f64, origin: f64, width: f64, cells: usize) -> usize {
    let c = ((x - origin) / width).max(0.0) as usize;
    c.min(cells - 1)
}

/// The `i`-th offset from 0 outward: 0, 1, −1, 2, −2, …
#[inline]
fn zigzag(i: usize) -> isize {
    let m = i.div_ceil(2) as isize;
    if i % 2 == 1 { m } else { -m }
}

/// The cells a box of offsets spans on each axis, `lo[a]..=hi[a]` (`lo ≤ 0 ≤ hi`).
#[derive(Clone, Copy, PartialEq, Eq)]
struct Span<const D: usize> {
    lo: [isize; D],
    hi: [isize; D],
}

impl<const D: usize> Span<D> {
    /// Whether offset `o` lies in the span on axis `a`.
    #[inline]
    fn holds(&self, a: usize, o: isize) -> bool {
        o >= self.lo[a] && o <= self.hi[a]
    }
}

/// Where a query lies in the grid: its cell, how far from the cell's lower and upper sides on
/// each axis, and how many cells offsets may go below and above it on each (every cell of an
/// axis once; on a wrapping axis as near the short way round as it can be).
struct Near<const D: usize> {
    home: [usize; D],
    to_lo: [f64; D],
    to_hi: [f64; D],
    below: [usize; D],
    above: [usize; D],
    /// The slack of the query's bounds (see [`Grid::slack`]).
    slack: f64,
}

/// The `k` best keys `(distance², index)` of one search so far (by distance, ties by index),
/// as two columns: the shifts of an insertion compare one `f64` and move an `f64` and a
/// `u32`, where a packed 128-bit key would compare and move two 64-bit halves.
///
/// The first `k` points offered are only appended, then sorted once (an insertion sort: the
/// shifts of inserting them one by one, without a search's bookkeeping per point); from
/// then on the list is sorted and a point is inserted from the end. [`finish`](Self::finish)
/// sorts a list that never filled.
struct Best {
    /// `d2[..len]` and `ids[..len]` are the best so far; both are `k` (≥ 1) long.
    d2: Vec<f64>,
    ids: Vec<u32>,
    len: usize,
    /// The `k`-th distance² so far (`+∞` while fewer than `k` are known).
    worst: f64,
}

/// Whether key `(a, i)` orders before key `(b, j)`: by distance, ties by index (squared
/// distances are never −0, so `<` on them orders as the bits of `knn::key` do).
#[inline(always)]
fn before(a: f64, i: u32, b: f64, j: u32) -> bool {
    a < b || (a == b && i < j)
}

/// Puts key `(d2, id)` into the sorted keys `ds[..free]`, `is[..free]` (slot `free` taken
/// by no key): the larger keys move up one slot each, from the end.
#[inline(always)]
fn insert(ds: &mut [f64], is: &mut [u32], free: usize, d2: f64, id: u32) {
    // Every slot the loop touches lies at or below `free`: one check for them all.
    let (ds, is) = (&mut ds[..=free], &mut is[..=free]);
    let mut pos = free;
    while pos > 0 {
        let (pd, pi) = (ds[pos - 1], is[pos - 1]);
        if before(pd, pi, d2, id) {
            break;
        }
        ds[pos] = pd;
        is[pos] = pi;
        pos -= 1;
    }
    ds[pos] = d2;
    is[pos] = id;
}

impl Best {
    fn new(k: usize) -> Self {
        Self {
            d2: vec![0.0; k.max(1)],
            ids: vec![0; k.max(1)],
            len: 0,
            worst: f64::INFINITY,
        }
    }

    fn clear(&mut self) {
        self.len = 0;
        self.worst = f64::INFINITY;
    }

    fn full(&self) -> bool {
        self.len == self.d2.len()
    }

    /// Takes the point at squared distance `d2` (a number ≥ 0) with index `id` if its key is
    /// among the `k` best so far: appended while the list fills (sorted once full), then
    /// inserted from the end, where a point measured late (most are) lands, when it is
    /// taken at all.
    #[inline(always)]
    fn offer(&mut self, d2: f64, id: u32) {
        let k = self.d2.len();
        if self.len < k {
            self.d2[self.len] = d2;
            self.ids[self.len] = id;
            self.len += 1;
            if self.len == k {
                self.sort();
                self.worst = self.d2[k - 1];
            }
            return;
        }
        if !before(d2, id, self.d2[k - 1], self.ids[k - 1]) {
            return;
        }
        // The last key leaves; the new one goes in from its slot.
        insert(&mut self.d2, &mut self.ids, k - 1, d2, id);
        self.worst = self.d2[k - 1];
    }

    /// Sorts the list's `len` keys (an insertion sort: a few dozen, mostly short shifts).
    #[inline(always)]
    fn sort(&mut self) {
        for e in 1..self.len {
            let (d2, id) = (self.d2[e], self.ids[e]);
            insert(&mut self.d2, &mut self.ids, e, d2, id);
        }
    }

    /// Sorts a list that never filled (fewer than `k` points to find).
    fn finish(&mut self) {
        if !self.full() {
            self.sort();
        }
    }
}

impl<const D: usize> Grid<D> {
    /// The grid over the points `flat` (`D` numbers each, canonical): about [`PER_CELL`]
    /// points per cell, cells about as wide on every axis.
    fn new(wrap: &[bool], flat: &[f64]) -> Self {
        let points: &[[f64; D]] = flat.as_chunks::<D>().0;
        let n = points.len();
        let wrap: [bool; D] = std::array::from_fn(|a| wrap[a]);
        let mut origin = [0.0; D];
        let mut extent = [TAU; D];
        let mut largest: f64 = TAU;
        for a in 0..D {
            if !wrap[a] {
                let lo = points.iter().map(|p| p[a]).fold(f64::INFINITY, f64::min);
                let hi = points
                    .iter()
                    .map(|p| p[a])
                    .fold(f64::NEG_INFINITY, f64::max);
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
        let cap = (4.0 * n as f64).powf(1.0 / D as f64).max(1.0);
        let cells: [usize; D] = std::array::from_fn(|a| {
            let e = extent[a];
            if e > 0.0 && side > 0.0 {
                ((e / side).floor().min(cap) as usize).max(1)
            } else {
                1
            }
        });
        let width: [f64; D] = std::array::from_fn(|a| {
            if extent[a] > 0.0 {
                extent[a] / cells[a] as f64
            } else {
                1.0
            }
        });
        // Counting sort by cell, stable in the given order.
        let total: usize = cells.iter().product();
        let cell: Vec<u32> = points
            .iter()
            .map(|p| {
                (0..D).fold(0, |c, a| {
                    c * cells[a] + cell_index(p[a], origin[a], width[a], cells[a])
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
        let mut slots = vec![0u32; n];
        for (i, &c) in cell.iter().enumerate() {
            let slot = &mut next[c as usize];
            order[*slot as usize] = i;
            slots[i] = *slot;
            *slot += 1;
        }
        Self {
            wrap,
            alt: wrap.map(|w| if w { TAU } else { f64::INFINITY }),
            cells,
            origin,
            width,
            points: order.iter().map(|&i| points[i]).collect(),
            ids: order.iter().map(|&i| i as u32).collect(),
            slots,
            starts,
            slack: 1e-9 * (1.0 + largest),
        }
    }

    /// Every point's list (see [`KdTree::all_neighbours`](super::KdTree::all_neighbours)), in
    /// parallel tasks of consecutive sorted positions.
    fn all_nearest(&self, k: usize, stop: &(dyn Fn() -> bool + Sync)) -> Neighbours {
        use rayon::prelude::*;
        let n = self.ids.len();
        if k == 0 {
            return Neighbours::unknown(n, k);
        }
        let mut by_grid = Neighbours::unknown(n, k);
        by_grid
            .ids
            .par_chunks_mut(TASK_POINTS * k)
            .zip(by_grid.d2.par_chunks_mut(TASK_POINTS * k))
            .enumerate()
            .for_each_init(
                || Best::new(k),
                |best, (task, (rows, d2_rows))| {
                    if stop() {
                        return;
                    }
                    for ((row, d2_row), s) in rows
                        .chunks_exact_mut(k)
                        .zip(d2_rows.chunks_exact_mut(k))
                        .zip(task * TASK_POINTS..)
                    {
                        best.clear();
                        self.search(&self.points[s], s, self.slack, best);
                        best.finish();
                        row[..best.len].copy_from_slice(&best.ids[..best.len]);
                        d2_row[..best.len].copy_from_slice(&best.d2[..best.len]);
                    }
                },
            );
        by_grid.into_caller_order(&self.ids)
    }

    /// One query's `k` nearest points but the one of index `exclude`, into `out` (empty) as
    /// `(distance², index)`: the search of [`all_nearest`](Self::all_nearest) from any
    /// query (wrapping angles in any representative, limited ones anywhere, inside the
    /// points' range or not).
    fn nearest_into(&self, q: &[f64], k: usize, exclude: Option<usize>, out: &mut Vec<(f64, u32)>) {
        let n = self.ids.len();
        let me = exclude
            .and_then(|e| self.slots.get(e))
            .map_or(usize::MAX, |&s| s as usize);
        // No more than there are to find: the lists are the same, the buffers no larger.
        let k = k.min(n - usize::from(me != usize::MAX));
        if k == 0 {
            return;
        }
        let mut q: [f64; D] = std::array::from_fn(|a| q[a]);
        super::canonicalize(&mut q, &self.wrap);
        // The cell arithmetic of a query far outside the points' range on a limited axis
        // rounds in proportion to its coordinates: so does its slack.
        let far = q.iter().fold(0.0, |m: f64, x| m.max(x.abs()));
        let slack = self.slack.max(1e-9 * (1.0 + far));
        let mut best = Best::new(k);
        self.search(&q, me, slack, &mut best);
        best.finish();
        out.extend(
            best.d2[..best.len]
                .iter()
                .copied()
                .zip(best.ids[..best.len].iter().copied()),
        );
    }

    /// Where `q` (canonical) lies in the grid, its bounds to be taken `slack` less.
    // Several per-axis arrays are read at the same axis: one index says so best.
    #[allow(clippy::needless_range_loop)]
    fn near(&self, q: &[f64; D], slack: f64) -> Near<D> {
        let mut near = Near {
            home: [0; D],
            to_lo: [0.0; D],
            to_hi: [0.0; D],
            below: [0; D],
            above: [0; D],
            slack,
        };
        for a in 0..D {
            let (g, w) = (self.cells[a], self.width[a]);
            let c = cell_index(q[a], self.origin[a], w, g);
            near.home[a] = c;
            let lo = self.origin[a] + c as f64 * w;
            near.to_lo[a] = (q[a] - lo).max(0.0);
            near.to_hi[a] = (lo + w - q[a]).max(0.0);
            (near.below[a], near.above[a]) = if self.wrap[a] {
                let below = (g - 1) / 2;
                (below, g - 1 - below)
            } else {
                (c, g - 1 - c)
            };
        }
        near
    }

    /// The offsets at most `r` off on every axis (within reach).
    #[inline]
    fn block(near: &Near<D>, r: usize) -> Span<D> {
        Span {
            lo: std::array::from_fn(|a| -(near.below[a].min(r) as isize)),
            hi: std::array::from_fn(|a| near.above[a].min(r) as isize),
        }
    }

    /// The search of the query `q` (canonical), leaving out sorted position `me` (none past
    /// the end), its cells' bounds taken `slack` less: the block around its cell, grown
    /// until `k` points are known, then the cells the `k`-th distance reaches beyond it.
    // Inlined into both callers: the all-points search pays no call per point.
    #[inline(always)]
    fn search(&self, q: &[f64; D], me: usize, slack: f64, best: &mut Best) {
        let near = self.near(q, slack);
        let last = (0..D)
            .map(|a| near.below[a].max(near.above[a]))
            .max()
            .unwrap_or(0);
        let mut r = 1;
        let mut inner = Self::block(&near, r);
        self.scan_box(&near, &inner, None, q, me, best);
        while !best.full() {
            if r >= last {
                // Every cell is scanned.
                return;
            }
            r += 1;
            let outer = Self::block(&near, r);
            self.scan_box(&near, &outer, Some(&inner), q, me, best);
            inner = outer;
        }
        // The box of offsets whose bound lies within the k-th distance, on each axis alone.
        let worst = best.worst;
        let mut outer = inner;
        for a in 0..D {
            outer.hi[a] = outer.hi[a].max(self.extent(&near, a, true, worst) as isize);
            outer.lo[a] = outer.lo[a].min(-(self.extent(&near, a, false, worst) as isize));
        }
        if outer != inner {
            self.scan_box(&near, &outer, Some(&inner), q, me, best);
        }
    }

    /// A lower bound, less the slack, of how far along axis `a` a point of the cell `o`
    /// cells off the query's lies from it.
    #[inline(always)]
    fn off(&self, near: &Near<D>, a: usize, o: isize) -> f64 {
        if o == 0 {
            return 0.0;
        }
        let m = o.unsigned_abs();
        let side = if o > 0 { near.to_hi[a] } else { near.to_lo[a] };
        // Half way round a wrapping axis the other way is as short.
        let side = if self.wrap[a] && 2 * m >= self.cells[a] {
            near.to_lo[a].min(near.to_hi[a])
        } else {
            side
        };
        ((m - 1) as f64 * self.width[a] + side - near.slack).max(0.0)
    }

    /// The farthest offset above (`up`) or below the query's cell on axis `a` whose cells'
    /// bound ([`off`](Self::off)) may lie within `sqrt(r2)`, at most the axis's reach: by
    /// formula, with a further slack for its own rounding, so never less than the last offset
    /// whose bound does (and at most one more).
    #[inline(always)]
    fn extent(&self, near: &Near<D>, a: usize, up: bool, r2: f64) -> usize {
        let reach = if up { near.above[a] } else { near.below[a] };
        if r2 == f64::INFINITY {
            return reach;
        }
        let r = r2.sqrt() + 2.0 * near.slack;
        // Offset m ≥ 1 is within r when (m − 1)·width + side ≤ r.
        let fit = |side: f64| {
            if r < side {
                0
            } else {
                ((r - side) / self.width[a]) as usize + 1
            }
        };
        let mut m = fit(if up { near.to_hi[a] } else { near.to_lo[a] });
        if self.wrap[a] {
            // From half way round on, the bound takes the nearer side (see `off`).
            let other = fit(near.to_lo[a].min(near.to_hi[a]));
            if 2 * other >= self.cells[a] {
                m = m.max(other);
            }
        }
        m.min(reach)
    }

    /// Scans the cells at offsets in `outer` and not in `inner`, row by row along the last
    /// axis (the rows nearest first), skipping rows whose bound lies above the `k`-th
    /// distance and trimming each row's ends to the cells within it.
    // Several per-axis arrays are read at the same axis: one index says so best.
    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    fn scan_box(
        &self,
        near: &Near<D>,
        outer: &Span<D>,
        inner: Option<&Span<D>>,
        q: &[f64; D],
        me: usize,
        best: &mut Best,
    ) {
        let l = D - 1;
        // How many zigzag steps (0, 1, −1, 2, …) cover the outer span of each axis but the last.
        let steps: [usize; D] =
            std::array::from_fn(|a| 2 * outer.hi[a].max(-outer.lo[a]) as usize + 1);
        let mut z = [0usize; D];
        loop {
            let o: [isize; D] = std::array::from_fn(|a| zigzag(z[a]));
            if (0..l).all(|a| outer.holds(a, o[a])) {
                let mut row = 0;
                let mut lead = 0.0;
                let mut inside = inner.is_some();
                for a in 0..l {
                    let g = self.cells[a];
                    row = row * g + (near.home[a] as isize + o[a]).rem_euclid(g as isize) as usize;
                    let d = self.off(near, a, o[a]);
                    lead += d * d;
                    inside &= inner.is_some_and(|i| i.holds(a, o[a]));
                }
                if lead <= best.worst {
                    let rest = best.worst - lead;
                    let to = outer.hi[l].min(self.extent(near, l, true, rest) as isize);
                    let from = outer.lo[l].max(-(self.extent(near, l, false, rest) as isize));
                    match inner {
                        Some(i) if inside => {
                            if from < i.lo[l] {
                                self.segment(row, from, i.lo[l] - 1, near, q, me, best);
                            }
                            if to > i.hi[l] {
                                self.segment(row, i.hi[l] + 1, to, near, q, me, best);
                            }
                        }
                        _ => self.segment(row, from, to, near, q, me, best),
                    }
                }
            }
            // The next offsets of the axes before the last (the last of them fastest).
            let mut a = l;
            loop {
                if a == 0 {
                    return;
                }
                a -= 1;
                z[a] += 1;
                if z[a] < steps[a] {
                    break;
                }
                z[a] = 0;
            }
        }
    }

    /// Scans the cells of row `row` at offsets `[from, to]` along the last axis: one range of
    /// sorted positions, or two where it wraps round.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn segment(
        &self,
        row: usize,
        from: isize,
        to: isize,
        near: &Near<D>,
        q: &[f64; D],
        me: usize,
        best: &mut Best,
    ) {
        let l = D - 1;
        let g = self.cells[l] as isize;
        let (first, last) = (near.home[l] as isize + from, near.home[l] as isize + to);
        let (a, b, wrapped) = if last < 0 {
            (first + g, last + g, None)
        } else if first >= g {
            (first - g, last - g, None)
        } else if first < 0 {
            (0, last, Some((first + g, g - 1)))
        } else if last >= g {
            (first, g - 1, Some((0, last - g)))
        } else {
            (first, last, None)
        };
        let base = row * self.cells[l];
        let range = |a: isize, b: isize| {
            (
                self.starts[base + a as usize] as usize,
                self.starts[base + b as usize + 1] as usize,
            )
        };
        let (s, e) = range(a, b);
        self.scan(s, e, q, me, best);
        if let Some((a, b)) = wrapped {
            let (s, e) = range(a, b);
            self.scan(s, e, q, me, best);
        }
    }

    /// Offers the points at sorted positions `[from, to)` but `me` to the search. Each is
    /// measured by the operations of a kd-tree leaf scan, in its order: `|p − x|`, the
    /// shorter of it and `2π` less it on a wrapping axis (`∞` less it on a limited one is
    /// never shorter), squared, and summed from the first axis (`0 + t` is `t`).
    ///
    /// `me` is left out by splitting the range round it (one test a range, not a point).
    #[inline(always)]
    fn scan(&self, from: usize, to: usize, q: &[f64; D], me: usize, best: &mut Best) {
        let runs = if (from..to).contains(&me) {
            [(from, me), (me + 1, to)]
        } else {
            [(from, to), (to, to)]
        };
        for (from, to) in runs {
            let (points, ids) = (&self.points[from..to], &self.ids[from..to]);
            if D == 2 {
                // Both axes of a point in the two lanes of one vector: the same IEEE
                // operations lane by lane (`fast_min` is the plain comparison of
                // `min_finite`; no NaN here).
                use wide::f64x2;
                let (qv, alt) = (
                    f64x2::from([q[0], q[D - 1]]),
                    f64x2::from([self.alt[0], self.alt[D - 1]]),
                );
                for (p, &id) in points.iter().zip(ids) {
                    let d = (f64x2::from([p[0], p[D - 1]]) - qv).abs();
                    let d = (alt - d).fast_min(d);
                    let [t0, t1] = (d * d).to_array();
                    let d2 = t0 + t1;
                    if d2 <= best.worst {
                        best.offer(d2, id);
                    }
                }
                continue;
            }
            for (p, &id) in points.iter().zip(ids) {
                let term = |a: usize| {
                    let d = (p[a] - q[a]).abs();
                    let d = min_finite(d, self.alt[a] - d);
                    d * d
                };
                let mut d2 = term(0);
                for a in 1..D {
                    d2 += term(a);
                }
                if d2 <= best.worst {
                    best.offer(d2, id);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{check_lists, check_on_one_thread_and_three, random};
    use super::super::{Index, Tree};
    use super::*;
    use crate::KdTree;
    use cspace_arm::{JointKind, JointSpace};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The grid's lists: those of `all_nearest`, of one `nearest` per point and of brute
    /// force.
    fn check(space: &JointSpace, pts: &[Vec<f64>], k: usize) {
        let tree = KdTree::new(space, pts);
        let Index::Grid(cells) = &tree.index else {
            panic!("no grid in {} dimensions", space.dim());
        };
        let grid = cells.all_nearest(k, &|| false);
        assert_eq!(grid, tree.all_neighbours(k, &|| false));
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
        // Lists that never fill (k above n − 1), sorted once at the end: all ties, and ties
        // beside points across the seam.
        check(&space, &pts[..6], 10);
        let mixed: Vec<Vec<f64>> = pts[..4].iter().chain(&pts[30..34]).cloned().collect();
        check(&space, &mixed, 12);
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
    fn dense_clusters_in_sparse_space_in_1_2_and_3_dimensions() {
        // A dense cluster makes the cells small, so queries far from it find fewer than k
        // points in their first block and grow it ring by ring; queries at the cluster's
        // edge reach past their block in the second phase. Wrapping and limited axes, the
        // cluster across the seam of the wrapping ones.
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        for joints in [
            vec![JointKind::Wrapping],
            vec![JointKind::Wrapping, JointKind::Wrapping],
            vec![
                JointKind::Limited { lo: -3.0, hi: 3.0 },
                JointKind::Wrapping,
            ],
            vec![
                JointKind::Wrapping,
                JointKind::Limited { lo: 0.0, hi: 2.0 },
                JointKind::Wrapping,
            ],
        ] {
            let space = JointSpace::new(joints.clone());
            let mut pts = random(&space, 60, 14);
            for _ in 0..1500 {
                pts.push(
                    joints
                        .iter()
                        .map(|j| match j {
                            JointKind::Wrapping => {
                                (rng.random_range(-0.05..0.05f64)).rem_euclid(TAU)
                            }
                            JointKind::Limited { lo, .. } => lo + rng.random_range(0.0..0.1),
                        })
                        .collect(),
                );
            }
            check(&space, &pts, 10);
            check(&space, &pts, 1);
        }
    }

    #[test]
    fn a_large_roadmap_on_the_2_torus_on_one_thread_and_three() {
        let space = JointSpace::torus(2);
        let pts = random(&space, 40_000, 9);
        check_on_one_thread_and_three(&space, &pts, 10, 97, |tree| {
            tree.all_neighbours(10, &|| false)
        });
    }

    /// Brute force: the `k` smallest keys `(distance², index)` but `exclude`'s, from the
    /// canonical forms (a point at 2π is one at 0: the same distances, ties by index).
    fn brute(
        space: &JointSpace,
        pts: &[Vec<f64>],
        q: &[f64],
        k: usize,
        exclude: Option<usize>,
    ) -> Vec<(f64, usize)> {
        let canonical = |p: &[f64]| {
            let mut p = p.to_vec();
            space.canonicalize(&mut p);
            p
        };
        let q = canonical(q);
        let mut all: Vec<(f64, usize)> = pts
            .iter()
            .enumerate()
            .filter(|&(i, _)| Some(i) != exclude)
            .map(|(i, p)| (space.distance_squared(&canonical(p), &q), i))
            .collect();
        all.sort_by(|a, b| a.partial_cmp(b).expect("numbers"));
        all.truncate(k);
        all
    }

    /// One query on the grid: the kd-tree's answer bit for bit, and brute force's indices
    /// (distances within rounding).
    fn check_query(
        space: &JointSpace,
        index: &KdTree,
        kd: &Tree,
        pts: &[Vec<f64>],
        q: &[f64],
        k: usize,
        exclude: Option<usize>,
    ) {
        let got = index.nearest(q, k, exclude);
        let want = kd.nearest(q, k, exclude);
        let bits =
            |v: &[(f64, usize)]| v.iter().map(|&(d, i)| (d.to_bits(), i)).collect::<Vec<_>>();
        assert_eq!(bits(&got), bits(&want), "q {q:?} k {k} exclude {exclude:?}");
        let mut into = vec![(1.0, 1)];
        index.nearest_into(q, k, exclude, &mut into);
        assert_eq!(
            into.iter()
                .map(|&(d2, i)| (d2.sqrt().to_bits(), i as usize))
                .collect::<Vec<_>>(),
            bits(&want)
        );
        let brute = brute(space, pts, q, k, exclude);
        assert_eq!(got.len(), brute.len());
        for (g, b) in got.iter().zip(&brute) {
            assert_eq!(g.1, b.1, "q {q:?} k {k}: {got:?} vs {brute:?}");
            assert!((g.0 * g.0 - b.0).abs() <= 1e-12 * (1.0 + b.0));
        }
    }

    #[test]
    fn single_queries_are_the_kd_trees_and_brute_forces() {
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        let limited = |lo, hi| JointKind::Limited { lo, hi };
        for joints in [
            vec![JointKind::Wrapping],
            vec![limited(-1.0, 2.0)],
            vec![JointKind::Wrapping, JointKind::Wrapping],
            vec![limited(-3.0, 3.0), JointKind::Wrapping],
            vec![limited(0.0, 1.0), limited(-50.0, 50.0)],
            vec![JointKind::Wrapping, limited(0.0, 2.0), JointKind::Wrapping],
            vec![JointKind::Wrapping; 3],
            vec![limited(-1.0, 1.0), limited(0.0, 0.5), limited(2.0, 3.0)],
        ] {
            let space = JointSpace::new(joints.clone());
            let d = space.dim();
            // Random points, repeated points (ties), points on the seam of the wrapping axes
            // and a rounding error either side of it.
            let mut pts = random(&space, 700, 22 + d as u64);
            let dup = pts[3].clone();
            pts.extend(std::iter::repeat_n(dup, 12));
            for x in [0.0, 1e-12, TAU - 1e-12, TAU - 4e-16] {
                let mut p = space.sample(&mut rng);
                for (c, j) in p.iter_mut().zip(&joints) {
                    if *j == JointKind::Wrapping {
                        *c = x;
                    }
                }
                pts.push(p);
            }
            let index = KdTree::new(&space, &pts);
            assert!(matches!(index.index, Index::Grid(_)));
            let kd = Tree::over(&space, &pts);
            let n = pts.len();
            let mut queries: Vec<Vec<f64>> = Vec::new();
            for i in 0..40 {
                let mut q = space.sample(&mut rng);
                for (c, j) in q.iter_mut().zip(&joints) {
                    match (j, i % 5) {
                        // Non-canonical angles, and the seam from either side.
                        (JointKind::Wrapping, 1) => *c += 3.0 * TAU,
                        (JointKind::Wrapping, 2) => *c -= 5.0 * TAU,
                        (JointKind::Wrapping, 3) => *c = -1e-13,
                        (JointKind::Wrapping, 4) => *c = TAU,
                        // Outside the points' range, near and far.
                        (JointKind::Limited { lo, .. }, 1) => *c = lo - 0.3,
                        (JointKind::Limited { hi, .. }, 2) => *c = hi + 7.0,
                        (JointKind::Limited { lo, .. }, 3) => *c = lo - 1e6,
                        _ => {}
                    }
                }
                queries.push(q);
            }
            queries.push(pts[3].clone());
            queries.push(pts[n - 1].clone());
            for (qi, q) in queries.iter().enumerate() {
                for k in [1, 4, 10, n - 1, n, n + 5] {
                    for exclude in [None, Some(qi % n), Some(3), Some(n), Some(usize::MAX)] {
                        check_query(&space, &index, &kd, &pts, q, k, exclude);
                    }
                }
            }
            // Every point's own query, itself left out.
            for (i, p) in pts.iter().enumerate().step_by(7) {
                check_query(&space, &index, &kd, &pts, p, 9, Some(i));
            }
            // A query short of the space's dimensions has no answer; k = 0 neither.
            assert!(index.nearest(&vec![0.5; d - 1], 3, None).is_empty());
            assert!(index.nearest(&pts[0], 0, None).is_empty());
            // Few points: one, two alike, and none.
            for m in [1, 2] {
                let few = vec![pts[0].clone(); m];
                let (index, kd) = (KdTree::new(&space, &few), Tree::over(&space, &few));
                for q in queries.iter().take(10) {
                    for exclude in [None, Some(0), Some(1)] {
                        check_query(&space, &index, &kd, &few, q, 3, exclude);
                    }
                }
            }
            let empty = KdTree::new(&space, &[]);
            assert!(empty.is_empty());
            assert!(empty.nearest(&queries[0], 5, None).is_empty());
            let mut out = vec![(0.0, 0)];
            empty.nearest_into(&queries[0], 5, Some(0), &mut out);
            assert!(out.is_empty());
        }
    }
}
