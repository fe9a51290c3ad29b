//! Optimal gains along the nominal (paper sections 3-5):
//!
//! 1. at any t, the nominal x0(t) = (q0, qd0) from the analytic path and tau0(t) by the control
//!    model's inverse dynamics (eq. 2);
//! 2. F(t), G(t) of eq. (12-13) from the dynamics crate's dual-number `state_space` (eq. 5-13);
//! 3. the costate lambda(t) of eq. (19) ([`crate::costate`]), zero for a tracking cost;
//! 4. the second-variation Hamiltonian blocks (eq. 24) `H_xx = L_xx + sum_i lambda_i f_i,xx`,
//!    `H_xtau = L_xtau + sum_i lambda_i f_i,xtau`, `H_tautau = L_tautau + sum_i lambda_i f_i,tautau`
//!    with `L_xx = Q`, `L_xtau = 0`, `L_tautau = R` and the lambda-weighted Hessian of the
//!    forward dynamics by nested duals (`costate_hessian`; skipped only where lambda is exactly
//!    zero, when it contributes exactly zero);
//! 5. the sweep (eq. 29-40) of the `sweep` crate, continuous (the stage matrices are evaluated
//!    exactly at every RK4 node, between knots too) or discrete (zero-order hold at the
//!    controller period), giving K1, K2 at the controller ticks; x0 and tau0 are filled in.
//!
//! Terminal data (eq. 34-35): `S_f = phi_xx = H` (phi's weight; `(psi_x^T nu)_x = 0` for the
//! linear constraint psi = x(tf) - xf), `psi_x = I` with the constraint, none without.

use std::sync::Arc;
use std::time::Instant;

use dynamics::{Model, Workspace};
use nalgebra::{DMatrix, DVector};
use sweep::{FnModel, GainSchedule, Stage, SweepOptions, Terminal};

use crate::controller::FeedbackGains;
use crate::costate::costate_backward;
use crate::error::{Result, SimError};
use crate::model_dynamics::dyn_err;
use crate::nominal::Nominal;
use crate::provider::OptimalGains;
use crate::scenario::{Scenario, SweepMethod};

/// A sweep [`GainSchedule`] as the optimal controller's [`FeedbackGains`]: zero-order-hold
/// lookup, `K1[k]` applies on `[t_k, t_k+1)` (the schedule's convention for a sampled
/// controller; the controller ticks are the knots).
#[derive(Debug, Clone)]
pub struct ScheduleGains(pub GainSchedule);

impl FeedbackGains for ScheduleGains {
    fn inputs(&self) -> usize {
        self.0.dims().0
    }
    fn states(&self) -> usize {
        self.0.dims().1
    }
    fn k1(&self, t: f64, out: &mut [f64]) -> Result<()> {
        let k = &self.0.k1[self.0.index_at(t)];
        let (m, n) = k.shape();
        if out.len() != m * n {
            return Err(SimError::Dimension {
                what: "K1 buffer",
                expected: m * n,
                got: out.len(),
            });
        }
        for i in 0..m {
            for j in 0..n {
                out[i * n + j] = k[(i, j)];
            }
        }
        Ok(())
    }
}

fn to_dmatrix(a: &[Vec<f64>]) -> DMatrix<f64> {
    DMatrix::from_fn(a.len(), a.len(), |i, j| a[i][j])
}

/// Evaluates the stage matrices of the control model along the nominal.
struct StageEval<'a> {
    model: &'a Model,
    ws: Workspace,
    nominal: &'a Nominal,
    q_w: DMatrix<f64>,
    r_w: DMatrix<f64>,
    lambda_t: Vec<f64>,
    lambda: Vec<DVector<f64>>,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
    lam: Vec<f64>,
}

impl StageEval<'_> {
    fn nominal_at(&mut self, t: f64) -> Result<()> {
        self.nominal
            .desired(t, &mut self.q, &mut self.qd, &mut self.qdd);
        let tau = self
            .ws
            .inverse_dynamics(self.model, &self.q, &self.qd, &self.qdd)
            .map_err(dyn_err)?;
        self.tau.copy_from_slice(tau);
        Ok(())
    }

    /// F, G at time t (into `out.f`, `out.g`).
    fn linear(&mut self, t: f64, out: &mut Stage) -> Result<()> {
        self.nominal_at(t)?;
        let ss = self
            .ws
            .state_space(self.model, &self.q, &self.qd, &self.tau)
            .map_err(|e| SimError::Dynamics(format!("state_space at t = {t}: {e}")))?;
        out.f.copy_from(&ss.f);
        out.g.copy_from(&ss.g);
        Ok(())
    }

    /// The full stage at time t.
    fn stage(&mut self, t: f64, out: &mut Stage) -> Result<()> {
        self.linear(t, out)?;
        out.hxx.copy_from(&self.q_w);
        out.hxu.fill(0.0);
        out.huu.copy_from(&self.r_w);
        // lambda(t): linear between the costate knots.
        let tt = &self.lambda_t;
        let s = ((t - tt[0]) / (tt[1] - tt[0])).clamp(0.0, (tt.len() - 1) as f64);
        let k = (s.floor() as usize).min(tt.len() - 2);
        let w = s - k as f64;
        for i in 0..self.lam.len() {
            self.lam[i] = self.lambda[k][i] + w * (self.lambda[k + 1][i] - self.lambda[k][i]);
        }
        if self.lam.iter().any(|v| *v != 0.0) {
            let h = self
                .ws
                .costate_hessian(self.model, &self.q, &self.qd, &self.tau, &self.lam)
                .map_err(|e| SimError::Dynamics(format!("costate_hessian at t = {t}: {e}")))?;
            out.hxx += &h.xx;
            out.hxu += &h.xtau;
            out.huu += &h.tautau;
        }
        Ok(())
    }
}

/// The gain schedule of the scenario along `nominal` with the control model `model`.
pub fn gain_schedule(
    model: &Model,
    scenario: &Scenario,
    nominal: &Nominal,
    method: SweepMethod,
) -> Result<GainSchedule> {
    let n = nominal.n;
    let nx = 2 * n;
    let q_w = to_dmatrix(&scenario.cost_q(n)?);
    let r_w = to_dmatrix(&scenario.cost_r(n)?);
    let phi = to_dmatrix(&scenario.phi(n)?);
    let grid = nominal.times();
    let mut ev = StageEval {
        model,
        ws: Workspace::new(model),
        nominal,
        q_w,
        r_w,
        lambda_t: grid.clone(),
        lambda: Vec::new(),
        q: vec![0.0; n],
        qd: vec![0.0; n],
        qdd: vec![0.0; n],
        tau: vec![0.0; n],
        lam: vec![0.0; nx],
    };
    // Eq. (19): F at the knots, L_x = Q (x0 - x_d) = 0 (the desired trajectory is the nominal),
    // lambda(tf) = phi_x + psi_x^T nu = H (x0(tf) - xf) + nu = 0 with nu = 0 on the nominal.
    let mut st = Stage::zeros(nx, n);
    let mut f_knots = Vec::with_capacity(grid.len());
    for &t in &grid {
        ev.linear(t, &mut st)?;
        f_knots.push(st.f.clone());
    }
    let lx = vec![DVector::zeros(nx); grid.len()];
    let lambda_f = DVector::zeros(nx);
    ev.lambda = costate_backward(&grid, &f_knots, &lx, &lambda_f);

    let terminal = if scenario.cost.terminal_constraint {
        Terminal::full_state(phi)
    } else {
        Terminal::free(phi)
    };
    let opts = SweepOptions::default();
    let mut sm = FnModel::new(nx, n, |t: f64, out: &mut Stage| {
        ev.stage(t, out).map_err(|e| Box::new(e) as sweep::BoxError)
    });
    let mut sched = match method {
        SweepMethod::Continuous => sweep::sweep_continuous(&mut sm, &terminal, &grid, &opts),
        SweepMethod::Discrete => sweep::sweep_discrete(&mut sm, &terminal, &grid, &opts),
    }
    .map_err(|e| SimError::Sweep(e.to_string()))?;
    let x0 = (0..=nominal.intervals)
        .map(|k| {
            DVector::from_iterator(
                nx,
                nominal
                    .row(&nominal.q, k)
                    .iter()
                    .chain(nominal.row(&nominal.qd, k))
                    .copied(),
            )
        })
        .collect();
    let tau0 = (0..=nominal.intervals)
        .map(|k| DVector::from_column_slice(nominal.row(&nominal.tau0, k)))
        .collect();
    sched
        .set_nominal(x0, tau0)
        .map_err(|e| SimError::Sweep(e.to_string()))?;
    Ok(sched)
}

/// [`gain_schedule`] with the scenario's method, timed, as the optimal controller's gains.
pub fn optimal_gains(
    model: &Model,
    scenario: &Scenario,
    nominal: &Nominal,
) -> Result<OptimalGains> {
    let start = Instant::now();
    let sched = gain_schedule(model, scenario, nominal, scenario.cost.method)?;
    Ok(OptimalGains {
        gains: Arc::new(ScheduleGains(sched)),
        wall_time: start.elapsed().as_secs_f64(),
    })
}
