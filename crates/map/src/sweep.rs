//! The full grid sweep of any number of joints, to measure how the cost of sweeping grows with
//! the number of joints (the original study's own sweep is in `cspace-study`).

use crate::MapError;
use cspace_collision::CollisionChecker;
use std::f64::consts::TAU;
use web_time::Instant;

/// What a [`full_sweep`] found.
#[derive(Clone, PartialEq)]
pub struct FullSweep {
    /// Samples per joint.
    pub resolution: usize,
    /// Joints swept.
    pub joints: usize,
    /// Cells visited: `resolution^joints`.
    pub cells: u128,
    /// Colliding cells.
    pub colliding: u128,
    /// Bytes of the bit grid it filled.
    pub bytes: u128,
    /// Milliseconds the sweep took, on one thread.
    pub millis: f64,
    /// The verdicts, one bit per cell (set: colliding), the last joint's index varying fastest.
    grid: Vec<u64>,
}

impl std::fmt::Debug for FullSweep {
    // Leaves out the bit grid (up to the memory budget in size).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FullSweep")
            .field("resolution", &self.resolution)
            .field("joints", &self.joints)
            .field("cells", &self.cells)
            .field("colliding", &self.colliding)
            .field("bytes", &self.bytes)
            .field("millis", &self.millis)
            .finish_non_exhaustive()
    }
}

impl FullSweep {
    /// Nanoseconds per cell.
    pub fn ns_per_cell(&self) -> f64 {
        self.millis * 1e6 / self.cells.max(1) as f64
    }

    /// The flat index of the cell with per-joint indices `idx` (`None` when `idx` has the
    /// wrong length or an index is not below the resolution).
    fn cell(&self, idx: &[usize]) -> Option<usize> {
        if idx.len() != self.joints || idx.iter().any(|&k| k >= self.resolution) {
            return None;
        }
        Some(idx.iter().fold(0, |c, &k| c * self.resolution + k))
    }

    /// Whether the cell of flat index `c` collides.
    fn colliding_cell(&self, c: usize) -> bool {
        self.grid[c / 64] & (1 << (c % 64)) != 0
    }

    /// Whether the sweep found the cell with per-joint indices `idx` (cell `k` of a joint is
    /// `θ = 2πk/resolution`) colliding; `None` for an index outside the sweep.
    pub fn collides_at(&self, idx: &[usize]) -> Option<bool> {
        self.cell(idx).map(|c| self.colliding_cell(c))
    }

    /// Whether the sweep's free cells join the cells `a` and `b` (per-joint indices), moving
    /// one step along one joint at a time, wrapping around every joint (the C-space is a
    /// torus): the resolution-complete answer at this resolution to "is there a path?".
    /// `Some(false)` also when `a` or `b` collides; `None` for an index outside the sweep.
    ///
    /// A "no" says that no path exists at this resolution, not that none exists at all (a
    /// passage narrower than a cell can be missed), and a "yes" is a chain of free cells, not a
    /// certified path; the finer the sweep, the closer both are to the continuous answer.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::PlanarArm;
    /// use cspace_collision::{Circle, Exact, Obstacle, World};
    /// use cspace_map::full_sweep;
    /// use nalgebra::Point2;
    /// // A wall of discs on the arm's right: straight right collides, up and down are joined.
    /// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![0.3, 0.3])?;
    /// let disc = Circle::new(Point2::new(0.5, 0.0), 0.05)?;
    /// let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
    /// let sweep = full_sweep(&exact, 16, 1 << 20)?;
    /// assert_eq!(sweep.joins(&[4, 0], &[12, 0]), Some(true));
    /// assert_eq!(sweep.joins(&[0, 0], &[8, 0]), Some(false)); // [0, 0] collides
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn joins(&self, a: &[usize], b: &[usize]) -> Option<bool> {
        let (ca, cb) = (self.cell(a)?, self.cell(b)?);
        let free = |c: usize| !self.colliding_cell(c);
        if !free(ca) || !free(cb) {
            return Some(false);
        }
        let (r, n) = (self.resolution, self.joints);
        let mut seen = vec![0u64; self.grid.len()];
        seen[ca / 64] |= 1 << (ca % 64);
        let mut queue = std::collections::VecDeque::from([ca]);
        while let Some(c) = queue.pop_front() {
            if c == cb {
                return Some(true);
            }
            // Joint j's index is digit j (base r) of c; the last joint is the least significant.
            let mut stride = 1;
            for _ in 0..n {
                let k = (c / stride) % r;
                for next in [(k + 1) % r, (k + r - 1) % r] {
                    let d = c - k * stride + next * stride;
                    if free(d) && seen[d / 64] & (1 << (d % 64)) == 0 {
                        seen[d / 64] |= 1 << (d % 64);
                        queue.push_back(d);
                    }
                }
                stride *= r;
            }
        }
        Some(false)
    }
}

/// The bytes a [`full_sweep`] of `joints` joints at `resolution` samples per joint needs for its
/// bit grid (`None` when the count overflows).
pub fn full_sweep_bytes(resolution: usize, joints: usize) -> Option<u128> {
    (resolution as u128)
        .checked_pow(joints as u32)
        .map(|cells| cells.div_ceil(8))
}

/// Sweeps every joint of `checker`'s arm through `θ = 2πk/r`, `k = 0..r−1` (`r = resolution`,
/// `≥ 2`), checking all `r^n` configurations on one thread, one `collides` call each, and
/// records the verdicts in a bit grid: the brute-force C-space the study's argument for PRM is
/// about (its cost is `r^n` checks).
///
/// # Errors
/// [`MapError::ResolutionTooSmall`] under 2 samples, [`MapError::OverBudget`] when the bit grid
/// would not fit `memory_budget` bytes.
///
/// # Example
/// ```
/// use cspace_arm::PlanarArm;
/// use cspace_collision::{Circle, Exact, Obstacle, World};
/// use cspace_map::full_sweep;
/// use nalgebra::Point2;
/// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![0.3, 0.3, 0.3])?;
/// let disc = Circle::new(Point2::new(0.5, 0.0), 0.1)?;
/// let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
/// let sweep = full_sweep(&exact, 16, 1 << 20)?;
/// assert_eq!(sweep.cells, 16 * 16 * 16);
/// assert!(sweep.colliding > 0 && sweep.colliding < sweep.cells);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn full_sweep(
    checker: &dyn CollisionChecker,
    resolution: usize,
    memory_budget: u128,
) -> Result<FullSweep, MapError> {
    if resolution < 2 {
        return Err(MapError::ResolutionTooSmall { resolution });
    }
    let n = checker.world().arm().dof();
    let bytes = full_sweep_bytes(resolution, n).unwrap_or(u128::MAX);
    if bytes > memory_budget {
        return Err(MapError::OverBudget {
            needed: bytes,
            budget: memory_budget,
        });
    }
    let cells = (resolution as u128).pow(n as u32);
    let values: Vec<f64> = (0..resolution)
        .map(|k| TAU * k as f64 / resolution as f64)
        .collect();
    let started = Instant::now();
    let mut grid = vec![0u64; cells.div_ceil(64) as usize];
    let mut idx = vec![0usize; n];
    let mut q = vec![0.0; n];
    let mut colliding = 0u128;
    for cell in 0..cells as usize {
        for (v, &k) in q.iter_mut().zip(&idx) {
            *v = values[k];
        }
        if checker.collides(&q) {
            grid[cell / 64] |= 1 << (cell % 64);
            colliding += 1;
        }
        for k in (0..n).rev() {
            idx[k] += 1;
            if idx[k] < resolution {
                break;
            }
            idx[k] = 0;
        }
    }
    let millis = started.elapsed().as_secs_f64() * 1e3;
    debug_assert_eq!(
        grid.iter()
            .map(|w| u128::from(w.count_ones()))
            .sum::<u128>(),
        colliding
    );
    Ok(FullSweep {
        resolution,
        joints: n,
        cells,
        colliding,
        bytes,
        millis,
        grid,
    })
}
