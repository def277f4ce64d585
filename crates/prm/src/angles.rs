//! `ceil` without a call into the maths library, to the same bits, for the step counts of
//! discrete edges (one per edge checked). On the baseline x86-64 target `f64::ceil` is a
//! library call; below 2⁵² truncation is exact and one compare finishes it. The joint-space
//! arithmetic (`cspace_arm::wrap_angle` and the `JointSpace` methods over it) takes the same
//! kind of shortcut in its own crate.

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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn ceil_is_the_library_s_to_the_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut xs = vec![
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
            -0.5,
            0.5,
        ];
        for k in -6..=6 {
            let c = f64::from(k);
            xs.extend([c, c.next_up(), c.next_down()]);
        }
        for _ in 0..200_000 {
            xs.push(rng.random_range(-100.0..100.0));
            xs.push(rng.random_range(-1.0..1.0));
        }
        for x in xs {
            let (got, want) = (ceil(x), x.ceil());
            assert!(
                got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                "ceil({x:e})"
            );
        }
    }
}
