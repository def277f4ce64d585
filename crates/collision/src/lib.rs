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

pub mod convert;
mod exact;
pub mod geometry;
mod parry;
mod polygon;
mod shapes;
mod tree;
mod world;

pub use exact::{Exact, link_distance, link_hits};
pub use parry::Parry;
pub use polygon::Polygon;
pub use shapes::{Circle, ShapeError};
pub use tree::{CircleTree, DepthError, TreeCircle};
pub use world::{Obstacle, World};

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

/// A collision back end: decides whether the world's arm at a configuration touches an obstacle.
///
/// Configurations are slices of joint angles in the arm's convention, one per joint. A slice of
/// the wrong length is the caller's error: check it first with [`World::check_configuration`].
/// Back ends then place only as many links as there are angles.
pub trait CollisionChecker: Send + Sync {
    /// A short name: `"tree"`, `"exact"` or `"parry"`.
    fn name(&self) -> &'static str;

    /// The arm and obstacles this back end checks.
    fn world(&self) -> &World;

    /// Whether the link from `start` to `end` (with the arm's link radius) touches obstacle
    /// `obstacle`. The per link-obstacle primitive the others build on; the map sweep calls it
    /// directly to place an inner link once per row.
    fn link_hits(&self, start: Point2<f64>, end: Point2<f64>, obstacle: usize) -> bool;

    /// Whether the link from `start` to `end` touches any obstacle.
    fn link_collides(&self, start: Point2<f64>, end: Point2<f64>) -> bool {
        (0..self.world().obstacles().len()).any(|o| self.link_hits(start, end, o))
    }

    /// Whether configuration `q` collides. Stops at the first contact.
    fn collides(&self, q: &[f64]) -> bool;

    /// Every contact at `q` and, for exact back ends, the clearance.
    fn report(&self, q: &[f64]) -> CollisionReport;
}

/// The back ends by name, for command lines and files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Backend {
    /// [`CircleTree`] with its default depth.
    Tree,
    /// [`Exact`].
    Exact,
    /// [`Parry`].
    Parry,
}

impl Backend {
    /// Every back end, in the order they are reported.
    pub const ALL: [Backend; 3] = [Backend::Tree, Backend::Exact, Backend::Parry];

    /// The back end's short name.
    pub fn name(self) -> &'static str {
        match self {
            Backend::Tree => "tree",
            Backend::Exact => "exact",
            Backend::Parry => "parry",
        }
    }

    /// Builds this back end over `world` (the tree at [`CircleTree::DEFAULT_DEPTH`]).
    pub fn build(self, world: World) -> Box<dyn CollisionChecker> {
        match self {
            Backend::Tree => Box::new(CircleTree::with_default_depth(world)),
            Backend::Exact => Box::new(Exact::new(world)),
            Backend::Parry => Box::new(Parry::new(world)),
        }
    }
}

impl std::str::FromStr for Backend {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "tree" => Ok(Backend::Tree),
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
