//! The rotor model, aircraft and numerics of a study and one design.

use rotor_api::StudySpec;

use super::blade::modes_options;
use super::{DesignValues, DesignedBlade, SetupError, designed_blade};
use crate::rotor::{AircraftParams, FuselagePolynomials, Numerics, RotorModel, RotorParams};

/// Everything the rotor analyses need for one design.
#[derive(Debug, Clone)]
pub struct RotorSetup {
    /// The blade (baseline and designed sections, tuning).
    pub blade: DesignedBlade,
    /// The designed blade's modal model, sampled at the quadrature points.
    pub model: RotorModel,
    /// Flight condition and airframe.
    pub aircraft: AircraftParams,
    /// Harmonic balance and trim settings.
    pub numerics: Numerics,
}

/// Rotor parameters of the study (σ, γ, a, c_d0, C_m,θ̇; angle of attack at ¾ chord).
pub fn rotor_params(spec: &StudySpec) -> RotorParams {
    RotorParams {
        blade_count: spec.rotor.blades,
        solidity: spec.rotor.solidity_ratio(),
        lock_number: spec.rotor.lock_number,
        lift_slope: spec.rotor.lift_slope,
        profile_drag: spec.rotor.profile_drag,
        pitch_rate_moment: spec.rotor.pitch_rate_moment,
        section_moment: spec.rotor.section_pitching_moment,
        ..RotorParams::baseline()
    }
}

/// Aircraft parameters of the study. The study's tail `area_ratio` is read as
/// S_t a_t/(σ a A) (`docs/physics.md` §12: our reading of the paper's "area
/// 0.05σa"), so the tail's own lift slope a_t is inside it; a tail given by `area`
/// (S_t/A) uses `tail.lift_slope`.
///
/// A study with `[[conditions]]` is analysed one condition at a time
/// (`StudySpec::at_condition`); [`rotor_setup`] refuses it, and here its μ is NaN.
pub fn aircraft_params(spec: &StudySpec) -> AircraftParams {
    let a = &spec.aircraft;
    let poly =
        |c: &[f64]| -> [f64; 6] { std::array::from_fn(|k| c.get(k).copied().unwrap_or(0.0)) };
    let fuselage = a
        .fuselage
        .as_ref()
        .map_or_else(FuselagePolynomials::default, |f| FuselagePolynomials {
            lift: poly(&f.lift),
            drag: poly(&f.drag),
            pitch_moment: poly(&f.pitch_moment),
        });
    AircraftParams {
        advance_ratio: spec.flight.as_ref().map_or(f64::NAN, |f| f.advance_ratio),
        weight_coefficient: a.weight_coefficient,
        cg_ahead_of_mast: a.cg_ahead_of_mast,
        cg_below_hub: a.cg_below_hub,
        flat_plate_ratio: a.fuselage_flat_plate,
        tail_volume: a
            .tail
            .lift_capability(spec.rotor.solidity_ratio(), spec.rotor.lift_slope),
        tail_arm: a.tail.arm,
        tail_incidence: a.tail.setting_angle_deg.to_radians(),
        tail_height: a.tail.height,
        tail_downwash_factor: a.tail.downwash_factor,
        fuselage,
    }
}

/// Harmonic-balance and trim numerics of the study.
pub fn numerics(spec: &StudySpec) -> Numerics {
    let n = &spec.numerics;
    Numerics {
        harmonics: n.harmonics as usize,
        azimuth_points: n.azimuth_points as usize,
        tolerance: n.trim_tolerance,
        max_iterations: n.trim_max_iterations as usize,
        ..Numerics::default()
    }
}

/// The rotor model of the study's design `values`.
pub fn rotor_setup(spec: &StudySpec, values: &DesignValues) -> Result<RotorSetup, SetupError> {
    if spec.flight.is_none() {
        return Err(SetupError::SeveralConditions {
            names: spec
                .conditions
                .iter()
                .map(|c| c.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        });
    }
    let blade = designed_blade(spec, values)?;
    let numerics = numerics(spec);
    let model = RotorModel::from_properties(
        blade.designed.clone(),
        rotor_params(spec),
        &modes_options(spec),
        numerics.gauss_per_element,
    )?;
    Ok(RotorSetup {
        blade,
        model,
        aircraft: aircraft_params(spec),
        numerics,
    })
}
