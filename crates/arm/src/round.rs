//! [`floor`] and [`ceil`] without a call into the maths library, to the same bits as
//! [`f64::floor`] and [`f64::ceil`]: on the baseline x86-64 target those are library calls, and
//! below 2⁵² truncation is exact, so one compare finishes it. For the planners' innermost
//! arithmetic: this crate's angle wraps ([`wrap_angle`](crate::wrap_angle) beyond its shortcuts)
//! and the step count of every discrete edge `cspace-prm` checks.

/// `x.floor()` for every `x`, to the bit (NaN for NaN; tested with the wraps, `joint_space.rs`), truncating where that is exact (below
/// 2⁵² every integer is exact and `as i64` truncates towards zero; an integer, −0.0 included,
/// is its own floor).
///
/// ```
/// assert_eq!(cspace_arm::floor(-2.5), -3.0);
/// assert_eq!(cspace_arm::floor(7.0), 7.0);
/// ```
#[inline(always)]
pub fn floor(x: f64) -> f64 {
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

/// `x.ceil()` for every `x`, to the bit (NaN for NaN): `−floor(−x)`, which IEEE negation makes
/// exact (the ceiling of a number in (−1, 0] is −0.0, as `f64::ceil` gives).
///
/// ```
/// assert_eq!(cspace_arm::ceil(2.1), 3.0);
/// assert!(cspace_arm::ceil(-0.5).is_sign_negative());
/// ```
#[inline(always)]
pub fn ceil(x: f64) -> f64 {
    -floor(-x)
}
