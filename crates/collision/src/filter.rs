//! The exact back end's batches through an `f32` prefilter: the lanes far from contact decided
//! in `f32`, the few near it by the scalar `f64` path.
//!
//! A lane group of [`LANES`](crate::LANES) configurations is placed and tested in `f32`
//! lanes (one 256-bit register for eight lanes on AVX2 against two for `f64`; [`Ops`]): each
//! link's direction summed in `f64` as the scalar path sums it, its sine and cosine by
//! [`cspace_arm::sin_cos_f32_lanes`] (reduced in `f64`, a short `f32` polynomial: about 40
//! instructions per link against about 260 for the `f64` kernel), the joints, a box per link
//! culling the discs (as `cull.rs` does in `f64`), and the closed form of
//! [`link_hits`](crate::link_hits) against each disc kept. With `B` a bound on the difference
//! between the `f32` distance `d̃` from a disc's centre to a link and the `f64` one the scalar
//! path computes (below), a disc of reach `ρ` (disc radius plus link radius) is
//!
//! - **certainly free** of the link when `d̃² > (ρ + B)²`, so the `f64` distance exceeds `ρ`;
//! - **certainly touched** when `d̃² < (ρ − B)²`, so the `f64` distance is below `ρ`;
//! - **undecided** in between (the thresholds rounded outwards to `f32`).
//!
//! A lane touched by some link is a collision; a lane every disc of every link is certainly
//! free of is free; the others (within `B` of contact somewhere and touched nowhere: rare,
//! 1 lane in about 55 000 of RRT-Connect's on clutter7, 8 in about 95 000 on seed-relative,
//! none of the seed PRM build's, callgrind) get [`collides`](crate::CollisionChecker::collides)
//! itself. So the verdicts are those of the scalar path bit for bit: the scalar path decides
//! each link as the `f64` closed form does (its link 0 pivot thresholds and its band tests
//! defer to the closed form within `1e-8` of the scene's scale of contact, far inside `B`),
//! and the filter decides only lanes whose every test is more than `B` (minus the true error,
//! at most `B / 2`) from the `f64` threshold. Groups with an angle of magnitude
//! [`ANGLE_MAX`] or more, or non-finite, go to the scalar path whole.
//!
//! # The bound
//! With `u = 2^-24` (`f32`'s unit roundoff), `M` the scene's magnitude (the largest coordinate
//! any joint can have, `|base|∞` plus the arm's reach `R`, the largest coordinate of a disc's
//! centre, and the largest reach), `E = 4u` the sine kernel's bound
//! ([`cspace_arm::SIN_COS_F32_ERROR`]) and `n` links:
//!
//! - **Joints.** The base rounds to `f32` within `u M` per coordinate; link `i` adds
//!   `l_i · cos θ_i` with `l_i` rounded (`u l_i`), the cosine off by at most `E`, the product
//!   and the sum rounded (`u l_i` and `u M`). After `n` links a coordinate is within
//!   `u M (n + 1) + (E + 2u) R ≤ u M (n + 7)` of the `f64` joint (itself within `1e-15 M` of
//!   the exact one), a joint within `δ = √2 u M (n + 7)`. The distance from a point to a
//!   segment moves by at most `δ` when both ends move by at most `δ`.
//! - **Closed form at the `f32` joints.** `w = p − a` and `v = b − a` are rounded (relative
//!   `u`), `g = w · v` within `4u |w| |v|`, `|v|²` within `4u |v|²`, `t = g · (1/|v|²)`
//!   within `10u |w| / |v|`; clamping to `[0, 1]` only brings it nearer to the clamped true
//!   `t`, and a point of the segment at a `t` off by `Δt` is at most `|v| Δt` farther from
//!   `p` than the nearest one (never nearer): `10u |w| ≤ 10 √8 u M ≤ 29 u M`. The point
//!   `a + v t − p` is then computed within `√2 u (2 |v| + M) + u d ≤ 5 u M` (every
//!   coordinate and `|v| ≤ R ≤ M`, `d ≤ 2M` where it matters), and `d̃² = cx² + cy²` rounds
//!   within `2u` relative (`u` of distance), the thresholds `(ρ ± B)²` too: `4 u M`.
//!
//! Together `√2 (n + 7) u M + 38 u M + 1e-15 M`; `B` is twice that (a safety factor of 2),
//! `B = 2 (√2 (n + 7) + 40) u M`: 7.1e-6 M for seven links, 7.1e-6 m on clutter7 (`M` = 1).
//! The box test that culls discs keeps a disc when the box of the link's lanes meets the
//! square of half-side `c = ρ + 2B` around its centre (the square's sides `x ± c` computed
//! in `f64` and rounded outwards to `f32`): a culled disc has its centre more than `c` from
//! every lane's `f32` link along some axis, so more than `c − δ > ρ + B` from the `f64` link,
//! certainly free. And a disc it keeps that a tighter test (the distance from the centre to
//! the box against `c`) would cull decides nothing either: its `f32` distance `d̃` is then
//! above `c − 40 u M > ρ + B` in every lane, certainly free (so the square only costs the
//! closed form of a few more discs, the ones near a corner of the box, and the lanes the
//! filter decides, and how, are those of the disc test). Measured (`batch_tests.rs`): the
//! largest `|d̃ − d|` over random and near-contact configurations of the benchmark scenes and
//! of scenes at coordinates near 1000 and −700 stays below `B / 4` (measured `B / 75` to
//! `B / 26`).
//!
//! # When the filter is off
//! Arms with a link shorter than `10^-4 M` (the `f32` squared length would lose its meaning;
//! a length of zero is the `f64` kernel's degenerate case) and scenes with `M` beyond `10^15`
//! or not finite keep the `f64` kernel of `batch.rs` for every lane.

use crate::batch::{self, Lanes, MAX_LINKS};
use crate::cull;
use cspace_arm::{AngleConvention, PlanarArm};
use nalgebra::Point2;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// The largest angle magnitude a configuration of a filtered group may have (`10^4` rad; the
/// summed directions of at most [`MAX_LINKS`] links stay below
/// [`cspace_arm::SIN_COS_F32_MAX`]); groups with larger or non-finite angles go to the scalar
/// path one configuration at a time.
pub(crate) const ANGLE_MAX: f64 = 1.0e4;
const _: () = assert!(ANGLE_MAX * MAX_LINKS as f64 <= cspace_arm::SIN_COS_F32_MAX);

/// Whether [`Filter::batch`] counts its lanes ([`count_f32_filter`]).
static COUNTING: AtomicBool = AtomicBool::new(false);
/// The lanes the filter's batches have seen, and those it left to the scalar path.
static COUNTS: [AtomicU64; 2] = [AtomicU64::new(0), AtomicU64::new(0)];

/// Starts (and zeroes) or stops counting the lanes of the exact back end's `f32`-filtered
/// batches, in every thread: for measuring the share that falls to the scalar path
/// ([`f32_filter_counts`]). Off by default (counting is two atomic additions per batch).
///
/// # Example
/// ```
/// use cspace_arm::PlanarArm;
/// use cspace_collision::{count_f32_filter, f32_filter_counts};
/// use cspace_collision::{Circle, CollisionChecker, Exact, Obstacle, World};
/// use nalgebra::Point2;
///
/// let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?;
/// let disc = Circle::new(Point2::new(0.5, 0.9), 0.05)?;
/// let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
/// let configs: Vec<f64> = (0..32).flat_map(|i| [0.2 * i as f64, -0.1 * i as f64]).collect();
/// let mut out = vec![false; 32];
/// count_f32_filter(true);
/// exact.collides_batch(&configs, &mut out);
/// count_f32_filter(false);
/// let (lanes, left) = f32_filter_counts();
/// // The filter saw all 32 (this world has one); few, if any, are near enough to contact
/// // to be left to the f64 check.
/// assert!(exact.f32_filter_bound().is_some());
/// assert_eq!(lanes, 32);
/// assert!(left <= 2);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn count_f32_filter(on: bool) {
    if on {
        COUNTS[0].store(0, Ordering::Relaxed);
        COUNTS[1].store(0, Ordering::Relaxed);
    }
    COUNTING.store(on, Ordering::Relaxed);
}

/// `(lanes, lanes left to the scalar path)` counted since [`count_f32_filter`]`(true)`: the
/// configurations the exact back end's `f32`-filtered batches saw, and those of them whose
/// verdict the filter left to the `f64` check (near contact). Counts from every thread.
pub fn f32_filter_counts() -> (u64, u64) {
    (
        COUNTS[0].load(Ordering::Relaxed),
        COUNTS[1].load(Ordering::Relaxed),
    )
}

/// Adds `lanes` seen and `undecided` left to the `f64` check to [`f32_filter_counts`]'s
/// counters, while [`count_f32_filter`] has them on.
#[inline(always)]
fn count(lanes: u64, undecided: u64) {
    if COUNTING.load(Ordering::Relaxed) {
        COUNTS[0].fetch_add(lanes, Ordering::Relaxed);
        COUNTS[1].fetch_add(undecided, Ordering::Relaxed);
    }
}

/// Discs per step of the box test: eight, one register of eight `f32` lanes.
const BOX_GROUP: usize = 8;

/// Eight lanes of `f32` and the operations the filter makes on them, and the `f64` angles
/// it starts from: [`Plain`] (arrays, vectorized by the compiler as it can) and, on x86-64,
/// [`Avx`] (explicit AVX2 instructions through `pulp`'s safe wrappers, behind its token: left
/// to the compiler inside the large kernel, the `f32` sine was built a lane at a time).
pub(crate) trait Ops: Copy {
    /// Eight `f32` lanes.
    type V: Copy;
    /// Eight `f64` lanes (the directions).
    type D: Copy;
    /// Every lane `x`.
    fn splat(self, x: f32) -> Self::V;
    /// `a + b`, `a − b`, `a · b`.
    fn add(self, a: Self::V, b: Self::V) -> Self::V;
    /// `a − b`.
    fn sub(self, a: Self::V, b: Self::V) -> Self::V;
    /// `a · b`.
    fn mul(self, a: Self::V, b: Self::V) -> Self::V;
    /// `1 / a`.
    fn recip(self, a: Self::V) -> Self::V;
    /// `a` clamped to `[0, 1]` (`max` then `min`, as `maxps`/`minps`; no NaN here).
    fn clamp01(self, a: Self::V) -> Self::V;
    /// `a < b` as lane bits.
    fn lt_bits(self, a: Self::V, b: Self::V) -> u32;
    /// `a ≤ b` as lane bits.
    fn le_bits(self, a: Self::V, b: Self::V) -> u32;
    /// The lanes where `a ≤ b` for all four pairs `(a, b)`, as bits.
    fn all_le_bits(self, pairs: [(Self::V, Self::V); 4]) -> u32;
    /// The least lane in every lane.
    fn min_all(self, a: Self::V) -> Self::V;
    /// The greatest lane in every lane.
    fn max_all(self, a: Self::V) -> Self::V;
    /// Lane-wise `a < b ? a : b`.
    fn min(self, a: Self::V, b: Self::V) -> Self::V;
    /// Lane-wise `a > b ? a : b`.
    fn max(self, a: Self::V, b: Self::V) -> Self::V;
    /// The lanes of `v`.
    fn load(self, v: &[f32; 8]) -> Self::V;
    /// Lane 0 (for the tests).
    fn first(self, a: Self::V) -> f32;
    /// The angles `f(0), …, f(7)`.
    fn angles(self, f: impl Fn(usize) -> f64) -> Self::D;
    /// The eight `f64` lanes of `v`.
    fn load_d(self, v: &[f64; 8]) -> Self::D;
    /// `a + t · d` in every lane of `t`, in `f64` (a product then a sum, unfused: the
    /// angle of a rake's configuration as it writes it).
    fn line(self, a: f64, d: f64, t: Self::D) -> Self::D;
    /// `a + b` in `f64`.
    fn add_d(self, a: Self::D, b: Self::D) -> Self::D;
    /// Every `f64` lane zero.
    fn zero_d(self) -> Self::D;
    /// [`cspace_arm::sin_cos_f32_lanes`] of every lane (the same operations).
    fn sin_cos(self, x: Self::D) -> (Self::V, Self::V);
}

/// The filter's lanes as arrays, every operation a loop over them.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Plain;

/// `f` of every lane.
#[inline(always)]
fn each(a: [f32; 8], f: impl Fn(f32) -> f32) -> [f32; 8] {
    let mut r = [0.0; 8];
    for i in 0..8 {
        r[i] = f(a[i]);
    }
    r
}

/// `f` of every pair of lanes.
#[inline(always)]
fn each2(a: [f32; 8], b: [f32; 8], f: impl Fn(f32, f32) -> f32) -> [f32; 8] {
    let mut r = [0.0; 8];
    for i in 0..8 {
        r[i] = f(a[i], b[i]);
    }
    r
}

/// The lanes where `f(a, b)`, as bits.
#[inline(always)]
fn bits(a: [f32; 8], b: [f32; 8], f: impl Fn(f32, f32) -> bool) -> u32 {
    let mut r = 0;
    for i in 0..8 {
        r |= u32::from(f(a[i], b[i])) << i;
    }
    r
}

/// `v`'s lanes folded by `f` (a min or a max) in halves, as [`batch::halving`].
#[inline(always)]
fn halving(mut v: [f32; 8], f: impl Fn(f32, f32) -> f32) -> f32 {
    let mut n = 8;
    while n > 1 {
        n /= 2;
        for i in 0..n {
            v[i] = f(v[i], v[i + n]);
        }
    }
    v[0]
}

/// `a > b ? a : b`, as `maxps`.
#[inline(always)]
fn max(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

/// `a < b ? a : b`, as `minps`.
#[inline(always)]
fn min(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
}

impl Ops for Plain {
    type V = [f32; 8];
    type D = [f64; 8];
    #[inline(always)]
    fn splat(self, x: f32) -> Self::V {
        [x; 8]
    }
    #[inline(always)]
    fn add(self, a: Self::V, b: Self::V) -> Self::V {
        each2(a, b, |a, b| a + b)
    }
    #[inline(always)]
    fn sub(self, a: Self::V, b: Self::V) -> Self::V {
        each2(a, b, |a, b| a - b)
    }
    #[inline(always)]
    fn mul(self, a: Self::V, b: Self::V) -> Self::V {
        each2(a, b, |a, b| a * b)
    }
    #[inline(always)]
    fn recip(self, a: Self::V) -> Self::V {
        each(a, |a| 1.0 / a)
    }
    #[inline(always)]
    fn clamp01(self, a: Self::V) -> Self::V {
        each(each(a, |a| max(a, 0.0)), |a| min(a, 1.0))
    }
    #[inline(always)]
    fn lt_bits(self, a: Self::V, b: Self::V) -> u32 {
        bits(a, b, |a, b| a < b)
    }
    #[inline(always)]
    fn le_bits(self, a: Self::V, b: Self::V) -> u32 {
        bits(a, b, |a, b| a <= b)
    }
    #[inline(always)]
    fn all_le_bits(self, pairs: [(Self::V, Self::V); 4]) -> u32 {
        pairs
            .iter()
            .fold(0xff, |all, &(a, b)| all & bits(a, b, |a, b| a <= b))
    }
    #[inline(always)]
    fn min_all(self, a: Self::V) -> Self::V {
        [halving(a, |a, b| min(b, a)); 8]
    }
    #[inline(always)]
    fn max_all(self, a: Self::V) -> Self::V {
        [halving(a, |a, b| max(b, a)); 8]
    }
    #[inline(always)]
    fn min(self, a: Self::V, b: Self::V) -> Self::V {
        each2(a, b, min)
    }
    #[inline(always)]
    fn max(self, a: Self::V, b: Self::V) -> Self::V {
        each2(a, b, max)
    }
    #[inline(always)]
    fn load(self, v: &[f32; 8]) -> Self::V {
        *v
    }
    #[inline(always)]
    fn first(self, a: Self::V) -> f32 {
        a[0]
    }
    #[inline(always)]
    fn angles(self, f: impl Fn(usize) -> f64) -> Self::D {
        std::array::from_fn(f)
    }
    #[inline(always)]
    fn load_d(self, v: &[f64; 8]) -> Self::D {
        *v
    }
    #[inline(always)]
    fn line(self, a: f64, d: f64, t: Self::D) -> Self::D {
        std::array::from_fn(|i| a + t[i] * d)
    }
    #[inline(always)]
    fn add_d(self, a: Self::D, b: Self::D) -> Self::D {
        std::array::from_fn(|i| a[i] + b[i])
    }
    #[inline(always)]
    fn zero_d(self) -> Self::D {
        [0.0; 8]
    }
    #[inline(always)]
    fn sin_cos(self, x: Self::D) -> (Self::V, Self::V) {
        cspace_arm::sin_cos_f32_lanes(x)
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use avx::Avx;

#[cfg(target_arch = "x86_64")]
mod avx {
    use super::Ops;
    use pulp::bytemuck::cast;
    use pulp::x86::V3;
    use std::arch::x86_64::{__m128, __m128i, __m256, __m256d};

    /// The filter's lanes as AVX2 registers (`f32x8`; the directions two `f64x4`), every
    /// operation one instruction or a few, through `pulp`'s safe wrappers of the intrinsics
    /// (the token proves the processor has them). The same operations per lane as [`Plain`](super::Plain)
    /// (`maxps`/`minps` are `a > b ? a : b` and `a < b ? a : b`, `cvtpd2ps` rounds to nearest
    /// as `as f32` does, and `cvtpd2dq` of an integer is exact).
    #[derive(Clone, Copy, Debug)]
    pub(crate) struct Avx(pub(crate) V3);

    // `_CMP_LT_OQ`, `_CMP_LE_OQ`.
    const LT: i32 = 0x11;
    const LE: i32 = 0x12;

    impl Ops for Avx {
        type V = __m256;
        type D = (__m256d, __m256d);
        #[inline(always)]
        fn splat(self, x: f32) -> __m256 {
            self.0.avx._mm256_set1_ps(x)
        }
        #[inline(always)]
        fn add(self, a: __m256, b: __m256) -> __m256 {
            self.0.avx._mm256_add_ps(a, b)
        }
        #[inline(always)]
        fn sub(self, a: __m256, b: __m256) -> __m256 {
            self.0.avx._mm256_sub_ps(a, b)
        }
        #[inline(always)]
        fn mul(self, a: __m256, b: __m256) -> __m256 {
            self.0.avx._mm256_mul_ps(a, b)
        }
        #[inline(always)]
        fn recip(self, a: __m256) -> __m256 {
            self.0.avx._mm256_div_ps(self.splat(1.0), a)
        }
        #[inline(always)]
        fn clamp01(self, a: __m256) -> __m256 {
            let avx = self.0.avx;
            avx._mm256_min_ps(avx._mm256_max_ps(a, self.splat(0.0)), self.splat(1.0))
        }
        #[inline(always)]
        fn lt_bits(self, a: __m256, b: __m256) -> u32 {
            let avx = self.0.avx;
            avx._mm256_movemask_ps(avx._mm256_cmp_ps::<LT>(a, b)) as u32
        }
        #[inline(always)]
        fn le_bits(self, a: __m256, b: __m256) -> u32 {
            let avx = self.0.avx;
            avx._mm256_movemask_ps(avx._mm256_cmp_ps::<LE>(a, b)) as u32
        }
        #[inline(always)]
        fn all_le_bits(self, pairs: [(__m256, __m256); 4]) -> u32 {
            let avx = self.0.avx;
            let le = |(a, b): (__m256, __m256)| avx._mm256_cmp_ps::<LE>(a, b);
            let all = avx._mm256_and_ps(
                avx._mm256_and_ps(le(pairs[0]), le(pairs[1])),
                avx._mm256_and_ps(le(pairs[2]), le(pairs[3])),
            );
            avx._mm256_movemask_ps(all) as u32
        }
        // In halves, every lane ending with the result: the two 128-bit halves, then pairs
        // of lanes, then neighbours (a broadcast result, as the box test takes it).
        #[inline(always)]
        fn min_all(self, a: __m256) -> __m256 {
            let avx = self.0.avx;
            let m = avx._mm256_min_ps(a, avx._mm256_permute2f128_ps::<1>(a, a));
            let m = avx._mm256_min_ps(m, avx._mm256_permute_ps::<0x4e>(m));
            avx._mm256_min_ps(m, avx._mm256_permute_ps::<0xb1>(m))
        }
        #[inline(always)]
        fn max_all(self, a: __m256) -> __m256 {
            let avx = self.0.avx;
            let m = avx._mm256_max_ps(a, avx._mm256_permute2f128_ps::<1>(a, a));
            let m = avx._mm256_max_ps(m, avx._mm256_permute_ps::<0x4e>(m));
            avx._mm256_max_ps(m, avx._mm256_permute_ps::<0xb1>(m))
        }
        #[inline(always)]
        fn min(self, a: __m256, b: __m256) -> __m256 {
            self.0.avx._mm256_min_ps(a, b)
        }
        #[inline(always)]
        fn max(self, a: __m256, b: __m256) -> __m256 {
            self.0.avx._mm256_max_ps(a, b)
        }
        #[inline(always)]
        fn load(self, v: &[f32; 8]) -> __m256 {
            cast(*v)
        }
        #[inline(always)]
        fn first(self, a: __m256) -> f32 {
            self.0.avx._mm256_cvtss_f32(a)
        }
        #[inline(always)]
        fn angles(self, f: impl Fn(usize) -> f64) -> (__m256d, __m256d) {
            let lo: [f64; 4] = std::array::from_fn(&f);
            let hi: [f64; 4] = std::array::from_fn(|i| f(i + 4));
            (cast(lo), cast(hi))
        }
        #[inline(always)]
        fn load_d(self, v: &[f64; 8]) -> Self::D {
            let lo: [f64; 4] = [v[0], v[1], v[2], v[3]];
            let hi: [f64; 4] = [v[4], v[5], v[6], v[7]];
            (cast(lo), cast(hi))
        }
        #[inline(always)]
        fn line(self, a: f64, d: f64, t: Self::D) -> Self::D {
            let avx = self.0.avx;
            let (a, d) = (avx._mm256_set1_pd(a), avx._mm256_set1_pd(d));
            (
                avx._mm256_add_pd(a, avx._mm256_mul_pd(t.0, d)),
                avx._mm256_add_pd(a, avx._mm256_mul_pd(t.1, d)),
            )
        }
        #[inline(always)]
        fn add_d(self, a: Self::D, b: Self::D) -> Self::D {
            let avx = self.0.avx;
            (avx._mm256_add_pd(a.0, b.0), avx._mm256_add_pd(a.1, b.1))
        }
        #[inline(always)]
        fn zero_d(self) -> Self::D {
            let z = self.0.avx._mm256_set1_pd(0.0);
            (z, z)
        }
        #[inline(always)]
        fn sin_cos(self, x: Self::D) -> (__m256, __m256) {
            let (avx, avx2) = (self.0.avx, self.0.avx2);
            let ((r0, j0), (r1, j1)) = (self.reduce(x.0), self.reduce(x.1));
            let r = avx._mm256_set_m128(r1, r0);
            let quadrant = avx._mm256_set_m128i(j1, j0);
            let z = self.mul(r, r);
            let ps = self.add(
                self.splat(F_S1),
                self.mul(z, self.add(self.splat(F_S2), self.mul(z, self.splat(F_S3)))),
            );
            let s = self.add(r, self.mul(self.mul(r, z), ps));
            let pc = self.add(
                self.splat(F_C1),
                self.mul(z, self.add(self.splat(F_C2), self.mul(z, self.splat(F_C3)))),
            );
            let c = self.add(
                self.sub(self.splat(1.0), self.mul(self.splat(0.5), z)),
                self.mul(self.mul(z, z), pc),
            );
            // Quadrant j mod 4: 0 (s, c), 1 (c, −s), 2 (−s, −c), 3 (−c, s).
            let (one, two) = (avx._mm256_set1_epi32(1), avx._mm256_set1_epi32(2));
            // `blendvps` takes each lane's sign bit: bit 0 of `j` shifted there.
            let odd = avx._mm256_castsi256_ps(avx2._mm256_slli_epi32::<31>(quadrant));
            let sin_sign = avx._mm256_castsi256_ps(
                avx2._mm256_slli_epi32::<30>(avx2._mm256_and_si256(quadrant, two)),
            );
            let cos_sign = avx._mm256_castsi256_ps(avx2._mm256_slli_epi32::<30>(
                avx2._mm256_and_si256(avx2._mm256_add_epi32(quadrant, one), two),
            ));
            let sin = avx._mm256_blendv_ps(s, c, odd);
            let cos = avx._mm256_blendv_ps(c, s, odd);
            (
                avx._mm256_xor_ps(sin, sin_sign),
                avx._mm256_xor_ps(cos, cos_sign),
            )
        }
    }

    impl Avx {
        /// The reduction of `sin_cos_f32_lanes` in `f64` on four lanes: `j` the nearest
        /// integer to `x · 2/π`, `r = x − j · π/2`
        /// rounded to `f32`, and `j` as integers.
        #[inline(always)]
        fn reduce(self, x: __m256d) -> (__m128, __m128i) {
            let avx = self.0.avx;
            // `roundpd` to nearest, ties to even: the same integer as adding and subtracting
            // 1.5 · 2^52.
            let j = avx._mm256_round_pd::<NEAREST>(
                avx._mm256_mul_pd(x, avx._mm256_set1_pd(std::f64::consts::FRAC_2_PI)),
            );
            let r = avx._mm256_sub_pd(
                x,
                avx._mm256_mul_pd(j, avx._mm256_set1_pd(std::f64::consts::FRAC_PI_2)),
            );
            (avx._mm256_cvtpd_ps(r), avx._mm256_cvtpd_epi32(j))
        }
    }

    use cspace_arm::sin_cos_f32_coefficients as coefficients;
    /// `_MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC`.
    const NEAREST: i32 = 0x08;
    const F_S1: f32 = coefficients::S1;
    const F_S2: f32 = coefficients::S2;
    const F_S3: f32 = coefficients::S3;
    const F_C1: f32 = coefficients::C1;
    const F_C2: f32 = coefficients::C2;
    const F_C3: f32 = coefficients::C3;
}

/// A disc as the filter tests it against one link: centre, and the squared thresholds of the
/// certain contact (`hit2`, `(ρ − B)²` rounded down, `−1` when `ρ ≤ B`) and of the certain
/// miss (`free2`, `(ρ + B)²` rounded up).
#[derive(Clone, Copy, Debug)]
struct Disc32 {
    /// The disc's index among the world's discs (for the tests of the bound).
    #[cfg_attr(not(test), allow(dead_code))]
    index: usize,
    x: f32,
    y: f32,
    hit2: f32,
    free2: f32,
}

/// [`BOX_GROUP`] discs for the box test: the squares of half-side `c = ρ + 2B` around their
/// centres, `x − c` and `y − c` rounded down, `x + c` and `y + c` rounded up; padding lanes
/// the empty square `[+∞, −∞]`, never kept.
#[derive(Clone, Copy, Debug)]
struct BoxGroup32 {
    x_lo: [f32; BOX_GROUP],
    x_hi: [f32; BOX_GROUP],
    y_lo: [f32; BOX_GROUP],
    y_hi: [f32; BOX_GROUP],
}

/// The discs one link can reach from the base (the same choice as `cull::link_tables`): in
/// groups for the box test, one by one for the closed form.
#[derive(Clone, Debug)]
struct Table32 {
    groups: Box<[BoxGroup32]>,
    discs: Box<[Disc32]>,
}

/// `x` rounded to an `f32` not below it.
fn up(x: f64) -> f32 {
    let y = x as f32;
    if f64::from(y) < x { y.next_up() } else { y }
}

/// `x` rounded to an `f32` not above it.
fn down(x: f64) -> f32 {
    let y = x as f32;
    if f64::from(y) > x { y.next_down() } else { y }
}

/// The prefilter of a world of discs (see the module docs): built once per [`Exact`](crate::Exact).
#[derive(Clone, Debug)]
pub(crate) struct Filter {
    /// `B`, in metres.
    bound: f64,
    base: (f32, f32),
    lengths: Box<[f32]>,
    relative: bool,
    tables: Box<[Table32]>,
}

/// A disc as the filter's tables are built from it: centre, reach (disc radius plus link
/// radius).
type DiscReach = (Point2<f64>, f64);

/// What the tests of the bound record: `(link, disc, d̃²)` per pair.
type Pairs = Vec<(usize, usize, f32)>;

/// `u = 2^-24`.
const U: f64 = 1.0 / 16_777_216.0;

/// The scene's magnitude `M` of the module docs.
fn magnitude(arm: &PlanarArm, discs: &[(Point2<f64>, f64)]) -> f64 {
    let base = arm.base();
    discs
        .iter()
        .flat_map(|(c, r)| [c.x.abs(), c.y.abs(), *r])
        .chain([base.x.abs().max(base.y.abs()) + arm.reach()])
        .fold(0.0, f64::max)
}

/// The bound `B` of the module docs for an arm of `links` links in a scene of magnitude `m`.
pub(crate) fn bound(links: usize, m: f64) -> f64 {
    2.0 * (std::f64::consts::SQRT_2 * (links as f64 + 7.0) + 40.0) * U * m
}

impl Filter {
    /// The filter of `arm` among `discs` (centre, reach: disc radius plus link radius), or
    /// `None` where it is off (see the module docs).
    pub(crate) fn new(arm: &PlanarArm, discs: &[(Point2<f64>, f64)]) -> Option<Self> {
        let m = magnitude(arm, discs);
        if !(m.is_finite() && m <= 1e15 && m > 0.0)
            || arm.dof() > MAX_LINKS
            || arm.links().iter().any(|&l| l < 1e-4 * m)
        {
            return None;
        }
        let bound = bound(arm.dof(), m);
        let base = arm.base();
        // As `cull::link_tables`: the discs beyond a link's reach from the base (with a
        // nanometre of the scale to spare) are no contact for it in `f64` either.
        let eps = 1e-9 * m.max(1.0);
        let tables = cull::within_reach(arm, discs, eps)
            .into_iter()
            .map(|kept| {
                let kept: Vec<(usize, &(Point2<f64>, f64))> =
                    kept.into_iter().map(|i| (i, &discs[i])).collect();
                let groups = kept
                    .chunks(BOX_GROUP)
                    .map(|chunk| {
                        let lane = |f: &dyn Fn(&DiscReach) -> f32, pad: f32| {
                            std::array::from_fn(|i| chunk.get(i).map_or(pad, |d| f(d.1)))
                        };
                        let cull = |d: &DiscReach| d.1 + 2.0 * bound;
                        let inf = f32::INFINITY;
                        BoxGroup32 {
                            x_lo: lane(&|d| down(d.0.x - cull(d)), inf),
                            x_hi: lane(&|d| up(d.0.x + cull(d)), -inf),
                            y_lo: lane(&|d| down(d.0.y - cull(d)), inf),
                            y_hi: lane(&|d| up(d.0.y + cull(d)), -inf),
                        }
                    })
                    .collect();
                let discs = kept
                    .iter()
                    .map(|&(index, &(c, r))| Disc32 {
                        index,
                        x: c.x as f32,
                        y: c.y as f32,
                        hit2: if r > bound {
                            down((r - bound).powi(2))
                        } else {
                            -1.0
                        },
                        free2: up((r + bound).powi(2)),
                    })
                    .collect();
                Table32 { groups, discs }
            })
            .collect();
        Some(Self {
            bound,
            base: (base.x as f32, base.y as f32),
            lengths: arm.links().iter().map(|&l| l as f32).collect(),
            relative: arm.convention() == AngleConvention::Relative,
            tables,
        })
    }

    /// `B` (metres).
    pub(crate) fn bound(&self) -> f64 {
        self.bound
    }

    /// The verdicts of `configs` (`dof` angles each) into `out`, in lane groups of eight
    /// (`L`, of eight lanes, lays them out as [`batch::run`] does), by the operations `ops`:
    /// decided in `f32` where the filter can, else by `single` (the scalar path).
    #[inline(always)]
    pub(crate) fn batch<L: Lanes, O: Ops>(
        &self,
        ops: O,
        dof: usize,
        configs: &[f64],
        out: &mut [bool],
        single: impl Fn(&[f64]) -> bool,
    ) {
        debug_assert_eq!(L::N, 8);
        let mut run = Run {
            filter: self,
            ops,
            dof,
            single: &single,
            undecided: 0,
        };
        batch::run::<L>(configs, dof, out, ANGLE_MAX, &single, &mut run);
        let lanes = out.len().min(configs.len() / dof.max(1));
        count(lanes as u64, run.undecided);
    }

    /// The rake along `a + tᵢ·d` (`a`, `d` of `dof` angles, every angle of the line of
    /// magnitude below [`ANGLE_MAX`]: [`batch::line_within`]), in lane groups of eight in
    /// `t`'s order (a last partial group padded with copies of its last point), by the
    /// operations `ops`: each group's verdict bits to `sink(group index, bits)` until it
    /// returns `false`. The lanes' angles are computed joint by joint in registers, the same
    /// numbers as [`batch::along_rows`] writes; the undecided lanes go to `single`, their
    /// configuration written as it does. Counted as eight lanes a group (a rake's padded
    /// round through [`batch`](Self::batch) counts so).
    #[inline(always)]
    pub(crate) fn along<O: Ops>(
        &self,
        ops: O,
        (a, d): (&[f64], &[f64]),
        t: &[f64],
        single: impl Fn(&[f64]) -> bool,
        mut sink: impl FnMut(usize, u32) -> bool,
    ) {
        let dof = a.len().min(d.len()).min(MAX_LINKS);
        let (a, d) = (&a[..dof], &d[..dof]);
        let (mut groups, mut undecided) = (0u64, 0u64);
        for (g, ts) in t.chunks(8).enumerate() {
            let lanes: [f64; 8] = match <&[f64; 8]>::try_from(ts) {
                Ok(whole) => *whole,
                Err(_) => std::array::from_fn(|lane| ts[lane.min(ts.len() - 1)]),
            };
            let tv = ops.load_d(&lanes);
            let (mut hit, unsure) = self.links(ops, dof, |k| ops.line(a[k], d[k], tv), None);
            let mut bits = unsure;
            while bits != 0 {
                let lane = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                undecided += 1;
                let mut q = [0.0; MAX_LINKS];
                for ((q, &a), &d) in q.iter_mut().zip(a).zip(d) {
                    *q = a + lanes[lane] * d;
                }
                if single(&q[..dof]) {
                    hit |= 1 << lane;
                }
            }
            groups += 1;
            if !sink(g, hit) {
                break;
            }
        }
        count(8 * groups, undecided);
    }

    /// One lane group of eight configurations: `(certain contacts, undecided lanes)` as bits
    /// (disjoint). With `record`, lane 0's `(link, disc, d̃²)` for every pair of a link and a
    /// disc of its table (for the tests of the bound), without culling or early exit.
    #[inline(always)]
    fn group<O: Ops>(
        &self,
        ops: O,
        dof: usize,
        group: &[f64],
        record: Option<&mut Pairs>,
    ) -> (u32, u32) {
        // Each lane's angles as a slice of length `dof`: the indexing then needs no bounds
        // checks (they were a quarter of a link's instructions).
        let rows: [&[f64]; 8] = std::array::from_fn(|lane| &group[lane * dof..][..dof]);
        self.links(ops, dof, |k| ops.angles(|lane| rows[lane][k]), record)
    }

    /// [`group`](Self::group) with the angles of joint `k` in every lane given by
    /// `angles(k)`, `k < dof`.
    #[inline(always)]
    fn links<O: Ops>(
        &self,
        ops: O,
        dof: usize,
        angles: impl Fn(usize) -> O::D,
        mut record: Option<&mut Pairs>,
    ) -> (u32, u32) {
        let all = 0xff;
        let mut direction = ops.zero_d();
        let (mut ax, mut ay) = (ops.splat(self.base.0), ops.splat(self.base.1));
        let mut joint = Box32::point(ops, self.base);
        let (mut hit, mut unsure) = (0u32, 0u32);
        // As many tables and lengths as links: the indexing below needs no bounds checks.
        let (tables, lengths) = (&self.tables[..dof], &self.lengths[..dof]);
        for k in 0..dof {
            let table = &tables[k];
            if hit == all && record.is_none() {
                break;
            }
            let q = angles(k);
            direction = if self.relative {
                ops.add_d(direction, q)
            } else {
                q
            };
            let (s, c) = ops.sin_cos(direction);
            let l = ops.splat(lengths[k]);
            let (bx, by) = (ops.add(ax, ops.mul(c, l)), ops.add(ay, ops.mul(s, l)));
            let end = Box32::of_lanes(ops, bx, by);
            let within = joint.hull(ops, end);
            joint = end;
            let link = Link { ax, ay, bx, by };
            let (h, u) = table.test(ops, link, within, record.as_deref_mut().map(|r| (k, r)));
            hit |= h;
            unsure |= u;
            (ax, ay) = (bx, by);
        }
        (hit, unsure & !hit)
    }

    /// For the tests: lane 0's `(link, disc, d̃²)` for every pair of a link and a disc of its
    /// table (the disc by its index among the world's discs), without culling; `group` eight
    /// configurations.
    #[cfg(test)]
    pub(crate) fn pairs<O: Ops>(
        &self,
        ops: O,
        dof: usize,
        group: &[f64],
    ) -> Vec<(usize, usize, f32)> {
        let mut out = Vec::new();
        self.group(ops, dof, group, Some(&mut out));
        out
    }

    /// For the tests: every verdict of the rake along `a + tᵢ·d` by [`along`](Self::along)
    /// with the operations `ops` (`single` the scalar path), the padding lanes included.
    #[cfg(test)]
    pub(crate) fn along_verdicts<O: Ops>(
        &self,
        ops: O,
        (a, d): (&[f64], &[f64]),
        t: &[f64],
        single: impl Fn(&[f64]) -> bool,
    ) -> Vec<bool> {
        let mut out = Vec::new();
        self.along(ops, (a, d), t, single, |_, bits| {
            out.extend((0..8).map(|lane| bits >> lane & 1 == 1));
            true
        });
        out
    }

    /// For the tests: the filter's decision on eight configurations, `(certain contacts,
    /// undecided)` as lane bits.
    #[cfg(test)]
    pub(crate) fn decide<O: Ops>(&self, ops: O, dof: usize, group: &[f64]) -> (u32, u32) {
        self.group(ops, dof, group, None)
    }
}

/// A filtered batch's work per lane group ([`batch::Group`]): the filter's decision, and the
/// scalar path for the undecided lanes.
struct Run<'a, O, S> {
    filter: &'a Filter,
    ops: O,
    dof: usize,
    single: &'a S,
    undecided: u64,
}

impl<O: Ops, S: Fn(&[f64]) -> bool> batch::Group for &mut Run<'_, O, S> {
    #[inline(always)]
    fn call(&mut self, group: &[f64]) -> u32 {
        let dof = self.dof;
        let (mut hit, unsure) = self.filter.group(self.ops, dof, group, None);
        let mut bits = unsure;
        while bits != 0 {
            let lane = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            self.undecided += 1;
            if (self.single)(&group[lane * dof..(lane + 1) * dof]) {
                hit |= 1 << lane;
            }
        }
        hit
    }
}

/// One link in every lane: from `(ax, ay)` to `(bx, by)`.
#[derive(Clone, Copy)]
struct Link<V> {
    ax: V,
    ay: V,
    bx: V,
    by: V,
}

/// The box of a joint in every lane, or of a link (the hull of its joints' boxes), in `f32`:
/// its bounds, each in every lane (as the box test takes them).
#[derive(Clone, Copy, Debug)]
struct Box32<V> {
    lo: (V, V),
    hi: (V, V),
}

impl<V: Copy> Box32<V> {
    #[inline(always)]
    fn point<O: Ops<V = V>>(ops: O, p: (f32, f32)) -> Self {
        let p = (ops.splat(p.0), ops.splat(p.1));
        Self { lo: p, hi: p }
    }

    #[inline(always)]
    fn of_lanes<O: Ops<V = V>>(ops: O, x: V, y: V) -> Self {
        Self {
            lo: (ops.min_all(x), ops.min_all(y)),
            hi: (ops.max_all(x), ops.max_all(y)),
        }
    }

    #[inline(always)]
    fn hull<O: Ops<V = V>>(self, ops: O, o: Self) -> Self {
        Self {
            lo: (ops.min(self.lo.0, o.lo.0), ops.min(self.lo.1, o.lo.1)),
            hi: (ops.max(self.hi.0, o.hi.0), ops.max(self.hi.1, o.hi.1)),
        }
    }
}

impl Table32 {
    /// The link of every lane (all within `within`) against the discs the box keeps:
    /// `(certain contacts, not certainly free)` as lane bits.
    #[inline(always)]
    fn test<O: Ops>(
        &self,
        ops: O,
        link: Link<O::V>,
        within: Box32<O::V>,
        mut record: Option<(usize, &mut Pairs)>,
    ) -> (u32, u32) {
        let mut kept = 0u32;
        if record.is_some() {
            kept = match self.discs.len() {
                32.. => u32::MAX,
                n => (1u32 << n) - 1,
            };
        } else {
            for (g, p) in self.groups.iter().enumerate() {
                let meets = ops.all_le_bits([
                    (within.lo.0, ops.load(&p.x_hi)),
                    (ops.load(&p.x_lo), within.hi.0),
                    (within.lo.1, ops.load(&p.y_hi)),
                    (ops.load(&p.y_lo), within.hi.1),
                ]);
                kept |= meets << (g * BOX_GROUP);
            }
        }
        if kept == 0 {
            return (0, 0);
        }
        let Link { ax, ay, bx, by } = link;
        let (vx, vy) = (ops.sub(bx, ax), ops.sub(by, ay));
        let per = ops.recip(ops.add(ops.mul(vx, vx), ops.mul(vy, vy)));
        let (mut hit, mut near) = (0u32, 0u32);
        while kept != 0 {
            let d = &self.discs[kept.trailing_zeros() as usize];
            kept &= kept - 1;
            let (px, py) = (ops.splat(d.x), ops.splat(d.y));
            let g = ops.add(ops.mul(ops.sub(px, ax), vx), ops.mul(ops.sub(py, ay), vy));
            let t = ops.clamp01(ops.mul(g, per));
            let cx = ops.sub(ops.add(ax, ops.mul(vx, t)), px);
            let cy = ops.sub(ops.add(ay, ops.mul(vy, t)), py);
            let d2 = ops.add(ops.mul(cx, cx), ops.mul(cy, cy));
            hit |= ops.lt_bits(d2, ops.splat(d.hit2));
            near |= ops.le_bits(d2, ops.splat(d.free2));
            if let Some((k, r)) = record.as_mut() {
                r.push((*k, d.index, ops.first(d2)));
            }
        }
        (hit, near)
    }
}
