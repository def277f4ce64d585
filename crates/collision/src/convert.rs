//! Conversions between nalgebra (this project's API) and the glam types parry speaks.
//!
//! parry2d-f64 0.31 works on `glamx` (glam) types: `DVec2` for points and vectors and `DPose2`
//! for rigid poses. These few functions are the only place in the crate that names them; every
//! other module converts through here.
//!
//! # Example
//! ```
//! use cspace_collision::convert::{from_parry, to_parry, translation};
//! use nalgebra::Point2;
//! let p = Point2::new(0.25, -1.5);
//! assert_eq!(from_parry(to_parry(p)), p);
//! assert_eq!(from_parry(translation(p).translation), p);
//! ```

use glamx::{DPose2, DVec2};
use nalgebra::{Point2, Vector2};

/// A point as parry's vector type.
#[inline]
pub fn to_parry(p: Point2<f64>) -> DVec2 {
    DVec2::new(p.x, p.y)
}

/// A vector as parry's vector type.
#[inline]
pub fn vector_to_parry(v: Vector2<f64>) -> DVec2 {
    DVec2::new(v.x, v.y)
}

/// A parry vector read as a point.
#[inline]
pub fn from_parry(v: DVec2) -> Point2<f64> {
    Point2::new(v.x, v.y)
}

/// A parry vector read as a vector.
#[inline]
pub fn vector_from_parry(v: DVec2) -> Vector2<f64> {
    Vector2::new(v.x, v.y)
}

/// The pose that translates the origin to `p`, without rotation.
#[inline]
pub fn translation(p: Point2<f64>) -> DPose2 {
    DPose2::translation(p.x, p.y)
}

/// The identity pose: shapes given in world coordinates are placed with it.
#[inline]
pub fn identity() -> DPose2 {
    DPose2::IDENTITY
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips() {
        let p = Point2::new(1.0e-3, 7.25);
        let v = Vector2::new(-2.0, 0.5);
        assert_eq!(from_parry(to_parry(p)), p);
        assert_eq!(vector_from_parry(vector_to_parry(v)), v);
        let moved = translation(p) * DVec2::new(1.0, 1.0);
        assert_eq!(from_parry(moved), p + Vector2::new(1.0, 1.0));
        assert_eq!(identity() * to_parry(p), to_parry(p));
    }
}
