//! A* on a 2-D C-space map.

use crate::{CspaceMap, MapError, StopCheck};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A path found on the grid.
#[derive(Clone, Debug, PartialEq)]
pub struct GridPath {
    /// The cells from start to goal, neighbours 8-connected (across the seam on periodic axes).
    pub cells: Vec<[usize; 2]>,
    /// The full arm configuration of every cell (axis joints at their sample angles, canonical:
    /// wrapping joints in `[0, 2π)`, so consecutive entries may jump by `2π − h` at the seam).
    pub configurations: Vec<Vec<f64>>,
    /// Joint-space length: the sum of the step lengths.
    pub length: f64,
}

/// The cost of one step of `(di, dj)` cells (each in `−1..=1`): its Euclidean length in
/// radians, with each axis's real sample spacing.
#[inline]
pub fn grid_step_cost(map: &CspaceMap, di: isize, dj: isize) -> f64 {
    let n = map.resolution();
    let hi = map.axes()[0].spacing(n) * di as f64;
    let hj = map.axes()[1].spacing(n) * dj as f64;
    (hi * hi + hj * hj).sqrt()
}

/// The A* heuristic: the joint-space (Euclidean) distance between cells `a` and `b`, the short
/// way round on periodic axes. Every step costs its own Euclidean length, so no path is shorter
/// than this: it is admissible (and consistent).
#[inline]
pub fn grid_heuristic(map: &CspaceMap, a: [usize; 2], b: [usize; 2]) -> f64 {
    let n = map.resolution();
    let ax = map.axes();
    let di = ax[0].cell_delta(a[0], b[0], n) as f64 * ax[0].spacing(n);
    let dj = ax[1].cell_delta(a[1], b[1], n) as f64 * ax[1].spacing(n);
    (di * di + dj * dj).sqrt()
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

/// The shortest 8-connected path between two free cells of a 2-D map: A* with the step cost
/// [`grid_step_cost`] and the heuristic [`grid_heuristic`], wrapping across the seam of
/// periodic axes. Resolution-complete: it finds a path whenever the free cells connect.
///
/// `Ok(None)` when the start or goal cell collides or no path exists.
///
/// # Errors
/// [`MapError::NotTwoDimensional`] for a map that is not 2-D, [`MapError::CellOutOfRange`] for
/// an index past the resolution.
///
/// # Example
/// ```
/// use cspace_arm::JointKind;
/// use cspace_map::{grid_astar, Axis, CspaceMap};
/// let axes = vec![Axis { joint: 0, kind: JointKind::Wrapping }; 2];
/// let mut map = CspaceMap::new_free(8, axes, vec![0.0, 0.0]);
/// for i in 0..8 { map.set(&[i, 4], true); } // a wall at column 4
/// // From column 3 to column 5 the way round the seam (3 → 0 → 7 → 5) is the only one.
/// let p = grid_astar(&map, [0, 3], [0, 5])?.expect("a path round the seam");
/// assert_eq!(p.cells.len(), 7);
/// assert!(p.cells.contains(&[0, 0]) && p.cells.contains(&[0, 7]));
/// # Ok::<(), cspace_map::MapError>(())
/// ```
pub fn grid_astar(
    map: &CspaceMap,
    start: [usize; 2],
    goal: [usize; 2],
) -> Result<Option<GridPath>, MapError> {
    grid_astar_until(map, start, goal, None)
}

/// Cells A* expands between two questions to its stop test (a few microseconds of work).
const EXPANSIONS_PER_STOP_CHECK: usize = 1024;

/// [`grid_astar`], asking `stop` at the first cell expanded and every thousand after: when it fires the search ends
/// with [`MapError::Stopped`].
///
/// # Errors
/// As [`grid_astar`], and [`MapError::Stopped`].
///
/// # Example
/// ```
/// use cspace_arm::JointKind;
/// use cspace_map::{Axis, CspaceMap, MapError, StopCheck, grid_astar_until};
/// let axes = vec![Axis { joint: 0, kind: JointKind::Wrapping }; 2];
/// let map = CspaceMap::new_free(512, axes, vec![0.0, 0.0]);
/// let stop = StopCheck::new(|| true);
/// let err = grid_astar_until(&map, [0, 0], [256, 256], Some(&stop)).err();
/// assert_eq!(err, Some(MapError::Stopped));
/// ```
pub fn grid_astar_until(
    map: &CspaceMap,
    start: [usize; 2],
    goal: [usize; 2],
    stop: Option<&StopCheck>,
) -> Result<Option<GridPath>, MapError> {
    if map.dims() != 2 {
        return Err(MapError::NotTwoDimensional {
            what: "the grid planner",
            dims: map.dims(),
        });
    }
    let n = map.resolution();
    for c in [start, goal] {
        if c[0] >= n || c[1] >= n {
            return Err(MapError::CellOutOfRange {
                index: c.to_vec(),
                resolution: n,
            });
        }
    }
    if map.collides(&start) || map.collides(&goal) {
        return Ok(None);
    }
    let ax = map.axes();
    let periodic = [ax[0].is_periodic(), ax[1].is_periodic()];
    let mut costs = [[0.0; 3]; 3];
    for (a, row) in costs.iter_mut().enumerate() {
        for (b, c) in row.iter_mut().enumerate() {
            *c = grid_step_cost(map, a as isize - 1, b as isize - 1);
        }
    }
    let total = n * n;
    // Zero-filled tables, which the allocator maps lazily: A* touches the pages of the cells
    // it reaches only (a 4096² grid's tables are 280 MB; filling them first took 0.7 s, before
    // the first question to `stop`). `g` and `parent` hold values where `state` is not UNSEEN.
    const UNSEEN: u8 = 0;
    const OPEN: u8 = 1;
    const CLOSED: u8 = 2;
    let mut g = vec![0.0f64; total];
    let mut parent = vec![0usize; total];
    let mut state = vec![UNSEEN; total];
    let s = start[0] * n + start[1];
    let t = goal[0] * n + goal[1];
    g[s] = 0.0;
    state[s] = OPEN;
    let mut heap = BinaryHeap::new();
    heap.push(Entry {
        f: grid_heuristic(map, start, goal),
        g: 0.0,
        cell: s,
    });
    let mut expanded = 0usize;
    while let Some(Entry { g: gc, cell, .. }) = heap.pop() {
        if state[cell] == CLOSED {
            continue;
        }
        state[cell] = CLOSED;
        expanded += 1;
        if (expanded - 1).is_multiple_of(EXPANSIONS_PER_STOP_CHECK)
            && stop.is_some_and(StopCheck::fired)
        {
            return Err(MapError::Stopped);
        }
        if cell == t {
            break;
        }
        let (i, j) = (cell / n, cell % n);
        for di in -1isize..=1 {
            let Some(ni) = step(i, di, n, periodic[0]) else {
                continue;
            };
            for dj in -1isize..=1 {
                if di == 0 && dj == 0 {
                    continue;
                }
                let Some(nj) = step(j, dj, n, periodic[1]) else {
                    continue;
                };
                let next = ni * n + nj;
                if state[next] == CLOSED || map.collides2(ni, nj) {
                    continue;
                }
                let ng = gc + costs[(di + 1) as usize][(dj + 1) as usize];
                if state[next] == UNSEEN || ng < g[next] {
                    g[next] = ng;
                    parent[next] = cell;
                    state[next] = OPEN;
                    heap.push(Entry {
                        f: ng + grid_heuristic(map, [ni, nj], goal),
                        g: ng,
                        cell: next,
                    });
                }
            }
        }
    }
    if state[t] == UNSEEN {
        return Ok(None);
    }
    let mut cells = vec![goal];
    let mut c = t;
    while c != s {
        c = parent[c];
        cells.push([c / n, c % n]);
    }
    cells.reverse();
    let configurations = cells.iter().map(|c| map.configuration(c)).collect();
    Ok(Some(GridPath {
        cells,
        configurations,
        length: g[t],
    }))
}

#[inline]
fn step(i: usize, d: isize, n: usize, periodic: bool) -> Option<usize> {
    let v = i as isize + d;
    if periodic {
        Some(v.rem_euclid(n as isize) as usize)
    } else if (0..n as isize).contains(&v) {
        Some(v as usize)
    } else {
        None
    }
}
