//! Paths through the joint space.

use cspace_arm::JointSpace;
use serde::{Deserialize, Serialize};

/// A path: waypoints in the arm's convention (wrapping angles in `[0, 2π)`), consecutive
/// waypoints joined by the straight motion the short way round on every wrapping joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Path {
    /// The waypoints, start first, goal last.
    pub configs: Vec<Vec<f64>>,
    /// Joint-space length (sum of the short-way distances between consecutive waypoints).
    pub length: f64,
    /// The length before smoothing (equal to `length` for an unsmoothed path).
    pub length_before_smoothing: f64,
}

impl Path {
    /// A path through `configs`, its length measured in `space`.
    pub fn new(space: &JointSpace, configs: Vec<Vec<f64>>) -> Self {
        let length = path_length(space, &configs);
        Self {
            configs,
            length,
            length_before_smoothing: length,
        }
    }

    /// The configurations along the path at most `step` apart (joint-space distance), both
    /// ends and every waypoint included: for drawing and animation. A `step` that is not a
    /// finite number `> 0` gives the waypoints alone.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::JointSpace;
    /// use cspace_prm::Path;
    /// use std::f64::consts::TAU;
    /// let space = JointSpace::torus(1);
    /// let path = Path::new(&space, vec![vec![0.1], vec![TAU - 0.1]]);
    /// assert!((path.length - 0.2).abs() < 1e-12);
    /// let dense = path.densify(&space, 0.05);
    /// assert_eq!(dense.len(), 5);
    /// // Across zero, not the long way round.
    /// assert!(dense[2][0].abs() < 1e-12 || (dense[2][0] - TAU).abs() < 1e-12);
    /// ```
    pub fn densify(&self, space: &JointSpace, step: f64) -> Vec<Vec<f64>> {
        let mut out = Vec::new();
        let Some(first) = self.configs.first() else {
            return out;
        };
        out.push(first.clone());
        for w in self.configs.windows(2) {
            let d = space.distance(&w[0], &w[1]);
            let n = if step.is_finite() && step > 0.0 {
                ((d / step).ceil() as usize).max(1)
            } else {
                1
            };
            for i in 1..n {
                out.push(space.interpolate(&w[0], &w[1], i as f64 / n as f64));
            }
            out.push(w[1].clone());
        }
        out
    }
}

/// The joint-space length of a polyline of configurations.
pub fn path_length(space: &JointSpace, configs: &[Vec<f64>]) -> f64 {
    configs
        .windows(2)
        .map(|w| space.distance(&w[0], &w[1]))
        .sum()
}
