//! Where robots come from: a [`RobotProvider`] builds the control model, the plants (with their
//! explicit mismatches) and the optimal gains for one robot. The study runner only sees this
//! trait, so it runs any robot the dynamics crate can describe.

use std::sync::Arc;

use crate::controller::FeedbackGains;
use crate::error::Result;
use crate::nominal::Nominal;
use crate::robot::RobotDynamics;
use crate::scenario::{PlantSpec, Scenario, SweepMethod};

/// Gains plus what the outputs need to show them.
#[derive(Clone)]
pub struct OptimalGains {
    /// The schedule used by the optimal controller.
    pub gains: Arc<dyn FeedbackGains>,
    /// Wall time of the precompute (linearization + costate + sweep), s.
    pub wall_time: f64,
    /// The sweep that made the schedule (`None` for gains from elsewhere, e.g. tests).
    pub method: Option<SweepMethod>,
    /// A line for the user about the sweep chosen (`crate::gains::ChosenSchedule::note`).
    pub note: Option<String>,
}

impl std::fmt::Debug for OptimalGains {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OptimalGains")
            .field("wall_time", &self.wall_time)
            .field("method", &self.method)
            .field("note", &self.note)
            .finish_non_exhaustive()
    }
}

/// Builds the models and gains of one robot for a scenario.
pub trait RobotProvider: Sync {
    /// Number of joints.
    fn dof(&self) -> usize;
    /// Joint position limits (min, max), rad.
    fn position_limits(&self) -> Vec<(f64, f64)>;
    /// Torque limits, N m.
    fn torque_limits(&self) -> Vec<f64>;
    /// A fresh copy of the control model (with its own workspace).
    fn control_model(&self) -> Result<Box<dyn RobotDynamics>>;
    /// A fresh plant: the control model with the mismatches of `spec` applied explicitly.
    fn plant(&self, spec: &PlantSpec) -> Result<Box<dyn RobotDynamics>>;
    /// The optimal gain schedule along `nominal` for the scenario's cost and sweep method.
    fn optimal_gains(&self, scenario: &Scenario, nominal: &Nominal) -> Result<OptimalGains>;
    /// The control model as a `dynamics::Model`, for the controllers that plan on it (MPC);
    /// `None` where the robot is not one.
    fn planning_model(&self) -> Option<dynamics::Model> {
        None
    }
    /// The planning model with the robot's friction, its Coulomb step smoothed to
    /// `tanh(qd / eps)` (derivatives that see it); `Ok(None)` where there is no model.
    fn planning_model_with_friction(&self, eps: f64) -> Result<Option<dynamics::Model>> {
        let _ = eps;
        Ok(None)
    }
}
