//! Model variants for plant/model mismatch studies; each returns a new validated model.

use super::{Actuator, Coulomb, Model};
use crate::error::ModelError;
use crate::spatial::{Inertia, Mat3, Vec3};

impl Model {
    /// Rigid bodies only: armature and all friction removed.
    pub fn rigid(&self) -> Model {
        let mut m = self.clone();
        for b in &mut m.bodies {
            b.actuator = Actuator::default();
        }
        m
    }

    /// Viscous and Coulomb friction removed, armature kept.
    pub fn without_friction(&self) -> Model {
        let mut m = self.clone();
        for b in &mut m.bodies {
            b.actuator.viscous = 0.0;
            b.actuator.coulomb = Coulomb::default();
        }
        m
    }

    /// Armature removed, friction kept (a rigid-body model with joint friction).
    pub fn without_armature(&self) -> Model {
        let mut m = self.clone();
        for b in &mut m.bodies {
            b.actuator.armature = 0.0;
        }
        m
    }

    /// Joint friction set per joint (armature unchanged): the viscous coefficients `viscous[i]`
    /// (torque per unit velocity) and symmetric Coulomb friction of magnitude `coulomb[i]` on
    /// joint `i`, in the order of the degrees of freedom; `None` keeps the model's. Every value
    /// must be finite and >= 0, one per joint.
    pub fn with_joint_friction(
        &self,
        viscous: Option<&[f64]>,
        coulomb: Option<&[f64]>,
    ) -> Result<Model, ModelError> {
        let n = self.dof();
        for (field, v) in [("viscous", viscous), ("coulomb", coulomb)] {
            let Some(v) = v else { continue };
            if v.len() != n {
                return Err(ModelError::InvalidParameter {
                    link: "<model>".into(),
                    field,
                    reason: format!("expected {n} values (one per joint), got {}", v.len()),
                });
            }
            if let Some(i) = v.iter().position(|x| !(x.is_finite() && *x >= 0.0)) {
                return Err(ModelError::InvalidParameter {
                    link: self.bodies[i].name.clone(),
                    field,
                    reason: format!("must be finite and >= 0, got {}", v[i]),
                });
            }
        }
        let mut m = self.clone();
        for (i, b) in m.bodies.iter_mut().enumerate() {
            if let Some(v) = viscous {
                b.actuator.viscous = v[i];
            }
            if let Some(c) = coulomb {
                b.actuator.coulomb = Coulomb::symmetric(c[i]);
            }
        }
        Ok(m)
    }

    /// Every link's mass and rotational inertia multiplied by `factor` (centres of mass kept;
    /// armature and friction unchanged). `factor` must be finite and >= 0.
    pub fn with_mass_scale(&self, factor: f64) -> Result<Model, ModelError> {
        if !factor.is_finite() || factor < 0.0 {
            return Err(ModelError::InvalidParameter {
                link: "<model>".into(),
                field: "mass_scale",
                reason: format!("must be finite and >= 0, got {factor}"),
            });
        }
        let mut m = self.clone();
        for b in &mut m.bodies {
            b.inertia = b.inertia.scale(factor);
        }
        Ok(m.finish())
    }

    /// Adds a point-mass payload `mass` at `com` given in the tool frame, to the tool body.
    pub fn with_payload(
        &self,
        mass: f64,
        com_in_tool_frame: [f64; 3],
    ) -> Result<Model, ModelError> {
        let link = self.bodies[self.tool_body].name.clone();
        super::builder::validate_inertial(&link, mass, &com_in_tool_frame, &[[0.0; 3]; 3])?;
        let mut m = self.clone();
        let c = self.tool.act_point(&Vec3(com_in_tool_frame));
        let payload = Inertia::from_com(mass, c, Mat3::zeros());
        m.bodies[self.tool_body].inertia += payload;
        Ok(m.finish())
    }

    /// The same model with another Coulomb friction mode.
    pub fn with_coulomb_mode(&self, mode: super::CoulombMode) -> Result<Model, ModelError> {
        if let super::CoulombMode::Smooth { eps } = mode
            && !(eps.is_finite() && eps > 0.0)
        {
            return Err(ModelError::InvalidParameter {
                link: "<model>".into(),
                field: "coulomb_mode.eps",
                reason: format!("must be finite and > 0, got {eps}"),
            });
        }
        let mut m = self.clone();
        m.coulomb_mode = mode;
        Ok(m)
    }
}

impl Model {
    /// The same model with another gravity vector (base frame), e.g. for URDF models, which
    /// carry none (the default is `[0, 0, -9.81]`).
    pub fn with_gravity(&self, gravity: [f64; 3]) -> Result<Model, ModelError> {
        if gravity.iter().any(|g| !g.is_finite()) {
            return Err(ModelError::NonFinite {
                link: "<model>".into(),
                field: "gravity",
            });
        }
        let mut m = self.clone();
        m.gravity = Vec3(gravity);
        // Whether a root's coordinate is cyclic depends on gravity (`tree_pass2::plan`).
        if m.kernel.second() == crate::model::SecondPass::Tree {
            m.tree_plan = crate::derivatives::tree_plan(&m);
        }
        Ok(m)
    }
}
