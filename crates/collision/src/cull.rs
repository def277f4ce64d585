//! Culling a lane group's discs per link by the box the link lies in across the group's lanes:
//! the batch kernels' per-link disc tables ([`LinkTable`]), the boxes ([`Bounds`]) and the exact
//! back end's link test over them ([`exact_link_boxed`]).
//!
//! A lane group places joint `k` of every lane at once; the points of all its lanes lie in
//! their bounding box `[x_lo, x_hi] × [y_lo, y_hi]` (four reductions over the lanes, once per
//! joint), and link `k` of every lane, a segment between joints `k − 1` and `k`, lies in the
//! hull of the two joints' boxes. A disc whose centre is farther than its reach `ρ` (disc
//! radius plus link radius, plus a margin) from that box is beyond reach of the link in every
//! lane. The box is tested against [`BOX_GROUP`] discs at a time (a vector of the lane type:
//! two AVX registers), and only the discs it keeps get the closed form across the lanes.
//!
//! Measured (callgrind, RRT-Connect on `clutter7`, 20 seeds, 3197 batches of 8): the kernel's
//! instructions fell from 18.96 M to 11.28 M (5930 to 3529 per batch). Before, every disc a
//! link could reach from the base (57 (link, disc) pairs per batch) got a test of the lanes'
//! midpoints (about 30 instructions each, 29 % of the kernel), and link 0 every one of the 30
//! discs by its pivot thresholds (14 %, though it reaches none of them: that table is now cut
//! to the discs within link 0's reach). On `seed-relative` (3 discs) the kernel still fell, by
//! 5 % (4.16 M to 3.94 M over 50 seeds): the box test costs about what the old per-disc test
//! of three discs did, and a batch's other savings (a branch-free finite test of the angles)
//! are everywhere; so the culling is on in every world with a batch path.
//!
//! # Why a box per lane group, not a bound per edge
//! A rake round checks points of one edge, and every configuration of an edge lies in the
//! edge's joint-space box, so a bound on each link's displacement over the box (the joint
//! differences times the reach from each joint) gives a disc subset per link valid for every
//! round of the edge, computed once per edge. Measured on the rake rounds of RRT-Connect on
//! `clutter7` (50 seeds, 6852 rounds; 57 (link, disc) pairs within reach of the base per
//! round), the pairs a culling keeps per round: the swept bound of a round's own joint box
//! (an edge's is wider still) 20.9, and it proves 0.2 % of the rounds free; the box of the
//! lanes' midpoints grown by half the link 1.5; the hull of the lanes' joint boxes (this
//! module's) 1.23; real contacts 0.60. The edges are long (RRT-Connect's range is a fifth of
//! the space's extent, about 1.2 rad per joint on clutter7, so the outer links sweep most of
//! the workspace) and an edge has 1–2 rounds, so there is little to amortize, while the lanes
//! themselves are the tightest bound there is. The box also needs nothing from the caller:
//! every batch, a rake's or not, a packed one of several edges too, gets it.
//!
//! # Same verdicts
//! The culling only skips discs that no lane can touch: a skipped disc's centre is farther than
//! `ρ + ε` from the box that holds the link in every lane (`ε` a nanometre of the scene's
//! scale, far above the rounding of the joints and of the closed form), so the closed form
//! would have found no contact with it in any lane. The discs kept are tested by the same
//! closed form, the same operations, as before; the verdicts are those of
//! [`collides`](crate::CollisionChecker::collides) bit for bit (`batch_tests.rs`, rake-like
//! batches packed around contact included).

use crate::batch::Lanes;
use nalgebra::Point2;

/// Discs per step of the box test: eight, as many as a lane group has lanes (one `f64x8` of the
/// portable kernel, two 256-bit registers in the AVX2 one); kernels of fewer lanes take a
/// group in several steps.
pub(crate) const BOX_GROUP: usize = 8;

// A link's kept discs are bits of a `u32` (`exact_link_boxed`), and the tables are built for
// small worlds only.
const _: () = assert!(crate::SMALL_DISCS_MAX <= 32);

/// A disc as a link of a lane group tests it: its centre and its squared reach (disc radius plus
/// link radius, squared).
#[derive(Clone, Copy, Debug)]
pub(crate) struct LinkDisc {
    pub(crate) center: Point2<f64>,
    pub(crate) reach2: f64,
}

/// [`BOX_GROUP`] discs as the box test takes them: centres, and the squared distance from a
/// link's box beyond which the link cannot touch each (the reach plus a margin, squared).
/// Padding lanes have `cull2 = −∞`: never kept.
#[derive(Clone, Copy, Debug)]
struct BoxGroup {
    x: [f64; BOX_GROUP],
    y: [f64; BOX_GROUP],
    cull2: [f64; BOX_GROUP],
}

/// The axis-aligned box of a lane group's joint (every lane's point lies in it), or of a link
/// (the hull of its two joints' boxes: every lane's segment lies in it).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bounds {
    lo: (f64, f64),
    hi: (f64, f64),
}

impl Bounds {
    /// The box of one point (the base, the same in every lane).
    pub(crate) fn point(p: Point2<f64>) -> Self {
        Self {
            lo: (p.x, p.y),
            hi: (p.x, p.y),
        }
    }

    /// The box of the lanes' points `(x, y)`: four reductions over the lanes.
    #[inline(always)]
    pub(crate) fn of_lanes<L: Lanes>(x: L, y: L) -> Self {
        Self {
            lo: (x.min_lane(), y.min_lane()),
            hi: (x.max_lane(), y.max_lane()),
        }
    }

    /// The smallest box holding both.
    #[inline(always)]
    pub(crate) fn hull(self, o: Self) -> Self {
        // `f64::min`/`max` (no NaN here): branch-free, where a comparison was compiled to a
        // branch on the lanes' data.
        Self {
            lo: (self.lo.0.min(o.lo.0), self.lo.1.min(o.lo.1)),
            hi: (self.hi.0.max(o.hi.0), self.hi.1.max(o.hi.1)),
        }
    }
}

/// The discs one link can reach (from the base), as the batch kernels test them: in groups for
/// the box test, and one by one for the closed form.
#[derive(Clone, Debug, Default)]
pub(crate) struct LinkTable {
    groups: Box<[BoxGroup]>,
    /// `discs[BOX_GROUP · g + i]` is lane `i` of group `g`.
    discs: Box<[LinkDisc]>,
}

impl LinkTable {
    /// The table of `discs`, each with its cull distance (not squared) from the link's box.
    pub(crate) fn new(discs: &[(LinkDisc, f64)]) -> Self {
        let groups = discs
            .chunks(BOX_GROUP)
            .map(|chunk| {
                let lane = |f: &dyn Fn(&(LinkDisc, f64)) -> f64, pad: f64| {
                    std::array::from_fn(|i| chunk.get(i).map_or(pad, f))
                };
                BoxGroup {
                    x: lane(&|d| d.0.center.x, 0.0),
                    y: lane(&|d| d.0.center.y, 0.0),
                    cull2: lane(&|d| d.1 * d.1, f64::NEG_INFINITY),
                }
            })
            .collect();
        Self {
            groups,
            discs: discs.iter().map(|d| d.0).collect(),
        }
    }

    /// Which discs of group `p` come within their cull distance of the box `b`, as bits (disc
    /// `BOX_GROUP · g + i` is bit `i`): the others are beyond reach of everything in the box.
    /// Branch-free, `L::N` discs per step: the distance from the box to each centre along
    /// each axis (zero inside), then the squared distance.
    #[inline(always)]
    fn near<L: Lanes>(p: &BoxGroup, b: Bounds) -> u32 {
        let zero = L::splat(0.0);
        let (x0, y0, x1, y1) = (
            L::splat(b.lo.0),
            L::splat(b.lo.1),
            L::splat(b.hi.0),
            L::splat(b.hi.1),
        );
        let mut bits = 0;
        for step in 0..BOX_GROUP.div_ceil(L::N) {
            let at = |v: &[f64; BOX_GROUP]| {
                L::from_fn(|i| v.get(step * L::N + i).copied().unwrap_or(0.0))
            };
            let (x, y) = (at(&p.x), at(&p.y));
            let cull2 = L::from_fn(|i| {
                p.cull2
                    .get(step * L::N + i)
                    .copied()
                    .unwrap_or(f64::NEG_INFINITY)
            });
            let dx = (x0 - x).max(x - x1).max(zero);
            let dy = (y0 - y).max(y - y1).max(zero);
            let near = (dx * dx + dy * dy).le(cull2);
            // Most groups keep no disc: the cheap test first.
            if near.any() {
                bits |= near.bits() << (step * L::N);
            }
        }
        bits
    }
}

/// Per link, the indices (in order) of the discs that can touch it: those whose nearest point
/// lies within the link's reach from the base (the lengths of the links up to it), with `eps`
/// to spare. The others are no contact for that link in any configuration.
pub(crate) fn within_reach(
    arm: &cspace_arm::PlanarArm,
    discs: &[(Point2<f64>, f64)],
    eps: f64,
) -> Vec<Vec<usize>> {
    let base = arm.base();
    let mut reach = 0.0;
    arm.links()
        .iter()
        .map(|&length| {
            reach += length;
            (0..discs.len())
                .filter(|&i| {
                    let (c, r) = discs[i];
                    (c - base).norm() - r <= reach + eps
                })
                .collect()
        })
        .collect()
}

/// Per link, the discs it can reach from the base (the others lie beyond the sum of the lengths
/// up to it, plus a margin), each with its cull distance: the tables of the batch kernels.
/// `discs` are (centre, reach) with reach the distance at which the link touches (disc radius
/// plus link radius).
pub(crate) fn link_tables(
    arm: &cspace_arm::PlanarArm,
    discs: &[(Point2<f64>, f64)],
) -> Box<[LinkTable]> {
    let base = arm.base();
    let scale = discs
        .iter()
        .flat_map(|(c, r)| [c.x.abs(), c.y.abs(), *r])
        .chain([1.0, base.x.abs(), base.y.abs(), arm.reach()])
        .fold(0.0, f64::max);
    // Rounding moves the computed points by ~1e-16 of the scale; a nanometre of the scale is
    // far beyond it, and far below any verdict that matters.
    let eps = 1e-9 * scale;
    within_reach(arm, discs, eps)
        .into_iter()
        .map(|kept| {
            let kept: Vec<(LinkDisc, f64)> = kept
                .into_iter()
                .map(|i| discs[i])
                .map(|(center, r)| {
                    let disc = LinkDisc {
                        center,
                        reach2: r * r,
                    };
                    (disc, r + eps)
                })
                .collect();
            LinkTable::new(&kept)
        })
        .collect()
}

/// Which lanes' link `[a, b]` (lying in the box `within` in every lane) comes within reach of
/// some disc of `table`: the discs the box keeps are tested by the closed form (the operations
/// of `small::exact_link` per lane: projection clamped as [`f64::clamp`] clamps, squared
/// distance). Length-zero lanes that meet a kept disc are reported in the second mask (for the
/// caller's scalar test); a link with no disc kept is no contact in any lane.
#[inline(always)]
pub(crate) fn exact_link_boxed<L: Lanes>(
    ax: L,
    ay: L,
    bx: L,
    by: L,
    within: Bounds,
    table: &LinkTable,
) -> (u32, u32) {
    // The discs kept, as bits (disc `i` is bit `i`; a table holds at most
    // `SMALL_DISCS_MAX` = 32), before any work on the link itself: most links keep none, and
    // the link's vector and length, computed for the closed form, would be wasted on them.
    let mut kept = 0u32;
    for (g, p) in table.groups.iter().enumerate() {
        kept |= LinkTable::near::<L>(p, within) << (g * BOX_GROUP);
    }
    if kept == 0 {
        return (0, 0);
    }
    let zero = L::splat(0.0);
    let one = L::splat(1.0);
    let (abx, aby) = (bx - ax, by - ay);
    let len2 = abx * abx + aby * aby;
    let zeros = len2.eq(zero);
    let degenerate = zeros.bits();
    let len2 = zeros.select(one, len2);
    let mut hit = zero.lt(zero);
    while kept != 0 {
        let d = &table.discs[kept.trailing_zeros() as usize];
        kept &= kept - 1;
        let (px, py) = (L::splat(d.center.x), L::splat(d.center.y));
        let t = ((px - ax) * abx + (py - ay) * aby) / len2;
        let t = t.lt(zero).select(zero, t);
        let t = t.gt(one).select(one, t);
        let cx = (ax + abx * t) - px;
        let cy = (ay + aby * t) - py;
        hit = hit | (cx * cx + cy * cy).le(L::splat(d.reach2));
    }
    (hit.bits() & !degenerate, degenerate)
}
