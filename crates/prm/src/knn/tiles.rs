//! The blocked all-nearest search by symmetric tiles: every pair of groups of eight points
//! (consecutive in tree order) is measured once, and serves both ways.
//!
//! The distance is symmetric, and so is the prefilter's single-precision sum (`cos p·(−2 cos x)`
//! is `−2·(cos p·cos x)` exactly, a power of two being exact): the 8 × 8 sums of groups `a` and
//! `b` give `a`'s queries their candidates among `b`'s points and `b`'s queries theirs among
//! `a`'s, each filtered by its own query's threshold. So only the tiles `b ≥ a` are measured,
//! half of the pairs the one-sided scan measures.
//!
//! A group's searches can then be offered points by any task (its own row of tiles, and the
//! rows of the groups before it), so each sits behind a lock, and a task reads the group's
//! largest `k`-th distance for pruning without one. Neither changes the lists: a search keeps
//! the `k` smallest keys `(distance², index)` of the points offered to it, whatever their
//! order, and every point within its final `k`-th distance is offered, since a threshold only
//! shrinks (a stale one is larger, and lets more through). The lists are those of one
//! [`KdTree::nearest`] per point, bit for bit, on any thread count.

use super::all::{GROUP, LANES, prefilter_margin, step};
use super::{KdTree, Search, min_finite};
use std::f64::consts::TAU;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};
use wide::f32x4;

/// Groups on either side of a group in tree order that its first pass measures it against
/// (callgrind, 7-D torus, 5000 points, k 10: 0 → 563 M instructions, 1 → 452 M, 2 → 440 M,
/// 4 → 456 M, 12 → 467 M: too few leave the thresholds loose, too many are measured one way).
const SEED_GROUPS: usize = 2;

/// One group's searches and their prefilter thresholds.
struct Group<'a> {
    searches: Vec<Search<'a>>,
    /// Each query's `k`-th distance² plus the margin, less `2` per wrapping axis, in single
    /// precision rounded up (NaN past the last point).
    thresholds: [f32; GROUP],
}

impl KdTree {
    /// [`all_nearest`](Self::all_nearest) by symmetric tiles (see the module's docs).
    pub(super) fn tile_nearest(&self, k: usize, stop: &(dyn Fn() -> bool + Sync)) -> Vec<u32> {
        use rayon::prelude::*;
        let (n, dim) = (self.ids.len(), self.dim);
        let groups = n.div_ceil(GROUP);
        // The points in single precision by lane groups of four in tree order (two numbers
        // per axis: a wrapping axis's cosine and sine, a limited axis's coordinate and an
        // unused one; NaN past the last point), and each group's queries in every lane
        // (`−2 cos x`, `−2 sin x`; `x` and an unused one).
        let chunks = groups * (GROUP / LANES);
        let mut columns = vec![[f32::NAN; LANES]; 2 * dim * chunks];
        let mut queries = vec![f32x4::splat(f32::NAN); 2 * dim * GROUP * groups];
        let mut m: f64 = TAU;
        let mut boxes = vec![f64::NAN; 2 * dim * groups];
        for pos in 0..n {
            let (c, lane) = (pos / LANES, pos % LANES);
            let (g, i) = (pos / GROUP, pos % GROUP);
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
                let (qf, qs) = if self.wrap[a] {
                    (-2.0 * first, -2.0 * second)
                } else {
                    (first, 0.0)
                };
                let qb = &mut queries[g * 2 * dim * GROUP..(g + 1) * 2 * dim * GROUP];
                qb[(2 * a) * GROUP + i] = f32x4::splat(qf);
                qb[(2 * a + 1) * GROUP + i] = f32x4::splat(qs);
                let b = &mut boxes[g * 2 * dim..(g + 1) * 2 * dim];
                b[a] = if i == 0 { x } else { b[a].min(x) };
                b[dim + a] = if i == 0 { x } else { b[dim + a].max(x) };
            }
        }
        let columns: Vec<f32x4> = columns.into_iter().map(f32x4::from).collect();
        let margin = prefilter_margin(dim, m);
        let offset = 2.0 * self.wrap.iter().filter(|&&w| w).count() as f64;
        // The queries in double precision, canonical, in tree order.
        let q: Vec<f64> = (0..n)
            .flat_map(|pos| (0..dim).map(move |a| self.columns[a * n + pos]))
            .collect();
        let states: Vec<Mutex<Group<'_>>> = (0..groups)
            .map(|g| {
                let searches = (g * GROUP..((g + 1) * GROUP).min(n))
                    .map(|pos| Search {
                        q: &q[pos * dim..(pos + 1) * dim],
                        k,
                        exclude: Some(self.ids[pos]),
                        best: Vec::with_capacity(k + 1),
                        worst: f64::INFINITY,
                        block: Vec::new(),
                    })
                    .collect();
                let mut group = Group {
                    searches,
                    thresholds: [f32::NAN; GROUP],
                };
                refresh(&mut group, margin, offset);
                Mutex::new(group)
            })
            .collect();
        let largest: Vec<AtomicU64> = (0..groups)
            .map(|_| AtomicU64::new(f64::INFINITY.to_bits()))
            .collect();
        let tiles = Tiles {
            tree: self,
            columns: &columns,
            queries: &queries,
            boxes: &boxes,
            states: &states,
            largest: &largest,
            margin,
            offset,
        };
        // First each group against the groups nearest it in tree order (near in space), one
        // way: its thresholds start near their final values. Then every pair farther apart
        // once, both ways. Each (query, point) pair is measured once.
        (0..groups).into_par_iter().for_each(|a| {
            if stop() {
                return;
            }
            for b in a.saturating_sub(SEED_GROUPS)..(a + SEED_GROUPS + 1).min(groups) {
                tiles.tile(a, b, false);
            }
        });
        (0..groups).into_par_iter().for_each(|a| {
            if stop() {
                return;
            }
            for b in a + SEED_GROUPS + 1..groups {
                tiles.tile(a, b, true);
            }
        });
        let mut lists = vec![u32::MAX; n * k];
        for (g, state) in states.into_iter().enumerate() {
            let group = state.into_inner().unwrap_or_else(|e| e.into_inner());
            for (i, s) in group.searches.iter().enumerate() {
                let id = self.ids[g * GROUP + i] as usize;
                for (slot, &key) in lists[id * k..(id + 1) * k].iter_mut().zip(&s.best) {
                    *slot = key as u32;
                }
            }
        }
        lists
    }
}

/// Sets a group's thresholds from its searches; returns its largest `k`-th distance².
fn refresh(group: &mut Group<'_>, margin: f64, offset: f64) -> f64 {
    let mut largest: f64 = 0.0;
    for (t, s) in group.thresholds.iter_mut().zip(&group.searches) {
        largest = largest.max(s.worst);
        let want = s.worst + margin - offset;
        let mut low = want as f32;
        if f64::from(low) < want {
            low = low.next_up();
        }
        *t = low;
    }
    largest
}

/// What every tile shares.
struct Tiles<'a, 'q> {
    tree: &'a KdTree,
    columns: &'a [f32x4],
    queries: &'a [f32x4],
    /// Each group's box: lower corner then upper corner.
    boxes: &'a [f64],
    states: &'a [Mutex<Group<'q>>],
    /// Each group's largest `k`-th distance² (bits of an `f64`), never below the true one.
    largest: &'a [AtomicU64],
    margin: f64,
    offset: f64,
}

impl Tiles<'_, '_> {
    /// Measures groups `a` and `b` against each other and offers `a`'s queries the points of
    /// `b` the prefilter lets through, and (`back`) `b`'s queries those of `a`.
    fn tile(&self, a: usize, b: usize, back: bool) {
        let tree = self.tree;
        let dim = tree.dim;
        let bound = self.box_gap2(a, b);
        let largest = |g: usize| f64::from_bits(self.largest[g].load(Ordering::Relaxed));
        let (need_a, need_b) = (
            bound <= largest(a) + self.margin,
            back && bound <= largest(b) + self.margin,
        );
        if !need_a && !need_b {
            return;
        }
        let qa = &self.queries[a * 2 * dim * GROUP..(a + 1) * 2 * dim * GROUP];
        let per = GROUP / LANES;
        let mut acc = [[f32x4::splat(0.0); GROUP]; GROUP / LANES];
        for (h, acc) in acc.iter_mut().enumerate() {
            let c = b * per + h;
            let points = &self.columns[c * dim * 2..(c + 1) * dim * 2];
            *acc = if tree.torus {
                step::<true>(points, qa, &tree.wrap)
            } else {
                step::<false>(points, qa, &tree.wrap)
            };
        }
        if need_a {
            self.offer_forward(a, b, &acc);
        }
        if need_b {
            self.offer_back(a, b, &acc);
        }
    }

    /// Group `a`'s queries, group `b`'s points.
    fn offer_forward(&self, a: usize, b: usize, acc: &[[f32x4; GROUP]; GROUP / LANES]) {
        let tree = self.tree;
        let n = tree.ids.len();
        let Ok(mut group) = self.states[a].lock() else {
            return;
        };
        let mut offered = false;
        for (h, acc) in acc.iter().enumerate() {
            let group = &mut *group;
            let t: [f32x4; GROUP] = std::array::from_fn(|i| f32x4::splat(group.thresholds[i]));
            // Most chunks let nothing through: one test for all eight queries.
            let any = acc
                .iter()
                .zip(&t)
                .fold(f32x4::splat(0.0).simd_lt(f32x4::splat(0.0)), |m, (a, t)| {
                    m | a.simd_le(*t)
                });
            if any.to_bitmask() == 0 {
                continue;
            }
            for (i, s) in group.searches.iter_mut().enumerate() {
                let mut mask = acc[i].simd_le(t[i]).to_bitmask();
                while mask != 0 {
                    let lane = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    let pos = b * GROUP + h * LANES + lane;
                    if pos >= n {
                        continue;
                    }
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
                let l = refresh(group, self.margin, self.offset);
                self.largest[a].store(l.to_bits(), Ordering::Relaxed);
                offered = false;
            }
        }
    }

    /// Group `b`'s queries, group `a`'s points: the tile's sums read by lane (`b`'s query)
    /// against each of `a`'s points.
    fn offer_back(&self, a: usize, b: usize, acc: &[[f32x4; GROUP]; GROUP / LANES]) {
        let tree = self.tree;
        let n = tree.ids.len();
        let Ok(mut group) = self.states[b].lock() else {
            return;
        };
        let group = &mut *group;
        let mut offered = false;
        for (h, acc) in acc.iter().enumerate() {
            let t = f32x4::from(
                <[f32; LANES]>::try_from(&group.thresholds[h * LANES..(h + 1) * LANES])
                    .unwrap_or([f32::NAN; LANES]),
            );
            let any = acc
                .iter()
                .fold(f32x4::splat(0.0).simd_lt(f32x4::splat(0.0)), |m, a| {
                    m | a.simd_le(t)
                });
            if any.to_bitmask() == 0 {
                continue;
            }
            for (i, acc) in acc.iter().enumerate() {
                let pos = a * GROUP + i;
                if pos >= n {
                    break;
                }
                let mut mask = acc.simd_le(t).to_bitmask();
                while mask != 0 {
                    let lane = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    let s = &mut group.searches[h * LANES + lane];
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
                let l = refresh(group, self.margin, self.offset);
                self.largest[b].store(l.to_bits(), Ordering::Relaxed);
                offered = false;
            }
        }
    }

    /// Squared wrapped lower bound of the distance between a point of group `a`'s box and
    /// one of group `b`'s.
    fn box_gap2(&self, a: usize, b: usize) -> f64 {
        let d = self.tree.dim;
        let (ba, bb) = (
            &self.boxes[a * 2 * d..(a + 1) * 2 * d],
            &self.boxes[b * 2 * d..(b + 1) * 2 * d],
        );
        let mut s = 0.0;
        for axis in 0..d {
            let (la, ha, lb, hb) = (ba[axis], ba[d + axis], bb[axis], bb[d + axis]);
            // Plain comparisons (the boxes hold numbers): the intervals' gap, and on a
            // wrapping axis the other way round, the rest of the circle.
            let gap = max(lb - ha, la - hb);
            if gap <= 0.0 {
                continue;
            }
            let gap = if self.tree.wrap[axis] {
                let round = TAU - (max(ha, hb) - min_finite(la, lb));
                max(min_finite(gap, round), 0.0)
            } else {
                gap
            };
            s += gap * gap;
        }
        s
    }
}

/// The larger of two numbers by a plain comparison (see [`min_finite`]).
#[inline(always)]
fn max(a: f64, b: f64) -> f64 {
    if b > a { b } else { a }
}
