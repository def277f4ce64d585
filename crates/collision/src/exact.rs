//! The exact back end: closed-form capsule-vs-disc tests, parry for polygons.

use crate::PivotTable;
use crate::batch;
use crate::dispatch::{self, BatchKernel};
use crate::geometry::{segment_point_distance_squared, segment_segment_distance};
use crate::parry::PolygonShape;
use crate::small;
use crate::{Circle, Clearances, CollisionChecker, Obstacle, Verdicts, World};
use nalgebra::Point2;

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
    link_discs: Box<[Box<[batch::LinkDisc]>]>,
    /// Whether [`small`](Self::small) applies per link: a small world and an arm of at most
    /// [`FAST_LINKS`](crate::FAST_LINKS) links.
    small_arm: bool,
}

/// A small world of discs as [`Exact`]'s `link_contacts` tests it: link 0's thresholds and
/// every disc in groups (`small::GROUP` at a time).
#[derive(Clone)]
struct Small {
    first: Box<[small::PivotGroup]>,
    groups: Box<[small::Group]>,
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
        let first: Vec<_> = world
            .obstacles()
            .iter()
            .filter_map(|o| match o {
                Obstacle::Circle(c) => Some(small::exact_pivot(
                    c.center - base,
                    c.radius + radius,
                    length,
                    scale,
                )),
                Obstacle::Polygon(_) | Obstacle::Points(_) => None,
            })
            .collect();
        let reaches: Vec<_> = discs.iter().map(|d| (d.center, d.reach2)).collect();
        Self {
            first: small::pivot_groups(&first),
            groups: small::disc_groups(&reaches),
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
        let link_discs = match &flat_discs {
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
                batch::link_tables(world.arm(), &reaches, |_| 0.0)
            }
            _ => Box::default(),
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
        }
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
    /// One link of every lane against every disc (`any_disc_hit` per lane).
    #[inline(always)]
    fn batch_link<L: batch::Lanes>(
        &self,
        ax: L,
        ay: L,
        bx: L,
        by: L,
        table: &[batch::LinkDisc],
        discs: &[FlatDisc],
    ) -> u32 {
        let (mut hit, degenerate) = batch::exact_link_culled(ax, ay, bx, by, table);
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
    /// by `batch_link`).
    #[inline(always)]
    fn collides_batch_with<L: batch::Lanes>(&self, configs: &[f64], out: &mut [bool]) {
        let arm = self.world.arm();
        let dof = arm.dof();
        match (&self.flat_discs, &self.small) {
            (Some(discs), Some(small)) if self.batches() => {
                let tables = &self.link_discs;
                let base = arm.base();
                let (bx, by) = (L::splat(base.x), L::splat(base.y));
                batch::run_links::<L>(
                    arm,
                    configs,
                    out,
                    |q| self.collides(q),
                    |ex, ey| {
                        if dof > crate::FAST_LINKS {
                            return self.batch_link(bx, by, ex, ey, &tables[0], discs);
                        }
                        let (mut hit, between) = batch::pivot_bits(ex - bx, ey - by, &small.first);
                        batch::for_each_bit(between & !hit, |lane| {
                            if any_disc_hit(base, batch::point(ex, ey, lane), discs) {
                                hit |= 1 << lane;
                            }
                        });
                        hit
                    },
                    |k, ax, ay, ex, ey, _| self.batch_link(ax, ay, ex, ey, &tables[k], discs),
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

    fn name(&self) -> &'static str {
        "exact"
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
                return small::exact_link(start, end, &small.groups);
            }
            let (hit, between) = small::pivot_test(end - start, &small.first);
            return hit
                || (between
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
