//! The explorer's state, separate from drawing. Its parts, each owning one concern:
//! - `edit`: the scene, the tool and the shape being drawn, the selection, dragging, undo and
//!   redo ([`SceneEditor`], read through [`Explorer::editor`]);
//! - `jobs`: the C-space and task-space maps and the background jobs computing them and the
//!   export ([`Jobs`], read through [`Explorer::jobs`]);
//! - `planning`: start, goal, the planning job, its outcome and the playback ([`Planning`],
//!   through [`Explorer::planning`] and [`Explorer::planning_mut`]).
//!
//! [`Explorer`] holds one of each plus the arm's configuration and the status line, and keeps
//! them consistent where an action touches more than one part (an edit makes the maps and the
//! plan stale and cancels a running plan). Those actions live beside the concern they serve:
//! `editing` (edits through the editor), `arm` (the configuration), `query` (start and goal
//! and what is wrong with them), `plans` (planning and playback), `views` (what the panes
//! show, the per-frame refresh), `status` (the status line and when it clears), `files`
//! (open, save, export). The egui layer reads the parts directly and calls these actions, so
//! everything here is tested without a window.

mod arm;
pub(crate) mod edit;
mod editing;
pub(crate) mod files;
pub(crate) mod jobs;
pub(crate) mod planning;
mod plans;
mod query;
mod status;
pub(crate) mod store;
mod views;

pub(crate) use edit::DragTarget;
pub use edit::{Drawing, SceneEditor, Tool};
pub(crate) use files::Pending;
pub use jobs::{Jobs, MapSettings};
pub use planning::Planning;
pub(crate) use query::{Connectivity, EndState};

use crate::maps::Shown;
use cspace_arm::Elbow;
use cspace_collision::Exact;
use cspace_map::FreeComponents;
use cspace_scene::Scene;
use status::Cause;
use std::path::PathBuf;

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
        let q = arm::initial_configuration(&scene);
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
    /// The query, planner and playback, to change the settings or the playback (actions that
    /// touch other parts too, like planning or setting the start, go through the explorer).
    pub fn planning_mut(&mut self) -> &mut Planning {
        &mut self.planning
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

    /// The scene as edited.
    pub fn scene(&self) -> &Scene {
        self.edit.scene()
    }
    /// The current configuration.
    pub fn configuration(&self) -> &[f64] {
        &self.q
    }
}
