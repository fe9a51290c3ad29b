//! Forward kinematics: joint placements `liMi(q) = placement_i * J_i(q)`, base-frame poses
//! `oMi = oM_parent * liMi`, link and tool frames.

use crate::data::Data;
use crate::error::{DynamicsError, check_input};
use crate::model::{Body, JointKind, Model};
use crate::spatial::{Mat3, Motion, Transform, Vec3};
use dual::Scalar;

/// The joint motion `J(q)`: rotation by `q` about the axis, or translation `q` along it.
#[inline]
pub fn joint_transform<S: Scalar>(body: &Body, q: S) -> Transform<S> {
    match body.kind {
        JointKind::Revolute => Transform::from_rotation(Mat3::rotation(&body.axis, q)),
        JointKind::Prismatic => Transform::from_translation(Vec3::from_f64(&body.axis).scale(q)),
    }
}

/// The joint's motion subspace `S` in the joint frame: `(u, 0)` revolute, `(0, u)` prismatic.
#[inline]
pub fn motion_subspace<S: Scalar>(body: &Body) -> Motion<S> {
    let u = Vec3::from_f64(&body.axis);
    match body.kind {
        JointKind::Revolute => Motion::new(u, Vec3::zeros()),
        JointKind::Prismatic => Motion::new(Vec3::zeros(), u),
    }
}

/// Fills `liMi` (placements in the parent joint frame) for configuration `q`.
#[inline]
pub(crate) fn update_placements<S: Scalar>(model: &Model, data: &mut Data<S>, q: &[S]) {
    for (i, b) in model.bodies.iter().enumerate() {
        data.li_m_i[i] = Transform::from_f64(&b.placement) * joint_transform(b, q[i]);
    }
}

/// Forward kinematics of every joint frame, link frame and the tool frame, in the base frame.
/// Returns the link frames; see also [`Data::joint_frames`] and [`Data::tool_frame`].
pub fn forward_kinematics<'a, S: Scalar>(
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
