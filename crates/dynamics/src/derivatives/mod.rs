//! Exact derivatives by dual numbers: the same generic RNEA / CRBA / forward-dynamics code runs
//! on `Dual<f64, W>` (first order) and `Dual<Dual<f64, H>, H>` (second order). No derivative is
//! written by hand.
//!
//! Inputs are seeded in chunks of the dual width, so any number of joints works; for the PUMA-560
//! (n = 6) the first-order pass over `(q, qd)` is a single `Dual<f64, 12>` RNEA, and the
//! second-order tensors come from one pass on the symmetric second-order Taylor number
//! `dual::Taylor2<12, 78>` (`chain_pass2`; revolute z chains of up to six joints) or, for other
//! models, from `Dual<Dual<f64, 6>, 6>` blocks with the Hessian's symmetry.

mod buffers;
mod chain_pass;
mod chain_pass2;
mod costate;
#[cfg(test)]
mod dispatch_tests;
mod first;
mod motor;
mod onehot;
mod second;
mod seed;
mod tensor;
mod types;

pub(crate) use buffers::DerivativeBuffers;
pub use seed::{FIRST_WIDTH, HYPER_WIDTH, Hyper, Tangent};
pub use tensor::Tensor3;
pub use types::{CostateHessian, Linearization, SecondOrder, StateSpace};
