//! [`RobotDynamics`] for a `dynamics::Model`: the model plus its own preallocated
//! `dynamics::Workspace`, so every call is allocation-free.

use dynamics::{DynamicsError, Model, Workspace};

use crate::error::{Result, SimError};
use crate::robot::RobotDynamics;

/// A dynamics model with its workspace.
#[derive(Debug, Clone)]
pub struct ModelDynamics {
    /// The (immutable) model.
    pub model: Model,
    /// Its workspace.
    pub ws: Workspace,
}

impl ModelDynamics {
    /// Wraps `model` with a fresh workspace.
    pub fn new(model: Model) -> Self {
        let ws = Workspace::new(&model);
        Self { model, ws }
    }
}

/// Converts a dynamics error.
pub fn dyn_err(e: DynamicsError) -> SimError {
    SimError::Dynamics(e.to_string())
}

impl RobotDynamics for ModelDynamics {
    fn dof(&self) -> usize {
        self.model.dof()
    }
    fn inverse_dynamics(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut [f64],
    ) -> Result<()> {
        let t = self
            .ws
            .inverse_dynamics(&self.model, q, qd, qdd)
            .map_err(dyn_err)?;
        tau.copy_from_slice(t);
        Ok(())
    }
    fn forward_dynamics(
        &mut self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
    ) -> Result<()> {
        let a = self
            .ws
            .forward_dynamics(&self.model, q, qd, tau)
            .map_err(dyn_err)?;
        qdd.copy_from_slice(a);
        Ok(())
    }
    fn torque_limits(&self) -> &[f64] {
        self.model.torque_limits()
    }
}
