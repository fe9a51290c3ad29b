//! Typed errors of the sweep; every variant that can arise during integration names the time.

/// Boxed error returned by a user [`crate::StageModel`].
pub type BoxError = Box<dyn std::error::Error + Send + Sync + 'static>;

/// Everything that can go wrong in a sweep. Variants raised while integrating carry the time `t`
/// (seconds, on the caller's clock) at which the problem was detected.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A matrix has the wrong shape.
    #[error("dimension mismatch at t = {t}: {what} is {got:?}, expected {expected:?}")]
    DimensionMismatch {
        /// Time of the evaluation (the terminal time for terminal data).
        t: f64,
        /// Which matrix.
        what: &'static str,
        /// Expected (rows, cols).
        expected: (usize, usize),
        /// Actual (rows, cols).
        got: (usize, usize),
    },
    /// A NaN or infinity in the input.
    #[error("non-finite entry in {what} at t = {t}")]
    NonFinite {
        /// Time of the evaluation.
        t: f64,
        /// Which matrix.
        what: &'static str,
    },
    /// A matrix that must be symmetric is not (relative asymmetry above 1e-9).
    #[error("{what} is not symmetric at t = {t} (max asymmetry {asymmetry:e})")]
    NotSymmetric {
        /// Time of the evaluation.
        t: f64,
        /// Which matrix.
        what: &'static str,
        /// Largest |a_ij - a_ji|.
        asymmetry: f64,
    },
    /// `H_ττ` (or the discrete `R_d + Γᵀ S Γ`) is not positive definite.
    #[error("{what} is not positive definite at t = {t}")]
    NotPositiveDefinite {
        /// Time of the evaluation.
        t: f64,
        /// Which matrix (`"H_tautau"`, `"R_d + Gamma^T S Gamma"`).
        what: &'static str,
    },
    /// `Q(t)` (eq. 36) is singular at a time before `t_f`: the terminal constraint cannot be
    /// reached from `t` (the system is not controllable on `[t, t_f]` in the constrained directions).
    #[error(
        "Q is singular at t = {t} < t_f (reciprocal condition {rcond:e}): terminal constraint unreachable from t"
    )]
    QSingular {
        /// Time of the knot.
        t: f64,
        /// Estimated reciprocal condition number of `-Q`.
        rcond: f64,
    },
    /// The Riccati solution became non-finite or its max-abs entry exceeded the bound.
    #[error("Riccati solution blew up at t = {t}: max |entry| = {norm:e} (bound {bound:e})")]
    BlowUp {
        /// Time at which the bound was exceeded.
        t: f64,
        /// Max-abs entry of S, R, Q (NaN if non-finite).
        norm: f64,
        /// The configured bound.
        bound: f64,
    },
    /// The continuous sweep's stiffness bound (see [`crate::continuous`]) asks for more than a
    /// million RK4 steps in one knot interval.
    #[error(
        "Riccati equation too stiff at t = {t}: rate {rate:e} /s needs {steps:e} RK4 steps in one knot interval; use the discrete sweep"
    )]
    TooStiff {
        /// Start of the step.
        t: f64,
        /// The bound on the spectral radius of the linearized equation, 1/s.
        rate: f64,
        /// The RK4 steps the rest of the interval would need.
        steps: f64,
    },
    /// The time grid is unusable.
    #[error("invalid time grid: {0}")]
    InvalidGrid(String),
    /// Options are inconsistent.
    #[error("invalid options: {0}")]
    InvalidOptions(String),
    /// The user model failed.
    #[error("stage model failed at t = {t}: {source}")]
    Model {
        /// Time of the evaluation.
        t: f64,
        /// The model's error.
        #[source]
        source: BoxError,
    },
    /// Gain-schedule evaluation or (de)serialization problem.
    #[error("gain schedule: {0}")]
    Schedule(String),
}
