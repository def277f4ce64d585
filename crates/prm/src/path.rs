//! Paths through the joint space.

use cspace_arm::JointSpace;
use serde::{Deserialize, Serialize};

/// A path: waypoints in the arm's convention, consecutive waypoints joined by the straight
/// motion the short way round on every wrapping joint.
///
/// A path is continuous ([`JointSpace::unwrap_path`]): the first waypoint keeps its own values
/// (a query's start as given), and each later one is the previous one plus the short-way step,
/// so wrapping angles run on past 2π or below 0 where the path crosses the seam instead of
/// jumping back into `[0, 2π)`. Straight-line interpolation of `configs`, as a controller or a
/// plot does it, is then exactly the validated motion. The last waypoint is the goal's own
/// values plus the whole turns the path makes on each wrapping joint (none unless the path
/// winds round).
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
    /// A path through `configs`, unwrapped from the first ([`JointSpace::unwrap_path`]: the
    /// same configurations, by whole turns), its length measured in `space`.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::JointSpace;
    /// use cspace_prm::Path;
    /// use std::f64::consts::TAU;
    /// let space = JointSpace::torus(1);
    /// // Across the seam: the second waypoint is written as −0.1, 0.2 from the first.
    /// let path = Path::new(&space, vec![vec![0.1], vec![TAU - 0.1]]);
    /// assert!((path.configs[1][0] + 0.1).abs() < 1e-12);
    /// assert!((path.length - 0.2).abs() < 1e-12);
    /// ```
    pub fn new(space: &JointSpace, mut configs: Vec<Vec<f64>>) -> Self {
        if configs.iter().all(|q| q.len() == space.dim()) {
            space.unwrap_path(&mut configs);
        }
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
                out.push(space.interpolate_continuous(&w[0], &w[1], i as f64 / n as f64));
            }
            out.push(w[1].clone());
        }
        out
    }

    /// The configuration a fraction `t ∈ [0, 1]` of the way along the path by joint-space arc
    /// length (consecutive waypoints joined the short way round), `t` clamped into `[0, 1]`:
    /// the first waypoint at 0, the last at 1. `None` for a path without waypoints; a path of
    /// length 0 gives its first waypoint.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::JointSpace;
    /// use cspace_prm::Path;
    /// let space = JointSpace::torus(2);
    /// let path = Path::new(&space, vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 3.0]]);
    /// let q = path.at(&space, 0.5).unwrap(); // 2 rad of the 4
    /// assert!((q[0] - 1.0).abs() < 1e-12 && (q[1] - 1.0).abs() < 1e-12);
    /// ```
    pub fn at(&self, space: &JointSpace, t: f64) -> Option<Vec<f64>> {
        point_along(space, &self.configs, t)
    }

    /// `count ≥ 2` configurations equally spaced along the path by joint-space arc length, the
    /// first and the last waypoint included: for ghosts and animation frames. A path without
    /// waypoints gives nothing; a single waypoint (or a path of length 0) is repeated.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::JointSpace;
    /// use cspace_prm::Path;
    /// let space = JointSpace::torus(2);
    /// let path = Path::new(&space, vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 2.0]]);
    /// let samples = path.sample(&space, 4);
    /// assert_eq!(samples.len(), 4);
    /// assert!((samples[1][0] - 1.0).abs() < 1e-12 && samples[1][1].abs() < 1e-12); // 1 rad along
    /// assert!((samples[3][1] - 2.0).abs() < 1e-12);
    /// ```
    pub fn sample(&self, space: &JointSpace, count: usize) -> Vec<Vec<f64>> {
        sample_along(space, &self.configs, count)
    }
}

/// [`Path::at`] of the polyline `configs`.
pub(crate) fn point_along(space: &JointSpace, configs: &[Vec<f64>], t: f64) -> Option<Vec<f64>> {
    let first = configs.first()?;
    let along = ArcLength::new(space, configs);
    if along.total <= 0.0 || !t.is_finite() {
        return Some(first.clone());
    }
    Some(along.at(space, configs, t.clamp(0.0, 1.0) * along.total))
}

/// [`Path::sample`] of the polyline `configs`.
pub(crate) fn sample_along(
    space: &JointSpace,
    configs: &[Vec<f64>],
    count: usize,
) -> Vec<Vec<f64>> {
    let Some(first) = configs.first() else {
        return Vec::new();
    };
    let count = count.max(2);
    let along = ArcLength::new(space, configs);
    if along.total <= 0.0 {
        return vec![first.clone(); count];
    }
    let mut out: Vec<Vec<f64>> = (0..count)
        .map(|k| along.at(space, configs, along.total * k as f64 / (count - 1) as f64))
        .collect();
    if let (Some(last_out), Some(last)) = (out.last_mut(), configs.last()) {
        *last_out = last.clone();
    }
    out
}

/// Cumulative joint-space lengths of a polyline, for lookups by arc length.
struct ArcLength {
    /// `before[i]`: the arc length at configuration `i`.
    before: Vec<f64>,
    total: f64,
}

impl ArcLength {
    fn new(space: &JointSpace, configs: &[Vec<f64>]) -> Self {
        let mut before = Vec::with_capacity(configs.len());
        let mut sum = 0.0;
        before.push(0.0);
        for w in configs.windows(2) {
            sum += space.distance(&w[0], &w[1]);
            before.push(sum);
        }
        Self { before, total: sum }
    }

    /// The configuration at arc length `s ∈ [0, total]` (`configs` has ≥ 2 entries when
    /// `total > 0`).
    fn at(&self, space: &JointSpace, configs: &[Vec<f64>], s: f64) -> Vec<f64> {
        // The last segment that starts at or before `s`, skipping none of positive length.
        let seg = self
            .before
            .partition_point(|&b| b < s)
            .saturating_sub(1)
            .min(configs.len() - 2);
        let len = self.before[seg + 1] - self.before[seg];
        let t = if len > 0.0 {
            ((s - self.before[seg]) / len).clamp(0.0, 1.0)
        } else {
            1.0
        };
        space.interpolate_continuous(&configs[seg], &configs[seg + 1], t)
    }
}

/// The joint-space length of a polyline of configurations.
pub(crate) fn path_length(space: &JointSpace, configs: &[Vec<f64>]) -> f64 {
    configs
        .windows(2)
        .map(|w| space.distance(&w[0], &w[1]))
        .sum()
}
