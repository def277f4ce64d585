//! Exporting the current panes as PNG figures (drawn by `cspace-plot`).

use crate::ExplorerError;
use crate::state::Explorer;
use cspace_collision::CircleTree;
use cspace_plot::{
    CircleOverlay, CspaceFigure, TaskspaceFigure, WorkspaceFigure, WorkspaceRect, render_png,
    write_atomic,
};
use std::path::{Path, PathBuf};

/// Side of the exported figures, in pixels.
pub const EXPORT_SIZE: u32 = 800;

/// Renders the three panes as they are now (workspace with the arm and tree circles, C-space
/// with the current configuration, task space with the end effector) and writes
/// `workspace.png`, `cspace.png` and `taskspace.png` into `dir` (created if missing), each
/// atomically. Returns the files written. Panes whose map is not computed yet are skipped.
pub fn export_panes(state: &Explorer, dir: &Path) -> Result<Vec<PathBuf>, ExplorerError> {
    let scene = state.scene();
    let world = scene.world();
    let q = state.configuration();
    let mut out = Vec::new();
    let mut write = |name: &str, bytes: Vec<u8>| -> Result<(), ExplorerError> {
        let path = dir.join(name);
        write_atomic(&path, &bytes)?;
        out.push(path);
        Ok(())
    };

    let rect = WorkspaceRect::new(scene.workspace.min, scene.workspace.max)?;
    let mut figure = WorkspaceFigure::new(&world, rect, q)?;
    if let Some(depth) = state.maps.tree_depth {
        let tree = CircleTree::new(world.clone(), depth);
        figure = figure.with_circles(CircleOverlay::from_tree(&tree, q, depth));
    }
    write(
        "workspace.png",
        render_png(&figure, EXPORT_SIZE, EXPORT_SIZE)?,
    )?;

    if let Some(view) = state.cspace() {
        let figure = CspaceFigure::new(&view.map)?.with_configuration(q)?;
        write("cspace.png", render_png(&figure, EXPORT_SIZE, EXPORT_SIZE)?)?;
    }
    if let Some(view) = state.task() {
        let figure = TaskspaceFigure::new(&view.map, &world)?.with_configuration(q)?;
        write(
            "taskspace.png",
            render_png(&figure, EXPORT_SIZE, EXPORT_SIZE)?,
        )?;
    }
    Ok(out)
}
