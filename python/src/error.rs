//! Rust errors as Python exceptions, with the Rust error's one-line message: `OSError` for
//! files that cannot be read, `ValueError` for everything else a caller can get wrong.

use dynamics::ModelError;
use pyo3::PyErr;
use pyo3::exceptions::{PyOSError, PyValueError};
use sim::SimError;

/// A `ValueError` with `e`'s message.
pub fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A model that cannot be built: `OSError` when its file cannot be read, else `ValueError`.
pub fn model_error(e: ModelError) -> PyErr {
    match e {
        ModelError::MissingFile { .. } => PyOSError::new_err(e.to_string()),
        _ => value_error(e),
    }
}

/// A simulation error: `OSError` for a model file that cannot be read, else `ValueError`.
pub fn sim_error(e: SimError) -> PyErr {
    match e {
        SimError::Model(ModelError::MissingFile { .. }) => PyOSError::new_err(e.to_string()),
        _ => value_error(e),
    }
}
