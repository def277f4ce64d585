//! The blocked all-nearest search by symmetric tiles: every pair of groups of eight points
//! (consecutive in tree order) is measured once, and serves both ways.
//!
//! The distance is symmetric, and so is the prefilter's single-precision sum (`|p − x|` is
//! `|x − p|` exactly, and the rest is computed from it): the 8 × 8 sums of groups `a` and `b`
//! give `a`'s queries their candidates among `b`'s points and `b`'s queries theirs among
//! `a`'s, each filtered by its own query's threshold. So only the tiles `b ≥ a` are measured,
//! half of the pairs the one-sided scan measures.
//!
//! A group's searches can then be offered points by any task (its own row of tiles, and the
//! rows of the groups before it), so each sits behind a lock, and a task reads the group's
//! thresholds and largest `k`-th distance for pruning without one (they are written under the
//! lock). Neither changes the lists: a search keeps the `k` smallest keys `(distance², index)`
//! of the points offered to it, whatever their order, and every point within its final `k`-th
//! distance is offered, since a threshold only shrinks (a stale one is larger, and lets more
//! through). The lists are those of one [`KdTree::nearest`](super::KdTree::nearest) per point, bit for bit, on any
//! thread count.
//!
//! # Two compiled copies
//! A tile's 64 sums are plain arrays of `f32` ([`Lanes`]) that the compiler vectorizes for
//! whatever the enclosing function is compiled for: SSE2 in the portable copy (each eight-lane
//! step two 128-bit instructions, the tile measured four points at a time so that its eight
//! accumulators stay in registers), and AVX2 in the copy run through `pulp`'s x86-64-v3 token
//! where the processor has it (detected once per search; each step one 256-bit instruction,
//! the eight points at once), as the collision crate's batch kernels are dispatched
//! (`cspace_collision`'s `dispatch` module). Both run the same IEEE operations per lane in
//! the same order (Rust contracts no `a * b + c` into a fused multiply-add), so their sums,
//! and so the points they let through, are the same bit for bit; and either way only the
//! candidates' exact double-precision distances decide the lists.

use super::{Neighbours, Search, Tree, min_finite};
use std::f64::consts::TAU;
use std::ops::Range;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};

/// Queries measured together, and points per group (a tile's 8 × 8 sums stay in registers).
pub(super) const GROUP: usize = 8;

/// A bound, above the largest possible error, of the single-precision prefilter's sum against
/// the double-precision distance² it stands for, over `dim` axes whose coordinates lie within
/// `[−m, m]` (`m ≥ 2π`). With `u = 2⁻²⁴`: each coordinate is off by `m·u` once rounded, their
/// difference `|p − x|` (at most `2m`) by `4m·u`; on a wrapping axis `2π − |p − x|` by
/// `6m·u` more or less (2π rounded, and the subtraction), and so the shorter of the two, at
/// most `2π ≤ m`; the square of a value within `2m` that is off by `4m·u` is off by
/// `2·2m·4m·u + 4m²·u = 20m²·u` (on a wrapping axis `2·m·6m·u + m²·u = 13m²·u`). The sum of
/// `dim` terms, each at most `4m²` in size, adds at most `dim·4m²·u` per addition:
/// `dim·m²·u·(20 + 4·dim)` in all. Doubled for safety (and for the double-precision
/// distance's own rounding, some 10⁻⁹ of this).
pub(super) fn prefilter_margin(dim: usize, m: f64) -> f64 {
    let u = f64::from(f32::EPSILON) / 2.0;
    let dim = dim as f64;
    2.0 * dim * m * m * u * (20.0 + 4.0 * dim)
}

/// Groups on either side of a group in tree order that its first pass measures it against
/// (callgrind, 7-D torus, 5000 points, k 10, with the chord prefilter: 0 → 563 M
/// instructions, 1 → 452 M, 2 → 440 M, 4 → 456 M, 12 → 467 M: too few leave the thresholds
/// loose, too many are measured one way).
const SEED_GROUPS: usize = 2;

/// 2π in single precision (rounded to nearest: within `2π·2⁻²⁴` of 2π).
const TAU32: f32 = TAU as f32;

/// A group's eight lanes of `f32` as plain numbers, aligned for one 256-bit load.
#[derive(Clone, Copy, Debug)]
#[repr(align(32))]
pub(super) struct Lanes(pub(super) [f32; GROUP]);

/// Which compiled copy of the tiles runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum TileKernel {
    /// Compiled for the build's target (SSE2 on baseline x86-64): for the tests, and for
    /// measuring against the AVX2 copy (`time_all_nearest`).
    #[cfg_attr(not(test), allow(dead_code))]
    Portable,
    /// Compiled for x86-64-v3 (AVX2) where the processor has it, else the portable copy.
    Best,
}

/// One group's searches.
struct Group<'a> {
    searches: Vec<Search<'a>>,
}

impl Tree {
    /// [`KdTree::all_neighbours`](super::KdTree::all_neighbours) by symmetric tiles (see the
    /// module's docs), by the
    /// compiled copy `kernel`.
    pub(super) fn tile_nearest(
        &self,
        k: usize,
        stop: &(dyn Fn() -> bool + Sync),
        kernel: TileKernel,
    ) -> Neighbours {
        use rayon::prelude::*;
        let (n, dim) = (self.ids.len(), self.dim);
        let groups = n.div_ceil(GROUP);
        // The points in single precision, a group's eight per axis (NaN past the last point),
        // and each group's queries, every query's coordinate in all eight lanes.
        let mut points = vec![Lanes([f32::NAN; GROUP]); dim * groups];
        let mut queries = vec![Lanes([f32::NAN; GROUP]); dim * GROUP * groups];
        let mut m: f64 = TAU;
        // Each group's box, lower corner then upper corner, each padded to BOX_LANES axes
        // (with 0: no gap).
        let padded = dim.next_multiple_of(BOX_LANES);
        let mut boxes = vec![0.0; 2 * padded * groups];
        for pos in 0..n {
            let (g, i) = (pos / GROUP, pos % GROUP);
            for a in 0..dim {
                let x = self.columns[a * n + pos];
                m = m.max(x.abs());
                let x32 = x as f32;
                points[g * dim + a].0[i] = x32;
                queries[(g * dim + a) * GROUP + i] = Lanes([x32; GROUP]);
                let b = &mut boxes[g * 2 * padded..(g + 1) * 2 * padded];
                b[a] = if i == 0 { x } else { b[a].min(x) };
                b[padded + a] = if i == 0 { x } else { b[padded + a].max(x) };
            }
        }
        let margin = prefilter_margin(dim, m);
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
                Mutex::new(Group { searches })
            })
            .collect();
        // +∞ for every query (`k`-th distance unknown), NaN past the last point.
        let thresholds: Vec<[AtomicU32; GROUP]> = (0..groups)
            .map(|g| {
                std::array::from_fn(|i| {
                    let t = if g * GROUP + i < n {
                        f32::INFINITY
                    } else {
                        f32::NAN
                    };
                    AtomicU32::new(t.to_bits())
                })
            })
            .collect();
        let largest: Vec<AtomicU64> = (0..groups)
            .map(|_| AtomicU64::new(f64::INFINITY.to_bits()))
            .collect();
        let tiles = Tiles {
            tree: self,
            points: &points,
            queries: &queries,
            boxes: &boxes,
            padded,
            // The rest of the circle is 2π less the span on a wrapping axis, unbounded on a
            // limited one (+∞ less a number).
            circle: &(0..padded)
                .map(|a| {
                    if self.wrap.get(a).is_none_or(|&w| w) {
                        TAU
                    } else {
                        f64::INFINITY
                    }
                })
                .collect::<Vec<f64>>(),
            states: &states,
            thresholds: &thresholds,
            largest: &largest,
            margin,
            #[cfg(target_arch = "x86_64")]
            v3: match kernel {
                TileKernel::Best => pulp::x86::V3::try_new(),
                TileKernel::Portable => None,
            },
        };
        #[cfg(not(target_arch = "x86_64"))]
        let _ = kernel;
        // First each group against the groups nearest it in tree order (near in space), one
        // way: its thresholds start near their final values. Then every pair farther apart
        // once, both ways. Each (query, point) pair is measured once.
        (0..groups).into_par_iter().for_each(|a| {
            if stop() {
                return;
            }
            let near = a.saturating_sub(SEED_GROUPS)..(a + SEED_GROUPS + 1).min(groups);
            tiles.row(a, near, false);
        });
        (0..groups).into_par_iter().for_each(|a| {
            if stop() {
                return;
            }
            tiles.row(a, a + SEED_GROUPS + 1..groups, true);
        });
        let mut lists = Neighbours::unknown(n, k);
        for (g, state) in states.into_iter().enumerate() {
            let group = state.into_inner().unwrap_or_else(|e| e.into_inner());
            for (i, s) in group.searches.iter().enumerate() {
                let id = self.ids[g * GROUP + i] as usize;
                let (ids, d2) = (
                    &mut lists.ids[id * k..(id + 1) * k],
                    &mut lists.d2[id * k..(id + 1) * k],
                );
                for ((slot, d2), &key) in ids.iter_mut().zip(d2.iter_mut()).zip(&s.best) {
                    (*slot, *d2) = (key as u32, f64::from_bits((key >> 32) as u64));
                }
            }
        }
        lists
    }
}

/// What every tile shares.
struct Tiles<'a, 'q> {
    tree: &'a Tree,
    /// Group `g`'s points on axis `a`: `points[g * dim + a]`.
    points: &'a [Lanes],
    /// Query `i` of group `g` on axis `a`, in every lane: `queries[(g * dim + a) * 8 + i]`.
    queries: &'a [Lanes],
    /// Each group's box: lower corner then upper corner.
    boxes: &'a [f64],
    /// Axes per corner in `boxes`: the dimension rounded up to [`BOX_LANES`].
    padded: usize,
    /// Per axis of `boxes`: 2π on a wrapping one, `+∞` on a limited one.
    circle: &'a [f64],
    states: &'a [Mutex<Group<'q>>],
    /// Each query's `k`-th distance² plus the margin in single precision rounded up (bits of
    /// an `f32`; NaN past the last point), never below the true one; written under its
    /// group's lock.
    thresholds: &'a [[AtomicU32; GROUP]],
    /// Each group's largest `k`-th distance² (bits of an `f64`), never below the true one.
    largest: &'a [AtomicU64],
    margin: f64,
    /// The x86-64-v3 token where this processor has AVX2 and the AVX2 copy was asked for.
    #[cfg(target_arch = "x86_64")]
    v3: Option<pulp::x86::V3>,
}

/// One row of tiles run inside a function compiled for x86-64-v3 (`call` and the whole
/// `#[inline(always)]` tile are inlined into it).
#[cfg(target_arch = "x86_64")]
struct RowOnV3<'t, 'a, 'q> {
    tiles: &'t Tiles<'a, 'q>,
    a: usize,
    bs: Range<usize>,
    back: bool,
}

#[cfg(target_arch = "x86_64")]
impl pulp::NullaryFnOnce for RowOnV3<'_, '_, '_> {
    type Output = ();
    #[inline(always)]
    fn call(self) {
        self.tiles.row_in::<true>(self.a, self.bs, self.back);
    }
}

impl Tiles<'_, '_> {
    /// Tiles `(a, b)` for every `b` of `bs` (see [`row_in`](Self::row_in)), by the chosen copy.
    fn row(&self, a: usize, bs: Range<usize>, back: bool) {
        #[cfg(target_arch = "x86_64")]
        if let Some(v3) = self.v3 {
            v3.vectorize(RowOnV3 {
                tiles: self,
                a,
                bs,
                back,
            });
            return;
        }
        self.row_in::<false>(a, bs, back);
    }

    /// [`row`](Self::row) in the copy `AVX2` (its tiles inlined into it): measures groups
    /// `a` and `b` against each other for every `b` of `bs`, and offers `a`'s queries the
    /// points of `b` the prefilter lets through, and (`back`) `b`'s queries those of `a`.
    /// Group `a`'s thresholds and largest `k`-th distance are read once, and taken anew from
    /// each offer this row makes to it: offers from other tasks meanwhile only shrink them,
    /// so the row's copy is never below the true ones.
    #[inline(always)]
    fn row_in<const AVX2: bool>(&self, a: usize, bs: Range<usize>, back: bool) {
        let dim = self.tree.dim;
        let qa = &self.queries[a * dim * GROUP..(a + 1) * dim * GROUP];
        let mut ta = self.thresholds_of(a);
        let mut largest_a = self.largest_of(a);
        for b in bs {
            let bound = self.box_gap2(a, b);
            let need_a = bound <= largest_a + self.margin;
            let need_b = back && bound <= self.largest_of(b) + self.margin;
            if !need_a && !need_b {
                continue;
            }
            let pb = &self.points[b * dim..(b + 1) * dim];
            let tb = if need_b {
                self.thresholds_of(b)
            } else {
                Lanes([f32::NAN; GROUP])
            };
            // Bit j of forward[i]: query i of a against point j of b, by query i's
            // threshold; bit j of back[i]: query j of b against point i of a, by query j's.
            let (forward, back_masks) = self.masks::<AVX2>(pb, qa, &ta, &tb);
            if need_a
                && forward.iter().any(|&m| m != 0)
                && let Some((t, l)) = self.offer(a, b, &forward, false)
            {
                (ta, largest_a) = (t, l);
            }
            if need_b && back_masks.iter().any(|&m| m != 0) {
                self.offer(b, a, &back_masks, true);
            }
        }
    }

    /// Group `g`'s largest `k`-th distance².
    #[inline(always)]
    fn largest_of(&self, g: usize) -> f64 {
        f64::from_bits(self.largest[g].load(Ordering::Relaxed))
    }

    /// A tile's prefilter masks (see [`masks_portable`] and [`masks_avx2`]) by the copy
    /// `AVX2`.
    #[inline(always)]
    fn masks<const AVX2: bool>(
        &self,
        pb: &[Lanes],
        qa: &[Lanes],
        ta: &Lanes,
        tb: &Lanes,
    ) -> ([u32; GROUP], [u32; GROUP]) {
        let wrap = &self.tree.wrap;
        #[cfg(target_arch = "x86_64")]
        if AVX2 && let Some(v3) = self.v3 {
            return if self.tree.torus {
                masks_avx2::<true>(v3, pb, qa, wrap, ta, tb)
            } else {
                masks_avx2::<false>(v3, pb, qa, wrap, ta, tb)
            };
        }
        if self.tree.torus {
            masks_portable::<true>(pb, qa, wrap, ta, tb)
        } else {
            masks_portable::<false>(pb, qa, wrap, ta, tb)
        }
    }

    /// Group `g`'s thresholds.
    #[inline(always)]
    fn thresholds_of(&self, g: usize) -> Lanes {
        Lanes(std::array::from_fn(|i| {
            f32::from_bits(self.thresholds[g][i].load(Ordering::Relaxed))
        }))
    }

    /// Offers group `g`'s queries the points of group `o` the prefilter let through:
    /// `masks[i]` has bit `j` set for the pair (point `i`, query `j`) when `by_lane`, for
    /// (query `i`, point `j`) otherwise. Then refreshes `g`'s thresholds and largest `k`-th
    /// distance², and returns them, if any point was taken.
    #[inline(always)]
    fn offer(
        &self,
        g: usize,
        o: usize,
        masks: &[u32; GROUP],
        by_lane: bool,
    ) -> Option<(Lanes, f64)> {
        let tree = self.tree;
        let n = tree.ids.len();
        let Ok(mut group) = self.states[g].lock() else {
            return None;
        };
        let group = &mut *group;
        let mut offered = false;
        for (i, &mask) in masks.iter().enumerate() {
            let mut mask = mask;
            while mask != 0 {
                let j = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let (query, point) = if by_lane { (j, i) } else { (i, j) };
                let pos = o * GROUP + point;
                let Some(s) = group.searches.get_mut(query) else {
                    continue;
                };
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
        if !offered {
            return None;
        }
        let mut largest: f64 = 0.0;
        let mut lanes = Lanes([f32::NAN; GROUP]);
        for ((t, s), lane) in self.thresholds[g]
            .iter()
            .zip(&group.searches)
            .zip(&mut lanes.0)
        {
            largest = largest.max(s.worst);
            *lane = threshold(s.worst, self.margin);
            t.store(lane.to_bits(), Ordering::Relaxed);
        }
        self.largest[g].store(largest.to_bits(), Ordering::Relaxed);
        Some((lanes, largest))
    }

    /// Squared wrapped lower bound of the distance between a point of group `a`'s box and
    /// one of group `b`'s, [`BOX_LANES`] axes at a time (plain lanes the compiler
    /// vectorizes; no branch).
    #[inline(always)]
    fn box_gap2(&self, a: usize, b: usize) -> f64 {
        let p = self.padded;
        let (lo_a, hi_a) = self.boxes[a * 2 * p..(a + 1) * 2 * p].split_at(p);
        let (lo_b, hi_b) = self.boxes[b * 2 * p..(b + 1) * 2 * p].split_at(p);
        let mut acc = [0.0; BOX_LANES];
        for ((((la, ha), lb), hb), circle) in lo_a
            .chunks_exact(BOX_LANES)
            .zip(hi_a.chunks_exact(BOX_LANES))
            .zip(lo_b.chunks_exact(BOX_LANES))
            .zip(hi_b.chunks_exact(BOX_LANES))
            .zip(self.circle.chunks_exact(BOX_LANES))
        {
            for l in 0..BOX_LANES {
                // Plain comparisons (the boxes hold numbers): the intervals' gap, at most
                // the other way round (the rest of the circle, +∞ on a limited axis), and 0
                // where they overlap.
                let gap = max(lb[l] - ha[l], la[l] - hb[l]);
                let round = circle[l] - (max(ha[l], hb[l]) - min_finite(la[l], lb[l]));
                let gap = max(min_finite(gap, round), 0.0);
                acc[l] += gap * gap;
            }
        }
        (acc[0] + acc[1]) + (acc[2] + acc[3])
    }
}

/// Axes of the group boxes' bound measured together.
const BOX_LANES: usize = 4;

/// A query's prefilter threshold: its `k`-th distance² `worst` plus the margin, in single
/// precision rounded up (`+∞` while `worst` is).
pub(super) fn threshold(worst: f64, margin: f64) -> f32 {
    let want = worst + margin;
    let mut low = want as f32;
    if f64::from(low) < want {
        low = low.next_up();
    }
    low
}

/// The prefilter's squared distance from query `i` of a group (`queries`, see
/// [`Tiles::queries`]) to point `j` of a group (`points`, one [`Lanes`] per axis), one lane
/// at a time: the reference of [`masks_portable`] and [`masks_avx2`], which compute it lane
/// by lane with the same operations in the same order. Per axis, in single precision, those
/// of [`Tree::point_distance2`]: `|p − x|`, on a wrapping axis the shorter of it and `2π`
/// less it, squared and added.
#[cfg(test)]
pub(super) fn sum_one(
    points: &[Lanes],
    queries: &[Lanes],
    wrap: &[bool],
    i: usize,
    j: usize,
) -> f32 {
    let mut acc = 0.0f32;
    for ((p, q), &w) in points.iter().zip(queries.chunks_exact(GROUP)).zip(wrap) {
        let d = (p.0[j] - q[i].0[j]).abs();
        let d = if w { min_f32(TAU32 - d, d) } else { d };
        acc += d * d;
    }
    acc
}

/// A tile's prefilter masks from its sums (see `sum_one`, the tests' reference): bit `j` of `forward[i]` is set
/// where query `i`'s sum to point `j` is at most `ta`'s lane `i`, bit `j` of `back[i]` where
/// point `i`'s sum to query `j` is at most `tb`'s lane `j` (the sums are symmetric: query `i`
/// and point `i` are one point of the other group). Portable: `wide`'s `f32x4`, four points
/// at a time (eight accumulators in 128-bit registers). `TORUS`: every axis wraps.
#[inline(always)]
pub(super) fn masks_portable<const TORUS: bool>(
    points: &[Lanes],
    queries: &[Lanes],
    wrap: &[bool],
    ta: &Lanes,
    tb: &Lanes,
) -> ([u32; GROUP], [u32; GROUP]) {
    use wide::f32x4;
    let half = |l: &Lanes, h: usize| {
        f32x4::from([l.0[4 * h], l.0[4 * h + 1], l.0[4 * h + 2], l.0[4 * h + 3]])
    };
    let tau = f32x4::splat(TAU32);
    let (mut forward, mut back) = ([0; GROUP], [0; GROUP]);
    for h in 0..2 {
        let mut acc = [f32x4::splat(0.0); GROUP];
        for ((p, q), &w) in points.iter().zip(queries.chunks_exact(GROUP)).zip(wrap) {
            let p = half(p, h);
            for (acc, q) in acc.iter_mut().zip(q) {
                let d = (p - half(q, h)).abs();
                let d = if TORUS || w { (tau - d).fast_min(d) } else { d };
                *acc += d * d;
            }
        }
        let tbh = half(tb, h);
        for (i, acc) in acc.iter().enumerate() {
            forward[i] |= acc.simd_le(f32x4::splat(ta.0[i])).to_bitmask() << (4 * h);
            back[i] |= acc.simd_le(tbh).to_bitmask() << (4 * h);
        }
    }
    (forward, back)
}

/// [`masks_portable`] in 256-bit AVX registers, all eight points at once (`pulp`'s safe
/// intrinsics behind the x86-64-v3 token, inlined into the function `V3::vectorize` compiles
/// for AVX2).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) fn masks_avx2<const TORUS: bool>(
    v3: pulp::x86::V3,
    points: &[Lanes],
    queries: &[Lanes],
    wrap: &[bool],
    ta: &Lanes,
    tb: &Lanes,
) -> ([u32; GROUP], [u32; GROUP]) {
    use std::arch::x86_64::{__m256, _CMP_LE_OQ};
    let avx = v3.avx;
    let load = |l: &Lanes| -> __m256 { pulp::bytemuck::cast(l.0) };
    let (sign, tau) = (avx._mm256_set1_ps(-0.0), avx._mm256_set1_ps(TAU32));
    let mut acc = [avx._mm256_setzero_ps(); GROUP];
    for ((p, q), &w) in points.iter().zip(queries.chunks_exact(GROUP)).zip(wrap) {
        let p = load(p);
        for (acc, q) in acc.iter_mut().zip(q) {
            let d = avx._mm256_andnot_ps(sign, avx._mm256_sub_ps(p, load(q)));
            let d = if TORUS || w {
                avx._mm256_min_ps(avx._mm256_sub_ps(tau, d), d)
            } else {
                d
            };
            *acc = avx._mm256_add_ps(*acc, avx._mm256_mul_ps(d, d));
        }
    }
    let tb = load(tb);
    let forward: [__m256; GROUP] = std::array::from_fn(|i| {
        avx._mm256_cmp_ps::<_CMP_LE_OQ>(acc[i], avx._mm256_set1_ps(ta.0[i]))
    });
    let back: [__m256; GROUP] =
        std::array::from_fn(|i| avx._mm256_cmp_ps::<_CMP_LE_OQ>(acc[i], tb));
    // Most tiles let nothing through: one test for all sixteen masks first.
    let any = forward
        .iter()
        .chain(&back)
        .fold(avx._mm256_setzero_ps(), |m, &x| avx._mm256_or_ps(m, x));
    if avx._mm256_movemask_ps(any) == 0 {
        return ([0; GROUP], [0; GROUP]);
    }
    let mask = |x: &__m256| avx._mm256_movemask_ps(*x) as u32;
    (forward.each_ref().map(mask), back.each_ref().map(mask))
}

/// The smaller of two `f32`s by a plain comparison (see [`min_finite`]): `minps`, NaN in `a`
/// kept.
#[cfg(test)]
#[inline(always)]
fn min_f32(a: f32, b: f32) -> f32 {
    if b < a { b } else { a }
}

/// The larger of two numbers by a plain comparison (see [`min_finite`]).
#[inline(always)]
fn max(a: f64, b: f64) -> f64 {
    if b > a { b } else { a }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cspace_arm::{JointKind, JointSpace};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Two groups of eight points of `space` in the tiles' layout: `a`'s as queries, `b`'s
    /// as points; and the points themselves, canonical.
    #[allow(clippy::type_complexity)]
    fn tile_of(
        space: &JointSpace,
        a: &[Vec<f64>],
        b: &[Vec<f64>],
    ) -> (Vec<Lanes>, Vec<Lanes>, Vec<Vec<f64>>, Vec<Vec<f64>>) {
        let dim = space.dim();
        let canon = |p: &Vec<f64>| {
            let mut p = p.clone();
            space.canonicalize(&mut p);
            p
        };
        let (a, b): (Vec<_>, Vec<_>) =
            (a.iter().map(canon).collect(), b.iter().map(canon).collect());
        let mut points = vec![Lanes([0.0; GROUP]); dim];
        let mut queries = vec![Lanes([0.0; GROUP]); dim * GROUP];
        for i in 0..GROUP {
            for axis in 0..dim {
                points[axis].0[i] = b[i][axis] as f32;
                queries[axis * GROUP + i] = Lanes([a[i][axis] as f32; GROUP]);
            }
        }
        (points, queries, a, b)
    }

    /// Points at every distance from one another, across the seam and near antipodes, on
    /// limited axes over wide ranges too.
    fn pairs(
        space: &JointSpace,
        rng: &mut ChaCha8Rng,
        trial: usize,
    ) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
        let spread = [1e-6, 0.1, 1.0, std::f64::consts::PI][trial % 4];
        let a: Vec<Vec<f64>> = (0..GROUP).map(|_| space.sample(rng)).collect();
        let b = a
            .iter()
            .map(|p| {
                p.iter()
                    .map(|&v| v + rng.random_range(-spread..spread))
                    .collect()
            })
            .collect();
        (a, b)
    }

    fn spaces() -> Vec<JointSpace> {
        let mut spaces: Vec<JointSpace> = [1, 2, 7, 12].map(JointSpace::torus).into();
        spaces.push(JointSpace::new(vec![
            JointKind::Wrapping,
            JointKind::Limited {
                lo: -300.0,
                hi: 250.0,
            },
            JointKind::Limited { lo: -1.0, hi: 1.0 },
            JointKind::Wrapping,
            JointKind::Wrapping,
            JointKind::Limited { lo: 0.0, hi: 0.5 },
        ]));
        spaces
    }

    #[test]
    fn the_prefilter_is_within_half_the_margin_of_the_distance() {
        // The single-precision sum stays within half the margin of the double-precision
        // distance² the exact search compares, so no point within a threshold is lost.
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        for space in spaces() {
            let m = if space.dim() == 6 { 310.0 } else { TAU };
            let margin = prefilter_margin(space.dim(), m);
            let wrap: Vec<bool> = space
                .joints()
                .iter()
                .map(|j| *j == JointKind::Wrapping)
                .collect();
            for trial in 0..3000 {
                let (a, b) = pairs(&space, &mut rng, trial);
                let (points, queries, a, b) = tile_of(&space, &a, &b);
                for (i, a) in a.iter().enumerate() {
                    for (j, b) in b.iter().enumerate() {
                        let s = f64::from(sum_one(&points, &queries, &wrap, i, j));
                        let d2 = space.distance_squared(a, b);
                        assert!((s - d2).abs() <= margin / 2.0, "{space:?}: {s} {d2}");
                    }
                }
            }
        }
    }

    #[test]
    fn both_copies_give_the_reference_masks_bit_for_bit() {
        // Thresholds at the sums themselves, one float either side, and NaN: every
        // comparison's edge, in the portable copy and (on this processor, where it has
        // AVX2) the AVX2 copy.
        let mut rng = ChaCha8Rng::seed_from_u64(10);
        for space in spaces() {
            let wrap: Vec<bool> = space
                .joints()
                .iter()
                .map(|j| *j == JointKind::Wrapping)
                .collect();
            let torus = wrap.iter().all(|&w| w);
            for trial in 0..500 {
                let (a, b) = pairs(&space, &mut rng, trial);
                let (points, queries, _, _) = tile_of(&space, &a, &b);
                let sum = |i, j| sum_one(&points, &queries, &wrap, i, j);
                let nudge = |x: f32, r: u32| match r {
                    0 => x,
                    1 => x.next_up(),
                    2 => x.next_down(),
                    _ => f32::NAN,
                };
                let ta = Lanes(std::array::from_fn(|i| {
                    nudge(sum(i, rng.random_range(0..GROUP)), rng.random_range(0..4))
                }));
                let tb = Lanes(std::array::from_fn(|j| {
                    nudge(sum(rng.random_range(0..GROUP), j), rng.random_range(0..4))
                }));
                let forward: [u32; GROUP] = std::array::from_fn(|i| {
                    (0..GROUP).fold(0, |m, j| m | u32::from(sum(i, j) <= ta.0[i]) << j)
                });
                let back: [u32; GROUP] = std::array::from_fn(|i| {
                    (0..GROUP).fold(0, |m, j| m | u32::from(sum(i, j) <= tb.0[j]) << j)
                });
                let want = (forward, back);
                let portable = if torus {
                    masks_portable::<true>(&points, &queries, &wrap, &ta, &tb)
                } else {
                    masks_portable::<false>(&points, &queries, &wrap, &ta, &tb)
                };
                assert_eq!(portable, want, "portable, {space:?}");
                #[cfg(target_arch = "x86_64")]
                if let Some(v3) = pulp::x86::V3::try_new() {
                    let avx2 = v3.vectorize(|| {
                        if torus {
                            masks_avx2::<true>(v3, &points, &queries, &wrap, &ta, &tb)
                        } else {
                            masks_avx2::<false>(v3, &points, &queries, &wrap, &ta, &tb)
                        }
                    });
                    assert_eq!(avx2, want, "AVX2, {space:?}");
                }
            }
        }
    }
}
