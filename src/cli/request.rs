//! The checks of a planning request that `plan` and `bench plan` share beyond the request's own
//! [`PlanRequest::validate`] (the time limit as a duration, and the edge mode against the
//! scene's arm), and planning errors as the command line reports them.

use super::error::{CliError, CliResult, bad_input};
use cspace_collision::CollisionChecker;
use cspace_prm::{EdgeMode, MotionValidator, PlanError, PlanRequest};
use std::time::Duration;

/// `--time-limit` in seconds, checked as the planning request checks it (above 0, at most
/// [`PlanRequest::MAX_TIME_LIMIT`]).
pub fn time_limit(seconds: f64) -> CliResult<Duration> {
    PlanRequest::default()
        .with_time_limit(seconds)
        .validate()
        .map_err(request_error)?;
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

/// A request's bad field as the command line names it: `--grid-resolution 1: must be at least 2
/// and at most 4096 (…)`; any other planning error as [`plan_error`] reports it.
pub fn request_error(e: PlanError) -> CliError {
    match e {
        PlanError::BadParameter { name, value, rule } => {
            bad_input(format!("--{} {value}: {rule}", name.replace('_', "-")))
        }
        e => plan_error(e, "parameters"),
    }
}

/// A planning error as the CLI reports it: the user's (exit 2) or a failure (exit 1).
pub fn plan_error(e: PlanError, context: &str) -> CliError {
    let user = matches!(
        e,
        PlanError::InCollision { .. }
            | PlanError::WrongDimension { .. }
            | PlanError::BadConfiguration { .. }
            | PlanError::BadParameter { .. }
            | PlanError::GoalUnreachable { .. }
            | PlanError::FingerprintMismatch { .. }
            | PlanError::SpaceMismatch { .. }
            | PlanError::CorruptRoadmap { .. }
    );
    let err = anyhow::anyhow!("{context}: {e}");
    if user {
        CliError::BadInput(err)
    } else {
        CliError::Failed(err)
    }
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
