//! `F`, `G` of eq. (12)-(13) at the nominal's knots, from the dual-number linearization of the
//! inverse dynamics at the tabulated `(q0, qd0, qdd0)`.
//!
//! `Workspace::state_space(q, qd, tau)` first recovers `qdd = f_2(q, qd, tau)` by forward
//! dynamics; at a knot of the nominal `qdd0` is already known (`tau0 = ID(q0, qd0, qdd0)`), so
//! `Workspace::linearize(q0, qd0, qdd0)` gives the same `A = M`, `B`, `C` (up to the round-off of
//! the forward solve, which `state_space` would feed back into `B`, `C`) without it. Then, with
//! `A = L Lᵀ` factored once, `[-A⁻¹C | -A⁻¹B | A⁻¹]` is one blocked solve of the `3n` right-hand
//! sides `[-C | -B | I]`, row by row (the same operations in the same order per entry as the
//! dynamics crate's column solve, so the same bits), and
//! `F = [[0, I], [-A⁻¹C, -A⁻¹B]]`, `G = [[0], [A⁻¹]]`.
//!
//! The knots are independent, so they can be split over threads (`std::thread::scope`, one
//! workspace per thread); the result does not depend on the thread count.

use dynamics::algorithm::cholesky_in_place;
use dynamics::{Model, Workspace};
use sweep::Stage;

use crate::error::{Result, SimError};
use crate::nominal::Nominal;

/// Reusable buffers for one thread's knot linearizations.
struct KnotLinearizer {
    ws: Workspace,
    /// Row-major Cholesky factor of `A`, n x n.
    chol: Vec<f64>,
    /// Row-major right-hand sides / solutions, n x 3n.
    x: Vec<f64>,
}

impl KnotLinearizer {
    fn new(model: &Model) -> Self {
        let n = model.dof();
        Self {
            ws: Workspace::new(model),
            chol: vec![0.0; n * n],
            x: vec![0.0; 3 * n * n],
        }
    }

    /// `F`, `G` at `(q, qd, qdd)` into `out.f`, `out.g` (of the shapes of `Stage::zeros(2n, n)`;
    /// the other blocks are left alone).
    fn linearize(
        &mut self,
        model: &Model,
        t: f64,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        out: &mut Stage,
    ) -> Result<()> {
        let n = q.len();
        let w = 3 * n;
        let err = |e| SimError::Dynamics(format!("linearize at t = {t}: {e}"));
        let lin = self.ws.linearize(model, q, qd, qdd).map_err(err)?;
        // A = M is symmetric: its column-major storage is also row-major.
        self.chol.copy_from_slice(lin.a.as_slice());
        // Row i of [-C | -B | I]: column-major C, B read along their column `j` strides.
        let (c, b) = (lin.c.as_slice(), lin.b.as_slice());
        for (i, row) in self.x.chunks_exact_mut(w).enumerate() {
            let (rc, rest) = row.split_at_mut(n);
            let (rb, ri) = rest.split_at_mut(n);
            for (j, ((xc, xb), xi)) in rc.iter_mut().zip(rb).zip(ri).enumerate() {
                *xc = -c[j * n + i];
                *xb = -b[j * n + i];
                *xi = if i == j { 1.0 } else { 0.0 };
            }
        }
        cholesky_in_place(&mut self.chol, n).map_err(err)?;
        solve_rows(&self.chol, n, &mut self.x);
        if !self.x.iter().all(|v| v.is_finite()) {
            return Err(SimError::Dynamics(format!(
                "non-finite state-space matrices at t = {t}"
            )));
        }
        // Column-major F (2n x 2n) and G (2n x n): rows n.. of column j are column j of the
        // solution block (row-major n x 3n).
        let nx = 2 * n;
        let f = out.f.as_mut_slice();
        f.fill(0.0);
        for (j, col) in f.chunks_exact_mut(nx).enumerate() {
            if j >= n {
                col[j - n] = 1.0;
            }
            for (i, v) in col[n..].iter_mut().enumerate() {
                *v = self.x[i * w + j];
            }
        }
        let g = out.g.as_mut_slice();
        for (j, col) in g.chunks_exact_mut(nx).enumerate() {
            col[..n].fill(0.0);
            for (i, v) in col[n..].iter_mut().enumerate() {
                *v = self.x[i * w + 2 * n + j];
            }
        }
        Ok(())
    }
}

/// Solves `L Lᵀ X = B` in place for the row-major `n x w` block `x` (`w = x.len() / n`), with
/// the row-major lower factor `l`: forward `x_i = (b_i - Σ_{k<i} l_ik x_k) / l_ii`, then
/// backward `x_i = (y_i - Σ_{k>i} l_ki x_k) / l_ii`, each a whole row at a time (the inner loop
/// runs along the `w` right-hand sides and vectorizes).
fn solve_rows(l: &[f64], n: usize, x: &mut [f64]) {
    let w = x.len() / n;
    for i in 0..n {
        let (done, rest) = x.split_at_mut(i * w);
        let xi = &mut rest[..w];
        for k in 0..i {
            let lik = l[i * n + k];
            for (a, &b) in xi.iter_mut().zip(&done[k * w..(k + 1) * w]) {
                *a -= lik * b;
            }
        }
        let d = l[i * n + i];
        xi.iter_mut().for_each(|a| *a /= d);
    }
    for i in (0..n).rev() {
        let (head, tail) = x.split_at_mut((i + 1) * w);
        let xi = &mut head[i * w..];
        for k in i + 1..n {
            let lki = l[k * n + i];
            for (a, &b) in xi.iter_mut().zip(&tail[(k - i - 1) * w..(k - i) * w]) {
                *a -= lki * b;
            }
        }
        let d = l[i * n + i];
        xi.iter_mut().for_each(|a| *a /= d);
    }
}

/// Stages with `F`, `G` at every knot of `nominal` (`H` blocks zero), on `threads` threads
/// (at least 1; contiguous chunks of knots, each thread with its own workspace).
pub(super) fn knot_stages(model: &Model, nominal: &Nominal, threads: usize) -> Result<Vec<Stage>> {
    let n = nominal.n;
    let nk = nominal.intervals + 1;
    let mut stages: Vec<Stage> = (0..nk).map(|_| Stage::zeros(2 * n, n)).collect();
    let run = |first: usize, chunk: &mut [Stage]| -> Result<()> {
        let mut kl = KnotLinearizer::new(model);
        for (i, st) in chunk.iter_mut().enumerate() {
            let k = first + i;
            let t = k as f64 * nominal.h;
            let (q, qd, qdd) = (
                nominal.row(&nominal.q, k),
                nominal.row(&nominal.qd, k),
                nominal.row(&nominal.qdd, k),
            );
            kl.linearize(model, t, q, qd, qdd, st)?;
        }
        Ok(())
    };
    let threads = threads.clamp(1, nk);
    if threads == 1 {
        run(0, &mut stages)?;
        return Ok(stages);
    }
    let per = nk.div_ceil(threads);
    std::thread::scope(|s| {
        let handles: Vec<_> = stages
            .chunks_mut(per)
            .enumerate()
            .map(|(c, chunk)| {
                let run = &run;
                s.spawn(move || run(c * per, chunk))
            })
            .collect();
        handles.into_iter().try_for_each(|h| {
            h.join()
                .map_err(|_| SimError::Dynamics("a knot linearization thread panicked".into()))?
        })
    })?;
    Ok(stages)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The blocked row solve is the dynamics crate's column solve, bit for bit.
    #[test]
    fn row_solve_matches_the_column_solve() {
        let n = 4;
        let a: Vec<f64> = (0..n * n)
            .map(|k| {
                let (i, j) = (k / n, k % n);
                if i == j {
                    5.0 + i as f64
                } else {
                    1.0 / (1.0 + (i + j) as f64)
                }
            })
            .collect();
        let mut l = a.clone();
        cholesky_in_place(&mut l, n).unwrap();
        let w = 3;
        let b: Vec<f64> = (0..n * w).map(|k| (k as f64 * 0.37).sin()).collect();
        let mut x = b.clone();
        solve_rows(&l, n, &mut x);
        for j in 0..w {
            let mut col: Vec<f64> = (0..n).map(|i| b[i * w + j]).collect();
            dynamics::algorithm::cholesky_solve_in_place(&l, n, &mut col);
            for i in 0..n {
                assert_eq!(x[i * w + j].to_bits(), col[i].to_bits(), "({i}, {j})");
            }
        }
    }
}
