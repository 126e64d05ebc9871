//! Stage 3, `assemble`: the stability job's characteristic exponents, derivatives by central differences of the ten runs, the
//! four-state model, eigen pairs, T_F both ways (flight module), then the
//! objective, the behaviour constraints and the diagnostics.
//!
//! Constraints g ≤ 0, in `StudySpec::behaviour_constraint_names` order, each only
//! if the study switches it on:
//! - `zeta_k` = ζ_k (per rev), the real part of the characteristic exponent of
//!   basis mode k (Eq. 5);
//! - `root_flap_bending` = M_yR / ((1 + ΔM_y) M_yRB) − 1 and `root_torsion` =
//!   M_xR / ((1 + ΔM_x) M_xRB) − 1, peak-to-peak loads against the baseline
//!   design's (Eqs. 6-7);
//! - `t_f` = T_F / T_F,limit − 1 with the study's T_F method (Eq. 8), the
//!   nondimensional form `rotor_api::ConstraintValue` documents (T_F − limit in
//!   seconds is in the diagnostics).
//!
//! The objective is ζ_P (1/s), the restoration objective n̈ at the T_F limit
//! time for a unit pull-up step of θ1s (1/s² per rad) by the constraint's method.

use serde::{Deserialize, Serialize};

use super::{BaselineLoads, ModeFrequency};
use super::{PerturbStageOutput, RecipeError, StabilityStageOutput, TrimStageOutput};
use crate::flight::{
    FlightEvaluation, FlightTrim, ForceMomentSet, Perturbation, PerturbedVariable, TfMethod,
    TrimCondition, assemble_from_runs,
};
use crate::rotor::airframe::{self, BodyMotion};
use crate::rotor::{PeakToPeak, TrimState};
use crate::setup::DesignValues;
use crate::setup::analysis::{flight_settings, reference_scales};
use crate::setup::rotor::{aircraft_params, rotor_params};
use crate::stability::StabilityReport;
use rotor_api::{ConstraintValue, Evaluation, PERTURBATIONS, Stage, StudySpec};

/// M_ẇ in the paper's units (ρσAR(ΩR)² per ẇ/(Ω²R)): the lag of the rotor's
/// downwash at the tail ([`airframe::downwash_lag_m_wdot`]), with ∂λ_i/∂w from
/// the two w runs; 0 when the tail sees no downwash.
pub fn m_wdot_paper(spec: &StudySpec, trim: &TrimStageOutput, runs: &[PerturbStageOutput]) -> f64 {
    let ac = aircraft_params(spec);
    if ac.tail_downwash_factor == 0.0 {
        return 0.0;
    }
    let rp = rotor_params(spec);
    let w_runs: Vec<_> = runs
        .iter()
        .filter(|r| r.perturbation.variable == PerturbedVariable::W)
        .map(|r| (r.perturbation.step, r.inflow))
        .collect();
    let [(w1, l1), (w2, l2)] = w_runs[..] else {
        return 0.0;
    };
    let d_inflow_dw = (l1 - l2) / (w1 - w2);
    let body = BodyMotion::level(trim.advance_ratio, trim.state.pitch_attitude);
    airframe::downwash_lag_m_wdot(&ac, &rp, &body, trim.state.inflow, d_inflow_dw) / rp.solidity
}

/// The trim as the diagnostics show it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrimSummary {
    /// θ₀, θ_1c, θ_1s and the fuselage attitude θ_F (deg).
    pub theta_0_deg: f64,
    pub theta_1c_deg: f64,
    pub theta_1s_deg: f64,
    pub pitch_attitude_deg: f64,
    /// λ_i and λ = λ_i + V_hub,z.
    pub induced_inflow: f64,
    pub total_inflow: f64,
    /// C_T and the unbalanced side force (ρA(ΩR)²).
    pub thrust_coefficient: f64,
    pub side_force: f64,
    /// Newton iterations and max-norm residual.
    pub iterations: usize,
    pub residual_norm: f64,
    /// The full state, blade harmonics included.
    pub state: TrimState,
}

/// The root loads of Eqs. 6-7.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RootLoadConstraints {
    /// Peak-to-peak root loads of the design (m0Ω²R³).
    pub design: PeakToPeak,
    /// Those of the baseline design, and its trim.
    pub baseline: BaselineLoads,
    /// ΔM_y, ΔM_x of the study.
    pub delta_m_y: f64,
    pub delta_m_x: f64,
    /// M_yR/M_yRB and M_xR/M_xRB.
    pub flap_bending_ratio: f64,
    pub torsion_ratio: f64,
}

/// One perturbation run as the diagnostics show it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PerturbationSummary {
    pub perturbation: Perturbation,
    /// X, Z, M (paper units).
    pub loads: ForceMomentSet,
    pub inflow: f64,
    pub iterations: usize,
    pub residual_norm: f64,
}

/// Everything an engineer needs to understand one evaluation: the `diagnostics`
/// of the built-in analysis's `Evaluation`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Diagnostics {
    /// The design's variable values.
    pub values: DesignValues,
    pub advance_ratio: f64,
    pub trim: TrimSummary,
    /// Rotating natural frequencies of the basis modes.
    pub modes: Vec<ModeFrequency>,
    /// Characteristic exponents (per mode and all 2N).
    pub stability: StabilityReport,
    /// Derivatives (SI and paper units), [F], [G], eigenvalues, phugoid and
    /// short-period pairs, T_F both ways, n̈ at the limit.
    pub flight: FlightEvaluation,
    pub root_loads: RootLoadConstraints,
    /// The ten runs in job order.
    pub perturbations: Vec<PerturbationSummary>,
    /// T_F by the constraint's method (s) and T_F − limit (s).
    pub t_f_s: f64,
    pub t_f_minus_limit_s: f64,
    /// The constraint's T_F method found no inflexion within the horizon (T_F is
    /// the no-inflexion value): what triggers the optimizer's restoration phase.
    pub needs_restoration: bool,
}

impl Diagnostics {
    /// The diagnostics of a built-in `Evaluation`.
    pub fn of(evaluation: &Evaluation) -> Result<Self, RecipeError> {
        super::from_json("evaluation diagnostics", &evaluation.diagnostics)
    }
}

/// Whether a built-in evaluation needs the restoration phase (no inflexion of the
/// load factor); None if its diagnostics do not say.
pub fn needs_restoration(evaluation: &Evaluation) -> Option<bool> {
    evaluation.diagnostics.get("needs_restoration")?.as_bool()
}

fn bad(reason: String) -> RecipeError {
    RecipeError::BadInput {
        stage: Stage::Assemble,
        reason,
    }
}

fn check_runs(runs: &[PerturbStageOutput]) -> Result<(), RecipeError> {
    if runs.len() != PERTURBATIONS as usize {
        return Err(bad(format!(
            "{} perturbation outputs, need {PERTURBATIONS}",
            runs.len()
        )));
    }
    for (i, r) in runs.iter().enumerate() {
        if r.index as usize != i {
            return Err(bad(format!(
                "perturbation output {i} is of job {}; pass them in job order",
                r.index
            )));
        }
    }
    Ok(())
}

fn ratio(design: f64, baseline: f64, name: &str) -> Result<f64, RecipeError> {
    if !(baseline > 0.0 && baseline.is_finite()) {
        return Err(bad(format!(
            "baseline peak-to-peak {name} is {baseline}; the load constraint needs a positive one"
        )));
    }
    Ok(design / baseline)
}

/// Assembles the evaluation from the trim output, the stability output and the
/// ten perturbation outputs (in job order), all of the same design.
pub fn assemble_stage(
    spec: &StudySpec,
    trim: &TrimStageOutput,
    stability: &StabilityStageOutput,
    runs: &[PerturbStageOutput],
) -> Result<Evaluation, RecipeError> {
    check_runs(runs)?;
    if stability.values != trim.values {
        return Err(bad(
            "the stability output is of another design than the trim's".into(),
        ));
    }
    let scales = reference_scales(spec);
    let settings = flight_settings(spec);
    let flight_trim = FlightTrim {
        condition: TrimCondition {
            flight_speed_m_s: trim.advance_ratio * spec.aircraft.tip_speed_m_s,
            pitch_attitude_rad: trim.state.pitch_attitude,
        },
        scales,
        weight_coefficient: spec.aircraft.weight_coefficient,
    };
    let flight_runs: Vec<_> = runs.iter().map(PerturbStageOutput::run).collect();
    let m_wdot = m_wdot_paper(spec, trim, runs);
    let flight = assemble_from_runs(&flight_runs, m_wdot, &flight_trim, &settings)?;

    let c = &spec.constraints;
    let base = &trim.baseline_loads.peak_to_peak;
    let loads = RootLoadConstraints {
        design: trim.root_loads,
        baseline: trim.baseline_loads.clone(),
        delta_m_y: c.delta_m_y,
        delta_m_x: c.delta_m_x,
        flap_bending_ratio: ratio(trim.root_loads.flap_bending, base.flap_bending, "M_yR")?,
        torsion_ratio: ratio(trim.root_loads.torsion, base.torsion, "M_xR")?,
    };
    let chosen = match settings.constraint_method {
        TfMethod::ClosedForm => flight.closed_form.inflexion,
        TfMethod::FullResponse => flight.full_response,
    };
    let needs_restoration = !matches!(
        chosen.first_zero_crossing_s,
        Some(t) if t <= settings.inflexion_horizon_s
    );

    let zeta = stability.stability.constraints();
    let mut constraints = Vec::new();
    for name in spec.behaviour_constraint_names() {
        let value = match name.as_str() {
            "root_flap_bending" => loads.flap_bending_ratio / (1.0 + c.delta_m_y) - 1.0,
            "root_torsion" => loads.torsion_ratio / (1.0 + c.delta_m_x) - 1.0,
            "t_f" => flight.t_f_s / settings.t_f_limit_s - 1.0,
            z => {
                let k = z
                    .strip_prefix("zeta_")
                    .and_then(|k| k.parse::<usize>().ok())
                    .filter(|&k| (1..=zeta.len()).contains(&k))
                    .ok_or_else(|| {
                        bad(format!(
                            "constraint {z:?}: the stability report has {} modes",
                            zeta.len()
                        ))
                    })?;
                zeta[k - 1]
            }
        };
        constraints.push(ConstraintValue { name, value });
    }

    let s = &trim.state;
    let diagnostics = Diagnostics {
        values: trim.values.clone(),
        advance_ratio: trim.advance_ratio,
        trim: TrimSummary {
            theta_0_deg: s.controls.theta_0.to_degrees(),
            theta_1c_deg: s.controls.theta_1c.to_degrees(),
            theta_1s_deg: s.controls.theta_1s.to_degrees(),
            pitch_attitude_deg: s.pitch_attitude.to_degrees(),
            induced_inflow: s.inflow,
            total_inflow: trim.total_inflow,
            thrust_coefficient: trim.thrust_coefficient,
            side_force: trim.side_force,
            iterations: trim.iterations,
            residual_norm: trim.residual_norm,
            state: s.clone(),
        },
        modes: trim.modes.clone(),
        stability: stability.stability.clone(),
        t_f_s: flight.t_f_s,
        t_f_minus_limit_s: flight.cyclic_response_constraint_s,
        needs_restoration,
        root_loads: loads,
        perturbations: runs
            .iter()
            .map(|r| PerturbationSummary {
                perturbation: r.perturbation,
                loads: r.loads,
                inflow: r.inflow,
                iterations: r.iterations,
                residual_norm: r.residual_norm,
            })
            .collect(),
        flight,
    };
    Ok(Evaluation::new(
        diagnostics.flight.phugoid_real_part_per_s,
        constraints,
        Some(diagnostics.flight.n_ddot_at_limit_per_s2),
        super::to_json("evaluation diagnostics", &diagnostics)?,
        spec.optimizer.feasibility_tolerance,
    ))
}
