//! Articulated-body inertia for the ABA: a symmetric 6x6 operator in 3x3 blocks, mapping a
//! spatial acceleration `(w, v)` to a force `(n, f) = (A w + B v, B^T w + C v)` with `A`, `C`
//! symmetric. A rigid body `(m, h, I_o)` is `A = I_o`, `B = [h]x`, `C = m 1`.

use super::local::LocalXf;
use crate::spatial::{Force, Inertia, Mat3, Motion};
use core::ops::AddAssign;

/// Articulated-body inertia `[[A, B], [B^T, C]]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ArtInertia {
    pub(crate) a: Mat3<f64>,
    pub(crate) b: Mat3<f64>,
    pub(crate) c: Mat3<f64>,
}

impl ArtInertia {
    /// The zero operator (buffer initialisation).
    pub(crate) fn zeros() -> Self {
        ArtInertia {
            a: Mat3::zeros(),
            b: Mat3::zeros(),
            c: Mat3::zeros(),
        }
    }

    /// The rigid body `(m, h, I_o)`.
    #[inline(always)]
    pub(crate) fn from_rigid(y: &Inertia<f64>) -> Self {
        ArtInertia {
            a: y.rot_origin,
            b: Mat3::skew(&y.first_moment),
            c: Mat3::diagonal([y.mass; 3]),
        }
    }

    /// `I m`.
    #[inline(always)]
    pub(crate) fn mul_motion(&self, m: &Motion<f64>) -> Force<f64> {
        Force {
            angular: self.a.mul_vec(&m.angular) + self.b.mul_vec(&m.linear),
            linear: self.b.tr_mul_vec(&m.angular) + self.c.mul_vec(&m.linear),
        }
    }

    /// `I - U U^T / d` (the joint's degree of freedom taken out, Featherstone's `I^a`).
    #[inline(always)]
    pub(crate) fn sub_outer(&mut self, u: &Force<f64>, inv_d: f64) {
        let (un, uf) = (&u.angular.0, &u.linear.0);
        for i in 0..3 {
            let (sn, sf) = (un[i] * inv_d, uf[i] * inv_d);
            for j in 0..3 {
                self.a.0[i][j] -= sn * un[j];
                self.b.0[i][j] -= sn * uf[j];
                self.c.0[i][j] -= sf * uf[j];
            }
        }
    }

    /// `iXp^T I iXp`: the operator seen from the parent frame, for `iXp` = motion from the
    /// parent into this joint frame (`w' = E^T w`, `v' = E^T (v - t x w)`). First the
    /// rotation `E X E^T` of every block, then with `T = [t]x` (`[[1, 0], [-T, 1]]`):
    /// `A' = A - B T - (B T)^T - T C T`, `B' = B + T C`, `C' = C`.
    #[inline(always)]
    pub(crate) fn seen_from_parent(&self, x: &LocalXf) -> Self {
        let e = x.e;
        let et = e.transpose();
        let a = e * self.a * et;
        let b = e * self.b * et;
        let c = e * self.c * et;
        let tx = Mat3::skew(&x.t);
        let bt = b * tx;
        let ct = c * tx;
        ArtInertia {
            a: a - bt - bt.transpose() - tx * ct,
            b: b + tx * c,
            c,
        }
    }
}

impl AddAssign for ArtInertia {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        self.a += o.a;
        self.b += o.b;
        self.c += o.c;
    }
}
