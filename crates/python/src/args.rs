//! Reading Python arguments: back ends, counts, seeds, configurations, and the limits they
//! are checked against. Every error names the argument.

use crate::value_error;
use cspace_collision::{Backend, CircleTree, CollisionChecker};
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;

/// The back end called `name`, the tree at `depth`.
pub(crate) fn parse_backend(backend: &str, depth: Option<i64>) -> PyResult<Backend> {
    let given = depth;
    let depth = match depth {
        None => CircleTree::DEFAULT_DEPTH,
        Some(d) => u32::try_from(d)
            .map_err(|_| value_error(format!("depth: {d}: allowed 1 to {MAX_DEPTH}")))?,
    };
    let kind: Backend = backend
        .parse()
        .map_err(|e: String| value_error(format!("backend: {e}")))?;
    if given.is_some() && !matches!(kind, Backend::Tree { .. }) {
        return Err(value_error(format!(
            "depth: the {backend} back end has no depth (only the circle tree, \"tree\", has)"
        )));
    }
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

/// Largest circle-tree depth accepted (`2^20` leaves per link): the library's, as on the
/// command line.
pub(crate) const MAX_DEPTH: u32 = CircleTree::MAX_USER_DEPTH;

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

/// The Python type's name of `obj`, for messages.
fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "object".into())
}

/// An integer argument: a Python `int` or a NumPy integer (anything with `__index__`), not a
/// float or a bool. Errors name the argument (no `TypeError`/`OverflowError` from conversion).
pub(crate) fn int_arg(obj: &Bound<'_, PyAny>, arg: &str) -> PyResult<i128> {
    if obj.is_instance_of::<pyo3::types::PyBool>() {
        return Err(value_error(format!(
            "{arg}: {obj}: expected an integer, got a bool"
        )));
    }
    let index = obj
        .py()
        .import("operator")?
        .call_method1("index", (obj,))
        .map_err(|_| {
            value_error(format!(
                "{arg}: {}: expected an integer, got a {}",
                obj.repr().map(|r| r.to_string()).unwrap_or_default(),
                type_name(obj)
            ))
        })?;
    index
        .extract::<i128>()
        .map_err(|_| value_error(format!("{arg}: {index}: far too large an integer")))
}

/// A count or size argument from Python: a non-negative integer that fits `usize`.
pub(crate) fn count_of(obj: &Bound<'_, PyAny>, arg: &str) -> PyResult<usize> {
    let v = int_arg(obj, arg)?;
    usize::try_from(v).map_err(|_| {
        if v < 0 {
            value_error(format!("{arg}: {v}: must be a non-negative integer"))
        } else {
            value_error(format!("{arg}: {v}: too large (at most {})", usize::MAX))
        }
    })
}

/// An optional count argument.
pub(crate) fn opt_count(obj: Option<&Bound<'_, PyAny>>, arg: &str) -> PyResult<Option<usize>> {
    obj.map(|o| count_of(o, arg)).transpose()
}

/// A real-number argument: a Python or NumPy number (not a bool or a string).
pub(crate) fn float_arg(obj: &Bound<'_, PyAny>, arg: &str) -> PyResult<f64> {
    if obj.is_instance_of::<pyo3::types::PyBool>() || obj.is_instance_of::<pyo3::types::PyString>()
    {
        return Err(value_error(format!(
            "{arg}: expected a number, got a {}",
            type_name(obj)
        )));
    }
    obj.extract::<f64>().map_err(|_| {
        value_error(format!(
            "{arg}: expected a number, got a {}",
            type_name(obj)
        ))
    })
}

/// An optional real-number argument.
pub(crate) fn opt_float(obj: Option<&Bound<'_, PyAny>>, arg: &str) -> PyResult<Option<f64>> {
    obj.map(|o| float_arg(o, arg)).transpose()
}

/// A 1-D sequence of numbers of any kind (list, tuple, NumPy array), as `Vec<f64>`; `len`
/// when given is the length it must have (`what` says what the numbers are).
pub(crate) fn floats_arg(
    obj: &Bound<'_, PyAny>,
    arg: &str,
    len: Option<usize>,
    what: &str,
) -> PyResult<Vec<f64>> {
    let bad = || {
        let n = len.map(|n| format!("{n} ")).unwrap_or_default();
        value_error(format!(
            "{arg}: expected a 1-D sequence of {n}{what}, got {}",
            describe_type(obj)
        ))
    };
    if obj.is_instance_of::<pyo3::types::PyString>() {
        return Err(bad());
    }
    let v: Vec<f64> = match obj.extract::<PyReadonlyArray1<'_, f64>>() {
        Ok(a) => a.as_array().to_vec(),
        Err(_) => {
            let np = obj.py().import("numpy")?;
            let arr = np
                .call_method1("asarray", (obj, np.getattr("float64")?))
                .map_err(|_| bad())?;
            let arr: PyReadonlyArray1<'_, f64> = arr.extract().map_err(|_| bad())?;
            arr.as_array().to_vec()
        }
    };
    match len {
        Some(n) if v.len() != n => Err(bad()),
        _ => Ok(v),
    }
}

/// A point `(x, y)`: any sequence of two numbers.
pub(crate) fn point_arg(obj: &Bound<'_, PyAny>, arg: &str) -> PyResult<(f64, f64)> {
    let v = floats_arg(obj, arg, Some(2), "numbers (x, y)")?;
    Ok((v[0], v[1]))
}

/// A 2-D array of numbers with `cols` columns (`(N, cols)`; an empty sequence is `(0, cols)`):
/// its rows, flat, and the row count.
pub(crate) fn rows_arg(
    obj: &Bound<'_, PyAny>,
    arg: &str,
    cols: usize,
    what: &str,
) -> PyResult<(Vec<f64>, usize)> {
    let py = obj.py();
    let np = py.import("numpy")?;
    let bad = |got: String| {
        value_error(format!(
            "{arg}: expected an (N, {cols}) array of {what}, got {got}"
        ))
    };
    if obj.is_instance_of::<pyo3::types::PyString>() {
        return Err(bad(describe_type(obj)));
    }
    let arr = np
        .call_method1("asarray", (obj, np.getattr("float64")?))
        .map_err(|_| bad(describe_type(obj)))?;
    let shape: Vec<usize> = arr.getattr("shape")?.extract()?;
    let arr = match shape.as_slice() {
        [0] => return Ok((Vec::new(), 0)),
        [_, c] if *c == cols => arr,
        _ => return Err(bad(format!("shape {shape:?}"))),
    };
    let arr = np.call_method1("ascontiguousarray", (arr,))?;
    let arr: numpy::PyReadonlyArray2<'_, f64> = arr.extract()?;
    let flat = arr
        .as_slice()
        .map_err(|e| value_error(format!("{arg}: {e}")))?
        .to_vec();
    Ok((flat, shape[0]))
}

/// `joints=`: `None` or any sequence of two joint indices.
pub(crate) fn joints_arg(joints: Option<&Bound<'_, PyAny>>) -> PyResult<Option<(usize, usize)>> {
    let Some(j) = joints else { return Ok(None) };
    let bad = || {
        value_error(format!(
            "joints: expected two joint indices (a, b), got {}",
            describe_type(j)
        ))
    };
    if j.is_instance_of::<pyo3::types::PyString>() {
        return Err(bad());
    }
    let items: Vec<Bound<'_, PyAny>> = j.try_iter().map_err(|_| bad())?.collect::<PyResult<_>>()?;
    match items.as_slice() {
        [a, b] => Ok(Some((count_of(a, "joints")?, count_of(b, "joints")?))),
        _ => Err(bad()),
    }
}
