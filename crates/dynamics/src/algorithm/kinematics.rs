//! Forward kinematics: joint placements `liMi(q) = placement_i * J_i(q)`, base-frame poses
//! `oMi = oM_parent * liMi`, link and tool frames.

use crate::data::Data;
use crate::error::{DynamicsError, check_input};
use crate::model::{Body, JointKind, Model};
use crate::scalar::Real;
use crate::spatial::{Mat3, Motion, Transform, Vec3};

/// The joint motion `J(q)`: rotation by `q` about the axis, or translation `q` along it.
#[inline]
pub fn joint_transform<S: Real>(body: &Body, q: S) -> Transform<S> {
    match body.kind {
        JointKind::Revolute => Transform::from_rotation(Mat3::rotation(&body.axis, q)),
        JointKind::Prismatic => Transform::from_translation(Vec3::from_f64(&body.axis).scale(q)),
    }
}

/// The joint's motion subspace `S` in the joint frame: `(u, 0)` revolute, `(0, u)` prismatic.
#[inline]
pub fn motion_subspace<S: Real>(body: &Body) -> Motion<S> {
    let u = Vec3::from_f64(&body.axis);
    match body.kind {
        JointKind::Revolute => Motion::new(u, Vec3::zeros()),
        JointKind::Prismatic => Motion::new(Vec3::zeros(), u),
    }
}

/// The joint velocity `S qd` (or acceleration `S qdd`) as a motion.
#[inline]
pub(crate) fn joint_motion<S: Real>(body: &Body, qd: S) -> Motion<S> {
    match body.kind {
        JointKind::Revolute => Motion::new(body.axis.scale_s(qd), Vec3::zeros()),
        JointKind::Prismatic => Motion::new(Vec3::zeros(), body.axis.scale_s(qd)),
    }
}

/// `S . f`, the joint's share of a spatial force.
#[inline]
pub(crate) fn subspace_dot<S: Real>(body: &Body, f: &crate::spatial::Force<S>) -> S {
    match body.kind {
        JointKind::Revolute => body.axis.dot_s(&f.angular),
        JointKind::Prismatic => body.axis.dot_s(&f.linear),
    }
}

/// Fills `liMi` (placements in the parent joint frame) for configuration `q`.
#[inline]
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
