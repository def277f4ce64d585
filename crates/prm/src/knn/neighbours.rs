//! Every point's `k` nearest others as one table, the answer of the all-points searches
//! (`all.rs`'s kd-tree and tile searches, `grid.rs`'s grid), in a module of its own so that
//! the searches and the tile kernels share it without importing each other.

/// Every point's `k` nearest others, as [`KdTree::all_neighbours`](super::KdTree::all_neighbours) gives them: the indices
/// and their squared distances, `k` per point in the caller's index order.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Neighbours {
    /// Entries per point.
    pub(crate) k: usize,
    /// Point `i`'s list is `ids[i * k..(i + 1) * k]`, nearest first (ties by index),
    /// `u32::MAX` past the last where fewer than `k` others exist.
    pub(crate) ids: Vec<u32>,
    /// The squared distance of each entry of `ids`, as [`KdTree::nearest_into`](super::KdTree::nearest_into) gives it
    /// (`+∞` beside `u32::MAX`).
    pub(crate) d2: Vec<f64>,
}

impl Neighbours {
    /// Lists of `k` entries for `n` points, none known yet.
    pub(super) fn unknown(n: usize, k: usize) -> Self {
        Self {
            k,
            ids: vec![u32::MAX; n * k],
            d2: vec![f64::INFINITY; n * k],
        }
    }

    /// The lists of a search that wrote point `order[r]`'s list into row `r` (the points in
    /// its own order: a grid's cells, a tree's leaves), moved into the caller's order in
    /// place, cycle by cycle: a second table would be as large, and every fresh page of a
    /// build costs a fault of a few microseconds on its first touch. `order` is a
    /// permutation of the rows.
    pub(super) fn into_caller_order(mut self, order: &[u32]) -> Self {
        let k = self.k;
        let mut placed = vec![false; order.len()];
        let (mut carry_ids, mut carry_d2) = (vec![0u32; k], vec![0.0; k]);
        for start in 0..order.len() {
            if placed[start] {
                continue;
            }
            // `carry` holds the list that belongs in row `to`.
            carry_ids.copy_from_slice(&self.ids[start * k..(start + 1) * k]);
            carry_d2.copy_from_slice(&self.d2[start * k..(start + 1) * k]);
            let mut to = order[start] as usize;
            loop {
                let rows = to * k..(to + 1) * k;
                self.ids[rows.clone()].swap_with_slice(&mut carry_ids);
                self.d2[rows].swap_with_slice(&mut carry_d2);
                placed[to] = true;
                if to == start {
                    break;
                }
                to = order[to] as usize;
            }
        }
        self
    }

    /// Whether point `j`'s list holds point `i` (`i ≠ j`), where `d2` is their squared
    /// distance as the lists have it (an entry of `i`'s list for `j`: the distance is
    /// measured by the same operations from either end, `|p − x|` being `|x − p|`, so it is
    /// the one `j`'s search measured). The list is the `k` smallest keys `(distance², index)`
    /// of the others, so it holds `i` exactly when `(d2, i)` is no larger than its last key;
    /// a list with room left holds every other point. One comparison of keys in place of a
    /// scan of the list.
    #[inline]
    pub(crate) fn holds(&self, j: usize, i: u32, d2: f64) -> bool {
        let last = (j + 1) * self.k - 1;
        let (id, worst) = (self.ids[last], self.d2[last]);
        id == u32::MAX || d2 < worst || (d2 == worst && i <= id)
    }
}
