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

/// The model of the URDF file `path` within the [`Limits`] (file size, XML depth, joints);
/// errors name `key` and the path.
pub fn urdf_model_within(key: &str, path: &std::path::Path, limits: &Limits) -> Result<Model> {
    let text = limits.read_input(key, path)?;
    let model = dynamics::from_urdf_str_with(&text, &limits.urdf()).map_err(|e| {
        SimError::invalid(key, format!("{}: {e}{}", path.display(), Limits::hint(&e)))
    })?;
    limits.check_joints(key, model.dof())?;
    Ok(model)
}

/// [`full_model`] within explicit limits; errors name the key `robot.name`.
pub fn full_model_within(name: &str, limits: &Limits) -> Result<Model> {
    if name == "puma560" {
        return Ok(puma560::model());
    }
    if name.ends_with(".urdf") {
        return urdf_model_within("robot.name", std::path::Path::new(name), limits);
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
            (false, true) => full.without_armature(),
        };
        Ok(Self { full, control })
    }

    /// Whether the full model has friction on any joint.
    pub fn has_friction(&self) -> bool {
        self.full.bodies().iter().any(|b| {
            let a = &b.actuator;
            a.viscous != 0.0 || a.coulomb.positive != 0.0 || a.coulomb.negative != 0.0
        })
    }

    /// The plant model of `spec` (see the module docs).
    pub fn plant_model(&self, spec: &PlantSpec, index: Option<usize>) -> Result<Model> {
        let key = |f: &str| match index {
            Some(k) => format!("plants[{k}].{f}"),
            None => format!("plant.{f}"),
        };
        // Start from the control model's armature choice; friction as the plant asks.
        let has_armature = self.control.armature().any(|a| a != 0.0);
        let with_armature = if has_armature {
            self.full.clone()
        } else {
            self.full.without_armature()
        };
        let mut m = if spec.friction {
            if !self.has_friction() && spec.viscous.is_none() && spec.coulomb.is_none() {
                return Err(SimError::invalid(
                    key("friction"),
                    "the robot model has no friction (no <dynamics damping friction> in the \
                     URDF): give the coefficients per joint in viscous and coulomb",
                ));
            }
            with_armature
        } else {
            with_armature.without_friction()
        };
        if spec.viscous.is_some() || spec.coulomb.is_some() {
            let field = if spec.viscous.is_some() {
                "viscous"
            } else {
                "coulomb"
            };
            m = m
                .with_joint_friction(spec.viscous.as_deref(), spec.coulomb.as_deref())
                .map_err(|e| model_err(&key(field), e))?;
        }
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
    fn planning_model(&self) -> Option<Model> {
        Some(self.control.clone())
    }
    fn planning_model_with_friction(&self, eps: f64) -> Result<Option<Model>> {
        // The friction of a `friction = true` plant on the control model, nothing else.
        let spec = PlantSpec {
            name: "plan".into(),
            friction: true,
            viscous: None,
            coulomb: None,
            mass_scale: 1.0,
            payload_mass: 0.0,
            payload_com: vec![0.0; 3],
            noise_q: 0.0,
            noise_qd: 0.0,
            seed: 0,
        };
        let m = self
            .plant_model(&spec, None)
            .map_err(|e| match e {
                SimError::Invalid { message, .. } => {
                    SimError::invalid("controllers.plan_friction", message)
                }
                e => e,
            })?
            .with_coulomb_mode(dynamics::CoulombMode::Smooth { eps })
            .map_err(|e| SimError::invalid("controllers.friction_eps", e.to_string()))?;
        Ok(Some(m))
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

    /// Issue 24: friction plants on any control model, with the robot's coefficients or the
    /// plant's own per joint.
    #[test]
    fn friction_plants_with_or_without_armature() {
        let mut s = Scenario::builtin().unwrap();
        s.robot.armature = false;
        let rigid = ModelRobot::from_spec(&s.robot).unwrap();
        let nominal = tau(&plant(&s, |_| {}), 0.3);
        assert_eq!(nominal, tau(&rigid.control, 0.3));
        // The robot's friction on a rigid control model: the full model less its armature.
        let fr = tau(&plant(&s, |p| p.friction = true), 0.3);
        assert_eq!(fr, tau(&puma560::model().without_armature(), 0.3));
        assert!(fr.iter().zip(&nominal).any(|(a, b)| (a - b).abs() > 1e-3));
        // Coefficients per joint replace the robot's: tau gains viscous qd + Coulomb sign(qd).
        let (v, c) = (
            [0.5, 1.0, 1.5, 0.1, 0.2, 0.3],
            [2.0, 0.0, 1.0, 0.5, 0.0, 0.25],
        );
        for qd in [0.3, -0.3] {
            let own = tau(
                &plant(&s, |p| {
                    p.viscous = Some(v.to_vec());
                    p.coulomb = Some(c.to_vec());
                }),
                qd,
            );
            let base = tau(&plant(&s, |_| {}), qd);
            for i in 0..6 {
                let want = v[i] * qd + c[i] * qd.signum();
                assert!(
                    (own[i] - base[i] - want).abs() < 1e-12,
                    "joint {i}, qd {qd}"
                );
            }
        }
        // With armature the plant keeps it, and the robot's Coulomb friction where only the
        // viscous coefficients are given.
        let s_arm = Scenario::builtin().unwrap();
        let own = tau(
            &plant(&s_arm, |p| {
                p.friction = true;
                p.viscous = Some(vec![0.0; 6]);
            }),
            0.3,
        );
        let coulomb_only = puma560::model()
            .with_joint_friction(Some(&[0.0; 6]), None)
            .unwrap();
        assert_eq!(own, tau(&coulomb_only, 0.3));
    }

    /// A robot without friction data (a URDF without `<dynamics>`) and `friction = true` is an
    /// error naming the key; wrong lengths name theirs.
    #[test]
    fn friction_without_data_or_with_bad_coefficients_is_named() {
        let s = Scenario::builtin().unwrap();
        let plain = puma560::model().rigid();
        let robot = ModelRobot {
            full: plain.clone(),
            control: plain,
        };
        let mut spec = s.plants[1].clone();
        assert!(spec.friction);
        match robot.plant_model(&spec, Some(1)).unwrap_err() {
            SimError::Invalid { key, message } => {
                assert_eq!(key, "plants[1].friction");
                assert!(message.contains("viscous"), "{message}");
            }
            e => panic!("{e}"),
        }
        spec.coulomb = Some(vec![1.0; 6]);
        assert!(robot.plant_model(&spec, Some(1)).is_ok());
        let mut bad = s.clone();
        bad.plants[1].viscous = Some(vec![1.0; 5]);
        match bad.validate(6, &[(-4.0, 4.0); 6]).unwrap_err() {
            SimError::Invalid { key, .. } => assert_eq!(key, "plants[1].viscous"),
            e => panic!("{e}"),
        }
        bad.plants[1].viscous = Some(vec![1.0, 1.0, -1.0, 1.0, 1.0, 1.0]);
        match bad.validate(6, &[(-4.0, 4.0); 6]).unwrap_err() {
            SimError::Invalid { key, .. } => assert_eq!(key, "plants[1].viscous[2]"),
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
