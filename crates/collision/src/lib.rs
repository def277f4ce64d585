//! `cspace-collision` owns the obstacles (discs and solid polygons) and the collision back ends
//! that decide whether a planar arm at a configuration touches them:
//!
//! - [`CircleTree`]: the hand-written hierarchical bounding-circle tree per link, conservative
//!   (it never misses a real contact; it may report a near miss within `L / 2^depth` of a link
//!   of length `L` as a hit; depth is numbered as the study numbers it: depth 1 is the root
//!   circle alone, depth `d` has `2^(d-1)` leaves, the default 4 has 8);
//! - [`Exact`]: closed-form segment/capsule tests against discs, parry for polygons; exact;
//! - [`Parry`]: every link a parry segment or capsule against parry balls and convex polygons;
//!   the oracle the other two are tested against.
//!
//! All three implement [`CollisionChecker`]. A configuration collides when some link touches
//! (distance `≤ 0` between the closed sets) some obstacle or, with self-collision on, some
//! non-adjacent link.
//!
//! # Example
//! ```
//! use cspace_arm::{AngleConvention, PlanarArm};
//! use cspace_collision::{Circle, CollisionChecker, Exact, Obstacle, World};
//! use nalgebra::Point2;
//!
//! let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?
//!     .with_convention(AngleConvention::Absolute);
//! let disc = Circle::new(Point2::new(0.5, 0.9), 0.05)?;
//! let world = World::new(arm, vec![Obstacle::Circle(disc)]);
//! let exact = Exact::new(world);
//! let up = [std::f64::consts::FRAC_PI_2; 2];
//! assert!(exact.collides(&up));
//! assert_eq!(exact.report(&up).contacts[0].link, 1);
//! assert!(!exact.collides(&[0.0, 0.0]));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod batch;
mod broad;
pub mod convert;
mod cull;
mod dispatch;
mod exact;
mod filter;
pub mod geometry;
mod grid;
mod hierarchy;
mod parry;
mod pivot;
mod placed;
mod points;
mod polygon;
pub mod progress;
mod shapes;
mod small;
mod tree;
mod validity;
mod world;

pub use batch::LANES;
pub use broad::BroadPhase;
pub use dispatch::{AVX2_LANES, BatchKernel, avx2_batches};
pub use exact::{Exact, link_distance, link_distance_below, link_hits};
pub use filter::{count_f32_filter, f32_filter_counts};
pub use parry::Parry;
pub use pivot::PivotTable;
pub use points::PointCloud;
pub use polygon::Polygon;
pub use progress::{AUTO_BAR_THRESHOLD_NS, Observer, Progress, ProgressCounter};
pub use shapes::{Circle, ShapeError};
pub use tree::{CircleTree, DepthError, TreeCircle};
pub use validity::Validity;
pub use world::{Obstacle, World};

/// Arms of at most this many links are placed on the stack in one go
/// ([`PlanarArm::joint_points_into`](cspace_arm::PlanarArm::joint_points_into)) by the back
/// ends' fast paths; longer arms go link by link through
/// [`link_poses`](cspace_arm::PlanarArm::link_poses).
pub(crate) const FAST_LINKS: usize = 8;

/// Worlds of at most this many obstacles, all discs, are checked by the exact and tree back
/// ends' branch-free flat passes (every disc per link, no hierarchy walk): up to here a flat
/// pass over the discs costs less than walking the broad phase's hierarchy.
pub(crate) const SMALL_DISCS_MAX: usize = 32;

/// The parry build this crate uses (f64, 2D), for callers that want to compare against it
/// directly (benches, tests).
pub use parry2d_f64;

use nalgebra::Point2;

/// What a link touches.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Hit {
    /// The obstacle of this index in [`World::obstacles`].
    Obstacle(usize),
    /// Another link of the same arm (self-collision), by index.
    Link(usize),
}

/// One contact: link `link` touches `with`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Contact {
    /// The link, `0` next to the base.
    pub link: usize,
    /// What it touches.
    pub with: Hit,
}

impl Contact {
    /// The two contacts of a self-collision between links `a` and `b`: each touches the other.
    pub fn self_pair(a: usize, b: usize) -> [Contact; 2] {
        [
            Contact {
                link: a,
                with: Hit::Link(b),
            },
            Contact {
                link: b,
                with: Hit::Link(a),
            },
        ]
    }
}

/// Everything a back end can say about one configuration.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CollisionReport {
    /// Every contact, sorted by link then by what it touches. Empty when the configuration is
    /// free.
    pub contacts: Vec<Contact>,
    /// The smallest distance between the arm and anything it could touch, `0` when in contact;
    /// `None` for back ends that do not compute distances (the circle tree). With no obstacles
    /// (and no self-collision pair) it is `+∞`.
    pub clearance: Option<f64>,
}

impl CollisionReport {
    /// Whether there is any contact.
    pub fn collides(&self) -> bool {
        !self.contacts.is_empty()
    }
}

/// How a checker's contact verdicts relate to the true geometry of its world (OMPL's
/// `StateValidityChecker` says the same through its specs).
///
/// Callers use it to decide what they may skip or compute in closed form: map building takes
/// the exact row-interval method only for [`Verdicts::Exact`], and culling by bounding circles
/// grows its reach by the margin of a [`Verdicts::Conservative`] checker and is off for an
/// [`Verdicts::Approximate`] one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Verdicts {
    /// A contact is reported exactly when a link touches (up to rounding, about 1e-9 m).
    Exact,
    /// No real contact is ever missed, and a reported contact between a link and an obstacle
    /// lies within the margin of that link (a self-collision pair within the sum of the two
    /// links' margins).
    Conservative(Margin),
    /// No guarantee either way (a sampled lookup, a learned model): callers take the answers
    /// as they are and skip nothing on geometric grounds.
    Approximate,
}

/// How far from a link a [`Verdicts::Conservative`] checker may report a contact:
/// `per_length · L + absolute` for a link of length `L`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Margin {
    /// Metres of margin per metre of link length.
    pub per_length: f64,
    /// Metres of margin whatever the length.
    pub absolute: f64,
}

impl Margin {
    /// The margin of a link of length `length`.
    pub fn for_link(&self, length: f64) -> f64 {
        self.per_length * length + self.absolute
    }
}

/// What the per-link clearances of [`CollisionChecker::link_clearances_into`] are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Clearances {
    /// The checker computes none (the default): certified motion cannot use it.
    None,
    /// Lower bounds of the true distances: enough to certify motions.
    LowerBound,
    /// The true distances (up to rounding).
    Exact,
}

impl Clearances {
    /// Whether these clearances can certify motions: lower bounds or exact.
    pub fn certify(self) -> bool {
        self != Clearances::None
    }
}

/// A collision back end: decides whether the world's arm at a configuration touches an obstacle,
/// and says what it can do ([`verdicts`](Self::verdicts), [`clearances`](Self::clearances)) so
/// that callers ask for capabilities, never for a name.
///
/// Configurations are slices of joint angles in the arm's convention, one per joint. A slice of
/// the wrong length is the caller's error: check it first with [`World::check_configuration`].
/// Back ends then place only as many links as there are angles.
///
/// A back end must provide [`world`](Self::world), [`verdicts`](Self::verdicts) and the two
/// narrow-phase primitives [`link_hits`](Self::link_hits) (link against obstacle) and
/// [`links_touch`](Self::links_touch) (link against link, for self-collision). Whole
/// configurations ([`collides`](Self::collides), [`report`](Self::report)) are given once, here:
/// they place the arm and ask [`link_contacts`](Self::link_contacts) for each link (the one
/// primitive through which the broad phase is reached: by default the world's [`BroadPhase`]
/// within the reach the verdicts allow, then `link_hits` per candidate) and `links_touch` for
/// each pair. A back end makes them fast by overriding `link_contacts` (and
/// [`link_collides`](Self::link_collides), the same question for any segment), never by
/// rewriting `collides` or `report`; [`Exact`], [`CircleTree`] and [`Parry`] do exactly that.
/// Maps, plans and figures built with a checker are that checker's answer: they call these
/// methods, self-collision included.
///
/// A planner that needs only "is this configuration valid" takes a [`Validity`] (one method;
/// any closure is one) instead.
///
/// # Example
/// A checker written outside this crate: discs grown by a safety distance, conservative with
/// that distance as its margin, with clearance lower bounds, so it can certify motions.
/// ```
/// use cspace_arm::PlanarArm;
/// use cspace_collision::{
///     Circle, Clearances, CollisionChecker, Exact, Margin, Obstacle, Verdicts, World,
/// };
/// use nalgebra::Point2;
///
/// struct Padded { exact: Exact, pad: f64 }
///
/// impl CollisionChecker for Padded {
///     fn name(&self) -> &'static str { "padded" }
///     fn world(&self) -> &World { self.exact.world() }
///     fn verdicts(&self) -> Verdicts {
///         Verdicts::Conservative(Margin { per_length: 0.0, absolute: self.pad })
///     }
///     fn link_hits(&self, a: Point2<f64>, b: Point2<f64>, o: usize) -> bool {
///         let Obstacle::Circle(c) = &self.world().obstacles()[o] else { return true };
///         let r = self.world().arm().link_radius();
///         cspace_collision::link_distance(a, b, r, c) <= self.pad
///     }
///     fn links_touch(&self, a: (Point2<f64>, Point2<f64>), b: (Point2<f64>, Point2<f64>)) -> bool {
///         self.exact.links_touch(a, b)
///     }
///     fn clearances(&self) -> Clearances { Clearances::LowerBound }
///     fn link_clearances_into(&self, q: &[f64], out: &mut [f64]) {
///         self.exact.link_clearances_into(q, out);
///     }
/// }
///
/// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0])?;
/// let disc = Circle::new(Point2::new(0.5, 0.15), 0.1)?; // 0.05 m above the link at 0 rad
/// let world = World::new(arm, vec![Obstacle::Circle(disc)]);
/// let padded = Padded { exact: Exact::new(world.clone()), pad: 0.1 };
/// assert!(padded.collides(&[0.0])); // within the padding
/// assert!(!Exact::new(world).collides(&[0.0]));
/// assert_eq!(padded.report(&[0.0]).contacts.len(), 1);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub trait CollisionChecker: Send + Sync {
    /// A short name for display (`"tree"`, `"exact"`, `"parry"`, or a custom checker's):
    /// callers never decide anything on it; they ask [`verdicts`](Self::verdicts) and
    /// [`clearances`](Self::clearances).
    fn name(&self) -> &'static str;

    /// The arm and obstacles this back end checks.
    fn world(&self) -> &World;

    /// How its verdicts relate to the true geometry.
    fn verdicts(&self) -> Verdicts;

    /// Whether the link from `start` to `end` (with the arm's link radius) touches obstacle
    /// `obstacle`. The per link-obstacle primitive the others build on; the map sweep calls it
    /// directly to place an inner link once per row.
    fn link_hits(&self, start: Point2<f64>, end: Point2<f64>, obstacle: usize) -> bool;

    /// Whether two links of the arm, `a` and `b` as (start, end) with the arm's link radius,
    /// touch each other: the self-collision pair test. Only asked for non-adjacent links, and
    /// only when the world enables self-collision.
    fn links_touch(&self, a: (Point2<f64>, Point2<f64>), b: (Point2<f64>, Point2<f64>)) -> bool;

    /// Whether the link from `start` to `end` (any segment, with the arm's link radius)
    /// touches any obstacle. By default the obstacles the [`BroadPhase`] finds near the segment,
    /// grown by the link radius and the margin of the checker's [`verdicts`](Self::verdicts)
    /// (a contact a checker may report lies within that reach), each tested by
    /// [`link_hits`](Self::link_hits); every obstacle for [`Verdicts::Approximate`]. Back ends
    /// override it with their fast paths (the same answers).
    fn link_collides(&self, start: Point2<f64>, end: Point2<f64>) -> bool {
        near_obstacles(self, start, end, |o| self.link_hits(start, end, o))
    }

    /// The one primitive that whole configurations ([`collides`](Self::collides),
    /// [`report`](Self::report)) go through: whether link `link` of the arm, placed from
    /// `start` to `end` at some configuration, touches an obstacle; with `each`, every
    /// obstacle it touches is passed to `each` (in no particular order, each once), without
    /// it the search stops at the first.
    ///
    /// `link` is the link's index, `0` next to the base: link 0 always starts at the arm's base
    /// and turns about it, so a back end may answer it from a table built once for the first
    /// link (the circle tree and [`Exact`] do, see [`PivotTable`]); every link may use
    /// whatever the back end keeps per link. The answers must be those of
    /// [`link_hits`](Self::link_hits) over every obstacle.
    ///
    /// By default: without `each`, [`link_collides`](Self::link_collides); with `each`, the
    /// broad phase's candidates as `link_collides` takes them, each tested by `link_hits`.
    /// Checkers override it to reach their own broad phase or fast paths; `collides` and
    /// `report` are never overridden.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::PlanarArm;
    /// use cspace_collision::{Circle, CollisionChecker, Exact, Obstacle, World};
    /// use nalgebra::Point2;
    /// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0])?;
    /// let discs = [(0.5, 0.05), (0.9, -0.05), (3.0, 0.0)].map(|(x, y)| {
    ///     Obstacle::Circle(Circle::new(Point2::new(x, y), 0.1).unwrap())
    /// });
    /// let exact = Exact::new(World::new(arm, discs.to_vec()));
    /// let (start, end) = (Point2::new(0.0, 0.0), Point2::new(1.0, 0.0));
    /// assert!(exact.link_contacts(0, start, end, None));
    /// let mut touched = Vec::new();
    /// assert!(exact.link_contacts(0, start, end, Some(&mut |o| touched.push(o))));
    /// touched.sort();
    /// assert_eq!(touched, [0, 1]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    fn link_contacts(
        &self,
        link: usize,
        start: Point2<f64>,
        end: Point2<f64>,
        each: Option<&mut dyn FnMut(usize)>,
    ) -> bool {
        let _ = link;
        match each {
            None => self.link_collides(start, end),
            Some(each) => each_contact(self, start, end, each),
        }
    }

    /// Whether [`collides`](Self::collides) tests every link of an arm of two or three links
    /// and ors the verdicts, rather than stopping at the first contact: for back ends whose
    /// [`link_contacts`](Self::link_contacts) without a sink is a handful of branch-free
    /// operations in this world (exact and the circle tree in small worlds of discs), where
    /// a branch on each link's verdict, a coin toss on random configurations, costs more
    /// than the tests it would skip (a mispredicted branch throws away the work begun on the
    /// next configurations). The verdicts are the same either way. `false` by default: stop
    /// at the first contact.
    ///
    /// Measured on the seed scene (`cargo run --release -p cspace-bench --example
    /// single_checks`, and callgrind's branch simulation over it): with the early exit 0.29
    /// (exact) and 0.36 (tree) mispredicted branches per check, without it 0.02; 34.3 → 28.6
    /// ns per exact check, 40.6 → 34.5 ns per tree check (a loaded machine, 2026-12-23).
    fn tests_every_link(&self) -> bool {
        false
    }

    /// Whether configuration `q` collides: every link by
    /// [`link_contacts`](Self::link_contacts), from the base out, stopping at the first
    /// contact (or, for an arm of two or three links and a checker that
    /// [`tests_every_link`](Self::tests_every_link), every link), then (self-collision on)
    /// every non-adjacent pair by [`links_touch`](Self::links_touch). Not overridden by any
    /// back end: their speed lives in `link_contacts`.
    #[inline]
    fn collides(&self, q: &[f64]) -> bool {
        let world = self.world();
        let arm = world.arm();
        let links = placed::any_link_collides(self, arm, q);
        // The world's setting first: without self-collision the verdict is returned as it is,
        // with no branch on it (a branch on a random verdict is mispredicted often).
        if !world.self_collision() {
            return links;
        }
        links || placed::any_pair(arm, q, |_, _, a, b| self.links_touch(a, b))
    }

    /// Every contact at `q` and, for checkers with [`Clearances::Exact`], the clearance (the
    /// smallest of [`link_clearances_into`](Self::link_clearances_into)). The contacts come
    /// from [`link_contacts`](Self::link_contacts) per link and
    /// [`links_touch`](Self::links_touch) per non-adjacent pair (self-collision on), sorted.
    /// Not overridden by any back end.
    fn report(&self, q: &[f64]) -> CollisionReport {
        let world = self.world();
        let arm = world.arm();
        let mut contacts = Vec::new();
        placed::any_link(arm, q, |k, a, b| {
            self.link_contacts(
                k,
                a,
                b,
                Some(&mut |o| {
                    contacts.push(Contact {
                        link: k,
                        with: Hit::Obstacle(o),
                    })
                }),
            );
            false
        });
        if world.self_collision() {
            placed::any_pair(arm, q, |i, j, a, b| {
                if self.links_touch(a, b) {
                    contacts.extend(Contact::self_pair(i, j));
                }
                false
            });
        }
        contacts.sort();
        let clearance = (self.clearances() == Clearances::Exact).then(|| {
            let mut c = vec![f64::INFINITY; arm.dof().min(q.len())];
            self.link_clearances_into(q, &mut c);
            c.into_iter().fold(f64::INFINITY, f64::min)
        });
        CollisionReport {
            contacts,
            clearance,
        }
    }

    /// The verdicts of many configurations at once: `out[i]` is [`collides`](Self::collides)
    /// of configuration `i`, the `i`-th run of `dof` angles of `configs` (row-major, `dof` the
    /// arm's joint count), for `i < min(out.len(), configs.len() / dof)`; entries of `out`
    /// past that are left alone.
    ///
    /// Back ends with a vectorized path ([`batches`](Self::batches)) check [`LANES`]
    /// configurations per SIMD lane group (forward kinematics and the link-obstacle tests of
    /// all lanes together) with the same verdicts as `collides`, bit for bit. The default
    /// calls `collides` once per configuration.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::PlanarArm;
    /// use cspace_collision::{Circle, CollisionChecker, Exact, Obstacle, World};
    /// use nalgebra::Point2;
    /// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 0.5])?;
    /// let disc = Circle::new(Point2::new(0.0, 1.2), 0.1)?;
    /// let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
    /// let configs = [0.0, 0.0, 1.5707963267948966, 0.0, 3.0, 1.0];
    /// let mut out = [false; 3];
    /// exact.collides_batch(&configs, &mut out);
    /// assert_eq!(out, [false, true, false]);
    /// assert!(exact.batches());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    fn collides_batch(&self, configs: &[f64], out: &mut [bool]) {
        batch::scalar(configs, self.world().arm().dof(), out, |q| self.collides(q));
    }

    /// A rake along a straight line of configuration space: the configurations `a + tᵢ·d`
    /// (joint `j` of configuration `i` is `a[j] + t[i] * d[j]`, a product then a sum, unfused)
    /// checked in lane groups of [`LANES`] in `t`'s order, a last partial group padded with
    /// copies of its last configuration, until a group has a collision: that group's index
    /// `g` (the configurations `t[LANES·g..]`, at most `LANES` of them, of which one or more
    /// collide), or `None` when none does. `a` and `d` have the arm's joint count (entries
    /// past it are ignored; with fewer, nothing is checked and the answer is `None`, as
    /// `collides_batch` checks nothing of a configuration cut short). Every group's verdicts
    /// are those of
    /// [`collides`](Self::collides), bit for bit.
    ///
    /// The default writes each group's configurations row-major and calls
    /// [`collides_batch`](Self::collides_batch) on them, one call per group. [`Exact`]'s
    /// `f32`-filtered batches take the line itself: each lane group's angles computed in
    /// registers, joint by joint (no configurations written and gathered back), and one call
    /// for the whole line.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::PlanarArm;
    /// use cspace_collision::{Circle, CollisionChecker, Exact, Obstacle, World};
    /// use nalgebra::Point2;
    /// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 0.5])?;
    /// let disc = Circle::new(Point2::new(0.0, 1.2), 0.1)?;
    /// let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
    /// // From pointing right to pointing up: the disc is near the end.
    /// let (a, d) = ([0.0, 0.0], [1.5707963267948966, 0.0]);
    /// let t: Vec<f64> = (1..=16).map(|k| k as f64 / 16.0).collect();
    /// assert_eq!(exact.first_colliding_group_along(&a, &d, &t), Some(1));
    /// assert_eq!(exact.first_colliding_group_along(&a, &d, &t[..8]), None);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    fn first_colliding_group_along(&self, a: &[f64], d: &[f64], t: &[f64]) -> Option<usize> {
        let dof = self.world().arm().dof();
        if a.len() < dof || d.len() < dof {
            return None;
        }
        let mut first = None;
        batch::along_rows(
            &a[..dof],
            &d[..dof],
            t,
            |rows, out| self.collides_batch(rows, out),
            batch::stop_at_first_hit(&mut first),
        );
        first
    }

    /// Whether [`collides_batch`](Self::collides_batch) has a vectorized path for this
    /// world; `false` (the default) when it checks one configuration at a time. [`Exact`] and
    /// [`CircleTree`] have one for worlds of at most 32 discs (no polygons, no point sets),
    /// without self-collision, for arms of at most 16 links; every other world goes one at a
    /// time.
    fn batches(&self) -> bool {
        false
    }

    /// What [`link_clearances_into`](Self::link_clearances_into) computes. [`Clearances::None`]
    /// by default.
    fn clearances(&self) -> Clearances {
        Clearances::None
    }

    /// The clearance of every link at `q`, into `out` (one entry per link, at most
    /// `min(q.len(), out.len())` written): the distance (or a lower bound of it, see
    /// [`clearances`](Self::clearances)) from the link to the nearest obstacle or, with
    /// self-collision on, the nearest non-adjacent link; `0` in contact, `+∞` when there is
    /// nothing to touch. Certified motion takes its steps from these. The default, for checkers
    /// with [`Clearances::None`], writes `0` (a lower bound that certifies nothing).
    fn link_clearances_into(&self, q: &[f64], out: &mut [f64]) {
        let n = q.len().min(out.len());
        out[..n].fill(0.0);
    }
}

/// How far from the segment `[start, end]` (a link of `checker`'s arm) a contact that
/// `checker` reports can lie: the link radius plus the margin of its verdicts; `None` when its
/// verdicts promise nothing ([`Verdicts::Approximate`]) or the margin is not finite.
#[inline]
fn contact_reach<C: CollisionChecker + ?Sized>(
    checker: &C,
    start: Point2<f64>,
    end: Point2<f64>,
) -> Option<f64> {
    let radius = checker.world().arm().link_radius();
    let reach = match checker.verdicts() {
        Verdicts::Exact => radius,
        Verdicts::Conservative(m) => radius + m.for_link((end - start).norm()),
        Verdicts::Approximate => return None,
    };
    reach.is_finite().then_some(reach)
}

/// Calls `visit(o)` for every obstacle `o` that `checker` could report the segment
/// `[start, end]` touching (the broad phase's candidates within [`contact_reach`], every
/// obstacle without one) until it returns `true`; returns whether it did.
#[inline]
pub(crate) fn near_obstacles<C: CollisionChecker + ?Sized>(
    checker: &C,
    start: Point2<f64>,
    end: Point2<f64>,
    visit: impl FnMut(usize) -> bool,
) -> bool {
    let world = checker.world();
    match contact_reach(checker, start, end) {
        Some(reach) => world
            .broad_phase()
            .for_each_near_segment(start, end, reach, visit),
        None => (0..world.obstacles().len()).any(visit),
    }
}

/// [`CollisionChecker::link_contacts`] with `each`, by default: `each(o)` for every obstacle
/// `o` that [`link_hits`](CollisionChecker::link_hits) says the segment touches, among
/// [`near_obstacles`]; whether there was one.
#[inline]
pub(crate) fn each_contact<C: CollisionChecker + ?Sized>(
    checker: &C,
    start: Point2<f64>,
    end: Point2<f64>,
    each: &mut dyn FnMut(usize),
) -> bool {
    let mut any = false;
    near_obstacles(checker, start, end, |o| {
        if checker.link_hits(start, end, o) {
            each(o);
            any = true;
        }
        false
    });
    any
}

/// The back ends by name, for command lines and files, and the one factory that builds them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Backend {
    /// [`CircleTree`] at this depth.
    Tree {
        /// The tree's depth.
        depth: u32,
    },
    /// [`Exact`] (the default).
    #[default]
    Exact,
    /// [`Parry`].
    Parry,
}

impl Backend {
    /// Every back end, in the order they are reported (the tree at its default depth).
    pub const ALL: [Backend; 3] = [Backend::TREE, Backend::Exact, Backend::Parry];

    /// The circle tree at [`CircleTree::DEFAULT_DEPTH`].
    pub const TREE: Backend = Backend::Tree {
        depth: CircleTree::DEFAULT_DEPTH,
    };

    /// The back end's short name: `"tree"`, `"exact"` or `"parry"`.
    pub fn name(self) -> &'static str {
        match self {
            Backend::Tree { .. } => "tree",
            Backend::Exact => "exact",
            Backend::Parry => "parry",
        }
    }

    /// The same back end with the tree at `depth` (other back ends are unchanged).
    pub fn with_tree_depth(self, depth: u32) -> Self {
        match self {
            Backend::Tree { .. } => Backend::Tree { depth },
            other => other,
        }
    }

    /// Builds this back end over `world`.
    ///
    /// # Example
    /// ```
    /// use cspace_collision::{Backend, CollisionChecker, Verdicts};
    /// let world = cspace_collision::World::new(
    ///     cspace_arm::PlanarArm::new(nalgebra::Point2::new(0.0, 0.0), vec![1.0])?,
    ///     vec![],
    /// );
    /// let tree = "tree".parse::<Backend>()?.with_tree_depth(6).build(world);
    /// assert!(matches!(tree.verdicts(), Verdicts::Conservative(_)));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Panics
    /// For a tree whose depth is outside `1..=`[`CircleTree::MAX_DEPTH`] (depth counts levels
    /// from 1); [`try_build`](Self::try_build) returns that as an error.
    pub fn build(self, world: World) -> Box<dyn CollisionChecker> {
        match self {
            Backend::Tree { depth } => match CircleTree::new(world, depth) {
                Ok(tree) => Box::new(tree),
                Err(e) => panic!("Backend::build: {e} (Backend::try_build reports it instead)"),
            },
            Backend::Exact => Box::new(Exact::new(world)),
            Backend::Parry => Box::new(Parry::new(world)),
        }
    }
}

impl Backend {
    /// [`build`](Self::build), refusing a tree depth outside `1..=`[`CircleTree::MAX_DEPTH`].
    ///
    /// # Errors
    /// [`DepthError`] for such a depth.
    pub fn try_build(self, world: World) -> Result<Box<dyn CollisionChecker>, DepthError> {
        Ok(match self {
            Backend::Tree { depth } => Box::new(CircleTree::new(world, depth)?),
            other => other.build(world),
        })
    }
}

impl std::str::FromStr for Backend {
    type Err = String;
    /// `"tree"` (at the default depth), `"exact"` or `"parry"`.
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "tree" => Ok(Backend::TREE),
            "exact" => Ok(Backend::Exact),
            "parry" => Ok(Backend::Parry),
            other => Err(format!(
                "unknown collision back end `{other}`: expected tree, exact or parry"
            )),
        }
    }
}

impl std::fmt::Display for Backend {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod batch_tests;

/// The README's example, run as a doctest so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
