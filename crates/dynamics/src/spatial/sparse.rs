//! [`ConstXf`]: a constant placement `aMb = (R, p)` (model parameter) prepared for the hot
//! loops. Axis-aligned rotations (DH twists of `0, +-pi/2, pi`, most URDF joints) are stored as
//! signed permutations, so `R v` costs no product at all, and zero translation components are
//! skipped. On a `Dual<f64, N>` every skipped product saves `N + 1` multiplications.

use super::{Force, Inertia, Mat3, Motion, Vec3};
use crate::scalar::Real;

/// Entries within this distance of `0` or `+-1` are snapped when detecting a signed
/// permutation (e.g. `cos(pi/2) = 6.1e-17` from a DH twist).
const SNAP: f64 = 4.0 * f64::EPSILON;

/// A constant rotation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum ConstRot {
    /// `R[i][col[i]] = -1` if `neg[i]` else `1`, every other entry zero.
    Perm { col: [usize; 3], neg: [bool; 3] },
    /// A general rotation.
    General(Mat3<f64>),
}

/// A constant rigid transform `aMb` with sparse products.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ConstXf {
    rot: ConstRot,
    /// The dense rotation, for scalars where skipping products does not pay.
    dense: Mat3<f64>,
    p: [f64; 3],
}

#[inline(always)]
fn sgn<S: Real>(neg: bool, x: S) -> S {
    // `mul_f64(-1)` rather than `Neg`: the same cost, and it stays inlined for nested duals.
    if neg { x.mul_f64(-1.0) } else { x }
}

/// `c * x`, skipping the product (and its `N + 1` dual multiplications) when `c == 0` for
/// dual scalars.
#[inline(always)]
pub(crate) fn mulc<S: Real>(c: f64, x: S) -> S {
    if S::SKIP_ZEROS && c == 0.0 {
        S::zero()
    } else {
        x.mul_f64(c)
    }
}

/// `p x w` for a constant `p`, skipping zero components.
#[inline(always)]
pub(crate) fn cross_c<S: Real>(p: &[f64; 3], w: &Vec3<S>) -> Vec3<S> {
    let w = &w.0;
    Vec3([
        mulc(p[1], w[2]) - mulc(p[2], w[1]),
        mulc(p[2], w[0]) - mulc(p[0], w[2]),
        mulc(p[0], w[1]) - mulc(p[1], w[0]),
    ])
}

impl ConstRot {
    fn new(m: &Mat3<f64>) -> Self {
        let mut col = [0usize; 3];
        let mut neg = [false; 3];
        let mut used = [false; 3];
        for i in 0..3 {
            let mut found = None;
            for j in 0..3 {
                let x = m.0[i][j];
                if (x.abs() - 1.0).abs() <= SNAP {
                    if found.is_some() {
                        return ConstRot::General(*m);
                    }
                    found = Some((j, x < 0.0));
                } else if x.abs() > SNAP {
                    return ConstRot::General(*m);
                }
            }
            match found {
                Some((j, n)) if !used[j] => {
                    used[j] = true;
                    col[i] = j;
                    neg[i] = n;
                }
                _ => return ConstRot::General(*m),
            }
        }
        ConstRot::Perm { col, neg }
    }

    /// `R v`.
    #[inline(always)]
    pub(crate) fn mul_vec<S: Real>(&self, v: &Vec3<S>) -> Vec3<S> {
        match self {
            ConstRot::Perm { col, neg } => Vec3([
                sgn(neg[0], v.0[col[0]]),
                sgn(neg[1], v.0[col[1]]),
                sgn(neg[2], v.0[col[2]]),
            ]),
            ConstRot::General(m) => m.mul_vec_s(v),
        }
    }

    /// `R^T v`.
    #[inline(always)]
    pub(crate) fn tr_mul_vec<S: Real>(&self, v: &Vec3<S>) -> Vec3<S> {
        match self {
            ConstRot::Perm { col, neg } => {
                let mut r = [S::zero(); 3];
                for i in 0..3 {
                    r[col[i]] = sgn(neg[i], v.0[i]);
                }
                Vec3(r)
            }
            ConstRot::General(m) => m.tr_mul_vec_s(v),
        }
    }

    /// The congruence `R I R^T` of a symmetric matrix.
    #[inline(always)]
    fn congruence<S: Real>(&self, i: &Mat3<S>) -> Mat3<S> {
        match self {
            ConstRot::Perm { col, neg } => {
                let mut r = Mat3::zeros();
                for a in 0..3 {
                    for b in 0..3 {
                        r.0[a][b] = sgn(neg[a] != neg[b], i.0[col[a]][col[b]]);
                    }
                }
                r
            }
            ConstRot::General(m) => {
                // R (I R^T): columns of I R^T are I times the rows of R.
                let mut t = Mat3::zeros();
                for a in 0..3 {
                    for b in 0..3 {
                        t.0[a][b] = i.0[a][0].mul_f64(m.0[b][0])
                            + i.0[a][1].mul_f64(m.0[b][1])
                            + i.0[a][2].mul_f64(m.0[b][2]);
                    }
                }
                m.mul_mat_s(&t)
            }
        }
    }
}

impl ConstXf {
    /// True if the rotation is a signed permutation (its products cost no multiplication).
    #[inline(always)]
    pub(crate) fn is_permutation(&self) -> bool {
        matches!(self.rot, ConstRot::Perm { .. })
    }

    /// Prepares `t` (rotation detected as a signed permutation when it is one up to round-off).
    pub(crate) fn new(t: &super::Transform<f64>) -> Self {
        let mut p = t.translation.0;
        for x in &mut p {
            if x.abs() <= f64::MIN_POSITIVE {
                *x = 0.0;
            }
        }
        ConstXf {
            rot: ConstRot::new(&t.rotation),
            dense: t.rotation,
            p,
        }
    }

    /// Motion from a to b: `w' = R^T w`, `v' = R^T (v - p x w)`.
    #[inline(always)]
    pub(crate) fn act_inv_motion<S: Real>(&self, m: &Motion<S>) -> Motion<S> {
        if !S::SKIP_ZEROS {
            return Motion {
                angular: self.dense.tr_mul_vec_s(&m.angular),
                linear: self
                    .dense
                    .tr_mul_vec_s(&(m.linear - cross_c(&self.p, &m.angular))),
            };
        }
        Motion {
            angular: self.rot.tr_mul_vec(&m.angular),
            linear: self
                .rot
                .tr_mul_vec(&(m.linear - cross_c(&self.p, &m.angular))),
        }
    }

    /// Force from b to a: `f' = R f`, `n' = R n + p x f'`.
    #[inline(always)]
    pub(crate) fn act_force<S: Real>(&self, f: &Force<S>) -> Force<S> {
        if !S::SKIP_ZEROS {
            let lin = self.dense.mul_vec_s(&f.linear);
            return Force {
                angular: self.dense.mul_vec_s(&f.angular) + cross_c(&self.p, &lin),
                linear: lin,
            };
        }
        let lin = self.rot.mul_vec(&f.linear);
        Force {
            angular: self.rot.mul_vec(&f.angular) + cross_c(&self.p, &lin),
            linear: lin,
        }
    }

    /// Inertia from b to a (symmetric `I`): with `c = R h`, `h' = c + m p` and
    /// `I' = R I R^T + (2 c.p + m |p|^2) 1 - (p c^T + c p^T) - m p p^T`
    /// (the parallel-axis terms `-[c]x[p]x - [p]x[c]x - m [p]x^2`).
    #[inline(always)]
    pub(crate) fn act_inertia<S: Real>(&self, y: &Inertia<S>) -> Inertia<S> {
        let c = self.rot.mul_vec(&y.first_moment);
        let mut rot = self.rot.congruence(&y.rot_origin);
        let p = &self.p;
        let m = y.mass;
        let pp = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
        let cp = mulc(p[0], c.0[0]) + mulc(p[1], c.0[1]) + mulc(p[2], c.0[2]);
        let diag = cp + cp + mulc(pp, m);
        for a in 0..3 {
            for b in a..3 {
                let mut e = rot.0[a][b] - mulc(p[a], c.0[b]) - mulc(p[b], c.0[a]);
                e -= mulc(p[a] * p[b], m);
                if a == b {
                    e += diag;
                }
                rot.0[a][b] = e;
                rot.0[b][a] = e;
            }
        }
        Inertia {
            mass: m,
            first_moment: Vec3([
                c.0[0] + mulc(p[0], m),
                c.0[1] + mulc(p[1], m),
                c.0[2] + mulc(p[2], m),
            ]),
            rot_origin: rot,
        }
    }
}
