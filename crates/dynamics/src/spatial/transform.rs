//! Rigid transforms `aMb = (R, p)`: a point with coordinates `x_b` in frame b has coordinates
//! `x_a = R x_b + p` in frame a (Pinocchio's SE3 convention).

use super::{Force, Inertia, Mat3, Motion, Vec3};
use core::ops::Mul;
use dual::Scalar;

/// A rigid transform `aMb`: rotation `R` (columns are b's axes in a) and translation `p`
/// (b's origin in a).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform<S> {
    /// Rotation.
    pub rotation: Mat3<S>,
    /// Translation.
    pub translation: Vec3<S>,
}

impl<S: Scalar> Transform<S> {
    /// The identity.
    #[inline]
    pub fn identity() -> Self {
        Transform {
            rotation: Mat3::identity(),
            translation: Vec3::zeros(),
        }
    }

    /// From rotation and translation.
    #[inline]
    pub fn new(rotation: Mat3<S>, translation: Vec3<S>) -> Self {
        Transform {
            rotation,
            translation,
        }
    }

    /// A pure translation.
    #[inline]
    pub fn from_translation(p: Vec3<S>) -> Self {
        Transform {
            rotation: Mat3::identity(),
            translation: p,
        }
    }

    /// A pure rotation.
    #[inline]
    pub fn from_rotation(r: Mat3<S>) -> Self {
        Transform {
            rotation: r,
            translation: Vec3::zeros(),
        }
    }

    /// Converts an `f64` transform into this scalar.
    #[inline]
    pub fn from_f64(t: &Transform<f64>) -> Self {
        Transform {
            rotation: Mat3::from_f64(&t.rotation),
            translation: Vec3::from_f64(&t.translation),
        }
    }

    /// The real parts as `f64`.
    #[inline]
    pub fn to_f64(&self) -> Transform<f64> {
        Transform {
            rotation: self.rotation.to_f64(),
            translation: self.translation.to_f64(),
        }
    }

    /// The inverse `bMa = (R^T, -R^T p)`.
    #[inline]
    pub fn inverse(&self) -> Self {
        let rt = self.rotation.transpose();
        Transform {
            rotation: rt,
            translation: -rt.mul_vec(&self.translation),
        }
    }

    /// Maps a point from b to a: `R x + p`.
    #[inline]
    pub fn act_point(&self, x: &Vec3<S>) -> Vec3<S> {
        self.rotation.mul_vec(x) + self.translation
    }

    /// Motion from b to a: `w' = R w`, `v' = R v + p x (R w)`.
    #[inline]
    pub fn act_motion(&self, m: &Motion<S>) -> Motion<S> {
        let w = self.rotation.mul_vec(&m.angular);
        let v = self.rotation.mul_vec(&m.linear) + self.translation.cross(&w);
        Motion {
            angular: w,
            linear: v,
        }
    }

    /// Motion from a to b: `w' = R^T w`, `v' = R^T (v - p x w)`.
    #[inline]
    pub fn act_inv_motion(&self, m: &Motion<S>) -> Motion<S> {
        let w = self.rotation.tr_mul_vec(&m.angular);
        let v = self
            .rotation
            .tr_mul_vec(&(m.linear - self.translation.cross(&m.angular)));
        Motion {
            angular: w,
            linear: v,
        }
    }

    /// Force from b to a: `f' = R f`, `n' = R n + p x (R f)`.
    #[inline]
    pub fn act_force(&self, f: &Force<S>) -> Force<S> {
        let lin = self.rotation.mul_vec(&f.linear);
        let ang = self.rotation.mul_vec(&f.angular) + self.translation.cross(&lin);
        Force {
            angular: ang,
            linear: lin,
        }
    }

    /// Force from a to b: `f' = R^T f`, `n' = R^T (n - p x f)`.
    #[inline]
    pub fn act_inv_force(&self, f: &Force<S>) -> Force<S> {
        let lin = self.rotation.tr_mul_vec(&f.linear);
        let ang = self
            .rotation
            .tr_mul_vec(&(f.angular - self.translation.cross(&f.linear)));
        Force {
            angular: ang,
            linear: lin,
        }
    }

    /// Inertia from b to a: `m' = m`, `h' = R h + m p`,
    /// `I' = R I R^T - [R h]x [p]x - [p]x [R h]x - m [p]x [p]x`.
    pub fn act_inertia(&self, i: &Inertia<S>) -> Inertia<S> {
        let rh = self.rotation.mul_vec(&i.first_moment);
        let p = &self.translation;
        let px = Mat3::skew(p);
        let rhx = Mat3::skew(&rh);
        let rot =
            i.rot_origin.congruence(&self.rotation) - rhx * px - px * rhx - (px * px).scale(i.mass);
        Inertia {
            mass: i.mass,
            first_moment: rh + p.scale(i.mass),
            rot_origin: rot,
        }
    }

    /// True if every entry's real part is finite.
    pub fn is_finite(&self) -> bool {
        self.rotation.is_finite() && self.translation.is_finite()
    }
}

impl Transform<f64> {
    /// The 4x4 homogeneous matrix `[R p; 0 1]`.
    pub fn to_homogeneous(&self) -> nalgebra::Matrix4<f64> {
        let r = &self.rotation.0;
        let p = &self.translation.0;
        nalgebra::Matrix4::new(
            r[0][0], r[0][1], r[0][2], p[0], r[1][0], r[1][1], r[1][2], p[1], r[2][0], r[2][1],
            r[2][2], p[2], 0.0, 0.0, 0.0, 1.0,
        )
    }

    /// Rotation about the x axis.
    pub fn rot_x(angle: f64) -> Self {
        Self::from_rotation(Mat3::rotation(&Vec3([1.0, 0.0, 0.0]), angle))
    }

    /// Rotation about the z axis.
    pub fn rot_z(angle: f64) -> Self {
        Self::from_rotation(Mat3::rotation(&Vec3([0.0, 0.0, 1.0]), angle))
    }

    /// Translation along x.
    pub fn trans_x(d: f64) -> Self {
        Self::from_translation(Vec3([d, 0.0, 0.0]))
    }

    /// Translation along z.
    pub fn trans_z(d: f64) -> Self {
        Self::from_translation(Vec3([0.0, 0.0, d]))
    }

    /// From roll-pitch-yaw (URDF convention `R = Rz(yaw) Ry(pitch) Rx(roll)`) and translation.
    pub fn from_rpy_xyz(rpy: [f64; 3], xyz: [f64; 3]) -> Self {
        let rx = Mat3::rotation(&Vec3([1.0, 0.0, 0.0]), rpy[0]);
        let ry = Mat3::rotation(&Vec3([0.0, 1.0, 0.0]), rpy[1]);
        let rz = Mat3::rotation(&Vec3([0.0, 0.0, 1.0]), rpy[2]);
        Transform {
            rotation: rz * ry * rx,
            translation: Vec3(xyz),
        }
    }
}

impl<S: Scalar> Mul for Transform<S> {
    type Output = Self;
    /// Composition `aMc = aMb * bMc = (R1 R2, R1 p2 + p1)`.
    #[inline]
    fn mul(self, b: Self) -> Self {
        Transform {
            rotation: self.rotation * b.rotation,
            translation: self.rotation.mul_vec(&b.translation) + self.translation,
        }
    }
}
