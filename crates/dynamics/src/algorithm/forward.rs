//! Forward dynamics, eq. (8): `qdd = M(q)^-1 (tau - h(q, qd))` with `h = rnea(q, qd, 0)`
//! (Coriolis, gravity and friction) and `M` from CRBA (with armature), by Cholesky.

use super::aba::aba_f64;
use super::cholesky::{
    cholesky_f64_in_place, cholesky_f64_solve_in_place, cholesky_in_place, cholesky_solve_in_place,
};
use super::crba::crba_with;
use super::crba_chain::{MAX_CHAIN, crba_chain, is_rev_z_perm_chain};
use super::crba_f64::crba_local;
use super::rnea::rnea_with;
use super::rnea_chain::rnea_chain;
use super::rnea_f64::{rnea_local, update_local};
use crate::data::Data;
use crate::error::{DynamicsError, check_state};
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
    check_forward_inputs(model, data, q, qd, tau)?;
    forward_unchecked(model, data, q, qd, tau)?;
    Ok(&data.qdd)
}

/// Forward dynamics by the articulated-body algorithm (f64): `qdd` for torques `tau`, with
/// the model's armature and friction; the same result as [`forward_dynamics`] (which picks
/// the faster route) to rounding. Errors if `M` is not positive definite.
pub fn aba<'a>(
    model: &Model,
    data: &'a mut Data<f64>,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'a [f64], DynamicsError> {
    check_forward_inputs(model, data, q, qd, tau)?;
    aba_f64(model, data, q, qd, tau)?;
    Ok(&data.qdd)
}

/// Forward dynamics by CRBA, bias RNEA and Cholesky (f64 kernels): see [`aba`].
pub fn forward_dynamics_crba<'a>(
    model: &Model,
    data: &'a mut Data<f64>,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'a [f64], DynamicsError> {
    check_forward_inputs(model, data, q, qd, tau)?;
    forward_crba_f64(model, data, q, qd, tau)?;
    Ok(&data.qdd)
}

/// The checks every public forward-dynamics entry point makes: workspace sized for `model`,
/// `q`, `qd`, `tau` of length `n` and finite.
fn check_forward_inputs<S: Real>(
    model: &Model,
    data: &Data<S>,
    q: &[S],
    qd: &[S],
    tau: &[S],
) -> Result<(), DynamicsError> {
    data.check(model)?;
    let n = model.dof();
    check_state(n, q, qd, "tau", tau)
}

/// Forward dynamics into `data.qdd` (and, on the CRBA route, `M` into `data.mass` and its
/// factor into `data.chol`); inputs assumed checked. `f64` runs the f64 kernels
/// ([`forward_crba_f64`]), other scalars [`forward_generic`].
#[inline]
pub(crate) fn forward_unchecked<S: Real>(
    model: &Model,
    data: &mut Data<S>,
    q: &[S],
    qd: &[S],
    tau: &[S],
) -> Result<(), DynamicsError> {
    match data.as_f64() {
        Some(d) => forward_crba_f64(model, d, q, qd, tau),
        None => forward_generic(model, data, q, qd, tau),
    }
}

/// The f64 CRBA route: `liMi(q)` folded once, then the bias RNEA and the CRBA on it, Cholesky;
/// for a chain accepted by [`is_rev_z_perm_chain`] the chain kernels [`rnea_chain`] and
/// [`crba_chain`], which share each joint's `cos q`, `sin q`.
pub(crate) fn forward_crba_f64<S: Real>(
    model: &Model,
    data: &mut Data<f64>,
    q: &[S],
    qd: &[S],
    tau: &[S],
) -> Result<(), DynamicsError> {
    let n = model.dof();
    if is_rev_z_perm_chain(model) {
        // The chain kernels: the bias RNEA leaves `cos q_j`, `sin q_j` for the CRBA.
        let (mut qf, mut qdf) = ([0.0; MAX_CHAIN], [0.0; MAX_CHAIN]);
        for i in 0..n {
            qf[i] = re(q[i]);
            qdf[i] = re(qd[i]);
        }
        let mut cs = [[0.0; 2]; MAX_CHAIN];
        rnea_chain(model, &qf, &qdf, None, &mut data.tau, &mut cs);
        data.h.copy_from_slice(&data.tau);
        crba_chain(model, |j| cs[j], &mut data.mass, true);
    } else {
        update_local(model, data, q);
        rnea_local(model, data, Some(qd), None, true, true);
        data.h.copy_from_slice(&data.tau);
        crba_local(model, data, true);
    }
    data.chol.copy_from_slice(&data.mass);
    cholesky_f64_in_place(&mut data.chol, n)?;
    for i in 0..n {
        data.qdd[i] = re(tau[i]) - data.h[i];
    }
    cholesky_f64_solve_in_place(&data.chol, n, &mut data.qdd);
    if data.qdd.iter().any(|x| !x.is_finite()) {
        return Err(DynamicsError::NonFiniteOutput { what: "qdd" });
    }
    Ok(())
}

/// Forward dynamics for any scalar: bias RNEA, CRBA and Cholesky.
pub(crate) fn forward_generic<S: Real>(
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
