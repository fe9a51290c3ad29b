//! The f64 RNEA for any tree (every model once built: `Model::finish` turns each joint frame
//! so that its joint is a rotation about or a translation along `z`), with each body's
//! placement in its own form, Pinocchio's idea of fast joint types rather than fast robots:
//!
//! * a signed-permutation placement (most URDF and DH joints) as [`RzPerm`], `E^T u` in 5
//!   products instead of 9, the velocity and the acceleration moving together in the two
//!   lanes of a [`Pair`] (the operations of [`rnea_chain`](super::rnea_chain));
//! * any other placement as the dense [`LocalXf`] of [`rnea_local`](super::rnea_f64::rnea_local),
//!   on the same two lanes;
//! * a prismatic joint as its constant rotation and the offset `q` along `z`.
//!
//! Then `v += S qd`, `a += S qdd + v x S qd`, `f = I a + v x* I v` and, backward,
//! `tau_i = S . F_i` plus the motor terms, `F_p += pXi* F_i` (eq. 2-3, Featherstone body
//! frames). Every product with a non-constant factor is kept, so a non-finite input reaches
//! its own joint's torque (see `output_screen`).

use super::local::LocalXf;
use super::pair::Pair;
use super::rnea_chain::{Force6, act_force, add_rev_z, body_force, force_to_parent, lane};
use super::rnea_f64::motor_torque;
use super::rz_perm::RzPerm;
use super::sincos::cos_sin_all;
use super::subspace_f64::Subspace;
use crate::data::Data;
use crate::model::Model;
use crate::spatial::{Force, Motion, Transform, Vec3};

type Lanes = [Pair; 3];

/// `x` in lane 0 and `y` in lane 1.
#[inline(always)]
fn lanes(x: &Vec3<f64>, y: &Vec3<f64>) -> Lanes {
    [
        Pair([x.0[0], y.0[0]]),
        Pair([x.0[1], y.0[1]]),
        Pair([x.0[2], y.0[2]]),
    ]
}

/// The signed-permutation placement `(R Rz(q), t)` of a revolute joint (`c, s`), or
/// `(R, t + R z q)` of a prismatic one (`c = 1, s = 0`, `shift = q`; the third column of `R`
/// is `+-1` in row `Z` only).
#[inline(always)]
fn perm<const Z: usize>(
    placement: &Transform<f64>,
    c: f64,
    s: f64,
    shift: Option<f64>,
) -> RzPerm<Z> {
    let mut x = RzPerm::<Z>::new(placement, c, s);
    if let Some(q) = shift {
        x.t[Z] += x.ez * q;
    }
    x
}

/// The parent's `(w, l)` lanes into the joint frame through a signed-permutation placement.
#[inline(always)]
fn perm_inv(
    z: usize,
    p: &Transform<f64>,
    cs: [f64; 2],
    shift: Option<f64>,
    w: Lanes,
    l: Lanes,
) -> (Lanes, Lanes) {
    let [c, s] = cs;
    match z {
        0 => perm::<0>(p, c, s, shift).act_inv_motion(w, l),
        1 => perm::<1>(p, c, s, shift).act_inv_motion(w, l),
        _ => perm::<2>(p, c, s, shift).act_inv_motion(w, l),
    }
}

/// A force into the parent frame through a signed-permutation placement.
#[inline(always)]
fn perm_force(
    z: usize,
    p: &Transform<f64>,
    cs: [f64; 2],
    shift: Option<f64>,
    f: &Force6,
) -> Force6 {
    let [c, s] = cs;
    match z {
        0 => act_force(&perm::<0>(p, c, s, shift), f),
        1 => act_force(&perm::<1>(p, c, s, shift), f),
        _ => act_force(&perm::<2>(p, c, s, shift), f),
    }
}

/// `w' = E^T w`, `l' = E^T (l - t x w)` on both lanes, dense.
#[inline(always)]
fn dense_inv(x: &LocalXf, w: Lanes, l: Lanes) -> (Lanes, Lanes) {
    let e = &x.e.0;
    let t = x.t.0.map(Pair::splat);
    let u = [
        l[0] - (t[1] * w[2] - t[2] * w[1]),
        l[1] - (t[2] * w[0] - t[0] * w[2]),
        l[2] - (t[0] * w[1] - t[1] * w[0]),
    ];
    let sp = Pair::splat;
    let tr = |v: &Lanes| {
        [
            sp(e[0][0]) * v[0] + sp(e[1][0]) * v[1] + sp(e[2][0]) * v[2],
            sp(e[0][1]) * v[0] + sp(e[1][1]) * v[1] + sp(e[2][1]) * v[2],
            sp(e[0][2]) * v[0] + sp(e[1][2]) * v[1] + sp(e[2][2]) * v[2],
        ]
    };
    (tr(&w), tr(&u))
}

/// `f' = E f`, `n' = E n + t x f'`, dense, `n` and `f` in the two lanes of the rotation.
#[inline(always)]
fn dense_force(x: &LocalXf, f: &Force6) -> Force6 {
    let e = &x.e.0;
    let sp = Pair::splat;
    let rotate = |v: [Pair; 3]| {
        let row = |a: usize| sp(e[a][0]) * v[0] + sp(e[a][1]) * v[1] + sp(e[a][2]) * v[2];
        [row(0), row(1), row(2)]
    };
    force_to_parent(rotate, x.t.0, f)
}

/// `v += z qd` (linear), `a += z qdd + v x (0, z qd)` for a prismatic joint along z, as
/// `add_joint_motion` does.
#[inline(always)]
fn add_prism_z(w: &Lanes, l: &mut Lanes, qd: f64, qdd: f64) {
    l[2].0[0] += qd;
    l[0].0[1] += w[1].0[0] * qd;
    l[1].0[1] -= w[0].0[0] * qd;
    l[2].0[1] += qdd;
}

simd::dispatched! {
    /// Inverse dynamics with gravity, armature and friction into `data.tau`, for any model whose
    /// joints are about or along z (every built model); inputs assumed checked. Leaves `v`, `a`,
    /// `f` of every body in `data` (the forward pass's motions, the backward pass's subtree
    /// forces) and, for the bodies with a general placement, `liMi` in `data.local`.
    /// Built for each instruction set, run in the CPU's best ([`simd`]).
    pub(crate) fn rnea_tree['a][](
        model: &'a Model,
        data: &'a mut Data<f64>,
        q: &'a [f64],
        qd: &'a [f64],
        qdd: &'a [f64],
    ) {
        let n = model.dof();
        let bodies = &model.bodies[..n];
        let (kinds, xf) = (&model.subspace[..n], &model.xf[..n]);
        debug_assert!(
            kinds.iter().all(|&k| k != Subspace::Rev),
            "joint frames aligned"
        );
        let zero = Vec3::zeros();
        let (w0, l0) = (lanes(&zero, &zero), lanes(&zero, &(-model.gravity)));
        // Every revolute joint's `sin_cos` first, two at a time: independent polynomial
        // chains that overlap, where one per body waited for its own.
        let angle = |i: usize| match kinds[i] {
            Subspace::Prism => 0.0,
            _ => bodies[i].joint_angle(q[i]),
        };
        cos_sin_all(&mut data.cs[..n], angle);
        for (i, b) in bodies.iter().enumerate() {
            let (w, l) = match b.parent {
                None => (w0, l0),
                Some(p) => (
                    lanes(&data.v[p].angular, &data.a[p].angular),
                    lanes(&data.v[p].linear, &data.a[p].linear),
                ),
            };
            let prismatic = kinds[i] == Subspace::Prism;
            let (mut w, mut l) = match (prismatic, xf[i].z_row()) {
                (false, Some(z)) => perm_inv(z, &b.placement, data.cs[i], None, w, l),
                (true, Some(z)) => perm_inv(z, &b.placement, [1.0, 0.0], Some(q[i]), w, l),
                (_, None) => {
                    let x = match kinds[i] {
                        Subspace::RevZ => LocalXf::rev_z(b, data.cs[i][0], data.cs[i][1]),
                        _ => LocalXf::new(b, kinds[i], q[i]),
                    };
                    data.local[i] = x;
                    dense_inv(&x, w, l)
                }
            };
            if prismatic {
                add_prism_z(&w, &mut l, qd[i], qdd[i]);
            } else {
                add_rev_z(&mut w, &mut l, qd[i], qdd[i]);
            }
            let f = body_force(&b.inertia, w, l);
            data.v[i] = Motion::new(Vec3(lane(&w, 0)), Vec3(lane(&l, 0)));
            data.a[i] = Motion::new(Vec3(lane(&w, 1)), Vec3(lane(&l, 1)));
            data.f[i] = Force::new(Vec3([f[0], f[1], f[2]]), Vec3([f[3], f[4], f[5]]));
        }
        for (i, b) in bodies.iter().enumerate().rev() {
            let fi = &data.f[i];
            let f = [
                fi.angular.0[0],
                fi.angular.0[1],
                fi.angular.0[2],
                fi.linear.0[0],
                fi.linear.0[1],
                fi.linear.0[2],
            ];
            let prismatic = kinds[i] == Subspace::Prism;
            let s_f = if prismatic { f[5] } else { f[2] };
            data.tau[i] = s_f + motor_torque(model, b, qd[i], qdd[i]);
            let Some(p) = b.parent else { continue };
            let fp = match (prismatic, xf[i].z_row()) {
                (false, Some(z)) => perm_force(z, &b.placement, data.cs[i], None, &f),
                (true, Some(z)) => perm_force(z, &b.placement, [1.0, 0.0], Some(q[i]), &f),
                (_, None) => dense_force(&data.local[i], &f),
            };
            let to = &mut data.f[p];
            to.angular += Vec3([fp[0], fp[1], fp[2]]);
            to.linear += Vec3([fp[3], fp[4], fp[5]]);
        }
    }
}
