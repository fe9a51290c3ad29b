//! Kinetic and potential energy.

use super::kinematics::update_placements;
use super::rnea::rnea_with;
use crate::data::Data;
use crate::error::{DynamicsError, check_input};
use crate::model::Model;
use crate::scalar::Real;
use crate::scalar::cst;
use crate::spatial::{Inertia, Vec3};

/// Kinetic energy `T = 1/2 qd^T M(q) qd = sum_i 1/2 v_i . I_i v_i + 1/2 sum_j armature_j qd_j^2`.
pub fn kinetic_energy<S: Real>(
    model: &Model,
    data: &mut Data<S>,
    q: &[S],
    qd: &[S],
) -> Result<S, DynamicsError> {
    data.check(model)?;
    check_input("q", q, model.dof())?;
    check_input("qd", qd, model.dof())?;
    rnea_with(model, data, q, Some(qd), None, false, false);
    let mut t = S::zero();
    let half = cst::<S>(0.5);
    for (i, b) in model.bodies.iter().enumerate() {
        t += Inertia::from_f64(&b.inertia).kinetic_energy(&data.v[i]);
        if b.actuator.armature != 0.0 {
            t += half * cst::<S>(b.actuator.armature) * qd[i] * qd[i];
        }
    }
    Ok(t)
}

/// Potential energy `V = -sum_i m_i g . c_i` (`c_i` the centre of mass in the base frame), so
/// that `dV/dq = g(q)`, the gravity torques.
pub fn potential_energy<S: Real>(
    model: &Model,
    data: &mut Data<S>,
    q: &[S],
) -> Result<S, DynamicsError> {
    data.check(model)?;
    check_input("q", q, model.dof())?;
    update_placements(model, data, q);
    let g = Vec3::<S>::from_f64(&model.gravity);
    let mut v = S::zero();
    for (i, b) in model.bodies.iter().enumerate() {
        data.o_m_i[i] = match b.parent {
            None => data.li_m_i[i],
            Some(p) => data.o_m_i[p] * data.li_m_i[i],
        };
        let o = &data.o_m_i[i];
        let m = cst::<S>(b.inertia.mass);
        let h =
            o.rotation.mul_vec(&Vec3::from_f64(&b.inertia.first_moment)) + o.translation.scale(m);
        v -= g.dot(&h);
    }
    Ok(v)
}
