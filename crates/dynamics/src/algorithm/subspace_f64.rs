//! The joint motion subspace `S` in the f64 kernels: `(u, 0)` revolute, `(0, u)` prismatic,
//! with the common case `u = +z` (every DH joint) spelled out, so `S qd`, `v x S qd`, `S . f`
//! and `I S` cost one to four operations instead of a general 6-vector product.

use crate::model::{Body, JointKind};
use crate::spatial::{Force, Inertia, Motion, Vec3};

/// Which form of `S` a body has (one branch per body in the kernels).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Subspace {
    /// Revolute about +z.
    RevZ,
    /// Revolute about another unit axis.
    Rev,
    /// Prismatic along a unit axis.
    Prism,
}

impl Subspace {
    #[inline(always)]
    pub(crate) fn of(b: &Body) -> Self {
        match b.kind {
            JointKind::Revolute if b.axis.0 == [0.0, 0.0, 1.0] => Subspace::RevZ,
            JointKind::Revolute => Subspace::Rev,
            JointKind::Prismatic => Subspace::Prism,
        }
    }
}

/// `v += S qd` and `a += S qdd + v x (S qd)` (Featherstone's velocity-product term; `v x S qd`
/// is the same with or without the `S qd` just added, since `S qd x S qd = 0`).
#[inline(always)]
pub(crate) fn add_joint_motion(
    kind: Subspace,
    u: &Vec3<f64>,
    v: &mut Motion<f64>,
    a: &mut Motion<f64>,
    qd: f64,
    qdd: f64,
) {
    match kind {
        Subspace::RevZ => {
            // w x (z qd) = (w_y, -w_x, 0) qd, likewise for the linear part.
            v.angular.0[2] += qd;
            a.angular.0[0] += v.angular.0[1] * qd;
            a.angular.0[1] -= v.angular.0[0] * qd;
            a.angular.0[2] += qdd;
            a.linear.0[0] += v.linear.0[1] * qd;
            a.linear.0[1] -= v.linear.0[0] * qd;
        }
        Subspace::Rev => {
            let uq = u.scale(qd);
            v.angular += uq;
            a.angular += u.scale(qdd) + v.angular.cross(&uq);
            a.linear += v.linear.cross(&uq);
        }
        Subspace::Prism => {
            let uq = u.scale(qd);
            v.linear += uq;
            a.linear += u.scale(qdd) + v.angular.cross(&uq);
        }
    }
}

/// `c = v x (S qd)` alone (the ABA bias acceleration), `v` the body velocity.
#[inline(always)]
pub(crate) fn velocity_product(
    kind: Subspace,
    u: &Vec3<f64>,
    v: &Motion<f64>,
    qd: f64,
) -> Motion<f64> {
    match kind {
        Subspace::RevZ => Motion {
            angular: Vec3([v.angular.0[1] * qd, -v.angular.0[0] * qd, 0.0]),
            linear: Vec3([v.linear.0[1] * qd, -v.linear.0[0] * qd, 0.0]),
        },
        Subspace::Rev => {
            let uq = u.scale(qd);
            Motion {
                angular: v.angular.cross(&uq),
                linear: v.linear.cross(&uq),
            }
        }
        Subspace::Prism => Motion {
            angular: Vec3::zeros(),
            linear: v.angular.cross(&u.scale(qd)),
        },
    }
}

/// `S^T f`.
#[inline(always)]
pub(crate) fn dot(kind: Subspace, u: &Vec3<f64>, f: &Force<f64>) -> f64 {
    match kind {
        Subspace::RevZ => f.angular.0[2],
        Subspace::Rev => u.dot(&f.angular),
        Subspace::Prism => u.dot(&f.linear),
    }
}

/// `S qdd` as a motion.
#[inline(always)]
pub(crate) fn motion(kind: Subspace, u: &Vec3<f64>, qdd: f64) -> Motion<f64> {
    match kind {
        Subspace::RevZ => Motion::new(Vec3([0.0, 0.0, qdd]), Vec3::zeros()),
        Subspace::Rev => Motion::new(u.scale(qdd), Vec3::zeros()),
        Subspace::Prism => Motion::new(Vec3::zeros(), u.scale(qdd)),
    }
}

/// `I S` for a rigid-body inertia `(m, h, I_o)`: revolute `(I_o u, u x h)`, prismatic
/// `(h x u, m u)`; about z the third column of `I_o` and `(-h_y, h_x, 0)`.
#[inline(always)]
pub(crate) fn inertia_times(kind: Subspace, u: &Vec3<f64>, y: &Inertia<f64>) -> Force<f64> {
    let h = &y.first_moment;
    match kind {
        Subspace::RevZ => Force {
            angular: Vec3([
                y.rot_origin.0[0][2],
                y.rot_origin.0[1][2],
                y.rot_origin.0[2][2],
            ]),
            linear: Vec3([-h.0[1], h.0[0], 0.0]),
        },
        Subspace::Rev => Force {
            angular: y.rot_origin.mul_vec(u),
            linear: u.cross(h),
        },
        Subspace::Prism => Force {
            angular: h.cross(u),
            linear: u.scale(y.mass),
        },
    }
}

/// `U = I^A S` for an articulated-body inertia: revolute `(A u, B^T u)`, prismatic
/// `(B u, C u)`; about z the third columns.
#[inline(always)]
pub(crate) fn art_times(
    kind: Subspace,
    u: &Vec3<f64>,
    y: &super::articulated::ArtInertia,
) -> Force<f64> {
    match kind {
        Subspace::RevZ => Force {
            angular: Vec3([y.a.0[0][2], y.a.0[1][2], y.a.0[2][2]]),
            linear: Vec3(y.b.0[2]),
        },
        Subspace::Rev => Force {
            angular: y.a.mul_vec(u),
            linear: y.b.tr_mul_vec(u),
        },
        Subspace::Prism => Force {
            angular: y.b.mul_vec(u),
            linear: y.c.mul_vec(u),
        },
    }
}
