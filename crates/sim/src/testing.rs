//! A two-joint study on closed-form pendulums, for the tests of this crate and of the program
//! (`crates/cli`): a robot whose runs take milliseconds, with every kind of controller.

use std::sync::Arc;

use crate::Result;
use crate::controller::ConstantGains;
use crate::nominal::Nominal;
use crate::provider::{OptimalGains, RobotProvider};
use crate::robot::{Pendulums, RobotDynamics};
use crate::scenario::{PlantSpec, Scenario};

/// Two independent pendulums (`m qdd + b qd + k sin q = tau`), their plants scaled by the
/// scenario's mass factor, and constant "optimal" gains.
#[derive(Debug)]
pub struct TwoPendulums;

impl RobotProvider for TwoPendulums {
    fn dof(&self) -> usize {
        2
    }
    fn position_limits(&self) -> Vec<(f64, f64)> {
        vec![(-3.0, 3.0); 2]
    }
    fn torque_limits(&self) -> Vec<f64> {
        vec![20.0, 20.0]
    }
    fn control_model(&self) -> Result<Box<dyn RobotDynamics>> {
        Ok(Box::new(Pendulums {
            m: vec![1.0, 0.5],
            b: vec![0.0, 0.0],
            k: vec![2.0, 1.0],
            limits: self.torque_limits(),
        }))
    }
    fn plant(&self, spec: &PlantSpec) -> Result<Box<dyn RobotDynamics>> {
        let f = if spec.friction { 0.3 } else { 0.0 };
        Ok(Box::new(Pendulums {
            m: vec![spec.mass_scale, 0.5 * spec.mass_scale],
            b: vec![f, f],
            k: vec![2.0 * spec.mass_scale, spec.mass_scale],
            limits: self.torque_limits(),
        }))
    }
    fn optimal_gains(&self, _s: &Scenario, _n: &Nominal) -> Result<OptimalGains> {
        let k = vec![60.0, 0.0, 12.0, 0.0, 0.0, 30.0, 0.0, 6.0];
        Ok(OptimalGains {
            gains: Arc::new(ConstantGains { k, m: 2 }),
            wall_time: 0.0,
            method: None,
            note: None,
        })
    }
}

/// A scenario for [`TwoPendulums`]: two plants, two disturbances, four controllers.
pub const TWO_JOINTS: &str = r#"
name = "two_pendulums"
[robot]
name = "test"
[trajectory]
q0 = [0.0, 0.5]
qf = [1.0, -0.5]
tf = 1.0
[timing]
rate_hz = 200.0
substeps = 4
[cost]
q_diag = [1.0, 1.0, 1.0, 1.0]
r_diag = [1.0, 1.0]
[disturbances]
magnitudes = [0.1, 0.3]
direction = [1.0, -1.0]
[[plants]]
name = "nominal"
[[plants]]
name = "friction"
friction = true
[[controllers]]
kind = "feedforward"
name = "ff"
[[controllers]]
kind = "pd"
name = "pd"
kp = [60.0, 30.0]
kd = [12.0, 6.0]
[[controllers]]
kind = "computed_torque"
name = "ct"
omega = [8.0, 8.0]
zeta = [1.0, 1.0]
[[controllers]]
kind = "optimal"
name = "opt"
"#;
