//! Obstacle edits through the scene editor, each keeping the maps, the checkers and a
//! running plan in step (see [`Explorer::edited`]).

use super::Explorer;
use super::status::Cause;
use super::{DragTarget, Drawing, Tool};
use cspace_collision::Obstacle;
use cspace_scene::Scene;
use nalgebra::{Point2, Vector2};

impl Explorer {
    /// Sets the pick radius (the UI keeps it at a few pixels).
    pub fn set_pick_radius(&mut self, r: f64) {
        if r.is_finite() && r > 0.0 {
            self.edit.pick_radius = r;
        }
    }

    /// Switches tool, dropping any shape in progress.
    pub fn set_tool(&mut self, tool: Tool) {
        self.edit.set_tool(tool);
    }

    /// The pointer moved to `p` in the workspace (the live radius line follows it).
    pub fn move_pointer(&mut self, p: Point2<f64>) {
        self.edit.move_pointer(p);
    }

    /// A click at `p` in the workspace, by the active tool: place a disc's centre or finish it,
    /// add a polygon vertex or close the polygon on its first vertex, or select the obstacle
    /// under the pointer.
    pub fn click_workspace(&mut self, p: Point2<f64>) {
        let obstacles = self.scene().obstacles.len();
        let r = self.edited(|e| e.click(p));
        if self.scene().obstacles.len() != obstacles {
            self.status.clear();
        }
        self.report(r);
    }

    /// Enter: closes the polygon being drawn (with at least 3 vertices).
    pub fn press_enter(&mut self) {
        let obstacles = self.scene().obstacles.len();
        let r = self.edited(|e| e.close_polygon());
        if self.scene().obstacles.len() != obstacles {
            self.status.clear();
        }
        self.report(r);
    }

    /// Escape: drops the shape in progress, or the selection.
    pub fn press_escape(&mut self) {
        self.edit.escape();
    }

    /// Backspace: removes the last vertex of the polygon being drawn (dropping the polygon
    /// with its last vertex), or, when nothing is being drawn, deletes the selection.
    pub fn press_backspace(&mut self) {
        if !self.edit.remove_last_vertex() {
            self.delete_selected();
        }
    }

    /// A click at `p` (world coordinates, anywhere in the panes) outside the workspace pane:
    /// finishes a disc being drawn with its rim at `p` moved onto the workspace's edge (a
    /// click that misses the pane is still meant as the rim); does nothing otherwise.
    pub fn click_outside_workspace(&mut self, p: Point2<f64>) {
        if let Drawing::Circle { .. } = self.edit.drawing() {
            let ws = self.scene().workspace;
            let q = Point2::new(p.x.clamp(ws.min.x, ws.max.x), p.y.clamp(ws.min.y, ws.max.y));
            self.click_workspace(q);
        }
    }

    /// Adds obstacle `o` (one undo step, coordinates rounded to 0.1 mm) and selects it.
    pub fn add_obstacle(&mut self, o: Obstacle) {
        self.edited(|e| e.add_obstacle(o));
        self.status.clear();
    }

    /// Replaces every obstacle by the original study's default obstacles (the seed scene's three
    /// discs), as one undo step: what the study meant to happen when no obstacles were drawn.
    pub fn load_study_obstacles(&mut self) {
        self.edited(|e| e.replace_obstacles(Scene::seed().obstacles));
        self.say("loaded the study's default obstacles", Cause::Plain);
    }

    /// Moves obstacle `i` by `delta`. Successive moves of one drag form one undo step.
    pub fn drag_obstacle(&mut self, i: usize, delta: Vector2<f64>) {
        self.edited(|e| e.move_obstacle(i, delta));
    }

    /// Scales obstacle `i` by `factor` about its centre (a disc's radius, a polygon's vertices
    /// about their mean). One undo step.
    pub fn resize_obstacle(&mut self, i: usize, factor: f64) {
        self.edited(|e| e.resize_obstacle(i, factor));
    }

    /// Sets the radius of disc `i` (ignored for polygons and bad radii). Successive calls on the
    /// same disc form one undo step.
    pub fn set_radius(&mut self, i: usize, radius: f64) {
        self.edited(|e| e.set_radius(i, radius));
    }

    /// Moves vertex `k` of polygon `i` to `p` (ignored when the polygon would stop being simple).
    /// Successive moves of the same vertex form one undo step.
    pub fn move_vertex(&mut self, i: usize, k: usize, p: Point2<f64>) {
        let r = self.edited(|e| e.move_vertex(i, k, p));
        self.report(r);
    }

    /// Deletes obstacle `i`.
    pub fn delete_obstacle(&mut self, i: usize) {
        self.edited(|e| e.delete_obstacle(i));
    }

    /// Deletes the selected obstacle.
    pub fn delete_selected(&mut self) {
        if let Some(i) = self.edit.selected() {
            self.delete_obstacle(i);
        }
    }

    /// Undoes the last obstacle edit.
    pub fn undo(&mut self) {
        self.edited(|e| e.undo());
    }

    /// Redoes the last undone edit.
    pub fn redo(&mut self) {
        self.edited(|e| e.redo());
    }

    /// A press at `p` in the workspace with the select tool: starts dragging the end effector
    /// when `p` is near it, else the rim of the selected disc (resizing it) or a vertex of the
    /// selected polygon, else the obstacle under `p` (which becomes selected and moves).
    pub fn begin_drag(&mut self, p: Point2<f64>) -> Option<DragTarget> {
        let tip = self.end_effector();
        self.edit.begin_drag(p, tip)
    }

    /// The pointer, pressed, moved to `p`: what is dragged follows it exactly (an obstacle
    /// moves by the pointer's displacement since the press or the last call).
    pub fn drag_to(&mut self, p: Point2<f64>) {
        match self.edited(|e| e.drag_to(p)) {
            Ok(Some(target)) => self.drag_end_effector(target, self.elbow),
            Ok(None) => {}
            Err(e) => self.say(e, Cause::Plain),
        }
    }

    /// The pointer was released.
    pub fn end_drag(&mut self) {
        self.edit.end_drag();
    }
}
