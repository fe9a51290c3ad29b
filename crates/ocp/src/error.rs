//! Typed errors of the optimal-control solver, each a one-line message.

use thiserror::Error;

/// What can go wrong setting up or solving a problem.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OcpError {
    /// A slice or matrix has the wrong size.
    #[error("{what}: expected length {expected}, found {found}")]
    Dimension {
        what: &'static str,
        expected: usize,
        found: usize,
    },
    /// An input holds NaN or an infinity.
    #[error("{what}: entry {index} is not finite")]
    NonFinite { what: &'static str, index: usize },
    /// A box with `lower > upper`.
    #[error("control bound {index}: lower {lower} exceeds upper {upper}")]
    InvertedBounds {
        index: usize,
        lower: f64,
        upper: f64,
    },
    /// A weight matrix that must be symmetric positive (semi)definite is not.
    #[error("{what} is not symmetric positive {kind}")]
    NotDefinite {
        what: &'static str,
        kind: &'static str,
    },
    /// The horizon has no knots.
    #[error("the horizon needs at least one period, found {0}")]
    EmptyHorizon(usize),
    /// An option is outside its range.
    #[error("option {name} = {value} is outside {range}")]
    BadOption {
        name: &'static str,
        value: f64,
        range: &'static str,
    },
    /// The robot's dynamics failed at a knot (e.g. a non-positive-definite mass matrix).
    #[error("dynamics at knot {knot}: {source}")]
    Robot {
        knot: usize,
        source: dynamics::DynamicsError,
    },
    /// The system does not provide what the chosen option needs.
    #[error("the dynamics do not provide {0}")]
    Unsupported(&'static str),
    /// The regularisation grew past its maximum without a positive-definite control Hessian.
    #[error("control Hessian not positive definite at knot {knot} with regularisation {mu:e}")]
    Regularisation { knot: usize, mu: f64 },
}

/// Checks that `v` has length `expected` and finite entries.
pub(crate) fn check_vec(what: &'static str, v: &[f64], expected: usize) -> Result<(), OcpError> {
    if v.len() != expected {
        return Err(OcpError::Dimension {
            what,
            expected,
            found: v.len(),
        });
    }
    match v.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(OcpError::NonFinite { what, index }),
        None => Ok(()),
    }
}
