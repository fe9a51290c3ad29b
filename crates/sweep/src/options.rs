//! Options of the sweep.

use crate::error::SweepError;

/// Linear-algebra backend.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Backend {
    /// nalgebra for `n < FAER_CROSSOVER` (stack buffers when n, m, p ≤ 12, compile-time-sized
    /// when `n = 2m ≤ 12`), faer above.
    #[default]
    Auto,
    /// nalgebra (stack buffers when n, m, p ≤ 12, heap otherwise).
    Nalgebra,
    /// faer.
    Faer,
}

/// Which equations are integrated backward (see [`crate::continuous`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Formulation {
    /// [`Formulation::Inverse`] when `p = n`, else [`Formulation::Srq`].
    #[default]
    Auto,
    /// `S`, `R`, `Q` of eq. (34)-(36).
    Srq,
    /// `P = (S - RQ⁻¹Rᵀ)⁻¹` and `W = -P R Q⁻¹` (full-state constraints only).
    Inverse,
}

/// State dimension from which [`Backend::Auto`] uses faer (measured with
/// `benches/sweep.rs`, see BENCHMARKS.md).
pub const FAER_CROSSOVER: usize = 32;

/// Options of [`crate::sweep_continuous`] and [`crate::sweep_discrete`].
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOptions {
    /// Linear-algebra backend.
    pub backend: Backend,
    /// Continuous sweep: which equations are integrated.
    pub formulation: Formulation,
    /// Fixed-step RK4 substeps per knot interval (continuous sweep), or per control period for
    /// the zero-order-hold discretization (discrete sweep). At least 1.
    pub substeps: usize,
    /// Terminal grading (continuous sweep): the j-th knot interval counted from `t_f`
    /// (j = 1, 2, ...) uses `substeps · ceil(terminal_refinement / j)` RK4 steps, since with a
    /// terminal constraint the solution varies on the scale `t_f - t` there. 0 or 1 disables it.
    pub terminal_refinement: usize,
    /// Upper bound on the RK4 step length (seconds); more substeps are used where needed.
    pub max_step: f64,
    /// Stiffness bound of the continuous sweep: every RK4 step has `h ρ ≤ stiff_step`, `ρ` a
    /// bound on the spectral radius of the Riccati equation's linearization at the step's start
    /// (see [`crate::continuous`]); steps are shortened where the knot spacing would exceed it.
    /// RK4 is stable on the negative real axis up to `h ρ = 2.78`; at 1 its damping of the fast
    /// modes is within 2 % of the exact one. Must be in (0, 2.5].
    pub stiff_step: f64,
    /// The sweep fails with [`SweepError::BlowUp`] when a max-abs entry of S, R or Q exceeds this.
    pub blowup_bound: f64,
    /// `-Q` (or `P` in the inverse formulation) is declared singular ([`SweepError::QSingular`])
    /// at a knot `t < t_f` when its Cholesky reciprocal-condition estimate `(min Lᵢᵢ / max Lᵢᵢ)²`
    /// drops below this.
    pub q_rcond_min: f64,
}

impl Default for SweepOptions {
    fn default() -> Self {
        Self {
            backend: Backend::Auto,
            formulation: Formulation::Auto,
            substeps: 4,
            terminal_refinement: 8,
            max_step: f64::INFINITY,
            stiff_step: 1.0,
            blowup_bound: 1e15,
            q_rcond_min: 1e-13,
        }
    }
}

impl SweepOptions {
    pub(crate) fn validate(&self) -> Result<(), SweepError> {
        if self.substeps == 0 {
            return Err(SweepError::InvalidOptions("substeps must be >= 1".into()));
        }
        if self.max_step.is_nan() || self.max_step <= 0.0 {
            return Err(SweepError::InvalidOptions("max_step must be > 0".into()));
        }
        if self.stiff_step.is_nan() || self.stiff_step <= 0.0 || self.stiff_step > 2.5 {
            return Err(SweepError::InvalidOptions(
                "stiff_step must be in (0, 2.5]".into(),
            ));
        }
        if self.blowup_bound.is_nan()
            || self.blowup_bound <= 0.0
            || self.q_rcond_min.is_nan()
            || self.q_rcond_min < 0.0
        {
            return Err(SweepError::InvalidOptions(
                "blowup_bound must be > 0 and q_rcond_min >= 0".into(),
            ));
        }
        Ok(())
    }

    /// Number of RK4 steps for the `j`-th interval from `t_f` (j ≥ 1) of length `dt`, with
    /// terminal grading when `graded`.
    pub(crate) fn steps_graded(&self, dt: f64, j: usize, graded: bool) -> usize {
        let base = self.steps_for(dt);
        if graded && self.terminal_refinement > 1 {
            base * self.terminal_refinement.div_ceil(j).max(1)
        } else {
            base
        }
    }

    /// Number of RK4 steps for an interval of length `dt`.
    pub(crate) fn steps_for(&self, dt: f64) -> usize {
        let by_len = if self.max_step.is_finite() {
            (dt / self.max_step).ceil() as usize
        } else {
            0
        };
        self.substeps.max(by_len).max(1)
    }
}
