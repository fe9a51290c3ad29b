//! The joint-side motor terms of the RNEA (`armature qdd + viscous qd + coulomb(qd)`) for the
//! specialised first-order pass, on a dual `qd` and a constant `qdd`.
//!
//! The Coulomb term mirrors `algorithm::rnea::coulomb_torque` (not exported from `algorithm`);
//! `tests/derivatives_fd.rs` and the generic-vs-chain test below keep the two in step.

use crate::model::{Actuator, CoulombMode, Model};
use crate::scalar::{Real, cst, re};

/// `armature qdd + viscous qd + coulomb(qd)` of one joint.
#[inline(always)]
pub(crate) fn motor_torque<S: Real>(model: &Model, act: &Actuator, qd: S, qdd: f64) -> S {
    let mut t = cst::<S>(act.armature * qdd);
    if act.viscous != 0.0 {
        t += qd.mul_f64(act.viscous);
    }
    let (p, n) = (act.coulomb.positive, act.coulomb.negative);
    if p != 0.0 || n != 0.0 {
        t += match model.coulomb_mode {
            // The exact step: piecewise constant, zero derivative.
            CoulombMode::Exact => {
                let r = re(qd);
                if r > 0.0 {
                    cst::<S>(p)
                } else if r < 0.0 {
                    cst::<S>(n)
                } else {
                    S::zero()
                }
            }
            CoulombMode::Smooth { eps } => {
                let t = (qd / cst::<S>(eps)).tanh();
                t * cst::<S>(0.5 * (p - n)) + t * t * cst::<S>(0.5 * (p + n))
            }
        };
    }
    t
}
