//! A robot arm as a discrete-time system: semi-implicit (symplectic) Euler over the period
//! `dt`, `v' = v + dt a(q, v, τ)`, `q' = q + dt v'` (Crocoddyl's `IntegratedActionModelEuler`
//! on a joint space), with `a` the forward dynamics of eq. 8. Its Jacobians come from the exact
//! dual-number state space `F = [[0, I], [a_q, a_v]]`, `G = [[0], [M⁻¹]]` (eq. 10-13,
//! `Workspace::state_space`):
//! `f_x = [[I + dt² a_q, dt I + dt² a_v], [dt a_q, I + dt a_v]]`, `f_u = [[dt² M⁻¹], [dt M⁻¹]]`.
//!
//! An additive torque offset `d` (an estimate of friction, payload or mass error) makes the
//! motor torque `τ = u + d`; the Jacobians keep their form (`∂τ/∂u = I`).
//!
//! Second derivatives ([`Dynamics::second_order`], for the exact-Hessian DDP pass): the step is
//! `f = [q + dt v + dt² a; v + dt a]`, so `Σ_i p_i ∇²f_i = ∇²(wᵀa)` with
//! `w = dt² p_q + dt p_v`, over `y = (q, v, τ)`. The forward dynamics `a(y)` solve
//! `ID(q, v, a) = τ`; differentiating twice (`ID` is linear in `a` with `∂ID/∂a = M(q)`):
//! `M ∂²a/∂y_j∂y_k = -[∂²ID/∂z_j∂z_k + (∂M/∂y_j) ∂a/∂y_k + (∂M/∂y_k) ∂a/∂y_j]`
//! (`z = (q, v)`; `∂M/∂y_j` is nonzero for the `q` entries only). With `μ = M⁻¹ w`:
//! `∇²(wᵀa) = -(T + P + Pᵀ)`, `T_jk = Σ_i μ_i ∂²ID_i/∂z_j∂z_k` (zero in the `τ` rows and
//! columns), `P = [N a_y; 0; 0]`, `N_jl = Σ_i μ_i ∂M_il/∂q_j`, `a_y = [a_q, a_v, M⁻¹]`; the
//! inverse-dynamics tensors and `∂M/∂q` are `Workspace::second_order`'s at `(q, v, a)`. Since
//! `P` has no `τ` rows, `h_uu = 0`: the exact pass changes `Q_xx` and `Q_ux` only.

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
    /// `a_y = [a_q, a_v, M⁻¹]`, `n x 3n`, and `N a_y` of the second-order pass.
    ay: DMatrix<f64>,
    nay: DMatrix<f64>,
    /// `N`, `n x n`; `μ`, `w`, `qdd`.
    nmat: DMatrix<f64>,
    mu: Vec<f64>,
    w: Vec<f64>,
    qdd: Vec<f64>,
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
            ay: DMatrix::zeros(n, 3 * n),
            nay: DMatrix::zeros(n, 3 * n),
            nmat: DMatrix::zeros(n, n),
            mu: vec![0.0; n],
            w: vec![0.0; n],
            qdd: vec![0.0; n],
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

    fn second_order(
        &mut self,
        k: usize,
        x: &[f64],
        u: &[f64],
        p: &[f64],
        hxx: &mut DMatrix<f64>,
        hux: &mut DMatrix<f64>,
        huu: &mut DMatrix<f64>,
    ) -> Result<(), OcpError> {
        self.contracted_hessian(k, x, u, p, hxx, hux, huu)
    }
}

impl EulerArm {
    /// [`Dynamics::second_order`] (module documentation).
    fn contracted_hessian(
        &mut self,
        k: usize,
        x: &[f64],
        u: &[f64],
        p: &[f64],
        hxx: &mut DMatrix<f64>,
        hux: &mut DMatrix<f64>,
        huu: &mut DMatrix<f64>,
    ) -> Result<(), OcpError> {
        let n = self.model.dof();
        crate::error::check_vec("costate", p, 2 * n)?;
        let (q, v) = x.split_at(n);
        self.motor_torque(u);
        let dt = self.dt;
        let ss = self
            .ws
            .state_space(&self.model, q, v, &self.tau)
            .map_err(|source| OcpError::Robot { knot: k, source })?;
        self.qdd.copy_from_slice(&ss.qdd);
        for r in 0..n {
            for c in 0..2 * n {
                self.ay[(r, c)] = ss.f[(n + r, c)];
            }
            for c in 0..n {
                self.ay[(r, 2 * n + c)] = ss.g[(n + r, c)];
            }
            self.w[r] = dt * dt * p[r] + dt * p[n + r];
        }
        // μ = M⁻¹ w (M⁻¹ is G's lower block, symmetric).
        for i in 0..n {
            self.mu[i] = (0..n).map(|j| self.ay[(i, 2 * n + j)] * self.w[j]).sum();
        }
        let so = self
            .ws
            .second_order(&self.model, q, v, &self.qdd)
            .map_err(|source| OcpError::Robot { knot: k, source })?;
        let mu = &self.mu;
        // T into hxx (negated at the end), N.
        for j in 0..n {
            for kk in 0..n {
                let (mut tqq, mut tqv, mut tvv, mut nm) = (0.0, 0.0, 0.0, 0.0);
                for i in 0..n {
                    tqq += mu[i] * so.d2tau_dq2.get(i, j, kk);
                    tqv += mu[i] * so.d2tau_dq_dqd.get(i, j, kk);
                    tvv += mu[i] * so.d2tau_dqd2.get(i, j, kk);
                    // N_jl = Σ_i μ_i ∂M_il/∂q_j, here l = kk.
                    nm += mu[i] * so.dm_dq.get(i, kk, j);
                }
                hxx[(j, kk)] = tqq;
                hxx[(j, n + kk)] = tqv;
                hxx[(n + kk, j)] = tqv;
                hxx[(n + j, n + kk)] = tvv;
                self.nmat[(j, kk)] = nm;
            }
        }
        self.nay.gemm(1.0, &self.nmat, &self.ay, 0.0);
        // H = -(T + P + Pᵀ), P's rows 0..n = N a_y.
        for r in 0..2 * n {
            for c in 0..2 * n {
                let prc = if r < n { self.nay[(r, c)] } else { 0.0 };
                let pcr = if c < n { self.nay[(c, r)] } else { 0.0 };
                hxx[(r, c)] = -(hxx[(r, c)] + prc + pcr);
            }
        }
        for a in 0..n {
            for c in 0..2 * n {
                hux[(a, c)] = if c < n {
                    -self.nay[(c, 2 * n + a)]
                } else {
                    0.0
                };
            }
        }
        huu.fill(0.0);
        if let Some(index) = hxx.iter().chain(hux.iter()).position(|v| !v.is_finite()) {
            return Err(OcpError::NonFinite {
                what: "dynamics second derivatives",
                index,
            });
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
