//! Planning and playback as the explorer runs them: starting, cancelling, installing and
//! clearing a plan, the timeline, the swept path and the export's snapshot.

use super::Explorer;
use super::status::Cause;
use crate::export::PaneSnapshot;
use crate::plan::PlanOutcome;
use nalgebra::Point2;

/// The arm at one configuration along a planned path, for drawing.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Ghost {
    /// The configuration.
    pub q: Vec<f64>,
    /// The base, the joints and the end effector there.
    pub joints: Vec<Point2<f64>>,
    /// Which links collide there, by the back end the panes show ([`Explorer::shown`]).
    pub colliding: Vec<bool>,
}

/// A planned path as the workspace pane (and its exported figure) sweeps it.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Swept {
    /// [`crate::export::GHOSTS`] arms evenly spaced along the path, start first, goal last.
    pub ghosts: Vec<Ghost>,
    /// The end effector along the path, densely (the figures' trace).
    pub trace: Vec<Point2<f64>>,
}

impl Explorer {
    /// The most roadmap samples the explorer plans with: a bigger roadmap takes minutes and
    /// gigabytes (the command line has no such limit).
    pub const MAX_SAMPLES: usize = 100_000;

    /// The fewest roadmap samples.
    pub(crate) const MIN_SAMPLES: usize = 10;

    /// Sets the roadmap's samples from a typed `value`, clamped to `Self::MIN_SAMPLES` ..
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

    /// Whether obstacles changed since the plan was made.
    pub(crate) fn plan_is_stale(&self) -> bool {
        self.planning.is_stale(self.edit.generation())
    }

    /// The playback position in seconds and the whole motion's duration: the trajectory's,
    /// time-optimal under the scene's joint limits, when the path was timed (see
    /// [`Planning::duration`](super::Planning::duration)).
    pub(crate) fn playback_seconds(&self) -> (f64, f64) {
        let total = self.planning.duration();
        (self.planning.playback().t * total, total)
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
        match self
            .planning
            .start_job(world, self.edit.generation(), limits)
        {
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

    pub(super) fn install_plan(&mut self, r: Result<PlanOutcome, String>) {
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
                start: self.planning.start().map(<[f64]>::to_vec),
                goal: self.planning.goal().cloned(),
            }
        } else {
            Cause::Plain
        };
        self.say(outcome.message.clone(), cause);
        if outcome.no_path
            && outcome.generation == self.edit.generation()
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

    /// Puts the timeline at `t ∈ [0, 1]` and the arm where the path is then.
    pub fn set_time(&mut self, t: f64) {
        self.planning.set_time(t);
        if let Some(q) = self.path_at(self.planning.playback().t) {
            self.set_configuration(&q);
        }
    }

    /// Advances a running playback by `dt` seconds (the whole motion takes
    /// [`Planning::duration`](super::Planning::duration)).
    pub(crate) fn advance(&mut self, dt: f64) {
        if self.planning.advance(dt) {
            self.set_time(self.planning.playback().t);
        }
    }

    /// The configuration a fraction `t` of the way through the planned motion (by time along
    /// its trajectory, see [`Planning::path_at`](super::Planning::path_at)), if there is a path.
    pub(crate) fn path_at(&self, t: f64) -> Option<Vec<f64>> {
        self.planning.path_at(&self.scene().arm.joint_space(), t)
    }

    /// The planned path swept in the workspace: the arm at [`crate::export::GHOSTS`]
    /// configurations evenly spaced along it and the end effector's trace (the same as the
    /// exported figure's, [`cspace_plot::WorkspacePathFigure`]). `None` without a path.
    pub(crate) fn swept(&self) -> Option<Swept> {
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
    pub(crate) fn snapshot(&self) -> PaneSnapshot {
        let scene = self.scene();
        PaneSnapshot {
            world: scene.world(),
            min: scene.workspace.min,
            max: scene.workspace.max,
            q: self.q.clone(),
            shown: self.shown().into_owned(),
            tree_depth: self.maps.tree_depth,
            cspace: self.jobs.cspace().map(|v| v.map.clone()),
            task: self.jobs.task().map(|v| v.map.clone()),
            cspace_key: self.jobs.cspace().map(|v| v.key.clone()),
            task_key: self
                .jobs
                .task()
                .map(|v| (v.key.clone(), self.maps.task_samples)),
            // A hidden roadmap is not exported either (the path still is).
            plan: self.planning.outcome().cloned().map(|mut p| {
                if !self.show_roadmap {
                    p.roadmap = None;
                    p.roadmap_file = None;
                    p.nodes = Default::default();
                    p.edges = Default::default();
                    p.drawing = None;
                }
                p
            }),
            start: self.planning.start().map(<[f64]>::to_vec),
            goal: self.planning.goal().cloned(),
        }
    }
}
