//! The immutable robot description [`Model`] and its builders (generic tree, standard and
//! modified DH, URDF) and variants.

mod align;
mod builder;
mod consistency;
mod dh;
mod joint;
mod kernel;
#[cfg(test)]
pub(crate) mod test_trees;
mod urdf;
mod variants;

pub use builder::{BodySpec, ModelBuilder};
pub use consistency::ConsistencyWarning;
pub use dh::{DhConvention, DhLink, DhModelBuilder};
pub use joint::{Actuator, Coulomb, CoulombMode, JointKind, JointLimits};
pub use kernel::Kernel;
pub(crate) use kernel::SecondPass;
pub use urdf::{
    MAX_URDF_JOINTS, MAX_XML_DEPTH, UrdfLimits, UrdfWarning, check_xml_depth, from_urdf_file,
    from_urdf_str, from_urdf_str_with,
};

use crate::spatial::{CentralInertia, ConstXf, Inertia, Placement, Transform, Vec3};

/// One moving body with the joint that carries it.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Link name.
    pub name: String,
    /// Joint name.
    pub joint_name: String,
    /// Parent body index (`None` = the fixed base); always smaller than this body's index.
    pub parent: Option<usize>,
    /// Joint kind.
    pub kind: JointKind,
    /// Unit joint axis in the joint frame: `+z` once the model is built (every constructor
    /// aligns the joint frame with the axis given, see `Model`).
    pub axis: Vec3<f64>,
    /// Placement of the joint frame in the parent joint frame at `q = -angle_offset`
    /// (`parentM_joint`).
    pub placement: Transform<f64>,
    /// A revolute joint turns by `q + angle_offset` from its placement (0 for prismatic
    /// joints, and where nothing was moved): a turn of the given placement about the joint's
    /// own axis, moved into the joint when the model is built so that the placement becomes a
    /// signed permutation (see `Model`).
    pub angle_offset: f64,
    /// Spatial inertia of the link in the joint frame.
    pub inertia: Inertia<f64>,
    /// The link's own frame (e.g. the DH frame {i}) in the joint frame, for kinematics output.
    pub frame: Transform<f64>,
    /// Actuator parameters.
    pub actuator: Actuator,
    /// Limits.
    pub limits: JointLimits,
}

impl Body {
    /// The angle a revolute joint turns by at coordinate `q`: `q + angle_offset`.
    #[inline(always)]
    pub fn joint_angle<S: crate::scalar::Real>(&self, q: S) -> S {
        if self.angle_offset == 0.0 {
            q
        } else {
            q + crate::scalar::cst::<S>(self.angle_offset)
        }
    }
}

/// An immutable fixed-base kinematic tree of revolute and prismatic joints, in topological
/// order (parents before children). Build it with [`ModelBuilder`], [`DhModelBuilder`] or
/// [`from_urdf_file`]; every constructor validates, and turns each joint frame so that its
/// axis is `+z` (Pinocchio's `RZ` / `PZ` joints; the rotation folded into the placements, the
/// inertias, the link frames and the tool), so the fields of [`Body`] and
/// [`crate::Data::joint_frames`] are in those aligned frames; link frames, the tool frame and
/// every joint-space quantity are as given. A placement's turn about its revolute joint's own
/// axis is moved into the joint ([`Body::angle_offset`]) where that leaves a signed
/// permutation, so a URDF quarter turn written `1.57079632679` gets the kernels of exact ones.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    pub(crate) bodies: Vec<Body>,
    pub(crate) gravity: Vec3<f64>,
    pub(crate) coulomb_mode: CoulombMode,
    pub(crate) tool_body: usize,
    pub(crate) tool: Transform<f64>,
    pub(crate) warnings: Vec<ConsistencyWarning>,
    /// What the URDF loader noticed (empty for other builders).
    pub(crate) urdf_warnings: Vec<UrdfWarning>,
    pub(crate) torque_limits: Vec<f64>,
    pub(crate) velocity_limits: Vec<f64>,
    pub(crate) position_limits: Vec<[f64; 2]>,
    /// The placements prepared for the recursive passes (derived in `finish`).
    pub(crate) xf: Vec<ConstXf>,
    /// The placements prepared for the second-order chain pass (derived in `finish`).
    pub(crate) placements: Vec<Placement>,
    /// Whether a body other than `i + 1` has body `i` for parent (derived in `finish`).
    pub(crate) has_other_child: Vec<bool>,
    /// Whether body `i + 1` is body `i`'s only child (derived in `finish`).
    pub(crate) only_child_is_next: Vec<bool>,
    /// The joint subspace form of each body for the f64 kernels (derived in `finish`).
    pub(crate) subspace: Vec<crate::algorithm::Subspace>,
    /// The kernels every entry point runs: the one dispatch point (derived in `finish`).
    pub(crate) kernel: Kernel,
    /// The first-order chain pass's chunks of joints (derived in `finish`).
    pub(crate) chunks: Vec<crate::derivatives::Chunk>,
    /// The second-order tree passes' plan (derived in `finish`; empty unless the kernel
    /// runs them).
    pub(crate) tree_plan: crate::derivatives::TreePlan,
    /// Each body's inertia about its centre of mass (derived in `finish`); `None` if a body has
    /// a first moment without mass.
    pub(crate) central: Option<Vec<CentralInertia>>,
}

impl Model {
    /// Number of joints (degrees of freedom).
    pub fn dof(&self) -> usize {
        self.bodies.len()
    }

    /// The bodies, in topological order.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// Gravity acceleration in the base frame (m/s^2), e.g. `[0, 0, -9.81]`.
    pub fn gravity(&self) -> [f64; 3] {
        self.gravity.0
    }

    /// How the Coulomb friction step is evaluated.
    pub fn coulomb_mode(&self) -> CoulombMode {
        self.coulomb_mode
    }

    /// Torque limits per joint (N m or N).
    pub fn torque_limits(&self) -> &[f64] {
        &self.torque_limits
    }

    /// Velocity limits per joint.
    pub fn velocity_limits(&self) -> &[f64] {
        &self.velocity_limits
    }

    /// `[min, max]` position limits per joint.
    pub fn position_limits(&self) -> &[[f64; 2]] {
        &self.position_limits
    }

    /// Index of the body carrying the tool frame.
    pub fn tool_body(&self) -> usize {
        self.tool_body
    }

    /// The tool frame in the tool body's joint frame.
    pub fn tool_placement(&self) -> Transform<f64> {
        self.tool
    }

    /// Physical-consistency warnings found at construction (triangle inequality of the
    /// principal moments, massless bodies with inertia). They are not errors: published
    /// parameter sets (PUMA-560) violate them and must still reproduce their torques.
    pub fn consistency_warnings(&self) -> &[ConsistencyWarning] {
        &self.warnings
    }

    /// What the URDF loader noticed in the file (links without inertial data, mimic joints);
    /// empty for models not read from URDF.
    pub fn urdf_warnings(&self) -> &[UrdfWarning] {
        &self.urdf_warnings
    }

    /// Link names, in the order of the degrees of freedom.
    pub fn link_names(&self) -> impl Iterator<Item = &str> {
        self.bodies.iter().map(|b| b.name.as_str())
    }

    /// The kernels this model's passes run, chosen when it was built.
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// Joint names, in the order of the degrees of freedom: `q[i]` is the coordinate of joint
    /// `joint_names().nth(i)` (for URDF models see [`from_urdf_str`] for the order).
    pub fn joint_names(&self) -> impl Iterator<Item = &str> {
        self.bodies.iter().map(|b| b.joint_name.as_str())
    }

    /// Armature (reflected rotor inertia) per joint.
    pub fn armature(&self) -> impl Iterator<Item = f64> + '_ {
        self.bodies.iter().map(|b| b.actuator.armature)
    }

    /// Derives everything the passes read from the bodies; first aligns every joint frame with
    /// its axis ([`align`]), so every joint is about or along its frame's `z`.
    pub(crate) fn finish(mut self) -> Self {
        align::align_joint_frames(&mut self.bodies, self.tool_body, &mut self.tool);
        align::move_turns_into_joints(&mut self.bodies);
        self.torque_limits = self.bodies.iter().map(|b| b.limits.torque).collect();
        self.velocity_limits = self.bodies.iter().map(|b| b.limits.velocity).collect();
        self.position_limits = self.bodies.iter().map(|b| b.limits.position).collect();
        self.warnings = consistency::check(&self.bodies);
        self.xf = self
            .bodies
            .iter()
            .map(|b| ConstXf::new(&b.placement))
            .collect();
        self.placements = self
            .bodies
            .iter()
            .map(|b| Placement::new(&b.placement))
            .collect();
        let n = self.bodies.len();
        self.has_other_child = vec![false; n];
        for (i, b) in self.bodies.iter().enumerate() {
            if let Some(p) = b.parent.filter(|&p| p + 1 != i) {
                self.has_other_child[p] = true;
            }
        }
        self.only_child_is_next = (0..n)
            .map(|i| i + 1 < n && self.bodies[i + 1].parent == Some(i) && !self.has_other_child[i])
            .collect();
        self.subspace = self
            .bodies
            .iter()
            .map(crate::algorithm::Subspace::of)
            .collect();
        self.central = self
            .bodies
            .iter()
            .map(|b| CentralInertia::of(&b.inertia))
            .collect();
        self.kernel = Kernel::choose(&self);
        self.chunks = crate::derivatives::chunk_plan(&self.bodies);
        self.tree_plan = match self.kernel.second() {
            SecondPass::Tree => crate::derivatives::tree_plan(&self),
            _ => Default::default(),
        };
        self
    }
}
