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
    #[inline(always)]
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
    #[inline(always)]
    pub fn mul_motion(&self, v: &Motion<S>) -> Force<S> {
        let h = &self.first_moment;
        Force {
            angular: self.rot_origin.mul_vec(&v.angular) + h.cross(&v.linear),
            linear: v.linear.scale(self.mass) - h.cross(&v.angular),
        }
    }

    /// Kinetic energy `1/2 v . (I v)`.
    #[inline(always)]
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

/// A spatial inertia about its centre of mass, axes as in its frame: mass `m`, centre `c` and
/// rotational inertia `I_c`, for the recursions that evaluate `I a + v x* I v` there (where the
/// linear momentum's own cross product `u_c x m u_c` vanishes; see
/// the chain passes in `derivatives/`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct CentralInertia {
    pub(crate) mass: f64,
    pub(crate) com: Vec3<f64>,
    pub(crate) rot_com: Mat3<f64>,
}

impl CentralInertia {
    /// `None` for a first moment without mass (no centre of mass exists); a massless body
    /// without one has `c = 0`, `I_c = I_o`.
    pub(crate) fn of(i: &Inertia<f64>) -> Option<Self> {
        if i.mass == 0.0 && i.first_moment.0 != [0.0; 3] {
            return None;
        }
        Some(CentralInertia {
            mass: i.mass,
            com: i.com(),
            rot_com: i.rot_com(),
        })
    }
}

impl<S: Scalar> Add for Inertia<S> {
    type Output = Self;
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        Inertia {
            mass: self.mass + b.mass,
            first_moment: self.first_moment + b.first_moment,
            rot_origin: self.rot_origin + b.rot_origin,
        }
    }
}

impl<S: Scalar> AddAssign for Inertia<S> {
    #[inline(always)]
    fn add_assign(&mut self, b: Self) {
        self.mass += b.mass;
        self.first_moment += b.first_moment;
        self.rot_origin += b.rot_origin;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The central form recovers the parameters `from_com` was given, and refuses a first
    /// moment without mass.
    #[test]
    fn central_inertia_round_trip() {
        let ic = Mat3([[0.3, 0.01, -0.02], [0.01, 0.2, 0.03], [-0.02, 0.03, 0.25]]);
        let c = Vec3([-0.36, 0.006, 0.23]);
        let y = CentralInertia::of(&Inertia::from_com(17.4, c, ic)).expect("has a centre");
        assert_eq!(y.mass, 17.4);
        for k in 0..3 {
            assert!((y.com.0[k] - c.0[k]).abs() < 1e-15);
            for j in 0..3 {
                assert!((y.rot_com.0[k][j] - ic.0[k][j]).abs() < 1e-14);
            }
        }
        let massless = CentralInertia::of(&Inertia::from_com(0.0, c, ic)).expect("h = 0");
        assert_eq!((massless.com, massless.rot_com), (Vec3::zeros(), ic));
        let unphysical = Inertia {
            first_moment: Vec3([0.0, 0.1, 0.0]),
            ..Inertia::from_com(0.0, c, ic)
        };
        assert_eq!(CentralInertia::of(&unphysical), None);
    }
}
