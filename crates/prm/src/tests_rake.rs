//! Every planner's discrete edges go through the rake (#22): a roadmap build's edges, lazy
//! PRM's re-check of the path A* proposes, RRT-Connect's extensions and connections, and the
//! shortcuts of smoothing all reach the checker's `collides_batch`, and they plan exactly what
//! the same checker plans with its batch path hidden (one configuration at a time, the code
//! of before the rake). So discrete paths pass through obstacles exactly as often as before at
//! the same step, and certified paths, whose screens are batched too, still never do.

use crate::tests::{dense_collisions, seed_world};
use crate::*;
use cspace_arm::AngleConvention;
use cspace_collision::{Clearances, CollisionChecker, CollisionReport, Exact, Verdicts, World};
use nalgebra::Point2;
use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::atomic::{AtomicU64, Ordering};

/// Exact with its batch path shown (`batch`, every `collides_batch` call counted) or hidden
/// (`batches()` false: the validator checks one configuration at a time).
struct Rakes {
    exact: Exact,
    batch: bool,
    calls: AtomicU64,
}

impl Rakes {
    fn new(world: &World, batch: bool) -> Self {
        Self {
            exact: Exact::new(world.clone()),
            batch,
            calls: AtomicU64::new(0),
        }
    }

    fn calls(&self) -> u64 {
        self.calls.load(Ordering::Relaxed)
    }
}

impl CollisionChecker for Rakes {
    fn name(&self) -> &'static str {
        self.exact.name()
    }
    fn world(&self) -> &World {
        self.exact.world()
    }
    fn verdicts(&self) -> Verdicts {
        self.exact.verdicts()
    }
    fn link_hits(&self, start: Point2<f64>, end: Point2<f64>, obstacle: usize) -> bool {
        self.exact.link_hits(start, end, obstacle)
    }
    fn links_touch(&self, a: (Point2<f64>, Point2<f64>), b: (Point2<f64>, Point2<f64>)) -> bool {
        self.exact.links_touch(a, b)
    }
    fn link_collides(&self, start: Point2<f64>, end: Point2<f64>) -> bool {
        self.exact.link_collides(start, end)
    }
    fn collides(&self, q: &[f64]) -> bool {
        self.exact.collides(q)
    }
    fn report(&self, q: &[f64]) -> CollisionReport {
        self.exact.report(q)
    }
    fn collides_batch(&self, configs: &[f64], out: &mut [bool]) {
        assert!(
            self.batch,
            "a batch asked of a checker without a batch path"
        );
        self.calls.fetch_add(1, Ordering::Relaxed);
        self.exact.collides_batch(configs, out);
    }
    fn batches(&self) -> bool {
        self.batch && self.exact.batches()
    }
    fn clearances(&self) -> Clearances {
        self.exact.clearances()
    }
    fn link_clearances_into(&self, q: &[f64], out: &mut [f64]) {
        self.exact.link_clearances_into(q, out);
    }
}

/// The seed query (the arm straight up, then straight left) in `convention`.
fn seed_query(convention: AngleConvention) -> ([f64; 2], Goal) {
    match convention {
        AngleConvention::Absolute => ([FRAC_PI_2, FRAC_PI_2], Goal::Config(vec![PI, PI])),
        AngleConvention::Relative => ([FRAC_PI_2, 0.0], Goal::Config(vec![PI, 0.0])),
    }
}

/// The path's waypoints to the bit.
fn bits(path: &Path) -> Vec<Vec<u64>> {
    path.configs
        .iter()
        .map(|q| q.iter().map(|x| x.to_bits()).collect())
        .collect()
}

/// Whether a configuration along the path at steps of at most 1e-4 rad collides.
fn passes_through(world: &World, path: &Path) -> bool {
    dense_collisions(world, path).1 > 0
}

/// OMPL's step on the seed problem (`tests/pass_through.rs`).
const STEP: EdgeMode = EdgeMode::Discrete { resolution: 0.0444 };

#[test]
fn every_planner_s_discrete_edges_go_through_the_rake_and_plan_as_before() {
    for convention in [AngleConvention::Absolute, AngleConvention::Relative] {
        let (start, goal) = seed_query(convention);
        let world = seed_world(convention, 0.0);
        let (rake, plain) = (Rakes::new(&world, true), Rakes::new(&world, false));
        assert!(rake.batches() && !plain.batches());
        let same_graph = |a: &Roadmap, b: &Roadmap| {
            let edges = |r: &Roadmap| {
                r.graph()
                    .edge_indices()
                    .filter_map(|e| r.graph().edge_endpoints(e))
                    .map(|(i, j)| (i.index(), j.index()))
                    .collect::<Vec<_>>()
            };
            assert_eq!(edges(a), edges(b), "{convention:?}: roadmap edges");
        };

        // A PRM build's edges.
        let prm = PlanRequest::new(Algorithm::Prm {
            samples: 300,
            k: 10,
        })
        .with_seed(3)
        .with_edges(STEP);
        let mut with_rake = build_roadmap(&rake, &prm).expect("build");
        let built = rake.calls();
        assert!(built > 0, "{convention:?}: the build's edges made no batch");
        let mut without = build_roadmap(&plain, &prm).expect("build");
        same_graph(&with_rake, &without);

        // A query on it, and smoothing its path by shortcuts.
        let never = Termination::never();
        let a = query(&mut with_rake, &rake, &start, &goal, &never).expect("query");
        let b = query(&mut without, &plain, &start, &goal, &never).expect("query");
        assert_eq!(bits(&a.path), bits(&b.path), "{convention:?}: PRM path");
        let mut v = MotionValidator::new(&rake, STEP).expect("validator");
        let mut w = MotionValidator::new(&plain, STEP).expect("validator");
        let before = rake.calls();
        let smoothing = Smoothing::default();
        let short = shortcut(&a.path, &mut v, &smoothing);
        assert!(
            rake.calls() > before,
            "{convention:?}: shortcuts made no batch"
        );
        assert_eq!(
            bits(&short),
            bits(&shortcut(&b.path, &mut w, &smoothing)),
            "{convention:?}: shortcut path"
        );
        assert!(
            short.length < a.path.length,
            "{convention:?}: no shortcut taken"
        );

        // Lazy PRM: the build checks no edge; the query's re-check of A*'s paths does.
        let lazy = PlanRequest::new(Algorithm::LazyPrm {
            samples: 300,
            k: 10,
        })
        .with_seed(3)
        .with_edges(STEP);
        let mut with_rake = build_roadmap(&rake, &lazy).expect("build");
        // Its only checks are the milestones' (one per draw, batched too): no edge's.
        let stats = with_rake.stats();
        assert_eq!(
            stats.collision_checks, stats.samples as u64,
            "lazy PRM's build checks no edge"
        );
        let before = rake.calls();
        let mut without = build_roadmap(&plain, &lazy).expect("build");
        let a = query(&mut with_rake, &rake, &start, &goal, &never).expect("lazy query");
        assert!(
            rake.calls() > before,
            "{convention:?}: lazy PRM's re-check made no batch"
        );
        let b = query(&mut without, &plain, &start, &goal, &never).expect("lazy query");
        assert_eq!(
            bits(&a.path),
            bits(&b.path),
            "{convention:?}: lazy PRM path"
        );
        same_graph(&with_rake, &without);

        // RRT-Connect's extensions and connections.
        for seed in 0..10 {
            let rrt = PlanRequest::new(Algorithm::RrtConnect { range: None })
                .with_seed(seed)
                .with_edges(STEP)
                .with_smoothing(None);
            let before = rake.calls();
            let a = plan(&rake, &start, &goal, &rrt).expect("rrt-connect");
            assert!(
                rake.calls() > before,
                "{convention:?} seed {seed}: RRT-Connect made no batch"
            );
            let b = plan(&plain, &start, &goal, &rrt).expect("rrt-connect");
            assert_eq!(bits(&a.path), bits(&b.path), "{convention:?} seed {seed}");
        }
    }
}

/// At OMPL's step, smoothed discrete PRM paths through the rake are those of one configuration
/// at a time, so they pass through obstacles exactly as often as before (some do: the test
/// sees the case); certified paths (their screens batched) never do.
#[test]
fn discrete_paths_pass_through_as_often_as_before_certified_never() {
    let world = seed_world(AngleConvention::Relative, 0.0);
    let (rake, plain) = (Rakes::new(&world, true), Rakes::new(&world, false));
    let (start, goal) = seed_query(AngleConvention::Relative);
    let (mut through, mut through_before, mut solved) = (0, 0, 0);
    for seed in 0..60 {
        let request = PlanRequest::new(Algorithm::Prm {
            samples: 300,
            k: 10,
        })
        .with_seed(seed)
        .with_edges(STEP)
        .with_smoothing(Some(200));
        let (a, b) = (
            plan(&rake, &start, &goal, &request),
            plan(&plain, &start, &goal, &request),
        );
        let (Ok(a), Ok(b)) = (a, b) else {
            continue;
        };
        solved += 1;
        assert_eq!(bits(&a.path), bits(&b.path), "seed {seed}");
        through += usize::from(passes_through(&world, &a.path));
        through_before += usize::from(passes_through(&world, &b.path));

        let certified = request.with_edges(EdgeMode::Certified);
        let before = rake.calls();
        if let Ok(c) = plan(&rake, &start, &goal, &certified) {
            assert!(!passes_through(&world, &c.path), "certified, seed {seed}");
        }
        assert!(
            rake.calls() > before,
            "certified seed {seed}: no batched screen"
        );
    }
    eprintln!("discrete: {through} of {solved} paths through an obstacle, {through_before} before");
    assert!(solved >= 50, "{solved} of 60 solved");
    assert_eq!(through, through_before);
    assert!(
        through > 0,
        "no discrete path passed through: the test sees nothing"
    );
}
