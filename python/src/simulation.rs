//! Scenarios, gain schedules and closed-loop studies: the simulation library's calls
//! (`GainProblem::solve`, `run_study`) with their results as numpy arrays.

use std::path::PathBuf;

use nalgebra::DMatrix;
use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::exceptions::PyOSError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sim::gains::SweepMethod;
use sim::robots::ModelRobot;
use sim::scenario::Scenario;
use sweep::GainSchedule;

use crate::arrays::{array2, array3};
use crate::error::{sim_error, value_error};

/// A tracking study: robot, trajectory, timing, cost, plants, controllers (a TOML scenario).
#[pyclass(frozen, name = "Scenario", module = "dualtrack")]
#[derive(Debug)]
pub struct PyScenario {
    inner: Scenario,
}

#[pymethods]
impl PyScenario {
    /// A scenario file; `OSError` when it cannot be read, `ValueError` naming the key when it
    /// is invalid.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        let inner = Scenario::from_file(&path).map_err(|e| {
            // The library reports an unreadable file as invalid input at `scenario`; Python
            // callers expect an OSError for it, with the same message.
            if std::fs::File::open(&path).is_err() || path.is_dir() {
                PyOSError::new_err(e.to_string())
            } else {
                sim_error(e)
            }
        })?;
        Ok(Self { inner })
    }

    /// The paper's PUMA-560 study, compiled in.
    #[staticmethod]
    fn builtin() -> PyResult<Self> {
        Ok(Self {
            inner: Scenario::builtin().map_err(sim_error)?,
        })
    }

    /// A scenario from TOML text.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        Ok(Self {
            inner: Scenario::from_toml(text).map_err(sim_error)?,
        })
    }

    /// The controller rate, Hz.
    #[getter]
    fn rate_hz(&self) -> f64 {
        self.inner.timing.rate_hz
    }

    /// The final time, s.
    #[getter]
    fn tf(&self) -> f64 {
        self.inner.trajectory.tf
    }

    /// The plants' names, in the scenario's order.
    #[getter]
    fn plants(&self) -> Vec<String> {
        self.inner.plants.iter().map(|p| p.name.clone()).collect()
    }

    /// The initial disturbance magnitudes, rad.
    #[getter]
    fn disturbances(&self) -> Vec<f64> {
        self.inner.disturbances.magnitudes.clone()
    }

    /// The controllers' names, in the scenario's order.
    #[getter]
    fn controllers(&self) -> Vec<String> {
        self.inner
            .controllers
            .iter()
            .map(|c| c.name().to_string())
            .collect()
    }
}

/// Gains along the nominal at the controller ticks: `tau = tau0 - K1 (x - x0)` (with `K2` the
/// terminal-constraint multiplier's gain).
#[pyclass(frozen, name = "GainSchedule", module = "dualtrack")]
#[derive(Debug)]
pub struct PyGainSchedule {
    inner: GainSchedule,
}

/// A list of equally shaped matrices as one `(N, rows, cols)` array.
fn stack<'py>(py: Python<'py>, ms: &[DMatrix<f64>]) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let (r, c) = ms.first().map_or((0, 0), |m| (m.nrows(), m.ncols()));
    let mut data = Vec::with_capacity(ms.len() * r * c);
    for m in ms {
        if (m.nrows(), m.ncols()) != (r, c) {
            return Err(value_error("gain matrices of different shapes"));
        }
        for i in 0..r {
            data.extend((0..c).map(|j| m[(i, j)]));
        }
    }
    array3(py, (ms.len(), r, c), data)
}

/// A list of equally long vectors as one `(N, len)` array.
fn rows<'py>(
    py: Python<'py>,
    vs: &[nalgebra::DVector<f64>],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let len = vs.first().map_or(0, |v| v.len());
    if vs.iter().any(|v| v.len() != len) {
        return Err(value_error("nominal vectors of different lengths"));
    }
    let data = vs.iter().flat_map(|v| v.iter().copied()).collect();
    array2(py, (vs.len(), len), data)
}

#[pymethods]
impl PyGainSchedule {
    /// Knot times `(N,)`.
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.t)
    }

    /// State feedback gains `(N, n, 2n)`.
    #[getter(K1)]
    fn k1<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        stack(py, &self.inner.k1)
    }

    /// Terminal-multiplier gains `(N, n, p)` (`p = 2n` with the terminal constraint, else 0).
    #[getter(K2)]
    fn k2<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        stack(py, &self.inner.k2)
    }

    /// Nominal states `(N, 2n)`.
    #[getter]
    fn x0<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows(py, &self.inner.x0)
    }

    /// Nominal torques `(N, n)`.
    #[getter]
    fn tau0<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows(py, &self.inner.tau0)
    }

    fn __len__(&self) -> usize {
        self.inner.t.len()
    }
}

/// The sweep method named in Python.
fn method_of(name: &str) -> PyResult<SweepMethod> {
    match name {
        "continuous" => Ok(SweepMethod::Continuous),
        "discrete" => Ok(SweepMethod::Discrete),
        other => Err(value_error(format!(
            "method must be \"continuous\" or \"discrete\", got {other:?}"
        ))),
    }
}

/// The optimal gain schedule of the scenario's cost along its nominal, with its control model
/// (the library's `GainProblem` that the scenario builds, solved; the GIL released).
#[pyfunction]
#[pyo3(signature = (scenario, method = "continuous"))]
pub fn gain_schedule(
    py: Python<'_>,
    scenario: &Bound<'_, PyScenario>,
    method: &str,
) -> PyResult<PyGainSchedule> {
    let method = method_of(method)?;
    let s = &scenario.get().inner;
    let inner = py
        .detach(|| {
            let robot = ModelRobot::from_spec(&s.robot)?;
            let nominal = sim::study::prepare(s, &robot)?;
            s.gain_problem(&robot.control, &nominal, method)?.solve()
        })
        .map_err(sim_error)?;
    Ok(PyGainSchedule { inner })
}

/// The whole study of the scenario (every controller on every plant and disturbance), without
/// writing files: a list of runs, each a dict of its metrics and its time series `t` `(K+1,)`,
/// `q`, `v` `(K+1, n)` and `tau` `(K, n)`.
#[pyfunction]
pub fn run<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyScenario>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    study(py, &scenario.get().inner)
}

/// One closed-loop run of the scenario: the controller named `controller` on plant number
/// `plant` from the initial disturbance `disturbance` (rad, along the scenario's direction);
/// the dict of [`run`].
#[pyfunction]
#[pyo3(signature = (scenario, controller, plant = 0, disturbance = 0.0))]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyScenario>,
    controller: &str,
    plant: usize,
    disturbance: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let mut s = scenario.get().inner.clone();
    s.controllers.retain(|c| c.name() == controller);
    if s.controllers.is_empty() {
        return Err(value_error(format!(
            "the scenario has no controller named {controller:?}"
        )));
    }
    let count = s.plants.len();
    let p = s.plants.get(plant).cloned().ok_or_else(|| {
        value_error(format!(
            "plant {plant} out of range: the scenario has {count}"
        ))
    })?;
    s.plants = vec![p];
    s.disturbances.magnitudes = vec![disturbance];
    s.disturbances.plot_magnitude = None;
    s.disturbances.plot_plant = None;
    let mut runs = study(py, &s)?;
    runs.pop()
        .ok_or_else(|| value_error("the study produced no run"))
}

/// [`sim::study::run_study`] (the GIL released) with every run as a dict.
fn study<'py>(py: Python<'py>, s: &Scenario) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let study = py
        .detach(|| {
            let robot = ModelRobot::from_spec(&s.robot)?;
            sim::study::run_study(s, &robot, false)
        })
        .map_err(sim_error)?;
    study.runs.iter().map(|r| run_dict(py, r)).collect()
}

/// One run's metrics and time series.
fn run_dict<'py>(py: Python<'py>, r: &sim::study::RunResult) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let m = &r.metrics;
    d.set_item("controller", &m.controller)?;
    d.set_item("plant", &m.plant)?;
    d.set_item("disturbance", m.disturbance)?;
    d.set_item("rms_position_error", m.rms_position_error)?;
    d.set_item("max_position_error", m.max_position_error)?;
    d.set_item("final_position_error", m.final_position_error)?;
    d.set_item("final_velocity_error", m.final_velocity_error)?;
    d.set_item(
        "peak_torque_ratio",
        PyArray1::from_slice(py, &m.peak_torque_ratio),
    )?;
    d.set_item("saturated_samples", m.saturated_samples)?;
    d.set_item("effort", m.effort)?;
    d.set_item(
        "diverged",
        m.diverged.as_ref().map(|v| (v.t, v.joint, v.what.clone())),
    )?;
    let tr = &r.trace;
    let n = tr.n;
    let ticks = tr.t.len();
    let (mut q, mut v) = (Vec::with_capacity(ticks * n), Vec::with_capacity(ticks * n));
    for k in 0..ticks {
        let x = tr.state(k);
        q.extend_from_slice(&x[..n]);
        v.extend_from_slice(&x[n..]);
    }
    d.set_item("t", PyArray1::from_slice(py, &tr.t))?;
    d.set_item("q", array2(py, (ticks, n), q)?)?;
    d.set_item("v", array2(py, (ticks, n), v)?)?;
    d.set_item(
        "tau",
        array2(py, (tr.tau.len() / n.max(1), n), tr.tau.clone())?,
    )?;
    Ok(d)
}
