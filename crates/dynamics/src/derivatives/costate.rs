//! The costate-weighted Hessian of the forward dynamics (eq. 8-9, 24): with `z = (q, qd, tau)`
//! and `phi(z) = lambda . f(z) = lambda_1 . qd + lambda_2 . M(q)^-1 (tau - h(q, qd))`, the
//! Hessian `d2 phi / dz2` by hyper-dual forward dynamics (CRBA + Cholesky on
//! `Dual<Dual<f64, 6>, 6>`), upper-triangular blocks only.

use super::seed::{HYPER_WIDTH, Hyper, chunks, seed2};
use super::types::CostateHessian;
use crate::algorithm::forward_unchecked;
use crate::error::{DynamicsError, check_input, check_state};
use crate::model::Model;
use crate::scalar::cst;
use crate::workspace::Workspace;

impl Workspace {
    /// `sum_i lambda_i d2 f_i / d(x, tau)^2` at `(q, qd, tau)` for `lambda` of length `2n`,
    /// split into the blocks `xx`, `xtau`, `tautau` (see [`CostateHessian`]).
    pub fn costate_hessian(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        lambda: &[f64],
    ) -> Result<&CostateHessian, DynamicsError> {
        self.check(model)?;
        let n = self.n;
        check_state(n, q, qd, "tau", tau)?;
        check_input("lambda", lambda, 2 * n)?;
        let m = 3 * n;
        let d = &mut self.deriv;
        let [hq, hqd, htau] = &mut d.h_in;
        for a in chunks(m, HYPER_WIDTH) {
            for b in chunks(m, HYPER_WIDTH).filter(|&b| b >= a) {
                for i in 0..n {
                    hq[i] = seed2(q[i], i, a, b);
                    hqd[i] = seed2(qd[i], n + i, a, b);
                    htau[i] = seed2(tau[i], 2 * n + i, a, b);
                }
                forward_unchecked(model, &mut d.hyper, hq, hqd, htau)?;
                let mut phi = Hyper::constant(dual::Dual::constant(0.0));
                for i in 0..n {
                    phi += cst::<Hyper>(lambda[i]) * hqd[i]
                        + cst::<Hyper>(lambda[n + i]) * d.hyper.qdd[i];
                }
                for kb in 0..HYPER_WIDTH {
                    let zb = b + kb;
                    if zb >= m {
                        break;
                    }
                    for ka in 0..HYPER_WIDTH {
                        let za = a + ka;
                        if za >= m {
                            break;
                        }
                        let v = phi.eps[kb].eps[ka];
                        d.hess[za * m + zb] = v;
                        d.hess[zb * m + za] = v;
                    }
                }
            }
        }
        let ch = &mut d.ch;
        for r in 0..m {
            for c in 0..m {
                let v = d.hess[r * m + c];
                match (r < 2 * n, c < 2 * n) {
                    (true, true) => ch.xx[(r, c)] = v,
                    (true, false) => ch.xtau[(r, c - 2 * n)] = v,
                    (false, false) => ch.tautau[(r - 2 * n, c - 2 * n)] = v,
                    (false, true) => {}
                }
            }
        }
        if !(ch.xx.iter().all(|x| x.is_finite())
            && ch.xtau.iter().all(|x| x.is_finite())
            && ch.tautau.iter().all(|x| x.is_finite()))
        {
            return Err(DynamicsError::NonFiniteOutput {
                what: "costate_hessian",
            });
        }
        Ok(&self.deriv.ch)
    }
}
