//! Robots known to the program (`puma560`, or a URDF file) as [`RobotProvider`]s built on the
//! dynamics crate. Plants are built from the robot's full model with the scenario's mismatches
//! applied explicitly (`without_friction`, `with_mass_scale`, `with_payload`); the control model
//! is a separate object, never shared with a plant.

use dynamics::Model;

use crate::error::{Result, SimError};
use crate::limits::Limits;
use crate::model_dynamics::ModelDynamics;
use crate::nominal::Nominal;
use crate::provider::{OptimalGains, RobotProvider};
use crate::robot::RobotDynamics;
use crate::scenario::{PlantSpec, RobotSpec, Scenario};

/// A robot described by a dynamics `Model` (its full model: armature and friction).
#[derive(Debug, Clone)]
pub struct ModelRobot {
    /// The full model (armature and friction as described).
    pub full: Model,
    /// The control model derived from it by the scenario's `robot` options.
    pub control: Model,
}

fn model_err(key: &str, e: dynamics::ModelError) -> SimError {
    SimError::invalid(key, e.to_string())
}

/// The full model of a robot name: `puma560` or a URDF path, within the [`Limits`] in force
/// (file size, XML depth, joints).
pub fn full_model(name: &str) -> Result<Model> {
    full_model_within(name, &Limits::from_env()?)
}

/// [`full_model`] within explicit limits; errors name the key `robot.name`.
pub fn full_model_within(name: &str, limits: &Limits) -> Result<Model> {
    if name == "puma560" {
        return Ok(puma560::model());
    }
    if name.ends_with(".urdf") {
        let text = limits.read_input("robot.name", std::path::Path::new(name))?;
        let model = dynamics::from_urdf_str_with(&text, &limits.urdf()).map_err(|e| {
            SimError::invalid("robot.name", format!("{name}: {e}{}", Limits::hint(&e)))
        })?;
        limits.check_joints("robot.name", model.dof())?;
        return Ok(model);
    }
    Err(SimError::invalid(
        "robot.name",
        format!("unknown robot {name:?} (known: puma560, or a path ending in .urdf)"),
    ))
}

impl ModelRobot {
    /// From the scenario's robot options.
    pub fn from_spec(spec: &RobotSpec) -> Result<Self> {
        let full = full_model(&spec.name)?;
        let control = match (spec.armature, spec.friction) {
            (true, true) => full.clone(),
            (true, false) => full.without_friction(),
            (false, false) => full.rigid(),
            (false, true) => {
                return Err(SimError::invalid(
                    "robot.friction",
                    "a control model with friction but without armature is not supported",
                ));
            }
        };
        Ok(Self { full, control })
    }

    /// The plant model of `spec` (see the module docs).
    pub fn plant_model(&self, spec: &PlantSpec, index: Option<usize>) -> Result<Model> {
        let key = |f: &str| match index {
            Some(k) => format!("plants[{k}].{f}"),
            None => format!("plant.{f}"),
        };
        // Start from the control model's armature choice; friction as the plant asks.
        let has_armature = self.control.armature().any(|a| a != 0.0);
        let mut m = match (has_armature, spec.friction) {
            (true, true) => self.full.clone(),
            (true, false) => self.full.without_friction(),
            (false, false) => self.full.rigid(),
            (false, true) => {
                return Err(SimError::invalid(
                    key("friction"),
                    "friction on a rigid (armature-free) control model is not supported",
                ));
            }
        };
        if spec.mass_scale != 1.0 {
            m = m
                .with_mass_scale(spec.mass_scale)
                .map_err(|e| model_err(&key("mass_scale"), e))?;
        }
        if spec.payload_mass != 0.0 {
            let c = [
                spec.payload_com[0],
                spec.payload_com[1],
                spec.payload_com[2],
            ];
            m = m
                .with_payload(spec.payload_mass, c)
                .map_err(|e| model_err(&key("payload_mass"), e))?;
        }
        Ok(m)
    }
}

impl RobotProvider for ModelRobot {
    fn dof(&self) -> usize {
        self.control.dof()
    }
    fn position_limits(&self) -> Vec<(f64, f64)> {
        self.control
            .position_limits()
            .iter()
            .map(|l| (l[0], l[1]))
            .collect()
    }
    fn torque_limits(&self) -> Vec<f64> {
        self.control.torque_limits().to_vec()
    }
    fn control_model(&self) -> Result<Box<dyn RobotDynamics>> {
        Ok(Box::new(ModelDynamics::new(self.control.clone())))
    }
    fn plant(&self, spec: &PlantSpec) -> Result<Box<dyn RobotDynamics>> {
        Ok(Box::new(ModelDynamics::new(self.plant_model(spec, None)?)))
    }
    fn optimal_gains(&self, scenario: &Scenario, nominal: &Nominal) -> Result<OptimalGains> {
        crate::gains::optimal_gains(&self.control, scenario, nominal)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    fn plant(s: &Scenario, f: impl FnOnce(&mut PlantSpec)) -> Model {
        let robot = ModelRobot::from_spec(&s.robot).unwrap();
        let mut spec = s.plants[0].clone();
        f(&mut spec);
        robot.plant_model(&spec, Some(0)).unwrap()
    }

    fn tau(m: &Model, qd: f64) -> Vec<f64> {
        let mut md = ModelDynamics::new(m.clone());
        let mut t = vec![0.0; 6];
        md.inverse_dynamics(&puma560::QN, &[qd; 6], &[0.5; 6], &mut t)
            .unwrap();
        t
    }

    #[test]
    fn plants_apply_their_mismatch_explicitly() {
        let s = Scenario::builtin().unwrap();
        let robot = ModelRobot::from_spec(&s.robot).unwrap();
        let nominal = tau(&plant(&s, |_| {}), 0.3);
        // The nominal plant equals the control model (armature, no friction) ...
        assert_eq!(nominal, tau(&robot.control, 0.3));
        // ... friction adds exactly the full model's torque ...
        let fr = tau(&plant(&s, |p| p.friction = true), 0.3);
        assert_eq!(fr, tau(&puma560::model(), 0.3));
        assert!(fr.iter().zip(&nominal).any(|(a, b)| (a - b).abs() > 1e-3));
        // ... heavier links need more torque on the shoulder, and so does a payload.
        let heavy = tau(&plant(&s, |p| p.mass_scale = 1.3), 0.3);
        assert!((heavy[1] - nominal[1]).abs() > 1.0);
        let load = tau(&plant(&s, |p| p.payload_mass = 2.0), 0.3);
        assert!((load[1] - nominal[1]).abs() > 0.5);
        // Invalid mismatches are errors naming the key.
        let mut spec = s.plants[0].clone();
        spec.payload_mass = -1.0;
        match robot.plant_model(&spec, Some(0)).unwrap_err() {
            SimError::Invalid { key, .. } => assert_eq!(key, "plants[0].payload_mass"),
            e => panic!("{e}"),
        }
    }

    #[test]
    fn unknown_robot_is_an_input_error() {
        let e = full_model("stanford").unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(full_model("/nonexistent/robot.urdf").is_err());
    }
}
