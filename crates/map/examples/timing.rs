//! Quick timing of the map builders on the seed scene (the criterion bench is `benches/map.rs`
//! at the workspace root): `cargo run --release -p cspace-map --example timing`.

use cspace_arm::{AngleConvention, PlanarArm};
use cspace_collision::{Circle, CircleTree, CollisionChecker, Exact, Obstacle, World};
use cspace_map::{MapRequest, Method, Progress, TaskRequest, build_map, task_map};
use nalgebra::Point2;
use std::time::Instant;

fn main() {
    let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])
        .expect("arm")
        .with_convention(AngleConvention::Absolute);
    let obstacles = [
        ((0.1913, 0.6968), 0.0940),
        ((0.3439, 0.2629), 0.0619),
        ((0.8486, 0.5216), 0.1002),
    ]
    .iter()
    .map(|&((x, y), r)| Obstacle::Circle(Circle::new(Point2::new(x, y), r).expect("disc")))
    .collect();
    let world = World::new(arm, obstacles);
    let exact = Exact::new(world.clone());
    let tree = CircleTree::with_default_depth(world);
    let runs: [(&str, &dyn CollisionChecker, Method); 3] = [
        ("row-interval", &exact, Method::RowInterval),
        ("per-cell exact", &exact, Method::PerCell),
        ("per-cell tree", &tree, Method::PerCell),
    ];
    // `--overhead`: a checker that never reports a hit, conservative like the tree so the map
    // takes the same path; it measures the per-cell loop and dynamic-call overhead alone.
    struct Never(World);
    impl CollisionChecker for Never {
        fn name(&self) -> &'static str {
            "never"
        }
        fn world(&self) -> &World {
            &self.0
        }
        fn verdicts(&self) -> cspace_collision::Verdicts {
            cspace_collision::Verdicts::Conservative(cspace_collision::Margin {
                per_length: 1.0 / 32.0,
                absolute: 0.0,
            })
        }
        fn links_touch(
            &self,
            _: (Point2<f64>, Point2<f64>),
            _: (Point2<f64>, Point2<f64>),
        ) -> bool {
            false
        }
        fn link_hits(&self, _: Point2<f64>, _: Point2<f64>, _: usize) -> bool {
            false
        }
        fn collides(&self, _: &[f64]) -> bool {
            false
        }
        fn report(&self, _: &[f64]) -> cspace_collision::CollisionReport {
            Default::default()
        }
    }
    let never = Never(exact.world().clone());
    let runs: Vec<(&str, &dyn CollisionChecker, Method)> =
        if std::env::args().any(|a| a == "--overhead") {
            vec![("loop overhead", &never, Method::PerCell)]
        } else {
            runs.to_vec()
        };
    for (name, checker, method) in runs {
        for n in [256usize, 1024, 4096] {
            let req = MapRequest::new(n).method(method).progress(Progress::Hidden);
            let reps = (1 << 26) / (n * n) + 3;
            let mut best = f64::INFINITY;
            for _ in 0..reps {
                let t = Instant::now();
                let m = build_map(checker, &req).expect("map");
                best = best.min(t.elapsed().as_secs_f64());
                std::hint::black_box(m);
            }
            println!(
                "{name:16} {n:5}²: {:9.3} ms ({:.2} ns/cell)",
                best * 1e3,
                best * 1e9 / (n * n) as f64
            );
        }
    }
    for w in [256usize, 512] {
        let req = TaskRequest::new(Point2::new(0.0, 0.0), Point2::new(1.0, 1.0), w)
            .progress(Progress::Hidden);
        let mut best = f64::INFINITY;
        for _ in 0..10 {
            let t = Instant::now();
            let m = task_map(&exact, &req).expect("task map");
            best = best.min(t.elapsed().as_secs_f64());
            std::hint::black_box(m);
        }
        println!(
            "task map exact   {w:5}²: {:9.3} ms ({:.2} ns/pixel)",
            best * 1e3,
            best * 1e9 / (w * w) as f64
        );
    }
}
