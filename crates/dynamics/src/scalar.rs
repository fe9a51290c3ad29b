//! The scalar trait of the algorithms: [`dual::Scalar`] plus multiplication by an `f64`
//! constant (model parameters), which costs `1 + N` products on a `Dual<f64, N>` instead of
//! the `1 + 2N` of a dual-by-dual product. Also unambiguous conversions (`dual::Scalar`'s
//! `from_f64`/`to_f64` names clash with `num_traits`' `FromPrimitive`/`ToPrimitive`).

use dual::{Dual, Scalar};

/// A [`Scalar`] that can be scaled by an `f64` constant cheaply. Implemented for `f64`, `f32`
/// and every (nested) `Dual<T, N>` with `T: Real`.
pub trait Real: Scalar {
    /// Whether skipping a product by an exactly-zero constant pays: true for dual numbers
    /// (a product costs `N + 1` multiplications), false for `f64`/`f32` (a branch costs more).
    const SKIP_ZEROS: bool;

    /// `self * c` with `c` a constant.
    fn mul_f64(self, c: f64) -> Self;
}

impl Real for f64 {
    const SKIP_ZEROS: bool = false;
    #[inline(always)]
    fn mul_f64(self, c: f64) -> Self {
        <f64 as core::ops::Mul>::mul(self, c)
    }
}

impl Real for f32 {
    const SKIP_ZEROS: bool = false;
    #[inline(always)]
    fn mul_f64(self, c: f64) -> Self {
        <f32 as core::ops::Mul>::mul(self, c as f32)
    }
}

impl<T: Real, const N: usize> Real for Dual<T, N> {
    const SKIP_ZEROS: bool = true;
    #[inline(always)]
    fn mul_f64(self, c: f64) -> Self {
        Dual::new(self.re.mul_f64(c), self.eps.map(|e| e.mul_f64(c)))
    }
}

/// An `f64` constant as scalar `S` (zero derivative parts).
#[inline(always)]
pub(crate) fn cst<S: Scalar>(x: f64) -> S {
    <S as Scalar>::from_f64(x)
}

/// The innermost real part of `x`.
#[inline(always)]
pub(crate) fn re<S: Scalar>(x: S) -> f64 {
    <S as Scalar>::to_f64(x)
}
