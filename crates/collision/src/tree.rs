//! The hand-written hierarchical bounding-circle tree. (Being implemented.)

use crate::{CollisionChecker, CollisionReport, World};
use nalgebra::Point2;

/// One circle of a link's tree, for drawing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TreeCircle {
    /// Centre.
    pub center: Point2<f64>,
    /// Radius (half the covered sub-segment plus the link radius).
    pub radius: f64,
    /// Level in the tree: 0 is the root.
    pub level: u32,
    /// Whether this circle touches an obstacle.
    pub hit: bool,
}

/// The circle-tree back end.
#[derive(Clone)]
pub struct CircleTree {
    world: World,
    depth: u32,
}

impl CircleTree {
    /// The default depth.
    pub const DEFAULT_DEPTH: u32 = 4;

    /// A tree back end of the given depth over `world`.
    pub fn new(world: World, depth: u32) -> Self {
        Self { world, depth }
    }

    /// The depth.
    pub fn depth(&self) -> u32 {
        self.depth
    }
}

impl CollisionChecker for CircleTree {
    fn name(&self) -> &'static str {
        "tree"
    }
    fn world(&self) -> &World {
        &self.world
    }
    fn link_hits(&self, _start: Point2<f64>, _end: Point2<f64>, _obstacle: usize) -> bool {
        todo!()
    }
    fn collides(&self, _q: &[f64]) -> bool {
        todo!()
    }
    fn report(&self, _q: &[f64]) -> CollisionReport {
        todo!()
    }
}
