//! Recursive Newton-Euler inverse dynamics (Featherstone, body frames), eq. (2)-(3):
//! `tau = M(q) qdd + b(q, qd) + g(q)` plus the model's armature and friction.
//!
//! Forward pass: `v_i = iXp v_p + S_i qd_i`, `a_i = iXp a_p + S_i qdd_i + v_i x S_i qd_i`, with the
//! base acceleration `a_0 = -gravity` (so gravity appears as an upward base acceleration).
//! Body force: `f_i = I_i a_i + v_i x* I_i v_i`. Backward pass: `tau_i = S_i . f_i`,
//! `f_p += pXi* f_i`. Motor terms: `+ armature qdd + viscous qd + coulomb(qd)`.

use super::joint::JointXf;
use super::kinematics::{cross_joint_motion, joint_motion, subspace_dot};
use super::rnea_f64::rnea_f64;
use crate::data::Data;
use crate::error::{DynamicsError, check_input, check_state};
use crate::model::{CoulombMode, Model};
use crate::scalar::Real;
use crate::scalar::{cst, re};
use crate::spatial::{Motion, Vec3};

/// Coulomb friction torque for velocity `qd` under `mode`.
#[inline]
pub(crate) fn coulomb_torque<S: Real>(mode: CoulombMode, positive: f64, negative: f64, qd: S) -> S {
    match mode {
        CoulombMode::Exact => {
            let r = re(qd);
            if r > 0.0 {
                cst::<S>(positive)
            } else if r < 0.0 {
                cst::<S>(negative)
            } else {
                S::zero()
            }
        }
        CoulombMode::Smooth { eps } => {
            let t = (qd / cst::<S>(eps)).tanh();
            t * cst::<S>(0.5 * (positive - negative))
                + t * t * cst::<S>(0.5 * (positive + negative))
        }
    }
}

/// The RNEA core writing `data.tau`. `qd`/`qdd` `None` mean zero; `gravity` includes the base
/// acceleration `-g`; `motor` adds armature and friction. Inputs are assumed checked.
/// For `f64` it runs the f64 kernel [`rnea_f64`], otherwise [`rnea_generic`].
#[inline]
pub(crate) fn rnea_with<S: Real>(
    model: &Model,
    data: &mut Data<S>,
    q: &[S],
    qd: Option<&[S]>,
    qdd: Option<&[S]>,
    gravity: bool,
    motor: bool,
) {
    match data.as_f64() {
        Some(d) => rnea_f64(model, d, q, qd, qdd, gravity, motor),
        None => rnea_generic(model, data, q, qd, qdd, gravity, motor),
    }
}

/// The RNEA core for any scalar (dual numbers for the derivatives): constant placements by
/// sparse mixed products, joint rotations by their cosine and sine.
pub(crate) fn rnea_generic<S: Real>(
    model: &Model,
    data: &mut Data<S>,
    q: &[S],
    qd: Option<&[S]>,
    qdd: Option<&[S]>,
    gravity: bool,
    motor: bool,
) {
    let a0 = if gravity {
        Motion::new(Vec3::zeros(), -Vec3::from_f64(&model.gravity))
    } else {
        Motion::zeros()
    };
    let zero = S::zero();
    for (i, (b, xf)) in model.bodies.iter().zip(&model.xf).enumerate() {
        let jx = JointXf::new(b, q[i]);
        data.joint[i] = jx;
        let (vp, ap) = match b.parent {
            None => (Motion::zeros(), a0),
            Some(p) => (data.v[p], data.a[p]),
        };
        let qdi = qd.map_or(zero, |v| v[i]);
        let qddi = qdd.map_or(zero, |v| v[i]);
        let vj = joint_motion(b, qdi);
        // iXp = J(q)^-1 placement^-1: the constant part by mixed products.
        let v = jx.act_inv_motion(&xf.act_inv_motion(&vp)) + vj;
        let a = jx.act_inv_motion(&xf.act_inv_motion(&ap))
            + joint_motion(b, qddi)
            + cross_joint_motion(b, &v, qdi);
        let hv = b.inertia.mul_motion_s(&v);
        data.f[i] = b.inertia.mul_motion_s(&a) + v.cross_force_r(&hv);
        data.v[i] = v;
        data.a[i] = a;
    }
    for (i, b) in model.bodies.iter().enumerate().rev() {
        let fi = data.f[i];
        let mut t = subspace_dot(b, &fi);
        if motor {
            let act = &b.actuator;
            let qdi = qd.map_or(zero, |v| v[i]);
            let qddi = qdd.map_or(zero, |v| v[i]);
            if act.armature != 0.0 {
                t += cst::<S>(act.armature) * qddi;
            }
            if act.viscous != 0.0 {
                t += cst::<S>(act.viscous) * qdi;
            }
            if act.coulomb.positive != 0.0 || act.coulomb.negative != 0.0 {
                t += coulomb_torque(
                    model.coulomb_mode,
                    act.coulomb.positive,
                    act.coulomb.negative,
                    qdi,
                );
            }
        }
        data.tau[i] = t;
        if let Some(p) = b.parent {
            let fp = model.xf[i].act_force(&data.joint[i].act_force(&fi));
            data.f[p] += fp;
        }
    }
}

/// Inverse dynamics `tau(q, qd, qdd)` of the model as configured (rigid bodies, plus armature
/// `armature * qdd`, viscous `viscous * qd` and Coulomb friction if the model has them).
pub fn rnea<'a, S: Real>(
    model: &Model,
    data: &'a mut Data<S>,
    q: &[S],
    qd: &[S],
    qdd: &[S],
) -> Result<&'a [S], DynamicsError> {
    data.check(model)?;
    let n = model.dof();
    check_state(n, q, qd, "qdd", qdd)?;
    rnea_with(model, data, q, Some(qd), Some(qdd), true, true);
    Ok(&data.tau)
}

/// Gravity torques `g(q) = rnea(q, 0, 0)`: the torques that hold the arm static.
pub fn gravity_torques<'a, S: Real>(
    model: &Model,
    data: &'a mut Data<S>,
    q: &[S],
) -> Result<&'a [S], DynamicsError> {
    data.check(model)?;
    check_input("q", q, model.dof())?;
    rnea_with(model, data, q, None, None, true, false);
    Ok(&data.tau)
}

/// Coriolis/centripetal vector `C(q, qd) qd` = rigid `rnea(q, qd, 0)` without gravity (no
/// friction).
pub fn coriolis<'a, S: Real>(
    model: &Model,
    data: &'a mut Data<S>,
    q: &[S],
    qd: &[S],
) -> Result<&'a [S], DynamicsError> {
    data.check(model)?;
    check_input("q", q, model.dof())?;
    check_input("qd", qd, model.dof())?;
    rnea_with(model, data, q, Some(qd), None, false, false);
    Ok(&data.tau)
}

/// Nonlinear effects `h(q, qd) = rnea(q, qd, 0) = C(q, qd) qd + g(q) + friction(qd)`.
pub fn nonlinear_effects<'a, S: Real>(
    model: &Model,
    data: &'a mut Data<S>,
    q: &[S],
    qd: &[S],
) -> Result<&'a [S], DynamicsError> {
    data.check(model)?;
    check_input("q", q, model.dof())?;
    check_input("qd", qd, model.dof())?;
    rnea_with(model, data, q, Some(qd), None, true, true);
    Ok(&data.tau)
}
