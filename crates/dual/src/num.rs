//! The `num_traits` traits other than `Float`: `Zero`, `One`, `Num`, `ToPrimitive`, `NumCast`,
//! `FromPrimitive`, `Signed`, `FloatConst`. Each holds whenever `T` provides what it needs, so
//! they hold recursively for nested duals. Conversions act on the value; derivatives of a
//! converted constant are zero.

use crate::Dual;
use num_traits::{Float, FloatConst, FromPrimitive, Num, NumCast, One, Signed, ToPrimitive, Zero};

impl<T: Copy + Num, const N: usize> Zero for Dual<T, N> {
    #[inline]
    fn zero() -> Self {
        Dual::constant(T::zero())
    }
    /// True when the **value** is zero (recursively: the innermost real part).
    ///
    /// A dual number with zero value is a zero divisor — it has no inverse whatever its
    /// derivative parts — and that is what generic code means by this test: nalgebra's LU, QR
    /// and triangular solves skip or reject "zero" pivots, so a matrix whose value part is
    /// singular is reported singular instead of producing silent infinities. Use `==` (which
    /// compares the derivatives too) or [`Dual::is_constant`] to test the derivative parts.
    #[inline]
    fn is_zero(&self) -> bool {
        self.re.is_zero()
    }
}

impl<T: Copy + Num, const N: usize> One for Dual<T, N> {
    #[inline]
    fn one() -> Self {
        Dual::constant(T::one())
    }
}

impl<T: Float, const N: usize> Num for Dual<T, N> {
    type FromStrRadixErr = T::FromStrRadixErr;
    /// Parses the value; derivatives are zero.
    #[inline]
    fn from_str_radix(str: &str, radix: u32) -> Result<Self, Self::FromStrRadixErr> {
        T::from_str_radix(str, radix).map(Dual::constant)
    }
}

impl<T: ToPrimitive, const N: usize> ToPrimitive for Dual<T, N> {
    #[inline]
    fn to_i64(&self) -> Option<i64> {
        self.re.to_i64()
    }
    #[inline]
    fn to_u64(&self) -> Option<u64> {
        self.re.to_u64()
    }
    #[inline]
    fn to_i128(&self) -> Option<i128> {
        self.re.to_i128()
    }
    #[inline]
    fn to_u128(&self) -> Option<u128> {
        self.re.to_u128()
    }
    #[inline]
    fn to_f32(&self) -> Option<f32> {
        self.re.to_f32()
    }
    #[inline]
    fn to_f64(&self) -> Option<f64> {
        self.re.to_f64()
    }
}

impl<T: NumCast + Copy + Zero, const N: usize> NumCast for Dual<T, N> {
    #[inline]
    fn from<P: ToPrimitive>(n: P) -> Option<Self> {
        T::from(n).map(Dual::constant)
    }
}

impl<T: FromPrimitive + Copy + Zero, const N: usize> FromPrimitive for Dual<T, N> {
    #[inline]
    fn from_i64(n: i64) -> Option<Self> {
        T::from_i64(n).map(Dual::constant)
    }
    #[inline]
    fn from_u64(n: u64) -> Option<Self> {
        T::from_u64(n).map(Dual::constant)
    }
    #[inline]
    fn from_i128(n: i128) -> Option<Self> {
        T::from_i128(n).map(Dual::constant)
    }
    #[inline]
    fn from_u128(n: u128) -> Option<Self> {
        T::from_u128(n).map(Dual::constant)
    }
    #[inline]
    fn from_f32(n: f32) -> Option<Self> {
        T::from_f32(n).map(Dual::constant)
    }
    #[inline]
    fn from_f64(n: f64) -> Option<Self> {
        T::from_f64(n).map(Dual::constant)
    }
}

impl<T: Float, const N: usize> Signed for Dual<T, N> {
    /// See [`Float::abs`] on `Dual` (derivative `sign(x)`, `0` at `x = 0`).
    #[inline]
    fn abs(&self) -> Self {
        Float::abs(*self)
    }
    /// `max(x - y, 0)`; at `x = y` the result is the constant `0` (derivative 0).
    #[inline]
    fn abs_sub(&self, other: &Self) -> Self {
        if self.re > other.re {
            *self - *other
        } else {
            Self::zero()
        }
    }
    /// `T`'s signum of the value (`±1`, or NaN), zero derivative.
    #[inline]
    fn signum(&self) -> Self {
        Float::signum(*self)
    }
    #[inline]
    fn is_positive(&self) -> bool {
        self.re.is_sign_positive()
    }
    #[inline]
    fn is_negative(&self) -> bool {
        self.re.is_sign_negative()
    }
}

macro_rules! float_const {
    ($($c:ident),+) => {
        impl<T: FloatConst + Copy + Num, const N: usize> FloatConst for Dual<T, N> {
            $(
                #[inline]
                fn $c() -> Self {
                    Dual::constant(T::$c())
                }
            )+
        }
    };
}

float_const!(
    E,
    FRAC_1_PI,
    FRAC_1_SQRT_2,
    FRAC_2_PI,
    FRAC_2_SQRT_PI,
    FRAC_PI_2,
    FRAC_PI_3,
    FRAC_PI_4,
    FRAC_PI_6,
    FRAC_PI_8,
    LN_10,
    LN_2,
    LOG10_E,
    LOG2_E,
    PI,
    SQRT_2,
    TAU,
    LOG10_2,
    LOG2_10
);
