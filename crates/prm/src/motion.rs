//! Motion validation: whether the straight joint-space motion between two configurations (the
//! short way round on wrapping joints) is collision-free.
//!
//! Two modes, [`EdgeMode::Discrete`] and [`EdgeMode::Certified`].
//!
//! # Discrete
//! Configurations along the edge are checked at a joint-space (L2) step of at most
//! `resolution`: the ends first, then the interior points in bisection (van der Corput) order,
//! stopping at the first collision. A thin obstacle between two checked points is missed.
//! An edge has at most [`MAX_DISCRETE_STEPS`] steps: a resolution that would need more on the
//! arm's longest possible edge is refused ([`MotionValidator::new`]).
//!
//! Over a checker with a vectorized batch path ([`CollisionChecker::batches`]: exact and the
//! circle tree in worlds of at most 32 discs, no self-collision) the interior points are
//! checked as a **rake** instead (VAMP's, Thomason et al., ICRA 2024): the bisection order taken
//! [`cspace_collision::LANES`] points at a time, each round's points checked together by
//! [`CollisionChecker::collides_batch`]. Each round is spread evenly over the edge (the first:
//! its middle, quarters and eighths; the next ones fill the gaps at half the spacing), all lanes
//! advancing together, and the first round with a collision ends the edge. The points checked
//! and their verdicts are the same as one at a time (`collides_batch` answers `collides` bit for
//! bit), so every edge gets the same verdict and plans and roadmaps are the same for a seed;
//! only the number of checks counted on a colliding edge differs (every configuration of the
//! rounds run counts, up to `LANES − 1` past the first collision).
//! A roadmap build checks each task's edges together (`packed.rs`,
//! `MotionValidator::motions_valid_packed`): the first rounds of all of them side by side in one
//! batch, then the next rounds of the edges still free, and so on, so that edges of one or two
//! interior points (most of a roadmap's) share lane groups instead of each filling one with
//! copies. Every edge checks its own rake's points round for round: the same verdicts and the
//! same checks counted, in fewer batches.
//! A planner extending a tree asks for the new end and the edge to it in one call
//! ([`MotionValidator::end_and_motion_valid`]): the end is checked on its own first (where most
//! refused extensions collide), then the edge's rake. A single check through the culling
//! places the links two at a time and tests each pair before placing the next (a colliding
//! configuration stops at its first colliding pair), its circle tests four obstacles per
//! 256-bit AVX2 step where the processor has them: the same links and obstacles asked in the
//! same order, so the same verdicts.
//!
//! # Certified (conservative advancement)
//! An edge from `a` to `b` is the motion `q(t) = a + t·Δ`, `t ∈ [0, 1]`, `Δ` the short-way
//! difference. For each link `i` let `Bᵢ` bound how far any point of link `i` (its capsule
//! included) moves per unit of `t` ([`PlanarArm::link_motion_bounds`] of `Δ`):
//!
//! - **relative angles**: turning joint `j` carries every later link along arcs of radius at most
//!   `rⱼ`, the distance from joint `j` to the farthest point it carries on link `i`, so
//!   `Bᵢ = Σ_{j≤i} (l_j + … + l_i + ρ)·|Δθⱼ|` with `ρ` the capsule radius;
//! - **absolute angles**: `θⱼ` turns link `j` about its own start and only translates the links
//!   beyond it, so `Bᵢ = Σ_{j<i} l_j·|Δθⱼ| + (l_i + ρ)·|Δθᵢ|`;
//! - **capsules**: every point within `ρ` of the segment moves with it, which is the `+ ρ` above
//!   (for segments `ρ = 0`).
//!
//! Chords are shorter than arcs, so over a sub-motion of length `s` (in `t`) no point of link `i`
//! moves farther than `s·Bᵢ`. If link `i` has clearance `cᵢ` at `q(t)` (the distance to the
//! nearest obstacle, or a lower bound of it, from the checker's
//! [`CollisionChecker::link_clearances_into`]), it cannot touch an obstacle while
//! `s·Bᵢ < cᵢ`. With self-collision on, the distance between links `i` and `j` shrinks at most
//! by `s·(Bᵢ + Bⱼ)`, so the step uses `Bᵢ + Mᵢ` with `Mᵢ` the largest bound of a link that can
//! touch link `i`. A probe at `t` therefore certifies the interval
//! `|t' − t| ≤ r(t) = min_i cᵢ / (Bᵢ + Mᵢ)` (shrunk by a factor `1 − 10⁻⁶`).
//!
//! The validator certifies `[0, r(0)]` and `[1 − r(1), 1]` from the ends, then probes the middle
//! of every gap left, breadth first (collisions are found early), splitting it around the
//! certified interval of the probe. A probe whose clearance falls under
//! [`CERTIFIED_EPSILON`] refuses the edge as colliding, which makes the process terminate: every
//! accepted probe certifies at least `ε / max_i(Bᵢ + Mᵢ)` either way, so gaps shorter than twice
//! that always close. The number of probes per edge is bounded too
//! ([`MotionValidator::with_probe_limit`]); an edge that exceeds it is refused.
//!
//! An edge accepted in certified mode is collision-free along its whole continuous motion under
//! the exact geometry of the checker's world, for any checker whose clearances are exact or
//! lower bounds ([`Clearances::certify`]); a checker without clearances cannot certify, and
//! [`MotionValidator::new`] says so ([`PlanError::CannotCertify`]).
//!
//! # Collision checks
//! Every configuration evaluated counts as one collision check ([`MotionValidator::checks`]);
//! a rake round and the certified screen (its three tests in one batch, over a checker with a
//! batch path) count all their configurations.
//! For checkers with exact or conservative verdicts ([`Verdicts`]) without self-collision, the
//! validator skips the link–obstacle pairs that cannot touch: obstacles beyond a link's reach
//! from the base, and, at each configuration, obstacles whose bounding circle misses the circle
//! around the link's midpoint (both grown by a conservative checker's margin). It asks the
//! checker's own [`CollisionChecker::link_hits`] for the rest, so the answers are the checker's.
//! An exact checker with a batch path whose every link reaches at most four discs (the seed
//! worlds) answers single checks itself instead: its small-world test takes four discs in one
//! branch-free step, which the culling cannot beat (the same verdicts, tested near contact).
//! For checkers with exact clearances, those of disc-only worlds are computed the same way
//! ([`cspace_collision::link_distance_below`], skipping discs that can't be nearer than the nearest
//! found so far); every other checker's come from its
//! [`CollisionChecker::link_clearances_into`].

use crate::space::{PlanningSpace, Source};
use crate::{PlanError, Stop, Termination};
use cspace_arm::{AngleConvention, JointKind, JointSpace, PlanarArm};
use cspace_collision::{
    Circle, Clearances, CollisionChecker, Obstacle, Verdicts, World, link_distance_below,
};
use nalgebra::{Point2, Vector2};
use serde::{Deserialize, Serialize};
use smallvec::{SmallVec, smallvec};
use std::collections::VecDeque;
use std::sync::OnceLock;
use wide::f64x4;

mod packed;

/// The most configurations a discrete edge check evaluates (as certified edges bound their
/// probes): `--resolution` must be at least the arm's longest possible edge
/// ([`JointSpace::max_extent`]: π per wrapping joint, the span per limited one, in L2) divided
/// by this.
pub const MAX_DISCRETE_STEPS: usize = 100_000;

/// `x` as a message shows it: plainly, or in scientific notation when plainly it would run to
/// hundreds of digits (`1e300`).
pub(crate) fn short_number(x: f64) -> String {
    let plain = x.to_string();
    if plain.len() > 24 {
        format!("{x:e}")
    } else {
        plain
    }
}

/// Certified mode refuses every configuration whose clearance is below this many metres.
pub const CERTIFIED_EPSILON: f64 = 1e-9;

/// Shrink factor applied to each certified interval, so its ends keep a positive clearance.
const SHRINK: f64 = 1.0 - 1e-6;

/// How edges (straight joint-space motions) are validated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "lowercase")]
pub enum EdgeMode {
    /// Check configurations along the edge at this joint-space (L2) step, in radians.
    Discrete {
        /// The step, `> 0`.
        resolution: f64,
    },
    /// Conservative advancement on the checker's clearance lower bounds: accepted edges are
    /// collision-free along their whole motion. The default; needs a checker with clearances
    /// ([`Clearances::certify`]).
    #[default]
    Certified,
}

impl EdgeMode {
    /// The default discrete step: 0.01 rad.
    pub const DEFAULT_RESOLUTION: f64 = 0.01;

    /// Discrete checking at the default step.
    pub fn discrete() -> Self {
        EdgeMode::Discrete {
            resolution: Self::DEFAULT_RESOLUTION,
        }
    }

    /// The mode's short name: `"discrete"` or `"certified"`.
    pub fn name(&self) -> &'static str {
        match self {
            EdgeMode::Discrete { .. } => "discrete",
            EdgeMode::Certified => "certified",
        }
    }

    /// The largest discrete step: π/16 rad (1/32 of a turn). A discrete edge is checked only at
    /// its steps, so a step of a sizeable part of the joint range checks little more than the
    /// edge's ends (a step of 100 rad accepts a straight edge through any obstacle); OMPL's
    /// default, 1 % of the space's extent, is 0.044 rad for two joints and 0.083 for seven.
    pub const MAX_RESOLUTION: f64 = std::f64::consts::PI / 16.0;

    /// Checks the parameters: a discrete resolution must be finite, `> 0` and at most
    /// [`MAX_RESOLUTION`](Self::MAX_RESOLUTION).
    pub fn validate(&self) -> Result<(), PlanError> {
        if let EdgeMode::Discrete { resolution } = *self {
            if !resolution.is_finite() || resolution <= 0.0 {
                return Err(PlanError::BadParameter {
                    name: "resolution",
                    value: short_number(resolution),
                    rule: "the discrete edge step must be a finite number > 0",
                });
            }
            if resolution > Self::MAX_RESOLUTION {
                return Err(PlanError::BadParameter {
                    name: "resolution",
                    value: short_number(resolution),
                    rule: "the discrete edge step may be at most π/16 ≈ 0.196 rad \
                           (EdgeMode::MAX_RESOLUTION): a coarser step checks little more \
                           than an edge's ends",
                });
            }
        }
        Ok(())
    }
}

impl std::str::FromStr for EdgeMode {
    type Err = String;
    /// `"discrete"` (at the default step) or `"certified"`.
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "discrete" => Ok(EdgeMode::discrete()),
            "certified" => Ok(EdgeMode::Certified),
            other => Err(format!(
                "unknown edge mode `{other}`: expected discrete or certified"
            )),
        }
    }
}

/// Step counts below this have their bisection order cached (at most `CACHED_ORDERS²/2`
/// indices, 2 MB).
const CACHED_ORDERS: usize = 1024;

/// The bisection orders of the step counts below [`CACHED_ORDERS`] (index `n`), each built
/// on first use and shared by every validator of the process: an edge's order depends on its
/// step count only, building it took longer than checking a short edge, and a planner's run
/// (an RRT-Connect query of tens of microseconds) makes a validator of its own.
static ORDERS: [OnceLock<Box<[u32]>>; CACHED_ORDERS] = [const { OnceLock::new() }; CACHED_ORDERS];

/// The interior points of an edge of `n` steps in bisection order, into `order`: the middle,
/// then the middles of the halves, breadth first (`ints` is scratch).
fn bisection_order(n: u32, ints: &mut VecDeque<(u32, u32)>, order: &mut Vec<u32>) {
    order.clear();
    ints.clear();
    ints.push_back((0, n));
    while let Some((lo, hi)) = ints.pop_front() {
        if hi - lo < 2 {
            continue;
        }
        let mid = lo + (hi - lo) / 2;
        order.push(mid);
        ints.push_back((lo, mid));
        ints.push_back((mid, hi));
    }
}

/// The step count of the edge whose difference is `delta`, at `resolution`.
#[inline]
fn steps(delta: &[f64], resolution: f64) -> Steps {
    steps_of_length(delta.iter().map(|d| d * d).sum::<f64>().sqrt(), resolution)
}

/// The step count of an edge of length `len` at `resolution`: `⌈len / resolution⌉` steps,
/// under two its ends only, past [`MAX_DISCRETE_STEPS`] (or NaN) refused: an edge longer than
/// the space's longest, from a caller's own configurations, is refused rather than checked
/// coarser. The ceiling below `MAX_DISCRETE_STEPS + 1` by truncation (exact there): `⌈q⌉ < 2`
/// exactly when `q ≤ 1`, and `⌈q⌉` past the bound exactly when `q` is (the bound is an
/// integer). The packed check calls it with the length it has anyway.
#[inline(always)]
fn steps_of_length(len: f64, resolution: f64) -> Steps {
    let q = len / resolution;
    if q <= 1.0 {
        return Steps::EndsOnly;
    }
    if q.is_nan() || q > (MAX_DISCRETE_STEPS + 1) as f64 {
        return Steps::Refused;
    }
    let t = q as u32;
    Steps::Interior(t + u32::from((t as f64) < q))
}

/// How a discrete edge is checked, by its step count.
enum Steps {
    /// Its ends only (under two steps).
    EndsOnly,
    /// Refused: a step count past [`MAX_DISCRETE_STEPS`] (or none).
    Refused,
    /// Its ends and the interior points of this many steps.
    Interior(u32),
}

/// Validates configurations and edges against a collision checker in one [`EdgeMode`], and
/// counts the collision checks it makes (one per configuration evaluated, whether a yes/no test
/// or a clearance computation).
///
/// In certified mode it takes the checker's own per-link clearances
/// ([`CollisionChecker::link_clearances_into`]); a configuration is valid when the checker calls
/// it free and every link's clearance is at least [`CERTIFIED_EPSILON`] (for checkers with exact
/// verdicts the clearance alone decides: a positive one means free).
///
/// # Example
/// ```
/// use cspace_arm::PlanarArm;
/// use cspace_collision::{Circle, Exact, Obstacle, World};
/// use cspace_prm::{EdgeMode, MotionValidator};
/// use nalgebra::Point2;
///
/// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0])?;
/// let disc = Circle::new(Point2::new(0.0, 1.5), 0.1)?;
/// let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
/// let mut v = MotionValidator::new(&exact, EdgeMode::Certified)?;
/// // Turning from pointing right to pointing up is fine: the disc is beyond the link's reach.
/// assert!(v.motion_valid(&[0.0], &[1.5]));
/// assert!(v.checks() > 0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct MotionValidator<'a> {
    source: Source<'a>,
    /// The reach culling, when single checks go through it or certified edges measure
    /// clearances with it (a discrete validator whose checker answers single checks itself,
    /// `own_test`, never asks it, and so builds none: per solve its tables were a tenth of a
    /// short RRT-Connect run's own work).
    cull: Option<Culling>,
    certified: bool,
    exact_verdicts: bool,
    exact_clearances: bool,
    arm: &'a PlanarArm,
    space: JointSpace,
    mode: EdgeMode,
    self_collision: bool,
    /// Certified steps assume every other link moves too (a user's validity, whose clearance
    /// bounds may count any link).
    all_links_move: bool,
    /// Whether discrete edges go as rakes through the checker's vectorized
    /// [`CollisionChecker::collides_batch`] ([`CollisionChecker::batches`]).
    rake: bool,
    /// Whether single checks go to the checker's own test rather than through the culling: a
    /// checker with exact verdicts (the culled tests are then the same answers) and a batch
    /// path (a small world of discs) whose every link can reach at most four discs, which its
    /// own test takes in one branch-free step (the culling's per-disc
    /// tests cost more than they save there: 15 % less of an RRT-Connect solve's instructions
    /// on seed-relative; on clutter7, where links reach up to 30 discs, the culling wins).
    own_test: bool,
    checks: u64,
    batches: u64,
    probe_limit: usize,
    /// `None` for none (the default: a planner's own validator checks no condition of its own,
    /// and an unset one costs no allocation of its shared counters).
    termination: Option<Termination>,
    stopped: Option<Stop>,
    dim: usize,
    // Scratch, inline for arms of up to `INLINE_JOINTS` joints (no allocation per validator).
    q: Scratch,
    delta: Scratch,
    bounds: Scratch,
    clear: Scratch,
    ca: Scratch,
    cb: Scratch,
    ints: VecDeque<(u32, u32)>,
    order: Vec<u32>,
    gaps: VecDeque<(f64, f64)>,
    /// A rake's configurations (row-major).
    rake_q: Vec<f64>,
    /// The scratch of packed edge checks (`packed.rs`).
    packing: packed::Packing,
}

impl<'a> MotionValidator<'a> {
    /// The default bound on probes per certified edge.
    pub const DEFAULT_PROBE_LIMIT: usize = 100_000;

    /// A validator over a planning space (a collision checker, `&exact`, or an arm with a
    /// [`Validity`](cspace_collision::Validity): [`PlanningSpace`]) in `mode`.
    ///
    /// # Errors
    /// [`PlanError::BadParameter`] on a bad discrete resolution (not finite and `> 0`, or so
    /// fine that the arm's longest edge would need more than [`MAX_DISCRETE_STEPS`] steps),
    /// [`PlanError::CannotCertify`] in certified mode when the checker computes no clearances
    /// (or the validity gives no clearance bounds).
    pub fn new(space: impl Into<PlanningSpace<'a>>, mode: EdgeMode) -> Result<Self, PlanError> {
        let planning = space.into();
        mode.validate()?;
        let certified = mode == EdgeMode::Certified;
        let arm = planning.arm;
        let dim = arm.dof();
        // Single checks go to the checker's own test when it has exact verdicts and a batch
        // path, and the culling would leave every link at most `OWN_TEST_DISCS` discs.
        let own_test = matches!(planning.source,
            Source::Checker(c) if c.batches() && c.verdicts() == Verdicts::Exact
                && Culling::applies(c.world(), Verdicts::Exact)
                && Culling::reaches_at_most(c.world(), OWN_TEST_DISCS));
        let (cull, exact_verdicts, exact_clearances, self_collision, certifies) =
            match planning.source {
                Source::Checker(checker) => {
                    let world = checker.world();
                    (
                        // Discrete edges with the checker's own test never consult it.
                        if own_test && !certified {
                            None
                        } else {
                            Culling::new(world, checker.verdicts(), certified)
                        },
                        checker.verdicts() == Verdicts::Exact,
                        checker.clearances() == Clearances::Exact,
                        world.self_collision(),
                        checker.clearances().certify(),
                    )
                }
                // A validity says whether it gives bounds by answering; it answers the same
                // for every configuration, so any one will do.
                Source::Validity(v) => {
                    let mut probe = vec![0.0; dim];
                    let gives = v.link_clearance_bounds(&vec![0.0; dim], &mut probe);
                    (None, false, false, false, gives)
                }
            };
        if certified && !certifies {
            return Err(PlanError::CannotCertify {
                checker: planning.name(),
            });
        }
        if let EdgeMode::Discrete { resolution } = mode {
            let least = arm.joint_space().max_extent() / MAX_DISCRETE_STEPS as f64;
            if resolution < least {
                return Err(PlanError::BadParameter {
                    name: "resolution",
                    value: format!("{resolution:?} (at least {least:.3e} rad for this arm)"),
                    rule: "the discrete edge step must keep the arm's longest edge within \
                           MAX_DISCRETE_STEPS (100 000) steps",
                });
            }
        }
        Ok(Self {
            source: planning.source,
            certified,
            exact_verdicts,
            exact_clearances,
            space: arm.joint_space(),
            self_collision,
            all_links_move: matches!(planning.source, Source::Validity(_)),
            rake: matches!(planning.source, Source::Checker(c) if c.batches()),
            own_test,
            cull,
            arm,
            mode,
            checks: 0,
            batches: 0,
            probe_limit: Self::DEFAULT_PROBE_LIMIT,
            termination: None,
            stopped: None,
            dim,
            q: smallvec![0.0; dim],
            delta: smallvec![0.0; dim],
            bounds: smallvec![0.0; dim],
            clear: smallvec![0.0; dim],
            ca: smallvec![0.0; dim],
            cb: smallvec![0.0; dim],
            ints: VecDeque::new(),
            order: Vec::new(),
            gaps: VecDeque::new(),
            rake_q: Vec::with_capacity(RAKE * dim),
            packing: packed::Packing::default(),
        })
    }

    /// The same validator checking `termination` before every configuration and motion it
    /// validates (each one iteration).
    pub fn with_termination(mut self, termination: Termination) -> Self {
        self.termination = Some(termination);
        self
    }

    /// Why the termination condition stopped this validator, if it did. Once stopped, every
    /// check answers "invalid" at once, so a planner's loops run out quickly; planners then
    /// report [`PlanError::Terminated`] rather than the answers.
    pub fn stopped(&self) -> Option<Stop> {
        self.stopped
    }

    /// Counts one iteration of the termination condition; `false` once it has fired.
    #[inline]
    fn go_on(&mut self) -> bool {
        if self.stopped.is_some() {
            return false;
        }
        let Some(termination) = &self.termination else {
            return true;
        };
        match termination.check() {
            Ok(()) => true,
            Err(stop) => {
                self.stopped = Some(stop);
                false
            }
        }
    }

    /// The same validator with at most `limit` probes per certified edge (at least 1).
    pub fn with_probe_limit(mut self, limit: usize) -> Self {
        self.probe_limit = limit.max(1);
        self
    }

    /// The edge mode.
    pub fn mode(&self) -> EdgeMode {
        self.mode
    }

    /// The joint space of the checker's arm.
    pub fn space(&self) -> &JointSpace {
        &self.space
    }

    /// The collision checker, when the validator was made over one (not over a
    /// [`Validity`](cspace_collision::Validity)).
    pub fn checker(&self) -> Option<&'a dyn CollisionChecker> {
        match self.source {
            Source::Checker(c) => Some(c),
            Source::Validity(_) => None,
        }
    }

    /// The arm whose motions it validates.
    pub fn arm(&self) -> &PlanarArm {
        self.arm
    }

    /// Collision checks made so far.
    pub fn checks(&self) -> u64 {
        self.checks
    }

    /// Batches of configurations handed to the checker's
    /// [`CollisionChecker::collides_batch`] so far: the rounds of the discrete rakes, the
    /// certified screens, and the rounds of a roadmap's packed edge lists (one batch per round
    /// of a list, whatever the number of its edges; each batch counts all its configurations in
    /// [`checks`](Self::checks)).
    pub fn batches(&self) -> u64 {
        self.batches
    }

    /// Number of joints.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Whether `q` is valid in this mode (see the type's docs).
    pub fn is_valid(&mut self, q: &[f64]) -> bool {
        let mut c = std::mem::take(&mut self.clear);
        let ok = self.valid_with_clearances(q, &mut c);
        self.clear = c;
        ok
    }

    /// Whether `q` is valid; in certified mode the per-link clearances go into `out` (length
    /// `dim`), in discrete mode `out` is left alone.
    pub fn valid_with_clearances(&mut self, q: &[f64], out: &mut [f64]) -> bool {
        if !self.go_on() {
            return false;
        }
        self.checks += 1;
        if !self.certified || !self.exact_verdicts {
            if self.collides(q) {
                return false;
            }
            if !self.certified {
                return true;
            }
            self.checks += 1;
        }
        self.clearances_into(q, out);
        out.iter().all(|&c| c >= CERTIFIED_EPSILON)
    }

    /// The checker's answer at `q`, through the reach culling when it applies (or the
    /// validity's, negated). Inline in its callers (a call of its own was a tenth of a
    /// seed-relative single check's instructions around the checker's call).
    #[inline(always)]
    fn collides(&self, q: &[f64]) -> bool {
        match (self.source, &self.cull) {
            (Source::Checker(checker), _) if self.own_test => checker.collides(q),
            (Source::Checker(checker), Some(c)) => c.collides(checker, self.arm, q),
            (Source::Checker(checker), None) => checker.collides(q),
            (Source::Validity(v), _) => !v.is_valid(q),
        }
    }

    /// Per-link clearances (the checker's, or for exact clearances on discs the same numbers
    /// by the culled closed form), certified mode.
    #[inline]
    fn clearances_into(&self, q: &[f64], out: &mut [f64]) {
        match (self.source, &self.cull) {
            (Source::Checker(_), Some(c)) if c.circles_only && self.exact_clearances => {
                c.clearances_into(self.arm, q, out)
            }
            (Source::Checker(checker), _) => checker.link_clearances_into(q, out),
            (Source::Validity(v), _) => {
                if !v.link_clearance_bounds(q, out) {
                    out.fill(0.0);
                }
            }
        }
    }

    /// Whether the motion from `a` to `b` (the short way round) is valid, ends included.
    pub fn motion_valid(&mut self, a: &[f64], b: &[f64]) -> bool {
        let mut ca = std::mem::take(&mut self.ca);
        let mut cb = std::mem::take(&mut self.cb);
        let ok = self.valid_with_clearances(a, &mut ca)
            && self.valid_with_clearances(b, &mut cb)
            && self.motion_valid_between(a, &ca, b, &cb);
        self.ca = ca;
        self.cb = cb;
        ok
    }

    /// Whether the motion from `a` to `b` is valid, given that both ends are valid; in
    /// certified mode `ca` and `cb` are their per-link clearances (ignored in discrete mode).
    pub fn motion_valid_between(&mut self, a: &[f64], ca: &[f64], b: &[f64], cb: &[f64]) -> bool {
        if !self.go_on() {
            return false;
        }
        self.difference_into(a, b);
        match self.mode {
            EdgeMode::Discrete { resolution } => self.discrete(a, resolution),
            EdgeMode::Certified => self.certified(a, ca, cb),
        }
    }

    /// Whether `b` is valid and so is the motion to it from `a` (a valid configuration; in
    /// certified mode `ca` its per-link clearances): the answer of
    /// [`valid_with_clearances`](Self::valid_with_clearances) of `b` (its clearances into `cb`
    /// in certified mode), then [`motion_valid_between`](Self::motion_valid_between), as a
    /// planner extending a tree to a new configuration asks it; the same configurations
    /// checked, in the same order, with the same verdicts. One iteration of the termination
    /// condition.
    ///
    /// The end is checked on its own before the edge's rake, not in the rake's first round
    /// (as VAMP's rake does, Thomason et al., ICRA 2024): in RRT-Connect's extensions the end
    /// is where most refused edges collide (about half of all extensions on clutter7), and a
    /// single check costs about what one lane group of [`cspace_collision::LANES`] does
    /// per configuration, not per group. Measured (`examples/rrt_timing.rs`, 400 seeds):
    /// with the end in the rake, the checks per solve grew from 999 to 1421 (clutter7) and
    /// from 426 to 547 (seed-relative), the median time to a first solution by 28 % and 8 %.
    pub fn end_and_motion_valid(
        &mut self,
        a: &[f64],
        ca: &[f64],
        b: &[f64],
        cb: &mut [f64],
    ) -> bool {
        let (EdgeMode::Discrete { resolution }, Source::Checker(checker), true) =
            (self.mode, self.source, self.rake)
        else {
            return self.valid_with_clearances(b, cb) && self.motion_valid_between(a, ca, b, cb);
        };
        if !self.go_on() {
            return false;
        }
        self.checks += 1;
        if self.collides(b) {
            return false;
        }
        self.difference_into(a, b);
        match self.steps(resolution) {
            Steps::Refused => false,
            Steps::EndsOnly => true,
            Steps::Interior(n) => {
                self.with_order(n, |v, order| v.rake(checker, a, 1.0 / n as f64, order))
            }
        }
    }

    /// The short-way difference from `a` to `b` into `delta`: [`JointSpace::difference_into`]
    /// (the same operations joint by joint), inline in the edge checks.
    #[inline(always)]
    fn difference_into(&mut self, a: &[f64], b: &[f64]) {
        for (((o, j), &x), &y) in self.delta.iter_mut().zip(self.space.joints()).zip(a).zip(b) {
            // `j.difference(x, y)`, the wrap without its mispredicted branches.
            *o = match j {
                JointKind::Wrapping => crate::space::wrap_angle_unbranched(y - x),
                JointKind::Limited { .. } => y - x,
            };
        }
    }

    /// The step count of the edge whose difference is in `delta`, at `resolution`.
    #[inline]
    fn steps(&self, resolution: f64) -> Steps {
        steps(&self.delta, resolution)
    }

    /// `f(self, order)` with the interior points of an edge of `n` steps in bisection order
    /// (the shared cache's below [`CACHED_ORDERS`], else built into the validator's scratch).
    #[inline]
    fn with_order(&mut self, n: u32, f: impl FnOnce(&mut Self, &[u32]) -> bool) -> bool {
        let mut own = std::mem::take(&mut self.order);
        let order: &[u32] = match ORDERS.get(n as usize) {
            Some(cached) => cached.get_or_init(|| {
                let mut order = Vec::new();
                bisection_order(n, &mut VecDeque::new(), &mut order);
                order.into_boxed_slice()
            }),
            None => {
                bisection_order(n, &mut self.ints, &mut own);
                &own
            }
        };
        let ok = f(self, order);
        self.order = own;
        ok
    }

    fn discrete(&mut self, a: &[f64], resolution: f64) -> bool {
        match self.steps(resolution) {
            Steps::Refused => false,
            Steps::EndsOnly => true,
            Steps::Interior(n) => {
                self.with_order(n, |v, order| v.discrete_points(a, 1.0 / n as f64, order))
            }
        }
    }

    /// [`Self::discrete`] on the interior points `order` of an edge at `t = k · inv` (`k` of
    /// `order`).
    fn discrete_points(&mut self, a: &[f64], inv: f64, order: &[u32]) -> bool {
        if self.rake
            && let Source::Checker(checker) = self.source
        {
            return self.rake(checker, a, inv, order);
        }
        match (&self.cull, self.source) {
            (Some(cull), Source::Checker(checker)) => {
                let lanes = EdgeLanes {
                    arm: self.arm,
                    a,
                    delta: &self.delta,
                    inv,
                };
                match lanes.first_collision(cull, checker, order) {
                    Some(at) => {
                        self.checks += at as u64 + 1;
                        false
                    }
                    None => {
                        self.checks += order.len() as u64;
                        true
                    }
                }
            }
            _ => {
                let mut ok = true;
                for &mid in order {
                    let t = mid as f64 * inv;
                    for ((q, &x), &d) in self.q.iter_mut().zip(a).zip(&self.delta) {
                        *q = x + t * d;
                    }
                    self.checks += 1;
                    if self.collides(&self.q) {
                        ok = false;
                        break;
                    }
                }
                ok
            }
        }
    }

    /// A discrete edge as a rake (VAMP's): its interior points in bisection order, taken
    /// [`RAKE`] at a time, each round's points checked together as one lane group of the
    /// checker's vectorized path. Bisection order makes every round a rake: the
    /// first round's points are spread evenly over the edge (its middle, quarters and eighths),
    /// the next ones fill the gaps at half the spacing, all lanes advancing together. The first
    /// round whose batch has a collision ends the edge, and every configuration of the rounds
    /// run counts as a check. The points and their verdicts are those of one configuration at
    /// a time; only how many past the first collision are looked at differs.
    ///
    /// The rounds go to the checker as one line,
    /// [`CollisionChecker::first_colliding_group_along`]: the edge's start, its difference
    /// and the points' `t` (a last partial round filled up with copies of its last point,
    /// their verdicts dropped, as the checker pads it); a checker with a line entry (exact's
    /// `f32` prefilter) computes each round's angles in registers instead of reading back
    /// rows written here, and the rounds are one call.
    fn rake(&mut self, checker: &dyn CollisionChecker, a: &[f64], inv: f64, order: &[u32]) -> bool {
        let d = self.dim;
        // The points' `t`, in the validator's scratch (the certified screen's rows too).
        let mut ts = std::mem::take(&mut self.rake_q);
        ts.clear();
        // Step indices are at most `MAX_DISCRETE_STEPS`, so through `i32` they convert to
        // the same doubles, in a conversion that takes two lanes per instruction.
        ts.extend(order.iter().map(|&k| f64::from(k as i32) * inv));
        let hit = checker.first_colliding_group_along(&a[..d], &self.delta[..d], &ts);
        self.rake_q = ts;
        let n = order.len() as u64;
        // Every configuration of the rounds run counts (the padding does not).
        let (batches, checks) = match hit {
            Some(g) => (g as u64 + 1, n.min((g as u64 + 1) * RAKE as u64)),
            None => (n.div_ceil(RAKE as u64), n),
        };
        self.checks += checks;
        self.batches += batches;
        hit.is_none()
    }

    /// The certified half-width (in `t`) around a configuration with clearances `c`.
    #[inline]
    fn radius(&self, c: &[f64]) -> f64 {
        let mut r = f64::INFINITY;
        for (i, &ci) in c.iter().enumerate().take(self.dim) {
            let mut b = self.bounds[i];
            if self.all_links_move {
                let mut m: f64 = 0.0;
                for j in 0..self.dim {
                    if j != i {
                        m = m.max(self.bounds[j]);
                    }
                }
                b += m;
            } else if self.self_collision {
                let mut m: f64 = 0.0;
                for j in 0..self.dim {
                    if j + 1 < i || j > i + 1 {
                        m = m.max(self.bounds[j]);
                    }
                }
                b += m;
            }
            if b > 0.0 {
                r = r.min(ci / b);
            }
        }
        r * SHRINK
    }

    fn certified(&mut self, a: &[f64], ca: &[f64], cb: &[f64]) -> bool {
        if ca
            .iter()
            .chain(cb)
            .any(|&c| c.is_nan() || c < CERTIFIED_EPSILON)
        {
            return false;
        }
        let mut bounds = std::mem::take(&mut self.bounds);
        self.arm.link_motion_bounds(&self.delta, &mut bounds);
        self.bounds = bounds;
        let lo = self.radius(ca);
        let hi = 1.0 - self.radius(cb);
        if lo >= hi {
            return true;
        }
        // Screen first: a few plain collision tests spread over the open stretch find most
        // invalid edges for the price of a boolean test each, where conservative advancement
        // would converge on the contact with ever shorter steps. Only a real collision is
        // refused here; an edge that passes is still certified below.
        if self.rake
            && let Source::Checker(checker) = self.source
        {
            // The three screens in one batch (the same configurations and verdicts).
            let mut qs = std::mem::take(&mut self.rake_q);
            qs.clear();
            for t in SCREEN {
                let m = lo + t * (hi - lo);
                qs.extend(a.iter().zip(&self.delta).map(|(&x, &d)| x + m * d));
            }
            let mut out = [false; SCREEN.len()];
            checker.collides_batch(&qs, &mut out);
            self.rake_q = qs;
            self.checks += SCREEN.len() as u64;
            self.batches += 1;
            if out.iter().any(|&hit| hit) {
                return false;
            }
        } else {
            for t in SCREEN {
                let m = lo + t * (hi - lo);
                for ((q, &x), &d) in self.q.iter_mut().zip(a).zip(&self.delta) {
                    *q = x + m * d;
                }
                self.checks += 1;
                if self.collides(&self.q) {
                    return false;
                }
            }
        }
        self.gaps.clear();
        self.gaps.push_back((lo, hi));
        let mut probes = 0usize;
        let mut clear = std::mem::take(&mut self.clear);
        let mut ok = true;
        while let Some((lo, hi)) = self.gaps.pop_front() {
            probes += 1;
            if probes > self.probe_limit {
                ok = false;
                break;
            }
            let m = 0.5 * (lo + hi);
            for ((q, &x), &d) in self.q.iter_mut().zip(a).zip(&self.delta) {
                *q = x + m * d;
            }
            self.checks += 1;
            self.clearances_into(&self.q, &mut clear);
            if clear.iter().any(|&c| c.is_nan() || c < CERTIFIED_EPSILON) {
                ok = false;
                break;
            }
            let r = self.radius(&clear);
            if m - r > lo {
                self.gaps.push_back((lo, m - r));
            }
            if m + r < hi {
                self.gaps.push_back((m + r, hi));
            }
        }
        self.clear = clear;
        ok
    }

    /// Whether the curve `at(λ)`, `λ ∈ [0, 1]`, is valid in this mode, ends included, given a
    /// bound `speed[j] ≥ |dq_j/dλ|` on how fast each joint moves along it (for trajectory
    /// blends, which leave the straight edges). `at` writes the configuration at `λ` into its
    /// second argument.
    ///
    /// - **Certified**: the same conservative advancement as an edge's, with the link motion
    ///   bounds of `speed` ([`PlanarArm::link_motion_bounds`] is linear in each joint's motion,
    ///   so a sub-curve of length `s` in `λ` moves no point of link `i` farther than `s·Bᵢ`): an
    ///   accepted curve is collision-free along its whole continuous motion. As for an edge, a
    ///   few plain collision tests screen the curve first, so most colliding curves are refused
    ///   without converging on the contact.
    /// - **Discrete**: configurations at `λ = k/n` with `n` the least count that keeps
    ///   `max_λ |dq/dλ|/n` (the L2 norm of `speed`, over `n`) within the resolution: consecutive
    ///   checked configurations are at most one step apart along the curve, as on an edge.
    pub fn curve_valid(&mut self, at: &dyn Fn(f64, &mut [f64]), speed: &[f64]) -> bool {
        self.curve_valid_within(at, speed, self.probe_limit)
    }

    /// [`Self::curve_valid`] giving up (answering "invalid") in certified mode after `probes`
    /// probes of the conservative advancement: a curve that grazes an obstacle over a long
    /// stretch needs ever shorter steps, and a caller with a cheaper fallback (a smaller
    /// blend) takes it rather than pay for the proof. The answer stays conservative.
    pub(crate) fn curve_valid_within(
        &mut self,
        at: &dyn Fn(f64, &mut [f64]),
        speed: &[f64],
        probes: usize,
    ) -> bool {
        if speed.len() != self.dim || speed.iter().any(|s| !s.is_finite() || *s < 0.0) {
            return false;
        }
        let mut q = vec![0.0; self.dim];
        let mut ca = std::mem::take(&mut self.ca);
        let mut cb = std::mem::take(&mut self.cb);
        at(0.0, &mut q);
        let mut ok = self.valid_with_clearances(&q, &mut ca);
        if ok {
            at(1.0, &mut q);
            ok = self.valid_with_clearances(&q, &mut cb);
        }
        if ok {
            ok = match self.mode {
                EdgeMode::Discrete { resolution } => {
                    let len = speed.iter().map(|s| s * s).sum::<f64>().sqrt();
                    let n = (len / resolution).ceil();
                    if n.is_nan() || n > (MAX_DISCRETE_STEPS + 1) as f64 {
                        false
                    } else {
                        let n = n.max(1.0) as u32;
                        (1..n).all(|k| {
                            at(k as f64 / n as f64, &mut q);
                            self.is_valid(&q)
                        })
                    }
                }
                EdgeMode::Certified => {
                    self.certified_curve(at, speed, &ca, &cb, &mut q, probes.max(1))
                }
            };
        }
        self.ca = ca;
        self.cb = cb;
        ok
    }

    /// Conservative advancement along `at` (see [`Self::curve_valid`]), ends already valid with
    /// clearances `ca` and `cb`.
    fn certified_curve(
        &mut self,
        at: &dyn Fn(f64, &mut [f64]),
        speed: &[f64],
        ca: &[f64],
        cb: &[f64],
        q: &mut [f64],
        probe_limit: usize,
    ) -> bool {
        let mut bounds = std::mem::take(&mut self.bounds);
        self.arm.link_motion_bounds(speed, &mut bounds);
        self.bounds = bounds;
        let lo = self.radius(ca);
        let hi = 1.0 - self.radius(cb);
        if lo >= hi {
            return true;
        }
        // Screen with plain collision tests first, as an edge is (see `certified`).
        for t in SCREEN {
            at(lo + t * (hi - lo), q);
            self.checks += 1;
            if self.collides(q) {
                return false;
            }
        }
        self.gaps.clear();
        self.gaps.push_back((lo, hi));
        let mut probes = 0usize;
        let mut clear = std::mem::take(&mut self.clear);
        let mut ok = true;
        let probe_limit = probe_limit.min(self.probe_limit);
        while let Some((lo, hi)) = self.gaps.pop_front() {
            probes += 1;
            if probes > probe_limit || !self.go_on() {
                ok = false;
                break;
            }
            let m = 0.5 * (lo + hi);
            at(m, q);
            self.checks += 1;
            self.clearances_into(q, &mut clear);
            if clear.iter().any(|&c| c.is_nan() || c < CERTIFIED_EPSILON) {
                ok = false;
                break;
            }
            let r = self.radius(&clear);
            if m - r > lo {
                self.gaps.push_back((lo, m - r));
            }
            if m + r < hi {
                self.gaps.push_back((m + r, hi));
            }
        }
        self.clear = clear;
        ok
    }
}

/// The most discs every link may reach for single checks to go to a batching checker's own
/// test (its small-world step takes four discs at once).
const OWN_TEST_DISCS: usize = 4;

/// Joints of an arm whose validator scratch lives inline (no allocation per validator).
const INLINE_JOINTS: usize = 8;

/// A validator's per-joint scratch.
type Scratch = SmallVec<[f64; INLINE_JOINTS]>;

/// Arms of fewer links than this have their joints placed in one go for a culled check.
const PLACED: usize = 17;

/// Lanes of a discrete edge's rake ([`MotionValidator`] over a checker with a vectorized
/// batch path): one lane group of [`cspace_collision::LANES`] configurations per round.
const RAKE: usize = cspace_collision::LANES;

/// Configurations of one discrete edge placed [`LANES`] at a time.
const LANES: usize = 4;

/// The points of one straight edge `q(t) = a + t·Δ` at `t = mid · inv`, checked in batches:
/// the configurations of [`LANES`] points side by side, their links placed together (the
/// sines and cosines of one link at every point at once), then the culled pair tests of every
/// point. Each configuration, link position and test is computed with the same operations as
/// one configuration at a time ([`PlanarArm::link_poses`], [`Culling::collides`]), so every
/// point gets the same verdict to the last bit; only the order of the work changes.
struct EdgeLanes<'e> {
    arm: &'e PlanarArm,
    a: &'e [f64],
    delta: &'e [f64],
    inv: f64,
}

impl EdgeLanes<'_> {
    /// The position in `order` of the first point that collides, if any: every point before
    /// it is free. Points are placed in batches of [`LANES`] in `order`'s order, so at most
    /// `LANES − 1` points past the first collision are looked at (and not counted).
    fn first_collision(
        &self,
        cull: &Culling,
        checker: &dyn CollisionChecker,
        order: &[u32],
    ) -> Option<usize> {
        let links = self.arm.links();
        let relative = self.arm.convention() == AngleConvention::Relative;
        for (c, chunk) in order.chunks(LANES).enumerate() {
            let used = chunk.len();
            let mut t = [0.0; LANES];
            for (t, &mid) in t.iter_mut().zip(chunk) {
                *t = mid as f64 * self.inv;
            }
            let mut hit = [false; LANES];
            let mut px = [self.arm.base().x; LANES];
            let mut py = [self.arm.base().y; LANES];
            let mut direction = [0.0; LANES];
            for (i, ((&x, &d), &length)) in self.a.iter().zip(self.delta).zip(links).enumerate() {
                for lane in 0..LANES {
                    let theta = x + t[lane] * d;
                    direction[lane] = if relative {
                        direction[lane] + theta
                    } else {
                        theta
                    };
                }
                let mut sin = [0.0; LANES];
                let mut cos = [0.0; LANES];
                for lane in 0..LANES {
                    (sin[lane], cos[lane]) = cspace_arm::sin_cos(direction[lane]);
                }
                for lane in 0..used {
                    let start = Point2::new(px[lane], py[lane]);
                    let end = start + Vector2::new(cos[lane], sin[lane]) * length;
                    px[lane] = end.x;
                    py[lane] = end.y;
                    if !hit[lane] {
                        hit[lane] = cull.link_collides(checker, i, start, end);
                    }
                }
                if hit[0] {
                    break;
                }
            }
            if let Some(lane) = hit[..used].iter().position(|&h| h) {
                return Some(c * LANES + lane);
            }
        }
        None
    }
}

/// Where certified checking first screens an edge's open stretch with plain collision tests
/// (van der Corput order).
const SCREEN: [f64; 3] = [0.5, 0.25, 0.75];

/// An obstacle a link can reach: its index, bounding centre and bounding radius.
type Near = (usize, Point2<f64>, f64);

/// Four obstacles of a link's [`Culling::near`] as [`Culling::link_collides`] tests them:
/// bounding centres, the squared radius about the link's midpoint within which each may touch
/// the link, and their indices. Padding lanes have a squared radius of `−∞`: never asked.
struct NearGroup {
    x: f64x4,
    y: f64x4,
    reach2: f64x4,
    obstacle: [usize; 4],
}

/// A culled single check ([`Culling::collides`]) run inside a function compiled for
/// x86-64-v3 (the check and its circle tests inlined into it).
#[cfg(target_arch = "x86_64")]
struct CulledOnV3<'c, 'a> {
    cull: &'c Culling,
    checker: &'c dyn CollisionChecker,
    arm: &'a PlanarArm,
    q: &'c [f64],
    v3: pulp::x86::V3,
}

#[cfg(target_arch = "x86_64")]
impl pulp::NullaryFnOnce for CulledOnV3<'_, '_> {
    type Output = bool;
    #[inline(always)]
    fn call(self) -> bool {
        let Self {
            cull,
            checker,
            arm,
            q,
            v3,
        } = self;
        Culling::collides_by_pairs(arm, q, &Avx2Links { cull, checker, v3 })
    }
}

/// The AVX2 copy of the culled link test ([`Culling::link_collides_avx2`]).
#[cfg(target_arch = "x86_64")]
struct Avx2Links<'c> {
    cull: &'c Culling,
    checker: &'c dyn CollisionChecker,
    v3: pulp::x86::V3,
}

#[cfg(target_arch = "x86_64")]
impl LinkTest for Avx2Links<'_> {
    #[inline(always)]
    fn hits(&self, index: usize, start: Point2<f64>, end: Point2<f64>) -> bool {
        self.cull
            .link_collides_avx2(self.v3, self.checker, index, start, end)
    }
}

/// Whether a link placed from `start` to `end` touches an obstacle it can reach: a culled
/// check's test of one link (a trait, not a closure, so that the AVX2 copy's test is inlined
/// into the function compiled for it: a closure is compiled on its own, without the
/// processor features).
trait LinkTest {
    /// Whether link `index`, placed from `start` to `end`, touches an obstacle.
    fn hits(&self, index: usize, start: Point2<f64>, end: Point2<f64>) -> bool;
}

/// The portable culled link test ([`Culling::link_collides`]).
struct PortableLinks<'c> {
    cull: &'c Culling,
    checker: &'c dyn CollisionChecker,
}

impl LinkTest for PortableLinks<'_> {
    #[inline(always)]
    fn hits(&self, index: usize, start: Point2<f64>, end: Point2<f64>) -> bool {
        self.cull.link_collides(self.checker, index, start, end)
    }
}

/// Reach culling: a link can only touch the obstacles whose bounding circle comes within its
/// reach from the base (the sum of the lengths up to it, plus the capsule radius), and, at a
/// configuration, only those whose bounding circle meets the circle around the link's midpoint.
/// Used for checkers with exact or conservative verdicts (reach grown by the margin), without
/// self-collision; it changes no answer, it only skips pairs that cannot touch.
struct Culling {
    /// Per link: (obstacle, bounding centre, bounding radius) of the obstacles it can reach.
    /// (The checks go by `groups`; the validator decides on its own test without building
    /// these, `Culling::reaches_at_most`, and the tests hold that decision to these lists.)
    #[cfg_attr(not(test), allow(dead_code))]
    near: Vec<Vec<Near>>,
    /// The same obstacles per link, four at a time, as [`Culling::link_collides`] tests them.
    groups: Vec<Vec<NearGroup>>,
    /// Per link: every disc with a lower bound of its distance from the link (the distance
    /// from the base less the disc's radius, the link's reach and the capsule radius), sorted
    /// by that bound (empty in discrete mode, which measures no clearance).
    by_gap: Vec<Vec<(f64, Circle)>>,
    circles_only: bool,
    /// The x86-64-v3 token where this processor has AVX2: single checks then run in their
    /// copy compiled for it ([`Culling::link_collides_avx2`]).
    #[cfg(target_arch = "x86_64")]
    v3: Option<pulp::x86::V3>,
}

impl Culling {
    /// The tables of `world` for a checker with `verdicts`; the discs by gap (`by_gap`) only
    /// with `clearances` (certified mode, the only one that measures clearances: sorting them
    /// per link was a sizeable part of a short discrete run).
    fn new(world: &World, verdicts: Verdicts, clearances: bool) -> Option<Self> {
        let arm = world.arm();
        if !Self::applies(world, verdicts) {
            return None;
        }
        let slack: Vec<f64> = match verdicts {
            Verdicts::Exact => vec![0.0; arm.dof()],
            Verdicts::Conservative(m) => arm.links().iter().map(|&l| m.for_link(l)).collect(),
            Verdicts::Approximate => return None,
        };
        let r = arm.link_radius();
        let mut reach = 0.0;
        let mut near = Vec::with_capacity(arm.dof());
        let mut by_gap = Vec::with_capacity(arm.dof());
        // Only certified validators measure clearances, by gap.
        let all_discs: Vec<Circle> = if clearances {
            world
                .obstacles()
                .iter()
                .filter_map(|o| match o {
                    Obstacle::Circle(c) => Some(*c),
                    Obstacle::Polygon(_) | Obstacle::Points(_) => None,
                })
                .collect()
        } else {
            Vec::new()
        };
        let circles_only = world
            .obstacles()
            .iter()
            .all(|o| matches!(o, Obstacle::Circle(_)));
        // Every obstacle's bounding circle and its centre's distance from the base, once (not
        // once per link: on clutter7's 30 discs and 7 links most of the tables' cost).
        let bounds = Self::bounds(world);
        for (i, &l) in arm.links().iter().enumerate() {
            reach += l;
            let mut mine = Vec::new();
            for (o, &(c, br, from_base)) in bounds.iter().enumerate() {
                if Self::within_reach(from_base, br, reach, r, slack[i]) {
                    mine.push((o, c, br));
                }
            }
            near.push(mine);
            if !clearances {
                by_gap.push(Vec::new());
                continue;
            }
            let mut sorted: Vec<(f64, Circle)> = all_discs
                .iter()
                .map(|d| ((d.center - arm.base()).norm() - d.radius - reach - r, *d))
                .collect();
            sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
            by_gap.push(sorted);
        }
        let groups = near
            .iter()
            .enumerate()
            .map(|(i, mine)| {
                // The reach of `link_collides` as it was computed per call: the same
                // operations, so the same numbers.
                let half = 0.5 * arm.links()[i] + r + slack[i];
                mine.chunks(4)
                    .map(|chunk| {
                        let lane = |f: &dyn Fn(&Near) -> f64, pad: f64| {
                            f64x4::new(std::array::from_fn(|k| chunk.get(k).map_or(pad, f)))
                        };
                        NearGroup {
                            x: lane(&|n| n.1.x, 0.0),
                            y: lane(&|n| n.1.y, 0.0),
                            reach2: lane(
                                &|n| {
                                    let reach = half + n.2;
                                    reach * reach
                                },
                                f64::NEG_INFINITY,
                            ),
                            obstacle: std::array::from_fn(|k| chunk.get(k).map_or(0, |n| n.0)),
                        }
                    })
                    .collect()
            })
            .collect();
        Some(Self {
            near,
            groups,
            by_gap,
            circles_only,
            #[cfg(target_arch = "x86_64")]
            v3: pulp::x86::V3::try_new(),
        })
    }

    /// Whether a checker with `verdicts` on `world` has a culling ([`Self::new`] gives one).
    fn applies(world: &World, verdicts: Verdicts) -> bool {
        let arm = world.arm();
        match verdicts {
            Verdicts::Exact => !world.self_collision(),
            Verdicts::Conservative(m) => {
                !world.self_collision() && arm.links().iter().all(|&l| m.for_link(l).is_finite())
            }
            Verdicts::Approximate => false,
        }
    }

    /// Per obstacle of `world`: its bounding circle (centre, radius) and the centre's distance
    /// from the arm's base.
    fn bounds(world: &World) -> Vec<(Point2<f64>, f64, f64)> {
        let base = world.arm().base();
        world
            .obstacles()
            .iter()
            .map(|o| {
                let (c, br) = o.bounding_circle();
                (c, br, (c - base).norm())
            })
            .collect()
    }

    /// Whether an obstacle whose bounding circle (radius `br`) has its centre `from_base` from
    /// the base comes within a link's `reach` (capsule radius `r`, the checker's `slack`).
    #[inline]
    fn within_reach(from_base: f64, br: f64, reach: f64, r: f64, slack: f64) -> bool {
        from_base - br - reach - r - slack <= 0.0
    }

    /// Whether every link of an exact checker's culling on `world` would reach at most `most`
    /// obstacles (its `near` lists no longer), without building the tables.
    fn reaches_at_most(world: &World, most: usize) -> bool {
        let arm = world.arm();
        let r = arm.link_radius();
        let bounds = Self::bounds(world);
        let mut reach = 0.0;
        arm.links().iter().all(|&l| {
            reach += l;
            bounds
                .iter()
                .filter(|&&(_, br, from_base)| Self::within_reach(from_base, br, reach, r, 0.0))
                .count()
                <= most
        })
    }

    #[inline]
    fn collides(&self, checker: &dyn CollisionChecker, arm: &PlanarArm, q: &[f64]) -> bool {
        if arm.dof() < PLACED {
            #[cfg(target_arch = "x86_64")]
            if let Some(v3) = self.v3 {
                return v3.vectorize(CulledOnV3 {
                    cull: self,
                    checker,
                    arm,
                    q,
                    v3,
                });
            }
            return Self::collides_by_pairs(
                arm,
                q,
                &PortableLinks {
                    cull: self,
                    checker,
                },
            );
        }
        for link in arm.link_poses(q) {
            if self.link_collides(checker, link.index, link.start, link.end) {
                return true;
            }
        }
        false
    }

    /// [`Self::collides`] placing the links two at a time, as
    /// [`PlanarArm::joint_points_into`] does (the sines and cosines of two links side by
    /// side; the same operations, so the same points to the last bit: on clutter7 the
    /// iterator's one link at a time was half the cost of a culled check), and testing each
    /// pair before placing the next: a configuration that collides stops placing links at its
    /// first colliding pair (on clutter7 a colliding end check tests about four of the seven
    /// links), the same links tested in the same order, so the same verdicts.
    /// Each link is tested by `link`: [`Self::link_collides`], or its AVX2 copy.
    #[inline(always)]
    fn collides_by_pairs(arm: &PlanarArm, q: &[f64], link: &impl LinkTest) -> bool {
        let links = arm.links();
        let relative = arm.convention() == AngleConvention::Relative;
        let n = links.len().min(q.len());
        let mut point = arm.base();
        let mut direction = 0.0;
        let mut k = 0;
        while k < n {
            let pair = k + 1 < n;
            let d0 = if relative { direction + q[k] } else { q[k] };
            let d1 = match (pair, relative) {
                (false, _) => d0,
                (true, true) => d0 + q[k + 1],
                (true, false) => q[k + 1],
            };
            let (s, c) = cspace_arm::sin_cos_lanes([d0, d1]);
            let start = point;
            point += Vector2::new(c[0], s[0]) * links[k];
            if link.hits(k, start, point) {
                return true;
            }
            if pair {
                let start = point;
                point += Vector2::new(c[1], s[1]) * links[k + 1];
                if link.hits(k + 1, start, point) {
                    return true;
                }
            }
            direction = d1;
            k += 2;
        }
        false
    }

    /// Whether link `index`, placed from `start` to `end`, touches an obstacle it can reach:
    /// the checker's [`CollisionChecker::link_hits`] on the obstacles whose bounding circle
    /// meets the circle of radius `0.5 · L + r + slack` (half the link's length, its radius and
    /// the slack) around the link's midpoint, in the order of [`Culling::near`]. The circle
    /// test four obstacles at a time without a branch (`f64x4`, the same operations per
    /// obstacle as one at a time: the same obstacles are asked): on clutter7, where a link
    /// reaches up to 22 discs, it was 12 instructions and a branch per obstacle, a third of a
    /// single check.
    #[inline]
    fn link_collides(
        &self,
        checker: &dyn CollisionChecker,
        index: usize,
        start: Point2<f64>,
        end: Point2<f64>,
    ) -> bool {
        let mid = nalgebra::center(&start, &end);
        let (mx, my) = (f64x4::splat(mid.x), f64x4::splat(mid.y));
        for g in &self.groups[index] {
            let (dx, dy) = (mx - g.x, my - g.y);
            let mut near = (dx * dx + dy * dy).simd_le(g.reach2).to_bitmask();
            while near != 0 {
                let k = near.trailing_zeros() as usize;
                near &= near - 1;
                if checker.link_hits(start, end, g.obstacle[k]) {
                    return true;
                }
            }
        }
        false
    }

    /// [`Self::link_collides`] in the AVX2 copy (inside [`pulp::x86::V3::vectorize`]): each
    /// group's four circle tests in one 256-bit step per operation, the same operations per
    /// obstacle (`dx² + dy² ≤ reach²`, ordered), so the same obstacles are asked, in the same
    /// order.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn link_collides_avx2(
        &self,
        v3: pulp::x86::V3,
        checker: &dyn CollisionChecker,
        index: usize,
        start: Point2<f64>,
        end: Point2<f64>,
    ) -> bool {
        use std::arch::x86_64::{__m256d, _CMP_LE_OQ};
        let avx = v3.avx;
        let mid = nalgebra::center(&start, &end);
        let (mx, my) = (avx._mm256_set1_pd(mid.x), avx._mm256_set1_pd(mid.y));
        let load = |v: f64x4| -> __m256d { pulp::bytemuck::cast(v.to_array()) };
        for g in &self.groups[index] {
            let (dx, dy) = (
                avx._mm256_sub_pd(mx, load(g.x)),
                avx._mm256_sub_pd(my, load(g.y)),
            );
            let d2 = avx._mm256_add_pd(avx._mm256_mul_pd(dx, dx), avx._mm256_mul_pd(dy, dy));
            let mut near =
                avx._mm256_movemask_pd(avx._mm256_cmp_pd::<_CMP_LE_OQ>(d2, load(g.reach2)));
            while near != 0 {
                let k = near.trailing_zeros() as usize;
                near &= near - 1;
                if checker.link_hits(start, end, g.obstacle[k]) {
                    return true;
                }
            }
        }
        false
    }

    /// The exact per-link clearances of a disc world (as `Exact`'s). Each link
    /// visits the discs by their distance from its reach (closest first) and stops once that
    /// distance alone exceeds the nearest disc found; of the others it skips every disc whose
    /// bounding circle about the midpoint can't beat the nearest one so far, and measures the
    /// rest by the collision crate's one closed form ([`link_distance_below`], which skips the
    /// square root of a disc that can't be nearer), so the numbers are `Exact`'s.
    #[inline]
    fn clearances_into(&self, arm: &PlanarArm, q: &[f64], out: &mut [f64]) {
        let r = arm.link_radius();
        for (link, o) in arm.link_poses(q).zip(out.iter_mut()) {
            let mid = nalgebra::center(&link.start, &link.end);
            let half = 0.5 * arm.links()[link.index] + r;
            let mut best = f64::INFINITY;
            for &(gap, disc) in &self.by_gap[link.index] {
                if gap >= best {
                    break;
                }
                // The disc is at least |c − mid| − half − radius away from the capsule.
                let reach = best + half + disc.radius;
                if (disc.center - mid).norm_squared() > reach * reach {
                    continue;
                }
                best = best.min(link_distance_below(link.start, link.end, r, &disc, best));
            }
            *o = best;
        }
    }
}

#[cfg(test)]
mod radius_tests {
    //! The certified step pinned to its documented formula (module docs):
    //! `r = min_i cᵢ / (Bᵢ + Mᵢ)` shrunk by `1 − 10⁻⁶`, `Mᵢ` the largest bound of a link that
    //! can touch link `i` (not `i` itself nor its neighbours) with self-collision on, 0 without.
    use super::*;
    use cspace_arm::PlanarArm;
    use cspace_collision::{Exact, World};
    use nalgebra::Point2;

    /// The formula, written out independently of [`MotionValidator::radius`].
    fn documented(bounds: &[f64], c: &[f64], self_collision: bool) -> f64 {
        let n = bounds.len();
        let mut r = f64::INFINITY;
        for i in 0..n {
            let others = (0..n).filter(|&j| j.abs_diff(i) >= 2);
            let m = if self_collision {
                others.map(|j| bounds[j]).fold(0.0, f64::max)
            } else {
                0.0
            };
            r = r.min(c[i] / (bounds[i] + m));
        }
        r * (1.0 - 1e-6)
    }

    #[test]
    fn the_certified_step_is_the_documented_bound() {
        let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![0.25; 4]).expect("arm");
        for self_collision in [false, true] {
            let world = World::new(arm.clone(), Vec::new()).with_self_collision(self_collision);
            let exact = Exact::new(world);
            let mut v = MotionValidator::new(&exact, EdgeMode::Certified).expect("validator");
            // Bounds and clearances where every term matters: with self-collision the
            // minimum is link 1's (its only non-neighbour, link 3, moves fastest) and link 3's.
            for (bounds, c) in [
                ([1.0, 2.0, 3.0, 4.0], [1.0, 1.0, 1.0, 1.0]),
                ([4.0, 0.5, 0.25, 2.0], [0.3, 0.9, 0.2, 0.7]),
                ([0.0, 0.0, 1.0, 0.0], [0.1, 0.1, 0.1, 0.1]),
            ] {
                v.bounds = SmallVec::from_slice(&bounds);
                let got = v.radius(&c);
                let want = documented(&bounds, &c, self_collision);
                assert!(
                    (got - want).abs() <= 1e-15 * want.abs().max(1.0),
                    "self-collision {self_collision}, bounds {bounds:?}, clearances {c:?}: \
                     radius {got}, the formula {want}"
                );
                // Never beyond the unshrunk bound: the shrink makes the step smaller.
                assert!(got < want / (1.0 - 1e-6) || got == 0.0);
            }
            // The first case by hand: 1/6 with self-collision (links 1 and 3), 1/4 without.
            v.bounds = smallvec![1.0, 2.0, 3.0, 4.0];
            let by_hand = if self_collision { 1.0 / 6.0 } else { 0.25 };
            let got = v.radius(&[1.0; 4]);
            assert!((got - by_hand * (1.0 - 1e-6)).abs() < 1e-15, "{got}");
        }
    }
}

#[cfg(test)]
mod own_test_tests {
    //! Single checks of a validator over an exact checker whose links each reach at most four
    //! discs go to the checker's own test instead of the culling (`own_test`): the two must
    //! agree, near contact included, on the worlds where that happens. (A conservative
    //! checker keeps the culling: the tree's own test of link 0 by a lowered threshold and its
    //! per-pair tests disagree within its margin of contact.)
    use super::*;
    use cspace_arm::AngleConvention;
    use cspace_collision::{CircleTree, Exact};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn seed_world(convention: AngleConvention, radius: f64) -> World {
        let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])
            .expect("arm")
            .with_convention(convention)
            .with_link_radius(radius)
            .expect("radius");
        let discs = [
            ((0.1913, 0.6968), 0.094),
            ((0.3439, 0.2629), 0.0619),
            ((0.8486, 0.5216), 0.1002),
        ];
        let obstacles = discs
            .iter()
            .map(|&((x, y), r)| Obstacle::Circle(Circle::new(Point2::new(x, y), r).expect("disc")))
            .collect();
        World::new(arm, obstacles)
    }

    #[test]
    fn the_reach_count_is_the_culling_s_and_only_certified_or_culled_validators_build_one() {
        let mut rng = ChaCha8Rng::seed_from_u64(41);
        for case in 0..200 {
            let links: Vec<f64> = (0..1 + case % 4)
                .map(|_| rng.random_range(0.05..0.3))
                .collect();
            let arm = PlanarArm::new(Point2::new(0.5, 0.5), links)
                .expect("arm")
                .with_link_radius(if case % 2 == 0 { 0.0 } else { 0.01 })
                .expect("radius");
            let obstacles = (0..case % 9)
                .map(|_| {
                    let c = Point2::new(rng.random_range(0.0..1.0), rng.random_range(0.0..1.0));
                    Obstacle::Circle(Circle::new(c, rng.random_range(0.01..0.1)).expect("disc"))
                })
                .collect();
            let world = World::new(arm, obstacles);
            let cull = Culling::new(&world, Verdicts::Exact, false).expect("culling");
            for most in 0..5 {
                assert_eq!(
                    Culling::reaches_at_most(&world, most),
                    cull.near.iter().all(|n| n.len() <= most),
                    "case {case}, at most {most}"
                );
            }
            let exact = Exact::new(world.clone());
            let discrete = MotionValidator::new(&exact, EdgeMode::discrete()).expect("validator");
            assert_eq!(discrete.cull.is_none(), discrete.own_test, "case {case}");
            let certified = MotionValidator::new(&exact, EdgeMode::Certified).expect("validator");
            assert!(certified.cull.is_some(), "case {case}");
            assert_eq!(certified.own_test, discrete.own_test, "case {case}");
        }
    }

    #[test]
    fn the_culled_check_placing_links_in_pairs_is_the_checker_s_verdict_near_contact_too() {
        // Arms of one to eight links (odd and even counts: the last pair's spare lane), both
        // conventions, capsules and segments, among many discs (links reach many of them):
        // the culled check, which stops placing links at the first colliding pair, answers as
        // the exact checker does, on random configurations and on pairs bisected to within
        // ~1e-15 rad of contact.
        let mut rng = ChaCha8Rng::seed_from_u64(23);
        let (mut near, mut hits) = (0, 0);
        for case in 0..32 {
            let links: Vec<f64> = (0..1 + case % 8)
                .map(|_| rng.random_range(0.03..0.15))
                .collect();
            let convention = if case % 3 == 0 {
                AngleConvention::Absolute
            } else {
                AngleConvention::Relative
            };
            let arm = PlanarArm::new(Point2::new(0.5, 0.5), links)
                .expect("arm")
                .with_convention(convention)
                .with_link_radius(if case % 2 == 0 { 0.0 } else { 0.01 })
                .expect("radius");
            let obstacles = (0..30)
                .map(|_| {
                    let c = Point2::new(rng.random_range(0.0..1.0), rng.random_range(0.0..1.0));
                    Obstacle::Circle(Circle::new(c, rng.random_range(0.01..0.06)).expect("disc"))
                })
                .collect();
            let world = World::new(arm, obstacles);
            let exact = Exact::new(world.clone());
            let cull = Culling::new(&world, Verdicts::Exact, false).expect("culling");
            // The portable copy too (the AVX2 one runs where the processor has it).
            #[allow(unused_mut)]
            let mut portable = Culling::new(&world, Verdicts::Exact, false).expect("culling");
            #[cfg(target_arch = "x86_64")]
            {
                portable.v3 = None;
            }
            let culled = |q: &[f64]| {
                let verdict = cull.collides(&exact, world.arm(), q);
                assert_eq!(portable.collides(&exact, world.arm(), q), verdict, "{q:?}");
                verdict
            };
            let space = world.arm().joint_space();
            for _ in 0..400 {
                let (mut a, mut b) = (space.sample(&mut rng), space.sample(&mut rng));
                assert_eq!(culled(&a), exact.collides(&a), "case {case}, {a:?}");
                hits += usize::from(exact.collides(&a));
                if exact.collides(&a) == exact.collides(&b) {
                    continue;
                }
                for _ in 0..60 {
                    let m: Vec<f64> = a.iter().zip(&b).map(|(x, y)| 0.5 * (x + y)).collect();
                    if exact.collides(&m) == exact.collides(&a) {
                        a = m;
                    } else {
                        b = m;
                    }
                }
                near += 1;
                assert_eq!(culled(&a), exact.collides(&a), "case {case}, {a:?}");
                assert_eq!(culled(&b), exact.collides(&b), "case {case}, {b:?}");
            }
        }
        assert!(
            near > 1000 && hits > 1000,
            "{near} brackets, {hits} collisions"
        );
    }

    #[test]
    fn the_checker_s_own_test_agrees_with_the_culling_near_contact_too() {
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        let mut near = 0;
        for world in [
            seed_world(AngleConvention::Absolute, 0.0),
            seed_world(AngleConvention::Relative, 0.0),
            seed_world(AngleConvention::Relative, 0.02),
        ] {
            let tree = CircleTree::new(world.clone(), 4).expect("depth 4");
            let v = MotionValidator::new(&tree, EdgeMode::discrete()).expect("validator");
            assert!(!v.own_test, "conservative verdicts keep the culling");
            let checkers: Vec<Box<dyn CollisionChecker>> =
                vec![Box::new(Exact::new(world.clone()))];
            let space = world.arm().joint_space();
            for checker in &checkers {
                let v = MotionValidator::new(checker.as_ref(), EdgeMode::discrete())
                    .expect("validator");
                assert!(
                    v.own_test,
                    "{}: the seed world's links reach few discs",
                    checker.name()
                );
                assert!(
                    v.cull.is_none(),
                    "discrete edges with the own test build no culling"
                );
                let cull = Culling::new(&world, Verdicts::Exact, false).expect("culling");
                assert!(cull.near.iter().all(|n| n.len() <= OWN_TEST_DISCS));
                let culled = |q: &[f64]| cull.collides(checker.as_ref(), v.arm, q);
                for _ in 0..3000 {
                    let (mut a, mut b) = (space.sample(&mut rng), space.sample(&mut rng));
                    assert_eq!(v.collides(&a), culled(&a), "{a:?}");
                    // Bisect towards the contact between a free and a colliding
                    // configuration: both ends of the last bracket lie within ~1e-15 rad of it.
                    if culled(&a) == culled(&b) {
                        continue;
                    }
                    for _ in 0..60 {
                        let m: Vec<f64> = a.iter().zip(&b).map(|(x, y)| 0.5 * (x + y)).collect();
                        if culled(&m) == culled(&a) {
                            a = m;
                        } else {
                            b = m;
                        }
                    }
                    for q in [&a, &b] {
                        assert_eq!(v.collides(q), culled(q), "{} at {q:?}", checker.name());
                    }
                    near += 1;
                }
            }
        }
        assert!(near > 500, "{near}");
        // clutter7's links reach up to 30 discs: the culling stays.
        let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.5 / 7.0; 7]).expect("arm");
        let obstacles = (0..30)
            .map(|i| {
                let a = i as f64 * 0.2;
                let c = Point2::new(0.5 + 0.3 * a.cos(), 0.5 + 0.3 * a.sin());
                Obstacle::Circle(Circle::new(c, 0.03).expect("disc"))
            })
            .collect();
        let exact = Exact::new(World::new(arm, obstacles));
        let v = MotionValidator::new(&exact, EdgeMode::discrete()).expect("validator");
        assert!(!v.own_test);
    }
}
