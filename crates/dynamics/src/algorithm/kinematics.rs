//! Forward kinematics: joint placements `liMi(q) = placement_i * J_i(q)`, base-frame poses
//! `oMi = oM_parent * liMi`, link and tool frames.

use crate::data::Data;
use crate::error::{DynamicsError, check_input};
use crate::model::{Body, JointKind, Model};
use crate::scalar::Real;
use crate::spatial::{Mat3, Motion, Transform, Vec3, cross_c, mulc};

/// The joint motion `J(q)`: rotation by `q` about the axis, or translation `q` along it.
#[inline(always)]
pub fn joint_transform<S: Real>(body: &Body, q: S) -> Transform<S> {
    match body.kind {
        JointKind::Revolute => {
            Transform::from_rotation(Mat3::rotation(&body.axis, body.joint_angle(q)))
        }
        JointKind::Prismatic => Transform::from_translation(Vec3::from_f64(&body.axis).scale(q)),
    }
}

/// The joint's motion subspace `S` in the joint frame: `(u, 0)` revolute, `(0, u)` prismatic.
#[inline(always)]
pub fn motion_subspace<S: Real>(body: &Body) -> Motion<S> {
    let u = Vec3::from_f64(&body.axis);
    match body.kind {
        JointKind::Revolute => Motion::new(u, Vec3::zeros()),
        JointKind::Prismatic => Motion::new(Vec3::zeros(), u),
    }
}

/// `u * s` for the constant axis `u`, skipping zero components (for dual scalars).
#[inline(always)]
fn axis_scale<S: Real>(u: &Vec3<f64>, s: S) -> Vec3<S> {
    Vec3([mulc(u.0[0], s), mulc(u.0[1], s), mulc(u.0[2], s)])
}

/// The joint velocity `S qd` (or acceleration `S qdd`) as a motion.
#[inline(always)]
pub(crate) fn joint_motion<S: Real>(body: &Body, qd: S) -> Motion<S> {
    match body.kind {
        JointKind::Revolute => Motion::new(axis_scale(&body.axis, qd), Vec3::zeros()),
        JointKind::Prismatic => Motion::new(Vec3::zeros(), axis_scale(&body.axis, qd)),
    }
}

/// `x qd` where `x = m x u` for the constant axis `u`: `m x u = -(u x m)` by mixed products,
/// then one product by `qd` per component that is not structurally zero.
#[inline(always)]
fn cross_axis_scaled<S: Real>(m: &Vec3<S>, u: &[f64; 3], qd: S) -> Vec3<S> {
    let nu = [-u[0], -u[1], -u[2]];
    let x = cross_c(&nu, m);
    let z = S::zero();
    // (m x u)_k vanishes identically when the two other components of u are zero.
    let nz = |k: usize| !(S::SKIP_ZEROS && u[(k + 1) % 3] == 0.0 && u[(k + 2) % 3] == 0.0);
    Vec3([
        if nz(0) { x.0[0].mul_r(qd) } else { z },
        if nz(1) { x.0[1].mul_r(qd) } else { z },
        if nz(2) { x.0[2].mul_r(qd) } else { z },
    ])
}

/// The velocity-product term `v x (S qd)` of the RNEA acceleration (Featherstone's
/// `v x_m S qd`): revolute `(w x u qd, v x u qd)`, prismatic `(0, w x u qd)`, so the
/// constant axis enters by mixed products and `qd` by at most 6 scalar products instead of
/// the 18 of a general motion cross product.
#[inline(always)]
pub(crate) fn cross_joint_motion<S: Real>(body: &Body, v: &Motion<S>, qd: S) -> Motion<S> {
    if !S::SKIP_ZEROS {
        return v.cross_motion(&joint_motion(body, qd));
    }
    let u = &body.axis.0;
    match body.kind {
        JointKind::Revolute => Motion::new(
            cross_axis_scaled(&v.angular, u, qd),
            cross_axis_scaled(&v.linear, u, qd),
        ),
        JointKind::Prismatic => Motion::new(Vec3::zeros(), cross_axis_scaled(&v.angular, u, qd)),
    }
}

/// `S . f`, the joint's share of a spatial force.
#[inline(always)]
pub(crate) fn subspace_dot<S: Real>(body: &Body, f: &crate::spatial::Force<S>) -> S {
    match body.kind {
        JointKind::Revolute => body.axis.dot_s(&f.angular),
        JointKind::Prismatic => body.axis.dot_s(&f.linear),
    }
}

/// Fills `liMi` (placements in the parent joint frame) for configuration `q`.
#[inline(always)]
pub(crate) fn update_placements<S: Real>(model: &Model, data: &mut Data<S>, q: &[S]) {
    for (i, b) in model.bodies.iter().enumerate() {
        data.li_m_i[i] = b.placement.compose_s(&joint_transform(b, q[i]));
    }
}

/// Forward kinematics of every joint frame, link frame and the tool frame, in the base frame.
/// Returns the link frames; see also [`Data::joint_frames`] and [`Data::tool_frame`].
pub fn forward_kinematics<'a, S: Real>(
    model: &Model,
    data: &'a mut Data<S>,
    q: &[S],
) -> Result<&'a [Transform<S>], DynamicsError> {
    data.check(model)?;
    check_input("q", q, model.dof())?;
    update_placements(model, data, q);
    for (i, b) in model.bodies.iter().enumerate() {
        data.o_m_i[i] = match b.parent {
            None => data.li_m_i[i],
            Some(p) => data.o_m_i[p] * data.li_m_i[i],
        };
        data.link_frames[i] = data.o_m_i[i] * Transform::from_f64(&b.frame);
    }
    data.tool = data.o_m_i[model.tool_body] * Transform::from_f64(&model.tool);
    Ok(&data.link_frames)
}
