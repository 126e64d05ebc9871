//! `assemble`: derivatives and trim to the flight-mechanics part of one design
//! evaluation — eigen pairs, objective ζ_P, T_F both ways, n̈ at the limit, and the
//! cyclic-response constraint T_F − limit (paper Eq. 8).

use nalgebra::Complex;
use serde::{Deserialize, Serialize};

use super::cyclic_response::{
    ClosedFormResponse, FullStepResponse, InflexionResult, ShortPeriodModel,
};
use super::derivatives::{
    LongitudinalDerivatives, PaperDerivatives, ReferenceScales, finite, positive,
};
use super::error::FlightError;
use super::finite_differences::PerturbationRun;
use super::longitudinal::{LongitudinalModel, TrimCondition};
use super::modes::{LongitudinalModes, Root, eigenvalues, identify_modes};

/// Which T_F the constraint uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TfMethod {
    /// Eqs. (9)-(12), the paper's constraint.
    ClosedForm,
    /// The four-state step response.
    FullResponse,
}

/// Where the closed form takes its short-period roots λ1, λ2 from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShortPeriodRoots {
    /// The short-period pair identified in the four-state `[F]` (the paper's reading:
    /// "λ1 and λ2 are the eigenvalues corresponding to the short period mode").
    FullModel,
    /// The roots of the two-state model Eq. (9) solves exactly
    /// ([`ShortPeriodModel`]); Eq. (9) is then self-consistent.
    TwoStateModel,
}

/// Settings of the flight-mechanics assembly.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FlightSettings {
    /// T_F limit of Eq. (8) (s); also the time n̈ is reported at. Paper: 2 s.
    pub t_f_limit_s: f64,
    /// T_F assigned when n̈ has no zero crossing (s). Paper: 5 s.
    pub no_inflexion_t_f_s: f64,
    /// Crossings later than this count as none (s), for both methods.
    pub inflexion_horizon_s: f64,
    /// Which T_F enters the constraint.
    pub constraint_method: TfMethod,
    /// Source of λ1, λ2 for the closed form.
    pub closed_form_roots: ShortPeriodRoots,
}

impl Default for FlightSettings {
    fn default() -> Self {
        FlightSettings {
            t_f_limit_s: 2.0,
            no_inflexion_t_f_s: 5.0,
            inflexion_horizon_s: 10.0,
            constraint_method: TfMethod::ClosedForm,
            closed_form_roots: ShortPeriodRoots::FullModel,
        }
    }
}

/// Trim data the assembly needs besides the derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FlightTrim {
    /// Flight speed V and trim pitch attitude Θe.
    pub condition: TrimCondition,
    /// Mass, inertia and rotor reference scales.
    pub scales: ReferenceScales,
    /// Weight coefficient C_W = W/(ρA(ΩR)²) (–); must agree with the mass to 1e-3.
    pub weight_coefficient: f64,
}

/// Tolerance on C_W against m g/(ρA(ΩR)²).
pub const WEIGHT_COEFFICIENT_TOLERANCE: f64 = 1e-3;

/// The closed-form result with the numbers it was built from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClosedFormReport {
    /// λ1, λ2 used (1/s).
    pub roots: [Root; 2],
    /// Γ = −M_q (1/s); times t̂ it is the paper's −M_q/i_y.
    pub gamma_per_s: f64,
    /// k1 = −Z_θ1s/g (1/rad), equal to the paper's −Z_θ1s/(C_W/σ).
    pub k1_per_rad: f64,
    /// Result.
    pub inflexion: InflexionResult,
}

/// Flight-mechanics outcome of one design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlightEvaluation {
    /// Derivatives in SI (per unit mass / pitch inertia).
    pub derivatives: LongitudinalDerivatives,
    /// The same in the paper's units.
    pub derivatives_paper: PaperDerivatives,
    /// Trim data used.
    pub trim: FlightTrim,
    /// Settings used.
    pub settings: FlightSettings,
    /// `[F]`, rows u̇, ẇ, θ̇, q̇ (SI).
    pub system_matrix: [[f64; 4]; 4],
    /// `[G]`, rows as `[F]`, columns θ1s, θ0 (SI).
    pub control_matrix: [[f64; 2]; 4],
    /// The four eigenvalues of `[F]` (1/s).
    pub eigenvalues: [Root; 4],
    /// Phugoid and short-period pairs.
    pub modes: LongitudinalModes,
    /// Objective: ζ_P, real part of the phugoid pair (1/s).
    pub phugoid_real_part_per_s: f64,
    /// T_F by Eqs. (9)-(12).
    pub closed_form: ClosedFormReport,
    /// T_F by the four-state step response.
    pub full_response: InflexionResult,
    /// T_F the constraint uses (s).
    pub t_f_s: f64,
    /// Constraint of Eq. (8), T_F − limit (s), feasible when ≤ 0.
    pub cyclic_response_constraint_s: f64,
    /// n̈ at the limit time by the constraint's method, unit pull-up step (1/s²): the
    /// restoration phase's objective.
    pub n_ddot_at_limit_per_s2: f64,
    /// Aerodynamic time t̂ = W/(gρσAΩR) (s): λ_paper = λ t̂, n̈_paper = n̈ t̂².
    pub aerodynamic_time_s: f64,
    /// i_y = I_y/(W R²/g) (–), Eq. (12).
    pub pitch_inertia_ratio: f64,
}

fn root(l: Complex<f64>) -> Root {
    Root { re: l.re, im: l.im }
}

impl FlightSettings {
    fn validate(&self) -> Result<(), FlightError> {
        positive("t_f_limit_s", self.t_f_limit_s)?;
        finite("no_inflexion_t_f_s", self.no_inflexion_t_f_s)?;
        positive("inflexion_horizon_s", self.inflexion_horizon_s)?;
        Ok(())
    }
}

/// Builds the model, identifies the modes and computes T_F both ways.
pub fn assemble(
    derivatives: &LongitudinalDerivatives,
    trim: &FlightTrim,
    settings: &FlightSettings,
) -> Result<FlightEvaluation, FlightError> {
    settings.validate()?;
    trim.scales.validate()?;
    let from_mass = trim.scales.weight_coefficient();
    positive("weight_coefficient", trim.weight_coefficient)?;
    let relative_difference = (trim.weight_coefficient - from_mass).abs() / from_mass;
    if relative_difference > WEIGHT_COEFFICIENT_TOLERANCE {
        return Err(FlightError::InconsistentWeight {
            given: trim.weight_coefficient,
            from_mass,
            relative_difference,
        });
    }
    let model = LongitudinalModel::new(derivatives, trim.condition)?;
    let all = eigenvalues(&model.f)?;
    let modes = identify_modes(&model)?;

    let lambda = match settings.closed_form_roots {
        ShortPeriodRoots::FullModel => modes.short_period.roots.map(|r| r.complex()),
        ShortPeriodRoots::TwoStateModel => {
            ShortPeriodModel::from_derivatives(derivatives, &trim.condition).eigenvalues()
        }
    };
    let closed = ClosedFormResponse::new(derivatives, lambda);
    let (limit, horizon, none) = (
        settings.t_f_limit_s,
        settings.inflexion_horizon_s,
        settings.no_inflexion_t_f_s,
    );
    let closed_inflexion = closed.inflexion(limit, horizon, none);
    let full = FullStepResponse::new(&model, derivatives).inflexion(limit, horizon, none);
    let chosen = match settings.constraint_method {
        TfMethod::ClosedForm => closed_inflexion,
        TfMethod::FullResponse => full,
    };
    let t_f_s = chosen.t_f_s;
    Ok(FlightEvaluation {
        derivatives: *derivatives,
        derivatives_paper: derivatives.to_paper(&trim.scales)?,
        trim: *trim,
        settings: *settings,
        system_matrix: std::array::from_fn(|i| std::array::from_fn(|j| model.f[(i, j)])),
        control_matrix: std::array::from_fn(|i| std::array::from_fn(|j| model.g[(i, j)])),
        eigenvalues: all.map(root),
        modes,
        phugoid_real_part_per_s: modes.phugoid_real_part(),
        closed_form: ClosedFormReport {
            roots: lambda.map(root),
            gamma_per_s: closed.gamma_per_s,
            k1_per_rad: -derivatives.z_theta_1s / super::derivatives::STANDARD_GRAVITY,
            inflexion: closed_inflexion,
        },
        full_response: full,
        t_f_s,
        cyclic_response_constraint_s: t_f_s - settings.t_f_limit_s,
        n_ddot_at_limit_per_s2: chosen.n_ddot_at_limit_per_s2,
        aerodynamic_time_s: trim.scales.aerodynamic_time_s(),
        pitch_inertia_ratio: trim.scales.pitch_inertia_ratio(),
    })
}

/// [`assemble`] straight from the ten central-difference runs (paper units) and M_ẇ
/// (paper units, from the airframe model; 0 if it has none).
pub fn assemble_from_runs(
    runs: &[PerturbationRun],
    m_wdot_paper: f64,
    trim: &FlightTrim,
    settings: &FlightSettings,
) -> Result<FlightEvaluation, FlightError> {
    let d = LongitudinalDerivatives::from_central_differences(runs, m_wdot_paper, &trim.scales)?;
    assemble(&d, trim, settings)
}
