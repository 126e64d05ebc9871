//! The modes report: what `rotor-worker modes` prints (table) or emits (JSON).

use super::basis::ModeKind;
use super::error::BladeError;
use super::modes::{EnergyShares, ModesOptions, RotatingModes, rotating_modes};
use super::section::BladeProperties;
use super::tuning::{FrequencyTargets, TunedBlade, TuningOptions, tune_stiffness};
use serde::{Deserialize, Serialize};
use std::fmt::{self, Write as _};

/// One mode of the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeReport {
    /// ω/Ω (per rev).
    pub frequency_per_rev: f64,
    /// ω/(2π) in Hz at the rotor speed of the report.
    pub frequency_hz: f64,
    /// Dominant motion: `flap`, `lag` or `torsion`.
    pub kind: ModeKind,
    /// 1 for the first mode of its kind, 2 for the second, ...
    pub ordinal: u32,
    /// Kinetic-energy shares (see [`EnergyShares`]).
    pub energy: EnergyShares,
}

/// Stiffness and inertia distributions the modes were computed with, at the
/// property stations (nondimensional: stiffness by m0 Ω² R⁴, lengths by R).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Distributions {
    /// r/R of each station.
    pub stations: Vec<f64>,
    /// EI_flap/(m0 Ω² R⁴).
    pub ei_flap: Vec<f64>,
    /// EI_lag/(m0 Ω² R⁴).
    pub ei_lag: Vec<f64>,
    /// GJ/(m0 Ω² R⁴).
    pub gj: Vec<f64>,
    /// m/m0.
    pub mass: Vec<f64>,
    /// x_I/R.
    pub x_i: Vec<f64>,
}

/// How the stiffnesses were found, when tuned.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TuningSummary {
    pub scale_ei_flap: f64,
    pub scale_ei_lag: f64,
    pub scale_gj: f64,
    pub iterations: usize,
    /// max |ω − target|, per rev.
    pub residual: f64,
}

/// The report of one `modes` run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModesReport {
    /// Rotor speed Ω (rad/s) used for the Hz column.
    pub rotor_speed_rad_s: f64,
    /// Number of beam elements.
    pub n_elements: usize,
    /// Rotation factor Ω/Ω_ref of the solve (1 = rotating).
    pub rotation: f64,
    /// Kept modes, by increasing frequency.
    pub modes: Vec<ModeReport>,
    /// Property distributions used.
    pub distributions: Distributions,
    /// Present when the stiffnesses came from frequency targets.
    pub tuning: Option<TuningSummary>,
}

impl ModesReport {
    /// Builds the report of `modes` computed for `props`, with Hz at rotor speed
    /// Ω = `rotor_speed_rad_s` (rad/s).
    pub fn new(modes: &RotatingModes, props: &BladeProperties, rotor_speed_rad_s: f64) -> Self {
        let b = &modes.basis;
        let hz = rotor_speed_rad_s / (2.0 * std::f64::consts::PI);
        let col = |f: fn(&super::section::Section) -> f64| props.sections.iter().map(f).collect();
        Self {
            rotor_speed_rad_s,
            n_elements: modes.options.n_elements,
            rotation: modes.options.rotation,
            modes: (0..b.n_modes())
                .map(|k| ModeReport {
                    frequency_per_rev: b.frequency_per_rev[k],
                    frequency_hz: b.frequency_per_rev[k] * hz,
                    kind: b.labels[k].0,
                    ordinal: b.labels[k].1,
                    energy: modes.energy[k],
                })
                .collect(),
            distributions: Distributions {
                stations: props.stations.clone(),
                ei_flap: col(|s| s.ei_flap),
                ei_lag: col(|s| s.ei_lag),
                gj: col(|s| s.gj),
                mass: col(|s| s.mass),
                x_i: col(|s| s.x_i),
            },
            tuning: None,
        }
    }

    /// Attaches the tuning result that produced the stiffnesses.
    pub fn with_tuning(mut self, tuned: &TunedBlade) -> Self {
        self.tuning = Some(TuningSummary {
            scale_ei_flap: tuned.scale_ei_flap,
            scale_ei_lag: tuned.scale_ei_lag,
            scale_gj: tuned.scale_gj,
            iterations: tuned.iterations,
            residual: tuned.residual,
        });
        self
    }

    /// Plain-text table: modes, then the distributions.
    pub fn table(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "Coupled rotating modes ({} elements, Ω = {:.3} rad/s, rotation {})",
            self.n_elements, self.rotor_speed_rad_s, self.rotation
        );
        let _ = writeln!(
            out,
            "{:>4}  {:>10}  {:>9}  {:<11}  {:>6}  {:>6}  {:>7}",
            "mode", "ω/Ω", "Hz", "label", "flap", "lag", "torsion"
        );
        for (k, m) in self.modes.iter().enumerate() {
            let label = format!("{} {}", ordinal_word(m.ordinal), kind_word(m.kind));
            let _ = writeln!(
                out,
                "{:>4}  {:>10.5}  {:>9.3}  {:<11}  {:>6.3}  {:>6.3}  {:>7.3}",
                k + 1,
                m.frequency_per_rev,
                m.frequency_hz,
                label,
                m.energy.flap,
                m.energy.lag,
                m.energy.torsion
            );
        }
        let d = &self.distributions;
        let _ = writeln!(out, "\nDistributions (stiffness / m0 Ω² R⁴, lengths / R)");
        let _ = writeln!(
            out,
            "{:>6}  {:>12}  {:>12}  {:>12}  {:>8}  {:>9}",
            "r/R", "EI_flap", "EI_lag", "GJ", "m/m0", "x_I/R"
        );
        for j in 0..d.stations.len() {
            let _ = writeln!(
                out,
                "{:>6.3}  {:>12.6e}  {:>12.6e}  {:>12.6e}  {:>8.4}  {:>9.5}",
                d.stations[j], d.ei_flap[j], d.ei_lag[j], d.gj[j], d.mass[j], d.x_i[j]
            );
        }
        if let Some(t) = &self.tuning {
            let _ = writeln!(
                out,
                "\nTuned: EI_flap ×{:.6}, EI_lag ×{:.6}, GJ ×{:.6} ({} iterations, residual {:.1e}/rev)",
                t.scale_ei_flap, t.scale_ei_lag, t.scale_gj, t.iterations, t.residual
            );
        }
        out
    }
}

/// Result of [`run_modes`].
#[derive(Debug, Clone, PartialEq)]
pub struct ModesRun {
    /// The properties the modes were computed with (tuned, when targets were given).
    pub properties: BladeProperties,
    /// The modes and modal basis.
    pub modes: RotatingModes,
    /// The report (table via `Display`, JSON via serde).
    pub report: ModesReport,
}

/// Everything `rotor-worker modes` does: tune the stiffnesses when `targets` are
/// given (default tuning options), solve the modes, build the report with Hz at
/// rotor speed Ω = `rotor_speed_rad_s` (rad/s).
pub fn run_modes(
    props: &BladeProperties,
    targets: Option<&FrequencyTargets>,
    options: &ModesOptions,
    rotor_speed_rad_s: f64,
) -> Result<ModesRun, BladeError> {
    let tuned = targets
        .map(|t| tune_stiffness(props, t, options, &TuningOptions::default()))
        .transpose()?;
    let properties = tuned
        .as_ref()
        .map_or_else(|| props.clone(), |t| t.properties.clone());
    let modes = rotating_modes(&properties, options)?;
    let mut report = ModesReport::new(&modes, &properties, rotor_speed_rad_s);
    if let Some(t) = &tuned {
        report = report.with_tuning(t);
    }
    Ok(ModesRun {
        properties,
        modes,
        report,
    })
}

impl fmt::Display for ModesReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.table())
    }
}

fn kind_word(k: ModeKind) -> &'static str {
    match k {
        ModeKind::Flap => "flap",
        ModeKind::Lag => "lag",
        ModeKind::Torsion => "torsion",
    }
}

fn ordinal_word(n: u32) -> String {
    let suffix = match (n % 10, n % 100) {
        (1, r) if r != 11 => "st",
        (2, r) if r != 12 => "nd",
        (3, r) if r != 13 => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::blade::{ModesOptions, rotating_modes};
    use crate::fixtures::{CHORD, SOFT_LAG, tuned_baseline};

    #[test]
    fn ordinals_read_as_english() {
        let w: Vec<String> = [1, 2, 3, 4, 11, 12, 13, 21, 22]
            .into_iter()
            .map(ordinal_word)
            .collect();
        assert_eq!(
            w,
            [
                "1st", "2nd", "3rd", "4th", "11th", "12th", "13th", "21st", "22nd"
            ]
        );
    }

    #[test]
    fn report_json_has_the_promised_fields_and_hz_matches_per_rev() {
        let opts = ModesOptions::default();
        let tuned = tuned_baseline(CHORD, SOFT_LAG, &opts);
        let modes = rotating_modes(&tuned.properties, &opts).unwrap();
        let omega = 218.0 / 4.91;
        let report = ModesReport::new(&modes, &tuned.properties, omega).with_tuning(&tuned);
        let json: serde_json::Value = serde_json::to_value(&report).unwrap();
        let m = &json["modes"];
        assert_eq!(m.as_array().unwrap().len(), 6);
        assert_eq!(m[0]["kind"], "lag");
        assert_eq!(m[0]["ordinal"], 1);
        assert_eq!(m[1]["kind"], "flap");
        let f = m[1]["frequency_per_rev"].as_f64().unwrap();
        assert!((f - 1.12).abs() < 1e-6);
        let hz = m[1]["frequency_hz"].as_f64().unwrap();
        assert!((hz - f * omega / (2.0 * std::f64::consts::PI)).abs() < 1e-12);
        assert!(json["distributions"]["gj"][0].as_f64().unwrap() > 0.0);
        let back: ModesReport = serde_json::from_value(json).unwrap();
        assert_eq!(back, report);
        let table = report.table();
        assert!(
            table.contains("1st lag") && table.contains("1st torsion"),
            "{table}"
        );
    }
}
