//! Aeroelastic stability of the periodic (trimmed) blade motion by Floquet theory
//! (paper Eq. 5: ζ_k ≤ 0 for every mode; `docs/physics.md` §7).
//!
//! The chain, one file per step:
//! - [`linear`]: M(ψ), C(ψ), K(ψ) of the rotor's implicit residual about the
//!   periodic state with the conditions held, the state matrix A(ψ) of
//!   ẋ = A(ψ)x, x = (Δq, Δq̇), and its Fourier interpolant;
//! - [`transition`]: Φ(2π) by a Magnus integrator (why: see there);
//! - [`floquet`]: multipliers Λ = eig Φ, eigenvectors, exponents
//!   λ = ln Λ / 2π with the integer ambiguity of the frequency resolved;
//! - [`identify`]: which multipliers belong to which basis mode;
//! - [`analysis`]: the whole analysis and its options; [`report`]: the result.
//!
//! Units: time by 1/Ω (ψ = Ωt), so exponents are "per rev" in the rotorcraft
//! sense (multiples of Ω); the report also gives them in 1/s for a given Ω.

pub mod analysis;
pub mod error;
pub mod floquet;
pub mod identify;
pub mod linear;
pub mod report;
pub mod transition;

#[cfg(test)]
mod tests;

pub use analysis::{
    FloquetAnalysis, StabilityOptions, floquet, references, references_from, report, stability,
    stability_at_trim,
};
pub use error::StabilityError;
pub use identify::ModeReference;
pub use linear::{ModalMatrices, PeriodicSystem, modal_matrices};
pub use report::{ModeExponent, StabilityReport};
pub use transition::{MagnusOrder, transition_matrix};
