//! The roadmap's picture: every edge a one-pixel line, every node a dot, composited in a
//! `side`×`side` image drawn once per plan (a roadmap of a million edges cannot be tessellated
//! every frame). The desktop draws it on a worker thread ([`crate::background::roadmap_job`]),
//! the browser in bounded batches of the same steps (`crate::sliced::roadmap_job`).

use cspace_arm::JointKind;
use cspace_plot::palette;
use egui::{Color32, ColorImage};
use std::f64::consts::TAU;

/// Roadmap edges (faint: 35 % opaque, as in the figures).
pub(crate) const ROADMAP_C: Color32 = Color32::from_rgba_unmultiplied_const(
    palette::ROADMAP.0,
    palette::ROADMAP.1,
    palette::ROADMAP.2,
    89,
);
/// Roadmap nodes (70 % opaque, as in the figures).
pub(crate) const ROADMAP_NODE_C: Color32 = Color32::from_rgba_unmultiplied_const(
    palette::ROADMAP.0,
    palette::ROADMAP.1,
    palette::ROADMAP.2,
    179,
);
/// Where angle `x` of a joint of kind `kind` lies across its axis, in `[0, 1]`.
pub(crate) fn axis_fraction(kind: JointKind, x: f64) -> f64 {
    match kind {
        JointKind::Wrapping => cspace_arm::wrap_angle_positive(x) / TAU,
        JointKind::Limited { lo, hi } => ((x - lo) / (hi - lo)).clamp(0.0, 1.0),
    }
}

/// The roadmap projected on joints `[a, b]` (of kinds `kinds`) as a `side`×`side` image with
/// transparent background, drawn once per plan and kept as a texture (a roadmap of a million
/// edges cannot be tessellated every frame). Every edge is a one-pixel line the short way
/// round a wrapping joint, split at the 0/2π seam like `cspace_segment`, every node a dot;
/// pixels covered by `c` edges get the faint roadmap colour composited `c` times (opacity
/// `1 − (1 − α)^c`), so the picture is the one stroking each edge would give, whatever the
/// drawing order. Edges are rasterized in parallel, each thread into its own counts, without
/// allocating per edge. (The browser draws the same picture in bounded batches,
/// `crate::sliced::roadmap_job`, from the same steps of `RoadmapAxes`.)
pub fn roadmap_image<N: AsRef<[f64]> + Sync>(
    kinds: [cspace_arm::JointKind; 2],
    joints: [usize; 2],
    nodes: &[N],
    edges: &[(usize, usize)],
    side: usize,
) -> ColorImage {
    use rayon::prelude::*;
    let axes = RoadmapAxes::new(kinds, joints, side);
    let pixels = axes.pixels();
    // Few chunks, a few per thread: each has its own `n²` counts.
    let chunk = (edges.len() / (2 * rayon::current_num_threads()).max(1)).max(4096);
    let counts = edges
        .par_chunks(chunk)
        .fold(
            || vec![0u16; pixels],
            |mut counts, chunk| {
                axes.count_edges(&mut counts, nodes, chunk);
                counts
            },
        )
        .reduce(
            || vec![0u16; pixels],
            |mut x, y| {
                add_counts(&mut x, &y);
                x
            },
        );
    let mut coverage = Vec::with_capacity(pixels);
    edge_coverage(&counts, &mut coverage);
    axes.add_nodes(&mut coverage, nodes);
    let mut image = Vec::with_capacity(pixels);
    coverage_colours(&coverage, &mut image);
    axes.image(image)
}

/// Adds `more` to `counts`, saturating: a sum of counts in any grouping is the same (the
/// smaller of the total and `u16::MAX`), so one buffer filled in sequence equals the parallel
/// threads' buffers summed.
pub(crate) fn add_counts(counts: &mut [u16], more: &[u16]) {
    for (a, b) in counts.iter_mut().zip(more) {
        *a = a.saturating_add(*b);
    }
}

/// The opacity of the edges on each pixel of `counts`, appended to `coverage`:
/// `1 − (1 − α)^c` for `c` edges.
pub(crate) fn edge_coverage(counts: &[u16], coverage: &mut Vec<f64>) {
    let edge_alpha = ROADMAP_C.a() as f64 / 255.0;
    coverage.extend(counts.iter().map(|&c| {
        if c == 0 {
            0.0
        } else {
            1.0 - (1.0 - edge_alpha).powi(c as i32)
        }
    }));
}

/// The roadmap colour at each opacity of `coverage`, appended to `pixels`.
pub(crate) fn coverage_colours(coverage: &[f64], pixels: &mut Vec<Color32>) {
    let [r, g, bl, _] = ROADMAP_C.to_srgba_unmultiplied();
    pixels.extend(
        coverage
            .iter()
            .map(|&c| Color32::from_rgba_unmultiplied(r, g, bl, (c * 255.0).round() as u8)),
    );
}

/// Where a roadmap picture puts configurations: the two axis joints, their kinds and the
/// picture's side. Its steps (edges counted per pixel, their coverage, the node dots composited
/// over it, the colours) make [`roadmap_image`], in any batches.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RoadmapAxes {
    kinds: [cspace_arm::JointKind; 2],
    joints: [usize; 2],
    n: usize,
    wraps: [bool; 2],
}

impl RoadmapAxes {
    /// Joints `joints` of kinds `kinds` on a `side`×`side` picture (2 pixels at least).
    pub(crate) fn new(kinds: [cspace_arm::JointKind; 2], joints: [usize; 2], side: usize) -> Self {
        Self {
            kinds,
            joints,
            n: side.max(2),
            wraps: kinds.map(|k| matches!(k, cspace_arm::JointKind::Wrapping)),
        }
    }

    /// The picture's pixel count.
    pub(crate) fn pixels(&self) -> usize {
        self.n * self.n
    }

    /// The picture of `pixels` (row-major, `pixels()` of them).
    pub(crate) fn image(&self, pixels: Vec<Color32>) -> ColorImage {
        ColorImage::new([self.n, self.n], pixels)
    }

    /// Fractions across the two axes, y up; `None` for a node without finite angles on these
    /// axes (it is not drawn, nor its edges).
    fn frac(&self, q: &[f64]) -> Option<(f64, f64)> {
        let (x, y) = (*q.get(self.joints[0])?, *q.get(self.joints[1])?);
        (x.is_finite() && y.is_finite()).then(|| {
            (
                axis_fraction(self.kinds[0], x),
                axis_fraction(self.kinds[1], y),
            )
        })
    }

    fn px(&self, (x, y): (f64, f64)) -> (f64, f64) {
        let scale = (self.n - 1) as f64;
        (x * scale, (1.0 - y) * scale)
    }

    /// Adds one to `counts` on every pixel each edge of `edges` (between `nodes`) covers.
    pub(crate) fn count_edges<N: AsRef<[f64]>>(
        &self,
        counts: &mut [u16],
        nodes: &[N],
        edges: &[(usize, usize)],
    ) {
        let n = self.n;
        let node = |i: usize| nodes.get(i).and_then(|q| self.frac(q.as_ref()));
        for &(i, j) in edges {
            let (Some(p), Some(q)) = (node(i), node(j)) else {
                continue;
            };
            // The short way on a wrapping axis: a difference over half a turn goes the other
            // way round, across the seam.
            let short = |d: f64, wraps: bool| {
                if wraps && d > 0.5 {
                    d - 1.0
                } else if wraps && d < -0.5 {
                    d + 1.0
                } else {
                    d
                }
            };
            let d = (
                short(q.0 - p.0, self.wraps[0]),
                short(q.1 - p.1, self.wraps[1]),
            );
            let direct = (q.0 - p.0 - d.0).abs() < 1e-12 && (q.1 - p.1 - d.1).abs() < 1e-12;
            if direct {
                raster_line(counts, n, self.px(p), self.px(q));
            } else {
                // Across the seam: from each end towards (and past) the edge of the picture;
                // the pixels outside it are dropped.
                raster_line(counts, n, self.px(p), self.px((p.0 + d.0, p.1 + d.1)));
                raster_line(counts, n, self.px(q), self.px((q.0 - d.0, q.1 - d.1)));
            }
        }
    }

    /// Composites the dot (3×3 pixels) of every node of `nodes` over `coverage`, in their
    /// order (the same order gives the same picture to the last bit).
    pub(crate) fn add_nodes<N: AsRef<[f64]>>(&self, coverage: &mut [f64], nodes: &[N]) {
        let node_alpha = ROADMAP_NODE_C.a() as f64 / 255.0;
        let n = self.n;
        for q in nodes {
            let Some(f) = self.frac(q.as_ref()) else {
                continue;
            };
            let (x, y) = self.px(f);
            let (x, y) = (x.round() as i64, y.round() as i64);
            for dy in -1..=1i64 {
                for dx in -1..=1i64 {
                    let (u, v) = (x + dx, y + dy);
                    if u >= 0 && v >= 0 && (u as usize) < n && (v as usize) < n {
                        let c = &mut coverage[v as usize * n + u as usize];
                        *c = 1.0 - (1.0 - *c) * (1.0 - node_alpha);
                    }
                }
            }
        }
    }
}

/// Adds one to every pixel of the line from `p` to `q` (pixel coordinates, `n`×`n` counts),
/// a digital differential analyser of one sample per pixel of the longer axis.
fn raster_line(counts: &mut [u16], n: usize, p: (f64, f64), q: (f64, f64)) {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let steps = dx.abs().max(dy.abs()).ceil().max(1.0) as usize;
    let mut last = usize::MAX;
    for k in 0..=steps {
        let t = k as f64 / steps as f64;
        let x = (p.0 + t * dx).round();
        let y = (p.1 + t * dy).round();
        if x < 0.0 || y < 0.0 || x >= n as f64 || y >= n as f64 {
            continue;
        }
        let idx = y as usize * n + x as usize;
        // Consecutive samples on one pixel count once: an edge covers a pixel once.
        if idx != last {
            counts[idx] = counts[idx].saturating_add(1);
            last = idx;
        }
    }
}
