//! The box-constrained QP of the backward pass (Tassa, Mansard & Todorov 2014, "Control-limited
//! differential dynamic programming"; Crocoddyl's `BoxQP`): `min ½ δuᵀ H δu + gᵀ δu` subject to
//! `lo <= δu <= hi`, by projected Newton. At each iterate the controls at a bound whose gradient
//! pushes outward are clamped; the step is Newton's on the free ones, `δu_f = -H_ff⁻¹ ∇_f`, then
//! an Armijo search along the projection onto the box. It returns the free set and the Cholesky
//! factor of `H_ff`, which the feedback gain reuses (`K_f = -H_ff⁻¹ Q_ux,f`, clamped rows zero).

use crate::chol;
use dynamics::algorithm::cholesky_solve_in_place;

/// Tolerances of the projected Newton iteration.
#[derive(Debug, Clone, Copy)]
pub struct BoxQpOptions {
    /// Maximum Newton iterations.
    pub max_iter: usize,
    /// Stop when the free gradient's norm is below this.
    pub grad_tol: f64,
    /// Stop when the relative decrease of the objective is below this.
    pub rel_improve_tol: f64,
    /// Armijo fraction of the predicted decrease.
    pub armijo: f64,
    /// Step shrink factor of the projected line search.
    pub shrink: f64,
}

impl Default for BoxQpOptions {
    fn default() -> Self {
        Self {
            max_iter: 100,
            grad_tol: 1e-10,
            rel_improve_tol: 1e-12,
            armijo: 0.1,
            shrink: 0.6,
        }
    }
}

/// How the QP stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoxQpStatus {
    /// The free gradient vanished.
    Converged,
    /// Every control is clamped.
    AllClamped,
    /// The objective stopped decreasing.
    SmallImprovement,
    /// The iteration limit was reached.
    MaxIterations,
    /// The free block of `H` is not positive definite.
    NotPositiveDefinite,
}

/// Preallocated buffers of a box QP of size `n`.
#[derive(Debug, Clone)]
pub struct BoxQp {
    n: usize,
    /// `true` where the control is free at the solution.
    pub free: Vec<bool>,
    /// Indices of the free controls, `nf` of them.
    pub free_idx: Vec<usize>,
    /// Number of free controls.
    pub nf: usize,
    /// Row-major Cholesky factor of `H_ff` (`nf x nf`, stride `nf`).
    pub factor: Vec<f64>,
    grad: Vec<f64>,
    dx: Vec<f64>,
    xc: Vec<f64>,
    rhs: Vec<f64>,
}

impl BoxQp {
    /// Buffers for `n` controls.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            free: vec![true; n],
            free_idx: vec![0; n],
            nf: 0,
            factor: vec![0.0; n * n],
            grad: vec![0.0; n],
            dx: vec![0.0; n],
            xc: vec![0.0; n],
            rhs: vec![0.0; n],
        }
    }

    /// Solves the QP with `H` column-major `n x n` (`h[(i, j)]` at `h[i + j n]`, symmetric), warm
    /// started from `x` (projected first), the solution left in `x`. On return `free`,
    /// `free_idx`, `nf` and `factor` describe the free set at `x` (also when clamped or stopped
    /// early), unless the status is `NotPositiveDefinite`.
    pub fn solve(
        &mut self,
        h: &[f64],
        g: &[f64],
        lo: &[f64],
        hi: &[f64],
        x: &mut [f64],
        opts: &BoxQpOptions,
    ) -> BoxQpStatus {
        let n = self.n;
        for i in 0..n {
            x[i] = x[i].clamp(lo[i], hi[i]);
        }
        let mut value = objective(h, g, x, n);
        let mut status = BoxQpStatus::MaxIterations;
        for _ in 0..opts.max_iter {
            gradient(h, g, x, &mut self.grad, n);
            if !self.set_free(x, lo, hi) {
                status = BoxQpStatus::AllClamped;
                break;
            }
            if !self.factor_free(h) {
                return BoxQpStatus::NotPositiveDefinite;
            }
            let gnorm2: f64 = self.free_idx[..self.nf]
                .iter()
                .map(|&i| self.grad[i] * self.grad[i])
                .sum();
            if gnorm2.sqrt() < opts.grad_tol {
                status = BoxQpStatus::Converged;
                break;
            }
            // Newton step on the free controls, zero on the clamped ones.
            let nf = self.nf;
            for (a, &i) in self.free_idx[..nf].iter().enumerate() {
                self.rhs[a] = -self.grad[i];
            }
            cholesky_solve_in_place(&self.factor, nf, &mut self.rhs[..nf]);
            self.dx.iter_mut().for_each(|d| *d = 0.0);
            for (a, &i) in self.free_idx[..nf].iter().enumerate() {
                self.dx[i] = self.rhs[a];
            }
            let sdotg: f64 = (0..n).map(|i| self.dx[i] * self.grad[i]).sum();
            if sdotg >= 0.0 {
                status = BoxQpStatus::SmallImprovement;
                break;
            }
            // Projected Armijo search: accept when the decrease is a fraction of the linear one.
            let mut step = 1.0;
            let mut accepted = None;
            while step > 1e-20 {
                for i in 0..n {
                    self.xc[i] = (x[i] + step * self.dx[i]).clamp(lo[i], hi[i]);
                }
                let vc = objective(h, g, &self.xc, n);
                if (vc - value) / (step * sdotg) >= opts.armijo {
                    accepted = Some(vc);
                    break;
                }
                step *= opts.shrink;
            }
            let Some(vc) = accepted else {
                status = BoxQpStatus::SmallImprovement;
                break;
            };
            x.copy_from_slice(&self.xc);
            let improve = value - vc;
            value = vc;
            if improve <= opts.rel_improve_tol * value.abs().max(1e-300) {
                status = BoxQpStatus::SmallImprovement;
                break;
            }
        }
        // The free set and factor at the returned point (what the feedback gain needs).
        if status != BoxQpStatus::Converged {
            gradient(h, g, x, &mut self.grad, n);
            self.set_free(x, lo, hi);
            if !self.factor_free(h) {
                return BoxQpStatus::NotPositiveDefinite;
            }
        }
        status
    }

    /// The free set at `x` from the gradient in `self.grad`: a control at a bound is clamped
    /// when the gradient points out of the box there. Returns whether any control is free.
    fn set_free(&mut self, x: &[f64], lo: &[f64], hi: &[f64]) -> bool {
        self.nf = 0;
        for i in 0..self.n {
            let clamped =
                (x[i] <= lo[i] && self.grad[i] > 0.0) || (x[i] >= hi[i] && self.grad[i] < 0.0);
            self.free[i] = !clamped;
            if !clamped {
                self.free_idx[self.nf] = i;
                self.nf += 1;
            }
        }
        self.nf > 0
    }

    /// Cholesky factor of `H_ff` into `self.factor` (stride `nf`).
    fn factor_free(&mut self, h: &[f64]) -> bool {
        let (n, nf) = (self.n, self.nf);
        for (a, &i) in self.free_idx[..nf].iter().enumerate() {
            for (b, &j) in self.free_idx[..nf].iter().enumerate() {
                self.factor[a * nf + b] = h[i + j * n];
            }
        }
        chol::factor(&mut self.factor[..nf * nf], nf)
    }
}

/// `½ xᵀHx + gᵀx`.
fn objective(h: &[f64], g: &[f64], x: &[f64], n: usize) -> f64 {
    let mut v = 0.0;
    for j in 0..n {
        let mut hx = 0.0;
        for i in 0..n {
            hx += h[i + j * n] * x[i];
        }
        v += x[j] * (0.5 * hx + g[j]);
    }
    v
}

/// `∇ = g + H x`.
fn gradient(h: &[f64], g: &[f64], x: &[f64], out: &mut [f64], n: usize) {
    for i in 0..n {
        let mut s = g[i];
        for j in 0..n {
            s += h[i + j * n] * x[j];
        }
        out[i] = s;
    }
}
