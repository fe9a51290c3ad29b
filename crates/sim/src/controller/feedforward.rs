//! Feedforward only: `tau = tau0(t)` (paper eq. 2), no feedback at all.

use std::sync::Arc;

use super::{Controller, Desired};
use crate::error::Result;
use crate::nominal::Nominal;

/// Open-loop nominal torque.
#[derive(Debug, Clone)]
pub struct Feedforward {
    name: String,
    nominal: Arc<Nominal>,
    des: Desired,
}

impl Feedforward {
    /// Feedforward of `nominal`'s tau0.
    pub fn new(name: impl Into<String>, nominal: Arc<Nominal>) -> Self {
        let n = nominal.n;
        Self {
            name: name.into(),
            nominal,
            des: Desired::new(n),
        }
    }
}

impl Controller for Feedforward {
    fn name(&self) -> &str {
        &self.name
    }
    fn torque(&mut self, t: f64, _x: &[f64], tau: &mut [f64]) -> Result<()> {
        self.nominal.tau0_at(t, &mut self.des.tau0);
        tau.copy_from_slice(&self.des.tau0);
        Ok(())
    }
}
