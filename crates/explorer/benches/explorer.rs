//! What one frame of dragging an obstacle costs: the state's map refresh alone at several
//! resolutions (forced onto the UI thread), and a whole egui frame (layout, input, texture
//! upload, tessellation; no GPU) during a drag at the default 256².

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use cspace_explorer::headless;
use cspace_explorer::state::Explorer;
use cspace_explorer::ui::ExplorerApp;
use egui::{Event, Modifiers, PointerButton};
use nalgebra::{Point2, Vector2};
use std::hint::black_box;

fn drag_refresh(c: &mut Criterion) {
    let mut group = c.benchmark_group("drag_refresh");
    for n in [256usize, 512, 1024] {
        let mut app = Explorer::new(cspace_scene::Scene::seed(), None);
        app.maps.resolution = n;
        app.maps.live_budget_ms = f64::INFINITY;
        app.refresh();
        let mut sign = 1.0;
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                sign = -sign;
                app.drag_obstacle(0, Vector2::new(0.001 * sign, 0.0));
                app.refresh();
                black_box(app.jobs().cspace_version())
            })
        });
    }
    group.finish();
}

fn cspace_only(c: &mut Criterion) {
    use cspace_collision::Backend;
    use cspace_explorer::maps::{CspaceKey, compute_cspace};
    let world = cspace_scene::Scene::seed().world();
    let mut group = c.benchmark_group("compute_cspace_exact");
    for n in [256usize, 1024] {
        let key = CspaceKey {
            generation: 0,
            resolution: n,
            joints: [0, 1],
            fixed: vec![0.0, 0.0],
            backend: Backend::Exact,
        };
        let bar = cspace_map::ProgressCounter::new();
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| black_box(compute_cspace(&world, &key, &bar)))
        });
    }
    group.finish();
}

fn ui_frame(c: &mut Criterion) {
    let mut h = headless::harness(ExplorerApp::new(Explorer::new(
        cspace_scene::Scene::seed(),
        None,
    )));
    h.step();
    h.step();
    let view = h.state().workspace_view().expect("laid out");
    let from = view.to_screen(Point2::new(0.8486, 0.5216));
    h.hover_at(from);
    h.step();
    h.event(Event::PointerButton {
        pos: from,
        button: PointerButton::Primary,
        pressed: true,
        modifiers: Modifiers::NONE,
    });
    h.step();
    let mut k = 0u32;
    c.bench_function("ui_frame_while_dragging_256", |b| {
        b.iter(|| {
            k += 1;
            let dy = if k.is_multiple_of(2) { 3.0 } else { -3.0 };
            h.hover_at(from + egui::vec2(0.0, dy));
            h.step();
            black_box(h.state().state.jobs().cspace_version())
        })
    });
}

/// A roadmap of about a million edges over the 2-link torus: nodes on a jittered 317×317
/// grid, each joined to 10 neighbours (what PRM* with ~100 000 samples gives, in size).
fn big_outcome() -> cspace_explorer::plan::PlanOutcome {
    use rand::{Rng, SeedableRng};
    let side = 317usize;
    let step = std::f64::consts::TAU / side as f64;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let nodes: Vec<Vec<f64>> = (0..side * side)
        .map(|k| {
            let (i, j) = (k / side, k % side);
            vec![
                (i as f64 + rng.random::<f64>()) * step,
                (j as f64 + rng.random::<f64>()) * step,
            ]
        })
        .collect();
    let offsets = [
        (1, 0),
        (0, 1),
        (1, 1),
        (1, side - 1),
        (2, 0),
        (0, 2),
        (2, 1),
        (1, 2),
        (2, side - 1),
        (1, side - 2),
    ];
    let mut edges = Vec::with_capacity(nodes.len() * offsets.len());
    for i in 0..side {
        for j in 0..side {
            for (di, dj) in offsets {
                edges.push((i * side + j, ((i + di) % side) * side + (j + dj) % side));
            }
        }
    }
    let path = vec![
        nodes[0].clone(),
        nodes[side * 100 + 50].clone(),
        nodes[side * 200 + 250].clone(),
    ];
    cspace_explorer::plan::PlanOutcome {
        message: format!("{} nodes, {} edges", nodes.len(), edges.len()),
        nodes: nodes.into(),
        edges: edges.into(),
        path,
        length: 1.0,
        ..Default::default()
    }
}

/// A frame with a million-edge roadmap shown: the roadmap is drawn once into a texture off the
/// frame (on a worker, measured alone as `roadmap_raster_1m_512`; the frames meanwhile, and the
/// one uploading the picture, are timed and printed), then every frame paints one textured
/// rectangle (`ui_frame_with_1m_edge_roadmap`, the pointer moving over the panes).
fn big_roadmap(c: &mut Criterion) {
    let outcome = big_outcome();
    assert!(outcome.edges.len() >= 1_000_000);
    let mut group = c.benchmark_group("big_roadmap");
    group.sample_size(10);
    group.bench_function("roadmap_raster_1m_512", |b| {
        b.iter(|| {
            black_box(cspace_explorer::ui::paint::roadmap_image(
                [cspace_arm::JointKind::Wrapping; 2],
                [0, 1],
                &outcome.nodes,
                &outcome.edges,
                512,
            ))
        })
    });
    let mut h = headless::harness(ExplorerApp::new(Explorer::new(
        cspace_scene::Scene::seed(),
        None,
    )));
    h.state_mut().state.finish_jobs();
    h.run_steps(3);
    // The plan arrives: the next frame starts the roadmap's raster job (on a worker, sharing
    // the plan's nodes and edges; the frame does not wait).
    h.state_mut().state.show_plan(outcome);
    let first = std::time::Instant::now();
    h.step();
    let first_frame = first.elapsed();
    // Then frames until the picture is up, each timed: the one uploading it included.
    let mut slowest = std::time::Duration::ZERO;
    let mut frames = 0;
    while !h.state().has_roadmap_texture() && frames < 10_000 {
        std::thread::sleep(std::time::Duration::from_millis(5));
        let t = std::time::Instant::now();
        h.step();
        slowest = slowest.max(t.elapsed());
        frames += 1;
    }
    eprintln!(
        "1 M-edge roadmap: the plan's first frame {first_frame:?} (raster job started), then \
         {frames} frames until its texture was up {:?} after the plan, the slowest {slowest:?}",
        first.elapsed()
    );
    assert!(h.state().has_roadmap_texture(), "the roadmap is drawn");
    let view = h.state().workspace_view().expect("laid out");
    let at = view.to_screen(Point2::new(0.5, 0.5));
    let mut k = 0u32;
    group.bench_function("ui_frame_with_1m_edge_roadmap", |b| {
        b.iter(|| {
            k += 1;
            let dx = if k.is_multiple_of(2) { 3.0 } else { -3.0 };
            h.hover_at(at + egui::vec2(dx, 0.0));
            h.step();
            black_box(h.state().state.jobs().cspace_version())
        })
    });
    group.finish();
}

/// How long a cancelled plan's worker takes to stop: a 100 000-node certified PRM on the seed
/// scene, cancelled 50 ms in; timed from Cancel to the worker handing back its outcome.
fn cancel_latency(c: &mut Criterion) {
    let mut group = c.benchmark_group("cancel");
    group.sample_size(10);
    group.bench_function("cancel_to_worker_stopped_prm_100k", |b| {
        b.iter_custom(|iters| {
            let mut total = std::time::Duration::ZERO;
            for _ in 0..iters {
                let mut app = Explorer::new(cspace_scene::Scene::seed(), None);
                app.planning_mut().settings.samples = Explorer::MAX_SAMPLES;
                app.plan_now();
                std::thread::sleep(std::time::Duration::from_millis(50));
                let asked = std::time::Instant::now();
                app.cancel_plan();
                black_box(app.planning_mut().wait_cancelled());
                total += asked.elapsed();
            }
            total
        })
    });
    group.finish();
}

criterion_group!(
    benches,
    drag_refresh,
    cspace_only,
    ui_frame,
    big_roadmap,
    cancel_latency
);
criterion_main!(benches);
