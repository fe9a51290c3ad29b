//! The perturbational optimal controller (paper eq. 38, 41):
//! `tau(t) = tau0(t) + dtau(t)`, `dtau = -K1(t) dx - K2(t) dpsi`, `dx = x - x0(t)`.
//!
//! With the full-state terminal constraint `psi = x(tf) - xf` and the desired terminal state
//! fixed, the commanded change of the constraint is `dpsi = 0` ("the terminal conditions are
//! fixed so that dpsi(tf) = 0", section 6), so only K1 acts; K2 is computed and stored in the
//! gain schedule but multiplies zero here.

use std::sync::Arc;

use super::{Controller, Desired};
use crate::error::{Result, SimError};
use crate::nominal::Nominal;

/// Time-varying state-feedback gains K1(t) (m x n, row-major), evaluated without allocating.
pub trait FeedbackGains: Send + Sync {
    /// Number of inputs m.
    fn inputs(&self) -> usize;
    /// Number of states n.
    fn states(&self) -> usize;
    /// Writes K1(t) row-major into `out` (length m * n).
    fn k1(&self, t: f64, out: &mut [f64]) -> Result<()>;
}

/// Constant gains (tests, and a steady-state LQR).
#[derive(Debug, Clone)]
pub struct ConstantGains {
    /// Row-major m x n.
    pub k: Vec<f64>,
    /// m.
    pub m: usize,
}

impl FeedbackGains for ConstantGains {
    fn inputs(&self) -> usize {
        self.m
    }
    fn states(&self) -> usize {
        self.k.len() / self.m
    }
    fn k1(&self, _t: f64, out: &mut [f64]) -> Result<()> {
        out.copy_from_slice(&self.k);
        Ok(())
    }
}

/// `tau = tau0(t) - K1(t) (x - x0(t))`.
pub struct Optimal {
    name: String,
    nominal: Arc<Nominal>,
    gains: Arc<dyn FeedbackGains>,
    des: Desired,
    k1: Vec<f64>,
    dx: Vec<f64>,
}

impl std::fmt::Debug for Optimal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Optimal")
            .field("name", &self.name)
            .finish_non_exhaustive()
    }
}

impl Optimal {
    /// Optimal controller with the gain schedule `gains` (m = n joints, 2n states).
    pub fn new(
        name: impl Into<String>,
        nominal: Arc<Nominal>,
        gains: Arc<dyn FeedbackGains>,
    ) -> Result<Self> {
        let n = nominal.n;
        if gains.inputs() != n || gains.states() != 2 * n {
            return Err(SimError::Dimension {
                what: "gain schedule K1 (m x 2m)",
                expected: n * 2 * n,
                got: gains.inputs() * gains.states(),
            });
        }
        Ok(Self {
            name: name.into(),
            nominal,
            gains,
            des: Desired::new(n),
            k1: vec![0.0; 2 * n * n],
            dx: vec![0.0; 2 * n],
        })
    }
}

impl Controller for Optimal {
    fn name(&self) -> &str {
        &self.name
    }
    fn torque(&mut self, t: f64, x: &[f64], tau: &mut [f64]) -> Result<()> {
        let n = self.des.q.len();
        self.des.update(&self.nominal, t);
        for i in 0..n {
            self.dx[i] = x[i] - self.des.q[i];
            self.dx[n + i] = x[n + i] - self.des.qd[i];
        }
        self.gains.k1(t, &mut self.k1)?;
        // Eq. (38) with dpsi = 0, eq. (41): tau = tau0 - K1 dx.
        for i in 0..n {
            let row = &self.k1[i * 2 * n..(i + 1) * 2 * n];
            let fb: f64 = row.iter().zip(&self.dx).map(|(k, d)| k * d).sum();
            tau[i] = self.des.tau0[i] - fb;
        }
        Ok(())
    }
}
