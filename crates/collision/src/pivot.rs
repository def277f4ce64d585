//! The obstacles that the arm's first link can touch, looked up by the link's direction.
//!
//! Why: every other link moves its pivot with the joints before it, but the first link turns
//! about the fixed base. Whether it can touch an obstacle therefore depends on one number, its
//! direction, and each obstacle within its reach is touched over one interval of directions.
//! A [`PivotTable`] holds those intervals, bucketed by direction, so that ruling out every
//! obstacle near the first link costs one bucket instead of the cells along the link, whose
//! number grows with the square root of the obstacle count. A bucket holds about `1 + 4k/3`
//! intervals, `k` the mean number of intervals that contain a direction: the candidates a
//! lookup must return anyway (about 0.1 for the exact back end among 10 000 small discs).
//!
//! Directions are measured by the *diamond angle* of the link vector `(x, y)`: `y / (x + y)`
//! in the first quadrant, continued to `[0, 4)` around the circle (see [`diamond`]). It grows
//! with the true angle, so an interval of angles is an interval of diamond angles, and it costs
//! one division, computed from the same link end the narrow tests use (no `atan2`, and no
//! reduction of the joint angle modulo 2π).
//!
//! Each obstacle is taken by its bounding circle, grown by the query's reach: the interval is
//! that of the disc, `asin(ρ / d)` either side of the centre's direction when the foot of the
//! centre can lie on the link, else the law of cosines at the link's far end. Intervals are
//! widened by [`ANGLE_HAIR`] against the rounding of `asin`/`acos` and of the diamond angle, and
//! the reach by the broad phase's hair, so the table never drops an obstacle that a narrow test
//! would find; it may report an obstacle (a polygon's corner of its bounding circle) that the
//! narrow test then rejects.
//!
//! Buckets: an interval is copied into every bucket it overlaps. With `s` intervals of total
//! width `W` (diamond units) and `B` buckets that is about `s + W·B/4` copies, so `B` is the
//! smaller of `s` and `12·s / W`: at most about four copies per interval however wide the
//! intervals are (a back end with a wide reach, such as the circle tree's margin among many
//! discs, gets fewer and fuller buckets, not a table quadratic in the obstacle count).

use nalgebra::Point2;
use std::f64::consts::PI;

/// Added to every interval's half-width, in radians: above the rounding of `acos` near ±1
/// (about `√(2 · 2⁻⁵²)` ≈ 2e-8 at worst) and of the diamond angle (a few `1e-16`), and far below
/// what changes the candidates (1e-7 m at a 1 m link).
pub(crate) const ANGLE_HAIR: f64 = 1e-7;

/// Most buckets.
const MAX_BUCKETS: usize = 1 << 22;

/// The diamond angle of the vector `(x, y)`: in `[0, 4]`, `0` along `+x`, `1` along `+y`, `2`
/// along `−x`, `3` along `−y`, increasing with the angle (`4` only by rounding, just below a
/// full turn). NaN for the zero vector.
#[inline]
pub(crate) fn diamond(x: f64, y: f64) -> f64 {
    if y >= 0.0 {
        if x >= 0.0 {
            y / (x + y)
        } else {
            1.0 - x / (y - x)
        }
    } else if x < 0.0 {
        2.0 - y / (-x - y)
    } else {
        3.0 + x / (x - y)
    }
}

/// One interval of diamond angles and its obstacle.
#[derive(Clone, Copy, Debug)]
struct Interval {
    lo: f64,
    hi: f64,
    obstacle: u32,
}

/// The obstacles a link turning about a fixed pivot can touch, by the link's direction (see
/// the module docs). Built by [`BroadPhase::pivot_table`](crate::BroadPhase::pivot_table) for
/// the arm's base, a link length and a reach.
#[derive(Clone, Debug)]
pub struct PivotTable {
    pivot: Point2<f64>,
    /// Buckets per diamond unit (`buckets / 4`).
    per_unit: f64,
    /// Bucket `k` holds `intervals[starts[k]..starts[k + 1]]`.
    starts: Vec<usize>,
    intervals: Vec<Interval>,
    /// Every obstacle in the table, once each, for a link whose direction is undefined.
    all: Vec<u32>,
}

impl PivotTable {
    /// The table for a link of length at most `length` turning about `pivot`, against the
    /// obstacles given by their bounding circles (`circles[o]` is obstacle `o`'s centre and
    /// radius), each grown by `reach` (a negative or NaN reach counts as 0).
    pub(crate) fn new(
        pivot: Point2<f64>,
        circles: &[(Point2<f64>, f64)],
        length: f64,
        reach: f64,
    ) -> Self {
        let reach = reach.max(0.0);
        let mut spans: Vec<Interval> = Vec::new();
        let mut all = Vec::new();
        for (o, &(c, r)) in circles.iter().enumerate() {
            let obstacle = o as u32;
            let rho = r + reach;
            let w = c - pivot;
            let d = w.norm();
            if d - rho > length {
                // Out of reach of every direction.
                continue;
            }
            all.push(obstacle);
            // Half-width of the directions that come within `rho` of the centre.
            let half = if d <= rho {
                PI
            } else if d * d - rho * rho <= length * length {
                (rho / d).asin()
            } else {
                let cos = (length * length + d * d - rho * rho) / (2.0 * length * d);
                cos.clamp(-1.0, 1.0).acos()
            } + ANGLE_HAIR;
            if half.is_nan() || half >= PI / 2.0 {
                // Half the circle or more (a NaN length or radius too: never drop what a
                // narrow test might find): every direction.
                spans.push(Interval {
                    lo: 0.0,
                    hi: 4.0,
                    obstacle,
                });
                continue;
            }
            let at = w.y.atan2(w.x);
            let (s0, c0) = (at - half).sin_cos();
            let (s1, c1) = (at + half).sin_cos();
            let (lo, hi) = (diamond(c0, s0), diamond(c1, s1));
            if lo <= hi {
                spans.push(Interval { lo, hi, obstacle });
            } else {
                // Through the direction +x: the two ends of the diamond range (a direction lies
                // in at most one of them, as `hi < lo`).
                spans.push(Interval {
                    lo,
                    hi: 4.0,
                    obstacle,
                });
                spans.push(Interval {
                    lo: 0.0,
                    hi,
                    obstacle,
                });
            }
        }
        let width: f64 = spans.iter().map(|i| i.hi - i.lo).sum();
        let by_width = 12.0 * spans.len() as f64 / width.max(f64::MIN_POSITIVE);
        let buckets = (spans.len() as f64)
            .min(by_width)
            .clamp(16.0, MAX_BUCKETS as f64) as usize;
        let per_unit = buckets as f64 / 4.0;
        let bucket = |v: f64| ((v * per_unit).max(0.0) as usize).min(buckets - 1);
        let mut starts = vec![0usize; buckets + 1];
        for i in &spans {
            for k in bucket(i.lo)..=bucket(i.hi) {
                starts[k + 1] += 1;
            }
        }
        for k in 1..starts.len() {
            starts[k] += starts[k - 1];
        }
        let mut fill = starts.clone();
        let empty = Interval {
            lo: 0.0,
            hi: 0.0,
            obstacle: 0,
        };
        let mut intervals = vec![empty; starts[buckets]];
        for i in &spans {
            for k in bucket(i.lo)..=bucket(i.hi) {
                intervals[fill[k]] = *i;
                fill[k] += 1;
            }
        }
        Self {
            pivot,
            per_unit,
            starts,
            intervals,
            all,
        }
    }

    /// Calls `visit(o)` for every obstacle `o` that the link from the pivot to `end` (at most
    /// the table's `length` long) grown by the table's reach may touch, until `visit` returns
    /// `true`; returns whether it did. Each obstacle is visited at most once.
    #[inline]
    pub fn for_each_near(&self, end: Point2<f64>, mut visit: impl FnMut(usize) -> bool) -> bool {
        let v = end - self.pivot;
        let p = diamond(v.x, v.y);
        if p.is_nan() {
            // No direction (a link of length 0, or NaN): everything within reach.
            return self.all.iter().any(|&o| visit(o as usize));
        }
        let k = ((p * self.per_unit) as usize).min(self.starts.len() - 2);
        for i in &self.intervals[self.starts[k]..self.starts[k + 1]] {
            if i.lo <= p && p <= i.hi && visit(i.obstacle as usize) {
                return true;
            }
        }
        false
    }

    /// How many interval copies the buckets hold (for tests of the table's size).
    #[cfg(test)]
    fn copies(&self) -> usize {
        self.intervals.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::segment_point_distance_squared;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::TAU;

    /// What the table visits for the link from the pivot to `end`, sorted, checking that no
    /// obstacle comes twice.
    fn visited(table: &PivotTable, end: Point2<f64>) -> Vec<usize> {
        let mut seen = Vec::new();
        assert!(!table.for_each_near(end, |o| {
            seen.push(o);
            false
        }));
        let len = seen.len();
        seen.sort_unstable();
        seen.dedup();
        assert_eq!(len, seen.len(), "an obstacle was visited twice");
        seen
    }

    /// The distance from the segment `[pivot, end]` to the circle `(c, r)` (negative inside).
    fn gap(pivot: Point2<f64>, end: Point2<f64>, (c, r): (Point2<f64>, f64)) -> f64 {
        segment_point_distance_squared(pivot, end, c).sqrt() - r
    }

    #[test]
    fn diamond_angle_grows_with_the_angle_around_the_circle() {
        let mut last = -1.0;
        for k in 0..4000 {
            let (s, c) = (TAU * k as f64 / 4000.0).sin_cos();
            let p = diamond(c, s);
            assert!(p > last && p < 4.0, "{k}: {p} after {last}");
            last = p;
        }
        assert_eq!(diamond(1.0, 0.0), 0.0);
        assert_eq!(diamond(0.0, 2.0), 1.0);
        assert_eq!(diamond(-3.0, 0.0), 2.0);
        assert_eq!(diamond(0.0, -1.0), 3.0);
        assert!(diamond(0.0, 0.0).is_nan());
    }

    #[test]
    fn visits_every_obstacle_the_link_reaches_once_and_only_near_ones() {
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        let (mut near_total, mut extra) = (0usize, 0usize);
        for (n, big) in [(1, false), (40, false), (3000, false), (500, true)] {
            let pivot = Point2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            let circles: Vec<(Point2<f64>, f64)> = (0..n)
                .map(|_| {
                    let c = pivot
                        + nalgebra::Vector2::new(
                            rng.random_range(-1.2..1.2),
                            rng.random_range(-1.2..1.2),
                        );
                    let r = if big {
                        rng.random_range(0.0..0.5)
                    } else {
                        rng.random_range(0.0..0.01)
                    };
                    (c, r)
                })
                .collect();
            for (length, reach) in [(0.7, 0.0), (1.0, 0.02), (0.3, 0.2)] {
                let table = PivotTable::new(pivot, &circles, length, reach);
                for k in 0..2000 {
                    // Random directions, the axes and the directions either side of +x.
                    let angle = match k % 8 {
                        0 => (k / 8 % 4) as f64 * TAU / 4.0,
                        1 => -1e-12 * (k as f64),
                        2 => 1e-12 * (k as f64),
                        _ => rng.random_range(-10.0..10.0),
                    };
                    let (s, c) = angle.sin_cos();
                    // The full link, and a shorter one (the table holds for every length up to
                    // its own).
                    let l = if k % 5 == 0 { length * 0.5 } else { length };
                    let end = pivot + nalgebra::Vector2::new(c, s) * l;
                    let seen = visited(&table, end);
                    let near: Vec<usize> = (0..n)
                        .filter(|&o| gap(pivot, end, circles[o]) <= reach)
                        .collect();
                    for o in &near {
                        assert!(
                            seen.binary_search(o).is_ok(),
                            "n {n}, length {length}, reach {reach}, angle {angle}: missed {o}"
                        );
                    }
                    // Every visit is near the link at its full length (a shorter link is
                    // checked against the table's).
                    let full = pivot + nalgebra::Vector2::new(c, s) * length;
                    for &o in &seen {
                        assert!(gap(pivot, full, circles[o]) <= reach + 1e-6, "{o} is far");
                    }
                    near_total += near.len();
                    extra += seen.len() - near.len();
                }
            }
        }
        assert!(near_total > 5_000, "{near_total}");
        assert!(extra * 3 < near_total, "{extra} extra against {near_total}");
    }

    #[test]
    fn a_wide_reach_among_many_obstacles_keeps_the_table_small_and_complete() {
        // The circle tree's case: a reach (its margin) much wider than the gaps between discs,
        // so that every direction meets dozens of intervals.
        let mut rng = ChaCha8Rng::seed_from_u64(23);
        let pivot = Point2::origin();
        let circles: Vec<(Point2<f64>, f64)> = (0..20_000)
            .map(|_| {
                let c = Point2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
                (c, 2.5e-5)
            })
            .collect();
        let (length, reach) = (0.5, 0.03);
        let table = PivotTable::new(pivot, &circles, length, reach);
        assert!(
            table.copies() <= 5 * table.all.len() + 16,
            "{} copies of {} obstacles in reach",
            table.copies(),
            table.all.len()
        );
        let mut stabbed = 0;
        for k in 0..500 {
            let (s, c) = (TAU * k as f64 / 500.0 + 1e-3).sin_cos();
            let end = pivot + nalgebra::Vector2::new(c, s) * length;
            let seen = visited(&table, end);
            for o in (0..circles.len()).filter(|&o| gap(pivot, end, circles[o]) <= reach) {
                assert!(seen.binary_search(&o).is_ok(), "direction {k}: missed {o}");
            }
            stabbed += seen.len();
        }
        assert!(stabbed > 500 * 20, "{stabbed}");
    }

    #[test]
    fn obstacles_around_the_pivot_are_always_visited_and_far_ones_never() {
        let pivot = Point2::new(0.5, -0.25);
        let circles = [
            (pivot + nalgebra::Vector2::new(0.01, 0.0), 0.05), // holds the pivot
            (pivot + nalgebra::Vector2::new(0.2, 0.0), 0.15),  // about 97° across, through +x
            (pivot + nalgebra::Vector2::new(5.0, 0.0), 1.0),   // beyond reach
        ];
        let table = PivotTable::new(pivot, &circles, 1.0, 0.0);
        for k in 0..360 {
            let (s, c) = (k as f64).to_radians().sin_cos();
            let seen = visited(&table, pivot + nalgebra::Vector2::new(c, s));
            assert_eq!(seen.first(), Some(&0));
            assert_eq!(seen.contains(&1), !(49..=311).contains(&k), "at {k}°");
            assert!(!seen.contains(&2));
        }
        // No direction (a NaN end, or the pivot itself): everything within reach.
        assert_eq!(visited(&table, Point2::new(f64::NAN, 0.0)), vec![0, 1]);
        assert_eq!(visited(&table, pivot), vec![0, 1]);
        // Stops at the first obstacle the visitor accepts.
        let mut calls = 0;
        assert!(
            table.for_each_near(pivot + nalgebra::Vector2::new(1.0, 0.0), |_| {
                calls += 1;
                true
            })
        );
        assert_eq!(calls, 1);
    }
}
