//! Composite-rigid-body algorithm: the joint-space mass matrix `M(q)` (eq. 2's `H`), plus the
//! armature on the diagonal.
//!
//! Backward pass: composite inertia `Ic_p += pXi* Ic_i iXp`; column i: `F = Ic_i S_i`,
//! `M_ii = S_i . F`, then up the chain `F = pXj* F`, `M_ji = M_ij = S_j . F`.
//!
//! The transforms `pXi = placement_i J_i(q_i)` are applied in their sparse factors: the joint
//! rotation about z by its cosine and sine ([`JointXf`]), the constant placement by a signed
//! permutation and mixed `f64` products ([`ConstXf`](crate::spatial::ConstXf)); the composite
//! inertia is transformed with the symmetric parallel-axis formula.

use super::crba_f64::crba_f64;
use super::joint::JointXf;
use super::kinematics::subspace_dot;
use crate::data::Data;
use crate::error::{DynamicsError, check_input};
use crate::model::{Body, JointKind, Model};
use crate::scalar::Real;
use crate::spatial::{Force, Inertia, Vec3};

/// `Ic S` for the joint's motion subspace `S` (`(u, 0)` revolute, `(0, u)` prismatic), with the
/// constant axis `u` by mixed products: revolute `(I_o u, u x h)`, prismatic `(h x u, m u)`.
#[inline(always)]
fn inertia_times_subspace<S: Real>(b: &Body, y: &Inertia<S>) -> Force<S> {
    let u = &b.axis;
    let h = &y.first_moment;
    match b.kind {
        JointKind::Revolute => Force {
            angular: Vec3([
                u.dot_s(&Vec3(y.rot_origin.0[0])),
                u.dot_s(&Vec3(y.rot_origin.0[1])),
                u.dot_s(&Vec3(y.rot_origin.0[2])),
            ]),
            linear: u.cross_s(h),
        },
        JointKind::Prismatic => Force {
            angular: -u.cross_s(h),
            linear: u.scale_s(y.mass),
        },
    }
}

/// Fills `data.mass` (row-major) for configuration `q`; `armature` adds the reflected rotor
/// inertias. Inputs are assumed checked. For `f64` it runs the f64 kernels ([`crba_f64`]),
/// otherwise [`crba_generic`].
#[inline]
pub(crate) fn crba_with<S: Real>(model: &Model, data: &mut Data<S>, q: &[S], armature: bool) {
    match data.as_f64() {
        Some(d) => crba_f64(model, d, q, armature),
        None => crba_generic(model, data, q, armature),
    }
}

/// The CRBA for any scalar (dual numbers for the derivatives), on the sparse factors.
pub(crate) fn crba_generic<S: Real>(model: &Model, data: &mut Data<S>, q: &[S], armature: bool) {
    let n = model.dof();
    for (i, b) in model.bodies.iter().enumerate() {
        data.joint[i] = JointXf::new(b, q[i]);
        data.ycrb[i] = Inertia::from_f64(&b.inertia);
    }
    for i in (0..n).rev() {
        let bi = &model.bodies[i];
        let mut f = inertia_times_subspace(bi, &data.ycrb[i]);
        let mut mii = subspace_dot(bi, &f);
        if armature && bi.actuator.armature != 0.0 {
            mii += crate::scalar::cst::<S>(bi.actuator.armature);
        }
        // Entries of joints not on i's path to the root stay zero (trees).
        for k in 0..i {
            data.mass[i * n + k] = S::zero();
            data.mass[k * n + i] = S::zero();
        }
        data.mass[i * n + i] = mii;
        let mut j = i;
        while let Some(p) = model.bodies[j].parent {
            f = model.xf[j].act_force(&data.joint[j].act_force(&f));
            j = p;
            let m = subspace_dot(&model.bodies[j], &f);
            data.mass[i * n + j] = m;
            data.mass[j * n + i] = m;
        }
        if let Some(p) = bi.parent {
            let yi = model.xf[i].act_inertia(&data.joint[i].act_inertia(&data.ycrb[i]));
            data.ycrb[p] += yi;
        }
    }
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
