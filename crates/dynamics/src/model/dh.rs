//! Denavit-Hartenberg builders (standard/distal and modified/proximal) for serial chains.
//!
//! Standard DH: `T_{i-1,i} = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`, joint i moves about / along
//! `z_{i-1}`, link frame {i} at the distal end. Modified DH (Craig):
//! `T_{i-1,i} = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)`, frame {i} on joint i.
//! The joint variable adds to `theta` (revolute) or `d` (prismatic).
//!
//! Each transform is split as `T = Pre * J(q) * Post` with the joint motion `J` about/along z;
//! the joint frame of link i is `{i-1} Pre_i`, so its placement in joint frame i-1 is
//! `Post_{i-1} Pre_i` (with `Post_0` = the base transform) and link i's inertia, given in {i},
//! is moved into the joint frame by `Post_i`.

use super::{
    Actuator, BodySpec, Coulomb, CoulombMode, JointKind, JointLimits, Model, ModelBuilder,
};
use crate::error::ModelError;
use crate::spatial::{Mat3, Transform, Vec3};

/// Which DH convention the table uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DhConvention {
    /// Standard (distal) DH.
    Standard,
    /// Modified (proximal, Craig) DH.
    Modified,
}

/// One row of a DH table with the link's dynamic parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct DhLink {
    /// Optional link name (default `link{i}`, 1-based).
    pub name: Option<String>,
    /// Joint kind.
    pub kind: JointKind,
    /// Link length `a` (m).
    pub a: f64,
    /// Link twist `alpha` (rad).
    pub alpha: f64,
    /// Link offset `d` (m); for a prismatic joint the value at `q = 0`.
    pub d: f64,
    /// Joint angle `theta` (rad); for a revolute joint the value at `q = 0` (the offset).
    pub theta: f64,
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in link frame {i}.
    pub com: [f64; 3],
    /// Inertia about the centre of mass, axes of {i}.
    pub inertia: [[f64; 3]; 3],
    /// Armature and friction (joint side).
    pub actuator: Actuator,
    /// Limits.
    pub limits: JointLimits,
}

impl DhLink {
    /// A revolute row `(a, d, alpha)`, offset 0, massless.
    pub fn revolute(a: f64, d: f64, alpha: f64) -> Self {
        Self::row(JointKind::Revolute, a, d, alpha, 0.0)
    }

    /// A prismatic row `(a, theta, alpha)`, `d = 0` at `q = 0`, massless.
    pub fn prismatic(a: f64, theta: f64, alpha: f64) -> Self {
        Self::row(JointKind::Prismatic, a, 0.0, alpha, theta)
    }

    fn row(kind: JointKind, a: f64, d: f64, alpha: f64, theta: f64) -> Self {
        DhLink {
            name: None,
            kind,
            a,
            alpha,
            d,
            theta,
            mass: 0.0,
            com: [0.0; 3],
            inertia: [[0.0; 3]; 3],
            actuator: Actuator::default(),
            limits: JointLimits::default(),
        }
    }

    /// Sets the joint offset: `theta` at `q = 0` (revolute) or `d` at `q = 0` (prismatic).
    pub fn offset(mut self, offset: f64) -> Self {
        match self.kind {
            JointKind::Revolute => self.theta = offset,
            JointKind::Prismatic => self.d = offset,
        }
        self
    }

    /// Sets the name.
    pub fn name(mut self, name: impl Into<String>) -> Self {
        self.name = Some(name.into());
        self
    }

    /// Sets mass, centre of mass (in {i}) and inertia about the centre of mass (axes of {i}).
    pub fn inertial(mut self, mass: f64, com: [f64; 3], inertia: [[f64; 3]; 3]) -> Self {
        self.mass = mass;
        self.com = com;
        self.inertia = inertia;
        self
    }

    /// Sets the armature (reflected rotor inertia `Jm G^2`).
    pub fn armature(mut self, armature: f64) -> Self {
        self.actuator.armature = armature;
        self
    }

    /// Sets viscous (`B G^2`) and Coulomb (`|G| Tc`) friction, joint side.
    pub fn friction(mut self, viscous: f64, coulomb: Coulomb) -> Self {
        self.actuator.viscous = viscous;
        self.actuator.coulomb = coulomb;
        self
    }

    /// Sets all actuator parameters at once (see [`Actuator::from_motor`]).
    pub fn actuator(mut self, actuator: Actuator) -> Self {
        self.actuator = actuator;
        self
    }

    /// Sets the limits.
    pub fn limits(mut self, limits: JointLimits) -> Self {
        self.limits = limits;
        self
    }

    /// `(Pre, Post)` of `T = Pre * J(q) * Post`.
    fn split(&self, conv: DhConvention) -> (Transform<f64>, Transform<f64>) {
        let rz = Transform::rot_z(self.theta);
        let tz = Transform::trans_z(self.d);
        let tx_rx = Transform::trans_x(self.a) * Transform::rot_x(self.alpha);
        match (conv, self.kind) {
            (DhConvention::Standard, JointKind::Revolute) => (rz, tz * tx_rx),
            (DhConvention::Standard, JointKind::Prismatic) => (rz * tz, tx_rx),
            (DhConvention::Modified, JointKind::Revolute) => (
                Transform::rot_x(self.alpha) * Transform::trans_x(self.a) * rz,
                tz,
            ),
            (DhConvention::Modified, JointKind::Prismatic) => (
                Transform::rot_x(self.alpha) * Transform::trans_x(self.a) * rz * tz,
                Transform::identity(),
            ),
        }
    }
}

/// Builds a serial-chain [`Model`] from a DH table.
///
/// ```
/// use dynamics::{DhLink, DhModelBuilder};
/// let model = DhModelBuilder::standard()
///     .link(DhLink::revolute(1.0, 0.0, 0.0).inertial(1.0, [-0.5, 0.0, 0.0], [[0.0; 3]; 3]))
///     .build()
///     .unwrap();
/// assert_eq!(model.dof(), 1);
/// ```
#[derive(Clone, Debug)]
pub struct DhModelBuilder {
    convention: DhConvention,
    links: Vec<DhLink>,
    gravity: [f64; 3],
    base: Transform<f64>,
    tool: Transform<f64>,
    coulomb_mode: CoulombMode,
}

impl DhModelBuilder {
    /// A standard-DH table.
    pub fn standard() -> Self {
        Self::new(DhConvention::Standard)
    }

    /// A modified-DH table.
    pub fn modified() -> Self {
        Self::new(DhConvention::Modified)
    }

    /// An empty table with gravity `[0, 0, -9.81]`, identity base and tool.
    pub fn new(convention: DhConvention) -> Self {
        DhModelBuilder {
            convention,
            links: Vec::new(),
            gravity: [0.0, 0.0, -9.81],
            base: Transform::identity(),
            tool: Transform::identity(),
            coulomb_mode: CoulombMode::Exact,
        }
    }

    /// Appends a link.
    pub fn link(mut self, link: DhLink) -> Self {
        self.links.push(link);
        self
    }

    /// Sets gravity in the base (world) frame.
    pub fn gravity(mut self, g: [f64; 3]) -> Self {
        self.gravity = g;
        self
    }

    /// Sets the base transform (frame {0} in the world frame).
    pub fn base(mut self, base: Transform<f64>) -> Self {
        self.base = base;
        self
    }

    /// Sets the tool transform (tool frame in the last link frame {n}).
    pub fn tool(mut self, tool: Transform<f64>) -> Self {
        self.tool = tool;
        self
    }

    /// Sets the Coulomb friction mode.
    pub fn coulomb_mode(mut self, mode: CoulombMode) -> Self {
        self.coulomb_mode = mode;
        self
    }

    /// Validates and builds.
    pub fn build(self) -> Result<Model, ModelError> {
        if !self.base.is_finite() {
            return Err(ModelError::NonFinite {
                link: "<base>".into(),
                field: "base",
            });
        }
        let mut b = ModelBuilder::new()
            .gravity(self.gravity)
            .coulomb_mode(self.coulomb_mode);
        let mut prev_post = self.base;
        let mut prev_name: Option<String> = None;
        let mut last_post = Transform::identity();
        let mut last_name = String::new();
        for (i, l) in self.links.iter().enumerate() {
            let name = l.name.clone().unwrap_or_else(|| format!("link{}", i + 1));
            for (field, v) in [
                ("a", l.a),
                ("d", l.d),
                ("alpha", l.alpha),
                ("theta", l.theta),
            ] {
                if !v.is_finite() {
                    return Err(ModelError::NonFinite { link: name, field });
                }
            }
            // Validate the raw parameters before moving them into the joint frame.
            super::builder::validate_inertial(&name, l.mass, &l.com, &l.inertia)?;
            let (pre, post) = l.split(self.convention);
            let r = post.rotation;
            let com = post.act_point(&Vec3(l.com)).0;
            let inertia = Mat3(l.inertia).congruence(&r).0;
            let spec = BodySpec {
                joint_name: format!("joint{}", i + 1),
                name: name.clone(),
                parent: prev_name.clone(),
                kind: l.kind,
                axis: [0.0, 0.0, 1.0],
                placement: prev_post * pre,
                mass: l.mass,
                com,
                inertia,
                frame: post,
                actuator: l.actuator,
                limits: l.limits,
            };
            b = b.body(spec);
            prev_post = post;
            prev_name = Some(name.clone());
            last_post = post;
            last_name = name;
        }
        if self.links.is_empty() {
            return Err(ModelError::Empty);
        }
        if !self.tool.is_finite() {
            return Err(ModelError::NonFinite {
                link: "<tool>".into(),
                field: "tool",
            });
        }
        b.tool(last_name, last_post * self.tool).build()
    }
}
