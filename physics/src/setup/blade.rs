//! The designed blade: the study's baseline sections (tuned to target frequencies
//! at zero offsets when the study asks for it), with the design variables applied.
//!
//! Rules (documented in the study spec): `gj_scale` multiplies the baseline GJ
//! everywhere; `x_i`, `x_a` replace the offsets (chords) everywhere; `gj_scale_at`
//! and `x_i_at` define piecewise-linear spanwise distributions through their
//! stations (which include 0 and 1). With a non-uniform baseline, the product of
//! the baseline GJ and a spanwise scale is sampled at the union of both station
//! sets and interpolated linearly between them.

use rotor_api::StudySpec;
use rotor_api::study::{SectionProperties, VariableTarget};

use super::{DesignValues, SetupError};
use crate::blade::{
    BladeProperties, FrequencyTargets, ModesOptions, Section, TunedBlade, TuningOptions,
    tune_stiffness,
};

/// A blade ready for the structural model.
#[derive(Debug, Clone)]
pub struct DesignedBlade {
    /// The baseline blade (after tuning, if any), offsets as the study gives them.
    pub baseline: BladeProperties,
    /// The baseline with this design's variables applied.
    pub designed: BladeProperties,
    /// The tuning solve, when the study gives target frequencies.
    pub tuning: Option<TunedBlade>,
}

/// Modal options from the study's numerics.
pub fn modes_options(spec: &StudySpec) -> ModesOptions {
    ModesOptions {
        n_elements: spec.numerics.elements as usize,
        n_modes: spec.numerics.modes as usize,
        rotation: 1.0,
    }
}

/// The baseline blade of the study, then the design `values` applied.
pub fn designed_blade(
    spec: &StudySpec,
    values: &DesignValues,
) -> Result<DesignedBlade, SetupError> {
    let c = spec.rotor.chord_ratio();
    let (baseline, tuning) = match &spec.rotor.sections {
        SectionProperties::Tuned(t) => {
            let start = BladeProperties::uniform(Section {
                mass: t.mass,
                // Starting stiffnesses of the right order; the tuning scales them.
                ei_flap: 0.01 * t.mass,
                ei_lag: 0.02 * t.mass,
                gj: 0.001 * t.mass,
                x_i: t.x_i * c,
                x_a: t.x_a * c,
                k_m1: t.k_m1 * c,
                k_m2: t.k_m2 * c,
            });
            let targets = FrequencyTargets {
                flap: t.flap_frequency,
                lag: t.lag_frequency,
                torsion: t.torsion_frequency,
            };
            let tuned = tune_stiffness(
                &start,
                &targets,
                &modes_options(spec),
                &TuningOptions::default(),
            )?;
            (tuned.properties.clone(), Some(tuned))
        }
        SectionProperties::Distribution(d) => {
            let sections = (0..d.stations.len())
                .map(|j| Section {
                    mass: d.mass[j],
                    ei_flap: d.ei_flap[j],
                    ei_lag: d.ei_lag[j],
                    gj: d.gj[j],
                    x_i: d.x_i[j] * c,
                    x_a: d.x_a[j] * c,
                    k_m1: d.k_m1[j] * c,
                    k_m2: d.k_m2[j] * c,
                })
                .collect();
            (
                BladeProperties {
                    stations: d.stations.clone(),
                    sections,
                },
                None,
            )
        }
    };
    let designed = apply_variables(spec, &baseline, values, c);
    Ok(DesignedBlade {
        baseline,
        designed,
        tuning,
    })
}

/// Points (station, value) of one spanwise variable family, sorted by station.
fn spanwise(spec: &StudySpec, values: &DesignValues, target: VariableTarget) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = spec
        .design_variables
        .iter()
        .filter(|v| v.target == target)
        .filter_map(|v| Some((v.station?, *values.get(&v.name)?)))
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts
}

/// Piecewise-linear interpolation through sorted points, clamped at the ends.
fn interpolate(pts: &[(f64, f64)], r: f64) -> f64 {
    let j = pts.partition_point(|p| p.0 <= r);
    if j == 0 {
        return pts[0].1;
    }
    if j == pts.len() {
        return pts[pts.len() - 1].1;
    }
    let (r0, v0) = pts[j - 1];
    let (r1, v1) = pts[j];
    v0 + (r - r0) / (r1 - r0) * (v1 - v0)
}

fn apply_variables(
    spec: &StudySpec,
    baseline: &BladeProperties,
    values: &DesignValues,
    chord: f64,
) -> BladeProperties {
    let gj_at = spanwise(spec, values, VariableTarget::GjScaleAt);
    let xi_at = spanwise(spec, values, VariableTarget::XIAt);
    let mut stations = baseline.stations.clone();
    stations.extend(gj_at.iter().chain(&xi_at).map(|p| p.0));
    stations.sort_by(f64::total_cmp);
    stations.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    let mut sections: Vec<Section> = stations.iter().map(|&r| baseline.at(r)).collect();
    for (sec, &r) in sections.iter_mut().zip(&stations) {
        if !gj_at.is_empty() {
            sec.gj *= interpolate(&gj_at, r);
        }
        if !xi_at.is_empty() {
            sec.x_i = interpolate(&xi_at, r) * chord;
        }
    }
    for var in &spec.design_variables {
        let Some(&v) = values.get(&var.name) else {
            continue;
        };
        for sec in &mut sections {
            match var.target {
                VariableTarget::GjScale => sec.gj *= v,
                VariableTarget::XI => sec.x_i = v * chord,
                VariableTarget::XA => sec.x_a = v * chord,
                VariableTarget::GjScaleAt | VariableTarget::XIAt | VariableTarget::External => {}
            }
        }
    }
    BladeProperties { stations, sections }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setup::design_values;
    use std::collections::BTreeMap;

    fn study(name: &str) -> StudySpec {
        let path = format!("{}/../studies/{name}", env!("CARGO_MANIFEST_DIR"));
        StudySpec::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap()
    }

    #[test]
    fn uniform_variables_scale_gj_and_set_offsets_in_chords() {
        let spec = study("case1-soft-inplane.toml");
        let c = spec.rotor.chord_ratio();
        let over = BTreeMap::from([
            ("gj".to_string(), 0.8),
            ("x_i".to_string(), 0.03),
            ("x_a".to_string(), -0.02),
        ]);
        let values = design_values(&spec, &over).unwrap();
        let b = designed_blade(&spec, &values).unwrap();
        for r in [0.0, 0.37, 1.0] {
            let (base, des) = (b.baseline.at(r), b.designed.at(r));
            assert!((des.gj - 0.8 * base.gj).abs() < 1e-15);
            assert!((des.x_i - 0.03 * c).abs() < 1e-15);
            assert!((des.x_a + 0.02 * c).abs() < 1e-15);
            assert_eq!(des.ei_flap, base.ei_flap);
        }
    }

    #[test]
    fn spanwise_variables_are_piecewise_linear_through_their_stations() {
        let spec = study("case3-starting-set.toml");
        let c = spec.rotor.chord_ratio();
        let mut over = BTreeMap::new();
        for v in &spec.design_variables {
            let value = match (v.target, v.station) {
                (VariableTarget::GjScaleAt, Some(s)) => 1.0 - 0.4 * s,
                (VariableTarget::XIAt, Some(s)) => 0.01 + 0.02 * s,
                _ => continue,
            };
            over.insert(v.name.clone(), value.clamp(v.bounds.lower, v.bounds.upper));
        }
        let values = design_values(&spec, &over).unwrap();
        let b = designed_blade(&spec, &values).unwrap();
        // Both families are linear in r here, so every station and every point in
        // between must follow the straight lines exactly.
        for r in [0.0, 0.1, 0.5, 0.6, 0.75, 0.9, 1.0] {
            let (base, des) = (b.baseline.at(r), b.designed.at(r));
            assert!((des.gj - (1.0 - 0.4 * r) * base.gj).abs() < 1e-14 * base.gj.max(1.0));
            assert!((des.x_i - (0.01 + 0.02 * r) * c).abs() < 1e-15);
        }
    }

    #[test]
    fn unknown_or_out_of_bounds_overrides_are_errors() {
        let spec = study("case1-soft-inplane.toml");
        let bad = BTreeMap::from([("gjj".to_string(), 1.0)]);
        assert!(matches!(
            design_values(&spec, &bad),
            Err(SetupError::UnknownVariable { .. })
        ));
        let out = BTreeMap::from([("gj".to_string(), 99.0)]);
        assert!(matches!(
            design_values(&spec, &out),
            Err(SetupError::OutOfBounds { .. })
        ));
    }
}
