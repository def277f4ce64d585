//! The `Checker` class: collision checks on NumPy arrays.

use crate::args::{ROWS_PER_TASK, describe_type, parse_backend};
use crate::scene::Scene;
use crate::value_error;
use cspace_collision::{Backend, Clearances, CollisionChecker, CollisionReport, Hit, Verdicts};
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray2};
use pyo3::IntoPyObjectExt;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rayon::prelude::*;

/// A collision checker over a scene, from `Scene.checker(backend, depth)`.
///
/// `collides(q)` answers one configuration, `collides_many(Q)` an `(N, dof)` array of them in
/// parallel without holding the GIL; `contacts(q)` lists what touches, `clearance(q)` gives the
/// distance to the nearest obstacle (exact back ends). Configurations are checked as the CLI
/// checks `--theta`: one finite angle per joint, within the joint limits.
#[pyclass(frozen, module = "cspace")]
pub(crate) struct Checker {
    pub(crate) scene: Scene,
    pub(crate) checker: Box<dyn CollisionChecker>,
    pub(crate) depth: Option<u32>,
}

impl Checker {
    /// The checker `backend` (`depth` for the tree only) over `scene`.
    pub(crate) fn new(scene: &Scene, backend: &str, depth: Option<i64>) -> PyResult<Self> {
        let kind = parse_backend(backend, depth)?;
        let checker = kind.build(scene.scene.world());
        let depth = match kind {
            Backend::Tree { depth } => Some(depth),
            _ => None,
        };
        Ok(Self {
            scene: Scene {
                scene: scene.scene.clone(),
            },
            checker,
            depth,
        })
    }

    fn report(&self, q: &Bound<'_, PyAny>) -> PyResult<CollisionReport> {
        let q = self.scene.configuration(q, "q")?;
        Ok(self.checker.report(&q))
    }
}

#[pymethods]
impl Checker {
    /// The back end: `"tree"`, `"exact"` or `"parry"`.
    #[getter]
    fn backend(&self) -> &'static str {
        self.checker.name()
    }

    /// The circle tree's depth (study numbering), or `None` for the other back ends.
    #[getter]
    fn depth(&self) -> Option<u32> {
        self.depth
    }

    /// The number of joints a configuration has.
    #[getter]
    fn dof(&self) -> usize {
        self.scene.scene.arm.dof()
    }

    /// What the verdicts guarantee: `"exact"` (a contact is reported exactly when a link
    /// touches), `"conservative"` (no contact is ever missed; a reported one lies within the
    /// back end's margin, as the circle tree's) or `"approximate"`.
    #[getter]
    fn verdicts(&self) -> &'static str {
        match self.checker.verdicts() {
            Verdicts::Exact => "exact",
            Verdicts::Conservative(_) => "conservative",
            Verdicts::Approximate => "approximate",
        }
    }

    /// What distances the back end computes: `"exact"`, `"lower-bound"` or `"none"` (then
    /// `clearance` raises).
    #[getter]
    fn clearances(&self) -> &'static str {
        match self.checker.clearances() {
            Clearances::Exact => "exact",
            Clearances::LowerBound => "lower-bound",
            Clearances::None => "none",
        }
    }

    /// Whether the arm at configuration `q` (any 1-D sequence of `dof` angles, radians)
    /// touches an obstacle (or itself, with self-collision on).
    fn collides(&self, q: &Bound<'_, PyAny>) -> PyResult<bool> {
        let q = self.scene.configuration(q, "q")?;
        Ok(self.checker.collides(&q))
    }

    /// The verdicts for every row of `Q`, an `(N, dof)` array of configurations: a `bool` array
    /// `(N,)`. Other numeric dtypes and non-contiguous arrays are converted to contiguous
    /// float64; the rows are checked in parallel with the GIL released, in blocks through the
    /// back end's batch entry point (several rows per SIMD lane group for exact and the tree
    /// in worlds of at most 32 discs; one row at a time otherwise), with the same verdicts as
    /// `collides` row by row.
    #[allow(non_snake_case)]
    fn collides_many<'py>(
        &self,
        py: Python<'py>,
        Q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let dof = self.dof();
        let np = py.import("numpy")?;
        let arr = np.call_method1("asarray", (Q,)).map_err(|e| {
            value_error(format!(
                "Q: expected an (N, {dof}) array of angles, got {}: {e}",
                describe_type(Q)
            ))
        })?;
        let kind: String = arr.getattr("dtype")?.getattr("kind")?.extract()?;
        if !matches!(kind.as_str(), "f" | "i" | "u") {
            return Err(value_error(format!(
                "Q: expected an (N, {dof}) array of real numbers, got dtype {}",
                arr.getattr("dtype")?
            )));
        }
        let ndim: usize = arr.getattr("ndim")?.extract()?;
        let shape: Vec<usize> = arr.getattr("shape")?.extract()?;
        if ndim != 2 || shape[1] != dof {
            return Err(value_error(format!(
                "Q: expected shape (N, {dof}) (one row per configuration), got {:?}",
                PyTuple::new(py, &shape)?.to_string()
            )));
        }
        let kwargs = PyDict::new(py);
        kwargs.set_item("dtype", np.getattr("float64")?)?;
        let arr = np.call_method("ascontiguousarray", (arr,), Some(&kwargs))?;
        let arr: PyReadonlyArray2<'py, f64> = arr.extract()?;
        let flat = arr.as_slice().map_err(|e| value_error(format!("Q: {e}")))?;
        let scene = &self.scene.scene;
        let checker = self.checker.as_ref();
        let n = flat.len() / dof.max(1);
        let verdicts = crate::parallel::detach(py, || -> Result<Vec<bool>, usize> {
            // One pass: each row is checked as `--theta` is checked (finite, within limits)
            // and then for collisions, in blocks of rows per task so that rayon's splitting
            // costs nothing per row. A bad row marks its block; the first bad row is then
            // found in order, so the error names the same row on any thread count.
            let mut out = vec![false; n];
            let any_bad = out
                .par_chunks_mut(ROWS_PER_TASK)
                .zip(flat.par_chunks(ROWS_PER_TASK * dof.max(1)))
                .map(|(verdicts, rows)| {
                    let bad = rows
                        .chunks_exact(dof.max(1))
                        .any(|q| scene.check_configuration("Q", q).is_err());
                    // A good block goes through the batch entry point (vectorized where the
                    // back end has a batch path, the same verdicts as one row at a time).
                    if !bad {
                        checker.collides_batch(rows, verdicts);
                    }
                    bad
                })
                .reduce(|| false, |a, b| a | b);
            if any_bad {
                let row = flat
                    .chunks_exact(dof.max(1))
                    .position(|q| scene.check_configuration("Q", q).is_err())
                    .unwrap_or(0);
                return Err(row);
            }
            Ok(out)
        })?;
        match verdicts {
            Ok(v) => Ok(v.into_pyarray(py)),
            Err(row) => {
                let q = &flat[row * dof..(row + 1) * dof];
                Err(self
                    .scene
                    .check(q, &format!("Q[{row}]"))
                    .err()
                    .unwrap_or_else(|| value_error(format!("Q[{row}]: not a configuration"))))
            }
        }
    }

    /// The clearance of every row of `Q` (`(N, dof)`), as `clearance` gives it, in parallel
    /// with the GIL released: a float64 array `(N,)`, `inf` where there is nothing to touch.
    /// Exact back ends only.
    #[allow(non_snake_case)]
    fn clearance_many<'py>(
        &self,
        py: Python<'py>,
        Q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if self.checker.clearances() != Clearances::Exact {
            return Err(value_error(format!(
                "clearance_many: the {} back end computes no distances: use \"exact\" or \"parry\"",
                self.checker.name()
            )));
        }
        let dof = self.dof();
        let (flat, n) = crate::args::rows_arg(Q, "Q", dof, "angles")?;
        for (i, q) in flat.chunks_exact(dof.max(1)).enumerate() {
            self.scene.check(q, &format!("Q[{i}]"))?;
        }
        let checker = self.checker.as_ref();
        let out = crate::parallel::detach(py, || {
            flat.par_chunks(dof.max(1))
                .map(|q| checker.report(q).clearance.unwrap_or(f64::INFINITY))
                .collect::<Vec<f64>>()
        })?;
        debug_assert_eq!(out.len(), n);
        Ok(out.into_pyarray(py))
    }

    /// Whether the motion from `a` to `b` (the short way round each wrapping joint) is free, as
    /// the planners check an edge: `edges="certified"` (the whole motion, from clearance
    /// bounds; exact back ends) or `"discrete"` (configurations every `resolution` radians).
    #[pyo3(signature = (a, b, edges = "certified", resolution = None))]
    fn motion_valid(
        &self,
        py: Python<'_>,
        a: &Bound<'_, PyAny>,
        b: &Bound<'_, PyAny>,
        edges: &str,
        resolution: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<bool> {
        let a = self.scene.configuration(a, "a")?;
        let b = self.scene.configuration(b, "b")?;
        let resolution = crate::args::opt_float(resolution, "resolution")?;
        let mode = match (edges, resolution) {
            ("certified", None) => cspace_prm::EdgeMode::Certified,
            ("certified", Some(_)) => {
                return Err(value_error(
                    "resolution: the step of discrete edges: give it with edges=\"discrete\"",
                ));
            }
            ("discrete", r) => cspace_prm::EdgeMode::Discrete {
                resolution: r.unwrap_or(cspace_prm::EdgeMode::DEFAULT_RESOLUTION),
            },
            (other, _) => {
                return Err(value_error(format!(
                    "edges: unknown edge mode `{other}`: expected certified or discrete"
                )));
            }
        };
        let checker = self.checker.as_ref();
        let mut validator = cspace_prm::MotionValidator::new(checker, mode)
            .map_err(|e| value_error(format!("edges: {e}")))?;
        crate::parallel::detach(py, || {
            validator.is_valid(&a) && validator.is_valid(&b) && validator.motion_valid(&a, &b)
        })
    }

    /// Every obstacle contact at `q` as `(link, obstacle)` pairs, 0-based, sorted (links from
    /// the base; obstacles in file order). Empty when `q` is free of obstacles.
    fn contacts(&self, q: &Bound<'_, PyAny>) -> PyResult<Vec<(usize, usize)>> {
        Ok(self
            .report(q)?
            .contacts
            .iter()
            .filter_map(|c| match c.with {
                Hit::Obstacle(o) => Some((c.link, o)),
                Hit::Link(_) => None,
            })
            .collect())
    }

    /// Every self-collision at `q` as `(link, other_link)` pairs with `link < other_link`.
    fn self_contacts(&self, q: &Bound<'_, PyAny>) -> PyResult<Vec<(usize, usize)>> {
        Ok(self
            .report(q)?
            .contacts
            .iter()
            .filter_map(|c| match c.with {
                Hit::Link(l) if c.link < l => Some((c.link, l)),
                _ => None,
            })
            .collect())
    }

    /// The smallest distance (metres) between the arm at `q` and anything it could touch, `0`
    /// in contact; `None` when there is nothing to touch. Exact back ends only: the circle tree
    /// computes no distances and raises `ValueError`.
    fn clearance(&self, q: &Bound<'_, PyAny>) -> PyResult<Option<f64>> {
        let report = self.report(q)?;
        if self.checker.clearances() == Clearances::None {
            return Err(value_error(format!(
                "clearance: the {} back end computes no distances: use \"exact\" or \"parry\"",
                self.checker.name()
            )));
        }
        match report.clearance {
            Some(c) if c.is_finite() => Ok(Some(c)),
            Some(_) => Ok(None),
            None => Err(value_error(format!(
                "clearance: the {} back end computes no distances: use \"exact\" or \"parry\"",
                self.checker.name()
            ))),
        }
    }

    /// Pickles as its scene, back end and depth (a checker holds nothing else).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let me = slf.get();
        let restore = py.get_type::<Checker>().getattr("_restore")?;
        let scene = Bound::new(
            py,
            Scene {
                scene: me.scene.scene.clone(),
            },
        )?;
        (restore, (scene, me.checker.name(), me.depth)).into_bound_py_any(py)
    }

    /// Rebuilds a pickled checker (see `__reduce__`).
    #[staticmethod]
    fn _restore(scene: &Scene, backend: &str, depth: Option<i64>) -> PyResult<Checker> {
        Checker::new(scene, backend, depth)
    }

    /// Checkers are immutable: a copy is the checker itself.
    fn __copy__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    /// Checkers are immutable: a deep copy is the checker itself.
    fn __deepcopy__<'py>(slf: PyRef<'py, Self>, _memo: &Bound<'py, PyAny>) -> PyRef<'py, Self> {
        slf
    }

    fn __repr__(&self) -> String {
        match self.depth {
            Some(d) => format!(
                "Checker(backend=\"tree\", depth={d}, scene={:?})",
                self.scene.scene.name
            ),
            None => format!(
                "Checker(backend={:?}, scene={:?})",
                self.checker.name(),
                self.scene.scene.name
            ),
        }
    }
}
