//! Exact zero-order-hold discretization of the linear time-varying system and of the quadratic
//! cost over one control period `[t_k, t_k + h]` (input held constant):
//!
//! `Φ̇ = FΦ, Φ(t_k) = I`; `Γ̇ = FΓ + G, Γ(t_k) = 0` (so `x_{k+1} = Φ x_k + Γ u_k`), and the sampled
//! cost `∫ ½[x; u]ᵀ[H_xx H_xτ; H_τx H_ττ][x; u] dt = ½[x_k; u_k]ᵀ[Q_d N_d; N_dᵀ R_d][x_k; u_k]` with
//! `Q̇_d = ΦᵀH_xxΦ`, `Ṅ_d = Φᵀ(H_xxΓ + H_xτ)`, `Ṙ_d = ΓᵀH_xxΓ + ΓᵀH_xτ + H_xτᵀΓ + H_ττ`, all
//! integrated together with RK4 substeps.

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
}

impl<B: LinAlg> Zoh<B> {
    pub fn new(n: usize, m: usize) -> Self {
        Self {
            phi: B::zeros(n, n),
            gam: B::zeros(n, m),
            qd: B::zeros(n, n),
            nd: B::zeros(n, m),
            rd: B::zeros(m, m),
        }
    }
    fn set_combo(&mut self, y: &Self, a: f64, k: &Self) {
        la::add_scaled::<B>(&mut self.phi, &y.phi, a, &k.phi);
        la::add_scaled::<B>(&mut self.gam, &y.gam, a, &k.gam);
        la::add_scaled::<B>(&mut self.qd, &y.qd, a, &k.qd);
        la::add_scaled::<B>(&mut self.nd, &y.nd, a, &k.nd);
        la::add_scaled::<B>(&mut self.rd, &y.rd, a, &k.rd);
    }
    /// The RK4 update `self += a₁k₁ + ... + a₄k₄` (terms added in order).
    fn rk4_update(&mut self, a: [f64; 4], k: &[Self; 4]) {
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
        la::axpy4::<B>(&mut self.qd, a, [&k[0].qd, &k[1].qd, &k[2].qd, &k[3].qd]);
        la::axpy4::<B>(&mut self.nd, a, [&k[0].nd, &k[1].nd, &k[2].nd, &k[3].nd]);
        la::axpy4::<B>(&mut self.rd, a, [&k[0].rd, &k[1].rd, &k[2].rd, &k[3].rd]);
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
    hphi: B::Mat,
    hgam: B::Mat,
}

fn rhs<B: LinAlg>(c: &Coeffs<B>, y: &Zoh<B>, hphi: &mut B::Mat, hgam: &mut B::Mat, d: &mut Zoh<B>) {
    if c.shift_top {
        // F = [[0, I], [X, Y]]: the top halves of F Φ, F Γ are copies.
        B::mul_shift_top(&mut d.phi, &c.f, &y.phi);
        B::mul_shift_top(&mut d.gam, &c.f, &y.gam);
    } else {
        B::mul(&mut d.phi, false, 1.0, &c.f, false, &y.phi);
        B::mul(&mut d.gam, false, 1.0, &c.f, false, &y.gam);
    }
    la::axpy::<B>(&mut d.gam, 1.0, &c.g);
    // A diagonal H_xx (tracking cost) scales rows instead of a dense product.
    if c.hxx_diag {
        la::mul_diag_left::<B>(hphi, &c.hxx, &y.phi);
    } else {
        B::mul(hphi, false, 1.0, &c.hxx, false, &y.phi);
    }
    B::mul(&mut d.qd, false, 1.0, &y.phi, true, hphi);
    la::symmetrize::<B>(&mut d.qd);
    if c.hxx_diag {
        la::mul_diag_left::<B>(hgam, &c.hxx, &y.gam);
    } else {
        B::mul(hgam, false, 1.0, &c.hxx, false, &y.gam);
    }
    if !c.hxu_zero {
        la::axpy::<B>(hgam, 1.0, &c.hxu);
    }
    B::mul(&mut d.nd, false, 1.0, &y.phi, true, hgam);
    B::mul(&mut d.rd, false, 1.0, &y.gam, true, hgam);
    if !c.hxu_zero {
        B::mul(&mut d.rd, true, 1.0, &c.hxu, true, &y.gam);
    }
    la::axpy::<B>(&mut d.rd, 1.0, &c.huu);
    la::symmetrize::<B>(&mut d.rd);
}

/// `rhs` at the start of a period, where `Φ = I` and `Γ = Q_d = N_d = R_d = 0`:
/// `Φ̇ = F`, `Γ̇ = G`, `Q̇_d = H_xx`, `Ṅ_d = H_xτ`, `Ṙ_d = H_ττ` (symmetrized as `rhs` does),
/// without the products by the identity and by zero.
fn rhs_at_start<B: LinAlg>(c: &Coeffs<B>, d: &mut Zoh<B>) {
    la::copy::<B>(&mut d.phi, &c.f);
    la::copy::<B>(&mut d.gam, &c.g);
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
            if s == 0 {
                rhs_at_start(c0, k1);
            } else {
                rhs(c0, y, hphi, hgam, k1);
            }
            self.tmp.set_combo(y, 0.5 * hh, k1);
            rhs(c1, &self.tmp, hphi, hgam, k2);
            self.tmp.set_combo(y, 0.5 * hh, k2);
            rhs(c1, &self.tmp, hphi, hgam, k3);
            self.tmp.set_combo(y, hh, k3);
            rhs(c2, &self.tmp, hphi, hgam, k4);
            y.rk4_update([hh / 6.0, hh / 3.0, hh / 3.0, hh / 6.0], &self.k);
            la::symmetrize::<B>(&mut y.qd);
            la::symmetrize::<B>(&mut y.rd);
            // The end of this step is the start of the next; the old start (the stage at this
            // period's t0 after the last step) becomes the reusable end for the period before.
            std::mem::swap(&mut self.i_start, &mut self.i_end);
        }
        self.end_valid = true;
        Ok(())
    }
}
