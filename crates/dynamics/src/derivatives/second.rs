//! Second order: `d2 tau / dq2`, `d2 tau / dq dqd`, `d2 tau / dqd2` and `dM / dq`.
//!
//! The Hessian blocks of `tau` in `(q, qd)`, by the model's kernel (`Model::kernel`): for up to
//! six revolute joints (every 6-joint DH arm, the PUMA-560, the UR5) one second-order chain
//! pass on [`dual::Taylor2`] (`chain_pass2`); for any other tree the tree passes
//! (`tree_pass2`: the same number type over the joints of each root-to-leaf path); the
//! hyper-dual RNEA passes over `(q, qd)` (blocks of `Dual<Dual<f64, 6>, 6>`, upper triangle of
//! the symmetric Hessian) only for a body without a centre of mass, and as
//! [`Workspace::second_order_nested`], the reference every fast path is tested against.
//! `dM / dq`: after the chain and tree passes, from their `d2 tau / dqd2` by the Christoffel
//! identity `dM_ij / dq_k = (d2 tau_i / dqd_j dqd_k + d2 tau_j / dqd_i dqd_k) / 2` (rigid-body
//! part, before the motor's friction curvature is added), otherwise by a `Dual<f64, 6>` CRBA
//! pass over `q`; the tests check the one against the other.

use super::chain_pass2::{Tau, WIDTH, WIDTH_CYCLIC, chain_rnea2};
use super::seed::{HYPER_WIDTH, Hyper, chunks, seed1, seed2};
use super::tree_pass2::tree_rnea2;
use super::types::SecondOrder;
use crate::algorithm::{crba_with, rnea_with};
use crate::error::{DynamicsError, check_state};
use crate::model::{Model, SecondPass};
use crate::workspace::Workspace;
use dual::{Dual, Taylor2, tri};

impl Workspace {
    /// The second-order tensors of `tau(q, qd, qdd)` (first index = torque component); see
    /// [`SecondOrder`].
    pub fn second_order(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> Result<&SecondOrder, DynamicsError> {
        self.check(model)?;
        let n = self.n;
        check_state(n, q, qd, "qdd", qdd)?;
        match model.kernel.second() {
            SecondPass::Chain => {
                let sb = self.deriv.second(model);
                sb.writer = None;
                chain_rnea2(model, &mut sb.chain2, q, qd, qdd);
                let motor = &sb.chain2.motor_curvature;
                match sb.chain2.tau() {
                    Tau::All(tau) => tensors_of::<0, WIDTH, _>(n, tau, motor, &mut sb.so),
                    Tau::Cyclic(tau) => tensors_of::<1, WIDTH_CYCLIC, _>(n, tau, motor, &mut sb.so),
                }
            }
            SecondPass::Tree => {
                let sb = self.deriv.second(model);
                let finite = tree_rnea2(
                    model,
                    &model.tree_plan,
                    &mut sb.tree,
                    q,
                    qd,
                    qdd,
                    &mut sb.so,
                    &mut sb.writer,
                );
                // The passes screen what they store (`tree_pass2::Out::screen`).
                if !finite {
                    return Err(DynamicsError::NonFiniteOutput {
                        what: "second_order",
                    });
                }
                return Ok(&self.deriv.second.as_ref().expect("allocated above").so);
            }
            SecondPass::Nested => {
                self.hessian_blocks_nested(model, q, qd, qdd);
                self.dm_dq_by_crba(model, q);
            }
        }
        self.check_second_order()
    }

    /// [`Workspace::second_order`] by the generic hyper-dual passes only (never the chain
    /// pass): the reference the chain pass is tested against.
    #[doc(hidden)]
    pub fn second_order_nested(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> Result<&SecondOrder, DynamicsError> {
        self.check(model)?;
        let n = self.n;
        check_state(n, q, qd, "qdd", qdd)?;
        self.hessian_blocks_nested(model, q, qd, qdd);
        self.dm_dq_by_crba(model, q);
        self.check_second_order()
    }

    /// The three Hessian blocks of `tau` by `Dual<Dual<f64, 6>, 6>` RNEA passes over pairs of
    /// chunks of `(q, qd)` (upper triangle of chunk pairs, the lower one by symmetry).
    fn hessian_blocks_nested(&mut self, model: &Model, q: &[f64], qd: &[f64], qdd: &[f64]) {
        let n = self.n;
        let d = &mut self.deriv;
        d.second(model).writer = None;
        let so = &mut d.second.as_mut().expect("allocated above").so;
        let [hq, hqd, hqdd] = &mut d.h_in;
        for i in 0..n {
            hqdd[i] = Hyper::constant(Dual::constant(qdd[i]));
        }
        for a in chunks(2 * n, HYPER_WIDTH) {
            for b in chunks(2 * n, HYPER_WIDTH).filter(|&b| b >= a) {
                for i in 0..n {
                    hq[i] = seed2(q[i], i, a, b);
                    hqd[i] = seed2(qd[i], n + i, a, b);
                }
                rnea_with(model, &mut d.hyper, hq, Some(hqd), Some(hqdd), true, true);
                for i in 0..n {
                    let t = &d.hyper.tau[i];
                    for kb in 0..HYPER_WIDTH {
                        let zb = b + kb;
                        if zb >= 2 * n {
                            break;
                        }
                        for ka in 0..HYPER_WIDTH {
                            let za = a + ka;
                            if za >= 2 * n {
                                break;
                            }
                            let v = t.eps[kb].eps[ka];
                            store(so, n, i, za, zb, v);
                            store(so, n, i, zb, za, v);
                        }
                    }
                }
            }
        }
    }

    /// `dM / dq` by a `Dual<f64, 6>` CRBA pass over `q`.
    fn dm_dq_by_crba(&mut self, model: &Model, q: &[f64]) {
        let n = self.n;
        let d = &mut self.deriv;
        d.second(model);
        let so = &mut d.second.as_mut().expect("allocated above").so;
        // dM_ij / dq_k from the CRBA on dual q: n directions, so chunks of the hyper-dual's
        // inner width (6) rather than the 12 of the first-order pass (half of them unused).
        let tq = &mut d.q_in;
        for start in chunks(n, HYPER_WIDTH) {
            for i in 0..n {
                tq[i] = seed1(q[i], i, start);
            }
            crba_with(model, &mut d.q_tangent, tq, true);
            for i in 0..n {
                for j in 0..n {
                    let m = &d.q_tangent.mass[i * n + j];
                    for (k, &e) in m.eps.iter().enumerate() {
                        if start + k < n {
                            so.dm_dq.set(i, j, start + k, e);
                        }
                    }
                }
            }
        }
    }

    /// The finiteness check of all four tensors.
    fn check_second_order(&self) -> Result<&SecondOrder, DynamicsError> {
        let so = &self
            .deriv
            .second
            .as_ref()
            .expect("allocated by the pass")
            .so;
        if !(so.d2tau_dq2.all_finite()
            && so.d2tau_dq_dqd.all_finite()
            && so.d2tau_dqd2.all_finite()
            && so.dm_dq.all_finite())
        {
            return Err(DynamicsError::NonFiniteOutput {
                what: "second_order",
            });
        }
        Ok(so)
    }
}

/// [`chain_tensors`] for `n <= 6` joints (`applies`): the sizes as constants, so the loops
/// unroll and the indices need no checks.
fn tensors_of<const D: usize, const FW: usize, const FH: usize>(
    n: usize,
    tau: &[[Taylor2<FW, FH>; 6]],
    motor: &[f64],
    so: &mut SecondOrder,
) {
    match n {
        0 => {}
        1 => chain_tensors::<1, D, FW, FH>(tau, motor, so),
        2 => chain_tensors::<2, D, FW, FH>(tau, motor, so),
        3 => chain_tensors::<3, D, FW, FH>(tau, motor, so),
        4 => chain_tensors::<4, D, FW, FH>(tau, motor, so),
        5 => chain_tensors::<5, D, FW, FH>(tau, motor, so),
        _ => chain_tensors::<6, D, FW, FH>(tau, motor, so),
    }
}

/// The four tensors of `N` joints from the chain pass's `tau` (rigid-body Hessian; `D = 1`
/// when the pass ran without the direction of a cyclic `q_0`, else 0) and the motors' curvatures
/// `d2 motor_i / dqd_i^2`.
fn chain_tensors<const N: usize, const D: usize, const FW: usize, const FH: usize>(
    tau: &[[Taylor2<FW, FH>; 6]],
    motor: &[f64],
    so: &mut SecondOrder,
) {
    let len = N * N * N;
    let (qq, qv, vv, dm) = (
        &mut so.d2tau_dq2.as_mut_slice()[..len],
        &mut so.d2tau_dq_dqd.as_mut_slice()[..len],
        &mut so.d2tau_dqd2.as_mut_slice()[..len],
        &mut so.dm_dq.as_mut_slice()[..len],
    );
    // Direction 2 j - D is q_j (none for a cyclic q_0: its entries are zero), 2 j + 1 - D is
    // qd_j: the packed Hessian read column by column (the column of q_k holds the pairs
    // `(., q_k)`, that of qd_k the pairs `(., qd_k)`), each entry stored at its place(s) in
    // `T[i]` (`N x N`, row-major).
    let q_dir = |j: usize| (2 * j).checked_sub(D);
    for (i, t) in tau[..N].iter().map(|f| &f[2]).enumerate() {
        let b = i * N * N;
        for k in 0..N {
            if let Some(ck) = q_dir(k) {
                let q_col = &t.hess[tri(0, ck)..][..ck + 1];
                for j in 0..k + 1 {
                    let h = q_dir(j).map_or(0.0, |r| q_col[r]);
                    qq[b + j * N + k] = h;
                    qq[b + k * N + j] = h;
                }
                for j in 0..k {
                    qv[b + k * N + j] = q_col[2 * j + 1 - D];
                }
            } else {
                for j in 0..k + 1 {
                    qq[b + j * N + k] = 0.0;
                    qq[b + k * N + j] = 0.0;
                }
                for j in 0..k {
                    qv[b + k * N + j] = 0.0;
                }
            }
            let cd = 2 * k + 1 - D;
            let qd_col = &t.hess[tri(0, cd)..][..cd + 1];
            for j in 0..k + 1 {
                qv[b + j * N + k] = q_dir(j).map_or(0.0, |r| qd_col[r]);
                let h = qd_col[2 * j + 1 - D];
                vv[b + j * N + k] = h;
                vv[b + k * N + j] = h;
            }
        }
    }
    // `d2 tau / dqd2` is still the rigid body's (the motor curvature is added below): with
    // `tau = M(q) qdd + sum_jk Gamma_ijk qd_j qd_k + g(q)` and the Christoffel symbols
    // `Gamma_ijk = (D_ijk + D_ikj - D_jki) / 2` of `D_ijk = dM_ij / dq_k`,
    // `T_ijk = d2 tau_i / dqd_j dqd_k = D_ijk + D_ikj - D_jki`, so by the symmetry of `M`,
    // `T_ijk + T_jik = 2 D_ijk`: `dM / dq` without a pass of its own.
    for i in 0..N {
        for j in 0..N {
            let (ij, ji) = ((i * N + j) * N, (j * N + i) * N);
            for k in 0..N {
                dm[ij + k] = 0.5 * (vv[ij + k] + vv[ji + k]);
            }
        }
    }
    for (i, &m) in motor[..N].iter().enumerate() {
        vv[(i * N + i) * N + i] += m;
    }
}

/// Stores `d2 tau_i / dz_r dz_c` with `z = (q, qd)` into the right tensor.
#[inline]
fn store(so: &mut SecondOrder, n: usize, i: usize, r: usize, c: usize, v: f64) {
    match (r < n, c < n) {
        (true, true) => so.d2tau_dq2.set(i, r, c, v),
        (true, false) => so.d2tau_dq_dqd.set(i, r, c - n, v),
        (false, true) => {} // the transpose of the (q, qd) block, stored from the other entry
        (false, false) => so.d2tau_dqd2.set(i, r - n, c - n, v),
    }
}
