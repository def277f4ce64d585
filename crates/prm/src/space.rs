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

/// [`cspace_arm::wrap_angle`] to the bit, its turn count chosen without a branch where the
/// shortcut applies (`x + π` in `[−2π, 4π)`: always, for differences of canonical angles):
/// the turn is `1` at or past `2π`, `−1` below `0`, else `0`, as the shortcut's cascade of
/// ranges picks it, and `x − 2π·k` is the same operation; the rest takes the library
/// function. The cascade's branches depend on where the random angles of a planner's
/// extensions fall, and so mispredict often; a comparison turned into a number does not.
#[inline(always)]
pub(crate) fn wrap_angle_unbranched(x: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let s = x + PI;
    if !(-TAU..2.0 * TAU).contains(&s) {
        return cspace_arm::wrap_angle(x);
    }
    let k = f64::from(u8::from(s >= TAU)) - f64::from(u8::from(s < 0.0));
    let mut r = x - TAU * k;
    // Rounding can land exactly on the excluded end (or a hair past either end): rare, and
    // so well predicted.
    if r >= PI {
        r -= TAU;
    } else if r < -PI {
        r += TAU;
    }
    r
}

/// [`cspace_arm::wrap_angle_positive`] to the bit, without a branch on where `x` lies in
/// `(−2π, 4π)` (the shortcut's ranges): `x − 2π·k` with `k` `1` at or past `2π`, `−1` below
/// `0`, else `0` (`x − (−2π)` is `x + 2π` exactly, and `x − 0` is `x`, a negative zero
/// included); the rest takes the library function.
#[inline(always)]
pub(crate) fn wrap_angle_positive_unbranched(x: f64) -> f64 {
    use std::f64::consts::TAU;
    if !(x > -TAU && x < 2.0 * TAU) {
        return cspace_arm::wrap_angle_positive(x);
    }
    let k = f64::from(u8::from(x >= TAU)) - f64::from(u8::from(x < 0.0));
    let mut r = x - TAU * k;
    if r >= TAU {
        r -= TAU;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::{PI, TAU};

    #[test]
    fn the_unbranched_wraps_are_the_arm_crate_s_to_the_bit() {
        // Every multiple of π from −6π to 6π and its neighbours a few ulps either side, zeros,
        // huge and non-finite values, and random angles over several turns.
        let mut xs = vec![
            0.0,
            -0.0,
            1e-300,
            -1e-300,
            1e300,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        for k in -12..=12 {
            let m = f64::from(k) * PI;
            let mut up = m;
            let mut down = m;
            xs.push(m);
            for _ in 0..4 {
                up = up.next_up();
                down = down.next_down();
                xs.extend([up, down]);
            }
        }
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        xs.extend((0..200_000).map(|_| rng.random_range(-4.0 * TAU..4.0 * TAU)));
        for x in xs {
            assert_eq!(
                wrap_angle_unbranched(x).to_bits(),
                cspace_arm::wrap_angle(x).to_bits(),
                "wrap_angle({x:e})"
            );
            assert_eq!(
                wrap_angle_positive_unbranched(x).to_bits(),
                cspace_arm::wrap_angle_positive(x).to_bits(),
                "wrap_angle_positive({x:e})"
            );
        }
    }
}
