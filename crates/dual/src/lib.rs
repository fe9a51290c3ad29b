//! Forward-mode dual numbers for exact derivatives.
//!
//! A dual number `a + Σ b_i ε_i` with `ε_i ε_j = 0` carries a value and `N` directional derivatives
//! through any computation: `f(a + b ε) = f(a) + f'(a) b ε`. Nesting (`Dual<Dual<f64, N>, M>`)
//! gives hyper-dual numbers and exact second derivatives.
//!
//! Generic numeric code is written once against [`Scalar`], which `f32`, `f64` and every
//! `Dual<T, N>` with `T: Scalar` implement.

mod scalar;

pub use scalar::Scalar;
