//! Continuous-time sweep: eq. (34)-(36) integrated backward from `t_f` with classical RK4, and the
//! gains of eq. (39)-(40) at every knot. With a terminal constraint the solution varies on the
//! time scale `t_f - t` near `t_f`, so the last knot intervals get graded extra substeps
//! ([`SweepOptions::terminal_refinement`]).
//!
//! # Stiffness
//! The Riccati equation is stiff where the optimal closed loop is fast: its linearization has
//! eigenvalues up to about twice the fastest closed-loop pole, `~ 2 sqrt(‖D‖ ‖E‖)` with
//! `D = G H_ττ⁻¹ Gᵀ`, and for a light distal body (`G`'s velocity block is `A⁻¹`) that is far
//! above `1 / h` of any knot grid: the rigid PUMA-560 (no motor armature) has a wrist pole near
//! 4e4 /s. Explicit RK4 with a step beyond its stability limit (`h ρ = 2.78`) then grows the
//! round-off of the fast modes geometrically, until `P` (or `S̄`) is no longer positive definite
//! and a reachable constraint looks unreachable (or `S` overflows). So every RK4 step is limited
//! to `h ≤ stiff_step / ρ`, `ρ` a bound on the spectral radius of the linearized equation formed
//! from the step's first stage (`2 ‖T J T⁻¹‖₁`, `J = M + PE` or `SD - Mᵀ`, `T` balancing;
//! [`SweepOptions::stiff_step`]). Where the knot
//! grid is finer than that bound (the built-in PUMA-560 with armature: `ρ` of order 1e2 /s) the
//! steps are those of the grid, unchanged.
//!
//! # Behaviour near `t_f`
//! `Q(t) = -∫ₜ^{t_f} Rᵀ D R ds` is integrated from `Q(t_f) = 0` (so its relative accuracy near `t_f`
//! is that of a smooth quadrature, not of a singular solve), and `S̄ = S - R Q⁻¹ Rᵀ` is formed with a
//! Cholesky solve on `-Q` only when the gains are evaluated at a knot. For a full-state constraint
//! `K1 ~ 1/(t_f - t)` (double integrator: `6/T², 4/T`), finite at every knot `t < t_f`; the test
//! suite checks the last knot before `t_f` against the closed form. At `t_f` itself (`Q = 0`,
//! `K1` infinite) the schedule stores the gains of the last knot before `t_f` (held), so a controller
//! interpolating the schedule uses them on the last interval. With `p = 0` there is no singularity
//! and the gains at `t_f` are the true ones.
//!
//! # Two formulations
//! * [`Formulation::Srq`]: eq. (34)-(36) as printed, any `0 ≤ p ≤ n`.
//! * [`Formulation::Inverse`] (`p = n`, `ψ_x` invertible): integrates `P = S̄⁻¹` with `P(t_f) = 0`
//!   and `W = -P R Q⁻¹` with `W(t_f) = ψ_x⁻¹`; no `Q⁻¹` is ever formed. Over
//!   long horizons `R → 0` while `Q` tends to an ill-conditioned limit, and `S - RQ⁻¹Rᵀ` then
//!   loses digits to cancellation; `P` tends to the well-conditioned `S_∞⁻¹` instead. This is the
//!   default for full-state constraints ([`Formulation::Auto`]). Both are tested to agree where
//!   both are well conditioned.

use crate::coeffs::{Coeffs, Evaluator};
use crate::error::SweepError;
use crate::linalg::{self as la, LinAlg};
use crate::model::{StageModel, Terminal, check_grid};
use crate::options::{Formulation, SweepOptions};
use crate::schedule::GainSchedule;
use nalgebra::DMatrix;

/// `S`, `R`, `Q` of eq. (34)-(36) at the knots (for diagnostics and tests). With the inverse
/// formulation `s` holds `P = (S - RQ⁻¹Rᵀ)⁻¹`, `r` holds `W = -P R Q⁻¹` and `q` is zero.
#[derive(Debug, Clone, PartialEq)]
pub struct RiccatiTrace {
    /// Knot times.
    pub t: Vec<f64>,
    /// `S(t_k)`, n×n.
    pub s: Vec<DMatrix<f64>>,
    /// `R(t_k)`, n×p.
    pub r: Vec<DMatrix<f64>>,
    /// `Q(t_k)`, p×p.
    pub q: Vec<DMatrix<f64>>,
}

impl RiccatiTrace {
    /// A zero trace on `grid` for `n` states and `p` constraints (filled in by the sweeps).
    pub(crate) fn zeros(grid: &[f64], n: usize, p: usize) -> Self {
        let nk = grid.len();
        Self {
            t: grid.to_vec(),
            s: vec![DMatrix::zeros(n, n); nk],
            r: vec![DMatrix::zeros(n, p); nk],
            q: vec![DMatrix::zeros(p, p); nk],
        }
    }
}

/// Riccati state `(S, R, Q)`.
#[derive(Debug, Clone)]
struct Srq<B: LinAlg> {
    s: B::Mat,
    r: B::Mat,
    q: B::Mat,
    /// `q` is integrated. The inverse formulation has no `Q` equation (its `q` stays zero), so
    /// the RK4 combinations skip it.
    has_q: bool,
}

impl<B: LinAlg> Srq<B> {
    fn new(n: usize, p: usize, has_q: bool) -> Self {
        Self {
            s: B::zeros(n, n),
            r: B::zeros(n, p),
            q: B::zeros(p, p),
            has_q,
        }
    }
    fn max_abs(&self) -> f64 {
        let a = la::max_abs::<B>(&self.s);
        let b = la::max_abs::<B>(&self.r);
        let c = if self.has_q {
            la::max_abs::<B>(&self.q)
        } else {
            0.0
        };
        if a.is_nan() || b.is_nan() || c.is_nan() {
            f64::NAN
        } else {
            a.max(b).max(c)
        }
    }
    /// `self = y + alpha k`.
    fn set_combo(&mut self, y: &Self, alpha: f64, k: &Self) {
        la::add_scaled::<B>(&mut self.s, &y.s, alpha, &k.s);
        la::add_scaled::<B>(&mut self.r, &y.r, alpha, &k.r);
        if self.has_q {
            la::add_scaled::<B>(&mut self.q, &y.q, alpha, &k.q);
        }
    }
    /// The RK4 update `self += a₁k₁ + ... + a₄k₄` (terms added in order).
    fn rk4_update(&mut self, a: [f64; 4], k: &[Self; 4]) {
        la::axpy4::<B>(&mut self.s, a, [&k[0].s, &k[1].s, &k[2].s, &k[3].s]);
        la::axpy4::<B>(&mut self.r, a, [&k[0].r, &k[1].r, &k[2].r, &k[3].r]);
        if self.has_q {
            la::axpy4::<B>(&mut self.q, a, [&k[0].q, &k[1].q, &k[2].q, &k[3].q]);
        }
    }
}

type RhsFn<B> = fn(&Coeffs<B>, &Srq<B>, &mut RhsWork<B>, &mut Srq<B>);
type GainsFn<B> = fn(&Coeffs<B>, &Srq<B>, &mut GainWork<B>, f64) -> Result<(), SweepError>;

/// Scratch for the right-hand side.
#[derive(Debug, Clone)]
struct RhsWork<B: LinAlg> {
    a: B::Mat,
    sd: B::Mat,
    dr: B::Mat,
    /// n×n factor of the R (or W) equation.
    f: B::Mat,
    /// n×n scratch.
    f2: B::Mat,
    /// n×n scratch of the stiffness bound: `J`...
    bal: B::Mat,
    /// ... and `DE`.
    de: B::Mat,
    /// The bound's scalings, carried from step to step.
    balancing: Balancing,
}

/// The most RK4 steps one knot interval may take before the sweep gives up with
/// [`SweepError::TooStiff`] (1e6 steps is about a second of work per interval).
const MAX_STIFF_STEPS: f64 = 1e6;

/// A bound on the stiffness of the Riccati equation at the state whose right-hand side `w` was
/// just formed: the spectral radius of its linearization. In either formulation the state's
/// perturbation obeys `δẊ = J δX + δX Jᵀ` (`J = M + PE` for `P`; for `S` the same with
/// `J = SD - Mᵀ`, whose eigenvalues are minus those of `M - DS`; `R`, `W` and the quadrature
/// `Q` follow `J` too), whose eigenvalues are `λᵢ(J) + λⱼ(J)`, so `ρ ≤ 2 ‖T J T⁻¹‖₁` for any
/// diagonal `T`; and, ahead of the state, by the quasi-steady `2 (‖M‖ + sqrt(ρ(DE)))`. Near the
/// quasi-steady value `‖PE‖ ~ sqrt(‖D‖‖E‖)`, the optimal closed loop's fastest pole: for a
/// light distal body `D = G H_ττ⁻¹ Gᵀ ~ A⁻² / r` is large (the rigid PUMA-560's wrist:
/// `ρ ≈ 1e5 /s`), and classical RK4 is stable only for `h ρ < 2.78`.
///
/// Returns the largest step `≤ h` within `stiff_step / ρ`. Any `T` gives a bound, so the
/// three norms are taken with the scalings of the last balancing ([`Balancing`]): the units of
/// the states do not change along the sweep. Only where that bound would shorten the step is
/// `T` balanced anew (from where it was, so that a step limit never comes from a poor `T`);
/// where the grid is far finer than the bound (the PUMA-560 with armature) no step balances.
fn stiff_step_limit<B: LinAlg>(
    c: &Coeffs<B>,
    w: &mut RhsWork<B>,
    inverse: bool,
    h: f64,
    stiff_step: f64,
) -> f64 {
    if inverse {
        la::add_scaled::<B>(&mut w.bal, &c.mm, 1.0, &w.sd);
    } else {
        la::transpose_into::<B>(&mut w.f, &c.mm);
        la::add_scaled::<B>(&mut w.bal, &w.sd, -1.0, &w.f);
    }
    // From `P = 0` at `t_f` the fast modes of `P` settle within one step of a coarse grid, so
    // the state at a step's start does not see the stiffness the step runs into. `P` grows
    // toward the quasi-steady value where `P E P ≈ D`, `ρ(PE) ≈ sqrt(ρ(DE))` (in the scalar case
    // exactly), so that value bounds the rate ahead.
    if c.e_diag {
        la::mul_diag_right::<B>(&mut w.de, &c.d, &c.e);
    } else {
        B::mul(&mut w.de, false, 1.0, &c.d, false, &c.e);
    }
    let t = &mut w.balancing;
    let rho = |t: &Balancing| {
        let now = la::scaled_norm1::<B>(&w.bal, &t.j);
        let ahead = la::scaled_norm1::<B>(&c.mm, &t.m) + la::scaled_norm1::<B>(&w.de, &t.de).sqrt();
        2.0 * now.max(ahead)
    };
    let carried = rho(t);
    if h * carried <= stiff_step {
        return h;
    }
    la::balance::<B>(&w.bal, &mut t.j, BALANCING_SWEEPS);
    la::balance::<B>(&c.mm, &mut t.m, BALANCING_SWEEPS);
    la::balance::<B>(&w.de, &mut t.de, BALANCING_SWEEPS);
    h.min(stiff_step / rho(t))
}

/// Passes of Osborne's balancing in [`stiff_step_limit`] where the carried scaling would cut a
/// step.
const BALANCING_SWEEPS: usize = 4;

/// The diagonal scalings `T` of the three matrices of [`stiff_step_limit`]'s bound, each
/// `[d, 1 / d]` (`2 n`), from the identity at `t_f`.
#[derive(Debug, Clone)]
struct Balancing {
    j: Vec<f64>,
    m: Vec<f64>,
    de: Vec<f64>,
}

impl Balancing {
    fn identity(n: usize) -> Self {
        Balancing {
            j: vec![1.0; 2 * n],
            m: vec![1.0; 2 * n],
            de: vec![1.0; 2 * n],
        }
    }
}

/// Eq. (34)-(36): `Ṡ = -MᵀS - SM + SDS - E`, `Ṙ = (SD - Mᵀ)R`, `Q̇ = RᵀDR`.
fn rhs<B: LinAlg>(c: &Coeffs<B>, y: &Srq<B>, w: &mut RhsWork<B>, dy: &mut Srq<B>) {
    B::mul(&mut w.a, false, 1.0, &c.mm, true, &y.s);
    B::mul(&mut w.sd, false, 1.0, &y.s, false, &c.d);
    B::mul(&mut dy.s, false, 1.0, &w.sd, false, &y.s);
    la::add_sym_part::<B>(&mut dy.s, -1.0, &w.a);
    la::axpy::<B>(&mut dy.s, -1.0, &c.e);
    la::symmetrize::<B>(&mut dy.s);
    if B::shape(&y.r).1 > 0 {
        // Ṙ = (SD - Mᵀ) R: form the n×n factor (n² adds) and multiply once.
        la::transpose_into::<B>(&mut w.f, &c.mm);
        la::add_scaled::<B>(&mut w.f2, &w.sd, -1.0, &w.f);
        B::mul(&mut dy.r, false, 1.0, &w.f2, false, &y.r);
        B::mul(&mut w.dr, false, 1.0, &c.d, false, &y.r);
        B::mul(&mut dy.q, false, 1.0, &y.r, true, &w.dr);
        la::symmetrize::<B>(&mut dy.q);
    }
}

/// Inverse formulation: `P = S̄⁻¹ = (S - RQ⁻¹Rᵀ)⁻¹` and `W = -P R Q⁻¹`, for `ψ_x` square and
/// invertible: `Ṗ = MP + PMᵀ - D + PEP`, `P(t_f) = 0`; `Ẇ = (M + PE)W`, `W(t_f) = ψ_x⁻¹`
/// (from `δx = P δλ + W δψ` substituted into eq. 27-28). Stored in `(s, r)` of the state.
fn rhs_inverse<B: LinAlg>(c: &Coeffs<B>, y: &Srq<B>, w: &mut RhsWork<B>, dy: &mut Srq<B>) {
    if c.e_diag {
        // A diagonal E (tracking cost): P E scales the columns of P.
        la::mul_diag_right::<B>(&mut w.sd, &y.s, &c.e);
    } else {
        B::mul(&mut w.sd, false, 1.0, &y.s, false, &c.e);
    }
    // MP + PMᵀ + PEP = Z + Zᵀ with Z = (M + ½PE) P (P, E symmetric): one n×n product, where
    // M P and P E P took two (1.25 n³ multiply-adds even with M's [0 | I] top rows), and the
    // sum `Z + Zᵀ - D` is exactly symmetric (`D` symmetrized at load).
    la::add_scaled::<B>(&mut w.f2, &c.mm, 0.5, &w.sd);
    B::mul(&mut w.a, false, 1.0, &w.f2, false, &y.s);
    B::sym_part_axpy(&mut dy.s, &w.a, -1.0, &c.d);
    debug_assert!(
        la::is_symmetric::<B>(&dy.s),
        "P equation not exactly symmetric"
    );
    // Ẇ = (M + PE) W: form the n×n factor (n² adds) and multiply once.
    la::add_scaled::<B>(&mut w.f, &c.mm, 1.0, &w.sd);
    B::mul(&mut dy.r, false, 1.0, &w.f, false, &y.r);
}

/// Gains from the inverse formulation: with `X = P⁻¹ G`,
/// `K1 = H_ττ⁻¹(H_τx + Xᵀ)` (eq. 39 with `S̄ = P⁻¹`) and `K2 = -H_ττ⁻¹ Xᵀ W` (eq. 40 with
/// `R Q⁻¹ = -P⁻¹ W`).
fn gains_inverse<B: LinAlg>(
    c: &Coeffs<B>,
    y: &Srq<B>,
    w: &mut GainWork<B>,
    rcond_min: f64,
) -> Result<(), SweepError> {
    la::copy::<B>(&mut w.sbar, &y.s);
    match la::cholesky::<B>(&mut w.sbar) {
        Some(rc) if rc >= rcond_min => {}
        other => {
            return Err(SweepError::QSingular {
                t: c.t,
                rcond: other.unwrap_or(0.0),
            });
        }
    }
    la::copy::<B>(&mut w.x, &c.g);
    la::chol_solve::<B>(&w.sbar, &mut w.x);
    la::transpose_into::<B>(&mut w.k1, &w.x);
    la::axpy::<B>(&mut w.k1, 1.0, &c.hxu_t);
    c.solve_huu(&mut w.k1);
    B::mul(&mut w.k2, false, -1.0, &w.x, true, &y.r);
    c.solve_huu(&mut w.k2);
    Ok(())
}

/// Scratch for the gains.
#[derive(Debug, Clone)]
pub(crate) struct GainWork<B: LinAlg> {
    qn: B::Mat,
    z: B::Mat,
    zt: B::Mat,
    sbar: B::Mat,
    x: B::Mat,
    pub k1: B::Mat,
    pub k2: B::Mat,
}

impl<B: LinAlg> GainWork<B> {
    pub fn new(n: usize, m: usize, p: usize) -> Self {
        Self {
            qn: B::zeros(p, p),
            z: B::zeros(p, n),
            zt: B::zeros(n, p),
            sbar: B::zeros(n, n),
            x: B::zeros(n, m),
            k1: B::zeros(m, n),
            k2: B::zeros(m, p),
        }
    }
}

/// Eq. (39)-(40): `K1 = H_ττ⁻¹(H_τx + Gᵀ(S - RQ⁻¹Rᵀ))`, `K2 = H_ττ⁻¹ Gᵀ R Q⁻¹`.
fn gains<B: LinAlg>(
    c: &Coeffs<B>,
    y: &Srq<B>,
    w: &mut GainWork<B>,
    rcond_min: f64,
) -> Result<(), SweepError> {
    la::copy::<B>(&mut w.sbar, &y.s);
    let p = B::shape(&y.r).1;
    if p > 0 {
        la::copy::<B>(&mut w.qn, &y.q);
        la::scale::<B>(&mut w.qn, -1.0);
        match la::cholesky::<B>(&mut w.qn) {
            Some(rc) if rc >= rcond_min => {}
            other => {
                return Err(SweepError::QSingular {
                    t: c.t,
                    rcond: other.unwrap_or(0.0),
                });
            }
        }
        la::transpose_into::<B>(&mut w.z, &y.r);
        la::chol_solve::<B>(&w.qn, &mut w.z);
        // S̄ = S - R Q⁻¹ Rᵀ = S + R (-Q)⁻¹ Rᵀ.
        B::mul(&mut w.sbar, true, 1.0, &y.r, false, &w.z);
        la::symmetrize::<B>(&mut w.sbar);
        la::transpose_into::<B>(&mut w.zt, &w.z);
        // K2 = H⁻¹ Gᵀ R Q⁻¹ = -H⁻¹ Gᵀ R (-Q)⁻¹.
        B::mul(&mut w.k2, false, -1.0, &c.g, true, &w.zt);
        c.solve_huu(&mut w.k2);
    }
    la::copy::<B>(&mut w.k1, &c.hxu_t);
    B::mul(&mut w.k1, true, 1.0, &c.g, true, &w.sbar);
    c.solve_huu(&mut w.k1);
    Ok(())
}

/// Validates grid, terminal data and options; returns `(n, m, p)`.
pub(crate) fn validate_problem<Mdl: StageModel + ?Sized>(
    model: &Mdl,
    terminal: &Terminal,
    grid: &[f64],
    opts: &SweepOptions,
) -> Result<(usize, usize, usize), SweepError> {
    opts.validate()?;
    if grid.len() < 2 {
        return Err(SweepError::InvalidGrid("need at least two knots".into()));
    }
    check_grid(grid)?;
    let (n, m) = model.dims();
    if n == 0 || m == 0 {
        return Err(SweepError::InvalidOptions(format!(
            "model dims must be positive, got n = {n}, m = {m}"
        )));
    }
    let tf = *grid.last().unwrap_or(&0.0);
    terminal.validate(n, tf)?;
    Ok((n, m, terminal.p()))
}

/// The continuous sweep on backend `B`.
pub(crate) fn run<B: LinAlg, Mdl: StageModel + ?Sized>(
    model: &mut Mdl,
    terminal: &Terminal,
    grid: &[f64],
    opts: &SweepOptions,
    keep_trace: bool,
) -> Result<(GainSchedule, Option<RiccatiTrace>), SweepError> {
    let (n, m, p) = validate_problem(model, terminal, grid, opts)?;
    let nk = grid.len();
    let tf = grid[nk - 1];
    let mut ev = Evaluator::new(model);
    // Stage coefficients at the start, middle and end of an RK4 step, addressed by index: the
    // end of one step is the start of the next (a rotation of indices, not a copy of the
    // ~14 KB `Coeffs`).
    let mut cs: [Coeffs<B>; 3] = std::array::from_fn(|_| Coeffs::new(n, m));
    let (mut i_start, mut i_end) = (0, 2);
    let mut rw = RhsWork::<B> {
        a: B::zeros(n, n),
        sd: B::zeros(n, n),
        dr: B::zeros(n, p),
        f: B::zeros(n, n),
        f2: B::zeros(n, n),
        bal: B::zeros(n, n),
        de: B::zeros(n, n),
        balancing: Balancing::identity(n),
    };
    let mut gw = GainWork::<B>::new(n, m, p);
    let inverse = match opts.formulation {
        Formulation::Srq => false,
        Formulation::Inverse if p != n => {
            return Err(SweepError::InvalidOptions(format!(
                "the inverse formulation needs a square psi_x (p = n), got p = {p}, n = {n}"
            )));
        }
        Formulation::Inverse => true,
        Formulation::Auto => p == n,
    };
    let mut y = Srq::<B>::new(n, p, !inverse);
    let mut tmp = Srq::<B>::new(n, p, !inverse);
    let mut k: [Srq<B>; 4] = std::array::from_fn(|_| Srq::new(n, p, !inverse));
    let (rhs_fn, gains_fn): (RhsFn<B>, GainsFn<B>) = if inverse {
        let w_f = terminal.psi_x.clone().try_inverse().ok_or_else(|| {
            SweepError::InvalidOptions("psi_x is singular: constraints are dependent".into())
        })?;
        // P(t_f) = 0 (already), W(t_f) = ψ_x⁻¹.
        la::load::<B>(&mut y.r, &w_f);
        (rhs_inverse::<B>, gains_inverse::<B>)
    } else {
        la::load::<B>(&mut y.s, &terminal.s_f);
        la::load_transposed::<B>(&mut y.r, &terminal.psi_x);
        (rhs::<B>, gains::<B>)
    };

    let mut sched = GainSchedule::zeros(grid, m, n, p);
    let mut trace = keep_trace.then(|| RiccatiTrace::zeros(grid, n, p));
    let record = |idx: usize, y: &Srq<B>, trace: &mut Option<RiccatiTrace>| {
        if let Some(tr) = trace.as_mut() {
            la::store::<B>(&y.s, &mut tr.s[idx]);
            la::store::<B>(&y.r, &mut tr.r[idx]);
            la::store::<B>(&y.q, &mut tr.q[idx]);
        }
    };

    ev.eval(tf, &mut cs[i_start])?;
    record(nk - 1, &y, &mut trace);
    if p == 0 {
        gains(&cs[i_start], &y, &mut gw, opts.q_rcond_min)?;
        la::store::<B>(&gw.k1, &mut sched.k1[nk - 1]);
        la::store::<B>(&gw.k2, &mut sched.k2[nk - 1]);
    }
    for idx in (0..nk - 1).rev() {
        let (ta, tb) = (grid[idx + 1], grid[idx]);
        // The interval is cut into `steps` equal RK4 steps from `base` down to `tb`; a step
        // that the stiffness bound shortens re-cuts the rest of the interval from its start.
        let mut steps = opts.steps_graded(ta - tb, nk - 1 - idx, p > 0);
        let (mut base, mut h) = (ta, (ta - tb) / steps as f64);
        let mut s = 0;
        while s < steps {
            let t_hi = base - s as f64 * h;
            // k₁ first: its scratch holds `SD` (or `PE`), from which the stiffness is bounded.
            rhs_fn(&cs[i_start], &y, &mut rw, &mut k[0]);
            let h_stiff = stiff_step_limit(&cs[i_start], &mut rw, inverse, h, opts.stiff_step);
            if h > h_stiff {
                let left = ((t_hi - tb) / h_stiff).ceil();
                if left.is_nan() || left > MAX_STIFF_STEPS {
                    return Err(SweepError::TooStiff {
                        t: t_hi,
                        rate: opts.stiff_step / h_stiff,
                        steps: left,
                    });
                }
                (base, steps, s) = (t_hi, left as usize, 0);
                h = (t_hi - tb) / left;
            }
            let t_lo = if s + 1 == steps {
                tb
            } else {
                base - (s + 1) as f64 * h
            };
            let hh = t_hi - t_lo;
            ev.eval(t_hi - 0.5 * hh, &mut cs[1])?;
            ev.eval(t_lo, &mut cs[i_end])?;
            let (c1, c2) = (&cs[1], &cs[i_end]);
            // Classical RK4 with step -hh.
            let [k1, k2, k3, k4] = &mut k;
            tmp.set_combo(&y, -0.5 * hh, k1);
            rhs_fn(c1, &tmp, &mut rw, k2);
            tmp.set_combo(&y, -0.5 * hh, k2);
            rhs_fn(c1, &tmp, &mut rw, k3);
            tmp.set_combo(&y, -hh, k3);
            rhs_fn(c2, &tmp, &mut rw, k4);
            y.rk4_update([-hh / 6.0, -hh / 3.0, -hh / 3.0, -hh / 6.0], &k);
            // Every right-hand side is exactly symmetric in `S` (or `P`) and `Q`, and the RK4
            // combinations work entry by entry, so the state stays exactly symmetric: no
            // symmetrization needed (checked in debug builds).
            debug_assert!(la::is_symmetric::<B>(&y.s) && la::is_symmetric::<B>(&y.q));
            let norm = y.max_abs();
            if norm.is_nan() || norm > opts.blowup_bound {
                return Err(SweepError::BlowUp {
                    t: t_lo,
                    norm,
                    bound: opts.blowup_bound,
                });
            }
            std::mem::swap(&mut i_start, &mut i_end);
            s += 1;
        }
        record(idx, &y, &mut trace);
        gains_fn(&cs[i_start], &y, &mut gw, opts.q_rcond_min)?;
        la::store::<B>(&gw.k1, &mut sched.k1[idx]);
        la::store::<B>(&gw.k2, &mut sched.k2[idx]);
        if p > 0 && idx == nk - 2 {
            // Q(t_f) = 0: hold the last finite gains at t_f.
            sched.k1[nk - 1] = sched.k1[idx].clone();
            sched.k2[nk - 1] = sched.k2[idx].clone();
        }
    }
    Ok((sched, trace))
}
