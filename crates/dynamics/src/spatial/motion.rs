//! Spatial motion vectors (twists, spatial accelerations): angular part `w`, linear part `v`
//! of the frame origin.

use super::{Force, Vec3};
use core::ops::{Add, AddAssign, Neg, Sub};
use dual::Scalar;

/// A spatial motion vector `(w, v)`, both expressed in the same frame; `v` is the velocity of
/// the point at that frame's origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion<S> {
    /// Angular part.
    pub angular: Vec3<S>,
    /// Linear part (at the frame origin).
    pub linear: Vec3<S>,
}

impl<S: Scalar> Motion<S> {
    /// The zero motion.
    #[inline]
    pub fn zeros() -> Self {
        Motion {
            angular: Vec3::zeros(),
            linear: Vec3::zeros(),
        }
    }

    /// From angular and linear parts.
    #[inline]
    pub fn new(angular: Vec3<S>, linear: Vec3<S>) -> Self {
        Motion { angular, linear }
    }

    /// Multiplies both parts by `s`.
    #[inline]
    pub fn scale(&self, s: S) -> Self {
        Motion {
            angular: self.angular.scale(s),
            linear: self.linear.scale(s),
        }
    }

    /// Motion cross product `self x_m m = (w x w', w x v' + v x w')` (Featherstone's `crm`).
    #[inline]
    pub fn cross_motion(&self, m: &Motion<S>) -> Motion<S> {
        Motion {
            angular: self.angular.cross(&m.angular),
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
        }
    }

    /// Force cross product `self x_f f = (w x n + v x f, w x f)` (Featherstone's `crf`).
    #[inline]
    pub fn cross_force(&self, f: &Force<S>) -> Force<S> {
        Force {
            angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
            linear: self.angular.cross(&f.linear),
        }
    }

    /// The power pairing `m . f = w . n + v . f`.
    #[inline]
    pub fn dot(&self, f: &Force<S>) -> S {
        self.angular.dot(&f.angular) + self.linear.dot(&f.linear)
    }
}

impl<S: Scalar> Add for Motion<S> {
    type Output = Self;
    #[inline]
    fn add(self, b: Self) -> Self {
        Motion {
            angular: self.angular + b.angular,
            linear: self.linear + b.linear,
        }
    }
}

impl<S: Scalar> Sub for Motion<S> {
    type Output = Self;
    #[inline]
    fn sub(self, b: Self) -> Self {
        Motion {
            angular: self.angular - b.angular,
            linear: self.linear - b.linear,
        }
    }
}

impl<S: Scalar> AddAssign for Motion<S> {
    #[inline]
    fn add_assign(&mut self, b: Self) {
        self.angular += b.angular;
        self.linear += b.linear;
    }
}

impl<S: Scalar> Neg for Motion<S> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Motion {
            angular: -self.angular,
            linear: -self.linear,
        }
    }
}
