//! Blade structural dynamics: section properties, beam finite elements in flap,
//! lag and torsion, and the coupled rotating normal modes used as the modal basis
//! of the aeroelastic analysis (paper: "finite element discretization ... coupled,
//! rotating normal modes ... six modes"; `docs/physics.md` §2).
//!
//! Units: lengths by R, time by 1/Ω, mass per length by m0 (nondimensional
//! rotating-blade units).

pub mod assembly;
pub mod basis;
pub mod element;
pub mod error;
pub mod modes;
pub mod quadrature;
pub mod report;
pub mod section;
pub mod tension;
pub mod tuning;

pub use assembly::BeamModel;
pub use basis::{ModalBasis, ModeKind, ShapeAt};
pub use error::BladeError;
pub use modes::{
    DEFAULT_ELEMENTS, DEFAULT_MODES, EnergyShares, ModesOptions, RotatingModes, rotating_modes,
};
pub use report::{Distributions, ModeReport, ModesReport, ModesRun, TuningSummary, run_modes};
pub use section::{BladeProperties, Section};
pub use tuning::{FrequencyTargets, TunedBlade, TuningOptions, baseline_blade, tune_stiffness};

#[cfg(test)]
mod tests;
