//! The neighbour lists of every milestone and the candidate edges they give.

use crate::knn::Neighbours;
use crate::{KdTree, Termination};
use rayon::prelude::*;

/// Nodes per parallel neighbour-search task.
const TASK_NODES: usize = 64;

/// The `k` nearest other nodes of every node (`u32::MAX` where fewer exist), `k` per node, in
/// node order, with their squared distances: one all-nearest-neighbours search over the index
/// ([`KdTree::all_neighbours`], the lists of one exact search per node, bit for bit). Once `termination` is interrupted
/// (cancelled, or past its deadline) the tasks left do nothing and the lists are unfinished:
/// the caller asks the termination again and discards them.
pub(super) fn neighbour_lists(index: &KdTree, k: usize, termination: &Termination) -> Neighbours {
    index.all_neighbours(k, &|| termination.interrupted().is_some())
}

/// Every unordered pair of neighbours once, `(i, j)` from node `i`'s list, in node order then
/// list order: from the lower index, or from the higher one when the lower does not list it
/// (asked of the lower's last key, [`Neighbours::holds`], not by a scan of its list).
/// Listed in parallel, chunk by chunk of nodes, and joined in node order; as
/// [`neighbour_lists`], unfinished once `termination` is interrupted.
pub(super) fn candidate_pairs(
    lists: &Neighbours,
    n: usize,
    k: usize,
    termination: &Termination,
) -> Vec<(u32, u32)> {
    if k == 0 {
        return Vec::new();
    }
    let chunks: Vec<Vec<(u32, u32)>> = (0..n.div_ceil(TASK_NODES))
        .into_par_iter()
        .map(|c| {
            if termination.interrupted().is_some() {
                return Vec::new();
            }
            let mut pairs = Vec::with_capacity(TASK_NODES * k);
            let nodes = c * TASK_NODES..((c + 1) * TASK_NODES).min(n);
            let rows = nodes.start * k..nodes.end * k;
            let (ids, d2s) = (&lists.ids[rows.clone()], &lists.d2[rows]);
            for ((row, d2_row), i) in ids.chunks_exact(k).zip(d2s.chunks_exact(k)).zip(nodes) {
                for (&j, &d2) in row.iter().zip(d2_row) {
                    if j == u32::MAX {
                        continue;
                    }
                    let ju = j as usize;
                    if ju < i && lists.holds(ju, i as u32, d2) {
                        continue;
                    }
                    pairs.push((i as u32, j));
                }
            }
            pairs
        })
        .collect();
    let mut pairs = Vec::with_capacity(chunks.iter().map(Vec::len).sum());
    for c in chunks {
        pairs.extend_from_slice(&c);
    }
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;
    use cspace_arm::JointSpace;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// The pairs as first listed: every `(i, j)` of `i`'s list but those where `j < i` and
    /// `j`'s list holds `i`, found by a scan of it.
    fn by_scan(lists: &Neighbours, n: usize, k: usize) -> Vec<(u32, u32)> {
        let mut pairs = Vec::new();
        for i in 0..n {
            for &j in &lists.ids[i * k..(i + 1) * k] {
                let ju = j as usize;
                if j == u32::MAX
                    || (ju < i && lists.ids[ju * k..(ju + 1) * k].contains(&(i as u32)))
                {
                    continue;
                }
                pairs.push((i as u32, j));
            }
        }
        pairs
    }

    #[test]
    fn pairs_are_those_of_a_scan_of_the_lists() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for (d, n, k) in [
            (2, 3000, 10),
            (3, 700, 6),
            (7, 400, 9),
            (2, 6, 10),
            (4, 5, 4),
            (2, 120, 150),
            (2, 1, 0),
            (2, 40, 0),
        ] {
            let space = JointSpace::torus(d);
            let mut pts: Vec<Vec<f64>> = (0..n).map(|_| space.sample(&mut rng)).collect();
            // Repeated points: keys that tie on distance, across the k-th place too.
            if n > 100 {
                for i in 0..40 {
                    pts[n - 1 - i] = pts[i % 7].clone();
                }
            }
            let index = KdTree::new(&space, &pts);
            let lists = neighbour_lists(&index, k, &Termination::never());
            let pairs = candidate_pairs(&lists, n, k, &Termination::never());
            assert_eq!(pairs, by_scan(&lists, n, k), "d {d} n {n} k {k}");
            // Each unordered pair once.
            let mut seen: Vec<(u32, u32)> =
                pairs.iter().map(|&(i, j)| (i.min(j), i.max(j))).collect();
            seen.sort_unstable();
            seen.dedup();
            assert_eq!(seen.len(), pairs.len());
        }
    }
}
