//! Robot-agnostic rigid-body dynamics of fixed-base manipulators, generic over the scalar.
//!
//! Written once against [`dual::Scalar`], so `f64`, `Dual<f64, N>` and `Dual<Dual<f64, N>, M>`
//! run the same recursive Newton-Euler code; derivatives come out exactly, with no hand-written
//! Jacobians. Layout mirrors Pinocchio: [`spatial`] (6-D algebra), [`model`] (the immutable
//! description and its builders), [`algorithm`] (rnea, crba, forward dynamics) and a
//! reusable workspace [`Data`]; [`Workspace`] is the f64 front end with derivatives.
//!
//! ```
//! use dynamics::{DhLink, DhModelBuilder, Workspace};
//! // A 1-link pendulum: point mass 2 kg at 0.5 m, gravity along -y of the base.
//! let model = DhModelBuilder::standard()
//!     .gravity([0.0, -9.81, 0.0])
//!     .link(DhLink::revolute(0.5, 0.0, 0.0).inertial(2.0, [0.0; 3], [[0.0; 3]; 3]))
//!     .build()
//!     .unwrap();
//! let mut ws = Workspace::new(&model);
//! let tau = ws.inverse_dynamics(&model, &[0.0], &[0.0], &[1.0]).unwrap();
//! // m l^2 qdd + m g l cos(q) = 0.5 + 9.81
//! assert!((tau[0] - (0.5 + 9.81)).abs() < 1e-12);
//! ```

pub mod algorithm;
mod data;
pub mod derivatives;
mod error;
pub mod model;
pub mod scalar;
pub mod spatial;
mod workspace;

pub use data::Data;
pub use derivatives::{CostateHessian, Linearization, SecondOrder, StateSpace, Tensor3};
pub use error::{DynamicsError, ModelError};
pub use model::{
    Actuator, Body, BodySpec, ConsistencyWarning, Coulomb, CoulombMode, DhConvention, DhLink,
    DhModelBuilder, JointKind, JointLimits, Kernel, MAX_URDF_JOINTS, MAX_XML_DEPTH, Model,
    ModelBuilder, UrdfLimits, UrdfWarning, check_xml_depth, from_urdf_file, from_urdf_str,
    from_urdf_str_with,
};
pub use scalar::Real;
pub use workspace::Workspace;
