//! The joint-side motor terms of the RNEA (`armature qdd + viscous qd + coulomb(qd)`) for the
//! specialised first-order pass, on a dual `qd` and a constant `qdd`.
//!
//! The Coulomb term is the generic RNEA's `coulomb_torque`, so both passes share one friction law.

use crate::algorithm::coulomb_torque;
use crate::model::{Actuator, Model};
use crate::scalar::{Real, cst};

/// `armature qdd + viscous qd + coulomb(qd)` of one joint.
#[inline(always)]
pub(crate) fn motor_torque<S: Real>(model: &Model, act: &Actuator, qd: S, qdd: f64) -> S {
    let mut t = cst::<S>(act.armature * qdd);
    if act.viscous != 0.0 {
        t += qd.mul_f64(act.viscous);
    }
    let (p, n) = (act.coulomb.positive, act.coulomb.negative);
    if p != 0.0 || n != 0.0 {
        t += coulomb_torque(model.coulomb_mode, p, n, qd);
    }
    t
}
