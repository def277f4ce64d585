//! The exact back end's single checks through an `f32` prefilter: one configuration decided in
//! `f32` when it is far from contact, by the scalar `f64` path when it is near.
//!
//! The batch kernels' prefilter (`filter.rs`) takes eight configurations in `f32` lanes; a
//! planner's single checks (RRT-Connect's new ends, a query's start and goal) come one at a
//! time, where its lanes would be seven eighths padding. Here, for arms of at most four links
//! among a few discs (the seed scenes: two links, three discs), the four `f32` lanes of one SSE
//! register hold (link, disc) pairs instead: the sines and cosines of all links at once by
//! [`cspace_arm::sin_cos_f32_lanes`], the joints one link after another, then every disc
//! against every link, `4 / P` discs a step (`P` = 1, 2 or 4 lanes a disc, one per link, the
//! arm's links rounded up), by the same operations per pair as the batch prefilter's per lane:
//!
//! - the directions summed in `f64` (as the scalar path sums them), their sines and cosines by
//!   the same `f32` kernel, each joint `a + l · (cos, sin)` in `f32` from the base rounded to
//!   `f32`;
//! - the closed form of [`link_hits`](crate::link_hits) in `f32`: `g = (p − a) · v`,
//!   `t = g · (1/|v|²)` clamped to `[0, 1]` (`maxps` then `minps`), `d̃² = |a + v t − p|²`;
//! - a disc of reach `ρ` (disc radius plus link radius) **certainly touched** when
//!   `d̃² < (ρ − B)²`, **certainly free** when `d̃² > (ρ + B)²` (both thresholds rounded
//!   outwards to `f32`), undecided in between.
//!
//! `B` is the batch prefilter's bound for the world, taken from the
//! [`Filter`](crate::filter::Filter) built for it: its module docs prove that `d̃` is within
//! `B / 2` of the `f64` distance the scalar path computes for these operations (measured
//! below `B / 26`), whatever lane a pair sits in. A configuration touched by some link is a
//! collision; one every disc of every link is certainly free of is free; any other (within `B`
//! of contact somewhere and touched nowhere, or with an angle of magnitude
//! [`ANGLE_MAX`](crate::filter::ANGLE_MAX) or more, or not finite) is left to the scalar path.
//! So the verdicts are those of the scalar path bit for bit; the tests below check it on
//! random configurations, on configurations within a nanometre of contact, and at `±B/2` and
//! `±3B/2` of contact.
//!
//! Measured (callgrind, RRT-Connect on seed-relative, 200 solves): 290 instructions per
//! single check by the `f64` path, 204 through the prefilter. Built only where the batch
//! prefilter is (worlds of discs only, at most [`SMALL_DISCS_MAX`](crate::SMALL_DISCS_MAX),
//! links none shorter than `10^-4` of the scene's size), without self-collision (the
//! prefilter decides contacts with obstacles only), for at most four links and
//! [`MAX_STEPS`] steps of discs: longer arms and more discs keep the `f64` path, whose small
//! worlds test link 0 by a dot product per disc and the others four discs at a time.

use crate::filter::ANGLE_MAX;
use cspace_arm::{AngleConvention, PlanarArm};
use nalgebra::Point2;
use wide::f32x4;

/// Four discs of a link's table: centres and the squared thresholds of the certain contact
/// (`hit2`, `(ρ − B)²` rounded down, `−1` when `ρ ≤ B`) and of the certain miss (`free2`,
/// `(ρ + B)²` rounded up). Padding lanes have both `−1`: never touched, never near.
#[derive(Clone, Copy, Debug)]
struct Quad {
    x: f32x4,
    y: f32x4,
    hit2: f32x4,
    free2: f32x4,
}

/// The most steps of [`Single::decide`] (each four (link, disc) pairs) a world may take for
/// the prefilter to be built: up to 16 pairs, four discs for a two-link arm (at 290 against
/// 204 instructions with two steps, each step about 30, the prefilter stays the cheaper one
/// well past four).
pub(crate) const MAX_STEPS: usize = 4;

/// The single-configuration prefilter of a world (see the module docs).
#[derive(Clone, Debug)]
pub(crate) struct Single {
    base: (f32, f32),
    lengths: [f32; 4],
    dof: usize,
    relative: bool,
    /// The discs as [`Single::decide`] takes them: each in the `P` lanes of its pairs, `4 / P`
    /// a step, padding lanes never touched nor near.
    pairs: Box<[Quad]>,
}

/// `x` rounded to an `f32` not below it.
fn up(x: f64) -> f32 {
    let y = x as f32;
    if f64::from(y) < x { y.next_up() } else { y }
}

/// `x` rounded to an `f32` not above it.
fn down(x: f64) -> f32 {
    let y = x as f32;
    if f64::from(y) > x { y.next_down() } else { y }
}

/// The squared threshold of the certain contact with a disc of reach `r`: `(r − B)²` rounded
/// down, `−1` (never) when `r ≤ B`.
fn hit2(r: f64, bound: f64) -> f32 {
    if r > bound {
        down((r - bound).powi(2))
    } else {
        -1.0
    }
}

impl Single {
    /// The prefilter of `arm` among `discs` (centre, reach: disc radius plus link radius)
    /// with the batch prefilter's bound `bound` for the same world (`Filter::new` checked that
    /// it applies), or `None` for arms of more than four links or worlds of more than
    /// [`MAX_STEPS`] steps of discs.
    pub(crate) fn new(arm: &PlanarArm, discs: &[(Point2<f64>, f64)], bound: f64) -> Option<Self> {
        let dof = arm.dof();
        let lanes_per_disc = match dof {
            1 => 1,
            2 => 2,
            3 | 4 => 4,
            _ => return None,
        };
        let per_step = 4 / lanes_per_disc;
        if dof == 0 || discs.is_empty() || discs.len().div_ceil(per_step) > MAX_STEPS {
            return None;
        }
        let pairs = discs
            .chunks(per_step)
            .map(|chunk| {
                let lane = |f: &dyn Fn(&(Point2<f64>, f64)) -> f32, pad: f32| {
                    f32x4::new(std::array::from_fn(|j| {
                        chunk.get(j / lanes_per_disc).map_or(pad, f)
                    }))
                };
                Quad {
                    x: lane(&|d| d.0.x as f32, 0.0),
                    y: lane(&|d| d.0.y as f32, 0.0),
                    hit2: lane(&|&(_, r)| hit2(r, bound), -1.0),
                    free2: lane(&|&(_, r)| up((r + bound).powi(2)), -1.0),
                }
            })
            .collect();
        let mut lengths = [0.0; 4];
        for (l, &x) in lengths.iter_mut().zip(arm.links()) {
            *l = x as f32;
        }
        let base = arm.base();
        Some(Self {
            base: (base.x as f32, base.y as f32),
            lengths,
            dof,
            relative: arm.convention() == AngleConvention::Relative,
            pairs,
        })
    }

    /// The number of angles a configuration must have for [`decide`](Self::decide).
    #[inline]
    pub(crate) fn dof(&self) -> usize {
        self.dof
    }

    /// The verdict at `q` (exactly [`dof`](Self::dof) angles) where the prefilter can give
    /// it (`Some(true)` a collision, `Some(false)` none), `None` where the scalar path must.
    #[inline]
    pub(crate) fn decide(&self, q: &[f64]) -> Option<bool> {
        match self.dof {
            1 => self.decide_pairs::<1>(q),
            2 => self.decide_pairs::<2>(q),
            _ => self.decide_pairs::<4>(q),
        }
    }

    /// [`decide`](Self::decide) with `P` lanes a disc: lane `j` holds link `j mod P` (links
    /// past the arm's are padding, masked off) and disc `j / P` of the step's group.
    #[inline(always)]
    fn decide_pairs<const P: usize>(&self, q: &[f64]) -> Option<bool> {
        // The joint count at run time, not per copy: with `D` fixed the compiler saw the
        // unused lanes and computed the sines and cosines a lane at a time.
        let dof = self.dof.min(P);
        let q = q.get(..dof)?;
        let mut direction = [0.0f64; 4];
        let mut sum = 0.0;
        let mut in_range = true;
        for (d, &x) in direction.iter_mut().zip(q) {
            // `!(|x| < max)` is also true for a NaN.
            in_range &= x.abs() < ANGLE_MAX;
            sum = if self.relative { sum + x } else { x };
            *d = sum;
        }
        if !in_range {
            return None;
        }
        // All four lanes kept (`black_box`): seeing the lanes past the arm's unused, the compiler
        // computed the others a lane at a time, twice the instructions of one step for four.
        let (s, c) = std::hint::black_box(cspace_arm::sin_cos_f32_lanes(direction));
        // The joints one link after another, as the batch prefilter places them.
        let mut x = [self.base.0; 5];
        let mut y = [self.base.1; 5];
        for k in 0..dof {
            let l = self.lengths[k];
            x[k + 1] = x[k] + c[k] * l;
            y[k + 1] = y[k] + s[k] * l;
        }
        // Lane `j`'s link `k = j mod P` from joint `k` to `k + 1`, a padding link (`k ≥ dof`)
        // a point at the last joint.
        let at = |v: &[f32; 5], end: usize| {
            f32x4::new(std::array::from_fn(|j| v[(j % P + end).min(dof)]))
        };
        let (ax, ay) = (at(&x, 0), at(&y, 0));
        let vx = at(&x, 1) - ax;
        let vy = at(&y, 1) - ay;
        let per = f32x4::ONE / (vx * vx + vy * vy);
        let (mut hit, mut near) = (f32x4::ZERO, f32x4::ZERO);
        for p in self.pairs.iter() {
            let g = (p.x - ax) * vx + (p.y - ay) * vy;
            // `maxps` then `minps`, as the batch prefilter clamps.
            let t = (g * per).fast_max(f32x4::ZERO).fast_min(f32x4::ONE);
            let cx = (ax + vx * t) - p.x;
            let cy = (ay + vy * t) - p.y;
            let d2 = cx * cx + cy * cy;
            hit |= d2.simd_lt(p.hit2);
            near |= d2.simd_le(p.free2);
        }
        let links: u32 = (0..4).map(|j| u32::from(j % P < dof) << j).sum();
        if hit.to_bitmask() & links != 0 {
            Some(true)
        } else if near.to_bitmask() & links != 0 {
            None
        } else {
            Some(false)
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::{Circle, CollisionChecker, Exact, Obstacle, World};
    use cspace_arm::{AngleConvention, PlanarArm};
    use nalgebra::{Point2, Vector2};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::PI;

    /// The seed scene's discs.
    const SEED: [((f64, f64), f64); 3] = [
        ((0.1913, 0.6968), 0.094),
        ((0.3439, 0.2629), 0.0619),
        ((0.8486, 0.5216), 0.1002),
    ];

    /// A world of `links` from `base` among `discs`, in `convention`, with link radius
    /// `radius`.
    fn world(
        base: Point2<f64>,
        links: Vec<f64>,
        discs: &[((f64, f64), f64)],
        convention: AngleConvention,
        radius: f64,
    ) -> World {
        let mut arm = PlanarArm::new(base, links)
            .expect("arm")
            .with_convention(convention);
        if radius > 0.0 {
            arm = arm.with_link_radius(radius).expect("radius");
        }
        let obstacles = discs
            .iter()
            .map(|&((x, y), r)| Obstacle::Circle(Circle::new(Point2::new(x, y), r).expect("disc")))
            .collect();
        World::new(arm, obstacles)
    }

    /// The seed scenes (both conventions), the same moved to coordinates near 1000, with a
    /// link radius, and random worlds of one to four links among one to eight discs.
    fn worlds() -> Vec<(String, World)> {
        let half = Point2::new(0.5, 0.5);
        let shifted: Vec<_> = SEED
            .iter()
            .map(|&((x, y), r)| ((x + 1000.0, y + 1000.0), r))
            .collect();
        let mut out = vec![
            (
                "seed".to_string(),
                world(
                    half,
                    vec![0.25, 0.25],
                    &SEED,
                    AngleConvention::Absolute,
                    0.0,
                ),
            ),
            (
                "seed-relative".to_string(),
                world(
                    half,
                    vec![0.25, 0.25],
                    &SEED,
                    AngleConvention::Relative,
                    0.0,
                ),
            ),
            (
                "seed at 1000".to_string(),
                world(
                    Point2::new(1000.5, 1000.5),
                    vec![0.25, 0.25],
                    &shifted,
                    AngleConvention::Relative,
                    0.0,
                ),
            ),
            (
                "seed, capsules".to_string(),
                world(
                    half,
                    vec![0.25, 0.25],
                    &SEED,
                    AngleConvention::Relative,
                    0.02,
                ),
            ),
        ];
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for i in 0..12 {
            let dof = 1 + i % 4;
            let base = Point2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            let links: Vec<f64> = (0..dof).map(|_| rng.random_range(0.05..0.5)).collect();
            let reach: f64 = links.iter().sum();
            let most = [16, 8, 4, 4][dof - 1];
            let discs: Vec<_> = (0..rng.random_range(1..=most))
                .map(|_| {
                    let (r, a) = (
                        rng.random_range(0.3..1.2) * reach,
                        rng.random_range(0.0..2.0 * PI),
                    );
                    let c = base + Vector2::new(a.cos(), a.sin()) * r;
                    ((c.x, c.y), rng.random_range(0.01..0.2))
                })
                .collect();
            let convention = if i % 2 == 0 {
                AngleConvention::Relative
            } else {
                AngleConvention::Absolute
            };
            let radius = if i % 3 == 0 { 0.01 } else { 0.0 };
            out.push((
                format!("random {i}"),
                world(base, links, &discs, convention, radius),
            ));
        }
        out
    }

    /// The smallest signed distance `d − ρ` over the (link, disc) pairs of `q`, in `f64`.
    fn signed_clearance(world: &World, q: &[f64]) -> f64 {
        let arm = world.arm();
        let mut best = f64::INFINITY;
        for link in arm.link_poses(q) {
            for o in world.obstacles() {
                if let Obstacle::Circle(c) = o {
                    let d2 = crate::geometry::segment_point_distance_squared(
                        link.start, link.end, c.center,
                    );
                    best = best.min(d2.sqrt() - c.radius - arm.link_radius());
                }
            }
        }
        best
    }

    /// Random configurations, a few with huge or non-finite angles, and pairs on the contact
    /// boundary (a bisection of the `f64` verdict between a free and a colliding
    /// configuration down to 1e-15 of the segment, both sides).
    fn configs(exact: &Exact, count: usize, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
        let dof = exact.world().arm().dof();
        let random = |rng: &mut ChaCha8Rng| -> Vec<f64> {
            (0..dof)
                .map(|_| rng.random_range(-2.0 * PI..2.0 * PI))
                .collect()
        };
        let mut out = Vec::new();
        let mut tries = 0;
        while out.len() < count {
            tries += 1;
            let roll = rng.random_range(0..100);
            let a = random(rng);
            if roll < 3 {
                let mut q = a;
                q[rng.random_range(0..dof)] = [1.0e4, -3.0e9, f64::NAN, f64::INFINITY][roll];
                out.push(q);
                continue;
            }
            if roll < 40 || tries > 20 * count {
                out.push(a);
                continue;
            }
            let b = random(rng);
            let at =
                |t: f64| -> Vec<f64> { a.iter().zip(&b).map(|(x, y)| x + t * (y - x)).collect() };
            let ha = exact.collides_f64(&a);
            if ha == exact.collides_f64(&b) {
                continue;
            }
            let (mut lo, mut hi) = (0.0f64, 1.0f64);
            while hi - lo > 1e-15 {
                let m = 0.5 * (lo + hi);
                if exact.collides_f64(&at(m)) == ha {
                    lo = m;
                } else {
                    hi = m;
                }
            }
            out.push(at(lo));
            out.push(at(hi));
        }
        out
    }

    /// `collides` (through the prefilter) gives the `f64` path's verdict on random and
    /// near-contact configurations (many within a nanometre of contact), and the prefilter
    /// decides most of the random ones and leaves the near-contact ones.
    #[test]
    fn the_prefiltered_check_is_the_f64_check_near_contact_too() {
        let mut rng = ChaCha8Rng::seed_from_u64(23);
        let (mut near, mut decided, mut total) = (0, 0, 0);
        for (name, world) in worlds() {
            let exact = Exact::new(world.clone());
            let single = exact.single().expect("the prefilter applies");
            for q in configs(&exact, 4_000, &mut rng) {
                let f64_verdict = exact.collides_f64(&q);
                assert_eq!(exact.collides(&q), f64_verdict, "{name}: {q:?}");
                if let Some(v) = single.decide(&q) {
                    assert_eq!(v, f64_verdict, "{name}: {q:?}");
                    decided += 1;
                }
                total += 1;
                let c = signed_clearance(&world, &q);
                if !f64_verdict && c.is_finite() && c < 1e-9 {
                    near += 1;
                }
            }
        }
        assert!(near > 5_000, "{near} within 1e-9 m of contact");
        assert!(decided > total / 3, "{decided} of {total} decided");
    }

    /// Configurations placed within the band `(−B, B)` of contact (at `±B/2`) are left to the
    /// `f64` path; those beyond it (at `±3B/2`) are decided, as the `f64` path decides them.
    #[test]
    fn the_prefilter_leaves_the_band_to_f64() {
        let mut rng = ChaCha8Rng::seed_from_u64(31);
        let (mut inside, mut outside) = (0, 0);
        for (name, world) in worlds() {
            let exact = Exact::new(world.clone());
            let single = exact.single().expect("the prefilter applies");
            let bound = exact
                .f32_filter_bound()
                .expect("the batch prefilter applies");
            let dof = world.arm().dof();
            let (mut placed, mut tries) = (0, 0);
            while placed < 25 && tries < 20_000 {
                tries += 1;
                let a: Vec<f64> = (0..dof).map(|_| rng.random_range(-PI..PI)).collect();
                let b: Vec<f64> = (0..dof).map(|_| rng.random_range(-PI..PI)).collect();
                if signed_clearance(&world, &a) < 2.0 * bound
                    || signed_clearance(&world, &b) > -2.0 * bound
                {
                    continue;
                }
                placed += 1;
                let at = |t: f64| -> Vec<f64> {
                    a.iter().zip(&b).map(|(x, y)| x + t * (y - x)).collect()
                };
                for k in [0.5, -0.5, 1.5, -1.5] {
                    let target = k * bound;
                    let (mut lo, mut hi) = (0.0f64, 1.0f64);
                    for _ in 0..80 {
                        let m = 0.5 * (lo + hi);
                        if signed_clearance(&world, &at(m)) > target {
                            lo = m;
                        } else {
                            hi = m;
                        }
                    }
                    let q = at(lo);
                    let c = signed_clearance(&world, &q);
                    assert!((c - target).abs() < bound / 100.0, "{name}: {c:e}");
                    let verdict = single.decide(&q);
                    if k.abs() < 1.0 {
                        assert_eq!(verdict, None, "{name}: {q:?} at {k} B decided");
                        inside += 1;
                    } else {
                        assert_eq!(verdict, Some(k < 0.0), "{name}: {q:?} at {k} B");
                        assert_eq!(exact.collides_f64(&q), k < 0.0);
                        outside += 1;
                    }
                    assert_eq!(exact.collides(&q), exact.collides_f64(&q));
                }
            }
        }
        assert!(inside > 300 && outside > 300, "{inside} {outside}");
    }

    /// Where the prefilter is built: short arms among few discs, without self-collision; not
    /// for longer arms, more discs, or without the batch prefilter.
    #[test]
    fn the_prefilter_is_built_for_short_arms_among_few_discs() {
        let half = Point2::new(0.5, 0.5);
        let seed = world(
            half,
            vec![0.25, 0.25],
            &SEED,
            AngleConvention::Relative,
            0.0,
        );
        assert!(Exact::new(seed.clone()).single().is_some());
        assert!(
            Exact::new(seed.clone())
                .without_f32_filter()
                .single()
                .is_none()
        );
        assert!(
            Exact::new(seed.with_self_collision(true))
                .single()
                .is_none()
        );
        let five = world(half, vec![0.1; 5], &SEED, AngleConvention::Relative, 0.0);
        assert!(Exact::new(five).single().is_none());
        let nine: Vec<_> = (0..9).map(|i| ((0.1 * i as f64, 0.9), 0.02)).collect();
        let many = world(
            half,
            vec![0.25, 0.25],
            &nine,
            AngleConvention::Relative,
            0.0,
        );
        assert!(Exact::new(many).single().is_none());
        let eight = &nine[..8];
        let two = world(
            half,
            vec![0.25, 0.25],
            eight,
            AngleConvention::Relative,
            0.0,
        );
        assert!(Exact::new(two).single().is_some());
    }
}
