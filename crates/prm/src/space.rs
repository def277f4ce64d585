//! What planners plan over: an arm's joint space and what decides validity in it.

use cspace_arm::PlanarArm;
use cspace_collision::{CollisionChecker, Validity};

/// What decides validity: a collision checker, or a user's [`Validity`].
#[derive(Clone, Copy)]
pub(crate) enum Source<'a> {
    /// A link-level collision checker (its world's arm).
    Checker(&'a dyn CollisionChecker),
    /// A user's validity test.
    Validity(&'a dyn Validity),
}

/// The joint space of an arm and what decides validity in it: what every planner of this crate
/// plans over (OMPL's space information: the state space and its validity checker).
///
/// It converts from any collision checker (`&Exact`, `&dyn CollisionChecker`: its world's arm,
/// every capability of the checker), so planners are called with `&checker`; or it is made from
/// an arm and a [`Validity`] ([`PlanningSpace::new`]), a closure `Fn(&[f64]) -> bool` for
/// instance: PRM, PRM*, lazy PRM and RRT-Connect then plan with discrete edges, and with
/// certified edges when the validity gives clearance lower bounds
/// ([`Validity::link_clearance_bounds`]).
///
/// # Example
/// ```
/// use cspace_arm::PlanarArm;
/// use cspace_prm::{EdgeMode, Goal, PlanRequest, PlanningSpace, plan};
/// use nalgebra::Point2;
///
/// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![0.5, 0.5])?;
/// // No obstacles, but the first joint must stay out of [2, 3] rad.
/// let band = |q: &[f64]| !(2.0..=3.0).contains(&cspace_arm::wrap_angle_positive(q[0]));
/// let space = PlanningSpace::new(&arm, &band);
/// let request = PlanRequest::new("rrt-connect".parse()?).with_edges(EdgeMode::discrete());
/// let plan = plan(space, &[1.5, 0.0], &Goal::Config(vec![3.5, 0.0]), &request)?;
/// // The short way (through the band) is closed: the path goes round the other way.
/// assert!(plan.path.length > 2.0 * std::f64::consts::PI - 2.5);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy)]
pub struct PlanningSpace<'a> {
    pub(crate) arm: &'a PlanarArm,
    pub(crate) source: Source<'a>,
}

impl<'a> PlanningSpace<'a> {
    /// The joint space of `arm` with `validity` deciding which configurations are valid (a
    /// closure `Fn(&[f64]) -> bool`, or a type implementing [`Validity`]).
    pub fn new(arm: &'a PlanarArm, validity: &'a dyn Validity) -> Self {
        Self {
            arm,
            source: Source::Validity(validity),
        }
    }

    /// The arm.
    pub fn arm(&self) -> &'a PlanarArm {
        self.arm
    }

    /// The collision checker, when the space was made from one.
    pub fn checker(&self) -> Option<&'a dyn CollisionChecker> {
        match self.source {
            Source::Checker(c) => Some(c),
            Source::Validity(_) => None,
        }
    }

    /// Whether `q` is valid: the checker finds no collision, or the validity accepts it.
    pub fn is_valid(&self, q: &[f64]) -> bool {
        match self.source {
            Source::Checker(c) => !c.collides(q),
            Source::Validity(v) => v.is_valid(q),
        }
    }

    /// A name for messages: the checker's, or `"the validity test"`.
    pub(crate) fn name(&self) -> String {
        match self.source {
            Source::Checker(c) => c.name().to_string(),
            Source::Validity(_) => "the validity test".to_string(),
        }
    }
}

impl<'a, C: CollisionChecker + 'a> From<&'a C> for PlanningSpace<'a> {
    /// The joint space of the checker's arm, validity by the checker.
    fn from(checker: &'a C) -> Self {
        Self {
            arm: checker.world().arm(),
            source: Source::Checker(checker),
        }
    }
}

impl<'a> From<&'a dyn CollisionChecker> for PlanningSpace<'a> {
    /// The joint space of the checker's arm, validity by the checker.
    fn from(checker: &'a dyn CollisionChecker) -> Self {
        Self {
            arm: checker.world().arm(),
            source: Source::Checker(checker),
        }
    }
}

impl std::fmt::Debug for PlanningSpace<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlanningSpace")
            .field("arm", self.arm)
            .field("validity", &self.name())
            .finish()
    }
}
