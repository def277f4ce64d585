//! Planning and playback: the start and goal, the planner's settings, the planning job (one at
//! a time, a newer request cancelling the older), its outcome and the timeline playing it back.

use crate::background::PlanJob;
use crate::plan::{PlanOutcome, PlanRequest, PlanSettings};
use cspace_arm::JointSpace;
use cspace_collision::World;
use cspace_prm::{Goal, Termination, TrajectoryParams};

/// The timeline of a planned motion.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Playback {
    /// Position in the motion's time, `0` at the start, `1` at the goal (a fraction of
    /// [`Planning::duration`]).
    pub t: f64,
    /// Whether it is running.
    pub playing: bool,
}

/// The query, the planner and its last answer.
#[derive(Debug)]
pub struct Planning {
    /// The planner and its parameters.
    pub settings: PlanSettings,
    start: Option<Vec<f64>>,
    goal: Option<Goal>,
    outcome: Option<PlanOutcome>,
    job: Option<PlanJob>,
    /// A cancelled job still running to its next termination check; its result is dropped.
    cancelled: Option<PlanJob>,
    stop: Termination,
    playback: Playback,
    /// Counts the outcomes installed or cleared, so a painter knows when its picture of the
    /// roadmap is stale.
    version: u64,
}

impl Planning {
    /// A query from `start` to `goal` (either may be missing), nothing planned.
    pub(crate) fn new(start: Option<Vec<f64>>, goal: Option<Goal>) -> Self {
        Self {
            settings: PlanSettings::default(),
            start,
            goal,
            outcome: None,
            job: None,
            cancelled: None,
            stop: Termination::never(),
            playback: Playback::default(),
            version: 0,
        }
    }

    /// The start configuration.
    pub(crate) fn start(&self) -> Option<&[f64]> {
        self.start.as_deref()
    }
    /// The goal.
    pub fn goal(&self) -> Option<&Goal> {
        self.goal.as_ref()
    }
    /// Sets the start.
    pub(crate) fn set_start(&mut self, q: Vec<f64>) {
        self.start = Some(q);
    }
    /// Sets the goal.
    pub(crate) fn set_goal(&mut self, goal: Goal) {
        self.goal = Some(goal);
    }
    /// The last outcome (roadmap and path).
    pub fn outcome(&self) -> Option<&PlanOutcome> {
        self.outcome.as_ref()
    }
    /// The outcome's path, when it has one.
    pub(crate) fn path(&self) -> Option<&[Vec<f64>]> {
        self.outcome
            .as_ref()
            .map(|o| o.path.as_slice())
            .filter(|p| !p.is_empty())
    }
    /// The outcome's timed trajectory, when its path was timed.
    pub(crate) fn trajectory(&self) -> Option<&cspace_prm::Trajectory> {
        self.outcome.as_ref().and_then(|o| o.trajectory.as_deref())
    }
    /// Whether a planning job runs.
    pub fn running(&self) -> bool {
        self.job.is_some()
    }
    /// The running job's progress.
    pub(crate) fn progress(&self) -> Option<f32> {
        self.job.as_ref().map(|j| j.fraction())
    }
    /// The playback timeline.
    pub(crate) fn playback(&self) -> Playback {
        self.playback
    }

    /// Counts the outcomes installed or cleared (see [`Self::outcome`]).
    pub fn version(&self) -> u64 {
        self.version
    }

    /// Cancels the running job through its [`Termination`] flag: it ends at its next check
    /// (the roadmap checks before every configuration and inside every edge), and its result
    /// is dropped. Returns whether a job was running. [`Self::running`] is `false` at once, so
    /// a new plan can start while the old worker winds down.
    pub(crate) fn cancel(&mut self) -> bool {
        self.stop.cancel();
        match self.job.take() {
            Some(job) => {
                self.cancelled = Some(job);
                true
            }
            None => false,
        }
    }

    /// Whether a cancelled job's worker has not reached its termination check yet.
    pub(crate) fn winding_down(&mut self) -> bool {
        if let Some(job) = &self.cancelled
            && job.poll().is_some()
        {
            self.cancelled = None;
        }
        self.cancelled.is_some()
    }

    /// Whether a cancelled job is still being waited for (as last seen by
    /// [`Self::winding_down`]).
    pub(crate) fn has_cancelled(&self) -> bool {
        self.cancelled.is_some()
    }

    /// Waits for a cancelled job's worker to stop and returns what it handed back (a
    /// cancelled run's outcome), for tests that check the cancel reached the worker.
    pub fn wait_cancelled(&mut self) -> Option<PlanOutcome> {
        self.cancelled.take()?.wait()
    }

    /// Starts planning on `world` at scene generation `generation` on a worker thread,
    /// cancelling a running job; the path is then timed under `trajectory`'s limits. `Err`
    /// says what is missing.
    pub(crate) fn start_job(
        &mut self,
        world: World,
        generation: u64,
        trajectory: TrajectoryParams,
    ) -> Result<(), String> {
        let (Some(start), Some(goal)) = (self.start.clone(), self.goal.clone()) else {
            return Err("set a start and a goal first".into());
        };
        self.cancel();
        self.stop = Termination::never();
        let request = PlanRequest {
            world,
            start,
            goal,
            settings: self.settings.clone(),
            generation,
            termination: self.stop.clone(),
            trajectory,
        };
        self.job = Some(crate::background::plan_job(request));
        Ok(())
    }

    /// The finished job's outcome, if it finished (`Some(Err)` when the worker died).
    pub(crate) fn poll(&mut self) -> Option<Result<PlanOutcome, String>> {
        let r = self.job.as_ref()?.poll()?;
        self.job = None;
        Some(r.ok_or_else(|| "the planner stopped without a result".to_string()))
    }

    /// Waits for the running job, if any.
    pub(crate) fn wait(&mut self) -> Option<Result<PlanOutcome, String>> {
        let job = self.job.take()?;
        Some(
            job.wait()
                .ok_or_else(|| "the planner stopped without a result".to_string()),
        )
    }

    /// Installs `outcome` and rewinds the timeline.
    pub(crate) fn install(&mut self, outcome: PlanOutcome) {
        self.outcome = Some(outcome);
        self.playback = Playback::default();
        self.version += 1;
    }

    /// Forgets the outcome (its roadmap is freed unless an export still holds it) and
    /// cancels a running job.
    pub(crate) fn clear(&mut self) {
        self.cancel();
        self.outcome = None;
        self.playback = Playback::default();
        self.version += 1;
    }

    /// The seconds the whole motion takes: the trajectory's duration when the path was timed,
    /// else [`PlanSettings::playback_seconds`].
    pub(crate) fn duration(&self) -> f64 {
        match self.outcome.as_ref().and_then(|o| o.trajectory.as_ref()) {
            Some(t) => t.duration(),
            None => self.settings.playback_seconds.max(0.1),
        }
    }

    /// Whether the outcome was planned on a scene generation other than `generation`.
    pub(crate) fn is_stale(&self, generation: u64) -> bool {
        self.outcome
            .as_ref()
            .is_some_and(|o| o.generation != generation)
    }

    /// Starts or pauses the playback (from the start again when it had reached the end).
    pub(crate) fn toggle_play(&mut self) {
        if self.path().is_none() {
            return;
        }
        if !self.playback.playing && self.playback.t >= 1.0 {
            self.playback.t = 0.0;
        }
        self.playback.playing = !self.playback.playing;
    }

    /// Puts the timeline at `t ∈ [0, 1]` (non-finite: 0).
    pub(crate) fn set_time(&mut self, t: f64) {
        self.playback.t = if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            0.0
        };
    }

    /// Advances a running playback by `dt` seconds; `true` when the timeline moved.
    pub(crate) fn advance(&mut self, dt: f64) -> bool {
        if !self.playback.playing {
            return false;
        }
        let total = self.duration();
        let t = if total > 0.0 {
            self.playback.t + dt / total
        } else {
            1.0
        };
        if t >= 1.0 {
            self.playback.playing = false;
        }
        self.set_time(t);
        true
    }

    /// The configuration a fraction `t` of the way through the motion, if there is a path:
    /// the timed trajectory at `t` of its duration when there is one (so the playback moves
    /// as fast as the limits allow, slowing into corners), else a fraction `t` of the path's
    /// joint-space length in `space`.
    pub(crate) fn path_at(&self, space: &JointSpace, t: f64) -> Option<Vec<f64>> {
        let path = self.path()?;
        match self.outcome.as_ref().and_then(|o| o.trajectory.as_ref()) {
            Some(traj) => Some(traj.at(t.clamp(0.0, 1.0) * traj.duration()).q),
            // The path is the planner's, already continuous: `Path::new` keeps it as it is.
            None => cspace_prm::Path::new(space, path.to_vec()).at(space, t),
        }
    }
}

impl Drop for Planning {
    /// A closing window stops its planner at once rather than leaving it to run on.
    fn drop(&mut self) {
        self.stop.cancel();
    }
}
