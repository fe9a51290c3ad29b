//! [`Workspace`]: the f64 front end. It owns preallocated buffers for every scalar type the
//! algorithms and their dual-number derivatives need, and output matrices, so repeated calls
//! do not allocate. Matrices are `nalgebra::DMatrix<f64>` with row = output, column = input.

use crate::algorithm::output_screen::{all_finite, check_len, first_non_finite};
use crate::algorithm::{self, cholesky_in_place, cholesky_solve_in_place};
use crate::data::Data;
use crate::error::DynamicsError;
use crate::model::Model;
use crate::spatial::Transform;
use nalgebra::DMatrix;

/// Reusable f64 workspace for one model size.
#[derive(Clone, Debug)]
pub struct Workspace {
    pub(crate) n: usize,
    pub(crate) data: Data<f64>,
    pub(crate) mass: DMatrix<f64>,
    pub(crate) minv: DMatrix<f64>,
    pub(crate) col: Vec<f64>,
    pub(crate) deriv: crate::derivatives::DerivativeBuffers,
    /// [`inverse_dynamics_rows`](Self::inverse_dynamics_rows)' buffers, made by its first call.
    points: Option<Box<crate::algorithm::rnea_points::PointsBuffers>>,
}

impl Workspace {
    /// Buffers for `model`'s size.
    pub fn new(model: &Model) -> Self {
        let n = model.dof();
        Workspace {
            n,
            data: Data::new(model),
            mass: DMatrix::zeros(n, n),
            minv: DMatrix::zeros(n, n),
            col: vec![0.0; n],
            deriv: crate::derivatives::DerivativeBuffers::new(n),
            points: None,
        }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.n
    }

    pub(crate) fn check(&self, model: &Model) -> Result<(), DynamicsError> {
        if self.n != model.dof() {
            return Err(DynamicsError::ModelMismatch {
                workspace: self.n,
                model: model.dof(),
            });
        }
        Ok(())
    }

    /// The generic f64 data (for the lower-level [`algorithm`] functions).
    pub fn data_mut(&mut self) -> &mut Data<f64> {
        &mut self.data
    }

    /// Inverse dynamics `tau(q, qd, qdd)` with the model's armature and friction (eq. 3).
    pub fn inverse_dynamics(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> Result<&[f64], DynamicsError> {
        self.check(model)?;
        let n = self.n;
        check_len("q", q, n)?;
        check_len("qd", qd, n)?;
        check_len("qdd", qdd, n)?;
        // Finiteness is screened on the torques, not the inputs (see `output_screen`): every
        // non-finite input reaches its own joint's torque in the f64 kernel.
        // (The chain kernel keeps that property: see `rnea_chain`.)
        if algorithm::is_rev_z_perm_chain(model) {
            let mut cs = [[0.0; 2]; algorithm::MAX_CHAIN];
            algorithm::rnea_chain_dispatched(model, q, qd, qdd, &mut self.data.tau, &mut cs);
        } else {
            algorithm::rnea_tree(model, &mut self.data, q, qd, qdd);
        }
        if !all_finite(&self.data.tau) {
            first_non_finite(&[("q", q), ("qd", qd), ("qdd", qdd)])?;
        }
        Ok(&self.data.tau)
    }

    /// [`inverse_dynamics`](Self::inverse_dynamics) at many states, for data generation: row
    /// `k` of `q`, `qd`, `qdd` (row-major tables of `n` columns, as many rows as `tau`) gives
    /// row `k` of `tau`. Four rows at a time run through one pass whose numbers hold four
    /// states (`algorithm::rnea_points`, packed instructions): the same torques, lane by
    /// lane, to rounding. A non-finite input gives the error of the first row that has one,
    /// [`DynamicsError::AtPoint`] (the single call's error and the row), and `tau` zeroed.
    pub fn inverse_dynamics_rows(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut [f64],
    ) -> Result<(), DynamicsError> {
        use algorithm::rnea_points::PointsBuffers;
        self.check(model)?;
        let n = self.n;
        let rows = tau.len() / n;
        check_len("tau", tau, rows * n)?;
        check_len("q", q, rows * n)?;
        check_len("qd", qd, rows * n)?;
        check_len("qdd", qdd, rows * n)?;
        let buf = self
            .points
            .get_or_insert_with(|| Box::new(PointsBuffers::new(n)));
        buf.run(model, q, qd, qdd, tau);
        if !all_finite(tau) {
            tau.fill(0.0);
            for (k, ((q, qd), qdd)) in q
                .chunks_exact(n)
                .zip(qd.chunks_exact(n))
                .zip(qdd.chunks_exact(n))
                .enumerate()
            {
                if let Err(e) = self.inverse_dynamics(model, q, qd, qdd) {
                    return Err(DynamicsError::AtPoint {
                        point: k,
                        error: Box::new(e),
                    });
                }
            }
            // Every row finite one at a time but not four at a time cannot happen (the lanes
            // are the single kernel's arithmetic); should it, the output is still refused.
            return Err(DynamicsError::NonFiniteOutput { what: "tau" });
        }
        Ok(())
    }

    /// Gravity torques `g(q)`.
    pub fn gravity_torques(&mut self, model: &Model, q: &[f64]) -> Result<&[f64], DynamicsError> {
        self.check(model)?;
        algorithm::gravity_torques(model, &mut self.data, q)
    }

    /// Coriolis/centripetal vector `C(q, qd) qd` (no gravity, no friction).
    pub fn coriolis(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
    ) -> Result<&[f64], DynamicsError> {
        self.check(model)?;
        algorithm::coriolis(model, &mut self.data, q, qd)
    }

    /// Nonlinear effects `h(q, qd) = C(q, qd) qd + g(q) + friction(qd)`.
    pub fn nonlinear_effects(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
    ) -> Result<&[f64], DynamicsError> {
        self.check(model)?;
        algorithm::nonlinear_effects(model, &mut self.data, q, qd)
    }

    /// The mass matrix `M(q)` (with armature).
    pub fn mass_matrix(
        &mut self,
        model: &Model,
        q: &[f64],
    ) -> Result<&DMatrix<f64>, DynamicsError> {
        self.check(model)?;
        check_len("q", q, self.n)?;
        // An input screen here, not an output one: `M` does not depend on the root joint's
        // angle, so a non-finite `q[0]` would not show in it.
        if !all_finite(q) {
            first_non_finite(&[("q", q)])?;
        }
        // Both triangles are written, so the row-major kernel output is also the DMatrix's
        // column-major storage: written in place, no copy.
        algorithm::mass_matrix_f64(model, &mut self.data, q, self.mass.as_mut_slice());
        Ok(&self.mass)
    }

    /// The inverse mass matrix `M(q)^-1` (Cholesky); errors if `M` is not positive definite.
    pub fn mass_matrix_inverse(
        &mut self,
        model: &Model,
        q: &[f64],
    ) -> Result<&DMatrix<f64>, DynamicsError> {
        self.check(model)?;
        let n = self.n;
        algorithm::crba(model, &mut self.data, q)?;
        self.data.chol.copy_from_slice(&self.data.mass);
        cholesky_in_place(&mut self.data.chol, n)?;
        for j in 0..n {
            self.col.iter_mut().for_each(|c| *c = 0.0);
            self.col[j] = 1.0;
            cholesky_solve_in_place(&self.data.chol, n, &mut self.col);
            for i in 0..n {
                self.minv[(i, j)] = self.col[i];
            }
        }
        Ok(&self.minv)
    }

    /// Forward dynamics `qdd = M^-1 (tau - h(q, qd))` (eq. 8).
    pub fn forward_dynamics(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Result<&[f64], DynamicsError> {
        self.check(model)?;
        algorithm::forward_dynamics(model, &mut self.data, q, qd, tau)
    }

    /// Forward dynamics by the articulated-body algorithm (ABA, O(n)); same result as
    /// [`forward_dynamics`](Self::forward_dynamics) to rounding.
    pub fn forward_dynamics_aba(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Result<&[f64], DynamicsError> {
        self.check(model)?;
        algorithm::aba(model, &mut self.data, q, qd, tau)
    }

    /// Forward dynamics by CRBA + bias RNEA + Cholesky; same result as
    /// [`forward_dynamics`](Self::forward_dynamics) to rounding.
    pub fn forward_dynamics_crba(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Result<&[f64], DynamicsError> {
        self.check(model)?;
        algorithm::forward_dynamics_crba(model, &mut self.data, q, qd, tau)
    }

    /// Kinetic energy `1/2 qd^T M qd`.
    pub fn kinetic_energy(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
    ) -> Result<f64, DynamicsError> {
        self.check(model)?;
        algorithm::kinetic_energy(model, &mut self.data, q, qd)
    }

    /// Potential energy (gravity).
    pub fn potential_energy(&mut self, model: &Model, q: &[f64]) -> Result<f64, DynamicsError> {
        self.check(model)?;
        algorithm::potential_energy(model, &mut self.data, q)
    }

    /// Link frames (e.g. DH frames {i}) in the base frame.
    pub fn forward_kinematics(
        &mut self,
        model: &Model,
        q: &[f64],
    ) -> Result<&[Transform<f64>], DynamicsError> {
        self.check(model)?;
        algorithm::forward_kinematics(model, &mut self.data, q)
    }

    /// The tool frame in the base frame.
    pub fn tool_frame(
        &mut self,
        model: &Model,
        q: &[f64],
    ) -> Result<Transform<f64>, DynamicsError> {
        self.check(model)?;
        algorithm::forward_kinematics(model, &mut self.data, q)?;
        Ok(*self.data.tool_frame())
    }
}
