//! The narrow view of a robot model that the controllers and the closed loop need.
//!
//! The simulation is written against [`RobotDynamics`], so the same closed loop runs a
//! `dynamics::Model` (through [`crate::model_dynamics::ModelDynamics`]) or a closed-form test
//! model. Every method writes into caller buffers and must not allocate.

use crate::error::Result;

/// Inverse and forward dynamics of one robot model with its own workspace.
pub trait RobotDynamics: Send {
    /// Number of joints n.
    fn dof(&self) -> usize;

    /// Inverse dynamics `tau = M(q) qdd + C(q, qd) qd + g(q) (+ friction, armature as modelled)`.
    fn inverse_dynamics(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut [f64],
    ) -> Result<()>;

    /// Forward dynamics `qdd = M(q)^-1 (tau - C qd - g - friction)`.
    fn forward_dynamics(
        &mut self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
    ) -> Result<()>;

    /// Torque limits per joint (N m), positive.
    fn torque_limits(&self) -> &[f64];

    /// Where joint `joint`'s dynamics stop being smooth in its velocity: `Some(band)` when the
    /// forward dynamics have a switch (an exact Coulomb step, `band = 0`) or a stiff layer (a
    /// smooth `tanh(qd / eps)` Coulomb term, `band` a few `eps`) at `qd = 0`, `None` when they
    /// are smooth in `qd` everywhere (the default). The closed loop integrates a control period
    /// with its coarse RK4 step only while no such joint velocity enters `|qd| <= band` or
    /// changes sign (RK4's fourth order needs a smooth right-hand side over the step).
    fn velocity_switch_band(&self, joint: usize) -> Option<f64> {
        let _ = joint;
        None
    }
}

/// A closed-form test robot: n decoupled joints `m_i qdd_i + b_i qd_i + k_i sin(q_i) = tau_i`
/// (independent pendulums). Used by unit tests of the controllers and the closed loop.
#[derive(Debug, Clone)]
pub struct Pendulums {
    /// Inertia per joint.
    pub m: Vec<f64>,
    /// Viscous friction per joint.
    pub b: Vec<f64>,
    /// Gravity stiffness per joint.
    pub k: Vec<f64>,
    /// Torque limits.
    pub limits: Vec<f64>,
}

impl RobotDynamics for Pendulums {
    fn dof(&self) -> usize {
        self.m.len()
    }
    fn inverse_dynamics(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut [f64],
    ) -> Result<()> {
        for i in 0..self.m.len() {
            tau[i] = self.m[i] * qdd[i] + self.b[i] * qd[i] + self.k[i] * q[i].sin();
        }
        Ok(())
    }
    fn forward_dynamics(
        &mut self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
    ) -> Result<()> {
        for i in 0..self.m.len() {
            qdd[i] = (tau[i] - self.b[i] * qd[i] - self.k[i] * q[i].sin()) / self.m[i];
        }
        Ok(())
    }
    fn torque_limits(&self) -> &[f64] {
        &self.limits
    }
}
