//! The tracking cost: `J = Σ_k dt [½ (x_k - x̄_k)ᵀ Q (x_k - x̄_k) + ½ (u_k - ū_k)ᵀ R (u_k - ū_k)]
//! + ½ (x_N - x̄_N)ᵀ Q_f (x_N - x̄_N)`, the sampled form of the paper's eq. 42
//! (`dt` the period, so `Q`, `R` are the continuous-time weights), with the reference
//! `(x̄, ū)` given per knot (e.g. the nominal trajectory and its feedforward torque).
//!
//! State limits (joint positions and velocities, [`TrackingCost::set_state_limits`]) enter as
//! an exterior quadratic penalty `½ ρ dt Σ_i max(0, x_i - h_i, l_i - x_i)²` at every knot
//! (the terminal one included): zero inside the box, so a plan that stays inside pays nothing,
//! and its gradient and Hessian (`ρ dt` on the violated entries, exact away from the box's
//! faces) go into the backward pass and the KKT gradient like the tracking terms. A plan
//! outside the box by `e` pays a pull of `ρ dt e`: with the box shrunk by a margin `m` and
//! `ρ m` above the tracking cost's pull, the plan stays inside the true limits.

use crate::error::{OcpError, check_vec};
use nalgebra::DMatrix;

/// Quadratic tracking cost with a per-knot reference.
#[derive(Debug, Clone)]
pub struct TrackingCost {
    nx: usize,
    nu: usize,
    n: usize,
    /// `dt Q`.
    pub(crate) wq: DMatrix<f64>,
    /// `dt R`.
    pub(crate) wr: DMatrix<f64>,
    /// `Q_f`.
    pub(crate) wf: DMatrix<f64>,
    x_ref: Vec<f64>,
    u_ref: Vec<f64>,
    /// Per-knot multiplier `w_k` of the state weight (`w_k dt Q` at knot `k < n`, `w_n Q_f`).
    w_knot: Vec<f64>,
    /// The period (for the state-limit penalty).
    dt: f64,
    /// State box (`±inf` where unlimited) and its penalty weight `ρ` (0: no limits).
    x_lo: Vec<f64>,
    x_hi: Vec<f64>,
    w_limit: f64,
}

/// Checks that `m` is `dim x dim`, symmetric, finite, with a Cholesky factor of `m + shift I`
/// (shift 0: definite; a tiny shift: semidefinite).
fn check_weight(
    what: &'static str,
    m: &DMatrix<f64>,
    dim: usize,
    definite: bool,
) -> Result<(), OcpError> {
    if m.nrows() != dim || m.ncols() != dim {
        return Err(OcpError::Dimension {
            what,
            expected: dim,
            found: if m.nrows() != dim {
                m.nrows()
            } else {
                m.ncols()
            },
        });
    }
    if let Some(index) = m.iter().position(|v| !v.is_finite()) {
        return Err(OcpError::NonFinite { what, index });
    }
    let kind = if definite { "definite" } else { "semidefinite" };
    let scale = m.amax().max(1e-300);
    if (m - m.transpose()).amax() > 1e-12 * scale {
        return Err(OcpError::NotDefinite { what, kind });
    }
    let shift = if definite { 0.0 } else { 1e-12 * scale };
    let shifted = m + DMatrix::identity(dim, dim) * shift;
    if shifted.cholesky().is_none() {
        return Err(OcpError::NotDefinite { what, kind });
    }
    Ok(())
}

impl TrackingCost {
    /// `n` periods, period `dt`, weights `Q` (`nx x nx`, semidefinite), `R` (`nu x nu`,
    /// definite), `Q_f` (semidefinite); the reference starts at zero ([`set_reference`]).
    ///
    /// [`set_reference`]: Self::set_reference
    pub fn new(
        n: usize,
        dt: f64,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
        qf: &DMatrix<f64>,
    ) -> Result<Self, OcpError> {
        if n == 0 {
            return Err(OcpError::EmptyHorizon(n));
        }
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(OcpError::BadOption {
                name: "dt",
                value: dt,
                range: "(0, inf)",
            });
        }
        let (nx, nu) = (q.nrows(), r.nrows());
        check_weight("Q", q, nx, false)?;
        check_weight("R", r, nu, true)?;
        check_weight("Q_f", qf, nx, false)?;
        Ok(Self {
            nx,
            nu,
            n,
            wq: q * dt,
            wr: r * dt,
            wf: qf.clone(),
            x_ref: vec![0.0; (n + 1) * nx],
            u_ref: vec![0.0; n * nu],
            w_knot: vec![1.0; n + 1],
            dt,
            x_lo: vec![f64::NEG_INFINITY; nx],
            x_hi: vec![f64::INFINITY; nx],
            w_limit: 0.0,
        })
    }

    /// Diagonal weights (the paper's form).
    pub fn diagonal(n: usize, dt: f64, q: &[f64], r: &[f64], qf: &[f64]) -> Result<Self, OcpError> {
        check_vec("Q diagonal", q, q.len())?;
        check_vec("R diagonal", r, r.len())?;
        check_vec("Q_f diagonal", qf, q.len())?;
        Self::new(
            n,
            dt,
            &DMatrix::from_diagonal(&q.to_vec().into()),
            &DMatrix::from_diagonal(&r.to_vec().into()),
            &DMatrix::from_diagonal(&qf.to_vec().into()),
        )
    }

    /// State dimension.
    pub fn nx(&self) -> usize {
        self.nx
    }
    /// Control dimension.
    pub fn nu(&self) -> usize {
        self.nu
    }
    /// Number of periods.
    pub fn horizon(&self) -> usize {
        self.n
    }

    /// Sets the reference: `x_ref` holds `n + 1` states, `u_ref` `n` controls, knot after knot.
    pub fn set_reference(&mut self, x_ref: &[f64], u_ref: &[f64]) -> Result<(), OcpError> {
        check_vec("x_ref", x_ref, (self.n + 1) * self.nx)?;
        check_vec("u_ref", u_ref, self.n * self.nu)?;
        self.x_ref.copy_from_slice(x_ref);
        self.u_ref.copy_from_slice(u_ref);
        Ok(())
    }

    /// Mutable access to the reference, for a receding horizon that rewrites it in place
    /// (`(x_ref, u_ref)`, the layout of [`set_reference`](Self::set_reference)).
    pub fn reference_mut(&mut self) -> (&mut [f64], &mut [f64]) {
        (&mut self.x_ref, &mut self.u_ref)
    }

    /// Sets the multiplier `w_k >= 0` of the state weight at knot `k` (`0..=n`; 1 by default),
    /// e.g. a heavy weight on the knots at and after a receding horizon's final time.
    pub fn set_knot_weight(&mut self, k: usize, w: f64) -> Result<(), OcpError> {
        if k > self.n {
            return Err(OcpError::Dimension {
                what: "knot index",
                expected: self.n,
                found: k,
            });
        }
        if !(w.is_finite() && w >= 0.0) {
            return Err(OcpError::BadOption {
                name: "knot weight",
                value: w,
                range: "[0, inf)",
            });
        }
        self.w_knot[k] = w;
        Ok(())
    }

    /// The multiplier of the state weight at knot `k`.
    pub fn knot_weight(&self, k: usize) -> f64 {
        self.w_knot[k]
    }

    /// The reference state at knot `k` (`0..=n`).
    pub fn x_ref(&self, k: usize) -> &[f64] {
        &self.x_ref[k * self.nx..(k + 1) * self.nx]
    }

    /// The reference control at knot `k` (`0..n`).
    pub fn u_ref(&self, k: usize) -> &[f64] {
        &self.u_ref[k * self.nu..(k + 1) * self.nu]
    }

    /// Limits the states to `lower <= x <= upper` (entries may be infinite: unlimited) by the
    /// exterior penalty of weight `weight` (module documentation); `weight = 0` switches the
    /// limits off.
    pub fn set_state_limits(
        &mut self,
        lower: &[f64],
        upper: &[f64],
        weight: f64,
    ) -> Result<(), OcpError> {
        for (what, v) in [("state lower limit", lower), ("state upper limit", upper)] {
            if v.len() != self.nx {
                return Err(OcpError::Dimension {
                    what,
                    expected: self.nx,
                    found: v.len(),
                });
            }
            if let Some(index) = v.iter().position(|x| x.is_nan()) {
                return Err(OcpError::NonFinite { what, index });
            }
        }
        if let Some(index) = (0..self.nx).find(|&i| lower[i] > upper[i]) {
            return Err(OcpError::InvertedBounds {
                index,
                lower: lower[index],
                upper: upper[index],
            });
        }
        if !(weight.is_finite() && weight >= 0.0) {
            return Err(OcpError::BadOption {
                name: "state limit weight",
                value: weight,
                range: "[0, inf)",
            });
        }
        self.x_lo.copy_from_slice(lower);
        self.x_hi.copy_from_slice(upper);
        self.w_limit = weight;
        Ok(())
    }

    /// `max_i max(0, x_i - h_i, l_i - x_i)`: how far `x` lies outside the state box.
    pub fn limit_violation(&self, x: &[f64]) -> f64 {
        (0..self.nx)
            .map(|i| self.excess(i, x[i]).abs())
            .fold(0.0, f64::max)
    }

    /// Signed excess of entry `i` over the box: `x - h` above it, `x - l` below, 0 inside.
    fn excess(&self, i: usize, x: f64) -> f64 {
        if x > self.x_hi[i] {
            x - self.x_hi[i]
        } else if x < self.x_lo[i] {
            x - self.x_lo[i]
        } else {
            0.0
        }
    }

    /// `½ ρ dt Σ e_i²`.
    fn limit_penalty(&self, x: &[f64]) -> f64 {
        if self.w_limit == 0.0 {
            return 0.0;
        }
        let s: f64 = (0..self.nx).map(|i| self.excess(i, x[i]).powi(2)).sum();
        0.5 * self.w_limit * self.dt * s
    }

    /// Adds `ρ dt e` to `g`.
    fn add_limit_gradient(&self, x: &[f64], g: &mut [f64]) {
        if self.w_limit == 0.0 {
            return;
        }
        for i in 0..self.nx {
            g[i] += self.w_limit * self.dt * self.excess(i, x[i]);
        }
    }

    /// Adds the penalty's Hessian (`ρ dt` on the diagonal where `x` is outside the box) to
    /// `h`, `nx x nx`.
    pub(crate) fn add_limit_hessian(&self, x: &[f64], h: &mut DMatrix<f64>) {
        if self.w_limit == 0.0 {
            return;
        }
        for i in 0..self.nx {
            if self.excess(i, x[i]) != 0.0 {
                h[(i, i)] += self.w_limit * self.dt;
            }
        }
    }

    /// Stage cost at knot `k` (with the state-limit penalty).
    pub fn stage(&self, k: usize, x: &[f64], u: &[f64]) -> f64 {
        0.5 * (self.w_knot[k] * quad(&self.wq, x, self.x_ref(k)) + quad(&self.wr, u, self.u_ref(k)))
            + self.limit_penalty(x)
    }

    /// Gradients of the stage cost: `l_x = w_k dt Q (x - x̄)`, `l_u = dt R (u - ū)` (the
    /// Hessians are `w_k dt Q` and `dt R`).
    pub fn stage_gradient(&self, k: usize, x: &[f64], u: &[f64], lx: &mut [f64], lu: &mut [f64]) {
        mul_diff(&self.wq, x, self.x_ref(k), lx);
        lx.iter_mut().for_each(|v| *v *= self.w_knot[k]);
        self.add_limit_gradient(x, lx);
        mul_diff(&self.wr, u, self.u_ref(k), lu);
    }

    /// Terminal tracking cost `½ (x - x̄_N)ᵀ Q_f (x - x̄_N)`.
    pub fn terminal(&self, x: &[f64]) -> f64 {
        0.5 * self.w_knot[self.n] * quad(&self.wf, x, self.x_ref(self.n)) + self.limit_penalty(x)
    }

    /// Its gradient `Q_f (x - x̄_N)`.
    pub fn terminal_gradient(&self, x: &[f64], out: &mut [f64]) {
        mul_diff(&self.wf, x, self.x_ref(self.n), out);
        out.iter_mut().for_each(|v| *v *= self.w_knot[self.n]);
        self.add_limit_gradient(x, out);
    }
}

/// `(a - b)ᵀ W (a - b)`.
fn quad(w: &DMatrix<f64>, a: &[f64], b: &[f64]) -> f64 {
    let n = a.len();
    let mut s = 0.0;
    for j in 0..n {
        let dj = a[j] - b[j];
        if dj == 0.0 {
            continue;
        }
        let mut wd = 0.0;
        for i in 0..n {
            wd += w[(i, j)] * (a[i] - b[i]);
        }
        s += dj * wd;
    }
    s
}

/// `out = W (a - b)`.
fn mul_diff(w: &DMatrix<f64>, a: &[f64], b: &[f64], out: &mut [f64]) {
    let n = a.len();
    out.iter_mut().for_each(|o| *o = 0.0);
    for j in 0..n {
        let dj = a[j] - b[j];
        if dj == 0.0 {
            continue;
        }
        for i in 0..n {
            out[i] += w[(i, j)] * dj;
        }
    }
}
