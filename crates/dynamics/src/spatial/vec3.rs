//! A 3-vector over a generic scalar.

use crate::scalar::{cst, re};
use core::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};
use dual::Scalar;

/// A 3-vector `[x, y, z]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vec3<S>(pub [S; 3]);

impl<S: Scalar> Vec3<S> {
    /// The zero vector.
    #[inline]
    pub fn zeros() -> Self {
        Vec3([S::zero(); 3])
    }

    /// From components.
    #[inline]
    pub fn new(x: S, y: S, z: S) -> Self {
        Vec3([x, y, z])
    }

    /// Converts an `f64` vector (model parameter) into this scalar.
    #[inline]
    pub fn from_f64(v: &Vec3<f64>) -> Self {
        Vec3([cst::<S>(v.0[0]), cst::<S>(v.0[1]), cst::<S>(v.0[2])])
    }

    /// The real parts as `f64`.
    #[inline]
    pub fn to_f64(&self) -> Vec3<f64> {
        Vec3([re(self.0[0]), re(self.0[1]), re(self.0[2])])
    }

    /// Dot product `a . b`.
    #[inline]
    pub fn dot(&self, b: &Self) -> S {
        self.0[0] * b.0[0] + self.0[1] * b.0[1] + self.0[2] * b.0[2]
    }

    /// Cross product `a x b`.
    #[inline]
    pub fn cross(&self, b: &Self) -> Self {
        let a = &self.0;
        let b = &b.0;
        Vec3([
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ])
    }

    /// Euclidean norm.
    #[inline]
    pub fn norm(&self) -> S {
        self.dot(self).sqrt()
    }

    /// Multiplies every component by `s`.
    #[inline]
    pub fn scale(&self, s: S) -> Self {
        Vec3([self.0[0] * s, self.0[1] * s, self.0[2] * s])
    }

    /// True if every component's real part is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.0.iter().all(|c| re(*c).is_finite())
    }
}

impl<S: Scalar> Add for Vec3<S> {
    type Output = Self;
    #[inline]
    fn add(self, b: Self) -> Self {
        Vec3([self.0[0] + b.0[0], self.0[1] + b.0[1], self.0[2] + b.0[2]])
    }
}

impl<S: Scalar> Sub for Vec3<S> {
    type Output = Self;
    #[inline]
    fn sub(self, b: Self) -> Self {
        Vec3([self.0[0] - b.0[0], self.0[1] - b.0[1], self.0[2] - b.0[2]])
    }
}

impl<S: Scalar> Neg for Vec3<S> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Vec3([-self.0[0], -self.0[1], -self.0[2]])
    }
}

impl<S: Scalar> AddAssign for Vec3<S> {
    #[inline]
    fn add_assign(&mut self, b: Self) {
        for i in 0..3 {
            self.0[i] += b.0[i];
        }
    }
}

impl<S: Scalar> SubAssign for Vec3<S> {
    #[inline]
    fn sub_assign(&mut self, b: Self) {
        for i in 0..3 {
            self.0[i] -= b.0[i];
        }
    }
}

impl<S: Scalar> Mul<S> for Vec3<S> {
    type Output = Self;
    #[inline]
    fn mul(self, s: S) -> Self {
        self.scale(s)
    }
}
