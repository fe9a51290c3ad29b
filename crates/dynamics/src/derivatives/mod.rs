//! Exact derivatives by dual numbers: the same Newton-Euler recursion runs on `Dual<f64, W>`
//! (first order) and on second-order numbers. No derivative is written by hand.
//!
//! The kernel is the model's (`Model::kernel`, chosen once when it is built): first order by
//! the chain pass (`chain_pass.rs`: `Dual<f64, 12>` over chunks of 6 joints, widths growing
//! along the tree, one-hot joint functions) on every model with a centre of mass per body,
//! else the generic RNEA on `Dual<f64, 12>`; second order by the chain pass on
//! `dual::Taylor2<12, 78>` (`chain_pass2.rs`, up to six revolute joints), the tree passes
//! (`tree_pass2.rs`, any tree) or `Dual<Dual<f64, 6>, 6>` blocks with the Hessian's symmetry.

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
mod tree_pass2;
mod types;

pub(crate) use buffers::DerivativeBuffers;
pub(crate) use chain_pass::{Chunk, chunk_plan};
pub use seed::{FIRST_WIDTH, HYPER_WIDTH, Hyper, Tangent};
pub use tensor::Tensor3;
pub(crate) use tree_pass2::{Plan as TreePlan, plan as tree_plan};
pub use types::{CostateHessian, Linearization, SecondOrder, StateSpace};
