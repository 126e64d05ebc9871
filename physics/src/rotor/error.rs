//! Errors of the rotor analyses.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, thiserror::Error, Serialize, Deserialize)]
pub enum RotorError {
    /// Newton did not reach the tolerance.
    #[error(
        "{what} did not converge in {iterations} iterations: residual {residual_norm:.3e}, \
         largest last step in {worst_unknown} ({worst_step:.3e})"
    )]
    NotConverged {
        what: String,
        iterations: usize,
        residual_norm: f64,
        worst_unknown: String,
        worst_step: f64,
    },
    /// The Newton Jacobian could not be factored.
    #[error("{what}: singular Jacobian at iteration {iteration} (residual {residual_norm:.3e})")]
    Singular {
        what: String,
        iteration: usize,
        residual_norm: f64,
    },
    /// Parameters out of their domain.
    #[error("invalid input: {0}")]
    InvalidInput(String),
}
