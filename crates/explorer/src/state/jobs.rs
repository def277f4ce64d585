//! Background jobs: the C-space and task-space maps (computed inside the frame when cheap, on a
//! worker thread otherwise, the last picture kept meanwhile) and the PNG export.

use crate::ExplorerError;
use crate::background::Job;
use crate::export::PaneSnapshot;
use crate::maps::{CspaceKey, CspaceView, TaskKey, TaskView, compute_cspace, compute_task};
use cspace_collision::{Backend, World};
use cspace_map::{MapError, ProgressCounter};
use std::path::{Path, PathBuf};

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

type ExportResult = Result<Vec<PathBuf>, ExplorerError>;

/// The maps shown, the jobs computing newer ones, and the export job.
#[derive(Debug, Default)]
pub struct Jobs {
    cspace: Option<CspaceView>,
    cspace_version: u64,
    cspace_job: Option<(CspaceKey, Job<Result<CspaceView, MapError>>)>,
    task: Option<TaskView>,
    task_version: u64,
    task_job: Option<(TaskKey, Job<Result<TaskView, MapError>>)>,
    export_job: Option<ExportJob>,
}

/// The export running in the background: on a worker thread (the desktop), in the export
/// worker (the browser, [`crate::web_export`]).
#[cfg(not(all(target_arch = "wasm32", feature = "web")))]
type ExportJob = Job<ExportResult>;
#[cfg(all(target_arch = "wasm32", feature = "web"))]
type ExportJob = crate::web_export::ExportJob;

impl Jobs {
    /// The C-space grid last computed (possibly stale while a newer one is computed).
    pub fn cspace(&self) -> Option<&CspaceView> {
        self.cspace.as_ref()
    }
    /// Counts the C-space grids installed.
    pub fn cspace_version(&self) -> u64 {
        self.cspace_version
    }
    /// The task-space map last computed.
    pub fn task(&self) -> Option<&TaskView> {
        self.task.as_ref()
    }
    /// Counts the task-space maps installed.
    pub(crate) fn task_version(&self) -> u64 {
        self.task_version
    }

    /// Progress of the running jobs: `(what, fraction)` each.
    pub(crate) fn progress(&self) -> Vec<(&'static str, f32)> {
        let mut out = Vec::new();
        if let Some((_, j)) = &self.cspace_job {
            out.push(("C-space", j.fraction()));
        }
        if let Some((_, j)) = &self.task_job {
            out.push(("task space", j.fraction()));
        }
        if let Some(j) = &self.export_job {
            out.push(("export", j.fraction()));
        }
        out
    }

    /// Whether any job runs.
    pub(crate) fn busy(&self) -> bool {
        self.cspace_job.is_some() || self.task_job.is_some() || self.export_job.is_some()
    }

    /// Whether the C-space grid shown is not `key`'s.
    pub(crate) fn cspace_is_stale(&self, key: &CspaceKey) -> bool {
        self.cspace.as_ref().is_none_or(|v| &v.key != key)
    }

    /// Whether the task map shown is not `key`'s.
    pub(crate) fn task_is_stale(&self, key: &TaskKey) -> bool {
        self.task.as_ref().is_none_or(|v| &v.key != key)
    }

    /// Collects finished results and starts the maps `cspace` and `task` when the ones shown
    /// are stale (inside the call when estimated under `settings.live_budget_ms`, else on a
    /// worker, one job per map at a time). `task_estimate_ms` is the task map's estimated cost.
    /// Returns messages for the status line (refusals, export results).
    pub(crate) fn refresh(
        &mut self,
        world: &World,
        cspace: CspaceKey,
        task: TaskKey,
        task_estimate_ms: f64,
        settings: &MapSettings,
    ) -> Vec<String> {
        let mut messages = self.poll();
        let obstacles = world.obstacles().len();
        if self.cspace_is_stale(&cspace) && self.cspace_job.is_none() {
            if cspace.estimated_ns(obstacles) * 1e-6 <= settings.live_budget_ms {
                let r = compute_cspace(world, &cspace, &ProgressCounter::new());
                messages.extend(self.install_cspace(cspace, r));
            } else {
                let job = crate::background::cspace_job(world.clone(), cspace.clone());
                self.cspace_job = Some((cspace, job));
            }
        }
        if self.task_is_stale(&task) && self.task_job.is_none() {
            let samples = settings.task_samples;
            if task_estimate_ms <= settings.live_budget_ms {
                let r = compute_task(world, &task, samples, &ProgressCounter::new());
                messages.extend(self.install_task(task, r));
            } else {
                let w = world.clone();
                let k = task.clone();
                self.task_job = Some((
                    task,
                    Job::spawn(move |bar| compute_task(&w, &k, samples, bar)),
                ));
            }
        }
        messages
    }

    fn install_cspace(
        &mut self,
        key: CspaceKey,
        r: Result<CspaceView, MapError>,
    ) -> Option<String> {
        match r {
            Ok(v) => {
                self.cspace = Some(v);
                self.cspace_version += 1;
                None
            }
            Err(e) => {
                // Keep the refused key so it is not retried every frame.
                if let Some(v) = &mut self.cspace {
                    v.key = key;
                }
                Some(format!("C-space map refused: {e}"))
            }
        }
    }

    fn install_task(&mut self, key: TaskKey, r: Result<TaskView, MapError>) -> Option<String> {
        match r {
            Ok(v) => {
                self.task = Some(v);
                self.task_version += 1;
                None
            }
            Err(e) => {
                if let Some(v) = &mut self.task {
                    v.key = key;
                }
                Some(format!("task-space map refused: {e}"))
            }
        }
    }

    /// Collects whatever finished, returning messages for the status line.
    fn poll(&mut self) -> Vec<String> {
        let mut messages = Vec::new();
        if let Some((key, job)) = &self.cspace_job
            && let Some(r) = job.poll()
        {
            let key = key.clone();
            self.cspace_job = None;
            match r {
                Some(r) => messages.extend(self.install_cspace(key, r)),
                None => messages.push("the C-space worker stopped without a result".into()),
            }
        }
        if let Some((key, job)) = &self.task_job
            && let Some(r) = job.poll()
        {
            let key = key.clone();
            self.task_job = None;
            match r {
                Some(r) => messages.extend(self.install_task(key, r)),
                None => messages.push("the task-space worker stopped without a result".into()),
            }
        }
        if let Some(job) = &self.export_job
            && let Some(r) = job.poll()
        {
            self.export_job = None;
            messages.push(export_message(r));
        }
        messages
    }

    /// Waits for every running job and installs its result, returning messages.
    pub(crate) fn wait(&mut self) -> Vec<String> {
        let mut messages = Vec::new();
        if let Some((key, job)) = self.cspace_job.take()
            && let Some(r) = job.wait()
        {
            messages.extend(self.install_cspace(key, r));
        }
        if let Some((key, job)) = self.task_job.take()
            && let Some(r) = job.wait()
        {
            messages.extend(self.install_task(key, r));
        }
        if let Some(job) = self.export_job.take() {
            messages.push(export_message(job.wait()));
        }
        messages
    }

    /// Whether an export runs.
    #[cfg_attr(not(all(target_arch = "wasm32", feature = "web")), allow(dead_code))]
    pub(crate) fn exporting(&self) -> bool {
        self.export_job.is_some()
    }

    /// Drops the running export: in the browser its worker is terminated and nothing is
    /// downloaded (the desktop offers no Cancel: its thread would still write the files).
    /// Whether one ran.
    #[cfg_attr(not(all(target_arch = "wasm32", feature = "web")), allow(dead_code))]
    pub(crate) fn cancel_export(&mut self) -> bool {
        self.export_job.take().is_some()
    }

    /// Starts writing `snapshot` as PNGs and SVGs into `dir` on a worker (ignored while one
    /// runs).
    pub(crate) fn export(&mut self, snapshot: PaneSnapshot, dir: &Path) -> bool {
        if self.export_job.is_some() {
            return false;
        }
        self.export_job = Some(export_job(snapshot, dir.to_path_buf()));
        true
    }
}

/// The export on a worker thread, writing the files into `dir`.
#[cfg(not(target_arch = "wasm32"))]
fn export_job(snapshot: PaneSnapshot, dir: PathBuf) -> Job<ExportResult> {
    Job::spawn(move |bar| {
        bar.set_length(1);
        let r = snapshot.write_all(&dir);
        bar.inc(1);
        r
    })
}

/// The export in the browser: in the export worker, each file downloaded as it comes.
#[cfg(all(target_arch = "wasm32", feature = "web"))]
fn export_job(snapshot: PaneSnapshot, dir: PathBuf) -> ExportJob {
    crate::web_export::ExportJob::spawn(&snapshot, dir)
}

/// The export in a wasm build without the page (no workers): a figure per frame, each kept as
/// `dir/NAME` in the page's files.
#[cfg(all(target_arch = "wasm32", not(feature = "web")))]
fn export_job(snapshot: PaneSnapshot, dir: PathBuf) -> Job<ExportResult> {
    let sink = move |name: &str, bytes: Vec<u8>| {
        crate::state::store::page::write(&dir.join(name), &bytes).map_err(ExplorerError::Download)
    };
    crate::sliced::export_job(snapshot, sink)
}

fn export_message(r: Option<ExportResult>) -> String {
    match r {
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
    }
}
