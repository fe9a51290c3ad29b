//! Spatial force vectors (wrenches, momenta): moment `n` about the frame origin and force `f`.

use super::Vec3;
use core::ops::{Add, AddAssign, Neg, Sub, SubAssign};
use dual::Scalar;

/// A spatial force `(n, f)`: moment about the frame origin and resultant force, both in the
/// same frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Force<S> {
    /// Moment about the frame origin.
    pub angular: Vec3<S>,
    /// Resultant force.
    pub linear: Vec3<S>,
}

impl<S: Scalar> Force<S> {
    /// The zero force.
    #[inline]
    pub fn zeros() -> Self {
        Force {
            angular: Vec3::zeros(),
            linear: Vec3::zeros(),
        }
    }

    /// From moment and force.
    #[inline]
    pub fn new(angular: Vec3<S>, linear: Vec3<S>) -> Self {
        Force { angular, linear }
    }
}

impl<S: Scalar> Add for Force<S> {
    type Output = Self;
    #[inline]
    fn add(self, b: Self) -> Self {
        Force {
            angular: self.angular + b.angular,
            linear: self.linear + b.linear,
        }
    }
}

impl<S: Scalar> Sub for Force<S> {
    type Output = Self;
    #[inline]
    fn sub(self, b: Self) -> Self {
        Force {
            angular: self.angular - b.angular,
            linear: self.linear - b.linear,
        }
    }
}

impl<S: Scalar> AddAssign for Force<S> {
    #[inline]
    fn add_assign(&mut self, b: Self) {
        self.angular += b.angular;
        self.linear += b.linear;
    }
}

impl<S: Scalar> SubAssign for Force<S> {
    #[inline]
    fn sub_assign(&mut self, b: Self) {
        self.angular -= b.angular;
        self.linear -= b.linear;
    }
}

impl<S: Scalar> Neg for Force<S> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Force {
            angular: -self.angular,
            linear: -self.linear,
        }
    }
}
