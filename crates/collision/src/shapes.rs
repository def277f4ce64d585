//! Obstacle shapes.

use nalgebra::Point2;
use thiserror::Error;

/// A closed disc obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    /// Centre.
    pub center: Point2<f64>,
    /// Radius, `> 0`.
    pub radius: f64,
}

impl Circle {
    /// A disc; fails unless the centre is finite and the radius a finite number `> 0`.
    pub fn new(center: Point2<f64>, radius: f64) -> Result<Self, ShapeError> {
        if !center.x.is_finite() || !center.y.is_finite() {
            return Err(ShapeError::NonFinite);
        }
        if !radius.is_finite() || radius <= 0.0 {
            return Err(ShapeError::BadRadius { radius });
        }
        Ok(Self { center, radius })
    }
}

/// What is wrong with a shape.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ShapeError {
    /// A coordinate that is NaN or infinite.
    #[error("every coordinate must be a finite number")]
    NonFinite,
    /// A radius that is not a finite number above zero.
    #[error("radius {radius} is not allowed: it must be a finite number > 0")]
    BadRadius {
        /// The offending radius.
        radius: f64,
    },
    /// A point radius that is not a finite number of at least zero.
    #[error("point radius {radius} is not allowed: it must be a finite number >= 0")]
    BadPointRadius {
        /// The offending radius.
        radius: f64,
    },
    /// A thinning cell that is not a finite number above zero.
    #[error("thinning cell {cell} is not allowed: it must be a finite number of metres > 0")]
    BadThinCell {
        /// The offending cell side.
        cell: f64,
    },
    /// More points than a point set may hold.
    #[error("{count} points is more than the {max} a point set may hold")]
    TooManyPoints {
        /// How many were given.
        count: usize,
        /// The most allowed.
        max: usize,
    },
    /// Fewer than 3 vertices.
    #[error("a polygon needs at least 3 vertices, got {count}")]
    TooFewVertices {
        /// How many were given.
        count: usize,
    },
    /// Two consecutive vertices are the same point.
    #[error("vertices {first} and {second} are the same point")]
    RepeatedVertex {
        /// Index of the first.
        first: usize,
        /// Index of the second.
        second: usize,
    },
    /// The polygon encloses no area (e.g. all vertices collinear).
    #[error("the polygon has zero area (are its vertices collinear?)")]
    ZeroArea,
    /// Two non-adjacent edges cross or touch.
    #[error("edges {first} and {second} intersect: a polygon must be simple")]
    SelfIntersecting {
        /// Index of the first edge (from vertex `first` to `first + 1`).
        first: usize,
        /// Index of the second edge.
        second: usize,
    },
    /// parry's triangulation found no ear to clip (a simple polygon always has one; this is
    /// left for vertices so close to collinear that rounding hides every ear).
    #[error("the polygon could not be triangulated (are some vertices nearly collinear?)")]
    Untriangulable,
}
