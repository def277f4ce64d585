//! A uniform grid over the obstacles, for the verdict queries of large worlds.
//!
//! Why a grid beside the hierarchy: a link that touches nothing must rule out every obstacle
//! near it. Walking the hierarchy, that costs the boxes of every node along the link's strip
//! and their ancestors, a few hundred box tests at 10 000 tiny discs (`hierarchy.rs`). In the
//! grid, the same strip is a dozen rows of cells per link, each row one contiguous run of
//! obstacles in memory, and no ancestors. Measured with `examples/scale_timing.rs` (the two
//! builds interleaved, 22 Dec), the exact back end's check took 1.68–1.70 µs at 10 000 discs
//! against 2.70–2.85 µs with the hierarchy (1.6×), 5.2–5.8 µs against 12.3–12.6 µs at 100 000
//! (2.2×), 650 ns against 940–980 ns at 1 000. Below [`GRID_MIN`](crate::BroadPhase::GRID_MIN)
//! obstacles the hierarchy is as fast or faster (the tree back end's wider query pays for the
//! grid's larger cells). Distance queries (nearest first) stay with the hierarchy, which prunes
//! by distance.
//!
//! Layout: cells of side `cell` in rows (`y`) of `nx` cells, about [`OBSTACLES_PER_CELL`]
//! obstacles per cell. Each obstacle whose box is at most a cell across (half extents up to
//! `cell`) is stored once, in the cell holding its box's centre; the queries grow by the largest
//! such half extent (`pad`), so a box that reaches into a neighbouring cell is still found.
//! Obstacles larger than that (big polygons, the merged rectangles of an occupancy map) are few
//! and go to a hierarchy of their own. Items are stored row-major with their boxes beside them
//! (compressed rows: `starts[c]..starts[c + 1]` are cell `c`'s), so a row's run of cells is one
//! slice.
//!
//! The cells are kept twice, in rows along `x` and in rows along `y` (the same cells with the
//! axes swapped), and a link walks the layout whose rows it crosses fewest: a link closer to
//! level than to upright crosses `L·|sin φ| / cell` rows along `x`, a steeper one
//! `L·|cos φ| / cell` rows along `y`, so the rows per link fall from `0.64·L / cell` on average
//! over directions to `0.37·L / cell`, each a longer contiguous run. Every row costs its bounds,
//! two dependent loads and a mispredicted loop exit, more than a box test: at 10 000 discs the
//! second layout made the exact back end's check 8–16 % faster (`scale_timing 200 10 10000`,
//! the two builds alternated, 22 Dec). The price is the grid's memory, twice.
//!
//! Query: the segment grown by `reach + pad` (in the L∞ sense: a square of that half side swept
//! along it) covers, in each row of cells, one interval of `x`: the segment's `x` over the part
//! of it whose `y` is within `reach + pad` of the row. Every cell of that interval is visited,
//! so every box within `reach` of the segment is in a visited cell; the rows and columns bound
//! the boxes along `x` and `y` already, so each is then tested along the segment's normal alone
//! (the separating-axis test's third axis) before it reaches the caller. Each obstacle is
//! visited at most once; a few beyond the segment's ends, near its line, are visited too.

use crate::hierarchy::{CBox, Hierarchy, Segment};
use nalgebra::Point2;

/// Obstacles per cell the grid aims at: fewer rows and cells to step through along a link
/// against more (cheap: one projection each) box tests per cell. 1, 2, 4 and 8 were tried on the
/// scale bench's 10 000 discs; 2 and 4 cost the least (instructions and mispredicted branches,
/// counted by `valgrind --tool=callgrind --branch-sim=yes`).
const OBSTACLES_PER_CELL: f64 = 2.0;

/// Most cells per obstacle (the grid's memory, with its cells per axis also bounded).
const CELLS_PER_OBSTACLE: f64 = 2.0;

/// Most cells along either axis.
const MAX_CELLS_PER_AXIS: f64 = 4096.0;

/// Whether a box is stored in the cells of side `cell` (at most a cell across), rather than
/// with the grid's large obstacles.
fn fits_a_cell(b: &CBox, cell: f64) -> bool {
    b.h.x.max(b.h.y) <= cell
}

/// The point with its coordinates swapped: the frame of [`Grid::by_cols`].
fn swap_xy(p: Point2<f64>) -> Point2<f64> {
    Point2::new(p.y, p.x)
}

/// The grid; see the module docs.
#[derive(Clone, Debug)]
pub(crate) struct Grid {
    /// The cells in rows along x, walked by links closer to level than to upright.
    by_rows: Cells,
    /// The same cells with x and y swapped (rows along y), walked by steeper links: either
    /// link then crosses as few rows as it can, each one a contiguous run of its cells.
    by_cols: Cells,
    /// The obstacles too large for a cell, and their hierarchy (over `big` in this order).
    big: Vec<u32>,
    big_tree: Option<Hierarchy>,
}

/// One layout of the grid's cells: rows of `nx` cells along `x`, `ny` rows (for
/// [`Grid::by_cols`], in coordinates with x and y swapped).
#[derive(Clone, Debug)]
struct Cells {
    /// Lower-left corner of cell (0, 0).
    origin: Point2<f64>,
    /// One over the side of a cell.
    inv_cell: f64,
    /// Cells per row and rows.
    nx: usize,
    ny: usize,
    /// Compressed rows: cell `c = j·nx + i` holds `items[starts[c]..starts[c + 1]]`.
    starts: Vec<u32>,
    /// Obstacle indices, cell by cell.
    items: Vec<u32>,
    /// Their boxes, in the same order: centre x, centre y, half extents x and y.
    boxes: Vec<[f64; 4]>,
    /// Largest half extent (either axis) of a gridded box.
    pad: f64,
}

impl Grid {
    /// The grid over the obstacles with these boxes (obstacle `o`'s is `boxes[o]`); `None`
    /// when there are none.
    pub(crate) fn new(boxes: &[CBox]) -> Option<Self> {
        if boxes.is_empty() {
            return None;
        }
        let (mut lo, mut hi) = (
            Point2::new(f64::INFINITY, f64::INFINITY),
            Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for b in boxes {
            lo = lo.inf(&b.c);
            hi = hi.sup(&b.c);
        }
        let n = boxes.len() as f64;
        let (w, h) = (hi.x - lo.x, hi.y - lo.y);
        if !(w.is_finite() && h.is_finite()) {
            // Centres so far apart that their spread overflows: no grid (the broad phase keeps
            // its hierarchy for every query).
            return None;
        }
        // About `OBSTACLES_PER_CELL` obstacles per cell over the centres' bounds; a degenerate
        // (flat) spread gets cells along its long side. Bounded per axis, and the cell count
        // by the obstacles.
        let side = w.max(h);
        let mut cell = if w * h > 0.0 {
            (w * h * OBSTACLES_PER_CELL / n).sqrt()
        } else {
            side * OBSTACLES_PER_CELL / n
        };
        cell = cell.max(side / MAX_CELLS_PER_AXIS);
        if !(cell.is_finite() && cell > 0.0) {
            // Every centre at one point: one cell.
            cell = 1.0;
        }
        while ((w / cell).floor() + 1.0) * ((h / cell).floor() + 1.0) > CELLS_PER_OBSTACLE * n + 1.0
        {
            cell *= 1.25;
        }
        let big: Vec<u32> = (0..boxes.len() as u32)
            .filter(|&o| !fits_a_cell(&boxes[o as usize], cell))
            .collect();
        let flipped: Vec<CBox> = boxes
            .iter()
            .map(|b| CBox {
                c: swap_xy(b.c),
                h: nalgebra::Vector2::new(b.h.y, b.h.x),
            })
            .collect();
        let big_boxes: Vec<CBox> = big.iter().map(|&o| boxes[o as usize]).collect();
        Some(Self {
            by_rows: Cells::new(boxes, lo, (w, h), cell),
            by_cols: Cells::new(&flipped, swap_xy(lo), (h, w), cell),
            big_tree: Hierarchy::new(&big_boxes),
            big,
        })
    }

    /// Calls `visit(o)` for every obstacle whose box is within `reach` of the segment `[a, b]`
    /// (by the separating-axis bound), until it returns `true`; returns whether it did. Each
    /// obstacle is visited at most once; some whose boxes are a little farther (near the
    /// segment's line, but up to a cell beyond its ends) may be visited too.
    #[inline]
    pub(crate) fn near_segment(
        &self,
        a: Point2<f64>,
        b: Point2<f64>,
        reach: f64,
        mut visit: impl FnMut(usize) -> bool,
    ) -> bool {
        if let Some(tree) = &self.big_tree
            && tree.near_segment(&Segment::new(a, b), reach, |k| visit(self.big[k] as usize))
        {
            return true;
        }
        if (b.y - a.y).abs() > (b.x - a.x).abs() {
            self.by_cols
                .near_segment(swap_xy(a), swap_xy(b), reach, visit)
        } else {
            self.by_rows.near_segment(a, b, reach, visit)
        }
    }

    /// Side of a cell.
    #[cfg(test)]
    fn cell(&self) -> f64 {
        1.0 / self.by_rows.inv_cell
    }

    /// Largest half extent of a gridded box.
    #[cfg(test)]
    fn pad(&self) -> f64 {
        self.by_rows.pad
    }
}

impl Cells {
    /// The cells of side `cell` from `origin` over a spread of centres `w × h`, holding every
    /// box at most a cell across (half extents up to `cell`: the others are the grid's `big`).
    fn new(boxes: &[CBox], origin: Point2<f64>, (w, h): (f64, f64), cell: f64) -> Self {
        let nx = (w / cell).floor() as usize + 1;
        let ny = (h / cell).floor() as usize + 1;
        let inv_cell = 1.0 / cell;
        let cell_of = |p: Point2<f64>| {
            let i = (((p.x - origin.x) * inv_cell).floor().max(0.0) as usize).min(nx - 1);
            let j = (((p.y - origin.y) * inv_cell).floor().max(0.0) as usize).min(ny - 1);
            j * nx + i
        };
        let mut counts = vec![0u32; nx * ny + 1];
        let mut pad = 0.0f64;
        let mut home = Vec::with_capacity(boxes.len());
        for b in boxes {
            if !fits_a_cell(b, cell) {
                home.push(usize::MAX);
            } else {
                pad = pad.max(b.h.x).max(b.h.y);
                let c = cell_of(b.c);
                counts[c + 1] += 1;
                home.push(c);
            }
        }
        for c in 1..counts.len() {
            counts[c] += counts[c - 1];
        }
        let starts = counts;
        let gridded = starts[nx * ny] as usize;
        let mut fill: Vec<u32> = starts[..nx * ny].to_vec();
        let mut items = vec![0u32; gridded];
        let mut item_boxes = vec![[0.0; 4]; gridded];
        // In obstacle order within each cell: deterministic.
        for (o, &c) in home.iter().enumerate() {
            if c != usize::MAX {
                let k = fill[c] as usize;
                items[k] = o as u32;
                let b = &boxes[o];
                item_boxes[k] = [b.c.x, b.c.y, b.h.x, b.h.y];
                fill[c] += 1;
            }
        }
        Self {
            origin,
            inv_cell,
            nx,
            ny,
            starts,
            items,
            boxes: item_boxes,
            pad,
        }
    }

    /// [`Grid::near_segment`] over this layout's cells (the grid's large obstacles aside), with
    /// `a` and `b` in its frame.
    #[inline]
    pub(crate) fn near_segment(
        &self,
        a: Point2<f64>,
        b: Point2<f64>,
        reach: f64,
        mut visit: impl FnMut(usize) -> bool,
    ) -> bool {
        let q = Segment::new(a, b);
        // Plain comparisons rather than `f64::min`/`max` (whose NaN rules cost four
        // instructions each, in the hottest loop there is): a NaN here only changes which cells
        // are visited, and every index below is clamped into the grid before it is cast.
        let min = |u: f64, v: f64| if u < v { u } else { v };
        let max = |u: f64, v: f64| if u > v { u } else { v };
        // In cell units from the grid's corner, the end with the smaller `y` first.
        let inv = self.inv_cell;
        // A negative or NaN reach counts as 0 (the row bounds below need `g ≥ 0`).
        let g = (reach.max(0.0) + self.pad) * inv;
        let (mut p, mut r) = (
            ((a.x - self.origin.x) * inv, (a.y - self.origin.y) * inv),
            ((b.x - self.origin.x) * inv, (b.y - self.origin.y) * inv),
        );
        if r.1 < p.1 {
            std::mem::swap(&mut p, &mut r);
        }
        let (last_col, last_row) = ((self.nx - 1) as f64, (self.ny - 1) as f64);
        // A cell index from a coordinate, clamped into `0..=last` (NaN gives 0).
        let cell = |v: f64, last: f64| min(max(v, 0.0), last) as usize;
        let (y_lo, y_hi) = (p.1 - g, r.1 + g);
        if y_hi < 0.0 || y_lo > last_row + 1.0 {
            return false;
        }
        // Row j's band is `[j − g, j + 1 + g]` in y; the segment's part within it spans `x`
        // from `x(max(j − g, p.y))` to `x(min(j + 1 + g, r.y))`, `x` linear in `y`. A level
        // segment, or one whose rise is so small that the slope is not finite (a subnormal
        // rise), gets its whole `x` range in every row it reaches: a superset.
        let slope = (r.0 - p.0) / (r.1 - p.1);
        let level = !slope.is_finite();
        let (x_min, x_max) = (min(p.0, r.0), max(p.0, r.0));
        let cols = last_col + 1.0;
        for j in cell(y_lo, last_row)..=cell(y_hi, last_row) {
            let (lo, hi) = if level {
                (x_min - g, x_max + g)
            } else {
                let jf = j as f64;
                let xa = p.0 + (max(jf - g, p.1) - p.1) * slope;
                let xb = p.0 + (min(jf + 1.0 + g, r.1) - p.1) * slope;
                (min(xa, xb) - g, max(xa, xb) + g)
            };
            if hi < 0.0 || lo >= cols {
                continue;
            }
            let row = j * self.nx;
            let (k0, k1) = (
                self.starts[row + cell(lo, last_col)] as usize,
                self.starts[row + cell(hi, last_col) + 1] as usize,
            );
            // The rows and columns bound a box along x and y already; what is left is the
            // segment's normal (a long thin strip), one closed-form test per box.
            for (bx, &o) in self.boxes[k0..k1].iter().zip(&self.items[k0..k1]) {
                if q.normal_separation(bx[0], bx[1], bx[2], bx[3]) <= reach && visit(o as usize) {
                    return true;
                }
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Every box within `reach` of the segment, by testing them all.
    fn brute(boxes: &[CBox], a: Point2<f64>, b: Point2<f64>, reach: f64) -> Vec<usize> {
        let q = Segment::new(a, b);
        (0..boxes.len())
            .filter(|&o| q.separation(&boxes[o]) <= reach)
            .collect()
    }

    fn random_boxes(rng: &mut ChaCha8Rng, n: usize, big_every: usize) -> Vec<CBox> {
        (0..n)
            .map(|k| {
                let c = Point2::new(rng.random_range(-1.0..1.0), rng.random_range(-0.5..1.5));
                let h = if big_every > 0 && k % big_every == 0 {
                    nalgebra::Vector2::new(rng.random_range(0.0..0.4), rng.random_range(0.0..0.4))
                } else {
                    let s = rng.random_range(0.0..0.01);
                    nalgebra::Vector2::new(s, rng.random_range(0.0..0.01))
                };
                CBox { c, h }
            })
            .collect()
    }

    #[test]
    fn visits_every_box_near_the_segment_once_and_few_others() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let (mut checked, mut extra) = (0, 0);
        for (n, big_every) in [(1, 0), (2, 0), (50, 0), (1000, 0), (1000, 7), (5000, 100)] {
            let boxes = random_boxes(&mut rng, n, big_every);
            let grid = Grid::new(&boxes).expect("boxes");
            for _ in 0..300 {
                let a = Point2::new(rng.random_range(-1.5..1.5), rng.random_range(-1.0..2.0));
                // Horizontal, vertical, point-like and general segments.
                let b = match rng.random_range(0..4) {
                    0 => Point2::new(rng.random_range(-1.5..1.5), a.y),
                    1 => Point2::new(a.x, rng.random_range(-1.0..2.0)),
                    2 => a,
                    _ => Point2::new(rng.random_range(-1.5..1.5), rng.random_range(-1.0..2.0)),
                };
                let reach = rng.random_range(0.0..0.1);
                let mut seen = Vec::new();
                let stopped = grid.near_segment(a, b, reach, |o| {
                    seen.push(o);
                    false
                });
                assert!(!stopped);
                seen.sort_unstable();
                let len = seen.len();
                seen.dedup();
                assert_eq!(len, seen.len(), "an obstacle was visited twice");
                // Every box within reach, and only boxes near: within reach of the segment's
                // line and within reach plus a cell (and the largest gridded box) of it.
                let near = brute(&boxes, a, b, reach);
                assert!(
                    near.iter().all(|o| seen.binary_search(o).is_ok()),
                    "n {n}, {a} → {b}, reach {reach}: missed {:?}",
                    near.iter()
                        .filter(|o| seen.binary_search(o).is_err())
                        .collect::<Vec<_>>()
                );
                let loose = brute(&boxes, a, b, reach + 2.0 * (grid.cell() + grid.pad()));
                assert!(seen.iter().all(|o| loose.binary_search(o).is_ok()));
                let q = Segment::new(a, b);
                for &o in &seen {
                    let bx = &boxes[o];
                    assert!(q.normal_separation(bx.c.x, bx.c.y, bx.h.x, bx.h.y) <= reach);
                }
                checked += near.len();
                extra += seen.len() - near.len();
            }
        }
        // The extras (near the line beyond the segment's ends) are a small share.
        assert!(checked > 10_000, "{checked}");
        assert!(extra * 5 < checked, "{extra} extra against {checked}");
    }

    #[test]
    fn a_subnormal_rise_still_finds_what_the_segment_crosses() {
        // The lowest centre at y = 0, so that a segment along y ≈ 0 has a subnormal rise in
        // cell units and an infinite slope (found in review: every row was skipped).
        let mut boxes = vec![CBox {
            c: Point2::new(1.5, 0.0),
            h: nalgebra::Vector2::new(0.01, 0.01),
        }];
        boxes.extend((0..100).map(|k| CBox {
            c: Point2::new(0.03 * k as f64, 0.5 + 0.01 * k as f64),
            h: nalgebra::Vector2::new(0.001, 0.001),
        }));
        let grid = Grid::new(&boxes).expect("boxes");
        for (a, b) in [
            (Point2::new(1.0, 0.0), Point2::new(2.0, 1e-320)),
            (Point2::new(2.0, 1e-320), Point2::new(1.0, 0.0)),
            (Point2::new(1.0, -1e-310), Point2::new(2.0, 1e-310)),
            (Point2::new(1.0, 0.0), Point2::new(2.0, 0.0)),
        ] {
            let mut seen = Vec::new();
            grid.near_segment(a, b, 0.0, |o| {
                seen.push(o);
                false
            });
            assert_eq!(seen, vec![0], "{a} → {b}");
        }
        // A negative or NaN reach is a reach of 0, not a panic.
        for reach in [-1.0, f64::NAN] {
            grid.near_segment(Point2::new(1.0, 0.0), Point2::new(2.0, 0.3), reach, |_| {
                false
            });
        }
    }

    #[test]
    fn centres_whose_spread_overflows_make_no_grid() {
        let far = |x: f64| CBox {
            c: Point2::new(x, 0.0),
            h: nalgebra::Vector2::new(1.0, 1.0),
        };
        assert!(Grid::new(&[far(-1e308), far(1e308)]).is_none());
        assert!(Grid::new(&[far(-1e300), far(1e300)]).is_some());
    }

    #[test]
    fn stops_at_the_first_obstacle_the_visitor_accepts() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let boxes = random_boxes(&mut rng, 2000, 0);
        let grid = Grid::new(&boxes).expect("boxes");
        let (a, b) = (Point2::new(-1.0, 0.5), Point2::new(1.0, 0.5));
        let mut calls = 0;
        assert!(grid.near_segment(a, b, 0.01, |_| {
            calls += 1;
            true
        }));
        assert_eq!(calls, 1);
    }

    #[test]
    fn segments_outside_the_grid_visit_nothing_and_nan_does_not_panic() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let boxes = random_boxes(&mut rng, 500, 0);
        let grid = Grid::new(&boxes).expect("boxes");
        let far = Point2::new(10.0, 10.0);
        assert!(
            !grid.near_segment(far, far + nalgebra::Vector2::new(1.0, 0.0), 0.01, |_| {
                panic!("visited")
            })
        );
        for a in [Point2::new(f64::NAN, 0.0), Point2::new(f64::NAN, f64::NAN)] {
            for b in [a, Point2::new(0.2, f64::INFINITY), Point2::new(0.0, 0.0)] {
                grid.near_segment(a, b, 0.01, |_| false);
            }
        }
        // Coincident centres (a flat spread) still make a working grid.
        let same: Vec<CBox> = (0..100)
            .map(|_| CBox {
                c: Point2::new(0.3, 0.3),
                h: nalgebra::Vector2::new(0.001, 0.001),
            })
            .collect();
        let grid = Grid::new(&same).expect("boxes");
        let mut seen = 0;
        grid.near_segment(Point2::new(0.0, 0.3), Point2::new(1.0, 0.3), 0.0, |_| {
            seen += 1;
            false
        });
        assert_eq!(seen, 100);
    }
}
