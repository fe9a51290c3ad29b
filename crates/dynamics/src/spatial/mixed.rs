//! Products of constant (`f64`) spatial quantities with generic ones: model parameters times
//! state-dependent values, without promoting the constants to dual numbers.

use super::{Force, Inertia, Mat3, Motion, Transform, Vec3};
use crate::scalar::Real;

impl Vec3<f64> {
    /// `self . v`.
    #[inline]
    pub fn dot_s<S: Real>(&self, v: &Vec3<S>) -> S {
        v.0[0].mul_f64(self.0[0]) + v.0[1].mul_f64(self.0[1]) + v.0[2].mul_f64(self.0[2])
    }

    /// `self x v`.
    #[inline]
    pub fn cross_s<S: Real>(&self, b: &Vec3<S>) -> Vec3<S> {
        let a = &self.0;
        let b = &b.0;
        Vec3([
            b[2].mul_f64(a[1]) - b[1].mul_f64(a[2]),
            b[0].mul_f64(a[2]) - b[2].mul_f64(a[0]),
            b[1].mul_f64(a[0]) - b[0].mul_f64(a[1]),
        ])
    }

    /// `self * s`.
    #[inline]
    pub fn scale_s<S: Real>(&self, s: S) -> Vec3<S> {
        Vec3([
            s.mul_f64(self.0[0]),
            s.mul_f64(self.0[1]),
            s.mul_f64(self.0[2]),
        ])
    }
}

impl Mat3<f64> {
    /// `self v`.
    #[inline]
    pub fn mul_vec_s<S: Real>(&self, v: &Vec3<S>) -> Vec3<S> {
        let m = &self.0;
        let mut r = [S::zero(); 3];
        for (i, ri) in r.iter_mut().enumerate() {
            *ri = v.0[0].mul_f64(m[i][0]) + v.0[1].mul_f64(m[i][1]) + v.0[2].mul_f64(m[i][2]);
        }
        Vec3(r)
    }

    /// `self b`.
    #[inline]
    pub fn mul_mat_s<S: Real>(&self, b: &Mat3<S>) -> Mat3<S> {
        let a = &self.0;
        let mut r = Mat3::<S>::zeros();
        for i in 0..3 {
            for j in 0..3 {
                r.0[i][j] = b.0[0][j].mul_f64(a[i][0])
                    + b.0[1][j].mul_f64(a[i][1])
                    + b.0[2][j].mul_f64(a[i][2]);
            }
        }
        r
    }
}

impl Transform<f64> {
    /// Composition `self * t = (R1 R2, R1 p2 + p1)` with a generic `t`.
    #[inline]
    pub fn compose_s<S: Real>(&self, t: &Transform<S>) -> Transform<S> {
        let p = self.rotation.mul_vec_s(&t.translation);
        Transform {
            rotation: self.rotation.mul_mat_s(&t.rotation),
            translation: Vec3([
                p.0[0] + S::from_f64_const(self.translation.0[0]),
                p.0[1] + S::from_f64_const(self.translation.0[1]),
                p.0[2] + S::from_f64_const(self.translation.0[2]),
            ]),
        }
    }
}

impl Inertia<f64> {
    /// Momentum `I v = (I_o w + h x v, m v - h x w)` of a constant inertia.
    #[inline]
    pub fn mul_motion_s<S: Real>(&self, v: &Motion<S>) -> Force<S> {
        let h = &self.first_moment;
        Force {
            angular: self.rot_origin.mul_vec_s(&v.angular) + h.cross_s(&v.linear),
            linear: Vec3([
                v.linear.0[0].mul_f64(self.mass),
                v.linear.0[1].mul_f64(self.mass),
                v.linear.0[2].mul_f64(self.mass),
            ]) - h.cross_s(&v.angular),
        }
    }
}

/// `f64` constant into a generic scalar (local helper trait to keep call sites short).
trait FromConst {
    fn from_f64_const(x: f64) -> Self;
}

impl<S: Real> FromConst for S {
    #[inline(always)]
    fn from_f64_const(x: f64) -> Self {
        crate::scalar::cst(x)
    }
}

impl Mat3<f64> {
    /// `self^T v`.
    #[inline]
    pub fn tr_mul_vec_s<S: Real>(&self, v: &Vec3<S>) -> Vec3<S> {
        let m = &self.0;
        let mut r = [S::zero(); 3];
        for (j, rj) in r.iter_mut().enumerate() {
            *rj = v.0[0].mul_f64(m[0][j]) + v.0[1].mul_f64(m[1][j]) + v.0[2].mul_f64(m[2][j]);
        }
        Vec3(r)
    }
}

impl Transform<f64> {
    /// Motion from a to b for a constant `aMb`: `w' = R^T w`, `v' = R^T (v - p x w)`.
    #[inline]
    pub fn act_inv_motion_s<S: Real>(&self, m: &Motion<S>) -> Motion<S> {
        let w = self.rotation.tr_mul_vec_s(&m.angular);
        let v = self
            .rotation
            .tr_mul_vec_s(&(m.linear - self.translation.cross_s(&m.angular)));
        Motion {
            angular: w,
            linear: v,
        }
    }

    /// Force from b to a for a constant `aMb`: `f' = R f`, `n' = R n + p x f'`.
    #[inline]
    pub fn act_force_s<S: Real>(&self, f: &Force<S>) -> Force<S> {
        let lin = self.rotation.mul_vec_s(&f.linear);
        let ang = self.rotation.mul_vec_s(&f.angular) + self.translation.cross_s(&lin);
        Force {
            angular: ang,
            linear: lin,
        }
    }
}
