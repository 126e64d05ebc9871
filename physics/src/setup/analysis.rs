//! The study's settings of the analyses after the trim: Floquet stability, the
//! finite-difference steps of the derivatives, the flight-mechanics assembly and
//! the dimensional scales.

use rotor_api::StudySpec;
use rotor_api::study::TfMethod as StudyTfMethod;

use crate::flight::{
    FlightSettings, PerturbationSteps, ReferenceScales, ShortPeriodRoots, TfMethod,
};
use crate::stability::StabilityOptions;

/// Ω = ΩR/R (rad/s).
pub fn rotor_speed(spec: &StudySpec) -> f64 {
    spec.aircraft.tip_speed_m_s / spec.aircraft.radius_m
}

/// Floquet options: the stability module's defaults (its convergence study) with
/// the study's `numerics.floquet_steps_per_rev` as the Magnus steps per rev.
pub fn stability_options(spec: &StudySpec) -> StabilityOptions {
    StabilityOptions {
        steps_per_rev: spec.numerics.floquet_steps_per_rev as usize,
        ..StabilityOptions::default()
    }
}

/// Half-steps ±Δ of the central differences (paper units: u, w by ΩR, q by Ω,
/// angles in rad), from `numerics.finite_difference`.
pub fn perturbation_steps(spec: &StudySpec) -> PerturbationSteps {
    let f = &spec.numerics.finite_difference;
    PerturbationSteps {
        u: f.u,
        w: f.w,
        q: f.q,
        theta_1s: f.theta_1s,
        theta_0: f.theta_0,
    }
}

/// Flight-mechanics settings from the study's constraints (Eq. 8): T_F limit,
/// no-inflexion value and method; the search horizon and the closed form's roots
/// at the flight module's defaults (10 s; the four-state short-period pair).
pub fn flight_settings(spec: &StudySpec) -> FlightSettings {
    let c = &spec.constraints;
    FlightSettings {
        t_f_limit_s: c.t_f_limit_s,
        no_inflexion_t_f_s: c.t_f_no_inflexion_s,
        constraint_method: match c.t_f_method {
            StudyTfMethod::ShortPeriod => TfMethod::ClosedForm,
            StudyTfMethod::FourState => TfMethod::FullResponse,
        },
        closed_form_roots: ShortPeriodRoots::FullModel,
        ..FlightSettings::default()
    }
}

/// R, ΩR, ρ, σ, and the mass and pitch inertia the study's C_W and i_y imply:
/// m = C_W ρ πR² (ΩR)²/g, I_y = i_y m R² (paper Eq. 12).
pub fn reference_scales(spec: &StudySpec) -> ReferenceScales {
    let a = &spec.aircraft;
    ReferenceScales::from_coefficients(
        a.radius_m,
        a.tip_speed_m_s,
        a.air_density_kg_m3,
        spec.rotor.solidity_ratio(),
        a.weight_coefficient,
        a.pitch_inertia,
    )
}
