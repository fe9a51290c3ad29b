//! Composite-rigid-body algorithm: the joint-space mass matrix `M(q)` (eq. 2's `H`), plus the
//! armature on the diagonal.
//!
//! Backward pass: composite inertia `Ic_p += pXi* Ic_i iXp`; column i: `F = Ic_i S_i`,
//! `M_ii = S_i . F`, then up the chain `F = pXj* F`, `M_ji = M_ij = S_j . F`.

use super::kinematics::{motion_subspace, subspace_dot, update_placements};
use crate::data::Data;
use crate::error::{DynamicsError, check_input};
use crate::model::Model;
use crate::scalar::Real;
use crate::scalar::cst;
use crate::spatial::Inertia;

/// Fills `data.mass` (row-major) for configuration `q`; `armature` adds the reflected rotor
/// inertias. Inputs are assumed checked.
pub(crate) fn crba_with<S: Real>(model: &Model, data: &mut Data<S>, q: &[S], armature: bool) {
    let n = model.dof();
    update_placements(model, data, q);
    for (i, b) in model.bodies.iter().enumerate() {
        data.ycrb[i] = Inertia::from_f64(&b.inertia);
    }
    for i in (0..n).rev() {
        let bi = &model.bodies[i];
        let si = motion_subspace::<S>(bi);
        let mut f = data.ycrb[i].mul_motion(&si);
        let mut mii = subspace_dot(bi, &f);
        if armature {
            mii += cst::<S>(bi.actuator.armature);
        }
        data.mass[i * n + i] = mii;
        let mut j = i;
        while let Some(p) = model.bodies[j].parent {
            f = data.li_m_i[j].act_force(&f);
            j = p;
            let m = subspace_dot(&model.bodies[j], &f);
            data.mass[i * n + j] = m;
            data.mass[j * n + i] = m;
        }
        // Zero the entries of joints not on i's path to the root (trees).
        for k in 0..i {
            if !is_ancestor(model, k, i) {
                data.mass[i * n + k] = S::zero();
                data.mass[k * n + i] = S::zero();
            }
        }
        if let Some(p) = bi.parent {
            let yi = data.li_m_i[i].act_inertia(&data.ycrb[i]);
            data.ycrb[p] += yi;
        }
    }
}

fn is_ancestor(model: &Model, k: usize, i: usize) -> bool {
    let mut j = i;
    while let Some(p) = model.bodies[j].parent {
        if p == k {
            return true;
        }
        j = p;
    }
    false
}

/// The mass matrix `M(q)` (row-major `n x n`, symmetric), including armature if the model has it.
pub fn crba<'a, S: Real>(
    model: &Model,
    data: &'a mut Data<S>,
    q: &[S],
) -> Result<&'a [S], DynamicsError> {
    data.check(model)?;
    check_input("q", q, model.dof())?;
    crba_with(model, data, q, true);
    Ok(&data.mass)
}
