//! `Model` and `Data`, as in Pinocchio: the model is immutable and shared; the data holds the
//! dynamics workspace one thread reuses from call to call, so a call allocates nothing but
//! its output arrays.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use dynamics::{Model, Workspace};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::error::{model_error, value_error};

/// A robot model (rigid bodies, with armature and friction where the model has them).
#[pyclass(frozen, name = "Model", module = "dualtrack")]
#[derive(Debug)]
pub struct PyModel {
    pub(crate) inner: Arc<Model>,
    /// The batch calls' workspaces, kept from call to call.
    pub(crate) pool: Arc<WorkspacePool>,
}

/// Workspaces of one model for the batch calls' tasks: a new workspace costs about 80 us (its
/// derivative buffers), as much as a few hundred `rnea` calls, so they are kept and reused.
#[derive(Debug, Default)]
pub struct WorkspacePool(Mutex<Vec<Box<Workspace>>>);

impl WorkspacePool {
    /// A workspace of `model`: a kept one, or a new one.
    pub fn take(&self, model: &Model) -> Box<Workspace> {
        let kept = self.0.lock().ok().and_then(|mut v| v.pop());
        kept.unwrap_or_else(|| Box::new(Workspace::new(model)))
    }

    /// Gives a workspace back for the next task.
    pub fn put(&self, ws: Box<Workspace>) {
        if let Ok(mut v) = self.0.lock() {
            v.push(ws);
        }
    }
}

#[pymethods]
impl PyModel {
    /// A model from a URDF file; `gravity` in the base frame (URDF carries none). Joint
    /// `<dynamics damping friction>` become viscous and Coulomb friction only with
    /// `friction=True`: Pinocchio's algorithms leave them out, and so do ours by default.
    #[staticmethod]
    #[pyo3(signature = (path, gravity = (0.0, 0.0, -9.81), friction = false))]
    fn from_urdf(path: PathBuf, gravity: (f64, f64, f64), friction: bool) -> PyResult<Self> {
        let model = dynamics::from_urdf_file(&path).map_err(model_error)?;
        let model = model
            .with_gravity([gravity.0, gravity.1, gravity.2])
            .map_err(model_error)?;
        Ok(Self::new(if friction {
            model
        } else {
            model.without_friction()
        }))
    }

    /// The PUMA-560 of the Robotics Toolbox: motor inertia referred to the joints (armature)
    /// and its viscous and Coulomb friction, each optional.
    #[staticmethod]
    #[pyo3(signature = (armature = true, friction = false))]
    fn puma560(armature: bool, friction: bool) -> PyResult<Self> {
        let full = puma560::try_model().map_err(model_error)?;
        let model = match (armature, friction) {
            (true, true) => full,
            (true, false) => full.without_friction(),
            (false, true) => full.without_armature(),
            (false, false) => full.rigid(),
        };
        Ok(Self::new(model))
    }

    /// Configuration size (all joints are one-degree-of-freedom joints: `nq == nv`).
    #[getter]
    fn nq(&self) -> usize {
        self.inner.dof()
    }

    /// Velocity size.
    #[getter]
    fn nv(&self) -> usize {
        self.inner.dof()
    }

    /// The names of the movable joints, in the order of q.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.inner
            .bodies()
            .iter()
            .map(|b| b.joint_name.clone())
            .collect()
    }

    /// Lower position limits (rad or m; -inf where the joint has none).
    #[getter]
    fn lower_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let l: Vec<f64> = self.inner.position_limits().iter().map(|p| p[0]).collect();
        PyArray1::from_vec(py, l)
    }

    /// Upper position limits.
    #[getter]
    fn upper_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let u: Vec<f64> = self.inner.position_limits().iter().map(|p| p[1]).collect();
        PyArray1::from_vec(py, u)
    }

    /// Torque (force) limits.
    #[getter]
    fn effort_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.torque_limits())
    }

    /// Gravity in the base frame.
    #[getter]
    fn gravity(&self) -> (f64, f64, f64) {
        let g = self.inner.gravity();
        (g[0], g[1], g[2])
    }

    /// A fresh workspace for this model.
    fn create_data(&self) -> PyData {
        PyData {
            ws: Box::new(Workspace::new(&self.inner)),
            model: self.inner.clone(),
        }
    }

    fn __repr__(&self) -> String {
        format!("Model(nq={}, nv={})", self.inner.dof(), self.inner.dof())
    }
}

impl PyModel {
    pub(crate) fn new(model: Model) -> Self {
        Self {
            inner: Arc::new(model),
            pool: Arc::default(),
        }
    }
}

/// The working memory of one model's algorithms (`model.create_data()`).
#[pyclass(name = "Data", module = "dualtrack")]
#[derive(Debug)]
pub struct PyData {
    /// Boxed: the workspace holds 32-byte-aligned dual numbers, and Python allocates its
    /// objects (where pyo3 places this struct) at 16 bytes.
    ws: Box<Workspace>,
    /// The model the workspace was sized for: a workspace must not meet another model.
    model: Arc<Model>,
}

impl PyData {
    /// The workspace, if `self` was created by `model`.
    pub(crate) fn workspace(&mut self, model: &PyModel) -> PyResult<&mut Workspace> {
        if !Arc::ptr_eq(&self.model, &model.inner) {
            return Err(value_error(
                "`data` was created by another model: use model.create_data()",
            ));
        }
        Ok(&mut self.ws)
    }
}

#[pymethods]
impl PyData {
    fn __repr__(&self) -> String {
        format!("Data(nv={})", self.ws.dof())
    }
}
