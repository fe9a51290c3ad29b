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
    /// Defaults to true for scalars implemented elsewhere.
    const SKIP_ZEROS: bool = true;

    /// `self * c` with `c` a constant.
    fn mul_f64(self, c: f64) -> Self;

    /// `self * b`, always inlined (for nested duals the operator of the `dual` crate is an
    /// outlined call that copies both 392-byte operands through memory).
    #[inline(always)]
    fn mul_r(self, b: Self) -> Self {
        self * b
    }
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
    #[inline(always)]
    fn mul_f64(mut self, c: f64) -> Self {
        // In place, not `eps.map(..)`: `[T; N]::map` goes through an outlined `try_map` that
        // copies nested duals through memory (7% of the second-order time).
        self.re = self.re.mul_f64(c);
        for e in self.eps.iter_mut() {
            *e = e.mul_f64(c);
        }
        self
    }

    /// The product rule `(a + a' e)(b + b' e) = ab + (a' b + a b') e`, in place.
    #[inline(always)]
    fn mul_r(self, b: Self) -> Self {
        let mut eps = self.eps;
        for (e, r) in eps.iter_mut().zip(b.eps.iter()) {
            *e = e.mul_r(b.re) + self.re.mul_r(*r);
        }
        Dual::new(self.re.mul_r(b.re), eps)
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
