//! Rotor loads by the implicit formulation, periodic response by harmonic
//! balance, and the coupled propulsive trim (`docs/physics.md` §§3-4; paper:
//! "implicit formulation of the aerodynamic and inertial loads", "harmonic
//! balance type procedure based on a global Galerkin method").
//!
//! Pipeline: [`RotorModel`] (modal basis + sections + [`RotorParams`], sampled at
//! Gauss points) → [`residual()`] / [`evaluate_into`] (R(q, q̇, q̈, ψ; [`Conditions`])
//! and one blade's hub loads; elastic forces from the strain energy of the
//! pitched, deformed blade, [`elastic`](mod@elastic)) → [`linearize`] (per-azimuth M, C, K and parameter
//! derivatives) → [`balance`] / [`periodic_response`] (harmonic balance) →
//! [`trim()`] (coupled trim, [`TrimState`]) → [`root_loads`], [`trim_report`],
//! [`perturb()`] (the stability-derivative unit of work). [`conditions_at`] gives
//! the blade's conditions at a trim state for the Floquet linearization.
//!
//! Units: lengths by R, time by 1/Ω (ψ = Ωt), mass by m0; rotor loads in blade
//! units (m0Ω²R², m0Ω²R³) inside, in the paper's coefficients (ρA(ΩR)², ρA(ΩR)²R)
//! at the aircraft level. Frames: hub axes x aft, y starboard, z up (see
//! [`residual`](mod@residual)); the perturbation outputs are in flight-mechanics
//! body axes (X forward, Z down). Lateral trim: zero roll moment about the CG with
//! zero bank; the side force and the rotor torque are left unbalanced ([`trim`](mod@trim)).

pub mod airframe;
pub mod elastic;
pub mod elastic_many;
pub mod error;
pub mod harmonic;
pub mod jet;
pub mod lanes;
pub mod loads;
pub mod model;
pub mod newton;
pub mod params;
pub mod perturb;
pub mod report;
pub mod residual;
pub mod testing;
pub mod trim;

#[cfg(test)]
mod consistency_tests;
#[cfg(test)]
mod elastic_statics_tests;
#[cfg(test)]
mod elastic_tests;
#[cfg(test)]
mod fe_tests;
#[cfg(test)]
mod limit_tests;
#[cfg(test)]
mod load_paths_tests;
#[cfg(test)]
mod loads_tests;
#[cfg(test)]
mod section_moment_tests;
#[cfg(test)]
mod trim_tests;

pub use error::RotorError;
pub use harmonic::{PeriodicResponse, PeriodicState, balance, periodic_response};
pub use loads::{PeakToPeak, RootLoads, root_loads};
pub use model::RotorModel;
pub use params::{AircraftParams, FuselagePolynomials, Numerics, RotorParams, polynomial};
pub use perturb::{AircraftForces, PerturbInput, PerturbOutput, perturb, perturb_many};
pub use report::{ModeHarmonics, TrimReport, format_report, trim_report};
pub use residual::{
    Conditions, Controls, HubMotion, Linearization, LinearizeOptions, N_PARAMS, evaluate_into,
    linearize, residual,
};
pub use trim::{AircraftBalance, Perturbation, Solved, TrimState, conditions_at, trim};
