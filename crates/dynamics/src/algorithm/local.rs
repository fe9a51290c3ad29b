//! The f64 fast path's joint placement: `liMi(q) = placement * J(q)` folded into one dense
//! rotation `E` and translation `t` per body, computed once per call (one `sin_cos` per
//! revolute joint) and shared by the RNEA, CRBA and ABA kernels of that call.
//!
//! For `f64` skipping structurally zero products does not pay (a branch costs more than a
//! multiplication), but applying the constant placement and the joint rotation as two
//! factors does: one dense `E^T v` (9 products) replaces `R^T v` plus `Rz^T v` (13), and the
//! fold itself costs 12 products for a rotation about z.

use super::subspace_f64::Subspace;
use crate::model::Body;
use crate::spatial::{Force, Inertia, Mat3, Motion, Vec3};

/// `liMi = (E, t)`: joint frame i in the parent joint frame, at the current `q_i`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LocalXf {
    /// Rotation `R_placement J_R(q)` (columns: joint-i axes in the parent frame).
    pub(crate) e: Mat3<f64>,
    /// Joint-i origin in the parent frame.
    pub(crate) t: Vec3<f64>,
    /// `cos q`, `sin q` of a revolute joint about z (1, 0 otherwise), for the factored
    /// inertia transform.
    pub(crate) cs: [f64; 2],
}

impl LocalXf {
    /// The identity (buffer initialisation).
    pub(crate) fn identity() -> Self {
        LocalXf {
            e: Mat3::identity(),
            t: Vec3::zeros(),
            cs: [1.0, 0.0],
        }
    }

    /// `placement * J(q)`. About +z: `E = R Rz(q)`, i.e. columns `c r0 + s r1`, `c r1 - s r0`,
    /// `r2` of `R = [r0 r1 r2]`; other axes by Rodrigues; prismatic: `t = p + R u q`.
    #[inline(always)]
    pub(crate) fn new(b: &Body, kind: Subspace, q: f64) -> Self {
        let p = b.placement.translation;
        match kind {
            Subspace::RevZ => {
                let (s, c) = super::sincos::sin_cos(b.joint_angle(q));
                Self::rev_z(b, c, s)
            }
            Subspace::Rev => LocalXf {
                e: b.placement.rotation * Mat3::rotation(&b.axis, b.joint_angle(q)),
                t: p,
                cs: [1.0, 0.0],
            },
            Subspace::Prism => LocalXf {
                e: b.placement.rotation,
                t: p + b.placement.rotation.mul_vec(&b.axis.scale(q)),
                cs: [1.0, 0.0],
            },
        }
    }

    /// [`new`](Self::new) of a joint about +z from `c = cos q`, `s = sin q`.
    #[inline(always)]
    pub(crate) fn rev_z(b: &Body, c: f64, s: f64) -> Self {
        let r = &b.placement.rotation.0;
        let mut e = [[0.0; 3]; 3];
        for k in 0..3 {
            e[k][0] = c * r[k][0] + s * r[k][1];
            e[k][1] = c * r[k][1] - s * r[k][0];
            e[k][2] = r[k][2];
        }
        LocalXf {
            e: Mat3(e),
            t: b.placement.translation,
            cs: [c, s],
        }
    }

    /// Motion from the parent frame into joint frame i: `w' = E^T w`, `v' = E^T (v - t x w)`.
    #[inline(always)]
    pub(crate) fn act_inv_motion(&self, m: &Motion<f64>) -> Motion<f64> {
        Motion {
            angular: self.e.tr_mul_vec(&m.angular),
            linear: self.e.tr_mul_vec(&(m.linear - self.t.cross(&m.angular))),
        }
    }

    /// Force from joint frame i into the parent frame: `f' = E f`, `n' = E n + t x f'`.
    #[inline(always)]
    pub(crate) fn act_force(&self, f: &Force<f64>) -> Force<f64> {
        let lin = self.e.mul_vec(&f.linear);
        Force {
            angular: self.e.mul_vec(&f.angular) + self.t.cross(&lin),
            linear: lin,
        }
    }

    /// The z component of the moment of [`act_force`](Self::act_force):
    /// `(E n)_z + t_x (E f)_y - t_y (E f)_x` (11 products instead of 24).
    #[inline(always)]
    pub(crate) fn force_moment_z(&self, f: &Force<f64>) -> f64 {
        let e = &self.e.0;
        let (n, l, t) = (&f.angular.0, &f.linear.0, &self.t.0);
        let lx = e[0][0] * l[0] + e[0][1] * l[1] + e[0][2] * l[2];
        let ly = e[1][0] * l[0] + e[1][1] * l[1] + e[1][2] * l[2];
        e[2][0] * n[0] + e[2][1] * n[1] + e[2][2] * n[2] + (t[0] * ly - t[1] * lx)
    }

    /// Inertia from joint frame i into the parent frame (symmetric `I_o`): with `c = E h`,
    /// `h' = c + m t`, `I' = E I E^T + (2 c.t + m |t|^2) 1 - (t c^T + c t^T) - m t t^T`
    /// (the parallel-axis terms `-[c]x[t]x - [t]x[c]x - m [t]x^2`).
    #[inline(always)]
    pub(crate) fn act_inertia(&self, y: &Inertia<f64>) -> Inertia<f64> {
        let e = &self.e.0;
        let io = &y.rot_origin.0;
        let m = y.mass;
        let t = &self.t.0;
        let c = self.e.mul_vec(&y.first_moment).0;
        // E I: 27 products; then only the upper triangle of (E I) E^T: 18 products.
        let mut ei = [[0.0; 3]; 3];
        for a in 0..3 {
            for k in 0..3 {
                ei[a][k] = e[a][0] * io[0][k] + e[a][1] * io[1][k] + e[a][2] * io[2][k];
            }
        }
        let diag = 2.0 * (c[0] * t[0] + c[1] * t[1] + c[2] * t[2])
            + m * (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
        let mut r = [[0.0; 3]; 3];
        for a in 0..3 {
            for b in a..3 {
                let mut x = ei[a][0] * e[b][0] + ei[a][1] * e[b][1] + ei[a][2] * e[b][2];
                x -= t[a] * c[b] + c[a] * t[b] + m * t[a] * t[b];
                if a == b {
                    x += diag;
                }
                r[a][b] = x;
                r[b][a] = x;
            }
        }
        Inertia {
            mass: m,
            first_moment: Vec3([c[0] + m * t[0], c[1] + m * t[1], c[2] + m * t[2]]),
            rot_origin: Mat3(r),
        }
    }
}
