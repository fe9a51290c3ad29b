//! The f64 RNEA kernel: the same recursion as [`rnea_with`](super::rnea_with) (eq. 2-3,
//! Featherstone body frames) on the folded placements [`LocalXf`] and the spelled-out joint
//! subspaces of [`subspace_f64`](super::subspace_f64), so each body costs one dense rotation
//! per 3-vector instead of a constant and a joint factor, and `v x S qd` four products
//! instead of a general motion cross product.

use super::local::LocalXf;
use super::rnea::coulomb_torque;
use super::subspace_f64::{add_joint_motion, dot};
use crate::data::Data;
use crate::model::{Body, Model};
use crate::scalar::{Real, re};
use crate::spatial::{Motion, Vec3};

/// Fills `data.local` with `liMi(q)` for every body (one `sin_cos` per revolute joint).
/// The inputs are read through [`re`], the identity for the `f64` the dispatch passes (the
/// generic element type only lets the generic entry points call the kernels without a copy).
#[inline(always)]
pub(crate) fn update_local<S: Real>(model: &Model, data: &mut Data<f64>, q: &[S]) {
    let kinds = model.subspace.iter();
    for (((b, &k), x), &qi) in model
        .bodies
        .iter()
        .zip(kinds)
        .zip(data.local.iter_mut())
        .zip(q)
    {
        *x = LocalXf::new(b, k, re(qi));
    }
}

/// Armature, viscous and Coulomb torque of body `b`'s actuator.
#[inline(always)]
pub(crate) fn motor_torque(model: &Model, b: &Body, qd: f64, qdd: f64) -> f64 {
    let act = &b.actuator;
    let mut t = act.armature * qdd + act.viscous * qd;
    if act.coulomb.positive != 0.0 || act.coulomb.negative != 0.0 {
        t += coulomb_torque::<f64>(
            model.coulomb_mode,
            act.coulomb.positive,
            act.coulomb.negative,
            qd,
        );
    }
    t
}

/// The RNEA on the placements already in `data.local`, writing `data.tau` (and `v`, `a`,
/// `f`). `qd`/`qdd` `None` mean zero; `gravity` includes the base acceleration `-g`;
/// `motor` adds armature and friction. Inputs are assumed checked.
pub(crate) fn rnea_local<S: Real>(
    model: &Model,
    data: &mut Data<f64>,
    qd: Option<&[S]>,
    qdd: Option<&[S]>,
    gravity: bool,
    motor: bool,
) {
    let n = model.dof();
    let bodies = &model.bodies[..n];
    let local = &data.local[..n];
    let kinds = &model.subspace[..n];
    let a0 = if gravity {
        Motion::new(Vec3::zeros(), -model.gravity)
    } else {
        Motion::zeros()
    };
    for (i, b) in bodies.iter().enumerate() {
        let x = &local[i];
        let (mut v, mut a) = match b.parent {
            None => (Motion::zeros(), x.act_inv_motion(&a0)),
            Some(p) => (x.act_inv_motion(&data.v[p]), x.act_inv_motion(&data.a[p])),
        };
        let qdi = qd.map_or(0.0, |v| re(v[i]));
        let qddi = qdd.map_or(0.0, |v| re(v[i]));
        add_joint_motion(kinds[i], &b.axis, &mut v, &mut a, qdi, qddi);
        let hv = b.inertia.mul_motion(&v);
        data.f[i] = b.inertia.mul_motion(&a) + v.cross_force(&hv);
        data.v[i] = v;
        data.a[i] = a;
    }
    for (i, b) in bodies.iter().enumerate().rev() {
        let fi = data.f[i];
        let mut t = dot(kinds[i], &b.axis, &fi);
        if motor {
            let qdi = qd.map_or(0.0, |v| re(v[i]));
            let qddi = qdd.map_or(0.0, |v| re(v[i]));
            t += motor_torque(model, b, qdi, qddi);
        }
        data.tau[i] = t;
        if let Some(p) = b.parent {
            let fp = local[i].act_force(&fi);
            data.f[p] += fp;
        }
    }
}

/// [`update_local`] then [`rnea_local`].
pub(crate) fn rnea_f64<S: Real>(
    model: &Model,
    data: &mut Data<f64>,
    q: &[S],
    qd: Option<&[S]>,
    qdd: Option<&[S]>,
    gravity: bool,
    motor: bool,
) {
    update_local(model, data, q);
    rnea_local(model, data, qd, qdd, gravity, motor);
}
