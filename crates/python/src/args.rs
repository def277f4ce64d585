//! Reading Python arguments: back ends, counts, seeds, configurations, and the limits they
//! are checked against. Every error names the argument.

use crate::value_error;
use cspace_collision::{Backend, CircleTree, CollisionChecker};
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;

/// The back end called `name`, the tree at `depth`.
pub(crate) fn parse_backend(backend: &str, depth: Option<i64>) -> PyResult<Backend> {
    let depth = match depth {
        None => CircleTree::DEFAULT_DEPTH,
        Some(d) => u32::try_from(d)
            .map_err(|_| value_error(format!("depth: {d}: allowed 1 to {MAX_DEPTH}")))?,
    };
    let kind: Backend = backend
        .parse()
        .map_err(|e: String| value_error(format!("backend: {e}")))?;
    if depth == 0 || depth > MAX_DEPTH {
        return Err(value_error(format!(
            "depth: {depth}: allowed 1 to {MAX_DEPTH} (depth 1 is the root circle alone, depth d has 2^(d-1) leaves per link)"
        )));
    }
    Ok(kind.with_tree_depth(depth))
}

/// The back end called `name` over the scene's world, the tree at `depth`.
pub(crate) fn build_checker(
    scene: &cspace_scene::Scene,
    backend: &str,
    depth: Option<i64>,
) -> PyResult<Box<dyn CollisionChecker>> {
    Ok(parse_backend(backend, depth)?.build(scene.world()))
}

/// A count or size argument: a non-negative integer that fits `usize`.
pub(crate) fn count_arg(value: i64, arg: &str) -> PyResult<usize> {
    usize::try_from(value)
        .map_err(|_| value_error(format!("{arg}: {value}: must be a non-negative integer")))
}

/// A seed argument: an integer from 0 to 2^64 - 1.
pub(crate) fn seed_arg(value: i128, arg: &str) -> PyResult<u64> {
    u64::try_from(value).map_err(|_| {
        value_error(format!(
            "{arg}: {value}: a seed is an integer from 0 to 2^64 - 1"
        ))
    })
}

/// Most angles `Scene.sample` draws at once (1 GiB of float64).
pub(crate) const MAX_SAMPLE_ANGLES: usize = 1 << 27;

/// Largest circle-tree depth accepted (`2^20` leaves per link), as on the command line.
pub(crate) const MAX_DEPTH: u32 = 21;

/// Rows `collides_many` gives one rayon task: large enough that splitting costs nothing per
/// row, small enough (10^6 rows make 245 tasks) to balance two or more threads.
pub(crate) const ROWS_PER_TASK: usize = 4096;

/// Largest C-space map resolution accepted per axis: the map crate's, as the CLI's.
pub(crate) const MAX_RESOLUTION: usize = cspace_map::MAX_MAP_RESOLUTION;

/// Reads a 1-D configuration: a float64 NumPy array, or any sequence of numbers.
pub(crate) fn read_configuration(
    q: &Bound<'_, PyAny>,
    arg: &str,
    dof: usize,
) -> PyResult<Vec<f64>> {
    let v: Vec<f64> = if q.is_instance_of::<pyo3::types::PyList>()
        || q.is_instance_of::<pyo3::types::PyTuple>()
    {
        q.extract::<Vec<f64>>().map_err(|_| {
            value_error(format!(
                "{arg}: expected a 1-D sequence of {dof} angles (radians), got {}",
                describe_type(q)
            ))
        })?
    } else if let Ok(a) = q.extract::<PyReadonlyArray1<'_, f64>>() {
        a.as_array().to_vec()
    } else if q.is_instance_of::<pyo3::types::PyString>() {
        return Err(value_error(format!(
            "{arg}: expected a 1-D sequence of {dof} angles (radians), got a string"
        )));
    } else {
        q.extract::<Vec<f64>>().map_err(|_| {
            value_error(format!(
                "{arg}: expected a 1-D sequence of {dof} angles (radians), got {}",
                describe_type(q)
            ))
        })?
    };
    Ok(v)
}

pub(crate) fn describe_type(obj: &Bound<'_, PyAny>) -> String {
    let ty = obj
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "an object".into());
    match obj.getattr("shape") {
        Ok(shape) => format!("a {ty} of shape {shape}"),
        Err(_) => format!("a {ty}"),
    }
}
