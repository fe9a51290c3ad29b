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
//! non-differentiable points), `num` (other `num_traits`), `scalar` ([`Scalar`]),
//! `derivatives` ([`derivative`], [`gradient`], [`jacobian`], [`hessian`]), `taylor2`
//! ([`Taylor2`]: value, gradient and packed symmetric Hessian, for one-pass Hessians), `nalgebra_impl`
//! (feature `nalgebra`: simba's `ComplexField` and `RealField`, recursively, so nalgebra
//! decompositions run on nested duals).
//!
//! # Example
//!
//! ```
//! use dual::{Dual, Scalar};
//!
//! // Written once, generic over the scalar type.
//! fn energy<S: Scalar>([q, qd]: [S; 2]) -> S {
//!     S::from_real(0.5) * qd * qd + S::from_real(9.81) * (S::one() - q.cos())
//! }
//!
//! // value and gradient: one pass with Dual<f64, 2>
//! let (e, g) = dual::gradient(energy, [0.3, 1.5]);
//! assert!((g[0] - 9.81 * 0.3f64.sin()).abs() < 1e-15 && g[1] == 1.5);
//!
//! // Hessian: one pass with the hyper-dual Dual<Dual<f64, 2>, 2>
//! let (_, _, h) = dual::hessian(energy, [0.3, 1.5]);
//! assert!((h[0][0] - 9.81 * 0.3f64.cos()).abs() < 1e-15 && h[1][1] == 1.0 && h[0][1] == 0.0);
//!
//! // or by hand: seed, evaluate, read eps
//! let x = Dual::<f64, 1>::variable(2.0, 0);
//! assert_eq!((x * x * x).eps[0], 12.0);
//! # let _ = e;
//! ```
//!
//! # Non-differentiable points and domain boundaries
//!
//! Values always equal `T`'s function of the value, so NaN appears exactly where the real
//! function gives NaN (e.g. `sqrt(-1)`, `ln(-1)`, `asin(2)`), and the derivative parts are then
//! NaN as well. At the points listed below the derivative is a documented convention:
//!
//! | function | point | derivative used |
//! | --- | --- | --- |
//! | `abs` | `x = 0` | `0` (midpoint of the subgradient `[-1, 1]`) |
//! | `signum`, `floor`, `ceil`, `round`, `trunc` | everywhere (incl. jumps) | `0` |
//! | `fract` | everywhere (incl. jumps) | `1` |
//! | `min`, `max` | tie `x = y` | that of `self` (the first argument) |
//! | `abs_sub` | `x = y` | `0` |
//! | `sqrt`, `cbrt` | `x = 0` | `+∞` (a seeded direction gets `±∞`, an unseeded one `0·∞ = NaN`) |
//! | `asin`, `acos` | `x = ±1` | `±∞` (same caveat) |
//! | `acosh` | `x = 1` | `+∞` |
//! | `atanh` | `x = ±1` | `+∞` (value `±∞`) |
//! | `ln`, `log2`, `log10`, `log` | `x = 0` | `+∞` (value `-∞`) |
//! | `ln_1p` | `x = -1` | `+∞` |
//! | `powi(0)` | any `x`, incl. 0 | `0` (constant 1) |
//! | `powf(x, n)` | constant `n`: `n = 0` | `0`; `x = 0, n > 1` gives `0`, `0 < n < 1` gives `+∞` |
//! | `powf(x, n)` | dual `n`, `x = 0` | `∂/∂n = 0` (the limit `x^n ln x → 0` for `n > 0`) |
//! | `hypot` | `(0, 0)` | NaN (`0/0`): the Euclidean norm has no derivative at the origin |
//! | `atan2` | `(0, 0)` | NaN (`0/0`) |
//! | `recip`, `/` | `x = 0` | non-finite |
//! | `%` | `a/b` an integer (jump) | one-sided: `a' - trunc(a/b) b'` |
//!
//! `Zero::is_zero` tests the value only (a dual number with zero value has no inverse), so
//! generic pivot checks such as nalgebra's LU treat value-singular matrices as singular;
//! `==` compares value and derivatives, `<`/`>` compare values.
//!
//! The predicates (`is_nan`, `is_finite`, `is_sign_positive`, `classify`, ...) and
//! `integer_decode` look at the value only.

mod derivatives;
mod dual;
mod float;
#[cfg(feature = "nalgebra")]
mod nalgebra_impl;
mod num;
mod ops;
mod scalar;
mod taylor2;

pub use derivatives::{
    derivative, gradient, hessian, hyper_variables, jacobian, second_derivative, variables,
};
pub use dual::Dual;
pub use scalar::Scalar;
pub use taylor2::{Taylor2, tri};
