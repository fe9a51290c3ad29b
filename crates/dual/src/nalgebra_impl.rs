//! nalgebra / simba support (feature `nalgebra`): `SimdValue`, `Field`, `SubsetOf`,
//! approx's `AbsDiffEq`/`RelativeEq`/`UlpsEq`, simba's `ComplexField` and `RealField` for
//! `Dual<T, N>` whenever `T: RealField + Float`.
//!
//! The bound holds for `f32`, `f64` and — through these impls — for every nested dual over
//! them, so nalgebra's generic matrices and decompositions (Cholesky, LU, QR, ...) run on
//! `Dual<Dual<f64, N>, M>` and propagate exact first and second derivatives. (`nalgebra::Scalar`
//! is a blanket impl over `Clone + PartialEq + Debug + 'static`.)
//!
//! Every function delegates to the `num_traits::Float` implementation (module `float`), so the
//! derivatives and the conventions at non-differentiable points are the same. Approximate
//! equality (`approx`) compares the values only, like `PartialOrd`.

use crate::Dual;
use approx::{AbsDiffEq, RelativeEq, UlpsEq};
use num_traits::{Float, One, Zero};
use simba::scalar::{ComplexField, Field, RealField, SubsetOf};
use simba::simd::{PrimitiveSimdValue, SimdValue};

// ---------------------------------------------------------------- SIMD view: one lane

// `SimdValue` requires implementing two `unsafe fn`s; their bodies are safe (a single lane).
#[allow(unsafe_code)]
impl<T: Copy + 'static, const N: usize> SimdValue for Dual<T, N> {
    const LANES: usize = 1;
    type Element = Self;
    type SimdBool = bool;

    #[inline(always)]
    fn splat(val: Self) -> Self {
        val
    }
    #[inline(always)]
    fn extract(&self, _: usize) -> Self {
        *self
    }
    #[inline(always)]
    unsafe fn extract_unchecked(&self, _: usize) -> Self {
        *self
    }
    #[inline(always)]
    fn replace(&mut self, _: usize, val: Self) {
        *self = val;
    }
    #[inline(always)]
    unsafe fn replace_unchecked(&mut self, _: usize, val: Self) {
        *self = val;
    }
    #[inline(always)]
    fn select(self, cond: bool, other: Self) -> Self {
        if cond { self } else { other }
    }
}

impl<T: Copy + 'static, const N: usize> PrimitiveSimdValue for Dual<T, N> {}

impl<T: Float + 'static, const N: usize> Field for Dual<T, N> {}

// ---------------------------------------------------------------- subsets

impl<T: Copy, const N: usize> SubsetOf<Dual<T, N>> for Dual<T, N> {
    #[inline]
    fn to_superset(&self) -> Self {
        *self
    }
    #[inline]
    fn from_superset_unchecked(element: &Self) -> Self {
        *element
    }
    #[inline]
    fn is_in_subset(_: &Self) -> bool {
        true
    }
}

macro_rules! impl_primitive_subset {
    ($($S:ty),+) => {$(
        /// A primitive embeds as a constant; a dual is in the subset when its value is and all
        /// derivatives are zero.
        impl<T: Float + simba::scalar::SupersetOf<$S>, const N: usize> SubsetOf<Dual<T, N>> for $S {
            #[inline]
            fn to_superset(&self) -> Dual<T, N> {
                Dual::constant(T::from_subset(self))
            }
            #[inline]
            fn from_superset_unchecked(element: &Dual<T, N>) -> Self {
                element.re.to_subset_unchecked()
            }
            #[inline]
            fn is_in_subset(element: &Dual<T, N>) -> bool {
                element.re.is_in_subset() && element.is_constant()
            }
        }
    )+};
}

impl_primitive_subset!(f32, f64);

// ---------------------------------------------------------------- approx (values only)

impl<T: AbsDiffEq<Epsilon = T> + Copy + Zero, const N: usize> AbsDiffEq for Dual<T, N> {
    type Epsilon = Self;
    #[inline]
    fn default_epsilon() -> Self {
        Dual::constant(T::default_epsilon())
    }
    #[inline]
    fn abs_diff_eq(&self, other: &Self, epsilon: Self) -> bool {
        self.re.abs_diff_eq(&other.re, epsilon.re)
    }
}

impl<T: RelativeEq<Epsilon = T> + Copy + Zero, const N: usize> RelativeEq for Dual<T, N> {
    #[inline]
    fn default_max_relative() -> Self {
        Dual::constant(T::default_max_relative())
    }
    #[inline]
    fn relative_eq(&self, other: &Self, epsilon: Self, max_relative: Self) -> bool {
        self.re.relative_eq(&other.re, epsilon.re, max_relative.re)
    }
}

impl<T: UlpsEq<Epsilon = T> + Copy + Zero, const N: usize> UlpsEq for Dual<T, N> {
    #[inline]
    fn default_max_ulps() -> u32 {
        T::default_max_ulps()
    }
    #[inline]
    fn ulps_eq(&self, other: &Self, epsilon: Self, max_ulps: u32) -> bool {
        self.re.ulps_eq(&other.re, epsilon.re, max_ulps)
    }
}

// ---------------------------------------------------------------- ComplexField (a real field)

impl<T: RealField + Float, const N: usize> ComplexField for Dual<T, N> {
    type RealField = Self;

    #[inline]
    fn from_real(re: Self) -> Self {
        re
    }
    #[inline]
    fn real(self) -> Self {
        self
    }
    #[inline]
    fn imaginary(self) -> Self {
        Self::zero()
    }
    #[inline]
    fn modulus(self) -> Self {
        Float::abs(self)
    }
    #[inline]
    fn modulus_squared(self) -> Self {
        self * self
    }
    /// `0` for a non-negative value, `π` otherwise (constant).
    #[inline]
    fn argument(self) -> Self {
        if self.re >= <T as Zero>::zero() {
            Self::zero()
        } else {
            Dual::constant(T::pi())
        }
    }
    #[inline]
    fn norm1(self) -> Self {
        Float::abs(self)
    }
    #[inline]
    fn scale(self, factor: Self) -> Self {
        self * factor
    }
    #[inline]
    fn unscale(self, factor: Self) -> Self {
        self / factor
    }
    /// `(|x|, ±1)` by the sign of the value.
    #[inline]
    fn to_exp(self) -> (Self, Self) {
        if self.re >= <T as Zero>::zero() {
            (self, Self::one())
        } else {
            (-self, -Self::one())
        }
    }
    #[inline]
    fn signum(self) -> Self {
        Float::signum(self)
    }
    #[inline]
    fn floor(self) -> Self {
        Float::floor(self)
    }
    #[inline]
    fn ceil(self) -> Self {
        Float::ceil(self)
    }
    #[inline]
    fn round(self) -> Self {
        Float::round(self)
    }
    #[inline]
    fn trunc(self) -> Self {
        Float::trunc(self)
    }
    #[inline]
    fn fract(self) -> Self {
        Float::fract(self)
    }
    #[inline]
    fn mul_add(self, a: Self, b: Self) -> Self {
        Float::mul_add(self, a, b)
    }
    #[inline]
    fn abs(self) -> Self {
        Float::abs(self)
    }
    #[inline]
    fn hypot(self, other: Self) -> Self {
        Float::hypot(self, other)
    }
    #[inline]
    fn recip(self) -> Self {
        Float::recip(self)
    }
    #[inline]
    fn conjugate(self) -> Self {
        self
    }
    #[inline]
    fn sin(self) -> Self {
        Float::sin(self)
    }
    #[inline]
    fn cos(self) -> Self {
        Float::cos(self)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        Float::sin_cos(self)
    }
    #[inline]
    fn tan(self) -> Self {
        Float::tan(self)
    }
    #[inline]
    fn asin(self) -> Self {
        Float::asin(self)
    }
    #[inline]
    fn acos(self) -> Self {
        Float::acos(self)
    }
    #[inline]
    fn atan(self) -> Self {
        Float::atan(self)
    }
    #[inline]
    fn sinh(self) -> Self {
        Float::sinh(self)
    }
    #[inline]
    fn cosh(self) -> Self {
        Float::cosh(self)
    }
    #[inline]
    fn tanh(self) -> Self {
        Float::tanh(self)
    }
    #[inline]
    fn asinh(self) -> Self {
        Float::asinh(self)
    }
    #[inline]
    fn acosh(self) -> Self {
        Float::acosh(self)
    }
    #[inline]
    fn atanh(self) -> Self {
        Float::atanh(self)
    }
    #[inline]
    fn log(self, base: Self) -> Self {
        Float::log(self, base)
    }
    #[inline]
    fn log2(self) -> Self {
        Float::log2(self)
    }
    #[inline]
    fn log10(self) -> Self {
        Float::log10(self)
    }
    #[inline]
    fn ln(self) -> Self {
        Float::ln(self)
    }
    #[inline]
    fn ln_1p(self) -> Self {
        Float::ln_1p(self)
    }
    #[inline]
    fn sqrt(self) -> Self {
        Float::sqrt(self)
    }
    #[inline]
    fn exp(self) -> Self {
        Float::exp(self)
    }
    #[inline]
    fn exp2(self) -> Self {
        Float::exp2(self)
    }
    #[inline]
    fn exp_m1(self) -> Self {
        Float::exp_m1(self)
    }
    #[inline]
    fn powi(self, n: i32) -> Self {
        Float::powi(self, n)
    }
    #[inline]
    fn powf(self, n: Self) -> Self {
        Float::powf(self, n)
    }
    #[inline]
    fn powc(self, n: Self) -> Self {
        Float::powf(self, n)
    }
    #[inline]
    fn cbrt(self) -> Self {
        Float::cbrt(self)
    }
    #[inline]
    fn is_finite(&self) -> bool {
        Float::is_finite(*self)
    }
    /// `sin(x)/x`, `1` at `x = 0`, with exact derivatives of every order also near 0: for
    /// `|x| < 1/2` the Taylor series `Σ (-1)ᵏ x²ᵏ/(2k+1)!` (to `k = 10`, remainder < 1e-25) is
    /// evaluated in dual arithmetic, avoiding the `0/0` of the quotient.
    #[inline]
    fn sinc(self) -> Self {
        if Float::abs(self.re) >= cst_half::<T>() {
            Float::sin(self) / self
        } else {
            taylor_even(self, -<Self as One>::one())
        }
    }
    /// `sinh(x)/x`, `1` at `x = 0`; series `Σ x²ᵏ/(2k+1)!` for `|x| < 1/2` (see `sinc`).
    #[inline]
    fn sinhc(self) -> Self {
        if Float::abs(self.re) >= cst_half::<T>() {
            Float::sinh(self) / self
        } else {
            taylor_even(self, <Self as One>::one())
        }
    }
    /// `Some(√x)` for a non-negative value, `None` otherwise.
    #[inline]
    fn try_sqrt(self) -> Option<Self> {
        if self.re >= <T as Zero>::zero() {
            Some(Float::sqrt(self))
        } else {
            None
        }
    }
}

#[inline]
fn cst_half<T: Float>() -> T {
    let one = T::one();
    one / (one + one)
}

/// `Σ_{k=0}^{10} sᵏ x²ᵏ/(2k+1)!` by Horner's rule in `x²` (`s = -1`: sinc, `s = +1`: sinhc).
#[inline]
fn taylor_even<T: Float, const N: usize>(x: Dual<T, N>, s: Dual<T, N>) -> Dual<T, N> {
    let x2 = x * x * s;
    let one = <Dual<T, N> as One>::one();
    let mut acc = one;
    // acc_k = 1 + x²/((2k+2)(2k+3)) acc_{k+1}, from k = 9 down to 0
    for k in (0..10).rev() {
        let d = ((2 * k + 2) * (2 * k + 3)) as f64;
        let d = <T as num_traits::NumCast>::from(d).unwrap_or_else(T::nan);
        acc = one + x2 * acc / d;
    }
    acc
}

// ---------------------------------------------------------------- RealField

macro_rules! real_consts {
    ($($name:ident),+) => {$(
        #[inline]
        fn $name() -> Self {
            Dual::constant(T::$name())
        }
    )+};
}

impl<T: RealField + Float, const N: usize> RealField for Dual<T, N> {
    #[inline]
    fn is_sign_positive(&self) -> bool {
        Float::is_sign_positive(self.re)
    }
    #[inline]
    fn is_sign_negative(&self) -> bool {
        Float::is_sign_negative(self.re)
    }
    #[inline]
    fn copysign(self, sign: Self) -> Self {
        Float::copysign(self, sign)
    }
    #[inline]
    fn max(self, other: Self) -> Self {
        Float::max(self, other)
    }
    #[inline]
    fn min(self, other: Self) -> Self {
        Float::min(self, other)
    }
    /// Clamps by the values; the bound that is returned carries its own derivatives.
    #[inline]
    fn clamp(self, min: Self, max: Self) -> Self {
        if self.re < min.re {
            min
        } else if self.re > max.re {
            max
        } else {
            self
        }
    }
    #[inline]
    fn atan2(self, other: Self) -> Self {
        Float::atan2(self, other)
    }
    #[inline]
    fn min_value() -> Option<Self> {
        Some(Float::min_value())
    }
    #[inline]
    fn max_value() -> Option<Self> {
        Some(Float::max_value())
    }
    real_consts!(
        pi,
        two_pi,
        frac_pi_2,
        frac_pi_3,
        frac_pi_4,
        frac_pi_6,
        frac_pi_8,
        frac_1_pi,
        frac_2_pi,
        frac_2_sqrt_pi,
        e,
        log2_e,
        log10_e,
        ln_2,
        ln_10
    );
}
