//! `Plan.trajectory(...)`: the time-optimal motion along a planned path under joint limits
//! (`cspace_prm::time_parameterize`), as `cspace plan --trajectory` computes it, returned as
//! NumPy arrays equal to the rows of its `trajectory.csv`.

use cspace_collision::Exact;
use cspace_prm::{EdgeMode, MotionValidator, Path, PathReport, TrajectoryParams};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A timed motion along a plan's path, from `Plan.trajectory(...)`: `t` (N,) seconds, `q`, `v`,
/// `a` (N, dof) positions, velocities and accelerations at those times (every `dt` seconds,
/// the last row at `duration` exactly), as the rows of `cspace plan --trajectory`'s
/// `trajectory.csv`; `certified` says whether the whole timed motion is proven collision-free.
#[pyclass(frozen, module = "cspace")]
pub struct Trajectory {
    t: Vec<f64>,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    dof: usize,
    duration: f64,
    dt: f64,
    certified: bool,
    blends: usize,
    stops: usize,
    params: TrajectoryParams,
}

/// A limit argument: one number for every joint, or one per joint.
fn limits(value: Option<&Bound<'_, PyAny>>, name: &str, dof: usize) -> PyResult<Option<Vec<f64>>> {
    let Some(value) = value else {
        return Ok(None);
    };
    if let Ok(x) = value.extract::<f64>() {
        return Ok(Some(vec![x; dof]));
    }
    let values = value.extract::<Vec<f64>>().map_err(|_| {
        PyValueError::new_err(format!(
            "{name}: expected a number or a sequence of {dof} numbers (one per joint)"
        ))
    })?;
    if values.len() != dof {
        return Err(PyValueError::new_err(format!(
            "{name}: {} values for an arm of {dof} joints: give one number for every joint, or \
             one per joint",
            values.len()
        )));
    }
    Ok(Some(values))
}

/// The trajectory of a plan's path in `scene`, its blends checked in `edges` (the plan's).
#[allow(clippy::too_many_arguments)]
pub(crate) fn of_plan(
    py: Python<'_>,
    scene: &cspace_scene::Scene,
    report: &PathReport,
    edges: EdgeMode,
    max_velocity: Option<&Bound<'_, PyAny>>,
    max_acceleration: Option<&Bound<'_, PyAny>>,
    dt: f64,
    blend: f64,
) -> PyResult<Trajectory> {
    let dof = scene.arm.dof();
    let mut params = TrajectoryParams::new(scene.rate_limits());
    if let Some(v) = limits(max_velocity, "max_velocity", dof)? {
        params.limits.max_velocity = v;
    }
    if let Some(a) = limits(max_acceleration, "max_acceleration", dof)? {
        params.limits.max_acceleration = a;
    }
    params.blend = blend;
    params
        .validate(dof)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(PyValueError::new_err(format!(
            "dt: {dt}: the step between samples must be a finite number of seconds > 0"
        )));
    }
    let path = Path {
        configs: report.configs.clone(),
        length: report.length,
        length_before_smoothing: report.length_before_smoothing,
    };
    // As `cspace plan`: the checker it planned with.
    let exact = Exact::new(scene.world().within_reach());
    let (trajectory, samples) = py
        .detach(|| {
            let mut v = MotionValidator::new(&exact, edges)?;
            let trajectory = cspace_prm::time_parameterize(&path, &params, Some(&mut v))?;
            let samples = trajectory.sample(dt)?;
            Ok::<_, cspace_prm::PlanError>((trajectory, samples))
        })
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(Trajectory {
        t: samples.iter().map(|s| s.t).collect(),
        q: samples.iter().flat_map(|s| s.q.iter().copied()).collect(),
        v: samples.iter().flat_map(|s| s.v.iter().copied()).collect(),
        a: samples.iter().flat_map(|s| s.a.iter().copied()).collect(),
        dof,
        duration: trajectory.duration(),
        dt,
        certified: trajectory.certified(),
        blends: trajectory.blends(),
        stops: trajectory.stops(),
        params,
    })
}

impl Trajectory {
    fn rows<'py>(&self, py: Python<'py>, flat: &[f64]) -> PyResult<Bound<'py, PyArray2<f64>>> {
        flat.to_vec()
            .into_pyarray(py)
            .reshape([self.t.len(), self.dof])
    }
}

#[pymethods]
impl Trajectory {
    /// Sample times, seconds, shape `(N,)`: `0, dt, 2·dt, …` then `duration`.
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.t.clone().into_pyarray(py)
    }

    /// Joint positions, radians, shape `(N, dof)` (the path unwrapped: continuous).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.rows(py, &self.q)
    }

    /// Joint velocities, rad/s, shape `(N, dof)`.
    #[getter]
    fn v<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.rows(py, &self.v)
    }

    /// Joint accelerations, rad/s², shape `(N, dof)`.
    #[getter]
    fn a<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.rows(py, &self.a)
    }

    /// How long the motion takes, seconds.
    #[getter]
    fn duration(&self) -> f64 {
        self.duration
    }

    /// The sample step, seconds.
    #[getter]
    fn dt(&self) -> f64 {
        self.dt
    }

    /// Whether the whole timed motion is certified collision-free (certified edges).
    #[getter]
    fn certified(&self) -> bool {
        self.certified
    }

    /// Corners replaced by a blend.
    #[getter]
    fn blends(&self) -> usize {
        self.blends
    }

    /// Corners where the motion stops.
    #[getter]
    fn stops(&self) -> usize {
        self.stops
    }

    /// The joint speed limits used, rad/s.
    #[getter]
    fn max_velocity(&self) -> Vec<f64> {
        self.params.limits.max_velocity.clone()
    }

    /// The joint acceleration limits used, rad/s².
    #[getter]
    fn max_acceleration(&self) -> Vec<f64> {
        self.params.limits.max_acceleration.clone()
    }

    /// The corners' deviation bound, radians.
    #[getter]
    fn blend(&self) -> f64 {
        self.params.blend
    }

    /// The number of samples.
    fn __len__(&self) -> usize {
        self.t.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Trajectory(duration={:.4}, samples={}, certified={})",
            self.duration,
            self.t.len(),
            if self.certified { "True" } else { "False" }
        )
    }
}
