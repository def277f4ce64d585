//! Planning in a web worker: the browser build's counterpart of the desktop's planning thread.
//!
//! A page has no threads, and a planner cannot be cut into slices from outside (a PRM's
//! roadmap is built by one call of `cspace_prm::build_roadmap`), so in a browser the whole
//! planning run goes to a second instance of the same wasm module in a dedicated worker
//! (`web/worker.js`), and the page goes on drawing meanwhile. The request crosses as JSON
//! ([`WireRequest`]: the world as a scene's TOML, the query, the planner settings, the
//! trajectory limits); the worker runs [`run_plan_with`] under the request's own termination
//! condition (the planner's limits) and sends the outcome back as JSON ([`WireOutcome`]: the
//! drawing's nodes and edges, the path, the message and the roadmap in `cspace_prm`'s own file
//! format). The timed trajectory is recomputed on the page from the path (the same
//! deterministic computation the worker did; a `Trajectory` has no serialised form).
//!
//! Cancel cannot reach a busy worker by a message (and a shared flag would need a
//! cross-origin-isolated page), so a cancelled job's worker is terminated at once and a fresh
//! one started for the next plan.
//!
//! The wire format builds and is tested on every target: a request that goes through it plans
//! exactly what [`crate::plan::run_plan`] plans directly.

use crate::plan::{PlanOutcome, PlanRequest, PlanSettings, run_plan_with, time_path};
use cspace_arm::{Goal, GoalRegion};
use cspace_collision::{Exact, Progress, World};
use cspace_prm::{Algorithm, EdgeMode, Roadmap, Termination, TrajectoryParams};
use nalgebra::Point2;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A goal as it crosses to the worker.
#[derive(Clone, Debug, Serialize, Deserialize)]
enum WireGoal {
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

/// The planner settings as they cross to the worker.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct WireSettings {
    planner: String,
    samples: usize,
    k: usize,
    grid_resolution: usize,
    seed: u64,
    certified: bool,
    resolution: f64,
    smooth: bool,
    playback_seconds: f64,
}

/// A planning request as it crosses to the worker (JSON).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(crate) struct WireRequest {
    /// The world as a scene file (TOML): the arm, the obstacles inline, self-collision.
    scene: String,
    start: Vec<f64>,
    goal: WireGoal,
    settings: WireSettings,
    generation: u64,
    trajectory: TrajectoryParams,
}

impl WireRequest {
    /// The wire form of `request` (its termination flag stays behind: a cancel terminates the
    /// worker).
    pub(crate) fn of(request: &PlanRequest) -> Self {
        let world = &request.world;
        let mut scene = cspace_scene::Scene::seed();
        scene.name = "plan".into();
        scene.origin = "the page's planning request".into();
        scene.arm = world.arm().clone();
        scene.obstacles = world.obstacles().to_vec();
        // Every obstacle inline: the worker has no files.
        scene.occupancy.clear();
        scene.clouds.clear();
        scene.self_collision = world.self_collision();
        scene.query = None;
        let goal = match &request.goal {
            Goal::Config(q) => WireGoal::Config(q.clone()),
            Goal::Point { target, region } => WireGoal::Point {
                x: target.x,
                y: target.y,
                tolerance: region.tolerance,
                attempts: region.attempts,
                seed: region.seed,
                max_iterations: region.max_iterations,
            },
        };
        let s = &request.settings;
        Self {
            scene: scene.to_toml(),
            start: request.start.clone(),
            goal,
            settings: WireSettings {
                planner: s.planner.into(),
                samples: s.samples,
                k: s.k,
                grid_resolution: s.grid_resolution,
                seed: s.seed,
                certified: s.certified,
                resolution: s.resolution,
                smooth: s.smooth,
                playback_seconds: s.playback_seconds,
            },
            generation: request.generation,
            trajectory: request.trajectory.clone(),
        }
    }

    /// The request again, with a termination of its own (never cancelled: the planner's own
    /// limits still apply). `Err` says what of it does not read.
    pub(crate) fn into_request(self) -> Result<PlanRequest, String> {
        let scene = cspace_scene::Scene::from_toml_str(&self.scene, "the planning request")
            .map_err(|e| e.to_string())?;
        let goal = match self.goal {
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
        };
        let s = self.settings;
        // The planner's name as the settings keep it (a `&'static str` of the library's names).
        let planner = Algorithm::NAMES
            .iter()
            .copied()
            .find(|n| *n == s.planner)
            .ok_or_else(|| format!("unknown planner `{}`", s.planner))?;
        Ok(PlanRequest {
            world: scene.world(),
            start: self.start,
            goal,
            settings: PlanSettings {
                planner,
                samples: s.samples,
                k: s.k,
                grid_resolution: s.grid_resolution,
                seed: s.seed,
                certified: s.certified,
                resolution: s.resolution,
                smooth: s.smooth,
                playback_seconds: s.playback_seconds,
            },
            generation: self.generation,
            termination: Termination::never(),
            trajectory: self.trajectory,
        })
    }
}

/// A planning outcome as it comes back from the worker (JSON).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(crate) struct WireOutcome {
    no_path: bool,
    nodes: Vec<Vec<f64>>,
    edges: Vec<(usize, usize)>,
    path: Vec<Vec<f64>>,
    length: f64,
    message: String,
    generation: u64,
    /// The roadmap in `cspace_prm`'s file format ([`Roadmap::save`]).
    roadmap: Option<String>,
    fingerprint: String,
    /// Whether the worker timed the path (it is timed again on the page).
    timed: bool,
}

impl WireOutcome {
    /// The wire form of `outcome`.
    pub(crate) fn of(outcome: &PlanOutcome) -> Result<Self, String> {
        let (roadmap, fingerprint) = match &outcome.roadmap {
            Some(r) => {
                let mut bytes = Vec::new();
                r.save(&mut bytes).map_err(|e| e.to_string())?;
                let text = String::from_utf8(bytes).map_err(|e| e.to_string())?;
                (Some(text), r.fingerprint().to_string())
            }
            None => (None, String::new()),
        };
        Ok(Self {
            no_path: outcome.no_path,
            nodes: outcome.nodes.to_vec(),
            edges: outcome.edges.to_vec(),
            path: outcome.path.clone(),
            length: outcome.length,
            message: outcome.message.clone(),
            generation: outcome.generation,
            roadmap,
            fingerprint,
            timed: outcome.trajectory.is_some(),
        })
    }

    /// The outcome again, its path timed on `world` under `request`'s limits in the mode the
    /// worker timed it (the roadmap's query edges, or the settings' edges).
    pub(crate) fn into_outcome(
        self,
        world: &World,
        settings: &PlanSettings,
        limits: &TrajectoryParams,
    ) -> Result<PlanOutcome, String> {
        let roadmap = match &self.roadmap {
            Some(text) => Some(Arc::new(
                Roadmap::load(text.as_bytes(), &self.fingerprint).map_err(|e| e.to_string())?,
            )),
            None => None,
        };
        let trajectory = if self.timed && !self.path.is_empty() {
            let edges: EdgeMode = match &roadmap {
                Some(r) => r.query_edges(),
                None => settings.request().edges,
            };
            let path = cspace_prm::Path {
                configs: self.path.clone(),
                length: self.length,
                length_before_smoothing: self.length,
            };
            time_path(&Exact::new(world.clone()), edges, &path, limits)
                .ok()
                .map(Arc::new)
        } else {
            None
        };
        Ok(PlanOutcome {
            roadmap,
            no_path: self.no_path,
            nodes: Arc::new(self.nodes),
            edges: Arc::new(self.edges),
            path: self.path,
            length: self.length,
            message: self.message,
            generation: self.generation,
            trajectory,
        })
    }
}

/// What the worker does with one request (JSON in, JSON out), reporting to `progress`.
pub(crate) fn plan_json(request: &str, progress: Progress) -> Result<String, String> {
    let wire: WireRequest = serde_json::from_str(request).map_err(|e| e.to_string())?;
    let request = wire.into_request()?;
    let outcome = run_plan_with(&request, progress);
    serde_json::to_string(&WireOutcome::of(&outcome)?).map_err(|e| e.to_string())
}

#[cfg(all(target_arch = "wasm32", feature = "web"))]
pub(crate) use browser::WorkerJob;

/// The worker on both sides: the page's [`WorkerJob`] and the worker's [`plan_in_worker`].
#[cfg(all(target_arch = "wasm32", feature = "web"))]
mod browser {
    use super::{WireOutcome, WireRequest, plan_json};
    use crate::plan::{PlanOutcome, PlanRequest, PlanSettings};
    use cspace_collision::{Observer, Progress, ProgressCounter, World};
    use cspace_prm::{Termination, TrajectoryParams};
    use std::cell::{Cell, RefCell};
    use std::rc::Rc;
    use wasm_bindgen::JsCast;
    use wasm_bindgen::prelude::*;

    /// What the worker sent about the running job.
    #[derive(Default)]
    struct Shared {
        fraction: f32,
        /// The outcome's JSON, or why there is none.
        result: Option<Result<String, String>>,
    }

    thread_local! {
        /// The worker (started with the first plan, replaced after a cancel) and the job it
        /// works on: `(id, what it reported)`.
        static WORKER: RefCell<Option<web_sys::Worker>> = const { RefCell::new(None) };
        static CURRENT: RefCell<Option<(u32, Rc<RefCell<Shared>>)>> = const { RefCell::new(None) };
        static NEXT_ID: Cell<u32> = const { Cell::new(0) };
        /// In the worker: where progress is posted during a run.
        static POST: RefCell<Option<js_sys::Function>> = const { RefCell::new(None) };
    }

    /// A field of a JS object.
    fn field(v: &JsValue, name: &str) -> JsValue {
        js_sys::Reflect::get(v, &JsValue::from_str(name)).unwrap_or(JsValue::UNDEFINED)
    }

    /// The shared state of the job `id`, if it is the current one.
    fn current(id: u32) -> Option<Rc<RefCell<Shared>>> {
        CURRENT.with(|c| {
            c.borrow()
                .as_ref()
                .filter(|(i, _)| *i == id)
                .map(|(_, s)| s.clone())
        })
    }

    /// The worker's messages: `{id, done, total}` progress, `{id, outcome}` or `{id, error}`.
    fn on_message(event: web_sys::MessageEvent) {
        let data = event.data();
        let Some(id) = field(&data, "id").as_f64() else {
            return;
        };
        let Some(shared) = current(id as u32) else {
            return;
        };
        let mut s = shared.borrow_mut();
        if let Some(outcome) = field(&data, "outcome").as_string() {
            s.result = Some(Ok(outcome));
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
        event.prevent_default();
        let message = format!("the planning worker failed: {}", event.message());
        CURRENT.with(|c| {
            if let Some((_, shared)) = c.borrow().as_ref() {
                shared.borrow_mut().result = Some(Err(message));
            }
        });
        stop_worker();
    }

    fn stop_worker() {
        if let Some(w) = WORKER.with(|w| w.borrow_mut().take()) {
            w.terminate();
        }
    }

    /// The worker, started (and handed the page's compiled module) when there is none.
    fn worker() -> Result<web_sys::Worker, JsValue> {
        if let Some(w) = WORKER.with(|w| w.borrow().clone()) {
            return Ok(w);
        }
        let options = web_sys::WorkerOptions::new();
        options.set_type(web_sys::WorkerType::Module);
        let w = web_sys::Worker::new_with_options("./worker.js", &options)?;
        let on_message = Closure::<dyn FnMut(web_sys::MessageEvent)>::new(on_message);
        w.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        on_message.forget();
        let on_error = Closure::<dyn FnMut(web_sys::ErrorEvent)>::new(on_error);
        w.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        on_error.forget();
        let init = js_sys::Object::new();
        js_sys::Reflect::set(&init, &"module".into(), &wasm_bindgen::module())?;
        w.post_message(&init)?;
        WORKER.with(|slot| *slot.borrow_mut() = Some(w.clone()));
        Ok(w)
    }

    /// A planning run in the worker, with the API of the desktop's [`crate::maps::Job`].
    pub(crate) struct WorkerJob {
        shared: Rc<RefCell<Shared>>,
        stop: Termination,
        world: World,
        settings: PlanSettings,
        limits: TrajectoryParams,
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
                collected: Cell::new(false),
            }
        }

        /// The fraction done, as the worker last reported it.
        pub(crate) fn fraction(&self) -> f32 {
            self.shared.borrow().fraction
        }

        /// The outcome once the worker sent it (`Some(None)` when collected already or
        /// cancelled: a cancelled job's worker is terminated here).
        pub(crate) fn poll(&self) -> Option<Option<PlanOutcome>> {
            if self.collected.get() {
                return Some(None);
            }
            if self.stop.is_cancelled() {
                self.collected.set(true);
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
            let result = self.shared.borrow_mut().result.take()?;
            self.collected.set(true);
            let outcome = result.and_then(|json| {
                serde_json::from_str::<WireOutcome>(&json)
                    .map_err(|e| e.to_string())
                    .and_then(|w| w.into_outcome(&self.world, &self.settings, &self.limits))
            });
            Some(Some(outcome.unwrap_or_else(|e| PlanOutcome {
                message: format!("planning failed: {e}"),
                ..PlanOutcome::default()
            })))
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

    /// In the worker (`web/worker.js`): plans the JSON `request` and returns the outcome's
    /// JSON, calling `progress(done, total)` as the planner reports its work.
    #[wasm_bindgen]
    pub fn plan_in_worker(request: &str, progress: js_sys::Function) -> Result<String, JsValue> {
        POST.with(|p| *p.borrow_mut() = Some(progress));
        let observer = Posting {
            bar: ProgressCounter::new(),
            last: std::sync::Mutex::new(0.0),
        };
        let out = plan_json(request, Progress::to(observer));
        POST.with(|p| *p.borrow_mut() = None);
        out.map_err(|e| JsValue::from_str(&e))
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

    /// A request through the wire and its outcome back plan what `run_plan` plans directly:
    /// the same world (its geometry's fingerprint), the same roadmap, path, message and timed
    /// trajectory, for a roadmap planner with a configuration goal and RRT-Connect with a
    /// point goal.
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
            let json = plan_json(&text, Progress::to(bar.clone())).expect("planned");
            if planner == "prm" {
                assert_eq!(bar.fraction(), Some(1.0), "progress reported");
            }
            let wire: WireOutcome = serde_json::from_str(&json).expect("outcome in");
            let got = wire
                .into_outcome(
                    &direct_request.world,
                    &direct_request.settings,
                    &direct_request.trajectory,
                )
                .expect("outcome read");
            assert_eq!(got.path, direct.path, "{planner}");
            assert_eq!(got.nodes, direct.nodes);
            assert_eq!(got.edges, direct.edges);
            assert_eq!(got.message, direct.message);
            assert_eq!(got.generation, 7);
            assert_eq!(
                got.roadmap
                    .as_ref()
                    .map(|r| (r.node_count(), r.edge_count())),
                direct
                    .roadmap
                    .as_ref()
                    .map(|r| (r.node_count(), r.edge_count()))
            );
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

    /// A request the worker cannot read is an error naming what, not a panic.
    #[test]
    fn a_bad_request_is_an_error() {
        assert!(plan_json("{", Progress::Hidden).is_err());
        let mut wire = WireRequest::of(&request("prm", Goal::Config(vec![3.0, 3.0])));
        wire.settings.planner = "teleport".into();
        let text = serde_json::to_string(&wire).expect("out");
        let e = plan_json(&text, Progress::Hidden).expect_err("refused");
        assert!(e.contains("teleport"), "{e}");
    }
}
