//! Forward dynamics, eq. (8): `qdd = M(q)^-1 (tau - h(q, qd))` with `h = rnea(q, qd, 0)`
//! (Coriolis, gravity and friction) and `M` from CRBA (with armature), by Cholesky.

use super::cholesky::{cholesky_in_place, cholesky_solve_in_place};
use super::crba::crba_with;
use super::rnea::rnea_with;
use crate::data::Data;
use crate::error::{DynamicsError, check_input};
use crate::model::Model;
use crate::scalar::Real;
use crate::scalar::re;

/// Joint accelerations for torques `tau`. Errors if `M` is not positive definite.
pub fn forward_dynamics<'a, S: Real>(
    model: &Model,
    data: &'a mut Data<S>,
    q: &[S],
    qd: &[S],
    tau: &[S],
) -> Result<&'a [S], DynamicsError> {
    data.check(model)?;
    let n = model.dof();
    check_input("q", q, n)?;
    check_input("qd", qd, n)?;
    check_input("tau", tau, n)?;
    forward_unchecked(model, data, q, qd, tau)?;
    Ok(&data.qdd)
}

/// Forward dynamics into `data.qdd` (and the factor into `data.chol`); inputs assumed checked.
pub(crate) fn forward_unchecked<S: Real>(
    model: &Model,
    data: &mut Data<S>,
    q: &[S],
    qd: &[S],
    tau: &[S],
) -> Result<(), DynamicsError> {
    let n = model.dof();
    rnea_with(model, data, q, Some(qd), None, true, true);
    for i in 0..n {
        data.h[i] = data.tau[i];
    }
    crba_with(model, data, q, true);
    data.chol.copy_from_slice(&data.mass);
    cholesky_in_place(&mut data.chol, n)?;
    for i in 0..n {
        data.qdd[i] = tau[i] - data.h[i];
    }
    cholesky_solve_in_place(&data.chol, n, &mut data.qdd);
    if data.qdd.iter().any(|x| !re(*x).is_finite()) {
        return Err(DynamicsError::NonFiniteOutput { what: "qdd" });
    }
    Ok(())
}
