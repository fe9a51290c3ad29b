//! Unambiguous conversions for [`dual::Scalar`] (its `from_f64`/`to_f64` names clash with
//! `num_traits`' `FromPrimitive`/`ToPrimitive`).

use dual::Scalar;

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
