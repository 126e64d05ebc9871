//! Stage 1, `trim`: coupled trim, mode frequencies and root loads of the design,
//! and the root loads of the study's baseline design. The Floquet stability about
//! the trim is the next stage's (`stability_stage`).

use serde::{Deserialize, Serialize};

use super::{DesignContext, RecipeError};
use crate::blade::ModeKind;
use crate::rotor::{
    AircraftForces, PeakToPeak, Perturbation, RotorModel, Solved, TrimState, conditions_at,
    root_loads, trim,
};
use crate::setup::{DesignValues, RotorSetup, rotor_setup};
use rotor_api::StudySpec;

/// Rotating natural frequency of one basis mode (the modal model's, in vacuo).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeFrequency {
    pub kind: ModeKind,
    pub ordinal: u32,
    /// ω/Ω (per rev).
    pub frequency_per_rev: f64,
}

/// The baseline design's peak-to-peak root loads M_yRB, M_xRB (Eqs. 6-7) and the
/// trim they came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BaselineLoads {
    /// Peak-to-peak root loads of the baseline design (m0Ω²R³).
    pub peak_to_peak: PeakToPeak,
    /// Newton iterations and residual of the baseline's trim (the design's own
    /// when the design is the baseline).
    pub trim_iterations: usize,
    pub trim_residual_norm: f64,
}

/// Output of the `trim` stage: the input of the `stability` job, of every
/// `perturb` job and of `assemble`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrimStageOutput {
    /// The design's variable values.
    pub values: DesignValues,
    /// Whether the design is the study's baseline (then `baseline_loads` are its own).
    pub is_baseline: bool,
    /// μ of the trim.
    pub advance_ratio: f64,
    /// Controls, attitude θ_F, induced inflow λ_i and blade harmonics.
    pub state: TrimState,
    /// Newton iterations and max-norm residual of the trim.
    pub iterations: usize,
    pub residual_norm: f64,
    /// C_T, λ = λ_i + V_hub,z, and the side force the simplified lateral trim leaves
    /// (ρA(ΩR)²).
    pub thrust_coefficient: f64,
    pub total_inflow: f64,
    pub side_force: f64,
    /// Rotor + airframe loads about the CG at trim, without weight, flight-mechanics
    /// body axes (ρA(ΩR)², ρA(ΩR)²R): the f(0) of one-sided differences.
    pub trim_forces: AircraftForces,
    /// The basis modes' rotating frequencies, basis order.
    pub modes: Vec<ModeFrequency>,
    /// Peak-to-peak root loads of the design (m0Ω²R³).
    pub root_loads: PeakToPeak,
    /// Peak-to-peak root loads of the baseline design.
    pub baseline_loads: BaselineLoads,
}

fn trimmed(setup: &RotorSetup, which: &'static str) -> Result<Solved, RecipeError> {
    trim(&setup.model, &setup.aircraft, &setup.numerics, None)
        .map_err(|source| RecipeError::Trim { which, source })
}

fn peak_to_peak(setup: &RotorSetup, state: &TrimState) -> PeakToPeak {
    let cond = conditions_at(&setup.aircraft, state, &Perturbation::default());
    root_loads(
        &setup.model,
        &state.response,
        &cond,
        setup.numerics.history_points,
    )
    .peak_to_peak
}

fn mode_frequencies(model: &RotorModel) -> Vec<ModeFrequency> {
    let b = &model.basis;
    (0..b.n_modes())
        .map(|k| {
            let (kind, ordinal) = b.labels.get(k).copied().unwrap_or((ModeKind::Flap, 0));
            ModeFrequency {
                kind,
                ordinal,
                frequency_per_rev: b.frequency_per_rev.get(k).copied().unwrap_or(0.0),
            }
        })
        .collect()
}

/// Trims the design, computes its root loads and mode frequencies, and (unless
/// the design is the baseline) trims the baseline design for its root loads.
pub fn trim_stage(ctx: &DesignContext) -> Result<TrimStageOutput, RecipeError> {
    trim_stage_with(ctx, |spec| baseline_loads(spec).map(Box::new))
}

/// The peak-to-peak root loads M_yRB, M_xRB (m0Ω²R³, Eqs. 6-7) of `spec`'s
/// baseline design (every variable at its baseline), with its trim's iterations.
pub fn baseline_loads(spec: &StudySpec) -> Result<BaselineLoads, RecipeError> {
    let b = rotor_setup(spec, &spec.baseline_design())?;
    let t = trimmed(&b, "baseline design")?;
    Ok(BaselineLoads {
        peak_to_peak: peak_to_peak(&b, &t.state),
        trim_iterations: t.iterations,
        trim_residual_norm: t.residual_norm,
    })
}

/// [`trim_stage`] with the baseline design's root loads from `baseline` (called
/// only when the design is not the baseline; it must return what
/// [`baseline_loads`] does, e.g. a cached copy of it).
pub fn trim_stage_with<B>(
    ctx: &DesignContext,
    baseline: impl FnOnce(&StudySpec) -> Result<B, RecipeError>,
) -> Result<TrimStageOutput, RecipeError>
where
    B: std::ops::Deref<Target = BaselineLoads>,
{
    let s = &ctx.setup;
    let solved = trimmed(s, "design")?;
    let state = &solved.state;
    let loads = peak_to_peak(s, state);
    let is_baseline = ctx.is_baseline();
    let baseline_loads = if is_baseline {
        BaselineLoads {
            peak_to_peak: loads,
            trim_iterations: solved.iterations,
            trim_residual_norm: solved.residual_norm,
        }
    } else {
        baseline(&ctx.spec)?.clone()
    };
    Ok(TrimStageOutput {
        values: ctx.values.clone(),
        is_baseline,
        advance_ratio: s.aircraft.advance_ratio,
        state: state.clone(),
        iterations: solved.iterations,
        residual_norm: solved.residual_norm,
        thrust_coefficient: solved.balance.thrust_coefficient,
        total_inflow: solved.balance.total_inflow,
        side_force: solved.balance.total.force[1],
        trim_forces: AircraftForces::from_body(&solved.balance.total),
        modes: mode_frequencies(&s.model),
        root_loads: loads,
        baseline_loads,
    })
}
