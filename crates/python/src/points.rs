//! `Scene.with_points`: a point set (a scan, a depth camera's cloud) from a NumPy array as one
//! more obstacle. Kept out of `lib.rs`: the method there only delegates here.

use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// `scene` with the points of `points` (anything NumPy reads as an `(N, 2)` array of
/// numbers, float32 or float64, any memory order), each a disc of `radius`: a new scene,
/// the given one unchanged. `ValueError` for a wrong shape, a NaN or infinite coordinate
/// (naming its row), a bad radius or too many points.
pub(crate) fn with_points(
    py: Python<'_>,
    scene: &cspace_scene::Scene,
    points: &Bound<'_, PyAny>,
    radius: f64,
) -> PyResult<cspace_scene::Scene> {
    let np = py.import("numpy")?;
    let array = np
        .call_method1("asarray", (points, "float64"))
        .map_err(|e| PyValueError::new_err(format!("points: not an array of numbers: {e}")))?;
    let ndim: usize = array.getattr("ndim")?.extract()?;
    let shape: Vec<usize> = array.getattr("shape")?.extract()?;
    if ndim != 2 || shape.get(1) != Some(&2) {
        return Err(PyValueError::new_err(format!(
            "points: shape {shape:?} is not allowed: give an (N, 2) array of x, y in metres"
        )));
    }
    let array = np.call_method1("ascontiguousarray", (array,))?;
    let view: PyReadonlyArray2<'_, f64> = array.extract()?;
    let n = view.shape()[0];
    let data = view
        .as_slice()
        .map_err(|e| PyValueError::new_err(format!("points: {e}")))?;
    if let Some(i) = (0..n).find(|&i| !(data[2 * i].is_finite() && data[2 * i + 1].is_finite())) {
        return Err(PyValueError::new_err(format!(
            "points[{i}]: ({:?}, {:?}) is not allowed: coordinates must be finite numbers (metres)",
            data[2 * i],
            data[2 * i + 1]
        )));
    }
    let pts: Vec<nalgebra::Point2<f64>> = data
        .chunks_exact(2)
        .map(|c| nalgebra::Point2::new(c[0], c[1]))
        .collect();
    py.detach(|| scene.with_points(pts, radius))
        .map_err(|e| PyValueError::new_err(format!("{}: {}", e.field, e.message)))
}
