//! Controllers behind one trait: feedforward only, PD plus feedforward, computed torque, and the
//! perturbational optimal controller of the paper (eq. 38, 41), and the receding-horizon
//! box-DDP controller within the torque limits (issue 26).

mod computed_torque;
mod feedforward;
mod mpc;
mod optimal;
mod pd;

pub use computed_torque::ComputedTorque;
pub use feedforward::Feedforward;
pub use mpc::{Mpc, MpcSettings};
pub use optimal::{ConstantGains, FeedbackGains, Optimal};
pub use pd::Pd;

use crate::error::Result;

/// A feedback law evaluated at the controller ticks.
pub trait Controller: Send {
    /// Name used in outputs.
    fn name(&self) -> &str;

    /// Commanded torque at time `t` from the measured state `x = (q, qd)` (length 2n), written
    /// into `tau` (length n). Implementations must not allocate.
    fn torque(&mut self, t: f64, x: &[f64], tau: &mut [f64]) -> Result<()>;
}

/// Desired-state buffers shared by the controllers that need x0(t).
#[derive(Debug, Clone)]
pub(crate) struct Desired {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    pub tau0: Vec<f64>,
}

impl Desired {
    pub fn new(n: usize) -> Self {
        Self {
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
            tau0: vec![0.0; n],
        }
    }

    pub fn update(&mut self, nominal: &crate::nominal::Nominal, t: f64) {
        nominal.desired(t, &mut self.q, &mut self.qd, &mut self.qdd);
        nominal.tau0_at(t, &mut self.tau0);
    }
}

#[cfg(test)]
mod tests;
