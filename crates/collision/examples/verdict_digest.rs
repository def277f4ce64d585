//! A digest of everything the back ends answer, to show that a speed change changed no answer:
//! `collides`, `collides_batch`, `report` (contacts and clearance, to the last bit) and the
//! per-link clearances of exact, parry and the circle tree at depths 1 to 5 and 7, on random
//! configurations and on configurations within a hair of each back end's contact boundary, in
//! six worlds: the seed scene (absolute and relative angles), clutter7, a three-link arm with
//! capsules, polygons with a disc, and 5 000 small discs over 25 m² (the broad phase's hierarchy).
//!
//! `cargo run --release -p cspace-collide --example verdict_digest [CONFIGURATIONS]` prints one
//! line per (world, back end); run it before and after a change and compare the lines.

use cspace_arm::{AngleConvention, PlanarArm};
use cspace_collision::{
    Circle, CircleTree, CollisionChecker, Exact, Obstacle, Parry, Polygon, World,
};
use nalgebra::Point2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;
use std::hash::{DefaultHasher, Hash, Hasher};

#[path = "common/disc_scene.rs"]
mod disc_scene;
use disc_scene::scene;

type Error = Box<dyn std::error::Error>;

fn discs(list: &[((f64, f64), f64)]) -> Result<Vec<Obstacle>, Error> {
    list.iter()
        .map(|&((x, y), r)| Ok(Obstacle::Circle(Circle::new(Point2::new(x, y), r)?)))
        .collect()
}

fn worlds() -> Result<Vec<(&'static str, World)>, Error> {
    let seed = scene("seed")?;
    let relative = World::new(
        seed.arm()
            .clone()
            .with_convention(AngleConvention::Relative),
        seed.obstacles().to_vec(),
    );
    let three = World::new(
        PlanarArm::new(Point2::new(0.5, 0.5), vec![0.2, 0.15, 0.1])?.with_link_radius(0.02)?,
        discs(&[
            ((0.2, 0.7), 0.08),
            ((0.8, 0.3), 0.1),
            ((0.5, 0.95), 0.05),
            ((0.75, 0.75), 0.06),
        ])?,
    );
    let mut polygons = vec![
        Obstacle::Polygon(Polygon::new(vec![
            Point2::new(0.70, 0.05),
            Point2::new(0.95, 0.05),
            Point2::new(0.82, 0.25),
        ])?),
        Obstacle::Polygon(Polygon::new(
            [
                (0.05, 0.30),
                (0.28, 0.30),
                (0.28, 0.38),
                (0.13, 0.38),
                (0.13, 0.62),
                (0.28, 0.62),
                (0.28, 0.70),
                (0.05, 0.70),
            ]
            .map(|(x, y)| Point2::new(x, y))
            .to_vec(),
        )?),
    ];
    polygons.extend(discs(&[((0.80, 0.75), 0.08)])?);
    let polygons = World::new(
        PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.10])?,
        polygons,
    );
    let mut rng = ChaCha8Rng::seed_from_u64(5000);
    let many: Vec<_> = (0..5000)
        .map(|_| {
            let c = Point2::new(rng.random_range(-2.0..3.0), rng.random_range(-2.0..3.0));
            Circle::new(c, rng.random_range(0.0005..0.004)).map(Obstacle::Circle)
        })
        .collect::<Result<_, _>>()?;
    let many = World::new(
        PlanarArm::new(Point2::new(0.5, 0.5), vec![0.3, 0.2, 0.1])?.with_link_radius(0.002)?,
        many,
    );
    Ok(vec![
        ("seed", seed),
        ("seed-relative", relative),
        ("clutter7", scene("clutter7")?),
        ("three-link", three),
        ("polygons", polygons),
        ("5000-discs", many),
    ])
}

/// `count` configurations: half uniform in `[−2π, 2π]`, half pairs a bisection apart across
/// `checker`'s contact boundary (to 1e-15 of the segment), a few huge or non-finite angles.
fn configs(checker: &dyn CollisionChecker, count: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let dof = checker.world().arm().dof();
    let random = |rng: &mut ChaCha8Rng| -> Vec<f64> {
        (0..dof)
            .map(|_| rng.random_range(-2.0 * PI..2.0 * PI))
            .collect()
    };
    let mut out = Vec::with_capacity(count * dof);
    while out.len() < count * dof {
        let roll = rng.random_range(0..100);
        let a = random(rng);
        if roll < 2 {
            let mut q = a;
            q[rng.random_range(0..dof)] =
                [1.0e7, -3.0e9, f64::NAN, f64::INFINITY][rng.random_range(0..4)];
            out.extend(q);
            continue;
        }
        let b = random(rng);
        let at = |t: f64| -> Vec<f64> { a.iter().zip(&b).map(|(x, y)| x + t * (y - x)).collect() };
        let ha = checker.collides(&a);
        if roll < 50 || ha == checker.collides(&b) {
            out.extend(a);
            continue;
        }
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        while hi - lo > 1e-15 {
            let m = 0.5 * (lo + hi);
            if checker.collides(&at(m)) == ha {
                lo = m;
            } else {
                hi = m;
            }
        }
        out.extend(at(lo));
        out.extend(at(hi));
    }
    out.truncate(count * dof);
    out
}

fn digest(checker: &dyn CollisionChecker, qs: &[f64]) -> (u64, usize) {
    let dof = checker.world().arm().dof();
    let mut h = DefaultHasher::new();
    let mut hits = 0;
    let mut clearances = vec![0.0; dof];
    for q in qs.chunks_exact(dof) {
        let c = checker.collides(q);
        hits += usize::from(c);
        c.hash(&mut h);
        let report = checker.report(q);
        report.contacts.hash(&mut h);
        report.clearance.map(f64::to_bits).hash(&mut h);
        checker.link_clearances_into(q, &mut clearances);
        for c in &clearances {
            c.to_bits().hash(&mut h);
        }
    }
    let mut batch = vec![false; qs.len() / dof];
    checker.collides_batch(qs, &mut batch);
    batch.hash(&mut h);
    (h.finish(), hits)
}

fn main() -> Result<(), Error> {
    let count: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(20_000);
    let mut all = DefaultHasher::new();
    for (name, world) in worlds()? {
        let mut checkers: Vec<(String, Box<dyn CollisionChecker>)> = vec![
            ("exact".into(), Box::new(Exact::new(world.clone()))),
            ("parry".into(), Box::new(Parry::new(world.clone()))),
        ];
        for depth in [1, 2, 3, 4, 5, 7] {
            checkers.push((
                format!("tree{depth}"),
                Box::new(CircleTree::new(world.clone(), depth)?),
            ));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for (label, checker) in &checkers {
            // Each back end's own boundary, and exact's (where the tree must also say hit).
            let mut qs = configs(&**checker, count, &mut rng);
            qs.extend(configs(&*checkers[0].1, count / 4, &mut rng));
            let (d, hits) = digest(&**checker, &qs);
            d.hash(&mut all);
            println!(
                "{name:14} {label:6} {d:016x} ({hits} of {} collide)",
                qs.len() / world.arm().dof()
            );
        }
    }
    println!("all {:016x}", all.finish());
    Ok(())
}
