//! What the all-nearest tests of `all.rs`, `grid.rs` and `tiles.rs` share: random points, a
//! rayon pool of a given size, and the check of a search's lists against one
//! [`KdTree::nearest`] per point, one search of a kd-tree per point (built even where the
//! index holds a grid) and brute force.

use super::{KdTree, Neighbours, Tree};
use cspace_arm::JointSpace;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// `n` points of `space` drawn from the seed `seed`.
pub(super) fn random(space: &JointSpace, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n).map(|_| space.sample(&mut rng)).collect()
}

/// `f` run on a rayon pool of `threads` threads.
pub(super) fn on_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool")
        .install(f)
}

/// Point `i`'s `k` nearest others by one search of `search`, padded with `u32::MAX`.
pub(super) fn nearest_list(
    search: impl Fn(&[f64], usize, Option<usize>) -> Vec<(f64, usize)>,
    pts: &[Vec<f64>],
    i: usize,
    k: usize,
) -> Vec<u32> {
    let mut want: Vec<u32> = search(&pts[i], k, Some(i))
        .iter()
        .map(|&(_, j)| j as u32)
        .collect();
    want.resize(k, u32::MAX);
    want
}

/// Point `i`'s `k` nearest others by brute force: the `k` smallest keys (distance², index).
pub(super) fn brute_list(space: &JointSpace, pts: &[Vec<f64>], i: usize, k: usize) -> Vec<u32> {
    let mut all: Vec<(f64, u32)> = pts
        .iter()
        .enumerate()
        .filter(|&(j, _)| j != i)
        .map(|(j, o)| (space.distance_squared(&pts[i], o), j as u32))
        .collect();
    let order = |a: &(f64, u32), b: &(f64, u32)| a.partial_cmp(b).expect("numbers");
    if all.len() > k {
        all.select_nth_unstable_by(k, order);
        all.truncate(k);
    }
    all.sort_by(order);
    let mut ids: Vec<u32> = all.iter().take(k).map(|&(_, j)| j).collect();
    ids.resize(k, u32::MAX);
    ids
}

/// Checks `lists` (`k` per point, as [`KdTree::all_neighbours`] gives them) for every
/// `every`-th point: the same as one [`KdTree::nearest`] per point (the squared distances bit
/// for bit), as one search of a kd-tree over the points per point, and as brute force; and
/// [`Neighbours::holds`] says of every entry's point whether its list holds the listing one,
/// as a scan of that list does.
pub(super) fn check_lists(
    space: &JointSpace,
    tree: &KdTree,
    pts: &[Vec<f64>],
    k: usize,
    lists: &Neighbours,
    every: usize,
) {
    assert_eq!(lists.k, k);
    assert_eq!(lists.ids.len(), pts.len() * k);
    assert_eq!(lists.d2.len(), pts.len() * k);
    let kd = Tree::over(space, pts);
    let mut out = Vec::new();
    for i in (0..pts.len()).step_by(every.max(1)) {
        let got = &lists.ids[i * k..(i + 1) * k];
        assert_eq!(
            got,
            &nearest_list(|q, k, e| tree.nearest(q, k, e), pts, i, k)[..],
            "point {i} (nearest)"
        );
        assert_eq!(
            got,
            &nearest_list(|q, k, e| kd.nearest(q, k, e), pts, i, k)[..],
            "point {i} (kd-tree)"
        );
        assert_eq!(
            got,
            &brute_list(space, pts, i, k)[..],
            "point {i} (brute force)"
        );
        tree.nearest_into(&pts[i], k, Some(i), &mut out);
        let mut want: Vec<u64> = out.iter().map(|&(d2, _)| d2.to_bits()).collect();
        want.resize(k, f64::INFINITY.to_bits());
        let d2: Vec<u64> = lists.d2[i * k..(i + 1) * k]
            .iter()
            .map(|d| d.to_bits())
            .collect();
        assert_eq!(d2, want, "point {i} (squared distances)");
        for (&j, &d2) in got.iter().zip(&lists.d2[i * k..(i + 1) * k]) {
            if j != u32::MAX {
                let j = j as usize;
                assert_eq!(
                    lists.holds(j, i as u32, d2),
                    lists.ids[j * k..(j + 1) * k].contains(&(i as u32)),
                    "whether point {j} lists point {i}"
                );
            }
        }
    }
}

/// `search`'s lists over `pts` on one thread and on three: the same, and right (see
/// [`check_lists`]) for every `every`-th point. Returns them.
pub(super) fn check_on_one_thread_and_three(
    space: &JointSpace,
    pts: &[Vec<f64>],
    k: usize,
    every: usize,
    search: impl Fn(&KdTree) -> Neighbours + Sync,
) -> Neighbours {
    let tree = KdTree::new(space, pts);
    let one = on_threads(1, || search(&tree));
    assert_eq!(one, on_threads(3, || search(&tree)), "1 thread against 3");
    check_lists(space, &tree, pts, k, &one, every);
    one
}
