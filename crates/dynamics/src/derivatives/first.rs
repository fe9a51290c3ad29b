//! First order: the linearisation `A, B, C` of eq. (5)-(7) and the state-space `F, G` of
//! eq. (12)-(13), by one `Dual<f64, 12>` RNEA pass over `(q, qd)` (chunked for larger `n`)
//! plus the f64 CRBA for `A = M`.

use super::chain_pass::{self, chain_rnea};
use super::seed::{FIRST_WIDTH, Tangent, chunks, seed1};
use super::types::{Linearization, StateSpace};
use crate::algorithm::{
    cholesky_in_place, cholesky_solve_rows_in_place, crba_with, forward_unchecked, rnea_with,
};
use crate::error::{DynamicsError, check_state};
use crate::model::Model;
use crate::workspace::Workspace;

impl Workspace {
    /// Eq. (5)-(7): `A = d tau / d qdd = M(q)`, `B = d tau / d qd`, `C = d tau / d q` at
    /// `(q, qd, qdd)`, for the model as configured (armature in `A`, viscous friction and the
    /// smooth Coulomb form's slope in `B`; the exact Coulomb step has zero slope).
    ///
    /// ```
    /// use dynamics::{DhLink, DhModelBuilder, Workspace};
    /// let m = DhModelBuilder::standard()
    ///     .gravity([0.0, -9.81, 0.0])
    ///     .link(DhLink::revolute(1.0, 0.0, 0.0).inertial(1.0, [0.0; 3], [[0.0; 3]; 3]))
    ///     .build()
    ///     .unwrap();
    /// let mut ws = Workspace::new(&m);
    /// let lin = ws.linearize(&m, &[0.3], &[0.0], &[0.0]).unwrap();
    /// // tau = qdd + 9.81 cos(q): C = -9.81 sin(q), A = 1.
    /// assert!(0.3f64.sin().mul_add(9.81, lin.c[(0, 0)]).abs() < 1e-12);
    /// assert!((lin.a[(0, 0)] - 1.0).abs() < 1e-12);
    /// ```
    pub fn linearize(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> Result<&Linearization, DynamicsError> {
        self.check(model)?;
        let n = self.n;
        check_state(n, q, qd, "qdd", qdd)?;
        self.linearize_unchecked(model, q, qd, qdd)?;
        Ok(&self.deriv.lin)
    }

    pub(crate) fn linearize_unchecked(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> Result<(), DynamicsError> {
        let n = self.n;
        let d = &mut self.deriv;
        if chain_pass::applies(model) {
            d.chain.set_angles(model, q);
            for (at, chunk) in model.chunks.iter().enumerate() {
                chain_rnea(model, &mut d.chain, q, qd, qdd, chunk, at == 0);
                // Column-major stores: direction 2 p is column j of C for the chunk's p-th joint
                // j, the next one of B (a whole column per inner loop).
                for (tau, t) in d.lin.tau.iter_mut().zip(&d.chain.tau) {
                    *tau = t.re;
                }
                for (p, &j) in chunk.joints.iter().enumerate() {
                    let k = 2 * p;
                    let cj = &mut d.lin.c.as_mut_slice()[j * n..(j + 1) * n];
                    let bj = &mut d.lin.b.as_mut_slice()[j * n..(j + 1) * n];
                    for ((ci, bi), t) in cj.iter_mut().zip(bj.iter_mut()).zip(&d.chain.tau) {
                        *ci = t.eps[k];
                        *bi = t.eps[k + 1];
                    }
                }
            }
            return self.finish_linearize(model, q);
        }
        let [tq, tqd, tqdd] = &mut d.t_in;
        for i in 0..n {
            tqdd[i] = Tangent::constant(qdd[i]);
        }
        for start in chunks(2 * n, FIRST_WIDTH) {
            for i in 0..n {
                tq[i] = seed1(q[i], i, start);
                tqd[i] = seed1(qd[i], n + i, start);
            }
            rnea_with(model, &mut d.tangent, tq, Some(tqd), Some(tqdd), true, true);
            // Column-major stores: column z of C (z < n) or of B (z >= n) is d tau / d z.
            let (c, b) = (d.lin.c.as_mut_slice(), d.lin.b.as_mut_slice());
            for (i, t) in d.tangent.tau.iter().enumerate() {
                d.lin.tau[i] = t.re;
                for (k, &e) in t.eps.iter().enumerate() {
                    let z = start + k;
                    if z < n {
                        c[z * n + i] = e;
                    } else if z < 2 * n {
                        b[(z - n) * n + i] = e;
                    }
                }
            }
        }
        self.finish_linearize(model, q)
    }

    /// `A = M(q)` by the f64 CRBA, and the finiteness check of `A, B, C`.
    fn finish_linearize(&mut self, model: &Model, q: &[f64]) -> Result<(), DynamicsError> {
        let d = &mut self.deriv;
        crba_with(model, &mut self.data, q, true);
        // M is symmetric: its row-major buffer is also the column-major storage.
        d.lin.a.as_mut_slice().copy_from_slice(&self.data.mass);
        let l = &d.lin;
        // Branch-free over the storage slices: nalgebra's element iterator with a short-circuit
        // per entry cost a few percent of a PUMA-560 linearization (BENCHMARKS.md, `fca93ee`).
        let finite = |v: &[f64]| v.iter().fold(true, |ok, x| ok & x.is_finite());
        if !(finite(&l.tau) & finite(l.b.as_slice()) & finite(l.c.as_slice())) {
            return Err(DynamicsError::NonFiniteOutput { what: "linearize" });
        }
        Ok(())
    }

    /// Eq. (12)-(13) at `(q, qd, tau)`: with `qdd = f_2(q, qd, tau)` from forward dynamics and
    /// `A, B, C` linearised there, `F = [[0, I], [-A^-1 C, -A^-1 B]]`, `G = [[0], [A^-1]]`.
    /// Errors if `M` is not positive definite.
    pub fn state_space(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Result<&StateSpace, DynamicsError> {
        self.check(model)?;
        let n = self.n;
        check_state(n, q, qd, "tau", tau)?;
        forward_unchecked(model, &mut self.data, q, qd, tau)?;
        let mut qdd = std::mem::take(&mut self.deriv.ss.qdd);
        qdd.copy_from_slice(&self.data.qdd);
        let r = self.linearize_unchecked(model, q, qd, &qdd);
        self.deriv.ss.qdd = qdd;
        r?;
        self.finish_state_space()
    }

    /// Eq. (12)-(13) at `(q, qd, qdd)` where the acceleration is already known (a nominal
    /// trajectory's knot, where `tau0 = ID(q0, qd0, qdd0)`): [`Workspace::state_space`] at
    /// `tau = ID(q, qd, qdd)` without the forward dynamics that would recover `qdd` (up to the
    /// round-off of that solve, which `state_space` feeds back into `B`, `C`).
    /// `StateSpace::qdd` is `qdd`. Errors if `M` is not positive definite.
    pub fn state_space_at_acceleration(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> Result<&StateSpace, DynamicsError> {
        self.check(model)?;
        check_state(self.n, q, qd, "qdd", qdd)?;
        self.linearize_unchecked(model, q, qd, qdd)?;
        self.deriv.ss.qdd.copy_from_slice(qdd);
        self.finish_state_space()
    }

    /// [`Workspace::state_space_at_acceleration`] with `F` (`2n x 2n`) and `G` (`2n x n`)
    /// written column-major into `f` and `g` (e.g. one knot's place in a buffer of many),
    /// not into the workspace's [`StateSpace`]: the same bits, without the copy.
    ///
    /// ```
    /// use dynamics::{DhLink, DhModelBuilder, Workspace};
    /// let m = DhModelBuilder::standard()
    ///     .gravity([0.0, -9.81, 0.0])
    ///     .link(DhLink::revolute(1.0, 0.0, 0.0).inertial(2.0, [0.0; 3], [[0.0; 3]; 3]))
    ///     .build()
    ///     .unwrap();
    /// let mut ws = Workspace::new(&m);
    /// let (mut f, mut g) = ([0.0; 4], [0.0; 2]);
    /// ws.state_space_at_acceleration_into(&m, &[0.3], &[0.0], &[0.0], &mut f, &mut g)
    ///     .unwrap();
    /// // A point mass 2 at radius 1: tau = 2 qdd + 19.62 cos(q), so
    /// // F = [[0, 1], [19.62 sin(q) / 2, 0]], G = [[0], [1/2]].
    /// assert_eq!(f[2], 1.0);
    /// assert!((f[1] - 19.62 * 0.3f64.sin() / 2.0).abs() < 1e-12);
    /// assert!((g[1] - 0.5).abs() < 1e-15);
    /// assert!(ws.state_space_at_acceleration_into(&m, &[0.3], &[0.0], &[0.0], &mut f, &mut [0.0])
    ///     .is_err());
    /// ```
    pub fn state_space_at_acceleration_into(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        f: &mut [f64],
        g: &mut [f64],
    ) -> Result<(), DynamicsError> {
        self.check(model)?;
        let n = self.n;
        check_state(n, q, qd, "qdd", qdd)?;
        for (what, out, expected) in [("F", &*f, 4 * n * n), ("G", &*g, 2 * n * n)] {
            if out.len() != expected {
                return Err(DynamicsError::Dimension {
                    what,
                    expected,
                    got: out.len(),
                });
            }
        }
        self.linearize_unchecked(model, q, qd, qdd)?;
        self.solve_state_space()?;
        assemble(n, &self.deriv.ss_rhs, f, g);
        Ok(())
    }

    /// `F`, `G` from the linearization in the buffers (`A = M` also in `data.mass`): `A = L Lᵀ`
    /// factored once, `[-A⁻¹C | -A⁻¹B | A⁻¹]` as one blocked solve of the `3n` right-hand sides
    /// `[-C | -B | I]`.
    fn finish_state_space(&mut self) -> Result<&StateSpace, DynamicsError> {
        self.solve_state_space()?;
        let ss = &mut self.deriv.ss;
        assemble(
            self.n,
            &self.deriv.ss_rhs,
            ss.f.as_mut_slice(),
            ss.g.as_mut_slice(),
        );
        Ok(&self.deriv.ss)
    }

    /// The solution block `[-A⁻¹C | -A⁻¹B | A⁻¹]` into `ss_rhs` (row-major, `n x 3n`), checked
    /// finite.
    fn solve_state_space(&mut self) -> Result<(), DynamicsError> {
        let n = self.n;
        let w = 3 * n;
        self.data.chol.copy_from_slice(&self.data.mass);
        cholesky_in_place(&mut self.data.chol, n)?;
        let d = &mut self.deriv;
        // Row i of [-C | -B | I]: column-major C, B read along their column strides.
        let (c, b) = (d.lin.c.as_slice(), d.lin.b.as_slice());
        for (i, row) in d.ss_rhs.chunks_exact_mut(w).enumerate() {
            let (rc, rest) = row.split_at_mut(n);
            let (rb, ri) = rest.split_at_mut(n);
            for (j, ((xc, xb), xi)) in rc.iter_mut().zip(rb).zip(ri).enumerate() {
                *xc = -c[j * n + i];
                *xb = -b[j * n + i];
                *xi = if i == j { 1.0 } else { 0.0 };
            }
        }
        cholesky_solve_rows_in_place(&self.data.chol, n, &mut d.ss_rhs);
        // F, G are finite when the solution block is (the rest are the constants 0 and 1).
        // Branch-free (every knot of a gain schedule passes here).
        if !d.ss_rhs.iter().fold(true, |ok, v| ok & v.is_finite()) {
            return Err(DynamicsError::NonFiniteOutput {
                what: "state_space",
            });
        }
        Ok(())
    }
}

/// Column-major `F`, `G` from the solution block `x` (compile-time loops for 6 joints).
fn assemble(n: usize, x: &[f64], f: &mut [f64], g: &mut [f64]) {
    match n {
        6 => assemble_state_space_fixed::<6>(x, f, g),
        _ => assemble_state_space(n, x, f, g),
    }
}

/// Column-major `F` (2n x 2n) and `G` (2n x n) from the row-major solution block
/// `x = [-A⁻¹C | -A⁻¹B | A⁻¹]` (`n x 3n`): rows `n..` of column `j` are column `j` of the block.
#[inline(always)]
fn assemble_state_space(n: usize, x: &[f64], f: &mut [f64], g: &mut [f64]) {
    let (nx, w) = (2 * n, 3 * n);
    f.fill(0.0);
    for (j, col) in f.chunks_exact_mut(nx).enumerate() {
        if j >= n {
            col[j - n] = 1.0;
        }
        for (i, v) in col[n..].iter_mut().enumerate() {
            *v = x[i * w + j];
        }
    }
    for (j, col) in g.chunks_exact_mut(nx).enumerate() {
        col[..n].fill(0.0);
        for (i, v) in col[n..].iter_mut().enumerate() {
            *v = x[i * w + 2 * n + j];
        }
    }
}

/// [`assemble_state_space`] with a compile-time `n` (the loops unroll; every knot of a 6-joint
/// arm's gain schedule passes here).
#[inline(always)]
fn assemble_state_space_fixed<const N: usize>(x: &[f64], f: &mut [f64], g: &mut [f64]) {
    assemble_state_space(N, x, f, g)
}
