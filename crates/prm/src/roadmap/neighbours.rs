//! The neighbour lists of every milestone and the candidate edges they give.

use crate::KdTree;
use rayon::prelude::*;

/// Nodes per parallel neighbour-search task.
const TASK_NODES: usize = 64;

/// The `k` nearest other nodes of every node (`u32::MAX` where fewer exist), `k` per node, in
/// node order. The searches run in parallel, in the tree's order (neighbouring queries visit
/// the same nodes), each into the fixed slot of its node.
pub(super) fn neighbour_lists(index: &KdTree, flat: &[f64], d: usize, k: usize) -> Vec<u32> {
    let n = flat.len() / d.max(1);
    let mut lists = vec![u32::MAX; n * k];
    if k == 0 {
        return lists;
    }
    let order = index.tree_order();
    let mut by_tree = vec![u32::MAX; n * k];
    by_tree
        .par_chunks_mut(TASK_NODES * k)
        .zip(order.par_chunks(TASK_NODES))
        .for_each_init(
            || (Vec::with_capacity(k), crate::knn::Scratch::default()),
            |(buf, scratch), (slots, ids)| {
                for (row, &i) in slots.chunks_exact_mut(k).zip(ids) {
                    let i = i as usize;
                    index.nearest_with(&flat[i * d..(i + 1) * d], k, Some(i), buf, scratch);
                    for (slot, &(_, j)) in row.iter_mut().zip(buf.iter()) {
                        *slot = j;
                    }
                }
            },
        );
    for (row, &i) in by_tree.chunks_exact(k).zip(order) {
        let i = i as usize;
        lists[i * k..(i + 1) * k].copy_from_slice(row);
    }
    lists
}

/// Every unordered pair of neighbours once, `(i, j)` from node `i`'s list, in node order then
/// list order: from the lower index, or from the higher one when the lower does not list it.
/// Listed in parallel, chunk by chunk of nodes, and joined in node order.
pub(super) fn candidate_pairs(lists: &[u32], n: usize, k: usize) -> Vec<(u32, u32)> {
    let chunks: Vec<Vec<(u32, u32)>> = (0..n.div_ceil(TASK_NODES))
        .into_par_iter()
        .map(|c| {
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
