//! A robot arm as a discrete-time system: semi-implicit (symplectic) Euler over the period
//! `dt`, `v' = v + dt a(q, v, τ)`, `q' = q + dt v'` (Crocoddyl's `IntegratedActionModelEuler`
//! on a joint space), with `a` the forward dynamics of eq. 8. Its Jacobians come from the exact
//! dual-number state space `F = [[0, I], [a_q, a_v]]`, `G = [[0], [M⁻¹]]` (eq. 10-13,
//! `Workspace::state_space`):
//! `f_x = [[I + dt² a_q, dt I + dt² a_v], [dt a_q, I + dt a_v]]`, `f_u = [[dt² M⁻¹], [dt M⁻¹]]`.
//!
//! An additive torque offset `d` (an estimate of friction, payload or mass error) makes the
//! motor torque `τ = u + d`; the Jacobians keep their form (`∂τ/∂u = I`).

use crate::error::OcpError;
use crate::model::Dynamics;
use dynamics::{Model, Workspace};
use nalgebra::DMatrix;

/// A joint-space arm under semi-implicit Euler with period `dt`.
#[derive(Debug, Clone)]
pub struct EulerArm {
    model: Model,
    ws: Workspace,
    dt: f64,
    offset: Vec<f64>,
    tau: Vec<f64>,
}

impl EulerArm {
    /// The arm `model` stepped with period `dt > 0`.
    pub fn new(model: Model, dt: f64) -> Result<Self, OcpError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(OcpError::BadOption {
                name: "dt",
                value: dt,
                range: "(0, inf)",
            });
        }
        let ws = Workspace::new(&model);
        let n = model.dof();
        Ok(Self {
            model,
            ws,
            dt,
            offset: vec![0.0; n],
            tau: vec![0.0; n],
        })
    }

    /// The model planned on.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The period.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Sets the additive torque offset `d` (`τ = u + d`), one value per joint.
    pub fn set_torque_offset(&mut self, d: &[f64]) -> Result<(), OcpError> {
        crate::error::check_vec("torque offset", d, self.offset.len())?;
        self.offset.copy_from_slice(d);
        Ok(())
    }

    /// `τ = u + d` into the buffer.
    fn motor_torque(&mut self, u: &[f64]) {
        for ((t, u), d) in self.tau.iter_mut().zip(u).zip(&self.offset) {
            *t = u + d;
        }
    }
}

impl Dynamics for EulerArm {
    fn nx(&self) -> usize {
        2 * self.model.dof()
    }

    fn nu(&self) -> usize {
        self.model.dof()
    }

    fn step(&mut self, k: usize, x: &[f64], u: &[f64], x_next: &mut [f64]) -> Result<(), OcpError> {
        let n = self.model.dof();
        let (q, v) = x.split_at(n);
        self.motor_torque(u);
        let a = self
            .ws
            .forward_dynamics(&self.model, q, v, &self.tau)
            .map_err(|source| OcpError::Robot { knot: k, source })?;
        euler_step(self.dt, q, v, a, x_next);
        Ok(())
    }

    fn linearize(
        &mut self,
        k: usize,
        x: &[f64],
        u: &[f64],
        x_next: &mut [f64],
        fx: &mut DMatrix<f64>,
        fu: &mut DMatrix<f64>,
    ) -> Result<(), OcpError> {
        let n = self.model.dof();
        let (q, v) = x.split_at(n);
        self.motor_torque(u);
        let ss = self
            .ws
            .state_space(&self.model, q, v, &self.tau)
            .map_err(|source| OcpError::Robot { knot: k, source })?;
        euler_step(self.dt, q, v, &ss.qdd, x_next);
        let dt = self.dt;
        for c in 0..2 * n {
            for r in 0..n {
                // Row r of a_x (the lower half of F), column c.
                let ax = ss.f[(n + r, c)];
                let id = if c == r + n { 1.0 } else { 0.0 };
                let iq = if c == r { 1.0 } else { 0.0 };
                // v' = v + dt a:  d v'_r / d x_c = [c == n + r] + dt a_x
                fx[(n + r, c)] = id + dt * ax;
                // q' = q + dt v':  d q'_r / d x_c = [c == r] + dt d v'_r / d x_c
                fx[(r, c)] = iq + dt * (id + dt * ax);
            }
        }
        for c in 0..n {
            for r in 0..n {
                let minv = ss.g[(n + r, c)];
                fu[(n + r, c)] = dt * minv;
                fu[(r, c)] = dt * dt * minv;
            }
        }
        Ok(())
    }
}

/// Semi-implicit Euler over `dt`: `v' = v + dt a`, then `q' = q + dt v'`, into `x_next = (q', v')`.
fn euler_step(dt: f64, q: &[f64], v: &[f64], a: &[f64], x_next: &mut [f64]) {
    let n = q.len();
    for i in 0..n {
        let vn = v[i] + dt * a[i];
        x_next[n + i] = vn;
        x_next[i] = q[i] + dt * vn;
    }
}
