//! `num_traits::Float` for `Dual<T, N>` whenever `T: Float`: every elementary function with its
//! exact derivative, applied through [`Dual::chain`] / [`Dual::chain2`].
//!
//! Because the derivative factors are computed in `T` arithmetic, nesting gives exact higher
//! derivatives: for `T = Dual<f64, M>` the factor `cos(x)` of `sin` is itself a dual number.
//!
//! The conventions at non-differentiable points and domain boundaries are documented in the
//! crate root (section "Non-differentiable points and domain boundaries").

use crate::Dual;
use num_traits::{Float, NumCast};

/// Derivative-free helper: `T::from(n)` for small constants (always representable in a float).
#[inline]
fn cst<T: Float, P: num_traits::ToPrimitive>(n: P) -> T {
    <T as NumCast>::from(n).unwrap_or_else(T::nan)
}

impl<T: Float, const N: usize> Float for Dual<T, N> {
    #[inline]
    fn nan() -> Self {
        Dual::constant(T::nan())
    }
    #[inline]
    fn infinity() -> Self {
        Dual::constant(T::infinity())
    }
    #[inline]
    fn neg_infinity() -> Self {
        Dual::constant(T::neg_infinity())
    }
    #[inline]
    fn neg_zero() -> Self {
        Dual::constant(T::neg_zero())
    }
    #[inline]
    fn min_value() -> Self {
        Dual::constant(T::min_value())
    }
    #[inline]
    fn min_positive_value() -> Self {
        Dual::constant(T::min_positive_value())
    }
    #[inline]
    fn epsilon() -> Self {
        Dual::constant(T::epsilon())
    }
    #[inline]
    fn max_value() -> Self {
        Dual::constant(T::max_value())
    }
    #[inline]
    fn is_nan(self) -> bool {
        self.re.is_nan()
    }
    #[inline]
    fn is_infinite(self) -> bool {
        self.re.is_infinite()
    }
    #[inline]
    fn is_finite(self) -> bool {
        self.re.is_finite()
    }
    #[inline]
    fn is_normal(self) -> bool {
        self.re.is_normal()
    }
    #[inline]
    fn is_subnormal(self) -> bool {
        self.re.is_subnormal()
    }
    #[inline]
    fn classify(self) -> core::num::FpCategory {
        self.re.classify()
    }

    /// Piecewise constant: derivative 0 everywhere (also at the integers).
    #[inline]
    fn floor(self) -> Self {
        Dual::constant(self.re.floor())
    }
    /// Piecewise constant: derivative 0 everywhere (also at the integers).
    #[inline]
    fn ceil(self) -> Self {
        Dual::constant(self.re.ceil())
    }
    /// Piecewise constant: derivative 0 everywhere (also at the half-integers).
    #[inline]
    fn round(self) -> Self {
        Dual::constant(self.re.round())
    }
    /// Piecewise constant: derivative 0 everywhere (also at the integers).
    #[inline]
    fn trunc(self) -> Self {
        Dual::constant(self.re.trunc())
    }
    /// `x - trunc(x)`: derivative 1 everywhere (one-sided at the integers).
    #[inline]
    fn fract(self) -> Self {
        Dual::new(self.re.fract(), self.eps)
    }

    /// `|x|`, derivative `sign(x)`; at `x = 0` (either sign of zero) the derivative is `0`.
    #[inline]
    fn abs(self) -> Self {
        let z = T::zero();
        let d = if self.re > z {
            T::one()
        } else if self.re < z {
            -T::one()
        } else {
            z
        };
        self.chain(self.re.abs(), d)
    }
    /// `T`'s signum of the value (`1` for `+0`, `-1` for `-0`, NaN for NaN), derivative 0.
    #[inline]
    fn signum(self) -> Self {
        Dual::constant(self.re.signum())
    }
    #[inline]
    fn is_sign_positive(self) -> bool {
        self.re.is_sign_positive()
    }
    #[inline]
    fn is_sign_negative(self) -> bool {
        self.re.is_sign_negative()
    }

    /// `self * a + b` (fused in the value), derivative `a·self' + self·a' + b'`.
    #[inline]
    fn mul_add(self, a: Self, b: Self) -> Self {
        let mut eps = self.eps;
        for ((e, ea), eb) in eps.iter_mut().zip(a.eps).zip(b.eps) {
            *e = e.mul_add(a.re, self.re.mul_add(ea, eb));
        }
        Dual::new(self.re.mul_add(a.re, b.re), eps)
    }
    /// `1/x`, derivative `-1/x²`.
    #[inline]
    fn recip(self) -> Self {
        let r = self.re.recip();
        self.chain(r, -(r * r))
    }
    /// `xⁿ`, derivative `n xⁿ⁻¹`; `powi(0)` is the constant 1 (derivative 0, also at `x = 0`).
    #[inline]
    fn powi(self, n: i32) -> Self {
        if n == 0 {
            return Dual::constant(T::one());
        }
        self.chain(self.re.powi(n), cst::<T, _>(n) * self.re.powi(n - 1))
    }
    /// `xⁿ` with a dual exponent: `∂/∂x = n xⁿ⁻¹`, `∂/∂n = xⁿ ln x`.
    ///
    /// If `n` has zero derivative parts, only the first term is used (so negative `x` with an
    /// integer `n` is fine), and `n = 0` gives derivative 0. At `x = 0` the `∂/∂n` term is taken
    /// as its limit 0. NaN wherever `T::powf` is NaN (negative base, non-integer exponent).
    #[inline]
    fn powf(self, n: Self) -> Self {
        let value = self.re.powf(n.re);
        let z = T::zero();
        let dx = if n.re == z {
            z
        } else {
            n.re * self.re.powf(n.re - T::one())
        };
        if n.is_constant() {
            return self.chain(value, dx);
        }
        let dn = if self.re == z {
            z
        } else {
            value * self.re.ln()
        };
        self.chain2(n, value, dx, dn)
    }
    /// `√x`, derivative `1/(2√x)` (`+∞` at 0; NaN for `x < 0`).
    #[inline]
    fn sqrt(self) -> Self {
        let s = self.re.sqrt();
        self.chain(s, (s + s).recip())
    }
    /// `eˣ`, derivative `eˣ`.
    #[inline]
    fn exp(self) -> Self {
        let e = self.re.exp();
        self.chain(e, e)
    }
    /// `2ˣ`, derivative `2ˣ ln 2`.
    #[inline]
    fn exp2(self) -> Self {
        let e = self.re.exp2();
        let ln2 = cst::<T, _>(2).ln();
        self.chain(e, e * ln2)
    }
    /// `ln x`, derivative `1/x`.
    #[inline]
    fn ln(self) -> Self {
        self.chain(self.re.ln(), self.re.recip())
    }
    /// `log_b x = ln x / ln b` with a dual base: `∂/∂x = 1/(x ln b)`, `∂/∂b = -log_b x/(b ln b)`.
    #[inline]
    fn log(self, base: Self) -> Self {
        let value = self.re.log(base.re);
        let lnb = base.re.ln();
        let dx = (self.re * lnb).recip();
        if base.is_constant() {
            return self.chain(value, dx);
        }
        let db = -value / (base.re * lnb);
        self.chain2(base, value, dx, db)
    }
    /// `log₂ x`, derivative `1/(x ln 2)`.
    #[inline]
    fn log2(self) -> Self {
        let ln2 = cst::<T, _>(2).ln();
        self.chain(self.re.log2(), (self.re * ln2).recip())
    }
    /// `log₁₀ x`, derivative `1/(x ln 10)`.
    #[inline]
    fn log10(self) -> Self {
        let ln10 = cst::<T, _>(10).ln();
        self.chain(self.re.log10(), (self.re * ln10).recip())
    }
    /// Radians to degrees: derivative `180/π`.
    #[inline]
    fn to_degrees(self) -> Self {
        self.chain(self.re.to_degrees(), T::one().to_degrees())
    }
    /// Degrees to radians: derivative `π/180`.
    #[inline]
    fn to_radians(self) -> Self {
        self.chain(self.re.to_radians(), T::one().to_radians())
    }
    /// The larger value (whole dual number); NaN values are ignored as in `T::max`; a tie
    /// returns `self`.
    #[inline]
    fn max(self, other: Self) -> Self {
        if self.re.is_nan() || other.re > self.re {
            other
        } else {
            self
        }
    }
    /// The smaller value (whole dual number); NaN values are ignored as in `T::min`; a tie
    /// returns `self`.
    #[inline]
    fn min(self, other: Self) -> Self {
        if self.re.is_nan() || other.re < self.re {
            other
        } else {
            self
        }
    }
    /// `max(x - y, 0)`; `0` (zero derivative) when `x <= y`.
    #[inline]
    #[allow(deprecated)]
    fn abs_sub(self, other: Self) -> Self {
        if self.re > other.re {
            self - other
        } else {
            Dual::constant(T::zero())
        }
    }
    /// `∛x`, derivative `1/(3 ∛x²)` (`+∞` at 0, finite and positive for `x < 0`).
    #[inline]
    fn cbrt(self) -> Self {
        let c = self.re.cbrt();
        self.chain(c, (cst::<T, _>(3) * c * c).recip())
    }
    /// `√(x² + y²)`: `∂/∂x = x/h`, `∂/∂y = y/h`; NaN derivative at the origin.
    #[inline]
    fn hypot(self, other: Self) -> Self {
        let h = self.re.hypot(other.re);
        let inv = h.recip();
        self.chain2(other, h, self.re * inv, other.re * inv)
    }
    /// `sin x`, derivative `cos x`.
    #[inline]
    fn sin(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(s, c)
    }
    /// `cos x`, derivative `-sin x`.
    #[inline]
    fn cos(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(c, -s)
    }
    /// `tan x`, derivative `1 + tan² x`.
    #[inline]
    fn tan(self) -> Self {
        let t = self.re.tan();
        self.chain(t, T::one() + t * t)
    }
    /// `asin x`, derivative `1/√(1 - x²)` (`+∞` at `±1`, NaN outside `[-1, 1]`).
    #[inline]
    fn asin(self) -> Self {
        let d = (T::one() - self.re * self.re).sqrt().recip();
        self.chain(self.re.asin(), d)
    }
    /// `acos x`, derivative `-1/√(1 - x²)` (`-∞` at `±1`, NaN outside `[-1, 1]`).
    #[inline]
    fn acos(self) -> Self {
        let d = -(T::one() - self.re * self.re).sqrt().recip();
        self.chain(self.re.acos(), d)
    }
    /// `atan x`, derivative `1/(1 + x²)`.
    #[inline]
    fn atan(self) -> Self {
        let d = (T::one() + self.re * self.re).recip();
        self.chain(self.re.atan(), d)
    }
    /// `atan2(y = self, x = other)`: `∂/∂y = x/(x² + y²)`, `∂/∂x = -y/(x² + y²)`; NaN
    /// derivative at the origin.
    #[inline]
    fn atan2(self, other: Self) -> Self {
        let (y, x) = (self.re, other.re);
        let inv = (x * x + y * y).recip();
        self.chain2(other, y.atan2(x), x * inv, -(y * inv))
    }
    /// Both at once, sharing `T::sin_cos`.
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        (self.chain(s, c), self.chain(c, -s))
    }
    /// `eˣ - 1`, derivative `eˣ`.
    #[inline]
    fn exp_m1(self) -> Self {
        self.chain(self.re.exp_m1(), self.re.exp())
    }
    /// `ln(1 + x)`, derivative `1/(1 + x)`.
    #[inline]
    fn ln_1p(self) -> Self {
        self.chain(self.re.ln_1p(), (T::one() + self.re).recip())
    }
    /// `sinh x`, derivative `cosh x`.
    #[inline]
    fn sinh(self) -> Self {
        self.chain(self.re.sinh(), self.re.cosh())
    }
    /// `cosh x`, derivative `sinh x`.
    #[inline]
    fn cosh(self) -> Self {
        self.chain(self.re.cosh(), self.re.sinh())
    }
    /// `tanh x`, derivative `1 - tanh² x`.
    #[inline]
    fn tanh(self) -> Self {
        let t = self.re.tanh();
        self.chain(t, T::one() - t * t)
    }
    /// `asinh x`, derivative `1/√(x² + 1)`.
    #[inline]
    fn asinh(self) -> Self {
        let d = (self.re * self.re + T::one()).sqrt().recip();
        self.chain(self.re.asinh(), d)
    }
    /// `acosh x`, derivative `1/√(x² - 1)` (`+∞` at 1, NaN for `x < 1`).
    #[inline]
    fn acosh(self) -> Self {
        let d = (self.re * self.re - T::one()).sqrt().recip();
        self.chain(self.re.acosh(), d)
    }
    /// `atanh x`, derivative `1/(1 - x²)` (`+∞` at `±1`, NaN outside `[-1, 1]`).
    #[inline]
    fn atanh(self) -> Self {
        let d = (T::one() - self.re * self.re).recip();
        self.chain(self.re.atanh(), d)
    }
    #[inline]
    fn integer_decode(self) -> (u64, i16, i8) {
        self.re.integer_decode()
    }
    /// `|self|` with the sign of `sign`: derivative `±self'` (sign of `sign` is constant).
    #[inline]
    fn copysign(self, sign: Self) -> Self {
        if self.re.is_sign_negative() == sign.re.is_sign_negative() {
            self
        } else {
            -self
        }
    }
}
