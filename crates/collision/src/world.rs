//! The arm and its obstacles together.

use crate::{Circle, Polygon};
use cspace_arm::{ArmError, PlanarArm};
use nalgebra::Point2;

/// An obstacle: a closed disc or a solid simple polygon.
#[derive(Clone, Debug, PartialEq)]
pub enum Obstacle {
    /// A closed disc.
    Circle(Circle),
    /// A solid simple polygon.
    Polygon(Polygon),
}

impl Obstacle {
    /// A circle enclosing the obstacle (the disc itself for a circle), for culling.
    pub fn bounding_circle(&self) -> (Point2<f64>, f64) {
        match self {
            Obstacle::Circle(c) => (c.center, c.radius),
            Obstacle::Polygon(p) => p.bounding_circle(),
        }
    }
}

/// An arm among obstacles: what every collision back end checks.
#[derive(Clone, Debug, PartialEq)]
pub struct World {
    arm: PlanarArm,
    obstacles: Vec<Obstacle>,
    self_collision: bool,
}

impl World {
    /// The arm among these obstacles, with self-collision off.
    pub fn new(arm: PlanarArm, obstacles: Vec<Obstacle>) -> Self {
        Self {
            arm,
            obstacles,
            self_collision: false,
        }
    }

    /// The same world with self-collision between non-adjacent links on or off. Adjacent links
    /// always share a joint, so they are never counted as touching.
    pub fn with_self_collision(mut self, on: bool) -> Self {
        self.self_collision = on;
        self
    }

    /// The arm.
    pub fn arm(&self) -> &PlanarArm {
        &self.arm
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Whether non-adjacent links may collide with each other.
    pub fn self_collision(&self) -> bool {
        self.self_collision
    }

    /// Checks that `q` has one finite angle per joint.
    pub fn check_configuration(&self, q: &[f64]) -> Result<(), ArmError> {
        if q.len() != self.arm.dof() {
            return Err(ArmError::WrongDimension {
                what: "configuration",
                expected: self.arm.dof(),
                got: q.len(),
            });
        }
        if let Some((joint, &value)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(ArmError::NonFiniteAngle { joint, value });
        }
        Ok(())
    }
}
