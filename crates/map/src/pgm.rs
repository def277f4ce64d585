//! Raw grids as binary PGM (P5) bytes.

use crate::{CspaceMap, MapError, TaskClass, TaskMap};

fn header(width: usize, height: usize) -> Vec<u8> {
    format!("P5\n{width} {height}\n255\n").into_bytes()
}

/// A 2-D C-space map as a binary PGM (P5): `N × N`, row `i` = axis-0 index `i` (θ1 for a full
/// map), column `j` = axis-1 index `j` (θ2); 255 free, 0 collision.
///
/// # Errors
/// [`MapError::NotTwoDimensional`] for a map that is not 2-D.
///
/// # Example
/// ```
/// use cspace_map::{cspace_pgm, Axis, CspaceMap};
/// use cspace_arm::JointKind;
/// let axes = vec![Axis { joint: 0, kind: JointKind::Wrapping }, Axis { joint: 1, kind: JointKind::Wrapping }];
/// let mut map = CspaceMap::new_free(4, axes, vec![0.0, 0.0]);
/// map.set(&[1, 2], true);
/// let pgm = cspace_pgm(&map)?;
/// assert!(pgm.starts_with(b"P5\n4 4\n255\n"));
/// let pixels = &pgm[pgm.len() - 16..];
/// assert_eq!(pixels[1 * 4 + 2], 0);
/// assert_eq!(pixels[0], 255);
/// # Ok::<(), cspace_map::MapError>(())
/// ```
pub fn cspace_pgm(map: &CspaceMap) -> Result<Vec<u8>, MapError> {
    let n = map.resolution();
    let mut out = header(n, n);
    out.extend(cspace_grey(map)?);
    Ok(out)
}

/// The pixels of [`cspace_pgm`] without its header: `N × N` bytes, row-major, row `i` = axis-0
/// index `i`; 255 free, 0 collision (what the Python module returns as an array).
///
/// # Errors
/// [`MapError::NotTwoDimensional`] for a map that is not 2-D.
pub fn cspace_grey(map: &CspaceMap) -> Result<Vec<u8>, MapError> {
    if map.dims() != 2 {
        return Err(MapError::NotTwoDimensional {
            what: "a PGM of the C-space",
            dims: map.dims(),
        });
    }
    let n = map.resolution();
    let mut out = Vec::with_capacity(n * n);
    for i in 0..n {
        let row = map.row_bits(i);
        out.extend((0..n).map(|j| {
            if (row[j / 64] >> (j % 64)) & 1 == 1 {
                0u8
            } else {
                255u8
            }
        }));
    }
    Ok(out)
}

/// The grey level of a task-space class in `taskspace.pgm`.
pub fn task_class_grey(class: TaskClass) -> u8 {
    match class {
        TaskClass::Free => 255,
        TaskClass::Blocked => 128,
        TaskClass::Unreachable => 0,
    }
}

/// A task-space map as a binary PGM (P5): `W × W`, row 0 at the top (largest y), column 0 at
/// the left (smallest x); 255 free, 128 blocked, 0 unreachable.
pub fn taskspace_pgm(map: &TaskMap) -> Vec<u8> {
    let w = map.width();
    let mut out = header(w, w);
    out.extend(taskspace_grey(map));
    out
}

/// The pixels of [`taskspace_pgm`] without its header: `W × W` bytes, row 0 at the top.
pub fn taskspace_grey(map: &TaskMap) -> Vec<u8> {
    map.classes().iter().map(|&c| task_class_grey(c)).collect()
}
