//! Stage 2a, `stability` (one job, in parallel with the ten perturbations): the
//! Floquet stability analysis (Eq. 5) about the design's trim.

use serde::{Deserialize, Serialize};

use super::{DesignContext, RecipeError, TrimStageOutput};
use crate::setup::DesignValues;
use crate::setup::analysis::{rotor_speed, stability_options};
use crate::stability::{StabilityReport, stability_at_trim};

/// Output of the `stability` job: an input of `assemble`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StabilityStageOutput {
    /// The design's variable values (the assembly checks they are its trim's).
    pub values: DesignValues,
    /// Floquet characteristic exponents about the trim (Eq. 5).
    pub stability: StabilityReport,
}

/// The Floquet stability of the design about its trim (the `trim` stage's output
/// of the same design).
pub fn stability_stage(
    ctx: &DesignContext,
    trim: &TrimStageOutput,
) -> Result<StabilityStageOutput, RecipeError> {
    if trim.values != ctx.values {
        return Err(RecipeError::BadInput {
            stage: rotor_api::Stage::Stability,
            reason: "the trim output is of another design".into(),
        });
    }
    let s = &ctx.setup;
    let stability = stability_at_trim(
        &s.model,
        &s.aircraft,
        &trim.state,
        rotor_speed(&ctx.spec),
        &stability_options(&ctx.spec),
    )?;
    Ok(StabilityStageOutput {
        values: ctx.values.clone(),
        stability,
    })
}
