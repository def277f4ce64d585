//! The C-space grid: axes, bit-packed cells, accessors, and the method a map was built by.

use cspace_arm::{JointKind, wrap_angle_positive};
use std::f64::consts::TAU;

/// How a map is computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// Closed-form intervals per row: for fixed outer joints the last link turns about a fixed
    /// point, and the set of last-joint angles where it touches each obstacle is a union of arcs
    /// computed exactly ([`crate::interval`]: one arc per disc; per polygon one arc per edge,
    /// per edge shifted by the link radius and per vertex disc, so polygons need no per-cell
    /// fallback). The inner links are checked once per row with the back end. Needs a checker
    /// with [`Verdicts::Exact`](cspace_collision::Verdicts::Exact) (`exact`, `parry`), the last axis on the arm's last joint, and no
    /// self-collision on arms of more than 2 links. Agrees with [`Method::PerCell`] on the exact
    /// back end except for cells within about 1e-9 rad of an arc end (rounding).
    RowInterval,
    /// One collision test per cell (the inner links placed once per row). Works with every back
    /// end; with exact verdicts on a world of discs only it uses a branch-free closed-form fast
    /// path. Self-collision pairs are the checker's own [`CollisionChecker::links_touch`](cspace_collision::CollisionChecker::links_touch).
    PerCell,
}

impl Method {
    /// The method's name: `"row-interval"` or `"per-cell"`.
    pub fn name(self) -> &'static str {
        match self {
            Method::RowInterval => "row-interval",
            Method::PerCell => "per-cell",
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "row-interval" => Ok(Method::RowInterval),
            "per-cell" => Ok(Method::PerCell),
            other => Err(format!(
                "unknown map method `{other}`: expected row-interval or per-cell"
            )),
        }
    }
}

/// One axis of a map: which joint it samples and how.
///
/// An unlimited joint is sampled at `θk = 2πk/N`, `k = 0..N−1`, and is periodic (the cell after
/// `N − 1` is `0`); a limited joint `[lo, hi]` at `lo + (hi − lo)·k/(N − 1)`, ends included.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axis {
    /// The joint this axis samples (index into the arm's joints).
    pub joint: usize,
    /// The joint's shape: circle or interval.
    pub kind: JointKind,
}

impl Axis {
    /// Whether the axis wraps around (an unlimited joint).
    #[inline]
    pub fn is_periodic(&self) -> bool {
        matches!(self.kind, JointKind::Wrapping)
    }

    /// The distance in radians between neighbouring samples at resolution `n`.
    #[inline]
    pub fn spacing(&self, n: usize) -> f64 {
        match self.kind {
            JointKind::Wrapping => TAU / n as f64,
            JointKind::Limited { lo, hi } => (hi - lo) / (n.max(2) - 1) as f64,
        }
    }

    /// The angle of sample `k` at resolution `n`.
    #[inline]
    pub fn angle(&self, k: usize, n: usize) -> f64 {
        match self.kind {
            JointKind::Wrapping => TAU * k as f64 / n as f64,
            JointKind::Limited { lo, hi } => lo + (hi - lo) * k as f64 / (n.max(2) - 1) as f64,
        }
    }

    /// The sample nearest to angle `x` at resolution `n`: wrapped for a periodic axis, clamped
    /// to the ends for a limited one.
    #[inline]
    pub fn nearest(&self, x: f64, n: usize) -> usize {
        match self.kind {
            JointKind::Wrapping => {
                let k = (wrap_angle_positive(x) / self.spacing(n)).round();
                if k.is_finite() { (k as usize) % n } else { 0 }
            }
            JointKind::Limited { lo, .. } => {
                let k = ((x - lo) / self.spacing(n)).round();
                if k.is_finite() {
                    k.clamp(0.0, (n - 1) as f64) as usize
                } else {
                    0
                }
            }
        }
    }

    /// Signed number of cells from `a` to `b` the short way round (periodic) or plainly.
    #[inline]
    pub fn cell_delta(&self, a: usize, b: usize, n: usize) -> isize {
        let d = b as isize - a as isize;
        if self.is_periodic() {
            let n = n as isize;
            let d = d.rem_euclid(n);
            if d > n / 2 { d - n } else { d }
        } else {
            d
        }
    }
}

/// A C-space map: a grid of `resolution` samples per axis over 1 to 3 joints (a full grid) or
/// over two joints with the others held fixed (a slice), one collision bit per cell.
///
/// Cells are stored row by row: a *row* fixes every axis but the last one, and runs over the
/// last axis. Each row is padded to whole 64-bit words. For a 2-D map, row `i` is axis-0 index
/// `i` (θ1 for a full map) and column `j` is axis-1 index `j` (θ2).
#[derive(Clone, Debug, PartialEq)]
pub struct CspaceMap {
    pub(crate) resolution: usize,
    pub(crate) axes: Vec<Axis>,
    pub(crate) fixed: Vec<f64>,
    pub(crate) row_words: usize,
    pub(crate) bits: Vec<u64>,
    pub(crate) backend: &'static str,
    pub(crate) method: Method,
    pub(crate) slice: bool,
}

impl CspaceMap {
    /// Bytes a grid of `dims` axes at `resolution` samples each would need.
    pub fn bytes_needed(resolution: usize, dims: usize) -> u128 {
        let n = resolution as u128;
        let rows = n.saturating_pow(dims.saturating_sub(1) as u32);
        let words = n.div_ceil(64);
        rows.saturating_mul(words).saturating_mul(8)
    }

    /// An all-free map over `axes` (built by the builders; public for tests and tools that fill
    /// maps by hand). `fixed` is a full configuration: its entries at axis joints are ignored.
    pub fn new_free(resolution: usize, axes: Vec<Axis>, fixed: Vec<f64>) -> Self {
        let rows = resolution.pow(axes.len().saturating_sub(1) as u32);
        let row_words = resolution.div_ceil(64);
        let slice = axes.len() < fixed.len();
        Self {
            resolution,
            axes,
            fixed,
            row_words,
            bits: vec![0; rows * row_words],
            backend: "none",
            method: Method::PerCell,
            slice,
        }
    }

    /// Samples per axis.
    #[inline]
    pub fn resolution(&self) -> usize {
        self.resolution
    }

    /// Number of axes (1 to 3 for full grids, 2 for slices).
    #[inline]
    pub fn dims(&self) -> usize {
        self.axes.len()
    }

    /// The axes, in storage order (the last one varies fastest).
    #[inline]
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    /// A full configuration of the arm whose entries at the non-axis joints are the values the
    /// map holds them at (entries at axis joints mean nothing).
    pub fn fixed(&self) -> &[f64] {
        &self.fixed
    }

    /// Whether this is a slice (some joints held fixed) rather than a full grid.
    pub fn is_slice(&self) -> bool {
        self.slice
    }

    /// The collision back end's name (`"exact"`, `"tree"`, `"parry"`).
    pub fn backend(&self) -> &'static str {
        self.backend
    }

    /// The method that built the map.
    pub fn method(&self) -> Method {
        self.method
    }

    /// Number of cells, `resolution^dims`.
    pub fn len(&self) -> usize {
        self.resolution.pow(self.axes.len() as u32)
    }

    /// Whether the map has no cells (never, for a built map).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of rows (every axis but the last fixed).
    pub fn rows(&self) -> usize {
        self.resolution
            .pow(self.axes.len().saturating_sub(1) as u32)
    }

    /// The packed bits of row `r`: bit `j % 64` of word `j / 64` is the cell with last-axis
    /// index `j`; padding bits past the resolution are 0.
    pub fn row_bits(&self, r: usize) -> &[u64] {
        &self.bits[r * self.row_words..(r + 1) * self.row_words]
    }

    /// The row of a cell index and its last-axis index.
    #[inline]
    fn locate(&self, idx: &[usize]) -> (usize, usize) {
        let n = self.resolution;
        let (last, lead) = idx.split_last().unwrap_or((&0, &[]));
        let row = lead.iter().fold(0usize, |acc, &k| acc * n + k);
        (row, *last)
    }

    /// Whether the cell at `idx` (one index per axis, each `< resolution`) collides.
    ///
    /// # Panics
    /// When `idx` has the wrong length or an index is out of range.
    #[inline]
    pub fn collides(&self, idx: &[usize]) -> bool {
        assert!(
            idx.len() == self.axes.len() && idx.iter().all(|&k| k < self.resolution),
            "cell index {idx:?} outside a {}-D grid of resolution {}",
            self.axes.len(),
            self.resolution
        );
        let (row, col) = self.locate(idx);
        (self.bits[row * self.row_words + col / 64] >> (col % 64)) & 1 == 1
    }

    /// [`collides`](Self::collides) for a 2-D map: row `i` (axis 0), column `j` (axis 1).
    #[inline]
    pub fn collides2(&self, i: usize, j: usize) -> bool {
        self.collides(&[i, j])
    }

    /// Marks the cell at `idx` colliding or free.
    pub fn set(&mut self, idx: &[usize], colliding: bool) {
        assert!(
            idx.len() == self.axes.len() && idx.iter().all(|&k| k < self.resolution),
            "cell index {idx:?} out of range"
        );
        let (row, col) = self.locate(idx);
        let w = &mut self.bits[row * self.row_words + col / 64];
        if colliding {
            *w |= 1 << (col % 64);
        } else {
            *w &= !(1 << (col % 64));
        }
    }

    /// The angle of index `k` on axis `axis`.
    #[inline]
    pub fn angle(&self, axis: usize, k: usize) -> f64 {
        self.axes[axis].angle(k, self.resolution)
    }

    /// The full arm configuration of cell `idx`: the axis joints at their sample angles, the
    /// other joints at their fixed values.
    pub fn configuration(&self, idx: &[usize]) -> Vec<f64> {
        let mut q = self.fixed.clone();
        for (a, &k) in self.axes.iter().zip(idx) {
            q[a.joint] = a.angle(k, self.resolution);
        }
        q
    }

    /// The cell nearest to configuration `q` (a full configuration; only its axis joints are
    /// read): wrapped on periodic axes, clamped on limited ones.
    pub fn nearest_cell(&self, q: &[f64]) -> Result<Vec<usize>, MapError> {
        if q.len() != self.fixed.len() {
            return Err(cspace_arm::ArmError::WrongDimension {
                what: "configuration",
                expected: self.fixed.len(),
                got: q.len(),
            }
            .into());
        }
        self.axes
            .iter()
            .map(|a| {
                let x = q[a.joint];
                if x.is_finite() {
                    Ok(a.nearest(x, self.resolution))
                } else {
                    Err(cspace_arm::ArmError::NonFiniteAngle {
                        joint: a.joint,
                        value: x,
                    }
                    .into())
                }
            })
            .collect()
    }

    /// Number of colliding cells.
    pub fn colliding_count(&self) -> usize {
        self.bits.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// The fraction of cells that are free, in `[0, 1]`.
    pub fn free_fraction(&self) -> f64 {
        let n = self.len();
        if n == 0 {
            return 0.0;
        }
        1.0 - self.colliding_count() as f64 / n as f64
    }

    /// Every cell with whether it collides, in storage order (last axis fastest).
    pub fn iter(&self) -> impl Iterator<Item = (Vec<usize>, bool)> + '_ {
        let n = self.resolution;
        let d = self.axes.len();
        (0..self.len()).map(move |lin| {
            let mut idx = vec![0; d];
            let mut rest = lin;
            for k in (0..d).rev() {
                idx[k] = rest % n;
                rest /= n;
            }
            let c = self.collides(&idx);
            (idx, c)
        })
    }
}

use crate::MapError;

/// Sets bits `lo..=hi` of a packed row.
#[inline]
pub(crate) fn set_range(words: &mut [u64], lo: usize, hi: usize) {
    if lo > hi {
        return;
    }
    let (wl, wh) = (lo / 64, hi / 64);
    let ml = !0u64 << (lo % 64);
    let mh = !0u64 >> (63 - hi % 64);
    if wl == wh {
        words[wl] |= ml & mh;
    } else {
        words[wl] |= ml;
        for w in &mut words[wl + 1..wh] {
            *w = !0;
        }
        words[wh] |= mh;
    }
}
