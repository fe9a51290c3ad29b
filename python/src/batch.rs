//! The batch forms on `(N, n)` arrays, for data generation and learning: the points split
//! over rayon's threads (one workspace per task), the GIL released meanwhile.

use std::ops::Range;
use std::sync::Arc;

use dynamics::{DynamicsError, Model, Workspace};
use numpy::{PyArray2, PyArray3};
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::arrays::{ArrayIn, array2, array3, same_rows, write_block, write_rows};
use crate::error::value_error;
use crate::model::{PyModel, WorkspacePool};

/// Points per rayon task at least: 64 of the cheapest call (about 15 us) are far more than a
/// task's scheduling cost.
const MIN_POINTS_PER_TASK: usize = 64;

/// Tasks per thread: enough to even out threads that the OS runs slower.
const TASKS_PER_THREAD: usize = 4;

/// `f(workspace, rows, outputs of those rows)` for consecutive blocks of rows covering
/// `0..points`; `widths[o]` entries of output `o` per point. Each task takes a workspace from
/// `pool` (a new workspace costs about 80 us, as much as a few hundred calls) and puts it
/// back. `f` names a failing row by its index in `0..points`; the lowest one is the error.
fn par_blocks<F>(
    model: &Model,
    pool: &WorkspacePool,
    points: usize,
    widths: &[usize],
    f: F,
) -> Result<Vec<Vec<f64>>, String>
where
    F: Fn(&mut Workspace, Range<usize>, &mut [&mut [f64]]) -> Result<(), (usize, DynamicsError)>
        + Sync,
{
    let per_task = points
        .div_ceil(rayon::current_num_threads() * TASKS_PER_THREAD)
        .max(MIN_POINTS_PER_TASK);
    let mut outs: Vec<Vec<f64>> = widths.iter().map(|w| vec![0.0; w * points]).collect();
    {
        // The output slices of each block of points, so the blocks can go to threads freely.
        let blocks = points.div_ceil(per_task);
        let mut per_block: Vec<Vec<&mut [f64]>> = (0..blocks).map(|_| Vec::new()).collect();
        for (out, &w) in outs.iter_mut().zip(widths) {
            let chunk = (w * per_task).max(1);
            for (slot, part) in per_block.iter_mut().zip(out.chunks_mut(chunk)) {
                slot.push(part);
            }
        }
        let failure = per_block
            .into_par_iter()
            .enumerate()
            .filter_map(|(b, mut parts)| {
                let mut ws = pool.take(model);
                let first = b * per_task;
                let last = (first + per_task).min(points);
                let result = f(&mut ws, first..last, &mut parts);
                pool.put(ws);
                result.err()
            })
            .min_by_key(|(k, _)| *k);
        if let Some((k, e)) = failure {
            return Err(format!("point {k}: {e}"));
        }
    }
    Ok(outs)
}

/// [`par_blocks`] with `f(workspace, k, outputs of point k)` for every point `k`.
fn par_points<F>(
    model: &Model,
    pool: &WorkspacePool,
    points: usize,
    widths: &[usize],
    f: F,
) -> Result<Vec<Vec<f64>>, String>
where
    F: Fn(&mut Workspace, usize, &mut [&mut [f64]]) -> Result<(), DynamicsError> + Sync,
{
    par_blocks(model, pool, points, widths, |ws, rows, parts| {
        let mut points_of: Vec<_> = parts
            .iter_mut()
            .zip(widths)
            .map(|(part, &w)| part.chunks_mut(w.max(1)))
            .collect();
        let mut slots: Vec<&mut [f64]> = Vec::with_capacity(widths.len());
        for k in rows {
            slots.clear();
            slots.extend(points_of.iter_mut().map(|p| p.next().unwrap_or_default()));
            f(ws, k, &mut slots).map_err(|e| (k, e))?;
        }
        Ok(())
    })
}

/// Row `k` of a row-major table of `n` columns.
fn row(x: &[f64], n: usize, k: usize) -> &[f64] {
    &x[k * n..(k + 1) * n]
}

/// The model, its dof, the number of points and the three `(N, n)` inputs, copied.
struct Inputs {
    model: Arc<Model>,
    pool: Arc<WorkspacePool>,
    n: usize,
    points: usize,
    xs: [Vec<f64>; 3],
}

fn inputs(model: &Bound<'_, PyModel>, args: [(&str, &ArrayIn<'_>); 3]) -> PyResult<Inputs> {
    let pool = model.get().pool.clone();
    let model = model.get().inner.clone();
    let n = model.dof();
    let (points, xs) = same_rows(args, n)?;
    Ok(Inputs {
        model,
        pool,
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
        pool,
        n,
        points,
        xs: [q, v, a],
    } = inputs(model, [("Q", &q), ("V", &v), ("A", &a)])?;
    // Whole blocks of rows at once: `inverse_dynamics_rows` runs four states per pass.
    let mut outs = py
        .detach(|| {
            par_blocks(&model, &pool, points, &[n], |ws, rows, out| {
                let (first, at) = (rows.start, rows.start * n..rows.end * n);
                ws.inverse_dynamics_rows(&model, &q[at.clone()], &v[at.clone()], &a[at], out[0])
                    .map_err(|e| match e {
                        DynamicsError::AtPoint { point, error } => (first + point, *error),
                        e => (first, e),
                    })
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
        pool,
        n,
        points,
        xs: [q, v, tau],
    } = inputs(model, [("Q", &q), ("V", &v), ("TAU", &tau)])?;
    let mut outs = py
        .detach(|| {
            par_points(&model, &pool, points, &[n], |ws, k, out| {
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
        pool,
        n,
        points,
        xs: [q, v, a],
    } = inputs(model, [("Q", &q), ("V", &v), ("A", &a)])?;
    let outs = py
        .detach(|| {
            par_points(&model, &pool, points, &[n * n; 3], |ws, k, out| {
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
        pool,
        n,
        points,
        xs: [q, v, tau],
    } = inputs(model, [("Q", &q), ("V", &v), ("TAU", &tau)])?;
    let outs = py
        .detach(|| {
            par_points(&model, &pool, points, &[n * n; 3], |ws, k, out| {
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
