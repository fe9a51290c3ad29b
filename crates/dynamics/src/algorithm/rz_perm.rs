//! [`RzPerm`]: the placement `liMi = (E, t)`, `E = R Rz(q)`, of a revolute joint about z whose
//! constant rotation `R` is a signed permutation (DH twists of `0, +-pi/2, pi`).
//!
//! Row `a` of `E` is `sign_a` times row `col[a]` of `Rz = [[c, -s, 0], [s, c, 0], [0, 0, 1]]`:
//! two rows are `(e_x, e_y, 0)` and one, row `Z` (`col[Z] = 2`), is `(0, 0, +-1)`. With `Z` a
//! compile-time constant, `E v` costs 5 products instead of 9 and the inertia congruence
//! `E I E^T` is a 2x2 congruence of the `xy` block, two rows of two products for the `z`
//! column, and one copy.

use super::pair::Pair;
use crate::spatial::{Inertia, Mat3, Transform, Vec3};

/// `E = R Rz(q)` by rows, and `t`, for the `q`-independent row `Z`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RzPerm<const Z: usize> {
    /// `E[a][0]` (zero for `a = Z`).
    pub(crate) ex: [f64; 3],
    /// `E[a][1]` (zero for `a = Z`).
    pub(crate) ey: [f64; 3],
    /// `E[Z][2] = +-1`.
    pub(crate) ez: f64,
    /// The joint origin in the parent frame.
    pub(crate) t: [f64; 3],
}

/// The two rows of `E` other than `Z`, in increasing order.
#[inline(always)]
pub(crate) const fn xy_rows(z: usize) -> (usize, usize) {
    match z {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}

impl<const Z: usize> RzPerm<Z> {
    /// From the placement (rotation a signed permutation with `R[Z][2] = +-1`) and
    /// `c = cos q`, `s = sin q`: the columns `c r0 + s r1`, `c r1 - s r0`, `r2` of
    /// `R = [r0 r1 r2]`, as [`LocalXf::new`](super::LocalXf::new) folds them (same values).
    #[inline(always)]
    pub(crate) fn new(placement: &Transform<f64>, c: f64, s: f64) -> Self {
        let r = &placement.rotation.0;
        let mut ex = [0.0; 3];
        let mut ey = [0.0; 3];
        let (a, b) = xy_rows(Z);
        for k in [a, b] {
            ex[k] = c * r[k][0] + s * r[k][1];
            ey[k] = c * r[k][1] - s * r[k][0];
        }
        RzPerm {
            ex,
            ey,
            ez: r[Z][2],
            t: placement.translation.0,
        }
    }

    /// `E v` on two lanes.
    #[inline(always)]
    pub(crate) fn rotate(&self, v: [Pair; 3]) -> [Pair; 3] {
        let row = |a: usize| {
            if a == Z {
                Pair::splat(self.ez) * v[2]
            } else {
                Pair::splat(self.ex[a]) * v[0] + Pair::splat(self.ey[a]) * v[1]
            }
        };
        [row(0), row(1), row(2)]
    }

    /// `E^T v` on two lanes: `(E^T v)_0 = E[a][0] v_a + E[b][0] v_b`, likewise column 1,
    /// `(E^T v)_2 = E[Z][2] v_Z` (the products with the zero entries of `E` are skipped).
    #[inline(always)]
    pub(crate) fn rotate_tr(&self, v: [Pair; 3]) -> [Pair; 3] {
        let (a, b) = xy_rows(Z);
        let sp = Pair::splat;
        [
            sp(self.ex[a]) * v[a] + sp(self.ex[b]) * v[b],
            sp(self.ey[a]) * v[a] + sp(self.ey[b]) * v[b],
            sp(self.ez) * v[Z],
        ]
    }

    /// Motion from the parent frame into the joint frame on two lanes:
    /// `w' = E^T w`, `l' = E^T (l - t x w)`; returns `(w', l')`.
    #[inline(always)]
    pub(crate) fn act_inv_motion(&self, w: [Pair; 3], l: [Pair; 3]) -> ([Pair; 3], [Pair; 3]) {
        let t = self.t.map(Pair::splat);
        let u = [
            l[0] - (t[1] * w[2] - t[2] * w[1]),
            l[1] - (t[2] * w[0] - t[0] * w[2]),
            l[2] - (t[0] * w[1] - t[1] * w[0]),
        ];
        (self.rotate_tr(w), self.rotate_tr(u))
    }

    /// Force from the joint frame into the parent frame on two lanes:
    /// `f' = E f`, `n' = E n + t x f'`; returns `(n', f')`.
    #[inline(always)]
    pub(crate) fn act_force(&self, n: [Pair; 3], f: [Pair; 3]) -> ([Pair; 3], [Pair; 3]) {
        let t = self.t.map(Pair::splat);
        let f = self.rotate(f);
        let m = self.rotate(n);
        let n = [
            m[0] + (t[1] * f[2] - t[2] * f[1]),
            m[1] + (t[2] * f[0] - t[0] * f[2]),
            m[2] + (t[0] * f[1] - t[1] * f[0]),
        ];
        (n, f)
    }

    /// Only `n'_z = (E n)_z + t_x f'_y - t_y f'_x` of [`act_force`](Self::act_force).
    #[inline(always)]
    pub(crate) fn force_moment_z(&self, n: [Pair; 3], f: [Pair; 3]) -> Pair {
        let row = |a: usize, v: &[Pair; 3]| {
            if a == Z {
                Pair::splat(self.ez) * v[2]
            } else {
                Pair::splat(self.ex[a]) * v[0] + Pair::splat(self.ey[a]) * v[1]
            }
        };
        let (f0, f1, m2) = (row(0, &f), row(1, &f), row(2, &n));
        m2 + (Pair::splat(self.t[0]) * f1 - Pair::splat(self.t[1]) * f0)
    }

    /// Inertia `(m, h, I)` from the joint frame into the parent frame:
    /// `c = E h`, `h' = c + m t`, and with `w = c + (m/2) t`,
    /// `I' = E I E^T + 2 (t.w) 1 - (t w^T + w t^T)` (the parallel-axis terms
    /// `(2 c.t + m |t|^2) 1 - (t c^T + c t^T) - m t t^T` with `m t t^T` split between the two
    /// outer products).
    #[inline(always)]
    pub(crate) fn act_inertia(&self, y: &Inertia<f64>) -> Inertia<f64> {
        let (a, b) = xy_rows(Z);
        let i = &y.rot_origin.0;
        let h = &y.first_moment.0;
        let m = y.mass;
        // The xy rows of E as lanes: x = (E[a][0], E[b][0]), y = (E[a][1], E[b][1]).
        let ex = Pair([self.ex[a], self.ex[b]]);
        let ey = Pair([self.ey[a], self.ey[b]]);
        let sp = Pair::splat;
        // (E I)[r][.] for the two rows, xy block: u0 = I00 x + I01 y, u1 = I01 x + I11 y.
        let u0 = sp(i[0][0]) * ex + sp(i[0][1]) * ey;
        let u1 = sp(i[0][1]) * ex + sp(i[1][1]) * ey;
        let diag = ex * u0 + ey * u1;
        let off = self.ex[b] * u0.0[0] + self.ey[b] * u1.0[0];
        let z = sp(self.ez) * (sp(i[0][2]) * ex + sp(i[1][2]) * ey);
        let cxy = sp(h[0]) * ex + sp(h[1]) * ey;
        let mut c = [0.0; 3];
        c[a] = cxy.0[0];
        c[b] = cxy.0[1];
        c[Z] = self.ez * h[2];
        let mut r = [[0.0; 3]; 3];
        r[a][a] = diag.0[0];
        r[b][b] = diag.0[1];
        r[Z][Z] = i[2][2];
        for (k, l, v) in [(a, b, off), (a, Z, z.0[0]), (b, Z, z.0[1])] {
            r[k][l] = v;
            r[l][k] = v;
        }
        let t = &self.t;
        let mt = [m * t[0], m * t[1], m * t[2]];
        let w = [c[0] + 0.5 * mt[0], c[1] + 0.5 * mt[1], c[2] + 0.5 * mt[2]];
        let p = [t[0] * w[0], t[1] * w[1], t[2] * w[2]];
        // `2 (t.w - t_k w_k)` on the diagonal.
        let d = [p[1] + p[2], p[0] + p[2], p[0] + p[1]];
        let mut out = [[0.0; 3]; 3];
        for k in 0..3 {
            out[k][k] = r[k][k] + (d[k] + d[k]);
        }
        for (k, l) in [(0, 1), (0, 2), (1, 2)] {
            let e = r[k][l] - (t[k] * w[l] + w[k] * t[l]);
            out[k][l] = e;
            out[l][k] = e;
        }
        Inertia {
            mass: m,
            first_moment: Vec3([c[0] + mt[0], c[1] + mt[1], c[2] + mt[2]]),
            rot_origin: Mat3(out),
        }
    }
}
