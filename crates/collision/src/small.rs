//! Small worlds of discs (at most [`SMALL_DISCS_MAX`](crate::SMALL_DISCS_MAX) discs,
//! no polygons): the fast path of the exact and circle-tree back ends, where the work per
//! configuration is the kinematics and a handful of link-disc tests, and anything around them
//! (an iterator, a call per pair, a branch per disc) costs as much as the tests themselves.
//!
//! - The arm is placed in one go ([`PlanarArm::joint_points_into`], the sines and cosines of
//!   two links side by side).
//! - **Link 0 turns about the fixed base**, so whether it touches a disc depends only on how
//!   far the disc's centre lies along the link's direction: with `w` the vector from the base
//!   to the centre and `v` the link vector, the link touches the disc iff `v · w ≥ κ` for a
//!   threshold `κ` computed once per disc (see [`exact_threshold`], [`tree_threshold`]). One
//!   dot product per disc instead of a segment-point distance.
//! - The other links test the discs [`GROUP`] at a time (`[f64; GROUP]` lanes the compiler packs
//!   into vector registers), without a branch.
//!
//! Exact verdicts stay those of [`link_hits`](crate::link_hits) to the last bit: link 0's test
//! is made with two thresholds a hair (`μ` of distance, `1e-8` of the scene's size) either side
//! of the true one, so that `v · w` above the upper one is certainly a contact and below the
//! lower one certainly none; in between (a configuration within `μ` of touching, which random
//! configurations practically never are) the link is tested by the closed form itself. The
//! other links use the same operations as `link_hits`, in lanes. The tree's verdicts are its
//! leaves' (some leaf circle touches the disc): for link 0 the threshold is the smallest over
//! the leaves, lowered by a bound on rounding (the circles' [`SLACK`](crate::CircleTree::SLACK)
//! keeps it conservative); for the other links the only leaf that can touch first, the one
//! whose sub-segment holds the foot of the disc's centre, is tested.

use nalgebra::{Point2, Vector2};
use std::array::from_fn;

/// How many discs a step of the small-world tests takes at once: four, so that a world of up to
/// four discs (the seed scene has three) is one step with no loop around it, and each
/// operation of the step is two SSE2 (one AVX) vector instructions with no shuffles. Against
/// two at a time (callgrind, 4096 random configurations): 372 -> 310 instructions per exact
/// check on the seed scene, 391 -> 310 per tree check; clutter7 level.
pub(crate) const GROUP: usize = 4;

/// [`GROUP`] lanes of `f64`.
type Lanes = [f64; GROUP];

/// Runs `body` with `p` bound to every group of `groups`; a table of one group (a world of at
/// most [`GROUP`] discs, such as the seed scene) without the loop around it (its set-up and
/// exit test cost as much as the group's test). A macro, so that both copies of the body are
/// inlined (a closure called twice was not).
macro_rules! each {
    ($groups:expr, |$p:ident| $body:block) => {
        if let [$p] = $groups {
            $body
        } else {
            for $p in $groups {
                $body
            }
        }
    };
}

/// The lanes `f(0), …, f(GROUP − 1)`, in a loop the compiler unrolls into vector operations
/// (`std::array::from_fn` was left out of line in the larger callers, a call per step).
#[inline(always)]
fn lanes<T: Copy + Default>(f: impl Fn(usize) -> T) -> [T; GROUP] {
    let mut out = [T::default(); GROUP];
    for (i, o) in out.iter_mut().enumerate() {
        *o = f(i);
    }
    out
}

/// Whether any lane of `h` is set (an or over the lanes, no branch).
#[inline(always)]
fn any(h: [bool; GROUP]) -> bool {
    h.iter().fold(false, |a, &b| a | b)
}

/// Where the padding lanes of a last partial group put their disc: so far away that every distance
/// to it is `+∞` (and no test on it is a contact), without a NaN.
const FAR: f64 = 1.0e300;

/// `1.5 · 2^52`: adding and subtracting it rounds to the nearest integer.
pub(crate) const ROUND: f64 = 6_755_399_441_055_744.0;

/// Discs [`GROUP`] at a time: centres and a squared reach each (what the reach is depends on
/// the back end).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Group {
    x: Lanes,
    y: Lanes,
    s2: Lanes,
}

/// Discs [`GROUP`] at a time as link 0 sees them: `w = centre − base` and the thresholds on
/// `v · w`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PivotGroup {
    pub(crate) wx: Lanes,
    pub(crate) wy: Lanes,
    /// `v · w ≥ hi`: a contact.
    pub(crate) hi: Lanes,
    /// `v · w < lo`: no contact (exact back end; the tree has `lo = hi`).
    pub(crate) lo: Lanes,
}

/// Packs `items` [`GROUP`] at a time, padding a last partial group with `pad`.
fn groups<T: Copy, P>(items: &[T], pad: T, pack: impl Fn([T; GROUP]) -> P) -> Box<[P]> {
    items
        .chunks(GROUP)
        .map(|c| pack(from_fn(|i| c.get(i).copied().unwrap_or(pad))))
        .collect()
}

/// The discs of a small world as centre and squared reach, in groups.
pub(crate) fn disc_groups(discs: &[(Point2<f64>, f64)]) -> Box<[Group]> {
    groups(discs, (Point2::new(FAR, FAR), 0.0), |g| Group {
        x: g.map(|d| d.0.x),
        y: g.map(|d| d.0.y),
        s2: g.map(|d| d.1),
    })
}

/// `(w, hi, lo)` per disc, in groups; the padding never touches.
pub(crate) fn pivot_groups(items: &[(Vector2<f64>, f64, f64)]) -> Box<[PivotGroup]> {
    let pad = (Vector2::new(FAR, FAR), f64::INFINITY, f64::INFINITY);
    groups(items, pad, |g| PivotGroup {
        wx: g.map(|d| d.0.x),
        wy: g.map(|d| d.0.y),
        hi: g.map(|d| d.1),
        lo: g.map(|d| d.2),
    })
}

/// The threshold on `g = e · w` (`e` the unit direction of a segment of length `length` from
/// the origin, `w` a point at distance `d` from it) above which the segment comes within
/// `reach` of `w`: the segment's distance to `w` falls as `g` grows. `−∞` when the origin
/// itself is within reach, `+∞` when no direction reaches.
pub(crate) fn exact_threshold(d: f64, reach: f64, length: f64) -> f64 {
    if reach <= 0.0 {
        return f64::INFINITY;
    }
    if d <= reach {
        return f64::NEG_INFINITY;
    }
    // Closest point inside the segment: distance² = d² − g², within reach iff g ≥ √(d² − ρ²),
    // provided that foot lies on the segment; else the far end decides:
    // distance² = length² − 2 g length + d².
    let c = d * d - reach * reach;
    if c <= length * length {
        return c.sqrt();
    }
    if d - length > reach {
        return f64::INFINITY;
    }
    (length * length + c) / (2.0 * length)
}

/// Link 0 of the exact back end against the disc of centre `w` (from the base) and reach
/// `reach` (disc radius plus link radius), for a link of length `length`: `(w, hi, lo)` on
/// `v · w` with `v` the link vector, `μ` of distance either side of the true threshold.
pub(crate) fn exact_pivot(
    w: Vector2<f64>,
    reach: f64,
    length: f64,
    scale: f64,
) -> (Vector2<f64>, f64, f64) {
    let d = w.norm();
    // The band: wide against the rounding of `link_hits` (squared distances of coordinates
    // up to `scale`, ~1e-16 relative) and of `v · w`, narrow enough never to matter.
    let mu = 1e-8 * scale + 1e-14 * scale * scale / reach.max(f64::MIN_POSITIVE);
    let hi = length * exact_threshold(d, reach - mu, length);
    let lo = length * exact_threshold(d, reach + mu, length);
    (w, hi, lo)
}

/// The smallest threshold on `g = e · w` over the leaves of a tree on a link of length `length`
/// turning about the origin: leaf `i` (of `n = 2^leaf`) has its centre at
/// `r_i = (2i + 1) · length / (2n)` along `e` and radius `S = length / (2n) + s`, and touches
/// the point `w` (distance `d`) iff `r_i² − 2 r_i g + d² ≤ S²`, i.e.
/// `g ≥ κ_i = (r_i² + d² − S²) / (2 r_i)`. `κ(r)` is convex in `r` (increasing when
/// `d ≤ S`), least near `r = √(d² − S²)`: the leaves either side of that and the two end
/// leaves are the only candidates.
pub(crate) fn tree_threshold(d: f64, s: f64, length: f64, leaf: u32) -> f64 {
    let n = (1u64 << leaf) as f64;
    let half = length / (2.0 * n);
    let big_s = half + s;
    let c = d * d - big_s * big_s;
    let kappa = |i: f64| {
        let r = (2.0 * i + 1.0) * half;
        (r * r + c) / (2.0 * r)
    };
    let best = c.max(0.0).sqrt();
    let i0 = ((best / half - 1.0) / 2.0).floor().clamp(0.0, n - 1.0);
    let i1 = (i0 + 1.0).min(n - 1.0);
    let k = kappa(0.0).min(kappa(n - 1.0)).min(kappa(i0)).min(kappa(i1));
    // Lowered by a bound on the rounding of `κ` and of `v · w` (relative, ~1e-16 per
    // operation): never above the true threshold, and the circles' slack covers the rest.
    k - 1e-14 * (k.abs() + d + length + big_s + (d * d + big_s * big_s) / half)
}

/// Link 0 against every disc, from its vector `v`: `(contact, undecided)`.
#[inline(always)]
pub(crate) fn pivot_test(v: Vector2<f64>, pivots: &[PivotGroup]) -> (bool, bool) {
    let mut hit = false;
    let mut between = false;
    each!(pivots, |p| {
        let g: Lanes = lanes(|i| v.x * p.wx[i] + v.y * p.wy[i]);
        let h: [bool; GROUP] = lanes(|i| g[i] >= p.hi[i]);
        let b: [bool; GROUP] = lanes(|i| (g[i] >= p.lo[i]) & !h[i]);
        hit |= any(h);
        between |= any(b);
    });
    (hit, between)
}

/// Whether the segment `[a, b]` comes within the reach of some disc: the closed form of
/// [`link_hits`](crate::link_hits) (projection clamped to the segment, squared distance),
/// the same operations in the same order, [`GROUP`] discs at a time.
#[inline(always)]
pub(crate) fn exact_link(a: Point2<f64>, b: Point2<f64>, discs: &[Group]) -> bool {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let mut hit = false;
    if len2 == 0.0 {
        each!(discs, |p| {
            let h: [bool; GROUP] = lanes(|i| {
                let (dx, dy) = (a.x - p.x[i], a.y - p.y[i]);
                dx * dx + dy * dy <= p.s2[i]
            });
            hit |= any(h);
        });
        return hit;
    }
    each!(discs, |p| {
        let t: Lanes =
            lanes(|i| (((p.x[i] - a.x) * ab.x + (p.y[i] - a.y) * ab.y) / len2).clamp(0.0, 1.0));
        let cx: Lanes = lanes(|i| (a.x + ab.x * t[i]) - p.x[i]);
        let cy: Lanes = lanes(|i| (a.y + ab.y * t[i]) - p.y[i]);
        let h: [bool; GROUP] = lanes(|i| cx[i] * cx[i] + cy[i] * cy[i] <= p.s2[i]);
        hit |= any(h);
    });
    hit
}

/// The numbers of a tree's leaf level `leaf` that [`tree_link`] needs, computed once per tree
/// (they were a shift, an integer conversion and a division per link): `n = 2^leaf` leaves,
/// `half = 1 / (2n)`, `half2 = half²`, `last = n − 1`. All exact (powers of two and small
/// integers), so the same numbers as computing them per call.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Leaves {
    n: f64,
    half: f64,
    half2: f64,
    last: f64,
}

impl Leaves {
    /// The numbers of leaf level `leaf` (at most 62).
    pub(crate) fn new(leaf: u32) -> Self {
        let n = (1u64 << leaf) as f64;
        let half = 0.5 / n;
        Self {
            n,
            half,
            half2: half * half,
            last: n - 1.0,
        }
    }
}

/// Whether some leaf circle of the tree on the segment from `a` along `v` touches some disc
/// (`s2` its squared reach: disc radius, link radius and slack). Leaf `i` of `n = 2^leaf` is
/// centred at `a + v (2i + 1) / (2n)` with radius `|v| / (2n)` (plus the reach); all have the
/// same radius, so the nearest centre to the disc decides, the one of the sub-segment that
/// holds the foot of the disc's centre.
#[inline(always)]
pub(crate) fn tree_link(a: Point2<f64>, v: Vector2<f64>, leaves: &Leaves, discs: &[Group]) -> bool {
    let len2 = v.norm_squared();
    let Leaves {
        n,
        half,
        half2,
        last,
    } = *leaves;
    let h2 = len2 * half2;
    let h2x4 = 4.0 * h2;
    let per = n / len2;
    let mut hit = false;
    each!(discs, |p| {
        let f: Lanes = lanes(|i| ((p.x[i] - a.x) * v.x + (p.y[i] - a.y) * v.y) * per - 0.5);
        // The leaf index: round(f), clamped to the leaves (floor of the foot's position).
        let k: Lanes = lanes(|i| (((f[i] + ROUND) - ROUND).max(0.0)).min(last));
        let tau: Lanes = lanes(|i| (2.0 * k[i] + 1.0) * half);
        let cx: Lanes = lanes(|i| (a.x + v.x * tau[i]) - p.x[i]);
        let cy: Lanes = lanes(|i| (a.y + v.y * tau[i]) - p.y[i]);
        let h: [bool; GROUP] = lanes(|i| {
            let t = (cx[i] * cx[i] + cy[i] * cy[i]) - h2 - p.s2[i];
            (t <= 0.0) | (t * t <= h2x4 * p.s2[i])
        });
        hit |= any(h);
    });
    hit
}
