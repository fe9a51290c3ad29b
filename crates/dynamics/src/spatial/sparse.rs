//! [`ConstXf`]: a constant placement `aMb = (R, p)` (model parameter) prepared for the hot
//! loops. Axis-aligned rotations (DH twists of `0, +-pi/2, pi`, most URDF joints) are stored as
//! signed permutations, so `R v` costs no product at all, and zero translation components are
//! skipped. On a `Dual<f64, N>` every skipped product saves `N + 1` multiplications.

use super::{Force, Inertia, Mat3, Motion, Vec3};
use crate::scalar::Real;

/// Entries within this distance of `0` or `+-1` are snapped when detecting a signed
/// permutation (e.g. `cos(pi/2) = 6.1e-17` from a DH twist).
pub(super) const SNAP: f64 = 4.0 * f64::EPSILON;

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
    /// For a signed permutation: which of the six column patterns (`0..6`, see
    /// [`perm_pattern`]), so the f64 inertia transform gathers with constant indices; `6` for
    /// a general rotation.
    pattern: u8,
    /// The row signs `R[a][col[a]]` (`+-1`), and their products for the entries `01, 02, 12`.
    sign: [f64; 3],
    sign_off: [f64; 3],
    /// For a signed permutation: the row `a` with `col[a] = 2` (see [`z_row`](Self::z_row));
    /// `3` for a general rotation.
    z_row: u8,
    /// For a signed permutation of determinant `+1`, `R^T` as a gather with `R^T p` (see
    /// [`tr_gather`](Self::tr_gather)).
    tr_gather: Option<TrGather>,
}

/// `R^T` of a signed permutation as a gather, `(R^T v)_j = sign[j] v[src[j]]`, with `p = R^T p`
/// of the placement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TrGather {
    pub(crate) src: [usize; 3],
    pub(crate) sign: [f64; 3],
    pub(crate) p: [f64; 3],
}

impl TrGather {
    /// The motion from a to b, `w' = R^T w`, `v' = R^T v - (R^T p) x w'`, each entry of `m`
    /// read in place through `read` (the first-order chain pass narrows its duals there).
    #[inline(always)]
    pub(crate) fn act_inv_motion<T, S: Real>(
        &self,
        m: &Motion<T>,
        read: impl Fn(&T) -> S,
    ) -> Motion<S> {
        let take = |v: &Vec3<T>| {
            Vec3(core::array::from_fn(|j| {
                read(&v.0[self.src[j]]).mul_f64(self.sign[j])
            }))
        };
        let w = take(&m.angular);
        let u = take(&m.linear) - cross_c(&self.p, &w);
        Motion::new(w, u)
    }
}

/// The column patterns `col` of the six permutations of `0, 1, 2`, in the order of
/// [`ConstXf::act_inertia_f64`]'s dispatch.
pub(crate) const PATTERNS: [[usize; 3]; 6] = [
    [0, 1, 2],
    [0, 2, 1],
    [1, 0, 2],
    [1, 2, 0],
    [2, 0, 1],
    [2, 1, 0],
];

/// The index of `col` in [`PATTERNS`].
fn perm_pattern(col: &[usize; 3]) -> u8 {
    PATTERNS.iter().position(|c| c == col).unwrap_or(6) as u8
}

/// `R I R^T` and `R h` for the signed permutation `R[a][col[a]] = sign[a]` with the constant
/// pattern `col = [A, B, C]`: every entry is one gathered entry of `I` times a sign (exact),
/// `(R I R^T)[a][b] = sign[a] sign[b] I[col[a]][col[b]]`.
#[inline(always)]
fn perm_congruence<const A: usize, const B: usize, const C: usize>(
    sign: &[f64; 3],
    sign_off: &[f64; 3],
    y: &Inertia<f64>,
) -> ([f64; 3], [[f64; 3]; 3]) {
    let i = &y.rot_origin.0;
    let h = &y.first_moment.0;
    let c = [sign[0] * h[A], sign[1] * h[B], sign[2] * h[C]];
    let (xy, xz, yz) = (
        sign_off[0] * i[A][B],
        sign_off[1] * i[A][C],
        sign_off[2] * i[B][C],
    );
    let r = [[i[A][A], xy, xz], [xy, i[B][B], yz], [xz, yz, i[C][C]]];
    (c, r)
}

/// The determinant of the signed permutation `R[a][col[a]] = sign[a]`: the permutation's parity
/// times the signs.
fn perm_det(col: &[usize; 3], sign: &[f64; 3]) -> f64 {
    // A permutation of three elements is odd iff it fixes exactly one of them.
    let fixed = (0..3).filter(|&a| col[a] == a).count();
    let parity = if fixed == 1 { -1.0 } else { 1.0 };
    parity * sign[0] * sign[1] * sign[2]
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

    /// For a signed permutation, the row `a` with `R[a][2] = +-1`: the one row of
    /// `R Rz(q)` that does not depend on `q` (`None` for a general rotation).
    #[inline(always)]
    pub(crate) fn z_row(&self) -> Option<usize> {
        (self.z_row < 3).then_some(self.z_row as usize)
    }

    /// For a signed permutation of determinant `+1` (a rotation), `R^T` as a gather and `R^T p`,
    /// whose [`TrGather::act_inv_motion`] reads the motion entry by entry from where it is (a
    /// rotation commutes with the cross product; every product and sum is one of
    /// [`act_inv_motion`](Self::act_inv_motion)'s up to sign). `None` otherwise.
    #[inline(always)]
    pub(crate) fn tr_gather(&self) -> Option<&TrGather> {
        self.tr_gather.as_ref()
    }

    /// Prepares `t` (rotation detected as a signed permutation when it is one up to round-off).
    pub(crate) fn new(t: &super::Transform<f64>) -> Self {
        let mut p = t.translation.0;
        for x in &mut p {
            if x.abs() <= f64::MIN_POSITIVE {
                *x = 0.0;
            }
        }
        let rot = ConstRot::new(&t.rotation);
        let (pattern, sign) = match rot {
            ConstRot::Perm { col, neg } => {
                (perm_pattern(&col), neg.map(|n| if n { -1.0 } else { 1.0 }))
            }
            ConstRot::General(_) => (6, [1.0; 3]),
        };
        let z_row = match rot {
            ConstRot::Perm { col, .. } => col.iter().position(|&c| c == 2).unwrap_or(3) as u8,
            ConstRot::General(_) => 3,
        };
        let tr_gather = match rot {
            ConstRot::Perm { col, .. } if perm_det(&col, &sign) > 0.0 => {
                let (mut src, mut tr_sign, mut tr_p) = ([0; 3], [1.0; 3], [0.0; 3]);
                for (i, &j) in col.iter().enumerate() {
                    src[j] = i;
                    tr_sign[j] = sign[i];
                    tr_p[j] = sign[i] * p[i];
                }
                Some(TrGather {
                    src,
                    sign: tr_sign,
                    p: tr_p,
                })
            }
            _ => None,
        };
        ConstXf {
            rot,
            z_row,
            tr_gather,
            dense: t.rotation,
            p,
            pattern,
            sign,
            sign_off: [sign[0] * sign[1], sign[0] * sign[2], sign[1] * sign[2]],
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

    /// [`act_inertia`](Self::act_inertia) for `f64` and a signed-permutation rotation
    /// ([`is_permutation`](Self::is_permutation)): the congruence by constant-index gathers
    /// (one dispatch on the pattern instead of nine indexed loads and sign branches), then the
    /// parallel-axis terms. Falls back to the general form for other rotations.
    #[inline(always)]
    pub(crate) fn act_inertia_f64(&self, y: &Inertia<f64>) -> Inertia<f64> {
        let (sg, so) = (&self.sign, &self.sign_off);
        let (c, mut r) = match self.pattern {
            0 => perm_congruence::<0, 1, 2>(sg, so, y),
            1 => perm_congruence::<0, 2, 1>(sg, so, y),
            2 => perm_congruence::<1, 0, 2>(sg, so, y),
            3 => perm_congruence::<1, 2, 0>(sg, so, y),
            4 => perm_congruence::<2, 0, 1>(sg, so, y),
            5 => perm_congruence::<2, 1, 0>(sg, so, y),
            _ => return self.act_inertia(y),
        };
        let p = &self.p;
        let m = y.mass;
        // `I' = R I R^T + (2 c.p + m |p|^2) 1 - (p c^T + c p^T) - m p p^T`, `h' = c + m p`.
        let mp = [m * p[0], m * p[1], m * p[2]];
        let diag = 2.0 * (c[0] * p[0] + c[1] * p[1] + c[2] * p[2])
            + (mp[0] * p[0] + mp[1] * p[1] + mp[2] * p[2]);
        for a in 0..3 {
            for b in a..3 {
                let mut e = r[a][b] - (p[a] * c[b] + c[a] * p[b] + mp[a] * p[b]);
                if a == b {
                    e += diag;
                }
                r[a][b] = e;
                r[b][a] = e;
            }
        }
        Inertia {
            mass: m,
            first_moment: Vec3([c[0] + mp[0], c[1] + mp[1], c[2] + mp[2]]),
            rot_origin: Mat3(r),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::Transform;

    /// The gather reproduces `R^T v` and `R^T p` for every rotation among the 48 signed
    /// permutations (24 of them), the motion transform agrees with the dense one, and a
    /// reflection has no gather.
    #[test]
    fn transpose_gather_of_signed_permutations() {
        let (v, p) = ([0.3, -1.7, 2.9], [0.5, -0.25, 1.5]);
        let mut rotations = 0;
        for col in PATTERNS {
            for signs in 0..8 {
                let mut r = [[0.0; 3]; 3];
                for a in 0..3 {
                    r[a][col[a]] = if signs >> a & 1 == 1 { -1.0 } else { 1.0 };
                }
                let det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
                    - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
                    + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
                let t = Transform::new(Mat3(r), Vec3(p));
                let xf = ConstXf::new(&t);
                let Some(g) = xf.tr_gather() else {
                    assert_eq!(det, -1.0, "{r:?}");
                    continue;
                };
                assert_eq!(det, 1.0, "{r:?}");
                rotations += 1;
                for j in 0..3 {
                    let rt_v = (0..3).map(|i| r[i][j] * v[i]).sum::<f64>();
                    let rt_p = (0..3).map(|i| r[i][j] * p[i]).sum::<f64>();
                    assert_eq!(g.sign[j] * v[g.src[j]], rt_v);
                    assert_eq!(g.p[j], rt_p);
                }
                let m = Motion::new(Vec3(v), Vec3([-0.8, 0.1, 0.6]));
                let gathered = g.act_inv_motion(&m, |x: &f64| *x);
                let dense = t.act_inv_motion(&m);
                for k in 0..3 {
                    assert!((gathered.angular.0[k] - dense.angular.0[k]).abs() < 1e-15);
                    assert!((gathered.linear.0[k] - dense.linear.0[k]).abs() < 1e-15);
                }
            }
        }
        assert_eq!(rotations, 24);
    }
}
