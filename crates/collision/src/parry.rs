//! The parry back end. (Being implemented.)

use crate::{CollisionChecker, CollisionReport, Polygon, World};
use nalgebra::Point2;

/// A polygon as parry convex shapes, built once.
#[derive(Clone)]
pub(crate) struct PolygonShape {}

impl PolygonShape {
    pub(crate) fn new(_p: &Polygon) -> Self {
        todo!()
    }
    pub(crate) fn distance(&self, _start: Point2<f64>, _end: Point2<f64>, _radius: f64) -> f64 {
        todo!()
    }
    pub(crate) fn intersects(&self, _start: Point2<f64>, _end: Point2<f64>, _radius: f64) -> bool {
        todo!()
    }
}

/// The parry back end.
#[derive(Clone)]
pub struct Parry {
    world: World,
}

impl Parry {
    /// Parry over `world`.
    pub fn new(world: World) -> Self {
        Self { world }
    }
}

impl CollisionChecker for Parry {
    fn name(&self) -> &'static str {
        "parry"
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
