//! The algorithms, generic over the scalar: kinematics, inverse dynamics (RNEA), mass matrix
//! (CRBA), forward dynamics (CRBA + Cholesky), energies; Pinocchio's ladder [`rnea`] ->
//! [`rnea_derivatives`] -> [`rnea_second_order_derivatives`] (`ladder.rs`), whose derivative
//! passes by dual numbers live in [`crate::derivatives`].
//!
//! Called with `f64`, the generic entry points run f64 kernels (`*_f64.rs`, `local.rs`): the
//! placement and joint rotation folded into one rotation per body, computed once per call,
//! and the joint subspace spelled out for joints about z; the mass matrix of a revolute-z
//! chain with signed-permutation placements (DH arms) by the structured, two-lane kernel
//! `crba_chain.rs`, and its inverse dynamics by `rnea_chain.rs`. The articulated-body algorithm
//! ([`aba()`], f64) is the O(n) alternative for forward dynamics; for the 6-joint PUMA it
//! measured 9.3k instructions against 8.7k for CRBA + Cholesky, so [`forward_dynamics`] keeps
//! the CRBA route.

mod aba;
mod articulated;
mod cholesky;
mod crba;
mod crba_chain;
mod crba_f64;
mod energy;
mod forward;
mod joint;
mod kinematics;
mod ladder;
mod local;
pub(crate) mod output_screen;
mod pair;
mod quad;
mod rnea;
mod rnea_chain;
mod rnea_f64;
pub(crate) mod rnea_points;
mod rnea_tree;
mod rz_perm;
mod sincos;
mod subspace_f64;

pub use cholesky::{cholesky_in_place, cholesky_solve_in_place, cholesky_solve_rows_in_place};
pub use crba::crba;
pub use energy::{kinetic_energy, potential_energy};
pub use forward::{aba, forward_dynamics, forward_dynamics_crba};
pub use kinematics::{forward_kinematics, joint_transform, motion_subspace};
pub use ladder::{rnea_derivatives, rnea_second_order_derivatives};
pub use rnea::{coriolis, gravity_torques, nonlinear_effects, rnea};

pub(crate) use articulated::ArtInertia;
pub(crate) use crba::crba_with;
pub(crate) use crba_chain::{MAX_CHAIN, detect_rev_z_perm_chain, is_rev_z_perm_chain};
pub(crate) use crba_f64::mass_matrix_f64;
pub(crate) use forward::forward_unchecked;
pub(crate) use joint::JointXf;
pub(crate) use local::LocalXf;
pub(crate) use rnea::{coulomb_torque, rnea_with};
pub(crate) use rnea_chain::rnea_chain_dispatched;
pub(crate) use rnea_tree::rnea_tree;
pub(crate) use subspace_f64::Subspace;
