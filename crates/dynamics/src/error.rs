//! Typed errors: [`ModelError`] from builders and variants, [`DynamicsError`] from algorithms.

use crate::scalar::re;
use thiserror::Error;

/// An invalid model description. Every variant names the offending link or joint.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// The model has no moving joint.
    #[error("the model has no movable joints")]
    Empty,
    /// A negative mass.
    #[error("link `{link}`: negative mass {mass}")]
    NegativeMass {
        /// Link name.
        link: String,
        /// The mass.
        mass: f64,
    },
    /// An inertia tensor that is not symmetric.
    #[error("link `{link}`: inertia tensor is not symmetric (max asymmetry {asymmetry:e})")]
    NonSymmetricInertia {
        /// Link name.
        link: String,
        /// Largest `|I_ij - I_ji|`.
        asymmetry: f64,
    },
    /// An inertia tensor with a negative eigenvalue.
    #[error("link `{link}`: inertia tensor is indefinite (smallest eigenvalue {min_eigenvalue:e})")]
    IndefiniteInertia {
        /// Link name.
        link: String,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// A NaN or infinite parameter.
    #[error("link `{link}`: non-finite value in `{field}`")]
    NonFinite {
        /// Link (or joint) name.
        link: String,
        /// Which parameter.
        field: &'static str,
    },
    /// A parameter outside its admissible range (negative friction, inverted limits, ...).
    #[error("link `{link}`: invalid `{field}`: {reason}")]
    InvalidParameter {
        /// Link (or joint) name.
        link: String,
        /// Which parameter.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// A joint axis of zero length.
    #[error("joint `{joint}`: zero-length axis")]
    ZeroAxis {
        /// Joint name.
        joint: String,
    },
    /// A NaN or infinite parameter of a joint (its axis, placement, actuator or limits).
    #[error("joint `{joint}`: non-finite value in `{field}`")]
    JointNonFinite {
        /// Joint name.
        joint: String,
        /// Which parameter.
        field: &'static str,
    },
    /// A joint parameter outside its admissible range (negative friction, inverted limits, ...).
    #[error("joint `{joint}`: invalid `{field}`: {reason}")]
    InvalidJointParameter {
        /// Joint name.
        joint: String,
        /// Which parameter.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// A link whose parent does not exist.
    #[error("link `{link}`: unknown parent link `{parent}`")]
    UnknownParent {
        /// Link name.
        link: String,
        /// The missing parent's name.
        parent: String,
    },
    /// Two links with the same name.
    #[error("duplicate link name `{link}`")]
    DuplicateLink {
        /// Link name.
        link: String,
    },
    /// A URDF joint naming a parent or child link the file does not define.
    #[error("joint `{joint}`: {role} link `{link}` is not defined")]
    UndefinedLink {
        /// Joint name.
        joint: String,
        /// `parent` or `child`.
        role: &'static str,
        /// The missing link's name.
        link: String,
    },
    /// A URDF link that is the child of two joints (a tree gives each link one parent).
    #[error("link `{link}` is the child of two joints, `{first}` and `{second}`")]
    TwoParents {
        /// Link name.
        link: String,
        /// The first joint naming it as its child.
        first: String,
        /// The second.
        second: String,
    },
    /// A URDF file without any `<link>`.
    #[error("the robot has no links")]
    NoLinks,
    /// The parent relation has a cycle (every link on it has a parent).
    #[error("kinematic loop through link `{link}`")]
    KinematicLoop {
        /// A link on the loop.
        link: String,
    },
    /// A joint type the fixed-base tree cannot represent (floating, planar).
    #[error("joint `{joint}`: unsupported joint type `{kind}`")]
    UnsupportedJoint {
        /// Joint name.
        joint: String,
        /// Its type.
        kind: String,
    },
    /// The model file does not exist or cannot be read.
    #[error("cannot read model file `{path}`: {message}")]
    MissingFile {
        /// Path.
        path: String,
        /// The I/O error.
        message: String,
    },
    /// The URDF text could not be parsed.
    #[error("URDF parse error: {message}")]
    UrdfParse {
        /// The parser's message.
        message: String,
    },
    /// A URDF with more joints than the caller allows (`UrdfLimits::max_joints`).
    #[error("the robot has {count} joints (fixed ones included), more than the limit of {limit}")]
    TooManyJoints {
        /// Joints in the file.
        count: usize,
        /// The limit.
        limit: usize,
    },
    /// The URDF text nests elements deeper than the parser is allowed to recurse (it recurses
    /// once per element, so the depth is checked before it sees the text).
    #[error("URDF elements nest deeper than {limit} levels (line {line}); a URDF needs about 6")]
    XmlTooDeep {
        /// The depth limit.
        limit: usize,
        /// 1-based line of the element that exceeds it.
        line: usize,
    },
}

/// A failure of a dynamics algorithm.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DynamicsError {
    /// An input slice or buffer of the wrong length.
    #[error("`{what}` has length {got}, expected {expected}")]
    Dimension {
        /// Which argument.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// A NaN or infinite input.
    #[error("`{what}[{index}]` is not finite")]
    NonFiniteInput {
        /// Which argument.
        what: &'static str,
        /// The component.
        index: usize,
    },
    /// The mass matrix is singular or not positive definite: the Cholesky (or articulated
    /// inertia) pivot of joint `pivot` (0-based index; the message counts from 1) is `value`.
    #[error(
        "mass matrix is not positive definite: pivot {value:e} at joint {} (counting from 1)",
        pivot + 1
    )]
    SingularMassMatrix {
        /// 0-based index of the joint whose pivot failed.
        pivot: usize,
        /// Its value.
        value: f64,
    },
    /// A NaN or infinite result (overflow).
    #[error("non-finite result in `{what}`")]
    NonFiniteOutput {
        /// Which output.
        what: &'static str,
    },
    /// The workspace was made for a model with a different number of joints.
    #[error("workspace built for {workspace} joints, model has {model}")]
    ModelMismatch {
        /// Workspace dof.
        workspace: usize,
        /// Model dof.
        model: usize,
    },
    /// A call on many states (`Workspace::inverse_dynamics_rows`) failed at one of them: the
    /// first (0-based row) and its error.
    #[error("point {point}: {error}")]
    AtPoint {
        /// The row of the state.
        point: usize,
        /// What failed there.
        error: Box<DynamicsError>,
    },
}

/// The joint-space state of one call, `q`, `qd` and a third vector (`qdd` or `tau`, named by
/// `third_name`), each of length `n` with finite real parts: the checks every public algorithm
/// starts with.
pub(crate) fn check_state<S: dual::Scalar>(
    n: usize,
    q: &[S],
    qd: &[S],
    third_name: &'static str,
    third: &[S],
) -> Result<(), DynamicsError> {
    check_input("q", q, n)?;
    check_input("qd", qd, n)?;
    check_input(third_name, third, n)
}

/// Checks a slice length and finiteness of real parts.
pub(crate) fn check_input<S: dual::Scalar>(
    what: &'static str,
    x: &[S],
    n: usize,
) -> Result<(), DynamicsError> {
    if x.len() != n {
        return Err(DynamicsError::Dimension {
            what,
            expected: n,
            got: x.len(),
        });
    }
    // Branch-free screen first: `v * 0` is `+-0` for finite `v` and NaN otherwise, so the sum
    // is zero exactly when every real part is finite; the index is searched only on failure.
    let screen: f64 = x.iter().map(|v| re(*v) * 0.0).sum();
    if screen == 0.0 {
        return Ok(());
    }
    let index = x.iter().position(|v| !re(*v).is_finite()).unwrap_or(0);
    Err(DynamicsError::NonFiniteInput { what, index })
}
