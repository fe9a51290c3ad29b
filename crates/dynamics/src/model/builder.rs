//! The generic tree builder: bodies named, parents by name, validated into a [`Model`].

use super::{Actuator, Body, CoulombMode, JointKind, JointLimits, Kernel, Model};
use crate::error::ModelError;
use crate::spatial::{Inertia, Mat3, Transform, Vec3};

/// One body and its joint, as given to [`ModelBuilder`]. All vectors are in the joint frame.
#[derive(Clone, Debug, PartialEq)]
pub struct BodySpec {
    /// Link name (unique).
    pub name: String,
    /// Joint name.
    pub joint_name: String,
    /// Parent link name; `None` = the fixed base.
    pub parent: Option<String>,
    /// Joint kind.
    pub kind: JointKind,
    /// Joint axis (normalised by the builder; must be non-zero).
    pub axis: [f64; 3],
    /// Joint frame in the parent's joint frame (or in the base frame) at `q = 0`.
    pub placement: Transform<f64>,
    /// Link mass (>= 0).
    pub mass: f64,
    /// Centre of mass in the joint frame.
    pub com: [f64; 3],
    /// Rotational inertia about the centre of mass, axes of the joint frame (symmetric PSD).
    pub inertia: [[f64; 3]; 3],
    /// The link's own frame in the joint frame (kinematics output only).
    pub frame: Transform<f64>,
    /// Armature and friction.
    pub actuator: Actuator,
    /// Limits.
    pub limits: JointLimits,
}

impl BodySpec {
    /// A massless body on a revolute joint about z, placed at identity, no parent.
    pub fn new(name: impl Into<String>) -> Self {
        let name = name.into();
        BodySpec {
            joint_name: format!("{name}_joint"),
            name,
            parent: None,
            kind: JointKind::Revolute,
            axis: [0.0, 0.0, 1.0],
            placement: Transform::identity(),
            mass: 0.0,
            com: [0.0; 3],
            inertia: [[0.0; 3]; 3],
            frame: Transform::identity(),
            actuator: Actuator::default(),
            limits: JointLimits::default(),
        }
    }
}

/// Builds a [`Model`] from [`BodySpec`]s in any order; parents are resolved by name.
#[derive(Clone, Debug)]
pub struct ModelBuilder {
    bodies: Vec<BodySpec>,
    gravity: [f64; 3],
    coulomb_mode: CoulombMode,
    tool: Option<(String, Transform<f64>)>,
}

impl Default for ModelBuilder {
    fn default() -> Self {
        Self::new()
    }
}

impl ModelBuilder {
    /// An empty builder with gravity `[0, 0, -9.81]`.
    pub fn new() -> Self {
        ModelBuilder {
            bodies: Vec::new(),
            gravity: [0.0, 0.0, -9.81],
            coulomb_mode: CoulombMode::Exact,
            tool: None,
        }
    }

    /// Adds a body.
    pub fn body(mut self, spec: BodySpec) -> Self {
        self.bodies.push(spec);
        self
    }

    /// Sets gravity (base frame).
    pub fn gravity(mut self, g: [f64; 3]) -> Self {
        self.gravity = g;
        self
    }

    /// Sets the Coulomb friction mode.
    pub fn coulomb_mode(mut self, mode: CoulombMode) -> Self {
        self.coulomb_mode = mode;
        self
    }

    /// Attaches the tool frame to link `link` (default: the last body) at `placement` in its
    /// joint frame.
    pub fn tool(mut self, link: impl Into<String>, placement: Transform<f64>) -> Self {
        self.tool = Some((link.into(), placement));
        self
    }

    /// Validates and builds the model.
    pub fn build(self) -> Result<Model, ModelError> {
        if self.bodies.is_empty() {
            return Err(ModelError::Empty);
        }
        if self.gravity.iter().any(|g| !g.is_finite()) {
            return Err(ModelError::NonFinite {
                link: "<model>".into(),
                field: "gravity",
            });
        }
        if let CoulombMode::Smooth { eps } = self.coulomb_mode
            && !(eps.is_finite() && eps > 0.0)
        {
            return Err(ModelError::InvalidParameter {
                link: "<model>".into(),
                field: "coulomb_mode.eps",
                reason: format!("must be finite and > 0, got {eps}"),
            });
        }
        for b in &self.bodies {
            validate_spec(b)?;
        }
        for (i, b) in self.bodies.iter().enumerate() {
            if self.bodies[..i].iter().any(|o| o.name == b.name) {
                return Err(ModelError::DuplicateLink {
                    link: b.name.clone(),
                });
            }
            if let Some(p) = &b.parent
                && !self.bodies.iter().any(|o| &o.name == p)
            {
                return Err(ModelError::UnknownParent {
                    link: b.name.clone(),
                    parent: p.clone(),
                });
            }
        }
        // Topological order: repeatedly place bodies whose parent is already placed.
        let n = self.bodies.len();
        let mut order: Vec<usize> = Vec::with_capacity(n);
        let mut placed = vec![false; n];
        loop {
            let before = order.len();
            for i in 0..n {
                if placed[i] {
                    continue;
                }
                let ready = match &self.bodies[i].parent {
                    None => true,
                    Some(p) => order.iter().any(|&j| &self.bodies[j].name == p),
                };
                if ready {
                    placed[i] = true;
                    order.push(i);
                }
            }
            if order.len() == n {
                break;
            }
            if order.len() == before {
                let i = (0..n).find(|&i| !placed[i]).unwrap_or(0);
                return Err(ModelError::KinematicLoop {
                    link: self.bodies[i].name.clone(),
                });
            }
        }
        let index_of = |name: &str| order.iter().position(|&j| self.bodies[j].name == name);
        let mut bodies = Vec::with_capacity(n);
        for &i in &order {
            let s = &self.bodies[i];
            let a = Vec3(s.axis);
            let axis = a.scale(1.0 / a.norm());
            let inertia = Inertia::from_com(s.mass, Vec3(s.com), symmetrize(&Mat3(s.inertia)));
            bodies.push(Body {
                name: s.name.clone(),
                joint_name: s.joint_name.clone(),
                parent: s.parent.as_deref().and_then(index_of),
                kind: s.kind,
                axis,
                placement: s.placement,
                angle_offset: 0.0,
                inertia,
                frame: s.frame,
                actuator: s.actuator,
                limits: s.limits,
            });
        }
        let (tool_body, tool) = match &self.tool {
            None => (n - 1, Transform::identity()),
            Some((name, t)) => {
                let idx = index_of(name).ok_or_else(|| ModelError::UnknownParent {
                    link: "<tool>".into(),
                    parent: name.clone(),
                })?;
                check_transform("<tool>", "tool", t)?;
                (idx, *t)
            }
        };
        let model = Model {
            bodies,
            gravity: Vec3(self.gravity),
            coulomb_mode: self.coulomb_mode,
            tool_body,
            tool,
            warnings: Vec::new(),
            urdf_warnings: Vec::new(),
            torque_limits: Vec::new(),
            velocity_limits: Vec::new(),
            position_limits: Vec::new(),
            xf: Vec::new(),
            placements: Vec::new(),
            has_other_child: Vec::new(),
            only_child_is_next: Vec::new(),
            subspace: Vec::new(),
            kernel: Kernel::Generic,
            chunks: Vec::new(),
            tree_plan: Default::default(),
            central: None,
        };
        Ok(model.finish())
    }
}

fn symmetrize(m: &Mat3<f64>) -> Mat3<f64> {
    let mut r = *m;
    for i in 0..3 {
        for j in 0..3 {
            r.0[i][j] = 0.5 * (m.0[i][j] + m.0[j][i]);
        }
    }
    r
}

fn check_transform(link: &str, field: &'static str, t: &Transform<f64>) -> Result<(), ModelError> {
    if !t.is_finite() {
        return Err(ModelError::NonFinite {
            link: link.into(),
            field,
        });
    }
    Ok(())
}

/// Validates one link's inertial parameters: finite, mass >= 0, symmetric, positive
/// semi-definite rotational inertia (about the centre of mass).
pub(crate) fn validate_inertial(
    link: &str,
    mass: f64,
    com: &[f64; 3],
    inertia: &[[f64; 3]; 3],
) -> Result<(), ModelError> {
    if !mass.is_finite() {
        return Err(ModelError::NonFinite {
            link: link.into(),
            field: "mass",
        });
    }
    if com.iter().any(|c| !c.is_finite()) {
        return Err(ModelError::NonFinite {
            link: link.into(),
            field: "com",
        });
    }
    if inertia.iter().flatten().any(|c| !c.is_finite()) {
        return Err(ModelError::NonFinite {
            link: link.into(),
            field: "inertia",
        });
    }
    if mass < 0.0 {
        return Err(ModelError::NegativeMass {
            link: link.into(),
            mass,
        });
    }
    let scale = inertia.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
    let tol = 1e-9 * scale.max(1e-12);
    let mut asym = 0.0f64;
    for i in 0..3 {
        for j in 0..3 {
            asym = asym.max((inertia[i][j] - inertia[j][i]).abs());
        }
    }
    if asym > tol {
        return Err(ModelError::NonSymmetricInertia {
            link: link.into(),
            asymmetry: asym,
        });
    }
    let min_eig = min_eigenvalue(inertia);
    if min_eig < -tol {
        return Err(ModelError::IndefiniteInertia {
            link: link.into(),
            min_eigenvalue: min_eig,
        });
    }
    Ok(())
}

/// Eigenvalues (ascending) of the symmetric part of a 3x3 matrix.
pub(crate) fn eigenvalues(m: &[[f64; 3]; 3]) -> [f64; 3] {
    let mat = nalgebra::Matrix3::from_fn(|i, j| 0.5 * (m[i][j] + m[j][i]));
    let e = mat.symmetric_eigenvalues();
    let mut v = [e[0], e[1], e[2]];
    v.sort_by(f64::total_cmp);
    v
}

fn min_eigenvalue(m: &[[f64; 3]; 3]) -> f64 {
    eigenvalues(m)[0]
}

fn validate_spec(s: &BodySpec) -> Result<(), ModelError> {
    let link = s.name.as_str();
    validate_inertial(link, s.mass, &s.com, &s.inertia)?;
    // The axis, placement, actuator and limits belong to the body's joint: errors name it.
    let joint = s.joint_name.as_str();
    let non_finite = |field: &'static str| ModelError::JointNonFinite {
        joint: joint.into(),
        field,
    };
    if s.axis.iter().any(|a| !a.is_finite()) {
        return Err(non_finite("axis"));
    }
    if Vec3(s.axis).norm() < 1e-12 {
        return Err(ModelError::ZeroAxis {
            joint: s.joint_name.clone(),
        });
    }
    if !s.placement.is_finite() {
        return Err(non_finite("placement"));
    }
    check_transform(link, "frame", &s.frame)?;
    let act = &s.actuator;
    for (field, v) in [
        ("armature", act.armature),
        ("viscous", act.viscous),
        ("coulomb.positive", act.coulomb.positive),
        ("coulomb.negative", act.coulomb.negative),
    ] {
        if !v.is_finite() {
            return Err(non_finite(field));
        }
    }
    let bad = |field: &'static str, reason: String| {
        Err(ModelError::InvalidJointParameter {
            joint: joint.into(),
            field,
            reason,
        })
    };
    if act.armature < 0.0 {
        return bad("armature", format!("must be >= 0, got {}", act.armature));
    }
    if act.viscous < 0.0 {
        return bad("viscous", format!("must be >= 0, got {}", act.viscous));
    }
    if act.coulomb.positive < 0.0 || act.coulomb.negative > 0.0 {
        return bad(
            "coulomb",
            format!(
                "need positive >= 0 >= negative, got ({}, {})",
                act.coulomb.positive, act.coulomb.negative
            ),
        );
    }
    let l = &s.limits;
    if l.position.iter().any(|p| p.is_nan()) || l.velocity.is_nan() || l.torque.is_nan() {
        return bad("limits", "a limit is NaN".into());
    }
    if l.position[0] > l.position[1] {
        return bad(
            "limits.position",
            format!("min {} > max {}", l.position[0], l.position[1]),
        );
    }
    if l.velocity <= 0.0 || l.torque <= 0.0 {
        return bad(
            "limits",
            format!(
                "velocity and torque limits must be > 0, got {} and {}",
                l.velocity, l.torque
            ),
        );
    }
    Ok(())
}
