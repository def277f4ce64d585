//! The arm's configuration: setting joints (by slider, typed text, keys, the C-space pane,
//! dragging the end effector) and what the arm touches there.

use super::Explorer;
use super::status::Cause;
use cspace_arm::{DampedLeastSquares, Elbow, JointKind, wrap_angle_positive};
use cspace_collision::{Hit, TreeCircle};
use cspace_scene::Scene;
use nalgebra::Point2;

impl Explorer {
    /// Whether each link of the arm at the current configuration touches something, by the
    /// back end the panes show ([`shown`](Self::shown)).
    pub fn link_collisions(&self) -> Vec<bool> {
        let mut out = vec![false; self.scene().arm.dof()];
        for c in self.shown().checker().report(&self.q).contacts {
            if let Some(x) = out.get_mut(c.link) {
                *x = true;
            }
            if let Hit::Link(other) = c.with
                && let Some(x) = out.get_mut(other)
            {
                *x = true;
            }
        }
        out
    }

    /// Whether the current configuration collides, by the back end the panes show
    /// ([`shown`](Self::shown)).
    pub fn collides(&self) -> bool {
        self.shown().checker().collides(&self.q)
    }

    /// The joints and end effector of the arm at the current configuration, base first.
    pub fn joint_positions(&self) -> Vec<Point2<f64>> {
        self.scene()
            .arm
            .joint_positions(&self.q)
            .unwrap_or_default()
    }

    /// The end effector at the current configuration.
    pub fn end_effector(&self) -> Point2<f64> {
        let arm = &self.scene().arm;
        arm.end_effector(&self.q).unwrap_or(arm.base())
    }

    /// The collision-tree circles of every link at level [`MapSettings::tree_depth`], hit
    /// circles marked; empty when the overlay is off.
    pub fn tree_circles(&self) -> Vec<TreeCircle> {
        let Some(level) = self.maps.tree_depth else {
            return Vec::new();
        };
        let tree = crate::maps::tree_at(self.scene().world(), level);
        self.scene()
            .arm
            .link_poses(&self.q)
            .flat_map(|l| tree.circles(l.start, l.end, level))
            .collect()
    }

    /// Sets joint `i` to `angle` (wrapped into `[0, 2π)` or clamped to the joint's limits).
    pub fn set_joint(&mut self, i: usize, angle: f64) {
        let space = self.scene().arm.joint_space();
        if let (Some(kind), true) = (space.joints().get(i), angle.is_finite()) {
            self.q[i] = match *kind {
                JointKind::Wrapping => wrap_angle_positive(angle),
                JointKind::Limited { lo, hi } => angle.clamp(lo, hi),
            };
        }
    }

    /// Sets the whole configuration (ignored unless it has one finite angle per joint).
    pub fn set_configuration(&mut self, q: &[f64]) {
        if q.len() == self.q.len() && q.iter().all(|x| x.is_finite()) {
            for (i, &x) in q.iter().enumerate() {
                self.set_joint(i, x);
            }
        }
    }

    /// Sets joint `i` from typed `text`: radians or a multiple of π as the command line
    /// reads them (`1.2`, `pi/2`, `-3pi/4`, see [`cspace_arm::parse_angle`]). A wrapping joint
    /// takes the angle modulo 2π (`7` is 0.717); a limited one is clamped to its limits, and
    /// the status line says so. Text that is no angle is refused with a message, the joint
    /// unmoved. Returns whether the joint was set.
    pub fn type_joint(&mut self, i: usize, text: &str) -> bool {
        let space = self.scene().arm.joint_space();
        let Some(&kind) = space.joints().get(i) else {
            return false;
        };
        let angle = match cspace_arm::parse_angle(text) {
            Ok(a) => a,
            Err(e) => {
                self.say(format!("θ{}: {e}; not changed", i + 1), Cause::Plain);
                return false;
            }
        };
        self.set_joint(i, angle);
        let set = self.q[i];
        match kind {
            JointKind::Limited { lo, hi } if angle != set => self.say(
                format!(
                    "θ{}: {angle:.3} rad is outside the joint's limits [{lo:.3}, {hi:.3}]: set to \
                     {set:.3}",
                    i + 1
                ),
                Cause::Plain,
            ),
            JointKind::Wrapping if (angle - set).abs() > 1e-12 => self.say(
                format!("θ{}: {angle:.3} rad is {set:.3} rad (modulo 2π)", i + 1),
                Cause::Plain,
            ),
            _ => {}
        }
        true
    }

    /// Nudges joint `i` by `steps` steps of 0.01 rad (0.001 rad when `fine`): the arrow keys.
    pub fn nudge_joint(&mut self, i: usize, steps: f64, fine: bool) {
        let step = if fine { 0.001 } else { 0.01 };
        if let Some(&x) = self.q.get(i) {
            self.set_joint(i, x + steps * step);
        }
    }

    /// Which elbow poses of a 2-link arm reach the end effector's point without collision (by
    /// the back end the task map is drawn with, [`shown`](Self::shown)), as a line for the
    /// task-space legend (`None` for longer arms).
    pub fn elbows_here(&self) -> Option<String> {
        let arm = &self.scene().arm;
        if arm.dof() != 2 {
            return None;
        }
        let poses = arm.inverse_kinematics(self.end_effector()).ok()?;
        let mut parts = Vec::new();
        let shown = self.shown();
        if let [only] = poses.as_slice() {
            // At full stretch the two elbows are one pose.
            let free = if shown.checker().collides(&only.angles) {
                "collides"
            } else {
                "free"
            };
            return Some(format!("here: one pose (arm straight), {free}"));
        }
        for elbow in [Elbow::Up, Elbow::Down] {
            if let Some(p) = poses.iter().find(|p| p.elbow == elbow) {
                let name = if elbow == Elbow::Up { "up" } else { "down" };
                let free = if shown.checker().collides(&p.angles) {
                    "collides"
                } else {
                    "free"
                };
                parts.push(format!("elbow {name} {free}"));
            }
        }
        Some(format!("here: {}", parts.join(", ")))
    }

    /// Moves the end effector towards `p`: the 2-link analytic solution with `elbow`, damped
    /// least squares from the current configuration for longer arms.
    pub fn drag_end_effector(&mut self, p: Point2<f64>, elbow: Elbow) {
        let q = self
            .scene()
            .arm
            .reach_towards(&self.q, p, elbow, &DampedLeastSquares::default());
        self.set_configuration(&q);
    }

    /// Clicking cell `(i, j)` of the C-space pane (`i` along the horizontal joint, `j` along
    /// the vertical one) sets those two joints to the cell's angles.
    pub fn click_cspace(&mut self, i: usize, j: usize) {
        let n = self.maps.resolution.max(2);
        let space = self.scene().arm.joint_space();
        let [a, b] = self.maps.joints;
        let (Some(&ka), Some(&kb)) = (space.joints().get(a), space.joints().get(b)) else {
            return;
        };
        let angle = |kind: JointKind, k: usize| match kind {
            JointKind::Wrapping => std::f64::consts::TAU * k.min(n - 1) as f64 / n as f64,
            JointKind::Limited { lo, hi } => lo + (hi - lo) * k.min(n - 1) as f64 / (n - 1) as f64,
        };
        self.set_joint(a, angle(ka, i));
        self.set_joint(b, angle(kb, j));
    }

    /// Chooses the two joints on the C-space axes (ignored when not two different joints).
    pub fn set_cspace_joints(&mut self, a: usize, b: usize) {
        let n = self.scene().arm.dof();
        if a < n && b < n && a != b {
            self.maps.joints = [a, b];
        }
    }
}

pub(super) fn initial_configuration(scene: &Scene) -> Vec<f64> {
    if let Some(q) = &scene.query {
        return q.start.clone();
    }
    scene
        .arm
        .joint_space()
        .joints()
        .iter()
        .map(|j| match *j {
            JointKind::Wrapping => 0.0,
            JointKind::Limited { lo, hi } => {
                if (lo..=hi).contains(&0.0) {
                    0.0
                } else {
                    0.5 * (lo + hi)
                }
            }
        })
        .collect()
}
