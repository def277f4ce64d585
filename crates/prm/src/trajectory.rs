//! Time-optimal trajectories along a path: the motion a robot can execute, as fast as per-joint
//! velocity and acceleration limits allow, starting and ending at rest, and (with certified
//! edges) still proven collision-free.
//!
//! [`time_parameterize`] turns a [`Path`] (waypoints joined by straight joint-space motions)
//! into a [`Trajectory`] in two steps.
//!
//! # 1. Blends
//! A piecewise-linear path forces a stop at every corner: the direction of motion jumps, so
//! the velocity must be zero there. As Kunz & Stilman ("Time-optimal trajectory generation for
//! path following with bounded acceleration and velocity", RSS 2012; MoveIt's time-optimal
//! trajectory generation) do, each corner is replaced by a circular arc tangent to both
//! segments, of deviation at most [`TrajectoryParams::blend`] from the corner (the joint-space
//! distance between the corner and the arc's midpoint), using at most half of each segment, and
//! no larger than speed needs: the smallest arc the path can take at the top speed of both
//! adjoining lines with its centripetal acceleration within half of every joint's limit. A
//! larger arc would not make the motion faster (a shallow corner needs only a short arc of large
//! radius), only leave the validated path farther and cost more to certify.
//! The blended path is C¹ (its direction is continuous) and piecewise of constant curvature: lines
//! and arcs. Angles are treated as plain vectors of ℝⁿ: the path is first unwrapped (each
//! waypoint the previous one plus the short-way difference; a path that already is continuous
//! is left exactly as it is). The trajectory starts exactly at the path's first waypoint and
//! ends exactly at its last one as unwrapped (for a path whose waypoints were wrapped into
//! `[0, 2π)`, that is the goal's angles up to whole turns).
//!
//! With discrete edges the certificate is the discrete one: the blends' configurations one
//! discrete step apart (`--resolution`) are collision-free, as the path's edges' are.
//!
//! A blend leaves the validated path, so every arc is checked with the validator's own edge
//! mode ([`MotionValidator::curve_valid`]): with certified edges by the same conservative
//! advancement as a certified edge (the arc's per-joint speed bound per unit of its parameter,
//! `r·α·max |−sin φ·xⱼ + cos φ·yⱼ|` over the arc's angles `φ ∈ [0, α]`, fed to the link motion
//! bounds), after a screen of a few plain collision tests, with discrete edges at the discrete
//! step along the arc. A certified attempt that needs more than 256 probes counts
//! as failed: an arc grazing an obstacle would need ever shorter steps, while a smaller one,
//! closer to the certified edges, is proven in a few (the answer stays a proof or a refusal,
//! never a guess). A blend that fails is halved (the deviation with it), up to
//! 10 times; a corner with no room for any stays a stop (the trajectory comes to
//! rest there, exactly on the validated path). The straight parts are pieces of the path's own
//! edges. So with certified edges the whole timed motion is collision-free along its continuous
//! motion, and [`Trajectory::certified`] says so; with discrete edges it is as well checked as
//! the path is (configurations one discrete step apart), no more.
//!
//! # 2. Time-optimal parameterization
//! Along the path `q(s)` (arc length `s`) a trajectory is `s(t)`; with `x = ṡ²` and `u = s̈`,
//! joint velocities are `q'(s)·ṡ` and accelerations `q'(s)·u + q''(s)·x`: the limits are linear
//! in `(u, x)`. Two methods are in use for this problem:
//!
//! - Kunz & Stilman integrate the phase plane `(s, ṡ)`: forward at the largest acceleration,
//!   backward from the end and from *switching points* on the limit curve at the largest
//!   deceleration, joined where they meet. It is exact for lines and arcs, but finding the
//!   switching points (tangent, discontinuity and singular ones) and the integration near them
//!   are delicate: MoveIt's implementation has had fixes for accelerations beyond the limits
//!   (moveit/moveit#1729) and for failures at switching points.
//! - TOPP-RA (Pham & Pham, "A new approach to time-optimal path parameterization based on
//!   reachability analysis", T-RO 2018) discretizes `s` into stages and computes, backward from
//!   the end, each stage's *controllable set* (the `x` from which the end can still be reached
//!   at rest) with one small linear program per stage, then goes forward greedily with the
//!   largest admissible `u`. No switching points, no integration failures, linear time.
//!
//! This module takes TOPP-RA's reachability analysis, for its robustness, on Kunz & Stilman's
//! blended path, and makes it exact between the stages: a stage keeps `u` constant (so `x` is
//! linear in `s`), and its constraints bound the accelerations over the *whole* stage, not only
//! at its grid point. On a line `q'` is constant and `q'' = 0`, so the constraints are exact;
//! on an arc of radius `r` they use the values at the stage's middle widened by the stage's
//! half-angle `h` (`|q'ⱼ(φ) − q'ⱼ(φ_c)| ≤ h·Rⱼ`, `|q''ⱼ(φ) − q''ⱼ(φ_c)| ≤ h·Rⱼ/r`), and they are
//! imposed at both the stage's start and end `x` (the bound is convex in `x`). The linear
//! programs have two unknowns and are solved exactly in `O(m)` by walking down the active
//! constraints. So every joint stays within its limits at *every* instant, not only at the grid
//! points, at the price of a slightly conservative speed on arcs (stages span at most
//! 0.01 rad of arc). Lines get `1000` stages over the whole path (at least two per
//! segment); the limits are used shrunk by one part in 10⁹ against rounding.
//!
//! The trajectory is then exact, not resampled: each stage is a constant `s̈`, so `s(t)` is a
//! piecewise quadratic evaluated in closed form at any `t` ([`Trajectory::at`]).
//!
//! # Example
//! ```
//! use cspace_arm::PlanarArm;
//! use cspace_collision::{Exact, World};
//! use cspace_prm::{EdgeMode, MotionValidator, Path, TrajectoryParams, time_parameterize};
//! use nalgebra::Point2;
//!
//! let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0])?;
//! let exact = Exact::new(World::new(arm.clone(), vec![]));
//! let mut v = MotionValidator::new(&exact, EdgeMode::Certified)?;
//! let path = Path::new(&arm.joint_space(), vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 1.0]]);
//! let params = TrajectoryParams::uniform(2, 1.0, 2.0);
//! let trajectory = time_parameterize(&path, &params, Some(&mut v))?;
//! assert!(trajectory.certified());
//! assert_eq!(trajectory.blends(), 1);
//! let end = trajectory.at(trajectory.duration());
//! assert_eq!(end.q, vec![1.0, 1.0]);
//! assert!(end.v.iter().all(|&v| v == 0.0));
//! // Faster than stopping at the corner: two rest-to-rest moves of 1 rad take 2·√2 s at 2 rad/s².
//! assert!(trajectory.duration() < 2.0 * 2f64.sqrt());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::{MotionValidator, Path, PlanError};
use cspace_arm::{JointKind, JointRateLimits, JointSpace};
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

/// The most samples [`Trajectory::sample`] returns (a `dt` that would need more is refused).
pub const MAX_TRAJECTORY_SAMPLES: usize = 1_000_000;

/// The widest arc angle of one stage of the parameterization, radians.
const MAX_ARC_STEP: f64 = 0.01;

/// How many times a blend that fails its check is halved before its corner is left a stop.
const BLEND_HALVINGS: usize = 10;

/// The share of each joint's acceleration limit a blend's centripetal acceleration may take at
/// the adjoining lines' top speed: blends are made no larger than that needs.
const BLEND_ACCELERATION_SHARE: f64 = 0.5;

/// The most conservative-advancement probes one certified blend attempt may take before it
/// counts as failed (and the blend is halved): an arc grazing an obstacle would need ever
/// shorter steps, while a smaller blend, closer to the certified edges, is proven in a few.
pub(crate) const BLEND_PROBES: usize = 256;

/// Stages along the lines of the whole path.
const LINE_STAGES: f64 = 1000.0;

/// Limits are used shrunk by this factor, against rounding.
const SAFETY: f64 = 1.0 - 1e-9;

/// Waypoints closer than this (joint-space distance) are one.
const SAME: f64 = 1e-12;

/// Turning angles below this are no corner (no blend, no stop).
const STRAIGHT: f64 = 1e-9;

/// Turning angles above this (a reversal) cannot be blended: the corner stays a stop.
const REVERSAL: f64 = PI - 1e-6;

/// What a trajectory may do: the arm's per-joint velocity and acceleration limits
/// ([`JointRateLimits`], `cspace-arm`'s: they describe the arm) and the corners' deviation
/// bound. Serialized flat: `{"max_velocity", "max_acceleration", "blend"}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryParams {
    /// Largest speed and acceleration of each joint.
    #[serde(flatten)]
    pub limits: JointRateLimits,
    /// Largest deviation of a corner's blend from the corner, radians of joint-space (L2)
    /// distance; 0 stops at every corner.
    pub blend: f64,
}

impl From<JointRateLimits> for TrajectoryParams {
    fn from(limits: JointRateLimits) -> Self {
        Self::new(limits)
    }
}

impl TrajectoryParams {
    /// The default blend deviation: 0.1 rad (MoveIt's default path tolerance).
    pub const DEFAULT_BLEND: f64 = 0.1;
    /// The largest blend deviation allowed, radians.
    pub const MAX_BLEND: f64 = 1e3;

    /// `limits` with the default blend.
    pub fn new(limits: JointRateLimits) -> Self {
        Self {
            limits,
            blend: Self::DEFAULT_BLEND,
        }
    }

    /// The same limits for all `dof` joints ([`JointRateLimits::uniform`]), the default blend.
    pub fn uniform(dof: usize, max_velocity: f64, max_acceleration: f64) -> Self {
        Self::new(JointRateLimits::uniform(
            dof,
            max_velocity,
            max_acceleration,
        ))
    }

    /// The default limits ([`JointRateLimits::defaults`]) and blend for `dof` joints.
    pub fn defaults(dof: usize) -> Self {
        Self::new(JointRateLimits::defaults(dof))
    }

    /// The same parameters with another blend deviation.
    pub fn with_blend(mut self, blend: f64) -> Self {
        self.blend = blend;
        self
    }

    /// Checks the parameters for an arm of `dof` joints: one limit per joint, each one
    /// [`JointRateLimits::allows`] (finite, from [`JointRateLimits::MIN_LIMIT`] to
    /// [`JointRateLimits::MAX_LIMIT`]); a blend finite, `≥ 0` and at most [`Self::MAX_BLEND`].
    ///
    /// # Errors
    /// [`PlanError::WrongDimension`] for a wrong count (`what` names the field),
    /// [`PlanError::BadParameter`] for a bad value (`name` is the field, `value` says which
    /// joint).
    pub fn validate(&self, dof: usize) -> Result<(), PlanError> {
        for (name, values) in [
            ("max_velocity", &self.limits.max_velocity),
            ("max_acceleration", &self.limits.max_acceleration),
        ] {
            if values.len() != dof {
                return Err(PlanError::WrongDimension {
                    what: name,
                    expected: dof,
                    got: values.len(),
                });
            }
            if let Some((j, v)) = values
                .iter()
                .enumerate()
                .find(|(_, v)| !JointRateLimits::allows(**v))
            {
                return Err(PlanError::BadParameter {
                    name,
                    value: format!("{v:?} (joint {j})"),
                    rule: "each joint's limit must be a finite number from 1e-6 to 1e6 \
                           (rad/s for max_velocity, rad/s² for max_acceleration)",
                });
            }
        }
        if !(self.blend.is_finite() && (0.0..=Self::MAX_BLEND).contains(&self.blend)) {
            return Err(PlanError::BadParameter {
                name: "blend",
                value: format!("{:?}", self.blend),
                rule: "the blend deviation must be a finite number of radians from 0 to 1000",
            });
        }
        Ok(())
    }
}

/// The state of a trajectory at one instant (a row of `trajectory.csv`, an entry of
/// [`TrajectoryReport::samples`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrajectorySample {
    /// Time, seconds from the start.
    pub t: f64,
    /// Joint positions, radians (the path unwrapped: continuous, not wrapped into `[0, 2π)`).
    pub q: Vec<f64>,
    /// Joint velocities, rad/s.
    pub v: Vec<f64>,
    /// Joint accelerations, rad/s².
    pub a: Vec<f64>,
}

/// One piece of the blended path.
#[derive(Clone, Debug)]
enum Segment {
    /// `q(s) = start + s·dir`, `s ∈ [0, length]`, ending exactly at `end`.
    Line {
        start: Vec<f64>,
        end: Vec<f64>,
        dir: Vec<f64>,
        length: f64,
    },
    /// `q(φ) = center + radius·(cos φ·x + sin φ·y)`, `φ = s / radius ∈ [0, angle]`.
    Arc {
        center: Vec<f64>,
        x: Vec<f64>,
        y: Vec<f64>,
        radius: f64,
        angle: f64,
    },
}

impl Segment {
    fn length(&self) -> f64 {
        match self {
            Segment::Line { length, .. } => *length,
            Segment::Arc { radius, angle, .. } => radius * angle,
        }
    }

    /// Position, first and second derivative by arc length at `s` (local).
    fn eval(&self, s: f64, q: &mut [f64], d1: &mut [f64], d2: &mut [f64]) {
        match self {
            Segment::Line {
                start,
                end,
                dir,
                length,
            } => {
                if s >= *length {
                    q.copy_from_slice(end);
                } else {
                    for ((q, &a), &d) in q.iter_mut().zip(start).zip(dir) {
                        *q = a + s * d;
                    }
                }
                d1.copy_from_slice(dir);
                d2.fill(0.0);
            }
            Segment::Arc {
                center,
                x,
                y,
                radius,
                ..
            } => {
                let (sin, cos) = (s / radius).sin_cos();
                for j in 0..q.len() {
                    q[j] = center[j] + radius * (cos * x[j] + sin * y[j]);
                    d1[j] = -sin * x[j] + cos * y[j];
                    d2[j] = -(cos * x[j] + sin * y[j]) / radius;
                }
            }
        }
    }
}

/// One stage of the parameterization: constant `s̈ = u` from `s` over `len`.
#[derive(Clone, Copy, Debug)]
struct Stage {
    /// Arc length at the stage's start.
    s: f64,
    /// Its length.
    len: f64,
    /// `ṡ²` at its start.
    x: f64,
    /// `s̈` along it.
    u: f64,
    /// Time at its start.
    t: f64,
    /// Its segment.
    seg: usize,
}

/// A time-parameterized motion along a blended path: see the [module docs](self).
#[derive(Clone, Debug)]
pub struct Trajectory {
    dof: usize,
    segments: Vec<Segment>,
    /// Arc length at each segment's start.
    seg_start: Vec<f64>,
    stages: Vec<Stage>,
    duration: f64,
    params: TrajectoryParams,
    blends: usize,
    stops: usize,
    certified: bool,
    start: Vec<f64>,
    end: Vec<f64>,
}

impl Trajectory {
    /// How long the motion takes, seconds.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The parameters it was made with.
    pub fn params(&self) -> &TrajectoryParams {
        &self.params
    }

    /// Whether the whole timed motion is certified collision-free (a certified validator
    /// checked every blend; the lines are pieces of the path's certified edges).
    pub fn certified(&self) -> bool {
        self.certified
    }

    /// Corners replaced by a blend.
    pub fn blends(&self) -> usize {
        self.blends
    }

    /// Corners where the motion stops (reversals, blends that failed at every size, or a blend
    /// of 0).
    pub fn stops(&self) -> usize {
        self.stops
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Joint-space length of the blended path.
    pub fn length(&self) -> f64 {
        self.seg_start.last().copied().unwrap_or(0.0)
            + self.segments.last().map_or(0.0, Segment::length)
    }

    /// The state at time `t` (clamped into `[0, duration]`): at 0 the path's start at rest, at
    /// the duration its goal at rest, exactly.
    pub fn at(&self, t: f64) -> TrajectorySample {
        let n = self.dof;
        let mut out = TrajectorySample {
            t,
            q: self.start.clone(),
            v: vec![0.0; n],
            a: vec![0.0; n],
        };
        let Some(last) = self.stages.last() else {
            return out;
        };
        let t = if t.is_nan() {
            0.0
        } else {
            t.clamp(0.0, self.duration)
        };
        out.t = t;
        let (stage, tau, at_end) = if t >= self.duration {
            (last, t - last.t, true)
        } else {
            let i = self
                .stages
                .partition_point(|st| st.t <= t)
                .saturating_sub(1);
            (&self.stages[i], t - self.stages[i].t, false)
        };
        let sdot0 = stage.x.sqrt();
        let local = (sdot0 * tau + 0.5 * stage.u * tau * tau).clamp(0.0, stage.len);
        let sdot = if at_end {
            0.0
        } else {
            (sdot0 + stage.u * tau).max(0.0)
        };
        let seg = &self.segments[stage.seg];
        let s = stage.s - self.seg_start[stage.seg] + local;
        let mut d1 = vec![0.0; n];
        let mut d2 = vec![0.0; n];
        seg.eval(s, &mut out.q, &mut d1, &mut d2);
        let x = sdot * sdot;
        // `+ 0.0` turns a −0 into 0 (a joint at rest reads 0, not -0.0, in the CSV).
        for j in 0..n {
            out.v[j] = d1[j] * sdot + 0.0;
            out.a[j] = d1[j] * stage.u + d2[j] * x + 0.0;
        }
        if t <= 0.0 {
            out.q.copy_from_slice(&self.start);
        }
        if at_end {
            out.q.copy_from_slice(&self.end);
        }
        out
    }

    /// The sample times at step `dt`: `0, dt, 2·dt, …` while before the end, then the end
    /// time exactly (a zero-length trajectory has the one time 0).
    ///
    /// # Errors
    /// [`PlanError::BadParameter`] (`dt`) when `dt` is not a finite number `> 0` or would give
    /// more than [`MAX_TRAJECTORY_SAMPLES`] samples.
    pub fn sample_times(&self, dt: f64) -> Result<Vec<f64>, PlanError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(PlanError::BadParameter {
                name: "dt",
                value: format!("{dt:?}"),
                rule: "the sample step must be a finite number of seconds > 0",
            });
        }
        let steps = (self.duration / dt).ceil();
        if steps.is_nan() || steps >= MAX_TRAJECTORY_SAMPLES as f64 {
            return Err(PlanError::BadParameter {
                name: "dt",
                value: format!("{dt:?} (for a trajectory of {:.6} s)", self.duration),
                rule: "the trajectory would have more than MAX_TRAJECTORY_SAMPLES (1 000 000) \
                       samples: use a larger step",
            });
        }
        let mut times: Vec<f64> = (0..steps as usize)
            .map(|k| k as f64 * dt)
            // A step that lands within a hair of the end is the end.
            .filter(|&t| t < self.duration - 1e-9 * dt)
            .collect();
        times.push(self.duration);
        Ok(times)
    }

    /// The states at [`Self::sample_times`]`(dt)`.
    ///
    /// # Errors
    /// As [`Self::sample_times`].
    pub fn sample(&self, dt: f64) -> Result<Vec<TrajectorySample>, PlanError> {
        Ok(self
            .sample_times(dt)?
            .into_iter()
            .map(|t| self.at(t))
            .collect())
    }
}

/// Unwraps `configs` in `space`: each waypoint is moved by whole turns on wrapping joints so
/// that it lies within π of the previous one. A continuous path is returned unchanged, bit for
/// bit.
fn unwrap(space: Option<&JointSpace>, configs: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let Some(space) = space else {
        return configs.to_vec();
    };
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(configs.len());
    let mut offset = vec![0.0; space.dim()];
    for q in configs {
        let mut w = q.clone();
        if let Some(prev) = out.last() {
            for (j, kind) in space.joints().iter().enumerate().take(w.len()) {
                if matches!(kind, JointKind::Wrapping) {
                    let d = q[j] + offset[j] - prev[j];
                    if d.abs() > PI {
                        offset[j] -= (d / TAU).round() * TAU;
                    }
                    if offset[j] != 0.0 {
                        w[j] = q[j] + offset[j];
                    }
                }
            }
        }
        out.push(w);
    }
    out
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (y - x) * (y - x))
        .sum::<f64>()
        .sqrt()
}

fn unit(a: &[f64], b: &[f64]) -> Vec<f64> {
    let d = dist(a, b);
    a.iter().zip(b).map(|(x, y)| (y - x) / d).collect()
}

/// A corner's blend: the arc and how far it reaches along each segment.
struct Blend {
    arc: Segment,
    reach: f64,
}

/// The blend at corner `q` between directions `y1` (in) and `y2` (out) reaching `reach` along
/// each, turning by `alpha`.
fn blend_arc(q: &[f64], y1: &[f64], y2: &[f64], alpha: f64, reach: f64) -> Segment {
    let half = 0.5 * alpha;
    let radius = reach / half.tan();
    let towards = unit(y1, y2); // y2 − y1, normalized: from the corner to the centre
    let to_centre = radius / half.cos();
    let center: Vec<f64> = q
        .iter()
        .zip(&towards)
        .map(|(&c, &d)| c + to_centre * d)
        .collect();
    let start: Vec<f64> = q.iter().zip(y1).map(|(&c, &d)| c - reach * d).collect();
    let x = unit(&center, &start);
    Segment::Arc {
        center,
        x,
        y: y1.to_vec(),
        radius,
        angle: alpha,
    }
}

/// An upper bound on `|−sin φ·a + cos φ·b|` over `φ ∈ [0, angle]` (`0 ≤ angle ≤ π`): the
/// sinusoid's amplitude `√(a² + b²)` when one of its peaks lies in the interval, else the larger
/// of its two end values (a sinusoid is monotone between its peaks), widened by a few ulps.
pub(crate) fn sinusoid_max(a: f64, b: f64, angle: f64) -> f64 {
    let amplitude = a.hypot(b);
    // f(φ) = amplitude·cos(φ + θ) with θ = atan2(a, b): peaks of |f| at φ ≡ −θ (mod π).
    let peak = (-a.atan2(b)).rem_euclid(PI);
    let bound = if peak <= angle + 1e-9 || peak >= PI - 1e-9 {
        amplitude
    } else {
        let (sin, cos) = angle.sin_cos();
        b.abs().max((-sin * a + cos * b).abs())
    };
    (bound * (1.0 + 1e-12)).min(amplitude * (1.0 + 1e-12))
}

/// The largest path speed along a line of direction `dir` (unit) within the joints' speed
/// limits `vmax`.
fn line_speed(dir: &[f64], vmax: &[f64]) -> f64 {
    dir.iter()
        .zip(vmax)
        .filter(|(d, _)| **d != 0.0)
        .map(|(d, v)| v / d.abs())
        .fold(f64::INFINITY, f64::min)
}

/// The reach of the smallest blend at corner `q` (directions `y1` in, `y2` out, turning by
/// `alpha`) that the path can take at the top speed of both adjoining lines with the arc's
/// centripetal part using at most [`BLEND_ACCELERATION_SHARE`] of every joint's acceleration
/// limit: a larger blend would not be faster, only farther from the validated path (and
/// dearer to certify).
fn speed_reach(q: &[f64], y1: &[f64], y2: &[f64], alpha: f64, params: &TrajectoryParams) -> f64 {
    let top = line_speed(y1, &params.limits.max_velocity)
        .min(line_speed(y2, &params.limits.max_velocity));
    if !top.is_finite() {
        return f64::INFINITY;
    }
    // The arc's radial direction does not depend on its size: take the unit-reach arc's.
    let Segment::Arc { x, y, .. } = blend_arc(q, y1, y2, alpha, 1.0) else {
        return f64::INFINITY;
    };
    // A joint's centripetal acceleration is ṡ²·|cos φ·xⱼ + sin φ·yⱼ|/r along the arc.
    let radius = x
        .iter()
        .zip(&y)
        .zip(&params.limits.max_acceleration)
        .map(|((&xj, &yj), &a)| {
            top * top * sinusoid_max(-yj, xj, alpha) / (BLEND_ACCELERATION_SHARE * a)
        })
        .fold(0.0, f64::max);
    radius * (0.5 * alpha).tan()
}

/// Whether the arc passes the validator.
fn arc_valid(arc: &Segment, v: &mut MotionValidator<'_>) -> bool {
    let Segment::Arc {
        center,
        x,
        y,
        radius,
        angle,
    } = arc
    else {
        return true;
    };
    let at = |lambda: f64, out: &mut [f64]| {
        let (sin, cos) = (lambda * angle).sin_cos();
        for j in 0..out.len() {
            out[j] = center[j] + radius * (cos * x[j] + sin * y[j]);
        }
    };
    let speed: Vec<f64> = x
        .iter()
        .zip(y)
        .map(|(&a, &b)| radius * angle * sinusoid_max(a, b, *angle))
        .collect();
    v.curve_valid_within(&at, &speed, BLEND_PROBES)
}

/// The time-optimal trajectory along `path` under `params`, blending its corners (see the
/// [module docs](self)). With `validator`, every blend is checked in its edge mode (shrunk, or
/// left a stop, when it fails) and the trajectory is [`Trajectory::certified`] when the mode is
/// certified; without one, blends are not checked and the trajectory is not certified.
///
/// # Errors
/// A bad parameter ([`TrajectoryParams::validate`]), an empty path, waypoints of the wrong
/// length or with a non-finite angle ([`PlanError::BadParameter`] named `path`,
/// [`PlanError::WrongDimension`]).
pub fn time_parameterize(
    path: &Path,
    params: &TrajectoryParams,
    validator: Option<&mut MotionValidator<'_>>,
) -> Result<Trajectory, PlanError> {
    let space = validator.as_ref().map(|v| v.space().clone());
    build(space.as_ref(), path, params, validator)
}

/// [`time_parameterize`] without collision checks for a path in `space`, whose wrapping joints
/// say how to unwrap it (blends unchecked, not certified).
///
/// # Errors
/// As [`time_parameterize`].
pub fn time_parameterize_in(
    space: &JointSpace,
    path: &Path,
    params: &TrajectoryParams,
) -> Result<Trajectory, PlanError> {
    build(Some(space), path, params, None)
}

fn build(
    space: Option<&JointSpace>,
    path: &Path,
    params: &TrajectoryParams,
    mut validator: Option<&mut MotionValidator<'_>>,
) -> Result<Trajectory, PlanError> {
    let dof = space.map_or(params.limits.max_velocity.len(), JointSpace::dim);
    params.validate(dof)?;
    let Some(first) = path.configs.first() else {
        return Err(PlanError::BadParameter {
            name: "path",
            value: "no waypoints".into(),
            rule: "a trajectory needs a path of at least one configuration",
        });
    };
    for q in &path.configs {
        if q.len() != dof {
            return Err(PlanError::WrongDimension {
                what: "a path waypoint",
                expected: dof,
                got: q.len(),
            });
        }
        if q.iter().any(|a| !a.is_finite()) {
            return Err(PlanError::BadParameter {
                name: "path",
                value: format!("{q:?}"),
                rule: "every waypoint's angles must be finite",
            });
        }
    }
    let start = first.clone();
    let unwrapped = unwrap(space, &path.configs);
    let end = unwrapped.last().cloned().unwrap_or_else(|| start.clone());
    // Distinct waypoints (the goal kept exact).
    let mut w: Vec<Vec<f64>> = vec![start.clone()];
    for q in unwrapped.iter().skip(1) {
        if let Some(last) = w.last()
            && dist(last, q) < SAME
        {
            if w.len() > 1 {
                w.pop();
                w.push(q.clone());
            }
            continue;
        }
        w.push(q.clone());
    }
    let certified = validator
        .as_ref()
        .is_some_and(|v| v.mode() == crate::EdgeMode::Certified);
    let mut trajectory = Trajectory {
        dof,
        segments: Vec::new(),
        seg_start: Vec::new(),
        stages: Vec::new(),
        duration: 0.0,
        params: params.clone(),
        blends: 0,
        stops: 0,
        certified,
        start,
        end,
    };
    if w.len() < 2 {
        return Ok(trajectory);
    }
    // Corners: blend, or stop.
    let m = w.len();
    let lengths: Vec<f64> = w.windows(2).map(|p| dist(&p[0], &p[1])).collect();
    let dirs: Vec<Vec<f64>> = w.windows(2).map(|p| unit(&p[0], &p[1])).collect();
    let mut blends: Vec<Option<Blend>> = Vec::with_capacity(m);
    let mut stop = vec![false; m];
    blends.push(None);
    for i in 1..m - 1 {
        let (y1, y2) = (&dirs[i - 1], &dirs[i]);
        let cos: f64 = y1.iter().zip(y2).map(|(a, b)| a * b).sum();
        let alpha = cos.clamp(-1.0, 1.0).acos();
        if alpha < STRAIGHT {
            blends.push(None);
            continue;
        }
        if alpha > REVERSAL || params.blend <= 0.0 {
            stop[i] = true;
            trajectory.stops += 1;
            blends.push(None);
            continue;
        }
        // Deviation δ ⇒ reach ℓ = δ·sin(α/2)/(1 − cos(α/2)), 1 − cos written as 2 sin²(α/4).
        let quarter = (0.25 * alpha).sin();
        let mut reach = (params.blend * (0.5 * alpha).sin() / (2.0 * quarter * quarter))
            .min(speed_reach(&w[i], y1, y2, alpha, params))
            .min(0.5 * lengths[i - 1])
            .min(0.5 * lengths[i]);
        let mut found = None;
        for _ in 0..=BLEND_HALVINGS {
            let arc = blend_arc(&w[i], y1, y2, alpha, reach);
            let ok = match validator.as_deref_mut() {
                Some(v) => arc_valid(&arc, v),
                None => true,
            };
            if ok {
                found = Some(Blend { arc, reach });
                break;
            }
            reach *= 0.5;
        }
        if found.is_some() {
            trajectory.blends += 1;
        } else {
            stop[i] = true;
            trajectory.stops += 1;
        }
        blends.push(found);
    }
    blends.push(None);
    if let Some(v) = validator.as_deref()
        && v.stopped().is_some()
    {
        trajectory.certified = false;
    }
    // Segments: the lines between the blends, the blends; and where the motion must stop.
    let mut stop_at: Vec<f64> = Vec::new(); // arc lengths of stops
    let mut s = 0.0;
    let reach = |b: &Option<Blend>| b.as_ref().map_or(0.0, |b| b.reach);
    for i in 0..m - 1 {
        let (a, b) = (&w[i], &w[i + 1]);
        let (ra, rb) = (reach(&blends[i]), reach(&blends[i + 1]));
        let dir = &dirs[i];
        let line_start: Vec<f64> = if ra > 0.0 {
            a.iter().zip(dir).map(|(&q, &d)| q + ra * d).collect()
        } else {
            a.clone()
        };
        let line_end: Vec<f64> = if rb > 0.0 {
            b.iter().zip(dir).map(|(&q, &d)| q - rb * d).collect()
        } else {
            b.clone()
        };
        let length = (lengths[i] - ra - rb).max(0.0);
        if length > SAME {
            trajectory.seg_start.push(s);
            trajectory.segments.push(Segment::Line {
                start: line_start,
                end: line_end,
                dir: dir.clone(),
                length,
            });
            s += length;
        }
        if stop[i + 1] {
            stop_at.push(s);
        }
        if let Some(bl) = &blends[i + 1] {
            trajectory.seg_start.push(s);
            s += bl.arc.length();
            trajectory.segments.push(bl.arc.clone());
        }
    }
    parameterize(&mut trajectory, &stop_at);
    Ok(trajectory)
}

/// One linear constraint `p·u + q·x ≤ a` on a stage (`u = s̈`, `x = ṡ²` at its start).
#[derive(Clone, Copy, Debug)]
struct Lin {
    p: f64,
    q: f64,
    a: f64,
}

/// The constraints of a stage from `s0` to `s1` (local arc lengths) of `seg`: the joints'
/// accelerations at every point of the stage within the limits, and their velocities.
fn stage_constraints(
    seg: &Segment,
    s0: f64,
    s1: f64,
    vmax: &[f64],
    amax: &[f64],
    out: &mut Vec<Lin>,
) {
    out.clear();
    let delta = s1 - s0;
    let mut xcap = f64::INFINITY;
    match seg {
        Segment::Line { dir, .. } => {
            let mut ucap = f64::INFINITY;
            for ((&d, &v), &a) in dir.iter().zip(vmax).zip(amax) {
                let d = d.abs();
                if d > 0.0 {
                    ucap = ucap.min(a / d);
                    xcap = xcap.min((v / d) * (v / d));
                }
            }
            out.push(Lin {
                p: 1.0,
                q: 0.0,
                a: ucap,
            });
            out.push(Lin {
                p: -1.0,
                q: 0.0,
                a: ucap,
            });
        }
        Segment::Arc { x, y, radius, .. } => {
            let (phi0, phi1) = (s0 / radius, s1 / radius);
            let (sin, cos) = (0.5 * (phi0 + phi1)).sin_cos();
            let h = 0.5 * (phi1 - phi0);
            for j in 0..x.len() {
                let pj = -sin * x[j] + cos * y[j];
                let qj = -(cos * x[j] + sin * y[j]) / radius;
                let e = h * (x[j] * x[j] + y[j] * y[j]).sqrt();
                let a = amax[j];
                for sigma in [1.0, -1.0] {
                    let q = sigma * qj + e / radius;
                    for tau in [1.0, -1.0] {
                        let p = sigma * pj + tau * e;
                        out.push(Lin { p, q, a });
                        out.push(Lin {
                            p: p + 2.0 * delta * q,
                            q,
                            a,
                        });
                    }
                }
                let m = pj.abs() + e;
                if m > 0.0 {
                    xcap = xcap.min((vmax[j] / m) * (vmax[j] / m));
                }
            }
        }
    }
    if xcap.is_finite() {
        out.push(Lin {
            p: 0.0,
            q: 1.0,
            a: xcap,
        });
        out.push(Lin {
            p: 2.0 * delta,
            q: 1.0,
            a: xcap,
        });
    }
}

/// The tightest bounds on `u` at `x`: (lower, index of the lower, upper, index of the upper).
fn u_bounds(cons: &[Lin], x: f64) -> (f64, usize, f64, usize) {
    let (mut lo, mut lk, mut up, mut uk) =
        (f64::NEG_INFINITY, usize::MAX, f64::INFINITY, usize::MAX);
    for (k, c) in cons.iter().enumerate() {
        if c.p > 0.0 {
            let b = (c.a - c.q * x) / c.p;
            if b < up {
                up = b;
                uk = k;
            }
        } else if c.p < 0.0 {
            let b = (c.a - c.q * x) / c.p;
            if b > lo {
                lo = b;
                lk = k;
            }
        }
    }
    (lo, lk, up, uk)
}

/// The largest `x ≥ 0` with some `u` meeting every constraint (`x = 0, u = 0` always does when
/// every `a ≥ 0`). The feasible `x` form an interval; starting from the cap of the `x`-only
/// constraints, each step jumps to the root of the active pair's gap `upper(x) − lower(x)`, a
/// line above the concave gap, so the steps approach the largest feasible `x` from above and
/// stop on it after at most a few active pairs.
fn max_x(cons: &[Lin]) -> f64 {
    let mut x = f64::INFINITY;
    for c in cons {
        if c.p == 0.0 && c.q > 0.0 {
            x = x.min(c.a / c.q);
        }
    }
    if !x.is_finite() {
        x = 1e300;
    }
    let mut x = x.max(0.0);
    for _ in 0..64 {
        let (lo, lk, up, uk) = u_bounds(cons, x);
        if lo <= up + 1e-12 * (1.0 + lo.abs() + up.abs()) {
            return x;
        }
        let (cl, cu) = (cons[lk], cons[uk]);
        // upper(x) = a1 − b1·x, lower(x) = a2 − b2·x.
        let (a1, b1) = (cu.a / cu.p, cu.q / cu.p);
        let (a2, b2) = (cl.a / cl.p, cl.q / cl.p);
        let slope = b1 - b2;
        if slope.is_nan() || slope <= 0.0 {
            return 0.0;
        }
        let next = ((a1 - a2) / slope).max(0.0);
        x = if next < x { next } else { x * (1.0 - 1e-12) };
    }
    0.0
}

/// Backward reachability then the greedy forward pass over the stages of `trajectory`'s
/// segments (stops at the arc lengths `stop_at`), filling its stages and duration.
fn parameterize(trajectory: &mut Trajectory, stop_at: &[f64]) {
    let params = &trajectory.params;
    let vmax: Vec<f64> = params
        .limits
        .max_velocity
        .iter()
        .map(|v| v * SAFETY)
        .collect();
    let amax: Vec<f64> = params
        .limits
        .max_acceleration
        .iter()
        .map(|a| a * SAFETY)
        .collect();
    let total = trajectory.length();
    let step = total / LINE_STAGES;
    let mut stages: Vec<Stage> = Vec::new();
    for (k, seg) in trajectory.segments.iter().enumerate() {
        let len = seg.length();
        let mut n = (len / step).ceil().max(2.0);
        if let Segment::Arc { angle, .. } = seg {
            n = n.max((angle / MAX_ARC_STEP).ceil());
        }
        let n = n as usize;
        let s0 = trajectory.seg_start[k];
        for i in 0..n {
            let a = len * i as f64 / n as f64;
            let b = len * (i + 1) as f64 / n as f64;
            stages.push(Stage {
                s: s0 + a,
                len: b - a,
                x: 0.0,
                u: 0.0,
                t: 0.0,
                seg: k,
            });
        }
    }
    let n = stages.len();
    // hi[i]: the largest ṡ² at stage i's start from which the end is reachable at rest.
    let mut hi = vec![0.0; n + 1];
    let mut stop_here = vec![false; n + 1];
    for &s in stop_at {
        let i = stages.partition_point(|st| st.s < s - SAME * 0.5);
        if i <= n {
            stop_here[i] = true;
        }
    }
    let mut cons = Vec::new();
    // Stage i's limits, and that the next stage's x stays within its reachable bound.
    let stage_into = |st: Stage, hi_next: f64, cons: &mut Vec<Lin>| {
        let s0 = st.s - trajectory.seg_start[st.seg];
        stage_constraints(
            &trajectory.segments[st.seg],
            s0,
            s0 + st.len,
            &vmax,
            &amax,
            cons,
        );
        cons.push(Lin {
            p: 2.0 * st.len,
            q: 1.0,
            a: hi_next,
        });
    };
    for i in (0..n).rev() {
        let st = stages[i];
        stage_into(st, hi[i + 1], &mut cons);
        cons.push(Lin {
            p: -2.0 * st.len,
            q: -1.0,
            a: 0.0,
        });
        hi[i] = if stop_here[i] { 0.0 } else { max_x(&cons) };
    }
    // Forward: the largest admissible s̈ at each stage.
    let mut x = 0.0;
    let mut t = 0.0;
    for i in 0..n {
        let st = stages[i];
        stage_into(st, hi[i + 1], &mut cons);
        let (_, _, mut u, _) = u_bounds(&cons, x);
        if !u.is_finite() {
            u = 0.0;
        }
        let next = (x + 2.0 * st.len * u).clamp(0.0, hi[i + 1]);
        // The s̈ that lands exactly on the clamped next value.
        let u = (next - x) / (2.0 * st.len);
        let speeds = x.sqrt() + next.sqrt();
        let dt = if speeds > 0.0 {
            2.0 * st.len / speeds
        } else {
            0.0
        };
        stages[i].x = x;
        stages[i].u = u;
        stages[i].t = t;
        t += dt;
        x = next;
    }
    trajectory.stages = stages;
    trajectory.duration = t;
}

/// The header of a trajectory's CSV for `dof` joints: `t,q0,…,q{n-1},v0,…,a0,…`.
fn csv_header(dof: usize) -> String {
    let mut cols = vec!["t".to_string()];
    for prefix in ["q", "v", "a"] {
        cols.extend((0..dof).map(|j| format!("{prefix}{j}")));
    }
    cols.join(",")
}

/// Samples as CSV text: a header `t,q0,…,q{n-1},v0,…,a0,…`, then one row per sample, every number with round-trip
/// precision (`numpy.loadtxt(f, delimiter=",", skiprows=1)` reads back the same floats).
///
/// # Example
/// ```
/// use cspace_arm::JointSpace;
/// use cspace_prm::{Path, TrajectoryParams, time_parameterize_in, trajectory::trajectory_csv};
/// let space = JointSpace::torus(1);
/// let path = Path::new(&space, vec![vec![0.0], vec![1.0]]);
/// let tr = time_parameterize_in(&space, &path, &TrajectoryParams::uniform(1, 1.0, 2.0))?;
/// let csv = trajectory_csv(1, &tr.sample(0.5)?);
/// let rows: Vec<&str> = csv.lines().collect();
/// assert_eq!(rows[0], "t,q0,v0,a0");
/// // 0, 0.5, 1.0, 1.5, then the end: 1.5 s and a nanosecond (the limits are kept with a
/// // relative margin of 1e-9), so that no two rows are more than `dt` apart.
/// assert_eq!(rows.len(), 1 + 5, "{csv}");
/// let end = rows[5];
/// assert!(end.starts_with("1.5") && end.contains(",1.0,0.0,"), "{end}");
/// # Ok::<(), cspace_prm::PlanError>(())
/// ```
pub fn trajectory_csv(dof: usize, samples: &[TrajectorySample]) -> String {
    use std::fmt::Write as _;
    let mut out = csv_header(dof);
    out.push('\n');
    for s in samples {
        let _ = write!(out, "{:?}", s.t);
        for x in s.q.iter().chain(&s.v).chain(&s.a) {
            let _ = write!(out, ",{x:?}");
        }
        out.push('\n');
    }
    out
}

/// The content of `trajectory.json`: `{"duration_s", "dt", "max_velocity", "max_acceleration",
/// "blend", "certified", "blends", "stops", "samples": [{"t", "q", "v", "a"}, …]}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryReport {
    /// How long the motion takes, s.
    pub duration_s: f64,
    /// The sample step, s (the last sample is at `duration_s`).
    pub dt: f64,
    /// Joint speed limits, rad/s.
    pub max_velocity: Vec<f64>,
    /// Joint acceleration limits, rad/s².
    pub max_acceleration: Vec<f64>,
    /// The corners' deviation bound, rad.
    pub blend: f64,
    /// Whether the whole timed motion is certified collision-free.
    pub certified: bool,
    /// Corners blended.
    pub blends: usize,
    /// Corners where the motion stops.
    pub stops: usize,
    /// The samples (the rows of `trajectory.csv`).
    pub samples: Vec<TrajectorySample>,
}

impl TrajectoryReport {
    /// The report of `trajectory` sampled at `dt`.
    ///
    /// # Errors
    /// As [`Trajectory::sample_times`].
    pub fn new(trajectory: &Trajectory, dt: f64) -> Result<Self, PlanError> {
        Ok(Self::of_samples(trajectory, dt, &trajectory.sample(dt)?))
    }

    /// The report of `trajectory` with its samples at `dt` already taken.
    pub fn of_samples(trajectory: &Trajectory, dt: f64, samples: &[TrajectorySample]) -> Self {
        let p = trajectory.params();
        Self {
            duration_s: trajectory.duration(),
            dt,
            max_velocity: p.limits.max_velocity.clone(),
            max_acceleration: p.limits.max_acceleration.clone(),
            blend: p.blend,
            certified: trajectory.certified(),
            blends: trajectory.blends(),
            stops: trajectory.stops(),
            samples: samples.to_vec(),
        }
    }
}
