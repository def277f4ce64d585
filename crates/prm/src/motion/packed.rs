//! Several discrete edges' rakes packed into shared lane groups.
//!
//! One edge's rake ([`MotionValidator::rake`]) hands each round of its interior points to
//! [`collides_batch`](cspace_collision::CollisionChecker::collides_batch) on its own. A
//! roadmap's edges are short (on the seed problem at OMPL's step, 1.6 interior points per edge
//! on average), so most rounds fill one or two of a lane group's [`cspace_collision::LANES`]
//! lanes, and the call's set-up is paid per edge. Here a list of edges is checked together,
//! round by round: the first rounds of every edge side by side in one batch (edge `i`'s points
//! in some lanes, edge `j`'s in the next), then the next rounds of the edges still free, and so
//! on.
//!
//! Every edge checks exactly the points of its own rake, round for round (the same
//! configurations, computed by the same operations, so the same verdicts: `collides_batch`
//! answers `collides` bit for bit whatever lane a configuration lands in), and stops after its
//! first round with a collision, as the rake does. So each edge's verdict and the collision
//! checks counted for it are those of [`MotionValidator::motion_valid_between`]; only the
//! number of batches differs (one per round of the list, not per round of each edge).

use super::{
    CACHED_ORDERS, MotionValidator, ORDERS, RAKE, Steps, bisection_order, steps_of_length,
};
use crate::EdgeMode;
use crate::space::Source;
use cspace_arm::JointSpace;
use std::collections::VecDeque;

/// An edge of more than one round whose rake is under way.
#[derive(Clone, Copy)]
struct Pending {
    /// Its position in the caller's list.
    edge: usize,
    /// Where its start and difference (`2 · dim` numbers) are in [`Packing::ends`].
    ends: usize,
    /// Its interior points in bisection order (the shared cache's).
    order: &'static [u32],
    /// `1 / steps`.
    inv: f64,
    /// Where its points of the round start in the round's batch (partial rounds counted
    /// from the end of the whole ones).
    start: u32,
}

impl Pending {
    /// Its points of the round from `from` (a multiple of [`RAKE`]) on.
    #[inline]
    fn round(&self, from: usize) -> &'static [u32] {
        let order = self.order;
        &order[from.min(order.len())..(from + RAKE).min(order.len())]
    }

    /// Whether its round from `from` on is a whole one.
    #[inline]
    fn whole(&self, from: usize) -> bool {
        self.order.len() >= from + RAKE
    }
}

/// Marks a first round's start as counted from the end of the whole rounds.
const PARTIAL: u32 = 1 << 31;

/// The scratch of a packed check, kept by the validator between calls (every buffer only
/// grows and is written over, never cleared: a list's set-up costs no zeroing and, after the
/// first lists, no allocation).
#[derive(Default)]
pub(super) struct Packing {
    /// The edges of more than one round under way.
    pending: Vec<Pending>,
    /// The start and difference of each edge of more than one round, one after the other.
    ends: Vec<f64>,
    /// Where each edge's first round starts in the batch (`PARTIAL` set: counted from the
    /// end of the whole rounds), in list order.
    first: Vec<u32>,
    /// How many points each edge's first round has (`0` for an edge decided without one:
    /// skipped, refused, ends only, or checked by its own rake).
    points: Vec<u8>,
    /// One round's configurations (row-major): the whole rounds', then (copied from `tail`)
    /// the partial ones'.
    qs: Vec<f64>,
    tail: Vec<f64>,
    /// Their verdicts, with [`RAKE`] more slots, so that an edge's verdicts of a round are
    /// read as one word.
    hits: Vec<bool>,
}

/// Writes the configurations `a + (k · inv)·delta` of `points` (`k` of `points`) into `qs` from
/// row `at` on (rows of `a.len()` numbers; `qs` long enough): the rake's operations, so the
/// rake's configurations to the last bit. Inlined into [`MotionValidator::packed_rounds`],
/// whose copies per joint count know `a.len()`, so that each row is a few unrolled steps.
#[inline(always)]
fn put_points(qs: &mut [f64], at: u32, a: &[f64], delta: &[f64], points: &[u32], inv: f64) {
    let d = a.len();
    let (from, to) = (at as usize * d, (at as usize + points.len()) * d);
    let Some(rows) = qs.get_mut(from..to) else {
        return;
    };
    macro_rules! by_joints {
        ($($n:literal)*) => {
            match d {
                $($n => put_rows::<$n>(rows, a, delta, points, inv),)*
                _ => {
                    for (q, &mid) in rows.chunks_exact_mut(d).zip(points) {
                        let t = mid as f64 * inv;
                        for ((q, &x), &dx) in q.iter_mut().zip(a).zip(delta) {
                            *q = x + t * dx;
                        }
                    }
                }
            }
        };
    }
    by_joints!(1 2 3 4 5 6 7 8);
}

/// [`put_points`]'s rows of `D` joints: the start and difference copied out first (no row can
/// overlap them, so they stay in registers), each row `D` unrolled steps.
#[inline(always)]
fn put_rows<const D: usize>(rows: &mut [f64], a: &[f64], delta: &[f64], points: &[u32], inv: f64) {
    let (Ok(&a), Ok(&delta)) = (<&[f64; D]>::try_from(a), <&[f64; D]>::try_from(delta)) else {
        return;
    };
    for (q, &mid) in rows.chunks_exact_mut(D).zip(points) {
        let t = mid as f64 * inv;
        for j in 0..D {
            q[j] = a[j] + t * delta[j];
        }
    }
}

/// The masks of the first `p` verdict bytes of a word (`p` of `0..=RAKE`).
const MASKS: [u64; RAKE + 1] = {
    let mut m = [0u64; RAKE + 1];
    let mut p = 1;
    while p <= RAKE {
        m[p] = u64::MAX >> (64 - 8 * p);
        p += 1;
    }
    m
};

/// Whether any of the `points` (0 to [`RAKE`]) verdicts of `hits` from `start` on is a
/// collision: one unaligned word of the verdict bytes (each 0 or 1) masked to them, without
/// a branch per point (`hits` has [`RAKE`] slots past the round's rows).
#[inline(always)]
fn any_hit(hits: &[bool], start: usize, points: usize) -> bool {
    const _: () = assert!(RAKE == 8, "the verdicts of a round are read as one u64");
    let Some(Ok(bytes)) = hits.get(start..start + RAKE).map(<[bool; RAKE]>::try_from) else {
        return hits[start.min(hits.len())..]
            .iter()
            .take(points)
            .any(|&h| h);
    };
    u64::from_le_bytes(bytes.map(u8::from)) & MASKS[points.min(RAKE)] != 0
}

/// `$body` with `$D` the constant `$d` (`1..=8`; `0` beyond: the helpers then take the
/// slices' own length), so that each copy's loops over the joints unroll.
macro_rules! by_joints {
    ($d:expr, $D:ident => $body:expr) => {
        match $d {
            1 => {
                const $D: usize = 1;
                $body
            }
            2 => {
                const $D: usize = 2;
                $body
            }
            3 => {
                const $D: usize = 3;
                $body
            }
            4 => {
                const $D: usize = 4;
                $body
            }
            5 => {
                const $D: usize = 5;
                $body
            }
            6 => {
                const $D: usize = 6;
                $body
            }
            7 => {
                const $D: usize = 7;
                $body
            }
            8 => {
                const $D: usize = 8;
                $body
            }
            _ => {
                const $D: usize = 0;
                $body
            }
        }
    };
}

/// The short-way difference from `a` to `b` into `delta` (see [`difference`]) and its norm,
/// for `D` joints (`0`: any number).
#[inline(always)]
fn difference_and_norm<const D: usize>(
    space: &JointSpace,
    torus: bool,
    a: &[f64],
    b: &[f64],
    delta: &mut [f64],
) -> f64 {
    match (
        <&[f64; D]>::try_from(a),
        <&[f64; D]>::try_from(b),
        <&mut [f64; D]>::try_from(&mut *delta),
    ) {
        (Ok(a), Ok(b), Ok(delta)) if D > 0 => {
            difference(space, torus, a, b, delta);
            delta.iter().map(|x| x * x).sum::<f64>().sqrt()
        }
        _ => {
            difference(space, torus, a, b, delta);
            delta.iter().map(|x| x * x).sum::<f64>().sqrt()
        }
    }
}

/// The interior points `a + (k · inv)·delta`, `k` of `1..n`, into `rows` in step order, for
/// `D` joints (`0`: any number): the rake's operations, so its configurations to the bit.
#[inline(always)]
fn put_steps<const D: usize>(rows: &mut [f64], a: &[f64], delta: &[f64], n: u32, inv: f64) {
    match (<&[f64; D]>::try_from(a), <&[f64; D]>::try_from(delta)) {
        (Ok(&a), Ok(&delta)) if D > 0 => {
            for (k, q) in (1..n).zip(rows.chunks_exact_mut(D)) {
                let t = k as f64 * inv;
                for j in 0..D {
                    q[j] = a[j] + t * delta[j];
                }
            }
        }
        _ => {
            for (k, q) in (1..n).zip(rows.chunks_exact_mut(a.len().max(1))) {
                let t = k as f64 * inv;
                for ((q, &x), &dx) in q.iter_mut().zip(a).zip(delta) {
                    *q = x + t * dx;
                }
            }
        }
    }
}

impl MotionValidator<'_> {
    /// Whether [`Self::motions_valid_packed`] packs edges: discrete mode over a checker with a
    /// batch path (otherwise it checks them one at a time).
    pub(crate) fn packs(&self) -> bool {
        self.rake
            && matches!(self.mode, EdgeMode::Discrete { .. })
            && matches!(self.source, Source::Checker(_))
    }

    /// `ok[i]` = whether configuration `i` of `qs` (rows of [`dim`](Self::dim) numbers) is
    /// valid, `checks[i]` the collision checks spent on it: in order, the answers and counts
    /// of [`valid_with_clearances`](Self::valid_with_clearances) (the certified clearances of
    /// row `i` into `clear`'s row `i`; pass an empty `clear` for none). A validator that [`packs`](Self::packs) checks the
    /// rows in one [`collides_batch`](cspace_collision::CollisionChecker::collides_batch)
    /// (which answers `collides` bit for bit), the termination condition checked for each
    /// before the batch: the rows from the one it stops at on are invalid, with no checks.
    pub(crate) fn valid_many(
        &mut self,
        qs: &[f64],
        ok: &mut [bool],
        checks: &mut [u64],
        clear: &mut [f64],
    ) {
        let d = self.dim.max(1);
        let Source::Checker(checker) = self.source else {
            return self.valid_one_by_one(qs, ok, checks, clear);
        };
        if !self.packs() {
            return self.valid_one_by_one(qs, ok, checks, clear);
        }
        let mut went_on = 0;
        for (ok, checks) in ok.iter_mut().zip(checks.iter_mut()) {
            let on = self.go_on();
            *ok = on;
            *checks = u64::from(on);
            went_on += usize::from(on);
        }
        if went_on == 0 {
            return;
        }
        let mut hits = std::mem::take(&mut self.packing.hits);
        if hits.len() < went_on {
            hits.resize(went_on, false);
        }
        checker.collides_batch(&qs[..went_on * d], &mut hits[..went_on]);
        self.checks += went_on as u64;
        self.batches += 1;
        for (ok, &hit) in ok.iter_mut().zip(&hits[..went_on]) {
            *ok = !hit;
        }
        self.packing.hits = hits;
    }

    /// [`Self::valid_many`] one row at a time.
    fn valid_one_by_one(
        &mut self,
        qs: &[f64],
        ok: &mut [bool],
        checks: &mut [u64],
        clear: &mut [f64],
    ) {
        let d = self.dim.max(1);
        // A caller that wants no clearances passes none: they go to scratch.
        let mut scratch = Vec::new();
        if clear.len() < qs.len() {
            scratch.resize(d, f64::NAN);
        }
        for (r, ((q, ok), ch)) in qs
            .chunks_exact(d)
            .zip(ok.iter_mut())
            .zip(checks.iter_mut())
            .enumerate()
        {
            let c = match clear.get_mut(r * d..(r + 1) * d) {
                Some(c) => c,
                None => &mut scratch[..],
            };
            let before = self.checks;
            *ok = self.valid_with_clearances(q, c);
            *ch = self.checks - before;
        }
    }

    /// `ok[e]` = whether edge `e` of `edges` (`(a, b)`, both ends valid) is valid in
    /// discrete mode: for every edge the answer of
    /// [`motion_valid_between`](Self::motion_valid_between), the same points checked and the
    /// same checks counted, its rounds packed with the other edges' into shared lane groups
    /// (see the module's docs). Over a validator that does not [`pack`](Self::packs), the edges
    /// go one at a time through `motion_valid_between`.
    ///
    /// The termination condition is checked once per edge (one iteration each, as
    /// `motion_valid_between` counts it), all of them before the first batch: the edges
    /// from the one it stops at on are invalid. A deadline is therefore noticed after at most
    /// one list's batches (a roadmap's task of 32 edges); a condition without a deadline or an
    /// iteration cap reads its cancel flag once per list.
    ///
    /// The length of every edge found valid goes into `lengths[e]` (when `lengths` is that
    /// long; pass `&mut []` for none): its joint-space distance
    /// [`JointSpace::distance`](cspace_arm::JointSpace::distance) to the last bit (the norm
    /// of the short-way difference its step count comes from), a roadmap's edge cost without a
    /// second pass over the ends. The lengths of invalid edges are unspecified.
    pub(crate) fn motions_valid_packed<'q>(
        &mut self,
        edges: impl IntoIterator<Item = (&'q [f64], &'q [f64]), IntoIter: ExactSizeIterator>,
        ok: &mut [bool],
        lengths: &mut [f64],
    ) {
        let (EdgeMode::Discrete { resolution }, true, Source::Checker(checker)) =
            (self.mode, self.packs(), self.source)
        else {
            for (e, ((a, b), ok)) in edges.into_iter().zip(ok.iter_mut()).enumerate() {
                *ok = self.motion_valid_between(a, &[], b, &[]);
                if *ok && let Some(l) = lengths.get_mut(e) {
                    *l = self.space.distance(a, b);
                }
            }
            return;
        };
        // The rounds compiled once per joint count up to eight, so that the joints' loops
        // (differences, step counts, rows) unroll; the count chosen once per list.
        macro_rules! by_joints {
            ($($n:literal)*) => {
                match self.dim {
                    $($n => self.packed_rounds(checker, resolution, $n, edges, ok, lengths),)*
                    d => self.packed_rounds(checker, resolution, d, edges, ok, lengths),
                }
            };
        }
        by_joints!(1 2 3 4 5 6 7 8);
    }

    /// How many of the next `m` edges may be checked, all asked at once (as `m` calls of
    /// `go_on` until the first `false` answer and count).
    #[inline]
    fn go_on_many(&mut self, m: usize) -> usize {
        if self.stopped.is_some() {
            return 0;
        }
        let Some(termination) = &self.termination else {
            return m;
        };
        let (go, stop) = termination.check_many(m);
        if stop.is_some() {
            self.stopped = stop;
        }
        go
    }

    /// The packed rounds of [`Self::motions_valid_packed`] for arms of `d`
    /// joints (inlined with `d` a constant by its callers).
    ///
    /// One pass over the list sets up every edge (its difference, length and step count) and
    /// writes its first round: an edge of up to [`RAKE`] interior points has them all in its
    /// first round, so they go in step order (the round's verdict is whether any of them
    /// collides, whatever their lanes); a longer one's first [`RAKE`] in bisection order.
    /// Whole rounds go straight into the batch, partial ones after them (through `tail`).
    /// Then one word of verdicts per edge decides its first round, and the edges of more
    /// rounds go on, round after round.
    #[inline(always)]
    fn packed_rounds<'q>(
        &mut self,
        checker: &dyn cspace_collision::CollisionChecker,
        resolution: f64,
        d: usize,
        edges: impl IntoIterator<Item = (&'q [f64], &'q [f64]), IntoIter: ExactSizeIterator>,
        ok: &mut [bool],
        lengths: &mut [f64],
    ) {
        let edges = edges.into_iter();
        // The buffers taken one by one (moving the whole packing costs a copy of it).
        let mut pending = std::mem::take(&mut self.packing.pending);
        let mut ends = std::mem::take(&mut self.packing.ends);
        let mut first = std::mem::take(&mut self.packing.first);
        let mut points = std::mem::take(&mut self.packing.points);
        let mut qs = std::mem::take(&mut self.packing.qs);
        let mut tail = std::mem::take(&mut self.packing.tail);
        let mut hits = std::mem::take(&mut self.packing.hits);
        pending.clear();
        ends.clear();
        let list = ok.len().min(edges.len());
        // Room for every edge's first round either way, so that writing one checks nothing.
        let room = list * RAKE * d;
        for buffer in [&mut qs, &mut tail] {
            if buffer.len() < room {
                buffer.resize(room, 0.0);
            }
        }
        if first.len() < list {
            first.resize(list, 0);
            points.resize(list, 0);
        }
        let go = self.go_on_many(list);
        let torus = self.space.is_torus();
        // The edge's difference, in a slice of `d` numbers known outside the loop (the
        // validator's own is put back at the end; an edge with its own rake gets it there).
        let mut scratch = std::mem::take(&mut self.delta);
        let delta = &mut scratch[..d];
        // Rows of the whole first rounds and of the partial ones.
        let (mut whole, mut partial) = (0usize, 0usize);
        let mut listed = 0;
        for (e, ((a, b), ok)) in edges.zip(ok.iter_mut()).enumerate() {
            listed = e + 1;
            points[e] = 0;
            if e >= go {
                *ok = false;
                continue;
            }
            let (a, b) = (&a[..d], &b[..d]);
            let length =
                by_joints!(d, D => difference_and_norm::<D>(&self.space, torus, a, b, delta));
            if let Some(l) = lengths.get_mut(e) {
                *l = length;
            }
            *ok = match steps_of_length(length, resolution) {
                Steps::Refused => false,
                Steps::EndsOnly => true,
                Steps::Interior(n) if n as usize <= RAKE + 1 => {
                    // All its interior points in this round, in step order.
                    let inv = 1.0 / n as f64;
                    let count = n as usize - 1;
                    let rows = if count == RAKE {
                        first[e] = whole as u32;
                        whole += RAKE;
                        &mut qs[(whole - RAKE) * d..whole * d]
                    } else {
                        first[e] = partial as u32 | PARTIAL;
                        partial += count;
                        &mut tail[(partial - count) * d..partial * d]
                    };
                    points[e] = count as u8;
                    by_joints!(d, D => put_steps::<D>(rows, a, delta, n, inv));
                    // Until its round collides.
                    true
                }
                Steps::Interior(n) if (n as usize) < CACHED_ORDERS => {
                    // A whole first round in bisection order, more rounds after it.
                    let order = cached_order(n);
                    let inv = 1.0 / n as f64;
                    first[e] = whole as u32;
                    points[e] = RAKE as u8;
                    put_points(&mut qs, whole as u32, a, delta, &order[..RAKE], inv);
                    pending.push(Pending {
                        edge: e,
                        ends: ends.len(),
                        order,
                        inv,
                        start: whole as u32,
                    });
                    ends.extend_from_slice(a);
                    ends.extend_from_slice(delta);
                    whole += RAKE;
                    true
                }
                // Longer edges (a thousand steps and more) are rare: their own rake.
                Steps::Interior(n) => {
                    let mut own = std::mem::take(&mut self.delta);
                    own.clear();
                    own.extend_from_slice(delta);
                    self.delta = own;
                    self.with_order(n, |v, order| v.rake(checker, a, 1.0 / n as f64, order))
                }
            };
        }
        self.delta = scratch;
        let count = whole + partial;
        if count > 0 {
            qs[whole * d..count * d].copy_from_slice(&tail[..partial * d]);
            if hits.len() < count + RAKE {
                hits.resize(count + RAKE, false);
            }
            checker.collides_batch(&qs[..count * d], &mut hits[..count]);
            self.checks += count as u64;
            self.batches += 1;
            // Every edge's first round at once (an edge without one has no points).
            for ((ok, &at), &n) in ok[..listed].iter_mut().zip(&first).zip(&points) {
                let base = if at & PARTIAL != 0 { whole } else { 0 };
                *ok &= !any_hit(&hits, base + (at & !PARTIAL) as usize, n as usize);
            }
            // The edges of more rounds that are still free go on.
            pending.retain(|p| ok[p.edge] && p.order.len() > RAKE);
        }
        let mut from = RAKE;
        while !pending.is_empty() {
            let mut counts = [0u32; 2];
            for edge in &mut pending {
                let (a, delta) = ends[edge.ends..edge.ends + 2 * d].split_at(d);
                let (batch, rows) = if edge.whole(from) {
                    (&mut qs, &mut counts[0])
                } else {
                    (&mut tail, &mut counts[1])
                };
                let points = edge.round(from);
                edge.start = *rows;
                *rows += points.len() as u32;
                put_points(batch, edge.start, a, delta, points, edge.inv);
            }
            let whole = counts[0];
            let count = (counts[0] + counts[1]) as usize;
            let (w, n) = (whole as usize * d, count * d);
            qs[w..n].copy_from_slice(&tail[..n - w]);
            if hits.len() < count + RAKE {
                hits.resize(count + RAKE, false);
            }
            checker.collides_batch(&qs[..n], &mut hits[..count]);
            self.checks += count as u64;
            self.batches += 1;
            // The edges hit in this round are invalid; the free ones with points left go on.
            let mut kept = 0;
            for slot in 0..pending.len() {
                let edge = pending[slot];
                let start = if edge.whole(from) {
                    edge.start
                } else {
                    whole + edge.start
                } as usize;
                if any_hit(&hits, start, edge.round(from).len()) {
                    ok[edge.edge] = false;
                } else if edge.order.len() > from + RAKE {
                    pending[kept] = edge;
                    kept += 1;
                }
            }
            pending.truncate(kept);
            from += RAKE;
        }
        self.packing.pending = pending;
        self.packing.ends = ends;
        self.packing.first = first;
        self.packing.points = points;
        self.packing.qs = qs;
        self.packing.tail = tail;
        self.packing.hits = hits;
    }
}

/// The short-way difference from `a` to `b` into `out`: [`JointSpace::difference_into`]'s
/// operations (`torus` = [`JointSpace::is_torus`]; the wrap to the bit, without its
/// branches), inlined into the packed rounds.
#[inline(always)]
fn difference(space: &JointSpace, torus: bool, a: &[f64], b: &[f64], out: &mut [f64]) {
    if torus {
        for ((o, &x), &y) in out.iter_mut().zip(a).zip(b) {
            *o = crate::space::wrap_angle_unbranched(y - x);
        }
    } else {
        for (((o, j), &x), &y) in out.iter_mut().zip(space.joints()).zip(a).zip(b) {
            *o = j.difference(x, y);
        }
    }
}

/// The bisection order of an edge of `n < CACHED_ORDERS` steps, from the shared cache.
#[inline(always)]
fn cached_order(n: u32) -> &'static [u32] {
    match ORDERS.get(n as usize) {
        Some(cached) => cached.get_or_init(|| {
            let mut order = Vec::new();
            bisection_order(n, &mut VecDeque::new(), &mut order);
            order.into_boxed_slice()
        }),
        None => &[],
    }
}

#[cfg(test)]
mod tests {
    //! Packed checks against one edge at a time: the same verdict for every edge, the same
    //! checks counted, on random, short and near-contact edges of the seed and clutter7 worlds.
    use super::*;
    use crate::Termination;
    use crate::motion::steps;
    use crate::tests::{clutter7_world, seed_world};
    use cspace_arm::AngleConvention;
    use cspace_collision::{CircleTree, CollisionChecker, Exact, World};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The free end of a bracket between free `a` and colliding `b` bisected 60 times: within
    /// about 1e-15 rad of contact.
    fn near_contact(c: &dyn CollisionChecker, mut a: Vec<f64>, mut b: Vec<f64>) -> Vec<f64> {
        for _ in 0..60 {
            let m: Vec<f64> = a.iter().zip(&b).map(|(x, y)| 0.5 * (x + y)).collect();
            if c.collides(&m) {
                b = m;
            } else {
                a = m;
            }
        }
        a
    }

    /// `count` edges between free configurations of `c`'s world: a quarter between random
    /// ones, a quarter short (within ±`short` per joint), a quarter from a configuration
    /// within ~1e-15 rad of contact, and a quarter whose middle is such a configuration (the
    /// interior point at `t = 1/2` of an even step count is within rounding of it).
    fn edges(
        c: &dyn CollisionChecker,
        rng: &mut ChaCha8Rng,
        count: usize,
        short: f64,
    ) -> Vec<(Vec<f64>, Vec<f64>)> {
        let space = c.world().arm().joint_space();
        let free = |rng: &mut ChaCha8Rng| loop {
            let q = space.sample(rng);
            if !c.collides(&q) {
                return q;
            }
        };
        let hit = |rng: &mut ChaCha8Rng| loop {
            let q = space.sample(rng);
            if c.collides(&q) {
                return q;
            }
        };
        let near = |q: &[f64], rng: &mut ChaCha8Rng| -> Vec<f64> {
            q.iter()
                .map(|x| x + rng.random_range(-short..short))
                .collect()
        };
        let mut out = Vec::new();
        while out.len() < count {
            let (a, b) = match out.len() % 4 {
                0 => (free(rng), free(rng)),
                1 => {
                    let a = free(rng);
                    let b = near(&a, rng);
                    (a, b)
                }
                2 => {
                    let a = near_contact(c, free(rng), hit(rng));
                    let b = near(&a, rng);
                    (a, b)
                }
                _ => {
                    let m = near_contact(c, free(rng), hit(rng));
                    let u: Vec<f64> = near(&vec![0.0; m.len()], rng);
                    let a: Vec<f64> = m.iter().zip(&u).map(|(x, d)| x - d).collect();
                    let b: Vec<f64> = m.iter().zip(&u).map(|(x, d)| x + d).collect();
                    (a, b)
                }
            };
            if !c.collides(&a) && !c.collides(&b) {
                out.push((a, b));
            }
        }
        out
    }

    /// Packed checks of `edges` in lists of random lengths against `motion_valid_between` of
    /// a second validator, edge by edge: (valid, invalid, multi-round) edges seen.
    fn agree(
        c: &dyn CollisionChecker,
        resolution: f64,
        edges: &[(Vec<f64>, Vec<f64>)],
        rng: &mut ChaCha8Rng,
    ) -> (usize, usize, usize) {
        let mode = EdgeMode::Discrete { resolution };
        let mut packed = MotionValidator::new(c, mode).expect("validator");
        let mut one = MotionValidator::new(c, mode).expect("validator");
        assert!(packed.packs(), "{}", c.name());
        let (mut valid, mut invalid, mut long) = (0, 0, 0);
        let mut rest = edges;
        while !rest.is_empty() {
            let take = rng.random_range(1..=70).min(rest.len());
            let (list, tail) = rest.split_at(take);
            rest = tail;
            let mut ok = vec![false; list.len()];
            let mut lengths = vec![f64::NAN; list.len()];
            let before = packed.checks();
            let pairs = list.iter().map(|(a, b)| (&a[..], &b[..]));
            packed.motions_valid_packed(pairs, &mut ok, &mut lengths);
            let one_before = one.checks();
            let space = c.world().arm().joint_space();
            for (((a, b), &got), &length) in list.iter().zip(&ok).zip(&lengths) {
                let want = one.motion_valid_between(a, &[], b, &[]);
                assert_eq!(got, want, "{} at {resolution}: {a:?} → {b:?}", c.name());
                // A valid edge's length: its distance, to the last bit.
                if want {
                    assert_eq!(length.to_bits(), space.distance(a, b).to_bits());
                }
                valid += usize::from(want);
                invalid += usize::from(!want);
                let n = (c.world().arm().joint_space().distance(a, b) / resolution).ceil();
                long += usize::from(n > (RAKE + 1) as f64);
            }
            assert_eq!(packed.checks() - before, one.checks() - one_before);
        }
        assert!(
            packed.batches() < one.batches(),
            "{} at {resolution}",
            c.name()
        );
        (valid, invalid, long)
    }

    #[test]
    fn packed_checks_give_every_edge_its_own_verdict_and_checks() {
        let mut rng = ChaCha8Rng::seed_from_u64(22);
        let worlds: [(World, f64, f64); 4] = [
            (seed_world(AngleConvention::Absolute, 0.0), 0.0444, 0.15),
            (seed_world(AngleConvention::Relative, 0.02), 0.0444, 0.15),
            // Long edges of up to 2000 steps (past the cached orders, their own rake).
            (seed_world(AngleConvention::Absolute, 0.0), 0.002, 0.15),
            (clutter7_world(), 0.0831, 0.12),
        ];
        for (world, resolution, short) in worlds {
            let exact = Exact::new(world.clone());
            let tree = CircleTree::new(world, 4).expect("depth 4");
            for c in [&exact as &dyn CollisionChecker, &tree] {
                let edges = edges(c, &mut rng, 800, short);
                let (valid, invalid, long) = agree(c, resolution, &edges, &mut rng);
                assert!(
                    valid > 100 && invalid > 100 && long > 50,
                    "{} at {resolution}: {valid} valid, {invalid} invalid, {long} of many rounds",
                    c.name()
                );
            }
        }
    }

    /// The verdicts of `edges` packed by `v` (every one written: they start out `true`), and
    /// one at a time by `w`.
    fn packed_and_one_by_one(
        v: &mut MotionValidator<'_>,
        w: &mut MotionValidator<'_>,
        edges: &[(Vec<f64>, Vec<f64>)],
    ) -> (Vec<bool>, Vec<bool>) {
        let mut ok = vec![true; edges.len()];
        let mut lengths = vec![f64::NAN; edges.len()];
        v.motions_valid_packed(
            edges.iter().map(|(a, b)| (&a[..], &b[..])),
            &mut ok,
            &mut lengths,
        );
        let want: Vec<bool> = edges
            .iter()
            .map(|(a, b)| w.motion_valid_between(a, &[], b, &[]))
            .collect();
        // Every edge found valid has its length, the distance to the last bit.
        for (((a, b), &valid), length) in edges.iter().zip(&ok).zip(lengths) {
            if valid {
                assert_eq!(length.to_bits(), v.space().distance(a, b).to_bits());
            }
        }
        (ok, want)
    }

    /// `valid_many` of random configurations (near-contact ones among them) against
    /// `valid_with_clearances` one at a time: the same verdicts and checks, batched when the
    /// validator packs, one by one when not, and stopped at the same row.
    #[test]
    fn many_configurations_get_the_verdicts_and_checks_of_one_at_a_time() {
        let mut rng = ChaCha8Rng::seed_from_u64(31);
        let mode = EdgeMode::Discrete { resolution: 0.05 };
        let selfish = seed_world(AngleConvention::Relative, 0.0).with_self_collision(true);
        for (world, packs) in [
            (seed_world(AngleConvention::Relative, 0.0), true),
            (clutter7_world(), true),
            (selfish, false),
        ] {
            let exact = Exact::new(world.clone());
            let tree = CircleTree::new(world, 4).expect("depth 4");
            for c in [&exact as &dyn CollisionChecker, &tree] {
                let space = c.world().arm().joint_space();
                let d = space.dim();
                let mut qs = Vec::new();
                for i in 0..200 {
                    let q = space.sample(&mut rng);
                    if i % 4 == 0 {
                        let hit = loop {
                            let h = space.sample(&mut rng);
                            if c.collides(&h) {
                                break h;
                            }
                        };
                        if !c.collides(&q) {
                            qs.extend(near_contact(c, q, hit));
                            continue;
                        }
                    }
                    qs.extend(q);
                }
                let n = qs.len() / d;
                for limit in [None, Some(57)] {
                    let make = || {
                        let v = MotionValidator::new(c, mode).expect("validator");
                        match limit {
                            Some(m) => {
                                v.with_termination(Termination::never().with_max_iterations(m))
                            }
                            None => v,
                        }
                    };
                    let (mut v, mut w) = (make(), make());
                    assert_eq!(v.packs(), packs, "{}", c.name());
                    let (mut ok, mut checks) = (vec![true; n], vec![9; n]);
                    let mut clear = vec![f64::NAN; n * d];
                    v.valid_many(&qs, &mut ok, &mut checks, &mut clear);
                    let mut scratch = vec![f64::NAN; d];
                    for (i, q) in qs.chunks_exact(d).enumerate() {
                        let before = w.checks();
                        let want = w.valid_with_clearances(q, &mut scratch);
                        assert_eq!(ok[i], want, "{} row {i}", c.name());
                        assert_eq!(checks[i], w.checks() - before, "{} row {i}", c.name());
                    }
                    assert_eq!(v.checks(), w.checks());
                    assert_eq!(v.stopped(), w.stopped());
                    assert!(ok.iter().any(|&x| x) && ok.iter().any(|&x| !x));
                    if packs {
                        assert_eq!(v.batches(), 1, "{}", c.name());
                    }
                }
            }
        }
    }

    /// The step count by truncation (`steps_of_length`, and `steps` through it) is the
    /// definition's, `⌈len / resolution⌉` by `cspace_arm::ceil` (under 2 ends only, past the
    /// bound or NaN refused), for every kind of length: zero, around one step and each whole
    /// number of steps, long, past the bound, infinite and NaN.
    #[test]
    fn the_step_count_by_truncation_is_the_ceiling_s() {
        let kind = |s: Steps| match s {
            Steps::EndsOnly => (0, 0),
            Steps::Refused => (1, 0),
            Steps::Interior(n) => (2, n),
        };
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let bound = (crate::motion::MAX_DISCRETE_STEPS + 1) as f64;
        let by_ceiling = |len: f64, resolution: f64| {
            let n = cspace_arm::ceil(len / resolution);
            if n < 2.0 {
                (0, 0)
            } else if n.is_nan() || n > bound {
                (1, 0)
            } else {
                (2, n as u32)
            }
        };
        for resolution in [0.0444, 0.0831, 0.001, 1.0 / 3.0, 1e-7] {
            let mut lengths = vec![0.0, f64::INFINITY, f64::NAN, f64::MIN_POSITIVE];
            for k in [
                1.0,
                2.0,
                3.0,
                8.0,
                9.0,
                10.0,
                1023.0,
                1024.0,
                bound,
                bound + 1.0,
            ] {
                let at = k * resolution;
                lengths.extend([at, at.next_up(), at.next_down()]);
            }
            lengths.extend((0..2000).map(|_| rng.random_range(0.0..12.0)));
            for len in lengths {
                for delta in [[len, 0.0], [len / 2f64.sqrt(), len / 2f64.sqrt()]] {
                    let norm = delta.iter().map(|x| x * x).sum::<f64>().sqrt();
                    let want = by_ceiling(norm, resolution);
                    assert_eq!(
                        kind(steps_of_length(norm, resolution)),
                        want,
                        "{delta:?} at {resolution}"
                    );
                    assert_eq!(
                        kind(steps(&delta, resolution)),
                        want,
                        "{delta:?} at {resolution}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_validator_that_cannot_pack_checks_one_edge_at_a_time() {
        // Self-collision: no batch path.
        let world = seed_world(AngleConvention::Relative, 0.0).with_self_collision(true);
        let exact = Exact::new(world);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let edges = edges(&exact, &mut rng, 200, 0.3);
        let mode = EdgeMode::Discrete { resolution: 0.0444 };
        let mut v = MotionValidator::new(&exact, mode).expect("validator");
        let mut w = MotionValidator::new(&exact, mode).expect("validator");
        assert!(!v.packs());
        let (ok, want) = packed_and_one_by_one(&mut v, &mut w, &edges);
        assert_eq!(ok, want);
        assert!(want.iter().any(|&x| x) && want.iter().any(|&x| !x));
        assert_eq!(v.checks(), w.checks());
    }

    #[test]
    fn the_termination_stops_a_packed_list_at_the_same_edge() {
        let exact = Exact::new(clutter7_world());
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let edges = edges(&exact, &mut rng, 32, 0.3);
        let mode = EdgeMode::Discrete { resolution: 0.0831 };
        let capped = || {
            MotionValidator::new(&exact, mode)
                .expect("validator")
                .with_termination(Termination::never().with_max_iterations(10))
        };
        let (mut v, mut w) = (capped(), capped());
        let (ok, want) = packed_and_one_by_one(&mut v, &mut w, &edges);
        assert_eq!(ok, want);
        assert!(ok[10..].iter().all(|&x| !x), "{ok:?}");
        assert_eq!(v.stopped(), Some(crate::Stop::Iterations));
        assert_eq!(v.checks(), w.checks());
    }
}
