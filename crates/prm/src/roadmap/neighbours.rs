//! The neighbour lists of every milestone and the candidate edges they give.

use crate::{KdTree, Termination};
use rayon::prelude::*;

/// Nodes per parallel neighbour-search task.
const TASK_NODES: usize = 64;

/// The `k` nearest other nodes of every node (`u32::MAX` where fewer exist), `k` per node, in
/// node order: one all-nearest-neighbours search over the index ([`KdTree::all_nearest`], the
/// lists of one exact search per node, bit for bit). Once `termination` is interrupted
/// (cancelled, or past its deadline) the tasks left do nothing and the lists are unfinished:
/// the caller asks the termination again and discards them.
pub(super) fn neighbour_lists(index: &KdTree, k: usize, termination: &Termination) -> Vec<u32> {
    index.all_nearest(k, &|| termination.interrupted().is_some())
}

/// Every unordered pair of neighbours once, `(i, j)` from node `i`'s list, in node order then
/// list order: from the lower index, or from the higher one when the lower does not list it.
/// Listed in parallel, chunk by chunk of nodes, and joined in node order; as
/// [`neighbour_lists`], unfinished once `termination` is interrupted.
pub(super) fn candidate_pairs(
    lists: &[u32],
    n: usize,
    k: usize,
    termination: &Termination,
) -> Vec<(u32, u32)> {
    let chunks: Vec<Vec<(u32, u32)>> = (0..n.div_ceil(TASK_NODES))
        .into_par_iter()
        .map(|c| {
            if termination.interrupted().is_some() {
                return Vec::new();
            }
            let mut pairs = Vec::with_capacity(TASK_NODES * k);
            for i in c * TASK_NODES..((c + 1) * TASK_NODES).min(n) {
                for &j in &lists[i * k..(i + 1) * k] {
                    if j == u32::MAX {
                        continue;
                    }
                    let ju = j as usize;
                    if ju < i && lists[ju * k..(ju + 1) * k].contains(&(i as u32)) {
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
