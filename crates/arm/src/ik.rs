//! Analytic inverse kinematics of 2-link arms.

use crate::{AngleConvention, ArmError, JointKind, PlanarArm, wrap_angle_positive};
use nalgebra::Point2;
use std::f64::consts::TAU;

/// Which of the two elbow solutions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Elbow {
    /// The elbow lies to the left of the line from the base to the target (counter-clockwise
    /// side): the relative elbow angle is `≤ 0`. For a target to the right of the base, the elbow
    /// is above.
    Up,
    /// The elbow lies to the right of the line from the base to the target: the relative elbow
    /// angle is `≥ 0`.
    Down,
}

/// One inverse-kinematics solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkSolution {
    /// Which elbow.
    pub elbow: Elbow,
    /// Joint angles in the arm's own convention; wrapping joints canonical in `[0, 2π)`, limited
    /// joints inside their limits.
    pub angles: [f64; 2],
}

impl PlanarArm {
    /// Every configuration of a 2-link arm that puts the end effector at `target`: two elbow
    /// solutions inside the reachable annulus, one on its boundary (the arm straight or folded),
    /// none outside it. Solutions outside the joint limits are left out.
    ///
    /// Fails only when the arm does not have exactly 2 links.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::PlanarArm;
    /// use nalgebra::Point2;
    /// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0])?;
    /// let target = Point2::new(1.0, 1.0);
    /// let sols = arm.inverse_kinematics(target)?;
    /// assert_eq!(sols.len(), 2);
    /// for s in &sols {
    ///     assert!((arm.end_effector(&s.angles)? - target).norm() < 1e-12);
    /// }
    /// assert!(arm.inverse_kinematics(Point2::new(3.0, 0.0))?.is_empty());
    /// # Ok::<(), cspace_arm::ArmError>(())
    /// ```
    pub fn inverse_kinematics(&self, target: Point2<f64>) -> Result<Vec<IkSolution>, ArmError> {
        if self.dof() != 2 {
            return Err(ArmError::IkNeedsTwoLinks { dof: self.dof() });
        }
        let (l1, l2) = (self.links()[0], self.links()[1]);
        let d = target - self.base();
        let r2 = d.norm_squared();
        if !r2.is_finite() {
            return Ok(Vec::new());
        }
        let c = (r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
        // A hair of tolerance so that points on the boundary circles (straight or folded arm)
        // are not lost to rounding.
        const EPS: f64 = 1e-12;
        if !(-1.0 - EPS..=1.0 + EPS).contains(&c) {
            return Ok(Vec::new());
        }
        let elbow = c.clamp(-1.0, 1.0).acos();
        let mut out = Vec::with_capacity(2);
        let candidates: &[(Elbow, f64)] = if elbow == 0.0 || elbow == std::f64::consts::PI {
            &[(Elbow::Up, 1.0)]
        } else {
            &[(Elbow::Up, -1.0), (Elbow::Down, 1.0)]
        };
        for &(which, sign) in candidates {
            let t2 = sign * elbow;
            let t1 = d.y.atan2(d.x) - (l2 * t2.sin()).atan2(l1 + l2 * t2.cos());
            let raw = match self.convention() {
                AngleConvention::Relative => [t1, t2],
                AngleConvention::Absolute => [t1, t1 + t2],
            };
            if let Some(angles) = self.place_in_range(raw) {
                out.push(IkSolution {
                    elbow: which,
                    angles,
                });
            }
        }
        Ok(out)
    }

    /// Moves each angle by whole turns into its joint's range: `[0, 2π)` for wrapping joints,
    /// `[lo, hi]` for limited ones (`None` when no turn fits).
    fn place_in_range(&self, raw: [f64; 2]) -> Option<[f64; 2]> {
        let space = self.joint_space();
        let mut out = [0.0; 2];
        for (i, (&x, j)) in raw.iter().zip(space.joints()).enumerate() {
            out[i] = match *j {
                JointKind::Wrapping => wrap_angle_positive(x),
                JointKind::Limited { lo, hi } => {
                    let k = ((lo - x) / TAU).ceil();
                    let v = x + k * TAU;
                    if v <= hi + 1e-12 {
                        v.min(hi)
                    } else {
                        return None;
                    }
                }
            };
        }
        Some(out)
    }
}
