//! Errors of the stability analysis.

use serde::{Deserialize, Serialize};

/// What can go wrong in a Floquet stability analysis.
#[derive(Debug, Clone, PartialEq, thiserror::Error, Serialize, Deserialize)]
pub enum StabilityError {
    /// Options or inputs out of their domain.
    #[error("invalid input: {0}")]
    InvalidInput(String),
    /// The modal mass matrix ∂R/∂q̈ could not be factored at some azimuth.
    #[error("singular mass matrix at azimuth ψ = {psi:.4} rad")]
    SingularMass { psi: f64 },
    /// The Schur (QR) iteration for the Floquet multipliers did not converge.
    #[error(
        "eigenvalues of the {size}×{size} transition matrix did not converge in {iterations} QR iterations"
    )]
    EigenNotConverged { size: usize, iterations: usize },
    /// Inverse iteration could not produce an eigenvector of a multiplier.
    #[error(
        "no eigenvector for the multiplier {re:.6} + {im:.6}i: residual {residual:.3e} after {iterations} inverse iterations"
    )]
    EigenvectorNotConverged {
        re: f64,
        im: f64,
        iterations: usize,
        residual: f64,
    },
    /// A non-finite number appeared (coefficients, transition matrix).
    #[error("non-finite value in {0}")]
    NonFinite(String),
}
