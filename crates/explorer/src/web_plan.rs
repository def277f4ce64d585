//! Planning in a web worker: the browser build's counterpart of the desktop's planning thread.
//!
//! A page has no threads, and a planner cannot be cut into slices from outside (a PRM's
//! roadmap is built by one call of `cspace_prm::build_roadmap`), so in a browser the whole
//! planning run goes to a second instance of the same wasm module in a dedicated worker
//! (`web/worker.js`), and the page goes on drawing meanwhile. The request crosses as JSON
//! ([`WireRequest`]: the world as a scene's TOML, the query, the planner settings, the
//! trajectory limits); the worker runs [`run_plan_with`] under the request's own termination
//! condition (the planner's limits) and sends the outcome back ([`WorkerReply`]): a small
//! JSON header (the path, the message) and the bulk as typed arrays whose buffers are
//! transferred, not copied (the drawing's node coordinates and edge indices, the roadmap in
//! `cspace_prm`'s own file format). The page keeps the drawing's arrays as they came (the
//! raster worker draws the roadmap's picture from them, [`crate::web_raster`]) and copies the
//! roadmap file in bounded slices between frames ([`Intake`]), so a two-million-edge outcome
//! never holds up a frame (decoding it as JSON on the page once held Cancel up for 4.4 s; taking
//! the edges in and drawing them on the page, frames of 117–150 ms); the file is read only when the export
//! needs the roadmap itself ([`crate::plan::RoadmapFile`]). The timed trajectory is
//! recomputed on the page from the path (the same deterministic computation the worker did; a
//! `Trajectory` has no serialised form).
//!
//! Cancel cannot reach a busy worker by a message (and a shared flag would need a
//! cross-origin-isolated page), so a cancelled job's worker is terminated at once and a fresh
//! one started for the next plan.
//!
//! The wire format builds and is tested on every target: a request that goes through it plans
//! exactly what [`crate::plan::run_plan`] plans directly.

use crate::plan::{PlanOutcome, PlanRequest, PlanSettings, RoadmapFile, run_plan_with, time_path};
use crate::sliced::Slices;
use crate::web_raster::Flat;
use cspace_arm::{Goal, GoalRegion};
use cspace_collision::{Exact, Progress, ProgressCounter, World};
use cspace_prm::{EdgeMode, Termination, TrajectoryParams};
use nalgebra::Point2;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A goal as it crosses to a worker.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(crate) enum WireGoal {
    Config(Vec<f64>),
    Point {
        x: f64,
        y: f64,
        tolerance: f64,
        attempts: usize,
        seed: u64,
        max_iterations: usize,
    },
}

/// A planning request as it crosses to the worker (JSON).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(crate) struct WireRequest {
    /// The world as a scene file (TOML): the arm, the obstacles inline, self-collision.
    scene: String,
    start: Vec<f64>,
    goal: WireGoal,
    settings: PlanSettings,
    generation: u64,
    trajectory: TrajectoryParams,
}

impl WireRequest {
    /// The wire form of `request` (its termination flag stays behind: a cancel terminates the
    /// worker).
    pub(crate) fn of(request: &PlanRequest) -> Self {
        Self {
            scene: world_toml(&request.world, "the page's planning request"),
            start: request.start.clone(),
            goal: WireGoal::of(&request.goal),
            settings: request.settings.clone(),
            generation: request.generation,
            trajectory: request.trajectory.clone(),
        }
    }

    /// The request again, with a termination of its own (never cancelled: the planner's own
    /// limits still apply). `Err` says what of it does not read.
    pub(crate) fn into_request(self) -> Result<PlanRequest, String> {
        let scene = cspace_scene::Scene::from_toml_str(&self.scene, "the planning request")
            .map_err(|e| e.to_string())?;
        Ok(PlanRequest {
            world: scene.world(),
            start: self.start,
            goal: self.goal.into_goal(),
            settings: self.settings,
            generation: self.generation,
            termination: Termination::never(),
            trajectory: self.trajectory,
        })
    }
}

/// `world` as a scene file (TOML) for a worker: the arm, every obstacle inline (the worker
/// has no files), self-collision; `origin` says where it comes from.
pub(crate) fn world_toml(world: &World, origin: &str) -> String {
    let mut scene = cspace_scene::Scene::seed();
    scene.name = "plan".into();
    scene.origin = origin.into();
    scene.arm = world.arm().clone();
    scene.obstacles = world.obstacles().to_vec();
    scene.occupancy.clear();
    scene.clouds.clear();
    scene.self_collision = world.self_collision();
    scene.query = None;
    scene.to_toml()
}

impl WireGoal {
    /// The wire form of `goal`.
    pub(crate) fn of(goal: &Goal) -> Self {
        match goal {
            Goal::Config(q) => WireGoal::Config(q.clone()),
            Goal::Point { target, region } => WireGoal::Point {
                x: target.x,
                y: target.y,
                tolerance: region.tolerance,
                attempts: region.attempts,
                seed: region.seed,
                max_iterations: region.max_iterations,
            },
        }
    }

    /// The goal again.
    pub(crate) fn into_goal(self) -> Goal {
        match self {
            WireGoal::Config(q) => Goal::Config(q),
            WireGoal::Point {
                x,
                y,
                tolerance,
                attempts,
                seed,
                max_iterations,
            } => Goal::Point {
                target: Point2::new(x, y),
                region: GoalRegion {
                    tolerance,
                    attempts,
                    seed,
                    max_iterations,
                },
            },
        }
    }
}

/// The small part of a planning outcome as it comes back from the worker (JSON): everything
/// but the drawing's nodes and edges and the roadmap file, which cross as typed arrays
/// ([`WorkerReply`]).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct WireHeader {
    no_path: bool,
    /// Coordinates per node of the flat node array.
    dim: usize,
    path: Vec<Vec<f64>>,
    length: f64,
    message: String,
    generation: u64,
    /// Whether the worker timed the path (it is timed again on the page)...
    timed: bool,
    /// ...in this edge mode (the roadmap's query edges; the settings' edges without one).
    edges: Option<EdgeMode>,
    /// The fingerprint the roadmap file was saved under.
    fingerprint: String,
}

/// What the worker hands back for one request: the outcome's header as JSON, and its bulk as
/// flat arrays, which the worker posts as typed arrays whose buffers are transferred, not
/// copied: the drawing's node coordinates (`dim` per node), its edges as node index pairs,
/// and the roadmap in `cspace_prm`'s file format ([`cspace_prm::Roadmap::save`]). The page takes
/// them in ([`Intake`]).
#[derive(Clone, Debug)]
pub(crate) struct WorkerReply {
    pub(crate) header: String,
    pub(crate) nodes: Vec<f64>,
    pub(crate) edges: Vec<u32>,
    pub(crate) roadmap: Option<Vec<u8>>,
}

impl WorkerReply {
    /// The wire form of `outcome`, planned in `edges` mode when it has no roadmap.
    pub(crate) fn of(outcome: &PlanOutcome, edges: EdgeMode) -> Result<Self, String> {
        let dim = outcome.nodes.first().map_or(0, Vec::len);
        let mut nodes = Vec::with_capacity(outcome.nodes.len() * dim);
        for q in outcome.nodes.iter() {
            if q.len() != dim {
                return Err(format!("a roadmap node of {} joints, not {dim}", q.len()));
            }
            nodes.extend_from_slice(q);
        }
        let index = |i: usize| u32::try_from(i).map_err(|_| format!("node index {i} over 2³²"));
        let mut flat = Vec::with_capacity(outcome.edges.len() * 2);
        for &(a, b) in outcome.edges.iter() {
            flat.push(index(a)?);
            flat.push(index(b)?);
        }
        let file = match &outcome.roadmap {
            Some(r) => Some(RoadmapFile::of(r).map_err(|e| e.to_string())?),
            None => None,
        };
        let header = WireHeader {
            no_path: outcome.no_path,
            dim,
            path: outcome.path.clone(),
            length: outcome.length,
            message: outcome.message.clone(),
            generation: outcome.generation,
            timed: outcome.trajectory.is_some(),
            edges: Some(outcome.roadmap.as_ref().map_or(edges, |r| r.query_edges())),
            fingerprint: file
                .as_ref()
                .map_or_else(String::new, |f| f.fingerprint.clone()),
        };
        Ok(Self {
            header: serde_json::to_string(&header).map_err(|e| e.to_string())?,
            nodes,
            edges: flat,
            roadmap: file.map(|f| Arc::try_unwrap(f.bytes).unwrap_or_else(|b| (*b).clone())),
        })
    }

    /// The page's intake of this reply (the tests' stand-in for the typed arrays).
    #[cfg(not(all(target_arch = "wasm32", feature = "web")))]
    pub(crate) fn intake(
        self,
        world: &World,
        settings: &PlanSettings,
        limits: &TrajectoryParams,
    ) -> Result<VecIntake, String> {
        Intake::new(
            &self.header,
            self.nodes,
            self.edges,
            self.roadmap,
            world,
            settings,
            limits,
        )
    }
}

/// The intake of a reply held in `Vec`s (the tests' stand-in for the typed arrays).
#[cfg(not(all(target_arch = "wasm32", feature = "web")))]
pub(crate) type VecIntake = Intake<Vec<f64>, Vec<u32>, Vec<u8>>;

/// Roadmap file bytes taken per unit of the intake's work.
pub(crate) const INTAKE_BYTES: usize = 1024 * 1024;

/// The page taking a worker's reply in: the drawing's node coordinates and edge indices are
/// kept as they came ([`crate::web_raster::Drawing`]: the raster worker draws from them, the
/// page never walks them), the roadmap file is copied out of its array a bounded batch at a
/// time ([`INTAKE_BYTES`], between checks of the slice's deadline:
/// [`crate::sliced::Slices`]), then the path is timed; the result is the outcome the worker
/// planned. The bar counts bytes (and one unit for the rest).
pub(crate) struct Intake<F, I, B> {
    header: WireHeader,
    /// The drawing's arrays, until the outcome takes them.
    drawing: Option<(F, I)>,
    roadmap_src: Option<B>,
    roadmap: Vec<u8>,
    world: World,
    edge_mode: EdgeMode,
    limits: TrajectoryParams,
}

impl<F, I, B> Intake<F, I, B>
where
    F: Flat<f64> + Into<crate::web_raster::NodeArray>,
    I: Flat<u32> + Into<crate::web_raster::EdgeArray>,
    B: Flat<u8>,
{
    /// The intake of the reply `header` with its arrays, the path to be timed on `world` under
    /// `limits` (in the header's edge mode, or `settings`'). `Err` says what of it does not
    /// read.
    pub(crate) fn new(
        header: &str,
        nodes: F,
        edges: I,
        roadmap: Option<B>,
        world: &World,
        settings: &PlanSettings,
        limits: &TrajectoryParams,
    ) -> Result<Self, String> {
        let header: WireHeader = serde_json::from_str(header).map_err(|e| e.to_string())?;
        match (nodes.len(), header.dim) {
            (0, _) => {}
            (_, 0) => return Err("node coordinates without a dimension".into()),
            (n, d) if n % d != 0 => {
                return Err(format!("{n} node coordinates are no whole nodes of {d}"));
            }
            _ => {}
        }
        if edges.len() % 2 != 0 {
            return Err(format!("{} edge indices are no whole edges", edges.len()));
        }
        let edge_mode = header.edges.unwrap_or(settings.request().edges);
        let bytes = roadmap.as_ref().map_or(0, Flat::len);
        Ok(Self {
            roadmap: Vec::with_capacity(bytes),
            header,
            drawing: Some((nodes, edges)),
            roadmap_src: roadmap,
            world: world.clone(),
            edge_mode,
            limits: limits.clone(),
        })
    }

    /// All of the intake's work, in units.
    fn units(&self) -> u64 {
        let bytes = self.roadmap_src.as_ref().map_or(0, Flat::len);
        bytes as u64 + 1
    }

    /// One unit of work; the outcome once all is taken in.
    fn unit(&mut self, bar: &ProgressCounter) -> Option<Result<PlanOutcome, String>> {
        if let Some(src) = &self.roadmap_src {
            let from = self.roadmap.len();
            if from < src.len() {
                let end = (from + INTAKE_BYTES).min(src.len());
                self.roadmap.resize(end, 0);
                src.copy_into(from, &mut self.roadmap[from..end]);
                bar.inc((end - from) as u64);
                return None;
            }
        }
        bar.inc(1);
        Some(Ok(self.outcome()))
    }

    /// The outcome of what was taken in, its path timed.
    fn outcome(&mut self) -> PlanOutcome {
        let h = &self.header;
        let trajectory = if h.timed && !h.path.is_empty() {
            let path = cspace_prm::Path {
                configs: h.path.clone(),
                length: h.length,
                length_before_smoothing: h.length,
            };
            time_path(
                &Exact::new(self.world.clone()),
                self.edge_mode,
                &path,
                &self.limits,
            )
            .ok()
            .map(Arc::new)
        } else {
            None
        };
        let roadmap_file = self.roadmap_src.is_some().then(|| RoadmapFile {
            bytes: Arc::new(std::mem::take(&mut self.roadmap)),
            fingerprint: h.fingerprint.clone(),
        });
        let drawing = self
            .drawing
            .take()
            .map(|(nodes, edges)| crate::web_raster::Drawing {
                dim: h.dim,
                nodes: nodes.into(),
                edges: edges.into(),
            });
        PlanOutcome {
            roadmap: None,
            roadmap_file,
            no_path: h.no_path,
            drawing,
            path: h.path.clone(),
            length: h.length,
            message: h.message.clone(),
            generation: h.generation,
            trajectory,
            ..PlanOutcome::default()
        }
    }
}

impl<F, I, B> Slices<Result<PlanOutcome, String>> for Intake<F, I, B>
where
    F: Flat<f64> + Into<crate::web_raster::NodeArray>,
    I: Flat<u32> + Into<crate::web_raster::EdgeArray>,
    B: Flat<u8>,
{
    fn step(
        &mut self,
        bar: &ProgressCounter,
        stop: &Termination,
    ) -> Option<Result<PlanOutcome, String>> {
        if bar.length().is_none() {
            bar.set_length(self.units());
        }
        loop {
            if let Some(out) = self.unit(bar) {
                return Some(out);
            }
            if stop.check().is_err() {
                return None;
            }
        }
    }
}

/// What the worker does with one request (JSON in), reporting to `progress`.
pub(crate) fn plan_reply(request: &str, progress: Progress) -> Result<WorkerReply, String> {
    let wire: WireRequest = serde_json::from_str(request).map_err(|e| e.to_string())?;
    let request = wire.into_request()?;
    let outcome = run_plan_with(&request, progress);
    WorkerReply::of(&outcome, request.settings.request().edges)
}

#[cfg(all(target_arch = "wasm32", feature = "web"))]
pub(crate) use browser::{WorkerJob, last_arrival};

/// The worker on both sides: the page's [`WorkerJob`] and the worker's [`plan_in_worker`].
#[cfg(all(target_arch = "wasm32", feature = "web"))]
mod browser {
    use super::{Flat, Intake, WireRequest, WorkerReply, plan_reply};
    use crate::browser::field;
    use crate::plan::{PlanOutcome, PlanRequest, PlanSettings};
    use crate::sliced::{Slices, slice_deadline};
    use cspace_collision::{Observer, Progress, ProgressCounter, World};
    use cspace_prm::{Termination, TrajectoryParams};
    use js_sys::{Float64Array, Uint8Array, Uint32Array};
    use std::cell::{Cell, RefCell};
    use std::rc::Rc;
    use wasm_bindgen::JsCast;
    use wasm_bindgen::prelude::*;

    impl Flat<f64> for Float64Array {
        fn len(&self) -> usize {
            self.length() as usize
        }
        fn copy_into(&self, from: usize, out: &mut [f64]) {
            self.subarray(from as u32, (from + out.len()) as u32)
                .copy_to(out);
        }
    }

    impl Flat<u32> for Uint32Array {
        fn len(&self) -> usize {
            self.length() as usize
        }
        fn copy_into(&self, from: usize, out: &mut [u32]) {
            self.subarray(from as u32, (from + out.len()) as u32)
                .copy_to(out);
        }
    }

    impl Flat<u8> for Uint8Array {
        fn len(&self) -> usize {
            self.length() as usize
        }
        fn copy_into(&self, from: usize, out: &mut [u8]) {
            self.subarray(from as u32, (from + out.len()) as u32)
                .copy_to(out);
        }
    }

    /// A reply as it arrived from the worker: the header's JSON and the typed arrays.
    struct Arrived {
        header: String,
        nodes: Float64Array,
        edges: Uint32Array,
        roadmap: Option<Uint8Array>,
    }

    /// What the worker sent about the running job.
    #[derive(Default)]
    struct Shared {
        fraction: f32,
        /// The reply, or why there is none.
        result: Option<Result<Arrived, String>>,
    }

    thread_local! {
        /// The worker (started with the first plan, replaced after a cancel) and the job it
        /// works on: `(id, what it reported)`.
        static WORKER: RefCell<Option<web_sys::Worker>> = const { RefCell::new(None) };
        static CURRENT: RefCell<Option<(u32, Rc<RefCell<Shared>>)>> = const { RefCell::new(None) };
        static NEXT_ID: Cell<u32> = const { Cell::new(0) };
        /// In the worker: where progress is posted during a run.
        static POST: RefCell<Option<js_sys::Function>> = const { RefCell::new(None) };
        /// The last reply's arrival on the page, for the browser test: when it came and when
        /// it was taken in (ms of the page's clock), and the slices that took.
        static ARRIVAL: Cell<Option<(f64, Option<f64>, u32)>> = const { Cell::new(None) };
    }

    fn now() -> f64 {
        web_sys::window()
            .and_then(|w| w.performance())
            .map_or(0.0, |p| p.now())
    }

    /// The last reply's arrival: when it came, when it was taken in (ms of the page's clock),
    /// and in how many slices.
    pub(crate) fn last_arrival() -> Option<(f64, Option<f64>, u32)> {
        ARRIVAL.with(Cell::get)
    }

    /// The reply's fields in `data`, if it is one.
    fn arrived(data: &JsValue) -> Option<Result<Arrived, String>> {
        let header = field(data, "header").as_string()?;
        let nodes = field(data, "nodes").dyn_into::<Float64Array>();
        let edges = field(data, "edges").dyn_into::<Uint32Array>();
        let roadmap = field(data, "roadmap").dyn_into::<Uint8Array>().ok();
        Some(match (nodes, edges) {
            (Ok(nodes), Ok(edges)) => Ok(Arrived {
                header,
                nodes,
                edges,
                roadmap,
            }),
            _ => Err("the planning worker's reply lacks its nodes or edges".into()),
        })
    }

    /// The worker's messages: `{id, done, total}` progress, `{id, header, nodes, edges,
    /// roadmap}` (the reply) or `{id, error}`.
    fn on_message(event: web_sys::MessageEvent) {
        let data = event.data();
        let Some(shared) = crate::browser::current_job(&CURRENT, &data) else {
            return;
        };
        let mut s = shared.borrow_mut();
        if let Some(reply) = arrived(&data) {
            ARRIVAL.with(|a| a.set(Some((now(), None, 0))));
            s.result = Some(reply);
        } else if let Some(error) = field(&data, "error").as_string() {
            s.result = Some(Err(error));
        } else if let (Some(done), Some(total)) = (
            field(&data, "done").as_f64(),
            field(&data, "total").as_f64(),
        ) && total > 0.0
        {
            s.fraction = (done / total).clamp(0.0, 1.0) as f32;
        }
    }

    /// A worker that died (a trap in the planner, a script that did not load): the current
    /// job fails with its message, and the next plan starts a fresh worker.
    fn on_error(event: web_sys::ErrorEvent) {
        crate::browser::worker_failed(&event, "planning", &CURRENT, &WORKER, |shared, message| {
            shared.borrow_mut().result = Some(Err(message));
        });
    }

    fn stop_worker() {
        crate::browser::stop_worker_in(&WORKER);
    }

    /// The worker, started when there is none ([`crate::browser::worker_in`]).
    fn worker() -> Result<web_sys::Worker, JsValue> {
        crate::browser::worker_in(&WORKER, on_message, on_error)
    }

    /// The page's intake of a reply, a slice per frame.
    type PageIntake = Intake<Float64Array, Uint32Array, Uint8Array>;

    /// A planning run in the worker, with the API of the desktop's [`crate::background::Job`].
    pub(crate) struct WorkerJob {
        shared: Rc<RefCell<Shared>>,
        stop: Termination,
        world: World,
        settings: PlanSettings,
        limits: TrajectoryParams,
        /// The reply being taken in, once it arrived, with its bar.
        intake: RefCell<Option<(PageIntake, ProgressCounter)>>,
        collected: Cell<bool>,
    }

    impl std::fmt::Debug for WorkerJob {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.debug_struct("WorkerJob")
                .field("fraction", &self.fraction())
                .finish_non_exhaustive()
        }
    }

    impl WorkerJob {
        /// Sends `request` to the worker (starting one if needed). A worker that cannot be
        /// started gives a job whose outcome says why.
        pub(crate) fn spawn(request: PlanRequest) -> Self {
            let shared = Rc::new(RefCell::new(Shared::default()));
            let id = NEXT_ID.with(|n| {
                n.set(n.get().wrapping_add(1));
                n.get()
            });
            CURRENT.with(|c| *c.borrow_mut() = Some((id, shared.clone())));
            let sent = serde_json::to_string(&WireRequest::of(&request))
                .map_err(|e| e.to_string())
                .and_then(|text| {
                    let message = js_sys::Object::new();
                    js_sys::Reflect::set(&message, &"id".into(), &id.into())
                        .and_then(|_| {
                            js_sys::Reflect::set(&message, &"request".into(), &text.into())
                        })
                        .and_then(|_| worker())
                        .and_then(|w| w.post_message(&message))
                        .map_err(|e| format!("{e:?}"))
                });
            if let Err(e) = sent {
                shared.borrow_mut().result =
                    Some(Err(format!("the planning worker could not start: {e}")));
            }
            Self {
                shared,
                stop: request.termination,
                world: request.world,
                settings: request.settings,
                limits: request.trajectory,
                intake: RefCell::new(None),
                collected: Cell::new(false),
            }
        }

        /// The fraction done, as the worker last reported it.
        pub(crate) fn fraction(&self) -> f32 {
            self.shared.borrow().fraction
        }

        /// The outcome once the worker sent it and the page took it in, a slice a poll
        /// (`Some(None)` when collected already or cancelled: a cancelled job's worker is
        /// terminated here, and a reply being taken in is dropped).
        pub(crate) fn poll(&self) -> Option<Option<PlanOutcome>> {
            if self.collected.get() {
                return Some(None);
            }
            if self.stop.is_cancelled() {
                self.collected.set(true);
                self.intake.borrow_mut().take();
                if CURRENT.with(|c| {
                    c.borrow()
                        .as_ref()
                        .is_some_and(|(_, s)| Rc::ptr_eq(s, &self.shared))
                }) {
                    CURRENT.with(|c| *c.borrow_mut() = None);
                    stop_worker();
                }
                return Some(None);
            }
            let mut intake = self.intake.borrow_mut();
            if intake.is_none() {
                let reply = self.shared.borrow_mut().result.take()?;
                match reply.and_then(|a| {
                    Intake::new(
                        &a.header,
                        a.nodes,
                        a.edges,
                        a.roadmap,
                        &self.world,
                        &self.settings,
                        &self.limits,
                    )
                }) {
                    Ok(i) => *intake = Some((i, ProgressCounter::new())),
                    Err(e) => return Some(Some(self.failed(e))),
                }
                // The first slice in the next frame: this one may have spent its time.
                return None;
            }
            let (work, bar) = intake.as_mut()?;
            let out = work.step(bar, &slice_deadline());
            ARRIVAL.with(|a| {
                if let Some((at, _, slices)) = a.get() {
                    a.set(Some((at, out.is_some().then(now), slices + 1)));
                }
            });
            let out = out?;
            *intake = None;
            self.collected.set(true);
            Some(Some(out.unwrap_or_else(|e| self.failed(e))))
        }

        fn failed(&self, e: String) -> PlanOutcome {
            self.collected.set(true);
            PlanOutcome {
                message: format!("planning failed: {e}"),
                ..PlanOutcome::default()
            }
        }

        /// A page cannot wait for its worker: `None` (the explorer polls once a frame).
        pub(crate) fn wait(self) -> Option<PlanOutcome> {
            None
        }
    }

    /// Posts progress from the worker (at most every 50 ms, and at each start).
    struct Posting {
        bar: ProgressCounter,
        last: std::sync::Mutex<f64>,
    }

    impl Posting {
        fn post(&self, force: bool) {
            let now = js_sys::Date::now();
            let Ok(mut last) = self.last.lock() else {
                return;
            };
            if !force && now - *last < 50.0 {
                return;
            }
            *last = now;
            let (done, total) = (self.bar.position(), self.bar.length().unwrap_or(0));
            POST.with(|p| {
                if let Some(f) = p.borrow().as_ref() {
                    let _ = f.call2(
                        &JsValue::NULL,
                        &(done as f64).into(),
                        &(total as f64).into(),
                    );
                }
            });
        }
    }

    impl Observer for Posting {
        fn start(&self, _what: &str, units: u64, _estimate_ns: f64) {
            self.bar.set_length(units);
            self.post(true);
        }
        fn inc(&self, units: u64) {
            self.bar.inc(units);
            self.post(false);
        }
    }

    /// The reply as a JS object `{header, nodes, edges, roadmap}`: the header's JSON and
    /// typed arrays of the worker's own (copied out of its wasm memory once), whose buffers
    /// `web/worker.js` transfers to the page.
    fn reply_object(reply: &WorkerReply) -> Result<JsValue, JsValue> {
        let out = js_sys::Object::new();
        js_sys::Reflect::set(&out, &"header".into(), &reply.header.as_str().into())?;
        js_sys::Reflect::set(
            &out,
            &"nodes".into(),
            &Float64Array::from(reply.nodes.as_slice()),
        )?;
        js_sys::Reflect::set(
            &out,
            &"edges".into(),
            &Uint32Array::from(reply.edges.as_slice()),
        )?;
        let roadmap = match &reply.roadmap {
            Some(bytes) => Uint8Array::from(bytes.as_slice()).into(),
            None => JsValue::NULL,
        };
        js_sys::Reflect::set(&out, &"roadmap".into(), &roadmap)?;
        Ok(out.into())
    }

    /// In the worker (`web/worker.js`): plans the JSON `request` and returns the reply
    /// `{header, nodes, edges, roadmap}` (see [`WorkerReply`]), calling `progress(done,
    /// total)` as the planner reports its work.
    #[wasm_bindgen]
    pub fn plan_in_worker(request: &str, progress: js_sys::Function) -> Result<JsValue, JsValue> {
        POST.with(|p| *p.borrow_mut() = Some(progress));
        let observer = Posting {
            bar: ProgressCounter::new(),
            last: std::sync::Mutex::new(0.0),
        };
        let out = plan_reply(request, Progress::to(observer));
        POST.with(|p| *p.borrow_mut() = None);
        reply_object(&out.map_err(|e| JsValue::from_str(&e))?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cspace_collision::ProgressCounter;

    fn request(planner: &'static str, goal: Goal) -> PlanRequest {
        let mut scene = cspace_scene::Scene::seed();
        // A polygon too, so every obstacle kind the explorer draws crosses the wire.
        let square = cspace_collision::Polygon::new(vec![
            Point2::new(0.61, 0.6),
            Point2::new(0.7, 0.6),
            Point2::new(0.7, 0.7123456789),
            Point2::new(0.6, 0.7),
        ])
        .expect("square");
        scene
            .obstacles
            .push(cspace_collision::Obstacle::Polygon(square));
        PlanRequest {
            world: scene.world(),
            start: vec![std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2],
            goal,
            settings: PlanSettings {
                planner,
                samples: 300,
                ..PlanSettings::default()
            },
            generation: 7,
            termination: Termination::never(),
            trajectory: cspace_prm::TrajectoryParams::new(scene.rate_limits()),
        }
    }

    /// Takes `intake` in a unit at a time (each slice's condition fires at its first check):
    /// every slice bounded, the outcome at the end, with the slices it took.
    fn take_in(mut intake: VecIntake) -> (PlanOutcome, usize) {
        let bar = ProgressCounter::new();
        let unit = INTAKE_BYTES as u64;
        let (mut slices, mut last) = (0, 0);
        loop {
            slices += 1;
            let out = intake.step(&bar, &Termination::never().with_max_iterations(0));
            let done = bar.position() - last;
            last = bar.position();
            assert!(done <= unit, "slice {slices} took {done} units in");
            if let Some(out) = out {
                assert_eq!(Some(last), bar.length(), "all taken in");
                return (out.expect("taken in"), slices);
            }
        }
    }

    /// A request through the wire and its outcome back plan what `run_plan` plans directly:
    /// the same world (its geometry's fingerprint), the same roadmap, path, message and timed
    /// trajectory, for a roadmap planner with a configuration goal and RRT-Connect with a
    /// point goal. The outcome is taken in slices, each bounded.
    #[test]
    fn the_worker_plans_what_the_page_would() {
        for (planner, goal) in [
            ("prm", Goal::Config(vec![3.0, 3.0])),
            ("rrt-connect", Goal::point(Point2::new(0.2, 0.35))),
        ] {
            let direct_request = request(planner, goal);
            let direct = crate::plan::run_plan(&direct_request, &ProgressCounter::new());
            assert!(!direct.path.is_empty(), "{planner}: {}", direct.message);
            let text =
                serde_json::to_string(&WireRequest::of(&direct_request)).expect("request out");
            let back = serde_json::from_str::<WireRequest>(&text)
                .expect("request in")
                .into_request()
                .expect("request read");
            let geometry = |w: &World| {
                let mut s = cspace_scene::Scene::seed();
                s.arm = w.arm().clone();
                s.obstacles = w.obstacles().to_vec();
                s.fingerprint()
            };
            assert_eq!(geometry(&back.world), geometry(&direct_request.world));
            assert_eq!(back.goal, direct_request.goal);
            assert_eq!(back.settings, direct_request.settings);
            let bar = ProgressCounter::new();
            let reply = plan_reply(&text, Progress::to(bar.clone())).expect("planned");
            if planner == "prm" {
                assert_eq!(bar.fraction(), Some(1.0), "progress reported");
            }
            let intake = reply
                .intake(
                    &direct_request.world,
                    &direct_request.settings,
                    &direct_request.trajectory,
                )
                .expect("reply read");
            let (got, _) = take_in(intake);
            assert_eq!(got.path, direct.path, "{planner}");
            // The drawing as it came (the page does not walk it): the planner's nodes and
            // edges, flat.
            assert!(got.nodes.is_empty() && got.edges.is_empty());
            let drawing = got.drawing.as_ref().expect("a drawing");
            let dim = direct.nodes.first().map_or(0, Vec::len);
            assert_eq!(drawing.dim, dim);
            assert_eq!(drawing.node_count(), direct.nodes.len());
            assert_eq!(drawing.edge_count(), direct.edges.len());
            let flat: Vec<f64> = direct.nodes.iter().flatten().copied().collect();
            assert_eq!(*drawing.nodes, flat);
            let flat: Vec<u32> = direct
                .edges
                .iter()
                .flat_map(|&(a, b)| [a as u32, b as u32])
                .collect();
            assert_eq!(*drawing.edges, flat);
            assert!(got.has_roadmap_nodes());
            assert_eq!(got.message, direct.message);
            assert_eq!(got.no_path, direct.no_path);
            assert_eq!(got.generation, 7);
            assert!(
                got.roadmap.is_none(),
                "the roadmap is read only for the export"
            );
            let roadmap = got.roadmap_file.as_ref().map(|f| f.load().expect("read"));
            assert_eq!(
                roadmap.as_ref().map(|r| (r.node_count(), r.edge_count())),
                direct
                    .roadmap
                    .as_ref()
                    .map(|r| (r.node_count(), r.edge_count()))
            );
            if let (Some(a), Some(b)) = (&roadmap, &direct.roadmap) {
                let nodes =
                    |r: &cspace_prm::Roadmap| r.graph().node_weights().cloned().collect::<Vec<_>>();
                assert_eq!(nodes(a), nodes(b));
                assert_eq!(a.query_edges(), b.query_edges());
            }
            let (a, b) = (
                got.trajectory.expect("timed on the page"),
                direct.trajectory.expect("timed"),
            );
            assert_eq!(a.duration(), b.duration());
            for i in 0..=10 {
                let t = a.duration() * f64::from(i) / 10.0;
                assert_eq!(a.at(t).q, b.at(t).q);
            }
        }
    }

    /// A big outcome (a 3-link roadmap of 20 000 nodes and ~200 000 edges, as the worker
    /// would send it, with a roadmap file of 5.5 MB) is taken in over bounded slices: its
    /// drawing kept as it came (no slice walks the edges), the file copied a bounded batch a
    /// slice; what comes out is what went in.
    #[test]
    fn a_big_outcome_is_taken_in_slices() {
        let n = 20_000;
        let nodes: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                vec![
                    i as f64 * 1e-4,
                    (i % 97) as f64 * 0.06,
                    (i % 13) as f64 * 0.4,
                ]
            })
            .collect();
        let edges: Vec<(usize, usize)> =
            (0..10 * n).map(|k| (k % n, (k * 7919 + 13) % n)).collect();
        let outcome = PlanOutcome {
            nodes: Arc::new(nodes),
            edges: Arc::new(edges),
            path: vec![vec![0.0, 0.0, 0.0], vec![0.1, 0.2, 0.3]],
            length: 0.37,
            message: "big".into(),
            generation: 3,
            ..PlanOutcome::default()
        };
        let mut reply = WorkerReply::of(&outcome, EdgeMode::Certified).expect("reply");
        assert_eq!(reply.nodes.len(), 3 * n);
        assert_eq!(reply.edges.len(), 20 * n);
        let file: Vec<u8> = (0..5_500_000u32).map(|i| (i % 251) as u8).collect();
        reply.roadmap = Some(file.clone());
        let world = cspace_scene::Scene::seed().world();
        let settings = PlanSettings::default();
        let limits = TrajectoryParams::defaults(3);
        let intake = reply
            .clone()
            .intake(&world, &settings, &limits)
            .expect("read");
        let (got, slices) = take_in(intake);
        assert!(slices > file.len() / INTAKE_BYTES, "{slices} slices");
        let drawing = got.drawing.as_ref().expect("the drawing");
        assert_eq!((drawing.node_count(), drawing.edge_count()), (n, 10 * n));
        assert_eq!(*drawing.nodes, reply.nodes);
        assert_eq!(*drawing.edges, reply.edges);
        assert_eq!(
            got.roadmap_file.as_ref().map(|f| f.bytes.as_slice()),
            Some(file.as_slice())
        );
        assert_eq!(got.path, outcome.path);
        assert_eq!(
            (got.message.as_str(), got.generation, got.length),
            ("big", 3, 0.37)
        );
        assert!(got.trajectory.is_none());
        // Arrays that are no whole nodes or edges are refused, not read wrong.
        let mut odd = reply.clone();
        odd.edges.pop();
        let e = odd
            .intake(&world, &settings, &limits)
            .err()
            .expect("refused");
        assert!(e.contains("no whole edges"), "{e}");
        let mut odd = reply;
        odd.nodes.pop();
        let e = odd
            .intake(&world, &settings, &limits)
            .err()
            .expect("refused");
        assert!(e.contains("no whole nodes"), "{e}");
    }

    /// The planner settings cross as an object of their fields, the planner by name; a name
    /// the library does not know is refused naming it and the names allowed, and so is a
    /// field the settings do not have.
    #[test]
    fn plan_settings_on_the_wire() {
        let settings = PlanSettings {
            planner: "lazy-prm",
            samples: 1234,
            k: 7,
            grid_resolution: 99,
            seed: 42,
            certified: false,
            resolution: 0.02,
            smooth: false,
            playback_seconds: 2.5,
        };
        let text = serde_json::to_string(&settings).expect("out");
        assert_eq!(
            text,
            r#"{"planner":"lazy-prm","samples":1234,"k":7,"grid_resolution":99,"seed":42,"certified":false,"resolution":0.02,"smooth":false,"playback_seconds":2.5}"#
        );
        let back: PlanSettings = serde_json::from_str(&text).expect("in");
        assert_eq!(back, settings);
        for name in cspace_prm::Algorithm::NAMES {
            let text = text.replace("lazy-prm", name);
            let back: PlanSettings = serde_json::from_str(&text).expect("a library name");
            assert_eq!(back.planner, name);
        }
        let e = serde_json::from_str::<PlanSettings>(&text.replace("lazy-prm", "teleport"))
            .expect_err("refused")
            .to_string();
        assert!(e.contains("teleport") && e.contains("rrt-connect"), "{e}");
        let e = serde_json::from_str::<PlanSettings>(&text.replace("\"k\"", "\"kk\""))
            .expect_err("refused")
            .to_string();
        assert!(e.contains("kk"), "{e}");
    }

    /// A request the worker cannot read is an error naming what, not a panic.
    #[test]
    fn a_bad_request_is_an_error() {
        assert!(plan_reply("{", Progress::Hidden).is_err());
        let wire = WireRequest::of(&request("prm", Goal::Config(vec![3.0, 3.0])));
        let text = serde_json::to_string(&wire)
            .expect("out")
            .replace("\"planner\":\"prm\"", "\"planner\":\"teleport\"");
        let e = plan_reply(&text, Progress::Hidden).expect_err("refused");
        assert!(e.contains("teleport"), "{e}");
    }
}
