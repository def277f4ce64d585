//! The sine and cosine of forward kinematics: [`sin_cos`], which [`PlanarArm::link_poses`]
//! places links with. Code that places links itself (the C-space map's trig tables) uses it
//! too, so that its positions are those of `link_poses` to the last bit.
//!
//! Why not `f64::sin_cos`: profiling `cspace compare` on the seed scene showed a third of all
//! the time in the C library's `sincos` (two calls a configuration, about as much as the
//! exact collision back end's disc tests). [`sin_cos`] is the classic
//! fdlibm construction without its branches: one Cody–Waite reduction by `π/2` (three parts of
//! `π/2`, exact products for `|x| < 2^20`), the fdlibm minimax kernels of sine and cosine on
//! `[−π/4, π/4]`, and the quadrant applied with bit operations instead of a (mispredicted)
//! branch. It is within 2.3e-16 of the C library's results (tested below; both are within an
//! ulp or so of the true values, they differ in the last bit for about a quarter of the
//! arguments), and falls back to the C library beyond `|x| ≥ 10^6` and for non-finite angles.

// The kernels' coefficients are fdlibm's, digit for digit as published.
#![allow(clippy::excessive_precision)]

#[cfg(doc)]
use crate::PlanarArm;

const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;
const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;
const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
/// `π/2` in three parts; the first two have 33 significant bits, so their products with an
/// integer below `2^20` are exact.
const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
const PIO2_3: f64 = 2.022_266_248_795_950_631_54e-21;
/// `1.5 · 2^52`: adding and subtracting it rounds to the nearest integer (no SSE4.1 `round`
/// needed), and the low bits of the sum are that integer.
const ROUND: f64 = 6_755_399_441_055_744.0;

/// `(sin x, cos x)`, within 2.3e-16 of [`f64::sin_cos`]; see the module docs.
///
/// # Example
/// ```
/// let (s, c) = cspace_arm::sin_cos(1.0);
/// assert!((s - 1f64.sin()).abs() <= 2.3e-16 && (c - 1f64.cos()).abs() <= 2.3e-16);
/// assert_eq!(cspace_arm::sin_cos(0.0), (0.0, 1.0));
/// ```
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if needs_libm(x) {
        return x.sin_cos();
    }
    kernel(x)
}

/// Whether [`kernel`] does not apply to `x` (NaN or `|x| ≥ 10^6`; infinities included).
#[inline(always)]
fn needs_libm(x: f64) -> bool {
    x.is_nan() || x.abs() >= 1.0e6
}

/// [`sin_cos`] of `N` angles at once: `out_sin[i], out_cos[i] = sin_cos(x[i])`, bit for bit.
/// The lanes are independent and computed side by side (the compiler packs them into vector
/// registers), so two or four angles cost little more than one; an arm's links are placed with
/// it ([`PlanarArm::joint_points_into`]).
///
/// # Example
/// ```
/// let x = [0.5, -2.0, 7.0, 1.0e7];
/// let (s, c) = cspace_arm::sin_cos_lanes(x);
/// for i in 0..4 {
///     assert_eq!((s[i], c[i]), cspace_arm::sin_cos(x[i]));
/// }
/// ```
#[inline(always)]
pub fn sin_cos_lanes<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    use std::array::from_fn;
    // `!(|x| < 10^6)` is `needs_libm` (NaN compares false), one comparison per lane.
    if !x.iter().fold(true, |ok, &v| ok & (v.abs() < 1.0e6)) {
        let mut s = [0.0; N];
        let mut c = [0.0; N];
        for i in 0..N {
            (s[i], c[i]) = sin_cos(x[i]);
        }
        return (s, c);
    }
    if N == 2 {
        // Two lanes are one SSE2 register: the kernel in explicit vector operations.
        let (s, c) = kernel_x2([x[0], x[1 % N]]);
        return (from_fn(|i| s[i % 2]), from_fn(|i| c[i % 2]));
    }
    kernel_lanes(x)
}

/// [`kernel`] on two lanes as `wide::f64x2` operations (element-wise IEEE arithmetic: the
/// same bits as [`kernel`] per lane).
#[inline(always)]
fn kernel_x2(x: [f64; 2]) -> ([f64; 2], [f64; 2]) {
    use wide::{f64x2, u64x2};
    let k = f64x2::splat;
    let x = f64x2::new(x);
    let shifted = x * k(INV_PIO2) + k(ROUND);
    let j = shifted - k(ROUND);
    let r = x - j * k(PIO2_1) - j * k(PIO2_2) - j * k(PIO2_3);
    let z = r * r;
    let w = z * z;
    let v = z * r;
    let sr = k(S2) + z * (k(S3) + z * k(S4)) + z * w * (k(S5) + z * k(S6));
    let s = r + v * (k(S1) + z * sr);
    let cr = z * (k(C1) + z * (k(C2) + z * k(C3))) + w * w * (k(C4) + z * (k(C5) + z * k(C6)));
    let hz = k(0.5) * z;
    let one_minus = k(1.0) - hz;
    let c = one_minus + (((k(1.0) - one_minus) - hz) + z * cr);
    let quadrant = shifted.to_bits();
    let one = u64x2::splat(1);
    let two = u64x2::splat(2);
    let swap = u64x2::splat(0) - (quadrant & one);
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let sin_bits = (sb & !swap) | (cb & swap);
    let cos_bits = (cb & !swap) | (sb & swap);
    let sin_sign = (quadrant & two) << 62;
    let cos_sign = ((quadrant + one) & two) << 62;
    (
        f64x2::from_bits(sin_bits ^ sin_sign).to_array(),
        f64x2::from_bits(cos_bits ^ cos_sign).to_array(),
    )
}

/// [`kernel`] lane by lane, one operation across all lanes at a time, so that the compiler
/// turns each into one vector instruction (the same operations per lane: the same bits).
#[inline(always)]
fn kernel_lanes<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    use std::array::from_fn;
    let shifted: [f64; N] = from_fn(|i| x[i] * INV_PIO2 + ROUND);
    let j: [f64; N] = from_fn(|i| shifted[i] - ROUND);
    let r: [f64; N] = from_fn(|i| x[i] - j[i] * PIO2_1 - j[i] * PIO2_2 - j[i] * PIO2_3);
    let z: [f64; N] = from_fn(|i| r[i] * r[i]);
    let w: [f64; N] = from_fn(|i| z[i] * z[i]);
    let v: [f64; N] = from_fn(|i| z[i] * r[i]);
    let sr: [f64; N] = from_fn(|i| S2 + z[i] * (S3 + z[i] * S4) + z[i] * w[i] * (S5 + z[i] * S6));
    let s: [f64; N] = from_fn(|i| r[i] + v[i] * (S1 + z[i] * sr[i]));
    let cr: [f64; N] = from_fn(|i| {
        z[i] * (C1 + z[i] * (C2 + z[i] * C3)) + w[i] * w[i] * (C4 + z[i] * (C5 + z[i] * C6))
    });
    let hz: [f64; N] = from_fn(|i| 0.5 * z[i]);
    let one_minus: [f64; N] = from_fn(|i| 1.0 - hz[i]);
    let c: [f64; N] = from_fn(|i| one_minus[i] + (((1.0 - one_minus[i]) - hz[i]) + z[i] * cr[i]));
    let quadrant: [u64; N] = from_fn(|i| shifted[i].to_bits());
    let swap: [u64; N] = from_fn(|i| 0u64.wrapping_sub(quadrant[i] & 1));
    let sb: [u64; N] = from_fn(|i| s[i].to_bits());
    let cb: [u64; N] = from_fn(|i| c[i].to_bits());
    let sin: [f64; N] = from_fn(|i| {
        f64::from_bits(((sb[i] & !swap[i]) | (cb[i] & swap[i])) ^ ((quadrant[i] & 2) << 62))
    });
    let cos: [f64; N] = from_fn(|i| {
        f64::from_bits(
            ((cb[i] & !swap[i]) | (sb[i] & swap[i])) ^ ((quadrant[i].wrapping_add(1) & 2) << 62),
        )
    });
    (sin, cos)
}

/// The largest `|x|` [`sin_cos_f32_lanes`] takes: `2^20` (about `10^6`), where its reduction's
/// error is still below `10^-9` rad.
pub const SIN_COS_F32_MAX: f64 = 1_048_576.0;

/// A bound on `|sin_cos_f32_lanes(x) − (sin x, cos x)|` (each of the two, absolute, against the
/// true values) for `|x| < SIN_COS_F32_MAX`: four units in the last place of `1` in `f32`
/// (`4 · 2^-24`). The error is the rounding of the reduced angle to `f32` (at most
/// `2^-24 · π/4`), the reduction's own (`|x| · 2^-53` plus `j · 2^-54` for the rounding of
/// `j · π/2`, below `3e-10` for `|x| < 2^20`, and the `6e-17 j` of `π/2` rounded), the
/// polynomials' approximation error (below `2^-24 / 4` on `[−π/4, π/4]`) and their evaluation
/// in `f32` (below `1.5 · 2^-24`): under `2.7 · 2^-24` together, measured under `1.6 · 2^-24`
/// (tested below).
pub const SIN_COS_F32_ERROR: f64 = 4.0 / 16_777_216.0;

/// The minimax polynomials of sine and cosine on `[−π/4, π/4]` in `f32` that
/// [`sin_cos_f32_lanes`] evaluates (the classic single-precision ones, as in Cephes' `sinf` and
/// `cosf`): `sin r ≈ r + r z (S1 + z (S2 + z S3))`, `cos r ≈ 1 − z / 2 + z² (C1 + z (C2 + z C3))`,
/// `z = r²`; for other copies of the kernel (explicit SIMD) to use the same numbers.
pub mod sin_cos_f32_coefficients {
    /// Sine, `z` term.
    pub const S1: f32 = -1.666_665_461_1e-1;
    /// Sine, `z²` term.
    pub const S2: f32 = 8.332_160_873_6e-3;
    /// Sine, `z³` term.
    pub const S3: f32 = -1.951_529_589_1e-4;
    /// Cosine, `z²` term.
    pub const C1: f32 = 4.166_664_568_298_827e-2;
    /// Cosine, `z³` term.
    pub const C2: f32 = -1.388_731_625_493_765e-3;
    /// Cosine, `z⁴` term.
    pub const C3: f32 = 2.443_315_711_809_948e-5;
}
use sin_cos_f32_coefficients::{
    C1 as F_C1, C2 as F_C2, C3 as F_C3, S1 as F_S1, S2 as F_S2, S3 as F_S3,
};

/// `(sin x, cos x)` of `N` angles in `f32`, within [`SIN_COS_F32_ERROR`] of the true values
/// for `|x| < SIN_COS_F32_MAX` (larger angles and NaN give numbers without that bound: the
/// caller checks the range). The range reduction is in `f64` (`x − j · π/2`, `j` the nearest
/// integer to `x · 2/π`: two operations more than in `f32`, and no error growing with `|x|`),
/// then the short `f32` polynomials and the quadrant applied with bit operations, every step
/// one operation across all lanes (one 256-bit instruction for eight lanes on AVX2). For
/// conservative prefilters that bound their error (the exact collision back end's batches):
/// about a sixth of the instructions of [`sin_cos_lanes`].
///
/// # Example
/// ```
/// let x = [0.5, -2.0, 7.0, 100.0];
/// let (s, c) = cspace_arm::sin_cos_f32_lanes(x);
/// for i in 0..4 {
///     assert!((f64::from(s[i]) - x[i].sin()).abs() <= cspace_arm::SIN_COS_F32_ERROR);
///     assert!((f64::from(c[i]) - x[i].cos()).abs() <= cspace_arm::SIN_COS_F32_ERROR);
/// }
/// ```
#[inline(always)]
pub fn sin_cos_f32_lanes<const N: usize>(x: [f64; N]) -> ([f32; N], [f32; N]) {
    // Every step one operation over all lanes, each a loop of its own: the compiler turns each
    // into one vector instruction. (Written as whole expressions per lane, the compiler paired
    // the sine's and the cosine's terms of one lane in a register instead, a lane at a time.)
    let shifted = each(x, |x| x * INV_PIO2 + ROUND);
    let j = each(shifted, |s| s - ROUND);
    let r64 = each2(x, j, |x, j| x - j * std::f64::consts::FRAC_PI_2);
    let r = each(r64, |r| r as f32);
    let quadrant = each(shifted, |s| s.to_bits() as u32);
    let z = each2(r, r, |a, b| a * b);
    let ps = each(z, |z| F_S2 + z * F_S3);
    let ps = each2(z, ps, |z, p| F_S1 + z * p);
    let rz = each2(r, z, |r, z| r * z);
    let s = each2(rz, ps, |rz, p| rz * p);
    let s = each2(r, s, |r, s| r + s);
    let pc = each(z, |z| F_C2 + z * F_C3);
    let pc = each2(z, pc, |z, p| F_C1 + z * p);
    let zz = each2(z, z, |a, b| a * b);
    let c = each2(zz, pc, |zz, p| zz * p);
    let h = each(z, |z| 1.0 - 0.5 * z);
    let c = each2(h, c, |h, c| h + c);
    // Quadrant j mod 4: 0 (s, c), 1 (c, −s), 2 (−s, −c), 3 (−c, s).
    let swap = each(quadrant, |q| 0u32.wrapping_sub(q & 1));
    let (sb, cb) = (each(s, f32::to_bits), each(c, f32::to_bits));
    let keep_s = each2(sb, swap, |s, w| s & !w);
    let keep_c = each2(cb, swap, |c, w| c & !w);
    let sin = each2(keep_s, each2(cb, swap, |c, w| c & w), |a, b| a | b);
    let cos = each2(keep_c, each2(sb, swap, |s, w| s & w), |a, b| a | b);
    let sin = each2(sin, quadrant, |b, q| f32::from_bits(b ^ ((q & 2) << 30)));
    let cos = each2(cos, quadrant, |b, q| {
        f32::from_bits(b ^ ((q.wrapping_add(1) & 2) << 30))
    });
    (sin, cos)
}

/// `f` of every lane, in a loop of its own.
#[inline(always)]
fn each<T: Copy, U: Copy + Default, const N: usize>(a: [T; N], f: impl Fn(T) -> U) -> [U; N] {
    let mut out = [U::default(); N];
    for i in 0..N {
        out[i] = f(a[i]);
    }
    out
}

/// `f` of every pair of lanes, in a loop of its own.
#[inline(always)]
fn each2<T: Copy, V: Copy, U: Copy + Default, const N: usize>(
    a: [T; N],
    b: [V; N],
    f: impl Fn(T, V) -> U,
) -> [U; N] {
    let mut out = [U::default(); N];
    for i in 0..N {
        out[i] = f(a[i], b[i]);
    }
    out
}

/// The branch-free body of [`sin_cos`], for `|x| < 10^6`.
#[inline(always)]
fn kernel(x: f64) -> (f64, f64) {
    let shifted = x * INV_PIO2 + ROUND;
    let j = shifted - ROUND;
    let r = x - j * PIO2_1 - j * PIO2_2 - j * PIO2_3;
    let z = r * r;
    let w = z * z;
    // fdlibm __kernel_sin(r, 0, 0) and __kernel_cos(r, 0).
    let v = z * r;
    let sr = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let s = r + v * (S1 + z * sr);
    let cr = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_minus = 1.0 - hz;
    let c = one_minus + (((1.0 - one_minus) - hz) + z * cr);
    // Quadrant j mod 4: 0 (s, c), 1 (c, −s), 2 (−s, −c), 3 (−c, s).
    let quadrant = shifted.to_bits();
    let swap = 0u64.wrapping_sub(quadrant & 1);
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let sin_bits = (sb & !swap) | (cb & swap);
    let cos_bits = (cb & !swap) | (sb & swap);
    let sin_sign = (quadrant & 2) << 62;
    let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
    (
        f64::from_bits(sin_bits ^ sin_sign),
        f64::from_bits(cos_bits ^ cos_sign),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The `f32` kernel stays within its stated bound (with room: measured below half of
    /// it) over the whole range, quadrant boundaries and the largest angles included; a
    /// bound stated too tight (or a wrong coefficient, quadrant or sign) fails.
    #[test]
    fn sin_cos_f32_is_within_its_bound() {
        let mut worst: f64 = 0.0;
        let mut angles: Vec<f64> = (0..400_000)
            .map(|k| {
                let u = (k as f64 * 0.618_033_988_749_894_9).fract() - 0.5;
                match k % 8 {
                    0 => u * 2.0 * (SIN_COS_F32_MAX - 1.0),
                    1 => u * 2000.0,
                    _ => u * 16.0 * std::f64::consts::PI,
                }
            })
            .collect();
        for j in -40..=40 {
            let b = f64::from(j) * std::f64::consts::FRAC_PI_4;
            angles.extend([b, b + 1e-9, b - 1e-9, b + 1e-4, b - 1e-4]);
        }
        for x in angles.chunks_exact(8) {
            let x: [f64; 8] = std::array::from_fn(|i| x[i]);
            let (s, c) = sin_cos_f32_lanes(x);
            for i in 0..8 {
                let (s0, c0) = x[i].sin_cos();
                worst = worst
                    .max((f64::from(s[i]) - s0).abs())
                    .max((f64::from(c[i]) - c0).abs());
            }
        }
        assert!(worst < SIN_COS_F32_ERROR / 2.0, "worst {:e}", worst);
        assert!(worst > 0.0);
    }

    #[test]
    fn sin_cos_matches_the_c_library() {
        let mut worst: f64 = 0.0;
        let mut same = 0usize;
        let n = 200_000;
        for k in 0..n {
            // Every quadrant, the joint space's whole range (|x| ≤ 4π) and some large angles.
            let u = (k as f64 * 0.618_033_988_749_894_9).fract();
            let x = if k % 10 == 0 {
                (u - 0.5) * 2.0e6
            } else {
                (u - 0.5) * 8.0 * std::f64::consts::PI
            };
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
            same += usize::from(s == s0 && c == c0);
            assert!(s * s + c * c - 1.0 < 1e-15);
        }
        assert!(worst <= 2.3e-16, "worst difference {worst:e}");
        assert!(same > n / 2, "{same} of {n} bit-identical");
        for x in [
            0.0,
            -0.0,
            std::f64::consts::FRAC_PI_2,
            std::f64::consts::PI,
            -std::f64::consts::PI,
            1.0e7,
            -3.0e9,
        ] {
            let ((s, c), (s0, c0)) = (sin_cos(x), x.sin_cos());
            assert!(
                (s - s0).abs() <= 2.3e-16 && (c - c0).abs() <= 2.3e-16,
                "{x}"
            );
        }
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
    }
}
