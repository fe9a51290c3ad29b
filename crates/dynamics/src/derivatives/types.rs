//! Result types of the derivative computations (all preallocated in the workspace).

use super::Tensor3;
use nalgebra::{DMatrix, DMatrixView};

/// The perturbational dynamics of eq. (5)-(7): `delta tau = A delta qdd + B delta qd + C delta q`.
#[derive(Clone, Debug, PartialEq)]
pub struct Linearization {
    /// `tau(q, qd, qdd)` at the linearisation point.
    pub tau: Vec<f64>,
    /// `A = d tau / d qdd = M(q)` (with armature), `n x n`.
    pub a: DMatrix<f64>,
    /// `B = d tau / d qd`, `n x n`.
    pub b: DMatrix<f64>,
    /// `C = d tau / d q`, `n x n`.
    pub c: DMatrix<f64>,
}

impl Linearization {
    pub(crate) fn zeros(n: usize) -> Self {
        Linearization {
            tau: vec![0.0; n],
            a: DMatrix::zeros(n, n),
            b: DMatrix::zeros(n, n),
            c: DMatrix::zeros(n, n),
        }
    }
}

/// The state-space linearisation of eq. (10)-(13) at `(x, tau)`, `x = (q, qd)`:
/// `F = [[0, I], [-A^-1 C, -A^-1 B]]`, `G = [[0], [A^-1]]`.
#[derive(Clone, Debug, PartialEq)]
pub struct StateSpace {
    /// `qdd = f_2(q, qd, tau)` at the point.
    pub qdd: Vec<f64>,
    /// `F = d f / d x`, `2n x 2n`.
    pub f: DMatrix<f64>,
    /// `G = d f / d tau`, `2n x n`.
    pub g: DMatrix<f64>,
}

impl StateSpace {
    pub(crate) fn zeros(n: usize) -> Self {
        StateSpace {
            qdd: vec![0.0; n],
            f: DMatrix::zeros(2 * n, 2 * n),
            g: DMatrix::zeros(2 * n, n),
        }
    }

    fn n(&self) -> usize {
        self.g.ncols()
    }

    /// `d qdd / d q = -A^-1 C` (lower-left block of `F`).
    pub fn ddq_dq(&self) -> DMatrixView<'_, f64> {
        let n = self.n();
        self.f.view((n, 0), (n, n))
    }

    /// `d qdd / d qd = -A^-1 B` (lower-right block of `F`).
    pub fn ddq_dqd(&self) -> DMatrixView<'_, f64> {
        let n = self.n();
        self.f.view((n, n), (n, n))
    }

    /// `d qdd / d tau = M^-1` (lower block of `G`).
    pub fn minv(&self) -> DMatrixView<'_, f64> {
        let n = self.n();
        self.g.view((n, 0), (n, n))
    }
}

/// Second derivatives of `tau(q, qd, qdd)`; every tensor is `n x n x n` with the first index the
/// torque component. The others (`d2 tau / d qdd2`, `d2 tau / d qd d qdd`) are zero.
#[derive(Clone, Debug, PartialEq)]
pub struct SecondOrder {
    /// `d2 tau_i / (dq_j dq_k)`, symmetric in `j, k`.
    pub d2tau_dq2: Tensor3,
    /// `d2 tau_i / (dq_j dqd_k)`.
    pub d2tau_dq_dqd: Tensor3,
    /// `d2 tau_i / (dqd_j dqd_k)`.
    pub d2tau_dqd2: Tensor3,
    /// `d M_ij / d q_k` (= `d2 tau_i / (dqdd_j dq_k)`).
    pub dm_dq: Tensor3,
}

impl SecondOrder {
    pub(crate) fn zeros(n: usize) -> Self {
        let z = Tensor3::zeros([n, n, n]);
        SecondOrder {
            d2tau_dq2: z.clone(),
            d2tau_dq_dqd: z.clone(),
            d2tau_dqd2: z.clone(),
            dm_dq: z,
        }
    }
}

/// The costate-weighted Hessian `sum_i lambda_i d2 f_i / d(x, tau)^2` of the forward dynamics
/// `f(x, tau) = [qd; M^-1 (tau - h)]` (eq. 8-9), as needed by the second-variation Hamiltonian
/// blocks `H_xx`, `H_xtau`, `H_tautau` of eq. (24).
#[derive(Clone, Debug, PartialEq)]
pub struct CostateHessian {
    /// `2n x 2n` block `d2 / dx2`.
    pub xx: DMatrix<f64>,
    /// `2n x n` block `d2 / dx dtau`.
    pub xtau: DMatrix<f64>,
    /// `n x n` block `d2 / dtau2` (zero: `f` is affine in `tau`; computed, not assumed).
    pub tautau: DMatrix<f64>,
}

impl CostateHessian {
    pub(crate) fn zeros(n: usize) -> Self {
        CostateHessian {
            xx: DMatrix::zeros(2 * n, 2 * n),
            xtau: DMatrix::zeros(2 * n, n),
            tautau: DMatrix::zeros(n, n),
        }
    }
}
