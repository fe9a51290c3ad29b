//! Exact zero-order-hold discretization of the linear time-varying system and of the quadratic
//! cost over one control period `[t_k, t_k + h]` (input held constant):
//!
//! `Φ̇ = FΦ, Φ(t_k) = I`; `Γ̇ = FΓ + G, Γ(t_k) = 0` (so `x_{k+1} = Φ x_k + Γ u_k`), and the sampled
//! cost `∫ ½[x; u]ᵀ[H_xx H_xτ; H_τx H_ττ][x; u] dt = ½[x_k; u_k]ᵀ[Q_d N_d; N_dᵀ R_d][x_k; u_k]` with
//! `Q̇_d = ΦᵀH_xxΦ`, `Ṅ_d = Φᵀ(H_xxΓ + H_xτ)`, `Ṙ_d = ΓᵀH_xxΓ + ΓᵀH_xτ + H_xτᵀΓ + H_ττ`.
//!
//! `Φ`, `Γ` are integrated with RK4 substeps. The cost rates depend on `Φ`, `Γ` only, not on
//! `Q_d`, `N_d`, `R_d`, so they are a quadrature: Simpson's rule on each substep, with `Φ`, `Γ` at
//! the substep's midpoint from RK4's third-order dense output
//! (`y(½) = y₀ + h(5/24 k₁ + 1/6 k₂ + 1/6 k₃ - 1/24 k₄)`) and the rate at its start taken from
//! the previous substep's end. Local error `O(h⁵)`, the order of RK4 itself, with two cost-rate
//! evaluations per substep where integrating them as RK4 states took three (`k₂`, `k₃`, `k₄`).

use crate::coeffs::{Coeffs, Evaluator};
use crate::error::SweepError;
use crate::linalg::{self as la, LinAlg};
use crate::model::StageModel;

/// Discretized period: `Φ`, `Γ`, `Q_d`, `N_d`, `R_d`.
#[derive(Debug, Clone)]
pub(crate) struct Zoh<B: LinAlg> {
    pub phi: B::Mat,
    pub gam: B::Mat,
    pub qd: B::Mat,
    pub nd: B::Mat,
    pub rd: B::Mat,
    /// `Φᵀ`, `Γᵀ`, formed (see [`Zoh::form_transposes`]) only for a backend that uses given
    /// transposes ([`LinAlg::USES_GIVEN_TRANSPOSE`]; empty otherwise): by the cost rates of a
    /// period's midpoint and end, so a discretized period hands them to the discrete step as well.
    pub phit: B::Mat,
    pub gamt: B::Mat,
}

impl<B: LinAlg> Zoh<B> {
    pub fn new(n: usize, m: usize) -> Self {
        Self {
            phi: B::zeros(n, n),
            gam: B::zeros(n, m),
            qd: B::zeros(n, n),
            nd: B::zeros(n, m),
            rd: B::zeros(m, m),
            phit: la::given_transpose_zeros::<B>(n, n),
            gamt: la::given_transpose_zeros::<B>(m, n),
        }
    }
    /// `Φᵀ`, `Γᵀ` of the current `Φ`, `Γ`, where the backend reads them.
    fn form_transposes(&mut self) {
        if B::USES_GIVEN_TRANSPOSE {
            la::transpose_into::<B>(&mut self.phit, &self.phi);
            la::transpose_into::<B>(&mut self.gamt, &self.gam);
        }
    }
    /// `(Φ, Γ) = y + a k` (the cost blocks are not touched).
    fn set_combo(&mut self, y: &Self, a: f64, k: &Self) {
        la::add_scaled::<B>(&mut self.phi, &y.phi, a, &k.phi);
        la::add_scaled::<B>(&mut self.gam, &y.gam, a, &k.gam);
    }
    /// `(Φ, Γ) += a₁k₁ + ... + a₄k₄` (terms added in order; the cost blocks are not touched).
    fn add_stages(&mut self, a: [f64; 4], k: &[Self; 4]) {
        la::axpy4::<B>(
            &mut self.phi,
            a,
            [&k[0].phi, &k[1].phi, &k[2].phi, &k[3].phi],
        );
        la::axpy4::<B>(
            &mut self.gam,
            a,
            [&k[0].gam, &k[1].gam, &k[2].gam, &k[3].gam],
        );
    }
    /// `(Q_d, N_d, R_d) += a r` for the cost rates `r`.
    fn add_cost(&mut self, a: f64, r: &Self) {
        la::axpy::<B>(&mut self.qd, a, &r.qd);
        la::axpy::<B>(&mut self.nd, a, &r.nd);
        la::axpy::<B>(&mut self.rd, a, &r.rd);
    }
}

/// Preallocated integrator for [`Zoh`].
#[derive(Debug)]
pub(crate) struct ZohIntegrator<B: LinAlg> {
    /// The last period discretized (boxed: the discrete sweep with helpers hands it over by
    /// exchanging boxes, not by copying ~6 KB).
    pub out: Box<Zoh<B>>,
    tmp: Zoh<B>,
    k: [Zoh<B>; 4],
    /// Stage slots: `c[1]` the midpoints, `c[i_start]`, `c[i_end]` the step ends.
    c: [Coeffs<B>; 3],
    i_start: usize,
    i_end: usize,
    /// `c[i_end]` holds a successfully evaluated stage at its own `t` (after a run of one step:
    /// the stage at that run's `t0`, which is the next period's `t1`).
    end_valid: bool,
    /// Cost rates (in their `qd`, `nd`, `rd` blocks) at a substep's start, midpoint and end:
    /// `rates[r_start]`, `rates[1]`, `rates[r_end]` (the end of one substep is the next one's
    /// start: the indices are exchanged).
    rates: [Zoh<B>; 3],
    r_start: usize,
    r_end: usize,
    hphi: B::Mat,
    hgam: B::Mat,
}

/// `k = (FΦ, FΓ + G)` at stage `c`, for `y = (Φ, Γ)` (the other blocks of `k` are not used).
fn rhs<B: LinAlg>(c: &Coeffs<B>, y: &Zoh<B>, k: &mut Zoh<B>) {
    if c.shift_top {
        // F = [[0, I], [X, Y]]: the top halves of F Φ, F Γ are copies.
        B::mul_shift_top(&mut k.phi, &c.f, &y.phi);
        B::mul_shift_top(&mut k.gam, &c.f, &y.gam);
    } else {
        B::mul(&mut k.phi, false, 1.0, &c.f, false, &y.phi);
        B::mul(&mut k.gam, false, 1.0, &c.f, false, &y.gam);
    }
    la::axpy::<B>(&mut k.gam, 1.0, &c.g);
}

/// The cost rates `(ΦᵀH_xxΦ, Φᵀ(H_xxΓ + H_xτ), ΓᵀH_xxΓ + ΓᵀH_xτ + H_xτᵀΓ + H_ττ)` at stage `c`
/// for `y = (Φ, Γ)` with its transposes formed ([`Zoh::form_transposes`]), into the `qd`, `nd`,
/// `rd` blocks of `d` (symmetrized).
fn cost_rate<B: LinAlg>(
    c: &Coeffs<B>,
    y: &Zoh<B>,
    hphi: &mut B::Mat,
    hgam: &mut B::Mat,
    d: &mut Zoh<B>,
) {
    // A diagonal H_xx (tracking cost) scales rows instead of a dense product.
    if c.hxx_diag {
        la::mul_diag_left::<B>(hphi, &c.hxx, &y.phi);
    } else {
        B::mul(hphi, false, 1.0, &c.hxx, false, &y.phi);
    }
    B::mul_tn_symmetric_given(&mut d.qd, false, 1.0, &y.phi, &y.phit, hphi);
    if c.hxx_diag {
        la::mul_diag_left::<B>(hgam, &c.hxx, &y.gam);
    } else {
        B::mul(hgam, false, 1.0, &c.hxx, false, &y.gam);
    }
    if !c.hxu_zero {
        la::axpy::<B>(hgam, 1.0, &c.hxu);
    }
    B::mul_tn_given(&mut d.nd, false, 1.0, &y.phi, &y.phit, hgam);
    B::mul_tn_given(&mut d.rd, false, 1.0, &y.gam, &y.gamt, hgam);
    if !c.hxu_zero {
        B::mul(&mut d.rd, true, 1.0, &c.hxu, true, &y.gam);
    }
    la::axpy::<B>(&mut d.rd, 1.0, &c.huu);
    la::symmetrize::<B>(&mut d.rd);
}

/// `cost_rate` at the start of a period, where `Φ = I`, `Γ = 0`: `(H_xx, H_xτ, H_ττ)`
/// (symmetrized as `cost_rate` does), without the products by the identity and by zero.
fn cost_rate_at_start<B: LinAlg>(c: &Coeffs<B>, d: &mut Zoh<B>) {
    la::copy::<B>(&mut d.qd, &c.hxx);
    la::symmetrize::<B>(&mut d.qd);
    la::copy::<B>(&mut d.nd, &c.hxu);
    la::copy::<B>(&mut d.rd, &c.huu);
    la::symmetrize::<B>(&mut d.rd);
}

impl<B: LinAlg> ZohIntegrator<B> {
    pub fn new(n: usize, m: usize) -> Self {
        Self {
            out: Box::new(Zoh::new(n, m)),
            tmp: Zoh::new(n, m),
            k: std::array::from_fn(|_| Zoh::new(n, m)),
            c: std::array::from_fn(|_| Coeffs::new_zoh(n, m)),
            i_start: 0,
            i_end: 2,
            end_valid: false,
            rates: std::array::from_fn(|_| Zoh::new(n, m)),
            r_start: 0,
            r_end: 2,
            hphi: B::zeros(n, n),
            hgam: B::zeros(n, m),
        }
    }

    /// Evaluates the model at `t` into slot `i`, unless slot `i_end` already holds the stage at
    /// exactly `t` from an earlier successful evaluation (the discrete sweep runs the periods
    /// backward, so the start of one period is the end of the next one run): then the two
    /// slots' indices are exchanged instead.
    fn eval_into<Mdl: StageModel + ?Sized>(
        &mut self,
        ev: &mut Evaluator<'_, Mdl>,
        t: f64,
        i: usize,
    ) -> Result<(), SweepError> {
        if self.end_valid && self.c[self.i_end].t.to_bits() == t.to_bits() {
            if i == self.i_start {
                std::mem::swap(&mut self.i_start, &mut self.i_end);
            }
            self.end_valid = false;
            return Ok(());
        }
        if i == self.i_end {
            self.end_valid = false;
        }
        ev.eval(t, &mut self.c[i])
    }

    /// Discretizes `[t0, t1]` with `steps` RK4 steps into `self.out`.
    pub fn run<Mdl: StageModel + ?Sized>(
        &mut self,
        ev: &mut Evaluator<'_, Mdl>,
        t0: f64,
        t1: f64,
        steps: usize,
    ) -> Result<(), SweepError> {
        let (n, _) = B::shape(&self.out.phi);
        {
            let y = &mut *self.out;
            for z in [&mut y.phi, &mut y.gam, &mut y.qd, &mut y.nd, &mut y.rd] {
                la::scale::<B>(z, 0.0);
            }
            for i in 0..n {
                la::set::<B>(&mut y.phi, i, i, 1.0);
            }
        }
        let h = (t1 - t0) / steps as f64;
        let i_start = self.i_start;
        self.eval_into(ev, t0, i_start)?;
        for s in 0..steps {
            let ta = t0 + s as f64 * h;
            let tb = if s + 1 == steps { t1 } else { ta + h };
            let hh = tb - ta;
            ev.eval(ta + 0.5 * hh, &mut self.c[1])?;
            let i_end = self.i_end;
            if s + 1 == steps {
                self.eval_into(ev, tb, i_end)?;
            } else {
                self.end_valid = false;
                ev.eval(tb, &mut self.c[i_end])?;
            }
            let (c0, c1, c2) = (&self.c[self.i_start], &self.c[1], &self.c[self.i_end]);
            let y = &mut *self.out;
            let [k1, k2, k3, k4] = &mut self.k;
            let (hphi, hgam) = (&mut self.hphi, &mut self.hgam);
            let (rates, r_start, r_end) = (&mut self.rates, self.r_start, self.r_end);
            // The cost rate at the start: (H_xx, H_xτ, H_ττ) at Φ = I, Γ = 0, else the previous
            // substep's end.
            if s == 0 {
                cost_rate_at_start(c0, &mut rates[r_start]);
                // At Φ = I, Γ = 0: k₁ = (F, G) without the products.
                la::copy::<B>(&mut k1.phi, &c0.f);
                la::copy::<B>(&mut k1.gam, &c0.g);
            } else {
                rhs(c0, y, k1);
            }
            self.tmp.set_combo(y, 0.5 * hh, k1);
            rhs(c1, &self.tmp, k2);
            self.tmp.set_combo(y, 0.5 * hh, k2);
            rhs(c1, &self.tmp, k3);
            self.tmp.set_combo(y, hh, k3);
            rhs(c2, &self.tmp, k4);
            // (Φ, Γ) at the midpoint by the dense output, then at the end.
            la::copy::<B>(&mut self.tmp.phi, &y.phi);
            la::copy::<B>(&mut self.tmp.gam, &y.gam);
            let ks = [&*k1, &*k2, &*k3, &*k4];
            let mid = [5.0 * hh / 24.0, hh / 6.0, hh / 6.0, -hh / 24.0];
            la::axpy4::<B>(&mut self.tmp.phi, mid, ks.map(|k| &k.phi));
            la::axpy4::<B>(&mut self.tmp.gam, mid, ks.map(|k| &k.gam));
            self.tmp.form_transposes();
            cost_rate(c1, &self.tmp, hphi, hgam, &mut rates[1]);
            y.add_stages([hh / 6.0, hh / 3.0, hh / 3.0, hh / 6.0], &self.k);
            y.form_transposes();
            cost_rate(c2, y, hphi, hgam, &mut rates[r_end]);
            // Simpson: sums of exactly symmetric rates, so Q_d and R_d stay exactly symmetric.
            y.add_cost(hh / 6.0, &rates[r_start]);
            y.add_cost(4.0 * hh / 6.0, &rates[1]);
            y.add_cost(hh / 6.0, &rates[r_end]);
            std::mem::swap(&mut self.r_start, &mut self.r_end);
            // The end of this step is the start of the next; the old start (the stage at this
            // period's t0 after the last step) becomes the reusable end for the period before.
            std::mem::swap(&mut self.i_start, &mut self.i_end);
        }
        self.end_valid = true;
        Ok(())
    }
}

/// The periods `[t_j, t_{j+1}]` of a uniform control grid discretized from a stage model: the
/// model's evaluator and an integrator, with the grid and the substeps per period.
#[derive(Debug)]
pub(crate) struct Discretizer<'a, B: LinAlg, Mdl: StageModel + ?Sized> {
    pub ev: Evaluator<'a, Mdl>,
    pub zoh: ZohIntegrator<B>,
    grid: &'a [f64],
    steps: usize,
}

impl<'a, B: LinAlg, Mdl: StageModel + ?Sized> Discretizer<'a, B, Mdl> {
    pub fn new(model: &'a mut Mdl, grid: &'a [f64], steps: usize) -> Self {
        let (n, m) = model.dims();
        Self {
            ev: Evaluator::new(model),
            zoh: ZohIntegrator::new(n, m),
            grid,
            steps,
        }
    }

    /// Discretizes period `j` into `self.zoh.out`.
    pub fn period(&mut self, j: usize) -> Result<(), SweepError> {
        let grid = self.grid;
        self.zoh.run(&mut self.ev, grid[j], grid[j + 1], self.steps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::NalgebraStack;
    use crate::model::{FnModel, Stage};
    use nalgebra::DMatrix;

    /// A time-invariant system with cross weight (n = 3, m = 2): `[F, G, H_xx, H_xτ, H_ττ]`.
    fn blocks() -> [DMatrix<f64>; 5] {
        [
            DMatrix::from_row_slice(3, 3, &[0.1, 1.0, 0.0, -2.0, -0.3, 0.5, 0.2, 0.0, -1.0]),
            DMatrix::from_row_slice(3, 2, &[0.0, 0.3, 1.0, 0.0, 0.4, 1.0]),
            DMatrix::from_row_slice(3, 3, &[2.0, 0.3, 0.1, 0.3, 1.0, 0.0, 0.1, 0.0, 0.5]),
            DMatrix::from_row_slice(3, 2, &[0.1, 0.0, 0.0, 0.2, 0.05, 0.0]),
            DMatrix::from_row_slice(2, 2, &[1.0, 0.2, 0.2, 0.7]),
        ]
    }

    /// Van Loan: with `A = [[F, G], [0, 0]]`, `W = [[H_xx, H_xτ], [H_xτᵀ, H_ττ]]` and
    /// `exp([[-Aᵀ, W], [0, A]] h) = [[·, E₁₂], [0, E₂₂]]`: `E₂₂ = [[Φ, Γ], [0, I]]` and
    /// `E₂₂ᵀE₁₂ = [[Q_d, N_d], [N_dᵀ, R_d]]`.
    fn exact(h: f64) -> (DMatrix<f64>, DMatrix<f64>) {
        let [f, g, hxx, hxu, huu] = blocks();
        let k = 5;
        let mut a = DMatrix::zeros(k, k);
        a.view_mut((0, 0), (3, 3)).copy_from(&f);
        a.view_mut((0, 3), (3, 2)).copy_from(&g);
        let mut w = DMatrix::zeros(k, k);
        w.view_mut((0, 0), (3, 3)).copy_from(&hxx);
        w.view_mut((0, 3), (3, 2)).copy_from(&hxu);
        w.view_mut((3, 0), (2, 3)).copy_from(&hxu.transpose());
        w.view_mut((3, 3), (2, 2)).copy_from(&huu);
        let mut c = DMatrix::zeros(2 * k, 2 * k);
        c.view_mut((0, 0), (k, k)).copy_from(&(-a.transpose()));
        c.view_mut((0, k), (k, k)).copy_from(&w);
        c.view_mut((k, k), (k, k)).copy_from(&a);
        let e = (c * h).exp();
        let e22 = e.view((k, k), (k, k)).into_owned();
        let cost = e22.transpose() * e.view((0, k), (k, k));
        (e22, cost)
    }

    /// `[[Φ, Γ], [0, I]]` and the cost matrix from the integrator with `steps` substeps.
    fn integrated(h: f64, steps: usize) -> (DMatrix<f64>, DMatrix<f64>) {
        let [f, g, hxx, hxu, huu] = blocks();
        let mut model = FnModel::new(3, 2, |_t: f64, s: &mut Stage| {
            s.f.copy_from(&f);
            s.g.copy_from(&g);
            s.hxx.copy_from(&hxx);
            s.hxu.copy_from(&hxu);
            s.huu.copy_from(&huu);
            Ok(())
        });
        let grid = [0.0, h];
        let mut periods = Discretizer::<NalgebraStack, _>::new(&mut model, &grid, steps);
        periods.period(0).unwrap();
        let zoh = &periods.zoh;
        let get = |a: &<NalgebraStack as LinAlg>::Mat, r, c| {
            let mut d = DMatrix::zeros(r, c);
            la::store::<NalgebraStack>(a, &mut d);
            d
        };
        let y = &zoh.out;
        let mut e22 = DMatrix::identity(5, 5);
        e22.view_mut((0, 0), (3, 3)).copy_from(&get(&y.phi, 3, 3));
        e22.view_mut((0, 3), (3, 2)).copy_from(&get(&y.gam, 3, 2));
        let mut cost = DMatrix::zeros(5, 5);
        let nd = get(&y.nd, 3, 2);
        cost.view_mut((0, 0), (3, 3)).copy_from(&get(&y.qd, 3, 3));
        cost.view_mut((0, 3), (3, 2)).copy_from(&nd);
        cost.view_mut((3, 0), (2, 3)).copy_from(&nd.transpose());
        cost.view_mut((3, 3), (2, 2)).copy_from(&get(&y.rd, 2, 2));
        (e22, cost)
    }

    /// Against the matrix exponential: accurate to round-off with fine substeps, and one
    /// substep's error falls like `h⁵` (local order of RK4 for Φ, Γ and of Simpson with the
    /// dense-output midpoint for the cost).
    #[test]
    fn discretization_matches_van_loan_with_fifth_order_local_error() {
        let err = |h: f64, steps| {
            let ((pe, ce), (pi, ci)) = (exact(h), integrated(h, steps));
            ((pi - &pe).amax() / pe.amax(), (ci - &ce).amax() / ce.amax())
        };
        let (p, c) = err(0.1, 128);
        assert!(p < 1e-13 && c < 1e-13, "128 substeps: {p:e} {c:e}");
        let (p1, c1) = err(0.2, 1);
        let (p2, c2) = err(0.1, 1);
        let (op, oc) = ((p1 / p2).log2(), (c1 / c2).log2() + 1.0);
        eprintln!("one substep, h = 0.2 / 0.1: Phi, Gamma {p1:e} / {p2:e}, cost {c1:e} / {c2:e}");
        // The cost itself grows like h: its relative error falls like h⁴ for an h⁵ absolute one.
        assert!(op > 4.5 && oc > 4.5, "orders {op} {oc}");
    }
}
