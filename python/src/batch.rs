//! The batch forms on `(N, n)` arrays, for data generation and learning: the points split
//! over rayon's threads (one workspace per task), the GIL released meanwhile.

use std::sync::Arc;

use dynamics::{DynamicsError, Model, Workspace};
use numpy::{PyArray2, PyArray3};
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::arrays::{ArrayIn, array2, array3, same_rows, write_block, write_rows};
use crate::error::value_error;
use crate::model::PyModel;

/// Points per rayon task at least: a workspace per task stays cheap next to its points.
const MIN_POINTS_PER_TASK: usize = 32;

/// `f(workspace, k, outputs of point k)` for every point `k < points`; `widths[o]` entries of
/// output `o` per point. The first failing point (lowest index) is the error, named by index.
fn par_points<F>(
    model: &Model,
    points: usize,
    widths: &[usize],
    f: F,
) -> Result<Vec<Vec<f64>>, String>
where
    F: Fn(&mut Workspace, usize, &mut [&mut [f64]]) -> Result<(), DynamicsError> + Sync,
{
    let mut outs: Vec<Vec<f64>> = widths.iter().map(|w| vec![0.0; w * points]).collect();
    {
        // One vector of output slices per point, so the points can go to threads freely.
        let mut per_point: Vec<Vec<&mut [f64]>> = (0..points).map(|_| Vec::new()).collect();
        for (out, &w) in outs.iter_mut().zip(widths) {
            if w == 0 {
                continue;
            }
            for (slot, chunk) in per_point.iter_mut().zip(out.chunks_mut(w)) {
                slot.push(chunk);
            }
        }
        let failures: Vec<(usize, DynamicsError)> = per_point
            .into_par_iter()
            .enumerate()
            .with_min_len(MIN_POINTS_PER_TASK)
            .map_init(
                || Workspace::new(model),
                |ws, (k, mut slots)| f(ws, k, &mut slots).err().map(|e| (k, e)),
            )
            .flatten()
            .collect();
        if let Some((k, e)) = failures.into_iter().min_by_key(|(k, _)| *k) {
            return Err(format!("point {k}: {e}"));
        }
    }
    Ok(outs)
}

/// Row `k` of a row-major table of `n` columns.
fn row(x: &[f64], n: usize, k: usize) -> &[f64] {
    &x[k * n..(k + 1) * n]
}

/// The model, its dof, the number of points and the three `(N, n)` inputs, copied.
struct Inputs {
    model: Arc<Model>,
    n: usize,
    points: usize,
    xs: [Vec<f64>; 3],
}

fn inputs(model: &Bound<'_, PyModel>, args: [(&str, &ArrayIn<'_>); 3]) -> PyResult<Inputs> {
    let model = model.get().inner.clone();
    let n = model.dof();
    let (points, xs) = same_rows(args, n)?;
    Ok(Inputs {
        model,
        n,
        points,
        xs,
    })
}

/// [`crate::single::rnea`] at every row: `tau[k] = rnea(Q[k], V[k], A[k])`, `(N, n)`.
#[pyfunction]
#[pyo3(name = "rnea_batch")]
pub fn rnea_batch<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: ArrayIn<'py>,
    v: ArrayIn<'py>,
    a: ArrayIn<'py>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let Inputs {
        model,
        n,
        points,
        xs: [q, v, a],
    } = inputs(model, [("Q", &q), ("V", &v), ("A", &a)])?;
    let mut outs = py
        .detach(|| {
            par_points(&model, points, &[n], |ws, k, out| {
                let tau =
                    ws.inverse_dynamics(&model, row(&q, n, k), row(&v, n, k), row(&a, n, k))?;
                out[0].copy_from_slice(tau);
                Ok(())
            })
        })
        .map_err(value_error)?;
    array2(py, (points, n), outs.remove(0))
}

/// [`crate::single::aba`] at every row, `(N, n)`.
#[pyfunction]
pub fn aba_batch<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: ArrayIn<'py>,
    v: ArrayIn<'py>,
    tau: ArrayIn<'py>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let Inputs {
        model,
        n,
        points,
        xs: [q, v, tau],
    } = inputs(model, [("Q", &q), ("V", &v), ("TAU", &tau)])?;
    let mut outs = py
        .detach(|| {
            par_points(&model, points, &[n], |ws, k, out| {
                let ddq =
                    ws.forward_dynamics(&model, row(&q, n, k), row(&v, n, k), row(&tau, n, k))?;
                out[0].copy_from_slice(ddq);
                Ok(())
            })
        })
        .map_err(value_error)?;
    array2(py, (points, n), outs.remove(0))
}

/// Three `(N, n, n)` arrays.
type Tensors3<'py> = (
    Bound<'py, PyArray3<f64>>,
    Bound<'py, PyArray3<f64>>,
    Bound<'py, PyArray3<f64>>,
);

/// Three outputs of `n * n` per point as `(N, n, n)` arrays.
fn three<'py>(
    py: Python<'py>,
    points: usize,
    n: usize,
    outs: Vec<Vec<f64>>,
) -> PyResult<Tensors3<'py>> {
    let mut it = outs.into_iter();
    let mut next = || array3(py, (points, n, n), it.next().unwrap_or_default());
    Ok((next()?, next()?, next()?))
}

/// [`crate::single::compute_rnea_derivatives`] at every row: `(dtau_dq, dtau_dv, dtau_da)`,
/// each `(N, n, n)`.
#[pyfunction]
pub fn compute_rnea_derivatives_batch<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: ArrayIn<'py>,
    v: ArrayIn<'py>,
    a: ArrayIn<'py>,
) -> PyResult<Tensors3<'py>> {
    let Inputs {
        model,
        n,
        points,
        xs: [q, v, a],
    } = inputs(model, [("Q", &q), ("V", &v), ("A", &a)])?;
    let outs = py
        .detach(|| {
            par_points(&model, points, &[n * n; 3], |ws, k, out| {
                let lin = ws.linearize(&model, row(&q, n, k), row(&v, n, k), row(&a, n, k))?;
                write_rows(&lin.c, out[0]);
                write_rows(&lin.b, out[1]);
                write_rows(&lin.a, out[2]);
                Ok(())
            })
        })
        .map_err(value_error)?;
    three(py, points, n, outs)
}

/// [`crate::single::compute_aba_derivatives`] at every row: `(ddq_dq, ddq_dv, ddq_dtau)`,
/// each `(N, n, n)`.
#[pyfunction]
pub fn compute_aba_derivatives_batch<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: ArrayIn<'py>,
    v: ArrayIn<'py>,
    tau: ArrayIn<'py>,
) -> PyResult<Tensors3<'py>> {
    let Inputs {
        model,
        n,
        points,
        xs: [q, v, tau],
    } = inputs(model, [("Q", &q), ("V", &v), ("TAU", &tau)])?;
    let outs = py
        .detach(|| {
            par_points(&model, points, &[n * n; 3], |ws, k, out| {
                let ss = ws.state_space(&model, row(&q, n, k), row(&v, n, k), row(&tau, n, k))?;
                write_block(&ss.f, (n, 0), (n, n), out[0]);
                write_block(&ss.f, (n, n), (n, n), out[1]);
                write_block(&ss.g, (n, 0), (n, n), out[2]);
                Ok(())
            })
        })
        .map_err(value_error)?;
    three(py, points, n, outs)
}
