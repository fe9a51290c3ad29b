//! Inverse dynamics at [`POINTS`] states at once, for the batch entry point
//! (`Workspace::inverse_dynamics_rows`): the recursion of [`rnea_tree`](super::rnea_tree)
//! (eq. 2-3, Featherstone body frames) for any model, every number a [`Quad`] holding the
//! four states' values, so that one packed instruction does the work of four.
//!
//! Each placement is the dense `iXp = (E^T, t)` with `E = R Rz(q)` (revolute) or `E = R`,
//! `t + R z q` (prismatic). Across four states the products with a signed permutation's zeros
//! cost less than the single-state kernels' choice of form per body, and a product with an
//! exact zero adds an exact zero: the values are those of `rnea_tree`, lane by lane, up to the
//! order of a few sums. Then `v += S qd`, `a += S qdd + v x S qd`, `f = I a + v x* I v`,
//! backward `tau_i = S . F_i` plus the motor terms, `F_p += pXi* F_i`. Every product with a
//! non-constant factor is kept, so a non-finite input reaches its own state's torques.

use super::quad::Quad;
use super::rnea_f64::motor_torque;
use super::sincos::sin_cos2;
use super::subspace_f64::Subspace;
use crate::model::Model;

/// States per pass.
pub(crate) const POINTS: usize = 4;

type V3 = [Quad; 3];

/// The pass's buffers and a padded block for the last rows of a table.
#[derive(Clone, Debug)]
pub(crate) struct PointsBuffers {
    pass: PassBuffers,
    /// `q`, `qd`, `qdd`, `tau` of one block of `POINTS` rows.
    pad: [Vec<f64>; 4],
}

impl PointsBuffers {
    pub(crate) fn new(n: usize) -> Self {
        PointsBuffers {
            pass: PassBuffers::new(n),
            pad: std::array::from_fn(|_| vec![0.0; POINTS * n]),
        }
    }

    /// `tau` of every row of the row-major tables (`n` columns): [`rnea_points`] on each block
    /// of four rows, the last, shorter one padded with copies of its last row.
    pub(crate) fn run(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut [f64],
    ) {
        let n = model.dof();
        let block = POINTS * n;
        let full = tau.len() / block * block;
        for (((q, qd), qdd), tau) in q[..full]
            .chunks_exact(block)
            .zip(qd[..full].chunks_exact(block))
            .zip(qdd[..full].chunks_exact(block))
            .zip(tau[..full].chunks_exact_mut(block))
        {
            rnea_points(model, &mut self.pass, q, qd, qdd, tau);
        }
        let last = tau.len() - full;
        if last > 0 {
            let [pq, pqd, pqdd, pt] = &mut self.pad;
            for (pad, x) in [&mut *pq, &mut *pqd, &mut *pqdd]
                .into_iter()
                .zip([q, qd, qdd])
            {
                pad[..last].copy_from_slice(&x[full..]);
                for r in last / n..POINTS {
                    pad.copy_within(last - n..last, r * n);
                }
            }
            rnea_points(model, &mut self.pass, pq, pqd, pqdd, pt);
            tau[full..].copy_from_slice(&pt[..last]);
        }
    }
}

/// Every body's quantities for the four states, from the forward pass to its children and to
/// the backward pass.
#[derive(Clone, Debug)]
struct PassBuffers {
    /// `E` by rows.
    e: Vec<[V3; 3]>,
    /// The joint origin in the parent frame.
    t: Vec<V3>,
    /// Angular parts of `v` and `a`.
    w: Vec<[V3; 2]>,
    /// Linear parts of `v` and `a`.
    l: Vec<[V3; 2]>,
    /// The body force, then (backward) the subtree's: moment and force.
    fm: Vec<V3>,
    ff: Vec<V3>,
}

impl PassBuffers {
    fn new(n: usize) -> Self {
        let z = [Quad::splat(0.0); 3];
        PassBuffers {
            e: vec![[z; 3]; n],
            t: vec![z; n],
            w: vec![[z; 2]; n],
            l: vec![[z; 2]; n],
            fm: vec![z; n],
            ff: vec![z; n],
        }
    }
}

/// `a x b`.
#[inline(always)]
fn cross(a: &V3, b: &V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `E^T x`.
#[inline(always)]
fn rotate_tr(e: &[V3; 3], x: &V3) -> V3 {
    let col = |k: usize| e[0][k] * x[0] + e[1][k] * x[1] + e[2][k] * x[2];
    [col(0), col(1), col(2)]
}

/// `E x`.
#[inline(always)]
fn rotate(e: &[V3; 3], x: &V3) -> V3 {
    let row = |r: usize| e[r][0] * x[0] + e[r][1] * x[1] + e[r][2] * x[2];
    [row(0), row(1), row(2)]
}

/// Lane `k` of `x` is row `k` of the row-major `POINTS x n` table, column `i`.
#[inline(always)]
fn column(x: &[f64], n: usize, i: usize) -> Quad {
    Quad([x[i], x[n + i], x[2 * n + i], x[3 * n + i]])
}

/// `(I w + h x l, m l - h x w)`: the compact inertia times the motion `(w, l)`.
#[inline(always)]
fn inertia_mul(io: &[V3; 3], h: &V3, m: Quad, w: &V3, l: &V3) -> (V3, V3) {
    let iw = |r: usize| io[r][0] * w[0] + io[r][1] * w[1] + io[r][2] * w[2];
    let (hl, hw) = (cross(h, l), cross(h, w));
    (
        [iw(0) + hl[0], iw(1) + hl[1], iw(2) + hl[2]],
        [l[0] * m - hw[0], l[1] * m - hw[1], l[2] * m - hw[2]],
    )
}

simd::dispatched! {
    /// Inverse dynamics with gravity, armature and friction at four states: row `k` of the
    /// row-major `POINTS x n` tables `q`, `qd`, `qdd` gives row `k` of `tau`. Any model;
    /// inputs assumed checked. Built for each instruction set, run in the CPU's best
    /// ([`simd`]).
    fn rnea_points['a][](
        model: &'a Model,
        buf: &'a mut PassBuffers,
        q: &'a [f64],
        qd: &'a [f64],
        qdd: &'a [f64],
        tau: &'a mut [f64],
    ) {
        let n = model.dof();
        let (q, qd, qdd) = (&q[..POINTS * n], &qd[..POINTS * n], &qdd[..POINTS * n]);
        let tau = &mut tau[..POINTS * n];
        let bodies = &model.bodies[..n];
        let kinds = &model.subspace[..n];
        let sp = Quad::splat;
        let g = model.gravity.0;
        let zero = [sp(0.0); 3];
        for (i, b) in bodies.iter().enumerate() {
            let r = &b.placement.rotation.0;
            let p = b.placement.translation.0;
            let prismatic = kinds[i] == Subspace::Prism;
            let qi = column(q, n, i);
            let mut e = [[sp(0.0); 3]; 3];
            let mut t = p.map(sp);
            if prismatic {
                for k in 0..3 {
                    e[k] = r[k].map(sp);
                    t[k] = t[k] + sp(r[k][2]) * qi;
                }
            } else {
                let a = qi.0.map(|x| b.joint_angle(x));
                let [(s0, c0), (s1, c1)] = sin_cos2([a[0], a[1]]);
                let [(s2, c2), (s3, c3)] = sin_cos2([a[2], a[3]]);
                let (c, s) = (Quad([c0, c1, c2, c3]), Quad([s0, s1, s2, s3]));
                for k in 0..3 {
                    e[k][0] = c * sp(r[k][0]) + s * sp(r[k][1]);
                    e[k][1] = c * sp(r[k][1]) - s * sp(r[k][0]);
                    e[k][2] = sp(r[k][2]);
                }
            }
            // The parent's motions, or the fixed base accelerating by `-g`.
            let (wp, lp) = match b.parent {
                Some(j) => (buf.w[j], buf.l[j]),
                None => ([zero; 2], [zero, [sp(-g[0]), sp(-g[1]), sp(-g[2])]]),
            };
            // `w' = E^T w`, `l' = E^T (l - t x w)`, for `v` and `a`.
            let mut w = [zero; 2];
            let mut l = [zero; 2];
            for u in 0..2 {
                let tw = cross(&t, &wp[u]);
                let d = [lp[u][0] - tw[0], lp[u][1] - tw[1], lp[u][2] - tw[2]];
                w[u] = rotate_tr(&e, &wp[u]);
                l[u] = rotate_tr(&e, &d);
            }
            let (qdi, qddi) = (column(qd, n, i), column(qdd, n, i));
            let [wv, wa] = &mut w;
            let [lv, la] = &mut l;
            if prismatic {
                lv[2] = lv[2] + qdi;
                la[0] = la[0] + wv[1] * qdi;
                la[1] = la[1] - wv[0] * qdi;
                la[2] = la[2] + qddi;
            } else {
                wv[2] = wv[2] + qdi;
                wa[0] = wa[0] + wv[1] * qdi;
                wa[1] = wa[1] - wv[0] * qdi;
                wa[2] = wa[2] + qddi;
                la[0] = la[0] + lv[1] * qdi;
                la[1] = la[1] - lv[0] * qdi;
            }
            // `f = I a + v x* I v`, `v x* p = (w x p_n + l x p_f, w x p_f)`.
            let y = &b.inertia;
            let io = y.rot_origin.0.map(|row| row.map(sp));
            let h = y.first_moment.0.map(sp);
            let m = sp(y.mass);
            let (pnv, pfv) = inertia_mul(&io, &h, m, wv, lv);
            let (pna, pfa) = inertia_mul(&io, &h, m, wa, la);
            let (c1, c2, c3) = (cross(wv, &pnv), cross(lv, &pfv), cross(wv, &pfv));
            for k in 0..3 {
                buf.fm[i][k] = pna[k] + (c1[k] + c2[k]);
                buf.ff[i][k] = pfa[k] + c3[k];
            }
            buf.e[i] = e;
            buf.t[i] = t;
            buf.w[i] = w;
            buf.l[i] = l;
        }
        for (i, b) in bodies.iter().enumerate().rev() {
            let (fm, ff) = (buf.fm[i], buf.ff[i]);
            let s_f = if kinds[i] == Subspace::Prism { ff[2] } else { fm[2] };
            for k in 0..POINTS {
                let at = k * n + i;
                tau[at] = s_f.0[k] + motor_torque(model, b, qd[at], qdd[at]);
            }
            let Some(p) = b.parent else { continue };
            // `f' = E f`, `n' = E n + t x f'`.
            let e = &buf.e[i];
            let fl = rotate(e, &ff);
            let en = rotate(e, &fm);
            let tf = cross(&buf.t[i], &fl);
            for k in 0..3 {
                buf.fm[p][k] = buf.fm[p][k] + (en[k] + tf[k]);
                buf.ff[p][k] = buf.ff[p][k] + fl[k];
            }
        }
    }
}
