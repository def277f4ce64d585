//! The exact back end: closed-form capsule-vs-disc tests, parry for polygons.

use crate::PivotTable;
use crate::batch;
use crate::cull;
use crate::dispatch::{self, BatchKernel};
use crate::filter;
use crate::geometry::{segment_point_distance_squared, segment_segment_distance};
use crate::parry::PolygonShape;
use crate::small;
use crate::{Circle, Clearances, CollisionChecker, Obstacle, Verdicts, World};
use nalgebra::Point2;
use std::cell::Cell;
use wide::f64x2;

/// Whether the capsule of radius `radius` around segment `[start, end]` touches the closed disc
/// `circle`: one closed-form distance, no square root.
///
/// # Example
/// ```
/// use cspace_collision::{Circle, link_hits};
/// use nalgebra::Point2;
/// let disc = Circle::new(Point2::new(1.0, 1.0), 1.0)?;
/// // Tangent contact counts: the disc is closed.
/// assert!(link_hits(Point2::new(0.0, 0.0), Point2::new(2.0, 0.0), 0.0, &disc));
/// assert!(!link_hits(Point2::new(0.0, -0.1), Point2::new(2.0, -0.1), 0.0, &disc));
/// assert!(link_hits(Point2::new(0.0, -0.1), Point2::new(2.0, -0.1), 0.1, &disc));
/// # Ok::<(), cspace_collision::ShapeError>(())
/// ```
#[inline]
pub fn link_hits(start: Point2<f64>, end: Point2<f64>, radius: f64, circle: &Circle) -> bool {
    let reach = circle.radius + radius;
    segment_point_distance_squared(start, end, circle.center) <= reach * reach
}

/// Distance between the capsule of radius `radius` around `[start, end]` and the disc `circle`;
/// `0` when they touch or overlap.
#[inline]
pub fn link_distance(start: Point2<f64>, end: Point2<f64>, radius: f64, circle: &Circle) -> f64 {
    (segment_point_distance_squared(start, end, circle.center).sqrt() - circle.radius - radius)
        .max(0.0)
}

/// [`link_distance`] when it is below `best`, else some value `≥ best`: the distance from the
/// capsule of radius `radius` around `[start, end]` to the disc `circle`, skipping the square
/// root of a disc that cannot be nearer than `best` (the nearest found so far; `+∞` to always
/// measure). The one closed form of the exact disc clearance: [`Exact`]'s clearances and any
/// caller that scans discs for the nearest (certified motion's culled clearances in
/// `cspace_prm`) take their numbers from here, so they agree to the last bit.
///
/// A disc is skipped only when its squared distance to the segment exceeds `(best + ρ + r)²`
/// by a relative hair (`1e-12`, far above the rounding of the closed form), so a skipped disc's
/// `link_distance` is never below `best`.
///
/// # Example
/// ```
/// use cspace_collision::{Circle, link_distance, link_distance_below};
/// use nalgebra::Point2;
/// let (a, b) = (Point2::new(0.0, 0.0), Point2::new(1.0, 0.0));
/// let near = Circle::new(Point2::new(0.5, 0.3), 0.1)?;
/// let far = Circle::new(Point2::new(0.5, 2.0), 0.1)?;
/// // 0.3 − 0.1 − 0.05 = 0.15 from the capsule of radius 0.05.
/// let d = link_distance_below(a, b, 0.05, &near, f64::INFINITY);
/// assert_eq!(d, link_distance(a, b, 0.05, &near));
/// assert!((d - 0.15).abs() < 1e-12);
/// // A disc farther than the best so far is not measured; the answer is no better than it.
/// assert!(link_distance_below(a, b, 0.05, &far, d) >= d);
/// # Ok::<(), cspace_collision::ShapeError>(())
/// ```
#[inline]
pub fn link_distance_below(
    start: Point2<f64>,
    end: Point2<f64>,
    radius: f64,
    circle: &Circle,
    best: f64,
) -> f64 {
    let d2 = segment_point_distance_squared(start, end, circle.center);
    let within = best + circle.radius + radius;
    if d2 > within * within * (1.0 + 1e-12) {
        return best;
    }
    (d2.sqrt() - circle.radius - radius).max(0.0)
}

/// The exact back end: capsule-vs-disc in closed form, capsule-vs-polygon through parry's exact
/// queries on the polygon's convex parts, self-collision by closed-form segment distance.
///
/// It agrees with [`crate::Parry`] on every configuration up to rounding (1e-9 m): its verdicts
/// are [`Verdicts::Exact`], and it reports exact per-link clearances ([`Clearances::Exact`]), so
/// it certifies motions.
#[derive(Clone)]
pub struct Exact {
    world: World,
    /// Parry shapes of the polygon obstacles (None for discs), built once.
    polygons: Vec<Option<PolygonShape>>,
    /// The arm's link radius, read once.
    radius: f64,
    /// Small worlds of discs only (at most [`SMALL_DISCS_MAX`](crate::SMALL_DISCS_MAX)):
    /// every disc as centre and squared reach (radius plus link radius), tested all at once per
    /// link without branches; `None` otherwise.
    flat_discs: Option<Box<[FlatDisc]>>,
    /// The same small worlds as the fast path of [`collides`](CollisionChecker::collides)
    /// takes them (see `small.rs`).
    small: Option<Small>,
    /// Worlds of more than [`BroadPhase::FLAT_MAX`](crate::BroadPhase::FLAT_MAX) obstacles
    /// without the small worlds' flat list: the obstacles link 0 can touch, by its direction
    /// (it turns about the fixed base; see [`PivotTable`]).
    pivot: Option<PivotTable>,
    /// The batch kernels' per-link disc tables (see `batch.rs`), for worlds with a batch
    /// path; empty otherwise.
    link_discs: Box<[cull::LinkTable]>,
    /// Whether [`small`](Self::small) applies per link: a small world and an arm of at most
    /// [`FAST_LINKS`](crate::FAST_LINKS) links.
    small_arm: bool,
    /// The `f32` prefilter of the batch kernels (`filter.rs`), for worlds with a batch path
    /// where it applies; `None` otherwise (the `f64` kernel decides every lane).
    filter: Option<filter::Filter>,
}

/// A small world of discs as [`Exact`]'s `link_contacts` tests it: link 0's thresholds and
/// every disc in groups (`small::GROUP` at a time), for the other links both as the closed
/// form takes them and as the division-free band test does ([`band_link`]).
#[derive(Clone)]
struct Small {
    first: Box<[small::PivotGroup]>,
    groups: Box<[small::Group]>,
    bands: Box<[BandGroup]>,
}

/// Discs [`small::GROUP`] at a time as [`band_link`] takes them, in two halves of two lanes
/// (`f64x2`, one SSE2 register each).
#[derive(Clone, Copy, Debug)]
struct BandGroup {
    halves: [BandPair; 2],
}

/// Two discs of a [`BandGroup`]: centres, and the squared reach `(ρ + r)²` lowered (`lo`) and
/// raised (`hi`) by the band `ε` (see [`band_link`]). Padding lanes have both thresholds
/// `−∞`: never a contact, never undecided.
#[derive(Clone, Copy, Debug)]
struct BandPair {
    x: f64x2,
    y: f64x2,
    lo: f64x2,
    hi: f64x2,
}

/// The half-width `ε` of [`band_link`]'s band in squared distance, for a scene whose
/// coordinates, lengths and reaches are at most `scale` (and at least 1): `1e-12 · scale²`.
/// The closed form of [`link_hits`] and the band test each compute the squared distance of a
/// disc's centre to the segment within about `50 u · scale²` (`u = 2^-53`, a few operations
/// on coordinates up to `scale` and the link vector up to `2 · scale`), some `6e-15 · scale²`:
/// the band is a hundred times wider than both errors together, and about `5e-12 · scale` of
/// distance wide for a disc's reach of `0.1 · scale`, so random configurations practically
/// never fall in it.
fn band(scale: f64) -> f64 {
    1e-12 * scale * scale
}

impl BandGroup {
    /// The discs (centre, squared reach) in groups, with the band `eps`.
    fn groups(discs: &[FlatDisc], eps: f64) -> Box<[BandGroup]> {
        discs
            .chunks(small::GROUP)
            .map(|c| {
                let pair = |h: usize| {
                    let lanes = |f: &dyn Fn(&FlatDisc) -> f64, pad: f64| {
                        f64x2::new([0, 1].map(|i| c.get(2 * h + i).map_or(pad, f)))
                    };
                    let inf = f64::NEG_INFINITY;
                    BandPair {
                        x: lanes(&|d| d.center.x, 0.0),
                        y: lanes(&|d| d.center.y, 0.0),
                        lo: lanes(&|d| d.reach2 - eps, inf),
                        hi: lanes(&|d| d.reach2 + eps, inf),
                    }
                };
                BandGroup {
                    halves: [pair(0), pair(1)],
                }
            })
            .collect()
    }
}

/// The link from `a` to `b` against every disc of `groups` without a division:
/// `(contact, undecided)`. With `v = b − a`, `w = p − a` for a disc's centre `p`,
/// `g = v · w` and `c = v × w`, the squared distance from `p` to the segment times `|v|²` is
/// `c² + e²`, where `e = max(−g, g − |v|², 0)` is how far the foot of `p` falls outside the
/// segment, in units of `|v|` (Lagrange's identity `|v|² |w|² = g² + c²`, and the same at `b`).
/// A contact is certain when that is at most `(s² − ε) |v|²`, none when it exceeds
/// `(s² + ε) |v|²`; in between (within the band of [`band`], which covers the rounding of
/// this test and of the closed form) the caller decides by the closed form itself, so the
/// verdict is that of [`link_hits`] to the last bit. Against the closed form it saves the
/// division and the clamp (they were a third of the time of the link's test, on its
/// critical path). A link of length zero is undecided.
#[inline(always)]
fn band_link(a: Point2<f64>, b: Point2<f64>, groups: &[BandGroup]) -> (bool, bool) {
    let v = b - a;
    let len2 = v.norm_squared();
    if len2 == 0.0 {
        return (false, true);
    }
    let splat = f64x2::splat;
    let (ax, ay, vx, vy, l2) = (splat(a.x), splat(a.y), splat(v.x), splat(v.y), splat(len2));
    let zero = f64x2::ZERO;
    let mut hit = zero;
    let mut between = zero;
    // Explicit two-lane vectors (left to the compiler, the lanes were paired across registers
    // and shuffled); `fast_max(x, y)` is `maxpd`, `x > y ? x : y`, as the comparisons of
    // `f64::max` (a NaN lane fails every test below either way).
    #[inline(always)]
    fn test(p: &BandPair, a: (f64x2, f64x2), v: (f64x2, f64x2), l2: f64x2) -> (f64x2, f64x2) {
        let (wx, wy) = (p.x - a.0, p.y - a.1);
        let g = wx * v.0 + wy * v.1;
        let c = wx * v.1 - wy * v.0;
        let e = (-g).fast_max(g - l2).fast_max(f64x2::ZERO);
        let d = c * c + e * e;
        let h = d.simd_le(p.lo * l2);
        (h, d.simd_le(p.hi * l2) & !h)
    }
    let (a, v) = ((ax, ay), (vx, vy));
    // A macro, so that both copies inline (closures were left out of line).
    macro_rules! group {
        ($p:expr) => {{
            let p: &BandGroup = $p;
            let (h0, b0) = test(&p.halves[0], a, v, l2);
            let (h1, b1) = test(&p.halves[1], a, v, l2);
            hit |= h0 | h1;
            between |= b0 | b1;
        }};
    }
    // One group (a world of at most `GROUP` discs, the seed scene's) without the loop.
    if let [p] = groups {
        group!(p);
    } else {
        for p in groups {
            group!(p);
        }
    }
    (hit.any(), between.any())
}

impl Small {
    fn new(world: &World, discs: &[FlatDisc], radius: f64) -> Self {
        let arm = world.arm();
        let base = arm.base();
        let length = arm.links()[0];
        let scale = discs
            .iter()
            .flat_map(|d| [d.center.x.abs(), d.center.y.abs()])
            .chain([1.0, base.x.abs(), base.y.abs(), arm.reach()])
            .fold(0.0, f64::max);
        // Link 0 only among the discs within its reach of the base (with a nanometre of the
        // scale to spare): the others are no contact in any direction (their thresholds are
        // `+∞`, or finite only within the band, where the closed form says no contact either),
        // and on clutter7 link 0 reaches none of the 30 (eight groups of dot products a check
        // saved).
        let eps = 1e-9 * scale;
        let first: Vec<_> = world
            .obstacles()
            .iter()
            .filter_map(|o| match o {
                Obstacle::Circle(c) => Some((c.center - base, c.radius + radius)),
                Obstacle::Polygon(_) | Obstacle::Points(_) => None,
            })
            .filter(|(w, reach)| w.norm() - reach <= length + eps)
            .map(|(w, reach)| small::exact_pivot(w, reach, length, scale))
            .collect();
        let reaches: Vec<_> = discs.iter().map(|d| (d.center, d.reach2)).collect();
        let scale = discs.iter().map(|d| d.reach2.sqrt()).fold(scale, f64::max);
        Self {
            first: small::pivot_groups(&first),
            groups: small::disc_groups(&reaches),
            bands: BandGroup::groups(discs, band(scale)),
        }
    }
}

/// A disc of a small world as [`Exact`]'s per-link tests take it: centre and `(ρ + r)²`.
#[derive(Clone, Copy)]
struct FlatDisc {
    center: Point2<f64>,
    reach2: f64,
}

/// Whether the link `[a, b]` is within reach of any of `discs`: the same closed form as
/// [`link_hits`] (same operations, so the same verdicts), with the degenerate-link branch
/// taken once per link and the discs or-ed together without a branch.
#[inline(always)]
fn any_disc_hit(a: Point2<f64>, b: Point2<f64>, discs: &[FlatDisc]) -> bool {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let mut hit = false;
    if len2 == 0.0 {
        for d in discs {
            hit |= (a - d.center).norm_squared() <= d.reach2;
        }
    } else {
        for d in discs {
            let t = ((d.center - a).dot(&ab) / len2).clamp(0.0, 1.0);
            hit |= ((a + ab * t) - d.center).norm_squared() <= d.reach2;
        }
    }
    hit
}

impl Exact {
    /// The exact back end over `world`.
    pub fn new(world: World) -> Self {
        let polygons = world
            .obstacles()
            .iter()
            .map(|o| match o {
                Obstacle::Circle(_) | Obstacle::Points(_) => None,
                Obstacle::Polygon(p) => Some(PolygonShape::new(p)),
            })
            .collect();
        let radius = world.arm().link_radius();
        let flat_discs = (world.obstacles().len() <= crate::SMALL_DISCS_MAX)
            .then(|| {
                world
                    .obstacles()
                    .iter()
                    .map(|o| match o {
                        Obstacle::Circle(c) => {
                            let reach = c.radius + radius;
                            Some(FlatDisc {
                                center: c.center,
                                reach2: reach * reach,
                            })
                        }
                        Obstacle::Polygon(_) | Obstacle::Points(_) => None,
                    })
                    .collect::<Option<Box<[FlatDisc]>>>()
            })
            .flatten();
        let small = flat_discs
            .as_ref()
            .map(|discs| Small::new(&world, discs, radius));
        let (link_discs, filter) = match &flat_discs {
            Some(discs) if world.arm().dof() <= batch::MAX_LINKS => {
                let reaches: Vec<_> = world
                    .obstacles()
                    .iter()
                    .filter_map(|o| match o {
                        Obstacle::Circle(c) => Some((c.center, c.radius + radius)),
                        Obstacle::Polygon(_) | Obstacle::Points(_) => None,
                    })
                    .collect();
                debug_assert_eq!(reaches.len(), discs.len());
                (
                    cull::link_tables(world.arm(), &reaches),
                    filter::Filter::new(world.arm(), &reaches),
                )
            }
            _ => (Box::default(), None),
        };
        let pivot = (flat_discs.is_none() && world.broad_phase().uses_hierarchy()).then(|| {
            world
                .broad_phase()
                .pivot_table(world.arm().links()[0], radius)
        });
        let small_arm = small.is_some() && world.arm().dof() <= crate::FAST_LINKS;
        Self {
            world,
            polygons,
            radius,
            flat_discs,
            link_discs,
            small_arm,
            small,
            pivot,
            filter,
        }
    }

    /// The same checker without the `f32` prefilter of its batches: every lane by the `f64`
    /// kernel (for testing and measuring the two against each other). The verdicts are the
    /// same either way.
    #[must_use]
    pub fn without_f32_filter(mut self) -> Self {
        self.filter = None;
        self
    }

    /// The `f32` prefilter, for the tests of its bound.
    #[cfg(test)]
    pub(crate) fn filter(&self) -> Option<&filter::Filter> {
        self.filter.as_ref()
    }

    /// The `f32` prefilter's bound `B` (metres), where this checker's batches use one: a
    /// batched configuration farther than `B` from contact with every disc is decided in
    /// `f32`, any other by the `f64` check. `None` where the batches run the `f64` kernel alone
    /// (no batch path, links too short or a scene too large for the filter, or
    /// [`without_f32_filter`](Self::without_f32_filter)).
    pub fn f32_filter_bound(&self) -> Option<f64> {
        self.filter.as_ref().map(filter::Filter::bound)
    }

    /// The distance from the link to obstacle `obstacle`; for a point set, when it is below
    /// `best` (else some value `≥ best`: the set's search stops early).
    #[inline]
    fn obstacle_distance(
        &self,
        start: Point2<f64>,
        end: Point2<f64>,
        obstacle: usize,
        best: f64,
    ) -> f64 {
        let radius = self.radius;
        match &self.world.obstacles()[obstacle] {
            Obstacle::Circle(c) => link_distance_below(start, end, radius, c, best),
            Obstacle::Points(p) => p.segment_distance_below(start, end, radius, best),
            Obstacle::Polygon(_) => match &self.polygons[obstacle] {
                Some(shape) => shape.distance(start, end, radius),
                None => f64::INFINITY,
            },
        }
    }

    /// The distance from the link `[start, end]` (with the arm's link radius) to the nearest
    /// obstacle; `0` in contact, `+∞` with no obstacles.
    #[inline]
    pub fn link_clearance(&self, start: Point2<f64>, end: Point2<f64>) -> f64 {
        let radius = self.radius;
        self.world
            .broad_phase()
            .nearest_to_segment(start, end, radius, |o, best| {
                self.obstacle_distance(start, end, o, best)
            })
    }

    /// The clearance of the whole arm at `q`: the smallest link clearance (see
    /// [`CollisionChecker::link_clearances_into`]).
    pub fn clearance(&self, q: &[f64]) -> f64 {
        let arm = self.world.arm();
        let mut best = f64::INFINITY;
        for link in arm.link_poses(q) {
            best = best.min(self.link_clearance(link.start, link.end));
        }
        if self.world.self_collision() {
            let r2 = 2.0 * arm.link_radius();
            for a in arm.link_poses(q) {
                for b in arm.link_poses(q).skip(a.index + 2) {
                    best = best.min(
                        (segment_segment_distance(a.start, a.end, b.start, b.end) - r2).max(0.0),
                    );
                }
            }
        }
        best
    }
}

impl Exact {
    /// One link of every lane (lying in the box `within`) against every disc it can reach
    /// (`any_disc_hit` per lane; the discs beyond reach of the box skipped, see `cull.rs`).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn batch_link<L: batch::Lanes>(
        &self,
        ax: L,
        ay: L,
        bx: L,
        by: L,
        within: cull::Bounds,
        table: &cull::LinkTable,
        discs: &[FlatDisc],
    ) -> u32 {
        let (mut hit, degenerate) = cull::exact_link_boxed(ax, ay, bx, by, within, table);
        batch::for_each_bit(degenerate, |lane| {
            let (a, b) = (batch::point(ax, ay, lane), batch::point(bx, by, lane));
            if any_disc_hit(a, b, discs) {
                hit |= 1 << lane;
            }
        });
        hit
    }

    /// [`collides_batch`](CollisionChecker::collides_batch) with lane groups of `L`: in a small
    /// world of discs without self-collision, per lane what [`collides`](CollisionChecker::collides)
    /// does (link 0 by its pivot thresholds, the lanes in their band by the closed form; past
    /// [`FAST_LINKS`](crate::FAST_LINKS) links, and for the other links, every disc per link
    /// by `batch_link`, culled by the box of the link in all lanes: the hull of its joints'
    /// boxes, each joint's box computed once).
    #[inline(always)]
    fn collides_batch_with<L: batch::Lanes>(&self, configs: &[f64], out: &mut [bool]) {
        let arm = self.world.arm();
        let dof = arm.dof();
        match (&self.flat_discs, &self.small) {
            _ if L::N == 8
                && self.batches()
                && let Some(filter) = &self.filter =>
            {
                let single = |q: &[f64]| self.collides(q);
                // The explicit AVX2 operations in the AVX2 copy (and in a build for AVX2),
                // the arrays elsewhere.
                #[cfg(target_arch = "x86_64")]
                if (L::AVX2 || cfg!(target_feature = "avx2"))
                    && let Some(v3) = pulp::x86::V3::try_new()
                {
                    filter.batch::<L, _>(filter::Avx(v3), dof, configs, out, single);
                    return;
                }
                filter.batch::<L, _>(filter::Plain, dof, configs, out, single);
            }
            (Some(discs), Some(small)) if self.batches() => {
                let tables = &self.link_discs;
                let base = arm.base();
                let (bx, by) = (L::splat(base.x), L::splat(base.y));
                let at_base = cull::Bounds::point(base);
                // The box of the last joint placed (the start of the next link).
                let joint = Cell::new(at_base);
                batch::run_links::<L>(
                    arm,
                    configs,
                    out,
                    |q| self.collides(q),
                    |ex, ey| {
                        let end = cull::Bounds::of_lanes(ex, ey);
                        joint.set(end);
                        if dof > crate::FAST_LINKS {
                            let within = at_base.hull(end);
                            return self.batch_link(bx, by, ex, ey, within, &tables[0], discs);
                        }
                        let (mut hit, between) = batch::pivot_bits(ex - bx, ey - by, &small.first);
                        batch::for_each_bit(between & !hit, |lane| {
                            if any_disc_hit(base, batch::point(ex, ey, lane), discs) {
                                hit |= 1 << lane;
                            }
                        });
                        hit
                    },
                    |k, ax, ay, ex, ey, _| {
                        let end = cull::Bounds::of_lanes(ex, ey);
                        let within = joint.replace(end).hull(end);
                        self.batch_link(ax, ay, ex, ey, within, &tables[k], discs)
                    },
                );
            }
            _ => batch::scalar(configs, dof, out, |q| self.collides(q)),
        }
    }

    /// [`collides_batch`](CollisionChecker::collides_batch) by the compiled kernel `which`
    /// (a lane type, portable or for AVX2): for testing and measuring each
    /// (`cargo run --release -p cspace-bench --example batch_lanes`).
    #[doc(hidden)]
    pub fn collides_batch_kernel(&self, configs: &[f64], out: &mut [bool], which: BatchKernel) {
        dispatch::run(self, configs, out, which);
    }

    /// The rake along `a + tᵢ·d` with lane groups of `L`
    /// ([`first_colliding_group_along`](CollisionChecker::first_colliding_group_along)): each
    /// group's verdict bits to `sink(group index, bits)` until it returns `false`. Through
    /// the `f32` filter's line entry where the filter is on and every angle of the line is
    /// below its [`ANGLE_MAX`](filter::ANGLE_MAX) (one bound for the whole segment, every
    /// `t` in `[0, 1]`: [`batch::line_within`]); else each group written row-major and checked as
    /// [`collides_batch_with`](Self::collides_batch_with) checks it, which decides the same
    /// groups the same way (a line within the bound has every group's angles below it).
    #[inline(always)]
    fn along_with<L: batch::Lanes>(
        &self,
        (a, d): (&[f64], &[f64]),
        t: &[f64],
        sink: impl FnMut(usize, u32) -> bool,
    ) {
        let dof = self.world.arm().dof();
        if a.len() < dof || d.len() < dof {
            return;
        }
        let (a, d) = (&a[..dof], &d[..dof]);
        if L::N == 8
            && self.batches()
            && let Some(filter) = &self.filter
            && batch::line_within(a, d, t, filter::ANGLE_MAX)
        {
            let single = |q: &[f64]| self.collides(q);
            #[cfg(target_arch = "x86_64")]
            if (L::AVX2 || cfg!(target_feature = "avx2"))
                && let Some(v3) = pulp::x86::V3::try_new()
            {
                filter.along(filter::Avx(v3), (a, d), t, single, sink);
                return;
            }
            filter.along(filter::Plain, (a, d), t, single, sink);
            return;
        }
        batch::along_rows(
            a,
            d,
            t,
            |rows, out| self.collides_batch_with::<L>(rows, out),
            sink,
        );
    }

    /// Every verdict of the rake along `a + tᵢ·d` (as
    /// [`first_colliding_group_along`](CollisionChecker::first_colliding_group_along) checks
    /// it, without stopping at a collision) into `out`, `out[i]` for `t[i]`, by the compiled
    /// kernel `which`: for testing each. `out` shorter than `t` takes the first verdicts.
    #[doc(hidden)]
    pub fn collides_along_kernel(
        &self,
        (a, d): (&[f64], &[f64]),
        t: &[f64],
        out: &mut [bool],
        which: BatchKernel,
    ) {
        let sink = |g: usize, bits: u32| {
            for (lane, v) in out
                .iter_mut()
                .skip(g * batch::LANES)
                .take(batch::LANES)
                .enumerate()
            {
                *v = bits >> lane & 1 == 1;
            }
            true
        };
        dispatch::run_job(
            Along {
                exact: self,
                line: (a, d),
                t,
                sink,
            },
            which,
        );
    }
}

/// A rake along a line of an [`Exact`] as a [`dispatch::Job`].
struct Along<'a, S> {
    exact: &'a Exact,
    line: (&'a [f64], &'a [f64]),
    t: &'a [f64],
    sink: S,
}

impl<S: FnMut(usize, u32) -> bool> dispatch::Job for Along<'_, S> {
    type Output = ();
    #[inline(always)]
    fn run<L: batch::Lanes>(self) {
        self.exact.along_with::<L>(self.line, self.t, self.sink);
    }
}

impl dispatch::Kernel for Exact {
    #[inline(always)]
    fn batch<L: batch::Lanes>(&self, configs: &[f64], out: &mut [bool]) {
        self.collides_batch_with::<L>(configs, out);
    }
}

impl CollisionChecker for Exact {
    fn batches(&self) -> bool {
        self.flat_discs.is_some()
            && !self.world.self_collision()
            && self.world.arm().dof() <= batch::MAX_LINKS
    }

    fn collides_batch(&self, configs: &[f64], out: &mut [bool]) {
        dispatch::run(self, configs, out, BatchKernel::Best);
    }

    fn first_colliding_group_along(&self, a: &[f64], d: &[f64], t: &[f64]) -> Option<usize> {
        let mut first = None;
        dispatch::run_job(
            Along {
                exact: self,
                line: (a, d),
                t,
                sink: batch::stop_at_first_hit(&mut first),
            },
            BatchKernel::Best,
        );
        first
    }

    fn name(&self) -> &'static str {
        "exact"
    }

    /// In small worlds of discs (arms of at most eight links):
    /// each link is a few vector operations there, cheaper than a branch on its verdict.
    fn tests_every_link(&self) -> bool {
        self.small_arm
    }

    fn world(&self) -> &World {
        &self.world
    }

    fn verdicts(&self) -> Verdicts {
        Verdicts::Exact
    }

    /// Closed-form segment distance against twice the link radius, after a box test: links
    /// whose boxes (grown by the two radii) are apart cannot touch.
    #[inline]
    fn links_touch(&self, a: (Point2<f64>, Point2<f64>), b: (Point2<f64>, Point2<f64>)) -> bool {
        let r2 = 2.0 * self.radius;
        let grown = |(s, e): (Point2<f64>, Point2<f64>)| {
            [
                s.x.min(e.x) - r2,
                s.y.min(e.y) - r2,
                s.x.max(e.x),
                s.y.max(e.y),
            ]
        };
        let (ba, bb) = (grown(a), grown(b));
        if ba[0] > bb[2] || bb[0] > ba[2] || ba[1] > bb[3] || bb[1] > ba[3] {
            return false;
        }
        segment_segment_distance(a.0, a.1, b.0, b.1) <= r2
    }

    fn clearances(&self) -> Clearances {
        Clearances::Exact
    }

    /// The exact clearance of every link (see the trait method).
    fn link_clearances_into(&self, q: &[f64], out: &mut [f64]) {
        let arm = self.world.arm();
        let n = arm.dof().min(q.len()).min(out.len());
        // Each link asks the broad phase for its nearest obstacle (nearest box first, pruned
        // by the best distance so far): far obstacles are never measured.
        for link in arm.link_poses(q).take(n) {
            out[link.index] = self.link_clearance(link.start, link.end);
        }
        if self.world.self_collision() && n > 2 {
            let r2 = 2.0 * arm.link_radius();
            for a in arm.link_poses(q).take(n) {
                for b in arm.link_poses(q).take(n).skip(a.index + 2) {
                    let d =
                        (segment_segment_distance(a.start, a.end, b.start, b.end) - r2).max(0.0);
                    out[a.index] = out[a.index].min(d);
                    out[b.index] = out[b.index].min(d);
                }
            }
        }
    }

    #[inline]
    fn link_hits(&self, start: Point2<f64>, end: Point2<f64>, obstacle: usize) -> bool {
        let radius = self.radius;
        match &self.world.obstacles()[obstacle] {
            Obstacle::Circle(c) => link_hits(start, end, radius, c),
            Obstacle::Points(p) => p.segment_hits(start, end, radius),
            Obstacle::Polygon(p) => {
                // Cull by the bounding circle before asking parry.
                let (center, r) = p.bounding_circle();
                let bound = Circle { center, radius: r };
                link_hits(start, end, radius, &bound)
                    && self.polygons[obstacle]
                        .as_ref()
                        .is_some_and(|s| s.intersects(start, end, radius))
            }
        }
    }

    /// Small worlds of discs: every disc at once, without a branch; else the broad phase.
    #[inline]
    fn link_collides(&self, start: Point2<f64>, end: Point2<f64>) -> bool {
        match &self.flat_discs {
            Some(discs) => any_disc_hit(start, end, discs),
            None => crate::near_obstacles(self, start, end, |o| self.link_hits(start, end, o)),
        }
    }

    /// Without `each`, the fast paths: in a small world of discs, link 0 by its pivot
    /// thresholds (the closed form only in their band) and the others two discs at a time
    /// (`small.rs`; past eight links every disc per link); in a
    /// larger world, link 0's candidates from its [`PivotTable`] and the others' from the broad
    /// phase. With `each`, the broad phase's candidates, each by
    /// [`link_hits`](CollisionChecker::link_hits).
    #[inline(always)]
    fn link_contacts(
        &self,
        link: usize,
        start: Point2<f64>,
        end: Point2<f64>,
        each: Option<&mut dyn FnMut(usize)>,
    ) -> bool {
        if let Some(each) = each {
            return crate::each_contact(self, start, end, each);
        }
        if self.small_arm
            && let Some(small) = &self.small
        {
            if link > 0 {
                let (hit, between) = band_link(start, end, &small.bands);
                return hit | (between && small::exact_link(start, end, &small.groups));
            }
            let (hit, between) = small::pivot_test(end - start, &small.first);
            return hit
                | (between
                    && self
                        .flat_discs
                        .as_ref()
                        .is_some_and(|discs| any_disc_hit(start, end, discs)));
        }
        match &self.flat_discs {
            Some(discs) => any_disc_hit(start, end, discs),
            None => self.link_collides_broad(link, start, end),
        }
    }
}

impl Exact {
    /// [`link_contacts`](CollisionChecker::link_contacts) without a sink in a world past the
    /// small ones: link 0's candidates from its [`PivotTable`], the others' from the broad
    /// phase. Kept out of line, so that the small worlds' tests inline alone into the link
    /// walk of [`collides`](CollisionChecker::collides) (here a call costs nothing next to the
    /// broad phase).
    #[inline(never)]
    fn link_collides_broad(&self, link: usize, start: Point2<f64>, end: Point2<f64>) -> bool {
        match &self.pivot {
            Some(pivot) if link == 0 => pivot.for_each_near(end, |o| self.link_hits(start, end, o)),
            _ => crate::near_obstacles(self, start, end, |o| self.link_hits(start, end, o)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The band test against the closed form of `link_hits` on segments whose distance to a
    /// disc's centre is within a hair of its reach (both sides, down to 1e-15 m) and on random
    /// ones: a certain contact is always a closed-form contact, a certain miss always a
    /// closed-form miss, and only distances within the band are left undecided.
    #[test]
    fn band_link_decides_as_the_closed_form_does() {
        let mut rng = ChaCha8Rng::seed_from_u64(22);
        let mut undecided = 0;
        let n = 200_000;
        for k in 0..n {
            let scale: f64 = [1.0, 10.0, 0.5][k % 3];
            let point = |rng: &mut ChaCha8Rng| {
                Point2::new(
                    rng.random_range(-scale..scale),
                    rng.random_range(-scale..scale),
                )
            };
            let a = point(&mut rng);
            let b = if k % 50 == 0 {
                a + Vector2::new(1e-9, -2e-9) * scale
            } else {
                point(&mut rng)
            };
            let center = point(&mut rng);
            let d = segment_point_distance_squared(a, b, center).sqrt();
            let offset = [0.0, 1e-15, -1e-15, 1e-12, -1e-12, 1e-9, -1e-9, 0.1, -0.1][k % 9];
            let reach = (d + offset * scale).max(0.0);
            let disc = FlatDisc {
                center,
                reach2: reach * reach,
            };
            let eps = band(scale.max(1.0).max(reach));
            let groups = BandGroup::groups(&[disc], eps);
            let (hit, between) = band_link(a, b, &groups);
            let closed = any_disc_hit(a, b, &[disc]);
            assert!(!(hit && between));
            if hit {
                assert!(
                    closed,
                    "band says contact, closed form none: {a} {b} {center} {reach}"
                );
            } else if !between {
                assert!(
                    !closed,
                    "band says none, closed form contact: {a} {b} {center} {reach}"
                );
            } else {
                undecided += 1;
                // Only within the band (its half-width `ε` in squared distance, plus rounding).
                assert!(
                    (reach * reach - d * d).abs() <= 1.01 * eps,
                    "{offset} {eps}"
                );
            }
        }
        assert!(undecided < n / 2, "{undecided}");
    }

    /// The band's padding lanes and a world of more discs than a group.
    #[test]
    fn band_link_pads_and_loops() {
        let discs: Vec<FlatDisc> = (0..6)
            .map(|i| FlatDisc {
                center: Point2::new(i as f64, 1.0),
                reach2: 0.25,
            })
            .collect();
        let groups = BandGroup::groups(&discs, band(6.0));
        assert_eq!(groups.len(), 2);
        let (a, b) = (Point2::new(4.5, 0.0), Point2::new(5.5, 0.0));
        assert_eq!(band_link(a, b, &groups), (false, false));
        let (a, b) = (Point2::new(4.5, 0.6), Point2::new(5.5, 0.6));
        assert_eq!(band_link(a, b, &groups), (true, false));
        // Far beyond the padding's centre (0, 0): still no contact from padding lanes.
        let (a, b) = (Point2::new(-0.1, -0.1), Point2::new(0.1, 0.1));
        assert_eq!(band_link(a, b, &groups[1..]), (false, false));
        assert_eq!(band_link(a, a, &groups), (false, true));
    }
}
