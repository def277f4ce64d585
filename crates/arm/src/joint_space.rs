//! The joint space as a metric space.

use crate::floor;
use rand::Rng;
use std::f64::consts::{PI, TAU};

/// Wraps an angle into `[−π, π)`.
///
/// ```
/// use cspace_arm::wrap_angle;
/// use std::f64::consts::PI;
/// assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
/// assert_eq!(wrap_angle(PI), -PI);
/// ```
#[inline]
pub fn wrap_angle(x: f64) -> f64 {
    // `x − 2π·⌊(x + π)/2π⌋`. For `s = x + π` in [−2π, 4π) the floor is −1, 0 or 1, found by
    // comparing `s` itself with 0 and 2π, without the division or a library `floor` (both
    // calls on the baseline x86-64 target, in the planners' innermost loops): the rounded
    // quotient is below 1 for every double `s` below 2π (the largest, 2π − 2⁻⁵⁰, divides to
    // 1 − 2⁻⁵²·⁶, which rounds below 1), below 2 for every `s` below 4π, and negative for
    // negative `s`, so the result is the formula's to the last bit (tested).
    let s = x + PI;
    let k = if (0.0..TAU).contains(&s) {
        0.0
    } else if (-TAU..0.0).contains(&s) {
        -1.0
    } else if (TAU..2.0 * TAU).contains(&s) {
        1.0
    } else {
        floor(s / TAU)
    };
    let mut r = x - TAU * k;
    // Rounding can land exactly on the excluded end (or a hair past either end).
    if r >= PI {
        r -= TAU;
    } else if r < -PI {
        r += TAU;
    }
    r
}

/// Wraps an angle into `[0, 2π)`, the canonical range of an unlimited joint.
#[inline]
pub fn wrap_angle_positive(x: f64) -> f64 {
    // `x.rem_euclid(2π)`, whose remainder is exact: on [0, 2π) it is `x`, on [2π, 4π) it is
    // `x − 2π` (exact by Sterbenz), on (−2π, 0) it is `x + 2π`. Those shortcuts skip the
    // library's `fmod` for the angles planners meet; everything else takes it.
    let mut r = if (0.0..TAU).contains(&x) {
        x
    } else if (TAU..2.0 * TAU).contains(&x) {
        x - TAU
    } else if x > -TAU && x < 0.0 {
        x + TAU
    } else {
        x.rem_euclid(TAU)
    };
    if r >= TAU {
        r -= TAU;
    }
    r
}

/// The shape of one joint's coordinate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    /// An unlimited revolute joint: the circle, angles taken modulo 2π.
    Wrapping,
    /// A joint with limits `[lo, hi]`: an interval, plain differences.
    Limited {
        /// Lowest angle.
        lo: f64,
        /// Highest angle.
        hi: f64,
    },
}

impl JointKind {
    /// The signed step from `a` to `b`: the short way round for a wrapping joint.
    #[inline]
    pub fn difference(&self, a: f64, b: f64) -> f64 {
        match self {
            JointKind::Wrapping => wrap_angle(b - a),
            JointKind::Limited { .. } => b - a,
        }
    }

    /// The sampling range of this joint: `[0, 2π)` or `[lo, hi]`.
    pub fn range(&self) -> (f64, f64) {
        match *self {
            JointKind::Wrapping => (0.0, TAU),
            JointKind::Limited { lo, hi } => (lo, hi),
        }
    }

    /// Where angle `v` lies in [`range`](Self::range): wrapped into `[0, 2π)` on a wrapping
    /// joint, as given on a limited one (plots place their axes with it).
    ///
    /// # Example
    /// ```
    /// use cspace_arm::JointKind;
    /// use std::f64::consts::TAU;
    /// assert!((JointKind::Wrapping.place(-0.5) - (TAU - 0.5)).abs() < 1e-12);
    /// assert_eq!(JointKind::Limited { lo: -1.0, hi: 1.0 }.place(-0.5), -0.5);
    /// ```
    pub fn place(&self, v: f64) -> f64 {
        match self {
            JointKind::Wrapping => wrap_angle_positive(v),
            JointKind::Limited { .. } => v,
        }
    }
}

/// The joint space of an arm: a product of circles (unlimited joints) and intervals (limited
/// ones), with the metric `√Σ Δθi²`, where `Δθi` is the short-way difference on a circle and the
/// plain difference on an interval.
///
/// # Example
/// ```
/// use cspace_arm::{JointKind, JointSpace};
/// use std::f64::consts::PI;
///
/// let torus = JointSpace::torus(2);
/// let a = [0.1, 0.0];
/// let b = [2.0 * PI - 0.1, 0.0];
/// // The short way from a to b crosses 0.
/// let mid = torus.interpolate(&a, &b, 0.5);
/// assert!(mid[0].abs() < 1e-12);
/// assert!((torus.distance(&a, &b) - 0.2).abs() < 1e-12);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct JointSpace {
    joints: Vec<JointKind>,
    /// Every joint wraps: the inner loops skip the per-joint match.
    torus: bool,
}

impl JointSpace {
    /// A joint space with the given joints.
    pub fn new(joints: Vec<JointKind>) -> Self {
        let torus = joints.iter().all(|j| *j == JointKind::Wrapping);
        Self { joints, torus }
    }

    /// The `n`-torus: `n` unlimited joints.
    pub fn torus(n: usize) -> Self {
        Self::new(vec![JointKind::Wrapping; n])
    }

    /// Number of joints.
    pub fn dim(&self) -> usize {
        self.joints.len()
    }

    /// The joints.
    pub fn joints(&self) -> &[JointKind] {
        &self.joints
    }

    /// Whether every joint wraps.
    pub fn is_torus(&self) -> bool {
        self.torus
    }

    /// The diameter of the space under its metric `√Σ Δθi²`: `π` per wrapping joint (the
    /// farthest two angles on a circle are half a turn apart), `hi − lo` per limited one,
    /// combined as `√Σ eᵢ²`. It is the longest straight (short-way) motion of the space, and
    /// OMPL's maximum extent of it: RRT-Connect's default range and validity resolution are
    /// fractions of it, and discrete edge checks bound their steps by it.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::{JointKind, JointSpace};
    /// use std::f64::consts::PI;
    /// assert!((JointSpace::torus(2).max_extent() - PI * 2f64.sqrt()).abs() < 1e-12);
    /// let limited = JointSpace::new(vec![JointKind::Limited { lo: -1.0, hi: 2.0 }]);
    /// assert_eq!(limited.max_extent(), 3.0);
    /// ```
    pub fn max_extent(&self) -> f64 {
        self.joints
            .iter()
            .map(|j| match *j {
                JointKind::Wrapping => PI * PI,
                JointKind::Limited { lo, hi } => (hi - lo) * (hi - lo),
            })
            .sum::<f64>()
            .sqrt()
    }

    /// The per-joint step from `a` to `b` (the short way round where joints wrap), into `out`.
    #[inline]
    pub fn difference_into(&self, a: &[f64], b: &[f64], out: &mut [f64]) {
        if self.torus {
            for ((o, &x), &y) in out.iter_mut().zip(a).zip(b) {
                *o = wrap_angle(y - x);
            }
        } else {
            for (((o, j), &x), &y) in out.iter_mut().zip(&self.joints).zip(a).zip(b) {
                *o = j.difference(x, y);
            }
        }
    }

    /// The per-joint step from `a` to `b`.
    pub fn difference(&self, a: &[f64], b: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.dim()];
        self.difference_into(a, b, &mut out);
        out
    }

    /// Squared distance between `a` and `b`.
    #[inline]
    pub fn distance_squared(&self, a: &[f64], b: &[f64]) -> f64 {
        if self.torus {
            return a
                .iter()
                .zip(b)
                .map(|(&x, &y)| {
                    let d = wrap_angle(y - x);
                    d * d
                })
                .sum();
        }
        self.joints
            .iter()
            .zip(a)
            .zip(b)
            .map(|((j, &x), &y)| {
                let d = j.difference(x, y);
                d * d
            })
            .sum()
    }

    /// Distance between `a` and `b`: `√Σ Δθi²` with wrapped differences on the circles.
    #[inline]
    pub fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        self.distance_squared(a, b).sqrt()
    }

    /// The point a fraction `t ∈ [0, 1]` of the way from `a` to `b` along the shortest path,
    /// into `out`. Wrapping joints come out canonical, in `[0, 2π)`.
    #[inline]
    pub fn interpolate_into(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        for (((o, j), &x), &y) in out.iter_mut().zip(&self.joints).zip(a).zip(b) {
            let v = x + t * j.difference(x, y);
            *o = match j {
                JointKind::Wrapping => wrap_angle_positive(v),
                JointKind::Limited { .. } => v,
            };
        }
    }

    /// The point a fraction `t` of the way from `a` to `b` along the shortest path.
    pub fn interpolate(&self, a: &[f64], b: &[f64], t: f64) -> Vec<f64> {
        let mut out = vec![0.0; self.dim()];
        self.interpolate_into(a, b, t, &mut out);
        out
    }

    /// The point a fraction `t` of the way from `a` to `b` along the shortest path, not wrapped:
    /// `a + t·Δ` with `Δ` the short-way [`difference`](Self::difference), so that the points
    /// of a motion from `a` run on continuously from `a`'s own values (through 2π, or below 0,
    /// where the motion crosses the seam) instead of jumping back into `[0, 2π)`.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::JointSpace;
    /// use std::f64::consts::TAU;
    /// let torus = JointSpace::torus(1);
    /// let q = torus.interpolate_continuous(&[0.1], &[TAU - 0.1], 0.75);
    /// assert!((q[0] + 0.05).abs() < 1e-12); // below 0, not near 2π
    /// ```
    pub fn interpolate_continuous(&self, a: &[f64], b: &[f64], t: f64) -> Vec<f64> {
        let mut out = vec![0.0; self.dim()];
        self.interpolate_continuous_into(a, b, t, &mut out);
        out
    }

    /// [`interpolate_continuous`](Self::interpolate_continuous) into `out`.
    #[inline]
    pub fn interpolate_continuous_into(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        for (((o, j), &x), &y) in out.iter_mut().zip(&self.joints).zip(a).zip(b) {
            *o = x + t * j.difference(x, y);
        }
    }

    /// `q` moved by whole turns on its wrapping joints to lie the short way from `prev`: each
    /// wrapping angle becomes `q[i] + 2πk` with `k` the integer for which the step from
    /// `prev[i]` is the short-way [`difference`](Self::difference) (in `[−π, π)`); limited
    /// joints are unchanged. The same joint angles, written so that a straight line from
    /// `prev` is the short-way motion: chained along a path, it *unwraps* the path.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::JointSpace;
    /// use std::f64::consts::TAU;
    /// let torus = JointSpace::torus(2);
    /// let q = torus.unwrap_near(&[6.2, 1.0], &[0.1, 1.2]);
    /// assert!((q[0] - (0.1 + TAU)).abs() < 1e-12); // on past 2π
    /// assert_eq!(q[1], 1.2);
    /// ```
    pub fn unwrap_near(&self, prev: &[f64], q: &[f64]) -> Vec<f64> {
        q.iter()
            .zip(prev)
            .zip(&self.joints)
            .map(|((&x, &p), j)| match j {
                JointKind::Wrapping => {
                    let target = p + j.difference(p, x);
                    let k = ((target - x) / TAU).round();
                    x + TAU * k
                }
                JointKind::Limited { .. } => x,
            })
            .collect()
    }

    /// `configs` unwrapped in place ([`unwrap_near`](Self::unwrap_near) from each one to the
    /// next): the first keeps its own values, each later one is the previous one plus the
    /// short-way step, so that consecutive configurations never differ by more than π on a
    /// joint and straight-line interpolation between them is the short-way motion.
    pub fn unwrap_path(&self, configs: &mut [Vec<f64>]) {
        for i in 1..configs.len() {
            let (done, rest) = configs.split_at_mut(i);
            rest[0] = self.unwrap_near(&done[i - 1], &rest[0]);
        }
    }

    /// `q` with every wrapping angle in `[0, 2π)`; limited joints unchanged.
    pub fn canonical(&self, q: &[f64]) -> Vec<f64> {
        let mut out = q.to_vec();
        self.canonicalize(&mut out);
        out
    }

    /// Puts every wrapping angle of `q` into `[0, 2π)`, in place.
    pub fn canonicalize(&self, q: &mut [f64]) {
        for (x, j) in q.iter_mut().zip(&self.joints) {
            if *j == JointKind::Wrapping {
                *x = wrap_angle_positive(*x);
            }
        }
    }

    /// Whether `q` has the right length, finite entries, and every limited joint within its
    /// limits.
    pub fn contains(&self, q: &[f64]) -> bool {
        q.len() == self.dim()
            && q.iter().zip(&self.joints).all(|(&x, j)| {
                x.is_finite()
                    && match *j {
                        JointKind::Wrapping => true,
                        JointKind::Limited { lo, hi } => (lo..=hi).contains(&x),
                    }
            })
    }

    /// A uniformly random configuration, into `out`: `[0, 2π)` on each circle, `[lo, hi]` on
    /// each interval.
    pub fn sample_into<R: Rng + ?Sized>(&self, rng: &mut R, out: &mut [f64]) {
        for (o, j) in out.iter_mut().zip(&self.joints) {
            let (lo, hi) = j.range();
            *o = lo + (hi - lo) * rng.random::<f64>();
        }
    }

    /// A uniformly random configuration.
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> Vec<f64> {
        let mut out = vec![0.0; self.dim()];
        self.sample_into(rng, &mut out);
        out
    }
}

#[cfg(test)]
mod wrap_tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// The library formulas the shortcuts must reproduce.
    fn wrap_angle_by_formula(x: f64) -> f64 {
        let mut r = x - TAU * ((x + PI) / TAU).floor();
        if r >= PI {
            r -= TAU;
        } else if r < -PI {
            r += TAU;
        }
        r
    }

    fn wrap_angle_positive_by_formula(x: f64) -> f64 {
        let mut r = x.rem_euclid(TAU);
        if r >= TAU {
            r -= TAU;
        }
        r
    }

    /// Angles where the shortcuts change branch or round: multiples of π and their neighbours
    /// one ulp either side, zeros, large and non-finite values.
    fn awkward() -> Vec<f64> {
        let mut v = vec![
            0.0,
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            1e300,
            -1e300,
            4.0e15,
            -4.0e15,
            4.5e15,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            1e-300,
            -1e-300,
        ];
        for k in -6..=6 {
            let c = f64::from(k) * PI;
            for x in [c, c.next_up(), c.next_down(), c.next_up().next_up()] {
                v.push(x);
            }
        }
        for x in [0.5f64, 1.0, 1.5, -0.5, -1.0, -1.5, 2.0, -2.0] {
            v.extend([x, x.next_up(), x.next_down()]);
        }
        v
    }

    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    #[test]
    fn the_wraps_floor_and_ceil_are_the_library_formulas_to_the_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut xs = awkward();
        // Integers and their neighbours, where floor and ceil change branch.
        for k in -6..=6 {
            let c = f64::from(k);
            xs.extend([c, c.next_up(), c.next_down()]);
        }
        for _ in 0..200_000 {
            xs.push(rng.random_range(-4.0 * TAU..4.0 * TAU));
            xs.push(rng.random_range(-1.0..1.0));
            xs.push(rng.random_range(-1e6..1e6));
            xs.push(rng.random_range(-100.0..100.0));
        }
        for x in xs {
            assert!(same(crate::floor(x), x.floor()), "floor({x:e})");
            assert!(same(crate::ceil(x), x.ceil()), "ceil({x:e})");
            assert!(
                same(wrap_angle(x), wrap_angle_by_formula(x)),
                "wrap_angle({x:e})"
            );
            assert!(
                same(wrap_angle_positive(x), wrap_angle_positive_by_formula(x)),
                "wrap_angle_positive({x:e})"
            );
        }
    }
}
