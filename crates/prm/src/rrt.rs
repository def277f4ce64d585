//! RRT-Connect: the bidirectional rapidly-exploring random tree of Kuffner and LaValle, as
//! OMPL's `geometric::RRTConnect` runs it, over the arm's joint space.
//!
//! Two trees grow, one from the start and one from the goal(s). Each iteration draws a uniform
//! random configuration, *extends* one tree towards it (from its nearest node, by at most
//! `range`), and, when that added a node, *connects* the other tree to the new node: extends it
//! towards that node again and again until it reaches it (the trees meet: solved) or is
//! trapped. The trees swap roles every iteration.
//!
//! Defaults follow OMPL:
//! - `range` is `0.2 ×` the joint space's maximum extent (OMPL's `SelfConfig` default, the
//!   `MAX_MOTION_LENGTH_AS_SPACE_EXTENT_FRACTION`), the extent being the diameter of the space
//!   under its metric: `π√d` on the `d`-torus (see [`JointSpace::max_extent`]);
//! - `intermediate_states` is off: an extension adds its end only; on, it adds the states along
//!   it at OMPL's default validity step of `0.01 ×` the extent;
//! - OMPL's RRTConnect has no goal bias parameter (the goal tree, rooted at the goal states, is
//!   what biases it towards the goal), and so has none here;
//! - several goal configurations (a goal region given as an end-effector point) root several
//!   goal trees in one, as OMPL's `GoalSampleableRegion` does.
//!
//! Edges are validated by [`MotionValidator`] in the chosen [`EdgeMode`], so in certified mode
//! every edge of both trees, and so every path, is collision-free along its whole motion. The
//! straight motions are the short way round on wrapping joints ([`JointSpace::interpolate`]).
//! Nearest neighbours are exact: a scan of every node, four at a time over the nodes stored
//! joint by joint (the trees of a first solution stay small: the benchmark problems' medians
//! are 19 and 39 nodes, where a scan beats any search structure), in 256-bit AVX2 steps where
//! the processor has them (through `pulp`'s x86-64-v3 token, the nearest so far kept per lane
//! without a branch; the same squared distances and the same node, the first of equals, as the
//! portable scan). The inner loops do their joint-space arithmetic without library calls
//! (`floor`, `fmod`) and without branching on where an angle lies (the turn count a
//! comparison turned into a number: those branches followed the random angles and
//! mispredicted), to the same bits as [`JointSpace`]'s, and the trees make room for 64 nodes
//! up front: a run plans the same paths as with the plain arithmetic, in about a third less
//! of the planner's own time (`examples/rrt_timing.rs`).
//!
//! A solve allocates little besides its trees and its path: the per-joint scratch lives inline
//! (arms of up to eight joints), the validator borrows the arm and builds no culling tables it
//! will not consult, and the path is assembled and unwrapped in place (the same bits as
//! [`Path::new`]). Before, a seed-relative solve made about 70 allocations, a tenth of its
//! instructions (callgrind).
//!
//! An extension checks its new end and the edge to it in one validator call
//! ([`MotionValidator::end_and_motion_valid`]); a connection's step that reaches its target (a
//! node of the other tree, valid, its clearances stored) checks the edge only.
//!
//! The same seed gives the same trees and path.

use crate::error::End;
use crate::params::RrtParams;
use crate::query::check_end;
use crate::space::{PlanningSpace, wrap_angle_positive_unbranched, wrap_angle_unbranched};
use crate::{
    Answer, EdgeMode, Goal, MotionValidator, Path, PlanError, PlanRequest, Stats, Termination,
};
use cspace_arm::{JointKind, JointSpace, wrap_angle, wrap_angle_positive};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use smallvec::{SmallVec, smallvec};
use std::f64::consts::TAU;
use web_time::Instant;
use wide::f64x4;

/// OMPL's default validity resolution as a fraction of the maximum extent (the spacing of
/// intermediate states).
pub(crate) const SEGMENT_FRACTION: f64 = 0.01;

/// Nodes a tree makes room for up front: a first solution's trees rarely grow past it (the
/// benchmark problems' medians are 19 and 39 nodes for both trees), so most runs never grow them.
/// For a two-joint arm each of its arrays is then at most 1 KiB, which the allocator hands out
/// from its per-thread cache (at 128 nodes they took its slower general path: a sixth of a
/// short run's allocation work).
const TREE_CAPACITY: usize = 64;

/// Joints of an arm whose per-solve scratch lives inline (no allocation).
const INLINE_JOINTS: usize = 8;

/// Per-solve scratch of one configuration (or its clearances).
type Scratch = SmallVec<[f64; INLINE_JOINTS]>;

/// Nodes the nearest-neighbour scan takes side by side.
const SCAN: usize = 4;

/// One tree: flat configurations, parents (`u32::MAX` for a root), and in certified mode the
/// per-link clearances of every node; and for the nearest-neighbour scan the same
/// configurations in groups of [`SCAN`] nodes, joint by joint (group `g` holds joint 0 of its
/// nodes, then joint 1, …; the last group padded with `+∞`).
#[derive(Clone, Debug, Default)]
struct Tree {
    d: usize,
    q: Vec<f64>,
    parent: Vec<u32>,
    clear: Vec<f64>,
    groups: Vec<f64>,
    /// The x86-64-v3 token where this processor has AVX2: the nearest scan then runs in its
    /// copy compiled for it ([`Tree::nearest_avx2`]).
    #[cfg(target_arch = "x86_64")]
    v3: Option<pulp::x86::V3>,
}

const ROOT: u32 = u32::MAX;

impl Tree {
    /// An empty tree of `d`-joint configurations, with room for [`TREE_CAPACITY`] nodes (and
    /// their clearances when `certified`).
    fn new(d: usize, certified: bool) -> Self {
        Self {
            d,
            q: Vec::with_capacity(TREE_CAPACITY * d),
            parent: Vec::with_capacity(TREE_CAPACITY),
            clear: Vec::with_capacity(if certified { TREE_CAPACITY * d } else { 0 }),
            groups: Vec::with_capacity(TREE_CAPACITY * d),
            #[cfg(target_arch = "x86_64")]
            v3: pulp::x86::V3::try_new(),
        }
    }

    /// The same tree scanning by the portable copy only (the tests compare the two).
    #[cfg(test)]
    fn portable(mut self) -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            self.v3 = None;
        }
        self
    }

    fn len(&self, d: usize) -> usize {
        self.q.len() / d
    }

    fn node(&self, i: usize, d: usize) -> &[f64] {
        &self.q[i * d..(i + 1) * d]
    }

    fn clearances(&self, i: usize, d: usize) -> &[f64] {
        if self.clear.is_empty() {
            &[]
        } else {
            &self.clear[i * d..(i + 1) * d]
        }
    }

    fn push(&mut self, q: &[f64], parent: u32, clear: Option<&[f64]>) -> usize {
        let i = self.parent.len();
        self.q.extend_from_slice(q);
        self.parent.push(parent);
        if let Some(c) = clear {
            self.clear.extend_from_slice(c);
        }
        let (g, lane) = (i / SCAN, i % SCAN);
        if lane == 0 {
            self.groups.resize((g + 1) * SCAN * self.d, f64::INFINITY);
        }
        for (k, &x) in q.iter().enumerate() {
            self.groups[(g * self.d + k) * SCAN + lane] = x;
        }
        i
    }

    /// The nearest node to `q` (the first of equals) and its distance, by an exact scan of
    /// every node, [`SCAN`] at a time. Per joint the distance term is `min(|a − b|, 2π −
    /// |a − b|)` on a wrapping joint, `|a − b|` on a limited one; the squares are summed joint
    /// by joint, the same operations for every node (padding nodes at `+∞` never win).
    ///
    /// Arms of up to eight joints take a copy of the scan compiled for their joint count
    /// ([`Self::nearest_of`]), the same operations in the same order.
    fn nearest(&self, q: &[f64], wrap: &[bool]) -> (usize, f64) {
        #[cfg(target_arch = "x86_64")]
        if let Some(v3) = self.v3 {
            return v3.vectorize(NearestOnV3 {
                tree: self,
                q,
                wrap,
                v3,
            });
        }
        self.nearest_portable(q, wrap)
    }

    /// [`Self::nearest`] by the portable scan (`wide`'s lanes, two SSE2 steps per four nodes
    /// on the baseline x86-64 target).
    fn nearest_portable(&self, q: &[f64], wrap: &[bool]) -> (usize, f64) {
        match self.d {
            1 => self.nearest_of::<1>(q, wrap),
            2 => self.nearest_of::<2>(q, wrap),
            3 => self.nearest_of::<3>(q, wrap),
            4 => self.nearest_of::<4>(q, wrap),
            5 => self.nearest_of::<5>(q, wrap),
            6 => self.nearest_of::<6>(q, wrap),
            7 => self.nearest_of::<7>(q, wrap),
            8 => self.nearest_of::<8>(q, wrap),
            _ => self.nearest_any(q, wrap),
        }
    }

    /// [`Self::nearest`] for `D` joints: the joint loop unrolled and the query's joints
    /// splatted once per scan (a sixth less of the scan's instructions at seven joints,
    /// callgrind).
    #[inline(always)]
    fn nearest_of<const D: usize>(&self, q: &[f64], wrap: &[bool]) -> (usize, f64) {
        let (Ok(q), Ok(wrap)) = (<&[f64; D]>::try_from(q), <&[bool; D]>::try_from(wrap)) else {
            return self.nearest_any(q, wrap);
        };
        let tau = f64x4::splat(TAU);
        let qs: [f64x4; D] = std::array::from_fn(|j| f64x4::splat(q[j]));
        let mut best = f64::INFINITY;
        let mut best_i = 0;
        for (g, group) in self.groups.chunks_exact(SCAN * D).enumerate() {
            let mut s = f64x4::ZERO;
            for j in 0..D {
                let lanes = [
                    group[j * SCAN],
                    group[j * SCAN + 1],
                    group[j * SCAN + 2],
                    group[j * SCAN + 3],
                ];
                let mut x = (f64x4::new(lanes) - qs[j]).abs();
                if wrap[j] {
                    x = x.fast_min(tau - x);
                }
                s += x * x;
            }
            Self::closest_lane(s, g, &mut best, &mut best_i);
        }
        (best_i, best.sqrt())
    }

    /// [`Self::nearest`] for any joint count.
    fn nearest_any(&self, q: &[f64], wrap: &[bool]) -> (usize, f64) {
        let tau = f64x4::splat(TAU);
        let width = SCAN * self.d;
        if width == 0 {
            return (0, 0.0);
        }
        let mut best = f64::INFINITY;
        let mut best_i = 0;
        for (g, group) in self.groups.chunks_exact(width).enumerate() {
            let mut s = f64x4::ZERO;
            for ((joint, &b), &w) in group.chunks_exact(SCAN).zip(q).zip(wrap) {
                let lanes = [joint[0], joint[1], joint[2], joint[3]];
                let mut x = (f64x4::new(lanes) - f64x4::splat(b)).abs();
                if w {
                    x = x.fast_min(tau - x);
                }
                s += x * x;
            }
            Self::closest_lane(s, g, &mut best, &mut best_i);
        }
        (best_i, best.sqrt())
    }

    /// [`Self::nearest`] in the AVX2 copy (inside [`pulp::x86::V3::vectorize`]), for every
    /// joint count: per group of [`SCAN`] nodes one 256-bit step per operation of the portable
    /// scan (the same operations per node in the same order, so the same squared distances to
    /// the bit), and the nearest so far kept per lane without a branch (each lane's first
    /// strictly smaller distance and its group), the lanes reduced at the end to the smallest
    /// distance and, of equals, the smallest node index: the first of equals, as the scan in
    /// node order takes it.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn nearest_avx2(&self, v3: pulp::x86::V3, q: &[f64], wrap: &[bool]) -> (usize, f64) {
        macro_rules! by_joints {
            ($($n:literal)*) => {
                match self.d {
                    $($n => if let (Ok(q), Ok(wrap)) =
                        (<&[f64; $n]>::try_from(q), <&[bool; $n]>::try_from(wrap))
                    {
                        return self.nearest_avx2_of::<$n>(v3, q, wrap);
                    },)*
                    _ => {}
                }
            };
        }
        by_joints!(1 2 3 4 5 6 7 8);
        self.nearest_avx2_any(v3, q, wrap)
    }

    /// [`Self::nearest_avx2`] for `D` joints (the joint loop unrolled, the query splatted
    /// once).
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn nearest_avx2_of<const D: usize>(
        &self,
        v3: pulp::x86::V3,
        q: &[f64; D],
        wrap: &[bool; D],
    ) -> (usize, f64) {
        use std::arch::x86_64::__m256d;
        let avx = v3.avx;
        let sign = avx._mm256_set1_pd(-0.0);
        let qs: [__m256d; D] = std::array::from_fn(|j| avx._mm256_set1_pd(q[j]));
        let circle: [__m256d; D] = std::array::from_fn(|j| Lanes4::circle(v3, wrap[j]));
        let mut near = Lanes4::new(v3);
        for group in self.groups.chunks_exact(SCAN * D) {
            let mut s = avx._mm256_setzero_pd();
            for j in 0..D {
                let x = Lanes4::load(&group[j * SCAN..(j + 1) * SCAN]);
                let x = avx._mm256_andnot_pd(sign, avx._mm256_sub_pd(x, qs[j]));
                let x = avx._mm256_min_pd(x, avx._mm256_sub_pd(circle[j], x));
                s = avx._mm256_add_pd(s, avx._mm256_mul_pd(x, x));
            }
            near.offer(s);
        }
        near.nearest()
    }

    /// [`Self::nearest_avx2`] for any joint count.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn nearest_avx2_any(&self, v3: pulp::x86::V3, q: &[f64], wrap: &[bool]) -> (usize, f64) {
        let avx = v3.avx;
        let width = SCAN * self.d;
        if width == 0 {
            return (0, 0.0);
        }
        let sign = avx._mm256_set1_pd(-0.0);
        let mut near = Lanes4::new(v3);
        for group in self.groups.chunks_exact(width) {
            let mut s = avx._mm256_setzero_pd();
            for ((joint, &b), &w) in group.chunks_exact(SCAN).zip(q).zip(wrap) {
                let x = Lanes4::load(joint);
                let x = avx._mm256_andnot_pd(sign, avx._mm256_sub_pd(x, avx._mm256_set1_pd(b)));
                let x = avx._mm256_min_pd(x, avx._mm256_sub_pd(Lanes4::circle(v3, w), x));
                s = avx._mm256_add_pd(s, avx._mm256_mul_pd(x, x));
            }
            near.offer(s);
        }
        near.nearest()
    }

    /// Takes each lane of group `g`'s squared distances `s` that is strictly nearer than
    /// `best` as the nearest so far (`best`, at node `best_i`), lanes in order: of equal
    /// distances the first wins.
    #[inline(always)]
    fn closest_lane(s: f64x4, g: usize, best: &mut f64, best_i: &mut usize) {
        for (lane, &si) in s.to_array().iter().enumerate() {
            if si < *best {
                *best = si;
                *best_i = g * SCAN + lane;
            }
        }
    }

    /// The nodes from node `i` up to its root, node first.
    fn chain(&self, mut i: usize) -> impl Iterator<Item = usize> + '_ {
        let mut done = false;
        std::iter::from_fn(move || {
            if done {
                return None;
            }
            let at = i;
            match self.parent[i] {
                ROOT => done = true,
                p => i = p as usize,
            }
            Some(at)
        })
    }
}

/// [`Tree::nearest_avx2`] run inside a function compiled for x86-64-v3 (the scan inlined into
/// it).
#[cfg(target_arch = "x86_64")]
struct NearestOnV3<'t> {
    tree: &'t Tree,
    q: &'t [f64],
    wrap: &'t [bool],
    v3: pulp::x86::V3,
}

#[cfg(target_arch = "x86_64")]
impl pulp::NullaryFnOnce for NearestOnV3<'_> {
    type Output = (usize, f64);
    #[inline(always)]
    fn call(self) -> (usize, f64) {
        self.tree.nearest_avx2(self.v3, self.q, self.wrap)
    }
}

/// The nearest node so far of an AVX2 scan, per lane: each lane's smallest squared distance
/// (its first, taken only when strictly smaller) and the group it was in.
#[cfg(target_arch = "x86_64")]
struct Lanes4 {
    v3: pulp::x86::V3,
    best: std::arch::x86_64::__m256d,
    /// The node of each lane's best, as a float (exact: far below 2⁵³ nodes).
    node: std::arch::x86_64::__m256d,
    /// The nodes of the next offer.
    next: std::arch::x86_64::__m256d,
}

#[cfg(target_arch = "x86_64")]
impl Lanes4 {
    #[inline(always)]
    fn new(v3: pulp::x86::V3) -> Self {
        let avx = v3.avx;
        Self {
            v3,
            best: avx._mm256_set1_pd(f64::INFINITY),
            node: avx._mm256_setzero_pd(),
            next: avx._mm256_set_pd(3.0, 2.0, 1.0, 0.0),
        }
    }

    /// The rest of the circle is `2π − x` on a wrapping joint; on a limited one `+∞ − x`
    /// (`+∞`, or NaN for a padding node's `+∞`), whose minimum with `x` leaves the term as it
    /// was (`x`; a padding node's sum, `+∞` or NaN, never wins either way), without a branch
    /// per joint.
    #[inline(always)]
    fn circle(v3: pulp::x86::V3, wraps: bool) -> std::arch::x86_64::__m256d {
        v3.avx
            ._mm256_set1_pd(if wraps { TAU } else { f64::INFINITY })
    }

    /// Four lanes of a tree's groups (`lanes` has [`SCAN`] of them).
    #[inline(always)]
    fn load(lanes: &[f64]) -> std::arch::x86_64::__m256d {
        let four: [f64; SCAN] = std::array::from_fn(|k| lanes[k]);
        pulp::bytemuck::cast(four)
    }

    /// The next group's squared distances.
    #[inline(always)]
    fn offer(&mut self, s: std::arch::x86_64::__m256d) {
        use std::arch::x86_64::_CMP_LT_OQ;
        let avx = self.v3.avx;
        // Ordered: a NaN distance never wins, as `s < best` in the scan in node order.
        let better = avx._mm256_cmp_pd::<_CMP_LT_OQ>(s, self.best);
        self.best = avx._mm256_blendv_pd(self.best, s, better);
        self.node = avx._mm256_blendv_pd(self.node, self.next, better);
        self.next = avx._mm256_add_pd(self.next, avx._mm256_set1_pd(SCAN as f64));
    }

    /// The nearest node and its distance: the smallest of the lanes' bests and, of equals,
    /// the smallest node index (node 0 at `+∞` when no distance was below it, as the scan in
    /// node order leaves it).
    #[inline(always)]
    fn nearest(&self) -> (usize, f64) {
        let best: [f64; SCAN] = pulp::bytemuck::cast(self.best);
        let node: [f64; SCAN] = pulp::bytemuck::cast(self.node);
        // A lane never taken holds node 0 at `+∞`: it wins only when no lane was taken.
        let (mut b, mut at) = (f64::INFINITY, 0.0);
        for (&s, &i) in best.iter().zip(&node) {
            if s < b || (s == b && i < at) {
                (b, at) = (s, i);
            }
        }
        (at as usize, b.sqrt())
    }
}

/// The distance between `a` and `b` in `space`: [`JointSpace::distance`] to the bit, inline
/// (the short-way difference per joint, squares summed in joint order).
#[inline(always)]
fn distance(wrap: &[bool], a: &[f64], b: &[f64]) -> f64 {
    let mut s = 0.0;
    for ((&x, &y), &w) in a.iter().zip(b).zip(wrap) {
        let d = if w {
            wrap_angle_unbranched(y - x)
        } else {
            y - x
        };
        s += d * d;
    }
    s.sqrt()
}

/// The point a fraction `t` of the way from `a` to `b` into `out`:
/// [`JointSpace::interpolate_into`] to the bit, inline.
#[inline(always)]
fn interpolate_into(wrap: &[bool], a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
    for (((o, &x), &y), &w) in out.iter_mut().zip(a).zip(b).zip(wrap) {
        *o = if w {
            wrap_angle_positive_unbranched(x + t * wrap_angle_unbranched(y - x))
        } else {
            x + t * (y - x)
        };
    }
}

/// Whether `distance(wrap, a, b) == 0.0`, joint by joint, stopping at the first joint whose
/// term is not zero (most often the first): a sum of squares is zero exactly when every
/// square is (each is `≥ 0`, and a positive one keeps the rounded sum positive), and a NaN
/// term makes both answers `false`.
#[inline(always)]
fn coincide(wrap: &[bool], a: &[f64], b: &[f64]) -> bool {
    for ((&x, &y), &w) in a.iter().zip(b).zip(wrap) {
        let d = if w {
            wrap_angle_unbranched(y - x)
        } else {
            y - x
        };
        if d * d != 0.0 {
            return false;
        }
    }
    true
}

/// `configs` unwrapped in place, each from the one before: [`JointSpace::unwrap_path`] to the
/// bit, without a new vector per configuration.
fn unwrap_path(wrap: &[bool], configs: &mut [Vec<f64>]) {
    for i in 1..configs.len() {
        let (done, rest) = configs.split_at_mut(i);
        for ((x, &p), &w) in rest[0].iter_mut().zip(&done[i - 1]).zip(wrap) {
            if w {
                let target = p + wrap_angle(*x - p);
                let k = ((target - *x) / TAU).round();
                *x += TAU * k;
            }
        }
    }
}

/// The two trees of an RRT-Connect run, for drawing: every edge as its two configurations.
#[derive(Clone, Debug, Default)]
pub struct RrtTrees {
    dim: usize,
    trees: [Tree; 2],
}

impl RrtTrees {
    /// Nodes of the start tree.
    pub fn start_nodes(&self) -> usize {
        self.trees[0].parent.len()
    }

    /// Nodes of the goal tree (every goal configuration is a root).
    pub fn goal_nodes(&self) -> usize {
        self.trees[1].parent.len()
    }

    /// Roots of the goal tree: the goal configurations.
    pub fn goal_roots(&self) -> usize {
        self.trees[1].parent.iter().filter(|p| **p == ROOT).count()
    }

    /// Every tree edge as the configurations of its two ends (child, parent), the start tree's
    /// first; each is the short-way motion between them.
    pub fn segments(&self) -> impl Iterator<Item = (&[f64], &[f64])> + '_ {
        let d = self.dim;
        self.trees.iter().flat_map(move |t| {
            t.parent
                .iter()
                .enumerate()
                .filter(|(_, p)| **p != ROOT)
                .map(move |(i, &p)| (t.node(i, d), t.node(p as usize, d)))
        })
    }
}

/// The result of [`rrt_connect`]: the (unsmoothed) path with the run's statistics, and the
/// trees.
#[derive(Clone, Debug)]
pub struct RrtAnswer {
    /// The path start to goal and the statistics: `samples` = iterations, `nodes` = nodes of
    /// both trees, `edges` = tree edges plus the connection, `components` = 1, `build_ms` = the
    /// time until the trees met, `query_ms` = path extraction.
    pub answer: Answer,
    /// The trees.
    pub trees: RrtTrees,
    /// Extensions tried (each a new state and the motion to it).
    pub motions_checked: u64,
    /// Extensions found valid (OMPL's valid segment fraction is their share).
    pub motions_valid: u64,
    /// Batches of configurations the edge checks handed to the checker's vectorized path
    /// ([`MotionValidator::batches`]: the rounds of the discrete rakes, the certified screens).
    pub batches: u64,
}

enum Grow {
    Trapped,
    Advanced(usize),
    Reached(usize),
}

struct Run<'v, 'c> {
    v: &'v mut MotionValidator<'c>,
    /// Per joint: whether it wraps.
    wrap: SmallVec<[bool; INLINE_JOINTS]>,
    d: usize,
    range: f64,
    step: Option<f64>,
    certified: bool,
    x: Scratch,
    cx: Scratch,
    /// Scratch of the intermediate states: an extension's start, a state and its clearances.
    from: Scratch,
    qi: Scratch,
    ci: Scratch,
    checked: u64,
    valid: u64,
}

impl Run<'_, '_> {
    /// Extends `tree` towards `target` from its nearest node (or from `from`, known nearest).
    /// `known` holds the target's clearances when the target is known valid (a node of the
    /// other tree, as a connection's target is; empty ones in discrete mode): reaching it then
    /// checks the motion only (the end's verdict and clearances would be the same again).
    fn extend(
        &mut self,
        tree: &mut Tree,
        target: &[f64],
        from: Option<usize>,
        known: Option<&[f64]>,
    ) -> Grow {
        let d = self.d;
        let wrap = &self.wrap[..d];
        let (n, dist) = match from {
            Some(i) => (i, distance(wrap, tree.node(i, d), target)),
            None => tree.nearest(target, wrap),
        };
        let reach = dist <= self.range;
        if reach {
            self.x.copy_from_slice(target);
        } else {
            interpolate_into(
                wrap,
                tree.node(n, d),
                target,
                self.range / dist,
                &mut self.x,
            );
            if coincide(wrap, tree.node(n, d), &self.x) {
                return Grow::Trapped;
            }
        }
        self.checked += 1;
        let none: [f64; 0] = [];
        let valid = match known {
            Some(clear) if reach => {
                if self.certified {
                    self.cx.copy_from_slice(clear);
                }
                let cx: &[f64] = if self.certified { &self.cx } else { &none };
                self.v
                    .motion_valid_between(tree.node(n, d), tree.clearances(n, d), &self.x, cx)
            }
            _ => self.v.end_and_motion_valid(
                tree.node(n, d),
                tree.clearances(n, d),
                &self.x,
                &mut self.cx,
            ),
        };
        if !valid {
            return Grow::Trapped;
        }
        self.valid += 1;
        let mut parent = n;
        if let Some(step) = self.step {
            let len = distance(&self.wrap, tree.node(n, d), &self.x);
            let count = (len / step).ceil() as usize;
            self.from.copy_from_slice(tree.node(n, d));
            for i in 1..count {
                interpolate_into(
                    &self.wrap,
                    &self.from,
                    &self.x,
                    i as f64 / count as f64,
                    &mut self.qi,
                );
                let clear = if self.certified {
                    // On a certified edge: valid; its clearances serve later edges from it.
                    self.v.valid_with_clearances(&self.qi, &mut self.ci);
                    Some(self.ci.as_slice())
                } else {
                    None
                };
                parent = tree.push(&self.qi, parent as u32, clear);
            }
        }
        let clear = self.certified.then_some(self.cx.as_slice());
        let i = tree.push(&self.x, parent as u32, clear);
        if reach {
            Grow::Reached(i)
        } else {
            Grow::Advanced(i)
        }
    }
}

/// The path from the start tree's root through its node `si`, the meeting, and the goal tree's
/// node `gi` to its root: as `Path::new` makes it of the nodes' configurations, the first
/// replaced by the query's `start` and the last by the goal of `goals` it is the canonical
/// form of (both as given, `d` joints each), unwrapped from the first, its length measured;
/// the same bits, without a vector per node for the chains and the unwrapping.
fn path_of(
    trees: &[Tree; 2],
    (si, gi): (usize, usize),
    start: &[f64],
    goals: &[Vec<f64>],
    space: &JointSpace,
    wrap: &[bool],
) -> Path {
    let d = space.dim();
    // The start tree's chain root first, then the goal tree's from the meeting node on (whose
    // first node is the start tree's meeting node: left out).
    let there = trees[0].chain(si).count();
    let back = trees[1].chain(gi).count();
    let mut configs: Vec<Vec<f64>> = Vec::with_capacity(there + back - 1);
    configs.resize_with(there, Vec::new);
    for (slot, i) in configs.iter_mut().rev().zip(trees[0].chain(si)) {
        *slot = trees[0].node(i, d).to_vec();
    }
    configs.extend(
        trees[1]
            .chain(gi)
            .skip(1)
            .map(|i| trees[1].node(i, d).to_vec()),
    );
    // The query's own start and goal at the ends, in place of their canonical forms (the same
    // configurations, possibly written with other turns): the path then runs on from the
    // start as given and, unwrapped, ends at the goal as given. (Both have `d` joints:
    // `check_end` saw to it.)
    if let Some(first) = configs.first_mut() {
        first.copy_from_slice(start);
    }
    if let Some(last) = configs.last_mut()
        && let Some(own) = goals.iter().find(|g| {
            // `space.canonical(g) == last`, without the copy.
            g.iter()
                .zip(last.iter())
                .zip(wrap)
                .all(|((&x, &y), &w)| (if w { wrap_angle_positive(x) } else { x }) == y)
        })
    {
        last.copy_from_slice(own);
    }
    // `Path::new`: unwrapped from the first, its length measured; the same bits.
    unwrap_path(wrap, &mut configs);
    let length = crate::path::path_length(space, &configs);
    Path {
        configs,
        length,
        length_before_smoothing: length,
    }
}

/// Plans from `start` to `goal` with RRT-Connect (Kuffner and LaValle, as OMPL runs it), as the
/// request says (its planner must be [`Algorithm::RrtConnect`](crate::Algorithm)), without
/// smoothing ([`plan`](crate::plan) smooths): a configuration goal roots the goal tree; an
/// end-effector goal roots it at every goal configuration found for the point (see
/// [`query`](crate::query) for how they are found). The request's termination condition (and
/// time limit) is checked once per iteration; the run gives up after a million iterations.
///
/// # Errors
/// [`PlanError::BadParameter`] for a bad request, an unusable start or goal as for
/// [`query`](crate::query), [`PlanError::LimitExceeded`] when the trees never meet,
/// [`PlanError::Terminated`] when the termination condition fires first.
///
/// # Example
/// ```
/// use cspace_arm::{AngleConvention, PlanarArm};
/// use cspace_collision::{Circle, Exact, Obstacle, World};
/// use cspace_prm::{Goal, PlanRequest, rrt_connect};
/// use nalgebra::Point2;
/// use std::f64::consts::PI;
///
/// // The benchmark problem seed-relative: from straight up to straight left.
/// let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?
///     .with_convention(AngleConvention::Relative);
/// let discs = [((0.1913, 0.6968), 0.094), ((0.3439, 0.2629), 0.0619), ((0.8486, 0.5216), 0.1002)];
/// let obstacles = discs
///     .iter()
///     .map(|&((x, y), r)| Circle::new(Point2::new(x, y), r).map(Obstacle::Circle))
///     .collect::<Result<Vec<_>, _>>()?;
/// let exact = Exact::new(World::new(arm, obstacles));
/// let request = PlanRequest::new("rrt-connect".parse()?).with_seed(3);
/// let run = rrt_connect(&exact, &[PI / 2.0, 0.0], &Goal::Config(vec![PI, 0.0]), &request)?;
/// assert_eq!(run.answer.path.configs.first().map(|q| q[0]), Some(PI / 2.0));
/// assert_eq!(run.answer.stats.components, 1);
/// assert!(run.motions_valid <= run.motions_checked);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn rrt_connect<'a>(
    space: impl Into<PlanningSpace<'a>>,
    start: &[f64],
    goal: &Goal,
    request: &PlanRequest,
) -> Result<RrtAnswer, PlanError> {
    request.validate()?;
    let params = request.rrt_connect_params()?;
    run(
        space.into(),
        &params,
        start,
        goal,
        &request.stop_condition(),
    )
}

/// RRT-Connect of `params` to either kind of goal under `termination`.
pub(crate) fn run(
    space: PlanningSpace<'_>,
    params: &RrtParams,
    start: &[f64],
    goal: &Goal,
    termination: &Termination,
) -> Result<RrtAnswer, PlanError> {
    match goal {
        Goal::Config(g) => grow(space, params, start, std::slice::from_ref(g), termination),
        Goal::Point { target, region } => {
            params.validate()?;
            let goals = {
                let mut v = MotionValidator::new(space, params.edges)?;
                crate::query::goal_configurations(&mut v, *target, region)?
            };
            grow(space, params, start, &goals, termination)
        }
    }
}

/// RRT-Connect of `params` to any of several goal configurations (each roots the goal tree),
/// stopping with [`PlanError::Terminated`] as soon as `termination` fires.
pub(crate) fn grow(
    checker: PlanningSpace<'_>,
    params: &RrtParams,
    start: &[f64],
    goals: &[Vec<f64>],
    termination: &Termination,
) -> Result<RrtAnswer, PlanError> {
    let started = Instant::now();
    params.validate()?;
    let mut v = MotionValidator::new(checker, params.edges)?.with_probe_limit(params.probe_limit);
    let d = v.space().dim();
    let certified = params.edges == EdgeMode::Certified;
    let mut cs: Scratch = smallvec![f64::NAN; d];
    let s = check_end(&mut v, End::Start, start, &mut cs)?;
    if goals.is_empty() {
        return Err(PlanError::BadParameter {
            name: "goals",
            value: "[]".into(),
            rule: "RRT-Connect needs at least one goal configuration",
        });
    }
    let mut trees = [Tree::new(d, certified), Tree::new(d, certified)];
    trees[0].push(&s, ROOT, certified.then_some(cs.as_slice()));
    let mut cg: Scratch = smallvec![f64::NAN; d];
    for g in goals {
        let g = check_end(&mut v, End::Goal, g, &mut cg)?;
        trees[1].push(&g, ROOT, certified.then_some(cg.as_slice()));
    }
    let space = v.space();
    let extent = space.max_extent();
    // Each joint's sampling range ([`JointSpace::sample_into`]'s draws, inline).
    let ranges: SmallVec<[(f64, f64); INLINE_JOINTS]> =
        space.joints().iter().map(JointKind::range).collect();
    let mut run = Run {
        wrap: space
            .joints()
            .iter()
            .map(|j| *j == JointKind::Wrapping)
            .collect(),
        range: params.range_in(space),
        step: params
            .intermediate_states
            .then_some(SEGMENT_FRACTION * extent),
        v: &mut v,
        d,
        certified,
        x: smallvec![0.0; d],
        cx: smallvec![f64::NAN; d],
        from: smallvec![0.0; d],
        qi: smallvec![0.0; d],
        ci: smallvec![f64::NAN; d],
        checked: 0,
        valid: 0,
    };
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let mut r: Scratch = smallvec![0.0; d];
    let mut target: Scratch = smallvec![0.0; d];
    // The target's clearances (certified mode; none in discrete mode).
    let mut target_clear: Scratch = smallvec![f64::NAN; if certified { d } else { 0 }];
    let mut a = 0usize;
    let mut met = None;
    let mut iterations = 0;
    while iterations < params.max_iterations {
        if let Err(stop) = termination.check() {
            return Err(PlanError::Terminated {
                stop,
                during: "growing the trees",
            });
        }
        iterations += 1;
        // `JointSpace::sample_into`: the same draws, in joint order.
        for (o, &(lo, hi)) in r.iter_mut().zip(&ranges) {
            *o = lo + (hi - lo) * rng.random::<f64>();
        }
        let (ta, tb) = if a == 0 {
            let (x, y) = trees.split_at_mut(1);
            (&mut x[0], &mut y[0])
        } else {
            let (x, y) = trees.split_at_mut(1);
            (&mut y[0], &mut x[0])
        };
        let added = match run.extend(ta, &r, None, None) {
            Grow::Trapped => None,
            Grow::Advanced(i) | Grow::Reached(i) => Some(i),
        };
        if let Some(i) = added {
            target.copy_from_slice(ta.node(i, d));
            if certified {
                target_clear.copy_from_slice(ta.clearances(i, d));
            }
            let mut from = None;
            loop {
                match run.extend(tb, &target, from, Some(&target_clear)) {
                    Grow::Trapped => break,
                    // The node just added lies on the way to the target, nearer to it than
                    // any other node of its tree: the next extension starts from it.
                    Grow::Advanced(j) => from = Some(j),
                    Grow::Reached(j) => {
                        met = Some(if a == 0 { (i, j) } else { (j, i) });
                        break;
                    }
                }
            }
        }
        if met.is_some() {
            break;
        }
        a = 1 - a;
    }
    let extracted = Instant::now();
    let build_ms = extracted.duration_since(started).as_secs_f64() * 1e3;
    let (motions_checked, motions_valid) = (run.checked, run.valid);
    let wrap = run.wrap;
    let nodes = trees[0].len(d) + trees[1].len(d);
    let Some((si, gi)) = met else {
        return Err(PlanError::LimitExceeded {
            what: "RRT-Connect iterations (max_iterations)",
            limit: params.max_iterations,
        });
    };
    let path = path_of(&trees, (si, gi), start, goals, v.space(), &wrap);
    let stats = Stats {
        samples: iterations,
        nodes,
        edges: nodes - 1 - goals.len() + 1,
        components: 1,
        collision_checks: v.checks(),
        build_ms,
        query_ms: extracted.elapsed().as_secs_f64() * 1e3,
        smooth_ms: 0.0,
    };
    Ok(RrtAnswer {
        answer: Answer { path, stats },
        trees: RrtTrees { dim: d, trees },
        motions_checked,
        motions_valid,
        batches: v.batches(),
    })
}

#[cfg(test)]
mod scan_tests {
    //! The tree's nearest-neighbour scan against the plain scan it replaced, and the paths of
    //! the benchmark problem pinned to the ones planned before the scan, the angle arithmetic
    //! and the rakes were rewritten for speed.
    use super::*;
    use cspace_collision::{Circle, Exact, Obstacle, World};
    use nalgebra::Point2;
    use rand::Rng;

    /// The first nearest node by the plain scan: every node, joint by joint.
    fn plain_nearest(nodes: &[Vec<f64>], q: &[f64], wrap: &[bool]) -> (usize, f64) {
        let mut best = f64::INFINITY;
        let mut best_i = 0;
        for (i, p) in nodes.iter().enumerate() {
            let mut s = 0.0;
            for ((&a, &b), &w) in p.iter().zip(q).zip(wrap) {
                let mut x = (a - b).abs();
                if w {
                    x = x.min(TAU - x);
                }
                s += x * x;
            }
            if s < best {
                best = s;
                best_i = i;
            }
        }
        (best_i, best.sqrt())
    }

    /// Random configurations on a space of wrapping and limited joints, with seams, repeats and
    /// whole turns among them.
    fn awkward_pairs(rng: &mut ChaCha8Rng, n: usize) -> Vec<(Vec<f64>, Vec<f64>)> {
        (0..n)
            .map(|i| {
                let a: Vec<f64> = (0..3).map(|_| rng.random_range(-7.0..13.0)).collect();
                let b: Vec<f64> = match i % 4 {
                    0 => a.clone(),
                    1 => a.iter().map(|x| x + TAU).collect(),
                    2 => a
                        .iter()
                        .map(|x| x + rng.random_range(-1e-9..1e-9))
                        .collect(),
                    _ => (0..3).map(|_| rng.random_range(-7.0..13.0)).collect(),
                };
                (a, b)
            })
            .collect()
    }

    #[test]
    fn the_inline_joint_arithmetic_is_the_joint_space_s_to_the_bit() {
        let space = JointSpace::new(vec![
            JointKind::Wrapping,
            JointKind::Limited { lo: -7.0, hi: 13.0 },
            JointKind::Wrapping,
        ]);
        let wrap = [true, false, true];
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        let bits = |q: &[f64]| q.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        for (a, b) in awkward_pairs(&mut rng, 20_000) {
            assert_eq!(
                distance(&wrap, &a, &b).to_bits(),
                space.distance(&a, &b).to_bits(),
                "{a:?} {b:?}"
            );
            let t = rng.random_range(0.0..1.0);
            let (mut got, mut want) = (vec![0.0; 3], vec![0.0; 3]);
            interpolate_into(&wrap, &a, &b, t, &mut got);
            space.interpolate_into(&a, &b, t, &mut want);
            assert_eq!(bits(&got), bits(&want), "{a:?} {b:?} at {t}");
        }
        for len in [0, 1, 2, 7] {
            let mut path: Vec<Vec<f64>> = (0..len)
                .map(|_| (0..3).map(|_| rng.random_range(-7.0..13.0)).collect())
                .collect();
            let mut want = path.clone();
            space.unwrap_path(&mut want);
            unwrap_path(&wrap, &mut path);
            let (got, want): (Vec<_>, Vec<_>) = (
                path.iter().map(|q| bits(q)).collect(),
                want.iter().map(|q| bits(q)).collect(),
            );
            assert_eq!(got, want, "{len} waypoints");
        }
    }

    #[test]
    fn a_chain_runs_from_its_node_to_the_root() {
        let mut tree = Tree::new(1, false);
        let root = tree.push(&[0.0], ROOT, None);
        let a = tree.push(&[1.0], root as u32, None);
        let b = tree.push(&[2.0], a as u32, None);
        let other = tree.push(&[3.0], root as u32, None);
        assert_eq!(tree.chain(b).collect::<Vec<_>>(), [b, a, root]);
        assert_eq!(tree.chain(other).collect::<Vec<_>>(), [other, root]);
        assert_eq!(tree.chain(root).collect::<Vec<_>>(), [root]);
    }

    #[test]
    fn the_path_is_the_one_path_new_makes_of_the_tree_chains() {
        // Random trees on wrapping and limited joints, the query's start and goals written
        // with other turns: the in-place assembly gives what the chains' copies through
        // `Path::new` gave, bit for bit.
        let space = JointSpace::new(vec![
            JointKind::Wrapping,
            JointKind::Limited { lo: -2.5, hi: 2.5 },
            JointKind::Wrapping,
        ]);
        let wrap = [true, false, true];
        let mut rng = ChaCha8Rng::seed_from_u64(33);
        let bits = |p: &Path| {
            let mut b: Vec<u64> = p.configs.iter().flatten().map(|x| x.to_bits()).collect();
            b.extend([p.length.to_bits(), p.length_before_smoothing.to_bits()]);
            b
        };
        for case in 0..300 {
            let start = space.sample(&mut rng);
            let goals: Vec<Vec<f64>> = (0..1 + case % 3).map(|_| space.sample(&mut rng)).collect();
            let mut trees = [Tree::new(3, false), Tree::new(3, false)];
            trees[0].push(&start, ROOT, None);
            for g in &goals {
                trees[1].push(g, ROOT, None);
            }
            for t in &mut trees {
                for _ in 0..rng.random_range(0..40) {
                    let parent = rng.random_range(0..t.parent.len()) as u32;
                    let q = space.sample(&mut rng);
                    t.push(&q, parent, None);
                }
            }
            let si = rng.random_range(0..trees[0].parent.len());
            let gi = rng.random_range(0..trees[1].parent.len());
            // The query's own ends, whole turns away on the wrapping joints.
            let turns = |q: &[f64], k: f64| -> Vec<f64> {
                q.iter()
                    .zip(&wrap)
                    .map(|(&x, &w)| if w { x + k * TAU } else { x })
                    .collect()
            };
            let own_start = turns(&start, -1.0);
            let own_goals: Vec<Vec<f64>> = goals.iter().map(|g| turns(g, 2.0)).collect();
            let got = path_of(&trees, (si, gi), &own_start, &own_goals, &space, &wrap);
            // What the run did before: the chains as vectors, the nodes copied, Path::new.
            let chain = |t: &Tree, mut i: usize| {
                let mut out = vec![i];
                while t.parent[i] != ROOT {
                    i = t.parent[i] as usize;
                    out.push(i);
                }
                out
            };
            let mut there = chain(&trees[0], si);
            there.reverse();
            let back = chain(&trees[1], gi);
            let mut configs: Vec<Vec<f64>> = there
                .iter()
                .map(|&i| trees[0].node(i, 3).to_vec())
                .collect();
            configs.extend(back[1..].iter().map(|&i| trees[1].node(i, 3).to_vec()));
            configs[0] = own_start.clone();
            let last = configs.len() - 1;
            if let Some(own) = own_goals
                .iter()
                .find(|g| space.canonical(g) == configs[last])
            {
                configs[last] = own.clone();
            }
            let want = Path::new(&space, configs);
            assert_eq!(bits(&got), bits(&want), "case {case}");
        }
    }

    #[test]
    fn the_nearest_scan_finds_the_plain_scan_s_node_and_distance() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        // Joint counts with a scan of their own (1 to 8) and without (9).
        for (d, wrap) in [
            (2, vec![true, true]),
            (7, vec![true; 7]),
            (3, vec![true, false, true]),
            (1, vec![false]),
            (
                9,
                vec![true, true, false, true, true, true, true, false, true],
            ),
        ] {
            for size in [1, 2, 3, 4, 5, 8, 9, 31, 130] {
                let mut tree = Tree::new(d, false);
                let mut nodes: Vec<Vec<f64>> = Vec::new();
                for i in 0..size {
                    // Repeats, so that ties occur: the first of equals must win.
                    let q: Vec<f64> = if i % 5 == 4 {
                        nodes[i / 2 % nodes.len()].clone()
                    } else {
                        (0..d).map(|_| rng.random_range(0.0..TAU)).collect()
                    };
                    tree.push(&q, ROOT, None);
                    nodes.push(q);
                }
                for probe in 0..50 {
                    let q: Vec<f64> = if probe % 10 == 0 {
                        nodes[probe % nodes.len()].clone()
                    } else {
                        (0..d).map(|_| rng.random_range(0.0..TAU)).collect()
                    };
                    let (i, dist) = tree.nearest(&q, &wrap);
                    let (j, want) = plain_nearest(&nodes, &q, &wrap);
                    assert_eq!(i, j, "d {d}, {size} nodes");
                    assert_eq!(dist.to_bits(), want.to_bits(), "d {d}, {size} nodes");
                }
            }
        }
    }

    /// Angles near the seam (0 and 2π, either side by an ulp or a hair), repeats of a few
    /// values, and plain draws: ties and wrapped distances across the seam.
    fn seam_angle(rng: &mut ChaCha8Rng) -> f64 {
        match rng.random_range(0..6) {
            0 => 0.0,
            1 => TAU - rng.random_range(0.0..1e-9),
            2 => rng.random_range(0.0..1e-9),
            3 => [0.5, 1.0, std::f64::consts::PI, 4.0][rng.random_range(0..4)],
            4 => f64::from_bits(TAU.to_bits() - 1),
            _ => rng.random_range(0.0..TAU),
        }
    }

    #[test]
    fn both_copies_of_the_nearest_scan_find_the_plain_scan_s_node_at_every_joint_count() {
        let mut rng = ChaCha8Rng::seed_from_u64(44);
        for d in (1..=9).chain([12]) {
            for case in 0..12 {
                // Every joint wrapping, none, or a random mix.
                let wrap: Vec<bool> = (0..d)
                    .map(|j| match case % 3 {
                        0 => true,
                        1 => j % 2 == 1,
                        _ => rng.random_bool(0.5),
                    })
                    .collect();
                let size = [1, 3, 4, 5, 7, 8, 9, 16, 17, 33, 64, 100][case];
                let (mut fast, mut portable) =
                    (Tree::new(d, false), Tree::new(d, false).portable());
                let mut nodes: Vec<Vec<f64>> = Vec::new();
                for i in 0..size {
                    // Exact repeats, so that ties occur at every lane and group.
                    let q: Vec<f64> = if i > 0 && rng.random_bool(0.3) {
                        nodes[rng.random_range(0..nodes.len())].clone()
                    } else {
                        (0..d).map(|_| seam_angle(&mut rng)).collect()
                    };
                    fast.push(&q, ROOT, None);
                    portable.push(&q, ROOT, None);
                    nodes.push(q);
                }
                for probe in 0..60 {
                    let q: Vec<f64> = if probe % 6 == 0 {
                        nodes[rng.random_range(0..nodes.len())].clone()
                    } else {
                        (0..d).map(|_| seam_angle(&mut rng)).collect()
                    };
                    let want = plain_nearest(&nodes, &q, &wrap);
                    for (name, tree) in [("fast", &fast), ("portable", &portable)] {
                        let (i, dist) = tree.nearest(&q, &wrap);
                        assert_eq!(
                            (i, dist.to_bits()),
                            (want.0, want.1.to_bits()),
                            "{name} copy, d {d}, {size} nodes, query {q:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn the_coincidence_test_is_the_distance_s_zero_test() {
        use std::f64::consts::PI;
        let mut rng = ChaCha8Rng::seed_from_u64(45);
        let awkward = [
            0.0,
            -0.0,
            PI,
            -PI,
            TAU,
            -TAU,
            3.0 * PI,
            1e-170,
            -1e-160,
            f64::from_bits(TAU.to_bits() - 1),
            f64::from_bits(TAU.to_bits() + 1),
            1e300,
            f64::INFINITY,
            f64::NAN,
        ];
        let angle = |rng: &mut ChaCha8Rng| match rng.random_range(0..3) {
            0 => awkward[rng.random_range(0..awkward.len())],
            1 => rng.random_range(-20.0..20.0),
            _ => seam_angle(rng),
        };
        let mut zeros = 0;
        for d in 1..=9 {
            for _ in 0..4000 {
                let wrap: Vec<bool> = (0..d).map(|_| rng.random_bool(0.7)).collect();
                let a: Vec<f64> = (0..d).map(|_| angle(&mut rng)).collect();
                let b: Vec<f64> = match rng.random_range(0..4) {
                    // The same point, the same up to whole turns, or a tiny step away.
                    0 => a.clone(),
                    1 => a
                        .iter()
                        .zip(&wrap)
                        .map(|(&x, &w)| if w { x + TAU } else { x })
                        .collect(),
                    2 => a
                        .iter()
                        .map(|x| x + [1e-170, 1e-9, 0.0][rng.random_range(0..3)])
                        .collect(),
                    _ => (0..d).map(|_| angle(&mut rng)).collect(),
                };
                let want = distance(&wrap, &a, &b) == 0.0;
                zeros += usize::from(want);
                assert_eq!(coincide(&wrap, &a, &b), want, "{a:?} {b:?}, wrap {wrap:?}");
            }
        }
        // Both answers occur often.
        assert!(zeros > 3000, "{zeros} coinciding pairs");
    }

    /// FNV-1a of every waypoint's bits.
    fn path_hash(runs: impl Iterator<Item = Vec<Vec<f64>>>) -> u64 {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for path in runs {
            for w in path.iter().flatten().map(|x| x.to_bits()).chain([u64::MAX]) {
                for b in w.to_le_bytes() {
                    h ^= u64::from(b);
                    h = h.wrapping_mul(0x0100_0000_01b3);
                }
            }
        }
        h
    }

    #[test]
    fn the_benchmark_problem_s_paths_are_those_planned_before_the_speed_work() {
        // seed-relative (scenes/seed-relative.toml), at OMPL's discrete step and certified.
        let arm = cspace_arm::PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])
            .expect("arm")
            .with_convention(cspace_arm::AngleConvention::Relative);
        let discs = [
            ((0.1913, 0.6968), 0.094),
            ((0.3439, 0.2629), 0.0619),
            ((0.8486, 0.5216), 0.1002),
        ];
        let obstacles = discs
            .iter()
            .map(|&((x, y), r)| Obstacle::Circle(Circle::new(Point2::new(x, y), r).expect("disc")))
            .collect();
        let exact = Exact::new(World::new(arm.clone(), obstacles));
        let step = 0.01 * arm.joint_space().max_extent();
        let goal = Goal::Config(vec![std::f64::consts::PI, 0.0]);
        let start = [std::f64::consts::FRAC_PI_2, 0.0];
        // The hashes of main's planner at 98a7a96 (before the trees' scan, the angle
        // arithmetic and the rakes were rewritten), seeds 1..=40, by `rrt_timing 40 --hash
        // --scene seed-relative` (the same hash); on these seeds both modes plan the same paths.
        for (edges, want) in [
            (
                EdgeMode::Discrete { resolution: step },
                0x9074_ac5c_2639_1856,
            ),
            (EdgeMode::Certified, 0x9074_ac5c_2639_1856),
        ] {
            let got = path_hash((1..=40).map(|seed| {
                let request = PlanRequest::new(crate::Algorithm::RrtConnect { range: None })
                    .with_seed(seed)
                    .with_edges(edges);
                rrt_connect(&exact, &start, &goal, &request)
                    .expect("solved")
                    .answer
                    .path
                    .configs
            }));
            assert_eq!(got, want, "{} edges: path hash {got:#018x}", edges.name());
        }
    }
}
