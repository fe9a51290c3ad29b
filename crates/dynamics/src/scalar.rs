//! The scalar trait of the algorithms: [`dual::Scalar`] plus multiplication by an `f64`
//! constant (model parameters), which costs `1 + N` products on a `Dual<f64, N>` instead of
//! the `1 + 2N` of a dual-by-dual product. Also unambiguous conversions (`dual::Scalar`'s
//! `from_f64`/`to_f64` names clash with `num_traits`' `FromPrimitive`/`ToPrimitive`).

use dual::{Dual, Scalar};

/// A [`Scalar`] that can be scaled by an `f64` constant cheaply. Implemented for `f64`, `f32`
/// and every (nested) `Dual<T, N>` with `T: Real`.
pub trait Real: Scalar {
    /// `self * c` with `c` a constant.
    fn mul_f64(self, c: f64) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn mul_f64(self, c: f64) -> Self {
        <f64 as core::ops::Mul>::mul(self, c)
    }
}

impl Real for f32 {
    #[inline(always)]
    fn mul_f64(self, c: f64) -> Self {
        <f32 as core::ops::Mul>::mul(self, c as f32)
    }
}

impl<T: Real, const N: usize> Real for Dual<T, N> {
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
