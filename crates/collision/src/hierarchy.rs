//! A bounding-volume hierarchy over boxes, specialised for the broad phase's queries: a link's
//! segment grown by a radius (separating axes x, y and the segment's normal), a disc, and a
//! nearest-first distance search.
//!
//! Why not parry's `Bvh`: on the scale bench's scenes (thousands of tiny discs around a link)
//! nearly all the time goes into box tests of internal nodes, and parry's traversal hands each
//! child to a closure as a generic node (mins, maxs, packed flags) with an action to match on.
//! Here a node holds its box as centre and half extents (the form the segment test reads),
//! children are adjacent, leaves hold up to [`LEAF`] obstacles, and the walk is a plain loop
//! with a fixed stack. Measured with `examples/scale_timing.rs` (same run, interleaved), a check
//! of the exact back end at 10 000 obstacles took 2.15 µs with this hierarchy against 3.05 µs
//! with parry's (1.4× faster; 1.5× at 100 000).
//!
//! Build: top-down, splitting each node's obstacles at the median of their box centres along
//! the longer side of the centres' bounds (ties by index: deterministic), down to leaves of at
//! most [`LEAF`] obstacles. Depth is `⌈log2(n / LEAF)⌉ + 1`.

use nalgebra::{Point2, Vector2};

/// Most obstacles per leaf.
pub(crate) const LEAF: usize = 4;

/// A box as centre and half extents.
#[derive(Clone, Copy, Debug)]
pub(crate) struct CBox {
    pub(crate) c: Point2<f64>,
    pub(crate) h: Vector2<f64>,
}

impl CBox {
    pub(crate) fn from_corners(lo: Point2<f64>, hi: Point2<f64>) -> Self {
        Self {
            c: nalgebra::center(&lo, &hi),
            h: (hi - lo) * 0.5,
        }
    }

    /// Squared distance from `p` to the box.
    #[inline(always)]
    pub(crate) fn distance_squared(&self, p: Point2<f64>) -> f64 {
        let d = p - self.c;
        let dx = (d.x.abs() - self.h.x).max(0.0);
        let dy = (d.y.abs() - self.h.y).max(0.0);
        dx * dx + dy * dy
    }
}

#[derive(Clone, Copy, Debug)]
struct Node {
    bx: CBox,
    /// Leaf: first item; inner: first child (the second is `first + 1`).
    first: u32,
    /// Leaf: item count (≥ 1); inner: 0.
    count: u32,
}

/// A segment query: midpoint, half vector, unit normal (zero for a point-like segment).
#[derive(Clone, Copy)]
pub(crate) struct Segment {
    mid: Point2<f64>,
    half: Vector2<f64>,
    abs_half: Vector2<f64>,
    normal: Vector2<f64>,
    abs_normal: Vector2<f64>,
}

impl Segment {
    #[inline(always)]
    pub(crate) fn new(a: Point2<f64>, b: Point2<f64>) -> Self {
        let half = (b - a) * 0.5;
        let len = half.norm();
        let normal = if len > 0.0 {
            Vector2::new(-half.y, half.x) / len
        } else {
            Vector2::zeros()
        };
        Self {
            mid: nalgebra::center(&a, &b),
            half,
            abs_half: half.abs(),
            normal,
            abs_normal: normal.abs(),
        }
    }

    /// A lower bound of the distance between the segment and the box: the largest gap between
    /// their projections on x, y and the segment's normal (`≤ 0` exactly when they meet).
    #[inline(always)]
    pub(crate) fn separation(&self, b: &CBox) -> f64 {
        let d = self.mid - b.c;
        let gx = d.x.abs() - b.h.x - self.abs_half.x;
        let gy = d.y.abs() - b.h.y - self.abs_half.y;
        let gn = self.normal.dot(&d).abs() - b.h.dot(&self.abs_normal);
        gx.max(gy).max(gn)
    }

    /// The half vector (for callers that want the segment's extent).
    #[allow(dead_code)]
    pub(crate) fn half(&self) -> Vector2<f64> {
        self.half
    }

    /// The separation along the segment's normal alone from the box of centre `(cx, cy)` and
    /// half extents `(hx, hy)`: a weaker lower bound than [`separation`](Self::separation)
    /// (`≤` it), for callers that have already bounded the box along x and y.
    #[inline(always)]
    pub(crate) fn normal_separation(&self, cx: f64, cy: f64, hx: f64, hy: f64) -> f64 {
        let along = self.normal.x * (self.mid.x - cx) + self.normal.y * (self.mid.y - cy);
        along.abs() - (hx * self.abs_normal.x + hy * self.abs_normal.y)
    }
}

/// Slots per node of the 4-wide hierarchy the queries walk.
const WIDE: usize = 4;

/// A node of the 4-wide hierarchy: the boxes of up to four children side by side (so one
/// query tests all four with the same few vector operations and no branch per child), and
/// per child either a leaf's item range (`count > 0`) or an inner node's index
/// (`count == 0`). Unused slots have negative half extents, so nothing ever reaches them.
#[derive(Clone, Copy, Debug)]
struct Wide {
    cx: [f64; WIDE],
    cy: [f64; WIDE],
    hx: [f64; WIDE],
    hy: [f64; WIDE],
    first: [u32; WIDE],
    count: [u32; WIDE],
}

/// The hierarchy; see the module docs.
#[derive(Clone, Debug)]
pub(crate) struct Hierarchy {
    /// The 4-wide nodes; the root is node 0 (when the whole hierarchy is one leaf, `root_leaf`).
    wide: Vec<Wide>,
    /// The root's own box.
    root: CBox,
    /// The item range of a root that is itself a leaf (at most [`LEAF`] obstacles).
    root_leaf: Option<(u32, u32)>,
    /// Obstacle indices in leaf order.
    items: Vec<u32>,
    /// Their boxes, in the same order.
    item_boxes: Vec<CBox>,
}

/// Deepest stack a walk needs: every level of a median-split tree over at most `u32::MAX`
/// items pushes at most three siblings.
const STACK: usize = 3 * 32 + 4;

/// The binary tree the hierarchy is built as, before it is collapsed to 4-wide nodes.
struct Binary {
    nodes: Vec<Node>,
    items: Vec<u32>,
    item_boxes: Vec<CBox>,
}

impl Binary {
    fn build(&mut self, boxes: &[CBox], idx: &mut [u32], node: usize) {
        let (mut lo, mut hi) = (
            Point2::new(f64::INFINITY, f64::INFINITY),
            Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        let (mut clo, mut chi) = (lo, hi);
        for &i in idx.iter() {
            let b = &boxes[i as usize];
            lo = lo.inf(&(b.c - b.h));
            hi = hi.sup(&(b.c + b.h));
            clo = clo.inf(&b.c);
            chi = chi.sup(&b.c);
        }
        self.nodes[node].bx = CBox::from_corners(lo, hi);
        if idx.len() <= LEAF {
            self.nodes[node].first = self.items.len() as u32;
            self.nodes[node].count = idx.len() as u32;
            for &i in idx.iter() {
                self.items.push(i);
                self.item_boxes.push(boxes[i as usize]);
            }
            return;
        }
        let axis = usize::from(chi.y - clo.y > chi.x - clo.x);
        let mid = idx.len() / 2;
        idx.select_nth_unstable_by(mid, |&a, &b| {
            boxes[a as usize].c[axis]
                .total_cmp(&boxes[b as usize].c[axis])
                .then(a.cmp(&b))
        });
        let first = self.nodes.len();
        let placeholder = self.nodes[node];
        self.nodes.push(placeholder);
        self.nodes.push(placeholder);
        self.nodes[node].first = first as u32;
        self.nodes[node].count = 0;
        let (left, right) = idx.split_at_mut(mid);
        self.build(boxes, left, first);
        self.build(boxes, right, first + 1);
    }

    /// The up to four nodes a 4-wide node over binary node `node` (an inner node) holds: its
    /// grandchildren, or a child itself where that child is a leaf.
    fn slots(&self, node: usize) -> ([usize; WIDE], usize) {
        let mut out = [0usize; WIDE];
        let mut n = 0;
        let first = self.nodes[node].first as usize;
        for child in [first, first + 1] {
            let c = self.nodes[child];
            if c.count > 0 {
                out[n] = child;
                n += 1;
            } else {
                out[n] = c.first as usize;
                out[n + 1] = c.first as usize + 1;
                n += 2;
            }
        }
        (out, n)
    }

    /// Appends the 4-wide node over binary inner node `node` (and, depth first, those below
    /// it) to `wide`; returns its index.
    fn collapse(&self, node: usize, wide: &mut Vec<Wide>) -> u32 {
        let index = wide.len();
        wide.push(Wide {
            cx: [0.0; WIDE],
            cy: [0.0; WIDE],
            hx: [-1.0; WIDE],
            hy: [-1.0; WIDE],
            first: [0; WIDE],
            count: [0; WIDE],
        });
        let (slots, n) = self.slots(node);
        for (k, &child) in slots.iter().take(n).enumerate() {
            let c = self.nodes[child];
            let (first, count) = if c.count > 0 {
                (c.first, c.count)
            } else {
                (self.collapse(child, wide), 0)
            };
            let w = &mut wide[index];
            w.cx[k] = c.bx.c.x;
            w.cy[k] = c.bx.c.y;
            w.hx[k] = c.bx.h.x;
            w.hy[k] = c.bx.h.y;
            w.first[k] = first;
            w.count[k] = count;
        }
        index as u32
    }
}

/// The separations of the segment from the four child boxes of `w` (see
/// [`Segment::separation`]; an unused slot's is large), as one mask of those within `reach`.
#[inline(always)]
fn wide_mask(q: &Segment, w: &Wide, reach: f64) -> u32 {
    let mut mask = 0u32;
    for k in 0..WIDE {
        let dx = q.mid.x - w.cx[k];
        let dy = q.mid.y - w.cy[k];
        let gx = dx.abs() - w.hx[k] - q.abs_half.x;
        let gy = dy.abs() - w.hy[k] - q.abs_half.y;
        let gn = (q.normal.x * dx + q.normal.y * dy).abs()
            - (w.hx[k] * q.abs_normal.x + w.hy[k] * q.abs_normal.y);
        // An unused slot (negative extent) never passes.
        let sep = gx.max(gy).max(gn);
        mask |= u32::from((sep <= reach) & (w.hx[k] >= 0.0)) << k;
    }
    mask
}

impl Hierarchy {
    /// The hierarchy over these boxes (obstacle `i` has box `boxes[i]`); `None` when empty.
    pub(crate) fn new(boxes: &[CBox]) -> Option<Self> {
        if boxes.is_empty() {
            return None;
        }
        let mut b = Binary {
            nodes: Vec::with_capacity(2 * boxes.len() / LEAF + 2),
            items: Vec::with_capacity(boxes.len()),
            item_boxes: Vec::with_capacity(boxes.len()),
        };
        let mut idx: Vec<u32> = (0..boxes.len() as u32).collect();
        b.nodes.push(Node {
            bx: boxes[0],
            first: 0,
            count: 0,
        });
        b.build(boxes, &mut idx, 0);
        let root = b.nodes[0];
        let mut wide = Vec::with_capacity(b.nodes.len() / 3 + 1);
        let root_leaf = if root.count > 0 {
            Some((root.first, root.count))
        } else {
            b.collapse(0, &mut wide);
            None
        };
        Some(Self {
            wide,
            root: root.bx,
            root_leaf,
            items: b.items,
            item_boxes: b.item_boxes,
        })
    }

    /// Calls `visit(o)` for every obstacle whose box is within `reach` of the segment (by the
    /// separating-axis bound) until it returns `true`; returns whether it did.
    #[inline]
    pub(crate) fn near_segment(
        &self,
        q: &Segment,
        reach: f64,
        mut visit: impl FnMut(usize) -> bool,
    ) -> bool {
        if q.separation(&self.root) > reach {
            return false;
        }
        if let Some((first, count)) = self.root_leaf {
            return self.leaf_near_segment(q, reach, first, count, &mut visit);
        }
        let mut stack = [0u32; STACK];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let w = &self.wide[stack[top] as usize];
            let mut mask = wide_mask(q, w, reach);
            while mask != 0 {
                let k = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                if w.count[k] > 0 {
                    if self.leaf_near_segment(q, reach, w.first[k], w.count[k], &mut visit) {
                        return true;
                    }
                } else {
                    stack[top] = w.first[k];
                    top += 1;
                }
            }
        }
        false
    }

    /// The items `first..first + count` of a leaf for [`near_segment`](Self::near_segment).
    #[inline(always)]
    fn leaf_near_segment(
        &self,
        q: &Segment,
        reach: f64,
        first: u32,
        count: u32,
        visit: &mut impl FnMut(usize) -> bool,
    ) -> bool {
        let f = first as usize;
        for k in f..f + count as usize {
            if q.separation(&self.item_boxes[k]) <= reach && visit(self.items[k] as usize) {
                return true;
            }
        }
        false
    }

    /// Every obstacle whose box comes within `radius` of `center` (`r2 = radius²`), appended to
    /// `out`.
    pub(crate) fn near_point(&self, center: Point2<f64>, r2: f64, out: &mut Vec<usize>) {
        if self.root.distance_squared(center) > r2 {
            return;
        }
        let mut leaf = |first: u32, count: u32| {
            let f = first as usize;
            for k in f..f + count as usize {
                if self.item_boxes[k].distance_squared(center) <= r2 {
                    out.push(self.items[k] as usize);
                }
            }
        };
        if let Some((first, count)) = self.root_leaf {
            leaf(first, count);
            return;
        }
        let mut stack = [0u32; STACK];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let w = &self.wide[stack[top] as usize];
            for k in 0..WIDE {
                if w.hx[k] < 0.0 {
                    continue;
                }
                let bx = CBox {
                    c: Point2::new(w.cx[k], w.cy[k]),
                    h: Vector2::new(w.hx[k], w.hy[k]),
                };
                if bx.distance_squared(center) > r2 {
                    continue;
                }
                if w.count[k] > 0 {
                    leaf(w.first[k], w.count[k]);
                } else {
                    stack[top] = w.first[k];
                    top += 1;
                }
            }
        }
    }

    /// The smallest `distance(o, best)` over every obstacle, nearest box first, skipping every
    /// box whose lower bound (`separation − slack`) is no better than the best so far.
    #[inline]
    pub(crate) fn nearest(
        &self,
        q: &Segment,
        slack: f64,
        mut distance: impl FnMut(usize, f64) -> f64,
    ) -> f64 {
        let lower = |b: &CBox| (q.separation(b) - slack).max(0.0);
        let mut best = f64::INFINITY;
        let mut leaf = |first: u32, count: u32, best: &mut f64| {
            let f = first as usize;
            for k in f..f + count as usize {
                if lower(&self.item_boxes[k]) < *best {
                    *best = best.min(distance(self.items[k] as usize, *best));
                }
            }
        };
        if let Some((first, count)) = self.root_leaf {
            leaf(first, count, &mut best);
            return best;
        }
        // (4-wide node, lower bound of its box), nearest on top.
        let mut stack = [(0u32, 0.0f64); STACK];
        let mut top = 1usize;
        stack[0] = (0, lower(&self.root));
        while top > 0 {
            top -= 1;
            let (node, bound) = stack[top];
            if bound >= best {
                continue;
            }
            let w = &self.wide[node as usize];
            // The children by increasing lower bound.
            let mut order = [(f64::INFINITY, 0usize); WIDE];
            for (k, o) in order.iter_mut().enumerate() {
                if w.hx[k] >= 0.0 {
                    let bx = CBox {
                        c: Point2::new(w.cx[k], w.cy[k]),
                        h: Vector2::new(w.hx[k], w.hy[k]),
                    };
                    *o = (lower(&bx), k);
                }
            }
            order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
            // Leaves now, nearest first; inner children pushed farthest first so the nearest
            // is walked next.
            for &(b, k) in &order {
                if b < best && w.count[k] > 0 {
                    leaf(w.first[k], w.count[k], &mut best);
                }
            }
            for &(b, k) in order.iter().rev() {
                if b < best && w.count[k] == 0 {
                    stack[top] = (w.first[k], b);
                    top += 1;
                }
            }
        }
        best
    }

    /// Box tests one segment query makes (inner slots and leaf items): for tests.
    #[cfg(test)]
    fn box_tests(&self, q: &Segment, reach: f64) -> usize {
        let mut tests = 1;
        if q.separation(&self.root) > reach {
            return tests;
        }
        if let Some((_, count)) = self.root_leaf {
            return tests + count as usize;
        }
        let mut stack = vec![0u32];
        while let Some(node) = stack.pop() {
            let w = &self.wide[node as usize];
            tests += WIDE;
            let mut mask = wide_mask(q, w, reach);
            while mask != 0 {
                let k = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                if w.count[k] > 0 {
                    tests += w.count[k] as usize;
                } else {
                    stack.push(w.first[k]);
                }
            }
        }
        tests
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A link of 0.5 m among 10 000 tiny discs tests a few hundred boxes, not thousands: the
    /// cost grows with what is near the link.
    #[test]
    fn segment_queries_test_few_boxes() {
        let n = 10_000;
        let r = 0.5 / n as f64;
        let mut s = 12345u64;
        let mut rnd = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let boxes: Vec<CBox> = (0..n)
            .map(|_| {
                let rho = (0.0025 + 0.9975 * rnd()).sqrt();
                let a = std::f64::consts::TAU * rnd();
                let c = Point2::new(rho * a.cos(), rho * a.sin());
                CBox {
                    c,
                    h: Vector2::new(r, r),
                }
            })
            .collect();
        let h = Hierarchy::new(&boxes).expect("boxes");
        let (mut tests, mut queries) = (0usize, 0usize);
        for _ in 0..1000 {
            let (t1, t2) = (std::f64::consts::TAU * rnd(), std::f64::consts::TAU * rnd());
            let e = Point2::new(0.5 * t1.cos(), 0.5 * t1.sin());
            let f = e + Vector2::new(0.5 * t2.cos(), 0.5 * t2.sin());
            for (a, b) in [(Point2::origin(), e), (e, f)] {
                tests += h.box_tests(&Segment::new(a, b), 1e-9);
                queries += 1;
            }
        }
        let per_query = tests as f64 / queries as f64;
        assert!(per_query < 300.0, "{per_query} box tests per query");
        assert!(h.wide.len() < n / 4, "{} nodes", h.wide.len());
    }
}
