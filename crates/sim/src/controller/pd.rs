//! PD plus feedforward: `tau = tau0(t) - Kp (q - q0) - Kd (qd - qd0)`, diagonal gains.

use std::sync::Arc;

use super::{Controller, Desired};
use crate::error::{Result, SimError};
use crate::nominal::Nominal;

/// Independent-joint PD around the nominal, plus the nominal torque.
#[derive(Debug, Clone)]
pub struct Pd {
    name: String,
    nominal: Arc<Nominal>,
    kp: Vec<f64>,
    kd: Vec<f64>,
    des: Desired,
}

impl Pd {
    /// PD with per-joint gains `kp`, `kd` (length n).
    pub fn new(
        name: impl Into<String>,
        nominal: Arc<Nominal>,
        kp: Vec<f64>,
        kd: Vec<f64>,
    ) -> Result<Self> {
        let n = nominal.n;
        for (what, v) in [("pd kp", &kp), ("pd kd", &kd)] {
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
            kp,
            kd,
            des: Desired::new(n),
        })
    }
}

impl Controller for Pd {
    fn name(&self) -> &str {
        &self.name
    }
    fn torque(&mut self, t: f64, x: &[f64], tau: &mut [f64]) -> Result<()> {
        let n = self.kp.len();
        self.des.update(&self.nominal, t);
        for i in 0..n {
            tau[i] = self.des.tau0[i]
                - self.kp[i] * (x[i] - self.des.q[i])
                - self.kd[i] * (x[n + i] - self.des.qd[i]);
        }
        Ok(())
    }
}
