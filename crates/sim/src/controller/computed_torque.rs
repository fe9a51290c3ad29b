//! Computed torque: `tau = ID(q, qd, qdd0 - Kd (qd - qd0) - Kp (q - q0))` with the control model,
//! `Kp = wn^2`, `Kd = 2 zeta wn` per joint, so that the error obeys
//! `e'' + 2 zeta wn e' + wn^2 e = 0` when the model is exact.

use std::sync::Arc;

use super::{Controller, Desired};
use crate::error::{Result, SimError};
use crate::nominal::Nominal;
use crate::robot::RobotDynamics;

/// Inverse-dynamics (feedback-linearizing) controller on the control model.
pub struct ComputedTorque {
    name: String,
    nominal: Arc<Nominal>,
    model: Box<dyn RobotDynamics>,
    kp: Vec<f64>,
    kd: Vec<f64>,
    des: Desired,
    qdd_cmd: Vec<f64>,
}

impl std::fmt::Debug for ComputedTorque {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ComputedTorque")
            .field("name", &self.name)
            .field("kp", &self.kp)
            .field("kd", &self.kd)
            .finish_non_exhaustive()
    }
}

impl ComputedTorque {
    /// From natural frequencies `omega` and damping ratios `zeta` (length n) and the control
    /// model (its own copy with its own workspace).
    pub fn new(
        name: impl Into<String>,
        nominal: Arc<Nominal>,
        model: Box<dyn RobotDynamics>,
        omega: &[f64],
        zeta: &[f64],
    ) -> Result<Self> {
        let n = nominal.n;
        for (what, v) in [
            ("computed torque omega", omega),
            ("computed torque zeta", zeta),
        ] {
            if v.len() != n {
                return Err(SimError::Dimension {
                    what,
                    expected: n,
                    got: v.len(),
                });
            }
        }
        Ok(Self {
            name: name.into(),
            nominal,
            model,
            kp: omega.iter().map(|w| w * w).collect(),
            kd: omega.iter().zip(zeta).map(|(w, z)| 2.0 * z * w).collect(),
            des: Desired::new(n),
            qdd_cmd: vec![0.0; n],
        })
    }
}

impl Controller for ComputedTorque {
    fn name(&self) -> &str {
        &self.name
    }
    fn torque(&mut self, t: f64, x: &[f64], tau: &mut [f64]) -> Result<()> {
        let n = self.kp.len();
        self.des.update(&self.nominal, t);
        for i in 0..n {
            self.qdd_cmd[i] = self.des.qdd[i]
                - self.kp[i] * (x[i] - self.des.q[i])
                - self.kd[i] * (x[n + i] - self.des.qd[i]);
        }
        self.model
            .inverse_dynamics(&x[..n], &x[n..], &self.qdd_cmd, tau)
    }
}
