//! The broad phase: which obstacles a link can touch, without testing every obstacle.
//!
//! [`BroadPhase`] is built once per [`World`](crate::World) over the obstacles' bounding boxes and
//! shared by every back end (the circle tree, the exact back end and parry): each asks it for
//! the obstacles near a link's swept shape and runs its own narrow test on those alone.
//!
//! - Above [`BroadPhase::FLAT_MAX`] obstacles it is a bounding-volume hierarchy of this crate
//!   (median splits, leaves of up to 4 obstacles; why not parry's `Bvh`: a check on these
//!   queries is 1.4× faster with it, see `hierarchy.rs`). A link queries it by its own shape,
//!   the segment grown by a radius (the capsule, or for the circle tree the capsule grown by the
//!   tree's margin), against node boxes with the three separating axes of a segment and a box
//!   (x, y and the segment's normal), not only by the link's bounding box: a long diagonal link's
//!   box covers a large area that the link itself does not. A verdict stops at the first contact;
//!   distances are searched nearest box first, pruning every box whose lower bound is no better
//!   than the best distance so far.
//! - Above [`BroadPhase::GRID_MIN`] obstacles, verdict queries (which obstacles may touch a
//!   link) go to a uniform grid of about two obstacles per cell instead (`grid.rs`): a link that
//!   touches nothing costs the rows of cells along it rather than the hierarchy's nodes along
//!   its strip and their ancestors. Distance queries stay with the hierarchy.
//! - The arm's first link turns about the base, so its candidates depend on its direction
//!   alone: [`BroadPhase::pivot_table`] builds, for a link length and a reach, the interval of
//!   directions in which the link can touch each obstacle, bucketed by direction
//!   ([`PivotTable`], `pivot.rs`). A lookup reads one bucket (about one interval beside the
//!   candidates it returns), where the grid costs the rows along the link (√n of them). The
//!   exact and circle-tree back ends keep one each for their first link; parry, the oracle the
//!   others are checked against, stays on the grid.
//! - At [`FLAT_MAX`](BroadPhase::FLAT_MAX) obstacles or fewer, walking a hierarchy costs more than
//!   the tests it saves (a disc test is one closed-form distance, as cheap as a box test), so the
//!   obstacles are kept in a flat list sorted by their distance from the arm's base, and a link
//!   tests the prefix its far end can reach.
//!
//! Every test here is conservative: boxes and reaches are grown by a hair (`1e-9` m, scaled
//! with the scene's size) so that rounding never drops an obstacle a narrow test would find.
//! The answers of the back ends are therefore the same as testing every obstacle.
//!
//! # Example
//! ```
//! use cspace_collision::{BroadPhase, Circle, Obstacle};
//! use nalgebra::Point2;
//!
//! let discs: Vec<Obstacle> = (0..100)
//!     .map(|k| {
//!         let c = Point2::new(0.01 * k as f64, 0.5);
//!         Obstacle::Circle(Circle::new(c, 0.004).unwrap())
//!     })
//!     .collect();
//! let broad = BroadPhase::new(Point2::origin(), &discs);
//! assert!(broad.uses_hierarchy());
//! // A vertical segment at x = 0.3 crosses disc 30's box only; grown by 0.01 m it reaches
//! // the boxes of discs 29 and 31 too.
//! let (a, b) = (Point2::new(0.3, 0.0), Point2::new(0.3, 1.0));
//! for (radius, expected) in [(0.0, vec![30]), (0.01, vec![29, 30, 31])] {
//!     let mut near = Vec::new();
//!     broad.for_each_near_segment(a, b, radius, |o| {
//!         near.push(o);
//!         false
//!     });
//!     near.sort();
//!     assert_eq!(near, expected);
//! }
//! // The nearest disc to a point-like segment at (0.5, 0.4): disc 50, 0.1 - 0.004 away.
//! let p = Point2::new(0.5, 0.4);
//! let d = broad.nearest_to_segment(p, p, 0.0, |o, _| {
//!     let Obstacle::Circle(c) = &discs[o] else { unreachable!() };
//!     (c.center - p).norm() - c.radius
//! });
//! assert!((d - 0.096).abs() < 1e-12);
//! ```

use crate::Obstacle;
use crate::grid::Grid;
use crate::hierarchy::{CBox, Hierarchy, Segment};
use crate::pivot::PivotTable;
use nalgebra::{Point2, Vector2};

/// The broad phase over a world's obstacles (how it works: the notes atop `broad.rs`).
#[derive(Clone)]
pub struct BroadPhase {
    /// The base the flat list is sorted from.
    base: Point2<f64>,
    /// Per obstacle: its box (`min`, `max`), grown by `eps`.
    boxes: Vec<(Point2<f64>, Point2<f64>)>,
    /// Flat mode: `(gap, obstacle)` sorted by gap, the distance from the base to the obstacle's
    /// bounding circle less a hair (a lower bound of the distance from the base to the
    /// obstacle).
    by_gap: Vec<(f64, u32)>,
    /// The hierarchy, above `FLAT_MAX` obstacles.
    bvh: Option<Hierarchy>,
    /// The grid for verdict queries, above `GRID_MIN` obstacles.
    grid: Option<Grid>,
    /// Per obstacle: its bounding circle (centre, radius), for [`pivot_table`](Self::pivot_table).
    circles: Vec<(Point2<f64>, f64)>,
    /// The hair every test is grown by.
    eps: f64,
}

impl std::fmt::Debug for BroadPhase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BroadPhase")
            .field("obstacles", &self.boxes.len())
            .field("hierarchy", &self.bvh.is_some())
            .field("grid", &self.grid.is_some())
            .finish()
    }
}

impl BroadPhase {
    /// At most this many obstacles are kept as a flat list rather than a hierarchy.
    pub const FLAT_MAX: usize = 16;

    /// Above this many obstacles, verdict queries use a uniform grid rather than the hierarchy
    /// (distance queries keep the hierarchy).
    pub const GRID_MIN: usize = 64;

    /// The broad phase over `obstacles` for an arm based at `base`.
    pub fn new(base: Point2<f64>, obstacles: &[Obstacle]) -> Self {
        let boxes_raw: Vec<(Point2<f64>, Point2<f64>)> =
            obstacles.iter().map(Obstacle::bounding_box).collect();
        let scale = boxes_raw
            .iter()
            .flat_map(|(lo, hi)| [lo.x, lo.y, hi.x, hi.y])
            .chain([base.x, base.y])
            .fold(1.0f64, |m, v| m.max(v.abs()));
        let eps = 1e-9 * scale;
        let grow = Vector2::new(eps, eps);
        let boxes: Vec<_> = boxes_raw
            .iter()
            .map(|&(lo, hi)| (lo - grow, hi + grow))
            .collect();
        let circles: Vec<(Point2<f64>, f64)> =
            obstacles.iter().map(Obstacle::bounding_circle).collect();
        let mut by_gap: Vec<(f64, u32)> = circles
            .iter()
            .enumerate()
            .map(|(o, &(c, r))| ((c - base).norm() - r - eps, o as u32))
            .collect();
        by_gap.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let cboxes: Vec<CBox> = boxes
            .iter()
            .map(|&(lo, hi)| CBox::from_corners(lo, hi))
            .collect();
        let bvh = if obstacles.len() > Self::FLAT_MAX {
            Hierarchy::new(&cboxes)
        } else {
            None
        };
        let grid = if obstacles.len() > Self::GRID_MIN {
            Grid::new(&cboxes)
        } else {
            None
        };
        Self {
            base,
            boxes,
            by_gap,
            bvh,
            grid,
            circles,
            eps,
        }
    }

    /// How many obstacles.
    pub fn len(&self) -> usize {
        self.boxes.len()
    }

    /// Whether there are no obstacles.
    pub fn is_empty(&self) -> bool {
        self.boxes.is_empty()
    }

    /// Whether the obstacles are in a hierarchy (more than [`FLAT_MAX`](Self::FLAT_MAX)) rather
    /// than a flat list.
    pub fn uses_hierarchy(&self) -> bool {
        self.bvh.is_some()
    }

    /// Box of obstacle `o` (grown by the broad phase's hair).
    pub fn bounding_box(&self, o: usize) -> (Point2<f64>, Point2<f64>) {
        self.boxes[o]
    }

    /// Calls `visit(o)` for every obstacle `o` that the segment `[a, b]` grown by `radius` may
    /// touch, until `visit` returns `true`; returns whether it did. Every obstacle that touches
    /// the grown segment is visited (some that do not may be too), each at most once, in no
    /// particular order.
    #[inline]
    pub fn for_each_near_segment(
        &self,
        a: Point2<f64>,
        b: Point2<f64>,
        radius: f64,
        mut visit: impl FnMut(usize) -> bool,
    ) -> bool {
        let reach = radius + self.eps;
        if let Some(grid) = &self.grid {
            return grid.near_segment(a, b, reach, visit);
        }
        match &self.bvh {
            None => {
                // A segment's farthest point from the base is one of its ends: an obstacle at
                // `gap` from the base is out of reach when `gap − reach > |end − base|`
                // (compared squared, without a square root).
                let far2 = (a - self.base)
                    .norm_squared()
                    .max((b - self.base).norm_squared());
                for &(gap, o) in &self.by_gap {
                    let t = gap - reach;
                    if t > 0.0 && t * t > far2 {
                        break;
                    }
                    if visit(o as usize) {
                        return true;
                    }
                }
                false
            }
            Some(bvh) => bvh.near_segment(&Segment::new(a, b), reach, visit),
        }
    }

    /// The table of the obstacles a link of length at most `length` turning about the base can
    /// touch, grown by `radius`, by the link's direction (see [`PivotTable`]): for the first link
    /// of an arm based at the broad phase's base, whose candidates it finds in one lookup rather
    /// than along the link's cells. `O(n)` to build, and it holds at most about four copies of
    /// an interval per obstacle within reach.
    ///
    /// # Example
    /// ```
    /// use cspace_collision::{BroadPhase, Circle, Obstacle};
    /// use nalgebra::Point2;
    ///
    /// // Discs on a ring of radius 0.4 about the base, 5° apart.
    /// let discs: Vec<Obstacle> = (0..72)
    ///     .map(|k| {
    ///         let a = (5.0 * k as f64).to_radians();
    ///         let c = Point2::new(0.4 * a.cos(), 0.4 * a.sin());
    ///         Obstacle::Circle(Circle::new(c, 0.01).unwrap())
    ///     })
    ///     .collect();
    /// let broad = BroadPhase::new(Point2::origin(), &discs);
    /// let table = broad.pivot_table(0.5, 0.0);
    /// let near = |deg: f64| {
    ///     let (s, c) = deg.to_radians().sin_cos();
    ///     let mut found = Vec::new();
    ///     table.for_each_near(Point2::new(0.5 * c, 0.5 * s), |o| {
    ///         found.push(o);
    ///         false
    ///     });
    ///     found
    /// };
    /// assert_eq!(near(10.0), vec![2]); // straight through disc 2
    /// assert!(near(12.5).is_empty()); // between discs 2 and 3
    /// // A link too short to reach the ring touches nothing.
    /// assert!(!broad.pivot_table(0.3, 0.0).for_each_near(Point2::new(0.3, 0.0), |_| true));
    /// ```
    pub fn pivot_table(&self, length: f64, radius: f64) -> PivotTable {
        // Grown by the hair like every other test, the length too (a link's computed end is
        // `length` away only up to rounding).
        let length = length * (1.0 + 1e-12) + self.eps;
        PivotTable::new(self.base, &self.circles, length, radius + self.eps)
    }

    /// Every obstacle whose box comes within `radius` of `center`, into `out` (cleared first),
    /// in increasing index order: the candidates of anything that stays within `radius` of
    /// `center`, such as a last link turning about its joint.
    pub fn near_disc(&self, center: Point2<f64>, radius: f64, out: &mut Vec<usize>) {
        out.clear();
        let r = radius + self.eps;
        let r2 = r * r;
        let box_d2 = |lo: Point2<f64>, hi: Point2<f64>| {
            let dx = (lo.x - center.x).max(center.x - hi.x).max(0.0);
            let dy = (lo.y - center.y).max(center.y - hi.y).max(0.0);
            dx * dx + dy * dy
        };
        match &self.bvh {
            None => out.extend(
                self.boxes
                    .iter()
                    .enumerate()
                    .filter(|(_, (lo, hi))| box_d2(*lo, *hi) <= r2)
                    .map(|(o, _)| o),
            ),
            Some(bvh) => {
                bvh.near_point(center, r2, out);
                out.sort_unstable();
            }
        }
    }

    /// The smallest `distance(o, best)` over every obstacle `o`, where `distance` is the distance
    /// from the segment `[a, b]` grown by `radius` to obstacle `o` (`best` is the smallest found
    /// so far; `distance` may return anything `≥ best` when it can tell the obstacle is no
    /// nearer). Obstacles are visited nearest box first and a box is skipped when its lower
    /// bound is no better than the best so far, so far obstacles are never measured. `+∞` with
    /// no obstacles.
    #[inline]
    pub fn nearest_to_segment(
        &self,
        a: Point2<f64>,
        b: Point2<f64>,
        radius: f64,
        mut distance: impl FnMut(usize, f64) -> f64,
    ) -> f64 {
        let slack = radius + self.eps;
        match &self.bvh {
            None => {
                // `|p − base| ≤ far` for every point p of the segment, so an obstacle at `gap`
                // from the base is at least `gap − far − radius` from the grown segment.
                let far = (a - self.base)
                    .norm_squared()
                    .max((b - self.base).norm_squared())
                    .sqrt()
                    + slack;
                let mut best = f64::INFINITY;
                for &(gap, o) in &self.by_gap {
                    if gap - far >= best {
                        break;
                    }
                    best = best.min(distance(o as usize, best));
                }
                best
            }
            Some(bvh) => bvh.nearest(&Segment::new(a, b), slack, distance),
        }
    }
}
