//! The job-slicing layer of the browser build. A web page has no threads (rayon runs on the
//! calling thread there), so a background job cannot run beside the frame: instead each frame
//! gives it one *slice* of [`SLICE_MS`] milliseconds (more where the page's frames are slow
//! anyway: [`slice_ms`]), measured by a planning [`Termination`]
//! with a deadline (the browser's clock through `web-time`), and the page goes on drawing
//! between slices. The last picture stays on screen meanwhile, as on the desktop.
//!
//! [`SlicedJob`] has the API of the desktop's thread-backed [`crate::background::Job`]
//! (`spawn`, `fraction`, `poll`, `wait`), and takes its place under `target_arch = "wasm32"`;
//! it builds on every target, so the slicing is tested natively. What is sliced:
//! - the C-space grid, a band of rows per slice ([`cspace_map::MapBuild`], the same cells as
//!   [`crate::maps::compute_cspace`]);
//! - the export, one figure per slice (see [`export_job`]; a wasm build without the page's
//!   workers: the page exports in its export worker, `crate::web_export`);
//! - the roadmap's picture, a batch of edges, pixels or nodes at a time (see [`roadmap_job`],
//!   the picture of [`crate::raster::roadmap_image`]).
//!
//! A job given as one closure ([`SlicedJob::spawn`]: the task-space map, planning) runs whole
//! in the first slice, in the frame after it was started (the progress bar shows first).

use crate::ExplorerError;
use crate::export::PaneSnapshot;
use crate::maps::{CspaceKey, CspaceView, build_checker};
use cspace_collision::{CollisionChecker, World};
use cspace_map::{MapBuild, MapError, MapRequest, ProgressCounter};
use cspace_prm::Termination;
use std::cell::RefCell;
use std::sync::Arc;
use std::time::Duration;
use web_time::Instant;

/// Milliseconds of work one job does per frame in the browser, at least.
pub(crate) const SLICE_MS: f64 = 8.0;
/// Milliseconds of work one job does per frame in the browser, at most.
pub(crate) const MAX_SLICE_MS: f64 = 40.0;

thread_local! {
    /// The page's last frame interval in milliseconds (see [`note_frame_interval`]).
    static FRAME_INTERVAL_MS: std::cell::Cell<f64> = const { std::cell::Cell::new(0.0) };
}

/// Tells the slicing layer how long the page's last frame interval was: where frames are
/// slow anyway (a software WebGL renderer on a loaded machine draws a frame in half a
/// second), a slice of [`SLICE_MS`] would stretch a job over hundreds of frames, so a slice
/// may take up to a quarter of the interval (at most [`MAX_SLICE_MS`]): frames stay within
/// a quarter of their own pace (or 8 ms).
#[cfg_attr(not(all(target_arch = "wasm32", feature = "web")), allow(dead_code))]
pub(crate) fn note_frame_interval(ms: f64) {
    FRAME_INTERVAL_MS.with(|f| f.set(ms));
}

/// Milliseconds one slice may take: [`SLICE_MS`], or a quarter of the page's last frame
/// interval when that is more, at most [`MAX_SLICE_MS`].
pub(crate) fn slice_ms() -> f64 {
    let interval = FRAME_INTERVAL_MS.with(std::cell::Cell::get);
    (interval / 4.0).clamp(SLICE_MS, MAX_SLICE_MS)
}

/// The condition that ends one slice: [`slice_ms`] from now.
pub(crate) fn slice_deadline() -> Termination {
    Termination::never().with_timeout(Duration::from_secs_f64(slice_ms() * 1e-3))
}

/// Work done in slices.
pub(crate) trait Slices<T> {
    /// Does at least one unit of work, then more until `stop` fires; returns the result once
    /// the work is finished (it is not called again then). Advances `bar`.
    fn step(&mut self, bar: &ProgressCounter, stop: &Termination) -> Option<T>;
}

/// A closure: all of it in one slice.
struct Whole<F>(Option<F>);

impl<T, F: FnOnce(&ProgressCounter) -> T> Slices<T> for Whole<F> {
    fn step(&mut self, bar: &ProgressCounter, _stop: &Termination) -> Option<T> {
        self.0.take().map(|f| f(bar))
    }
}

/// A job run a slice at a time by whoever polls it (once a frame).
pub(crate) struct SlicedJob<T> {
    bar: ProgressCounter,
    work: RefCell<Option<Box<dyn Slices<T>>>>,
}

impl<T: 'static> std::fmt::Debug for SlicedJob<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SlicedJob")
            .field("fraction", &self.fraction())
            .finish_non_exhaustive()
    }
}

impl<T: 'static> SlicedJob<T> {
    /// The job of `work` as one closure (one slice), handed a hidden progress bar.
    pub(crate) fn spawn(work: impl FnOnce(&ProgressCounter) -> T + 'static) -> Self {
        Self::sliced(Whole(Some(work)))
    }

    /// The job of `work`, a slice per poll.
    pub(crate) fn sliced(work: impl Slices<T> + 'static) -> Self {
        Self {
            bar: ProgressCounter::new(),
            work: RefCell::new(Some(Box::new(work))),
        }
    }

    /// The fraction done, in `[0, 1]` (0 until the work has said how long it is).
    pub(crate) fn fraction(&self) -> f32 {
        match self.bar.length() {
            Some(len) if len > 0 => (self.bar.position() as f32 / len as f32).min(1.0),
            _ => 0.0,
        }
    }

    /// Runs one slice ([`SLICE_MS`]); the result once the work has finished (`Some(None)`
    /// when it was already collected).
    pub(crate) fn poll(&self) -> Option<Option<T>> {
        let mut work = self.work.borrow_mut();
        let Some(w) = work.as_mut() else {
            return Some(None);
        };
        let out = w.step(&self.bar, &slice_deadline())?;
        *work = None;
        Some(Some(out))
    }

    /// Runs the work to its end (tests and scripted use).
    pub(crate) fn wait(self) -> Option<T> {
        let mut work = self.work.into_inner()?;
        let never = Termination::never();
        loop {
            if let Some(out) = work.step(&self.bar, &never) {
                return Some(out);
            }
        }
    }
}

/// The C-space grid `key` of `world`, a row of the map at a time between checks of the slice's
/// deadline.
struct CspaceSlices {
    world: World,
    key: CspaceKey,
    started: Option<(Instant, Box<dyn CollisionChecker>, MapBuild)>,
}

impl Slices<Result<CspaceView, MapError>> for CspaceSlices {
    fn step(
        &mut self,
        bar: &ProgressCounter,
        stop: &Termination,
    ) -> Option<Result<CspaceView, MapError>> {
        if self.started.is_none() {
            let started = Instant::now();
            let checker = build_checker(&self.world, self.key.backend);
            let mut request = MapRequest::new(self.key.resolution);
            if !self.key.is_full() {
                request = request.slice(
                    self.key.joints[0],
                    self.key.joints[1],
                    self.key.fixed.clone(),
                );
            }
            match MapBuild::new(checker.as_ref(), &request) {
                Ok(build) => {
                    bar.set_length(build.rows() as u64);
                    self.started = Some((started, checker, build));
                }
                Err(e) => return Some(Err(e)),
            }
        }
        let (started, checker, build) = self.started.as_mut()?;
        loop {
            build.fill_rows(checker.as_ref(), 1);
            bar.inc(1);
            if build.is_done() {
                let millis = started.elapsed().as_secs_f64() * 1e3;
                let (_, _, build) = self.started.take()?;
                return Some(Ok(CspaceView {
                    key: self.key.clone(),
                    map: build.finish(),
                    millis,
                }));
            }
            if stop.check().is_err() {
                return None;
            }
        }
    }
}

/// The C-space job of `key`, sliced by rows.
pub(crate) fn cspace_job(world: World, key: CspaceKey) -> SlicedJob<Result<CspaceView, MapError>> {
    SlicedJob::sliced(CspaceSlices {
        world,
        key,
        started: None,
    })
}

/// Edges counted per unit of the roadmap raster's work (between checks of the slice's
/// deadline).
pub(crate) const RASTER_EDGES: usize = 2048;
/// Pixels (coverage or colour) per unit of the roadmap raster's work.
pub(crate) const RASTER_PIXELS: usize = 32 * 1024;
/// Node dots per unit of the roadmap raster's work.
pub(crate) const RASTER_NODES: usize = 4096;

/// Where the roadmap raster is: the steps of [`crate::raster::roadmap_image`], each done a
/// bounded batch at a time.
enum RasterPhase {
    /// Edges counted per pixel, up to `next`.
    Edges { counts: Vec<u16>, next: usize },
    /// The edges' opacity per pixel, the first `coverage.len()` done.
    Coverage {
        counts: Vec<u16>,
        coverage: Vec<f64>,
    },
    /// The node dots composited, up to `next`.
    Nodes { coverage: Vec<f64>, next: usize },
    /// The pixels' colours, the first `pixels.len()` done.
    Colour {
        coverage: Vec<f64>,
        pixels: Vec<egui::Color32>,
    },
    /// Handed over.
    Done,
}

/// The roadmap's picture, drawn in bounded units of work: [`RASTER_EDGES`] edges,
/// [`RASTER_PIXELS`] pixels or [`RASTER_NODES`] nodes between checks of the slice's deadline.
/// The bar counts edges, pixels twice (coverage, colour) and nodes.
struct RoadmapSlices {
    axes: crate::raster::RoadmapAxes,
    nodes: Arc<Vec<Vec<f64>>>,
    edges: Arc<Vec<(usize, usize)>>,
    phase: RasterPhase,
}

impl RoadmapSlices {
    /// One unit of work; the picture once it is done.
    fn unit(&mut self, bar: &ProgressCounter) -> Option<egui::ColorImage> {
        use crate::raster::{coverage_colours, edge_coverage};
        let pixels = self.axes.pixels();
        let (phase, done) = match std::mem::replace(&mut self.phase, RasterPhase::Done) {
            RasterPhase::Edges { mut counts, next } => {
                let end = (next + RASTER_EDGES).min(self.edges.len());
                let batch = self.edges.get(next..end).unwrap_or_default();
                self.axes.count_edges(&mut counts, &self.nodes, batch);
                bar.inc((end - next) as u64);
                if end < self.edges.len() {
                    (RasterPhase::Edges { counts, next: end }, None)
                } else {
                    let coverage = Vec::with_capacity(pixels);
                    (RasterPhase::Coverage { counts, coverage }, None)
                }
            }
            RasterPhase::Coverage {
                counts,
                mut coverage,
            } => {
                let from = coverage.len();
                let end = (from + RASTER_PIXELS).min(pixels);
                edge_coverage(counts.get(from..end).unwrap_or_default(), &mut coverage);
                bar.inc((end - from) as u64);
                if end < pixels {
                    (RasterPhase::Coverage { counts, coverage }, None)
                } else {
                    (RasterPhase::Nodes { coverage, next: 0 }, None)
                }
            }
            RasterPhase::Nodes { mut coverage, next } => {
                let end = (next + RASTER_NODES).min(self.nodes.len());
                let batch = self.nodes.get(next..end).unwrap_or_default();
                self.axes.add_nodes(&mut coverage, batch);
                bar.inc((end - next) as u64);
                if end < self.nodes.len() {
                    (
                        RasterPhase::Nodes {
                            coverage,
                            next: end,
                        },
                        None,
                    )
                } else {
                    let pixels = Vec::with_capacity(pixels);
                    (RasterPhase::Colour { coverage, pixels }, None)
                }
            }
            RasterPhase::Colour {
                coverage,
                mut pixels,
            } => {
                let from = pixels.len();
                let end = (from + RASTER_PIXELS).min(coverage.len());
                coverage_colours(coverage.get(from..end).unwrap_or_default(), &mut pixels);
                bar.inc((end - from) as u64);
                if end < coverage.len() {
                    (RasterPhase::Colour { coverage, pixels }, None)
                } else {
                    (RasterPhase::Done, Some(self.axes.image(pixels)))
                }
            }
            RasterPhase::Done => (RasterPhase::Done, None),
        };
        self.phase = phase;
        done
    }
}

impl Slices<egui::ColorImage> for RoadmapSlices {
    fn step(&mut self, bar: &ProgressCounter, stop: &Termination) -> Option<egui::ColorImage> {
        if bar.length().is_none() {
            let units = self.edges.len() + 2 * self.axes.pixels() + self.nodes.len();
            bar.set_length(units as u64);
        }
        loop {
            if let Some(image) = self.unit(bar) {
                return Some(image);
            }
            if matches!(self.phase, RasterPhase::Done) || stop.check().is_err() {
                return None;
            }
        }
    }
}

/// The roadmap's picture ([`crate::raster::roadmap_image`] of these arguments, the same to
/// the last bit), drawn a bounded batch at a time until each slice's deadline.
pub(crate) fn roadmap_job(
    kinds: [cspace_arm::JointKind; 2],
    joints: [usize; 2],
    nodes: Arc<Vec<Vec<f64>>>,
    edges: Arc<Vec<(usize, usize)>>,
    side: usize,
) -> SlicedJob<egui::ColorImage> {
    let axes = crate::raster::RoadmapAxes::new(kinds, joints, side);
    let counts = vec![0u16; axes.pixels()];
    SlicedJob::sliced(RoadmapSlices {
        axes,
        nodes,
        edges,
        phase: RasterPhase::Edges { counts, next: 0 },
    })
}

/// The export's files, one figure rendered per slice and handed to `sink` by name (a wasm
/// build without the page's workers; the page exports in its export worker,
/// `crate::web_export`).
#[cfg_attr(feature = "web", allow(dead_code))]
struct ExportSlices<S> {
    snapshot: PaneSnapshot,
    names: Vec<&'static str>,
    done: Vec<std::path::PathBuf>,
    sink: S,
}

impl<S> Slices<Result<Vec<std::path::PathBuf>, ExplorerError>> for ExportSlices<S>
where
    S: FnMut(&str, Vec<u8>) -> Result<(), ExplorerError>,
{
    fn step(
        &mut self,
        bar: &ProgressCounter,
        _stop: &Termination,
    ) -> Option<Result<Vec<std::path::PathBuf>, ExplorerError>> {
        if bar.length().is_none() {
            // A slice of its own: the roadmap the planning worker sent, read for the C-space
            // figure.
            bar.set_length(self.names.len() as u64);
            if let Err(e) = self.snapshot.read_roadmap() {
                return Some(Err(e));
            }
            return None;
        }
        let Some(name) = self.names.get(self.done.len()).copied() else {
            return Some(Ok(std::mem::take(&mut self.done)));
        };
        match self.snapshot.figure_file(name) {
            Ok(Some(bytes)) => {
                if let Err(e) = (self.sink)(name, bytes) {
                    return Some(Err(e));
                }
            }
            Ok(None) => {}
            Err(e) => return Some(Err(e)),
        }
        self.done.push(name.into());
        bar.inc(1);
        (self.done.len() == self.names.len()).then(|| Ok(std::mem::take(&mut self.done)))
    }
}

/// The export of `snapshot` as the files [`PaneSnapshot::FILES`] (panes without a map are
/// skipped), one figure per slice, each handed to `sink` with its name. The result lists the
/// names handed over.
#[cfg_attr(feature = "web", allow(dead_code))]
pub(crate) fn export_job<S>(
    snapshot: PaneSnapshot,
    sink: S,
) -> SlicedJob<Result<Vec<std::path::PathBuf>, ExplorerError>>
where
    S: FnMut(&str, Vec<u8>) -> Result<(), ExplorerError> + 'static,
{
    let names = PaneSnapshot::FILES
        .iter()
        .copied()
        .filter(|n| snapshot.has_figure(n))
        .collect();
    SlicedJob::sliced(ExportSlices {
        snapshot,
        names,
        done: Vec::new(),
        sink,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maps::compute_cspace;
    use cspace_collision::Backend;

    fn three_link() -> World {
        let text = cspace_scene::Scene::seed().to_toml();
        let mut scene = cspace_scene::Scene::from_toml_str(&text, "seed").expect("seed");
        scene.arm =
            cspace_arm::PlanarArm::new(scene.arm.base(), vec![0.2, 0.15, 0.1]).expect("arm");
        scene.world()
    }

    /// A slice takes 8 ms, or a quarter of a slow page's frame interval, at most 40 ms.
    #[test]
    fn slices_follow_the_pace_of_the_frames() {
        for (interval, slice) in [(0.0, 8.0), (16.7, 8.0), (100.0, 25.0), (600.0, 40.0)] {
            note_frame_interval(interval);
            assert_eq!(slice_ms(), slice, "frames {interval} ms apart");
        }
        note_frame_interval(0.0);
    }

    /// Waiting on a sliced job of the circle tree gives the grid `compute_cspace` builds at
    /// once.
    #[test]
    fn waited_tree_job_is_the_whole_computation() {
        let world = cspace_scene::Scene::seed().world();
        let key = CspaceKey {
            generation: 0,
            resolution: 128,
            joints: [0, 1],
            fixed: vec![0.0, 0.0],
            backend: Backend::Tree { depth: 4 },
        };
        let sliced = cspace_job(world.clone(), key.clone())
            .wait()
            .expect("finished")
            .expect("computed");
        let whole = compute_cspace(&world, &key, &ProgressCounter::new()).expect("computed");
        assert_eq!(sliced.map, whole.map);
    }

    /// A big slice of a 3-link arm takes more than one slice, and the sliced grid is the
    /// grid `compute_cspace` builds at once.
    #[test]
    fn cspace_in_slices_is_the_whole_computation() {
        let world = three_link();
        let key = CspaceKey {
            generation: 0,
            resolution: 1024,
            joints: [0, 1],
            fixed: vec![0.0, 0.0, 0.7],
            backend: Backend::Exact,
        };
        let job = cspace_job(world.clone(), key.clone());
        let mut polls = 0;
        let sliced = loop {
            polls += 1;
            if let Some(r) = job.poll() {
                break r.expect("a result").expect("computed");
            }
            assert!(job.fraction() > 0.0 && job.fraction() < 1.0);
        };
        assert!(
            polls > 1,
            "a 1024² slice of a 3-link arm fits in one {SLICE_MS} ms slice?"
        );
        let whole = compute_cspace(&world, &key, &ProgressCounter::new()).expect("computed");
        assert_eq!(sliced.map, whole.map);
        assert_eq!(sliced.key, key);
        assert_eq!(
            job.poll().map(|r| r.is_none()),
            Some(true),
            "collected once"
        );
    }

    /// Each method of the map builder gives the cells of one `build_map` call: row intervals
    /// (the exact 2-link grid), the disc test (the tree's circles) and the generic one
    /// (polygons).
    #[test]
    fn every_method_in_slices() {
        let mut scene = cspace_scene::Scene::seed();
        for backend in [Backend::Exact, Backend::Tree { depth: 3 }] {
            let key = CspaceKey {
                generation: 0,
                resolution: 96,
                joints: [0, 1],
                fixed: vec![0.0, 0.0],
                backend,
            };
            let world = scene.world();
            let sliced = cspace_job(world.clone(), key.clone())
                .wait()
                .expect("result");
            let whole = compute_cspace(&world, &key, &ProgressCounter::new());
            assert_eq!(sliced.expect("map").map, whole.expect("map").map);
        }
        let square = cspace_collision::Polygon::new(vec![
            nalgebra::Point2::new(0.6, 0.6),
            nalgebra::Point2::new(0.7, 0.6),
            nalgebra::Point2::new(0.7, 0.7),
            nalgebra::Point2::new(0.6, 0.7),
        ])
        .expect("square");
        scene
            .obstacles
            .push(cspace_collision::Obstacle::Polygon(square));
        let key = CspaceKey {
            generation: 0,
            resolution: 96,
            joints: [0, 1],
            fixed: vec![0.0, 0.0],
            backend: Backend::Tree { depth: 3 },
        };
        let world = scene.world();
        let sliced = cspace_job(world.clone(), key.clone())
            .wait()
            .expect("result");
        let whole = compute_cspace(&world, &key, &ProgressCounter::new());
        assert_eq!(sliced.expect("map").map, whole.expect("map").map);
    }

    /// A refused request comes back as the job's result, in the first slice.
    #[test]
    fn refused_map_is_the_result() {
        let key = CspaceKey {
            generation: 0,
            resolution: 1,
            joints: [0, 1],
            fixed: vec![0.0, 0.0],
            backend: Backend::Exact,
        };
        let job = cspace_job(cspace_scene::Scene::seed().world(), key);
        let r = job.poll().expect("done at once").expect("a result");
        assert!(matches!(
            r,
            Err(MapError::ResolutionTooSmall { resolution: 1 })
        ));
    }

    /// A roadmap of `n` pseudo-random nodes on the torus (one of them not finite) and
    /// `3n` edges, some long enough to cross the seam.
    type Nodes = Arc<Vec<Vec<f64>>>;
    type Edges = Arc<Vec<(usize, usize)>>;

    fn random_roadmap(n: usize) -> (Nodes, Edges) {
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let tau = std::f64::consts::TAU;
        let mut nodes: Vec<Vec<f64>> = (0..n)
            .map(|_| {
                let a = (next() % 1_000_000) as f64 / 1e6 * tau;
                let b = (next() % 1_000_000) as f64 / 1e6 * tau;
                vec![a, b]
            })
            .collect();
        nodes[5] = vec![f64::NAN, 1.0];
        let edges = (0..3 * n)
            .map(|_| ((next() % n as u64) as usize, (next() % n as u64) as usize))
            .collect();
        (Arc::new(nodes), Arc::new(edges))
    }

    /// The roadmap raster in slices: each slice does a bounded batch of work (one unit when
    /// its condition fires at the first check), a big roadmap takes many slices, and the
    /// picture is `roadmap_image`'s to the last bit, on wrapping and on limited axes.
    #[test]
    fn roadmap_raster_in_slices_is_the_whole_picture() {
        use cspace_arm::JointKind;
        let (nodes, edges) = random_roadmap(6000);
        let limited = JointKind::Limited { lo: 0.5, hi: 5.0 };
        for kinds in [[JointKind::Wrapping; 2], [JointKind::Wrapping, limited]] {
            let side = 512;
            let whole = crate::raster::roadmap_image(kinds, [0, 1], &nodes, &edges, side);
            let job = roadmap_job(kinds, [0, 1], nodes.clone(), edges.clone(), side);
            let mut work = job.work.into_inner().expect("work");
            let (mut slices, mut last) = (0, 0);
            let unit = RASTER_EDGES.max(RASTER_PIXELS).max(RASTER_NODES) as u64;
            let image = loop {
                slices += 1;
                let out = work.step(&job.bar, &Termination::never().with_max_iterations(0));
                let done = job.bar.position() - last;
                last = job.bar.position();
                assert!(done <= unit, "slice {slices} did {done} units of work");
                if let Some(image) = out {
                    break image;
                }
            };
            let units = edges.len() + 2 * side * side + nodes.len();
            assert_eq!(job.bar.length(), Some(units as u64));
            assert_eq!(last, units as u64, "all the work done");
            assert!(slices >= edges.len() / RASTER_EDGES + 2 * side * side / RASTER_PIXELS);
            assert_eq!(image.size, whole.size);
            assert!(image.pixels == whole.pixels, "the sliced picture differs");
            assert!(whole.pixels.iter().any(|p| p.a() > 0), "a blank picture");
        }
        // Polled as the page polls it (an 8 ms deadline a slice): the same picture.
        let kinds = [JointKind::Wrapping; 2];
        let whole = crate::raster::roadmap_image(kinds, [0, 1], &nodes, &edges, 256);
        let job = roadmap_job(kinds, [0, 1], nodes, edges, 256);
        let polled = loop {
            if let Some(r) = job.poll() {
                break r.expect("the picture");
            }
        };
        assert!(polled.pixels == whole.pixels);
    }

    /// The export hands one figure per slice to its sink (after a first slice reading the
    /// plan's roadmap), the files `write_all` writes.
    #[test]
    fn export_in_slices() {
        let mut app = crate::state::Explorer::new(cspace_scene::Scene::seed(), None);
        app.refresh();
        app.finish_jobs();
        let snapshot = app.snapshot();
        let got = std::rc::Rc::new(RefCell::new(Vec::new()));
        let sink = {
            let got = got.clone();
            move |name: &str, bytes: Vec<u8>| {
                got.borrow_mut().push((name.to_string(), bytes));
                Ok(())
            }
        };
        let job = export_job(snapshot.clone(), sink);
        let mut polls = 0;
        let names = loop {
            polls += 1;
            if let Some(r) = job.poll() {
                break r.expect("a result").expect("exported");
            }
            // The first slice reads the roadmap (none here), then a figure per slice.
            assert_eq!(got.borrow().len(), polls - 1, "one figure per slice");
        };
        assert_eq!(names.len(), 6);
        assert_eq!(job.fraction(), 1.0);
        let dir = tempfile::tempdir().expect("tempdir");
        snapshot.write_all(dir.path()).expect("written");
        for (name, bytes) in got.borrow().iter() {
            let file = std::fs::read(dir.path().join(name)).expect("written file");
            assert!(&file == bytes, "{name} differs from the written file");
        }
    }
}
