//! Flight mechanics of the helicopter (paper Eqs. 1, 2, 8-12): stability and control
//! derivatives, the four-state longitudinal model, its phugoid and short-period modes,
//! and the load-factor response to a step in longitudinal cyclic.
//!
//! Conventions, stated once:
//! - Body axes of the trimmed fuselage: x forward, z down, pitch nose up; level trim
//!   at speed V and pitch attitude Θe (see [`longitudinal`]).
//! - Derivatives in SI per unit mass (forces) and per unit pitch inertia (moments), as
//!   in Padfield; the paper's nondimensional units (forces / ρσA(ΩR)², moments /
//!   ρσAR(ΩR)², u, w by ΩR, q by Ω) on the side (see [`derivatives`]).
//! - Eigenvalues in 1/s; T_F in s; the objective ζ_P in 1/s.
//!
//! Everything here is pure: the rotor's perturbation runs arrive as
//! [`PerturbationRun`]s (serializable loads at ±Δ of u, w, q, θ1s, θ0) and [`assemble`]
//! turns derivatives and trim into a [`FlightEvaluation`].

pub mod cyclic_response;
pub mod derivatives;
pub mod error;
pub mod evaluation;
pub mod finite_differences;
#[doc(hidden)]
pub mod fixtures;
pub mod longitudinal;
pub mod modes;

#[cfg(test)]
mod tests;

pub use cyclic_response::{
    ClosedFormResponse, FullStepResponse, InflexionResult, ShortPeriodModel,
};
pub use derivatives::{
    ForceMomentSet, LongitudinalDerivatives, PaperDerivatives, ReferenceScales, STANDARD_GRAVITY,
};
pub use error::FlightError;
pub use evaluation::{
    ClosedFormReport, FlightEvaluation, FlightSettings, FlightTrim, ShortPeriodRoots, TfMethod,
    assemble, assemble_from_runs,
};
pub use finite_differences::{Perturbation, PerturbationRun, PerturbationSteps, PerturbedVariable};
pub use longitudinal::{LongitudinalModel, TrimCondition};
pub use modes::{LongitudinalModes, ModePair, Root, identify_modes};
