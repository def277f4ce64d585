//! C-space maps as NumPy `.npy` arrays (format version 1.0).
//!
//! The layout, as NumPy's `numpy.lib.format` defines it: the magic string `\x93NUMPY`, the
//! format version (1, 0), the header length as a little-endian `u16`, then the header, an ASCII
//! Python dict literal `{'descr': '|u1', 'fortran_order': False, 'shape': (N, N, N), }` padded
//! with spaces and ended by a newline so that the data starts at a multiple of 64 bytes, then the
//! data: one byte per cell in C order (the last index varies fastest).

use crate::CspaceMap;
use rayon::prelude::*;

/// The data of a `.npy` file starts at a multiple of this many bytes (NumPy's `ARRAY_ALIGN`).
const ALIGN: usize = 64;

/// The header of a version-1.0 `.npy` file of unsigned bytes (`'|u1'`) in C order with
/// `shape`: magic, version, length and the padded dict, `len() % 64 == 0`.
///
/// # Example
/// ```
/// let h = cspace_map::npy_u8_header(&[4, 5]);
/// assert!(h.starts_with(b"\x93NUMPY\x01\x00"));
/// assert_eq!(h.len() % 64, 0);
/// let dict = std::str::from_utf8(&h[10..]).unwrap();
/// assert!(dict.starts_with("{'descr': '|u1', 'fortran_order': False, 'shape': (4, 5), }"));
/// assert!(dict.ends_with(" \n"));
/// ```
pub fn npy_u8_header(shape: &[usize]) -> Vec<u8> {
    let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
    let tuple = match dims.len() {
        1 => format!("({},)", dims[0]),
        _ => format!("({})", dims.join(", ")),
    };
    let mut dict = format!("{{'descr': '|u1', 'fortran_order': False, 'shape': {tuple}, }}");
    // Magic (6) + version (2) + length (2) + dict + padding + '\n' ≡ 0 (mod 64).
    let unpadded = 10 + dict.len() + 1;
    let pad = (ALIGN - unpadded % ALIGN) % ALIGN;
    dict.extend(std::iter::repeat_n(' ', pad));
    dict.push('\n');
    let mut out = Vec::with_capacity(10 + dict.len());
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    // A dict of at most 3 dimensions' numbers is far below u16::MAX bytes.
    out.extend_from_slice(&(dict.len() as u16).to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out
}

/// The number of bytes [`cspace_npy`] returns for a map of `dims` axes at `resolution`.
pub fn cspace_npy_len(resolution: usize, dims: usize) -> u128 {
    let cells = (resolution as u128).saturating_pow(dims as u32);
    let shape = vec![resolution; dims];
    cells.saturating_add(npy_u8_header(&shape).len() as u128)
}

/// A C-space map as a NumPy `.npy` array: `uint8` (`'|u1'`), shape `(N,) * dims` (`(N, N)` for a
/// 2-D map, `(N, N, N)` for the full volume of a 3-joint arm), C order, index order the map's
/// axes (θ1, θ2, θ3 for a full map: `a[i, j, k]` is the cell with θ1 index `i`, θ2 index `j`, θ3
/// index `k`); 255 free, 0 collision, as in [`crate::cspace_pgm`]. Rows are expanded in
/// parallel.
///
/// # Example
/// ```
/// use cspace_map::{cspace_npy, Axis, CspaceMap};
/// use cspace_arm::JointKind;
/// let axes = (0..3).map(|joint| Axis { joint, kind: JointKind::Wrapping }).collect();
/// let mut map = CspaceMap::new_free(4, axes, vec![0.0; 3]);
/// map.set(&[1, 2, 3], true);
/// let npy = cspace_npy(&map);
/// let data = &npy[npy.len() - 64..];
/// assert_eq!(data[(1 * 4 + 2) * 4 + 3], 0);
/// assert_eq!(data.iter().filter(|&&v| v == 255).count(), 63);
/// ```
pub fn cspace_npy(map: &CspaceMap) -> Vec<u8> {
    let n = map.resolution();
    let shape = vec![n; map.dims()];
    let mut out = npy_u8_header(&shape);
    let head = out.len();
    out.resize(head + map.len(), 255);
    if n == 0 {
        return out;
    }
    // A few rows per task: a row of a 256³ volume is only 256 bytes.
    let per_task = (16_384 / n).max(1);
    out[head..]
        .par_chunks_mut(n * per_task)
        .enumerate()
        .for_each(|(t, chunk)| {
            for (o, row) in chunk.chunks_exact_mut(n).enumerate() {
                let bits = map.row_bits(t * per_task + o);
                for (w, cells) in bits.iter().zip(row.chunks_mut(64)) {
                    if *w == 0 {
                        continue;
                    }
                    for (b, cell) in cells.iter_mut().enumerate() {
                        if (w >> b) & 1 == 1 {
                            *cell = 0;
                        }
                    }
                }
            }
        });
    out
}
