//! The dual number type `Dual<T, N>` and its constructors.

/// A forward-mode dual number `re + Σ_i eps_i ε_i` with `ε_i ε_j = 0`.
///
/// `re` is the value and `eps[i]` the derivative along the `i`-th seeded direction. Every
/// operation applies the chain rule, `f(a + b ε) = f(a) + f'(a) b ε`, so after evaluating a
/// function on `Dual::variable(x_i, i)` inputs, `eps` holds the gradient.
///
/// `T` can itself be a dual number: `Dual<Dual<f64, N>, M>` is a hyper-dual number whose
/// `eps[j].eps[i]` holds the mixed second derivative `∂²f/∂x_i∂x_j` (see [`crate::hessian`]).
///
/// Equality (`PartialEq`) compares value *and* derivatives; ordering (`PartialOrd`) compares
/// the value only, so branches in generic code follow the real computation.
///
/// ```
/// use dual::Dual;
/// let x = Dual::<f64, 1>::variable(3.0, 0);
/// let y = x * x + 2.0 * x;
/// assert_eq!(y.re, 15.0);
/// assert_eq!(y.eps[0], 8.0);
/// ```
// `eps` first and 32-byte aligned: a `Dual<f64, 4k>` is `k` whole, aligned AVX2 words then
// `re`, so no load or store of its lanes (the chain pass spills many) straddles a cache line.
// The PUMA-560 linearization ran 7.5 % faster, bit for bit the same; the cost is padding
// (`Dual<f64, 6>` 56 -> 64 bytes), which made the hyper-dual paths 2-10 % slower
// (BENCHMARKS.md, "Aligned duals").
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub struct Dual<T, const N: usize> {
    /// The `N` directional derivatives (dual parts).
    pub eps: [T; N],
    /// The value (real part).
    pub re: T,
}

impl<T: Copy + num_traits::Zero, const N: usize> Dual<T, N> {
    /// A constant: value `re`, all derivatives zero.
    #[inline]
    pub fn constant(re: T) -> Self {
        Dual {
            re,
            eps: [T::zero(); N],
        }
    }

    /// An independent variable seeded along direction `i`: value `re`, `eps[i] = 1`, others 0.
    ///
    /// An out-of-range `i >= N` gives a constant (no direction is seeded).
    #[inline]
    pub fn variable(re: T, i: usize) -> Self
    where
        T: num_traits::One,
    {
        let mut eps = [T::zero(); N];
        if let Some(e) = eps.get_mut(i) {
            *e = T::one();
        }
        Dual { re, eps }
    }
}

impl<T, const N: usize> Dual<T, N> {
    /// A dual number from its value and its derivative parts.
    #[inline]
    pub const fn new(re: T, eps: [T; N]) -> Self {
        Dual { re, eps }
    }
}

impl<T: num_traits::Float, const N: usize> Dual<T, N> {
    /// The chain rule for a unary function: given `f = g(re)` and `df = g'(re)`, returns
    /// `g(self) = f + df · eps`.
    ///
    /// This is the single place where the derivative of an elementary function is applied; all
    /// of [`num_traits::Float`]'s unary functions call it with their exact derivative. Where the
    /// value `f` is NaN (outside the function's domain) the derivatives are NaN too.
    #[inline(always)]
    pub fn chain(self, f: T, df: T) -> Self {
        let df = if f.is_nan() { f } else { df };
        // In place, not `eps.map(..)`: `[T; N]::map` goes through an outlined `try_map` that
        // copies nested duals through memory.
        let mut eps = self.eps;
        for e in eps.iter_mut() {
            *e = *e * df;
        }
        Dual { re: f, eps }
    }

    /// The chain rule for a binary function `g(a, b)`: given `f = g(a.re, b.re)` and the
    /// partial derivatives `dfa = ∂g/∂a`, `dfb = ∂g/∂b`, returns `f + dfa · a.eps + dfb · b.eps`
    /// (NaN derivatives where `f` is NaN).
    #[inline(always)]
    pub fn chain2(self, other: Self, f: T, dfa: T, dfb: T) -> Self {
        let (dfa, dfb) = if f.is_nan() { (f, f) } else { (dfa, dfb) };
        let mut eps = self.eps;
        for (e, o) in eps.iter_mut().zip(other.eps) {
            *e = *e * dfa + o * dfb;
        }
        Dual { re: f, eps }
    }

    /// True when every derivative part is exactly zero (recursively for nested duals).
    #[inline]
    pub fn is_constant(&self) -> bool {
        self.eps.iter().all(|e| *e == T::zero())
    }

    /// The value with the derivative parts dropped (a constant), for quantities that must not
    /// be differentiated through.
    #[inline]
    pub fn detach(self) -> Self {
        Dual::constant(self.re)
    }
}

impl<T: Default + Copy, const N: usize> Default for Dual<T, N> {
    /// `T::default()` value and derivatives (zero for floats).
    #[inline]
    fn default() -> Self {
        Dual {
            re: T::default(),
            eps: [T::default(); N],
        }
    }
}

impl<T: Copy + num_traits::Zero, const N: usize> From<T> for Dual<T, N> {
    /// A constant (zero derivatives).
    #[inline]
    fn from(re: T) -> Self {
        Dual::constant(re)
    }
}

impl<T: PartialOrd, const N: usize> PartialOrd for Dual<T, N> {
    /// Compares the values (real parts) only.
    #[inline]
    fn partial_cmp(&self, other: &Self) -> Option<core::cmp::Ordering> {
        self.re.partial_cmp(&other.re)
    }
}

impl<T: core::fmt::Display, const N: usize> core::fmt::Display for Dual<T, N> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{}", self.re)?;
        for (i, e) in self.eps.iter().enumerate() {
            write!(f, " + {e}ε{i}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod layout_tests {
    use super::Dual;
    use core::mem::{align_of, offset_of, size_of};

    /// The lanes start the value and every lane word is 32-byte aligned (see the type's note).
    #[test]
    fn lanes_first_and_aligned_to_avx2_words() {
        assert_eq!(offset_of!(Dual<f64, 12>, eps), 0);
        assert_eq!(offset_of!(Dual<f64, 12>, re), 96);
        assert_eq!(align_of::<Dual<f64, 12>>(), 32);
        assert_eq!(size_of::<Dual<f64, 12>>(), 128);
        // Nested: the inner lanes of every outer lane are aligned too.
        assert_eq!(size_of::<Dual<f64, 6>>() % 32, 0);
        assert_eq!(offset_of!(Dual<Dual<f64, 6>, 6>, eps), 0);
    }
}
