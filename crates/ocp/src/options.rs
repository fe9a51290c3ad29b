//! Solver options and the box of the controls.

use crate::boxqp::BoxQpOptions;
use crate::error::{OcpError, check_vec};

/// Constant box `lower <= u <= upper` on the controls (e.g. the motor torque limits).
#[derive(Debug, Clone, PartialEq)]
pub struct Bounds {
    pub(crate) lower: Vec<f64>,
    pub(crate) upper: Vec<f64>,
}

impl Bounds {
    /// Checks finiteness and `lower <= upper`.
    pub fn new(lower: &[f64], upper: &[f64]) -> Result<Self, OcpError> {
        check_vec("lower bound", lower, lower.len())?;
        check_vec("upper bound", upper, lower.len())?;
        if let Some(index) = (0..lower.len()).find(|&i| lower[i] > upper[i]) {
            return Err(OcpError::InvertedBounds {
                index,
                lower: lower[index],
                upper: upper[index],
            });
        }
        Ok(Self {
            lower: lower.to_vec(),
            upper: upper.to_vec(),
        })
    }

    /// The symmetric box `|u_i| <= limit_i`.
    pub fn symmetric(limit: &[f64]) -> Result<Self, OcpError> {
        let lower: Vec<f64> = limit.iter().map(|l| -l).collect();
        Self::new(&lower, limit)
    }

    /// Lower bounds.
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }
    /// Upper bounds.
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }
}

/// How the terminal state is treated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TerminalMode {
    /// Only the cost's `Q_f` penalty.
    Penalty,
    /// The equality `x_N = x̄_N` by augmented Lagrangian: the terminal cost gains
    /// `λᵀc + ½ρ|c|²`, `c = x_N - x̄_N`; after each inner solve `λ += ρ c`, and `ρ` grows by
    /// `penalty_growth` when `|c|` did not fall below a quarter of its previous value.
    Constraint {
        /// Stop when `max |c_i|` is below this.
        tol: f64,
        /// First penalty `ρ`.
        penalty: f64,
        /// Growth of `ρ`.
        penalty_growth: f64,
        /// Largest `ρ`.
        penalty_max: f64,
        /// Largest number of multiplier updates.
        max_outer: usize,
    },
}

impl TerminalMode {
    /// A constraint with the defaults used for the PUMA-560 (1e-6, ρ from 1e3 to 1e9 by 10x).
    pub fn constraint(tol: f64) -> Self {
        TerminalMode::Constraint {
            tol,
            penalty: 1e3,
            penalty_growth: 10.0,
            penalty_max: 1e9,
            max_outer: 20,
        }
    }
}

/// The second-order model of the dynamics in the backward pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Hessian {
    /// iLQR / Gauss-Newton (Crocoddyl's Box-DDP): `Q_xx = l_xx + f_xᵀV_xx'f_x` and likewise
    /// `Q_ux`, `Q_uu`; the dynamics' curvature is left out. `Q_xx` is positive semidefinite
    /// whenever `V_xx'` is, and a knot costs one linearization. The default: the MPC re-solves
    /// take 2 iterations from a shifted plan and stop long before the last, quadratic, steps
    /// where the exact terms pay; on the tracking problems here (small residuals) Gauss-Newton
    /// needs about as many iterations as full DDP (BENCHMARKS.md, `crates/ocp/tests/exact.rs`),
    /// each without the exact pass's extra `state_space` and `second_order` per knot (on the
    /// PUMA-560 5.3 µs of tensors against the 1.7 µs linearization, BENCHMARKS.md).
    #[default]
    GaussNewton,
    /// Full DDP: `Q_xx`, `Q_ux`, `Q_uu` gain `Σ_i V_x',i ∇²f_i`, the exact second-order terms of
    /// the step ([`crate::Dynamics::second_order`]; for an arm, from the inverse dynamics'
    /// hyper-dual tensors), in every backward pass that follows a full step (`α = 1`, where the
    /// local quadratic model is trusted); after a shortened or failed step, and in the first
    /// iteration, the pass is Gauss-Newton's, since far from the optimum the exact curvature
    /// (indefinite, scaled by large costates) gave longer searches (11 iterations against 7 on
    /// the PUMA-560 test problem). Near the optimum this is Newton's method on the whole
    /// trajectory: quadratic convergence, and on problems with large residuals far fewer
    /// iterations (a pendulum swing-up: 8 against 19).
    Exact,
}

/// Options of [`crate::BoxDdp`].
#[derive(Debug, Clone, Copy)]
pub struct Options {
    /// Largest number of DDP iterations (per augmented-Lagrangian inner solve).
    pub max_iter: usize,
    /// Converged when the predicted decrease of a full step, `-(ΔV₁ + ΔV₂)`, is below this.
    pub tol: f64,
    /// First regularisation `μ` added to `Q_uu` (Levenberg-Marquardt); 0: plain Newton until
    /// a `Q_uu` is not positive definite or a step fails.
    pub reg_init: f64,
    /// Smallest nonzero `μ`: a failure raises `μ` to at least this, a success that takes it
    /// below switches it off.
    pub reg_min: f64,
    /// Largest `μ` before giving up.
    pub reg_max: f64,
    /// Factor of a change of `μ`.
    pub reg_factor: f64,
    /// Armijo fraction: a step is taken when the actual decrease is at least this fraction of
    /// the predicted one.
    pub armijo: f64,
    /// Smallest line-search step (halved from 1).
    pub alpha_min: f64,
    /// Options of the backward pass's box QP.
    pub qp: BoxQpOptions,
    /// Terminal treatment.
    pub terminal: TerminalMode,
    /// Second-order model of the dynamics in the backward pass.
    pub hessian: Hessian,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            max_iter: 100,
            tol: 1e-9,
            reg_init: 0.0,
            reg_min: 1e-9,
            reg_max: 1e9,
            reg_factor: 10.0,
            armijo: 1e-4,
            alpha_min: 1.0 / 1024.0,
            qp: BoxQpOptions::default(),
            terminal: TerminalMode::Penalty,
            hessian: Hessian::GaussNewton,
        }
    }
}

impl Options {
    /// Checks every range.
    pub fn validate(&self) -> Result<(), OcpError> {
        let checks: [(&'static str, f64, bool, &'static str); 7] = [
            ("tol", self.tol, self.tol >= 0.0, "[0, inf)"),
            ("reg_init", self.reg_init, self.reg_init >= 0.0, "[0, inf)"),
            ("reg_min", self.reg_min, self.reg_min > 0.0, "(0, inf)"),
            (
                "reg_max",
                self.reg_max,
                self.reg_max >= self.reg_min,
                "[reg_min, inf)",
            ),
            (
                "reg_factor",
                self.reg_factor,
                self.reg_factor > 1.0,
                "(1, inf)",
            ),
            (
                "armijo",
                self.armijo,
                self.armijo > 0.0 && self.armijo < 1.0,
                "(0, 1)",
            ),
            (
                "alpha_min",
                self.alpha_min,
                self.alpha_min > 0.0 && self.alpha_min <= 1.0,
                "(0, 1]",
            ),
        ];
        for (name, value, ok, range) in checks {
            if !ok || value.is_nan() {
                return Err(OcpError::BadOption { name, value, range });
            }
        }
        if let TerminalMode::Constraint {
            tol,
            penalty,
            penalty_growth,
            penalty_max,
            ..
        } = self.terminal
        {
            let checks: [(&'static str, f64, bool, &'static str); 4] = [
                ("terminal tol", tol, tol > 0.0, "(0, inf)"),
                ("penalty", penalty, penalty > 0.0, "(0, inf)"),
                (
                    "penalty_growth",
                    penalty_growth,
                    penalty_growth >= 1.0,
                    "[1, inf)",
                ),
                (
                    "penalty_max",
                    penalty_max,
                    penalty_max >= penalty,
                    "[penalty, inf)",
                ),
            ];
            for (name, value, ok, range) in checks {
                if !ok || value.is_nan() {
                    return Err(OcpError::BadOption { name, value, range });
                }
            }
        }
        Ok(())
    }
}
