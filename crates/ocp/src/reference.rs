//! A tracking reference for an arm from a desired joint trajectory: `x̄_k = (q(t_k), q̇(t_k))`
//! and the feedforward `ū_k = ID(q, q̇, q̈)(t_k)` (paper eq. 1-2), `t_k = k dt`.

use crate::error::OcpError;
use dynamics::{Model, Workspace};

/// `(x_ref, u_ref)` for `n` periods of `dt`: `n + 1` states and `n` torques, knot after knot, in
/// the layout of [`crate::TrackingCost::set_reference`]. `sample(t, q, qd, qdd)` writes the
/// desired trajectory at `t`.
pub fn arm_reference(
    model: &Model,
    n: usize,
    dt: f64,
    mut sample: impl FnMut(f64, &mut [f64], &mut [f64], &mut [f64]),
) -> Result<(Vec<f64>, Vec<f64>), OcpError> {
    if n == 0 {
        return Err(OcpError::EmptyHorizon(n));
    }
    let dof = model.dof();
    let mut ws = Workspace::new(model);
    let mut x_ref = vec![0.0; (n + 1) * 2 * dof];
    let mut u_ref = vec![0.0; n * dof];
    let (mut q, mut qd, mut qdd) = (vec![0.0; dof], vec![0.0; dof], vec![0.0; dof]);
    for k in 0..=n {
        sample(k as f64 * dt, &mut q, &mut qd, &mut qdd);
        let x = &mut x_ref[k * 2 * dof..(k + 1) * 2 * dof];
        x[..dof].copy_from_slice(&q);
        x[dof..].copy_from_slice(&qd);
        if k < n {
            let tau = ws
                .inverse_dynamics(model, &q, &qd, &qdd)
                .map_err(|source| OcpError::Robot { knot: k, source })?;
            u_ref[k * dof..(k + 1) * dof].copy_from_slice(tau);
        }
    }
    Ok((x_ref, u_ref))
}
