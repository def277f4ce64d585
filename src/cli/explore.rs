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
}

/// Runs `cspace explore`: opens the window, or says clearly why it cannot.
pub fn run(args: ExploreArgs) -> CliResult {
    let loaded = load_scene(args.scene.as_deref())?;
    cspace_explorer::run(loaded.scene, loaded.path).map_err(failed)
}
