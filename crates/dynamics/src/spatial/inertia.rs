//! Spatial inertia of a rigid body, stored about the frame origin so that sums need no division
//! (a massless body, like PUMA link 1, is fine).

use super::{Force, Mat3, Motion, Vec3};
use crate::scalar::{cst, re};
use core::ops::{Add, AddAssign};
use dual::Scalar;

/// Spatial inertia `(m, h, I_o)` in some frame: mass `m`, first moment `h = m c` (`c` the centre
/// of mass), and rotational inertia `I_o = I_c - m [c]x [c]x` about the frame origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia<S> {
    /// Mass.
    pub mass: S,
    /// First mass moment `m c`.
    pub first_moment: Vec3<S>,
    /// Rotational inertia about the frame origin.
    pub rot_origin: Mat3<S>,
}

impl<S: Scalar> Inertia<S> {
    /// The zero inertia.
    #[inline]
    pub fn zeros() -> Self {
        Inertia {
            mass: S::zero(),
            first_moment: Vec3::zeros(),
            rot_origin: Mat3::zeros(),
        }
    }

    /// From mass, centre of mass `c` and rotational inertia `I_c` about the centre of mass,
    /// all in this frame: `I_o = I_c - m [c]x^2` (parallel-axis theorem).
    pub fn from_com(mass: S, com: Vec3<S>, rot_com: Mat3<S>) -> Self {
        let cx = Mat3::skew(&com);
        Inertia {
            mass,
            first_moment: com.scale(mass),
            rot_origin: rot_com - (cx * cx).scale(mass),
        }
    }

    /// Converts `f64` parameters into this scalar.
    pub fn from_f64(i: &Inertia<f64>) -> Self {
        Inertia {
            mass: cst::<S>(i.mass),
            first_moment: Vec3::from_f64(&i.first_moment),
            rot_origin: Mat3::from_f64(&i.rot_origin),
        }
    }

    /// The centre of mass (zero for a massless body).
    pub fn com(&self) -> Vec3<S> {
        if re(self.mass) == 0.0 {
            Vec3::zeros()
        } else {
            self.first_moment.scale(S::one() / self.mass)
        }
    }

    /// Rotational inertia about the centre of mass: `I_c = I_o + m [c]x^2`.
    pub fn rot_com(&self) -> Mat3<S> {
        let c = self.com();
        let cx = Mat3::skew(&c);
        self.rot_origin + (cx * cx).scale(self.mass)
    }

    /// Momentum `I v = (I_o w + h x v, m v - h x w)` of the body moving with twist `v`.
    #[inline]
    pub fn mul_motion(&self, v: &Motion<S>) -> Force<S> {
        let h = &self.first_moment;
        Force {
            angular: self.rot_origin.mul_vec(&v.angular) + h.cross(&v.linear),
            linear: v.linear.scale(self.mass) - h.cross(&v.angular),
        }
    }

    /// Kinetic energy `1/2 v . (I v)`.
    #[inline]
    pub fn kinetic_energy(&self, v: &Motion<S>) -> S {
        v.dot(&self.mul_motion(v)) * cst::<S>(0.5)
    }

    /// Multiplies mass and inertia by `s` (same centre of mass).
    pub fn scale(&self, s: S) -> Self {
        Inertia {
            mass: self.mass * s,
            first_moment: self.first_moment.scale(s),
            rot_origin: self.rot_origin.scale(s),
        }
    }
}

impl<S: Scalar> Add for Inertia<S> {
    type Output = Self;
    #[inline]
    fn add(self, b: Self) -> Self {
        Inertia {
            mass: self.mass + b.mass,
            first_moment: self.first_moment + b.first_moment,
            rot_origin: self.rot_origin + b.rot_origin,
        }
    }
}

impl<S: Scalar> AddAssign for Inertia<S> {
    #[inline]
    fn add_assign(&mut self, b: Self) {
        self.mass += b.mass;
        self.first_moment += b.first_moment;
        self.rot_origin += b.rot_origin;
    }
}
