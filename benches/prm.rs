//! PRM planning on the two reference problems of `../shared/bench-scenes/` (copied to
//! `scenes/`): the seed scene with relative angles (start (π/2, 0), goal (π, 0)) and the 7-link
//! arm among 30 discs (start 0, goal (π, 0, …, 0)). k = 10; discrete edges at OMPL's step
//! (0.0444 rad on seed, 0.0831 rad on 7-link) and certified edges.
//!
//! - `build/<scene>/<mode>/<milestones>`: roadmap construction of 1000, 5000, 20000 nodes;
//! - `query/<scene>/<mode>`: one query on a prebuilt 5000-node roadmap;
//! - `first/<scene>/<mode>`: time to first solution: build roadmaps of 10, 20, 40, … nodes
//!   (seeded) until the query is solved, every attempt counted.
//!
//! Figures are recorded in BENCHMARKS.md ("Planning").
//!
//! Run: `cargo bench --bench prm`

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use cspace_collision::Exact;
use cspace_prm::{
    EdgeMode, Goal, PlanError, PlanRequest, PrmParams, Termination, build_roadmap, query,
};
use cspace_scene::Scene;
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

struct Problem {
    name: &'static str,
    exact: Exact,
    start: Vec<f64>,
    goal: Vec<f64>,
    step: f64,
}

fn problem(name: &'static str, file: &str, step: f64) -> Problem {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(file);
    let scene = Scene::load(&path).expect("bench scene loads");
    let q = scene.query.clone().expect("bench scenes have a query");
    let goal = match q.goal {
        Goal::Config(g) => g,
        Goal::Point { .. } => panic!("bench scenes have configuration goals"),
    };
    Problem {
        name,
        exact: Exact::new(scene.world()),
        start: q.start,
        goal,
        step,
    }
}

fn problems() -> [Problem; 2] {
    [
        problem("seed", "seed-relative.toml", 0.0444),
        problem("clutter7", "clutter7.toml", 0.0831),
    ]
}

fn modes(p: &Problem) -> [EdgeMode; 2] {
    [
        EdgeMode::Discrete { resolution: p.step },
        EdgeMode::Certified,
    ]
}

fn params(samples: usize, edges: EdgeMode, seed: u64) -> PlanRequest {
    PrmParams {
        samples,
        k: 10,
        seed,
        edges,
        ..PrmParams::default()
    }
    .into()
}

/// The problem's query on `roadmap`.
fn ask(roadmap: &mut cspace_prm::Roadmap, p: &Problem) -> Result<cspace_prm::Answer, PlanError> {
    let goal = Goal::Config(p.goal.to_vec());
    query(roadmap, &p.exact, &p.start, &goal, &Termination::never())
}

fn build(c: &mut Criterion) {
    for p in problems() {
        let mut group = c.benchmark_group(format!("build/{}", p.name));
        for edges in modes(&p) {
            for n in [1000, 5000, 20000] {
                let big = n >= 5000 || p.name == "clutter7";
                group.sample_size(10);
                group.warm_up_time(Duration::from_millis(if big { 500 } else { 1000 }));
                group.measurement_time(Duration::from_secs(if big { 5 } else { 3 }));
                group.bench_with_input(BenchmarkId::new(edges.name(), n), &n, |b, &n| {
                    b.iter(|| build_roadmap(&p.exact, &params(n, edges, 1)).expect("roadmap"))
                });
            }
        }
        group.finish();
    }
}

fn queries(c: &mut Criterion) {
    for p in problems() {
        let mut group = c.benchmark_group(format!("query/{}", p.name));
        for edges in modes(&p) {
            let mut roadmap = build_roadmap(&p.exact, &params(5000, edges, 1)).expect("roadmap");
            group.bench_function(edges.name(), |b| {
                b.iter(|| black_box(ask(&mut roadmap, &p)))
            });
        }
        group.finish();
    }
}

/// Grows the roadmap (10, 20, 40, … nodes, each attempt a fresh seeded build) until the query
/// is solved; returns the nodes of the roadmap that solved it.
fn first_solution(p: &Problem, edges: EdgeMode, seed: u64) -> usize {
    let mut n = 10;
    loop {
        let mut roadmap = build_roadmap(&p.exact, &params(n, edges, seed)).expect("roadmap");
        match ask(&mut roadmap, p) {
            Ok(_) => return n,
            Err(PlanError::NoPath { .. }) if n < 1 << 20 => n *= 2,
            Err(e) => panic!("{e}"),
        }
    }
}

fn first(c: &mut Criterion) {
    for p in problems() {
        let mut group = c.benchmark_group(format!("first/{}", p.name));
        for edges in modes(&p) {
            let mut seed = 0;
            group.bench_function(edges.name(), |b| {
                b.iter(|| {
                    seed += 1;
                    black_box(first_solution(&p, edges, seed))
                })
            });
        }
        group.finish();
    }
}

criterion_group!(benches, build, queries, first);
criterion_main!(benches);
