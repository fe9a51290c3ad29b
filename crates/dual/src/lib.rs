//! Forward-mode dual numbers for exact derivatives.
//!
//! A dual number `a + Σ b_i ε_i` with `ε_i ε_j = 0` carries a value and `N` directional derivatives
//! through any computation: `f(a + b ε) = f(a) + f'(a) b ε`. Nesting (`Dual<Dual<f64, N>, M>`)
//! gives hyper-dual numbers and exact second derivatives.
//!
//! Generic numeric code is written once against [`Scalar`], which `f32`, `f64` and every
//! `Dual<T, N>` with `T: Scalar` implement.
//!
//! Modules: `dual` (type, constructors, chain rule), `ops` (operators), `float`
//! (`num_traits::Float`: elementary functions and their derivatives, with the conventions at
//! non-differentiable points), `num` (other `num_traits`), `scalar` ([`Scalar`]), `derivatives` ([`derivative`], [`gradient`],
//! [`jacobian`], [`hessian`]), `nalgebra_impl` (feature `nalgebra`: simba's `ComplexField` and
//! `RealField`, recursively, so nalgebra decompositions run on nested duals).

mod derivatives;
mod dual;
mod float;
#[cfg(feature = "nalgebra")]
mod nalgebra_impl;
mod num;
mod ops;
mod scalar;

pub use derivatives::{
    derivative, gradient, hessian, hyper_variables, jacobian, second_derivative, variables,
};
pub use dual::Dual;
pub use scalar::Scalar;
