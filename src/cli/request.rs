//! The checks of a planning request that `plan` and `bench plan` share beyond the request's own
//! [`PlanRequest::validate`]: the time limit as a duration, and the edge mode against the
//! scene's arm.

use super::error::{CliResult, bad_input};
use cspace_collision::CollisionChecker;
use cspace_prm::{EdgeMode, MotionValidator, PlanRequest};
use std::time::Duration;

/// `--time-limit` in seconds, checked as the planning request checks it (above 0, at most
/// [`PlanRequest::MAX_TIME_LIMIT`]).
pub fn time_limit(seconds: f64) -> CliResult<Duration> {
    PlanRequest::default()
        .with_time_limit(seconds)
        .validate()
        .map_err(super::plan::request_error)?;
    Ok(Duration::from_secs_f64(seconds))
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
    fn time_limits_are_checked_with_short_numbers_in_messages() {
        let text = time_limit(1e300).expect_err("too long").to_string();
        assert!(text.len() < 100 && text.contains("1e300"), "{text}");
        assert!(text.contains("--time-limit"), "{text}");
        assert!(time_limit(PlanRequest::MAX_TIME_LIMIT).is_ok());
        assert!(time_limit(0.0).is_err() && time_limit(f64::NAN).is_err());
    }
}
