//! Time parameterization of the smoothed path of the two reference problems (`scenes/`: the
//! seed scene with relative angles, and the 7-link arm among 30 discs), planned once by PRM
//! (1000 nodes, k = 10, seed 1, certified edges), default limits (1 rad/s, 2 rad/s²) and blend
//! (0.1 rad):
//!
//! - `trajectory/<scene>/timing`: blending and the time-optimal parameterization alone
//!   ([`cspace_prm::time_parameterize_in`], blends unchecked);
//! - `trajectory/<scene>/certified`: the same with every blend certified by conservative
//!   advancement ([`cspace_prm::time_parameterize`] with a certified validator), what
//!   `cspace plan --trajectory` runs;
//! - `trajectory/<scene>/sample`: sampling the trajectory at 1 kHz.
//!
//! Run: `cargo bench --bench trajectory`

use criterion::{Criterion, criterion_group, criterion_main};
use cspace_collision::Exact;
use cspace_prm::{
    EdgeMode, MotionValidator, PlanRequest, PrmParams, TrajectoryParams, plan, time_parameterize,
    time_parameterize_in,
};
use cspace_scene::Scene;
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

fn trajectories(c: &mut Criterion) {
    for (name, file) in [
        ("seed", "seed-relative.toml"),
        ("clutter7", "clutter7.toml"),
    ] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenes")
            .join(file);
        let scene = Scene::load(&path).expect("bench scene loads");
        let q = scene.query.clone().expect("bench scenes have a query");
        let exact = Exact::new(scene.world().within_reach());
        let planning = PlanRequest::from(PrmParams {
            samples: 1000,
            k: 10,
            seed: 1,
            edges: EdgeMode::Certified,
            ..PrmParams::default()
        });
        let planned = plan(&exact, &q.start, &q.goal.with_seed(1), &planning).expect("a plan");
        let params = TrajectoryParams::defaults(scene.arm.dof());
        let space = scene.arm.joint_space();
        let mut group = c.benchmark_group(format!("trajectory/{name}"));
        group.warm_up_time(Duration::from_millis(500));
        group.measurement_time(Duration::from_secs(3));
        group.bench_function("timing", |b| {
            b.iter(|| time_parameterize_in(&space, &planned.path, &params).expect("trajectory"))
        });
        group.bench_function("certified", |b| {
            b.iter(|| {
                let mut v = MotionValidator::new(&exact, EdgeMode::Certified).expect("validator");
                time_parameterize(&planned.path, &params, Some(&mut v)).expect("trajectory")
            })
        });
        let tr = time_parameterize_in(&space, &planned.path, &params).expect("trajectory");
        eprintln!(
            "{name}: {} waypoints, {:.3} rad, trajectory {:.3} s, {} blends, {} stops",
            planned.path.configs.len(),
            planned.path.length,
            tr.duration(),
            tr.blends(),
            tr.stops()
        );
        group.bench_function("sample", |b| {
            b.iter(|| black_box(tr.sample(1e-3).expect("samples")))
        });
        group.finish();
    }
}

criterion_group!(benches, trajectories);
criterion_main!(benches);
