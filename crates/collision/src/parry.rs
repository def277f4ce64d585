//! The parry back end, and polygons as parry convex shapes (shared by every back end).

use crate::convert::{identity, to_parry, translation};
use crate::geometry::segment_point_distance_squared;
use crate::{Clearances, CollisionChecker, Obstacle, Polygon, Verdicts, World};
use glamx::DPose2;
use nalgebra::{Point2, Vector2};
use parry2d_f64::query;
use parry2d_f64::shape::{Ball, Capsule, Compound, ConvexPolygon, Segment, Shape, SharedShape};

/// A parry convex polygon from counter-clockwise vertices. Collinear vertices are kept (parry's
/// `from_convex_polyline` would drop them and could drop a whole sliver triangle); the convex
/// hull is the fallback, and it covers the same points.
fn convex_part(vertices: &[Point2<f64>]) -> Option<ConvexPolygon> {
    let points: Vec<_> = vertices.iter().map(|&p| to_parry(p)).collect();
    ConvexPolygon::from_convex_polyline_unmodified(points.clone())
        .or_else(|| ConvexPolygon::from_convex_hull(&points))
}

/// A link as parry shapes: its segment, and the capsule around it when the link has a radius.
///
/// Distances to polygons and to other links are measured from the segment and reduced by the
/// radius (a capsule is its segment grown by a disc, so this is exact): parry's GJK on a rounded
/// shape only converges to about 1e-9 m, while on the segment (a polytope) it is exact to
/// rounding. Intersection tests and distances to balls use the capsule itself.
struct LinkShape {
    segment: Segment,
    capsule: Option<Capsule>,
    radius: f64,
}

impl LinkShape {
    #[inline]
    fn new(start: Point2<f64>, end: Point2<f64>, radius: f64) -> Self {
        let (a, b) = (to_parry(start), to_parry(end));
        Self {
            segment: Segment::new(a, b),
            capsule: (radius > 0.0).then(|| Capsule::new(a, b, radius)),
            radius,
        }
    }

    /// The link's solid shape: the capsule, or the segment for a zero radius.
    #[inline]
    fn shape(&self) -> &dyn Shape {
        match &self.capsule {
            Some(c) => c,
            None => &self.segment,
        }
    }

    /// The distance from the link to a polytope (`shape` a convex polygon or a segment) placed
    /// by `pose`, grown by `extra` (the other link's radius): the segment's exact distance
    /// minus the radii.
    #[inline]
    fn polytope_distance(&self, pose: &DPose2, shape: &dyn Shape, extra: f64) -> f64 {
        (separation(&identity(), &self.segment, pose, shape) - self.radius - extra).max(0.0)
    }
}

/// Whether two parry shapes (placed by their poses) touch. A pair parry does not support would
/// be reported as touching (conservative); every pair this crate builds is supported.
#[inline]
fn touch(p1: &DPose2, s1: &dyn Shape, p2: &DPose2, s2: &dyn Shape) -> bool {
    query::intersection_test(p1, s1, p2, s2).map_or(true, |r| r.intersecting)
}

/// The distance between two parry shapes, `0` when they touch (and for an unsupported pair,
/// which this crate never builds).
#[inline]
fn separation(p1: &DPose2, s1: &dyn Shape, p2: &DPose2, s2: &dyn Shape) -> f64 {
    query::distance(p1, s1, p2, s2).map_or(0.0, |d| d.distance.max(0.0))
}

/// A solid polygon as parry convex shapes (its convex parts), built once, each with a bounding
/// circle for culling.
#[derive(Clone)]
pub(crate) struct PolygonShape {
    parts: Vec<ConvexPolygon>,
    bounds: Vec<(Point2<f64>, f64)>,
    edges: Vec<Vec<(Point2<f64>, Vector2<f64>)>>,
}

impl PolygonShape {
    pub(crate) fn new(p: &Polygon) -> Self {
        let mut parts = Vec::with_capacity(p.convex_parts().len());
        let mut bounds = Vec::with_capacity(p.convex_parts().len());
        let mut edges = Vec::with_capacity(p.convex_parts().len());
        for part in p.convex_parts() {
            if let Some(shape) = convex_part(part) {
                parts.push(shape);
                bounds.push(part_bounds(part));
                edges.push(part_edges(part));
            }
        }
        Self {
            parts,
            bounds,
            edges,
        }
    }

    /// The edge lines of each part, in the order of [`parts`](Self::parts): a vertex and the
    /// outward unit normal of the edge leaving it. For a point outside a convex part, its
    /// distance to the part is at least the largest signed distance to these lines, and a point
    /// with every signed distance `≤ 0` is inside.
    pub(crate) fn edges(&self) -> &[Vec<(Point2<f64>, Vector2<f64>)>] {
        &self.edges
    }

    /// The convex parts as parry shapes, in world coordinates.
    pub(crate) fn parts(&self) -> &[ConvexPolygon] {
        &self.parts
    }

    /// Bounding circles of the parts, in the order of [`parts`](Self::parts).
    pub(crate) fn bounds(&self) -> &[(Point2<f64>, f64)] {
        &self.bounds
    }

    /// Exact distance between the segment (`radius == 0`) or capsule `[start, end]` and the solid
    /// polygon, through `parry2d_f64::query::distance` from the segment to each convex part,
    /// minus the radius; `0` in contact. Parts whose bounding circle is already farther than the
    /// best distance so far are skipped (that cannot change the minimum).
    pub(crate) fn distance(&self, start: Point2<f64>, end: Point2<f64>, radius: f64) -> f64 {
        let link = LinkShape::new(start, end, radius);
        let id = identity();
        let mut best = f64::INFINITY;
        for (part, &(c, r)) in self.parts.iter().zip(&self.bounds) {
            let lower = segment_point_distance_squared(start, end, c).sqrt() - r - radius;
            if lower >= best {
                continue;
            }
            best = best.min(link.polytope_distance(&id, part, 0.0));
            if best <= 0.0 {
                return 0.0;
            }
        }
        best
    }

    /// Whether the segment or capsule `[start, end]` touches the solid polygon (touching
    /// counts), on the parts whose bounding circle it reaches: a segment through
    /// `parry2d_f64::query::intersection_test`, a capsule as "segment distance ≤ radius"
    /// (exact, unlike GJK on the rounded capsule, which is fuzzy at the 1e-9 m level).
    pub(crate) fn intersects(&self, start: Point2<f64>, end: Point2<f64>, radius: f64) -> bool {
        let mut link = None;
        let id = identity();
        for (part, &(c, r)) in self.parts.iter().zip(&self.bounds) {
            let reach = r + radius;
            if segment_point_distance_squared(start, end, c) > reach * reach {
                continue;
            }
            let link = link.get_or_insert_with(|| LinkShape::new(start, end, radius));
            let touching = if radius > 0.0 {
                separation(&id, &link.segment, &id, part) <= radius
            } else {
                touch(&id, &link.segment, &id, part)
            };
            if touching {
                return true;
            }
        }
        false
    }
}

/// A circle around a convex part: the vertex average as centre (inside a convex part), the
/// farthest vertex as radius, grown by a hair so rounding never culls a touching link.
fn part_bounds(part: &[Point2<f64>]) -> (Point2<f64>, f64) {
    let n = part.len() as f64;
    let c = Point2::from(
        part.iter()
            .map(|p| p.coords)
            .sum::<nalgebra::Vector2<f64>>()
            / n,
    );
    let r = part.iter().map(|p| (p - c).norm()).fold(0.0, f64::max);
    (c, r * (1.0 + 1e-12) + 1e-12)
}

/// Vertex and outward unit normal of every edge of a counter-clockwise convex part.
fn part_edges(part: &[Point2<f64>]) -> Vec<(Point2<f64>, Vector2<f64>)> {
    let n = part.len();
    (0..n)
        .filter_map(|i| {
            let e = part[(i + 1) % n] - part[i];
            let normal = Vector2::new(e.y, -e.x).try_normalize(0.0)?;
            Some((part[i], normal))
        })
        .collect()
}

/// An obstacle as parry shapes.
#[derive(Clone)]
enum ParryObstacle {
    /// A ball and where it sits.
    Ball(Ball, DPose2),
    /// The convex parts of a polygon, in world coordinates.
    Parts(Vec<ConvexPolygon>),
    /// A point set as a parry compound of balls (its own bounding-volume hierarchy); `None`
    /// for an empty set.
    Balls(Option<Compound>),
}

/// The parry back end: the oracle.
///
/// Every link is a parry [`Segment`] (a [`Capsule`] when the arm has a link radius), every disc a
/// parry [`Ball`], every polygon its convex parts as parry [`ConvexPolygon`]s; contacts come from
/// `parry2d_f64::query::intersection_test` and the clearance from `parry2d_f64::query::distance`,
/// with no closed-form shortcut of its own; which obstacles a link is tested against comes from
/// the world's [`BroadPhase`](crate::BroadPhase) (a bounding-volume hierarchy above a few
/// obstacles), shared with the other back ends. (Distances from a capsule to a polygon or
/// another link are parry's distance from its segment minus the radius, which is the same
/// number exactly; parry's GJK on the rounded capsule itself converges only to about 1e-9 m.) Self-collision (when the world enables it)
/// tests every pair of non-adjacent links (`|i − j| ≥ 2`) the same way.
///
/// # Example
/// ```
/// use cspace_arm::PlanarArm;
/// use cspace_collision::{Circle, CollisionChecker, Obstacle, Parry, World};
/// use nalgebra::{Point2, Vector2};
///
/// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0])?;
/// let disc = Circle::new(Point2::new(0.5, 0.5), 0.25)?;
/// let parry = Parry::new(World::new(arm, vec![Obstacle::Circle(disc)]));
/// assert!(!parry.collides(&[0.0])); // along +x, 0.25 m below the disc
/// let report = parry.report(&[0.0]);
/// assert!((report.clearance.unwrap() - 0.25).abs() < 1e-12);
/// assert!(parry.collides(&[std::f64::consts::FRAC_PI_4])); // straight through its centre
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone)]
pub struct Parry {
    world: World,
    shapes: Vec<ParryObstacle>,
}

impl Parry {
    /// Parry over `world`: builds the parry shape of every obstacle once.
    pub fn new(world: World) -> Self {
        let shapes = world
            .obstacles()
            .iter()
            .map(|o| match o {
                Obstacle::Circle(c) => {
                    ParryObstacle::Ball(Ball::new(c.radius), translation(c.center))
                }
                Obstacle::Polygon(p) => ParryObstacle::Parts(
                    p.convex_parts()
                        .iter()
                        .filter_map(|v| convex_part(v))
                        .collect(),
                ),
                Obstacle::Points(p) => ParryObstacle::Balls((!p.is_empty()).then(|| {
                    let ball = SharedShape::ball(p.radius());
                    Compound::new(
                        p.points()
                            .iter()
                            .map(|&c| (translation(c), ball.clone()))
                            .collect(),
                    )
                })),
            })
            .collect();
        Self { world, shapes }
    }

    #[inline]
    fn link_shape(&self, start: Point2<f64>, end: Point2<f64>) -> LinkShape {
        LinkShape::new(start, end, self.world.arm().link_radius())
    }

    fn shape_hits(&self, link: &LinkShape, obstacle: usize) -> bool {
        let id = identity();
        match &self.shapes[obstacle] {
            ParryObstacle::Ball(ball, pose) => touch(&id, link.shape(), pose, ball),
            ParryObstacle::Parts(parts) => parts.iter().any(|p| touch(&id, link.shape(), &id, p)),
            ParryObstacle::Balls(balls) => balls
                .as_ref()
                .is_some_and(|b| touch(&id, link.shape(), &id, b)),
        }
    }

    fn shape_distance(&self, link: &LinkShape, obstacle: usize) -> f64 {
        let id = identity();
        match &self.shapes[obstacle] {
            ParryObstacle::Ball(ball, pose) => separation(&id, link.shape(), pose, ball),
            ParryObstacle::Parts(parts) => parts
                .iter()
                .map(|p| link.polytope_distance(&id, p, 0.0))
                .fold(f64::INFINITY, f64::min),
            ParryObstacle::Balls(balls) => balls
                .as_ref()
                .map_or(f64::INFINITY, |b| separation(&id, link.shape(), &id, b)),
        }
    }

    /// The distance from the link `[start, end]` (with the arm's link radius) to obstacle
    /// `obstacle`, by `parry2d_f64::query::distance`; `0` in contact.
    pub fn link_distance(&self, start: Point2<f64>, end: Point2<f64>, obstacle: usize) -> f64 {
        self.shape_distance(&self.link_shape(start, end), obstacle)
    }

    /// The distance between two links (each with the arm's link radius); `0` when they touch.
    pub fn links_distance(
        &self,
        a: (Point2<f64>, Point2<f64>),
        b: (Point2<f64>, Point2<f64>),
    ) -> f64 {
        let (sa, sb) = (self.link_shape(a.0, a.1), self.link_shape(b.0, b.1));
        sa.polytope_distance(&identity(), &sb.segment, sb.radius)
    }

    /// The clearance of the whole arm at `q`: the smallest distance from a link to an obstacle
    /// or (self-collision on) to a non-adjacent link; `0` in contact, `+∞` with nothing to touch.
    /// Each link asks the [`BroadPhase`](crate::BroadPhase) for its nearest obstacle (nearest
    /// box first, pruned by the best distance so far).
    pub fn clearance(&self, q: &[f64]) -> f64 {
        let mut best = f64::INFINITY;
        let arm = self.world.arm();
        let broad = self.world.broad_phase();
        for link in arm.link_poses(q) {
            let shape = self.link_shape(link.start, link.end);
            let d = broad.nearest_to_segment(link.start, link.end, shape.radius, |o, _| {
                self.shape_distance(&shape, o)
            });
            best = best.min(d);
        }
        if self.world.self_collision() {
            for a in arm.link_poses(q) {
                for b in arm.link_poses(q).skip(a.index + 2) {
                    best = best.min(self.links_distance((a.start, a.end), (b.start, b.end)));
                }
            }
        }
        best
    }
}

impl CollisionChecker for Parry {
    fn name(&self) -> &'static str {
        "parry"
    }

    fn world(&self) -> &World {
        &self.world
    }

    fn verdicts(&self) -> Verdicts {
        Verdicts::Exact
    }

    /// `parry2d_f64::query::intersection_test` between the two links' shapes.
    fn links_touch(&self, a: (Point2<f64>, Point2<f64>), b: (Point2<f64>, Point2<f64>)) -> bool {
        let id = identity();
        let (sa, sb) = (self.link_shape(a.0, a.1), self.link_shape(b.0, b.1));
        touch(&id, sa.shape(), &id, sb.shape())
    }

    fn clearances(&self) -> Clearances {
        Clearances::Exact
    }

    /// Per-link distances by `parry2d_f64::query::distance` (see [`Parry::clearance`]).
    fn link_clearances_into(&self, q: &[f64], out: &mut [f64]) {
        let arm = self.world.arm();
        let n = arm.dof().min(q.len()).min(out.len());
        let broad = self.world.broad_phase();
        for link in arm.link_poses(q).take(n) {
            let shape = self.link_shape(link.start, link.end);
            out[link.index] =
                broad.nearest_to_segment(link.start, link.end, shape.radius, |o, _| {
                    self.shape_distance(&shape, o)
                });
        }
        if self.world.self_collision() {
            for a in arm.link_poses(q).take(n) {
                for b in arm.link_poses(q).take(n).skip(a.index + 2) {
                    let d = self.links_distance((a.start, a.end), (b.start, b.end));
                    out[a.index] = out[a.index].min(d);
                    out[b.index] = out[b.index].min(d);
                }
            }
        }
    }

    fn link_hits(&self, start: Point2<f64>, end: Point2<f64>, obstacle: usize) -> bool {
        self.shape_hits(&self.link_shape(start, end), obstacle)
    }

    /// The broad phase's candidates, the link's shape built once.
    fn link_collides(&self, start: Point2<f64>, end: Point2<f64>) -> bool {
        let shape = self.link_shape(start, end);
        crate::near_obstacles(self, start, end, |o| self.shape_hits(&shape, o))
    }

    /// [`link_collides`](CollisionChecker::link_collides), or with `each` every candidate the
    /// link's shape (built once) touches.
    fn link_contacts(
        &self,
        _link: usize,
        start: Point2<f64>,
        end: Point2<f64>,
        each: Option<&mut dyn FnMut(usize)>,
    ) -> bool {
        let Some(each) = each else {
            return self.link_collides(start, end);
        };
        let shape = self.link_shape(start, end);
        let mut any = false;
        crate::near_obstacles(self, start, end, |o| {
            if self.shape_hits(&shape, o) {
                each(o);
                any = true;
            }
            false
        });
        any
    }
}
