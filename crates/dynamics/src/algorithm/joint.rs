//! The joint motion `J(q)` in a sparse form for the recursive passes: a rotation about z
//! (DH joints) touches two components of a vector with 4 products, instead of the dense
//! 3x3 product of `liMi = placement * J(q)`. With the constant placement applied by mixed
//! f64-by-scalar products, `iXp = J(q)^-1 placement^-1` costs far fewer dual-by-dual products.

use crate::model::{Body, JointKind};
use crate::scalar::Real;
use crate::spatial::{Force, Inertia, Mat3, Motion, Transform, Vec3};

/// `J(q)` of one joint.
#[derive(Clone, Copy, Debug)]
pub(crate) enum JointXf<S> {
    /// Rotation about +z: cosine and sine.
    RevZ { c: S, s: S },
    /// Rotation about another axis.
    Rev { r: Mat3<S> },
    /// Translation `p = u q`.
    Prism { p: Vec3<S> },
}

impl<S: Real> JointXf<S> {
    #[inline(always)]
    pub(crate) fn new(b: &Body, q: S) -> Self {
        match b.kind {
            JointKind::Revolute if b.axis.0 == [0.0, 0.0, 1.0] => {
                let (s, c) = b.joint_angle(q).sin_cos();
                JointXf::RevZ { c, s }
            }
            JointKind::Revolute => JointXf::Rev {
                r: Mat3::rotation(&b.axis, b.joint_angle(q)),
            },
            JointKind::Prismatic => JointXf::Prism {
                p: b.axis.scale_s(q),
            },
        }
    }

    /// Motion from the joint's predecessor side into its frame: `J^-1 m`.
    #[inline(always)]
    pub(crate) fn act_inv_motion(&self, m: &Motion<S>) -> Motion<S> {
        match self {
            JointXf::RevZ { c, s } => Motion {
                angular: rz_t(*c, *s, &m.angular),
                linear: rz_t(*c, *s, &m.linear),
            },
            JointXf::Rev { r } => Motion {
                angular: r.tr_mul_vec(&m.angular),
                linear: r.tr_mul_vec(&m.linear),
            },
            JointXf::Prism { p } => Motion {
                angular: m.angular,
                linear: m.linear - p.cross(&m.angular),
            },
        }
    }

    /// Force from the joint frame to its predecessor side: `J f`.
    #[inline(always)]
    pub(crate) fn act_force(&self, f: &Force<S>) -> Force<S> {
        match self {
            JointXf::RevZ { c, s } => Force {
                angular: rz(*c, *s, &f.angular),
                linear: rz(*c, *s, &f.linear),
            },
            JointXf::Rev { r } => Force {
                angular: r.mul_vec(&f.angular),
                linear: r.mul_vec(&f.linear),
            },
            JointXf::Prism { p } => Force {
                angular: f.angular + p.cross(&f.linear),
                linear: f.linear,
            },
        }
    }
}

impl<S: Real> JointXf<S> {
    /// Inertia from the joint frame to its predecessor side: `J Y J^T`. About z, with
    /// `C = cos 2q`, `S = sin 2q`: `I'_xx = (a + e)/2 + C (a - e)/2 - S b`,
    /// `I'_yy = (a + e)/2 - C (a - e)/2 + S b`, `I'_xy = S (a - e)/2 + C b`,
    /// `I'_xz = c d - s f`, `I'_yz = s d + c f` (`a, b, d, e, f` = `I_xx, I_xy, I_xz, I_yy, I_yz`).
    #[inline(always)]
    pub(crate) fn act_inertia(&self, y: &Inertia<S>) -> Inertia<S> {
        match self {
            JointXf::RevZ { c, s } => {
                let (c, s) = (*c, *s);
                let m = &y.rot_origin.0;
                let (a, b, d, e, f, g) = (m[0][0], m[0][1], m[0][2], m[1][1], m[1][2], m[2][2]);
                let c2 = c.mul_r(c) - s.mul_r(s);
                let cs = c.mul_r(s);
                let s2 = cs + cs;
                let sum = a + e;
                let dif = (a - e).mul_f64(0.5);
                let xx = sum.mul_f64(0.5) + c2.mul_r(dif) - s2.mul_r(b);
                let yy = sum - xx;
                let xy = s2.mul_r(dif) + c2.mul_r(b);
                let xz = c.mul_r(d) - s.mul_r(f);
                let yz = s.mul_r(d) + c.mul_r(f);
                Inertia {
                    mass: y.mass,
                    first_moment: rz(c, s, &y.first_moment),
                    rot_origin: Mat3([[xx, xy, xz], [xy, yy, yz], [xz, yz, g]]),
                }
            }
            JointXf::Rev { r } => Transform::from_rotation(*r).act_inertia(y),
            JointXf::Prism { p } => Transform::from_translation(*p).act_inertia(y),
        }
    }
}

/// `Rz v`.
#[inline(always)]
fn rz<S: Real>(c: S, s: S, v: &Vec3<S>) -> Vec3<S> {
    Vec3([
        c.mul_r(v.0[0]) - s.mul_r(v.0[1]),
        s.mul_r(v.0[0]) + c.mul_r(v.0[1]),
        v.0[2],
    ])
}

/// `Rz^T v`.
#[inline(always)]
fn rz_t<S: Real>(c: S, s: S, v: &Vec3<S>) -> Vec3<S> {
    Vec3([
        c.mul_r(v.0[0]) + s.mul_r(v.0[1]),
        c.mul_r(v.0[1]) - s.mul_r(v.0[0]),
        v.0[2],
    ])
}
