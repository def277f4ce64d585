//! `cspace-arm` owns the planar arm: its geometry (a base point, `n` revolute joints, links as
//! segments or capsules), forward and inverse kinematics, and the joint space it moves in, as a
//! metric space (a torus for unlimited joints, an interval for limited ones), with what describes
//! its motion: query goals ([`Goal`]) and joint velocity and acceleration limits
//! ([`JointRateLimits`]).
//!
//! It knows nothing of obstacles; collision checking lives in `cspace-collision`, which builds on
//! this crate.
//!
//! # Example
//! ```
//! use cspace_arm::{AngleConvention, PlanarArm};
//! use nalgebra::Point2;
//! use std::f64::consts::FRAC_PI_2;
//!
//! // The original study's arm: two 0.25 m links from (0.5, 0.5), absolute angles.
//! let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?
//!     .with_convention(AngleConvention::Absolute);
//! let tip = arm.end_effector(&[FRAC_PI_2, FRAC_PI_2])?; // straight up
//! assert!((tip - Point2::new(0.5, 1.0)).norm() < 1e-12);
//!
//! let space = arm.joint_space();
//! // Angles wrap: 0.1 rad and 2π − 0.1 rad are 0.2 rad apart.
//! let d = space.distance(&[0.1, 0.0], &[std::f64::consts::TAU - 0.1, 0.0]);
//! assert!((d - 0.2).abs() < 1e-12);
//! # Ok::<(), cspace_arm::ArmError>(())
//! ```

mod angle;
mod error;
mod goal;
mod ik;
mod joint_space;
mod rates;
mod round;
mod trig;

pub use angle::{AngleError, parse_angle};
pub use error::ArmError;
pub use goal::{Goal, GoalRegion};
pub use ik::{DampedLeastSquares, Elbow, IkSolution};
pub use joint_space::{JointKind, JointSpace, wrap_angle, wrap_angle_positive};
pub use rates::JointRateLimits;
pub use round::{ceil, floor};
pub use trig::{
    SIN_COS_F32_ERROR, SIN_COS_F32_MAX, sin_cos, sin_cos_f32_coefficients, sin_cos_f32_lanes,
    sin_cos_lanes,
};

use nalgebra::{Point2, Vector2};
use serde::{Deserialize, Serialize};

/// How joint angles are read.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AngleConvention {
    /// Link `i` points along `θ0 + … + θi`: each angle is measured from the previous link, as a
    /// real revolute joint reads it.
    #[default]
    Relative,
    /// Each `θi` is link `i`'s own direction in the world frame, as in the original MATLAB study.
    Absolute,
}

/// Closed limits `[lo, hi]` of one joint, in radians. A limited joint does not wrap.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointLimit {
    /// Lowest allowed angle.
    pub lo: f64,
    /// Highest allowed angle.
    pub hi: f64,
}

impl JointLimit {
    /// The widest a limit may be: one full turn. A wider interval would name the same pose twice.
    pub const MAX_SPAN: f64 = std::f64::consts::TAU;
    /// Limits must lie inside `[-BOUND, BOUND]` (two full turns either way of zero).
    pub const BOUND: f64 = 2.0 * std::f64::consts::TAU;

    /// Checks the rules every limit obeys: both ends finite and within `±BOUND`, `lo < hi`, and
    /// `hi − lo ≤ MAX_SPAN`. Returns a sentence saying which rule fails.
    pub fn validate(&self) -> Result<(), String> {
        if !self.lo.is_finite() || !self.hi.is_finite() {
            return Err(format!(
                "limits must be finite numbers, got [{}, {}]",
                self.lo, self.hi
            ));
        }
        if self.lo >= self.hi {
            return Err(format!(
                "lo must be below hi, got [{}, {}]",
                self.lo, self.hi
            ));
        }
        if self.lo < -Self::BOUND || self.hi > Self::BOUND {
            return Err(format!(
                "limits must lie within [-4π, 4π] = [{:.4}, {:.4}], got [{}, {}]",
                -Self::BOUND,
                Self::BOUND,
                self.lo,
                self.hi
            ));
        }
        if self.hi - self.lo > Self::MAX_SPAN + 1e-12 {
            return Err(format!(
                "a limit may span at most one turn (2π = {:.4}), got [{}, {}] spanning {:.4}",
                Self::MAX_SPAN,
                self.lo,
                self.hi,
                self.hi - self.lo
            ));
        }
        Ok(())
    }
}

/// One link placed in the world by forward kinematics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkPose {
    /// Index of the link, `0` next to the base.
    pub index: usize,
    /// The joint the link turns about.
    pub start: Point2<f64>,
    /// The far end of the link (the next joint, or the end effector for the last link).
    pub end: Point2<f64>,
    /// The link's direction in the world frame, in radians.
    pub direction: f64,
}

impl LinkPose {
    /// The link as a vector from `start` to `end`.
    pub fn vector(&self) -> Vector2<f64> {
        self.end - self.start
    }
}

/// A planar serial arm: a fixed base point, `n ≥ 1` revolute joints and `n` links.
///
/// Links are zero-width segments when `link_radius` is 0, otherwise capsules of that radius
/// (every point within `link_radius` of the segment belongs to the link).
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarArm {
    base: Point2<f64>,
    links: Vec<f64>,
    link_radius: f64,
    convention: AngleConvention,
    limits: Vec<Option<JointLimit>>,
}

impl PlanarArm {
    /// An arm with the given base and link lengths, relative angles, zero-width links and no
    /// joint limits.
    ///
    /// Fails when there are no links, or a length or base coordinate is not a finite positive
    /// number (base: finite).
    pub fn new(base: Point2<f64>, links: Vec<f64>) -> Result<Self, ArmError> {
        if !base.x.is_finite() || !base.y.is_finite() {
            return Err(ArmError::BadBase {
                x: base.x,
                y: base.y,
            });
        }
        if links.is_empty() {
            return Err(ArmError::NoLinks);
        }
        for (index, &length) in links.iter().enumerate() {
            if !length.is_finite() || length <= 0.0 {
                return Err(ArmError::BadLinkLength { index, length });
            }
        }
        let n = links.len();
        Ok(Self {
            base,
            links,
            link_radius: 0.0,
            convention: AngleConvention::Relative,
            limits: vec![None; n],
        })
    }

    /// The same arm with capsule links of the given radius (finite, `≥ 0`).
    pub fn with_link_radius(mut self, radius: f64) -> Result<Self, ArmError> {
        if !radius.is_finite() || radius < 0.0 {
            return Err(ArmError::BadLinkRadius { radius });
        }
        self.link_radius = radius;
        Ok(self)
    }

    /// The same arm reading its angles by `convention`.
    pub fn with_convention(mut self, convention: AngleConvention) -> Self {
        self.convention = convention;
        self
    }

    /// The same arm with per-joint limits: one entry per joint, `None` for a joint that wraps.
    /// Each limit must pass [`JointLimit::validate`].
    pub fn with_limits(mut self, limits: Vec<Option<JointLimit>>) -> Result<Self, ArmError> {
        if limits.len() != self.links.len() {
            return Err(ArmError::WrongDimension {
                what: "limits",
                expected: self.links.len(),
                got: limits.len(),
            });
        }
        for (joint, limit) in limits.iter().enumerate() {
            if let Some(limit) = limit {
                limit
                    .validate()
                    .map_err(|rule| ArmError::BadLimit { joint, rule })?;
            }
        }
        self.limits = limits;
        Ok(self)
    }

    /// The base point, where joint 0 sits.
    pub fn base(&self) -> Point2<f64> {
        self.base
    }

    /// Link lengths, from the base outwards.
    pub fn links(&self) -> &[f64] {
        &self.links
    }

    /// The capsule radius of every link (0 for segments).
    pub fn link_radius(&self) -> f64 {
        self.link_radius
    }

    /// How the angles are read.
    pub fn convention(&self) -> AngleConvention {
        self.convention
    }

    /// Per-joint limits, `None` where the joint wraps.
    pub fn limits(&self) -> &[Option<JointLimit>] {
        &self.limits
    }

    /// Number of joints (= number of links).
    pub fn dof(&self) -> usize {
        self.links.len()
    }

    /// The farthest the end effector can be from the base: the sum of the link lengths.
    pub fn reach(&self) -> f64 {
        self.links.iter().sum()
    }

    /// The joint space of this arm: a torus factor for each unlimited joint, an interval for each
    /// limited one.
    pub fn joint_space(&self) -> JointSpace {
        JointSpace::new(
            self.limits
                .iter()
                .map(|l| match l {
                    None => JointKind::Wrapping,
                    Some(l) => JointKind::Limited { lo: l.lo, hi: l.hi },
                })
                .collect(),
        )
    }

    fn check_dim(&self, q: &[f64]) -> Result<(), ArmError> {
        if q.len() != self.links.len() {
            return Err(ArmError::WrongDimension {
                what: "configuration",
                expected: self.links.len(),
                got: q.len(),
            });
        }
        Ok(())
    }

    /// The links placed at configuration `q`, from the base outwards, computed lazily without
    /// allocating. This is the hot-path form of forward kinematics.
    ///
    /// `q` must have [`dof`](Self::dof) entries; extra entries are ignored and missing ones end
    /// the iteration early (use [`joint_positions`](Self::joint_positions) for a checked form).
    pub fn link_poses<'a>(&'a self, q: &'a [f64]) -> LinkPoses<'a> {
        LinkPoses {
            arm: self,
            q,
            index: 0,
            point: self.base,
            direction: 0.0,
        }
    }

    /// Forward kinematics for the hot paths of collision checking: the base into `out[0]` and
    /// the far end of link `i` into `out[i + 1]`, for the first
    /// `n = min(dof, q.len(), out.len() − 1)` links; returns `n`. The points are those of
    /// [`link_poses`](Self::link_poses) to the last bit (the same operations in the same
    /// order), but the sines and cosines of up to four links are computed side by side
    /// ([`sin_cos_lanes`]), and nothing is left for an iterator to carry between links.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::PlanarArm;
    /// use nalgebra::Point2;
    /// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 0.5])?;
    /// let q = [0.3, -1.2];
    /// let mut points = [Point2::origin(); 3];
    /// assert_eq!(arm.joint_points_into(&q, &mut points), 2);
    /// for link in arm.link_poses(&q) {
    ///     assert_eq!((points[link.index], points[link.index + 1]), (link.start, link.end));
    /// }
    /// # Ok::<(), cspace_arm::ArmError>(())
    /// ```
    #[inline]
    pub fn joint_points_into(&self, q: &[f64], out: &mut [Point2<f64>]) -> usize {
        let Some((first, rest)) = out.split_first_mut() else {
            return 0;
        };
        *first = self.base;
        let n = self.links.len().min(q.len()).min(rest.len());
        let mut point = self.base;
        let mut direction = 0.0;
        let mut k = 0;
        // Two directions at a time (an odd last link repeats its direction in the spare lane).
        while k < n {
            let pair = k + 1 < n;
            let d0 = match self.convention {
                AngleConvention::Relative => direction + q[k],
                AngleConvention::Absolute => q[k],
            };
            let d1 = if pair {
                match self.convention {
                    AngleConvention::Relative => d0 + q[k + 1],
                    AngleConvention::Absolute => q[k + 1],
                }
            } else {
                d0
            };
            let (s, c) = sin_cos_lanes([d0, d1]);
            point += Vector2::new(c[0], s[0]) * self.links[k];
            rest[k] = point;
            if pair {
                point += Vector2::new(c[1], s[1]) * self.links[k + 1];
                rest[k + 1] = point;
            }
            direction = d1;
            k += 2;
        }
        n
    }

    /// [`joint_points_into`](Self::joint_points_into) for an arm of exactly `N` links (`None`
    /// for any other), with everything unrolled: the far end of every link, `ends[i]` for link
    /// `i` (link `i` runs from `ends[i − 1]`, or the base for link 0). The same points to the
    /// last bit.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::PlanarArm;
    /// use nalgebra::Point2;
    /// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 0.5])?;
    /// let ends = arm.link_ends(&[0.3, -1.2]).unwrap();
    /// let poses: Vec<_> = arm.link_poses(&[0.3, -1.2]).map(|l| l.end).collect();
    /// assert_eq!(ends.as_slice(), poses.as_slice());
    /// assert!(arm.link_ends(&[0.3, -1.2, 0.0]).is_none());
    /// # Ok::<(), cspace_arm::ArmError>(())
    /// ```
    #[inline(always)]
    pub fn link_ends<const N: usize>(&self, q: &[f64; N]) -> Option<[Point2<f64>; N]> {
        let links: &[f64; N] = self.links.as_slice().try_into().ok()?;
        let mut d = *q;
        if self.convention == AngleConvention::Relative {
            let mut acc = 0.0;
            for v in &mut d {
                acc += *v;
                *v = acc;
            }
        }
        let (s, c) = sin_cos_lanes(d);
        let mut point = self.base;
        Some(std::array::from_fn(|i| {
            point += Vector2::new(c[i], s[i]) * links[i];
            point
        }))
    }

    /// The world direction of every link at `q`, written into `out` (length `dof`).
    pub fn link_directions_into(&self, q: &[f64], out: &mut [f64]) {
        let mut acc = 0.0;
        for (o, &theta) in out.iter_mut().zip(q) {
            *o = match self.convention {
                AngleConvention::Absolute => theta,
                AngleConvention::Relative => {
                    acc += theta;
                    acc
                }
            };
        }
    }

    /// Converts `q` from this arm's convention to the other one.
    pub fn to_other_convention(&self, q: &[f64]) -> Vec<f64> {
        match self.convention {
            AngleConvention::Relative => {
                let mut out = vec![0.0; q.len()];
                self.link_directions_into(q, &mut out);
                out
            }
            AngleConvention::Absolute => {
                let mut prev = 0.0;
                q.iter()
                    .map(|&a| {
                        let r = a - prev;
                        prev = a;
                        r
                    })
                    .collect()
            }
        }
    }

    /// Every joint position and the end effector at `q`: `dof + 1` points, the base first.
    pub fn joint_positions(&self, q: &[f64]) -> Result<Vec<Point2<f64>>, ArmError> {
        self.check_dim(q)?;
        let mut out = Vec::with_capacity(self.dof() + 1);
        out.push(self.base);
        out.extend(self.link_poses(q).map(|l| l.end));
        Ok(out)
    }

    /// The end effector (the far end of the last link) at `q`.
    pub fn end_effector(&self, q: &[f64]) -> Result<Point2<f64>, ArmError> {
        self.check_dim(q)?;
        Ok(self.link_poses(q).last().map_or(self.base, |l| l.end))
    }

    /// Upper bounds on how far any point of each link (capsule included) can move while the
    /// configuration moves along the straight line from `q` to `q + delta`, written into `out`
    /// (one entry per link).
    ///
    /// With `Relative` angles, turning joint `j` by `Δθj` moves every point it carries along an
    /// arc of radius at most `rj`, the distance from joint `j` to that point; for a point of link
    /// `i ≥ j`, `rj ≤ l_j + … + l_i + link_radius`. Chords are shorter than arcs, so
    /// `‖Δp‖ ≤ Σ_{j≤i} (l_j + … + l_i + radius)·|Δθj|`.
    ///
    /// With `Absolute` angles, turning `θj` rotates link `j` about its start and only translates
    /// the links beyond it, so a point of link `i` moves at most
    /// `Σ_{j<i} l_j·|Δθj| + (l_i + radius)·|Δθi|`.
    ///
    /// Along the straight line each partial motion `t·delta` obeys the same bound scaled by `t`,
    /// so the bound holds for the whole continuous motion, not only its end.
    pub fn link_motion_bounds(&self, delta: &[f64], out: &mut [f64]) {
        let n = self.dof().min(delta.len()).min(out.len());
        let r = self.link_radius;
        match self.convention {
            AngleConvention::Absolute => {
                let mut carried = 0.0;
                for i in 0..n {
                    out[i] = carried + (self.links[i] + r) * delta[i].abs();
                    carried += self.links[i] * delta[i].abs();
                }
            }
            AngleConvention::Relative => {
                // out[i] = Σ_{j≤i} (L_i − L_{j−1} + r)|Δθj| with L the prefix sums of lengths:
                // accumulate Σ|Δθj| and Σ L_{j−1}|Δθj| as i grows.
                let mut sum_abs = 0.0;
                let mut sum_prefix_abs = 0.0;
                let mut prefix = 0.0; // L_{i-1}
                for i in 0..n {
                    let a = delta[i].abs();
                    sum_abs += a;
                    sum_prefix_abs += prefix * a;
                    prefix += self.links[i];
                    out[i] = (prefix + r) * sum_abs - sum_prefix_abs;
                }
            }
        }
    }
}

/// Iterator over the links of an arm placed at one configuration; see
/// [`PlanarArm::link_poses`].
#[derive(Clone, Debug)]
pub struct LinkPoses<'a> {
    arm: &'a PlanarArm,
    q: &'a [f64],
    index: usize,
    point: Point2<f64>,
    direction: f64,
}

impl Iterator for LinkPoses<'_> {
    type Item = LinkPose;

    #[inline]
    fn next(&mut self) -> Option<LinkPose> {
        let i = self.index;
        let length = *self.arm.links.get(i)?;
        let theta = *self.q.get(i)?;
        self.direction = match self.arm.convention {
            AngleConvention::Relative => self.direction + theta,
            AngleConvention::Absolute => theta,
        };
        let (s, c) = trig::sin_cos(self.direction);
        let start = self.point;
        let end = start + Vector2::new(c, s) * length;
        self.point = end;
        self.index += 1;
        Some(LinkPose {
            index: i,
            start,
            end,
            direction: self.direction,
        })
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self
            .arm
            .links
            .len()
            .min(self.q.len())
            .saturating_sub(self.index);
        (left, Some(left))
    }
}

impl ExactSizeIterator for LinkPoses<'_> {}

#[cfg(test)]
mod tests;

/// The README's example, run as a doctest so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
