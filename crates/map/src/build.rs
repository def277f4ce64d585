//! The map builders: per-cell (any back end, plus a disc-only fast path) and row-interval.

use crate::MapError;
use crate::grid::{Axis, CspaceMap, Method, set_range};
use crate::interval::{Arc, disc_arc, polygon_arcs};
use cspace_arm::{AngleConvention, JointKind, PlanarArm, wrap_angle_positive};
use cspace_collision::progress::{Progress, Work};
use cspace_collision::{CollisionChecker, Obstacle, Verdicts, World};
use nalgebra::{Point2, Vector2};
use rayon::prelude::*;
use std::f64::consts::TAU;

use std::sync::atomic::{AtomicBool, Ordering};

/// A 2-D slice through two joints, the others held at given values.
#[derive(Clone, Debug, PartialEq)]
pub struct Slice {
    /// The joints on axis 0 (rows) and axis 1 (columns).
    pub joints: [usize; 2],
    /// A full configuration: the values of the joints not on the axes (entries at the axis
    /// joints are ignored).
    pub at: Vec<f64>,
}

/// The default memory budget of a map: 1 GiB.
pub const DEFAULT_MEMORY_BUDGET: u128 = 1 << 30;

/// The most samples per axis of a 2-D C-space map that the front ends (`cspace map`, `show`,
/// `demo` and Python's `Scene.cspace_map`) accept: 65 536, a 4 GiB grey image. The memory
/// budget ([`MapRequest::memory_budget()`]) usually binds first.
pub const MAX_MAP_RESOLUTION: usize = 1 << 16;

/// A test, asked between rows of a map, that says the computation should stop: a deadline
/// passed, a user cancelled.
#[derive(Clone)]
pub struct StopCheck(std::sync::Arc<dyn Fn() -> bool + Send + Sync>);

impl StopCheck {
    /// A stop test that fires when `test` returns `true`.
    pub fn new(test: impl Fn() -> bool + Send + Sync + 'static) -> Self {
        Self(std::sync::Arc::new(test))
    }

    /// Whether the computation should stop now.
    pub fn fired(&self) -> bool {
        (self.0)()
    }
}

impl std::fmt::Debug for StopCheck {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("StopCheck(..)")
    }
}

/// What map to build and how.
#[derive(Clone, Debug)]
pub struct MapRequest {
    /// Samples per axis, `≥ 2`.
    pub resolution: usize,
    /// A 2-D slice, or `None` for the full grid (arms of at most 3 joints).
    pub slice: Option<Slice>,
    /// The method, or `None` to choose: row-interval where it applies with an exact back end,
    /// per-cell otherwise.
    pub method: Option<Method>,
    /// Refuse grids needing more bytes than this ([`DEFAULT_MEMORY_BUDGET`] by default).
    pub memory_budget: u128,
    /// Progress reporting.
    pub progress: Progress,
    /// Asked before every row: when it fires the build stops with [`MapError::Stopped`].
    pub stop: Option<StopCheck>,
}

impl MapRequest {
    /// A full-grid request at `resolution` samples per axis, automatic method, 1 GiB budget,
    /// no progress reports.
    pub fn new(resolution: usize) -> Self {
        Self {
            resolution,
            slice: None,
            method: None,
            memory_budget: DEFAULT_MEMORY_BUDGET,
            progress: Progress::Hidden,
            stop: None,
        }
    }

    /// The same request, stopped with [`MapError::Stopped`] as soon as `test` returns `true`
    /// (asked before every row, from the threads that fill them).
    ///
    /// # Example
    /// ```
    /// use cspace_collision::{Circle, Exact, Obstacle, World};
    /// use cspace_map::{MapError, MapRequest, build_map};
    /// use nalgebra::Point2;
    /// let arm = cspace_arm::PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0])?;
    /// let disc = Circle::new(Point2::new(1.5, 0.0), 0.2)?;
    /// let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
    /// let stopped = build_map(&exact, &MapRequest::new(64).stop_when(|| true));
    /// assert_eq!(stopped.err(), Some(MapError::Stopped));
    /// assert!(build_map(&exact, &MapRequest::new(64).stop_when(|| false)).is_ok());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn stop_when(mut self, test: impl Fn() -> bool + Send + Sync + 'static) -> Self {
        self.stop = Some(StopCheck::new(test));
        self
    }

    /// The same request for the slice through joints `first` (rows) and `second` (columns),
    /// the other joints at their values in `at` (a full configuration).
    pub fn slice(mut self, first: usize, second: usize, at: Vec<f64>) -> Self {
        self.slice = Some(Slice {
            joints: [first, second],
            at,
        });
        self
    }

    /// The same request with a fixed method.
    pub fn method(mut self, method: Method) -> Self {
        self.method = Some(method);
        self
    }

    /// The same request with another memory budget, in bytes.
    pub fn memory_budget(mut self, bytes: u128) -> Self {
        self.memory_budget = bytes;
        self
    }

    /// The same request with another progress setting: one unit per row of the map.
    ///
    /// # Example
    /// ```
    /// use cspace_collision::{Circle, Exact, Obstacle, World};
    /// use cspace_map::{MapRequest, Progress, ProgressCounter, build_map};
    /// use nalgebra::Point2;
    /// let arm = cspace_arm::PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0])?;
    /// let disc = Circle::new(Point2::new(1.5, 0.0), 0.2)?;
    /// let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
    /// let counter = ProgressCounter::new();
    /// build_map(&exact, &MapRequest::new(64).progress(Progress::to(counter.clone())))?;
    /// assert_eq!(counter.length(), Some(64)); // one unit per row
    /// assert_eq!(counter.position(), 64);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn progress(mut self, progress: Progress) -> Self {
        self.progress = progress;
        self
    }
}

/// Whether a checker's verdicts are exact (its map is the true picture, which the row-interval
/// method and the disc fast path compute in closed form).
fn is_exact(checker: &dyn CollisionChecker) -> bool {
    checker.verdicts() == Verdicts::Exact
}

/// How far beyond a link of length `length` the checker may report a contact: 0 for exact
/// verdicts, the margin for conservative ones; `None` (no culling) for approximate ones.
fn cull_slack(checker: &dyn CollisionChecker, length: f64) -> Option<f64> {
    match checker.verdicts() {
        Verdicts::Exact => Some(0.0),
        Verdicts::Conservative(margin) => Some(margin.for_link(length)),
        Verdicts::Approximate => None,
    }
}

/// Why the row-interval method cannot build this map, if it cannot.
fn row_interval_obstacle(checker: &dyn CollisionChecker, axes: &[Axis]) -> Option<&'static str> {
    let world = checker.world();
    let dof = world.arm().dof();
    if !is_exact(checker) {
        return Some("it is exact, so it needs a checker with exact verdicts (exact or parry)");
    }
    if axes.last().map(|a| a.joint) != Some(dof - 1) {
        return Some("the last axis must be the arm's last joint");
    }
    if world.self_collision() && dof > 2 {
        return Some("it does not handle self-collision");
    }
    None
}

/// A validated request: the all-free map with its method chosen, and how its rows are filled.
struct Prepared {
    map: CspaceMap,
    disc_fast: bool,
    ns_per_cell: f64,
}

/// Checks `request` against `checker`'s world and allocates the map (see [`build_map`]).
fn prepare(checker: &dyn CollisionChecker, request: &MapRequest) -> Result<Prepared, MapError> {
    let world = checker.world();
    let arm = world.arm();
    let dof = arm.dof();
    let n = request.resolution;
    if n < 2 {
        return Err(MapError::ResolutionTooSmall { resolution: n });
    }
    let space = arm.joint_space();
    let kinds = space.joints();
    let (axes, fixed) = match &request.slice {
        None => {
            if dof > 3 {
                return Err(MapError::TooManyJoints { dof });
            }
            let axes = (0..dof)
                .map(|joint| Axis {
                    joint,
                    kind: kinds[joint],
                })
                .collect::<Vec<_>>();
            (axes, vec![0.0; dof])
        }
        Some(slice) => {
            let [first, second] = slice.joints;
            let bad = |why| MapError::BadSlice {
                first,
                second,
                dof,
                why,
            };
            if first >= dof || second >= dof {
                return Err(bad("a joint index is out of range"));
            }
            if first == second {
                return Err(bad("the two joints must differ"));
            }
            let mut at = slice.at.clone();
            for a in [first, second] {
                if let Some(x) = at.get_mut(a) {
                    *x = 0.0;
                }
            }
            world.check_configuration(&at)?;
            let axes = vec![
                Axis {
                    joint: first,
                    kind: kinds[first],
                },
                Axis {
                    joint: second,
                    kind: kinds[second],
                },
            ];
            (axes, at)
        }
    };
    let needed = CspaceMap::bytes_needed(n, axes.len());
    if needed > request.memory_budget {
        return Err(MapError::OverBudget {
            needed,
            budget: request.memory_budget,
        });
    }
    let method = match request.method {
        Some(Method::RowInterval) => {
            if let Some(why) = row_interval_obstacle(checker, &axes) {
                return Err(MapError::MethodUnavailable {
                    method: Method::RowInterval.name(),
                    why,
                });
            }
            Method::RowInterval
        }
        Some(Method::PerCell) => Method::PerCell,
        None => {
            if row_interval_obstacle(checker, &axes).is_none() {
                Method::RowInterval
            } else {
                Method::PerCell
            }
        }
    };
    let mut map = CspaceMap::new_free(n, axes, fixed);
    map.backend = checker.name();
    map.method = method;
    let disc_fast = method == Method::PerCell
        && row_interval_obstacle(checker, &map.axes).is_none()
        && world
            .obstacles()
            .iter()
            .all(|o| matches!(o, Obstacle::Circle(_)));
    let ns_per_cell = match (method, disc_fast) {
        (Method::RowInterval, _) => 0.5,
        (Method::PerCell, true) => 2.0,
        (Method::PerCell, false) => 15.0 * (dof as f64) * (world.obstacles().len().max(1) as f64),
    };
    Ok(Prepared {
        map,
        disc_fast,
        ns_per_cell,
    })
}

/// A C-space map built a band of rows at a time, so a caller without threads (the explorer in a
/// browser) can spread the work over frames. The cells are those [`build_map`] computes, by
/// the same method; only the order of the work differs.
///
/// # Example
/// ```
/// use cspace_arm::PlanarArm;
/// use cspace_collision::{Circle, CircleTree, Obstacle, World};
/// use cspace_map::{MapBuild, MapRequest, build_map};
/// use nalgebra::Point2;
/// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0])?;
/// let disc = Circle::new(Point2::new(1.5, 0.0), 0.2)?;
/// let tree = CircleTree::new(World::new(arm, vec![Obstacle::Circle(disc)]), 4)?;
/// let request = MapRequest::new(64);
/// let mut build = MapBuild::new(&tree, &request)?;
/// while !build.is_done() {
///     build.fill_rows(&tree, 10);
/// }
/// assert_eq!(build.rows_done(), 64);
/// assert_eq!(build.finish(), build_map(&tree, &request)?);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct MapBuild {
    map: CspaceMap,
    disc_fast: bool,
    next_row: usize,
}

impl MapBuild {
    /// Validates `request` for `checker` (the errors of [`build_map`]) and starts with no row
    /// filled. The request's progress setting and stop test are not used: the caller decides
    /// when to fill more ([`Self::rows_done`] tells how far it is).
    pub fn new(checker: &dyn CollisionChecker, request: &MapRequest) -> Result<Self, MapError> {
        let Prepared { map, disc_fast, .. } = prepare(checker, request)?;
        Ok(Self {
            map,
            disc_fast,
            next_row: 0,
        })
    }

    /// Rows of the map (a row runs over the last axis).
    pub fn rows(&self) -> usize {
        self.map.rows()
    }

    /// Rows filled so far.
    pub fn rows_done(&self) -> usize {
        self.next_row
    }

    /// Whether every row is filled.
    pub fn is_done(&self) -> bool {
        self.next_row >= self.map.rows()
    }

    /// Fills the next `count` rows (fewer at the end) on the calling thread. `checker` must be
    /// the one the build was started with.
    pub fn fill_rows(&mut self, checker: &dyn CollisionChecker, count: usize) {
        let world = checker.world();
        let dof = world.arm().dof();
        let n = self.map.resolution;
        let row_words = self.map.row_words;
        let end = (self.next_row + count).min(self.map.rows());
        let mut bits = std::mem::take(&mut self.map.bits);
        {
            let ctx = RowContext::new(&self.map, world);
            let mut q = vec![0.0; dof];
            let (mut near, mut segs, mut culled, mut discs) =
                (Vec::new(), Vec::new(), Vec::new(), Vec::new());
            let mut scratch = vec![0u8; n];
            for r in self.next_row..end {
                let words = &mut bits[r * row_words..(r + 1) * row_words];
                match (self.map.method, self.disc_fast) {
                    (Method::RowInterval, _) => {
                        ctx.fill_row_intervals(checker, r, &mut q, &mut near, words)
                    }
                    (Method::PerCell, true) => ctx.fill_row_discs(
                        checker,
                        r,
                        &mut q,
                        &mut scratch,
                        (&mut discs, &mut near),
                        words,
                    ),
                    (Method::PerCell, false) => {
                        ctx.fill_row_generic(checker, r, &mut q, (&mut segs, &mut culled), words)
                    }
                }
            }
        }
        self.map.bits = bits;
        self.next_row = end;
    }

    /// The map (complete once [`Self::is_done`]).
    pub fn finish(self) -> CspaceMap {
        self.map
    }
}

/// Builds a C-space map with `checker` as `request` says.
///
/// The full grid covers every joint (arms of 1 to 3 joints); a slice covers two joints, the
/// others held fixed. Rows fix every axis but the last: the links before the last axis's joint
/// are placed and checked once per row (a colliding one fills the row), then only the rest of
/// the arm per cell. Rows are filled in parallel.
///
/// # Errors
/// [`MapError::ResolutionTooSmall`] below 2, [`MapError::TooManyJoints`] for a full grid of more
/// than 3 joints, [`MapError::BadSlice`] / [`MapError::Arm`] for a bad slice,
/// [`MapError::OverBudget`] when the grid would not fit in the budget,
/// [`MapError::MethodUnavailable`] when the method asked for does not apply,
/// [`MapError::Stopped`] when the request's stop test fired.
///
/// # Example
/// ```
/// use cspace_arm::{AngleConvention, PlanarArm};
/// use cspace_collision::{Circle, Exact, Obstacle, World};
/// use cspace_map::{build_map, MapRequest, Method, Progress};
/// use nalgebra::Point2;
///
/// let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?
///     .with_convention(AngleConvention::Absolute);
/// let disc = Circle::new(Point2::new(0.85, 0.52), 0.1)?;
/// let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
/// let map = build_map(&exact, &MapRequest::new(256).progress(Progress::Hidden))?;
/// assert_eq!(map.method(), Method::RowInterval);
/// assert!(map.collides2(0, 0)); // both links along +x run into the disc
/// assert!(!map.collides2(64, 64)); // straight up is free
/// assert!(map.free_fraction() > 0.5);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn build_map(
    checker: &dyn CollisionChecker,
    request: &MapRequest,
) -> Result<CspaceMap, MapError> {
    let Prepared {
        mut map,
        disc_fast,
        ns_per_cell,
    } = prepare(checker, request)?;
    let world = checker.world();
    let dof = world.arm().dof();
    let n = request.resolution;
    let method = map.method;
    let rows = map.rows();
    let work = Work::start(
        &request.progress,
        rows as u64,
        map.len() as f64 * ns_per_cell,
        "C-space map",
    );
    let mut bits = std::mem::take(&mut map.bits);
    let ctx = RowContext::new(&map, world);
    let row_words = map.row_words;
    let bar = work.bar();
    // At least ~20 µs of work per parallel task: small maps are not worth splitting finely.
    let row_ns = n as f64 * ns_per_cell;
    let min_len = ((20_000.0 / row_ns).ceil() as usize).clamp(1, rows.max(1));
    // Once the stop test has fired, the remaining rows are skipped (and the map dropped).
    let stopped = AtomicBool::new(false);
    let halt = || {
        if stopped.load(Ordering::Relaxed) {
            return true;
        }
        let fired = request.stop.as_ref().is_some_and(StopCheck::fired);
        if fired {
            stopped.store(true, Ordering::Relaxed);
        }
        fired
    };
    match (method, disc_fast) {
        (Method::RowInterval, _) => {
            bits.par_chunks_mut(row_words)
                .with_min_len(min_len)
                .enumerate()
                .for_each_init(
                    || (vec![0.0; dof], Vec::new()),
                    |(q, near), (r, words)| {
                        if halt() {
                            return;
                        }
                        ctx.fill_row_intervals(checker, r, q, near, words);
                        if let Some(b) = bar {
                            b.inc(1);
                        }
                    },
                );
        }
        (Method::PerCell, true) => {
            bits.par_chunks_mut(row_words)
                .with_min_len(min_len)
                .enumerate()
                .for_each_init(
                    || (vec![0.0; dof], vec![0u8; n], Vec::new(), Vec::new()),
                    |(q, scratch, discs, near), (r, words)| {
                        if halt() {
                            return;
                        }
                        ctx.fill_row_discs(checker, r, q, scratch, (discs, near), words);
                        if let Some(b) = bar {
                            b.inc(1);
                        }
                    },
                );
        }
        (Method::PerCell, false) => {
            bits.par_chunks_mut(row_words)
                .with_min_len(min_len)
                .enumerate()
                .for_each_init(
                    || (vec![0.0; dof], Vec::new(), Vec::new()),
                    |(q, segs, culled), (r, words)| {
                        if halt() {
                            return;
                        }
                        ctx.fill_row_generic(checker, r, q, (segs, culled), words);
                        if let Some(b) = bar {
                            b.inc(1);
                        }
                    },
                );
        }
    }
    work.finish();
    drop(ctx);
    if stopped.into_inner() {
        return Err(MapError::Stopped);
    }
    map.bits = bits;
    Ok(map)
}

/// What every row needs: the axes, the last axis's trig table, the arm.
struct RowContext<'a> {
    n: usize,
    axes: &'a [Axis],
    fixed: &'a [f64],
    arm: &'a PlanarArm,
    world: &'a World,
    last: Axis,
    angles: Vec<f64>,
    cos: Vec<f64>,
    sin: Vec<f64>,
}

/// The branch-free per-cell disc test of one row: for every sample `k` of the last axis, whether
/// the segment of length `len` from the row's pivot in direction `offset + θk` comes within
/// `rho` of the disc centre at `w` from the pivot (`(sin, cos)` of the offset given), OR-ed into
/// `hits[k]`. The loop has no branches, so the compiler vectorises it.
#[inline]
fn disc_kernel(
    w: Vector2<f64>,
    rho: f64,
    len: f64,
    (so, co): (f64, f64),
    cos: &[f64],
    sin: &[f64],
    hits: &mut [u8],
) {
    let ww = w.norm_squared();
    // The centre in the frame of the row's direction offset.
    let wx = w.x * co + w.y * so;
    let wy = -w.x * so + w.y * co;
    let rr = rho * rho;
    for ((h, &ct), &st) in hits.iter_mut().zip(cos).zip(sin) {
        let p = wx * ct + wy * st;
        let t = p.max(0.0).min(len);
        let d2 = ww - t * (2.0 * p - t);
        *h |= (d2 <= rr) as u8;
    }
}

/// Above this many candidates a row asks the checker's own link query (through the broad
/// phase's hierarchy) per cell instead of testing every candidate.
const CANDIDATES_MAX: usize = 32;

/// Whether the link `[start, end]` touches one of `candidates` (a superset of the obstacles it
/// can touch): each candidate by the per-pair primitive when there are few, else the checker's
/// [`CollisionChecker::link_collides`], which finds the same answer through the broad phase.
#[inline]
fn link_hits_any(
    checker: &dyn CollisionChecker,
    candidates: &[usize],
    start: Point2<f64>,
    end: Point2<f64>,
) -> bool {
    if candidates.len() > CANDIDATES_MAX {
        checker.link_collides(start, end)
    } else {
        candidates.iter().any(|&o| checker.link_hits(start, end, o))
    }
}

/// Placed links as (start, end) pairs.
type Segments = Vec<(Point2<f64>, Point2<f64>)>;

/// The part of the arm that is the same along a row.
struct Prefix {
    blocked: bool,
    point: Point2<f64>,
    direction: f64,
}

impl<'a> RowContext<'a> {
    fn new(map: &'a CspaceMap, world: &'a World) -> Self {
        let n = map.resolution;
        let last = *map.axes.last().unwrap_or(&Axis {
            joint: 0,
            kind: JointKind::Wrapping,
        });
        let angles: Vec<f64> = (0..n).map(|k| last.angle(k, n)).collect();
        let (sin, cos) = angles.iter().map(|&a| cspace_arm::sin_cos(a)).unzip();
        Self {
            n,
            axes: &map.axes,
            fixed: &map.fixed,
            arm: world.arm(),
            world,
            last,
            angles,
            cos,
            sin,
        }
    }

    /// Sets `q` to the row's configuration (the last axis's joint left at 0).
    fn row_configuration(&self, r: usize, q: &mut [f64]) {
        q.copy_from_slice(self.fixed);
        let mut rest = r;
        let lead = &self.axes[..self.axes.len() - 1];
        for a in lead.iter().rev() {
            q[a.joint] = a.angle(rest % self.n, self.n);
            rest /= self.n;
        }
        q[self.last.joint] = 0.0;
    }

    /// Places and checks the links before the last axis's joint, pushing their segments.
    fn prefix(&self, checker: &dyn CollisionChecker, q: &[f64], segs: &mut Segments) -> Prefix {
        segs.clear();
        let mut out = Prefix {
            blocked: false,
            point: self.arm.base(),
            direction: 0.0,
        };
        for link in self.arm.link_poses(q).take(self.last.joint) {
            segs.push((link.start, link.end));
            out.point = link.end;
            out.direction = link.direction;
            if checker.link_collides(link.start, link.end) {
                out.blocked = true;
            }
        }
        if !out.blocked && self.world.self_collision() && self.last.joint > 2 {
            for a in 0..segs.len() {
                for b in a + 2..segs.len() {
                    if checker.links_touch(segs[a], segs[b]) {
                        out.blocked = true;
                    }
                }
            }
        }
        if self.arm.convention() == AngleConvention::Absolute {
            out.direction = 0.0;
        }
        out
    }

    /// Per-cell fill through the checker's trait methods (any back end, any obstacles).
    fn fill_row_generic(
        &self,
        checker: &dyn CollisionChecker,
        r: usize,
        q: &mut [f64],
        (segs, culled): (&mut Segments, &mut Vec<usize>),
        words: &mut [u64],
    ) {
        let n = self.n;
        self.row_configuration(r, q);
        let pre = self.prefix(checker, q, segs);
        if pre.blocked {
            set_range(words, 0, n - 1);
            return;
        }
        let jl = self.last.joint;
        let dof = self.arm.dof();
        let links = self.arm.links();
        let relative = self.arm.convention() == AngleConvention::Relative;
        let self_coll = self.world.self_collision() && dof > 2;
        let (so, co) = cspace_arm::sin_cos(pre.direction);
        // Per-row culling: the links from joint `jl` on stay within `reach` of its position.
        culled.clear();
        let rest = &links[jl..];
        let longest = rest.iter().copied().fold(0.0, f64::max);
        match cull_slack(checker, longest) {
            Some(slack) => {
                let reach = rest.iter().sum::<f64>() + self.arm.link_radius() + slack;
                // Through the world's broad phase: every obstacle whose box comes within reach.
                self.world
                    .broad_phase()
                    .near_disc(pre.point, reach + 1e-9, culled);
            }
            None => culled.extend(0..self.world.obstacles().len()),
        }
        if culled.is_empty() && !self_coll {
            return; // nothing within reach of the rest of the arm: the row is free
        }
        if jl + 1 == dof && !self_coll {
            // Only the last link turns along the row: a tight loop over the trig table.
            let len = links[jl];
            let p = pre.point;
            for (k, (&ct, &st)) in self.cos.iter().zip(&self.sin).enumerate() {
                let (c, s) = if relative {
                    (co * ct - so * st, so * ct + co * st)
                } else {
                    (ct, st)
                };
                let end = Point2::new(p.x + c * len, p.y + s * len);
                if link_hits_any(checker, culled, p, end) {
                    words[k / 64] |= 1 << (k % 64);
                }
            }
            return;
        }
        for k in 0..n {
            q[jl] = self.angles[k];
            segs.truncate(jl);
            let mut point = pre.point;
            let mut dir = pre.direction;
            let mut hit = false;
            for m in jl..dof {
                let (s, c) = if m == jl {
                    dir = if relative { dir + q[m] } else { q[m] };
                    let (st, ct) = (self.sin[k], self.cos[k]);
                    if relative {
                        (so * ct + co * st, co * ct - so * st)
                    } else {
                        (st, ct)
                    }
                } else {
                    dir = if relative { dir + q[m] } else { q[m] };
                    cspace_arm::sin_cos(dir)
                };
                let end = point + Vector2::new(c, s) * links[m];
                if link_hits_any(checker, culled, point, end) {
                    hit = true;
                    break;
                }
                if self_coll && m >= 2 {
                    for &earlier in &segs[..m - 1] {
                        if checker.links_touch(earlier, (point, end)) {
                            hit = true;
                            break;
                        }
                    }
                    if hit {
                        break;
                    }
                }
                segs.push((point, end));
                point = end;
            }
            if hit {
                words[k / 64] |= 1 << (k % 64);
            }
        }
    }

    /// Per-cell fill for a checker with exact verdicts over discs only, the last axis on the
    /// last joint:
    /// the last link turns about a fixed point, each disc it can reach is tested for every cell
    /// by the closed-form segment–point distance in a branch-free loop over the trig table.
    fn fill_row_discs(
        &self,
        checker: &dyn CollisionChecker,
        r: usize,
        q: &mut [f64],
        scratch: &mut [u8],
        (segs, near): (&mut Segments, &mut Vec<usize>),
        words: &mut [u64],
    ) {
        let n = self.n;
        self.row_configuration(r, q);
        let pre = self.prefix(checker, q, segs);
        if pre.blocked {
            set_range(words, 0, n - 1);
            return;
        }
        let len = self.arm.links()[self.last.joint];
        let radius = self.arm.link_radius();
        let (so, co) = cspace_arm::sin_cos(pre.direction);
        scratch.fill(0);
        let obstacles = self.world.obstacles();
        for o in self.near_pivot(pre.point, len + radius, near) {
            let Obstacle::Circle(c) = &obstacles[o] else {
                continue;
            };
            let rho = c.radius + radius;
            let w = c.center - pre.point;
            let ww = w.norm_squared();
            let reach = len + rho;
            if ww > reach * reach {
                continue; // out of reach from this elbow
            }
            if ww <= rho * rho {
                set_range(words, 0, n - 1);
                return;
            }
            disc_kernel(w, rho, len, (so, co), &self.cos, &self.sin, scratch);
        }
        for (word, chunk) in words.iter_mut().zip(scratch.chunks(64)) {
            let mut b = 0u64;
            for (i, &h) in chunk.iter().enumerate() {
                b |= (h as u64) << i;
            }
            *word = b;
        }
    }

    /// Row-interval fill: the arcs of last-link directions touching each obstacle, mapped to
    /// last-axis cells.
    fn fill_row_intervals(
        &self,
        checker: &dyn CollisionChecker,
        r: usize,
        q: &mut [f64],
        near: &mut Vec<usize>,
        words: &mut [u64],
    ) {
        let n = self.n;
        self.row_configuration(r, q);
        // Prefix links, without a segment buffer (no self-collision here).
        let mut point = self.arm.base();
        let mut direction = 0.0;
        for link in self.arm.link_poses(q).take(self.last.joint) {
            if checker.link_collides(link.start, link.end) {
                set_range(words, 0, n - 1);
                return;
            }
            point = link.end;
            direction = link.direction;
        }
        let offset = match self.arm.convention() {
            AngleConvention::Relative => direction,
            AngleConvention::Absolute => 0.0,
        };
        let len = self.arm.links()[self.last.joint];
        let radius = self.arm.link_radius();
        let obstacles = self.world.obstacles();
        for o in self.near_pivot(point, len + radius, near) {
            let full = match &obstacles[o] {
                Obstacle::Circle(c) => match disc_arc(point, len, c.center, c.radius + radius) {
                    Some(Arc::Full) => true,
                    Some(arc) => {
                        self.mark_arc(arc, offset, words);
                        false
                    }
                    None => false,
                },
                Obstacle::Polygon(p) => {
                    let (center, br) = p.bounding_circle();
                    let reach = len + br + radius;
                    if (center - point).norm_squared() > reach * reach {
                        false
                    } else {
                        polygon_arcs(point, len, radius, p, |arc| {
                            self.mark_arc(arc, offset, words)
                        })
                    }
                }
                Obstacle::Points(_) => {
                    // A point set is thousands of discs: rather than one arc each, the cells
                    // not yet blocked ask the checker's exact link query (the set's tree).
                    self.mark_cells(checker, point, len, offset, o, words);
                    false
                }
            };
            if full {
                set_range(words, 0, n - 1);
                return;
            }
        }
    }

    /// Sets the cells not yet set whose last link, turning about `pivot` with direction
    /// `offset + θ`, touches obstacle `o` by the checker's own test.
    fn mark_cells(
        &self,
        checker: &dyn CollisionChecker,
        pivot: Point2<f64>,
        len: f64,
        offset: f64,
        o: usize,
        words: &mut [u64],
    ) {
        let (so, co) = cspace_arm::sin_cos(offset);
        for (k, (&ct, &st)) in self.cos.iter().zip(&self.sin).enumerate() {
            if words[k / 64] & (1 << (k % 64)) != 0 {
                continue;
            }
            let (c, s) = (co * ct - so * st, so * ct + co * st);
            let end = Point2::new(pivot.x + c * len, pivot.y + s * len);
            if checker.link_hits(pivot, end, o) {
                words[k / 64] |= 1 << (k % 64);
            }
        }
    }

    /// The obstacles a last link turning about `pivot` can touch (those within `reach`, its
    /// length plus the link radius), in increasing index order: through the broad phase's
    /// hierarchy in a world large enough to have one (`near` holds them), else every obstacle.
    fn near_pivot<'n>(
        &self,
        pivot: Point2<f64>,
        reach: f64,
        near: &'n mut Vec<usize>,
    ) -> impl Iterator<Item = usize> + 'n {
        let broad = self.world.broad_phase();
        let all = if broad.uses_hierarchy() {
            broad.near_disc(pivot, reach, near);
            0
        } else {
            near.clear();
            broad.len()
        };
        near.iter().copied().chain(0..all)
    }

    /// Sets the cells whose angle `θ` puts the last link's direction `θ + offset` in `arc`.
    fn mark_arc(&self, arc: Arc, offset: f64, words: &mut [u64]) {
        let n = self.n;
        let Arc::Span(a, b) = arc else {
            set_range(words, 0, n - 1);
            return;
        };
        let width = b - a;
        match self.last.kind {
            JointKind::Wrapping => {
                if width >= TAU {
                    set_range(words, 0, n - 1);
                    return;
                }
                let h = TAU / n as f64;
                let start = wrap_angle_positive(a - offset);
                let lo = (start / h).ceil();
                let hi = ((start + width) / h).floor();
                if lo > hi {
                    return;
                }
                let (lo, hi) = (lo as usize, hi as usize);
                if hi < n {
                    set_range(words, lo, hi);
                } else {
                    set_range(words, lo.min(n), n - 1);
                    set_range(words, lo.max(n) - n, (hi - n).min(n - 1));
                }
            }
            JointKind::Limited { lo, hi } => {
                let s = (hi - lo) / (n - 1) as f64;
                let a0 = a - offset;
                let b0 = b - offset;
                let m_lo = ((lo - b0) / TAU).floor() as i64;
                let m_hi = ((hi - a0) / TAU).ceil() as i64;
                for m in m_lo..=m_hi {
                    let sa = a0 + TAU * m as f64;
                    let sb = b0 + TAU * m as f64;
                    let klo = ((sa - lo) / s).ceil().max(0.0);
                    let khi = ((sb - lo) / s).floor().min((n - 1) as f64);
                    if klo <= khi {
                        set_range(words, klo as usize, khi as usize);
                    }
                }
            }
        }
    }
}
