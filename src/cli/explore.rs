//! `cspace explore`: the interactive explorer.

use super::common::load_scene;
use super::error::{CliResult, failed};
use clap::Args;
use std::path::PathBuf;

/// Arguments of `cspace explore`.
#[derive(Args, Debug)]
pub struct ExploreArgs {
    /// Scene file to open (TOML, or JSON by extension); the embedded seed scene when omitted.
    pub scene: Option<PathBuf>,
    /// Open with no obstacles: the study's start (its Figure 2). The "Study obstacles" button
    /// loads the study's default obstacles.
    #[arg(long)]
    pub empty: bool,
}

/// Runs `cspace explore`: opens the window, or says clearly why it cannot.
pub fn run(args: ExploreArgs) -> CliResult {
    let loaded = load_scene(args.scene.as_deref())?;
    let mut scene = loaded.scene;
    if args.empty {
        scene.obstacles.clear();
        // Not the scene it came from any more: its name (and the file Save proposes) says so.
        scene.name = format!("{}-empty", scene.name);
    }
    cspace_explorer::run(scene, loaded.path).map_err(failed)
}
