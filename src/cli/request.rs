//! The checks of a planning request that `plan` and `bench plan` share: the same bounds and
//! the same messages for the same flags. (One place, to move into the planning library's
//! request type when it has one.)

use super::error::{CliResult, bad_input};
use cspace_collision::CollisionChecker;
use cspace_prm::{EdgeMode, MotionValidator};
use std::time::Duration;

/// The longest `--time-limit`, in seconds (about 116 days).
pub const MAX_TIME_LIMIT: f64 = 1e7;

/// A number for a message: as written when it is of everyday size, in exponent form otherwise
/// (`1e300`, not three hundred digits).
pub fn fmt_number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e7).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// `--time-limit` in seconds: above 0 and at most [`MAX_TIME_LIMIT`].
pub fn time_limit(seconds: f64) -> CliResult<Duration> {
    if seconds.is_finite() && seconds > 0.0 && seconds <= MAX_TIME_LIMIT {
        Ok(Duration::from_secs_f64(seconds))
    } else {
        Err(bad_input(format!(
            "--time-limit {}: a number of seconds above 0 (at most {MAX_TIME_LIMIT:e})",
            fmt_number(seconds)
        )))
    }
}

/// The edge mode checked against the scene's arm as the planners will check it (a discrete
/// step within [`EdgeMode::MAX_RESOLUTION`] and fine enough for at most
/// [`cspace_prm::MAX_DISCRETE_STEPS`] steps along the arm's longest edge; a checker that can
/// certify for certified edges), so that a bad step is refused up front, naming `--resolution`.
pub fn edges(checker: &dyn CollisionChecker, mode: EdgeMode) -> CliResult<EdgeMode> {
    MotionValidator::new(checker, mode).map_err(|e| bad_input(format!("--resolution: {e}")))?;
    Ok(mode)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_messages_stay_short() {
        assert_eq!(fmt_number(2.5), "2.5");
        assert_eq!(fmt_number(1e300), "1e300");
        assert_eq!(fmt_number(-1e-9), "-1e-9");
        let text = time_limit(1e300).expect_err("too long").to_string();
        assert!(text.len() < 100 && text.contains("1e300"), "{text}");
        assert!(time_limit(MAX_TIME_LIMIT).is_ok());
        assert!(time_limit(0.0).is_err() && time_limit(f64::NAN).is_err());
    }
}
