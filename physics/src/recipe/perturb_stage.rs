//! Stage 2, `perturb` (ten jobs): one perturbation of u, w, q, θ1s or θ0 about the
//! trim, the rotor's periodic response and inflow re-solved with everything else
//! held, the aircraft loads about the CG.

use serde::{Deserialize, Serialize};

use super::{DesignContext, RecipeError, TrimStageOutput};
use crate::flight::{
    ForceMomentSet, Perturbation, PerturbationRun, PerturbationSteps, PerturbedVariable,
};
use crate::rotor::residual::LinearizeMethod;
use crate::rotor::{self, AircraftForces};
use crate::setup::analysis::perturbation_steps;

/// Output of one `perturb` job.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PerturbStageOutput {
    /// The job's index in 0..10 (`rotor_api::Stage::Perturb`).
    pub index: u32,
    /// What was perturbed, by how much (signed, paper units).
    pub perturbation: Perturbation,
    /// Rotor + airframe loads about the CG without weight, flight-mechanics body
    /// axes, coefficient units (ρA(ΩR)², ρA(ΩR)²R).
    pub forces: AircraftForces,
    /// X, Z, M in the paper's units (ρσA(ΩR)², ρσAR(ΩR)²): `forces` / σ.
    pub loads: ForceMomentSet,
    /// Re-solved induced inflow λ_i and C_T.
    pub inflow: f64,
    pub thrust_coefficient: f64,
    /// Newton iterations and max-norm residual of the re-solve.
    pub iterations: usize,
    pub residual_norm: f64,
}

impl PerturbStageOutput {
    /// The run as the flight module's finite differences take it.
    pub fn run(&self) -> PerturbationRun {
        PerturbationRun {
            perturbation: self.perturbation,
            loads: self.loads,
        }
    }
}

/// Perturbation `index` (0..10) of the study's steps: variable `index / 2` of
/// (u, w, q, θ1s, θ0), + for even `index`, − for odd; None beyond 9.
pub fn perturbation_of(steps: &PerturbationSteps, index: u32) -> Option<Perturbation> {
    steps.central_perturbations().get(index as usize).copied()
}

/// The rotor's perturbation record of a flight-module perturbation.
pub fn rotor_perturbation(p: &Perturbation) -> rotor::Perturbation {
    let mut r = rotor::Perturbation::default();
    match p.variable {
        PerturbedVariable::U => r.u = p.step,
        PerturbedVariable::W => r.w = p.step,
        PerturbedVariable::Q => r.q = p.step,
        PerturbedVariable::Theta1s => r.theta_1s = p.step,
        PerturbedVariable::Theta0 => r.theta_0 = p.step,
    }
    r
}

/// Longitudinal loads in the paper's units from the rotor's coefficients:
/// ρσA(ΩR)² = σ · ρA(ΩR)².
pub fn paper_loads(forces: &AircraftForces, solidity: f64) -> ForceMomentSet {
    ForceMomentSet {
        x: forces.x / solidity,
        z: forces.z / solidity,
        m: forces.m / solidity,
    }
}

/// Runs perturbation `index` about the trim of the same design.
pub fn perturb_stage(
    ctx: &DesignContext,
    trim: &TrimStageOutput,
    index: u32,
) -> Result<PerturbStageOutput, RecipeError> {
    let mut one = perturb_stages(ctx, trim, &[index])?;
    Ok(one.pop().expect("one output per index"))
}

/// [`perturb_stage`] for each of `indices`, in order, each output bit for bit
/// that of its own job: the re-solves' first Jacobians are formed together
/// ([`rotor::perturb_many`]). The error is the first index's that fails.
pub fn perturb_stages(
    ctx: &DesignContext,
    trim: &TrimStageOutput,
    indices: &[u32],
) -> Result<Vec<PerturbStageOutput>, RecipeError> {
    let steps = perturbation_steps(&ctx.spec);
    let mut perturbations = Vec::with_capacity(indices.len());
    for &index in indices {
        let stage = rotor_api::Stage::Perturb { index };
        let Some(p) = perturbation_of(&steps, index) else {
            return Err(RecipeError::BadInput {
                stage,
                reason: format!("index {index}; perturbations are 0 to 9"),
            });
        };
        if trim.values != ctx.values {
            return Err(RecipeError::BadInput {
                stage,
                reason: "the trim output is of another design".into(),
            });
        }
        perturbations.push(p);
    }
    let s = &ctx.setup;
    let rotor: Vec<rotor::Perturbation> = perturbations.iter().map(rotor_perturbation).collect();
    let failed = |index: u32, p: &Perturbation, source| RecipeError::Perturb {
        index,
        what: format!("{:?} {:+e}", p.variable, p.step),
        source,
    };
    let outs = rotor::perturb_many(
        &s.model,
        &s.aircraft,
        &s.numerics,
        &trim.state,
        &rotor,
        LinearizeMethod::default(),
    )
    .map_err(|source| failed(indices[0], &perturbations[0], source))?;
    indices
        .iter()
        .zip(&perturbations)
        .zip(outs)
        .map(|((&index, &p), out)| {
            let out = out.map_err(|source| failed(index, &p, source))?;
            Ok(PerturbStageOutput {
                index,
                perturbation: p,
                forces: out.forces,
                loads: paper_loads(&out.forces, s.model.rotor.solidity),
                inflow: out.inflow,
                thrust_coefficient: out.thrust_coefficient,
                iterations: out.iterations,
                residual_norm: out.residual_norm,
            })
        })
        .collect()
}
