//! Discrete-time sweep for a controller sampling at period `h` with zero-order hold: the exact
//! ZOH discretization of each period (module `zoh`), then the discrete analogue of eq. (32)-(40).
//!
//! With `λ`-free value function `V_k(x, ν) = ½xᵀS_k x + xᵀR_k ν + ½νᵀQ_k ν`, `S_N = S_f`,
//! `R_N = ψ_xᵀ`, `Q_N = 0`, and primes denoting step `k+1`:
//!
//! * `W = R_d + ΓᵀS'Γ` (must be positive definite), `L = N_dᵀ + ΓᵀS'Φ`,
//!   `K_x = W⁻¹L`, `K_ν = W⁻¹ΓᵀR'`;
//! * `S_k = Q_d + ΦᵀS'Φ - LᵀK_x`, `R_k = (Φ - ΓK_x)ᵀR'`, `Q_k = Q' - (ΓᵀR')ᵀK_ν`;
//! * `u_k = -K_x x_k - K_ν ν` with `ν = Q_k⁻¹(δψ - R_kᵀx_k)`, i.e.
//!   `K1_k = K_x - K_ν Q_k⁻¹ R_kᵀ`, `K2_k = K_ν Q_k⁻¹` (the sampled eq. 39-40).
//!
//! # The last periods
//! With `m < p` inputs the constraint cannot be met in one period, so `Q_k` is singular for the
//! last few knots (about `⌈p/m⌉ - 1`; PUMA-560: the last one). There the feasible set is a
//! subspace on which `K_ν Q_k⁺` is the exact answer (null(Q_k) ⊂ null(K_ν)); the sweep uses the
//! pseudo-inverse (eigenvalues below `1e-10·max` dropped) for these knots. This terminal window may
//! be at most `n` knots long and must be contiguous with `t_f`; a singular `Q_k` anywhere else is
//! [`SweepError::QSingular`]. The pseudo-inverse is computed with nalgebra's symmetric eigensolver,
//! which allocates: the only allocation after setup, and only in the terminal window.
//! At `t_N = t_f` no control is applied; the stored gains repeat those of `t_{N-1}`.
//!
//! # Helper threads
//! A period's discretization depends on the stage model only, so
//! [`crate::sweep_discrete_with_helpers`] lets helper threads (one per helper model) discretize
//! periods ahead of the recursion, from `t_f` down, on a board of 32 slots; the recursion's
//! thread takes each period from the board and, while the one it needs is still being computed,
//! does [`crate::StageModel::work_ahead`] (e.g. knots of a streamed table, from the bottom) or
//! discretizes the next unclaimed period itself (module `pipeline`). The gains are those of the
//! sweep on one thread, bit for bit.

use crate::continuous::{RiccatiTrace, validate_problem};
use crate::error::SweepError;
use crate::linalg::{self as la, LinAlg};
use crate::model::{StageModel, Terminal};
use crate::options::SweepOptions;
use crate::schedule::GainSchedule;
use crate::zoh::{Discretizer, Zoh};
use nalgebra::DMatrix;

mod pipeline;
pub(crate) use pipeline::run as run_with_helpers;

/// Uniform period of the grid, or an error.
pub(crate) fn uniform_period(grid: &[f64]) -> Result<f64, SweepError> {
    let h = (grid[grid.len() - 1] - grid[0]) / (grid.len() - 1) as f64;
    if let Some(w) = grid
        .windows(2)
        .find(|w| ((w[1] - w[0]) - h).abs() > 1e-9 * h.abs().max(1e-300))
    {
        return Err(SweepError::InvalidGrid(format!(
            "discrete sweep needs a uniform grid (period {h}), found step {} at t = {}",
            w[1] - w[0],
            w[0]
        )));
    }
    Ok(h)
}

#[derive(Debug)]
struct Work<B: LinAlg> {
    s: B::Mat,
    r: B::Mat,
    q: B::Mat,
    sphi: B::Mat,
    sgam: B::Mat,
    /// `Lᵀ`, `(ΓᵀR')ᵀ`, `(Φ - ΓK_x)ᵀ`, formed for a backend that uses given transposes
    /// (`LinAlg::USES_GIVEN_TRANSPOSE`; `Φᵀ`, `Γᵀ` come with the period, `Zoh::phit`, `gamt`).
    lt: B::Mat,
    gtrt: B::Mat,
    aclt: B::Mat,
    w: B::Mat,
    l: B::Mat,
    kx: B::Mat,
    gtr: B::Mat,
    kv: B::Mat,
    acl: B::Mat,
    qn: B::Mat,
    /// `R kvt` (the transpose of `K1 - K_x`).
    rk: B::Mat,
    zt: B::Mat,
    kvt: B::Mat,
    k1: B::Mat,
    k2: B::Mat,
}

/// The discrete sweep on backend `B`, every period discretized on the calling thread.
pub(crate) fn run<B: LinAlg, Mdl: StageModel + ?Sized>(
    model: &mut Mdl,
    terminal: &Terminal,
    grid: &[f64],
    opts: &SweepOptions,
    keep_trace: bool,
) -> Result<(GainSchedule, Option<RiccatiTrace>), SweepError> {
    let problem = Checked::new(model, terminal, grid, opts)?;
    let mut rec = Recursion::<B>::new(problem, terminal, grid, opts, keep_trace);
    let mut periods = Discretizer::<B, _>::new(model, grid, opts.steps_for(problem.h));
    for idx in (0..grid.len() - 1).rev() {
        periods.period(idx)?;
        rec.step(idx, grid[idx], &periods.zoh.out)?;
    }
    Ok(rec.finish())
}

/// The backward recursion over the periods (the module doc's equations), fed one discretized
/// period at a time from `t_f` down, wherever the periods were discretized.
#[derive(Debug)]
pub(crate) struct Recursion<'o, B: LinAlg> {
    w: Work<B>,
    sched: GainSchedule,
    trace: Option<RiccatiTrace>,
    opts: &'o SweepOptions,
    n: usize,
    p: usize,
    nk: usize,
    /// Still in the terminal window where a singular `Q_k` is expected.
    in_window: bool,
}

/// A discrete problem that passed its checks: dimensions `(n, m, p)` and the grid's period.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Checked {
    n: usize,
    m: usize,
    p: usize,
    /// The period of the uniform grid.
    pub h: f64,
}

impl Checked {
    /// Checks the model, terminal data, grid (uniform) and options.
    pub fn new<Mdl: StageModel + ?Sized>(
        model: &Mdl,
        terminal: &Terminal,
        grid: &[f64],
        opts: &SweepOptions,
    ) -> Result<Self, SweepError> {
        let (n, m, p) = validate_problem(model, terminal, grid, opts)?;
        let h = uniform_period(grid)?;
        Ok(Self { n, m, p, h })
    }
}

impl<'o, B: LinAlg> Recursion<'o, B> {
    /// The terminal values `S_N = S_f`, `R_N = ψ_xᵀ`, `Q_N = 0` of a checked problem.
    pub fn new(
        problem: Checked,
        terminal: &Terminal,
        grid: &[f64],
        opts: &'o SweepOptions,
        keep_trace: bool,
    ) -> Self {
        let Checked { n, m, p, .. } = problem;
        let nk = grid.len();
        let mut w = Work::<B> {
            s: B::zeros(n, n),
            r: B::zeros(n, p),
            q: B::zeros(p, p),
            sphi: B::zeros(n, n),
            sgam: B::zeros(n, m),
            lt: la::given_transpose_zeros::<B>(n, m),
            gtrt: la::given_transpose_zeros::<B>(p, m),
            aclt: la::given_transpose_zeros::<B>(n, n),
            w: B::zeros(m, m),
            l: B::zeros(m, n),
            kx: B::zeros(m, n),
            gtr: B::zeros(m, p),
            kv: B::zeros(m, p),
            acl: B::zeros(n, n),
            qn: B::zeros(p, p),
            rk: B::zeros(n, m),
            zt: B::zeros(n, p),
            kvt: B::zeros(p, m),
            k1: B::zeros(m, n),
            k2: B::zeros(m, p),
        };
        la::load::<B>(&mut w.s, &terminal.s_f);
        la::load_transposed::<B>(&mut w.r, &terminal.psi_x);
        let mut rec = Self {
            w,
            sched: GainSchedule::zeros(grid, m, n, p),
            trace: keep_trace.then(|| RiccatiTrace::zeros(grid, n, p)),
            opts,
            n,
            p,
            nk,
            in_window: p > 0,
        };
        rec.record(nk - 1);
        rec
    }

    fn record(&mut self, idx: usize) {
        if let Some(tr) = self.trace.as_mut() {
            la::store::<B>(&self.w.s, &mut tr.s[idx]);
            la::store::<B>(&self.w.r, &mut tr.r[idx]);
            la::store::<B>(&self.w.q, &mut tr.q[idx]);
        }
    }

    /// One step back over period `idx` (`[t_idx, t_idx+1]`, discretized in `d`): `S`, `R`, `Q`
    /// at `t_idx` and the gains `K1[idx]`, `K2[idx]`. Periods must come from `N-1` down to 0,
    /// each as the ZOH integrator leaves it (`Φᵀ`, `Γᵀ` formed with it).
    pub fn step(&mut self, idx: usize, tk: f64, d: &Zoh<B>) -> Result<(), SweepError> {
        let (n, p, nk, opts) = (self.n, self.p, self.nk, self.opts);
        let w = &mut self.w;
        // Transposes formed once here only where the backend reads them.
        let given = B::USES_GIVEN_TRANSPOSE;
        // W = R_d + ΓᵀS'Γ, L = N_dᵀ + ΓᵀS'Φ.
        B::mul(&mut w.sgam, false, 1.0, &w.s, false, &d.gam);
        B::mul(&mut w.sphi, false, 1.0, &w.s, false, &d.phi);
        la::copy::<B>(&mut w.w, &d.rd);
        B::mul_tn_given(&mut w.w, true, 1.0, &d.gam, &d.gamt, &w.sgam);
        la::symmetrize::<B>(&mut w.w);
        la::transpose_into::<B>(&mut w.l, &d.nd);
        B::mul_tn_given(&mut w.l, true, 1.0, &d.gam, &d.gamt, &w.sphi);
        if la::cholesky::<B>(&mut w.w).is_none() {
            return Err(SweepError::NotPositiveDefinite {
                t: tk,
                what: "R_d + Gamma^T S Gamma",
            });
        }
        la::copy::<B>(&mut w.kx, &w.l);
        la::chol_solve::<B>(&w.w, &mut w.kx);
        // S_k = Q_d + ΦᵀS'Φ - LᵀK_x (S' is overwritten: sphi holds S'Φ).
        // Each term exactly symmetric (Q_d by construction, the products by mul_tn_symmetric),
        // so is S_k.
        la::copy::<B>(&mut w.s, &d.qd);
        if given {
            la::transpose_into::<B>(&mut w.lt, &w.l);
        }
        B::mul_tn_symmetric_given(&mut w.s, true, 1.0, &d.phi, &d.phit, &w.sphi);
        B::mul_tn_symmetric_given(&mut w.s, true, -1.0, &w.l, &w.lt, &w.kx);
        debug_assert!(la::is_symmetric::<B>(&w.s));
        if p > 0 {
            B::mul_tn_given(&mut w.gtr, false, 1.0, &d.gam, &d.gamt, &w.r);
            la::copy::<B>(&mut w.kv, &w.gtr);
            la::chol_solve::<B>(&w.w, &mut w.kv);
            // Q_k = Q' - (ΓᵀR')ᵀK_ν.
            if given {
                la::transpose_into::<B>(&mut w.gtrt, &w.gtr);
            }
            B::mul_tn_symmetric_given(&mut w.q, true, -1.0, &w.gtr, &w.gtrt, &w.kv);
            // R_k = (Φ - ΓK_x)ᵀR'.
            la::copy::<B>(&mut w.acl, &d.phi);
            B::mul(&mut w.acl, true, -1.0, &d.gam, false, &w.kx);
            la::copy::<B>(&mut w.zt, &w.r);
            if given {
                la::transpose_into::<B>(&mut w.aclt, &w.acl);
            }
            B::mul_tn_given(&mut w.r, false, 1.0, &w.acl, &w.aclt, &w.zt);
        }
        let norm = la::max_abs::<B>(&w.s)
            .max(la::max_abs::<B>(&w.r))
            .max(la::max_abs::<B>(&w.q));
        if norm.is_nan() || norm > opts.blowup_bound {
            return Err(SweepError::BlowUp {
                t: tk,
                norm,
                bound: opts.blowup_bound,
            });
        }
        // Gains.
        la::copy::<B>(&mut w.k1, &w.kx);
        if p > 0 {
            la::copy::<B>(&mut w.qn, &w.q);
            la::scale::<B>(&mut w.qn, -1.0);
            let rc = la::cholesky::<B>(&mut w.qn);
            let regular = matches!(rc, Some(r) if r >= opts.q_rcond_min);
            // Only the m columns of K_νᵀ are solved, not the p columns of Rᵀ as well:
            // kvt = (-Q)⁻¹K_νᵀ, so K2 = K_ν Q⁻¹ = -kvtᵀ and K1 = K_x - K2 Rᵀ = K_x + kvtᵀRᵀ.
            la::transpose_into::<B>(&mut w.kvt, &w.kv);
            if regular {
                self.in_window = false;
                la::chol_solve::<B>(&w.qn, &mut w.kvt);
            } else if self.in_window && nk - 1 - idx <= n {
                pinv_solve::<B>(&w.q, &mut w.kvt);
            } else {
                return Err(SweepError::QSingular {
                    t: tk,
                    rcond: rc.unwrap_or(0.0),
                });
            }
            // kvtᵀRᵀ as the transpose of R kvt (no transposed operands).
            B::mul(&mut w.rk, false, 1.0, &w.r, false, &w.kvt);
            la::add_transposed::<B>(&mut w.k1, &w.rk);
            la::transpose_into::<B>(&mut w.k2, &w.kvt);
            la::scale::<B>(&mut w.k2, -1.0);
        }
        la::store::<B>(&w.k1, &mut self.sched.k1[idx]);
        la::store::<B>(&w.k2, &mut self.sched.k2[idx]);
        if idx == nk - 2 {
            self.sched.k1[nk - 1] = self.sched.k1[idx].clone();
            self.sched.k2[nk - 1] = self.sched.k2[idx].clone();
        }
        self.record(idx);
        Ok(())
    }

    /// The gain schedule (and the trace, if kept).
    pub fn finish(self) -> (GainSchedule, Option<RiccatiTrace>) {
        (self.sched, self.trace)
    }
}

/// `b = (-Q)⁺ b` with the eigen-decomposition of `-Q` (eigenvalues below `1e-10·max` dropped).
fn pinv_solve<B: LinAlg>(q: &B::Mat, b: &mut B::Mat) {
    let (p, _) = B::shape(q);
    let (_, c) = B::shape(b);
    let mut qd = DMatrix::zeros(p, p);
    la::store::<B>(q, &mut qd);
    let eig = (-qd).symmetric_eigen();
    let lmax = eig.eigenvalues.amax();
    let mut bd = DMatrix::zeros(p, c);
    la::store::<B>(b, &mut bd);
    let mut proj = eig.eigenvectors.transpose() * &bd;
    for i in 0..p {
        let l = eig.eigenvalues[i];
        let f = if l > 1e-10 * lmax { 1.0 / l } else { 0.0 };
        proj.row_mut(i).scale_mut(f);
    }
    let x = &eig.eigenvectors * proj;
    la::load::<B>(b, &x);
}
