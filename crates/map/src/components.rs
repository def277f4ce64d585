//! Connected components of the free cells of a 2-D C-space map.

use crate::{CspaceMap, MapError};

/// The connected components of the free cells of a 2-D map, with the neighbourhood of the grid
/// planner (`cspace-prm`'s `plan_grid`, A* on the same grid): 8-connected, wrapping across the
/// seam of periodic axes (so the map of two revolute joints is a torus). Two free cells share a
/// label exactly when the grid planner finds a path between them; cells in different
/// components cannot be joined at this resolution, by any planner that moves through free
/// cells.
///
/// # Example
/// ```
/// use cspace_arm::JointKind;
/// use cspace_map::{Axis, CspaceMap, FreeComponents};
/// let axes = vec![Axis { joint: 0, kind: JointKind::Wrapping }; 2];
/// let mut map = CspaceMap::new_free(8, axes, vec![0.0, 0.0]);
/// // One wall at column 4: the seam joins columns 7 and 0, so the free cells stay one region.
/// for i in 0..8 { map.set(&[i, 4], true); }
/// assert_eq!(FreeComponents::of(&map)?.count(), 1);
/// // A second wall at column 0 cuts the torus into two bands.
/// for i in 0..8 { map.set(&[i, 0], true); }
/// let parts = FreeComponents::of(&map)?;
/// assert_eq!(parts.count(), 2);
/// assert!(!parts.connected([0, 2], [0, 6]));
/// assert!(parts.connected([0, 2], [7, 3]));
/// assert_eq!(parts.label(0, 4), None, "a colliding cell has no component");
/// # Ok::<(), cspace_map::MapError>(())
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FreeComponents {
    resolution: usize,
    /// Per cell (row-major, `i * n + j`): its component, or `u32::MAX` when it collides.
    labels: Vec<u32>,
    /// Cells per component.
    sizes: Vec<usize>,
}

const NONE: u32 = u32::MAX;

impl FreeComponents {
    /// Labels the free cells of `map` by flood fill, in time and memory linear in the cells.
    ///
    /// # Errors
    /// [`MapError::NotTwoDimensional`] when `map` is not 2-D.
    pub fn of(map: &CspaceMap) -> Result<Self, MapError> {
        if map.dims() != 2 {
            return Err(MapError::NotTwoDimensional {
                what: "the free-space components",
                dims: map.dims(),
            });
        }
        let n = map.resolution();
        let axes = map.axes();
        let periodic = [axes[0].is_periodic(), axes[1].is_periodic()];
        let mut labels = vec![NONE; n * n];
        let mut sizes = Vec::new();
        let mut stack = Vec::new();
        for seed in 0..n * n {
            if labels[seed] != NONE || map.collides2(seed / n, seed % n) {
                continue;
            }
            let label = sizes.len() as u32;
            let mut size = 0;
            labels[seed] = label;
            stack.push(seed);
            while let Some(cell) = stack.pop() {
                size += 1;
                let (i, j) = (cell / n, cell % n);
                for di in -1isize..=1 {
                    let Some(ni) = step(i, di, n, periodic[0]) else {
                        continue;
                    };
                    for dj in -1isize..=1 {
                        let Some(nj) = step(j, dj, n, periodic[1]) else {
                            continue;
                        };
                        let next = ni * n + nj;
                        if labels[next] == NONE && !map.collides2(ni, nj) {
                            labels[next] = label;
                            stack.push(next);
                        }
                    }
                }
            }
            sizes.push(size);
        }
        Ok(Self {
            resolution: n,
            labels,
            sizes,
        })
    }

    /// The number of components.
    pub fn count(&self) -> usize {
        self.sizes.len()
    }

    /// The component of cell `(i, j)` (row `i` on axis 0, column `j` on axis 1), `None` when it
    /// collides or lies outside the map.
    pub fn label(&self, i: usize, j: usize) -> Option<usize> {
        if i >= self.resolution || j >= self.resolution {
            return None;
        }
        match self.labels[i * self.resolution + j] {
            NONE => None,
            l => Some(l as usize),
        }
    }

    /// The number of cells of component `label` (0 for no such component).
    pub fn size(&self, label: usize) -> usize {
        self.sizes.get(label).copied().unwrap_or(0)
    }

    /// Whether cells `a` and `b` are both free and in one component.
    pub fn connected(&self, a: [usize; 2], b: [usize; 2]) -> bool {
        match (self.label(a[0], a[1]), self.label(b[0], b[1])) {
            (Some(x), Some(y)) => x == y,
            _ => false,
        }
    }
}

fn step(i: usize, d: isize, n: usize, periodic: bool) -> Option<usize> {
    let v = i as isize + d;
    if periodic {
        Some(v.rem_euclid(n as isize) as usize)
    } else if (0..n as isize).contains(&v) {
        Some(v as usize)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Axis;
    use cspace_arm::JointKind;

    fn map(n: usize, kinds: [JointKind; 2]) -> CspaceMap {
        let axes = vec![
            Axis {
                joint: 0,
                kind: kinds[0],
            },
            Axis {
                joint: 1,
                kind: kinds[1],
            },
        ];
        CspaceMap::new_free(n, axes, vec![0.0, 0.0])
    }

    #[test]
    fn a_band_wraps_on_the_torus_but_not_on_limited_axes() {
        let limited = JointKind::Limited { lo: 0.0, hi: 3.0 };
        for (kinds, expected) in [
            ([JointKind::Wrapping, JointKind::Wrapping], 1),
            ([JointKind::Wrapping, limited], 2),
        ] {
            let mut m = map(10, kinds);
            // A vertical wall at column 5: on a periodic axis 1 the seam joins both sides.
            for i in 0..10 {
                m.set(&[i, 5], true);
            }
            let c = FreeComponents::of(&m).expect("2-D");
            assert_eq!(c.count(), expected, "{kinds:?}");
            assert_eq!(c.size(0) + c.size(1), 90);
        }
    }

    #[test]
    fn diagonal_neighbours_connect_like_the_grid_planner() {
        let limited = JointKind::Limited { lo: 0.0, hi: 1.0 };
        let mut m = map(6, [limited; 2]);
        // A one-cell diagonal line does not separate: (0, 1) and (1, 0) touch by a corner.
        for i in 0..6 {
            m.set(&[i, i], true);
        }
        assert_eq!(FreeComponents::of(&m).expect("2-D").count(), 1);
        // Thickened by the cells beside it, it does.
        for i in 0..5 {
            m.set(&[i, i + 1], true);
        }
        let c = FreeComponents::of(&m).expect("2-D");
        assert_eq!(c.count(), 2);
        assert!(!c.connected([5, 0], [0, 5]));
        // Knock a hole through it: one region again.
        m.set(&[2, 2], false);
        m.set(&[2, 3], false);
        assert_eq!(FreeComponents::of(&m).expect("2-D").count(), 1);
    }

    #[test]
    fn a_three_dimensional_map_is_refused() {
        let axes = vec![
            Axis {
                joint: 0,
                kind: JointKind::Wrapping
            };
            3
        ];
        let m = CspaceMap::new_free(4, axes, vec![0.0; 3]);
        assert!(matches!(
            FreeComponents::of(&m),
            Err(MapError::NotTwoDimensional { dims: 3, .. })
        ));
    }
}
