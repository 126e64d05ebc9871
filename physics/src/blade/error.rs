//! Errors of the structural model.

use super::basis::ModeKind;
use thiserror::Error;

/// What can go wrong building or solving the blade's structural model.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BladeError {
    /// The section property distribution cannot describe a blade.
    #[error("invalid blade properties: {reason}")]
    InvalidProperties { reason: String },
    /// Mesh or solver options out of range.
    #[error("invalid options: {reason}")]
    InvalidOptions { reason: String },
    /// The mass matrix is not positive definite (for instance k_m² ≤ x_I², or
    /// zero torsional inertia).
    #[error("the mass matrix is not positive definite (check mass, k_m1, k_m2 against x_I)")]
    MassNotPositiveDefinite,
    /// A retained mode has a negative squared frequency: the rotating blade is
    /// statically unstable (e.g. lag stiffness too low to beat the centrifugal
    /// softening).
    #[error("mode {mode} has negative squared frequency {eigenvalue} (static divergence)")]
    NegativeEigenvalue { mode: usize, eigenvalue: f64 },
    /// No mode of the requested kind in the computed spectrum.
    #[error("no {kind:?} mode in the computed spectrum")]
    ModeNotFound { kind: ModeKind },
    /// The stiffness tuning did not reach its tolerance.
    #[error(
        "stiffness tuning did not converge after {iterations} iterations (residual {residual:e} per rev)"
    )]
    TuningNotConverged { iterations: usize, residual: f64 },
}
