//! Assembling the roadmap's graph and its components from the checked candidate edges, in
//! candidate order, while the next candidates are checked.

use super::{Edge, Node};
use petgraph::graph::{NodeIndex, UnGraph};
use petgraph::unionfind::UnionFind;
use rayon::prelude::*;

/// A piece of the candidate edges checked: the pairs, their verdicts and their costs.
pub(super) type Piece<'p> = (&'p [(u32, u32)], &'p [bool], &'p [f64]);

/// The graph being filled and the union-find of its components.
pub(super) struct Assembly {
    pub(super) graph: UnGraph<Node, Edge>,
    components: UnionFind<usize>,
    /// Whether the edges added count as validated ([`Edge::checked`]).
    checked: bool,
}

impl Assembly {
    /// A graph of the `n` nodes of `flat` (`d` numbers each; their vectors made in parallel),
    /// with room for `edges` edges, and no edges yet.
    pub(super) fn new(flat: &[f64], d: usize, n: usize, edges: usize, checked: bool) -> Self {
        let weights: Vec<Node> = flat
            .par_chunks_exact(d.max(1))
            .take(n)
            .map(|q| Node { q: q.to_vec() })
            .collect();
        let mut graph = UnGraph::<Node, Edge>::with_capacity(n, edges);
        for w in weights {
            graph.add_node(w);
        }
        Self {
            graph,
            components: UnionFind::new(n),
            checked,
        }
    }

    /// Adds the valid ones of `pairs` (`valid`, with their `costs`) in order, and joins their
    /// ends' components.
    pub(super) fn add(&mut self, pairs: &[(u32, u32)], valid: &[bool], costs: &[f64]) {
        for ((&(i, j), &ok), &cost) in pairs.iter().zip(valid).zip(costs) {
            if ok {
                let (i, j) = (i as usize, j as usize);
                self.graph.add_edge(
                    NodeIndex::new(i),
                    NodeIndex::new(j),
                    Edge {
                        cost,
                        checked: self.checked,
                    },
                );
                self.components.union(i, j);
            }
        }
    }

    /// The graph, the component label of every node (see [`component_labels`]) and the
    /// number of components.
    pub(super) fn finish(mut self) -> (UnGraph<Node, Edge>, Vec<usize>, usize) {
        let (labels, count) = component_labels(&mut self.components);
        (self.graph, labels, count)
    }
}

/// The component label of every node of `components`, `0..count`, numbered in node order (a
/// component takes the next label at its first node): a function of the partition alone, so
/// the same whichever union-find built it and in whatever order its unions came.
pub(super) fn component_labels(components: &mut UnionFind<usize>) -> (Vec<usize>, usize) {
    let n = components.len();
    let mut label = vec![usize::MAX; n];
    let mut next = 0;
    let labels = (0..n)
        .map(|i| {
            let r = components.find_mut(i);
            if label[r] == usize::MAX {
                label[r] = next;
                next += 1;
            }
            label[r]
        })
        .collect();
    (labels, next)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_added_in_pieces_give_the_graph_and_components_of_all_at_once() {
        // Six nodes on a line; edges (0,1), (2,3), (1,2) valid, (4,5) not: components
        // {0,1,2,3}, {4}, {5}, labelled in node order.
        let flat: Vec<f64> = (0..12).map(f64::from).collect();
        let pairs = [(0, 1), (2, 3), (4, 5), (1, 2)];
        let valid = [true, true, false, true];
        let costs = [1.0, 2.0, f64::NAN, 3.0];
        let mut pieces = Assembly::new(&flat, 2, 6, 4, true);
        pieces.add(&pairs[..1], &valid[..1], &costs[..1]);
        pieces.add(&pairs[1..3], &valid[1..3], &costs[1..3]);
        pieces.add(&pairs[3..], &valid[3..], &costs[3..]);
        let mut whole = Assembly::new(&flat, 2, 6, 4, false);
        whole.add(&pairs, &valid, &costs);
        let (g, labels, count) = pieces.finish();
        let (h, whole_labels, whole_count) = whole.finish();
        assert_eq!(labels, vec![0, 0, 0, 0, 1, 2]);
        assert_eq!(count, 3);
        assert_eq!((whole_labels, whole_count), (labels, count));
        assert_eq!(g.node_count(), 6);
        assert_eq!(g[NodeIndex::new(2)].q, vec![4.0, 5.0]);
        let edges = |g: &UnGraph<Node, Edge>| -> Vec<(usize, usize, f64, bool)> {
            g.edge_indices()
                .filter_map(|e| {
                    let (a, b) = g.edge_endpoints(e)?;
                    Some((a.index(), b.index(), g[e].cost, g[e].checked))
                })
                .collect()
        };
        assert_eq!(
            edges(&g),
            vec![(0, 1, 1.0, true), (2, 3, 2.0, true), (1, 2, 3.0, true)]
        );
        let unchecked: Vec<_> = edges(&h)
            .into_iter()
            .map(|(a, b, c, _)| (a, b, c))
            .collect();
        assert_eq!(unchecked, vec![(0, 1, 1.0), (2, 3, 2.0), (1, 2, 3.0)]);
        assert!(edges(&h).iter().all(|e| !e.3));
    }
}
