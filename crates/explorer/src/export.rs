//! Exporting the current panes as PNG figures (drawn by `cspace-plot`).

use crate::ExplorerError;
use crate::state::Explorer;
use cspace_collision::World;
use cspace_map::{CspaceMap, TaskMap};
use cspace_plot::{
    CircleOverlay, CspaceFigure, TaskspaceFigure, WorkspaceFigure, WorkspaceRect, render_png,
    write_atomic,
};
use nalgebra::Point2;
use std::path::{Path, PathBuf};

/// Side of the exported figures, in pixels.
pub const EXPORT_SIZE: u32 = 800;

/// A snapshot of what the panes show, owned, so the figures can be drawn on a worker thread.
#[derive(Clone, Debug)]
pub struct PaneSnapshot {
    /// The arm and obstacles.
    pub world: World,
    /// The workspace rectangle's lower-left corner.
    pub min: Point2<f64>,
    /// Its upper-right corner.
    pub max: Point2<f64>,
    /// The configuration shown.
    pub q: Vec<f64>,
    /// The tree-circle level shown, if any.
    pub tree_depth: Option<u32>,
    /// The C-space grid shown, if computed.
    pub cspace: Option<CspaceMap>,
    /// The task-space map shown, if computed.
    pub task: Option<TaskMap>,
}

impl PaneSnapshot {
    /// What `state`'s panes show now.
    pub fn of(state: &Explorer) -> Self {
        let scene = state.scene();
        Self {
            world: scene.world(),
            min: scene.workspace.min,
            max: scene.workspace.max,
            q: state.configuration().to_vec(),
            tree_depth: state.maps.tree_depth,
            cspace: state.cspace().map(|v| v.map.clone()),
            task: state.task().map(|v| v.map.clone()),
        }
    }

    /// Renders the panes (workspace with the arm and tree circles, C-space with the current
    /// configuration, task space with the end effector) and writes `workspace.png`,
    /// `cspace.png` and `taskspace.png` into `dir` (created if missing), each atomically.
    /// Returns the files written; panes whose map is not computed are skipped.
    pub fn write_pngs(&self, dir: &Path) -> Result<Vec<PathBuf>, ExplorerError> {
        let q = &self.q;
        let mut out = Vec::new();
        let mut write = |name: &str, bytes: Vec<u8>| -> Result<(), ExplorerError> {
            let path = dir.join(name);
            write_atomic(&path, &bytes)?;
            out.push(path);
            Ok(())
        };
        let rect = WorkspaceRect::new(self.min, self.max)?;
        let mut figure = WorkspaceFigure::new(&self.world, rect, q)?;
        if let Some(depth) = self.tree_depth {
            let tree = crate::maps::tree_at(self.world.clone(), depth);
            figure = figure.with_circles(CircleOverlay::from_tree(&tree, q, depth));
        }
        write(
            "workspace.png",
            render_png(&figure, EXPORT_SIZE, EXPORT_SIZE)?,
        )?;
        if let Some(map) = &self.cspace {
            let figure = CspaceFigure::new(map)?.with_configuration(q)?;
            write("cspace.png", render_png(&figure, EXPORT_SIZE, EXPORT_SIZE)?)?;
        }
        if let Some(map) = &self.task {
            let figure = TaskspaceFigure::new(map, &self.world)?.with_configuration(q)?;
            write(
                "taskspace.png",
                render_png(&figure, EXPORT_SIZE, EXPORT_SIZE)?,
            )?;
        }
        Ok(out)
    }
}

/// Writes the panes of `state` as they are now into `dir`, on the calling thread (see
/// [`PaneSnapshot::write_pngs`]; the UI uses [`Explorer::export_now`], which runs it on a
/// worker thread).
pub fn export_panes(state: &Explorer, dir: &Path) -> Result<Vec<PathBuf>, ExplorerError> {
    PaneSnapshot::of(state).write_pngs(dir)
}
