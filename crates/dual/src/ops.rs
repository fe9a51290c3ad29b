//! Arithmetic operators: dual ⊕ dual, dual ⊕ `T`, `f64`/`f32` ⊕ dual, inner dual ⊕ nested dual,
//! their assign forms, `Neg`, `Sum` and `Product`.
//!
//! A primitive `f64`/`f32` on the left of a dual (and on the right of a nested dual) has
//! *concrete* impls for nesting depths 1, 2 and 3, not one recursive impl
//! `impl<T, N> Mul<Dual<T, N>> for f64 where f64: Mul<T, Output = T>`: that where-clause made
//! rustc 1.95 fail with `error[E0275]: overflow evaluating the requirement f64: Mul<Dual<_, _>>`
//! on plain `f64 * f64` in downstream crates (see the comment at `impl_scalar_lhs!`). For a deeper
//! nest promote the primitive: `Dual::from_real(2.0) * x`.
//!
//! Rules (product, quotient): `(a + a'ε)(b + b'ε) = ab + (a'b + ab')ε`,
//! `(a + a'ε)/(b + b'ε) = a/b + (a' - (a/b) b')/b ε`. The remainder `a % b = a - q b` with the
//! integer `q = trunc(a/b)` (piecewise constant) has derivative `a' - q b'`.

// `*e = *e * x` in the in-place loops keeps the exact operator (and operand order) of the
// level below, also for macro-generated impls where `*=` would name another impl.
#![allow(clippy::assign_op_pattern)]

use crate::Dual;
use core::iter::{Product, Sum};
use core::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};
use num_traits::{Float, Num, NumCast, One};

// ---------------------------------------------------------------- dual ⊕ dual

impl<T: Copy + Num, const N: usize> Add for Dual<T, N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, rhs: Self) -> Self {
        let mut eps = self.eps;
        for (e, r) in eps.iter_mut().zip(rhs.eps) {
            *e = *e + r;
        }
        Dual::new(self.re + rhs.re, eps)
    }
}

impl<T: Copy + Num, const N: usize> Sub for Dual<T, N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, rhs: Self) -> Self {
        let mut eps = self.eps;
        for (e, r) in eps.iter_mut().zip(rhs.eps) {
            *e = *e - r;
        }
        Dual::new(self.re - rhs.re, eps)
    }
}

impl<T: Copy + Num, const N: usize> Mul for Dual<T, N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, rhs: Self) -> Self {
        let mut eps = self.eps;
        for (e, r) in eps.iter_mut().zip(rhs.eps) {
            *e = *e * rhs.re + self.re * r;
        }
        Dual::new(self.re * rhs.re, eps)
    }
}

impl<T: Copy + Num, const N: usize> Div for Dual<T, N> {
    type Output = Self;
    /// Division by a dual with zero value gives non-finite parts, as `T`'s division does.
    #[inline(always)]
    fn div(self, rhs: Self) -> Self {
        let inv = T::one() / rhs.re;
        let q = self.re * inv;
        let mut eps = self.eps;
        for (e, r) in eps.iter_mut().zip(rhs.eps) {
            *e = (*e - q * r) * inv;
        }
        Dual::new(q, eps)
    }
}

impl<T: Float, const N: usize> Rem for Dual<T, N> {
    type Output = Self;
    /// `a % b = a - q b` with `q = trunc(a/b)`; derivative `a' - q b'` (one-sided at the jumps
    /// where `a/b` is an integer).
    #[inline(always)]
    fn rem(self, rhs: Self) -> Self {
        let r = self.re % rhs.re;
        let q = ((self.re - r) / rhs.re).round();
        let mut eps = self.eps;
        for (e, b) in eps.iter_mut().zip(rhs.eps) {
            *e = *e - q * b;
        }
        Dual::new(r, eps)
    }
}

// ---------------------------------------------------------------- dual ⊕ T

impl<T: Copy + Num, const N: usize> Add<T> for Dual<T, N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, rhs: T) -> Self {
        Dual::new(self.re + rhs, self.eps)
    }
}

impl<T: Copy + Num, const N: usize> Sub<T> for Dual<T, N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, rhs: T) -> Self {
        Dual::new(self.re - rhs, self.eps)
    }
}

impl<T: Copy + Num, const N: usize> Mul<T> for Dual<T, N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, rhs: T) -> Self {
        let mut eps = self.eps;
        for e in eps.iter_mut() {
            *e = *e * rhs;
        }
        Dual::new(self.re * rhs, eps)
    }
}

impl<T: Copy + Num, const N: usize> Div<T> for Dual<T, N> {
    type Output = Self;
    #[inline(always)]
    fn div(self, rhs: T) -> Self {
        let inv = T::one() / rhs;
        let mut eps = self.eps;
        for e in eps.iter_mut() {
            *e = *e * inv;
        }
        Dual::new(self.re * inv, eps)
    }
}

impl<T: Copy + Num, const N: usize> Rem<T> for Dual<T, N> {
    type Output = Self;
    /// `a % c` for a constant `c`: derivative `a'` (one-sided at the jumps).
    #[inline(always)]
    fn rem(self, rhs: T) -> Self {
        Dual::new(self.re % rhs, self.eps)
    }
}

impl<T: Copy + Num + Neg<Output = T>, const N: usize> Neg for Dual<T, N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        let mut eps = self.eps;
        for e in eps.iter_mut() {
            *e = -*e;
        }
        Dual::new(-self.re, eps)
    }
}

// ---------------------------------------------------------------- assign forms

macro_rules! impl_assign {
    ($($Assign:ident $assign:ident $op:tt [$($bound:tt)+];)+) => {$(
        impl<T: $($bound)+, const N: usize> $Assign for Dual<T, N> {
            #[inline(always)]
            fn $assign(&mut self, rhs: Self) {
                *self = *self $op rhs;
            }
        }
        impl<T: Copy + Num, const N: usize> $Assign<T> for Dual<T, N> {
            #[inline(always)]
            fn $assign(&mut self, rhs: T) {
                *self = *self $op rhs;
            }
        }
    )+};
}

impl_assign! {
    AddAssign add_assign + [Copy + Num];
    SubAssign sub_assign - [Copy + Num];
    MulAssign mul_assign * [Copy + Num];
    DivAssign div_assign / [Copy + Num];
    RemAssign rem_assign % [Float];
}

// ---------------------------------------------------------------- scalar ⊕ dual (scalar on the left)

// Why these impls are concrete. The natural recursive form
//
//     impl<T, const N: usize> Mul<Dual<T, N>> for f64 where f64: Mul<T, Output = T> { .. }
//
// breaks plain float code in every crate that loads `dual` (and, in practice, `nalgebra`):
// rustc checks `x * y` as `f64: Mul<?R>` *before* the right operand's type is known, the
// where-clause turns that into `f64: Mul<?T>` with `?R = Dual<?T, ?N>`, and so on through
// `Dual<Dual<Dual<..>>>` until rustc 1.95 gives up with `error[E0275]: overflow evaluating the
// requirement f64: Mul<Dual<_, _>>` on an ordinary `f64 * f64`, `f64 / f64` or `1e-9 * x.abs()`
// (whether it fires depends on unrelated code in the same crate; `tests/inference.rs` is the
// regression test). The impls below have no where-clauses, so `f64 ⊕ ?R` never recurses: one impl
// per primitive `S` (`f64`, `f32`) and nesting depth 1, 2, 3 (`Dual<S, N>`, `Dual<Dual<S, M>, N>`,
// `Dual<Dual<Dual<S, L>, M>, N>`); deeper nests take a promoted constant (`Dual::from_real(s)`).
// The same holds for a primitive on the right of a nested dual (further below).

/// `S ⊕ Dual<T, N>` for the primitive `S` and the concrete inner type `T` (`S` itself or a dual
/// over `S` of depth 1 or 2): each body uses the impl of the level below (`S ⊕ T`), never a
/// where-clause.
macro_rules! impl_scalar_lhs {
    ($S:ty: $([$($c:ident),+] $T:ty, $N:ident;)+) => {$(
        impl<$(const $c: usize),+> Add<Dual<$T, $N>> for $S {
            type Output = Dual<$T, $N>;
            #[inline(always)]
            fn add(self, rhs: Dual<$T, $N>) -> Dual<$T, $N> {
                Dual::new(self + rhs.re, rhs.eps)
            }
        }

        impl<$(const $c: usize),+> Sub<Dual<$T, $N>> for $S {
            type Output = Dual<$T, $N>;
            #[inline(always)]
            fn sub(self, rhs: Dual<$T, $N>) -> Dual<$T, $N> {
                let mut eps = rhs.eps;
                for e in eps.iter_mut() {
                    *e = -*e;
                }
                Dual::new(self - rhs.re, eps)
            }
        }

        impl<$(const $c: usize),+> Mul<Dual<$T, $N>> for $S {
            type Output = Dual<$T, $N>;
            #[inline(always)]
            fn mul(self, rhs: Dual<$T, $N>) -> Dual<$T, $N> {
                let mut eps = rhs.eps;
                for e in eps.iter_mut() {
                    *e = self * *e;
                }
                Dual::new(self * rhs.re, eps)
            }
        }

        impl<$(const $c: usize),+> Div<Dual<$T, $N>> for $S {
            type Output = Dual<$T, $N>;
            /// `s / b = s b⁻¹`, derivative `-s b' / b²`.
            #[inline(always)]
            fn div(self, rhs: Dual<$T, $N>) -> Dual<$T, $N> {
                let inv = <$T as One>::one() / rhs.re;
                let q = self * inv;
                let dq = -(q * inv);
                let mut eps = rhs.eps;
                for e in eps.iter_mut() {
                    *e = *e * dq;
                }
                Dual::new(q, eps)
            }
        }

        impl<$(const $c: usize),+> Rem<Dual<$T, $N>> for $S {
            type Output = Dual<$T, $N>;
            /// `s % b` as the promoted constant's remainder (derivative `-q b'`).
            #[inline(always)]
            fn rem(self, rhs: Dual<$T, $N>) -> Dual<$T, $N> {
                let lhs = <$T as NumCast>::from(self).unwrap_or_else(<$T as Float>::nan);
                Dual::constant(lhs) % rhs
            }
        }
    )+};
}

impl_scalar_lhs! {
    f64:
    [N] f64, N;
    [M, N] Dual<f64, M>, N;
    [L, M, N] Dual<Dual<f64, L>, M>, N;
}

impl_scalar_lhs! {
    f32:
    [N] f32, N;
    [M, N] Dual<f32, M>, N;
    [L, M, N] Dual<Dual<f32, L>, M>, N;
}

// ---------------------------------------------------------------- nested dual ⊕ primitive (right)

/// `Dual<T, N> ⊕ S` for a primitive `S` and `T` a dual over `S` of depth 1 or 2 (the generic
/// `Dual<T, N> ⊕ T` covers `T = S`), concrete for the same reason as the scalar-on-the-left impls.
macro_rules! impl_nested_scalar_rhs {
    ($S:ty: $([$($c:ident),+] $T:ty, $N:ident;)+) => {$(
        impl<$(const $c: usize),+> Add<$S> for Dual<$T, $N> {
            type Output = Self;
            #[inline(always)]
            fn add(self, rhs: $S) -> Self {
                Dual::new(self.re + rhs, self.eps)
            }
        }
        impl<$(const $c: usize),+> Sub<$S> for Dual<$T, $N> {
            type Output = Self;
            #[inline(always)]
            fn sub(self, rhs: $S) -> Self {
                Dual::new(self.re - rhs, self.eps)
            }
        }
        impl<$(const $c: usize),+> Mul<$S> for Dual<$T, $N> {
            type Output = Self;
            #[inline(always)]
            fn mul(self, rhs: $S) -> Self {
                let mut eps = self.eps;
                for e in eps.iter_mut() {
                    *e = *e * rhs;
                }
                Dual::new(self.re * rhs, eps)
            }
        }
        impl<$(const $c: usize),+> Div<$S> for Dual<$T, $N> {
            type Output = Self;
            #[inline(always)]
            fn div(self, rhs: $S) -> Self {
                let inv = 1.0 / rhs;
                let mut eps = self.eps;
                for e in eps.iter_mut() {
                    *e = *e * inv;
                }
                Dual::new(self.re * inv, eps)
            }
        }
        impl<$(const $c: usize),+> AddAssign<$S> for Dual<$T, $N> {
            #[inline(always)]
            fn add_assign(&mut self, rhs: $S) {
                *self = *self + rhs;
            }
        }
        impl<$(const $c: usize),+> SubAssign<$S> for Dual<$T, $N> {
            #[inline(always)]
            fn sub_assign(&mut self, rhs: $S) {
                *self = *self - rhs;
            }
        }
        impl<$(const $c: usize),+> MulAssign<$S> for Dual<$T, $N> {
            #[inline(always)]
            fn mul_assign(&mut self, rhs: $S) {
                *self = *self * rhs;
            }
        }
        impl<$(const $c: usize),+> DivAssign<$S> for Dual<$T, $N> {
            #[inline(always)]
            fn div_assign(&mut self, rhs: $S) {
                *self = *self / rhs;
            }
        }
    )+};
}

impl_nested_scalar_rhs! {
    f64:
    [M, N] Dual<f64, M>, N;
    [L, M, N] Dual<Dual<f64, L>, M>, N;
}

impl_nested_scalar_rhs! {
    f32:
    [M, N] Dual<f32, M>, N;
    [L, M, N] Dual<Dual<f32, L>, M>, N;
}

// ---------------------------------------------------------------- inner dual ⊕ nested dual

impl<T: Copy + Num, const M: usize, const N: usize> Add<Dual<Dual<T, M>, N>> for Dual<T, M> {
    type Output = Dual<Dual<T, M>, N>;
    #[inline(always)]
    fn add(self, rhs: Dual<Dual<T, M>, N>) -> Self::Output {
        Dual::new(self + rhs.re, rhs.eps)
    }
}

impl<T: Copy + Num + Neg<Output = T>, const M: usize, const N: usize> Sub<Dual<Dual<T, M>, N>>
    for Dual<T, M>
{
    type Output = Dual<Dual<T, M>, N>;
    #[inline(always)]
    fn sub(self, rhs: Dual<Dual<T, M>, N>) -> Self::Output {
        let mut eps = rhs.eps;
        for e in eps.iter_mut() {
            *e = -*e;
        }
        Dual::new(self - rhs.re, eps)
    }
}

impl<T: Copy + Num, const M: usize, const N: usize> Mul<Dual<Dual<T, M>, N>> for Dual<T, M> {
    type Output = Dual<Dual<T, M>, N>;
    #[inline(always)]
    fn mul(self, rhs: Dual<Dual<T, M>, N>) -> Self::Output {
        let mut eps = rhs.eps;
        for e in eps.iter_mut() {
            *e = self * *e;
        }
        Dual::new(self * rhs.re, eps)
    }
}

impl<T: Float, const M: usize, const N: usize> Div<Dual<Dual<T, M>, N>> for Dual<T, M> {
    type Output = Dual<Dual<T, M>, N>;
    #[inline(always)]
    fn div(self, rhs: Dual<Dual<T, M>, N>) -> Self::Output {
        Dual::constant(self) / rhs
    }
}

// ---------------------------------------------------------------- Sum, Product

impl<T: Copy + Num, const N: usize> Sum for Dual<T, N> {
    #[inline(always)]
    fn sum<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Dual::constant(T::zero()), |a, b| a + b)
    }
}

impl<'a, T: Copy + Num, const N: usize> Sum<&'a Dual<T, N>> for Dual<T, N> {
    #[inline(always)]
    fn sum<I: Iterator<Item = &'a Self>>(iter: I) -> Self {
        iter.fold(Dual::constant(T::zero()), |a, b| a + *b)
    }
}

impl<T: Copy + Num, const N: usize> Product for Dual<T, N> {
    #[inline(always)]
    fn product<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Dual::constant(T::one()), |a, b| a * b)
    }
}

impl<'a, T: Copy + Num, const N: usize> Product<&'a Dual<T, N>> for Dual<T, N> {
    #[inline(always)]
    fn product<I: Iterator<Item = &'a Self>>(iter: I) -> Self {
        iter.fold(Dual::constant(T::one()), |a, b| a * *b)
    }
}
