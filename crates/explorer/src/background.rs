//! The explorer's background jobs, in one place for every target: what runs off the frame
//! (the C-space grid, the task-space map, the export, the roadmap's picture, planning) and how.
//! On the desktop each job runs on a worker thread ([`Job`]); in the browser, which has no
//! threads, a job runs a slice per frame ([`crate::sliced::SlicedJob`] takes the name `Job`)
//! and planning goes to a web worker ([`crate::web_plan::WorkerJob`]).
//!
//! The modules that say *what* is computed ([`crate::maps`], [`crate::plan`],
//! [`crate::ui::paint`]) know nothing of how it is run; the slicing layer
//! ([`crate::sliced`]) and the planning worker ([`crate::web_plan`]) use them, and this module
//! uses all of them, so the imports point one way.

use crate::maps::{CspaceKey, CspaceView};
use crate::plan::PlanRequest;
use cspace_collision::World;
use cspace_map::MapError;
#[cfg(not(target_arch = "wasm32"))]
use cspace_map::ProgressCounter;
#[cfg(not(target_arch = "wasm32"))]
use std::sync::OnceLock;
#[cfg(not(target_arch = "wasm32"))]
use std::sync::mpsc::{Receiver, TryRecvError, channel};

#[cfg(target_arch = "wasm32")]
pub(crate) use crate::sliced::SlicedJob as Job;

/// The C-space job for `key`: on a worker thread, or in the browser computed a band of rows
/// per frame ([`crate::sliced`]).
pub(crate) fn cspace_job(world: World, key: CspaceKey) -> Job<Result<CspaceView, MapError>> {
    #[cfg(target_arch = "wasm32")]
    {
        crate::sliced::cspace_job(world, key)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        Job::spawn(move |bar| crate::maps::compute_cspace(&world, &key, bar))
    }
}

/// The job drawing the roadmap's picture ([`crate::raster::roadmap_image`] of `plan`'s
/// roadmap): on a worker thread, or in the browser in the raster worker from the drawing the
/// planning worker sent ([`crate::web_raster`]; a plan without one, a bounded batch of edges,
/// pixels or nodes at a time until the frame's slice is spent, [`crate::sliced::roadmap_job`]),
/// the same picture every way.
pub(crate) fn roadmap_job(
    kinds: [cspace_arm::JointKind; 2],
    joints: [usize; 2],
    plan: &crate::plan::PlanOutcome,
    side: usize,
) -> RoadmapJob {
    let (nodes, edges) = (plan.nodes.clone(), plan.edges.clone());
    #[cfg(all(target_arch = "wasm32", feature = "web"))]
    if let Some(drawing) = &plan.drawing {
        let spec = crate::web_raster::RasterSpec::new(kinds, joints, side, drawing.dim);
        return RoadmapJob::Worker(crate::web_raster::RasterJob::spawn(spec, drawing));
    }
    #[cfg(all(target_arch = "wasm32", feature = "web"))]
    {
        RoadmapJob::Sliced(crate::sliced::roadmap_job(
            kinds, joints, nodes, edges, side,
        ))
    }
    #[cfg(all(target_arch = "wasm32", not(feature = "web")))]
    {
        crate::sliced::roadmap_job(kinds, joints, nodes, edges, side)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        Job::spawn(move |_| crate::raster::roadmap_image(kinds, joints, &nodes, &edges, side))
    }
}

/// The roadmap's raster job ([`roadmap_job`]).
#[cfg(not(all(target_arch = "wasm32", feature = "web")))]
pub(crate) type RoadmapJob = Job<egui::ColorImage>;

/// The roadmap's raster job in the browser ([`roadmap_job`]): in the raster worker, or in
/// slices on the page for a plan without a drawing.
#[cfg(all(target_arch = "wasm32", feature = "web"))]
#[derive(Debug)]
pub(crate) enum RoadmapJob {
    /// In the raster worker.
    Worker(crate::web_raster::RasterJob),
    /// In slices on the page.
    Sliced(Job<egui::ColorImage>),
}

#[cfg(all(target_arch = "wasm32", feature = "web"))]
impl RoadmapJob {
    /// The picture once drawn (`Some(None)` once collected, or when it could not be drawn).
    pub(crate) fn poll(&self) -> Option<Option<egui::ColorImage>> {
        match self {
            Self::Worker(job) => job.poll(),
            Self::Sliced(job) => job.poll(),
        }
    }

    /// Whether the page draws it (in slices) rather than the raster worker.
    pub(crate) fn on_the_page(&self) -> bool {
        matches!(self, Self::Sliced(_))
    }
}

/// A planning run in the background: on a worker thread (the desktop), in a web worker (the
/// browser, [`crate::web_plan`]).
#[cfg(not(all(target_arch = "wasm32", feature = "web")))]
pub(crate) type PlanJob = Job<crate::plan::PlanOutcome>;
/// A planning run in the background: on a worker thread (the desktop), in a web worker (the
/// browser, [`crate::web_plan`]).
#[cfg(all(target_arch = "wasm32", feature = "web"))]
pub(crate) type PlanJob = crate::web_plan::WorkerJob;

/// Starts `request` in the background (see [`PlanJob`]).
pub(crate) fn plan_job(request: PlanRequest) -> PlanJob {
    #[cfg(all(target_arch = "wasm32", feature = "web"))]
    return crate::web_plan::WorkerJob::spawn(request);
    #[cfg(not(all(target_arch = "wasm32", feature = "web")))]
    Job::spawn(move |bar| crate::plan::run_plan(&request, bar))
}

/// The rayon pool background jobs run their parallel loops on, separate from the global pool
/// the frame's own computations use. `None` if it could not be built (jobs then use the global
/// pool).
#[cfg(not(target_arch = "wasm32"))]
fn background_pool() -> Option<&'static rayon::ThreadPool> {
    static POOL: OnceLock<Option<rayon::ThreadPool>> = OnceLock::new();
    POOL.get_or_init(|| {
        let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("explorer-worker-{i}"))
            .build()
            .ok()
    })
    .as_ref()
}

/// One computation running on a worker thread: its progress bar (hidden, read for the
/// indicator) and the channel its result arrives on. (In the browser, where there are no
/// threads, [`crate::sliced::SlicedJob`] takes its place.)
#[cfg(not(target_arch = "wasm32"))]
#[derive(Debug)]
pub(crate) struct Job<T> {
    bar: ProgressCounter,
    rx: Receiver<T>,
}

#[cfg(not(target_arch = "wasm32"))]
impl<T: Send + 'static> Job<T> {
    /// Runs `work` on a new thread, handing it a hidden progress bar to advance.
    pub(crate) fn spawn(work: impl FnOnce(&ProgressCounter) -> T + Send + 'static) -> Self {
        let bar = ProgressCounter::new();
        let (tx, rx) = channel();
        let b = bar.clone();
        std::thread::spawn(move || {
            let run = || work(&b);
            // On the background pool, so that the maps computed inside a frame (on rayon's
            // global pool) never queue behind a long background build.
            let out = match background_pool() {
                Some(pool) => pool.install(run),
                None => run(),
            };
            // The receiver may be gone (the job was replaced); nothing to do then.
            let _ = tx.send(out);
        });
        Self { bar, rx }
    }

    /// The fraction done, in `[0, 1]` (0 until the work has said how long it is).
    pub(crate) fn fraction(&self) -> f32 {
        match self.bar.length() {
            Some(len) if len > 0 => (self.bar.position() as f32 / len as f32).min(1.0),
            _ => 0.0,
        }
    }

    /// The result, if it has arrived. `Some(None)` means the worker died without one.
    pub(crate) fn poll(&self) -> Option<Option<T>> {
        match self.rx.try_recv() {
            Ok(v) => Some(Some(v)),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => Some(None),
        }
    }

    /// Waits for the result (tests and shutdown).
    pub(crate) fn wait(self) -> Option<T> {
        self.rx.recv().ok()
    }
}
