//! The second-order chain pass: `tau(q, qd, qdd)` of a tree of revolute z joints with up to six
//! joints on the symmetric second-order Taylor number [`Taylor2`] in the 12 directions
//! `(q_0, qd_0, q_1, qd_1, ...)` (interleaved per joint), so one pass gives the Hessians of
//! every `tau_i` in `(q, qd)`: `d2 tau / dq2`, `d2 tau / dq dqd` and `d2 tau / dqd2`.
//!
//! Compared with the three `Dual<Dual<f64, 6>, 6>` RNEA passes of the generic path:
//! * the symmetric Hessian is stored and computed once (91 parts instead of 3 x 49 for the
//!   three blocks, and a product costs about `4 H` instead of `3 (N + 1)^2`... multiplications);
//! * body `i`'s forward pass depends on the joints `0..=i` only (parents come first), so it runs
//!   on `Taylor2<2 (i + 1), ..>` (6, 15, 28, 45, 66, 91 parts), the triangle of its directions
//!   being a prefix of the packed Hessian ([`Taylor2::narrow`]);
//! * `cos q_i`, `sin q_i` and `qd_i` are [`OneHot2`] numbers (one gradient and one Hessian
//!   entry), so joint rotations and `v x S qd_i` are cheap products.
//!
//! The backward pass accumulates subtree forces and runs on the full width. Motor terms
//! (armature, friction) depend on `qd_i` alone and come from the generic `motor_torque` on a
//! hyper-dual `Dual<Dual<f64, 1>, 1>`. The recursion is that of [`crate::algorithm::rnea`]
//! (`v = Rz^T X^-1 v_p + z qd`, `a = Rz^T X^-1 a_p + z qdd + v x z qd`, `f = I a + v x* I v`,
//! `tau = z . n + motor`, `f_p += X Rz f`); every derivative is that of the arithmetic rules of
//! `Taylor2`, i.e. forward-mode automatic differentiation, nothing written by hand.

use super::chain_pass::{self, CHUNK_JOINTS};
use super::motor::motor_torque;
use crate::model::{Body, Model};
use dual::{Dual, Taylor2, tri};

/// Directions of the pass: `q_i -> 2 i`, `qd_i -> 2 i + 1`.
pub(crate) const WIDTH: usize = 2 * CHUNK_JOINTS;
/// The full-width number of the backward pass.
pub(crate) type Full = Taylor2<WIDTH, HFULL>;
/// The packed Hessian length of [`Full`].
const HFULL: usize = WIDTH * (WIDTH + 1) / 2;

/// A spatial vector `(angular; linear)` of width `W`.
type Sv<const W: usize, const H: usize> = [Taylor2<W, H>; 6];

/// Whether [`chain_rnea2`] applies: revolute z joints ([`chain_pass::applies`]) and at most six.
pub(crate) fn applies(model: &Model) -> bool {
    chain_pass::applies(model) && model.bodies.len() <= CHUNK_JOINTS
}

/// `re + d dx_k + dd dx_k^2 / 2`: a function of the single input `x_k` (the direction `k` is a
/// compile-time parameter of the products).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct OneHot2 {
    re: f64,
    d: f64,
    dd: f64,
}

impl OneHot2 {
    /// `(sin x, cos x)` of the seeded input `x`: `(s, c, -s)` and `(c, -s, -c)`.
    #[inline(always)]
    fn sin_cos(x: f64) -> (Self, Self) {
        let (s, c) = x.sin_cos();
        (
            OneHot2 {
                re: s,
                d: c,
                dd: -s,
            },
            OneHot2 {
                re: c,
                d: -s,
                dd: -c,
            },
        )
    }

    /// The seeded input `x` itself.
    #[inline(always)]
    fn variable(x: f64) -> Self {
        OneHot2 {
            re: x,
            d: 1.0,
            dd: 0.0,
        }
    }

    /// The product rule with `f = self` along direction `K`: `(f x)_jl = f x_jl + f_j x_l +
    /// f_l x_j + f_jl x` where only `f_K = d` and `f_KK = dd` are nonzero.
    #[inline(always)]
    fn mul<const K: usize, const W: usize, const H: usize>(
        self,
        x: &Taylor2<W, H>,
    ) -> Taylor2<W, H> {
        let mut y = x.mul_f64(self.re);
        if K < W {
            y.grad[K] += self.d * x.re;
            for j in 0..K {
                y.hess[tri(j, K)] += self.d * x.grad[j];
            }
            y.hess[tri(K, K)] += 2.0 * self.d * x.grad[K] + self.dd * x.re;
            for l in K + 1..W {
                y.hess[tri(K, l)] += self.d * x.grad[l];
            }
        }
        y
    }
}

/// Per-pass state: forward-pass quantities zero-padded to the full width.
#[derive(Clone, Debug)]
pub(crate) struct Chain2Buffers {
    v: Vec<Sv<WIDTH, HFULL>>,
    a: Vec<Sv<WIDTH, HFULL>>,
    f: Vec<Sv<WIDTH, HFULL>>,
    /// `(sin q_i, cos q_i)`.
    rot: Vec<(OneHot2, OneHot2)>,
    /// The snapped placements (see [`Placement`]).
    xf: Vec<Placement>,
    /// `tau` of the last pass.
    pub(crate) tau: Vec<Full>,
}

impl Chain2Buffers {
    pub(crate) fn new(n: usize) -> Self {
        let z = [Full::constant(0.0); 6];
        let (s, c) = OneHot2::sin_cos(0.0);
        Chain2Buffers {
            v: vec![z; n],
            a: vec![z; n],
            f: vec![z; n],
            rot: vec![(s, c); n],
            xf: vec![Placement::default(); n],
            tau: vec![Full::constant(0.0); n],
        }
    }
}

/// A body's constant placement `(R, p)` with the entries within `4 eps` of `0` and `+-1`
/// snapped, as `ConstXf` does (DH twists give `cos(pi/2) = 6e-17`), so products by them are
/// skipped or become copies.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Placement {
    r: [[f64; 3]; 3],
    p: [f64; 3],
}

impl Placement {
    fn new(b: &Body) -> Self {
        let snap = |x: f64| {
            const TOL: f64 = 4.0 * f64::EPSILON;
            if x.abs() <= TOL {
                0.0
            } else if (x.abs() - 1.0).abs() <= TOL {
                x.signum()
            } else {
                x
            }
        };
        let t = &b.placement;
        let mut r = [[0.0; 3]; 3];
        for (row, src) in r.iter_mut().zip(&t.rotation.0) {
            for (x, &y) in row.iter_mut().zip(src) {
                *x = snap(y);
            }
        }
        let mut p = t.translation.0;
        for x in &mut p {
            if x.abs() <= f64::MIN_POSITIVE {
                *x = 0.0;
            }
        }
        Placement { r, p }
    }
}

/// `sum_k c_k x_k` for constants `c_k`, skipping zeros and multiplying by no `+-1` (on a
/// 91-part number a skipped product saves 91 multiplications; the branches are on constants).
#[inline(always)]
fn lin<const W: usize, const H: usize, const K: usize>(
    c: [f64; K],
    x: [&Taylor2<W, H>; K],
) -> Taylor2<W, H> {
    let mut acc = Taylor2::constant(0.0);
    for (&c, x) in c.iter().zip(x) {
        if c == 0.0 {
            continue;
        } else if c == 1.0 {
            acc += *x;
        } else if c == -1.0 {
            acc -= *x;
        } else {
            acc += x.mul_f64(c);
        }
    }
    acc
}

/// `R v` (`tr = false`) or `R^T v` (`tr = true`) for a constant `R`.
#[inline(always)]
fn rot3<const W: usize, const H: usize>(
    r: &[[f64; 3]; 3],
    tr: bool,
    v: [&Taylor2<W, H>; 3],
) -> [Taylor2<W, H>; 3] {
    core::array::from_fn(|i| {
        let row = if tr {
            [r[0][i], r[1][i], r[2][i]]
        } else {
            r[i]
        };
        lin(row, v)
    })
}

/// `p x w` for a constant `p`.
#[inline(always)]
fn cross_c<const W: usize, const H: usize>(
    p: &[f64; 3],
    w: [&Taylor2<W, H>; 3],
) -> [Taylor2<W, H>; 3] {
    [
        lin([p[1], -p[2]], [w[2], w[1]]),
        lin([p[2], -p[0]], [w[0], w[2]]),
        lin([p[0], -p[1]], [w[1], w[0]]),
    ]
}

/// `a x b`.
#[inline(always)]
fn cross<const W: usize, const H: usize>(
    a: [&Taylor2<W, H>; 3],
    b: [&Taylor2<W, H>; 3],
) -> [Taylor2<W, H>; 3] {
    [
        *a[1] * *b[2] - *a[2] * *b[1],
        *a[2] * *b[0] - *a[0] * *b[2],
        *a[0] * *b[1] - *a[1] * *b[0],
    ]
}

/// Motion from the parent frame: `w' = R^T w`, `v' = R^T (v - p x w)`.
#[inline(always)]
fn act_inv_motion<const W: usize, const H: usize>(x: &Placement, m: &Sv<W, H>) -> Sv<W, H> {
    let w = [&m[0], &m[1], &m[2]];
    let pw = cross_c(&x.p, w);
    let u = [m[3] - pw[0], m[4] - pw[1], m[5] - pw[2]];
    let [w0, w1, w2] = rot3(&x.r, true, w);
    let [u0, u1, u2] = rot3(&x.r, true, [&u[0], &u[1], &u[2]]);
    [w0, w1, w2, u0, u1, u2]
}

/// Force to the parent frame: `f' = R f`, `n' = R n + p x f'`.
#[inline(always)]
fn act_force<const W: usize, const H: usize>(x: &Placement, f: &Sv<W, H>) -> Sv<W, H> {
    let l = rot3(&x.r, false, [&f[3], &f[4], &f[5]]);
    let n = rot3(&x.r, false, [&f[0], &f[1], &f[2]]);
    let pl = cross_c(&x.p, [&l[0], &l[1], &l[2]]);
    let [l0, l1, l2] = l;
    [n[0] + pl[0], n[1] + pl[1], n[2] + pl[2], l0, l1, l2]
}

/// `Rz^T v` (`tr`) or `Rz v` with `(s, c) = (sin q, cos q)` along direction `K`.
#[inline(always)]
fn rz<const K: usize, const W: usize, const H: usize>(
    (s, c): (OneHot2, OneHot2),
    tr: bool,
    v: [&Taylor2<W, H>; 3],
) -> [Taylor2<W, H>; 3] {
    let (cx, cy) = (c.mul::<K, W, H>(v[0]), c.mul::<K, W, H>(v[1]));
    let (sx, sy) = (s.mul::<K, W, H>(v[0]), s.mul::<K, W, H>(v[1]));
    if tr {
        [cx + sy, cy - sx, *v[2]]
    } else {
        [cx - sy, sx + cy, *v[2]]
    }
}

/// `I v = (I_o w + h x u, m u - h x w)` for the body's constant inertia.
#[inline(always)]
fn inertia_mul<const W: usize, const H: usize>(b: &Body, v: &Sv<W, H>) -> Sv<W, H> {
    let y = &b.inertia;
    let io = &y.rot_origin.0;
    let h = &y.first_moment.0;
    let hx = [[0.0, -h[2], h[1]], [h[2], 0.0, -h[0]], [-h[1], h[0], 0.0]];
    let w = [&v[0], &v[1], &v[2]];
    let u = [&v[3], &v[4], &v[5]];
    let ang = |r: usize| {
        lin(
            [io[r][0], io[r][1], io[r][2], hx[r][0], hx[r][1], hx[r][2]],
            [w[0], w[1], w[2], u[0], u[1], u[2]],
        )
    };
    let linr = |r: usize| {
        lin(
            [y.mass, -hx[r][0], -hx[r][1], -hx[r][2]],
            [u[r], w[0], w[1], w[2]],
        )
    };
    [ang(0), ang(1), ang(2), linr(0), linr(1), linr(2)]
}

/// `tau(q, qd, qdd)` with its gradient and Hessian in `(q, qd)` (interleaved directions, see
/// the module doc) into `buf.tau`, armature and friction included. Requires [`applies`].
pub(crate) fn chain_rnea2(
    model: &Model,
    buf: &mut Chain2Buffers,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) {
    for (i, b) in model.bodies.iter().enumerate() {
        buf.xf[i] = Placement::new(b);
        buf.rot[i] = OneHot2::sin_cos(q[i]);
    }
    for i in 0..model.bodies.len() {
        // Body i's width 2 (i + 1), `q_i` along 2 i: compile-time constants of the body code.
        match i {
            0 => forward_body::<2, 3, 0, 1>(model, buf, i, qd[i], qdd[i]),
            1 => forward_body::<4, 10, 2, 3>(model, buf, i, qd[i], qdd[i]),
            2 => forward_body::<6, 21, 4, 5>(model, buf, i, qd[i], qdd[i]),
            3 => forward_body::<8, 36, 6, 7>(model, buf, i, qd[i], qdd[i]),
            4 => forward_body::<10, 55, 8, 9>(model, buf, i, qd[i], qdd[i]),
            _ => forward_body::<12, 78, 10, 11>(model, buf, i, qd[i], qdd[i]),
        }
    }
    for i in (0..model.bodies.len()).rev() {
        match i {
            0 => backward_body::<0, 1>(model, buf, i, qd[i], qdd[i]),
            1 => backward_body::<2, 3>(model, buf, i, qd[i], qdd[i]),
            2 => backward_body::<4, 5>(model, buf, i, qd[i], qdd[i]),
            3 => backward_body::<6, 7>(model, buf, i, qd[i], qdd[i]),
            4 => backward_body::<8, 9>(model, buf, i, qd[i], qdd[i]),
            _ => backward_body::<10, 11>(model, buf, i, qd[i], qdd[i]),
        }
    }
}

/// Forward pass of body `i` on width `W` (`H = W (W + 1) / 2`), `q_i` along `K = W - 2`,
/// `qd_i` along `KD = K + 1`.
#[inline(always)]
fn forward_body<const W: usize, const H: usize, const K: usize, const KD: usize>(
    model: &Model,
    buf: &mut Chain2Buffers,
    i: usize,
    qd: f64,
    qdd: f64,
) {
    let b = &model.bodies[i];
    let (vp, ap): (Sv<W, H>, Sv<W, H>) = match b.parent {
        Some(p) => (
            core::array::from_fn(|r| buf.v[p][r].narrow()),
            core::array::from_fn(|r| buf.a[p][r].narrow()),
        ),
        None => {
            // The base: at rest, accelerating by -g (gravity enters as a base acceleration).
            let g = model.gravity.0;
            let mut a0 = [Taylor2::constant(0.0); 6];
            for k in 0..3 {
                a0[3 + k] = Taylor2::constant(-g[k]);
            }
            ([Taylor2::constant(0.0); 6], a0)
        }
    };
    let xf = &buf.xf[i];
    let rot = buf.rot[i];
    let vp = act_inv_motion(xf, &vp);
    let ap = act_inv_motion(xf, &ap);
    let [w0, w1, mut w2] = rz::<K, W, H>(rot, true, [&vp[0], &vp[1], &vp[2]]);
    let [u0, u1, u2] = rz::<K, W, H>(rot, true, [&vp[3], &vp[4], &vp[5]]);
    // + z qd_i (direction K + 1).
    w2 += qd;
    w2.grad[KD] += 1.0;
    let v = [w0, w1, w2, u0, u1, u2];
    let [mut aw0, mut aw1, mut aw2] = rz::<K, W, H>(rot, true, [&ap[0], &ap[1], &ap[2]]);
    let [mut au0, mut au1, au2] = rz::<K, W, H>(rot, true, [&ap[3], &ap[4], &ap[5]]);
    aw2 += qdd;
    // v x (z qd) = (w x z, u x z) qd, with w x z = (w_y, -w_x, 0).
    let qdk = OneHot2::variable(qd);
    aw0 += qdk.mul::<KD, W, H>(&v[1]);
    aw1 -= qdk.mul::<KD, W, H>(&v[0]);
    au0 += qdk.mul::<KD, W, H>(&v[4]);
    au1 -= qdk.mul::<KD, W, H>(&v[3]);
    let a = [aw0, aw1, aw2, au0, au1, au2];
    // f = I a + v x* (I v), v x* f = (w x n + u x f, w x f).
    let hv = inertia_mul(b, &v);
    let ia = inertia_mul(b, &a);
    let w = [&v[0], &v[1], &v[2]];
    let u = [&v[3], &v[4], &v[5]];
    let wn = cross(w, [&hv[0], &hv[1], &hv[2]]);
    let uf = cross(u, [&hv[3], &hv[4], &hv[5]]);
    let wf = cross(w, [&hv[3], &hv[4], &hv[5]]);
    let f = [
        ia[0] + wn[0] + uf[0],
        ia[1] + wn[1] + uf[1],
        ia[2] + wn[2] + uf[2],
        ia[3] + wf[0],
        ia[4] + wf[1],
        ia[5] + wf[2],
    ];
    for r in 0..6 {
        buf.v[i][r] = v[r].widen();
        buf.a[i][r] = a[r].widen();
        buf.f[i][r] = f[r].widen();
    }
}

/// Backward pass of body `i` (full width, `q_i` along `K`, `qd_i` along `KD = K + 1`):
/// `tau_i = z . n_i + motor`, `f_p += X Rz f_i`.
#[inline(always)]
fn backward_body<const K: usize, const KD: usize>(
    model: &Model,
    buf: &mut Chain2Buffers,
    i: usize,
    qd: f64,
    qdd: f64,
) {
    let b = &model.bodies[i];
    let fi = buf.f[i];
    let mut tau = fi[2];
    // The motor terms depend on qd_i alone: value, slope and curvature by a hyper-dual
    // evaluation of the generic law, entered along direction KD.
    let x = Dual::new(Dual::variable(qd, 0), [Dual::constant(1.0)]);
    let m: Dual<Dual<f64, 1>, 1> = motor_torque(model, &b.actuator, x, qdd);
    tau.re += m.re.re;
    tau.grad[KD] += m.re.eps[0];
    tau.hess[tri(KD, KD)] += m.eps[0].eps[0];
    buf.tau[i] = tau;
    if let Some(p) = b.parent {
        let rot = buf.rot[i];
        let [n0, n1, n2] = rz::<K, WIDTH, HFULL>(rot, false, [&fi[0], &fi[1], &fi[2]]);
        let [l0, l1, l2] = rz::<K, WIDTH, HFULL>(rot, false, [&fi[3], &fi[4], &fi[5]]);
        let fp = act_force(&buf.xf[i], &[n0, n1, n2, l0, l1, l2]);
        for r in 0..6 {
            buf.f[p][r] += fp[r];
        }
    }
}
