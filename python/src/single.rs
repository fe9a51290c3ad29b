//! The one-point algorithms, with Pinocchio's names and argument order
//! `(model, data, q, v, a | tau)`.

use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;

use crate::arrays::{ArrayIn, array3, block, matrix, vector};
use crate::error::value_error;
use crate::model::{PyData, PyModel};

/// Three `(n, n)` matrices.
type Matrices3<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
);

/// Four `(n, n, n)` tensors.
type Tensors4<'py> = (
    Bound<'py, PyArray3<f64>>,
    Bound<'py, PyArray3<f64>>,
    Bound<'py, PyArray3<f64>>,
    Bound<'py, PyArray3<f64>>,
);

/// Inverse dynamics `tau = M(q) a + h(q, v)` (with the model's armature and friction).
#[pyfunction]
pub fn rnea<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: ArrayIn<'py>,
    v: ArrayIn<'py>,
    a: ArrayIn<'py>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let model = model.get();
    let ws = data.workspace(model)?;
    let (q, v, a) = (vector("q", &q)?, vector("v", &v)?, vector("a", &a)?);
    let tau = ws
        .inverse_dynamics(&model.inner, &q, &v, &a)
        .map_err(value_error)?;
    Ok(PyArray1::from_slice(py, tau))
}

/// The joint-space inertia matrix `M(q)`, both triangles (Pinocchio's `crba` fills the upper
/// one only).
#[pyfunction]
pub fn crba<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: ArrayIn<'py>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let model = model.get();
    let ws = data.workspace(model)?;
    let q = vector("q", &q)?;
    let m = ws.mass_matrix(&model.inner, &q).map_err(value_error)?;
    Ok(matrix(py, m))
}

/// Forward dynamics `ddq = M(q)^-1 (tau - h(q, v))`.
#[pyfunction]
pub fn aba<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: ArrayIn<'py>,
    v: ArrayIn<'py>,
    tau: ArrayIn<'py>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let model = model.get();
    let ws = data.workspace(model)?;
    let (q, v, tau) = (vector("q", &q)?, vector("v", &v)?, vector("tau", &tau)?);
    let ddq = ws
        .forward_dynamics(&model.inner, &q, &v, &tau)
        .map_err(value_error)?;
    Ok(PyArray1::from_slice(py, ddq))
}

/// `(dtau_dq, dtau_dv, dtau_da)`, `J[i, j] = d tau_i / d x_j` (exact, by dual numbers).
#[pyfunction]
pub fn compute_rnea_derivatives<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: ArrayIn<'py>,
    v: ArrayIn<'py>,
    a: ArrayIn<'py>,
) -> PyResult<Matrices3<'py>> {
    let model = model.get();
    let ws = data.workspace(model)?;
    let (q, v, a) = (vector("q", &q)?, vector("v", &v)?, vector("a", &a)?);
    let lin = ws
        .linearize(&model.inner, &q, &v, &a)
        .map_err(value_error)?;
    Ok((matrix(py, &lin.c), matrix(py, &lin.b), matrix(py, &lin.a)))
}

/// `(ddq_dq, ddq_dv, ddq_dtau)` of the forward dynamics at `(q, v, tau)`; `ddq_dtau = M^-1`.
/// They are the lower blocks of the state-space `F`, `G` (eq. 12-13).
#[pyfunction]
pub fn compute_aba_derivatives<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: ArrayIn<'py>,
    v: ArrayIn<'py>,
    tau: ArrayIn<'py>,
) -> PyResult<Matrices3<'py>> {
    let model = model.get();
    let n = model.inner.dof();
    let ws = data.workspace(model)?;
    let (q, v, tau) = (vector("q", &q)?, vector("v", &v)?, vector("tau", &tau)?);
    let ss = ws
        .state_space(&model.inner, &q, &v, &tau)
        .map_err(value_error)?;
    Ok((
        block(py, &ss.f, (n, 0), (n, n)),
        block(py, &ss.f, (n, n), (n, n)),
        block(py, &ss.g, (n, 0), (n, n)),
    ))
}

/// `(d2tau_dq2, d2tau_dqdv, d2tau_dv2, dM_dq)`, each `(n, n, n)`:
/// `T[i, j, k] = d2 tau_i / dx_j dx_k`, `dM_dq[i, j, k] = d M_ij / d q_k`.
#[pyfunction]
pub fn compute_rnea_second_order_derivatives<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    mut data: PyRefMut<'py, PyData>,
    q: ArrayIn<'py>,
    v: ArrayIn<'py>,
    a: ArrayIn<'py>,
) -> PyResult<Tensors4<'py>> {
    let model = model.get();
    let n = model.inner.dof();
    let ws = data.workspace(model)?;
    let (q, v, a) = (vector("q", &q)?, vector("v", &v)?, vector("a", &a)?);
    let so = ws
        .second_order(&model.inner, &q, &v, &a)
        .map_err(value_error)?;
    // The dynamics crate's tensors are row-major `[i][j][k]` with the torque first: numpy's
    // C order of the same indices.
    let t = |x: &dynamics::Tensor3| array3(py, (n, n, n), x.as_slice().to_vec());
    Ok((
        t(&so.d2tau_dq2)?,
        t(&so.d2tau_dq_dqd)?,
        t(&so.d2tau_dqd2)?,
        t(&so.dm_dq)?,
    ))
}
