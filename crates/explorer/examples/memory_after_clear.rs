//! What the explorer holds in memory after a big plan and after Clear:
//! `cargo run --release -p cspace-explorer --example memory_after_clear [SAMPLES]` (default
//! 100 000, the explorer's most).
//!
//! Drives the real UI headless (egui_kittest, no GPU) on the seed scene: a certified PRM* plan
//! of SAMPLES samples, frames until its roadmap texture is up, then Clear and a few frames.
//! Prints the process's resident memory (`VmRSS`) and its peak (`VmHWM`) from
//! `/proc/self/status` at each step (Linux; elsewhere it prints nothing to measure), and how
//! many roadmap nodes and edges the state still holds after Clear (none: what stays resident is
//! the allocator's, not the explorer's).

use cspace_explorer::headless;
use cspace_explorer::state::Explorer;
use cspace_explorer::ui::ExplorerApp;

/// `(VmRSS, VmHWM)` in MiB, when the system tells.
fn rss() -> Option<(f64, f64)> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let field = |name: &str| -> Option<f64> {
        let line = status.lines().find(|l| l.starts_with(name))?;
        let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some(kb / 1024.0)
    };
    Some((field("VmRSS:")?, field("VmHWM:")?))
}

fn report(what: &str) {
    match rss() {
        Some((now, peak)) => println!("{what:<44} RSS {now:8.1} MiB   peak {peak:8.1} MiB"),
        None => println!("{what:<44} (no /proc/self/status here)"),
    }
}

fn main() {
    let samples: usize = match std::env::args().nth(1).map(|s| s.parse()) {
        None => Explorer::MAX_SAMPLES,
        Some(Ok(n)) => n,
        Some(Err(_)) => {
            eprintln!("error: SAMPLES must be a count");
            std::process::exit(2);
        }
    };
    report("start");
    let mut state = Explorer::new(cspace_scene::Scene::seed(), None);
    state.planning_mut().settings.planner = "prm-star";
    state.set_samples(samples as f64);
    let mut h = headless::harness(ExplorerApp::new(state));
    h.state_mut().state.finish_jobs();
    h.step();
    report("window up, maps computed");
    let t = std::time::Instant::now();
    h.state_mut().state.plan_now();
    h.state_mut().state.finish_jobs();
    let (nodes, edges) = h
        .state()
        .state
        .planning()
        .outcome()
        .map_or((0, 0), |p| (p.nodes.len(), p.edges.len()));
    println!(
        "planned in {:.1} s: {nodes} nodes, {edges} edges; {}",
        t.elapsed().as_secs_f64(),
        h.state().state.status()
    );
    report("after the plan");
    let mut frames = 0;
    while !h.state().has_roadmap_texture() && frames < 10_000 {
        std::thread::sleep(std::time::Duration::from_millis(5));
        h.step();
        frames += 1;
    }
    report("roadmap texture up");
    h.state_mut().state.clear_plan();
    h.run_steps(3);
    let held = h
        .state()
        .state
        .planning()
        .outcome()
        .map_or(0, |p| p.nodes.len() + p.edges.len());
    println!(
        "after Clear the state holds {held} roadmap nodes and edges, texture {}, raster job {}",
        if h.state().has_roadmap_texture() {
            "kept"
        } else {
            "freed"
        },
        if h.state().roadmap_pending() {
            "running"
        } else {
            "none"
        }
    );
    report("after Clear");
}
