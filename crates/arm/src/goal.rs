//! Where a query wants the arm to end: a configuration, or any configuration that puts the end
//! effector at a point. It lives with the arm (below the scene files and the planners, which
//! both use it).

use nalgebra::Point2;

/// How a goal given as an end-effector point becomes goal configurations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GoalRegion {
    /// Largest end-effector error accepted, in metres.
    pub tolerance: f64,
    /// Random starts of the numerical IK (arms other than 2-link).
    pub attempts: usize,
    /// Seed of the random starts.
    pub seed: u64,
    /// Iterations per IK start.
    pub max_iterations: usize,
}

impl Default for GoalRegion {
    fn default() -> Self {
        Self {
            tolerance: 1e-6,
            attempts: 64,
            seed: 0,
            max_iterations: 200,
        }
    }
}

/// Where a query wants the arm to end: the one goal type of every planner, the scene files, the
/// command line and the explorer.
///
/// # Example
/// ```
/// use cspace_arm::Goal;
/// use nalgebra::Point2;
/// let goal = Goal::point(Point2::new(0.3, 0.6)).with_seed(7);
/// assert!(matches!(goal, Goal::Point { region, .. } if region.seed == 7));
/// assert_eq!(Goal::Config(vec![1.0, 2.0]).with_seed(7), Goal::Config(vec![1.0, 2.0]));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum Goal {
    /// A configuration, one angle per joint in the arm's convention.
    Config(Vec<f64>),
    /// Any configuration that puts the end effector within `region.tolerance` of `target`.
    Point {
        /// The point, in world coordinates.
        target: Point2<f64>,
        /// The tolerance and the inverse-kinematics search.
        region: GoalRegion,
    },
}

impl Goal {
    /// The goal "end effector at `target`", with the default [`GoalRegion`].
    pub fn point(target: Point2<f64>) -> Self {
        Goal::Point {
            target,
            region: GoalRegion::default(),
        }
    }

    /// The same goal with the inverse-kinematics search seeded by `seed` (a configuration goal
    /// is unchanged).
    pub fn with_seed(self, seed: u64) -> Self {
        match self {
            Goal::Point { target, region } => Goal::Point {
                target,
                region: GoalRegion { seed, ..region },
            },
            config => config,
        }
    }
}
