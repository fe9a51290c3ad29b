//! [`RobotDynamics`] for a `dynamics::Model`: the model plus its own preallocated
//! `dynamics::Workspace`, so every call is allocation-free.

use dynamics::{CoulombMode, DynamicsError, Model, Workspace};

use crate::error::{Result, SimError, describe_named, joint_index};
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

/// Half-width of the stiff layer of a smooth Coulomb term, in units of its `eps`: the friction
/// torque `c tanh(qd / eps)` has slope `c / eps sech^2(qd / eps)`, which is below `2e-4 c / eps`
/// beyond `|qd| = 5 eps` (`sech^2(5) = 1.8e-4`), so outside the band it is as smooth as the
/// rigid-body terms at the plant's step sizes.
pub const SMOOTH_COULOMB_BAND_EPS: f64 = 5.0;

/// Converts a dynamics error (typed: [`SimError::DynamicsError`]).
pub fn dyn_err(e: DynamicsError) -> SimError {
    SimError::from(e)
}

/// The model's name of the joint a dynamics error concerns (the error itself carries a 0-based
/// index), if it concerns one.
pub fn joint_name(model: &Model, e: &DynamicsError) -> Option<String> {
    joint_index(e).and_then(|i| model.joint_names().nth(i).map(str::to_owned))
}

/// A dynamics error's message with the joint it concerns named as in the model.
pub fn describe(model: &Model, e: &DynamicsError) -> String {
    describe_named(e, joint_name(model, e).as_deref())
}

/// Converts a dynamics error of `model`, its joint named ([`SimError::Dynamics`]).
pub fn model_err(model: &Model, e: DynamicsError) -> SimError {
    SimError::Dynamics {
        joint: joint_name(model, &e),
        source: e,
    }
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
            .map_err(|e| model_err(&self.model, e))?;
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
            .map_err(|e| model_err(&self.model, e))?;
        qdd.copy_from_slice(a);
        Ok(())
    }
    fn torque_limits(&self) -> &[f64] {
        self.model.torque_limits()
    }
    /// A joint with a Coulomb term (either sign nonzero) switches at `qd = 0`: exactly for
    /// [`CoulombMode::Exact`] (band 0), in a layer of [`SMOOTH_COULOMB_BAND_EPS`] `eps` for
    /// [`CoulombMode::Smooth`]. Viscous friction and armature are smooth.
    fn velocity_switch_band(&self, joint: usize) -> Option<f64> {
        let c = self.model.bodies().get(joint)?.actuator.coulomb;
        if c.positive == 0.0 && c.negative == 0.0 {
            return None;
        }
        Some(match self.model.coulomb_mode() {
            CoulombMode::Exact => 0.0,
            CoulombMode::Smooth { eps } => SMOOTH_COULOMB_BAND_EPS * eps,
        })
    }
}
