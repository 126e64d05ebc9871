//! From a study and one design to the inputs of the physics: the blade's section
//! properties (tuned baseline, then the design variables applied), and the rotor,
//! aircraft and numerical parameters.
//!
//! Units change here and nowhere else: the study gives offsets and radii of
//! gyration in chords, the physics wants them by R.

pub mod analysis;
pub mod blade;
pub mod rotor;
pub mod values;

pub use blade::{DesignedBlade, designed_blade};
pub use rotor::{RotorSetup, rotor_setup};
pub use values::{DesignValues, design_values, split_assignments};

/// Why a study and a design could not be turned into physics inputs.
#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    /// A `--set NAME=VALUE` or design entry names no design variable of the study.
    #[error("design variable `{name}` is not in the study (it has: {known})")]
    UnknownVariable { name: String, known: String },
    /// A `--set PATH=VALUE` (or a sweep design's parameter) that names no number
    /// of the study, or makes the study invalid; the error names the path or field.
    #[error("study parameter {0}")]
    Parameter(#[from] rotor_api::SpecError),
    /// A `--set` argument that is not `NAME=VALUE` with a number.
    #[error("`{arg}`: expected NAME=VALUE with a finite number")]
    BadAssignment { arg: String },
    /// A value outside the variable's side bounds.
    #[error("design variable `{name}` = {value} is outside its bounds [{lower}, {upper}]")]
    OutOfBounds {
        name: String,
        value: f64,
        lower: f64,
        upper: f64,
    },
    /// The study lists several flight conditions; one analysis runs on one of them
    /// (`StudySpec::at_condition`).
    #[error(
        "the study lists its flight conditions ({names}); this analysis needs one: choose it \
         (`--condition NAME`), or evaluate the design at all of them"
    )]
    SeveralConditions { names: String },
    /// The structural model rejected the blade (tuning failed, bad properties).
    #[error("blade: {0}")]
    Blade(#[from] crate::blade::BladeError),
}
