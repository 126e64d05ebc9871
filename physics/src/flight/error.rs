//! Errors of the flight-mechanics analysis.

use thiserror::Error;

/// Why a flight-mechanics computation could not produce a number.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FlightError {
    /// An input that must be a finite number is not (NaN or infinite).
    #[error("{name} must be finite, got {value}")]
    NotFinite {
        /// The input's name.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// An input that must be strictly positive is not.
    #[error("{name} must be positive, got {value}")]
    NotPositive {
        /// The input's name.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The weight coefficient given does not match the mass and reference scales.
    #[error(
        "weight coefficient {given} disagrees with m g / (rho pi R^2 (Omega R)^2) = {from_mass} \
         (relative difference {relative_difference:.2e})"
    )]
    InconsistentWeight {
        /// C_W as given.
        given: f64,
        /// C_W implied by the mass.
        from_mass: f64,
        /// |given − from_mass| / from_mass.
        relative_difference: f64,
    },
    /// The real Schur decomposition of the system matrix did not converge.
    #[error(
        "eigenvalues of the {dimension}x{dimension} system matrix did not converge in {iterations} iterations"
    )]
    EigenNotConverged {
        /// Matrix dimension.
        dimension: usize,
        /// Iteration cap that was reached.
        iterations: usize,
    },
    /// An eigenvector could not be found (SVD of F − λI did not converge).
    #[error("eigenvector for eigenvalue {re} + {im}i did not converge in {iterations} iterations")]
    EigenvectorNotConverged {
        /// Real part of the eigenvalue (1/s).
        re: f64,
        /// Imaginary part of the eigenvalue (rad/s).
        im: f64,
        /// Iteration cap that was reached.
        iterations: usize,
    },
    /// The four eigenvalues cannot be split into two pairs (each complex root with its
    /// conjugate).
    #[error("eigenvalues cannot be split into a phugoid and a short-period pair: {roots}")]
    UnpairableEigenvalues {
        /// The eigenvalues, formatted.
        roots: String,
    },
    /// A set of finite-difference runs does not contain each perturbation exactly once.
    #[error("perturbation runs: {reason}")]
    IncompletePerturbations {
        /// What is missing or repeated.
        reason: String,
    },
}
