//! The hand-written hierarchical bounding-circle tree.

use crate::PivotTable;
use crate::batch;
use crate::convert::{from_parry, to_parry};
use crate::dispatch::{self, BatchKernel};
use crate::parry::PolygonShape;
use crate::small;
use crate::{CollisionChecker, Margin, Obstacle, Verdicts, World};
use nalgebra::{Point2, Vector2};
use parry2d_f64::query::PointQuery;
use thiserror::Error;

/// One circle of a link's tree, for drawing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TreeCircle {
    /// Centre.
    pub center: Point2<f64>,
    /// Radius (half the covered sub-segment plus the link radius).
    pub radius: f64,
    /// Level in the tree, numbered as the study numbers it: 1 is the root (the whole link as
    /// its diameter), level `k` has `2^(k-1)` circles.
    pub level: u32,
    /// Whether this circle touches an obstacle.
    pub hit: bool,
}

/// A circle-tree depth outside `1..=`[`CircleTree::MAX_DEPTH`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Error)]
#[error(
    "circle-tree depth {depth} is not allowed: the depth counts levels from 1 (depth 1 is the \
     root circle alone, depth d has 2^(d-1) leaves per link), allowed 1 to {max}",
    max = CircleTree::MAX_DEPTH
)]
pub struct DepthError {
    /// The depth asked for.
    pub depth: u32,
}

/// `HALF[k] = 2^-(k+1)`: the half-length of a circle's sub-segment at internal index `k` (level
/// `k + 1`: index 0 is the root), per unit of link length. The descent works with these 0-based
/// indices; the public API numbers levels from 1.
const HALF: [f64; CircleTree::MAX_DEPTH as usize + 1] = {
    let mut t = [0.5; CircleTree::MAX_DEPTH as usize + 1];
    let mut k = 1;
    while k < t.len() {
        t[k] = t[k - 1] * 0.5;
        k += 1;
    }
    t
};

/// A disc of a small world as the tree's root pass tests it: centre and `(r + ρ + slack)²`.
type FlatDisc = (Point2<f64>, f64);

/// An obstacle as the tree tests it.
#[derive(Clone)]
enum TreeObstacle {
    Disc {
        center: Point2<f64>,
        radius: f64,
    },
    Polygon {
        center: Point2<f64>,
        radius: f64,
        shape: PolygonShape,
    },
    /// A point set: its own tree answers each circle test.
    Points(crate::PointCloud),
}

/// The circle-tree back end: a hierarchy of bounding circles over every link, written by hand.
///
/// Levels and depth are numbered as the study numbers them, from 1. For a link of length `L`
/// from `a` to `b` (with the arm's link radius `r`), the level-`k` circles are the `2^(k-1)`
/// circles whose diameters are the `2^(k-1)` equal sub-segments of `[a, b]`, each grown by `r`:
/// radius `L / 2^k + r`. Level 1 (the root) has the whole link as its diameter; each circle's two
/// children have its two halves as theirs; the leaves sit at level `depth` (depth 1: the root is
/// the leaf; the default, the study's depth 4, has 8 leaves of radius `L/16 + r`). A link hits an obstacle iff some **leaf** circle
/// touches it (closed sets: touching counts). The leaves are found by a depth-first descent
/// that enters only circles that touch the obstacle (stackless: it walks the implicit binary
/// tree by level and index); circles are computed on the fly from the segment, so a query
/// allocates nothing. The descent also stops early with a hit when a circle's centre (a point
/// of the link) lies in the obstacle grown by the link radius: that point lies in some leaf,
/// which then touches the obstacle, so the answer is the same as descending to it.
/// Circle-vs-disc is one analytic test without a square root; circle-vs-polygon asks parry (a
/// ball against the polygon's convex parts through parry's point projection, culled by the
/// polygon's and each part's bounding circle and the part's edge lines). Self-collision (when
/// the world enables it) descends two trees together, splitting the larger circle of each
/// touching pair, for every pair of non-adjacent links.
///
/// # Guarantee
/// The tree never misses a real contact, and it reports a link-obstacle contact only when the
/// link (capsule) is within [`margin`](Self::margin)`(L) = L / 2^depth` (plus
/// [`SLACK`](Self::SLACK)) of the obstacle. *Proof.* Every point of the link lies within `r` of
/// a point of some leaf's sub-segment, hence within `L/2^depth + r` of that leaf's centre,
/// i.e. inside the leaf; so a contact point lies in a leaf that touches the obstacle, and all
/// its ancestors contain that leaf and touch it too, so the descent reaches it. Conversely a
/// touching leaf has its centre on the segment and the obstacle within `L/2^depth + r` of
/// it, so the capsule's distance to the obstacle is at most `L/2^depth`. For self-collision
/// the same argument bounds a reported pair of links `i, j` by `margin(L_i) + margin(L_j)`.
///
/// Every circle is grown by [`SLACK`](Self::SLACK) (`1e-12` m) on top of this, so that
/// rounding in the last bits can never turn an exact tangent contact (which `Parry` and `Exact`
/// report) into a miss.
///
/// # Example
/// ```
/// use cspace_arm::PlanarArm;
/// use cspace_collision::{Circle, CircleTree, CollisionChecker, Obstacle, World};
/// use nalgebra::Point2;
///
/// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0])?;
/// // 0.02 m above the link lying along +x.
/// let disc = Circle::new(Point2::new(0.3, 0.12), 0.1)?;
/// let world = World::new(arm, vec![Obstacle::Circle(disc)]);
/// let coarse = CircleTree::new(world.clone(), 3)?; // margin 1/8 m: a (false) hit
/// let fine = CircleTree::new(world, CircleTree::DEFAULT_DEPTH)?; // margin 1/16 m: a hit still
/// let finer = CircleTree::new(fine.world().clone(), 7)?; // margin 1/128 m: free
/// assert!(coarse.collides(&[0.0]));
/// assert!(fine.collides(&[0.0]));
/// assert!(!finer.collides(&[0.0]));
/// assert!(finer.margin(1.0) < 0.02);
/// // Depth 0 does not exist: the root alone is depth 1.
/// assert!(CircleTree::new(finer.world().clone(), 0).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone)]
pub struct CircleTree {
    world: World,
    /// The public depth (`>= 1`).
    depth: u32,
    /// The leaves' internal (0-based) level index: `depth - 1`.
    leaf: u32,
    /// The numbers of that level the small worlds' leaf test takes, computed once.
    leaves: small::Leaves,
    obstacles: Vec<TreeObstacle>,
    /// The arm's link radius, read once.
    radius: f64,
    /// Small worlds of discs only (at most [`SMALL_DISCS_MAX`](crate::SMALL_DISCS_MAX)):
    /// every disc's centre and squared root reach `(r + ρ + slack)²`, for a branch-free root
    /// pass over all of them per link; `None` otherwise.
    flat_discs: Option<Box<[FlatDisc]>>,
    /// The same small worlds as the fast path of [`collides`](CollisionChecker::collides)
    /// takes them (see `small.rs`): link 0's thresholds, every disc in groups (`small::GROUP` at a time).
    small: Option<SmallDiscs>,
    /// Worlds of more than [`BroadPhase::FLAT_MAX`](crate::BroadPhase::FLAT_MAX) obstacles
    /// without the small worlds' flat list: the obstacles link 0's tree can touch, by the
    /// link's direction (it turns about the fixed base; see [`PivotTable`]).
    pivot: Option<PivotTable>,
    /// Whether [`small`](Self::small) applies per link: a small world and an arm of 2 or 3
    /// links.
    small_arm: bool,
}

/// A small world of discs as the tree's fast path takes it: link 0's thresholds, and every disc
/// in groups (see `small.rs`).
type SmallDiscs = (Box<[small::PivotGroup]>, Box<[small::Group]>);

/// The margin of a tree whose leaves are at internal level `leaf`, on a link of length
/// `link_length` (see [`CircleTree::margin`]).
fn tree_margin(link_length: f64, leaf: u32) -> f64 {
    link_length * HALF[leaf as usize] + CircleTree::SLACK
}

impl CircleTree {
    /// The default depth, the study's: 4 levels, 8 leaves per link of radius `L/16 + r`, margin
    /// `L/16`.
    pub const DEFAULT_DEPTH: u32 = 4;

    /// The deepest tree (`2^30` leaves per link); deeper requests are refused.
    pub const MAX_DEPTH: u32 = 31;

    /// The deepest tree the front ends take from a user (the command line's `--depth` and
    /// `--circles`, Python's `depth=`): `2^20` leaves per link, each `L/2^21` in radius, far finer
    /// than a scene's units. Benchmarks sweep on to [`MAX_DEPTH`](Self::MAX_DEPTH).
    pub const MAX_USER_DEPTH: u32 = 21;

    /// How much every circle is grown beyond its geometric radius, in metres, so that rounding
    /// never loses an exact tangent contact.
    pub const SLACK: f64 = 1e-12;

    /// A tree back end of the given depth over `world`: `depth` levels, the root (level 1)
    /// through the leaves (level `depth`, `2^(depth-1)` per link).
    ///
    /// # Errors
    /// [`DepthError`] unless `1 <= depth <= `[`MAX_DEPTH`](Self::MAX_DEPTH).
    pub fn new(world: World, depth: u32) -> Result<Self, DepthError> {
        if depth == 0 || depth > Self::MAX_DEPTH {
            return Err(DepthError { depth });
        }
        Ok(Self::build(world, depth))
    }

    /// A tree back end of the [default depth](Self::DEFAULT_DEPTH) over `world`.
    pub fn with_default_depth(world: World) -> Self {
        Self::build(world, Self::DEFAULT_DEPTH)
    }

    /// [`new`](Self::new) for a depth already known to be valid.
    fn build(world: World, depth: u32) -> Self {
        debug_assert!((1..=Self::MAX_DEPTH).contains(&depth));
        let obstacles = world
            .obstacles()
            .iter()
            .map(|o| match o {
                Obstacle::Circle(c) => TreeObstacle::Disc {
                    center: c.center,
                    radius: c.radius,
                },
                Obstacle::Polygon(p) => {
                    let (center, radius) = p.bounding_circle();
                    TreeObstacle::Polygon {
                        center,
                        radius,
                        shape: PolygonShape::new(p),
                    }
                }
                Obstacle::Points(p) => TreeObstacle::Points(p.clone()),
            })
            .collect::<Vec<_>>();
        let radius = world.arm().link_radius();
        let flat_discs = (obstacles.len() <= crate::SMALL_DISCS_MAX)
            .then(|| {
                obstacles
                    .iter()
                    .map(|o| match o {
                        TreeObstacle::Disc {
                            center,
                            radius: rho,
                        } => {
                            let s = radius + rho + Self::SLACK;
                            Some((*center, s * s))
                        }
                        TreeObstacle::Polygon { .. } | TreeObstacle::Points(_) => None,
                    })
                    .collect::<Option<Box<[_]>>>()
            })
            .flatten();
        let small = flat_discs.as_ref().map(|discs| {
            let arm = world.arm();
            let length = arm.links()[0];
            let first: Vec<_> = discs
                .iter()
                .map(|&(center, s2)| {
                    let w = center - arm.base();
                    let k = length * small::tree_threshold(w.norm(), s2.sqrt(), length, depth - 1);
                    (w, k, k)
                })
                .collect();
            (small::pivot_groups(&first), small::disc_groups(discs))
        });
        // Link 0's candidates: its capsule grown by the tree's margin, as `link_contacts` asks.
        let pivot = (flat_discs.is_none() && world.broad_phase().uses_hierarchy()).then(|| {
            let length = world.arm().links()[0];
            world
                .broad_phase()
                .pivot_table(length, radius + tree_margin(length, depth - 1))
        });
        let small_arm = small.is_some() && matches!(world.arm().dof(), 2 | 3);
        Self {
            world,
            depth,
            leaf: depth - 1,
            leaves: small::Leaves::new(depth - 1),
            obstacles,
            radius,
            flat_discs,
            small_arm,
            small,
            pivot,
        }
    }

    /// Whether the link from `a` along `v` (squared length `l2`) hits one of the discs of a
    /// small world: the root circle against every disc at once, without branches (the same
    /// test [`descend`] starts with), then the descent for the discs whose root it touches.
    #[inline(always)]
    fn flat_link_hits(&self, a: Point2<f64>, v: Vector2<f64>, l2: f64, discs: &[FlatDisc]) -> bool {
        let mid = a + v * 0.5;
        let h2 = l2 * (HALF[0] * HALF[0]);
        let mut touched = 0u32;
        let mut certain = false;
        for (k, &(center, s2)) in discs.iter().enumerate() {
            let d2 = (mid - center).norm_squared();
            certain |= d2 <= s2;
            touched |= u32::from(disc_touch_d2(d2, h2, s2)) << k;
        }
        // What `descend` does with each disc's root verdict: certain is a hit, a touching
        // root is a hit at depth 1, else the descent below it decides.
        if certain || (touched != 0 && self.leaf == 0) {
            return true;
        }
        self.touched_discs_hit(a, v, l2, touched, discs)
    }

    /// The part of [`flat_link_hits`](Self::flat_link_hits) after the root pass: whether a
    /// leaf touches one of the discs whose bit is set in `touched` (their roots touch, none
    /// certainly).
    #[inline(always)]
    fn touched_discs_hit(
        &self,
        a: Point2<f64>,
        v: Vector2<f64>,
        l2: f64,
        mut touched: u32,
        discs: &[FlatDisc],
    ) -> bool {
        while touched != 0 {
            let (center, s2) = discs[touched.trailing_zeros() as usize];
            let hit = if self.leaf <= SCAN_LEAF {
                leaves_touch_disc(a, v, l2, self.leaf, center, s2)
            } else {
                descend_below_root(a, v, self.leaf, disc_test(l2, center, s2))
            };
            if hit {
                return true;
            }
            touched &= touched - 1;
        }
        false
    }

    /// The depth: the number of levels, and the level of the leaves (1 = the root alone).
    pub fn depth(&self) -> u32 {
        self.depth
    }

    /// The over-approximation bound of this tree for a link of length `link_length`: a reported
    /// contact is never farther than this from the link, `link_length / 2^depth` plus
    /// [`SLACK`](Self::SLACK) (see the [type's guarantee](Self#guarantee)): the leaves' radius
    /// without the link radius.
    pub fn margin(&self, link_length: f64) -> f64 {
        tree_margin(link_length, self.leaf)
    }

    /// Every circle of level `level` (1 = the root, `2^(level-1)` circles; clamped into
    /// `1..=depth`) of the tree of the link from `start` to `end`, left to right, with `hit` telling whether that circle itself touches
    /// any obstacle. For drawing (the study's Figure 5); this one allocates.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::PlanarArm;
    /// use cspace_collision::{Circle, CircleTree, Obstacle, World};
    /// use nalgebra::Point2;
    /// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0])?;
    /// let disc = Circle::new(Point2::new(0.9, 0.2), 0.1)?;
    /// let tree = CircleTree::new(World::new(arm, vec![Obstacle::Circle(disc)]), 4)?;
    /// let level3 = tree.circles(Point2::new(0.0, 0.0), Point2::new(1.0, 0.0), 3);
    /// assert_eq!(level3.len(), 4);
    /// assert!((level3[0].radius - 0.125).abs() < 1e-15);
    /// assert_eq!(level3.iter().map(|c| c.hit).collect::<Vec<_>>(), [false, false, false, true]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn circles(&self, start: Point2<f64>, end: Point2<f64>, level: u32) -> Vec<TreeCircle> {
        let level = level.clamp(1, self.depth);
        let v = end - start;
        let length = v.norm();
        let r = self.world.arm().link_radius();
        let half = HALF[level as usize - 1];
        (0..1u64 << (level - 1))
            .map(|i| {
                let center = start + v * ((2 * i + 1) as f64 * half);
                let h = length * half;
                let hit =
                    (0..self.obstacles.len()).any(|o| self.circle_touches(center, h, h * h, r, o));
                TreeCircle {
                    center,
                    radius: h + r,
                    level,
                    hit,
                }
            })
            .collect()
    }

    /// Whether the circle of centre `c` and radius `h + r` (grown by the slack) touches
    /// obstacle `o`; `h2 = h²`.
    #[inline(always)]
    fn circle_touches(&self, c: Point2<f64>, h: f64, h2: f64, r: f64, o: usize) -> bool {
        match &self.obstacles[o] {
            TreeObstacle::Disc { center, radius } => {
                disc_touch(c, h2, r + radius + Self::SLACK, *center)
            }
            TreeObstacle::Polygon {
                center,
                radius,
                shape,
            } => polygon_touch(c, h, h2, r + Self::SLACK, *center, *radius, shape) != Touch::Miss,
            TreeObstacle::Points(p) => p.circle_touch(c, h2, r + Self::SLACK) != 0,
        }
    }

    /// The descent for one link (start `a`, vector `v`, squared length `l2`) and one obstacle.
    #[inline(always)]
    fn link_obstacle(&self, a: Point2<f64>, v: Vector2<f64>, l2: f64, o: usize) -> bool {
        let r = self.radius;
        match &self.obstacles[o] {
            TreeObstacle::Disc { center, radius } => {
                let s = r + radius + Self::SLACK;
                descend(a, v, self.leaf, disc_test(l2, *center, s * s))
            }
            TreeObstacle::Polygon {
                center,
                radius,
                shape,
            } => {
                let length = l2.sqrt();
                let s = r + Self::SLACK;
                let (center, radius) = (*center, *radius);
                descend(a, v, self.leaf, |c, k| {
                    let h = length * HALF[k];
                    polygon_touch(c, h, h * h, s, center, radius, shape)
                })
            }
            TreeObstacle::Points(p) => {
                let s = r + Self::SLACK;
                descend(a, v, self.leaf, |c, k| {
                    let h2 = l2 * (HALF[k] * HALF[k]);
                    [Touch::Miss, Touch::Maybe, Touch::Certain]
                        [usize::from(p.circle_touch(c, h2, s))]
                })
            }
        }
    }

    /// Whether links `[a0, a1]` and `[b0, b1]` touch according to their trees: a joint descent
    /// that splits the larger circle of each touching pair until two leaves touch.
    fn trees_touch(
        &self,
        a0: Point2<f64>,
        a1: Point2<f64>,
        b0: Point2<f64>,
        b1: Point2<f64>,
    ) -> bool {
        let (va, vb) = (a1 - a0, b1 - b0);
        let (la, lb) = (va.norm(), vb.norm());
        let s = 2.0 * self.world.arm().link_radius() + Self::SLACK;
        let depth = self.leaf;
        // (internal level a, index a, internal level b, index b)
        let mut stack = [(0u32, 0u32, 0u32, 0u32); 2 * CircleTree::MAX_DEPTH as usize + 2];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let (ka, ia, kb, ib) = stack[top];
            let (ha, hb) = (la * HALF[ka as usize], lb * HALF[kb as usize]);
            let ca = a0 + va * ((2 * ia + 1) as f64 * HALF[ka as usize]);
            let cb = b0 + vb * ((2 * ib + 1) as f64 * HALF[kb as usize]);
            let reach = ha + hb + s;
            if (ca - cb).norm_squared() > reach * reach {
                continue;
            }
            let (leaf_a, leaf_b) = (ka == depth, kb == depth);
            if leaf_a && leaf_b {
                return true;
            }
            if !leaf_a && (leaf_b || ha >= hb) {
                stack[top] = (ka + 1, 2 * ia + 1, kb, ib);
                stack[top + 1] = (ka + 1, 2 * ia, kb, ib);
            } else {
                stack[top] = (ka, ia, kb + 1, 2 * ib + 1);
                stack[top + 1] = (ka, ia, kb + 1, 2 * ib);
            }
            top += 2;
        }
        false
    }
}

/// Whether the circle of centre `c`, radius `h + s` touches the point `o` (that is: the circle
/// of radius `h + r` touches the disc of radius `s − r` about `o`), without a square root:
/// `|c − o| ≤ h + s  ⇔  t ≤ 0 or t² ≤ 4h²s²` with `t = |c − o|² − h² − s²` (all terms `≥ 0`).
#[inline(always)]
fn disc_touch(c: Point2<f64>, h2: f64, s: f64, o: Point2<f64>) -> bool {
    disc_touch_d2((c - o).norm_squared(), h2, s * s)
}

/// [`disc_touch`] from `d2 = |c − o|²`, `h2 = h²` and `s2 = s²`.
#[inline(always)]
fn disc_touch_d2(d2: f64, h2: f64, s2: f64) -> bool {
    let t = d2 - h2 - s2;
    // `|`, not `||`: both halves are cheap, and a branch here would be mispredicted.
    (t <= 0.0) | (t * t <= 4.0 * h2 * s2)
}

/// How the circle of centre `c`, radius `h + s` meets the solid polygon whose bounding circle
/// is (`center`, `radius`). Culled by that circle and each part's bounding circle, then per
/// convex part by its edge lines (a circle beyond one of them misses the part; a centre behind
/// all of them is inside: [`Touch::Certain`]); what is left is decided by parry's solid point
/// projection of the centre onto the part, which is exactly parry's ball-vs-convex-polygon
/// intersection test (`is_inside || |c − proj|² ≤ (h + s)²`), read once more to see whether the
/// centre lies in the polygon grown by `s` ([`Touch::Certain`]).
#[inline]
fn polygon_touch(
    c: Point2<f64>,
    h: f64,
    h2: f64,
    s: f64,
    center: Point2<f64>,
    radius: f64,
    shape: &PolygonShape,
) -> Touch {
    if !disc_touch(c, h2, s + radius, center) {
        return Touch::Miss;
    }
    let ball_radius = h + s;
    let mut found = Touch::Miss;
    'parts: for ((part, &(pc, pr)), edges) in
        shape.parts().iter().zip(shape.bounds()).zip(shape.edges())
    {
        let reach = ball_radius + pr;
        if (c - pc).norm_squared() > reach * reach {
            continue;
        }
        let mut deepest = f64::NEG_INFINITY;
        for (v, n) in edges {
            let sd = n.dot(&(c - v));
            if sd > ball_radius {
                continue 'parts;
            }
            deepest = deepest.max(sd);
        }
        if deepest <= 0.0 {
            return Touch::Certain;
        }
        let proj = part.project_local_point(to_parry(c), true);
        let d2 = (c - from_parry(proj.point)).norm_squared();
        if proj.is_inside || d2 <= s * s {
            return Touch::Certain;
        }
        if d2 <= ball_radius * ball_radius {
            found = Touch::Maybe;
        }
    }
    found
}

/// Trees whose leaves are at this internal level or above (at most 16 leaves, depth ≤ 5) test a
/// touching root's leaves directly rather than descending to them.
const SCAN_LEAF: u32 = 4;

/// Whether some leaf (internal level `leaf`) of the link from `a` along `v` (squared length
/// `l2`) touches the disc of centre `center` and squared reach `s2`: every leaf tested, no
/// branch. The same leaf tests the descent ends with, without the walk's mispredicted branches;
/// the descent's pruning and early accept are exact consequences of it (a circle contains its
/// children; a centre inside the grown disc lies in a touching leaf).
#[inline(always)]
fn leaves_touch_disc(
    a: Point2<f64>,
    v: Vector2<f64>,
    l2: f64,
    leaf: u32,
    center: Point2<f64>,
    s2: f64,
) -> bool {
    let half = HALF[leaf as usize];
    let h2 = l2 * (half * half);
    let mut any = false;
    for i in 0..1u32 << leaf {
        let c = a + v * ((2 * i + 1) as f64 * half);
        any |= disc_touch_d2((c - center).norm_squared(), h2, s2);
    }
    any
}

/// The circle test of [`descend`] for a disc of centre `center` whose squared reach (disc
/// radius plus link radius plus slack) is `s2`, on a link of squared length `l2`.
#[inline(always)]
fn disc_test(l2: f64, center: Point2<f64>, s2: f64) -> impl Fn(Point2<f64>, usize) -> Touch {
    move |c, k| {
        let h2 = l2 * (HALF[k] * HALF[k]);
        let d2 = (c - center).norm_squared();
        // Branch-free: "certain" implies "touch", so their sum is the verdict.
        let verdict = usize::from(d2 <= s2) + usize::from(disc_touch_d2(d2, h2, s2));
        [Touch::Miss, Touch::Maybe, Touch::Certain][verdict]
    }
}

/// What a circle test found.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Touch {
    /// The circle misses the obstacle: nothing below it can touch.
    Miss,
    /// The circle touches the obstacle: look at its children (or report, at a leaf).
    Maybe,
    /// Some leaf below this circle certainly touches (its centre, a point of the link, lies in
    /// the obstacle grown by the link radius): report a hit without descending further.
    Certain,
}

/// Depth-first descent over the tree of the link from `a` along `v`: `touches(centre, k)` tests
/// one circle at internal level index `k` (0 = the root). Enters only touching circles; `true` as
/// soon as a touching leaf (index `leaf`) is found or a circle is a [`Touch::Certain`] hit.
///
/// The traversal is stackless: after a miss (or after both children of a circle are done) it
/// climbs while it is on a right child and then steps to the right sibling, so it visits exactly
/// the circles a recursive descent would, in the same order, with no stack at all.
#[inline(always)]
fn descend(
    a: Point2<f64>,
    v: Vector2<f64>,
    leaf: u32,
    touches: impl Fn(Point2<f64>, usize) -> Touch,
) -> bool {
    // The root first, inline: most links miss most obstacles there.
    let root = touches(a + v * 0.5, 0);
    if root == Touch::Miss {
        return false;
    }
    root == Touch::Certain || leaf == 0 || descend_below_root(a, v, leaf, touches)
}

/// The part of [`descend`] below a touching root, out of line so the root test stays small.
#[inline(never)]
fn descend_below_root(
    a: Point2<f64>,
    v: Vector2<f64>,
    leaf: u32,
    touches: impl Fn(Point2<f64>, usize) -> Touch,
) -> bool {
    // (index k, index i): the i-th of the 2^k circles at internal level index k (level k + 1).
    let (mut k, mut i) = (1u32, 0u32);
    loop {
        let c = a + v * ((2 * i + 1) as f64 * HALF[k as usize]);
        match touches(c, k as usize) {
            Touch::Certain => return true,
            Touch::Maybe if k == leaf => return true,
            Touch::Maybe => {
                // Down to the left child.
                k += 1;
                i *= 2;
                continue;
            }
            Touch::Miss => {}
        }
        // Next: up while this is a right child, then over to the right sibling.
        while i & 1 == 1 {
            i >>= 1;
            k -= 1;
        }
        if k == 0 {
            return false;
        }
        i += 1;
    }
}

impl CircleTree {
    /// [`collides_batch`](CollisionChecker::collides_batch) with lane groups of `L`, in a small
    /// world of discs without self-collision: per lane what [`collides`](CollisionChecker::collides)
    /// does. Arms of 2 or 3 links: link 0 by its pivot thresholds, the others by the leaf
    /// nearest each disc. Other arms: the root pass of every link against every disc in lanes,
    /// then, for the lanes whose root touches a disc without certainty, that disc's leaves by
    /// the scalar code (`flat_link_hits`).
    #[inline(always)]
    fn collides_batch_with<L: batch::Lanes>(&self, configs: &[f64], out: &mut [bool]) {
        let arm = self.world.arm();
        let dof = arm.dof();
        let single = |q: &[f64]| self.collides(q);
        match (&self.flat_discs, &self.small) {
            (Some(discs), Some((first, groups))) if self.batches() && self.small_arm => {
                let base = arm.base();
                let (ox, oy) = (L::splat(base.x), L::splat(base.y));
                batch::run_links::<L>(
                    arm,
                    configs,
                    out,
                    single,
                    |bx, by| batch::pivot_bits(bx - ox, by - oy, first).0,
                    |_, ax, ay, bx, by, _| {
                        let (vx, vy) = (bx - ax, by - ay);
                        let (mut hit, degenerate) =
                            batch::tree_link_bits(ax, ay, vx, vy, self.leaf, discs);
                        batch::for_each_bit(degenerate, |lane| {
                            let (a, b) = (batch::point(ax, ay, lane), batch::point(bx, by, lane));
                            if small::tree_link(a, b - a, &self.leaves, groups) {
                                hit |= 1 << lane;
                            }
                        });
                        hit
                    },
                );
            }
            (Some(discs), _) if self.batches() => {
                let base = arm.base();
                let (ox, oy) = (L::splat(base.x), L::splat(base.y));
                batch::run_links::<L>(
                    arm,
                    configs,
                    out,
                    single,
                    |bx, by| self.batch_flat_link(ox, oy, bx, by, 0, discs),
                    |_, ax, ay, bx, by, hit| self.batch_flat_link(ax, ay, bx, by, hit, discs),
                );
            }
            _ => batch::scalar(configs, dof, out, single),
        }
    }

    /// One link of every lane in a small world of discs, for arms other than 2 or 3 links:
    /// `flat_link_hits` per lane (the root pass in lanes; the leaves of the touched discs by
    /// the scalar code, for the lanes not in `hit` already).
    #[inline(always)]
    fn batch_flat_link<L: batch::Lanes>(
        &self,
        ax: L,
        ay: L,
        bx: L,
        by: L,
        hit: u32,
        discs: &[FlatDisc],
    ) -> u32 {
        let zero = L::splat(0.0);
        let (vx, vy) = (bx - ax, by - ay);
        let l2 = vx * vx + vy * vy;
        let half = L::splat(0.5);
        let (mx, my) = (ax + vx * half, ay + vy * half);
        let h2 = l2 * L::splat(HALF[0] * HALF[0]);
        let h2x4 = L::splat(4.0) * h2;
        let mut certain = zero.lt(zero);
        let mut touched = [0u32; 8];
        let mut any_touched = 0u32;
        for (i, &(center, s2)) in discs.iter().enumerate() {
            let (dx, dy) = (mx - L::splat(center.x), my - L::splat(center.y));
            let d2 = dx * dx + dy * dy;
            let s2 = L::splat(s2);
            certain = certain | d2.le(s2);
            // `disc_touch_d2`: t = d² − h² − s², t ≤ 0 or t² ≤ 4h²s².
            let t = d2 - h2 - s2;
            let touch = (t.le(zero) | (t * t).le(h2x4 * s2)).bits();
            any_touched |= touch;
            batch::for_each_bit(touch, |lane| touched[lane] |= 1 << i);
        }
        let mut mine = certain.bits();
        if self.leaf == 0 {
            return mine | any_touched;
        }
        let hit = hit | mine;
        batch::for_each_bit(any_touched & !hit, |lane| {
            let a = batch::point(ax, ay, lane);
            let v = batch::point(bx, by, lane) - a;
            if self.touched_discs_hit(a, v, l2.lane(lane), touched[lane], discs) {
                mine |= 1 << lane;
            }
        });
        mine
    }

    /// [`collides_batch`](CollisionChecker::collides_batch) by the compiled kernel `which`
    /// (a lane type, portable or for AVX2): for testing and measuring each
    /// (`cargo run --release -p cspace-bench --example batch_lanes`).
    #[doc(hidden)]
    pub fn collides_batch_kernel(&self, configs: &[f64], out: &mut [bool], which: BatchKernel) {
        dispatch::run(self, configs, out, which);
    }
}

impl dispatch::Kernel for CircleTree {
    #[inline(always)]
    fn batch<L: batch::Lanes>(&self, configs: &[f64], out: &mut [bool]) {
        self.collides_batch_with::<L>(configs, out);
    }
}

impl CollisionChecker for CircleTree {
    fn batches(&self) -> bool {
        self.flat_discs.is_some()
            && !self.world.self_collision()
            && self.world.arm().dof() <= batch::MAX_LINKS
    }

    fn collides_batch(&self, configs: &[f64], out: &mut [bool]) {
        dispatch::run(self, configs, out, BatchKernel::Best);
    }

    fn name(&self) -> &'static str {
        "tree"
    }

    fn world(&self) -> &World {
        &self.world
    }

    /// Conservative, with the [margin](Self::margin) of the type's guarantee.
    fn verdicts(&self) -> Verdicts {
        Verdicts::Conservative(Margin {
            per_length: HALF[self.leaf as usize],
            absolute: Self::SLACK,
        })
    }

    /// The joint descent of the two links' trees: `true` when two leaves touch.
    fn links_touch(&self, a: (Point2<f64>, Point2<f64>), b: (Point2<f64>, Point2<f64>)) -> bool {
        self.trees_touch(a.0, a.1, b.0, b.1)
    }

    #[inline]
    fn link_hits(&self, start: Point2<f64>, end: Point2<f64>, obstacle: usize) -> bool {
        let v = end - start;
        self.link_obstacle(start, v, v.norm_squared(), obstacle)
    }

    /// Small worlds of discs: the root circle against every disc at once, then the descent
    /// for the discs it touches; else the broad phase's candidates (the link grown by the link
    /// radius and the tree's margin: every leaf lies inside).
    #[inline]
    fn link_collides(&self, start: Point2<f64>, end: Point2<f64>) -> bool {
        let v = end - start;
        let l2 = v.norm_squared();
        match &self.flat_discs {
            Some(discs) => self.flat_link_hits(start, v, l2, discs),
            None => {
                crate::near_obstacles(self, start, end, |o| self.link_obstacle(start, v, l2, o))
            }
        }
    }

    /// Without `each`, the fast paths: in a small world of discs and an arm of 2 or 3 links,
    /// link 0 by its pivot thresholds and the others by the leaf nearest each disc
    /// (`small.rs`); in other small worlds [`link_collides`](CollisionChecker::link_collides);
    /// in a larger world, link 0's candidates from its [`PivotTable`] and the others' from the
    /// broad phase. With `each`, the broad phase's candidates, each by its descent.
    #[inline(always)]
    fn link_contacts(
        &self,
        link: usize,
        start: Point2<f64>,
        end: Point2<f64>,
        each: Option<&mut dyn FnMut(usize)>,
    ) -> bool {
        if let Some(each) = each {
            let v = end - start;
            let l2 = v.norm_squared();
            let mut any = false;
            crate::near_obstacles(self, start, end, |o| {
                if self.link_obstacle(start, v, l2, o) {
                    each(o);
                    any = true;
                }
                false
            });
            return any;
        }
        match (&self.small, &self.pivot) {
            (Some((first, groups)), _) if self.small_arm => {
                if link == 0 {
                    small::pivot_test(end - start, first).0
                } else {
                    small::tree_link(start, end - start, &self.leaves, groups)
                }
            }
            (_, Some(pivot)) if link == 0 => {
                let v = end - start;
                let l2 = v.norm_squared();
                pivot.for_each_near(end, |o| self.link_obstacle(start, v, l2, o))
            }
            _ => self.link_collides(start, end),
        }
    }
}
