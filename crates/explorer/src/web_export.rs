//! The export drawn in a web worker: the browser build's counterpart of the desktop's export
//! thread (`crate::state::jobs`).
//!
//! On the page the export ran a figure per frame (`crate::sliced::export_job`), but one figure
//! is one slice however long it takes: reading a 30 000-sample PRM*'s roadmap file and drawing
//! its 700 000 edges into the C-space PNG and SVG held frames for seconds. So the page sends
//! what the panes show to a worker of the same module (`web/worker.js`, the *export worker*)
//! as a small JSON request ([`WireExport`]: the scene, the configuration, the back end, the
//! keys of the maps shown, the query, the path) with the plan's roadmap file beside it, and the
//! worker computes the maps again from their keys (the same deterministic computations),
//! reads the roadmap and renders the files with the desktop's own [`PaneSnapshot::figure_file`]
//! ([`export_files`]): the files are the desktop's to the byte. The worker wraps each in a Blob,
//! which crosses to the page as a handle (its bytes are copied neither into the page's memory
//! nor within the page's thread), and the page downloads it. Cancel terminates the worker.
//!
//! The wire parts build and are tested on every target.

use crate::ExplorerError;
use crate::export::PaneSnapshot;
use crate::maps::{CspaceKey, Shown, TaskKey, compute_cspace, compute_task};
use crate::plan::{PlanOutcome, RoadmapFile};
use crate::web_plan::{WireGoal, world_toml};
use cspace_collision::{Backend, ProgressCounter};
use nalgebra::Point2;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A collision back end on the wire: its name (`Backend::name`) and a tree's depth.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct WireBackend {
    name: String,
    depth: Option<u32>,
}

impl WireBackend {
    fn of(backend: Backend) -> Self {
        Self {
            name: backend.name().into(),
            depth: match backend {
                Backend::Tree { depth } => Some(depth),
                _ => None,
            },
        }
    }

    fn backend(&self) -> Result<Backend, String> {
        let backend: Backend = self.name.parse()?;
        Ok(match self.depth {
            Some(depth) => backend.with_tree_depth(depth),
            None => backend,
        })
    }
}

/// The C-space grid shown, as its key ([`CspaceKey`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct WireCspace {
    generation: u64,
    resolution: usize,
    joints: [usize; 2],
    fixed: Vec<f64>,
    backend: WireBackend,
}

/// The task-space map shown, as its key ([`TaskKey`]) and sample count.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct WireTask {
    generation: u64,
    resolution: usize,
    min: [f64; 2],
    max: [f64; 2],
    backend: WireBackend,
    samples: usize,
}

/// The plan shown: its path, and the fingerprint of its roadmap file when one goes along.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct WirePlan {
    path: Vec<Vec<f64>>,
    fingerprint: Option<String>,
}

/// What the panes show, as it crosses to the export worker (JSON); the plan's roadmap file
/// goes beside it as bytes.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct WireExport {
    /// The world as a scene file (TOML).
    scene: String,
    min: [f64; 2],
    max: [f64; 2],
    q: Vec<f64>,
    /// The back end the panes show.
    shown: WireBackend,
    tree_depth: Option<u32>,
    cspace: Option<WireCspace>,
    task: Option<WireTask>,
    plan: Option<WirePlan>,
    start: Option<Vec<f64>>,
    goal: Option<WireGoal>,
}

impl WireExport {
    /// The wire form of `snapshot` and its plan's roadmap file (saved from the roadmap when
    /// the plan has it at hand rather than as a file). A map shown without its key is left out.
    pub(crate) fn of(snapshot: &PaneSnapshot) -> Result<(Self, Option<RoadmapFile>), String> {
        let cspace = snapshot
            .cspace
            .as_ref()
            .and(snapshot.cspace_key.as_ref())
            .map(|k| WireCspace {
                generation: k.generation,
                resolution: k.resolution,
                joints: k.joints,
                fixed: k.fixed.clone(),
                backend: WireBackend::of(k.backend),
            });
        let task = snapshot
            .task
            .as_ref()
            .and(snapshot.task_key.as_ref())
            .map(|(k, samples)| WireTask {
                generation: k.generation,
                resolution: k.resolution,
                min: [k.min.x, k.min.y],
                max: [k.max.x, k.max.y],
                backend: WireBackend::of(k.backend),
                samples: *samples,
            });
        let file = match &snapshot.plan {
            Some(p) => match (&p.roadmap_file, &p.roadmap) {
                (Some(f), _) => Some(f.clone()),
                (None, Some(r)) => Some(RoadmapFile::of(r).map_err(|e| e.to_string())?),
                (None, None) => None,
            },
            None => None,
        };
        let plan = snapshot.plan.as_ref().map(|p| WirePlan {
            path: p.path.clone(),
            fingerprint: file.as_ref().map(|f| f.fingerprint.clone()),
        });
        let wire = Self {
            scene: world_toml(&snapshot.world, "the page's export"),
            min: [snapshot.min.x, snapshot.min.y],
            max: [snapshot.max.x, snapshot.max.y],
            q: snapshot.q.clone(),
            shown: WireBackend::of(snapshot.shown.backend()),
            tree_depth: snapshot.tree_depth,
            cspace,
            task,
            plan,
            start: snapshot.start.clone(),
            goal: snapshot.goal.as_ref().map(WireGoal::of),
        };
        Ok((wire, file))
    }

    /// The snapshot again, its maps computed from their keys (calling `step` after each) and its roadmap read from `roadmap` (the file's bytes). `Err` says what of it
    /// does not read.
    fn into_snapshot(
        self,
        roadmap: Option<Vec<u8>>,
        step: &mut dyn FnMut(),
    ) -> Result<PaneSnapshot, String> {
        let scene = cspace_scene::Scene::from_toml_str(&self.scene, "the export request")
            .map_err(|e| e.to_string())?;
        let world = scene.world();
        let cspace_key = match &self.cspace {
            Some(k) => Some(CspaceKey {
                generation: k.generation,
                resolution: k.resolution,
                joints: k.joints,
                fixed: k.fixed.clone(),
                backend: k.backend.backend()?,
            }),
            None => None,
        };
        let task_key = match &self.task {
            Some(k) => Some((
                TaskKey {
                    generation: k.generation,
                    resolution: k.resolution,
                    min: Point2::new(k.min[0], k.min[1]),
                    max: Point2::new(k.max[0], k.max[1]),
                    backend: k.backend.backend()?,
                },
                k.samples,
            )),
            None => None,
        };
        let hidden = ProgressCounter::new();
        let cspace = match &cspace_key {
            Some(k) => Some(
                compute_cspace(&world, k, &hidden)
                    .map_err(|e| format!("the C-space map: {e}"))?
                    .map,
            ),
            None => None,
        };
        step();
        let task = match &task_key {
            Some((k, samples)) => Some(
                compute_task(&world, k, *samples, &hidden)
                    .map_err(|e| format!("the task-space map: {e}"))?
                    .map,
            ),
            None => None,
        };
        step();
        let plan = match self.plan {
            Some(p) => {
                let roadmap_file = match (p.fingerprint, roadmap) {
                    (Some(fingerprint), Some(bytes)) => Some(RoadmapFile {
                        bytes: Arc::new(bytes),
                        fingerprint,
                    }),
                    (Some(_), None) => return Err("the plan's roadmap file is missing".into()),
                    (None, _) => None,
                };
                Some(PlanOutcome {
                    path: p.path,
                    roadmap_file,
                    ..PlanOutcome::default()
                })
            }
            None => None,
        };
        Ok(PaneSnapshot {
            shown: Shown::new(&world, self.shown.backend()?),
            world,
            min: Point2::new(self.min[0], self.min[1]),
            max: Point2::new(self.max[0], self.max[1]),
            q: self.q,
            tree_depth: self.tree_depth,
            cspace,
            task,
            cspace_key,
            task_key,
            plan,
            start: self.start,
            goal: self.goal.map(WireGoal::into_goal),
        })
    }
}

/// What the export worker does with one request (JSON) and the plan's roadmap file: the
/// files of the Export button ([`PaneSnapshot::FILES`] that the panes have), named, as
/// [`PaneSnapshot::write_all`] writes them. `progress(done, total)` is called after each step
/// (the two maps, the roadmap, each file).
pub(crate) fn export_files(
    request: &str,
    roadmap: Option<Vec<u8>>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<Vec<(&'static str, Vec<u8>)>, String> {
    let wire: WireExport = serde_json::from_str(request).map_err(|e| e.to_string())?;
    let total = 3 + PaneSnapshot::FILES.len() as u64;
    let mut done = 0;
    let mut step = |progress: &mut dyn FnMut(u64, u64)| {
        done += 1;
        progress(done, total);
    };
    let mut snapshot = wire.into_snapshot(roadmap, &mut || step(progress))?;
    snapshot
        .read_roadmap()
        .map_err(|e: ExplorerError| e.to_string())?;
    step(progress);
    let mut files = Vec::new();
    for name in PaneSnapshot::FILES {
        if let Some(bytes) = snapshot.figure_file(name).map_err(|e| e.to_string())? {
            files.push((name, bytes));
        }
        step(progress);
    }
    Ok(files)
}

#[cfg(all(target_arch = "wasm32", feature = "web"))]
pub(crate) use browser::ExportJob;

/// The export worker on both sides: the page's [`ExportJob`] and the worker's
/// [`export_in_worker`].
#[cfg(all(target_arch = "wasm32", feature = "web"))]
mod browser {
    use super::{WireExport, export_files};
    use crate::ExplorerError;
    use crate::browser::field;
    use crate::export::PaneSnapshot;
    use crate::plan::RoadmapFile;
    use js_sys::{Array, Uint8Array};
    use std::cell::{Cell, RefCell};
    use std::path::PathBuf;
    use std::rc::Rc;
    use wasm_bindgen::JsCast;
    use wasm_bindgen::prelude::*;

    /// Roadmap file bytes copied out of the page's memory per unit of work (between checks of
    /// the slice's deadline): the file is sent in an array of its own, transferred.
    const OUT_BYTES: usize = 1024 * 1024;

    /// What the export worker sent about the running export.
    #[derive(Default)]
    struct Shared {
        fraction: f32,
        /// The files (names and blobs made by the worker), or why there are none.
        result: Option<Result<Vec<(String, web_sys::Blob)>, String>>,
    }

    thread_local! {
        /// The export worker (started with the first export, terminated on Cancel).
        static WORKER: RefCell<Option<web_sys::Worker>> = const { RefCell::new(None) };
        /// The export in progress: `(id, what it reported)`.
        static CURRENT: RefCell<Option<(u32, Rc<RefCell<Shared>>)>> = const { RefCell::new(None) };
        static NEXT_ID: Cell<u32> = const { Cell::new(0) };
    }

    /// The export worker's messages: `{id, done, total}`, `{id, names, files}` or
    /// `{id, error}`.
    fn on_message(event: web_sys::MessageEvent) {
        let data = event.data();
        let Some(shared) = crate::browser::current_job(&CURRENT, &data) else {
            return;
        };
        let mut s = shared.borrow_mut();
        let names = field(&data, "names").dyn_into::<Array>();
        let files = field(&data, "files").dyn_into::<Array>();
        if let (Ok(names), Ok(files)) = (names, files) {
            let got: Option<Vec<(String, web_sys::Blob)>> = names
                .iter()
                .zip(files.iter())
                .map(|(n, f)| Some((n.as_string()?, f.dyn_into::<web_sys::Blob>().ok()?)))
                .collect();
            s.result = Some(got.ok_or_else(|| "the export worker sent no files".to_string()));
        } else if let Some(error) = field(&data, "error").as_string() {
            s.result = Some(Err(error));
        } else if let (Some(done), Some(total)) = (
            field(&data, "done").as_f64(),
            field(&data, "total").as_f64(),
        ) && total > 0.0
        {
            s.fraction = (done / total).clamp(0.0, 1.0) as f32;
        }
        drop(s);
        crate::browser::request_repaint();
    }

    /// An export worker that died: the export fails with its message.
    fn on_error(event: web_sys::ErrorEvent) {
        crate::browser::worker_failed(&event, "export", &CURRENT, &WORKER, |shared, message| {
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

    /// Where the export is.
    enum Stage {
        /// The roadmap file being copied out of the page's memory into `array` (the first
        /// `copied` bytes done), before the request is sent.
        Copying {
            request: String,
            file: RoadmapFile,
            array: Uint8Array,
            copied: usize,
        },
        /// Sent: the worker's files awaited.
        Sent,
        /// Handed over (or failed).
        Done,
    }

    /// The export in the export worker, with the `fraction` and `poll` of the desktop's
    /// [`crate::background::Job`]; the files are downloaded as they arrive, into `dir`'s
    /// names.
    pub(crate) struct ExportJob {
        id: u32,
        shared: Rc<RefCell<Shared>>,
        dir: PathBuf,
        stage: RefCell<Stage>,
    }

    impl std::fmt::Debug for ExportJob {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.debug_struct("ExportJob")
                .field("id", &self.id)
                .finish_non_exhaustive()
        }
    }

    type ExportResult = Result<Vec<PathBuf>, ExplorerError>;

    impl ExportJob {
        /// Starts the export of `snapshot` into `dir`: its roadmap file is copied out in
        /// bounded slices ([`OUT_BYTES`] per unit) over the next polls, then the request goes
        /// to the worker.
        pub(crate) fn spawn(snapshot: &PaneSnapshot, dir: PathBuf) -> Self {
            let shared = Rc::new(RefCell::new(Shared::default()));
            let id = NEXT_ID.with(|n| {
                n.set(n.get().wrapping_add(1));
                n.get()
            });
            CURRENT.with(|c| *c.borrow_mut() = Some((id, shared.clone())));
            let job = Self {
                id,
                shared,
                dir,
                stage: RefCell::new(Stage::Done),
            };
            match WireExport::of(snapshot).and_then(|(wire, file)| {
                let text = serde_json::to_string(&wire).map_err(|e| e.to_string())?;
                Ok((text, file))
            }) {
                Ok((request, Some(file))) => {
                    let array = Uint8Array::new_with_length(file.bytes.len() as u32);
                    *job.stage.borrow_mut() = Stage::Copying {
                        request,
                        file,
                        array,
                        copied: 0,
                    };
                }
                Ok((request, None)) => job.send(&request, None),
                Err(e) => job.fail(e),
            }
            job
        }

        fn fail(&self, e: String) {
            self.shared.borrow_mut().result = Some(Err(e));
            *self.stage.borrow_mut() = Stage::Sent;
        }

        /// Posts the request (and the roadmap file's array, transferred) to the worker.
        fn send(&self, request: &str, roadmap: Option<&Uint8Array>) {
            let message = js_sys::Object::new();
            let set = |k: &str, v: &JsValue| js_sys::Reflect::set(&message, &k.into(), v);
            let transfer = Array::new();
            if let Some(a) = roadmap {
                transfer.push(&a.buffer());
            }
            let sent = set("id", &self.id.into())
                .and_then(|_| set("export", &request.into()))
                .and_then(|_| set("roadmap", roadmap.map_or(&JsValue::NULL, |a| a.as_ref())))
                .and_then(|_| worker())
                .and_then(|w| w.post_message_with_transfer(&message, &transfer))
                .map_err(|e| format!("{e:?}"));
            match sent {
                Ok(()) => *self.stage.borrow_mut() = Stage::Sent,
                Err(e) => self.fail(format!("the export worker could not start: {e}")),
            }
        }

        /// The fraction done, as the worker last reported it.
        pub(crate) fn fraction(&self) -> f32 {
            match &*self.stage.borrow() {
                Stage::Copying { file, copied, .. } if !file.bytes.is_empty() => {
                    0.05 * *copied as f32 / file.bytes.len() as f32
                }
                _ => 0.05 + 0.95 * self.shared.borrow().fraction,
            }
        }

        /// The files' names once the worker sent them and they were downloaded (`Some(None)`
        /// once collected).
        pub(crate) fn poll(&self) -> Option<Option<ExportResult>> {
            let copying = matches!(&*self.stage.borrow(), Stage::Copying { .. });
            if copying {
                let stop = crate::sliced::slice_deadline();
                let mut stage = self.stage.borrow_mut();
                let Stage::Copying {
                    request,
                    file,
                    array,
                    copied,
                } = &mut *stage
                else {
                    return None;
                };
                let bytes = file.bytes.as_slice();
                while *copied < bytes.len() {
                    let end = (*copied + OUT_BYTES).min(bytes.len());
                    array
                        .subarray(*copied as u32, end as u32)
                        .copy_from(&bytes[*copied..end]);
                    *copied = end;
                    if stop.check().is_err() {
                        break;
                    }
                }
                if *copied < bytes.len() {
                    return None;
                }
                let (request, array) = (std::mem::take(request), array.clone());
                drop(stage);
                self.send(&request, Some(&array));
                return None;
            }
            if matches!(&*self.stage.borrow(), Stage::Done) {
                return Some(None);
            }
            let got = self.shared.borrow_mut().result.take()?;
            *self.stage.borrow_mut() = Stage::Done;
            Some(Some(got.map_err(ExplorerError::Export).and_then(|files| {
                let mut out = Vec::new();
                for (name, bytes) in files {
                    let path = self.dir.join(&name);
                    crate::browser::download_blob(&path, &bytes)
                        .map_err(ExplorerError::Download)?;
                    out.push(path);
                }
                Ok(out)
            })))
        }

        /// A page cannot wait for its worker: `None` (the explorer polls once a frame).
        pub(crate) fn wait(self) -> Option<ExportResult> {
            None
        }
    }

    impl Drop for ExportJob {
        /// An export still running is no longer wanted (Cancel): its worker is terminated
        /// (the next export starts a fresh one), and nothing is downloaded.
        fn drop(&mut self) {
            if matches!(&*self.stage.borrow(), Stage::Done) {
                return;
            }
            let current = CURRENT.with(|c| c.borrow().as_ref().is_some_and(|(i, _)| *i == self.id));
            if current {
                CURRENT.with(|c| *c.borrow_mut() = None);
                stop_worker();
            }
        }
    }

    /// In the export worker (`web/worker.js`): the files of the export `request` (JSON, see
    /// [`WireExport`]) with the plan's roadmap file `roadmap` (or null), as `{names, files}`
    /// (names and `Uint8Array`s of the worker's own, which the worker wraps in Blobs),
    /// calling `progress(done, total)` after each step.
    #[wasm_bindgen]
    pub fn export_in_worker(
        request: &str,
        roadmap: Option<Vec<u8>>,
        progress: js_sys::Function,
    ) -> Result<JsValue, JsValue> {
        let mut post = |done: u64, total: u64| {
            let _ = progress.call2(
                &JsValue::NULL,
                &(done as f64).into(),
                &(total as f64).into(),
            );
        };
        let files = export_files(request, roadmap, &mut post).map_err(|e| JsValue::from_str(&e))?;
        let names = Array::new();
        let arrays = Array::new();
        for (name, bytes) in files {
            names.push(&name.into());
            arrays.push(&Uint8Array::from(bytes.as_slice()));
        }
        let out = js_sys::Object::new();
        js_sys::Reflect::set(&out, &"names".into(), &names)?;
        js_sys::Reflect::set(&out, &"files".into(), &arrays)?;
        Ok(out.into())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    /// The export as the browser's page would send it (the plan's roadmap as the planning
    /// worker's file, the request through JSON) gives the desktop's files to the byte: the
    /// worker's maps computed again from their keys, its roadmap read from the file. A 2-link
    /// seed scene with a planned path over a PRM roadmap and the tree circles shown, and a
    /// 3-link arm's slice (a sampled task map) without a plan.
    #[test]
    fn the_worker_exports_the_desktop_files() {
        let mut app = crate::state::Explorer::new(cspace_scene::Scene::seed(), None);
        app.refresh();
        app.planning_mut().settings.samples = 300;
        app.set_configuration(&[FRAC_PI_2, FRAC_PI_2]);
        app.set_start_here();
        app.set_goal_point(Point2::new(0.3, 0.5));
        app.plan_now();
        app.finish_jobs();
        assert!(app.planning().path().is_some(), "{}", app.status());
        app.maps.tree_depth = Some(3);
        app.refresh();
        app.finish_jobs();
        check(&app.snapshot(), 6, true);

        let text = cspace_scene::Scene::seed().to_toml();
        let mut scene = cspace_scene::Scene::from_toml_str(&text, "seed").expect("seed");
        scene.arm =
            cspace_arm::PlanarArm::new(scene.arm.base(), vec![0.2, 0.15, 0.1]).expect("arm");
        scene.query = None;
        let mut app = crate::state::Explorer::new(scene, None);
        app.maps.task_samples = 20_000;
        app.refresh();
        app.finish_jobs();
        app.set_configuration(&[0.3, 0.5, 0.7]);
        app.refresh();
        app.finish_jobs();
        check(&app.snapshot(), 6, false);
    }

    /// Exports `desktop` through the wire (its roadmap, if any, as the browser holds it: a
    /// file) and compares with `write_all`'s files.
    fn check(desktop: &PaneSnapshot, files: usize, roadmap: bool) {
        let mut page = desktop.clone();
        if let Some(plan) = &mut page.plan
            && let Some(r) = plan.roadmap.take()
        {
            plan.roadmap_file = Some(RoadmapFile::of(&r).expect("saved"));
        }
        let (wire, file) = WireExport::of(&page).expect("wire");
        assert_eq!(file.is_some(), roadmap);
        let text = serde_json::to_string(&wire).expect("out");
        let mut steps = Vec::new();
        let mut progress = |done, total| steps.push((done, total));
        let got =
            export_files(&text, file.map(|f| (*f.bytes).clone()), &mut progress).expect("exported");
        let total = 3 + PaneSnapshot::FILES.len() as u64;
        assert_eq!(steps, (1..=total).map(|d| (d, total)).collect::<Vec<_>>());
        assert_eq!(got.len(), files);
        let dir = tempfile::tempdir().expect("tempdir");
        let written = desktop.write_all(dir.path()).expect("written");
        assert_eq!(written.len(), files);
        for (name, bytes) in &got {
            let file = std::fs::read(dir.path().join(name)).expect("written file");
            assert!(&file == bytes, "{name} differs from the desktop's file");
        }
    }

    /// A request that does not read, or a roadmap file that is missing, is an error naming
    /// what, not a panic.
    #[test]
    fn a_bad_export_request_is_an_error() {
        let mut bar = |_, _| {};
        assert!(export_files("{", None, &mut bar).is_err());
        let mut app = crate::state::Explorer::new(cspace_scene::Scene::seed(), None);
        app.refresh();
        app.finish_jobs();
        let (mut wire, _) = WireExport::of(&app.snapshot()).expect("wire");
        wire.plan = Some(WirePlan {
            path: Vec::new(),
            fingerprint: Some("abc".into()),
        });
        let text = serde_json::to_string(&wire).expect("out");
        let e = export_files(&text, None, &mut bar).expect_err("refused");
        assert!(e.contains("roadmap file is missing"), "{e}");
        let text = serde_json::to_string(&wire)
            .expect("out")
            .replace("\"exact\"", "\"teleport\"");
        let e = export_files(&text, Some(vec![1, 2, 3]), &mut bar).expect_err("refused");
        assert!(e.contains("teleport"), "{e}");
    }
}
