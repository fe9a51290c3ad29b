//! A 3x3 matrix over a generic scalar (row-major).

use super::Vec3;
use crate::scalar::{cst, re};
use core::ops::{Add, AddAssign, Mul, Sub};
use dual::Scalar;

/// A 3x3 matrix, `m.0[row][col]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mat3<S>(pub [[S; 3]; 3]);

impl<S: Scalar> Mat3<S> {
    /// The zero matrix.
    #[inline]
    pub fn zeros() -> Self {
        Mat3([[S::zero(); 3]; 3])
    }

    /// The identity.
    #[inline]
    pub fn identity() -> Self {
        let (o, z) = (S::one(), S::zero());
        Mat3([[o, z, z], [z, o, z], [z, z, o]])
    }

    /// A diagonal matrix.
    #[inline]
    pub fn diagonal(d: [S; 3]) -> Self {
        let z = S::zero();
        Mat3([[d[0], z, z], [z, d[1], z], [z, z, d[2]]])
    }

    /// Converts an `f64` matrix (model parameter) into this scalar.
    #[inline]
    pub fn from_f64(m: &Mat3<f64>) -> Self {
        let mut r = Self::zeros();
        for i in 0..3 {
            for j in 0..3 {
                r.0[i][j] = cst::<S>(m.0[i][j]);
            }
        }
        r
    }

    /// The real parts as `f64`.
    #[inline]
    pub fn to_f64(&self) -> Mat3<f64> {
        let mut r = Mat3::<f64>::zeros();
        for i in 0..3 {
            for j in 0..3 {
                r.0[i][j] = re(self.0[i][j]);
            }
        }
        r
    }

    /// The skew-symmetric cross-product matrix `[v]x`, with `[v]x w = v x w`.
    #[inline]
    pub fn skew(v: &Vec3<S>) -> Self {
        let z = S::zero();
        let [x, y, w] = v.0;
        Mat3([[z, -w, y], [w, z, -x], [-y, x, z]])
    }

    /// Rotation by `angle` about the unit `axis` (Rodrigues:
    /// `R = I + sin(t) [u]x + (1 - cos(t)) [u]x^2`).
    #[inline]
    pub fn rotation(axis: &Vec3<f64>, angle: S) -> Self {
        let (s, c) = (angle.sin(), angle.cos());
        let [x, y, z] = axis.0;
        // Exact coordinate axes avoid round-off in the zero entries.
        if x == 0.0 && y == 0.0 && (z == 1.0 || z == -1.0) {
            let s = if z > 0.0 { s } else { -s };
            let (o, zz) = (S::one(), S::zero());
            return Mat3([[c, -s, zz], [s, c, zz], [zz, zz, o]]);
        }
        if y == 0.0 && z == 0.0 && (x == 1.0 || x == -1.0) {
            let s = if x > 0.0 { s } else { -s };
            let (o, zz) = (S::one(), S::zero());
            return Mat3([[o, zz, zz], [zz, c, -s], [zz, s, c]]);
        }
        if x == 0.0 && z == 0.0 && (y == 1.0 || y == -1.0) {
            let s = if y > 0.0 { s } else { -s };
            let (o, zz) = (S::one(), S::zero());
            return Mat3([[c, zz, s], [zz, o, zz], [-s, zz, c]]);
        }
        let u = Vec3::<S>::from_f64(axis);
        let k = Mat3::skew(&u);
        let k2 = k * k;
        let one_c = S::one() - c;
        let mut r = Self::identity();
        for i in 0..3 {
            for j in 0..3 {
                r.0[i][j] += s * k.0[i][j] + one_c * k2.0[i][j];
            }
        }
        r
    }

    /// Transpose.
    #[inline]
    pub fn transpose(&self) -> Self {
        let m = &self.0;
        Mat3([
            [m[0][0], m[1][0], m[2][0]],
            [m[0][1], m[1][1], m[2][1]],
            [m[0][2], m[1][2], m[2][2]],
        ])
    }

    /// Matrix-vector product `M v`.
    #[inline]
    pub fn mul_vec(&self, v: &Vec3<S>) -> Vec3<S> {
        let m = &self.0;
        let v = &v.0;
        Vec3([
            m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
        ])
    }

    /// Transposed matrix-vector product `M^T v`.
    #[inline]
    pub fn tr_mul_vec(&self, v: &Vec3<S>) -> Vec3<S> {
        let m = &self.0;
        let v = &v.0;
        Vec3([
            m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
            m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
            m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
        ])
    }

    /// Multiplies every entry by `s`.
    #[inline]
    pub fn scale(&self, s: S) -> Self {
        let mut r = *self;
        for row in r.0.iter_mut() {
            for e in row.iter_mut() {
                *e *= s;
            }
        }
        r
    }

    /// The congruence `R M R^T` (rotating a tensor into another frame).
    #[inline]
    pub fn congruence(&self, r: &Mat3<S>) -> Self {
        *r * *self * r.transpose()
    }

    /// True if every entry's real part is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.0.iter().flatten().all(|c| re(*c).is_finite())
    }
}

impl<S: Scalar> Mul for Mat3<S> {
    type Output = Self;
    #[inline]
    fn mul(self, b: Self) -> Self {
        let mut r = Self::zeros();
        for i in 0..3 {
            for j in 0..3 {
                r.0[i][j] =
                    self.0[i][0] * b.0[0][j] + self.0[i][1] * b.0[1][j] + self.0[i][2] * b.0[2][j];
            }
        }
        r
    }
}

impl<S: Scalar> Add for Mat3<S> {
    type Output = Self;
    #[inline]
    fn add(self, b: Self) -> Self {
        let mut r = self;
        r += b;
        r
    }
}

impl<S: Scalar> AddAssign for Mat3<S> {
    #[inline]
    fn add_assign(&mut self, b: Self) {
        for i in 0..3 {
            for j in 0..3 {
                self.0[i][j] += b.0[i][j];
            }
        }
    }
}

impl<S: Scalar> Sub for Mat3<S> {
    type Output = Self;
    #[inline]
    fn sub(self, b: Self) -> Self {
        let mut r = self;
        for i in 0..3 {
            for j in 0..3 {
                r.0[i][j] -= b.0[i][j];
            }
        }
        r
    }
}
