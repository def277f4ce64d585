//! The explore composite: workspace, task space and C-space side by side for one configuration.

use crate::layout::{Panel, PlotFrame};
use crate::{CspaceFigure, Figure, PlotError, TaskspaceFigure, WorkspaceFigure};
use plotters::coord::Shift;
use plotters::drawing::DrawingArea;
use plotters::prelude::DrawingBackend;

/// The study's interactive demonstration as one picture: the workspace with the arm, the task
/// space with its end effector, and the C-space with its configuration, in three panels of
/// equal width from left to right.
///
/// Build the three figures for the same configuration (`with_configuration` on the task-space
/// and C-space ones); [`ExploreFigure::new`] checks nothing more than that they exist.
#[derive(Clone, Debug)]
pub struct ExploreFigure<'a> {
    /// The left panel.
    pub workspace: WorkspaceFigure<'a>,
    /// The middle panel.
    pub taskspace: TaskspaceFigure<'a>,
    /// The right panel.
    pub cspace: CspaceFigure<'a>,
}

impl<'a> ExploreFigure<'a> {
    /// The composite of three figures.
    pub fn new(
        workspace: WorkspaceFigure<'a>,
        taskspace: TaskspaceFigure<'a>,
        cspace: CspaceFigure<'a>,
    ) -> Self {
        Self {
            workspace,
            taskspace,
            cspace,
        }
    }

    /// The plot frames of the three panels (workspace, task space, C-space) on a
    /// `width × height` canvas.
    pub fn frames(&self, width: u32, height: u32) -> Result<[PlotFrame; 3], PlotError> {
        let panels = Panel::columns(width, height, 3);
        Ok([
            self.workspace.frame_in(panels[0])?,
            self.taskspace.frame_in(panels[1])?,
            self.cspace.frame_in(panels[2])?,
        ])
    }
}

impl Figure for ExploreFigure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: Panel,
    ) -> Result<(), PlotError> {
        let w = panel.width / 3;
        let sub = |i: i32| Panel {
            x: panel.x + i * w,
            y: panel.y,
            width: if i == 2 { panel.width - 2 * w } else { w },
            height: panel.height,
        };
        self.workspace.draw(root, sub(0))?;
        self.taskspace.draw(root, sub(1))?;
        self.cspace.draw(root, sub(2))
    }
}
