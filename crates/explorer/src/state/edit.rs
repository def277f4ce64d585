//! Scene editing and its history: the tool and the shape being drawn, the selection, dragging
//! obstacles and their handles, undo and redo. Knows nothing of maps, plans or the arm's pose;
//! the explorer asks it for edits and reads its generation counter to know when the scene
//! changed.

use cspace_collision::{Circle, Obstacle, Polygon, ShapeError};
use cspace_scene::Scene;
use nalgebra::{Point2, Vector2};

/// What a click in the workspace does.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Tool {
    /// Select obstacles and drag them, or drag the end effector.
    #[default]
    Select,
    /// Draw a disc: click the centre, move, click to set the radius.
    Circle,
    /// Draw a polygon: click its vertices, close it on the first vertex or with Enter.
    Polygon,
}

/// A shape being drawn.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Drawing {
    /// Nothing in progress.
    #[default]
    None,
    /// A disc whose centre is placed; its radius follows the pointer.
    Circle {
        /// The centre.
        center: Point2<f64>,
    },
    /// A polygon with these vertices so far.
    Polygon {
        /// The vertices placed.
        vertices: Vec<Point2<f64>>,
    },
}

/// What a press-and-drag in the workspace moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum DragTarget {
    /// The obstacle of this index (moved).
    Obstacle(usize),
    /// The rim of the selected disc of this index (resized).
    Rim(usize),
    /// Vertex `.1` of the selected polygon `.0` (moved).
    Vertex(usize, usize),
    /// The arm's end effector (inverse kinematics).
    EndEffector,
}

/// A continuous edit: successive changes of the same kind to the same obstacle (the moves of one
/// drag, the radius slider being dragged) form one undo step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Edit {
    Move(usize),
    Radius(usize),
    Vertex(usize, usize),
}

/// Most undo steps kept.
const MAX_UNDO: usize = 500;

/// New obstacles' coordinates are rounded to this (0.1 mm in metres), so saved scenes read
/// `0.5123`, not sixteen digits.
pub(crate) const COORDINATE_STEP: f64 = 1e-4;

/// Rounds `x` to [`COORDINATE_STEP`].
pub(crate) fn round_coordinate(x: f64) -> f64 {
    let r = (x / COORDINATE_STEP).round() * COORDINATE_STEP;
    // Strip the binary noise of the multiplication (0.1234000000001).
    format!("{r:.4}").parse().unwrap_or(r)
}

fn round_point(p: Point2<f64>) -> Point2<f64> {
    Point2::new(round_coordinate(p.x), round_coordinate(p.y))
}

/// Rounds the coordinates of `o` to [`COORDINATE_STEP`]; `o` itself when rounding would make it
/// invalid (a disc of radius below the step, a polygon whose vertices merge).
pub(crate) fn round_obstacle(o: Obstacle) -> Obstacle {
    let rounded = match &o {
        Obstacle::Circle(c) => {
            Circle::new(round_point(c.center), round_coordinate(c.radius)).map(Obstacle::Circle)
        }
        Obstacle::Polygon(p) => {
            Polygon::new(p.vertices().iter().map(|v| round_point(*v)).collect())
                .map(Obstacle::Polygon)
        }
        // A sensor's points stay as measured.
        Obstacle::Points(_) => return o,
    };
    match rounded {
        Ok(r) if !matches!(&r, Obstacle::Circle(c) if c.radius <= 0.0) => r,
        _ => o,
    }
}

/// What is wrong with a polygon, in the explorer's words: edges and vertices numbered from 1
/// in the order they were clicked, as obstacles are.
pub(crate) fn polygon_problem(e: &ShapeError) -> String {
    match e {
        ShapeError::SelfIntersecting { first, second } => format!(
            "edges {} and {} cross (edge k joins vertex k to the next; numbered from 1): a polygon \
             must be simple",
            first + 1,
            second + 1
        ),
        ShapeError::RepeatedVertex { first, second } => format!(
            "vertices {} and {} are the same point (numbered from 1)",
            first + 1,
            second + 1
        ),
        other => other.to_string(),
    }
}

/// The scene being edited and everything about editing it.
#[derive(Clone, Debug)]
pub struct SceneEditor {
    scene: Scene,
    tool: Tool,
    drawing: Drawing,
    pointer: Option<Point2<f64>>,
    selected: Option<usize>,
    undo: Vec<Vec<Obstacle>>,
    redo: Vec<Vec<Obstacle>>,
    drag: Option<DragTarget>,
    drag_last: Point2<f64>,
    last_edit: Option<Edit>,
    generation: u64,
    /// How near (in world units) a click must be to a vertex or the end effector to pick it.
    pub pick_radius: f64,
}

impl SceneEditor {
    /// Editing `scene`, nothing selected, an empty history.
    pub(crate) fn new(scene: Scene) -> Self {
        let d = scene.workspace.max - scene.workspace.min;
        let pick_radius = 0.015 * d.x.max(d.y);
        Self {
            scene,
            tool: Tool::Select,
            drawing: Drawing::None,
            pointer: None,
            selected: None,
            undo: Vec::new(),
            redo: Vec::new(),
            drag: None,
            drag_last: Point2::origin(),
            last_edit: None,
            generation: 0,
            pick_radius,
        }
    }

    /// The scene as edited.
    pub(crate) fn scene(&self) -> &Scene {
        &self.scene
    }
    /// The active tool.
    pub(crate) fn tool(&self) -> Tool {
        self.tool
    }
    /// The shape being drawn.
    pub fn drawing(&self) -> &Drawing {
        &self.drawing
    }
    /// The last pointer position in the workspace.
    pub fn pointer(&self) -> Option<Point2<f64>> {
        self.pointer
    }
    /// The selected obstacle.
    pub fn selected(&self) -> Option<usize> {
        self.selected
    }
    /// Bumped on every obstacle edit, so caches know they are stale.
    pub(crate) fn generation(&self) -> u64 {
        self.generation
    }
    /// Starts the generation at `g` (a freshly opened scene differs from the one before).
    pub(crate) fn set_generation(&mut self, g: u64) {
        self.generation = g;
    }
    /// Whether there is something to undo.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }
    /// Whether there is something to redo.
    pub(crate) fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }
    /// The active drag, if any.
    pub(crate) fn dragging(&self) -> Option<DragTarget> {
        self.drag
    }

    /// The obstacle under `p`, the topmost (last drawn) first.
    pub(crate) fn obstacle_at(&self, p: Point2<f64>) -> Option<usize> {
        let tol = self.pick_radius * 0.5;
        self.scene.obstacles.iter().rposition(|o| match o {
            Obstacle::Circle(c) => (p - c.center).norm() <= c.radius + tol,
            Obstacle::Polygon(poly) => poly.contains(p),
            // A scan is read from its file, not edited: clicks go through it.
            Obstacle::Points(_) => false,
        })
    }

    /// Switches tool, dropping any shape in progress.
    pub(crate) fn set_tool(&mut self, tool: Tool) {
        self.tool = tool;
        self.drawing = Drawing::None;
    }

    /// The pointer moved to `p` in the workspace (the live radius line follows it).
    pub(crate) fn move_pointer(&mut self, p: Point2<f64>) {
        self.pointer = Some(p);
    }

    /// A click at `p` by the active tool: place a disc's centre or finish it, add a polygon
    /// vertex or close the polygon on its first vertex, or select the obstacle under `p`.
    /// `Err` carries a sentence for the status line.
    pub(crate) fn click(&mut self, p: Point2<f64>) -> Result<(), String> {
        self.pointer = Some(p);
        match self.tool {
            Tool::Select => self.selected = self.obstacle_at(p),
            Tool::Circle => match std::mem::take(&mut self.drawing) {
                Drawing::Circle { center } => {
                    let radius = (p - center).norm();
                    match Circle::new(center, radius) {
                        Ok(c) if radius > 1e-6 => self.add_obstacle(Obstacle::Circle(c)),
                        _ => {
                            self.drawing = Drawing::Circle { center };
                            return Err("a disc needs a radius above zero: click farther from \
                                        the centre"
                                .into());
                        }
                    }
                }
                _ => self.drawing = Drawing::Circle { center: p },
            },
            Tool::Polygon => {
                let mut vertices = match std::mem::take(&mut self.drawing) {
                    Drawing::Polygon { vertices } => vertices,
                    _ => Vec::new(),
                };
                if vertices.len() >= 3 && (p - vertices[0]).norm() <= self.pick_radius {
                    self.drawing = Drawing::Polygon { vertices };
                    return self.close_polygon();
                }
                // A double click on the same spot adds no second vertex.
                if !vertices
                    .last()
                    .is_some_and(|v| (p - v).norm() <= self.pick_radius * 0.1)
                {
                    vertices.push(p);
                }
                self.drawing = Drawing::Polygon { vertices };
            }
        }
        Ok(())
    }

    /// Closes the polygon being drawn (it needs at least 3 vertices and no crossing edges).
    pub(crate) fn close_polygon(&mut self) -> Result<(), String> {
        if let Drawing::Polygon { vertices } = std::mem::take(&mut self.drawing) {
            if vertices.len() < 3 {
                let n = vertices.len();
                self.drawing = Drawing::Polygon { vertices };
                return Err(format!("a polygon needs at least 3 vertices, it has {n}"));
            }
            match Polygon::new(vertices.clone()) {
                Ok(poly) => self.add_obstacle(Obstacle::Polygon(poly)),
                Err(e) => {
                    self.drawing = Drawing::Polygon { vertices };
                    return Err(format!("polygon refused: {}", polygon_problem(&e)));
                }
            }
        }
        Ok(())
    }

    /// Removes the last vertex of the polygon being drawn (the polygon goes with its last
    /// vertex). Returns whether a polygon was being drawn.
    pub(crate) fn remove_last_vertex(&mut self) -> bool {
        let Drawing::Polygon { vertices } = &mut self.drawing else {
            return false;
        };
        vertices.pop();
        if vertices.is_empty() {
            self.drawing = Drawing::None;
        }
        true
    }

    /// Drops the shape in progress, or when there is none the selection.
    pub(crate) fn escape(&mut self) {
        if self.drawing == Drawing::None {
            self.selected = None;
        }
        self.drawing = Drawing::None;
    }

    /// Takes an undo snapshot unless `edit` continues the last edit.
    fn begin_edit(&mut self, edit: Edit) {
        if self.last_edit != Some(edit) {
            self.snapshot();
        }
        self.last_edit = Some(edit);
    }

    fn snapshot(&mut self) {
        self.last_edit = None;
        self.undo.push(self.scene.obstacles.clone());
        self.redo.clear();
        if self.undo.len() > MAX_UNDO {
            self.undo.remove(0);
        }
    }

    fn touch(&mut self) {
        self.generation += 1;
    }

    /// Adds obstacle `o` (one undo step, coordinates rounded to [`COORDINATE_STEP`]) and
    /// selects it.
    pub(crate) fn add_obstacle(&mut self, o: Obstacle) {
        self.snapshot();
        self.scene.obstacles.push(round_obstacle(o));
        self.selected = Some(self.scene.obstacles.len() - 1);
        self.touch();
    }

    /// Replaces every obstacle by `obstacles`, as one undo step.
    pub(crate) fn replace_obstacles(&mut self, obstacles: Vec<Obstacle>) {
        self.snapshot();
        self.scene.obstacles = obstacles;
        self.selected = None;
        self.touch();
    }

    /// Moves obstacle `i` by `delta`. Successive moves of one drag form one undo step.
    pub(crate) fn move_obstacle(&mut self, i: usize, delta: Vector2<f64>) {
        let Some(o) = self.scene.obstacles.get(i) else {
            return;
        };
        // An obstacle dragged off the pane would vanish yet stay in the scene: its centre
        // stays inside the workspace.
        let ws = self.scene.workspace;
        let centre = cspace_plot::obstacle_label_point(o);
        let target = centre + delta;
        let clamped = Point2::new(
            target.x.clamp(ws.min.x, ws.max.x),
            target.y.clamp(ws.min.y, ws.max.y),
        );
        let delta = delta + (clamped - target);
        if delta == Vector2::zeros() {
            return;
        }
        let moved = match o {
            Obstacle::Circle(c) => Circle::new(c.center + delta, c.radius).map(Obstacle::Circle),
            Obstacle::Polygon(p) => Polygon::new(p.vertices().iter().map(|v| v + delta).collect())
                .map(Obstacle::Polygon),
            Obstacle::Points(_) => return,
        };
        let Ok(moved) = moved else {
            return;
        };
        self.begin_edit(Edit::Move(i));
        self.scene.obstacles[i] = moved;
        self.touch();
    }

    /// Scales obstacle `i` by `factor` about its centre (a disc's radius, a polygon's vertices
    /// about their mean). One undo step.
    pub(crate) fn resize_obstacle(&mut self, i: usize, factor: f64) {
        let Some(o) = self.scene.obstacles.get(i) else {
            return;
        };
        if !factor.is_finite() || factor <= 0.0 {
            return;
        }
        let resized = match o {
            Obstacle::Circle(c) => Circle::new(c.center, c.radius * factor).map(Obstacle::Circle),
            Obstacle::Polygon(p) => {
                let n = p.vertices().len() as f64;
                let mean = p
                    .vertices()
                    .iter()
                    .fold(Vector2::zeros(), |s, v| s + v.coords)
                    / n;
                let c = Point2::from(mean);
                Polygon::new(p.vertices().iter().map(|v| c + (v - c) * factor).collect())
                    .map(Obstacle::Polygon)
            }
            Obstacle::Points(_) => return,
        };
        if let Ok(r) = resized {
            self.snapshot();
            self.scene.obstacles[i] = r;
            self.touch();
        }
    }

    /// Sets the radius of disc `i` (ignored for polygons and bad radii). Successive calls on the
    /// same disc form one undo step.
    pub(crate) fn set_radius(&mut self, i: usize, radius: f64) {
        if let Some(Obstacle::Circle(c)) = self.scene.obstacles.get(i)
            && let Ok(new) = Circle::new(c.center, round_coordinate(radius))
            && c.radius != new.radius
        {
            self.begin_edit(Edit::Radius(i));
            self.scene.obstacles[i] = Obstacle::Circle(new);
            self.touch();
        }
    }

    /// Moves vertex `k` of polygon `i` to `p` (refused when the polygon would stop being
    /// simple). Successive moves of the same vertex form one undo step.
    pub(crate) fn move_vertex(&mut self, i: usize, k: usize, p: Point2<f64>) -> Result<(), String> {
        let Some(Obstacle::Polygon(poly)) = self.scene.obstacles.get(i) else {
            return Ok(());
        };
        let mut vertices = poly.vertices().to_vec();
        let Some(v) = vertices.get_mut(k) else {
            return Ok(());
        };
        *v = p;
        match Polygon::new(vertices) {
            Ok(moved) => {
                self.begin_edit(Edit::Vertex(i, k));
                self.scene.obstacles[i] = Obstacle::Polygon(moved);
                self.touch();
                Ok(())
            }
            Err(e) => Err(format!("vertex not moved: {}", polygon_problem(&e))),
        }
    }

    /// Deletes obstacle `i`.
    pub(crate) fn delete_obstacle(&mut self, i: usize) {
        if i < self.scene.obstacles.len() {
            self.snapshot();
            self.scene.obstacles.remove(i);
            self.selected = None;
            self.touch();
        }
    }

    /// Undoes the last obstacle edit.
    pub(crate) fn undo(&mut self) {
        if let Some(prev) = self.undo.pop() {
            let now = std::mem::replace(&mut self.scene.obstacles, prev);
            self.redo.push(now);
            self.after_history_step();
        }
    }

    /// Redoes the last undone edit.
    pub(crate) fn redo(&mut self) {
        if let Some(next) = self.redo.pop() {
            let now = std::mem::replace(&mut self.scene.obstacles, next);
            self.undo.push(now);
            self.after_history_step();
        }
    }

    fn after_history_step(&mut self) {
        self.last_edit = None;
        if self
            .selected
            .is_some_and(|i| i >= self.scene.obstacles.len())
        {
            self.selected = None;
        }
        self.drawing = Drawing::None;
        self.touch();
    }

    /// A press at `p` with the select tool: picks the end effector when `p` is within the pick
    /// radius of `end_effector`, else the rim of the selected disc (resizing it) or a vertex of
    /// the selected polygon, else the obstacle under `p` (which becomes selected and moves).
    pub(crate) fn begin_drag(
        &mut self,
        p: Point2<f64>,
        end_effector: Point2<f64>,
    ) -> Option<DragTarget> {
        self.end_drag();
        if self.tool != Tool::Select {
            return None;
        }
        self.pointer = Some(p);
        self.drag_last = p;
        let handle = self.selected.and_then(|i| {
            match self.scene.obstacles.get(i)? {
                Obstacle::Circle(c) => {
                    ((p - c.center).norm() - c.radius).abs() <= self.pick_radius * 0.6
                        && (p - c.center).norm() > self.pick_radius
                }
                Obstacle::Polygon(_) | Obstacle::Points(_) => false,
            }
            .then_some(DragTarget::Rim(i))
            .or_else(|| match self.scene.obstacles.get(i)? {
                Obstacle::Polygon(poly) => poly
                    .vertices()
                    .iter()
                    .position(|v| (p - v).norm() <= self.pick_radius)
                    .map(|k| DragTarget::Vertex(i, k)),
                Obstacle::Circle(_) | Obstacle::Points(_) => None,
            })
        });
        self.drag = if (p - end_effector).norm() <= self.pick_radius {
            Some(DragTarget::EndEffector)
        } else if handle.is_some() {
            handle
        } else if let Some(i) = self.obstacle_at(p) {
            self.selected = Some(i);
            Some(DragTarget::Obstacle(i))
        } else {
            None
        };
        self.drag
    }

    /// The pointer, pressed, moved to `p`: the obstacle or handle dragged follows it exactly.
    /// Returns `p` when the end effector is dragged (the caller moves the arm).
    pub(crate) fn drag_to(&mut self, p: Point2<f64>) -> Result<Option<Point2<f64>>, String> {
        self.pointer = Some(p);
        let delta = p - self.drag_last;
        self.drag_last = p;
        match self.drag {
            Some(DragTarget::Obstacle(i)) => self.move_obstacle(i, delta),
            Some(DragTarget::EndEffector) => return Ok(Some(p)),
            Some(DragTarget::Rim(i)) => {
                if let Some(Obstacle::Circle(c)) = self.scene.obstacles.get(i) {
                    let r = (p - c.center).norm();
                    self.set_radius(i, r);
                }
            }
            Some(DragTarget::Vertex(i, k)) => self.move_vertex(i, k, p)?,
            None => {}
        }
        Ok(None)
    }

    /// The pointer was released: what was dragged has its coordinates rounded to
    /// [`COORDINATE_STEP`] (the drag itself follows the pointer exactly).
    pub(crate) fn end_drag(&mut self) {
        let dragged = match self.drag.take() {
            Some(DragTarget::Obstacle(i) | DragTarget::Rim(i) | DragTarget::Vertex(i, _)) => {
                Some(i)
            }
            _ => None,
        };
        if let Some(i) = dragged
            && let Some(o) = self.scene.obstacles.get(i)
        {
            let rounded = round_obstacle(o.clone());
            if &rounded != o {
                self.scene.obstacles[i] = rounded;
                self.touch();
            }
        }
        self.last_edit = None;
    }
}
