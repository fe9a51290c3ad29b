//! Articulated-body algorithm (Featherstone 2008, table 7.1) for f64: forward dynamics
//! `qdd = FD(q, qd, tau)` in O(n), with the model's armature and friction, on the folded
//! placements of [`LocalXf`](super::local::LocalXf).
//!
//! Pass 1 (out): `v_i = iXp v_p + S qd_i`, `c_i = v_i x S qd_i`, `I^A_i = I_i`,
//! `p^A_i = v_i x* I_i v_i`.
//! Pass 2 (in): `U = I^A S`, `D = S^T U + armature`, `u = tau - friction(qd) - S^T p^A`;
//! `I^a = I^A - U U^T / D`, `p^a = p^A + I^a c + U u / D`, `I^A_p += pXi* I^a iXp`,
//! `p^A_p += pXi* p^a`.
//! Pass 3 (out): `a' = iXp a_p + c` (`a_0 = -g`), `qdd = (u - U . a') / D`, `a = a' + S qdd`.
//!
//! The armature `J` enters `D` because the joint equation is
//! `tau - friction - J qdd = S^T (I^A a + p^A)`, matching the RNEA's `tau = S^T f + J qdd + ...`.

use super::rnea_f64::{motor_torque, update_local};
use super::subspace_f64::{art_times, dot, motion, velocity_product};
use crate::data::Data;
use crate::error::DynamicsError;
use crate::model::Model;
use crate::scalar::{Real, re};
use crate::spatial::{Motion, Vec3};

use super::articulated::ArtInertia;
use super::cholesky::PIVOT_TOL;

/// ABA into `data.qdd`; inputs assumed checked. Errors with
/// [`DynamicsError::SingularMassMatrix`] if a joint's articulated inertia `D_i` is not
/// positive (then `M` is not positive definite), and with `NonFiniteOutput` on overflow.
pub(crate) fn aba_f64<S: Real>(
    model: &Model,
    data: &mut Data<f64>,
    q: &[S],
    qd: &[S],
    tau: &[S],
) -> Result<(), DynamicsError> {
    let n = model.dof();
    update_local(model, data, q);
    let bodies = &model.bodies[..n];
    let local = &data.local[..n];
    let kinds = &model.subspace[..n];
    let (qd, tau) = (&qd[..n], &tau[..n]);
    let art = &mut data.art[..n];
    let bias = &mut data.f[..n];
    let vel = &mut data.v[..n];
    let cor = &mut data.a[..n];
    for i in 0..n {
        let b = &bodies[i];
        let kind = kinds[i];
        let qdi = re(qd[i]);
        let mut v = match b.parent {
            None => Motion::zeros(),
            Some(p) => local[i].act_inv_motion(&vel[p]),
        };
        v += motion(kind, &b.axis, qdi);
        cor[i] = velocity_product(kind, &b.axis, &v, qdi);
        bias[i] = v.cross_force(&b.inertia.mul_motion(&v));
        art[i] = ArtInertia::from_rigid(&b.inertia);
        vel[i] = v;
    }
    // Pivot test like the Cholesky's (`M = L^T D L` has the pivots `D_i`): positive here,
    // and above `PIVOT_TOL` times the largest once all are known.
    let mut scale = 0.0f64;
    for i in (0..n).rev() {
        let b = &bodies[i];
        let kind = kinds[i];
        let u_i = art_times(kind, &b.axis, &art[i]);
        let d = dot(kind, &b.axis, &u_i) + b.actuator.armature;
        scale = scale.max(d);
        if !(d.is_finite() && d > 0.0) {
            return Err(DynamicsError::SingularMassMatrix { pivot: i, value: d });
        }
        let uu = re(tau[i]) - motor_torque(model, b, re(qd[i]), 0.0) - dot(kind, &b.axis, &bias[i]);
        data.aba_u[i] = u_i;
        data.aba_d[i] = d;
        data.h[i] = uu;
        if let Some(p) = b.parent {
            let inv_d = 1.0 / d;
            let mut ia = art[i];
            ia.sub_outer(&u_i, inv_d);
            let pa = bias[i] + ia.mul_motion(&cor[i]) + scale_force(&u_i, uu * inv_d);
            let to_p = ia.seen_from_parent(&local[i]);
            art[p] += to_p;
            bias[p] += local[i].act_force(&pa);
        }
    }
    if let Some(i) = data.aba_d[..n].iter().position(|&d| d <= PIVOT_TOL * scale) {
        return Err(DynamicsError::SingularMassMatrix {
            pivot: i,
            value: data.aba_d[i],
        });
    }
    let a0 = Motion::new(Vec3::zeros(), -model.gravity);
    for i in 0..n {
        let b = &bodies[i];
        let kind = kinds[i];
        let ap = match b.parent {
            None => a0,
            Some(p) => cor[p],
        };
        // `cor` is overwritten with the body acceleration once its children no longer need c.
        let a = local[i].act_inv_motion(&ap) + cor[i];
        let u_i = &data.aba_u[i];
        let qdd =
            (data.h[i] - (u_i.angular.dot(&a.angular) + u_i.linear.dot(&a.linear))) / data.aba_d[i];
        data.qdd[i] = qdd;
        cor[i] = a + motion(kind, &b.axis, qdd);
    }
    if data.qdd[..n].iter().any(|x| !x.is_finite()) {
        return Err(DynamicsError::NonFiniteOutput { what: "qdd" });
    }
    Ok(())
}

/// `f s`.
#[inline(always)]
fn scale_force(f: &crate::spatial::Force<f64>, s: f64) -> crate::spatial::Force<f64> {
    crate::spatial::Force {
        angular: f.angular.scale(s),
        linear: f.linear.scale(s),
    }
}
