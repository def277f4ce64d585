//! Validity as a planner needs it: OMPL's state validity checker, one method.

/// Whether a configuration is valid, as a planner asks it (OMPL's `isValid`): one method, and
/// optionally per-link clearance lower bounds for certified motions.
///
/// Any closure `Fn(&[f64]) -> bool` (thread-safe) is a `Validity`, so a user plans with a plain
/// test, a learned model or a remote service over an arm's joint space: PRM, PRM*, lazy PRM and
/// RRT-Connect with discrete edges (`cspace_prm::PlanningSpace::new`). A validity that also
/// gives [`link_clearance_bounds`](Self::link_clearance_bounds) plans certified edges too.
///
/// A [`CollisionChecker`](crate::CollisionChecker) is the link-level checker that maps and the
/// broad phase need; planners take either (`cspace_prm::PlanningSpace` converts both).
///
/// # Example
/// ```
/// use cspace_collision::Validity;
/// // Valid while the first joint stays out of the band [1, 2] rad.
/// let band = |q: &[f64]| !(1.0..=2.0).contains(&q[0]);
/// assert!(band.is_valid(&[0.5, 3.0]));
/// assert!(!band.is_valid(&[1.5, 3.0]));
/// // A closure gives no clearance bounds: it cannot certify motions.
/// assert!(!band.link_clearance_bounds(&[0.5, 3.0], &mut [0.0; 2]));
/// ```
pub trait Validity: Send + Sync {
    /// Whether configuration `q` (one angle per joint, in the arm's convention) is valid.
    fn is_valid(&self, q: &[f64]) -> bool;

    /// Per-link clearance lower bounds at `q`, into `out` (one entry per link), and whether
    /// this validity gives them (`false` by default: then `out` means nothing, and certified
    /// edges are refused). It must answer the same for every `q`.
    ///
    /// `out[i]` bounds how far every point of link `i` (its capsule included) may move, while
    /// every other link moves as far as its own bound, before the configuration can become
    /// invalid: the distance from the link to the nearest obstacle and the nearest other link,
    /// or less. `0` where `q` is invalid; `+∞` where nothing can make it invalid. Certified
    /// motion takes its steps from these, with the arm's motion bounds (see `cspace_prm`'s
    /// `motion` docs), so a validity whose bounds are true lower bounds never accepts a motion
    /// through an invalid configuration.
    fn link_clearance_bounds(&self, q: &[f64], out: &mut [f64]) -> bool {
        let _ = (q, out);
        false
    }
}

impl<F> Validity for F
where
    F: Fn(&[f64]) -> bool + Send + Sync,
{
    fn is_valid(&self, q: &[f64]) -> bool {
        self(q)
    }
}
