//! The grid planner: A* over the 2-D C-space grid of a 2-joint arm, the resolution-complete
//! reference the sampling planners are measured against. Its cells' verdicts come from the
//! [`PlanningSpace`] (so it plans over a closure's validity as over a checker's); drawing a
//! C-space map is `cspace-map`'s business, not the planner's.

use crate::query::check_end;
use crate::{
    Algorithm, EdgeMode, End, Goal, MotionValidator, Path, Plan, PlanError, PlanRequest,
    PlanningSpace, Stats,
};
use cspace_arm::JointKind;
use cspace_collision::progress::Work;
use rayon::prelude::*;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::f64::consts::TAU;
use web_time::Instant;

/// One axis of the grid: an unlimited joint sampled at `2πk/N` (periodic), a limited one at
/// `lo + (hi − lo)·k/(N − 1)`, ends included (the sampling of `cspace-map`'s maps).
#[derive(Clone, Copy, Debug)]
struct Axis {
    kind: JointKind,
    n: usize,
}

impl Axis {
    fn periodic(self) -> bool {
        matches!(self.kind, JointKind::Wrapping)
    }

    fn spacing(self) -> f64 {
        match self.kind {
            JointKind::Wrapping => TAU / self.n as f64,
            JointKind::Limited { lo, hi } => (hi - lo) / (self.n.max(2) - 1) as f64,
        }
    }

    fn angle(self, k: usize) -> f64 {
        match self.kind {
            JointKind::Wrapping => TAU * k as f64 / self.n as f64,
            JointKind::Limited { lo, hi } => lo + (hi - lo) * k as f64 / (self.n.max(2) - 1) as f64,
        }
    }

    fn nearest(self, x: f64) -> usize {
        let n = self.n;
        match self.kind {
            JointKind::Wrapping => {
                let k = (cspace_arm::wrap_angle_positive(x) / self.spacing()).round();
                if k.is_finite() { (k as usize) % n } else { 0 }
            }
            JointKind::Limited { lo, .. } => {
                let k = ((x - lo) / self.spacing()).round();
                if k.is_finite() {
                    k.clamp(0.0, (n - 1) as f64) as usize
                } else {
                    0
                }
            }
        }
    }

    fn delta(self, a: usize, b: usize) -> isize {
        let d = b as isize - a as isize;
        if self.periodic() {
            let n = self.n as isize;
            let d = d.rem_euclid(n);
            if d > n / 2 { d - n } else { d }
        } else {
            d
        }
    }

    fn step(self, i: usize, d: isize) -> Option<usize> {
        let v = i as isize + d;
        if self.periodic() {
            Some(v.rem_euclid(self.n as isize) as usize)
        } else if (0..self.n as isize).contains(&v) {
            Some(v as usize)
        } else {
            None
        }
    }
}

/// Plans from `start` to a configuration `goal` with A* on the `resolution`² grid of the 2-joint
/// arm's joint space (the request's planner must be [`Algorithm::Grid`]): every cell's centre
/// is checked through `space` (in parallel, by rows), then A* searches the free cells,
/// 8-connected, across the seam of wrapping joints, each step costing its Euclidean length. If
/// the free cells join the ends' cells it finds the shortest such chain; if they do not, no
/// path exists at that resolution. The path runs from the exact start through the cells'
/// centres to the exact goal. The request's termination condition is asked before every row of
/// the grid and every thousand cells A* expands (without counting iterations: they are not the
/// planners' iterations), so a time limit or a cancel stops either; progress counts rows.
///
/// # Errors
/// [`PlanError::BadParameter`] for a bad request, an end-effector goal or an arm without two
/// joints; [`PlanError::WrongDimension`], [`PlanError::BadConfiguration`] or
/// [`PlanError::InCollision`] for an unusable start or goal; [`PlanError::NoGridPath`] when
/// the cells are not joined; [`PlanError::Terminated`] when the termination condition fires.
///
/// # Example
/// ```
/// use cspace_arm::PlanarArm;
/// use cspace_collision::{Circle, Exact, Obstacle, World};
/// use cspace_prm::{Algorithm, Goal, PlanRequest, plan_grid};
/// use nalgebra::Point2;
///
/// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![0.5, 0.5])?;
/// let disc = Circle::new(Point2::new(0.0, 0.8), 0.1)?;
/// let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
/// let request = PlanRequest::new(Algorithm::Grid { resolution: 64 });
/// let plan = plan_grid(&exact, &[0.0, 0.0], &Goal::Config(vec![3.0, 0.0]), &request)?;
/// assert_eq!(plan.path.configs.first().unwrap(), &vec![0.0, 0.0]);
/// // The disc above the base closes the way through π/2: the path turns the other way,
/// // continuously through 0, and ends at 3 − 2π, the goal's angle one turn down.
/// let end = plan.path.configs.last().unwrap();
/// assert!((end[0] - (3.0 - std::f64::consts::TAU)).abs() < 1e-12 && end[1] == 0.0);
/// assert_eq!(plan.stats.collision_checks, 64 * 64);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn plan_grid<'a>(
    space: impl Into<PlanningSpace<'a>>,
    start: &[f64],
    goal: &Goal,
    request: &PlanRequest,
) -> Result<Plan, PlanError> {
    let space: PlanningSpace<'a> = space.into();
    request.validate()?;
    let Algorithm::Grid { resolution: n } = request.planner else {
        return Err(PlanError::BadParameter {
            name: "planner",
            value: request.planner.name().to_string(),
            rule: "plan_grid runs the grid planner",
        });
    };
    let termination = request.stop_condition();
    let Goal::Config(goal) = goal else {
        return Err(PlanError::BadParameter {
            name: "goal",
            value: "an end-effector point".into(),
            rule: "the grid planner needs a goal configuration",
        });
    };
    let dof = space.arm().dof();
    if dof != 2 {
        return Err(PlanError::BadParameter {
            name: "planner",
            value: format!("grid, on an arm of {dof} joints"),
            rule: "the grid planner plans on the 2-D C-space map of a 2-joint arm",
        });
    }
    {
        // The ends' checks and messages are the roadmap planners' (discrete: the verdict alone).
        let mut v = MotionValidator::new(space, EdgeMode::Discrete { resolution: 0.01 })?;
        let mut c = vec![f64::NAN; dof];
        check_end(&mut v, End::Start, start, &mut c)?;
        check_end(&mut v, End::Goal, goal, &mut c)?;
    }
    let joints = space.arm().joint_space();
    let axes = [
        Axis {
            kind: joints.joints()[0],
            n,
        },
        Axis {
            kind: joints.joints()[1],
            n,
        },
    ];
    let t = Instant::now();
    let work = Work::start(
        &request.progress,
        n as u64,
        (n * n) as f64 * 100.0,
        "C-space grid",
    );
    let bar = work.bar();
    let mut colliding = vec![false; n * n];
    colliding
        .par_chunks_mut(n)
        .enumerate()
        .for_each(|(i, row)| {
            if termination.fired().is_some() {
                return;
            }
            let mut q = [axes[0].angle(i), 0.0];
            for (j, cell) in row.iter_mut().enumerate() {
                q[1] = axes[1].angle(j);
                *cell = !space.is_valid(&q);
            }
            if let Some(b) = bar {
                b.inc(1);
            }
        });
    if let Some(stop) = termination.fired() {
        let during = "building the grid map";
        return Err(PlanError::Terminated { stop, during });
    }
    drop(work);
    let build_ms = t.elapsed().as_secs_f64() * 1e3;
    let t = Instant::now();
    let cell = |q: &[f64]| [axes[0].nearest(q[0]), axes[1].nearest(q[1])];
    let found = astar(&colliding, axes, cell(start), cell(goal), &termination);
    if let Some(stop) = termination.fired() {
        let during = "searching the grid map";
        return Err(PlanError::Terminated { stop, during });
    }
    let query_ms = t.elapsed().as_secs_f64() * 1e3;
    let Some(cells) = found else {
        return Err(PlanError::NoGridPath { resolution: n });
    };
    // The grid path runs between cell centres; keep the exact start and goal at its ends.
    let mut configs: Vec<Vec<f64>> = Vec::with_capacity(cells.len() + 2);
    configs.push(start.to_vec());
    configs.extend(
        cells
            .iter()
            .map(|c| vec![axes[0].angle(c[0]), axes[1].angle(c[1])]),
    );
    configs.push(goal.clone());
    // A start or goal at a cell centre would repeat it: no zero-length steps.
    if configs.len() > 2 && joints.distance(&configs[0], &configs[1]) == 0.0 {
        configs.remove(1);
    }
    let len = configs.len();
    if len > 2 && joints.distance(&configs[len - 2], &configs[len - 1]) == 0.0 {
        configs.remove(len - 2);
    }
    let path = Path::new(&joints, configs);
    let free = colliding.iter().filter(|c| !**c).count();
    let stats = Stats {
        samples: n * n,
        nodes: free,
        edges: 0,
        components: 0,
        collision_checks: (n * n) as u64,
        build_ms,
        query_ms,
        smooth_ms: 0.0,
    };
    Ok(Plan {
        path,
        stats,
        roadmap: None,
        trees: None,
    })
}

#[derive(PartialEq)]
struct Entry {
    f: f64,
    g: f64,
    cell: usize,
}
impl Eq for Entry {}
impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        // Min-heap on f, ties to the larger g (deeper first), then the cell for determinism.
        other
            .f
            .total_cmp(&self.f)
            .then(self.g.total_cmp(&other.g))
            .then(other.cell.cmp(&self.cell))
    }
}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The cost of a step of `(di, dj)` cells (each in `−1..=1`) on axes of `spacing`: its
/// Euclidean length in radians.
fn step_cost(spacing: [f64; 2], di: isize, dj: isize) -> f64 {
    let (x, y) = (di as f64 * spacing[0], dj as f64 * spacing[1]);
    (x * x + y * y).sqrt()
}

/// The A* heuristic: the Euclidean distance between cells `a` and `b` (axes of `spacing`), the
/// short way round on periodic axes. Every step costs its own Euclidean length, so no chain is
/// shorter: it is admissible and consistent.
fn heuristic(axes: [Axis; 2], spacing: [f64; 2], a: [usize; 2], b: [usize; 2]) -> f64 {
    let di = axes[0].delta(a[0], b[0]) as f64 * spacing[0];
    let dj = axes[1].delta(a[1], b[1]) as f64 * spacing[1];
    (di * di + dj * dj).sqrt()
}

/// The shortest 8-connected chain of free cells from `start` to `goal` (each step its
/// Euclidean length, the heuristic the short-way Euclidean distance: admissible and
/// consistent), start and goal included; `None` when either collides or they are not joined.
fn astar(
    colliding: &[bool],
    axes: [Axis; 2],
    start: [usize; 2],
    goal: [usize; 2],
    termination: &crate::Termination,
) -> Option<Vec<[usize; 2]>> {
    let n = axes[0].n;
    let at = |c: [usize; 2]| c[0] * n + c[1];
    if colliding[at(start)] || colliding[at(goal)] {
        return None;
    }
    let spacing = [axes[0].spacing(), axes[1].spacing()];
    let heuristic = |a: [usize; 2]| heuristic(axes, spacing, a, goal);
    let mut costs = [[0.0; 3]; 3];
    for (a, row) in costs.iter_mut().enumerate() {
        for (b, c) in row.iter_mut().enumerate() {
            *c = step_cost(spacing, a as isize - 1, b as isize - 1);
        }
    }
    let total = n * n;
    let mut g = vec![f64::INFINITY; total];
    let mut parent = vec![usize::MAX; total];
    let mut closed = vec![false; total];
    let (s, t) = (at(start), at(goal));
    g[s] = 0.0;
    let mut heap = BinaryHeap::new();
    heap.push(Entry {
        f: heuristic(start),
        g: 0.0,
        cell: s,
    });
    let mut expanded = 0u32;
    while let Some(Entry { g: gc, cell, .. }) = heap.pop() {
        if closed[cell] {
            continue;
        }
        expanded += 1;
        if expanded.is_multiple_of(1000) && termination.fired().is_some() {
            return None;
        }
        closed[cell] = true;
        if cell == t {
            break;
        }
        let (i, j) = (cell / n, cell % n);
        for di in -1isize..=1 {
            let Some(ni) = axes[0].step(i, di) else {
                continue;
            };
            for dj in -1isize..=1 {
                if di == 0 && dj == 0 {
                    continue;
                }
                let Some(nj) = axes[1].step(j, dj) else {
                    continue;
                };
                let next = ni * n + nj;
                if closed[next] || colliding[next] {
                    continue;
                }
                let ng = gc + costs[(di + 1) as usize][(dj + 1) as usize];
                if ng < g[next] {
                    g[next] = ng;
                    parent[next] = cell;
                    heap.push(Entry {
                        f: ng + heuristic([ni, nj]),
                        g: ng,
                        cell: next,
                    });
                }
            }
        }
    }
    if !g[t].is_finite() {
        return None;
    }
    let mut cells = vec![goal];
    let mut c = t;
    while c != s {
        c = parent[c];
        cells.push([c / n, c % n]);
    }
    cells.reverse();
    Some(cells)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Stop, Termination};
    use cspace_arm::{JointLimit, PlanarArm};
    use cspace_collision::{Circle, Exact, Obstacle, World};
    use nalgebra::Point2;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::cmp::Reverse;
    use std::time::Duration;

    /// A 2-link arm whose joints are `kinds`.
    fn arm_of(kinds: [JointKind; 2]) -> PlanarArm {
        let limits = kinds
            .iter()
            .map(|k| match *k {
                JointKind::Wrapping => None,
                JointKind::Limited { lo, hi } => Some(JointLimit { lo, hi }),
            })
            .collect();
        PlanarArm::new(Point2::new(0.0, 0.0), vec![0.5, 0.5])
            .and_then(|a| a.with_limits(limits))
            .expect("an arm")
    }

    /// A grid of `n²` cells over joints `kinds`, `colliding` row by row (θ1's cell `i`, θ2's
    /// `j` at `i·n + j`), planned on by [`plan_grid`] through a validity test that reads it.
    struct CellGrid {
        arm: PlanarArm,
        axes: [Axis; 2],
        colliding: Vec<bool>,
    }

    impl CellGrid {
        fn new(kinds: [JointKind; 2], n: usize, colliding: Vec<bool>) -> Self {
            assert_eq!(colliding.len(), n * n);
            let axes = [Axis { kind: kinds[0], n }, Axis { kind: kinds[1], n }];
            Self {
                arm: arm_of(kinds),
                axes,
                colliding,
            }
        }

        fn n(&self) -> usize {
            self.axes[0].n
        }

        fn centre(&self, c: [usize; 2]) -> Vec<f64> {
            vec![self.axes[0].angle(c[0]), self.axes[1].angle(c[1])]
        }

        fn cell(&self, q: &[f64]) -> [usize; 2] {
            [self.axes[0].nearest(q[0]), self.axes[1].nearest(q[1])]
        }

        fn collides(&self, c: [usize; 2]) -> bool {
            self.colliding[c[0] * self.n() + c[1]]
        }

        /// `plan_grid` from the centre of cell `a` to the centre of cell `b`: the cells of the
        /// path (consecutive repeats dropped) and its length.
        fn plan(&self, a: [usize; 2], b: [usize; 2]) -> Result<(Vec<[usize; 2]>, f64), PlanError> {
            let verdict = |q: &[f64]| !self.collides(self.cell(q));
            let space = PlanningSpace::new(&self.arm, &verdict);
            let request = PlanRequest::new(Algorithm::Grid {
                resolution: self.n(),
            });
            let goal = Goal::Config(self.centre(b));
            let plan = plan_grid(space, &self.centre(a), &goal, &request)?;
            let mut cells: Vec<[usize; 2]> =
                plan.path.configs.iter().map(|q| self.cell(q)).collect();
            cells.dedup();
            Ok((cells, plan.path.length))
        }

        /// The 8-connected free neighbours of cell `(i, j)` with each step's cost.
        fn neighbours(&self, i: usize, j: usize) -> Vec<(usize, usize, f64)> {
            let spacing = [self.axes[0].spacing(), self.axes[1].spacing()];
            let mut out = Vec::new();
            for di in -1isize..=1 {
                for dj in -1isize..=1 {
                    if di == 0 && dj == 0 {
                        continue;
                    }
                    if let (Some(a), Some(b)) = (self.axes[0].step(i, di), self.axes[1].step(j, dj))
                        && !self.collides([a, b])
                    {
                        out.push((a, b, step_cost(spacing, di, dj)));
                    }
                }
            }
            out
        }

        /// Plain Dijkstra from `source` over the free cells: distances to every cell.
        fn dijkstra(&self, source: [usize; 2]) -> Vec<f64> {
            let n = self.n();
            let mut dist = vec![f64::INFINITY; n * n];
            let mut heap = std::collections::BinaryHeap::new();
            dist[source[0] * n + source[1]] = 0.0;
            // Distances as ordered bits (non-negative f64s order like their bit patterns).
            heap.push(Reverse((0u64, source[0] * n + source[1])));
            while let Some(Reverse((d, c))) = heap.pop() {
                let d = f64::from_bits(d);
                if d > dist[c] {
                    continue;
                }
                for (a, b, w) in self.neighbours(c / n, c % n) {
                    let nd = d + w;
                    if nd < dist[a * n + b] {
                        dist[a * n + b] = nd;
                        heap.push(Reverse((nd.to_bits(), a * n + b)));
                    }
                }
            }
            dist
        }
    }

    fn random_grid(rng: &mut ChaCha8Rng, n: usize, limited: bool, density: f64) -> CellGrid {
        let kind1 = if limited {
            JointKind::Limited { lo: -1.0, hi: 2.5 }
        } else {
            JointKind::Wrapping
        };
        let colliding = (0..n * n).map(|_| rng.random_bool(density)).collect();
        CellGrid::new([JointKind::Wrapping, kind1], n, colliding)
    }

    #[test]
    fn grid_lengths_equal_dijkstra_and_the_heuristic_is_admissible() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        for round in 0..30 {
            let n = rng.random_range(5..40);
            let grid = random_grid(&mut rng, n, round % 3 == 0, 0.3);
            let free: Vec<[usize; 2]> = (0..n * n)
                .map(|c| [c / n, c % n])
                .filter(|&c| !grid.collides(c))
                .collect();
            if free.len() < 2 {
                continue;
            }
            let goal = free[rng.random_range(0..free.len())];
            let dist = grid.dijkstra(goal);
            // Admissible: never above the true distance to the goal, from any cell.
            let spacing = [grid.axes[0].spacing(), grid.axes[1].spacing()];
            for &c in &free {
                let d = dist[c[0] * n + c[1]];
                assert!(
                    heuristic(grid.axes, spacing, c, goal) <= d + 1e-12,
                    "h > d at {c:?}"
                );
            }
            for _ in 0..10 {
                let start = free[rng.random_range(0..free.len())];
                let d = dist[start[0] * n + start[1]];
                match grid.plan(start, goal) {
                    Err(PlanError::NoGridPath { resolution }) => {
                        assert_eq!(resolution, n);
                        assert!(
                            d.is_infinite(),
                            "the grid planner found nothing, Dijkstra {d}"
                        );
                    }
                    Err(e) => panic!("round {round}: {e}"),
                    Ok((cells, length)) => {
                        assert!((length - d).abs() < 1e-9, "A* {length} vs Dijkstra {d}");
                        assert_eq!(cells[0], start);
                        assert_eq!(*cells.last().expect("cells"), goal);
                        // The path is 8-connected through free cells and its length adds up.
                        let mut sum = 0.0;
                        for w in cells.windows(2) {
                            assert!(!grid.collides(w[1]));
                            let di = grid.axes[0].delta(w[0][0], w[1][0]);
                            let dj = grid.axes[1].delta(w[0][1], w[1][1]);
                            assert!(di.abs() <= 1 && dj.abs() <= 1 && (di, dj) != (0, 0));
                            sum += step_cost(spacing, di, dj);
                        }
                        assert!((sum - length).abs() < 1e-9);
                    }
                }
            }
        }
    }

    #[test]
    fn the_only_way_crosses_the_seam() {
        // A wall of colliding cells at θ1 index 10 on a 40-cell periodic axis: from row 5 to
        // row 15 the planner must go down through 0 and wrap round to 39.
        let n = 40;
        let wall = |kinds| {
            let colliding = (0..n * n).map(|c| c / n == 10).collect();
            CellGrid::new(kinds, n, colliding)
        };
        let torus = wall([JointKind::Wrapping; 2]);
        let (cells, length) = torus.plan([5, 7], [15, 7]).expect("a path");
        assert!(cells.iter().any(|c| c[0] == 0) && cells.iter().any(|c| c[0] == n - 1));
        let h = TAU / n as f64;
        assert!((length - 30.0 * h).abs() < 1e-9, "{length}");
        // On a limited axis the same wall cannot be passed.
        let limited = wall([JointKind::Limited { lo: 0.0, hi: 3.0 }, JointKind::Wrapping]);
        assert!(matches!(
            limited.plan([5, 7], [15, 7]),
            Err(PlanError::NoGridPath { resolution: 40 })
        ));
        // A colliding end: no path, the end named.
        assert!(matches!(
            limited.plan([10, 0], [15, 7]),
            Err(PlanError::InCollision {
                end: End::Start,
                ..
            })
        ));
        // A cell past the limited axis's last one is outside the joint's limits.
        assert!(matches!(
            limited.plan([40, 0], [15, 7]),
            Err(PlanError::BadConfiguration {
                end: End::Start,
                ..
            })
        ));
        // On an 8² torus with a wall at θ2 index 4, from column 3 to column 5 the way round
        // the seam (3 → 0 → 7 → 5) is the only one.
        let colliding = (0..64).map(|c| c % 8 == 4).collect();
        let small = CellGrid::new([JointKind::Wrapping; 2], 8, colliding);
        let (cells, _) = small.plan([0, 3], [0, 5]).expect("a path round the seam");
        assert_eq!(cells.len(), 7);
        assert!(cells.contains(&[0, 0]) && cells.contains(&[0, 7]));
    }

    fn disc_world() -> Exact {
        let arm =
            cspace_arm::PlanarArm::new(Point2::new(0.0, 0.0), vec![0.5, 0.5]).expect("an arm");
        let disc = Circle::new(Point2::new(0.0, 0.8), 0.1).expect("a disc");
        Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]))
    }

    #[test]
    fn a_cancelled_or_expired_run_stops_in_the_map_or_the_search() {
        let exact = disc_world();
        let goal = Goal::Config(vec![3.0, 0.0]);
        let grid = |resolution, termination| {
            PlanRequest::new(Algorithm::Grid { resolution }).with_termination(termination)
        };
        let cancelled = Termination::never();
        cancelled.cancel();
        let err = plan_grid(&exact, &[0.0, 0.0], &goal, &grid(256, cancelled)).expect_err("stop");
        assert!(matches!(
            err,
            PlanError::Terminated {
                stop: Stop::Cancelled,
                during: "building the grid map"
            }
        ));
        // A deadline that passes during the grid or its search.
        let soon = Termination::never().with_timeout(Duration::from_millis(5));
        let err = plan_grid(&exact, &[0.0, 0.0], &goal, &grid(2048, soon)).expect_err("stop");
        assert!(matches!(
            err,
            PlanError::Terminated {
                stop: Stop::Deadline,
                ..
            }
        ));
        // Not counted as iterations: a cap the grid's rows would exceed does not fire.
        let capped = Termination::never().with_max_iterations(10);
        assert!(plan_grid(&exact, &[0.0, 0.0], &goal, &grid(256, capped.clone())).is_ok());
        assert_eq!(capped.iterations(), 0);
    }
}
