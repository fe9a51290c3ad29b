//! The f64 CRBA kernel: the recursion of [`crba_with`](super::crba_with) on the folded
//! placements in `data.local` (see [`LocalXf`]), so that the
//! forward dynamics computes each joint's `sin_cos` and `liMi` once for both the bias RNEA
//! and the mass matrix.
//!
//! Backward pass: `Ic_p += pXi* Ic_i iXp`; column i: `F = Ic_i S_i`, `M_ii = S_i . F`, then
//! up the chain `F = pXj* F`, `M_ji = M_ij = S_j . F`.
//!
//! Serial chains of revolute joints about z with signed-permutation placements (DH arms with
//! quarter-turn twists and offsets, the PUMA-560) go to the structured kernel
//! [`crba_chain`](super::crba_chain) instead, which needs only each joint's `cos q`, `sin q`.

use super::crba_chain::{MAX_CHAIN, crba_chain, is_rev_z_perm_chain};
use super::joint::JointXf;
use super::local::LocalXf;
use super::rnea_f64::update_local;
use super::sincos::sin_cos;
use super::subspace_f64::{Subspace, dot, inertia_times};
use crate::data::Data;
use crate::model::Model;
use crate::scalar::{Real, re};
use crate::spatial::Inertia;

/// Fills `data.mass` (row-major, both triangles) from the placements in `data.local`;
/// `armature` adds the reflected rotor inertias.
pub(crate) fn crba_local(model: &Model, data: &mut Data<f64>, armature: bool) {
    let Data {
        local, ycrb, mass, ..
    } = data;
    crba_into(model, local, ycrb, mass, armature);
}

/// `[cos, sin]` of the joint angles after the root (the root's entry is unused).
#[inline(always)]
fn chain_cos_sin<S: Real>(model: &Model, q: &[S]) -> [[f64; 2]; MAX_CHAIN] {
    let mut cs = [[1.0, 0.0]; MAX_CHAIN];
    let later = q.get(1..).unwrap_or(&[]).iter().zip(&model.bodies[1..]);
    for (c, (qj, b)) in cs[1..].iter_mut().zip(later) {
        let (s, co) = sin_cos(b.joint_angle(re(*qj)));
        *c = [co, s];
    }
    cs
}

/// `M(q)` into `data.mass` from the joint angles; `armature` adds the reflected rotor
/// inertias. A chain accepted by [`is_rev_z_perm_chain`] needs only `cos q_j`, `sin q_j` of
/// the joints after the root ([`crba_chain`]), so `data.local` is left as it is; other models
/// fold their placements into `data.local` and run [`crba_local`].
pub(crate) fn crba_f64<S: Real>(model: &Model, data: &mut Data<f64>, q: &[S], armature: bool) {
    if is_rev_z_perm_chain(model) {
        let cs = chain_cos_sin(model, q);
        crba_chain(model, |j| cs[j], &mut data.mass, armature);
        return;
    }
    update_local(model, data, q);
    crba_local(model, data, armature);
}

/// [`crba_f64`] with armature, writing `M` into `mass` (`n x n`, both triangles) instead of
/// `data.mass`.
pub(crate) fn mass_matrix_f64(model: &Model, data: &mut Data<f64>, q: &[f64], mass: &mut [f64]) {
    if is_rev_z_perm_chain(model) {
        let cs = chain_cos_sin(model, q);
        crba_chain(model, |j| cs[j], mass, true);
        return;
    }
    update_local(model, data, q);
    let Data { local, ycrb, .. } = data;
    crba_into(model, local, ycrb, mass, true);
}

/// [`crba_local`] writing `M` into `mass` (`n x n`, both triangles, so row- and column-major
/// alike): the workspace's output matrix takes it without a copy. Every entry is written
/// (the entries of joints on different branches are zeroed during the walk), so the
/// buffer needs no clearing first.
pub(crate) fn crba_into(
    model: &Model,
    local: &[LocalXf],
    ycrb: &mut [Inertia<f64>],
    mass: &mut [f64],
    armature: bool,
) {
    if is_rev_z_perm_chain(model) {
        crba_chain(model, |j| local[j].cs, mass, armature);
        return;
    }
    let n = model.dof();
    let bodies = &model.bodies[..n];
    let local = &local[..n];
    let kinds = &model.subspace[..n];
    let xf = &model.xf[..n];
    let ycrb = &mut ycrb[..n];
    let mass = &mut mass[..n * n];
    for (y, b) in ycrb.iter_mut().zip(bodies) {
        *y = b.inertia;
    }
    mass.fill(0.0);
    for i in (0..n).rev() {
        let bi = &bodies[i];
        let mut f = inertia_times(kinds[i], &bi.axis, &ycrb[i]);
        let mut mii = dot(kinds[i], &bi.axis, &f);
        if armature {
            mii += bi.actuator.armature;
        }
        mass[i * n + i] = mii;
        // Up the path to the root: `M_ji` for the ancestors j; the joints k in between two
        // consecutive ancestors (and below the last) are on other branches: `M_ik = 0`.
        let mut j = i;
        while let Some(p) = bodies[j].parent {
            let m = if bodies[p].parent.is_none() && kinds[p] == Subspace::RevZ {
                // Last step to a root joint about z: only `z . n'` of `pXj* F` is needed.
                local[j].force_moment_z(&f)
            } else {
                f = local[j].act_force(&f);
                dot(kinds[p], &bodies[p].axis, &f)
            };
            j = p;
            mass[i * n + j] = m;
            mass[j * n + i] = m;
        }
        if let Some(p) = bi.parent {
            let yi = if kinds[i] == Subspace::RevZ && xf[i].is_permutation() {
                // Rz I Rz^T by the double-angle formula (11 products), then the constant
                // signed permutation (none): cheaper than the dense E I E^T (45).
                let [c, s] = local[i].cs;
                xf[i].act_inertia_f64(&JointXf::RevZ { c, s }.act_inertia(&ycrb[i]))
            } else {
                local[i].act_inertia(&ycrb[i])
            };
            ycrb[p] += yi;
        }
    }
}
