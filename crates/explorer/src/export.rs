//! Exporting the current panes as PNG figures (drawn by `cspace-plot`), showing what the panes
//! show, in the same palette.

use crate::ExplorerError;
use crate::plan::PlanOutcome;
use cspace_collision::World;
use cspace_map::{CspaceMap, TaskMap};
use cspace_plot::{
    CircleOverlay, CspaceFigure, CspacePathFigure, PlotError, TaskspaceFigure, WorkspaceFigure,
    WorkspacePathFigure, WorkspaceRect, render_png, render_svg, write_atomic,
};
use cspace_prm::Goal;
use cspace_prm::Path;
use nalgebra::Point2;
use std::path::PathBuf;

/// Side of the exported figures, in pixels: print resolution (about 13.5 cm at 300 dpi).
pub(crate) const EXPORT_SIZE: u32 = 1600;

/// Side of the exported SVG figures, in (CSS) pixels: vector figures for print, whose text
/// keeps its proportion to the figure (a title about 2 % of the width) at any printed size.
pub(crate) const SVG_SIZE: u32 = 800;

/// Ghosts of the arm drawn along a planned path, on the screen and in the export.
pub(crate) const GHOSTS: usize = 16;

/// A snapshot of what the panes show, owned, so the figures can be drawn on a worker thread.
#[derive(Clone, Debug)]
pub(crate) struct PaneSnapshot {
    /// The arm and obstacles.
    pub world: World,
    /// The workspace rectangle's lower-left corner.
    pub min: Point2<f64>,
    /// Its upper-right corner.
    pub max: Point2<f64>,
    /// The configuration shown.
    pub q: Vec<f64>,
    /// The back end the panes show: it decides the links drawn red, as on the screen.
    pub shown: crate::maps::Shown,
    /// The tree-circle level shown, if any.
    pub tree_depth: Option<u32>,
    /// The C-space grid shown, if computed.
    pub cspace: Option<CspaceMap>,
    /// The task-space map shown, if computed.
    pub task: Option<TaskMap>,
    /// What the C-space grid shown is a grid of (the browser's export worker computes it
    /// again from it).
    pub cspace_key: Option<crate::maps::CspaceKey>,
    /// What the task-space map shown is a map of, with its sample count (likewise).
    pub task_key: Option<(crate::maps::TaskKey, usize)>,
    /// The plan shown (roadmap and path), if any.
    pub plan: Option<PlanOutcome>,
    /// The query's start, if set.
    pub start: Option<Vec<f64>>,
    /// The query's goal, if set.
    pub goal: Option<Goal>,
}

/// The exported workspace figure: the arm alone, or the planned path swept with the arm at
/// the playback position.
#[derive(Clone, Debug)]
pub(crate) enum WorkspaceExport<'a> {
    /// No path: the arm at the configuration.
    Arm(WorkspaceFigure<'a>),
    /// A path: its ghosts and end-effector trace, the arm where the playback has it.
    Path(WorkspacePathFigure<'a>),
}

impl WorkspaceExport<'_> {
    /// Where the plot lies on a `width × height` canvas: the map from world coordinates to
    /// pixels.
    #[cfg(test)]
    pub(crate) fn frame(
        &self,
        width: u32,
        height: u32,
    ) -> Result<cspace_plot::PlotFrame, PlotError> {
        match self {
            Self::Arm(f) => f.frame(width, height),
            Self::Path(f) => f.frame(width, height),
        }
    }

    /// The figure as PNG bytes on a `width × height` canvas.
    pub(crate) fn png(&self, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
        match self {
            Self::Arm(f) => render_png(f, width, height),
            Self::Path(f) => render_png(f, width, height),
        }
    }

    /// The figure as an SVG document on a `width × height` canvas.
    pub(crate) fn svg(&self, width: u32, height: u32) -> Result<String, PlotError> {
        match self {
            Self::Arm(f) => render_svg(f, width, height),
            Self::Path(f) => render_svg(f, width, height),
        }
    }
}

/// The exported C-space figure: the map with the query and (a failed plan's) roadmap, or the
/// planned path over its roadmap.
#[derive(Clone, Debug)]
pub(crate) enum CspaceExport<'a> {
    /// No path.
    Map(CspaceFigure<'a>),
    /// A planned path.
    Path(CspacePathFigure<'a>),
}

impl CspaceExport<'_> {
    /// Where the plot lies on a `width × height` canvas: the map from the two axis joints'
    /// angles to pixels.
    #[cfg(test)]
    pub(crate) fn frame(
        &self,
        width: u32,
        height: u32,
    ) -> Result<cspace_plot::PlotFrame, PlotError> {
        match self {
            Self::Map(f) => f.frame(width, height),
            Self::Path(f) => f.frame(width, height),
        }
    }

    /// The figure as PNG bytes on a `width × height` canvas.
    pub(crate) fn png(&self, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
        match self {
            Self::Map(f) => render_png(f, width, height),
            Self::Path(f) => render_png(f, width, height),
        }
    }

    /// The figure as an SVG document on a `width × height` canvas.
    pub(crate) fn svg(&self, width: u32, height: u32) -> Result<String, PlotError> {
        match self {
            Self::Map(f) => render_svg(f, width, height),
            Self::Path(f) => render_svg(f, width, height),
        }
    }
}

impl PaneSnapshot {
    /// The planned path, when the plan found one.
    pub(crate) fn path(&self) -> Option<Path> {
        let space = self.world.arm().joint_space();
        self.plan
            .as_ref()
            .filter(|p| !p.path.is_empty())
            .map(|p| Path::new(&space, p.path.clone()))
    }

    /// The goal point, when the goal is an end-effector point.
    fn goal_point(&self) -> Option<Point2<f64>> {
        match &self.goal {
            Some(Goal::Point { target, .. }) => Some(*target),
            _ => None,
        }
    }

    /// The tree circles shown, at the configuration.
    fn circles(&self) -> Option<CircleOverlay> {
        self.tree_depth.map(|depth| {
            let tree = crate::maps::tree_at(self.world.clone(), depth);
            CircleOverlay::from_tree(&tree, &self.q, depth)
        })
    }

    /// The workspace pane as a figure, `path` being [`Self::path`]: obstacles with their
    /// numbers, the arm's reach, the tree circles when shown, the goal point when the goal is
    /// one, and with a path its [`GHOSTS`] ghosts, the end-effector trace, its start and goal
    /// and the arm at the configuration over them.
    pub(crate) fn workspace_figure<'a>(
        &'a self,
        path: Option<&'a Path>,
    ) -> Result<WorkspaceExport<'a>, ExplorerError> {
        let rect = WorkspaceRect::new(self.min, self.max)?;
        let figure = match path {
            Some(path) => {
                let mut f = WorkspacePathFigure::new(&self.world, rect, path)?
                    .colliding_by(self.shown.checker())
                    .with_ghosts(GHOSTS)
                    .with_arm(&self.q)?
                    .with_obstacle_numbers()
                    .with_reach();
                if let Some(overlay) = self.circles() {
                    f = f.with_circles(overlay);
                }
                if let Some(g) = self.goal_point() {
                    f = f.with_goal_point(g)?;
                }
                WorkspaceExport::Path(f)
            }
            None => {
                let mut f = WorkspaceFigure::new(&self.world, rect, &self.q)?
                    .colliding_by(self.shown.checker())
                    .with_obstacle_numbers()
                    .with_reach();
                if let Some(overlay) = self.circles() {
                    f = f.with_circles(overlay);
                }
                if let Some(g) = self.goal_point() {
                    f = f.with_goal_point(g)?;
                }
                WorkspaceExport::Arm(f)
            }
        };
        Ok(figure)
    }

    /// The C-space pane as a figure (`None` before the map is computed), `path` being
    /// [`Self::path`]: the map, the configuration, and the planned path over its roadmap, or
    /// without a path the query's start and goal configuration and a failed plan's roadmap.
    pub(crate) fn cspace_figure<'a>(
        &'a self,
        path: Option<&'a Path>,
    ) -> Result<Option<CspaceExport<'a>>, ExplorerError> {
        let Some(map) = &self.cspace else {
            return Ok(None);
        };
        let roadmap = self.plan.as_ref().and_then(|p| p.roadmap.as_deref());
        let figure = match path {
            Some(path) => {
                let mut f = CspacePathFigure::new(map, path)?.with_marker(&self.q)?;
                if let Some(r) = roadmap {
                    f = f.with_roadmap(r)?;
                }
                CspaceExport::Path(f)
            }
            None => {
                let mut f = CspaceFigure::new(map)?;
                if let Some(r) = roadmap {
                    f = f.with_roadmap(r)?;
                }
                if let Some(s) = &self.start {
                    f = f.with_start(s)?;
                }
                if let Some(Goal::Config(g)) = &self.goal {
                    f = f.with_goal(g)?;
                }
                CspaceExport::Map(f.with_configuration(&self.q)?)
            }
        };
        Ok(Some(figure))
    }

    /// The task-space pane as a figure (`None` before the map is computed): the map, the
    /// obstacles, the end effector and the goal point when the goal is one.
    pub(crate) fn task_figure(&self) -> Result<Option<TaskspaceFigure<'_>>, ExplorerError> {
        let Some(map) = &self.task else {
            return Ok(None);
        };
        let mut f = TaskspaceFigure::new(map, &self.world)?.with_configuration(&self.q)?;
        if let Some(g) = self.goal_point() {
            f = f.with_goal_point(g)?;
        }
        Ok(Some(f))
    }

    /// Renders the panes as the screen shows them, in the screen's colours (both draw with
    /// [`cspace_plot::palette`]), and writes `workspace.png`, `cspace.png` and `taskspace.png`
    /// into `dir` (created if missing), each atomically, at [`EXPORT_SIZE`] pixels a side (see
    /// [`Self::workspace_figure`], [`Self::cspace_figure`] and [`Self::task_figure`] for what
    /// each shows). Returns the files written; panes whose map is not computed are skipped.
    // The browser downloads figure by figure (`Self::figure_file`) instead of writing files.
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    pub(crate) fn write_pngs(&self, dir: &std::path::Path) -> Result<Vec<PathBuf>, ExplorerError> {
        self.write_as(dir, Format::Png)
    }

    /// The same figures as [`Self::write_pngs`], as SVG documents of [`SVG_SIZE`] pixels a
    /// side (`workspace.svg`, `cspace.svg`, `taskspace.svg`): for print.
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    pub(crate) fn write_svgs(&self, dir: &std::path::Path) -> Result<Vec<PathBuf>, ExplorerError> {
        self.write_as(dir, Format::Svg)
    }

    /// Both: the PNGs, then the SVGs (the Export button's files).
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    pub(crate) fn write_all(&self, dir: &std::path::Path) -> Result<Vec<PathBuf>, ExplorerError> {
        let mut out = self.write_pngs(dir)?;
        out.extend(self.write_svgs(dir)?);
        Ok(out)
    }

    /// The files the Export button makes, in order: PNGs first, then SVGs.
    // Used by the browser's export worker (`crate::web_export`).
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    pub(crate) const FILES: [&'static str; 6] = [
        "workspace.png",
        "cspace.png",
        "taskspace.png",
        "workspace.svg",
        "cspace.svg",
        "taskspace.svg",
    ];

    /// Reads the plan's roadmap from the file the browser's planning worker sent
    /// ([`crate::plan::RoadmapFile`]) when it has not been read yet, so the C-space figure
    /// shows it; nothing to do on the desktop, where the roadmap is at hand.
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    pub(crate) fn read_roadmap(&mut self) -> Result<(), ExplorerError> {
        if let Some(plan) = &mut self.plan
            && plan.roadmap.is_none()
            && let Some(file) = plan.roadmap_file.take()
        {
            let roadmap = file
                .load()
                .map_err(|e| ExplorerError::Roadmap(e.to_string()))?;
            plan.roadmap = Some(std::sync::Arc::new(roadmap));
        }
        Ok(())
    }

    /// Whether the export has figure `name` (one of [`Self::FILES`]): the C-space and task-space
    /// figures need their maps.
    // Used by the sliced export of a wasm build without the page's workers.
    #[cfg_attr(any(not(target_arch = "wasm32"), feature = "web"), allow(dead_code))]
    pub(crate) fn has_figure(&self, name: &str) -> bool {
        match name.split('.').next() {
            Some("workspace") => true,
            Some("cspace") => self.cspace.is_some(),
            Some("taskspace") => self.task.is_some(),
            _ => false,
        }
    }

    /// The bytes of figure `name` (one of [`Self::FILES`]), as [`Self::write_all`] writes it;
    /// `None` for a name it does not make or a pane without its map. The browser's export
    /// worker renders each and sends it to the page (`crate::web_export`).
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    pub(crate) fn figure_file(&self, name: &str) -> Result<Option<Vec<u8>>, ExplorerError> {
        let (pane, png) = match name.split_once('.') {
            Some((pane, "png")) => (pane, true),
            Some((pane, "svg")) => (pane, false),
            _ => return Ok(None),
        };
        let path = self.path();
        let bytes = match pane {
            "workspace" => {
                let f = self.workspace_figure(path.as_ref())?;
                if png {
                    f.png(EXPORT_SIZE, EXPORT_SIZE)?
                } else {
                    f.svg(SVG_SIZE, SVG_SIZE)?.into_bytes()
                }
            }
            "cspace" => match self.cspace_figure(path.as_ref())? {
                Some(f) if png => f.png(EXPORT_SIZE, EXPORT_SIZE)?,
                Some(f) => f.svg(SVG_SIZE, SVG_SIZE)?.into_bytes(),
                None => return Ok(None),
            },
            "taskspace" => match self.task_figure()? {
                Some(f) if png => render_png(&f, EXPORT_SIZE, EXPORT_SIZE)?,
                Some(f) => render_svg(&f, SVG_SIZE, SVG_SIZE)?.into_bytes(),
                None => return Ok(None),
            },
            _ => return Ok(None),
        };
        Ok(Some(bytes))
    }

    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    fn write_as(
        &self,
        dir: &std::path::Path,
        format: Format,
    ) -> Result<Vec<PathBuf>, ExplorerError> {
        let mut out = Vec::new();
        let mut write = |name: &str, bytes: Vec<u8>| -> Result<(), ExplorerError> {
            let path = dir.join(name);
            write_atomic(&path, &bytes)?;
            out.push(path);
            Ok(())
        };
        let path = self.path();
        let workspace = self.workspace_figure(path.as_ref())?;
        let cspace = self.cspace_figure(path.as_ref())?;
        let task = self.task_figure()?;
        match format {
            Format::Png => {
                let size = EXPORT_SIZE;
                write("workspace.png", workspace.png(size, size)?)?;
                if let Some(figure) = cspace {
                    write("cspace.png", figure.png(size, size)?)?;
                }
                if let Some(figure) = task {
                    write("taskspace.png", render_png(&figure, size, size)?)?;
                }
            }
            Format::Svg => {
                let size = SVG_SIZE;
                write("workspace.svg", workspace.svg(size, size)?.into_bytes())?;
                if let Some(figure) = cspace {
                    write("cspace.svg", figure.svg(size, size)?.into_bytes())?;
                }
                if let Some(figure) = task {
                    write(
                        "taskspace.svg",
                        render_svg(&figure, size, size)?.into_bytes(),
                    )?;
                }
            }
        }
        Ok(out)
    }
}

/// What the figures are written as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(target_arch = "wasm32", allow(dead_code))]
enum Format {
    Png,
    Svg,
}
