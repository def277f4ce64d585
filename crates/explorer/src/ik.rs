//! Moving the arm's end effector to a point: the analytic 2-link solution with an elbow choice,
//! damped least squares for longer arms.

use cspace_arm::{AngleConvention, Elbow, JointKind, PlanarArm, wrap_angle_positive};
use nalgebra::{Matrix2, Point2, Vector2};

/// The configuration that puts `arm`'s end effector at `target` (or as near as it can), starting
/// from `q`.
///
/// A 2-link arm takes the analytic solution with the asked `elbow` (the other one when the asked
/// one is outside the joint limits); a target out of reach is pulled onto the reachable annulus
/// first. A longer arm takes up to `iterations` damped-least-squares steps from `q`
/// (`Δq = Jᵀ(JJᵀ + λ²I)⁻¹ e`), which move smoothly from the current pose.
///
/// # Example
/// ```
/// use cspace_arm::{Elbow, PlanarArm};
/// use cspace_explorer::ik::reach_towards;
/// use nalgebra::Point2;
/// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0, 1.0])?;
/// let target = Point2::new(1.5, 1.0);
/// let q = reach_towards(&arm, &[0.1, 0.2, 0.3], target, Elbow::Up, 100);
/// assert!((arm.end_effector(&q)? - target).norm() < 1e-6);
/// # Ok::<(), cspace_arm::ArmError>(())
/// ```
pub fn reach_towards(
    arm: &PlanarArm,
    q: &[f64],
    target: Point2<f64>,
    elbow: Elbow,
    iterations: usize,
) -> Vec<f64> {
    if arm.dof() == 2 {
        let target = onto_annulus(arm, target);
        if let Ok(sols) = arm.inverse_kinematics(target)
            && let Some(best) = sols
                .iter()
                .find(|s| s.elbow == elbow || sols.len() == 1)
                .or(sols.first())
        {
            return best.angles.to_vec();
        }
        return q.to_vec();
    }
    damped_least_squares(arm, q, target, iterations)
}

/// Pulls `target` onto the annulus a 2-link arm can reach.
fn onto_annulus(arm: &PlanarArm, target: Point2<f64>) -> Point2<f64> {
    let links = arm.links();
    let outer = links.iter().sum::<f64>();
    let inner = (links[0] - links[1]).abs();
    let d = target - arm.base();
    let r = d.norm();
    if r < 1e-12 {
        return arm.base() + Vector2::new(inner.max(1e-9), 0.0);
    }
    let clamped = r.clamp(inner + 1e-12, outer - 1e-12);
    arm.base() + d * (clamped / r)
}

/// Damped least squares towards `target` from `q`.
pub fn damped_least_squares(
    arm: &PlanarArm,
    q: &[f64],
    target: Point2<f64>,
    iterations: usize,
) -> Vec<f64> {
    let n = arm.dof();
    let mut q = q.to_vec();
    let lambda2 = (0.05 * arm.reach()).powi(2);
    let max_step = 0.3;
    let space = arm.joint_space();
    for _ in 0..iterations {
        let Ok(tip) = arm.end_effector(&q) else {
            break;
        };
        let e = target - tip;
        if e.norm() < 1e-10 {
            break;
        }
        let jac = jacobian(arm, &q);
        // J Jᵀ + λ² I, 2×2.
        let mut jjt = Matrix2::zeros();
        for c in &jac {
            jjt += c * c.transpose();
        }
        jjt += Matrix2::identity() * lambda2;
        let Some(inv) = jjt.try_inverse() else {
            break;
        };
        let y = inv * e;
        let mut dq: Vec<f64> = jac.iter().map(|c| c.dot(&y)).collect();
        let biggest = dq.iter().fold(0.0_f64, |m, d| m.max(d.abs()));
        if biggest > max_step {
            for d in &mut dq {
                *d *= max_step / biggest;
            }
        }
        for (i, d) in dq.iter().enumerate().take(n) {
            q[i] += d;
            q[i] = match space.joints()[i] {
                JointKind::Wrapping => wrap_angle_positive(q[i]),
                JointKind::Limited { lo, hi } => q[i].clamp(lo, hi),
            };
        }
    }
    q
}

/// The columns `∂tip/∂θi` of the end effector's Jacobian.
fn jacobian(arm: &PlanarArm, q: &[f64]) -> Vec<Vector2<f64>> {
    let poses: Vec<_> = arm.link_poses(q).collect();
    let Some(tip) = poses.last().map(|p| p.end) else {
        return Vec::new();
    };
    let perp = |v: Vector2<f64>| Vector2::new(-v.y, v.x);
    poses
        .iter()
        .map(|p| match arm.convention() {
            AngleConvention::Relative => perp(tip - p.start),
            AngleConvention::Absolute => perp(p.end - p.start),
        })
        .collect()
}
