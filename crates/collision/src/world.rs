//! The arm and its obstacles together.

use crate::{BroadPhase, Circle, PointCloud, Polygon};
use cspace_arm::{ArmError, PlanarArm};
use nalgebra::{Point2, Vector2};
use std::sync::Arc;

/// An obstacle: a closed disc, a solid simple polygon, or a set of points (a laser scan, a
/// point cloud) each a closed disc of one radius.
#[derive(Clone, Debug, PartialEq)]
pub enum Obstacle {
    /// A closed disc.
    Circle(Circle),
    /// A solid simple polygon.
    Polygon(Polygon),
    /// Points, each a closed disc of the cloud's radius (which may be 0): one obstacle
    /// however many points (a contact names the cloud, not the point).
    Points(PointCloud),
}

impl Obstacle {
    /// A circle enclosing the obstacle (the disc itself for a circle), for culling.
    pub fn bounding_circle(&self) -> (Point2<f64>, f64) {
        match self {
            Obstacle::Circle(c) => (c.center, c.radius),
            Obstacle::Polygon(p) => p.bounding_circle(),
            Obstacle::Points(p) => p.bounding_circle(),
        }
    }

    /// The obstacle's axis-aligned bounding box, as its (`min`, `max`) corners.
    pub fn bounding_box(&self) -> (Point2<f64>, Point2<f64>) {
        match self {
            Obstacle::Circle(c) => {
                let r = Vector2::new(c.radius, c.radius);
                (c.center - r, c.center + r)
            }
            Obstacle::Polygon(p) => {
                let v = p.vertices();
                v.iter()
                    .fold((v[0], v[0]), |(lo, hi), q| (lo.inf(q), hi.sup(q)))
            }
            Obstacle::Points(p) => p.bounding_box(),
        }
    }
}

/// An arm among obstacles: what every collision back end checks.
///
/// It builds the [`BroadPhase`] over its obstacles once, and every back end over it (and every
/// clone of it) shares that one.
#[derive(Clone, Debug)]
pub struct World {
    arm: PlanarArm,
    obstacles: Vec<Obstacle>,
    self_collision: bool,
    broad: Arc<BroadPhase>,
}

impl PartialEq for World {
    /// Worlds are equal when their arms, obstacles and self-collision settings are (the broad
    /// phase follows from those).
    fn eq(&self, other: &Self) -> bool {
        self.arm == other.arm
            && self.obstacles == other.obstacles
            && self.self_collision == other.self_collision
    }
}

impl World {
    /// The arm among these obstacles, with self-collision off. Builds the broad phase
    /// (`O(n log n)` in the number of obstacles).
    pub fn new(arm: PlanarArm, obstacles: Vec<Obstacle>) -> Self {
        let broad = Arc::new(BroadPhase::new(arm.base(), &obstacles));
        Self {
            arm,
            obstacles,
            self_collision: false,
            broad,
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

    /// The same world without the obstacles no configuration can touch: those whose bounding
    /// circle lies beyond the arm's reach from its base (plus the link radius), and of a point
    /// set the points beyond that reach (an empty set is dropped). Every
    /// collides/free answer is unchanged; obstacle indices in contacts are not (they refer to
    /// the kept obstacles), so use it for maps and planning, not for reports.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::PlanarArm;
    /// use cspace_collision::{Circle, Obstacle, World};
    /// use nalgebra::Point2;
    /// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0])?;
    /// let near = Obstacle::Circle(Circle::new(Point2::new(1.5, 0.0), 0.1)?);
    /// let far = Obstacle::Circle(Circle::new(Point2::new(9.0, 0.0), 0.1)?);
    /// let world = World::new(arm, vec![near.clone(), far]).within_reach();
    /// assert_eq!(world.obstacles(), &[near]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn within_reach(&self) -> World {
        let reach = self.arm.reach() + self.arm.link_radius();
        let base = self.arm.base();
        let obstacles = self
            .obstacles
            .iter()
            .filter(|o| {
                let (c, r) = o.bounding_circle();
                (c - base).norm() - r <= reach
            })
            .filter_map(|o| match o {
                Obstacle::Points(p) => {
                    let near = p.within(base, reach);
                    (!near.is_empty()).then_some(Obstacle::Points(near))
                }
                other => Some(other.clone()),
            })
            .collect();
        World::new(self.arm.clone(), obstacles).with_self_collision(self.self_collision)
    }

    /// The broad phase over the obstacles, shared by every back end.
    pub fn broad_phase(&self) -> &BroadPhase {
        &self.broad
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
