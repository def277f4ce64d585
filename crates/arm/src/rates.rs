//! How fast the arm's joints may move: per-joint velocity and acceleration limits. They describe
//! the arm (a scene file gives them with it, `[arm] max_velocity` and `max_acceleration`), so
//! they live here, below the scene files and the trajectory planner that both use them.

use serde::{Deserialize, Serialize};

/// Per-joint velocity and acceleration limits of an arm, the motion a time parameterization
/// may ask of it.
///
/// # Example
/// ```
/// use cspace_arm::JointRateLimits;
/// let limits = JointRateLimits::defaults(2);
/// assert_eq!(limits.max_velocity, vec![1.0, 1.0]);
/// assert_eq!(limits.max_acceleration, vec![2.0, 2.0]);
/// assert!(JointRateLimits::allows(1e-6) && !JointRateLimits::allows(0.0));
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointRateLimits {
    /// Largest speed of each joint, rad/s.
    pub max_velocity: Vec<f64>,
    /// Largest acceleration of each joint, rad/s².
    pub max_acceleration: Vec<f64>,
}

impl JointRateLimits {
    /// The default joint speed limit: 1 rad/s.
    pub const DEFAULT_MAX_VELOCITY: f64 = 1.0;
    /// The default joint acceleration limit: 2 rad/s².
    pub const DEFAULT_MAX_ACCELERATION: f64 = 2.0;
    /// The smallest limit allowed (rad/s, rad/s²).
    pub const MIN_LIMIT: f64 = 1e-6;
    /// The largest limit allowed (rad/s, rad/s²).
    pub const MAX_LIMIT: f64 = 1e6;

    /// The same limits for all `dof` joints.
    pub fn uniform(dof: usize, max_velocity: f64, max_acceleration: f64) -> Self {
        Self {
            max_velocity: vec![max_velocity; dof],
            max_acceleration: vec![max_acceleration; dof],
        }
    }

    /// The default limits for `dof` joints.
    pub fn defaults(dof: usize) -> Self {
        Self::uniform(
            dof,
            Self::DEFAULT_MAX_VELOCITY,
            Self::DEFAULT_MAX_ACCELERATION,
        )
    }

    /// Whether `limit` is an allowed limit: a finite number from [`Self::MIN_LIMIT`] to
    /// [`Self::MAX_LIMIT`] (the rule every joint's velocity and acceleration limit obeys).
    pub fn allows(limit: f64) -> bool {
        limit.is_finite() && (Self::MIN_LIMIT..=Self::MAX_LIMIT).contains(&limit)
    }
}
