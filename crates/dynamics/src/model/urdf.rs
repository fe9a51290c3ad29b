//! URDF builder (the `urdf-rs` parser): fixed-base trees of revolute, continuous and prismatic
//! joints; fixed joints are merged into their parent body (their inertia moved into its joint
//! frame). Floating, planar and spherical joints are rejected.
//!
//! In URDF a joint's child link frame is the joint frame, so a moving joint's placement in its
//! parent body's joint frame is `bodyM_parentlink * origin`, its axis is given in the joint
//! frame, and the link's inertia `(mass, origin, I)` is moved into the joint frame by the
//! inertial origin. Joint `<dynamics damping friction>` become viscous and symmetric Coulomb
//! friction; `<limit>` becomes position (not for continuous), velocity and effort limits
//! (0 or missing = unlimited). The tool frame is the last link of the tree (in depth-first
//! order), so a trailing fixed `tool` link sets it.
//!
//! # Joint order
//! Depth-first from the root link, each link's child joints in file order, a body numbered when
//! its joint is visited (preorder): `q[i]` belongs to [`Model::joint_names`]`()[i]`. For the
//! Panda: `panda_joint1..7, panda_finger_joint1, panda_finger_joint2`. This is Pinocchio's
//! order for files whose sibling joints are written in name order (Pinocchio takes the tree from
//! urdfdom, which keeps a link's child joints in a map sorted by joint name).
//!
//! # Warnings
//! [`Model::urdf_warnings`] lists what loads but may not be what the file's author meant:
//! a moving body without inertial data ([`UrdfWarning::NoInertial`]: a joint whose bodies have
//! nothing on its axis makes the mass matrix singular), and a `<mimic>` joint, kept as an independent
//! degree of freedom ([`UrdfWarning::MimicJoint`], Pinocchio's default).

use super::{Actuator, BodySpec, Coulomb, JointKind, JointLimits, Model, ModelBuilder};
use crate::error::ModelError;
use crate::spatial::{Inertia, Mat3, Transform, Vec3};
use std::collections::HashMap;

/// Something a URDF file loads with that may not be what its author meant
/// ([`Model::urdf_warnings`]; module docs).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum UrdfWarning {
    /// A link carried by a moving joint has no inertial data (no `<inertial>`, or zero mass
    /// and inertia), nor has any link fixed to it: a massless body.
    NoInertial {
        /// Link name (the body's link, the child of its moving joint).
        link: String,
    },
    /// A joint with `<mimic>`, kept as an independent joint.
    MimicJoint {
        /// Joint name.
        joint: String,
        /// The joint it mimics in the file.
        mimicked: String,
    },
}

impl std::fmt::Display for UrdfWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NoInertial { link } => write!(
                f,
                "link `{link}` has no <inertial> (nor any link fixed to it): a massless body (a joint carrying only massless bodies makes the mass matrix singular)"
            ),
            Self::MimicJoint { joint, mimicked } => write!(
                f,
                "joint `{joint}` mimics `{mimicked}`: kept as an independent joint (the mimic relation is ignored)"
            ),
        }
    }
}

/// Reads and builds a URDF file. Errors name the offending link or joint; a missing file is
/// [`ModelError::MissingFile`].
pub fn from_urdf_file(path: impl AsRef<std::path::Path>) -> Result<Model, ModelError> {
    // The text is read whole: callers facing untrusted files bound its size first.
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| ModelError::MissingFile {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    from_urdf_str(&text)
}

/// The element depth [`UrdfLimits::default`] accepts: a URDF nests about 6 deep
/// (`robot/link/visual/geometry/mesh`), vendor extensions a few more.
pub const MAX_XML_DEPTH: usize = 64;

/// The joint count (fixed joints included) [`UrdfLimits::default`] accepts.
pub const MAX_URDF_JOINTS: usize = 1024;

/// Bounds on a URDF text that keep its parsing and building within a small stack, memory and
/// time ([`from_urdf_str_with`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UrdfLimits {
    /// Deepest element nesting ([`ModelError::XmlTooDeep`]).
    pub max_depth: usize,
    /// Most `<joint>`s of the robot, fixed ones included ([`ModelError::TooManyJoints`]).
    pub max_joints: usize,
}

impl Default for UrdfLimits {
    fn default() -> Self {
        Self {
            max_depth: MAX_XML_DEPTH,
            max_joints: MAX_URDF_JOINTS,
        }
    }
}

/// Builds a model from URDF text within [`UrdfLimits::default`].
pub fn from_urdf_str(text: &str) -> Result<Model, ModelError> {
    from_urdf_str_with(text, &UrdfLimits::default())
}

/// Builds a model from URDF text within `limits`. The parser recurses once per element, so the
/// depth is checked before it sees the text ([`check_xml_depth`]); the joint count before the
/// tree is built.
pub fn from_urdf_str_with(text: &str, limits: &UrdfLimits) -> Result<Model, ModelError> {
    check_xml_depth(text, limits.max_depth)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| ModelError::UrdfParse {
        // The parser's messages can span lines; an error is reported on one.
        message: e
            .to_string()
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" "),
    })?;
    if robot.joints.len() > limits.max_joints {
        return Err(ModelError::TooManyJoints {
            count: robot.joints.len(),
            limit: limits.max_joints,
        });
    }
    build(&robot)
}

/// Rejects XML whose elements nest deeper than `limit`. A conservative scan: comments, CDATA,
/// processing instructions, declarations and quoted attribute values are skipped, and every
/// other `<name` opens an element that `/>` or `</name>` closes. Malformed text that this scan
/// misreads is left to the parser, which reports it.
pub fn check_xml_depth(text: &str, limit: usize) -> Result<(), ModelError> {
    let b = text.as_bytes();
    let (mut i, mut depth, mut line) = (0usize, 0usize, 1usize);
    let skip_to = |from: usize, end: &[u8]| -> usize {
        b[from..]
            .windows(end.len())
            .position(|w| w == end)
            .map_or(b.len(), |p| from + p + end.len())
    };
    while i < b.len() {
        match b[i] {
            b'\n' => {
                line += 1;
                i += 1;
            }
            b'<' => {
                let rest = &b[i..];
                let next = if rest.starts_with(b"<!--") {
                    skip_to(i + 4, b"-->")
                } else if rest.starts_with(b"<![CDATA[") {
                    skip_to(i + 9, b"]]>")
                } else if rest.starts_with(b"<?") {
                    skip_to(i + 2, b"?>")
                } else if rest.starts_with(b"<!") {
                    skip_to(i + 2, b">")
                } else if rest.starts_with(b"</") {
                    depth = depth.saturating_sub(1);
                    skip_to(i + 2, b">")
                } else {
                    // An opening tag: scan to its `>`, skipping quoted attribute values.
                    let mut j = i + 1;
                    let mut quote = None;
                    while j < b.len() {
                        match (quote, b[j]) {
                            (None, q @ (b'"' | b'\'')) => quote = Some(q),
                            (Some(q), c) if c == q => quote = None,
                            (None, b'>') => break,
                            _ => {}
                        }
                        j += 1;
                    }
                    let self_closing = j > i + 1 && j < b.len() && b[j - 1] == b'/';
                    if !self_closing {
                        depth += 1;
                        if depth > limit {
                            return Err(ModelError::XmlTooDeep { limit, line });
                        }
                    }
                    j + 1
                };
                // Lines inside the skipped span still count.
                line += b[i..next.min(b.len())]
                    .iter()
                    .filter(|&&c| c == b'\n')
                    .count();
                i = next;
            }
            _ => i += 1,
        }
    }
    Ok(())
}

fn pose(p: &urdf_rs::Pose) -> Transform<f64> {
    Transform::from_rpy_xyz(p.rpy.0, p.xyz.0)
}

fn finite_pose(p: &urdf_rs::Pose) -> bool {
    p.rpy.0.iter().chain(p.xyz.0.iter()).all(|v| v.is_finite())
}

/// The link's inertia in its own frame (validated raw first).
fn link_inertia(l: &urdf_rs::Link) -> Result<Inertia<f64>, ModelError> {
    let i = &l.inertial.inertia;
    let tensor = [
        [i.ixx, i.ixy, i.ixz],
        [i.ixy, i.iyy, i.iyz],
        [i.ixz, i.iyz, i.izz],
    ];
    let origin = &l.inertial.origin;
    if !finite_pose(origin) {
        return Err(ModelError::NonFinite {
            link: l.name.clone(),
            field: "inertial.origin",
        });
    }
    super::builder::validate_inertial(&l.name, l.inertial.mass.value, &origin.xyz.0, &tensor)?;
    let t = pose(origin);
    let local = Inertia::from_com(l.inertial.mass.value, Vec3::zeros(), Mat3(tensor));
    Ok(t.act_inertia(&local))
}

fn build(robot: &urdf_rs::Robot) -> Result<Model, ModelError> {
    if robot.links.is_empty() {
        return Err(ModelError::NoLinks);
    }
    let mut links: HashMap<&str, &urdf_rs::Link> = HashMap::new();
    for l in &robot.links {
        if links.insert(l.name.as_str(), l).is_some() {
            return Err(ModelError::DuplicateLink {
                link: l.name.clone(),
            });
        }
    }
    let mut parent_joint: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
    for j in &robot.joints {
        match j.joint_type {
            urdf_rs::JointType::Floating
            | urdf_rs::JointType::Planar
            | urdf_rs::JointType::Spherical => {
                return Err(ModelError::UnsupportedJoint {
                    joint: j.name.clone(),
                    kind: format!("{:?}", j.joint_type).to_lowercase(),
                });
            }
            _ => {}
        }
        for (role, link) in [("parent", &j.parent.link), ("child", &j.child.link)] {
            if !links.contains_key(link.as_str()) {
                return Err(ModelError::UndefinedLink {
                    joint: j.name.clone(),
                    role,
                    link: link.clone(),
                });
            }
        }
        if let Some(first) = parent_joint.insert(j.child.link.as_str(), j) {
            return Err(ModelError::TwoParents {
                link: j.child.link.clone(),
                first: first.name.clone(),
                second: j.name.clone(),
            });
        }
        if !finite_pose(&j.origin) {
            return Err(ModelError::JointNonFinite {
                joint: j.name.clone(),
                field: "origin",
            });
        }
    }
    // Validate every link's inertia up front (also those merged or fixed to the base).
    let mut inertias: HashMap<&str, Inertia<f64>> = HashMap::new();
    for l in &robot.links {
        inertias.insert(l.name.as_str(), link_inertia(l)?);
    }
    let roots: Vec<&urdf_rs::Link> = robot
        .links
        .iter()
        .filter(|l| !parent_joint.contains_key(l.name.as_str()))
        .collect();
    let root = match roots.as_slice() {
        // Every link has a parent: the links are non-empty (checked above) and on cycles.
        [] => {
            return Err(ModelError::KinematicLoop {
                link: robot.links[0].name.clone(),
            });
        }
        [r] => *r,
        [_, second, ..] => {
            return Err(ModelError::InvalidParameter {
                link: second.name.clone(),
                field: "parent",
                reason: "a second root link: the tree is not connected".into(),
            });
        }
    };
    // Depth-first walk in Pinocchio's order: a joint's body gets its index when the joint is
    // visited (preorder), and a link's child joints are visited in file order, so siblings and
    // their subtrees come out in the order they are written. Each pending joint carries the
    // moving body its parent link is attached to (None = base) and the parent link's frame in
    // that body's joint frame (`body_m_link`).
    struct Pending {
        spec: BodySpec,
        inertia: Inertia<f64>,
    }
    let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
    for j in &robot.joints {
        children.entry(j.parent.link.as_str()).or_default().push(j);
    }
    let child_joints = |link: &str| children.get(link).map(Vec::as_slice).unwrap_or(&[]);
    let mut bodies: Vec<Pending> = Vec::new();
    let mut warnings: Vec<UrdfWarning> = Vec::new();
    let mut reached: std::collections::HashSet<&str> = [root.name.as_str()].into();
    let mut last: (Option<usize>, Transform<f64>) = (None, Transform::identity());
    // A stack of joints still to visit; pushed in reverse so the first child pops first.
    let mut stack: Vec<(&urdf_rs::Joint, Option<usize>, Transform<f64>)> = child_joints(&root.name)
        .iter()
        .rev()
        .map(|j| (*j, None, Transform::identity()))
        .collect();
    while let Some((j, body, body_m_link)) = stack.pop() {
        let child = j.child.link.as_str();
        reached.insert(child);
        let placement = body_m_link * pose(&j.origin);
        let kind = match j.joint_type {
            urdf_rs::JointType::Fixed => None,
            urdf_rs::JointType::Prismatic => Some(JointKind::Prismatic),
            _ => Some(JointKind::Revolute),
        };
        // The child link's body and its frame in that body's joint frame.
        let (child_body, body_m_child) = match kind {
            None => {
                if let Some(b) = body {
                    bodies[b].inertia += placement.act_inertia(&inertias[child]);
                }
                (body, placement)
            }
            Some(kind) => {
                if let Some(mimic) = &j.mimic {
                    warnings.push(UrdfWarning::MimicJoint {
                        joint: j.name.clone(),
                        mimicked: mimic.joint.clone(),
                    });
                }
                let lim = &j.limit;
                let continuous = matches!(j.joint_type, urdf_rs::JointType::Continuous);
                let unlimited = |v: f64| if v > 0.0 { v } else { f64::INFINITY };
                let limits = JointLimits {
                    position: if continuous {
                        [f64::NEG_INFINITY, f64::INFINITY]
                    } else {
                        [lim.lower, lim.upper]
                    },
                    velocity: unlimited(lim.velocity),
                    torque: unlimited(lim.effort),
                };
                let actuator = match &j.dynamics {
                    Some(d) => Actuator {
                        armature: 0.0,
                        viscous: d.damping,
                        coulomb: Coulomb::symmetric(d.friction),
                    },
                    None => Actuator::default(),
                };
                let mut spec = BodySpec::new(child);
                spec.joint_name = j.name.clone();
                spec.parent = body.map(|b| bodies[b].spec.name.clone());
                spec.kind = kind;
                spec.axis = j.axis.xyz.0;
                spec.placement = placement;
                spec.actuator = actuator;
                spec.limits = limits;
                bodies.push(Pending {
                    spec,
                    inertia: inertias[child],
                });
                (Some(bodies.len() - 1), Transform::identity())
            }
        };
        last = (child_body, body_m_child);
        for c in child_joints(child).iter().rev() {
            stack.push((*c, child_body, body_m_child));
        }
    }
    // Links with one parent each, one root, yet not reached from it: they lie on a cycle.
    if let Some(stray) = robot
        .links
        .iter()
        .find(|l| !reached.contains(l.name.as_str()))
    {
        return Err(ModelError::KinematicLoop {
            link: stray.name.clone(),
        });
    }
    if bodies.is_empty() {
        return Err(ModelError::Empty);
    }
    // A moving body whose link, and every link fixed to it, has no inertial data is massless;
    // massless frame links fixed to a massive one (a flange, a tool point) are not reported.
    for p in &bodies {
        let i = &p.inertia;
        if i.mass == 0.0 && i.rot_origin.0.iter().flatten().all(|v| *v == 0.0) {
            warnings.push(UrdfWarning::NoInertial {
                link: p.spec.name.clone(),
            });
        }
    }
    let mut builder = ModelBuilder::new();
    for p in &bodies {
        let mut spec = p.spec.clone();
        spec.mass = p.inertia.mass;
        spec.com = p.inertia.com().0;
        spec.inertia = p.inertia.rot_com().0;
        builder = builder.body(spec);
    }
    let (tool_body, tool) = match last {
        (Some(b), t) => (b, t),
        (None, _) => (bodies.len() - 1, Transform::identity()),
    };
    let mut model = builder
        .tool(bodies[tool_body].spec.name.clone(), tool)
        .build()?;
    model.urdf_warnings = warnings;
    Ok(model)
}
