//! A collision checker written outside the cspace crates, used for a C-space map, a discrete
//! plan and a certified plan.
//!
//! `Inflated` keeps every link a safety distance away from the discs of a scene: it reports a
//! contact whenever a link comes within `pad` metres of a disc. It states what it can do through
//! the `CollisionChecker` trait (conservative verdicts with `pad` as the margin; clearance lower
//! bounds: the distance to the nearest padded disc, which is less than the true distance), and
//! counts the link tests it answers. Nothing in cspace knows its name: maps and planners ask for those
//! capabilities.
//!
//! Run it with `cargo run --release --example custom_checker`; `cargo test` runs its tests.

use cspace::collision::geometry::{segment_point_distance_squared, segment_segment_distance};
use cspace::collision::{
    Circle, Clearances, CollisionChecker, Exact, Margin, Obstacle, Verdicts, World,
};
use cspace::map::{MapRequest, Progress, build_map};
use cspace::prm::{Algorithm, EdgeMode, Goal, PlanRequest, plan};
use cspace::scene::Scene;
use nalgebra::Point2;
use std::sync::atomic::{AtomicU64, Ordering};

/// Discs grown by a safety distance, with a call counter.
struct Inflated {
    world: World,
    discs: Vec<Circle>,
    pad: f64,
    link_tests: AtomicU64,
}

impl Inflated {
    /// The checker over `world` with `pad` metres of padding; `None` when the world has a
    /// polygon (this checker only knows discs).
    fn new(world: World, pad: f64) -> Option<Self> {
        let discs = world
            .obstacles()
            .iter()
            .map(|o| match o {
                Obstacle::Circle(c) => Some(*c),
                Obstacle::Polygon(_) | Obstacle::Points(_) => None,
            })
            .collect::<Option<Vec<_>>>()?;
        Some(Self {
            world,
            discs,
            pad,
            link_tests: AtomicU64::new(0),
        })
    }

    /// The distance from the capsule `[a, b]` to disc `o`, `0` in contact.
    fn distance(&self, a: Point2<f64>, b: Point2<f64>, o: usize) -> f64 {
        let disc = &self.discs[o];
        let r = self.world.arm().link_radius();
        (segment_point_distance_squared(a, b, disc.center).sqrt() - disc.radius - r).max(0.0)
    }
}

impl CollisionChecker for Inflated {
    fn name(&self) -> &'static str {
        "inflated"
    }

    fn world(&self) -> &World {
        &self.world
    }

    fn verdicts(&self) -> Verdicts {
        // Never misses a contact; reports one only within `pad` of the link.
        Verdicts::Conservative(Margin {
            per_length: 0.0,
            absolute: self.pad,
        })
    }

    fn link_hits(&self, a: Point2<f64>, b: Point2<f64>, o: usize) -> bool {
        self.link_tests.fetch_add(1, Ordering::Relaxed);
        self.distance(a, b, o) <= self.pad
    }

    fn links_touch(&self, a: (Point2<f64>, Point2<f64>), b: (Point2<f64>, Point2<f64>)) -> bool {
        let reach = 2.0 * self.world.arm().link_radius() + self.pad;
        segment_segment_distance(a.0, a.1, b.0, b.1) <= reach
    }

    fn clearances(&self) -> Clearances {
        // The distance to the padded discs: a lower bound of the true distance, so certified
        // motion may step by it, and a certified motion never enters the padding.
        Clearances::LowerBound
    }

    fn link_clearances_into(&self, q: &[f64], out: &mut [f64]) {
        let arm = self.world.arm();
        let n = q.len().min(out.len()).min(arm.dof());
        out[..n].fill(f64::INFINITY);
        for link in arm.link_poses(q).take(n) {
            for o in 0..self.discs.len() {
                let d = (self.distance(link.start, link.end, o) - self.pad).max(0.0);
                out[link.index] = out[link.index].min(d);
            }
        }
        if self.world.self_collision() {
            let reach = 2.0 * arm.link_radius() + self.pad;
            for a in arm.link_poses(q).take(n) {
                for b in arm.link_poses(q).take(n).skip(a.index + 2) {
                    let d = segment_segment_distance(a.start, a.end, b.start, b.end) - reach;
                    let d = d.max(0.0);
                    out[a.index] = out[a.index].min(d);
                    out[b.index] = out[b.index].min(d);
                }
            }
        }
    }
}

/// What the example found.
#[derive(Debug)]
pub struct Summary {
    /// Colliding cells of the padded map and of the exact map (same resolution).
    pub colliding_cells: (usize, usize),
    /// Waypoints of the discrete and of the certified path.
    pub waypoints: (usize, usize),
    /// Lengths of the two paths, radians.
    pub lengths: (f64, f64),
    /// The smallest exact clearance met along the certified path (sampled finely), metres.
    pub certified_min_clearance: f64,
    /// Link tests the checker answered.
    pub link_tests: u64,
}

/// Builds a map and plans twice with the padded checker on the seed scene.
pub fn run() -> Result<Summary, Box<dyn std::error::Error>> {
    let scene = Scene::seed();
    let world = scene.world();
    let query = scene.query.clone().ok_or("the seed scene has a query")?;
    let Goal::Config(goal) = &query.goal else {
        return Err("the seed scene's goal is a configuration".into());
    };
    let checker = Inflated::new(world.clone(), 0.02).ok_or("the seed scene has only discs")?;

    // A C-space map: the padded picture, one per-cell test each (the checker is conservative,
    // so the exact row-interval method does not apply).
    let request = MapRequest::new(256).progress(Progress::Hidden);
    let padded = build_map(&checker, &request)?;
    let exact = build_map(&Exact::new(world.clone()), &request)?;

    // A discrete plan and a certified plan, through the planning entry point.
    let goal = Goal::Config(goal.clone());
    let planning = |edges| {
        PlanRequest::new(Algorithm::Prm {
            samples: 400,
            k: 10,
        })
        .with_seed(3)
        .with_edges(edges)
    };
    let discrete = plan(
        &checker,
        &query.start,
        &goal,
        &planning(EdgeMode::discrete()),
    )?;
    let certified = plan(
        &checker,
        &query.start,
        &goal,
        &planning(EdgeMode::Certified),
    )?;

    // Check the certified path against the exact geometry, finely.
    let exact_checker = Exact::new(world.clone());
    let space = world.arm().joint_space();
    let mut min_clearance = f64::INFINITY;
    for w in certified.path.configs.windows(2) {
        let delta = space.difference(&w[0], &w[1]);
        for s in 0..=200 {
            let t = s as f64 / 200.0;
            let q: Vec<f64> = w[0].iter().zip(&delta).map(|(a, d)| a + t * d).collect();
            min_clearance = min_clearance.min(exact_checker.clearance(&q));
        }
    }
    Ok(Summary {
        colliding_cells: (padded.colliding_count(), exact.colliding_count()),
        waypoints: (discrete.path.configs.len(), certified.path.configs.len()),
        lengths: (discrete.path.length, certified.path.length),
        certified_min_clearance: min_clearance,
        link_tests: checker.link_tests.load(Ordering::Relaxed),
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let s = run()?;
    println!(
        "padded map: {} colliding cells of 256² (exact: {})",
        s.colliding_cells.0, s.colliding_cells.1
    );
    println!(
        "discrete plan: {} waypoints, {:.4} rad; certified plan: {} waypoints, {:.4} rad",
        s.waypoints.0, s.lengths.0, s.waypoints.1, s.lengths.1
    );
    println!(
        "certified path: smallest exact clearance {:.4} m; the checker answered {} link tests",
        s.certified_min_clearance, s.link_tests
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn custom_checker_maps_and_plans_both_ways() {
        let s = super::run().expect("the example runs");
        // The padding shows in the map: more colliding cells than the exact picture.
        assert!(s.colliding_cells.0 > s.colliding_cells.1, "{s:?}");
        assert!(s.waypoints.0 >= 2 && s.waypoints.1 >= 2, "{s:?}");
        // Certified against the checker's clearances, the distances to the padded discs: the
        // whole path keeps 0.02 m from every disc.
        assert!(s.certified_min_clearance > 0.02 - 1e-9, "{s:?}");
        assert!(s.link_tests > 0);
    }
}
