//! The explorer's state, separate from drawing, split by concern:
//! - [`edit`]: the scene, the tool and the shape being drawn, the selection, dragging, undo and
//!   redo ([`SceneEditor`]);
//! - [`jobs`]: the C-space and task-space maps and the background jobs computing them and the
//!   export ([`Jobs`]);
//! - [`planning`]: start, goal, the planning job, its outcome and the playback ([`Planning`]);
//! - [`files`]: opening and saving scenes, unsaved changes, exporting.
//!
//! [`Explorer`] holds one of each plus the arm's configuration and the status line, and keeps
//! them consistent (an edit makes the maps and the plan stale and cancels a running plan). The
//! egui layer only translates input into calls of its methods and paints what they hold, so
//! everything here is tested without a window.

pub mod edit;
pub mod files;
pub mod jobs;
pub mod planning;

pub use edit::{DragTarget, Drawing, SceneEditor, Tool};
pub use files::Pending;
pub use jobs::{Jobs, MapSettings};
pub use planning::{Planning, Playback};

use crate::export::PaneSnapshot;
use crate::maps::{CspaceKey, CspaceView, Shown, TaskKey, TaskView};
use crate::plan::{PlanOutcome, PlanSettings};
use cspace_arm::{DampedLeastSquares, Elbow, JointKind, wrap_angle_positive};
use cspace_collision::{Backend, CollisionChecker, Exact, Hit, Obstacle, TreeCircle};
use cspace_map::FreeComponents;
use cspace_prm::Goal;
use cspace_scene::Scene;
use nalgebra::{Point2, Vector2};
use std::path::PathBuf;

/// Whether one end of the query (start or goal) can be planned from.
#[derive(Clone, Debug, PartialEq)]
pub enum EndState {
    /// Collision-free.
    Free,
    /// In collision with these (obstacle indices from 0, other links).
    Colliding(Vec<Hit>),
    /// A goal point out of the arm's reach.
    OutOfReach,
    /// A goal point every pose reaching it collides there.
    NoFreePose,
}

impl EndState {
    /// Whether planning can use it.
    pub fn is_free(&self) -> bool {
        matches!(self, EndState::Free)
    }

    /// A sentence about end `what` ("start", "goal", "goal point") in this state: "the goal
    /// is in collision (hits obstacle 2)", "every pose reaching the goal point collides".
    pub fn sentence(&self, what: &str) -> String {
        match self {
            EndState::NoFreePose => format!("every pose reaching the {what} collides"),
            other => format!("the {what} is {}", other.describe()),
        }
    }

    /// A short phrase for the side panel: "free", "hits obstacle 2", … Obstacles are numbered
    /// from 1, as the workspace pane labels them.
    pub fn describe(&self) -> String {
        match self {
            EndState::Free => "free".into(),
            EndState::Colliding(hits) => {
                let mut obstacles: Vec<usize> = hits
                    .iter()
                    .filter_map(|h| match h {
                        Hit::Obstacle(o) => Some(o + 1),
                        Hit::Link(_) => None,
                    })
                    .collect();
                obstacles.sort_unstable();
                obstacles.dedup();
                let mut parts = Vec::new();
                if !obstacles.is_empty() {
                    let list: Vec<String> = obstacles.iter().map(|o| o.to_string()).collect();
                    parts.push(format!(
                        "hits obstacle{} {}",
                        if obstacles.len() > 1 { "s" } else { "" },
                        list.join(", ")
                    ));
                }
                if hits.iter().any(|h| matches!(h, Hit::Link(_))) {
                    parts.push("the arm hits itself".into());
                }
                format!("in collision ({})", parts.join("; "))
            }
            EndState::OutOfReach => "out of reach".into(),
            EndState::NoFreePose => "every pose reaching it collides".into(),
        }
    }
}

/// What the C-space map says about whether start and goal can be joined.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Connectivity {
    /// The map cannot tell (no map yet, a slice of a longer arm, an end on a colliding cell).
    Unknown,
    /// Start and goal lie in one free region of the map.
    Connected,
    /// Start and goal lie in different free regions: no path exists at this resolution.
    Separate,
}

/// The query as the side panel shows it before and after planning.
#[derive(Clone, Debug, PartialEq)]
pub struct QueryCheck {
    /// The start, if set.
    pub start: Option<EndState>,
    /// The goal, if set.
    pub goal: Option<EndState>,
    /// Whether the map joins them.
    pub connectivity: Connectivity,
}

/// The arm at one configuration along a planned path, for drawing.
#[derive(Clone, Debug, PartialEq)]
pub struct Ghost {
    /// The configuration.
    pub q: Vec<f64>,
    /// The base, the joints and the end effector there.
    pub joints: Vec<Point2<f64>>,
    /// Which links collide there, by the back end the panes show ([`Explorer::shown`]).
    pub colliding: Vec<bool>,
}

/// A planned path as the workspace pane (and its exported figure) sweeps it.
#[derive(Clone, Debug, PartialEq)]
pub struct Swept {
    /// [`crate::export::GHOSTS`] arms evenly spaced along the path, start first, goal last.
    pub ghosts: Vec<Ghost>,
    /// The end effector along the path, densely (the figures' trace).
    pub trace: Vec<Point2<f64>>,
}

/// What a status message is about, so it goes when its cause does.
#[derive(Clone, Debug, PartialEq)]
enum Cause {
    /// Nothing that changes by itself (what was saved, exported, …).
    Plain,
    /// What is wrong with the query: re-read every frame, cleared once nothing is.
    Query,
    /// A plan that failed on this scene generation with this start and goal: cleared when
    /// either changes.
    Plan {
        generation: u64,
        start: Option<Vec<f64>>,
        goal: Option<Goal>,
    },
    /// A shape being drawn that was refused: cleared when the drawing is dropped or done.
    Drawing,
}

/// The whole state of the explorer.
pub struct Explorer {
    edit: SceneEditor,
    /// Where the scene is saved to and opened from.
    pub file: Option<PathBuf>,
    saved_toml: String,
    pending: Option<Pending>,
    q: Vec<f64>,
    /// The elbow the 2-link inverse kinematics prefers.
    pub elbow: Elbow,
    /// The planner's checker: start and goal are flagged by it, as planning uses it.
    exact: Exact,
    /// The checker of the back end the panes show, rebuilt when the scene or the choice
    /// changes (see [`Explorer::shown`]).
    shown: Shown,
    /// What the maps show.
    pub maps: MapSettings,
    jobs: Jobs,
    components: Option<(u64, FreeComponents)>,
    planning: Planning,
    status: String,
    /// What the status message is about, and the message it was said with (a message set
    /// directly, e.g. by the file actions, is not followed).
    cause: (Cause, String),
    /// Whether the C-space pane (and the export) draws the roadmap; the path is always drawn.
    pub show_roadmap: bool,
}

impl Explorer {
    /// The explorer on `scene`, saved to `file` if given. The arm starts at the query's start,
    /// or all joints at 0 (the middle of limited joints).
    pub fn new(scene: Scene, file: Option<PathBuf>) -> Self {
        let q = initial_configuration(&scene);
        let maps = MapSettings {
            joints: [0, 1.min(scene.arm.dof().saturating_sub(1))],
            ..MapSettings::default()
        };
        let (start, goal) = match &scene.query {
            Some(query) => (Some(query.start.clone()), Some(query.goal.clone())),
            None => (None, None),
        };
        let exact = Exact::new(scene.world());
        let shown = Shown::new(&scene.world(), maps.backend);
        let file = file.map(|f| files::absolute(&f));
        let mut out = Self {
            edit: SceneEditor::new(scene),
            file,
            saved_toml: String::new(),
            pending: None,
            q,
            elbow: Elbow::Up,
            exact,
            shown,
            maps,
            jobs: Jobs::default(),
            components: None,
            planning: Planning::new(start, goal),
            status: String::new(),
            cause: (Cause::Plain, String::new()),
            show_roadmap: true,
        };
        out.saved_toml = out.scene_toml();
        out
    }

    // ----- the parts -----

    /// The scene editor (read-only: edits go through the explorer, which keeps the maps and
    /// the plan in step).
    pub fn editor(&self) -> &SceneEditor {
        &self.edit
    }
    /// The maps and background jobs.
    pub fn jobs(&self) -> &Jobs {
        &self.jobs
    }
    /// The query, planner and playback.
    pub fn planning(&self) -> &Planning {
        &self.planning
    }
    /// The planner settings, to edit.
    pub fn plan_settings_mut(&mut self) -> &mut PlanSettings {
        &mut self.planning.settings
    }
    /// The planner settings.
    pub fn plan_settings(&self) -> &PlanSettings {
        &self.planning.settings
    }

    /// Runs an edit on the scene editor; when it changed the scene, the maps become stale, a
    /// running plan is cancelled and the collision checker rebuilt. `Err` messages go to the
    /// status line.
    fn edited<R>(&mut self, f: impl FnOnce(&mut SceneEditor) -> R) -> R {
        let before = self.edit.generation();
        let r = f(&mut self.edit);
        if self.edit.generation() != before {
            // A plan of the old scene is of no use: stop it rather than let it run on.
            if self.planning.cancel() {
                self.say("planning cancelled: the obstacles changed", Cause::Plain);
            }
            let world = self.edit.scene().world();
            self.shown = Shown::new(&world, self.maps.backend);
            self.exact = Exact::new(world);
        }
        r
    }

    /// The checker of the back end the panes show (the C-space map's, [`MapSettings::backend`]):
    /// the task-space map, the arm's red links, the ghosts of a path, the elbows' freedom and
    /// the exported workspace figure all follow it, so with the tree selected the arm turns
    /// red exactly where the configuration sits on one of the tree's colliding cells.
    ///
    /// Planning does not: it always checks exactly, and start and goal are flagged by the
    /// exact back end because that is what the planner will use. Certified edges (the default)
    /// need clearances the tree does not have, and a plan is meant to be judged against the
    /// true geometry; the tree's margin is shown, not planned with.
    pub fn shown(&self) -> std::borrow::Cow<'_, Shown> {
        if self.shown.backend() == self.maps.backend {
            std::borrow::Cow::Borrowed(&self.shown)
        } else {
            // `maps.backend` was set directly; [`refresh`](Self::refresh) caches it next.
            std::borrow::Cow::Owned(Shown::new(&self.scene().world(), self.maps.backend))
        }
    }

    /// Chooses the back end of the maps and of everything [`shown`](Self::shown) colours.
    pub fn set_backend(&mut self, backend: Backend) {
        if backend != self.maps.backend {
            self.maps.backend = backend;
            self.shown = Shown::new(&self.scene().world(), backend);
        }
    }

    fn report(&mut self, r: Result<(), String>) {
        if let Err(e) = r {
            self.say(e, Cause::Drawing);
        }
    }

    /// Puts `message` on the status line, to be cleared when `cause` goes.
    fn say(&mut self, message: impl Into<String>, cause: Cause) {
        self.status = message.into();
        self.cause = (cause, self.status.clone());
    }

    /// Clears the status message when what it described has changed: a query problem that is
    /// fixed (or another now), a failed plan whose scene, start or goal changed, a refused
    /// shape that was dropped.
    fn follow_status(&mut self) {
        if self.cause.1 != self.status {
            // Replaced by a message that is not followed.
            return;
        }
        match &self.cause.0 {
            Cause::Plain => {}
            Cause::Query => match self.query_problem() {
                Some(p) => self.say(p, Cause::Query),
                None => self.say("", Cause::Plain),
            },
            Cause::Plan {
                generation,
                start,
                goal,
            } => {
                if *generation != self.generation()
                    || start.as_deref() != self.start()
                    || goal.as_ref() != self.goal()
                {
                    self.say("", Cause::Plain);
                }
            }
            Cause::Drawing => {
                if self.drawing() == &Drawing::None {
                    self.say("", Cause::Plain);
                }
            }
        }
    }

    // ----- reading -----

    /// The scene as edited.
    pub fn scene(&self) -> &Scene {
        self.edit.scene()
    }
    /// The active tool.
    pub fn tool(&self) -> Tool {
        self.edit.tool()
    }
    /// The shape being drawn.
    pub fn drawing(&self) -> &Drawing {
        self.edit.drawing()
    }
    /// The last pointer position in the workspace.
    pub fn pointer(&self) -> Option<Point2<f64>> {
        self.edit.pointer()
    }
    /// The selected obstacle.
    pub fn selected(&self) -> Option<usize> {
        self.edit.selected()
    }
    /// The current configuration.
    pub fn configuration(&self) -> &[f64] {
        &self.q
    }
    /// The scene generation: bumped on every obstacle edit, so caches know they are stale.
    pub fn generation(&self) -> u64 {
        self.edit.generation()
    }
    /// Whether there is something to undo.
    pub fn can_undo(&self) -> bool {
        self.edit.can_undo()
    }
    /// Whether there is something to redo.
    pub fn can_redo(&self) -> bool {
        self.edit.can_redo()
    }
    /// The last message for the status line (errors, what was saved).
    pub fn status(&self) -> &str {
        &self.status
    }
    /// Sets the status line.
    pub fn set_status(&mut self, message: impl Into<String>) {
        self.say(message, Cause::Plain);
    }
    /// The active drag, if any.
    pub fn dragging(&self) -> Option<DragTarget> {
        self.edit.dragging()
    }
    /// How near (in world units) a click must be to a vertex or the end effector to pick it.
    pub fn pick_radius(&self) -> f64 {
        self.edit.pick_radius
    }
    /// Sets the pick radius (the UI keeps it at a few pixels).
    pub fn set_pick_radius(&mut self, r: f64) {
        if r.is_finite() && r > 0.0 {
            self.edit.pick_radius = r;
        }
    }
    /// The plan's start configuration.
    pub fn start(&self) -> Option<&[f64]> {
        self.planning.start()
    }
    /// The plan's goal.
    pub fn goal(&self) -> Option<&Goal> {
        self.planning.goal()
    }
    /// The last plan (roadmap and path).
    pub fn plan(&self) -> Option<&PlanOutcome> {
        self.planning.outcome()
    }
    /// Whether obstacles changed since the plan was made.
    pub fn plan_is_stale(&self) -> bool {
        self.planning.is_stale(self.generation())
    }
    /// The plan's timed trajectory, when its path was timed.
    pub fn trajectory(&self) -> Option<&cspace_prm::Trajectory> {
        self.plan().and_then(|p| p.trajectory.as_deref())
    }
    /// The playback timeline.
    pub fn playback(&self) -> Playback {
        self.planning.playback()
    }
    /// The playback position in seconds and the whole motion's duration: the trajectory's,
    /// time-optimal under the scene's joint limits, when the path was timed (see
    /// [`Planning::duration`]).
    pub fn playback_seconds(&self) -> (f64, f64) {
        let total = self.planning.duration();
        (self.playback().t * total, total)
    }
    /// The C-space grid last computed (possibly stale while a newer one is computed).
    pub fn cspace(&self) -> Option<&CspaceView> {
        self.jobs.cspace()
    }
    /// Counts the C-space grids installed, so a painter knows when to upload a new texture.
    pub fn cspace_version(&self) -> u64 {
        self.jobs.cspace_version()
    }
    /// Counts the task-space maps installed.
    pub fn task_version(&self) -> u64 {
        self.jobs.task_version()
    }
    /// The task-space map last computed.
    pub fn task(&self) -> Option<&TaskView> {
        self.jobs.task()
    }

    /// Whether each link of the arm at the current configuration touches something, by the
    /// back end the panes show ([`shown`](Self::shown)).
    pub fn link_collisions(&self) -> Vec<bool> {
        let mut out = vec![false; self.scene().arm.dof()];
        for c in self.shown().checker().report(&self.q).contacts {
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

    /// Whether the current configuration collides, by the back end the panes show
    /// ([`shown`](Self::shown)).
    pub fn collides(&self) -> bool {
        self.shown().checker().collides(&self.q)
    }

    /// The joints and end effector of the arm at the current configuration, base first.
    pub fn joint_positions(&self) -> Vec<Point2<f64>> {
        self.scene()
            .arm
            .joint_positions(&self.q)
            .unwrap_or_default()
    }

    /// The end effector at the current configuration.
    pub fn end_effector(&self) -> Point2<f64> {
        let arm = &self.scene().arm;
        arm.end_effector(&self.q).unwrap_or(arm.base())
    }

    /// The collision-tree circles of every link at level [`MapSettings::tree_depth`], hit
    /// circles marked; empty when the overlay is off.
    pub fn tree_circles(&self) -> Vec<TreeCircle> {
        let Some(level) = self.maps.tree_depth else {
            return Vec::new();
        };
        let tree = crate::maps::tree_at(self.scene().world(), level);
        self.scene()
            .arm
            .link_poses(&self.q)
            .flat_map(|l| tree.circles(l.start, l.end, level))
            .collect()
    }

    /// The obstacle under `p`, the topmost (last drawn) first.
    pub fn obstacle_at(&self, p: Point2<f64>) -> Option<usize> {
        self.edit.obstacle_at(p)
    }

    // ----- tools and drawing -----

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
        if let Drawing::Circle { .. } = self.drawing() {
            let ws = self.scene().workspace;
            let q = Point2::new(p.x.clamp(ws.min.x, ws.max.x), p.y.clamp(ws.min.y, ws.max.y));
            self.click_workspace(q);
        }
    }

    // ----- editing obstacles -----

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
        if let Some(i) = self.selected() {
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

    // ----- dragging -----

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

    // ----- moving the arm -----

    /// Sets joint `i` to `angle` (wrapped into `[0, 2π)` or clamped to the joint's limits).
    pub fn set_joint(&mut self, i: usize, angle: f64) {
        let space = self.scene().arm.joint_space();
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

    /// Sets joint `i` from typed `text`: radians or a multiple of π as the command line
    /// reads them (`1.2`, `pi/2`, `-3pi/4`, see [`cspace_arm::parse_angle`]). A wrapping joint
    /// takes the angle modulo 2π (`7` is 0.717); a limited one is clamped to its limits, and
    /// the status line says so. Text that is no angle is refused with a message, the joint
    /// unmoved. Returns whether the joint was set.
    pub fn type_joint(&mut self, i: usize, text: &str) -> bool {
        let space = self.scene().arm.joint_space();
        let Some(&kind) = space.joints().get(i) else {
            return false;
        };
        let angle = match cspace_arm::parse_angle(text) {
            Ok(a) => a,
            Err(e) => {
                self.say(format!("θ{}: {e}; not changed", i + 1), Cause::Plain);
                return false;
            }
        };
        self.set_joint(i, angle);
        let set = self.q[i];
        match kind {
            JointKind::Limited { lo, hi } if angle != set => self.say(
                format!(
                    "θ{}: {angle:.3} rad is outside the joint's limits [{lo:.3}, {hi:.3}]: set to \
                     {set:.3}",
                    i + 1
                ),
                Cause::Plain,
            ),
            JointKind::Wrapping if (angle - set).abs() > 1e-12 => self.say(
                format!("θ{}: {angle:.3} rad is {set:.3} rad (modulo 2π)", i + 1),
                Cause::Plain,
            ),
            _ => {}
        }
        true
    }

    /// The most roadmap samples the explorer plans with: a bigger roadmap takes minutes and
    /// gigabytes (the command line has no such limit).
    pub const MAX_SAMPLES: usize = 100_000;
    /// The fewest roadmap samples.
    pub const MIN_SAMPLES: usize = 10;

    /// Sets the roadmap's samples from a typed `value`, clamped to [`Self::MIN_SAMPLES`] ..
    /// [`Self::MAX_SAMPLES`]; the status line says when it was (or when the value is no
    /// count).
    pub fn set_samples(&mut self, value: f64) {
        if !value.is_finite() {
            self.say(format!("samples: {value} is not a count"), Cause::Plain);
            return;
        }
        let n = value
            .round()
            .clamp(Self::MIN_SAMPLES as f64, Self::MAX_SAMPLES as f64) as usize;
        if n as f64 != value.round() {
            self.say(
                format!(
                    "samples: {value} is outside the explorer's range {} to {}: set to {n} (the \
                     command line plans with any number)",
                    Self::MIN_SAMPLES,
                    Self::MAX_SAMPLES
                ),
                Cause::Plain,
            );
        }
        self.planning.settings.samples = n;
    }

    /// Nudges joint `i` by `steps` steps of 0.01 rad (0.001 rad when `fine`): the arrow keys.
    pub fn nudge_joint(&mut self, i: usize, steps: f64, fine: bool) {
        let step = if fine { 0.001 } else { 0.01 };
        if let Some(&x) = self.q.get(i) {
            self.set_joint(i, x + steps * step);
        }
    }

    /// Which elbow poses of a 2-link arm reach the end effector's point without collision (by
    /// the back end the task map is drawn with, [`shown`](Self::shown)), as a line for the
    /// task-space legend (`None` for longer arms).
    pub fn elbows_here(&self) -> Option<String> {
        let arm = &self.scene().arm;
        if arm.dof() != 2 {
            return None;
        }
        let poses = arm.inverse_kinematics(self.end_effector()).ok()?;
        let mut parts = Vec::new();
        let shown = self.shown();
        if let [only] = poses.as_slice() {
            // At full stretch the two elbows are one pose.
            let free = if shown.checker().collides(&only.angles) {
                "collides"
            } else {
                "free"
            };
            return Some(format!("here: one pose (arm straight), {free}"));
        }
        for elbow in [Elbow::Up, Elbow::Down] {
            if let Some(p) = poses.iter().find(|p| p.elbow == elbow) {
                let name = if elbow == Elbow::Up { "up" } else { "down" };
                let free = if shown.checker().collides(&p.angles) {
                    "collides"
                } else {
                    "free"
                };
                parts.push(format!("elbow {name} {free}"));
            }
        }
        Some(format!("here: {}", parts.join(", ")))
    }

    /// Moves the end effector towards `p`: the 2-link analytic solution with `elbow`, damped
    /// least squares from the current configuration for longer arms.
    pub fn drag_end_effector(&mut self, p: Point2<f64>, elbow: Elbow) {
        let q = self
            .scene()
            .arm
            .reach_towards(&self.q, p, elbow, &DampedLeastSquares::default());
        self.set_configuration(&q);
    }

    /// Clicking cell `(i, j)` of the C-space pane (`i` along the horizontal joint, `j` along
    /// the vertical one) sets those two joints to the cell's angles.
    pub fn click_cspace(&mut self, i: usize, j: usize) {
        let n = self.maps.resolution.max(2);
        let space = self.scene().arm.joint_space();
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
        let n = self.scene().arm.dof();
        if a < n && b < n && a != b {
            self.maps.joints = [a, b];
        }
    }

    // ----- maps and jobs -----

    /// The key of the C-space grid for the current settings.
    pub fn cspace_key(&self) -> CspaceKey {
        let mut fixed = self.q.clone();
        for &j in &self.maps.joints {
            if let Some(x) = fixed.get_mut(j) {
                *x = 0.0;
            }
        }
        CspaceKey {
            generation: self.generation(),
            resolution: self.maps.resolution.max(2),
            joints: self.maps.joints,
            fixed,
            backend: self.maps.backend,
        }
    }

    /// The key of the task-space map for the current settings.
    pub fn task_key(&self) -> TaskKey {
        let ws = self.scene().workspace;
        TaskKey {
            generation: self.generation(),
            resolution: self.maps.task_resolution.max(2),
            min: ws.min,
            max: ws.max,
            backend: self.maps.backend,
        }
    }

    /// Whether the C-space grid shown is not the one the current settings ask for.
    pub fn cspace_is_stale(&self) -> bool {
        self.jobs.cspace_is_stale(&self.cspace_key())
    }

    /// Whether the task map shown is not the one the current settings ask for.
    pub fn task_is_stale(&self) -> bool {
        self.jobs.task_is_stale(&self.task_key())
    }

    /// Progress of the background computations: `(what, fraction)` for each one running.
    pub fn progress(&self) -> Vec<(&'static str, f32)> {
        let mut out = self.jobs.progress();
        if let Some(f) = self.planning.progress() {
            out.push(("planning", f));
        }
        out
    }

    /// Whether a planning run is going on.
    pub fn is_planning(&self) -> bool {
        self.planning.running()
    }

    /// Whether a cancelled plan's worker is still winding down (its result will be dropped).
    pub fn planning_winding_down(&self) -> bool {
        self.planning.has_cancelled()
    }

    /// Waits for a cancelled plan's worker to stop and returns its (cancelled) outcome: for
    /// tests that check the cancel reached the worker.
    pub fn wait_cancelled_plan(&mut self) -> Option<PlanOutcome> {
        self.planning.wait_cancelled()
    }

    /// Whether any background computation is running.
    pub fn busy(&self) -> bool {
        self.jobs.busy() || self.planning.running()
    }

    /// Brings the maps up to date, once a frame: collects finished background results, and
    /// recomputes stale maps (inside the frame when cheap, e.g. the 256² C-space of a 2-link
    /// arm by row intervals, otherwise on a worker thread, one job per map at a time; a stale
    /// picture stays shown meanwhile). Playback is advanced separately, by [`Self::advance`].
    pub fn refresh(&mut self) {
        if self.shown.backend() != self.maps.backend {
            self.shown = Shown::new(&self.scene().world(), self.maps.backend);
        }
        if let Some(r) = self.planning.poll() {
            self.install_plan(r);
        }
        let world = self.scene().world();
        let task_key = self.task_key();
        let pixels = (task_key.resolution * task_key.resolution) as f64;
        let task_ms = if self.scene().arm.dof() == 2 {
            pixels * (100.0 + 40.0 * world.obstacles().len() as f64) * 1e-6
        } else {
            f64::INFINITY
        };
        let messages = self
            .jobs
            .refresh(&world, self.cspace_key(), task_key, task_ms, &self.maps);
        if let Some(m) = messages.into_iter().last() {
            self.say(m, Cause::Plain);
        }
        self.update_components();
        self.planning.winding_down();
        self.follow_status();
    }

    /// Blocks until every background computation has finished and the maps are current (for
    /// tests and scripted use).
    pub fn finish_jobs(&mut self) {
        loop {
            if let Some(r) = self.planning.wait() {
                self.install_plan(r);
            }
            if let Some(m) = self.jobs.wait().into_iter().last() {
                self.say(m, Cause::Plain);
            }
            self.refresh();
            if !self.busy() {
                break;
            }
        }
    }

    fn update_components(&mut self) {
        let version = self.jobs.cspace_version();
        if self.components.as_ref().is_some_and(|(v, _)| *v == version) {
            return;
        }
        self.components = self
            .jobs
            .cspace()
            .filter(|v| v.key.is_full() && v.map.dims() == 2)
            .and_then(|v| FreeComponents::of(&v.map).ok())
            .map(|c| (version, c));
    }

    // ----- planning -----

    /// Uses the current configuration as the plan's start.
    pub fn set_start_here(&mut self) {
        self.planning.set_start(self.q.clone());
        self.say_query();
    }

    /// Uses the current configuration as the plan's goal.
    pub fn set_goal_here(&mut self) {
        self.planning.set_goal(Goal::Config(self.q.clone()));
        self.say_query();
    }

    /// Uses the end-effector point `p` as the plan's goal (the modifier-click in the workspace).
    pub fn set_goal_point(&mut self, p: Point2<f64>) {
        self.planning.set_goal(Goal::point(p));
        self.say_query();
    }

    /// Puts what is wrong with the query (if anything) on the status line.
    fn say_query(&mut self) {
        if let Some(problem) = self.query_problem() {
            self.say(problem, Cause::Query);
        }
    }

    /// The state of one end: configuration `q` free or colliding with what, by the exact
    /// back end the planner uses (see [`shown`](Self::shown) for why).
    fn end_state(&self, q: &[f64]) -> EndState {
        let report = self.exact.report(q);
        if report.contacts.is_empty() {
            EndState::Free
        } else {
            EndState::Colliding(report.contacts.iter().map(|c| c.with).collect())
        }
    }

    /// The configurations that put the end effector at `p` (2-link arms: both elbows;
    /// `None` for longer arms, where the explorer cannot list them).
    fn goal_poses(&self, p: Point2<f64>) -> Option<Vec<Vec<f64>>> {
        let arm = &self.scene().arm;
        (arm.dof() == 2).then(|| {
            arm.inverse_kinematics(p)
                .map(|s| s.iter().map(|s| s.angles.to_vec()).collect())
                .unwrap_or_default()
        })
    }

    /// Start and goal, each free or in collision, and whether the C-space map joins them
    /// (computed on the torus of a 2-link arm's whole C-space; unknown on slices).
    pub fn query_check(&self) -> QueryCheck {
        let start = self.start().map(|s| self.end_state(s));
        let mut goal_configs: Vec<Vec<f64>> = Vec::new();
        let goal = self.goal().map(|g| match g {
            Goal::Config(q) => {
                goal_configs.push(q.clone());
                self.end_state(q)
            }
            Goal::Point { target, .. } => match self.goal_poses(*target) {
                None => EndState::Free,
                Some(poses) if poses.is_empty() => EndState::OutOfReach,
                Some(poses) => {
                    goal_configs = poses
                        .into_iter()
                        .filter(|q| !self.exact.collides(q))
                        .collect();
                    if goal_configs.is_empty() {
                        EndState::NoFreePose
                    } else {
                        EndState::Free
                    }
                }
            },
        });
        let connectivity = match (&self.components, self.start(), &start, &goal) {
            (Some((_, comps)), Some(s), Some(EndState::Free), Some(EndState::Free))
                if !goal_configs.is_empty() =>
            {
                let map = self.cspace().map(|v| &v.map);
                let label = |q: &[f64]| {
                    map.and_then(|m| m.nearest_cell(q).ok())
                        .and_then(|c| comps.label(c[0], c[1]))
                };
                match label(s) {
                    None => Connectivity::Unknown,
                    Some(ls) => {
                        let goals: Vec<Option<usize>> =
                            goal_configs.iter().map(|g| label(g)).collect();
                        if goals.contains(&Some(ls)) {
                            Connectivity::Connected
                        } else if goals.iter().all(|g| g.is_some()) {
                            Connectivity::Separate
                        } else {
                            Connectivity::Unknown
                        }
                    }
                }
            }
            _ => Connectivity::Unknown,
        };
        QueryCheck {
            start,
            goal,
            connectivity,
        }
    }

    /// Why planning cannot succeed, as a sentence, when the state already tells: an end in
    /// collision or out of reach, or start and goal in different free regions of the map.
    pub fn query_problem(&self) -> Option<String> {
        let check = self.query_check();
        if let Some(s) = check.start.as_ref().filter(|s| !s.is_free()) {
            return Some(format!("{}: move it first", s.sentence("start")));
        }
        if let Some(g) = check.goal.as_ref().filter(|g| !g.is_free()) {
            let what = match self.goal() {
                Some(Goal::Point { .. }) => "goal point",
                _ => "goal",
            };
            return Some(format!("{}: move it first", g.sentence(what)));
        }
        if check.connectivity == Connectivity::Separate {
            let n = self.cspace().map_or(0, |v| v.map.resolution());
            return Some(format!(
                "start and goal lie in different free regions of the {n}² C-space map: no path \
                 exists at this resolution (no number of roadmap samples finds one; move an obstacle)"
            ));
        }
        None
    }

    /// Starts planning from the start to the goal on a worker thread with the current
    /// settings (a newer request cancels a running one). Refuses, saying why, when there is
    /// no start or goal or an end is in collision.
    pub fn plan_now(&mut self) {
        if let Some(problem) = self.query_problem()
            && !problem.starts_with("start and goal lie")
        {
            self.say(problem, Cause::Query);
            return;
        }
        let world = self.scene().world();
        let limits = cspace_prm::TrajectoryParams::new(self.scene().rate_limits());
        match self.planning.start_job(world, self.generation(), limits) {
            Ok(()) => self.say(
                format!("planning with {}…", self.planning.settings.planner),
                Cause::Plain,
            ),
            Err(e) => self.say(e, Cause::Plain),
        }
    }

    /// Cancels the running plan (the Cancel button): the planner stops at its next
    /// termination check and its result is dropped; Plan can be pressed again at once.
    pub fn cancel_plan(&mut self) {
        if self.planning.cancel() {
            self.say("planning cancelled", Cause::Plain);
        }
    }

    /// Shows `outcome` as if a plan had just produced it (scripted use, benches).
    pub fn show_plan(&mut self, outcome: PlanOutcome) {
        self.install_plan(Ok(outcome));
    }

    fn install_plan(&mut self, r: Result<PlanOutcome, String>) {
        let outcome = match r {
            Ok(o) => o,
            Err(e) => {
                self.say(e, Cause::Plain);
                return;
            }
        };
        let cause = if outcome.path.is_empty() {
            Cause::Plan {
                generation: outcome.generation,
                start: self.start().map(<[f64]>::to_vec),
                goal: self.goal().cloned(),
            }
        } else {
            Cause::Plain
        };
        self.say(outcome.message.clone(), cause);
        if outcome.no_path
            && outcome.generation == self.generation()
            && let Some(problem) = self.query_problem()
        {
            // The map already tells why: say that instead of the roadmap's advice.
            let cause = self.cause.0.clone();
            self.say(format!("no plan: {problem}"), cause);
        }
        self.planning.install(outcome);
        if let Some(q) = self.planning.path().and_then(|p| p.first()).cloned() {
            self.set_configuration(&q);
        }
    }

    /// Forgets the plan and frees its roadmap; a running plan is cancelled.
    pub fn clear_plan(&mut self) {
        if self.planning.running() {
            self.say("planning cancelled", Cause::Plain);
        } else if matches!(self.cause.0, Cause::Plan { .. }) && self.cause.1 == self.status {
            self.say("", Cause::Plain);
        }
        self.planning.clear();
    }

    // ----- playback -----

    /// Starts or pauses the playback (from the start again when it had reached the end).
    pub fn toggle_play(&mut self) {
        self.planning.toggle_play();
    }

    /// Puts the timeline at `t ∈ [0, 1]` and the arm where the path is then.
    pub fn set_time(&mut self, t: f64) {
        self.planning.set_time(t);
        if let Some(q) = self.path_at(self.playback().t) {
            self.set_configuration(&q);
        }
    }

    /// Advances a running playback by `dt` seconds (the whole motion takes
    /// [`Planning::duration`]).
    pub fn advance(&mut self, dt: f64) {
        if self.planning.advance(dt) {
            self.set_time(self.playback().t);
        }
    }

    /// The configuration a fraction `t` of the way through the planned motion (by time along
    /// its trajectory, see [`Planning::path_at`]), if there is a path.
    pub fn path_at(&self, t: f64) -> Option<Vec<f64>> {
        self.planning.path_at(&self.scene().arm.joint_space(), t)
    }

    /// The planned path swept in the workspace: the arm at [`crate::export::GHOSTS`]
    /// configurations evenly spaced along it and the end effector's trace (the same as the
    /// exported figure's, [`cspace_plot::WorkspacePathFigure`]). `None` without a path.
    pub fn swept(&self) -> Option<Swept> {
        let configs = self.planning.path()?;
        let arm = &self.scene().arm;
        let space = arm.joint_space();
        let shown = self.shown();
        let ghosts = cspace_prm::Path::new(&space, configs.to_vec())
            .sample(&space, crate::export::GHOSTS)
            .into_iter()
            .filter_map(|q| {
                let joints = arm.joint_positions(&q).ok()?;
                let mut colliding = vec![false; arm.dof()];
                for c in shown.checker().report(&q).contacts {
                    if let Some(flag) = colliding.get_mut(c.link) {
                        *flag = true;
                    }
                }
                Some(Ghost {
                    q,
                    joints,
                    colliding,
                })
            })
            .collect();
        type Figure<'a> = cspace_plot::WorkspacePathFigure<'a>;
        let path = cspace_prm::Path::new(&space, configs.to_vec());
        let step = Figure::TRACE_STEP.max(path.length / Figure::MAX_TRACE as f64);
        let trace = path
            .densify(&space, step)
            .iter()
            .filter_map(|q| arm.end_effector(q).ok())
            .collect();
        Some(Swept { ghosts, trace })
    }

    /// What the panes show now, owned, for the export.
    pub fn snapshot(&self) -> PaneSnapshot {
        let scene = self.scene();
        PaneSnapshot {
            world: scene.world(),
            min: scene.workspace.min,
            max: scene.workspace.max,
            q: self.q.clone(),
            shown: self.shown().into_owned(),
            tree_depth: self.maps.tree_depth,
            cspace: self.cspace().map(|v| v.map.clone()),
            task: self.task().map(|v| v.map.clone()),
            // A hidden roadmap is not exported either (the path still is).
            plan: self.plan().cloned().map(|mut p| {
                if !self.show_roadmap {
                    p.roadmap = None;
                    p.nodes.clear();
                    p.edges.clear();
                }
                p
            }),
            start: self.start().map(<[f64]>::to_vec),
            goal: self.goal().cloned(),
        }
    }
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
