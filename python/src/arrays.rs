//! numpy inputs and outputs: any array-like converts to float64 (numpy's own casting rules);
//! shapes are checked here so that a wrong one is a `ValueError` naming the argument, never a
//! panic.

use std::borrow::Cow;

use nalgebra::DMatrix;
use numpy::ndarray::{Array2, Array3};
use numpy::{
    AllowTypeChange, IntoPyArray, PyArray2, PyArray3, PyArrayLikeDyn, PyUntypedArrayMethods,
};
use pyo3::prelude::*;

use crate::error::value_error;

/// An input array of any shape, cast to float64.
pub type ArrayIn<'py> = PyArrayLikeDyn<'py, f64, AllowTypeChange>;

/// A 1-D input as a slice: borrowed when contiguous (the per-call hot path), else copied.
pub fn vector<'a>(name: &str, a: &'a ArrayIn<'_>) -> PyResult<Cow<'a, [f64]>> {
    if a.ndim() != 1 {
        return Err(value_error(format!(
            "`{name}` must be a 1-D array, got shape {:?}",
            a.shape()
        )));
    }
    Ok(match a.as_slice() {
        Ok(s) => Cow::Borrowed(s),
        Err(_) => Cow::Owned(a.as_array().iter().copied().collect()),
    })
}

/// A 2-D input of `n` columns copied row after row (C order), with its row count. Copied so
/// that the batch calls can release the GIL without borrowing memory Python could change.
pub fn rows(name: &str, a: &ArrayIn<'_>, n: usize) -> PyResult<(usize, Vec<f64>)> {
    let shape = a.shape();
    if shape.len() != 2 || shape[1] != n {
        return Err(value_error(format!(
            "`{name}` must have shape (N, {n}), got {shape:?}"
        )));
    }
    // One memcpy when contiguous; an element-wise walk over a dynamic-dimension view costs
    // several nanoseconds per number, a noticeable share of a batch of cheap calls.
    let data = match a.as_slice() {
        Ok(s) => s.to_vec(),
        Err(_) => a.as_array().iter().copied().collect(),
    };
    Ok((shape[0], data))
}

/// [`rows`] for several arguments that must have the same row count.
pub fn same_rows(args: [(&str, &ArrayIn<'_>); 3], n: usize) -> PyResult<(usize, [Vec<f64>; 3])> {
    let [(na, a), (nb, b), (nc, c)] = args;
    let (ra, a) = rows(na, a, n)?;
    let (rb, b) = rows(nb, b, n)?;
    let (rc, c) = rows(nc, c, n)?;
    if ra != rb || ra != rc {
        return Err(value_error(format!(
            "`{na}`, `{nb}`, `{nc}` must have the same number of rows, got {ra}, {rb}, {rc}"
        )));
    }
    Ok((ra, [a, b, c]))
}

/// A nalgebra matrix as a C-ordered numpy array (`out[i, j] = m[(i, j)]`).
pub fn matrix<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// A sub-block `m[r0.., c0..]` of `rows x cols` as a numpy array.
pub fn block<'py>(
    py: Python<'py>,
    m: &DMatrix<f64>,
    (r0, c0): (usize, usize),
    (rows, cols): (usize, usize),
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((rows, cols), |(i, j)| m[(r0 + i, c0 + j)]).into_pyarray(py)
}

/// Row-major data of `shape` as a numpy array (no copy: the vector becomes the array's buffer).
pub fn array2<'py>(
    py: Python<'py>,
    shape: (usize, usize),
    data: Vec<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    Ok(Array2::from_shape_vec(shape, data)
        .map_err(value_error)?
        .into_pyarray(py))
}

/// Row-major data of `shape` as a numpy array (no copy).
pub fn array3<'py>(
    py: Python<'py>,
    shape: (usize, usize, usize),
    data: Vec<f64>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    Ok(Array3::from_shape_vec(shape, data)
        .map_err(value_error)?
        .into_pyarray(py))
}

/// `m` written row-major into `out` (`m.nrows() * m.ncols()` entries).
pub fn write_rows(m: &DMatrix<f64>, out: &mut [f64]) {
    let c = m.ncols();
    for i in 0..m.nrows() {
        for j in 0..c {
            out[i * c + j] = m[(i, j)];
        }
    }
}

/// The `rows x cols` block of `m` at `(r0, c0)` written row-major into `out`.
pub fn write_block(
    m: &DMatrix<f64>,
    (r0, c0): (usize, usize),
    (rows, cols): (usize, usize),
    out: &mut [f64],
) {
    for i in 0..rows {
        for j in 0..cols {
            out[i * cols + j] = m[(r0 + i, c0 + j)];
        }
    }
}
