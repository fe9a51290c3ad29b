//! The box-constrained DDP solver of `crates/ocp` (`ocp::BoxDdp`) on a model's semi-implicit
//! Euler discretization (`ocp::EulerArm`: `v' = v + dt aba(q, v, u)`, `q' = q + dt v'`), with
//! numpy in and out. The solve runs with the GIL released.

use std::borrow::Cow;

use nalgebra::{DMatrix, DVector};
use numpy::PyUntypedArrayMethods;
use ocp::{
    Bounds, BoxDdp, EulerArm, Kkt, OcpError, Options, Report, Status, TerminalMode, TrackingCost,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{ArrayIn, array2, array3, rows, vector, write_rows};
use crate::error::value_error;
use crate::model::PyModel;

/// A weight of dimension `dim`: a 1-D array is its diagonal, a 2-D one the matrix.
fn weight(name: &str, a: &ArrayIn<'_>, dim: usize) -> PyResult<DMatrix<f64>> {
    if a.ndim() == 1 {
        let d = vector(name, a)?;
        if d.len() != dim {
            return Err(value_error(format!(
                "`{name}` has length {}, expected {dim}",
                d.len()
            )));
        }
        return Ok(DMatrix::from_diagonal(&DVector::from_column_slice(&d)));
    }
    let (r, data) = rows(name, a, dim)?;
    if r != dim {
        return Err(value_error(format!(
            "`{name}` must have shape ({dim}, {dim}) or ({dim},), got {:?}",
            a.shape()
        )));
    }
    Ok(DMatrix::from_row_slice(dim, dim, &data))
}

/// A 1-D input of length `n`, owned.
fn vector_of(name: &str, a: &ArrayIn<'_>, n: usize) -> PyResult<Vec<f64>> {
    let v: Cow<'_, [f64]> = vector(name, a)?;
    if v.len() != n {
        return Err(value_error(format!(
            "`{name}` has length {}, expected {n}",
            v.len()
        )));
    }
    Ok(v.into_owned())
}

/// What a solve returns to Python.
struct Solution {
    report: Report,
    kkt: Kkt,
    xs: Vec<f64>,
    us: Vec<f64>,
    gains: Vec<f64>,
}

/// Everything the solve needs, owned (it runs without the GIL).
struct Problem {
    model: dynamics::Model,
    dt: f64,
    x0: Vec<f64>,
    x_ref: Vec<f64>,
    u_ref: Vec<f64>,
    us_init: Vec<f64>,
    weights: [DMatrix<f64>; 3],
    lower: Vec<f64>,
    upper: Vec<f64>,
    horizon: usize,
    options: Options,
}

impl Problem {
    fn solve(self) -> Result<Solution, OcpError> {
        let (n, nk) = (self.model.dof(), self.horizon);
        let nx = 2 * n;
        let [q, r, qf] = &self.weights;
        let mut cost = TrackingCost::new(nk, self.dt, q, r, qf)?;
        cost.set_reference(&self.x_ref, &self.u_ref)?;
        let bounds = Bounds::new(&self.lower, &self.upper)?;
        let mut arm = EulerArm::new(self.model, self.dt)?;
        let mut ddp = BoxDdp::new(nx, n, nk, self.options)?;
        ddp.set_controls(&self.us_init)?;
        let report = ddp.solve(&mut arm, &cost, &bounds, &self.x0)?;
        let kkt = ddp.kkt(&mut arm, &cost, &bounds)?;
        let mut gains = vec![0.0; nk * n * nx];
        for (k, out) in gains.chunks_exact_mut(n * nx).enumerate() {
            write_rows(ddp.gain(k), out);
        }
        Ok(Solution {
            report,
            kkt,
            xs: ddp.states().to_vec(),
            us: ddp.controls().to_vec(),
            gains,
        })
    }
}

/// Box-constrained DDP on `model`'s semi-implicit Euler step of `dt`: minimizes
/// `sum_k dt (|x_k - x_ref_k|_Q^2 + |u_k - u_ref_k|_R^2) / 2 + |x_N - x_ref_N|_Qf^2 / 2`
/// subject to `lower <= u_k <= upper` (default: the model's effort limits) from `x0`.
///
/// `x_ref` is `(N + 1, 2 nv)`, `u_ref` `(N, nv)`; `q`, `r`, `qf` are matrices or their
/// diagonals; `us_init` (default `u_ref`) is the first guess of the controls. With
/// `terminal_tol`, the terminal state is an equality `x_N = x_ref_N` to that tolerance
/// (augmented Lagrangian) instead of the `qf` penalty alone.
///
/// Returns a dict: `xs` `(N + 1, 2 nv)`, `us` `(N, nv)`, `gains` `(N, nv, 2 nv)` (feedback
/// `u = us_k + K_k (x - xs_k)`, then clamped; rows of clamped controls are zero), `cost`,
/// `iterations`, `outer` (multiplier updates), `status` (`"converged"`, `"max_iterations"`,
/// `"stalled"`), `terminal_error`, and the KKT check of the solution: `kkt_residual`
/// (projected gradient: 0 at a KKT point), `gradient_scale`, `active` (controls at a bound),
/// `min_multiplier`, `bound_excess` (0 when every control is within its bounds).
// One argument per keyword of the Python signature.
#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (
    model, x0, x_ref, u_ref, dt, q, r, qf, lower = None, upper = None, us_init = None,
    max_iter = 100, tol = 1e-9, terminal_tol = None
))]
pub fn solve_box_ddp<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    x0: ArrayIn<'py>,
    x_ref: ArrayIn<'py>,
    u_ref: ArrayIn<'py>,
    dt: f64,
    q: ArrayIn<'py>,
    r: ArrayIn<'py>,
    qf: ArrayIn<'py>,
    lower: Option<ArrayIn<'py>>,
    upper: Option<ArrayIn<'py>>,
    us_init: Option<ArrayIn<'py>>,
    max_iter: usize,
    tol: f64,
    terminal_tol: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let model = &model.get().inner;
    let n = model.dof();
    let nx = 2 * n;
    let x0 = vector_of("x0", &x0, nx)?;
    let (states, x_ref) = rows("x_ref", &x_ref, nx)?;
    let (horizon, u_ref) = rows("u_ref", &u_ref, n)?;
    if horizon == 0 || states != horizon + 1 {
        return Err(value_error(format!(
            "`x_ref` must have one row more than `u_ref` (N + 1 states, N >= 1 controls), \
             got {states} and {horizon}"
        )));
    }
    let weights = [
        weight("q", &q, nx)?,
        weight("r", &r, n)?,
        weight("qf", &qf, nx)?,
    ];
    let limits = model.torque_limits();
    let lower = match lower {
        Some(a) => vector_of("lower", &a, n)?,
        None => limits.iter().map(|l| -l).collect(),
    };
    let upper = match upper {
        Some(a) => vector_of("upper", &a, n)?,
        None => limits.to_vec(),
    };
    let us_init = match us_init {
        Some(a) => {
            let (k, us) = rows("us_init", &a, n)?;
            if k != horizon {
                return Err(value_error(format!(
                    "`us_init` must have shape ({horizon}, {n}), got {:?}",
                    a.shape()
                )));
            }
            us
        }
        None => u_ref.clone(),
    };
    let options = Options {
        max_iter,
        tol,
        terminal: terminal_tol.map_or(TerminalMode::Penalty, TerminalMode::constraint),
        ..Options::default()
    };
    let problem = Problem {
        model: (**model).clone(),
        dt,
        x0,
        x_ref,
        u_ref,
        us_init,
        weights,
        lower,
        upper,
        horizon,
        options,
    };
    let s = py.detach(move || problem.solve()).map_err(value_error)?;
    let out = PyDict::new(py);
    out.set_item("xs", array2(py, (horizon + 1, nx), s.xs)?)?;
    out.set_item("us", array2(py, (horizon, n), s.us)?)?;
    out.set_item("gains", array3(py, (horizon, n, nx), s.gains)?)?;
    out.set_item("cost", s.report.cost)?;
    out.set_item("iterations", s.report.iterations)?;
    out.set_item("outer", s.report.outer)?;
    out.set_item(
        "status",
        match s.report.status {
            Status::Converged => "converged",
            Status::MaxIterations => "max_iterations",
            Status::Stalled => "stalled",
        },
    )?;
    out.set_item("terminal_error", s.report.terminal_error)?;
    out.set_item("kkt_residual", s.kkt.stationarity)?;
    out.set_item("gradient_scale", s.kkt.gradient_scale)?;
    out.set_item("active", s.kkt.active)?;
    out.set_item("min_multiplier", s.kkt.min_multiplier)?;
    out.set_item("bound_excess", s.kkt.bound_excess)?;
    Ok(out)
}
