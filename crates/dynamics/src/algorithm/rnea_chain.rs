//! The f64 RNEA for serial chains of revolute joints about z whose constant placements are
//! signed permutations ([`is_rev_z_perm_chain`](super::crba_chain::is_rev_z_perm_chain): DH
//! arms with twists and offsets in multiples of `pi/2`, the PUMA-560 among them). Same recursion
//! and the same operations, in the same order, as [`rnea_local`](super::rnea_f64::rnea_local)
//! (eq. 2-3, Featherstone body frames), with the chain's structure spelled out:
//!
//! * Forward pass: the velocity `v_i` and acceleration `a_i` (gravity as the base
//!   acceleration `-g`) move together, in the two lanes of a [`Pair`], through
//!   `iXp = (E^T, t)` with `E = R Rz(q)` ([`RzPerm::act_inv_motion`]: `E^T u` in 5 products
//!   instead of 9), then `v += z qd`, `a += z qdd + v x z qd`.
//! * The body force `f_i = I_i a_i + v_i x* I_i v_i`: `I a` and `I v` in the two lanes of one
//!   compact-inertia product `(I_o w + h x l, m l - h x w)`.
//! * Backward pass: one running force `F_{i-1} = f_{i-1} + pXi* F_i` (no per-body sum in
//!   memory), `tau_i = (F_i)_{n,z}` plus the motor terms of
//!   [`motor_torque`]; the last step, into the root joint's
//!   frame, needs only the z moment ([`RzPerm::force_moment_z`]).
//!
//! The root joint's placement (base transform) is arbitrary, so the root uses the dense
//! [`LocalXf`]. Every product of the generic kernel with a non-constant factor is kept, so a
//! non-finite input reaches its own joint's torque exactly as `output_screen` argues; only
//! products with the structural zeros of the permutation rows are skipped.

use super::crba_chain::MAX_CHAIN;
use super::local::LocalXf;
use super::pair::Pair;
use super::rnea_f64::motor_torque;
use super::rz_perm::RzPerm;
use super::sincos::cos_sin_all;
use super::subspace_f64::{Subspace, add_joint_motion};
use crate::model::Model;
use crate::spatial::{Inertia, Motion, Vec3};

/// A force `(n, f)` as six numbers `n_x, n_y, n_z, f_x, f_y, f_z`.
pub(super) type Force6 = [f64; 6];

/// `a x b`.
#[inline(always)]
pub(super) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `a x b` on two lanes.
#[inline(always)]
fn cross2(a: [Pair; 3], b: [Pair; 3]) -> [Pair; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Lane `k` of three pairs.
#[inline(always)]
pub(super) fn lane(p: &[Pair; 3], k: usize) -> [f64; 3] {
    [p[0].0[k], p[1].0[k], p[2].0[k]]
}

/// `f = I a + v x* (I v)` for the motions `(w, l)` holding `v` in lane 0 and `a` in lane 1:
/// `I u = (I_o w + h x l, m l - h x w)` on both lanes, then
/// `v x* p = (w_v x p_n + l_v x p_f, w_v x p_f)` (as `Inertia::mul_motion` and
/// `Motion::cross_force`).
#[inline(always)]
pub(super) fn body_force(y: &Inertia<f64>, w: [Pair; 3], l: [Pair; 3]) -> Force6 {
    let io = &y.rot_origin.0;
    let h = y.first_moment.0;
    let sp = Pair::splat;
    let hs = [sp(h[0]), sp(h[1]), sp(h[2])];
    let iw = |r: usize| sp(io[r][0]) * w[0] + sp(io[r][1]) * w[1] + sp(io[r][2]) * w[2];
    let hl = cross2(hs, l);
    let hw = cross2(hs, w);
    let m = sp(y.mass);
    let pn = [iw(0) + hl[0], iw(1) + hl[1], iw(2) + hl[2]];
    let pf = [l[0] * m - hw[0], l[1] * m - hw[1], l[2] * m - hw[2]];
    let (wv, lv) = (lane(&w, 0), lane(&l, 0));
    let (nv, fv) = (lane(&pn, 0), lane(&pf, 0));
    let (na, fa) = (lane(&pn, 1), lane(&pf, 1));
    let (c1, c2, c3) = (cross(wv, nv), cross(lv, fv), cross(wv, fv));
    [
        na[0] + (c1[0] + c2[0]),
        na[1] + (c1[1] + c2[1]),
        na[2] + (c1[2] + c2[2]),
        fa[0] + c3[0],
        fa[1] + c3[1],
        fa[2] + c3[2],
    ]
}

/// `v += z qd`, `a += z qdd + v x z qd` on the lanes (`v` in 0, `a` in 1), as
/// [`add_joint_motion`] does for a joint about z.
#[inline(always)]
pub(super) fn add_rev_z(w: &mut [Pair; 3], l: &mut [Pair; 3], qd: f64, qdd: f64) {
    w[2].0[0] += qd;
    w[0].0[1] += w[1].0[0] * qd;
    w[1].0[1] -= w[0].0[0] * qd;
    w[2].0[1] += qdd;
    l[0].0[1] += l[1].0[0] * qd;
    l[1].0[1] -= l[0].0[0] * qd;
}

/// `pXi* F`: `f' = E f`, `n' = E n + t x f'`, with `n` and `f` in the two lanes of each
/// rotated pair.
#[inline(always)]
pub(super) fn act_force<const Z: usize>(x: &RzPerm<Z>, f: &Force6) -> Force6 {
    force_to_parent(|v| x.rotate(v), x.t, f)
}

/// `f' = E f`, `n' = E n + t x f'` for the rotation `rotate` (`v -> E v` on both lanes).
#[inline(always)]
pub(super) fn force_to_parent(
    rotate: impl Fn([Pair; 3]) -> [Pair; 3],
    t: [f64; 3],
    f: &Force6,
) -> Force6 {
    let r = rotate([Pair([f[0], f[3]]), Pair([f[1], f[4]]), Pair([f[2], f[5]])]);
    let (en, fl) = (lane(&r, 0), lane(&r, 1));
    let tf = cross(t, fl);
    [
        en[0] + tf[0],
        en[1] + tf[1],
        en[2] + tf[2],
        fl[0],
        fl[1],
        fl[2],
    ]
}

/// Only the z moment of [`act_force`].
#[inline(always)]
fn moment_z<const Z: usize>(x: &RzPerm<Z>, f: &Force6) -> f64 {
    let p = x.force_moment_z(
        [Pair([f[0], 0.0]), Pair([f[1], 0.0]), Pair([f[2], 0.0])],
        [Pair([f[3], 0.0]), Pair([f[4], 0.0]), Pair([f[5], 0.0])],
    );
    p.0[0]
}

/// `F + G`.
#[inline(always)]
fn add(a: &Force6, b: &Force6) -> Force6 {
    [
        a[0] + b[0],
        a[1] + b[1],
        a[2] + b[2],
        a[3] + b[3],
        a[4] + b[4],
        a[5] + b[5],
    ]
}

/// Inverse dynamics with gravity, armature and friction of a chain accepted by
/// [`is_rev_z_perm_chain`](super::crba_chain::is_rev_z_perm_chain):
/// `tau` (`n` entries) for `q`, `qd` and `qdd` (`None`: zero), inputs assumed checked;
/// Writes `[cos q_j, sin q_j]` of every joint into `cs` (at least `n` entries), for the mass
/// matrix of the same call ([`crba_chain`](super::crba_chain::crba_chain)). The body forces
/// wait for the backward pass in a stack array; the placements are rebuilt there from `cs`
/// (8 products each): storing them took 77 fewer instructions but measured 7 % slower
/// (423 -> 393 ns), and keeping both in the heap buffers of `Data` slower still.
#[inline(always)]
pub(crate) fn rnea_chain(
    model: &Model,
    q: &[f64],
    qd: &[f64],
    qdd: Option<&[f64]>,
    tau: &mut [f64],
    cs: &mut [[f64; 2]],
) {
    let n = model.dof().clamp(1, MAX_CHAIN);
    let bodies = &model.bodies[..n];
    let xf = &model.xf[..n];
    let (q, qd, tau) = (&q[..n], &qd[..n], &mut tau[..n]);
    let qdd_of = |i: usize| qdd.map_or(0.0, |a| a[i]);
    let cs = &mut cs[..n];
    let mut fb = [[0.0; 6]; MAX_CHAIN];

    // The root: dense placement (base transform), parent velocity zero, parent
    // acceleration `-g` (exactly `rnea_local`'s first body).
    let b0 = &bodies[0];
    // Every joint's `sin_cos` first, two at a time.
    cos_sin_all(cs, |j| bodies[j].joint_angle(q[j]));
    let x0 = LocalXf::rev_z(b0, cs[0][0], cs[0][1]);
    let mut v = Motion::zeros();
    let mut a = x0.act_inv_motion(&Motion::new(Vec3::zeros(), -model.gravity));
    add_joint_motion(Subspace::RevZ, &b0.axis, &mut v, &mut a, qd[0], qdd_of(0));
    let pair3 = |x: &Vec3<f64>, y: &Vec3<f64>| {
        [
            Pair([x.0[0], y.0[0]]),
            Pair([x.0[1], y.0[1]]),
            Pair([x.0[2], y.0[2]]),
        ]
    };
    let mut w = pair3(&v.angular, &a.angular);
    let mut l = pair3(&v.linear, &a.linear);
    fb[0] = body_force(&b0.inertia, w, l);

    for i in 1..n {
        let b = &bodies[i];
        let [c, s] = cs[i];
        (w, l) = match xf[i].z_row() {
            Some(0) => RzPerm::<0>::new(&b.placement, c, s).act_inv_motion(w, l),
            Some(1) => RzPerm::<1>::new(&b.placement, c, s).act_inv_motion(w, l),
            _ => RzPerm::<2>::new(&b.placement, c, s).act_inv_motion(w, l),
        };
        add_rev_z(&mut w, &mut l, qd[i], qdd_of(i));
        fb[i] = body_force(&b.inertia, w, l);
    }

    let motor = |i: usize| motor_torque(model, &bodies[i], qd[i], qdd_of(i));
    let mut f = fb[n - 1];
    for i in (2..n).rev() {
        tau[i] = f[2] + motor(i);
        let fp = match xf[i].z_row() {
            Some(0) => act_force(
                &RzPerm::<0>::new(&bodies[i].placement, cs[i][0], cs[i][1]),
                &f,
            ),
            Some(1) => act_force(
                &RzPerm::<1>::new(&bodies[i].placement, cs[i][0], cs[i][1]),
                &f,
            ),
            _ => act_force(
                &RzPerm::<2>::new(&bodies[i].placement, cs[i][0], cs[i][1]),
                &f,
            ),
        };
        f = add(&fb[i - 1], &fp);
    }
    let mut root_z = fb[0][2];
    if n >= 2 {
        tau[1] = f[2] + motor(1);
        root_z += match xf[1].z_row() {
            Some(0) => moment_z(
                &RzPerm::<0>::new(&bodies[1].placement, cs[1][0], cs[1][1]),
                &f,
            ),
            Some(1) => moment_z(
                &RzPerm::<1>::new(&bodies[1].placement, cs[1][0], cs[1][1]),
                &f,
            ),
            _ => moment_z(
                &RzPerm::<2>::new(&bodies[1].placement, cs[1][0], cs[1][1]),
                &f,
            ),
        };
    }
    tau[0] = root_z + motor(0);
}

simd::dispatched! {
    /// [`rnea_chain`] with `qdd`, built for each instruction set and run in the CPU's best
    /// ([`simd`]): the inverse dynamics entry point's kernel for chains.
    pub(crate) fn rnea_chain_dispatched['a][](
        model: &'a Model,
        q: &'a [f64],
        qd: &'a [f64],
        qdd: &'a [f64],
        tau: &'a mut [f64],
        cs: &'a mut [[f64; 2]],
    ) {
        rnea_chain(model, q, qd, Some(qdd), tau, cs)
    }
}
