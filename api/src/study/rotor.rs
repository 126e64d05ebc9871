//! The rotor: blade count, chord or solidity, aerodynamics and the blade sections.

use serde::{Deserialize, Serialize};

use super::check::{self, Check, join};
use crate::error::SpecError;

/// The main rotor. Hingeless, straight blade: no pretwist, precone, droop or root
/// offset (the paper's configuration).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct RotorSpec {
    /// N_b, number of blades (2 to 12).
    pub blades: u32,
    /// c/R, blade chord over radius. Give this or `solidity` (or both, consistent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chord: Option<f64>,
    /// σ = N_b c/(πR), rotor solidity. Give this or `chord` (or both, consistent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solidity: Option<f64>,
    /// γ = ρ a c R⁴ / I_b, Lock number (nondimensional, I_b = m0 R³/3).
    pub lock_number: f64,
    /// a, section lift-curve slope (1/rad). Default 2π.
    #[serde(default = "default_lift_slope")]
    pub lift_slope: f64,
    /// c_d0, section profile drag coefficient (nondimensional). Default 0.01.
    #[serde(default = "default_profile_drag")]
    pub profile_drag: f64,
    /// C_m,θ̇ = ∂c_m/∂(θ̇c/U), the section's pitch-rate moment about the aerodynamic
    /// centre (nondimensional, ≤ 0). Default −π/4, the non-circulatory part of
    /// Theodorsen's theory at low frequency; it damps the torsion modes. 0 removes it.
    #[serde(default = "default_pitch_rate_moment")]
    pub pitch_rate_moment: f64,
    /// c_m,ac, section pitching moment coefficient about the aerodynamic centre
    /// (nose up positive; default 0, a symmetric section).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub section_pitching_moment: f64,
    /// Section properties: explicit spanwise distributions, or frequencies to tune to.
    pub sections: SectionProperties,
}

fn default_lift_slope() -> f64 {
    2.0 * std::f64::consts::PI
}
fn default_profile_drag() -> f64 {
    0.01
}
fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

fn default_pitch_rate_moment() -> f64 {
    -std::f64::consts::FRAC_PI_4
}

/// How the blade's section properties are given.
///
/// In TOML: `[rotor.sections.tuned]` or `[rotor.sections.distribution]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SectionProperties {
    /// Uniform blade whose EI_flap, EI_lag and GJ the worker solves for so that, with
    /// x_I = x_A = 0, the first coupled rotating frequencies are the targets.
    Tuned(TunedSections),
    /// Explicit spanwise distributions, linearly interpolated between stations.
    Distribution(SectionDistribution),
}

/// Target frequencies (per rev, rotating, coupled, at zero offsets) and the section
/// data that the tuning does not solve for. The blade is uniform along the span.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct TunedSections {
    /// ω_F1/Ω, first flap frequency at x_I = x_A = 0 (per rev). Paper: 1.12.
    pub flap_frequency: f64,
    /// ω_L1/Ω, first lag frequency at x_I = x_A = 0 (per rev). Paper: 0.73 (soft
    /// in-plane) or 1.43 (stiff in-plane).
    pub lag_frequency: f64,
    /// ω_T1/Ω, first torsion frequency at x_I = x_A = 0 (per rev).
    pub torsion_frequency: f64,
    /// m/m0, mass per length over the reference m0 (nondimensional). Default 1.
    #[serde(default = "one")]
    pub mass: f64,
    /// x_I/c, centre of mass ahead of the elastic axis (chords). Default 0.
    #[serde(default)]
    pub x_i: f64,
    /// x_A/c, aerodynamic centre ahead of the elastic axis (chords). Default 0.
    #[serde(default)]
    pub x_a: f64,
    /// k_m1/c, mass radius of gyration about the chord line (chords). Default 0.
    #[serde(default)]
    pub k_m1: f64,
    /// k_m2/c, mass radius of gyration about the normal to the chord (chords).
    /// Default 0.25.
    #[serde(default = "default_k_m2")]
    pub k_m2: f64,
}

fn one() -> f64 {
    1.0
}
fn default_k_m2() -> f64 {
    0.25
}

/// Spanwise distributions: one value per station for each property.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct SectionDistribution {
    /// r/R, strictly increasing, first 0 and last 1.
    pub stations: Vec<f64>,
    /// EI_flap/(m0 Ω² R⁴), flapwise bending stiffness (> 0).
    pub ei_flap: Vec<f64>,
    /// EI_lag/(m0 Ω² R⁴), chordwise (lead-lag) bending stiffness (> 0).
    pub ei_lag: Vec<f64>,
    /// GJ/(m0 Ω² R⁴), torsional stiffness (> 0).
    pub gj: Vec<f64>,
    /// m/m0, mass per length (> 0).
    pub mass: Vec<f64>,
    /// x_I/c, centre of mass ahead of the elastic axis (chords, −1 to 1).
    pub x_i: Vec<f64>,
    /// x_A/c, aerodynamic centre ahead of the elastic axis (chords, −1 to 1).
    pub x_a: Vec<f64>,
    /// k_m1/c, mass radius of gyration about the chord line (chords, ≥ 0).
    pub k_m1: Vec<f64>,
    /// k_m2/c, mass radius of gyration about the normal to the chord (chords, ≥ 0).
    pub k_m2: Vec<f64>,
}

impl RotorSpec {
    /// c/R, from `chord` or from `solidity` (c/R = πσ/N_b). NaN only for a spec
    /// edited by hand to have neither (validation rejects that).
    pub fn chord_ratio(&self) -> f64 {
        match (self.chord, self.solidity) {
            (Some(c), _) => c,
            (None, Some(s)) => std::f64::consts::PI * s / f64::from(self.blades),
            (None, None) => f64::NAN,
        }
    }

    /// σ = N_b c/(πR), from `solidity` or from `chord`. NaN only for a spec edited by
    /// hand to have neither.
    pub fn solidity_ratio(&self) -> f64 {
        match (self.solidity, self.chord) {
            (Some(s), _) => s,
            (None, Some(c)) => f64::from(self.blades) * c / std::f64::consts::PI,
            (None, None) => f64::NAN,
        }
    }

    pub(crate) fn check(&self, path: &str) -> Check {
        check::count(&join(path, "blades"), self.blades, 2, 12)?;
        match (self.chord, self.solidity) {
            (None, None) => {
                return Err(SpecError::at(
                    path,
                    "give the blade chord `chord` (c/R) or the rotor `solidity` (σ)",
                ));
            }
            (Some(c), Some(s)) => {
                check::above_up_to(&join(path, "chord"), c, 0.0, 0.5)?;
                check::above_up_to(&join(path, "solidity"), s, 0.0, 0.5)?;
                let implied = f64::from(self.blades) * c / std::f64::consts::PI;
                if (implied - s).abs() > 1e-3 * s {
                    return Err(SpecError::at(
                        join(path, "solidity"),
                        format!(
                            "{s} disagrees with chord {c} and {} blades (N_b c/π = {implied:.6}); give one of them or make them agree to 0.1 %",
                            self.blades
                        ),
                    ));
                }
            }
            (Some(c), None) => check::above_up_to(&join(path, "chord"), c, 0.0, 0.5)?,
            (None, Some(s)) => check::above_up_to(&join(path, "solidity"), s, 0.0, 0.5)?,
        }
        check::above_up_to(&join(path, "lock_number"), self.lock_number, 0.0, 30.0)?;
        check::above_up_to(&join(path, "lift_slope"), self.lift_slope, 0.0, 10.0)?;
        check::within(&join(path, "profile_drag"), self.profile_drag, 0.0, 0.1)?;
        check::within(
            &join(path, "pitch_rate_moment"),
            self.pitch_rate_moment,
            -2.0,
            0.0,
        )?;
        check::within(
            &join(path, "section_pitching_moment"),
            self.section_pitching_moment,
            -0.1,
            0.1,
        )?;
        self.sections.check(&join(path, "sections"))
    }
}

impl SectionProperties {
    fn check(&self, path: &str) -> Check {
        match self {
            SectionProperties::Tuned(t) => t.check(&join(path, "tuned")),
            SectionProperties::Distribution(d) => d.check(&join(path, "distribution")),
        }
    }
}

impl TunedSections {
    fn check(&self, path: &str) -> Check {
        check::above_up_to(&join(path, "flap_frequency"), self.flap_frequency, 1.0, 3.0)
            .map_err(|e| hint(e, "a hingeless blade's first flap frequency is above 1/rev"))?;
        check::above_up_to(&join(path, "lag_frequency"), self.lag_frequency, 0.0, 5.0)?;
        check::above_up_to(
            &join(path, "torsion_frequency"),
            self.torsion_frequency,
            1.0,
            20.0,
        )?;
        check::positive(&join(path, "mass"), self.mass)?;
        check::within(&join(path, "x_i"), self.x_i, -1.0, 1.0)?;
        check::within(&join(path, "x_a"), self.x_a, -1.0, 1.0)?;
        check::within(&join(path, "k_m1"), self.k_m1, 0.0, 1.0)?;
        check::within(&join(path, "k_m2"), self.k_m2, 0.0, 1.0)
    }
}

fn hint(mut e: SpecError, why: &str) -> SpecError {
    e.message = format!("{} ({why})", e.message);
    e
}

impl SectionDistribution {
    fn check(&self, path: &str) -> Check {
        let sp = join(path, "stations");
        let n = self.stations.len();
        if n < 2 {
            return Err(SpecError::at(
                sp,
                format!("{n} stations given; at least 2 are needed (r/R = 0 and 1)"),
            ));
        }
        for (i, &r) in self.stations.iter().enumerate() {
            check::within(&check::index(&sp, i), r, 0.0, 1.0)?;
            if i > 0 && r <= self.stations[i - 1] {
                return Err(SpecError::at(
                    check::index(&sp, i),
                    format!(
                        "{r} is not above the previous station {}; stations must be strictly increasing",
                        self.stations[i - 1]
                    ),
                ));
            }
        }
        if self.stations[0] != 0.0 || self.stations[n - 1] != 1.0 {
            return Err(SpecError::at(
                sp,
                "the first station must be 0 (root) and the last 1 (tip)",
            ));
        }
        type Rule = fn(&str, f64) -> Check;
        let positive: Rule = check::positive;
        let offset: Rule = |p, v| check::within(p, v, -1.0, 1.0);
        let gyration: Rule = |p, v| check::within(p, v, 0.0, 1.0);
        let columns: [(&str, &Vec<f64>, Rule); 8] = [
            ("ei_flap", &self.ei_flap, positive),
            ("ei_lag", &self.ei_lag, positive),
            ("gj", &self.gj, positive),
            ("mass", &self.mass, positive),
            ("x_i", &self.x_i, offset),
            ("x_a", &self.x_a, offset),
            ("k_m1", &self.k_m1, gyration),
            ("k_m2", &self.k_m2, gyration),
        ];
        for (name, values, rule) in columns {
            let p = join(path, name);
            if values.len() != n {
                return Err(SpecError::at(
                    p,
                    format!(
                        "{} values given; one per station ({n}) is needed",
                        values.len()
                    ),
                ));
            }
            for (i, &v) in values.iter().enumerate() {
                rule(&check::index(&p, i), v)?;
            }
        }
        Ok(())
    }
}
