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
}

/// The hierarchy; see the module docs.
#[derive(Clone, Debug)]
pub(crate) struct Hierarchy {
    nodes: Vec<Node>,
    /// Obstacle indices in leaf order.
    items: Vec<u32>,
    /// Their boxes, in the same order.
    item_boxes: Vec<CBox>,
}

/// Deepest stack a walk needs: the depth of a median-split tree over at most `u32::MAX` items.
const STACK: usize = 64;

impl Hierarchy {
    /// The hierarchy over these boxes (obstacle `i` has box `boxes[i]`); `None` when empty.
    pub(crate) fn new(boxes: &[CBox]) -> Option<Self> {
        if boxes.is_empty() {
            return None;
        }
        let mut h = Self {
            nodes: Vec::with_capacity(2 * boxes.len() / LEAF + 2),
            items: Vec::with_capacity(boxes.len()),
            item_boxes: Vec::with_capacity(boxes.len()),
        };
        let mut idx: Vec<u32> = (0..boxes.len() as u32).collect();
        h.nodes.push(Node {
            bx: boxes[0],
            first: 0,
            count: 0,
        });
        h.build(boxes, &mut idx, 0);
        Some(h)
    }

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

    /// Calls `visit(o)` for every obstacle whose box is within `reach` of the segment (by the
    /// separating-axis bound) until it returns `true`; returns whether it did.
    #[inline]
    pub(crate) fn near_segment(
        &self,
        q: &Segment,
        reach: f64,
        mut visit: impl FnMut(usize) -> bool,
    ) -> bool {
        if q.separation(&self.nodes[0].bx) > reach {
            return false;
        }
        let mut stack = [0u32; STACK];
        let mut top = 0usize;
        let mut node = 0usize;
        loop {
            let nd = self.nodes[node];
            if nd.count > 0 {
                let (f, n) = (nd.first as usize, nd.count as usize);
                for k in f..f + n {
                    if q.separation(&self.item_boxes[k]) <= reach && visit(self.items[k] as usize) {
                        return true;
                    }
                }
            } else {
                let l = nd.first as usize;
                let hl = q.separation(&self.nodes[l].bx) <= reach;
                let hr = q.separation(&self.nodes[l + 1].bx) <= reach;
                match (hl, hr) {
                    (true, true) => {
                        stack[top] = (l + 1) as u32;
                        top += 1;
                        node = l;
                        continue;
                    }
                    (true, false) => {
                        node = l;
                        continue;
                    }
                    (false, true) => {
                        node = l + 1;
                        continue;
                    }
                    (false, false) => {}
                }
            }
            if top == 0 {
                return false;
            }
            top -= 1;
            node = stack[top] as usize;
        }
    }

    /// Every obstacle whose box comes within `radius` of `center` (`r2 = radius²`), appended to
    /// `out`.
    pub(crate) fn near_point(&self, center: Point2<f64>, r2: f64, out: &mut Vec<usize>) {
        let mut stack = [0u32; STACK];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let nd = self.nodes[stack[top] as usize];
            if nd.bx.distance_squared(center) > r2 {
                continue;
            }
            if nd.count > 0 {
                let (f, n) = (nd.first as usize, nd.count as usize);
                for k in f..f + n {
                    if self.item_boxes[k].distance_squared(center) <= r2 {
                        out.push(self.items[k] as usize);
                    }
                }
            } else {
                stack[top] = nd.first;
                stack[top + 1] = nd.first + 1;
                top += 2;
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
        let mut stack = [(0u32, 0.0f64); STACK];
        let mut top = 1usize;
        stack[0] = (0, lower(&self.nodes[0].bx));
        while top > 0 {
            top -= 1;
            let (node, bound) = stack[top];
            if bound >= best {
                continue;
            }
            let nd = self.nodes[node as usize];
            if nd.count > 0 {
                let (f, n) = (nd.first as usize, nd.count as usize);
                for k in f..f + n {
                    if lower(&self.item_boxes[k]) < best {
                        best = best.min(distance(self.items[k] as usize, best));
                    }
                }
            } else {
                let l = nd.first;
                let bl = lower(&self.nodes[l as usize].bx);
                let br = lower(&self.nodes[l as usize + 1].bx);
                // The nearer child on top, so it is walked first.
                let (near, far) = if bl <= br {
                    ((l, bl), (l + 1, br))
                } else {
                    ((l + 1, br), (l, bl))
                };
                if far.1 < best {
                    stack[top] = far;
                    top += 1;
                }
                if near.1 < best {
                    stack[top] = near;
                    top += 1;
                }
            }
        }
        best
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
        let (mut inner, mut items, mut queries) = (0usize, 0usize, 0usize);
        for _ in 0..1000 {
            let (t1, t2) = (std::f64::consts::TAU * rnd(), std::f64::consts::TAU * rnd());
            let e = Point2::new(0.5 * t1.cos(), 0.5 * t1.sin());
            let f = e + Vector2::new(0.5 * t2.cos(), 0.5 * t2.sin());
            for (a, b) in [(Point2::origin(), e), (e, f)] {
                let q = Segment::new(a, b);
                queries += 1;
                let mut stack = vec![0usize];
                while let Some(nd) = stack.pop() {
                    let node = h.nodes[nd];
                    if q.separation(&node.bx) > 1e-9 {
                        continue;
                    }
                    if node.count > 0 {
                        items += node.count as usize;
                    } else {
                        inner += 2;
                        stack.push(node.first as usize);
                        stack.push(node.first as usize + 1);
                    }
                }
            }
        }
        let per_query = (inner + items) as f64 / queries as f64;
        assert!(per_query < 300.0, "{per_query} box tests per query");
        assert!(h.nodes.len() < n, "{} nodes", h.nodes.len());
    }
}
