//! The explorer's state, separate from drawing: the scene, the tool and the drawing in progress,
//! the selection, undo and redo, the current configuration, the map caches (keyed by a scene
//! generation counter), the plan and its playback. The egui layer only translates input into
//! calls of these methods and paints what they hold, so everything here is tested without a
//! window.

use crate::ik::reach_towards;
use crate::maps::{CspaceKey, CspaceView, Job, TaskKey, TaskView, compute_cspace, compute_task};
use crate::plan::{PlanOutcome, PlanRequest, PlanSettings, run_plan};
use cspace_arm::{Elbow, JointKind, wrap_angle_positive};
use cspace_collision::{
    Backend, Circle, CollisionChecker, Exact, Hit, Obstacle, Polygon, TreeCircle,
};
use cspace_map::{MapError, ProgressBar};
use cspace_scene::Scene;
use nalgebra::{Point2, Vector2};
use std::path::{Path, PathBuf};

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
pub enum DragTarget {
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

/// Where the plan's goal comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum GoalSpec {
    /// A configuration.
    Config(Vec<f64>),
    /// An end-effector point, reached by any configuration.
    Point(Point2<f64>),
}

/// What the maps show and at what resolution.
#[derive(Clone, Debug, PartialEq)]
pub struct MapSettings {
    /// C-space cells per axis.
    pub resolution: usize,
    /// Task-space pixels per side.
    pub task_resolution: usize,
    /// Samples of the task map for arms of more than 2 links.
    pub task_samples: usize,
    /// The C-space axes: `joints[0]` horizontal, `joints[1]` vertical.
    pub joints: [usize; 2],
    /// The C-space back end.
    pub backend: Backend,
    /// Draw the collision-tree circles of every link at this level (1 = the root), if any.
    pub tree_depth: Option<u32>,
    /// Computations estimated under this many milliseconds run inside the frame; longer ones on a
    /// worker thread.
    pub live_budget_ms: f64,
}

impl Default for MapSettings {
    fn default() -> Self {
        Self {
            resolution: 256,
            task_resolution: 128,
            task_samples: 200_000,
            joints: [0, 1],
            backend: Backend::Exact,
            tree_depth: None,
            live_budget_ms: 8.0,
        }
    }
}

/// The timeline of a planned motion.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Playback {
    /// Position along the path, `0` at the start, `1` at the goal.
    pub t: f64,
    /// Whether it is running.
    pub playing: bool,
}

/// The whole state of the explorer.
pub struct Explorer {
    scene: Scene,
    /// Where the scene is saved to and opened from (the path text field).
    pub file: Option<PathBuf>,
    tool: Tool,
    drawing: Drawing,
    pointer: Option<Point2<f64>>,
    selected: Option<usize>,
    undo: Vec<Vec<Obstacle>>,
    redo: Vec<Vec<Obstacle>>,
    drag: Option<DragTarget>,
    drag_last: Point2<f64>,
    last_edit: Option<Edit>,
    q: Vec<f64>,
    /// The elbow the 2-link inverse kinematics prefers.
    pub elbow: Elbow,
    /// How near (in world units) a click must be to a vertex or the end effector to pick it.
    pub pick_radius: f64,
    generation: u64,
    checker: Exact,
    /// What the maps show.
    pub maps: MapSettings,
    cspace: Option<CspaceView>,
    cspace_version: u64,
    task_version: u64,
    cspace_job: Option<(CspaceKey, Job<Result<CspaceView, MapError>>)>,
    task: Option<TaskView>,
    task_job: Option<(TaskKey, Job<Result<TaskView, MapError>>)>,
    /// The planner and its parameters.
    pub plan_settings: PlanSettings,
    start: Option<Vec<f64>>,
    goal: Option<GoalSpec>,
    plan: Option<PlanOutcome>,
    plan_generation: u64,
    plan_job: Option<Job<PlanOutcome>>,
    export_job: Option<Job<Result<Vec<PathBuf>, crate::ExplorerError>>>,
    playback: Playback,
    status: String,
}

impl Explorer {
    /// The explorer on `scene`, saved to `file` if given. The arm starts at the query's start,
    /// or all joints at 0 (the middle of limited joints).
    pub fn new(scene: Scene, file: Option<PathBuf>) -> Self {
        let q = initial_configuration(&scene);
        let pick_radius = 0.015 * workspace_size(&scene);
        let maps = MapSettings {
            joints: [0, 1.min(scene.arm.dof().saturating_sub(1))],
            ..MapSettings::default()
        };
        let (start, goal) = match &scene.query {
            Some(query) => (
                Some(query.start.clone()),
                Some(match &query.goal {
                    cspace_scene::Goal::Config(g) => GoalSpec::Config(g.clone()),
                    cspace_scene::Goal::Point(p) => GoalSpec::Point(*p),
                }),
            ),
            None => (None, None),
        };
        let checker = Exact::new(scene.world());
        Self {
            scene,
            file,
            tool: Tool::Select,
            drawing: Drawing::None,
            pointer: None,
            selected: None,
            undo: Vec::new(),
            redo: Vec::new(),
            drag: None,
            drag_last: Point2::origin(),
            last_edit: None,
            q,
            elbow: Elbow::Up,
            pick_radius,
            generation: 0,
            checker,
            maps,
            cspace: None,
            cspace_version: 0,
            task_version: 0,
            cspace_job: None,
            task: None,
            task_job: None,
            plan_settings: PlanSettings::default(),
            start,
            goal,
            plan: None,
            plan_generation: 0,
            plan_job: None,
            export_job: None,
            playback: Playback::default(),
            status: String::new(),
        }
    }

    // ----- reading -----

    /// The scene as edited.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }
    /// The active tool.
    pub fn tool(&self) -> Tool {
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
    /// The current configuration.
    pub fn configuration(&self) -> &[f64] {
        &self.q
    }
    /// The scene generation: bumped on every obstacle edit, so caches know they are stale.
    pub fn generation(&self) -> u64 {
        self.generation
    }
    /// Whether there is something to undo.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }
    /// Whether there is something to redo.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }
    /// The last message for the status line (errors, what was saved).
    pub fn status(&self) -> &str {
        &self.status
    }
    /// The active drag, if any.
    pub fn dragging(&self) -> Option<DragTarget> {
        self.drag
    }
    /// The plan's start configuration.
    pub fn start(&self) -> Option<&[f64]> {
        self.start.as_deref()
    }
    /// The plan's goal.
    pub fn goal(&self) -> Option<&GoalSpec> {
        self.goal.as_ref()
    }
    /// The last plan (roadmap and path).
    pub fn plan(&self) -> Option<&PlanOutcome> {
        self.plan.as_ref()
    }
    /// Whether obstacles changed since the plan was made.
    pub fn plan_is_stale(&self) -> bool {
        self.plan.is_some() && self.plan_generation != self.generation
    }
    /// The playback timeline.
    pub fn playback(&self) -> Playback {
        self.playback
    }
    /// The C-space grid last computed (possibly stale while a newer one is computed).
    pub fn cspace(&self) -> Option<&CspaceView> {
        self.cspace.as_ref()
    }
    /// Counts the C-space grids installed, so a painter knows when to upload a new texture.
    pub fn cspace_version(&self) -> u64 {
        self.cspace_version
    }
    /// Counts the task-space maps installed.
    pub fn task_version(&self) -> u64 {
        self.task_version
    }
    /// The task-space map last computed.
    pub fn task(&self) -> Option<&TaskView> {
        self.task.as_ref()
    }

    /// Sets the status line.
    pub fn set_status(&mut self, message: impl Into<String>) {
        self.status = message.into();
    }

    /// Whether each link of the arm at the current configuration touches something.
    pub fn link_collisions(&self) -> Vec<bool> {
        let mut out = vec![false; self.scene.arm.dof()];
        for c in self.checker.report(&self.q).contacts {
            if let Some(x) = out.get_mut(c.link) {
                *x = true;
            }
            if let Hit::Link(other) = c.with
                && let Some(x) = out.get_mut(other)
            {
                *x = true;
            }
        }
        out
    }

    /// Whether the current configuration collides.
    pub fn collides(&self) -> bool {
        self.checker.collides(&self.q)
    }

    /// The joints and end effector of the arm at the current configuration, base first.
    pub fn joint_positions(&self) -> Vec<Point2<f64>> {
        self.scene.arm.joint_positions(&self.q).unwrap_or_default()
    }

    /// The end effector at the current configuration.
    pub fn end_effector(&self) -> Point2<f64> {
        self.scene
            .arm
            .end_effector(&self.q)
            .unwrap_or(self.scene.arm.base())
    }

    /// The collision-tree circles of every link at level [`MapSettings::tree_depth`], hit
    /// circles marked; empty when the overlay is off.
    pub fn tree_circles(&self) -> Vec<TreeCircle> {
        let Some(level) = self.maps.tree_depth else {
            return Vec::new();
        };
        let tree = crate::maps::tree_at(self.scene.world(), level);
        self.scene
            .arm
            .link_poses(&self.q)
            .flat_map(|l| tree.circles(l.start, l.end, level))
            .collect()
    }

    /// The obstacle under `p`, the topmost (last drawn) first.
    pub fn obstacle_at(&self, p: Point2<f64>) -> Option<usize> {
        let tol = self.pick_radius * 0.5;
        self.scene.obstacles.iter().rposition(|o| match o {
            Obstacle::Circle(c) => (p - c.center).norm() <= c.radius + tol,
            Obstacle::Polygon(poly) => poly.contains(p),
        })
    }

    // ----- tools and drawing -----

    /// Switches tool, dropping any shape in progress.
    pub fn set_tool(&mut self, tool: Tool) {
        self.tool = tool;
        self.drawing = Drawing::None;
    }

    /// The pointer moved to `p` in the workspace (the live radius line follows it).
    pub fn move_pointer(&mut self, p: Point2<f64>) {
        self.pointer = Some(p);
    }

    /// A click at `p` in the workspace, by the active tool: place a disc's centre or finish it,
    /// add a polygon vertex or close the polygon on its first vertex, or select the obstacle
    /// under the pointer.
    pub fn click_workspace(&mut self, p: Point2<f64>) {
        self.pointer = Some(p);
        match self.tool {
            Tool::Select => self.selected = self.obstacle_at(p),
            Tool::Circle => {
                match std::mem::take(&mut self.drawing) {
                    Drawing::Circle { center } => {
                        let radius = (p - center).norm();
                        match Circle::new(center, radius) {
                            Ok(c) if radius > 1e-6 => self.add_obstacle(Obstacle::Circle(c)),
                            _ => {
                                self.status = "a disc needs a radius above zero: click farther from the centre".into();
                                self.drawing = Drawing::Circle { center };
                            }
                        }
                    }
                    _ => self.drawing = Drawing::Circle { center: p },
                }
            }
            Tool::Polygon => {
                let mut vertices = match std::mem::take(&mut self.drawing) {
                    Drawing::Polygon { vertices } => vertices,
                    _ => Vec::new(),
                };
                if vertices.len() >= 3 && (p - vertices[0]).norm() <= self.pick_radius {
                    self.drawing = Drawing::Polygon { vertices };
                    self.press_enter();
                    return;
                }
                if vertices
                    .last()
                    .is_some_and(|v| (p - v).norm() <= self.pick_radius * 0.1)
                {
                    // A double click on the same spot: ignore the repeat.
                } else {
                    vertices.push(p);
                }
                self.drawing = Drawing::Polygon { vertices };
            }
        }
    }

    /// Enter: closes the polygon being drawn (with at least 3 vertices).
    pub fn press_enter(&mut self) {
        if let Drawing::Polygon { vertices } = std::mem::take(&mut self.drawing) {
            if vertices.len() < 3 {
                self.status = format!(
                    "a polygon needs at least 3 vertices, it has {}",
                    vertices.len()
                );
                self.drawing = Drawing::Polygon { vertices };
                return;
            }
            match Polygon::new(vertices.clone()) {
                Ok(poly) => self.add_obstacle(Obstacle::Polygon(poly)),
                Err(e) => {
                    self.status = format!("polygon refused: {e}");
                    self.drawing = Drawing::Polygon { vertices };
                }
            }
        }
    }

    /// Escape: drops the shape in progress, or the selection.
    pub fn press_escape(&mut self) {
        if self.drawing == Drawing::None {
            self.selected = None;
        }
        self.drawing = Drawing::None;
    }

    // ----- editing obstacles -----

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
        const MAX_UNDO: usize = 500;
        if self.undo.len() > MAX_UNDO {
            self.undo.remove(0);
        }
    }

    /// Marks the scene changed: caches and plan become stale.
    fn touch(&mut self) {
        self.generation += 1;
        self.checker = Exact::new(self.scene.world());
    }

    /// Adds obstacle `o` (one undo step) and selects it.
    pub fn add_obstacle(&mut self, o: Obstacle) {
        self.snapshot();
        self.scene.obstacles.push(o);
        self.selected = Some(self.scene.obstacles.len() - 1);
        self.status.clear();
        self.touch();
    }

    /// Moves obstacle `i` by `delta`. Successive moves of one drag form one undo step.
    pub fn drag_obstacle(&mut self, i: usize, delta: Vector2<f64>) {
        let Some(o) = self.scene.obstacles.get(i) else {
            return;
        };
        let moved = match o {
            Obstacle::Circle(c) => Circle::new(c.center + delta, c.radius).map(Obstacle::Circle),
            Obstacle::Polygon(p) => Polygon::new(p.vertices().iter().map(|v| v + delta).collect())
                .map(Obstacle::Polygon),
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
    pub fn resize_obstacle(&mut self, i: usize, factor: f64) {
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
        };
        if let Ok(r) = resized {
            self.snapshot();
            self.scene.obstacles[i] = r;
            self.touch();
        }
    }

    /// Sets the radius of disc `i` (ignored for polygons and bad radii). Successive calls on the
    /// same disc form one undo step.
    pub fn set_radius(&mut self, i: usize, radius: f64) {
        if let Some(Obstacle::Circle(c)) = self.scene.obstacles.get(i)
            && let Ok(new) = Circle::new(c.center, radius)
            && c.radius != radius
        {
            self.begin_edit(Edit::Radius(i));
            self.scene.obstacles[i] = Obstacle::Circle(new);
            self.touch();
        }
    }

    /// Moves vertex `k` of polygon `i` to `p` (ignored when the polygon would stop being simple).
    /// Successive moves of the same vertex form one undo step.
    pub fn move_vertex(&mut self, i: usize, k: usize, p: Point2<f64>) {
        let Some(Obstacle::Polygon(poly)) = self.scene.obstacles.get(i) else {
            return;
        };
        let mut vertices = poly.vertices().to_vec();
        let Some(v) = vertices.get_mut(k) else {
            return;
        };
        *v = p;
        match Polygon::new(vertices) {
            Ok(moved) => {
                self.begin_edit(Edit::Vertex(i, k));
                self.scene.obstacles[i] = Obstacle::Polygon(moved);
                self.touch();
            }
            Err(e) => self.status = format!("vertex not moved: {e}"),
        }
    }

    /// Deletes obstacle `i`.
    pub fn delete_obstacle(&mut self, i: usize) {
        if i < self.scene.obstacles.len() {
            self.snapshot();
            self.scene.obstacles.remove(i);
            self.selected = None;
            self.touch();
        }
    }

    /// Deletes the selected obstacle.
    pub fn delete_selected(&mut self) {
        if let Some(i) = self.selected {
            self.delete_obstacle(i);
        }
    }

    /// Undoes the last obstacle edit.
    pub fn undo(&mut self) {
        if let Some(prev) = self.undo.pop() {
            let now = std::mem::replace(&mut self.scene.obstacles, prev);
            self.redo.push(now);
            self.after_history_step();
        }
    }

    /// Redoes the last undone edit.
    pub fn redo(&mut self) {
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

    // ----- dragging -----

    /// A press at `p` in the workspace with the select tool: starts dragging the end effector
    /// when `p` is near it, else the rim of the selected disc (resizing it) or a vertex of the
    /// selected polygon, else the obstacle under `p` (which becomes selected and moves).
    pub fn begin_drag(&mut self, p: Point2<f64>) -> Option<DragTarget> {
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
                Obstacle::Polygon(_) => false,
            }
            .then_some(DragTarget::Rim(i))
            .or_else(|| match self.scene.obstacles.get(i)? {
                Obstacle::Polygon(poly) => poly
                    .vertices()
                    .iter()
                    .position(|v| (p - v).norm() <= self.pick_radius)
                    .map(|k| DragTarget::Vertex(i, k)),
                Obstacle::Circle(_) => None,
            })
        });
        self.drag = if (p - self.end_effector()).norm() <= self.pick_radius {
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

    /// The pointer, pressed, moved to `p`: what is dragged follows it exactly (an obstacle
    /// moves by the pointer's displacement since the press or the last call).
    pub fn drag_to(&mut self, p: Point2<f64>) {
        self.pointer = Some(p);
        let delta = p - self.drag_last;
        self.drag_last = p;
        match self.drag {
            Some(DragTarget::Obstacle(i)) => self.drag_obstacle(i, delta),
            Some(DragTarget::EndEffector) => self.drag_end_effector(p, self.elbow),
            Some(DragTarget::Rim(i)) => {
                if let Some(Obstacle::Circle(c)) = self.scene.obstacles.get(i) {
                    let r = (p - c.center).norm();
                    self.set_radius(i, r);
                }
            }
            Some(DragTarget::Vertex(i, k)) => self.move_vertex(i, k, p),
            None => {}
        }
    }

    /// The pointer was released.
    pub fn end_drag(&mut self) {
        self.drag = None;
        self.last_edit = None;
    }

    // ----- moving the arm -----

    /// Sets joint `i` to `angle` (wrapped into `[0, 2π)` or clamped to the joint's limits).
    pub fn set_joint(&mut self, i: usize, angle: f64) {
        let space = self.scene.arm.joint_space();
        if let (Some(kind), true) = (space.joints().get(i), angle.is_finite()) {
            self.q[i] = match *kind {
                JointKind::Wrapping => wrap_angle_positive(angle),
                JointKind::Limited { lo, hi } => angle.clamp(lo, hi),
            };
        }
    }

    /// Sets the whole configuration (ignored unless it has one finite angle per joint).
    pub fn set_configuration(&mut self, q: &[f64]) {
        if q.len() == self.q.len() && q.iter().all(|x| x.is_finite()) {
            for (i, &x) in q.iter().enumerate() {
                self.set_joint(i, x);
            }
        }
    }

    /// Moves the end effector towards `p`: the 2-link analytic solution with `elbow`, damped
    /// least squares from the current configuration for longer arms.
    pub fn drag_end_effector(&mut self, p: Point2<f64>, elbow: Elbow) {
        let q = reach_towards(&self.scene.arm, &self.q, p, elbow, 60);
        self.set_configuration(&q);
    }

    /// Clicking cell `(i, j)` of the C-space pane (`i` along the horizontal joint, `j` along
    /// the vertical one) sets those two joints to the cell's angles.
    pub fn click_cspace(&mut self, i: usize, j: usize) {
        let n = self.maps.resolution.max(2);
        let space = self.scene.arm.joint_space();
        let [a, b] = self.maps.joints;
        let (Some(&ka), Some(&kb)) = (space.joints().get(a), space.joints().get(b)) else {
            return;
        };
        let angle = |kind: JointKind, k: usize| match kind {
            JointKind::Wrapping => std::f64::consts::TAU * k.min(n - 1) as f64 / n as f64,
            JointKind::Limited { lo, hi } => lo + (hi - lo) * k.min(n - 1) as f64 / (n - 1) as f64,
        };
        self.set_joint(a, angle(ka, i));
        self.set_joint(b, angle(kb, j));
    }

    /// Chooses the two joints on the C-space axes (ignored when not two different joints).
    pub fn set_cspace_joints(&mut self, a: usize, b: usize) {
        let n = self.scene.arm.dof();
        if a < n && b < n && a != b {
            self.maps.joints = [a, b];
        }
    }

    // ----- maps -----

    /// The key of the C-space grid for the current settings.
    pub fn cspace_key(&self) -> CspaceKey {
        let mut fixed = self.q.clone();
        for &j in &self.maps.joints {
            if let Some(x) = fixed.get_mut(j) {
                *x = 0.0;
            }
        }
        CspaceKey {
            generation: self.generation,
            resolution: self.maps.resolution.max(2),
            joints: self.maps.joints,
            fixed,
            backend: self.maps.backend,
        }
    }

    /// The key of the task-space map for the current settings.
    pub fn task_key(&self) -> TaskKey {
        TaskKey {
            generation: self.generation,
            resolution: self.maps.task_resolution.max(2),
            min: self.scene.workspace.min,
            max: self.scene.workspace.max,
        }
    }

    /// Whether the C-space grid shown is not the one the current settings ask for.
    pub fn cspace_is_stale(&self) -> bool {
        self.cspace
            .as_ref()
            .is_none_or(|v| v.key != self.cspace_key())
    }

    /// Whether the task map shown is not the one the current settings ask for.
    pub fn task_is_stale(&self) -> bool {
        self.task.as_ref().is_none_or(|v| v.key != self.task_key())
    }

    /// Progress of the background computations: `(what, fraction)` for each one running.
    pub fn progress(&self) -> Vec<(&'static str, f32)> {
        let mut out = Vec::new();
        if let Some((_, j)) = &self.cspace_job {
            out.push(("C-space", j.fraction()));
        }
        if let Some((_, j)) = &self.task_job {
            out.push(("task space", j.fraction()));
        }
        if let Some(j) = &self.plan_job {
            out.push(("planning", j.fraction()));
        }
        if let Some(j) = &self.export_job {
            out.push(("export", j.fraction()));
        }
        out
    }

    /// Whether a planning run is going on.
    pub fn planning(&self) -> bool {
        self.plan_job.is_some()
    }

    /// Whether any background computation is running.
    pub fn busy(&self) -> bool {
        self.cspace_job.is_some()
            || self.task_job.is_some()
            || self.plan_job.is_some()
            || self.export_job.is_some()
    }

    /// Brings the maps up to date, once a frame: collects finished background results, and
    /// recomputes stale maps (inside the frame when cheap, e.g. the 256² C-space of a 2-link
    /// arm by row intervals, otherwise on a worker thread, one job per map at a time; a stale
    /// picture stays shown meanwhile). Playback is advanced separately, by [`Self::advance`].
    pub fn refresh(&mut self) {
        self.poll_jobs();
        let world = self.scene.world();
        let obstacles = self.scene.obstacles.len();
        if self.cspace_is_stale() && self.cspace_job.is_none() {
            let key = self.cspace_key();
            if key.estimated_ns(obstacles) * 1e-6 <= self.maps.live_budget_ms {
                let r = compute_cspace(&world, &key, &ProgressBar::hidden());
                self.install_cspace(key, r);
            } else {
                let w = world.clone();
                let k = key.clone();
                self.cspace_job = Some((key, Job::spawn(move |bar| compute_cspace(&w, &k, bar))));
            }
        }
        if self.task_is_stale() && self.task_job.is_none() {
            let key = self.task_key();
            let pixels = (key.resolution * key.resolution) as f64;
            let estimate_ms = if self.scene.arm.dof() == 2 {
                pixels * (100.0 + 40.0 * obstacles as f64) * 1e-6
            } else {
                f64::INFINITY
            };
            let samples = self.maps.task_samples;
            if estimate_ms <= self.maps.live_budget_ms {
                let r = compute_task(&world, &key, samples, &ProgressBar::hidden());
                self.install_task(key, r);
            } else {
                let k = key.clone();
                self.task_job = Some((
                    key,
                    Job::spawn(move |bar| compute_task(&world, &k, samples, bar)),
                ));
            }
        }
    }

    fn install_cspace(&mut self, key: CspaceKey, r: Result<CspaceView, MapError>) {
        match r {
            Ok(v) => {
                self.cspace = Some(v);
                self.cspace_version += 1;
            }
            Err(e) => {
                self.status = format!("C-space map refused: {e}");
                // Keep the refused key so it is not retried every frame.
                if let Some(v) = &mut self.cspace {
                    v.key = key;
                }
            }
        }
    }

    fn install_task(&mut self, key: TaskKey, r: Result<TaskView, MapError>) {
        match r {
            Ok(v) => {
                self.task = Some(v);
                self.task_version += 1;
            }
            Err(e) => {
                self.status = format!("task-space map refused: {e}");
                if let Some(v) = &mut self.task {
                    v.key = key;
                }
            }
        }
    }

    fn poll_jobs(&mut self) {
        if let Some((key, job)) = &self.cspace_job
            && let Some(r) = job.poll()
        {
            let key = key.clone();
            self.cspace_job = None;
            match r {
                Some(r) => self.install_cspace(key, r),
                None => self.status = "the C-space worker stopped without a result".into(),
            }
        }
        if let Some((key, job)) = &self.task_job
            && let Some(r) = job.poll()
        {
            let key = key.clone();
            self.task_job = None;
            match r {
                Some(r) => self.install_task(key, r),
                None => self.status = "the task-space worker stopped without a result".into(),
            }
        }
        if let Some(job) = &self.export_job
            && let Some(r) = job.poll()
        {
            self.export_job = None;
            self.install_export(r);
        }
        if let Some(job) = &self.plan_job
            && let Some(r) = job.poll()
        {
            self.plan_job = None;
            match r {
                Some(outcome) => self.install_plan(outcome),
                None => self.status = "the planner stopped without a result".into(),
            }
        }
    }

    /// Blocks until every background computation has finished and the maps are current (for
    /// tests and scripted use).
    pub fn finish_jobs(&mut self) {
        loop {
            if let Some((key, job)) = self.cspace_job.take()
                && let Some(r) = job.wait()
            {
                self.install_cspace(key, r);
            }
            if let Some((key, job)) = self.task_job.take()
                && let Some(r) = job.wait()
            {
                self.install_task(key, r);
            }
            if let Some(job) = self.plan_job.take()
                && let Some(outcome) = job.wait()
            {
                self.install_plan(outcome);
            }
            if let Some(job) = self.export_job.take() {
                let r = job.wait();
                self.install_export(r);
            }
            self.refresh();
            if !self.busy() {
                break;
            }
        }
    }

    // ----- planning -----

    /// Uses the current configuration as the plan's start.
    pub fn set_start_here(&mut self) {
        self.start = Some(self.q.clone());
    }

    /// Uses the current configuration as the plan's goal.
    pub fn set_goal_here(&mut self) {
        self.goal = Some(GoalSpec::Config(self.q.clone()));
    }

    /// Uses the end-effector point `p` as the plan's goal (the modifier-click in the workspace).
    pub fn set_goal_point(&mut self, p: Point2<f64>) {
        self.goal = Some(GoalSpec::Point(p));
    }

    /// Starts planning from the start to the goal on a worker thread with the current
    /// settings. Says in the status line what is missing when there is no start or goal.
    pub fn plan_now(&mut self) {
        if self.planning() {
            return;
        }
        let (Some(start), Some(goal)) = (self.start.clone(), self.goal.clone()) else {
            self.status = "set a start and a goal first".into();
            return;
        };
        let request = PlanRequest {
            world: self.scene.world(),
            start,
            goal,
            settings: self.plan_settings.clone(),
            generation: self.generation,
        };
        self.status = format!("planning with {}…", self.plan_settings.planner);
        self.plan_job = Some(Job::spawn(move |bar| run_plan(&request, bar)));
    }

    fn install_plan(&mut self, outcome: PlanOutcome) {
        self.status = outcome.message.clone();
        self.plan_generation = outcome.generation;
        self.plan = Some(outcome);
        self.playback = Playback::default();
        if let Some(q) = self.plan.as_ref().and_then(|p| p.path.first()).cloned() {
            self.set_configuration(&q);
        }
    }

    /// Forgets the plan.
    pub fn clear_plan(&mut self) {
        self.plan = None;
        self.playback = Playback::default();
    }

    // ----- playback -----

    /// Starts or pauses the playback (from the start again when it had reached the end).
    pub fn toggle_play(&mut self) {
        if self.plan.as_ref().is_none_or(|p| p.path.is_empty()) {
            return;
        }
        if !self.playback.playing && self.playback.t >= 1.0 {
            self.playback.t = 0.0;
        }
        self.playback.playing = !self.playback.playing;
    }

    /// Puts the timeline at `t ∈ [0, 1]` and the arm where the path is then.
    pub fn set_time(&mut self, t: f64) {
        self.playback.t = if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            0.0
        };
        if let Some(q) = self.path_at(self.playback.t) {
            self.set_configuration(&q);
        }
    }

    /// Advances a running playback by `dt` seconds (the whole path takes
    /// [`PlanSettings::playback_seconds`]).
    pub fn advance(&mut self, dt: f64) {
        if !self.playback.playing {
            return;
        }
        let total = self.plan_settings.playback_seconds.max(0.1);
        let t = self.playback.t + dt / total;
        if t >= 1.0 {
            self.playback.playing = false;
        }
        self.set_time(t);
    }

    /// The configuration a fraction `t` of the way along the planned path (by joint-space
    /// length), if there is a path.
    pub fn path_at(&self, t: f64) -> Option<Vec<f64>> {
        let path = &self.plan.as_ref()?.path;
        let space = self.scene.arm.joint_space();
        let first = path.first()?;
        if path.len() == 1 {
            return Some(first.clone());
        }
        let lengths: Vec<f64> = path
            .windows(2)
            .map(|w| space.distance(&w[0], &w[1]))
            .collect();
        let total: f64 = lengths.iter().sum();
        if total <= 0.0 {
            return Some(first.clone());
        }
        let mut left = t.clamp(0.0, 1.0) * total;
        for (w, len) in path.windows(2).zip(&lengths) {
            if left <= *len {
                let s = if *len > 0.0 { left / len } else { 0.0 };
                return Some(space.interpolate(&w[0], &w[1], s));
            }
            left -= len;
        }
        path.last().cloned()
    }

    // ----- files -----

    /// Opens the scene file at `path` (TOML, or JSON by extension), replacing the scene.
    pub fn open(&mut self, path: &Path) {
        match Scene::load(path) {
            Ok(scene) => {
                let maps = self.maps.clone();
                let plan_settings = self.plan_settings.clone();
                *self = Self::new(scene, Some(path.to_path_buf()));
                self.maps = MapSettings {
                    joints: self.maps.joints,
                    ..maps
                };
                self.plan_settings = plan_settings;
                self.generation = 1;
                self.status = format!("opened {}", path.display());
            }
            Err(e) => self.status = format!("could not open: {e}"),
        }
    }

    /// The scene as TOML, with the plan's start and goal as its query when both are set.
    pub fn scene_toml(&self) -> String {
        let mut scene = self.scene.clone();
        if let (Some(start), Some(goal)) = (&self.start, &self.goal) {
            scene.query = Some(cspace_scene::Query {
                start: start.clone(),
                goal: match goal {
                    GoalSpec::Config(g) => cspace_scene::Goal::Config(g.clone()),
                    GoalSpec::Point(p) => cspace_scene::Goal::Point(*p),
                },
            });
        }
        scene.to_toml()
    }

    /// Exports the panes as PNG figures into `dir` on a worker thread (see
    /// [`crate::export::PaneSnapshot::write_pngs`]); the status line reports the files.
    pub fn export_now(&mut self, dir: &Path) {
        if self.export_job.is_some() {
            return;
        }
        let snapshot = crate::export::PaneSnapshot::of(self);
        let dir = dir.to_path_buf();
        self.status = format!("exporting to {}…", dir.display());
        self.export_job = Some(Job::spawn(move |bar| {
            bar.set_length(1);
            let r = snapshot.write_pngs(&dir);
            bar.inc(1);
            r
        }));
    }

    fn install_export(&mut self, r: Option<Result<Vec<PathBuf>, crate::ExplorerError>>) {
        self.status = match r {
            Some(Ok(files)) => format!(
                "exported {}",
                files
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            Some(Err(e)) => format!("export failed: {e}"),
            None => "the export stopped without a result".into(),
        };
    }

    /// Saves the scene as TOML to `path` (atomically).
    pub fn save(&mut self, path: &Path) {
        match cspace_plot::write_atomic(path, self.scene_toml().as_bytes()) {
            Ok(()) => {
                self.file = Some(path.to_path_buf());
                self.status = format!("saved {}", path.display());
            }
            Err(e) => self.status = format!("could not save: {e}"),
        }
    }
}

fn workspace_size(scene: &Scene) -> f64 {
    let d = scene.workspace.max - scene.workspace.min;
    d.x.max(d.y)
}

fn initial_configuration(scene: &Scene) -> Vec<f64> {
    if let Some(q) = &scene.query {
        return q.start.clone();
    }
    scene
        .arm
        .joint_space()
        .joints()
        .iter()
        .map(|j| match *j {
            JointKind::Wrapping => 0.0,
            JointKind::Limited { lo, hi } => {
                if (lo..=hi).contains(&0.0) {
                    0.0
                } else {
                    0.5 * (lo + hi)
                }
            }
        })
        .collect()
}
