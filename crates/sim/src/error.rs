//! Typed errors of the simulation crate and the exit codes of the `dualtrack` program.

use thiserror::Error;

/// Every failure the simulation crate reports. Nothing in this crate panics on bad input.
#[derive(Debug, Error)]
pub enum SimError {
    /// A scenario file (or any user input) is invalid; `key` names the offending key.
    #[error("invalid input at `{key}`: {message}")]
    Invalid {
        /// Dotted path of the key, e.g. `cost.r_diag` or `points[3].qd`.
        key: String,
        /// What is wrong with it.
        message: String,
    },
    /// The TOML text could not be parsed into a scenario (syntax, unknown key, wrong type).
    #[error("cannot parse scenario: {0}")]
    Parse(String),
    /// A trajectory was asked for with inconsistent data.
    #[error("trajectory: {0}")]
    Trajectory(String),
    /// The closed-loop simulation diverged.
    #[error("simulation diverged at t = {t:.6} s, joint {joint} ({what})")]
    Diverged {
        /// Simulation time at which the state became non-finite or huge.
        t: f64,
        /// Joint index (1-based, as in the paper).
        joint: usize,
        /// What was wrong (non-finite position, huge velocity, ...).
        what: String,
    },
    /// The dynamics failed in a step of the closed loop (a singular mass matrix, a non-finite
    /// acceleration): the simulation cannot go on from time `t`.
    #[error("dynamics at t = {t:.6} s: {message}")]
    StepFailed {
        /// Start of the failing step, s.
        t: f64,
        /// The dynamics error.
        message: String,
    },
    /// A dynamics failure with the context it happened in (the time, the knot, the study case
    /// it belongs to), one line.
    #[error("dynamics: {0}")]
    Dynamics(String),
    /// A failure of the gain computation with its context, one line.
    #[error("sweep: {0}")]
    Sweep(String),
    /// The dynamics library's error as it reported it (callers match on its variants; the
    /// program adds context by turning it into [`SimError::Dynamics`]).
    #[error("dynamics: {0}")]
    DynamicsError(#[from] dynamics::DynamicsError),
    /// The sweep library's error as it reported it.
    #[error("sweep: {0}")]
    SweepError(#[from] sweep::SweepError),
    /// A robot model that cannot be built (an invalid parameter, a URDF that cannot be read).
    #[error("{0}")]
    Model(#[from] dynamics::ModelError),
    /// A dimension mismatch between buffers.
    #[error("dimension mismatch for {what}: expected {expected}, got {got}")]
    Dimension {
        /// Which buffer.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// Reading or writing a file failed.
    #[error("i/o error on {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// Drawing a figure failed.
    #[error("plot {path}: {message}")]
    Plot {
        /// The figure file.
        path: String,
        /// The backend's message.
        message: String,
    },
}

impl SimError {
    /// Shorthand for an [`SimError::Invalid`] error.
    pub fn invalid(key: impl Into<String>, message: impl Into<String>) -> Self {
        SimError::Invalid {
            key: key.into(),
            message: message.into(),
        }
    }

    /// Process exit code: 2 for bad user input (files that cannot be read, limits exceeded,
    /// output names that collide included), 1 for failures of the computation and of writing
    /// the outputs.
    pub fn exit_code(&self) -> i32 {
        match self {
            SimError::Invalid { .. }
            | SimError::Parse(_)
            | SimError::Trajectory(_)
            | SimError::Model(_) => 2,
            _ => 1,
        }
    }
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, SimError>;
