//! Shared setup of the sim benches: the built-in PUMA-560 scenario (`Scenario::builtin`, 2 s,
//! 1 kHz controller, 2000 intervals), its robot and its tabulated nominal, built once before any
//! timed loop.
#![allow(dead_code)]

use dualtrack_sim as sim;
use std::sync::Arc;

use sim::nominal::Nominal;
use sim::robots::ModelRobot;
use sim::scenario::Scenario;

/// Everything a bench needs, precomputed.
#[derive(Debug)]
pub struct Setup {
    /// The built-in scenario.
    pub scenario: Scenario,
    /// Its robot (full model and control model).
    pub robot: ModelRobot,
    /// The nominal trajectory and torques on the controller ticks.
    pub nominal: Arc<Nominal>,
}

/// Builds the built-in scenario, its robot and nominal (untimed).
pub fn setup() -> Setup {
    let scenario = Scenario::builtin().expect("built-in scenario");
    let robot = ModelRobot::from_spec(&scenario.robot).expect("robot");
    let nominal = sim::study::prepare(&scenario, &robot).expect("nominal");
    Setup {
        scenario,
        robot,
        nominal,
    }
}
