//! The algorithms, generic over the scalar: kinematics, inverse dynamics (RNEA), mass matrix
//! (CRBA), forward dynamics (CRBA + Cholesky), energies. f64 derivatives by dual numbers live
//! in [`crate::derivatives`].

mod cholesky;
mod crba;
mod energy;
mod forward;
mod joint;
mod kinematics;
mod rnea;

pub use cholesky::{cholesky_in_place, cholesky_solve_in_place};
pub use crba::crba;
pub use energy::{kinetic_energy, potential_energy};
pub use forward::forward_dynamics;
pub use kinematics::{forward_kinematics, joint_transform, motion_subspace};
pub use rnea::{coriolis, gravity_torques, nonlinear_effects, rnea};

pub(crate) use crba::crba_with;
pub(crate) use forward::forward_unchecked;
pub(crate) use joint::JointXf;
pub(crate) use rnea::rnea_with;
