//! Opens the explorer: `cargo run --release -p cspace-explorer --example explore [SCENE] [--demo]`.
//!
//! `--demo` prepares the state first: a polygon drawn, the tree circles shown, a plan made and
//! the timeline half way (what the README's screenshot shows).

use cspace_explorer::state::{Explorer, Tool};
use nalgebra::Point2;
use std::path::PathBuf;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let demo = args.iter().any(|a| a == "--demo");
    let path = args
        .iter()
        .find(|a| !a.starts_with("--"))
        .map(PathBuf::from);
    let scene = match &path {
        Some(p) => match cspace_scene::Scene::load(p) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("error: {e}");
                std::process::exit(2);
            }
        },
        None => cspace_scene::Scene::seed(),
    };
    let mut state = Explorer::new(scene, path);
    if demo {
        state.set_tool(Tool::Polygon);
        for (x, y) in [(0.62, 0.12), (0.82, 0.16), (0.74, 0.30)] {
            state.click_workspace(Point2::new(x, y));
        }
        state.press_enter();
        state.set_tool(Tool::Select);
        state.maps.tree_depth = Some(4);
        state.plan_now();
        state.finish_jobs();
        state.set_time(0.5);
    }
    if let Err(e) = cspace_explorer::run_state(state) {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}
