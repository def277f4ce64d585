//! The joint-space arithmetic of the planners' inner loops ([`JointSpace::difference_into`],
//! [`JointSpace::interpolate_into`], [`JointSpace::distance`]) without calls into the maths
//! library, to the same bits.
//!
//! [`cspace_arm::wrap_angle`] takes a `floor` and [`cspace_arm::wrap_angle_positive`] a
//! remainder (`fmod`); on the baseline x86-64 target both are library calls, of tens of
//! instructions each, and a tree extension or an edge of a 7-joint arm makes a dozen of them.
//! The angles of these loops are never far from the canonical range (tree nodes and samples are
//! in `[0, 2π)`, their differences in `(−2π, 2π)`), where `floor` is one truncation and the
//! remainder one subtraction, both exact: the functions here take those shortcuts and fall
//! back to the library for anything else, so every result is the library's to the last bit
//! (tested on random and boundary angles).

use cspace_arm::{JointKind, JointSpace};
use std::f64::consts::{PI, TAU};

/// `x.floor()` for every finite or non-finite `x`, truncating where that is exact.
#[inline(always)]
pub(crate) fn floor(x: f64) -> f64 {
    // Below 2⁵² every integer is exact and `as i64` truncates towards zero; an integer
    // (-0.0 included) is its own floor.
    if x.abs() < 4.0e15 {
        let t = x as i64 as f64;
        if t > x {
            t - 1.0
        } else if t == x {
            x
        } else {
            t
        }
    } else {
        x.floor()
    }
}

/// `x.ceil()` for every `x`, truncating where that is exact (for step counts).
#[inline(always)]
pub(crate) fn ceil(x: f64) -> f64 {
    if x.abs() < 4.0e15 {
        let t = x as i64 as f64;
        if t < x {
            t + 1.0
        } else if t == x {
            x
        } else if t == 0.0 {
            // The ceiling of a number in (−1, 0) is −0.0; truncation gives +0.0.
            -0.0
        } else {
            t
        }
    } else {
        x.ceil()
    }
}

/// [`cspace_arm::wrap_angle`], to the same bits.
#[inline(always)]
pub(crate) fn wrap_angle(x: f64) -> f64 {
    // The library computes `x − 2π·⌊(x + π)/2π⌋`. For `s = x + π` in [−2π, 4π) the floor is
    // −1, 0 or 1 by comparing `s` itself with 0 and 2π, without the division: the rounded
    // quotient is below 1 for every double `s` below 2π (the largest, 2π − 2⁻⁵⁰, divides to
    // 1 − 2⁻⁵²·⁶, which rounds below 1), below 2 for every `s` below 4π, and negative for
    // negative `s`; the product and difference are then the library's operations.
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
    if r >= PI {
        r -= TAU;
    } else if r < -PI {
        r += TAU;
    }
    r
}

/// [`cspace_arm::wrap_angle_positive`], to the same bits.
#[inline(always)]
pub(crate) fn wrap_angle_positive(x: f64) -> f64 {
    // `x.rem_euclid(2π)`: the remainder is exact, so on [0, 2π) it is `x`, on [2π, 4π) it is
    // `x − 2π` (exact: Sterbenz), on (−2π, 0) it is `x`, made positive by adding 2π.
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

/// The per-joint kinds of a joint space, for the inner loops.
#[derive(Clone, Debug)]
pub(crate) struct Joints {
    kinds: Vec<JointKind>,
    /// Every joint wraps (the torus): no per-joint test.
    torus: bool,
}

impl Joints {
    pub(crate) fn new(space: &JointSpace) -> Self {
        let kinds = space.joints().to_vec();
        let torus = kinds.iter().all(|k| *k == JointKind::Wrapping);
        Self { kinds, torus }
    }

    /// [`JointSpace::difference_into`], to the same bits.
    #[inline]
    pub(crate) fn difference_into(&self, a: &[f64], b: &[f64], out: &mut [f64]) {
        if self.torus {
            for ((o, &x), &y) in out.iter_mut().zip(a).zip(b) {
                *o = wrap_angle(y - x);
            }
        } else {
            for (((o, j), &x), &y) in out.iter_mut().zip(&self.kinds).zip(a).zip(b) {
                *o = match j {
                    JointKind::Wrapping => wrap_angle(y - x),
                    JointKind::Limited { .. } => y - x,
                };
            }
        }
    }

    /// [`JointSpace::distance`], to the same bits.
    #[inline]
    pub(crate) fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        let mut s = 0.0;
        for ((j, &x), &y) in self.kinds.iter().zip(a).zip(b) {
            let d = match j {
                JointKind::Wrapping => wrap_angle(y - x),
                JointKind::Limited { .. } => y - x,
            };
            s += d * d;
        }
        s.sqrt()
    }

    /// [`JointSpace::interpolate_into`], to the same bits.
    #[inline]
    pub(crate) fn interpolate_into(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        for (((o, j), &x), &y) in out.iter_mut().zip(&self.kinds).zip(a).zip(b) {
            *o = match j {
                JointKind::Wrapping => wrap_angle_positive(x + t * wrap_angle(y - x)),
                JointKind::Limited { .. } => x + t * (y - x),
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Angles where the shortcuts change branch or round: the range ends and their neighbours
    /// one ulp either side, multiples of π, zeros, large and non-finite values.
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
    fn floor_ceil_and_wraps_are_the_library_s_to_the_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut xs = awkward();
        for _ in 0..200_000 {
            xs.push(rng.random_range(-4.0 * TAU..4.0 * TAU));
            xs.push(rng.random_range(-1.0..1.0));
        }
        for x in xs {
            assert!(same(floor(x), x.floor()), "floor({x:e})");
            assert!(same(ceil(x), x.ceil()), "ceil({x:e})");
            assert!(
                same(wrap_angle(x), cspace_arm::wrap_angle(x)),
                "wrap_angle({x:e})"
            );
            assert!(
                same(wrap_angle_positive(x), cspace_arm::wrap_angle_positive(x)),
                "wrap_angle_positive({x:e})"
            );
        }
    }

    #[test]
    fn joint_arithmetic_is_the_joint_space_s_to_the_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        let spaces = [
            JointSpace::torus(7),
            JointSpace::new(vec![
                JointKind::Wrapping,
                JointKind::Limited { lo: -1.0, hi: 2.0 },
                JointKind::Wrapping,
            ]),
        ];
        for space in spaces {
            let joints = Joints::new(&space);
            let d = space.dim();
            let (mut a, mut b) = (vec![0.0; d], vec![0.0; d]);
            let (mut want, mut got) = (vec![0.0; d], vec![0.0; d]);
            let awkward = awkward();
            for i in 0..50_000 {
                // Samples of the space, and now and then arbitrary angles (a caller's own).
                space.sample_into(&mut rng, &mut a);
                space.sample_into(&mut rng, &mut b);
                if i % 7 == 0 {
                    for x in a.iter_mut() {
                        *x = rng.random_range(-20.0..20.0);
                    }
                    b[0] = awkward[i % awkward.len()];
                }
                let t = if i % 5 == 0 { 1.0 } else { rng.random::<f64>() };
                space.difference_into(&a, &b, &mut want);
                joints.difference_into(&a, &b, &mut got);
                assert!(
                    want.iter().zip(&got).all(|(x, y)| same(*x, *y)),
                    "{a:?} {b:?}"
                );
                space.interpolate_into(&a, &b, t, &mut want);
                joints.interpolate_into(&a, &b, t, &mut got);
                assert!(
                    want.iter().zip(&got).all(|(x, y)| same(*x, *y)),
                    "{a:?} {b:?} {t}"
                );
                assert!(same(space.distance(&a, &b), joints.distance(&a, &b)));
            }
        }
    }
}
