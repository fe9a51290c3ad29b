//! Optimal control with box limits: box-constrained DDP on a discrete-time system
//! `x_{k+1} = f_k(x_k, u_k)` with exact Jacobians ([`Dynamics`]; for a robot arm,
//! [`EulerArm`] on a `dynamics::Model` with its dual-number `F`, `G`), a quadratic tracking
//! cost ([`TrackingCost`], the paper's `Q`, `R`), torque boxes ([`Bounds`]) and the terminal
//! state kept by a penalty or an augmented-Lagrangian equality ([`TerminalMode`]).
//!
//! The backward pass is the discrete Riccati sweep of `crates/sweep/src/discrete.rs` on the
//! linearization about the current trajectory, with the box QP of [`boxqp`] in place of the
//! unconstrained `W⁻¹` solve. [`BoxDdp::kkt`] checks first-order optimality independently.

pub mod boxqp;
mod chol;
mod cost;
mod error;
mod kkt;
mod model;
mod options;
mod reference;
mod robot;
mod solver;

pub use cost::TrackingCost;
pub use error::OcpError;
pub use kkt::Kkt;
pub use model::{Dynamics, Linear};
pub use options::{Bounds, Hessian, Options, TerminalMode};
pub use reference::arm_reference;
pub use robot::EulerArm;
pub use solver::{BoxDdp, Report, Status};
