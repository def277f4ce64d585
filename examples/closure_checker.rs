//! Planning with your own validity test: a closure, and a two-method type that certifies.
//!
//! The seed problem (the study's arm and discs) with one more rule the user adds: the second
//! joint's angle must stay out of a band (a cable that would snag there, say). The rule is no
//! obstacle any back end knows; it is a plain test on the configuration.
//!
//! 1. A closure `Fn(&[f64]) -> bool` (the exact checker and the band) plans PRM, lazy PRM and
//!    RRT-Connect with discrete edges, over `PlanningSpace::new(&arm, &closure)`.
//! 2. A type with two methods, `is_valid` and `link_clearance_bounds` (the exact clearances, and
//!    for the second link the distance its end must travel to reach the band), plans with
//!    certified edges: every motion is proven valid, the band included.
//!
//! Run it with `cargo run --release --example closure_checker`; `cargo test` runs its tests.

use cspace::arm::{PlanarArm, wrap_angle_positive};
use cspace::collision::{CollisionChecker, Exact, Validity};
use cspace::prm::{
    Algorithm, EdgeMode, Goal, Path, PlanRequest, Planner, PlanningSpace, PrmParams, plan,
};
use cspace::scene::Scene;

/// The joint whose angle is kept out of the band.
const JOINT: usize = 1;

/// The band of angles the user forbids, radians in `[0, 2π)`: between the seed query's start
/// (θ2 = π/2) and goal (θ2 = π), so every path turns that joint the other way round.
const BAND: (f64, f64) = (2.0, 2.6);

/// Whether angle `a` lies in the band.
fn in_band(a: f64) -> bool {
    (BAND.0..=BAND.1).contains(&wrap_angle_positive(a))
}

/// The angle from `a` to the band, the short way round (0 inside it).
fn angle_to_band(a: f64) -> f64 {
    let a = wrap_angle_positive(a);
    if in_band(a) {
        return 0.0;
    }
    let to = |b: f64| {
        let d = (a - b).abs();
        d.min(std::f64::consts::TAU - d)
    };
    to(BAND.0).min(to(BAND.1))
}

/// The exact checker plus the band, with clearance lower bounds: the two methods of
/// [`Validity`], enough for certified edges.
struct KeepOut {
    exact: Exact,
}

impl Validity for KeepOut {
    fn is_valid(&self, q: &[f64]) -> bool {
        !in_band(q[JOINT]) && !self.exact.collides(q)
    }

    fn link_clearance_bounds(&self, q: &[f64], out: &mut [f64]) -> bool {
        self.exact.link_clearances_into(q, out);
        // Turning the joint by δ moves the end of its link (and its capsule) by up to
        // (l + ρ)·δ, and a certified step bounds that link's motion by at least this, in
        // either angle convention: keeping the link's motion under (l + ρ)·(angle to the band)
        // keeps the joint out of it.
        let arm = self.exact.world().arm();
        let reach = arm.links()[JOINT] + arm.link_radius();
        out[JOINT] = out[JOINT].min(reach * angle_to_band(q[JOINT]));
        true
    }
}

/// What the example found.
#[derive(Debug)]
pub struct Summary {
    /// Each plan: its name and its length (radians).
    pub lengths: Vec<(String, f64)>,
    /// Configurations along every path (at 1e-3 rad) in the band or in collision.
    pub invalid_points: usize,
}

/// Configurations along the path (straight lines between its continuous waypoints, at most
/// 1e-3 rad apart) that break the rule or collide.
fn invalid_along(exact: &Exact, path: &Path) -> usize {
    let mut bad = 0;
    for w in path.configs.windows(2) {
        let d: f64 = w[0].iter().zip(&w[1]).map(|(a, b)| (b - a).powi(2)).sum();
        let n = (d.sqrt() / 1e-3).ceil().max(1.0) as usize;
        for i in 0..=n {
            let t = i as f64 / n as f64;
            let q: Vec<f64> = w[0]
                .iter()
                .zip(&w[1])
                .map(|(a, b)| a + t * (b - a))
                .collect();
            bad += usize::from(in_band(q[JOINT]) || exact.collides(&q));
        }
    }
    bad
}

/// Plans the seed problem with the band, by a closure and by `KeepOut`.
pub fn run() -> Result<Summary, Box<dyn std::error::Error>> {
    let scene = Scene::seed();
    let arm: PlanarArm = scene.arm.clone();
    let query = scene.query.clone().ok_or("the seed scene has a query")?;
    let Goal::Config(goal) = &query.goal else {
        return Err("the seed scene's goal is a configuration".into());
    };
    let exact = Exact::new(scene.world());

    // 1. A closure: valid when the exact checker finds no collision and θ2 is out of the band.
    let closure = |q: &[f64]| !in_band(q[JOINT]) && !exact.collides(q);
    let space = PlanningSpace::new(&arm, &closure);
    let mut lengths = Vec::new();
    let mut paths = Vec::new();
    for planner in [Planner::Prm, Planner::LazyPrm] {
        let planning = PlanRequest::from(PrmParams {
            planner,
            samples: 600,
            seed: 1,
            edges: EdgeMode::discrete(),
            ..PrmParams::default()
        });
        let result = plan(space, &query.start, &Goal::Config(goal.clone()), &planning)?;
        lengths.push((format!("{planner}, closure, discrete"), result.path.length));
        paths.push(result.path);
    }
    let rrt = PlanRequest::new(Algorithm::RrtConnect { range: None })
        .with_seed(1)
        .with_edges(EdgeMode::discrete());
    let result = plan(space, &query.start, &Goal::Config(goal.clone()), &rrt)?;
    lengths.push(("rrt-connect, closure, discrete".into(), result.path.length));
    paths.push(result.path);

    // 2. Two methods with clearance bounds: certified edges.
    let keep_out = KeepOut {
        exact: Exact::new(scene.world()),
    };
    let planning = PlanRequest::from(PrmParams {
        samples: 600,
        seed: 1,
        edges: EdgeMode::Certified,
        ..PrmParams::default()
    });
    let certified = plan(
        PlanningSpace::new(&arm, &keep_out),
        &query.start,
        &Goal::Config(goal.clone()),
        &planning,
    )?;
    lengths.push(("prm, two methods, certified".into(), certified.path.length));
    paths.push(certified.path);

    let invalid_points = paths.iter().map(|p| invalid_along(&exact, p)).sum();
    Ok(Summary {
        lengths,
        invalid_points,
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let s = run()?;
    println!(
        "the seed problem with θ2 kept out of [{}, {}] rad:",
        BAND.0, BAND.1
    );
    for (name, length) in &s.lengths {
        println!("  {name}: path length {length:.4} rad");
    }
    println!(
        "  configurations along the paths in the band or in collision: {}",
        s.invalid_points
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_plan_keeps_out_of_the_band_and_the_discs() {
        let s = run().expect("the example runs");
        assert_eq!(s.lengths.len(), 4);
        assert_eq!(s.invalid_points, 0, "{s:?}");
        // θ2's short way from π/2 to π crosses the band; the other way round is 3π/2 rad.
        for (name, length) in &s.lengths {
            assert!(*length > 1.5 * std::f64::consts::PI, "{name}: {length}");
        }
    }

    #[test]
    fn a_closure_cannot_certify() {
        let scene = Scene::seed();
        let closure = |q: &[f64]| !in_band(q[JOINT]);
        let planning = PlanRequest::from(PrmParams {
            samples: 50,
            edges: EdgeMode::Certified,
            ..PrmParams::default()
        });
        let query = scene.query.clone().expect("a query");
        let err = plan(
            PlanningSpace::new(&scene.arm, &closure),
            &query.start,
            &query.goal,
            &planning,
        )
        .expect_err("no clearance bounds");
        assert!(err.to_string().contains("validity test"), "{err}");
    }
}
