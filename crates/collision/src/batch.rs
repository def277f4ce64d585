//! Batched checks: several configurations per SIMD lane group (after VAMP, Thomason, Kingston and
//! Kavraki, "Motions in Microseconds via Vectorized Sampling-Based Planning", ICRA 2024), behind
//! [`CollisionChecker::collides_batch`](crate::CollisionChecker::collides_batch).
//!
//! A lane group holds [`LANES`] configurations, one per lane of a `wide` vector of `f64`: the
//! forward kinematics places link `k` of every configuration at once (the sines and cosines of
//! that link's direction in all lanes by [`cspace_arm::sin_cos_lanes`]), then every link is
//! tested against every disc with one vector operation per step of the closed form, and the
//! lanes' verdicts are or-ed into a bit mask; the group stops early once every lane collides.
//!
//! # Same verdicts as one at a time
//! Each lane computes exactly the operations of the scalar path of its back end, in the same
//! order (the small-world fast paths of `small.rs` and the tree's flat root pass): IEEE
//! addition, multiplication and division are correctly rounded element by element, nothing
//! is fused (no FMA), and the clamps are written as the comparisons of [`f64::clamp`]. The
//! few lanes that take a branch of the scalar path (link 0 within the exact pivot test's
//! band, a degenerate link of length zero, a tree root that touches a disc without
//! certainty) are finished by the scalar code itself. So the verdicts are those of
//! [`CollisionChecker::collides`](crate::CollisionChecker::collides) bit for bit (tested on
//! random and near-contact configurations, `tests/batch.rs` of this crate's unit tests).
//!
//! # Lane and float width, and the AVX2 copy
//! The kernels here are `f64`: the scalar path is `f64`, and `f32` (about 6e-8 m of
//! resolution at 1 m) alone could not reproduce verdicts that are exact to about 1e-9 m. The
//! exact back end's batches nonetheless run mostly in `f32`, as a conservative prefilter with
//! an `f64` finish (`filter.rs`): each lane group is placed and tested in `f32` (eight lanes
//! in one AVX2 register, a short `f32` sine), and with a rigorous per-world bound `B` on the
//! difference between the `f32` and the `f64` distance of every (link, disc) pair, a lane more
//! than `B` from contact with every disc is decided there (free, or colliding if some disc
//! is more than `B` inside), and only the lanes within `B` of contact (about 2e-5 of the lanes
//! in RRT-Connect on clutter7) go to [`collides`](crate::CollisionChecker::collides) itself:
//! the verdicts stay bit for bit. This module's `f64` kernels remain the tree's and the exact
//! back end's where the filter is off. The lane count was chosen by
//! measurement (`f64x2`, `f64x4`, `f64x8` on the seed and clutter7 scenes): see [`LANES`].
//! The kernels are generic in their lane type; `collides_batch` runs the copy compiled for
//! AVX2 where the processor has it, chosen at run time (`dispatch.rs`).

use crate::small::{GROUP, PivotGroup, ROUND};
use cspace_arm::{AngleConvention, PlanarArm};
use nalgebra::Point2;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Sub};
use wide::{f64x2, f64x4, f64x8};

/// The most links a lane group places (arms with more go one configuration at a time).
pub(crate) const MAX_LINKS: usize = 16;

/// Configurations per lane group: eight, one `f64x8` (four SSE2 registers on the baseline
/// x86-64 target) in the portable kernel, and as many in the AVX2 copy that runs where the
/// processor has it ([`AVX2_LANES`](crate::AVX2_LANES), two 256-bit registers). Measured (`cargo run --release -p cspace-bench
/// --example batch_lanes`, a loaded 2-core machine, ns per configuration of exact, single /
/// 2 / 4 / 8 lanes): seed 39.8 / 32.8 / 26.9 / 23.4, clutter7 363 / 134 / 123 / 116; the tree
/// at depth 4: seed 46.5 / 33.1 / 27.8 / 24.2, clutter7 547 / 317 / 314 / 324. More lanes give
/// more independent work per step (hiding the latency of the division and of the sine
/// kernel); eight is best or level everywhere.
pub const LANES: usize = 8;

/// The vector type of a lane group of [`LANES`] configurations.
pub(crate) type Lane = f64x8;

/// What the batch kernels need of a vector of `f64`: element-wise IEEE arithmetic and
/// comparisons giving all-ones / all-zeros lane masks.
pub(crate) trait Lanes:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + BitOr<Output = Self>
    + BitAnd<Output = Self>
{
    /// Lanes.
    const N: usize;
    /// Whether this is the lane type of the AVX2 copy (`dispatch.rs`): the `f32` prefilter
    /// then runs its explicit AVX2 operations (`filter.rs`).
    const AVX2: bool = false;
    /// Every lane `x`.
    fn splat(x: f64) -> Self;
    /// Lane `i` is `f(i)`.
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// Lane `i` of `self`.
    fn lane(self, i: usize) -> f64;
    /// Mask of `self ≤ o`.
    fn le(self, o: Self) -> Self;
    /// Mask of `self ≥ o`.
    fn ge(self, o: Self) -> Self;
    /// Mask of `self < o`.
    fn lt(self, o: Self) -> Self;
    /// Mask of `self > o`.
    fn gt(self, o: Self) -> Self;
    /// Mask of `self == o`.
    fn eq(self, o: Self) -> Self;
    /// `t` where `self` (a mask) is set, else `f`.
    fn select(self, t: Self, f: Self) -> Self;
    /// The mask's lanes as bits (lane `i` is bit `i`).
    fn bits(self) -> u32;
    /// Lane-wise [`f64::max`] (for non-NaN lanes).
    fn max(self, o: Self) -> Self;
    /// Lane-wise [`f64::min`] (for non-NaN lanes).
    fn min(self, o: Self) -> Self;
    /// The least lane (of non-NaN lanes).
    fn min_lane(self) -> f64;
    /// The greatest lane (of non-NaN lanes).
    fn max_lane(self) -> f64;
    /// Whether any lane of `self` (a mask) is set.
    fn any(self) -> bool;
    /// [`cspace_arm::sin_cos`] of every lane, bit for bit.
    fn sin_cos(self) -> (Self, Self);
}

macro_rules! lanes {
    ($t:ty, $n:expr) => {
        impl Lanes for $t {
            const N: usize = $n;
            #[inline(always)]
            fn splat(x: f64) -> Self {
                <$t>::splat(x)
            }
            #[inline(always)]
            fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
                <$t>::new(std::array::from_fn(f))
            }
            #[inline(always)]
            fn lane(self, i: usize) -> f64 {
                self.as_array()[i]
            }
            #[inline(always)]
            fn le(self, o: Self) -> Self {
                self.simd_le(o)
            }
            #[inline(always)]
            fn ge(self, o: Self) -> Self {
                self.simd_ge(o)
            }
            #[inline(always)]
            fn lt(self, o: Self) -> Self {
                self.simd_lt(o)
            }
            #[inline(always)]
            fn gt(self, o: Self) -> Self {
                self.simd_gt(o)
            }
            #[inline(always)]
            fn eq(self, o: Self) -> Self {
                self.simd_eq(o)
            }
            #[inline(always)]
            fn select(self, t: Self, f: Self) -> Self {
                <$t>::select::<$t>(self, t, f)
            }
            #[inline(always)]
            fn bits(self) -> u32 {
                self.to_bitmask()
            }
            #[inline(always)]
            fn max(self, o: Self) -> Self {
                <$t>::max(self, o)
            }
            #[inline(always)]
            fn min(self, o: Self) -> Self {
                <$t>::min(self, o)
            }
            #[inline(always)]
            fn any(self) -> bool {
                <$t>::any(self)
            }
            #[inline(always)]
            fn min_lane(self) -> f64 {
                halving(self.to_array(), |a, b| if b < a { b } else { a })
            }
            #[inline(always)]
            fn max_lane(self) -> f64 {
                halving(self.to_array(), |a, b| if b > a { b } else { a })
            }
            #[inline(always)]
            fn sin_cos(self) -> (Self, Self) {
                let (s, c) = cspace_arm::sin_cos_lanes(self.to_array());
                (<$t>::new(s), <$t>::new(c))
            }
        }
    };
}

/// `v`'s lanes folded by `f` (an associative, commutative choice of one of its arguments: a
/// min or max) in halves: lanes `i` and `i + N/2` first, so that each step is one vector
/// operation on half as many lanes (a sequential fold would be `N − 1` dependent scalar steps).
/// `N` a power of two.
#[inline(always)]
pub(crate) fn halving<const N: usize>(mut v: [f64; N], f: impl Fn(f64, f64) -> f64) -> f64 {
    let mut n = N;
    while n > 1 {
        n /= 2;
        for i in 0..n {
            v[i] = f(v[i], v[i + n]);
        }
    }
    v[0]
}

lanes!(f64x2, 2);
lanes!(f64x4, 4);
lanes!(f64x8, 8);

/// The mask of all `N` lanes.
#[inline(always)]
pub(crate) fn all_lanes<L: Lanes>() -> u32 {
    (1u32 << L::N) - 1
}

/// Link 0 against the pivot thresholds of `small.rs` (`v` the link vector of every lane):
/// `(contact, undecided)` lane masks as bits, as `small::pivot_test` per lane.
#[inline(always)]
pub(crate) fn pivot_bits<L: Lanes>(vx: L, vy: L, pivots: &[PivotGroup]) -> (u32, u32) {
    let (mut hit, mut between) = (0u32, 0u32);
    for p in pivots {
        for i in 0..GROUP {
            let g = vx * L::splat(p.wx[i]) + vy * L::splat(p.wy[i]);
            let h = g.ge(L::splat(p.hi[i])).bits();
            let b = g.ge(L::splat(p.lo[i])).bits();
            hit |= h;
            between |= b & !h;
        }
    }
    (hit, between)
}

/// Which lanes' tree on the segment from `a` along `v` has a leaf (internal level `leaf`)
/// touching some disc: `small::tree_link` per lane (the leaf nearest the foot of each disc's
/// centre). Length-zero lanes are left out and reported in the second mask.
#[inline(always)]
pub(crate) fn tree_link_bits<L: Lanes>(
    ax: L,
    ay: L,
    vx: L,
    vy: L,
    leaf: u32,
    discs: &[(Point2<f64>, f64)],
) -> (u32, u32) {
    let len2 = vx * vx + vy * vy;
    let zero = L::splat(0.0);
    let degenerate = len2.eq(zero);
    let len2 = degenerate.select(L::splat(1.0), len2);
    let n = (1u64 << leaf) as f64;
    let half = 0.5 / n;
    let h2 = len2 * L::splat(half * half);
    let h2x4 = L::splat(4.0) * h2;
    let per = L::splat(n) / len2;
    let last = L::splat(n - 1.0);
    let round = L::splat(ROUND);
    let mut hit = zero.lt(zero);
    for &(c, s2) in discs {
        let (px, py) = (L::splat(c.x), L::splat(c.y));
        let s2 = L::splat(s2);
        let f = ((px - ax) * vx + (py - ay) * vy) * per - L::splat(0.5);
        let k = ((f + round) - round).max(zero).min(last);
        let tau = (L::splat(2.0) * k + L::splat(1.0)) * L::splat(half);
        let cx = (ax + vx * tau) - px;
        let cy = (ay + vy * tau) - py;
        let t = (cx * cx + cy * cy) - h2 - s2;
        hit = hit | t.le(zero) | (t * t).le(h2x4 * s2);
    }
    let degenerate = degenerate.bits();
    (hit.bits() & !degenerate, degenerate)
}

/// The verdict bits of a lane group of configurations, what [`run`] runs per group: a trait
/// with an `#[inline(always)]` method where a kernel needs to be sure it is inlined (a closure
/// may be left out of line, and then compiled without AVX2 in the AVX2 copy).
pub(crate) trait Group {
    /// The verdicts of the lane group `lanes` (a configuration per lane), lane `i` bit `i`.
    fn call(&mut self, lanes: &[f64]) -> u32;
}

/// A closure as a [`Group`].
pub(crate) struct Closure<F>(pub(crate) F);

impl<F: FnMut(&[f64]) -> u32> Group for Closure<F> {
    #[inline(always)]
    fn call(&mut self, lanes: &[f64]) -> u32 {
        (self.0)(lanes)
    }
}

/// Runs `group` (the verdict bits of `L::N` configurations) over every lane group of `configs`
/// (`dof` angles per configuration), the verdicts into `out`: `min(out.len(),
/// configs.len() / dof)` configurations. A last partial group is padded with copies of its last
/// configuration (their verdicts are dropped). A group with an angle of magnitude `limit` or
/// more, or a non-finite one, goes to `single`, one configuration at a time (the kernels' lane
/// operations are written for finite numbers; the `f32` prefilter's for angles below its
/// [`ANGLE_MAX`](crate::filter::ANGLE_MAX)). `limit = ∞` sends the non-finite groups only.
#[inline(always)]
pub(crate) fn run<L: Lanes>(
    configs: &[f64],
    dof: usize,
    out: &mut [bool],
    limit: f64,
    single: impl Fn(&[f64]) -> bool,
    mut group: impl Group,
) {
    if dof == 0 {
        return;
    }
    let n = out.len().min(configs.len() / dof);
    let width = L::N * dof;
    // Set up only for a partial group (zeroing it for every call cost about a tenth of a
    // short rake's batch).
    let mut padded: Option<[f64; 8 * MAX_LINKS]> = None;
    // One loop, `group` called at one place: so that the compiler inlines the kernel into
    // its caller (and into the AVX2 copy of `dispatch.rs`; a closure called from two places
    // was left out of line, compiled without AVX2).
    for (g, verdicts) in out[..n].chunks_mut(L::N).enumerate() {
        let rest = &configs[g * width..(g * width + width).min(n * dof)];
        let count = verdicts.len();
        let lanes = if count == L::N {
            rest
        } else {
            let last = &rest[(count - 1) * dof..];
            let padded = padded.get_or_insert([0.0; 8 * MAX_LINKS]);
            for lane in 0..L::N {
                let from = if lane < count {
                    &rest[lane * dof..(lane + 1) * dof]
                } else {
                    last
                };
                padded[lane * dof..(lane + 1) * dof].copy_from_slice(from);
            }
            &padded[..width]
        };
        // An and over every angle, without an exit per angle (that loop was a compare and a
        // branch per angle, 8 % of a clutter7 batch's instructions). `|x| < limit` is false
        // for NaN.
        let bits = if lanes.iter().fold(true, |ok, x| ok & (x.abs() < limit)) {
            group.call(lanes)
        } else {
            let mut bits = 0;
            for (lane, q) in lanes.chunks_exact(dof).enumerate() {
                bits |= u32::from(single(q)) << lane;
            }
            bits
        };
        for (lane, v) in verdicts.iter_mut().enumerate() {
            *v = bits >> lane & 1 == 1;
        }
    }
}

/// A batch kernel's whole run, the part every kernel shares: [`run`] over `configs`, the links
/// of each lane group placed and walked from the base out. `first(bx, by)` gets link 0 of every
/// lane (it starts at the base; `(bx, by)` is its end), `link(k, ax, ay, bx, by, hit)` link
/// `k ≥ 1` (start `(ax, ay)`, end `(bx, by)`, and the lanes already hit); each returns the lanes
/// whose link touches an obstacle, and the walk stops once every lane is hit. `single` answers
/// a group with a non-finite angle, one configuration at a time.
///
/// Each joint is placed just before its link is tested, by the operations of
/// [`PlanarArm::joint_points_into`] and [`PlanarArm::link_poses`] per lane (directions
/// accumulated from `0.0` for relative angles, the sine kernel, then `point + (cos, sin) ·
/// length`), so the points are theirs to the last bit. Placing them one link ahead needs no
/// scratch of every joint (zeroing one cost about a tenth of a short rake's batch) and skips
/// the sines of the links past the one where every lane is hit.
#[inline(always)]
pub(crate) fn run_links<L: Lanes>(
    arm: &PlanarArm,
    configs: &[f64],
    out: &mut [bool],
    single: impl Fn(&[f64]) -> bool,
    mut first: impl FnMut(L, L) -> u32,
    mut link: impl FnMut(usize, L, L, L, L, u32) -> u32,
) {
    let dof = arm.dof();
    let links = dof.min(MAX_LINKS);
    let all = all_lanes::<L>();
    let base = arm.base();
    run::<L>(
        configs,
        dof,
        out,
        f64::INFINITY,
        single,
        Closure(|group: &[f64]| {
            let (mut ax, mut ay) = (L::splat(base.x), L::splat(base.y));
            let mut direction = L::splat(0.0);
            let mut hit = 0;
            // One place for the joint (its sine and cosine inlined once): with a second one, for
            // link 0 before the loop, this closure grew past what the compiler inlines into the
            // AVX2 copy and ran out of line without AVX2 (a quarter more of a seed-relative
            // RRT-Connect solve's kernel instructions).
            for k in 0..links {
                if hit == all {
                    break;
                }
                let (bx, by) = joint(arm, group, k, &mut direction, ax, ay);
                hit |= if k == 0 {
                    first(bx, by)
                } else {
                    link(k, ax, ay, bx, by, hit)
                };
                (ax, ay) = (bx, by);
            }
            hit
        }),
    );
}

/// The far end of link `k` of every lane of `group` (configurations of `arm.dof()` angles),
/// from its start `(ax, ay)`; `direction` is link `k − 1`'s direction in, link `k`'s out (for
/// relative angles the running sum from `0.0`).
#[inline(always)]
fn joint<L: Lanes>(
    arm: &PlanarArm,
    group: &[f64],
    k: usize,
    direction: &mut L,
    ax: L,
    ay: L,
) -> (L, L) {
    let dof = arm.dof();
    let q = L::from_fn(|lane| group[lane * dof + k]);
    *direction = if arm.convention() == AngleConvention::Relative {
        *direction + q
    } else {
        q
    };
    let (s, c) = direction.sin_cos();
    let l = L::splat(arm.links()[k]);
    (ax + c * l, ay + s * l)
}

/// The scalar fallback: `out[i] = single(configuration i)`.
pub(crate) fn scalar(
    configs: &[f64],
    dof: usize,
    out: &mut [bool],
    single: impl Fn(&[f64]) -> bool,
) {
    if dof == 0 {
        return;
    }
    for (v, q) in out.iter_mut().zip(configs.chunks_exact(dof)) {
        *v = single(q);
    }
}

/// The point of lane `lane` of `(xs, ys)`.
#[inline(always)]
pub(crate) fn point<L: Lanes>(x: L, y: L, lane: usize) -> Point2<f64> {
    Point2::new(x.lane(lane), y.lane(lane))
}

/// Calls `f(lane)` for every set bit of `bits`.
#[inline(always)]
pub(crate) fn for_each_bit(mut bits: u32, mut f: impl FnMut(usize)) {
    while bits != 0 {
        f(bits.trailing_zeros() as usize);
        bits &= bits - 1;
    }
}

/// The configurations `a + t_i·d` of a straight line (joint `j` of configuration `i` is
/// `a[j] + t[i] * d[j]`, a product then a sum, unfused: the row a rake writes), in lane groups
/// of [`LANES`] in `t`'s order, a last partial group padded with copies of its last point:
/// each group written row-major (`a.len()` angles per configuration) and checked by
/// `batch(rows, verdicts)`, then its verdicts as bits (lane `l` in bit `l`) to
/// `sink(group index, bits)`, until `sink` returns `false`. The row-major path of
/// [`CollisionChecker::first_colliding_group_along`](crate::CollisionChecker::first_colliding_group_along).
#[inline(always)]
pub(crate) fn along_rows(
    a: &[f64],
    d: &[f64],
    t: &[f64],
    mut batch: impl FnMut(&[f64], &mut [bool]),
    mut sink: impl FnMut(usize, u32) -> bool,
) {
    let dof = a.len().min(d.len());
    let (a, d) = (&a[..dof], &d[..dof]);
    let mut stack = [0.0; LANES * MAX_LINKS];
    let mut heap = Vec::new();
    let rows: &mut [f64] = if dof <= MAX_LINKS {
        &mut stack[..LANES * dof]
    } else {
        heap.resize(LANES * dof, 0.0);
        &mut heap
    };
    for (g, ts) in t.chunks(LANES).enumerate() {
        let last = ts.len() - 1;
        for (lane, row) in rows.chunks_exact_mut(dof.max(1)).enumerate() {
            let t = ts[lane.min(last)];
            for ((q, &a), &d) in row.iter_mut().zip(a).zip(d) {
                *q = a + t * d;
            }
        }
        let mut out = [false; LANES];
        batch(rows, &mut out);
        let bits = out
            .iter()
            .enumerate()
            .fold(0, |bits, (lane, &hit)| bits | u32::from(hit) << lane);
        if !sink(g, bits) {
            break;
        }
    }
}

/// The `sink` of [`along_rows`] (and of exact's line entry) for
/// [`CollisionChecker::first_colliding_group_along`](crate::CollisionChecker::first_colliding_group_along):
/// stops at the first group with a collision and leaves its index in `first`.
#[inline(always)]
pub(crate) fn stop_at_first_hit(first: &mut Option<usize>) -> impl FnMut(usize, u32) -> bool + '_ {
    |g, bits| {
        if bits != 0 {
            *first = Some(g);
        }
        bits == 0
    }
}

/// Whether every configuration `a + t_i·d` (as [`along_rows`] computes them) has every angle
/// of magnitude below `limit`, by a bound over the whole segment: with every `t_i` in
/// `[0, 1]`, `|t_i·d_j|` rounds to at most `|d_j|`, so `|a_j + t_i·d_j|` rounded is at most
/// `|a_j| + |d_j|` rounded (rounding is monotone and symmetric), and that sum below `limit`
/// for every joint puts every angle below it. `false` (the angles to be checked group by
/// group) where some `t_i` is outside `[0, 1]` or NaN, or the bound is not below `limit`
/// (or not finite). Each test a vectorizable fold: a loop over the largest `|t_i|` was a
/// tenth of a rake's instructions.
#[inline(always)]
pub(crate) fn line_within(a: &[f64], d: &[f64], t: &[f64], limit: f64) -> bool {
    // Comparisons with NaN are false.
    let unit = t.iter().fold(true, |ok, x| ok & (0.0..=1.0).contains(x));
    unit && a
        .iter()
        .zip(d)
        .fold(true, |ok, (a, d)| ok & (a.abs() + d.abs() < limit))
}
