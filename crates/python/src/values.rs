//! Scenes as Python values: the constructor's arguments and the edits read into a
//! [`SceneSpec`] (validated by the scene crate, as a file is), the obstacles given back as
//! arrays, and the pickle state (the spec as plain Python values; occupancy maps with their
//! cells, so a scene travels to a process that cannot read its files).

use crate::args::{float_arg, floats_arg, rows_arg};
use crate::value_error;
use cspace_arm::AngleConvention;
use cspace_collision::Obstacle;
use cspace_scene::{Cell, ObstacleSpec, OccupancyMap, QuerySpec, SceneSpec};
use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::IntoPyObjectExt;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList, PyTuple};

/// The origin of a scene built by the constructor, as errors name it.
pub(crate) const CONSTRUCTED: &str = "Scene()";

/// `convention=`: `"relative"` or `"absolute"`.
pub(crate) fn convention_arg(name: &str) -> PyResult<AngleConvention> {
    match name {
        "relative" => Ok(AngleConvention::Relative),
        "absolute" => Ok(AngleConvention::Absolute),
        other => Err(value_error(format!(
            "convention: `{other}` is not allowed: \"relative\" (each angle from the previous link) or \"absolute\" (each in the world frame)"
        ))),
    }
}

/// `circles=` (an `(N, 3)` array of `[x, y, r]`) and `polygons=` (a sequence of `(M, 2)`
/// arrays), in that order, and how many circles lead.
pub(crate) fn obstacles_arg(
    circles: Option<&Bound<'_, PyAny>>,
    polygons: Option<&Bound<'_, PyAny>>,
) -> PyResult<(Vec<ObstacleSpec>, usize)> {
    let mut out = Vec::new();
    if let Some(c) = circles {
        let (flat, n) = rows_arg(c, "circles", 3, "discs [x, y, r]")?;
        out.extend(flat.chunks_exact(3).map(|r| ObstacleSpec::Circle {
            center: vec![r[0], r[1]],
            radius: r[2],
        }));
        debug_assert_eq!(out.len(), n);
    }
    let circles = out.len();
    if let Some(p) = polygons {
        if p.is_instance_of::<pyo3::types::PyString>() {
            return Err(value_error(
                "polygons: expected a sequence of (M, 2) arrays of vertices, got a str",
            ));
        }
        let items = p.try_iter().map_err(|_| {
            value_error(format!(
                "polygons: expected a sequence of (M, 2) arrays of vertices, got {}",
                crate::args::describe_type(p)
            ))
        })?;
        for (j, item) in items.enumerate() {
            let item = item?;
            let arg = format!("polygons[{j}]");
            let (flat, _) = rows_arg(&item, &arg, 2, "vertices [x, y]")?;
            out.push(ObstacleSpec::Polygon(
                flat.chunks_exact(2).map(<[f64]>::to_vec).collect(),
            ));
        }
    }
    Ok((out, circles))
}

/// `limits=`: `None`, a sequence of `None` (no joint limited), or one `(lo, hi)` per joint.
pub(crate) fn limits_arg(limits: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Vec<Vec<f64>>>> {
    let Some(l) = limits else { return Ok(None) };
    if (l.is_instance_of::<PyList>() || l.is_instance_of::<PyTuple>())
        && l.try_iter()?.all(|x| x.is_ok_and(|x| x.is_none()))
    {
        return Ok(None);
    }
    let (flat, _) = rows_arg(
        l,
        "limits",
        2,
        "joint limits [lo, hi], one per joint (every joint limited, or none)",
    )?;
    Ok(Some(flat.chunks_exact(2).map(<[f64]>::to_vec).collect()))
}

/// `workspace=`: `((xmin, ymin), (xmax, ymax))`, any nesting of sequences.
pub(crate) fn workspace_arg(
    workspace: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<(Vec<f64>, Vec<f64>)>> {
    let Some(w) = workspace else { return Ok(None) };
    let (flat, n) = rows_arg(w, "workspace", 2, "corners ((xmin, ymin), (xmax, ymax))")?;
    if n != 2 {
        return Err(value_error(format!(
            "workspace: expected 2 corners ((xmin, ymin), (xmax, ymax)), got {n}"
        )));
    }
    Ok(Some((flat[..2].to_vec(), flat[2..].to_vec())))
}

/// `start=`, `goal=`, `goal_point=` as a query, each left `None` taking `current`'s (a goal or
/// a goal point replaces both of the current ones); `None` when nothing is given or current.
pub(crate) fn query_arg(
    start: Option<&Bound<'_, PyAny>>,
    goal: Option<&Bound<'_, PyAny>>,
    goal_point: Option<&Bound<'_, PyAny>>,
    current: Option<&QuerySpec>,
) -> PyResult<Option<QuerySpec>> {
    let read = |o: &Bound<'_, PyAny>, arg: &str, what: &str| floats_arg(o, arg, None, what);
    let start = start
        .map(|s| read(s, "start", "angles (radians)"))
        .transpose()?;
    let goal = goal
        .map(|g| read(g, "goal", "angles (radians)"))
        .transpose()?;
    let goal_point = goal_point
        .map(|p| read(p, "goal_point", "numbers (x, y)"))
        .transpose()?;
    if start.is_none() && goal.is_none() && goal_point.is_none() && current.is_none() {
        return Ok(None);
    }
    let (goal, goal_point) = match (goal, goal_point) {
        (None, None) => current.map_or((None, None), |q| (q.goal.clone(), q.goal_point.clone())),
        given => given,
    };
    Ok(Some(QuerySpec {
        start: start.or_else(|| current.and_then(|q| q.start.clone())),
        goal,
        goal_point,
    }))
}

/// A constructor or edit error: the scene crate's error with its file field renamed to the
/// Python argument (`arm.links[1]` → `links[1]`, `obstacles[4].polygon[2]` → `polygons[1][2]`
/// when the edit's obstacles start at entry `first` and lead with `circles` circles); the
/// message is the file loader's.
pub(crate) fn argument_error(
    mut e: cspace_scene::SceneError,
    first: usize,
    circles: usize,
) -> PyErr {
    e.field = argument_field(&e.field, first, circles);
    crate::SceneError::new_err(e.to_string())
}

fn argument_field(field: &str, first: usize, circles: usize) -> String {
    const RENAMES: [(&str, &str); 11] = [
        ("arm.base", "base"),
        ("arm.link_radius", "link_radius"),
        ("arm.links", "links"),
        ("arm.limits", "limits"),
        ("arm", "links"),
        ("workspace.min", "workspace"),
        ("workspace.max", "workspace"),
        ("query.start", "start"),
        ("query.goal_point", "goal_point"),
        ("query.goal", "goal"),
        ("query", "goal, goal_point"),
    ];
    if let Some(rest) = field.strip_prefix("obstacles[")
        && let Some((index, rest)) = rest.split_once(']')
        && let Ok(i) = index.parse::<usize>()
        && i >= first
    {
        let j = i - first;
        return if j < circles {
            format!("circles[{j}]")
        } else {
            let rest = rest.strip_prefix(".polygon").unwrap_or(rest);
            format!("polygons[{}]{rest}", j - circles)
        };
    }
    if field == "obstacles" {
        return "circles, polygons".to_owned();
    }
    for (from, to) in RENAMES {
        if let Some(rest) = field.strip_prefix(from)
            && (rest.is_empty() || rest.starts_with('['))
        {
            return format!("{to}{rest}");
        }
    }
    field.to_owned()
}

/// The scene's obstacles as arrays: `{"circles": (N, 3) [x, y, r], "polygons": [(M, 2), ...]}`,
/// the constructor's arguments (point sets, which it does not take, are left out: add them
/// with `with_points`).
pub(crate) fn obstacles_dict<'py>(
    py: Python<'py>,
    obstacles: &[Obstacle],
) -> PyResult<Bound<'py, PyDict>> {
    let mut circles = Vec::new();
    let polygons = PyList::empty(py);
    for o in obstacles {
        match o {
            Obstacle::Circle(c) => circles.extend([c.center.x, c.center.y, c.radius]),
            Obstacle::Polygon(p) => {
                let flat: Vec<f64> = p.vertices().iter().flat_map(|v| [v.x, v.y]).collect();
                let n = flat.len() / 2;
                polygons.append(flat.into_pyarray(py).reshape([n, 2])?)?;
            }
            Obstacle::Points(_) => {}
        }
    }
    let n = circles.len() / 3;
    let out = PyDict::new(py);
    out.set_item("circles", circles.into_pyarray(py).reshape([n, 3])?)?;
    out.set_item("polygons", polygons)?;
    Ok(out)
}

/// The pickle state of a scene: its spec as plain Python values.
pub(crate) fn spec_to_state<'py>(py: Python<'py>, spec: &SceneSpec) -> PyResult<Bound<'py, PyAny>> {
    let arm = &spec.arm;
    let angles = match arm.angles {
        AngleConvention::Relative => "relative",
        AngleConvention::Absolute => "absolute",
    };
    let obstacles = PyList::empty(py);
    for o in &spec.obstacles {
        let item = match o {
            ObstacleSpec::Circle { center, radius } => {
                ("circle", center.clone(), *radius).into_bound_py_any(py)?
            }
            ObstacleSpec::Polygon(v) => ("polygon", v.clone()).into_bound_py_any(py)?,
            ObstacleSpec::Points { points, radius } => {
                ("points", points.clone(), *radius).into_bound_py_any(py)?
            }
            ObstacleSpec::Occupancy {
                reference,
                unknown_free,
                map,
            } => {
                let cells: Vec<u8> = map
                    .cells
                    .iter()
                    .map(|c| match c {
                        Cell::Free => 0,
                        Cell::Occupied => 1,
                        Cell::Unknown => 2,
                    })
                    .collect();
                let meta = (
                    map.yaml.to_string_lossy().into_owned(),
                    map.image.to_string_lossy().into_owned(),
                    (map.resolution, map.origin.x, map.origin.y, map.yaw),
                    (map.occupied_thresh, map.free_thresh, map.negate),
                    (map.width, map.height),
                    PyBytes::new(py, &cells),
                );
                ("occupancy", reference.clone(), *unknown_free, meta).into_bound_py_any(py)?
            }
        };
        obstacles.append(item)?;
    }
    let query = spec
        .query
        .as_ref()
        .map(|q| (q.start.clone(), q.goal.clone(), q.goal_point.clone()));
    (
        spec.name.clone(),
        (
            arm.base.clone(),
            arm.links.clone(),
            arm.link_radius,
            angles,
            arm.limits.clone(),
            arm.self_collision,
            arm.max_velocity.clone(),
            arm.max_acceleration.clone(),
        ),
        spec.workspace.clone(),
        obstacles,
        query,
    )
        .into_bound_py_any(py)
}

type ArmState = (
    Vec<f64>,
    Vec<f64>,
    f64,
    String,
    Option<Vec<Vec<f64>>>,
    bool,
    Option<Vec<f64>>,
    Option<Vec<f64>>,
);
type QueryState = (Option<Vec<f64>>, Option<Vec<f64>>, Option<Vec<f64>>);
type MapState<'py> = (
    String,
    String,
    (f64, f64, f64, f64),
    (f64, f64, bool),
    (usize, usize),
    Bound<'py, PyBytes>,
);

/// The spec a pickle state holds ([`spec_to_state`]'s inverse).
pub(crate) fn state_to_spec(state: &Bound<'_, PyAny>) -> PyResult<SceneSpec> {
    let bad = |what: &str| value_error(format!("not a cspace.Scene pickle state: {what}"));
    #[allow(clippy::type_complexity)]
    let (name, arm, workspace, obstacles, query): (
        Option<String>,
        ArmState,
        Option<(Vec<f64>, Vec<f64>)>,
        Vec<Bound<'_, PyAny>>,
        Option<QueryState>,
    ) = state.extract().map_err(|_| bad("its layout"))?;
    let mut specs = Vec::with_capacity(obstacles.len());
    for o in obstacles {
        let kind: String = o.get_item(0)?.extract()?;
        specs.push(match kind.as_str() {
            "circle" => {
                let (_, center, radius): (String, Vec<f64>, f64) = o.extract()?;
                ObstacleSpec::Circle { center, radius }
            }
            "polygon" => {
                let (_, v): (String, Vec<Vec<f64>>) = o.extract()?;
                ObstacleSpec::Polygon(v)
            }
            "points" => {
                let (_, points, radius): (String, Vec<Vec<f64>>, f64) = o.extract()?;
                ObstacleSpec::Points { points, radius }
            }
            "occupancy" => {
                let (_, reference, unknown_free, meta): (String, String, bool, MapState<'_>) =
                    o.extract()?;
                let (yaml, image, (resolution, ox, oy, yaw), (occ, free, negate), (w, h), cells) =
                    meta;
                let cells = cells
                    .as_bytes()
                    .iter()
                    .map(|b| match b {
                        0 => Ok(Cell::Free),
                        1 => Ok(Cell::Occupied),
                        2 => Ok(Cell::Unknown),
                        _ => Err(bad("an occupancy cell")),
                    })
                    .collect::<PyResult<Vec<_>>>()?;
                if w.checked_mul(h) != Some(cells.len()) {
                    return Err(bad("an occupancy map's size"));
                }
                ObstacleSpec::Occupancy {
                    reference,
                    unknown_free,
                    map: OccupancyMap {
                        yaml: yaml.into(),
                        image: image.into(),
                        resolution,
                        origin: nalgebra::Point2::new(ox, oy),
                        yaw,
                        occupied_thresh: occ,
                        free_thresh: free,
                        negate,
                        width: w,
                        height: h,
                        cells,
                    },
                }
            }
            _ => return Err(bad("an obstacle kind")),
        });
    }
    let (base, links, link_radius, angles, limits, self_collision, max_velocity, max_acceleration) =
        arm;
    Ok(SceneSpec {
        name,
        arm: cspace_scene::ArmSpec {
            base,
            links,
            link_radius,
            angles: convention_arg(&angles)?,
            limits,
            self_collision,
            max_velocity,
            max_acceleration,
        },
        workspace,
        obstacles: specs,
        query: query.map(|(start, goal, goal_point)| QuerySpec {
            start,
            goal,
            goal_point,
        }),
    })
}

/// `link_radius=`: a number.
pub(crate) fn link_radius_arg(r: &Bound<'_, PyAny>) -> PyResult<f64> {
    float_arg(r, "link_radius")
}
