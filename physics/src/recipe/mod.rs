//! The recipe: how a worker runs each stage of a design's job graph
//! (`rotor_api::recipe`): `trim` → [`stability`, ten `perturb`] → `assemble`.
//!
//! Each stage is a pure function from a serializable input to a serializable
//! output, so the coordinator can run them as separate jobs on any worker:
//! - [`trim_stage`]: coupled trim, mode frequencies and peak-to-peak root loads of
//!   the design, and the peak-to-peak root loads of the study's baseline design
//!   (Eqs. 6-7 need them): when the design is not the baseline, the stage trims
//!   the baseline too, so that every output depends on its input only (a worker
//!   may keep it between jobs, [`SharedInputs`]) → [`TrimStageOutput`];
//! - [`stability_stage`]: Floquet stability (Eq. 5) about the trim →
//!   [`StabilityStageOutput`]; it needs the trim's output only, so it runs in
//!   parallel with the perturbations;
//! - [`perturb_stage`]: one of the ten ± perturbations of u, w, q, θ1s, θ0 about the
//!   trim, the rotor's response and inflow re-solved, aircraft loads about the CG →
//!   [`PerturbStageOutput`];
//! - [`assemble_stage`]: from the trim's, the stability's and the ten
//!   perturbations' outputs (in that order): central-difference derivatives,
//!   four-state model, eigen pairs, T_F both ways, objective ζ_P and the behaviour
//!   constraints → `rotor_api::Evaluation` with [`Diagnostics`].
//!
//! [`run_stage`] decodes a `JobInput` and calls the stage ([`run_stage_with`]: with
//! the set-up and baseline loads from a [`SharedInputs`], e.g. a cache); [`evaluate`] runs the
//! four stages in one process, handing each output on as `serde_json::Value`
//! exactly as the coordinator does, so both give the same `Evaluation` bit for bit.
//! The constraint definitions, the case-1 baseline numbers, the convergence and
//! cost figures are in `README.md` next to this file.

mod assemble;
mod check;
mod context;
mod perturb_stage;
mod shared;
mod stability_stage;
mod trim_stage;

pub use assemble::{
    Diagnostics, PerturbationSummary, RootLoadConstraints, TrimSummary, assemble_stage,
    needs_restoration,
};
pub use check::check_stage_output;
pub use context::DesignContext;
pub use perturb_stage::{
    PerturbStageOutput, paper_loads, perturb_stage, perturb_stages, perturbation_of,
    rotor_perturbation,
};
pub use shared::{Fresh, SharedInputs};
pub use stability_stage::{StabilityStageOutput, stability_stage};
pub use trim_stage::{
    BaselineLoads, ModeFrequency, TrimStageOutput, baseline_loads, trim_stage, trim_stage_with,
};

use std::collections::BTreeMap;

use rotor_api::{Evaluation, JobInput, PERTURBATIONS, Stage, StudySpec};
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::flight::FlightError;
use crate::rotor::RotorError;
use crate::setup::SetupError;
use crate::stability::StabilityError;

/// Why a stage could not produce its output.
#[derive(Debug, thiserror::Error)]
pub enum RecipeError {
    /// The stage is not part of the built-in analysis (e.g. `external`).
    #[error("stage {0:?} is not run by the built-in analysis")]
    NotBuiltin(Stage),
    /// The job's input does not have the shape the stage needs (parents, index).
    #[error("bad {stage:?} job input: {reason}")]
    BadInput { stage: Stage, reason: String },
    /// The study and design could not be turned into a rotor model.
    #[error("design set-up: {0}")]
    Setup(#[from] SetupError),
    /// The coupled trim of the design (or of the baseline design, whose root loads
    /// the load constraints need) failed; the rotor error carries the iterations
    /// and the residual.
    #[error("trim of the {which} failed: {source}")]
    Trim {
        which: &'static str,
        source: RotorError,
    },
    /// The Floquet stability analysis failed.
    #[error("stability analysis: {0}")]
    Stability(#[from] StabilityError),
    /// A perturbation re-solve failed.
    #[error("perturbation {index} ({what}) failed: {source}")]
    Perturb {
        index: u32,
        what: String,
        source: RotorError,
    },
    /// The flight-mechanics assembly failed.
    #[error("flight mechanics: {0}")]
    Flight(#[from] FlightError),
    /// An output could not be (de)serialized, e.g. a non-finite number.
    #[error("JSON of the {what}: {reason}")]
    Json { what: &'static str, reason: String },
}

/// Runs one built-in stage and returns its output as JSON: [`TrimStageOutput`],
/// [`StabilityStageOutput`], [`PerturbStageOutput`], or for `assemble` a
/// `rotor_api::Evaluation`.
///
/// A sweep design's study-file parameters are applied to the study first
/// (`StudySpec::with_parameters`), so every stage — the baseline root loads of the
/// trim stage included — sees the study with those parameters.
pub fn run_stage(input: &JobInput) -> Result<serde_json::Value, RecipeError> {
    run_stage_with(input, &Fresh)
}

/// [`run_stage`] with the design's set-up and the baseline root loads from
/// `shared` (e.g. a worker's cache of them, kept between the jobs of a design):
/// the same output, bit for bit, as long as `shared` keeps [`SharedInputs`]'
/// contract.
pub fn run_stage_with(
    input: &JobInput,
    shared: &impl SharedInputs,
) -> Result<serde_json::Value, RecipeError> {
    let bad = |reason: String| RecipeError::BadInput {
        stage: input.stage,
        reason,
    };
    let study = input
        .study
        .with_parameters(&input.design.parameters)
        .map_err(SetupError::Parameter)?;
    match input.stage {
        Stage::External => Err(RecipeError::NotBuiltin(input.stage)),
        Stage::Combine => {
            let evaluations = input
                .parents
                .iter()
                .map(|p| from_json("condition evaluation", p))
                .collect::<Result<Vec<Evaluation>, _>>()?;
            let combined = rotor_api::conditions::combine(&study, &evaluations)
                .map_err(|e| bad(e.to_string()))?;
            to_json("evaluation", &combined)
        }
        Stage::Condition => {
            if !input.parents.is_empty() {
                return Err(bad(format!(
                    "{} parent outputs; a whole condition's evaluation has none",
                    input.parents.len()
                )));
            }
            if study.has_conditions() {
                return Err(bad(
                    "a condition job runs on one condition's study, not on the whole \
                     multi-condition study"
                        .into(),
                ));
            }
            to_json(
                "evaluation",
                &evaluate_with(&study, &input.design.variables, shared)?,
            )
        }
        Stage::Trim => {
            if !input.parents.is_empty() {
                return Err(bad(format!(
                    "{} parent outputs; the trim has none",
                    input.parents.len()
                )));
            }
            let ctx = shared.context(&study, &input.design.variables)?;
            let out = trim_stage_with(&ctx, |spec| shared.baseline_loads(spec))?;
            to_json("trim stage output", &out)
        }
        Stage::Stability => {
            let [parent] = input.parents.as_slice() else {
                return Err(bad(format!(
                    "{} parent outputs; the stability analysis needs the trim's only",
                    input.parents.len()
                )));
            };
            let trim: TrimStageOutput = from_json("trim stage output", parent)?;
            let ctx = shared.context(&study, &input.design.variables)?;
            to_json("stability stage output", &stability_stage(&ctx, &trim)?)
        }
        Stage::Perturb { index } => {
            let [parent] = input.parents.as_slice() else {
                return Err(bad(format!(
                    "{} parent outputs; a perturbation needs the trim's only",
                    input.parents.len()
                )));
            };
            let trim: TrimStageOutput = from_json("trim stage output", parent)?;
            let ctx = shared.context(&study, &input.design.variables)?;
            to_json("perturb stage output", &perturb_stage(&ctx, &trim, index)?)
        }
        Stage::Assemble => {
            let n = PERTURBATIONS as usize;
            if input.parents.len() != n + 2 {
                return Err(bad(format!(
                    "{} parent outputs; the assembly needs the trim's, the stability's \
                     and {n} perturbations'",
                    input.parents.len()
                )));
            }
            let trim: TrimStageOutput = from_json("trim stage output", &input.parents[0])?;
            let stability: StabilityStageOutput =
                from_json("stability stage output", &input.parents[1])?;
            let runs = input.parents[2..]
                .iter()
                .map(|p| from_json("perturb stage output", p))
                .collect::<Result<Vec<PerturbStageOutput>, _>>()?;
            to_json(
                "evaluation",
                &assemble_stage(&study, &trim, &stability, &runs)?,
            )
        }
    }
}

/// The complete evaluation of one design (variables by name; missing ones at
/// their baseline) in this process: the same stage functions and the same JSON
/// hand-offs as the distributed job graph, one model set-up for all stages.
///
/// A study with `[[conditions]]`: each condition's evaluation on its own study
/// (`StudySpec::at_condition`), then `combine`, through JSON as the job graph does.
pub fn evaluate(
    spec: &StudySpec,
    variables: &BTreeMap<String, f64>,
) -> Result<Evaluation, RecipeError> {
    evaluate_with(spec, variables, &Fresh)
}

/// [`evaluate`] with the design's set-up and the baseline root loads from `shared`
/// (a worker's cache): the output of a [`Stage::Condition`] job.
pub fn evaluate_with(
    spec: &StudySpec,
    variables: &BTreeMap<String, f64>,
    shared: &impl SharedInputs,
) -> Result<Evaluation, RecipeError> {
    if spec.has_conditions() {
        // Each condition's `evaluate` already hands its evaluation through JSON.
        let evaluations = (0..spec.conditions.len())
            .filter_map(|i| spec.at_condition(i))
            .map(|one| evaluate_with(&one, variables, shared))
            .collect::<Result<Vec<Evaluation>, RecipeError>>()?;
        let combined = rotor_api::conditions::combine(spec, &evaluations).map_err(|e| {
            RecipeError::BadInput {
                stage: Stage::Combine,
                reason: e.to_string(),
            }
        })?;
        let json = to_json("evaluation", &combined)?;
        return from_json("evaluation", &json);
    }
    let ctx = shared.context(spec, variables)?;
    let trim_json = to_json(
        "trim stage output",
        &trim_stage_with(&ctx, |s| shared.baseline_loads(s))?,
    )?;
    let trim: TrimStageOutput = from_json("trim stage output", &trim_json)?;
    let stability_json = to_json("stability stage output", &stability_stage(&ctx, &trim)?)?;
    let stability: StabilityStageOutput = from_json("stability stage output", &stability_json)?;
    let indices: Vec<u32> = (0..PERTURBATIONS).collect();
    let runs = perturb_stages(&ctx, &trim, &indices)?
        .iter()
        .map(|out| {
            from_json(
                "perturb stage output",
                &to_json("perturb stage output", out)?,
            )
        })
        .collect::<Result<Vec<PerturbStageOutput>, RecipeError>>()?;
    let evaluation = to_json(
        "evaluation",
        &assemble_stage(spec, &trim, &stability, &runs)?,
    )?;
    from_json("evaluation", &evaluation)
}

/// `value` as JSON, checked by decoding it again: serde_json writes a non-finite
/// number as `null`, which must fail here rather than in the next job.
pub(crate) fn to_json<T: Serialize + DeserializeOwned>(
    what: &'static str,
    value: &T,
) -> Result<serde_json::Value, RecipeError> {
    let json = serde_json::to_value(value).map_err(|e| RecipeError::Json {
        what,
        reason: e.to_string(),
    })?;
    from_json::<T>(what, &json)?;
    Ok(json)
}

pub(crate) fn from_json<T: DeserializeOwned>(
    what: &'static str,
    value: &serde_json::Value,
) -> Result<T, RecipeError> {
    T::deserialize(value).map_err(|e| RecipeError::Json {
        what,
        reason: e.to_string(),
    })
}
