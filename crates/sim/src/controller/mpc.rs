//! Model-predictive control within the torque limits (issue 26): every `knot_dt` the
//! box-constrained DDP of `crates/ocp` is re-solved from the measured state over a receding
//! horizon of `horizon` knots of `knot_dt` (the reference: the nominal `x0(t)`, `tau0(t)`, held
//! at its final rest state past `tf`), warm-started from the previous plan shifted by one knot;
//! between solves the plan's time-varying gains act:
//! `tau = clamp(ū_j + K_j (x - x̄(t)))`, `x̄` interpolated between the plan's knots. Every torque
//! it commands lies inside the limits by construction (the plan's box and the final clamp).
//!
//! Model error is met by a disturbance estimate `d̂` (offset-free MPC): at each tick the torque
//! the model misses over the last tick, `r = M(q) (Δq̇/Δt - a(q, q̇, τ + d̂))`, is integrated by a
//! first-order filter of time constant `observer_tc`, `d̂ += Δt/(tc + Δt) r`, and the plan is made
//! on the model with motor torque `u + d̂` (friction, payload and mass error become a known
//! additive torque the plan compensates within the limits).

use std::sync::Arc;

use dynamics::{Model, Workspace};
use ocp::{Bounds, BoxDdp, EulerArm, Options, TrackingCost};

use super::Controller;
use crate::error::{Result, SimError};
use crate::nominal::Nominal;

/// Tuning of [`Mpc`].
#[derive(Debug, Clone, PartialEq)]
pub struct MpcSettings {
    /// Knots of the receding horizon.
    pub horizon: usize,
    /// Period of the plan's knots and of the re-solves, s.
    pub knot_dt: f64,
    /// DDP iterations of a warm re-solve (the first, cold, solve takes up to 20 times more).
    pub max_iter: usize,
    /// Time constant of the disturbance estimate, s (0: no estimate).
    pub observer_tc: f64,
    /// Terminal weight of the horizon as a multiple of `Q`.
    pub terminal_scale: f64,
    /// Multiplier of the state weight on the knots at and after `tf`: the receding horizon's
    /// stand-in for the paper's terminal constraint (the final state held hard at the end).
    pub final_weight: f64,
    /// State weights (diagonal of `Q`, `2n`).
    pub q_diag: Vec<f64>,
    /// Torque weights (diagonal of `R`, `n`).
    pub r_diag: Vec<f64>,
    /// Joint position and velocity limits in the plan, `(weight, margin)`: the model's finite
    /// limits shrunk by `margin`, kept by an exterior penalty of `weight`
    /// (`ocp::TrackingCost::set_state_limits`); `None`: no state limits.
    pub state_limits: Option<(f64, f64)>,
}

/// The receding-horizon box-DDP controller.
pub struct Mpc {
    name: String,
    nominal: Arc<Nominal>,
    model: Model,
    ws: Workspace,
    arm: EulerArm,
    cost: TrackingCost,
    bounds: Bounds,
    ddp: BoxDdp,
    s: MpcSettings,
    n: usize,
    /// Time of knot 0 of the current plan.
    t_plan: f64,
    planned: bool,
    d_hat: Vec<f64>,
    prev_x: Vec<f64>,
    prev_tau: Vec<f64>,
    prev_t: f64,
    have_prev: bool,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau0: Vec<f64>,
    work: Vec<f64>,
}

impl std::fmt::Debug for Mpc {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mpc")
            .field("name", &self.name)
            .field("settings", &self.s)
            .finish_non_exhaustive()
    }
}

/// The model's joint position and velocity limits as a state box, shrunk by `margin` where
/// finite (a box narrower than twice the margin collapses to its middle).
fn state_box(model: &Model, margin: f64) -> (Vec<f64>, Vec<f64>) {
    let n = model.dof();
    let (mut lower, mut upper) = (vec![f64::NEG_INFINITY; 2 * n], vec![f64::INFINITY; 2 * n]);
    for (i, p) in model.position_limits().iter().enumerate() {
        let mid = 0.5 * (p[0] + p[1]);
        if p[0].is_finite() {
            lower[i] = (p[0] + margin).min(if p[1].is_finite() { mid } else { f64::INFINITY });
        }
        if p[1].is_finite() {
            upper[i] = (p[1] - margin).max(if p[0].is_finite() {
                mid
            } else {
                f64::NEG_INFINITY
            });
        }
    }
    for (i, v) in model.velocity_limits().iter().enumerate() {
        if v.is_finite() {
            let w = (v - margin).max(0.0);
            lower[n + i] = -w;
            upper[n + i] = w;
        }
    }
    (lower, upper)
}

fn ocp_err(key: &str, e: ocp::OcpError) -> SimError {
    SimError::invalid(key, e.to_string())
}

impl Mpc {
    /// The controller on the planning `model` (its torque limits are the box).
    pub fn new(
        name: impl Into<String>,
        nominal: Arc<Nominal>,
        model: Model,
        s: MpcSettings,
    ) -> Result<Self> {
        let n = model.dof();
        if s.horizon == 0 || s.max_iter == 0 {
            return Err(SimError::invalid(
                "controllers.horizon",
                "horizon and max_iter must be at least 1",
            ));
        }
        if !(s.observer_tc >= 0.0 && s.observer_tc.is_finite()) {
            return Err(SimError::invalid(
                "controllers.observer_tc",
                format!("must be finite and >= 0, got {}", s.observer_tc),
            ));
        }
        if !(s.final_weight >= 0.0 && s.final_weight.is_finite()) {
            return Err(SimError::invalid(
                "controllers.final_weight",
                format!("must be finite and >= 0, got {}", s.final_weight),
            ));
        }
        if !(s.terminal_scale >= 0.0 && s.terminal_scale.is_finite()) {
            return Err(SimError::invalid(
                "controllers.terminal_scale",
                format!("must be finite and >= 0, got {}", s.terminal_scale),
            ));
        }
        let qf: Vec<f64> = s.q_diag.iter().map(|q| q * s.terminal_scale).collect();
        let mut cost = TrackingCost::diagonal(s.horizon, s.knot_dt, &s.q_diag, &s.r_diag, &qf)
            .map_err(|e| ocp_err("controllers.q_diag", e))?;
        if let Some((weight, margin)) = s.state_limits {
            let (lower, upper) = state_box(&model, margin);
            if lower.len() == cost.nx() {
                cost.set_state_limits(&lower, &upper, weight)
                    .map_err(|e| ocp_err("controllers.state_limits", e))?;
            }
        }
        if cost.nx() != 2 * n || cost.nu() != n {
            return Err(SimError::invalid(
                "controllers.q_diag",
                format!("needs {} state and {n} torque weights", 2 * n),
            ));
        }
        let bounds = Bounds::symmetric(model.torque_limits())
            .map_err(|e| ocp_err("robot torque limits", e))?;
        let arm = EulerArm::new(model.clone(), s.knot_dt)
            .map_err(|e| ocp_err("controllers.knot_dt", e))?;
        let ddp = BoxDdp::new(2 * n, n, s.horizon, Options::default())
            .map_err(|e| ocp_err("controllers", e))?;
        Ok(Self {
            name: name.into(),
            nominal,
            ws: Workspace::new(&model),
            model,
            arm,
            cost,
            bounds,
            ddp,
            n,
            t_plan: 0.0,
            planned: false,
            d_hat: vec![0.0; n],
            prev_x: vec![0.0; 2 * n],
            prev_tau: vec![0.0; n],
            prev_t: 0.0,
            have_prev: false,
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
            tau0: vec![0.0; n],
            work: vec![0.0; n],
            s,
        })
    }

    /// The disturbance estimate `d̂` (N m per joint).
    pub fn disturbance(&self) -> &[f64] {
        &self.d_hat
    }

    /// `d̂ += β M(q) (Δq̇/Δt - a(q, q̇, τ + d̂))` over the last tick, `β = Δt/(tc + Δt)`.
    fn observe(&mut self, t: f64, x: &[f64]) -> Result<()> {
        let dt = t - self.prev_t;
        if !self.have_prev || self.s.observer_tc == 0.0 || dt <= 0.0 {
            return Ok(());
        }
        let n = self.n;
        let (q, qd) = self.prev_x.split_at(n);
        for i in 0..n {
            self.work[i] = self.prev_tau[i] + self.d_hat[i];
        }
        let a = self
            .ws
            .forward_dynamics(&self.model, q, qd, &self.work)
            .map_err(SimError::from)?;
        for i in 0..n {
            // measured minus modelled acceleration
            self.qdd[i] = (x[n + i] - qd[i]) / dt - a[i];
        }
        let m = self
            .ws
            .mass_matrix(&self.model, q)
            .map_err(SimError::from)?;
        let beta = dt / (self.s.observer_tc + dt);
        for i in 0..n {
            let r: f64 = (0..n).map(|j| m[(i, j)] * self.qdd[j]).sum();
            self.d_hat[i] += beta * r;
        }
        Ok(())
    }

    /// Re-solves from `x` at `t` over the horizon starting at `t`.
    fn plan(&mut self, t: f64, x: &[f64]) -> Result<()> {
        let (n, h, dt) = (self.n, self.s.horizon, self.s.knot_dt);
        let first = !self.planned;
        if !first {
            let by = ((t - self.t_plan) / dt).round() as usize;
            self.ddp.shift(by);
        }
        {
            let (xr, ur) = self.cost.reference_mut();
            for j in 0..=h {
                let tj = t + j as f64 * dt;
                self.nominal
                    .desired(tj, &mut self.q, &mut self.qd, &mut self.qdd);
                xr[j * 2 * n..j * 2 * n + n].copy_from_slice(&self.q);
                xr[j * 2 * n + n..(j + 1) * 2 * n].copy_from_slice(&self.qd);
                if j < h {
                    self.nominal.tau0_at(tj, &mut self.tau0);
                    for i in 0..n {
                        let lim = self.bounds.upper()[i];
                        ur[j * n + i] = (self.tau0[i] - self.d_hat[i]).clamp(-lim, lim);
                    }
                }
            }
        }
        let tf = self.nominal.tf();
        for j in 0..=h {
            let w = if t + j as f64 * dt >= tf - 1e-9 {
                self.s.final_weight
            } else {
                1.0
            };
            self.cost
                .set_knot_weight(j, w)
                .map_err(|e| ocp_err("controllers.final_weight", e))?;
        }
        self.arm
            .set_torque_offset(&self.d_hat)
            .map_err(SimError::from)?;
        if first {
            let (_, ur) = self.cost.reference_mut();
            let ur: &[f64] = ur;
            self.ddp
                .set_controls(ur)
                .map_err(|e| ocp_err("controllers", e))?;
        }
        let iters = if first {
            20 * self.s.max_iter
        } else {
            self.s.max_iter
        };
        self.ddp.set_max_iter(iters);
        match self.ddp.solve(&mut self.arm, &self.cost, &self.bounds, x) {
            Ok(_) => {}
            // A failed re-solve keeps the previous (shifted) plan, as a real controller would;
            // without any plan there is nothing to fall back on.
            Err(e) if first => {
                return Err(SimError::MpcFailed { t, source: e });
            }
            Err(_) => {}
        }
        self.t_plan = t;
        self.planned = true;
        Ok(())
    }
}

impl Controller for Mpc {
    fn name(&self) -> &str {
        &self.name
    }

    fn torque(&mut self, t: f64, x: &[f64], tau: &mut [f64]) -> Result<()> {
        let (n, h, dt) = (self.n, self.s.horizon, self.s.knot_dt);
        self.observe(t, x)?;
        // A tolerance of a millionth of a period: ticks are k / rate, not exact multiples.
        if !self.planned || t >= self.t_plan + dt * (1.0 - 1e-6) {
            self.plan(t, x)?;
        }
        let s = ((t - self.t_plan) / dt).max(0.0);
        let j = (s.floor() as usize).min(h - 1);
        let w = (s - j as f64).min(1.0);
        let (xa, xb) = (self.ddp.state(j), self.ddp.state(j + 1));
        let (u, gain) = (self.ddp.control(j), self.ddp.gain(j));
        for i in 0..n {
            let mut v = u[i];
            for c in 0..2 * n {
                let xbar = xa[c] + w * (xb[c] - xa[c]);
                v += gain[(i, c)] * (x[c] - xbar);
            }
            tau[i] = v.clamp(self.bounds.lower()[i], self.bounds.upper()[i]);
        }
        self.prev_x.copy_from_slice(x);
        self.prev_tau.copy_from_slice(tau);
        self.prev_t = t;
        self.have_prev = true;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::state_box;

    /// The PUMA-560's position limits shrunk by the margin; no velocity limits (infinite), so
    /// the velocity entries stay unlimited.
    #[test]
    fn the_state_box_is_the_models_limits_less_the_margin() {
        let m = puma560::model();
        let (lower, upper) = state_box(&m, 0.01);
        for (i, p) in m.position_limits().iter().enumerate() {
            assert_eq!(
                (lower[i], upper[i]),
                (p[0] + 0.01, p[1] - 0.01),
                "joint {i}"
            );
        }
        assert!(lower[6..].iter().all(|l| *l == f64::NEG_INFINITY));
        assert!(upper[6..].iter().all(|u| *u == f64::INFINITY));
        // A box narrower than twice the margin collapses to its middle.
        let (lo, hi) = state_box(&m, 100.0);
        let p = m.position_limits()[0];
        assert_eq!((lo[0], hi[0]), (0.5 * (p[0] + p[1]), 0.5 * (p[0] + p[1])));
    }
}
