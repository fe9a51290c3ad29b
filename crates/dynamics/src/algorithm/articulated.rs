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
    /// `A' = A - B T - (B T)^T - T C T`, `B' = B + T C = B - (C T)^T`, `C' = C`. The rows of
    /// `M T` are `m_i x t` and the columns of `T M` are `t x m_j`, 18 products each instead
    /// of the 27 of a dense product; symmetric blocks are formed on one triangle.
    #[inline(always)]
    pub(crate) fn seen_from_parent(&self, x: &LocalXf) -> Self {
        let e = &x.e.0;
        let a = sym_congruence(e, &self.a.0);
        let b = congruence(e, &self.b.0);
        let c = sym_congruence(e, &self.c.0);
        let t = &x.t.0;
        let bt = rows_cross(&b, t);
        let ct = rows_cross(&c, t);
        let mut a2 = [[0.0; 3]; 3];
        let mut b2 = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                b2[i][j] = b[i][j] - ct[j][i];
            }
        }
        // (T CT)_ij = row i of T . column j of CT, two products each.
        let tr = [[0.0, -t[2], t[1]], [t[2], 0.0, -t[0]], [-t[1], t[0], 0.0]];
        for i in 0..3 {
            for j in i..3 {
                let (k1, k2) = ((i + 1) % 3, (i + 2) % 3);
                let tct = tr[i][k1] * ct[k1][j] + tr[i][k2] * ct[k2][j];
                let v = a[i][j] - bt[i][j] - bt[j][i] - tct;
                a2[i][j] = v;
                a2[j][i] = v;
            }
        }
        ArtInertia {
            a: Mat3(a2),
            b: Mat3(b2),
            c: Mat3(c),
        }
    }
}

/// `E S E^T` of a symmetric `S` (27 + 18 products, exactly symmetric).
#[inline(always)]
fn sym_congruence(e: &[[f64; 3]; 3], s: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let es = mat_mul(e, s);
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in i..3 {
            let v = es[i][0] * e[j][0] + es[i][1] * e[j][1] + es[i][2] * e[j][2];
            r[i][j] = v;
            r[j][i] = v;
        }
    }
    r
}

/// `E M E^T` of a general `M`.
#[inline(always)]
fn congruence(e: &[[f64; 3]; 3], m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let em = mat_mul(e, m);
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = em[i][0] * e[j][0] + em[i][1] * e[j][1] + em[i][2] * e[j][2];
        }
    }
    r
}

#[inline(always)]
fn mat_mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    r
}

/// `M [t]x`: row i is `m_i x t`.
#[inline(always)]
fn rows_cross(m: &[[f64; 3]; 3], t: &[f64; 3]) -> [[f64; 3]; 3] {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        let w = &m[i];
        r[i] = [
            w[1] * t[2] - w[2] * t[1],
            w[2] * t[0] - w[0] * t[2],
            w[0] * t[1] - w[1] * t[0],
        ];
    }
    r
}

impl AddAssign for ArtInertia {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        self.a += o.a;
        self.b += o.b;
        self.c += o.c;
    }
}
