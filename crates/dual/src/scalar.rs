//! The narrow scalar trait that generic numeric code (the dynamics crate) is written against.

use core::fmt::Debug;
use core::iter::{Product, Sum};
use num_traits::{Float, FloatConst, FromPrimitive, NumAssign, Signed};

/// A real scalar: `f32`, `f64`, or a (possibly nested) dual number over one of them.
///
/// Everything generic code needs and nothing more: the arithmetic and elementary functions of
/// [`Float`], the constants of [`FloatConst`], conversion from `f64` constants, and the value of
/// the innermost real part (for branching, error checks and output).
pub trait Scalar:
    Float
    + FloatConst
    + FromPrimitive
    + Signed
    + NumAssign
    + Sum
    + Product
    + Debug
    + Copy
    + Send
    + Sync
    + 'static
{
    /// Converts an `f64` constant (a model parameter) into this scalar, with zero derivatives.
    fn from_f64(value: f64) -> Self;

    /// The value of the innermost real part, as `f64` (derivative parts are dropped).
    fn to_f64(self) -> f64;

    /// Same as [`Scalar::from_f64`], under a name that does not clash with
    /// [`FromPrimitive::from_f64`] (a supertrait, so `S::from_f64(x)` is ambiguous in generic
    /// code; write `S::from_real(x)` or `<S as Scalar>::from_f64(x)`).
    #[inline]
    fn from_real(value: f64) -> Self {
        <Self as Scalar>::from_f64(value)
    }
}

impl Scalar for f64 {
    #[inline]
    fn from_f64(value: f64) -> Self {
        value
    }
    #[inline]
    fn to_f64(self) -> f64 {
        self
    }
}

impl Scalar for f32 {
    #[inline]
    fn from_f64(value: f64) -> Self {
        value as f32
    }
    #[inline]
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
}

impl<T: Scalar, const N: usize> Scalar for crate::Dual<T, N> {
    /// A constant dual (zero derivatives at every nesting level).
    #[inline]
    fn from_f64(value: f64) -> Self {
        crate::Dual::constant(<T as Scalar>::from_f64(value))
    }
    /// The innermost real part.
    #[inline]
    fn to_f64(self) -> f64 {
        self.re.to_f64()
    }
}
