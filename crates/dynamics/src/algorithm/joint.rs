//! The joint motion `J(q)` in a sparse form for the recursive passes: a rotation about z
//! (DH joints) touches two components of a vector with 4 products, instead of the dense
//! 3x3 product of `liMi = placement * J(q)`. With the constant placement applied by mixed
//! f64-by-scalar products, `iXp = J(q)^-1 placement^-1` costs far fewer dual-by-dual products.

use crate::model::{Body, JointKind};
use crate::scalar::Real;
use crate::spatial::{Force, Mat3, Motion, Vec3};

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
    #[inline]
    pub(crate) fn new(b: &Body, q: S) -> Self {
        match b.kind {
            JointKind::Revolute if b.axis.0 == [0.0, 0.0, 1.0] => JointXf::RevZ {
                c: q.cos(),
                s: q.sin(),
            },
            JointKind::Revolute => JointXf::Rev {
                r: Mat3::rotation(&b.axis, q),
            },
            JointKind::Prismatic => JointXf::Prism {
                p: b.axis.scale_s(q),
            },
        }
    }

    /// Motion from the joint's predecessor side into its frame: `J^-1 m`.
    #[inline]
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
    #[inline]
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

/// `Rz v`.
#[inline]
fn rz<S: Real>(c: S, s: S, v: &Vec3<S>) -> Vec3<S> {
    Vec3([c * v.0[0] - s * v.0[1], s * v.0[0] + c * v.0[1], v.0[2]])
}

/// `Rz^T v`.
#[inline]
fn rz_t<S: Real>(c: S, s: S, v: &Vec3<S>) -> Vec3<S> {
    Vec3([c * v.0[0] + s * v.0[1], c * v.0[1] - s * v.0[0], v.0[2]])
}
