//! What the panes show: the back end's checker, the maps' keys, and the per-frame refresh
//! collecting background results.

use super::Explorer;
use super::status::Cause;
use crate::maps::{CspaceKey, Shown, TaskKey};
use cspace_collision::Backend;
use cspace_map::FreeComponents;

impl Explorer {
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

    /// The key of the C-space grid for the current settings.
    pub fn cspace_key(&self) -> CspaceKey {
        let mut fixed = self.q.clone();
        for &j in &self.maps.joints {
            if let Some(x) = fixed.get_mut(j) {
                *x = 0.0;
            }
        }
        CspaceKey {
            generation: self.edit.generation(),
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
            generation: self.edit.generation(),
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

    pub(super) fn update_components(&mut self) {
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
}
