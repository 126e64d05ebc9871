//! The built-in analysis's diagnostics, typed for their readers (`rotor plot`,
//! `rotor show`, any page of the coordinator).
//!
//! An [`Evaluation`](crate::Evaluation) carries its diagnostics as free JSON,
//! because an external analysis may report anything. The built-in analysis
//! (`rotor_physics::recipe::Diagnostics`) writes the sections below;
//! [`Diagnostics::read`] parses each section on its own, so a reader gets every
//! section it understands and the names of the ones it could not parse, and an
//! external analysis that reports only, say, `t_f_s` still gets that figure.
//!
//! Every field inside a section is required: when the producer renames one, its
//! section no longer parses, and the physics crate's test that reads a real
//! evaluation through this module (`physics/tests/diagnostics_view.rs`) fails.
//!
//! Units follow the producer: the flight quantities SI (s, rad/s, 1/s), the blade
//! and Floquet quantities per rev (units of Ω), root loads in m0Ω²R³.

use std::collections::BTreeMap;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// The sections of the built-in analysis's diagnostics; `None` for a section the
/// diagnostics lack or that did not parse (then named in [`Diagnostics::unparsed`]).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Diagnostics {
    /// The design's variable values, by name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<BTreeMap<String, f64>>,
    /// μ of the flight condition.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub advance_ratio: Option<f64>,
    /// The trimmed controls, attitude and inflow.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trim: Option<Trim>,
    /// The rotating natural frequencies of the blade's basis modes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modes: Option<Vec<BladeFrequency>>,
    /// The Floquet characteristic exponents.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stability: Option<Stability>,
    /// The flight mechanics: derivatives, eigenvalues, modes, T_F.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flight: Option<Flight>,
    /// The root loads of Eqs. 6-7.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub root_loads: Option<RootLoads>,
    /// T_F by the constraint's method (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t_f_s: Option<f64>,
    /// T_F − its limit (s), the cyclic-response constraint before scaling.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t_f_minus_limit_s: Option<f64>,
    /// No inflexion of the load factor within the horizon: the optimizer's
    /// restoration phase is triggered.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub needs_restoration: Option<bool>,
    /// Sections present in the JSON that did not parse, with the reason.
    #[serde(skip)]
    pub unparsed: Vec<(String, String)>,
}

impl Diagnostics {
    /// Every section of `value` that parses; a section that is present but does
    /// not parse is `None` and listed in `unparsed`. Never fails: diagnostics that
    /// are not an object give no section.
    pub fn read(value: &serde_json::Value) -> Self {
        let mut out = Self::default();
        let Some(map) = value.as_object() else {
            return out;
        };
        let mut unparsed = Vec::new();
        let section = |name: &str| map.get(name);
        fn parse<T: DeserializeOwned>(
            name: &str,
            v: Option<&serde_json::Value>,
            unparsed: &mut Vec<(String, String)>,
        ) -> Option<T> {
            let v = v?;
            match serde_path_to_error::deserialize::<_, T>(v) {
                Ok(t) => Some(t),
                Err(e) => {
                    unparsed.push((name.to_string(), e.to_string()));
                    None
                }
            }
        }
        out.values = parse("values", section("values"), &mut unparsed);
        out.advance_ratio = parse("advance_ratio", section("advance_ratio"), &mut unparsed);
        out.trim = parse("trim", section("trim"), &mut unparsed);
        out.modes = parse("modes", section("modes"), &mut unparsed);
        out.stability = parse("stability", section("stability"), &mut unparsed);
        out.flight = parse("flight", section("flight"), &mut unparsed);
        out.root_loads = parse("root_loads", section("root_loads"), &mut unparsed);
        out.t_f_s = parse("t_f_s", section("t_f_s"), &mut unparsed);
        out.t_f_minus_limit_s = parse(
            "t_f_minus_limit_s",
            section("t_f_minus_limit_s"),
            &mut unparsed,
        );
        out.needs_restoration = parse(
            "needs_restoration",
            section("needs_restoration"),
            &mut unparsed,
        );
        out.unparsed = unparsed;
        out
    }

    /// The exponent of the `ordinal`-th mode of `kind` (`lag`, 1), if reported.
    pub fn exponent(&self, kind: ModeKind, ordinal: u32) -> Option<&Exponent> {
        self.stability
            .as_ref()?
            .exponents
            .iter()
            .find(|e| e.kind == kind && e.ordinal == ordinal)
    }
}

/// Dominant motion of a blade mode, from its modal energy shares.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModeKind {
    Flap,
    Lag,
    Torsion,
}

impl ModeKind {
    /// `flap`, `lag`, `torsion`: the name on the wire.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Flap => "flap",
            Self::Lag => "lag",
            Self::Torsion => "torsion",
        }
    }
}

impl std::fmt::Display for ModeKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A complex number (an eigenvalue, 1/s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Complex {
    pub re: f64,
    pub im: f64,
}

/// The trim as the diagnostics show it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trim {
    /// θ₀, θ_1c, θ_1s and the fuselage attitude θ_F (deg).
    pub theta_0_deg: f64,
    pub theta_1c_deg: f64,
    pub theta_1s_deg: f64,
    pub pitch_attitude_deg: f64,
    /// λ_i and λ = λ_i + V_hub,z (by ΩR).
    pub induced_inflow: f64,
    pub total_inflow: f64,
    /// C_T and the unbalanced side force (ρA(ΩR)²).
    pub thrust_coefficient: f64,
    pub side_force: f64,
    /// Newton iterations and max-norm residual of the trim solve.
    pub iterations: usize,
    pub residual_norm: f64,
}

/// One basis mode's rotating natural frequency.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BladeFrequency {
    pub kind: ModeKind,
    /// 1 for the first mode of its kind.
    pub ordinal: u32,
    /// ω/Ω (per rev).
    pub frequency_per_rev: f64,
}

/// The Floquet analysis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stability {
    /// Ω (rad/s) of the per-second values.
    pub rotor_speed: f64,
    /// One exponent per basis mode, labelled.
    pub exponents: Vec<Exponent>,
}

/// One labelled characteristic exponent λ = ζ + iω.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Exponent {
    pub kind: ModeKind,
    pub ordinal: u32,
    /// ζ and ω, per rev (units of Ω); stable if ζ < 0.
    pub real_per_rev: f64,
    pub imag_per_rev: f64,
    /// ζΩ (1/s) and ωΩ (rad/s).
    pub real_per_s: f64,
    pub imag_per_s: f64,
    /// −ζ/|λ| (positive when stable).
    pub damping_ratio: f64,
    /// Share of the basis mode in the Floquet eigenvector (0..1).
    pub participation: f64,
}

/// The sixteen longitudinal stability and control derivatives (Eqs. 13-17):
/// SI (X, Z in m/s² per unit; M in rad/s² per unit) or the paper's units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Derivatives {
    pub x_u: f64,
    pub x_w: f64,
    pub x_q: f64,
    pub x_theta_0: f64,
    pub x_theta_1s: f64,
    pub z_u: f64,
    pub z_w: f64,
    pub z_q: f64,
    pub z_theta_0: f64,
    pub z_theta_1s: f64,
    pub m_u: f64,
    pub m_w: f64,
    pub m_q: f64,
    pub m_wdot: f64,
    pub m_theta_0: f64,
    pub m_theta_1s: f64,
}

impl Derivatives {
    /// (name, value) in the order above.
    pub fn named(&self) -> [(&'static str, f64); 16] {
        [
            ("x_u", self.x_u),
            ("x_w", self.x_w),
            ("x_q", self.x_q),
            ("x_theta_0", self.x_theta_0),
            ("x_theta_1s", self.x_theta_1s),
            ("z_u", self.z_u),
            ("z_w", self.z_w),
            ("z_q", self.z_q),
            ("z_theta_0", self.z_theta_0),
            ("z_theta_1s", self.z_theta_1s),
            ("m_u", self.m_u),
            ("m_w", self.m_w),
            ("m_q", self.m_q),
            ("m_wdot", self.m_wdot),
            ("m_theta_0", self.m_theta_0),
            ("m_theta_1s", self.m_theta_1s),
        ]
    }
}

/// One identified flight mode (a pair of eigenvalues of the 4-state model).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlightMode {
    /// Its two roots (1/s).
    pub roots: Vec<Complex>,
    /// ζ and ω_n (rad/s) of the pair (for a real pair, of the product polynomial).
    pub damping_ratio: f64,
    pub natural_frequency_rad_s: f64,
    /// A complex-conjugate pair.
    pub oscillatory: bool,
}

/// The phugoid and the short period.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlightModes {
    pub phugoid: FlightMode,
    pub short_period: FlightMode,
}

/// The settings the flight mechanics ran with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlightSettings {
    /// The MIL-H-8501A limit on T_F (s).
    pub t_f_limit_s: f64,
}

/// The flight mechanics of the design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Flight {
    /// SI derivatives and those in the paper's units.
    pub derivatives: Derivatives,
    pub derivatives_paper: Derivatives,
    /// The four eigenvalues of the longitudinal model (1/s).
    pub eigenvalues: Vec<Complex>,
    pub modes: FlightModes,
    /// ζ_P, the real part of the phugoid eigenvalue (1/s): the paper's objective.
    pub phugoid_real_part_per_s: f64,
    /// T_F by the constraint's method (s) and n̈ at the limit (g/s²).
    pub t_f_s: f64,
    pub n_ddot_at_limit_per_s2: f64,
    pub settings: FlightSettings,
}

/// The peak-to-peak root loads of one trim (m0Ω²R³).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PeakToPeak {
    /// By force summation: flap bending M_yR, torsion M_xR, lag bending.
    pub flap_bending: f64,
    pub torsion: f64,
    pub lag_bending: f64,
}

/// The root-load constraints of Eqs. 6-7.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RootLoads {
    /// The design's and the baseline's peak-to-peak loads.
    pub design: PeakToPeak,
    pub baseline: BaselineLoads,
    /// ΔM_y, ΔM_x of the study: the allowed relative increases.
    pub delta_m_y: f64,
    pub delta_m_x: f64,
    /// M_yR/M_yRB and M_xR/M_xRB.
    pub flap_bending_ratio: f64,
    pub torsion_ratio: f64,
}

/// The baseline design's root loads.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BaselineLoads {
    pub peak_to_peak: PeakToPeak,
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn sections_parse_independently() {
        let v = json!({
            "t_f_s": 1.5,
            "modes": [{"kind": "lag", "ordinal": 1, "frequency_per_rev": 0.73}],
            "root_loads": {"design": {}},
            "extra": 3
        });
        let d = Diagnostics::read(&v);
        assert_eq!(d.t_f_s, Some(1.5));
        assert_eq!(d.modes.as_ref().unwrap()[0].kind, ModeKind::Lag);
        assert!(d.root_loads.is_none());
        assert_eq!(d.unparsed.len(), 1);
        assert_eq!(d.unparsed[0].0, "root_loads");
        assert!(d.unparsed[0].1.contains("flap_bending"), "{:?}", d.unparsed);
        assert!(d.flight.is_none() && d.stability.is_none());
    }

    #[test]
    fn not_an_object_gives_nothing() {
        let d = Diagnostics::read(&json!(null));
        assert_eq!(d, Diagnostics::default());
        let d = Diagnostics::read(&json!([1, 2]));
        assert_eq!(d, Diagnostics::default());
    }

    #[test]
    fn a_renamed_field_is_reported() {
        let v = json!({"stability": {"rotor_speed": 44.4, "exponents": [
            {"kind": "lag", "ordinal": 1, "real_per_rev": -0.01, "imag_per_rev": 0.7,
             "real_per_s": -0.4, "imag_per_s": 31.0, "damping": 0.01, "participation": 0.9}
        ]}});
        let d = Diagnostics::read(&v);
        assert!(d.stability.is_none());
        assert!(
            d.unparsed[0].1.contains("damping_ratio"),
            "{:?}",
            d.unparsed
        );
    }

    #[test]
    fn exponent_lookup() {
        let e = |kind, ordinal, re| Exponent {
            kind,
            ordinal,
            real_per_rev: re,
            imag_per_rev: 0.0,
            real_per_s: 0.0,
            imag_per_s: 0.0,
            damping_ratio: 0.0,
            participation: 1.0,
        };
        let d = Diagnostics {
            stability: Some(Stability {
                rotor_speed: 1.0,
                exponents: vec![
                    e(ModeKind::Lag, 1, -0.1),
                    e(ModeKind::Flap, 1, -0.2),
                    e(ModeKind::Lag, 2, -0.3),
                ],
            }),
            ..Default::default()
        };
        assert_eq!(d.exponent(ModeKind::Lag, 2).unwrap().real_per_rev, -0.3);
        assert!(d.exponent(ModeKind::Torsion, 1).is_none());
    }
}
