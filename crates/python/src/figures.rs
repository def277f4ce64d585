//! What `cspace.plot` needs from the crates, so that its figures and the CLI's agree by
//! construction: the palette (`cspace_plot::palette`, one home for the colours), the seam
//! splitting of C-space paths (`cspace_plot::split_polyline`), the map's sample angles and the
//! circle tree's circles.

use crate::value_error;
use cspace_arm::JointKind;
use cspace_plot::palette;
use nalgebra::Point2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// `cspace_plot::palette` as `{name: (r, g, b)}` (bytes), plus `"links"`: the link colours
/// in order.
pub(crate) fn palette_dict(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let out = PyDict::new(py);
    let named = [
        ("background", palette::BACKGROUND),
        ("text", palette::TEXT),
        ("obstacle", palette::OBSTACLE),
        ("obstacle_outline", palette::OBSTACLE_OUTLINE),
        ("collision", palette::COLLISION),
        ("colliding", palette::COLLIDING),
        ("joint", palette::JOINT),
        ("end_effector", palette::END_EFFECTOR),
        ("configuration", palette::CONFIGURATION),
        ("tree_circle", palette::TREE_CIRCLE),
        ("tree_hit", palette::TREE_HIT),
        ("reach", palette::REACH),
        ("free", palette::FREE),
        ("blocked", palette::BLOCKED),
        ("unreachable", palette::UNREACHABLE),
        ("roadmap", palette::ROADMAP),
        ("path", palette::PATH),
        ("start", palette::START),
        ("goal", palette::GOAL),
    ];
    for (name, c) in named {
        out.set_item(name, (c.0, c.1, c.2))?;
    }
    let links: Vec<(u8, u8, u8)> = palette::LINKS.iter().map(|c| (c.0, c.1, c.2)).collect();
    out.set_item("links", links)?;
    Ok(out)
}

/// The kind of axis `joint` of `arm`.
fn axis(arm: &cspace_arm::PlanarArm, joint: usize) -> JointKind {
    match arm.limits().get(joint).copied().flatten() {
        Some(l) => JointKind::Limited { lo: l.lo, hi: l.hi },
        None => JointKind::Wrapping,
    }
}

/// The plotted joints `(a, b)` of a map or path: `joints`, default `(0, 1)`, checked.
pub(crate) fn plot_joints(
    arm: &cspace_arm::PlanarArm,
    joints: Option<(usize, usize)>,
) -> PyResult<(usize, usize)> {
    let (a, b) = joints.unwrap_or((0, 1));
    let dof = arm.dof();
    if dof < 2 {
        return Err(value_error(format!(
            "a {dof}-joint arm has no 2-D C-space map"
        )));
    }
    if a >= dof || b >= dof || a == b {
        return Err(value_error(format!(
            "joints: ({a}, {b}): two different joints of the arm's {dof} (0-based)"
        )));
    }
    Ok((a, b))
}

/// `imshow`'s `extent` `(left, right, bottom, top)` for the map of joints `(a, b)` at
/// `resolution` drawn as `grid.T` with `origin="lower"` (θa across, θb up): each cell centred
/// on its sample angle (`cspace_map::Axis::angle`), so the extent reaches half a cell past
/// the first and last samples.
pub(crate) fn map_extent(
    arm: &cspace_arm::PlanarArm,
    resolution: usize,
    joints: (usize, usize),
) -> (f64, f64, f64, f64) {
    let span = |joint: usize| {
        let ax = cspace_map::Axis {
            joint,
            kind: axis(arm, joint),
        };
        let half = 0.5 * ax.spacing(resolution);
        (
            ax.angle(0, resolution) - half,
            ax.angle(resolution - 1, resolution) + half,
        )
    };
    let (l, r) = span(joints.0);
    let (b, t) = span(joints.1);
    (l, r, b, t)
}

/// A path's waypoints on joints `(a, b)` cut where they cross the 0/2π seam of a wrapping
/// joint, as the CLI draws them: a list of `(M, 2)` arrays inside the plot.
pub(crate) fn split_path<'py>(
    py: Python<'py>,
    arm: &cspace_arm::PlanarArm,
    configs: &[Vec<f64>],
    joints: (usize, usize),
) -> PyResult<Bound<'py, PyList>> {
    let points: Vec<Point2<f64>> = configs
        .iter()
        .map(|q| Point2::new(q[joints.0], q[joints.1]))
        .collect();
    let axes = [axis(arm, joints.0), axis(arm, joints.1)];
    let out = PyList::empty(py);
    for line in cspace_plot::split_polyline(&points, axes) {
        let n = line.len();
        let flat: Vec<f64> = line.iter().flat_map(|p| [p.x, p.y]).collect();
        out.append(flat.into_pyarray(py).reshape([n, 2])?)?;
    }
    Ok(out)
}

/// Circles `(N, 3)` `[x, y, r]` and whether each touches an obstacle.
pub(crate) type Circles<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<bool>>);

/// The circle tree's circles at level `depth` for the arm at `q`: `(N, 3)` `[x, y, r]` and
/// whether each touches an obstacle.
pub(crate) fn tree_circles<'py>(
    py: Python<'py>,
    scene: &cspace_scene::Scene,
    q: &[f64],
    depth: u32,
) -> PyResult<Circles<'py>> {
    let tree = cspace_collision::CircleTree::new(scene.world(), depth)
        .map_err(|e| value_error(format!("depth: {e}")))?;
    let overlay = cspace_plot::CircleOverlay::from_tree(&tree, q, depth);
    let n = overlay.circles.len();
    let flat: Vec<f64> = overlay
        .circles
        .iter()
        .flat_map(|c| [c.center.x, c.center.y, c.radius])
        .collect();
    let hits: Vec<bool> = overlay.circles.iter().map(|c| c.hit).collect();
    Ok((
        flat.into_pyarray(py).reshape([n, 3])?,
        hits.into_pyarray(py),
    ))
}

/// `cspace.plot._repr_png(obj)`: PNG bytes, or `None` when matplotlib is not installed.
pub(crate) fn repr_png<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Option<Bound<'py, PyAny>>> {
    let py = obj.py();
    match py.import("cspace.plot") {
        Ok(plot) => plot.call_method1("_repr_png", (obj,)).map(Some),
        Err(e) if e.is_instance_of::<pyo3::exceptions::PyImportError>(py) => Ok(None),
        Err(e) => Err(e),
    }
}

/// `cspace._html.repr_html(obj)`: the notebook's HTML view (its picture needs matplotlib, its
/// table does not).
pub(crate) fn repr_html(obj: &Bound<'_, PyAny>) -> PyResult<String> {
    obj.py()
        .import("cspace._html")?
        .call_method1("repr_html", (obj,))?
        .extract()
}
