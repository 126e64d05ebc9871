//! The stability result as the optimizer, the CLI and the user see it.

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use super::analysis::StabilityOptions;
use crate::blade::ModeKind;

/// The characteristic exponent λ = ζ + iω of one blade mode (the upper member of
/// its conjugate pair; paper Eq. 5 requires ζ ≤ 0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeExponent {
    /// Dominant motion of the basis mode and its ordinal (`lag`, 1).
    pub kind: ModeKind,
    pub ordinal: u32,
    /// Index of the basis mode (0-based, in the basis's frequency order).
    pub mode_index: usize,
    /// ζ, per rev (units of Ω): the decay rate of the mode, stable if negative.
    pub real_per_rev: f64,
    /// ω, per rev: the frequency in the rotating frame, integer ambiguity resolved
    /// against `reference_frequency_per_rev`.
    pub imag_per_rev: f64,
    /// ζΩ (1/s).
    pub real_per_s: f64,
    /// ωΩ (rad/s).
    pub imag_per_s: f64,
    /// −ζ/|λ| (positive when stable; 1 for a real exponent).
    pub damping_ratio: f64,
    /// The frequency (per rev) the ambiguity was resolved against: that of the
    /// matched eigenvalue of the period-averaged state matrix Ā.
    pub reference_frequency_per_rev: f64,
    /// Share of the basis mode in the Floquet eigenvector (0..1).
    pub participation: f64,
    /// The Floquet multiplier Λ = exp(2πλ).
    pub multiplier: [f64; 2],
}

/// The result of one Floquet stability analysis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StabilityReport {
    /// Ω (rad/s) used for the per-second values.
    pub rotor_speed: f64,
    /// One exponent per basis mode, in the basis's order.
    pub exponents: Vec<ModeExponent>,
    /// All 2N exponents [ζ, ω] (per rev), in the order of the multipliers.
    pub all_exponents: Vec<[f64; 2]>,
    /// (1/2π)∮ tr A dψ (per rev), which equals the sum of all 2N ζ (Liouville).
    pub mean_trace: f64,
    /// Settings of the analysis.
    pub options: StabilityOptions,
}

impl StabilityReport {
    /// The stability constraints g_k = ζ_k ≤ 0 (per rev), one per basis mode in
    /// the basis's order (paper Eq. 5).
    pub fn constraints(&self) -> Vec<f64> {
        self.exponents.iter().map(|e| e.real_per_rev).collect()
    }

    /// The exponent of the mode labelled (kind, ordinal), if the basis has one.
    pub fn mode(&self, kind: ModeKind, ordinal: u32) -> Option<&ModeExponent> {
        self.exponents
            .iter()
            .find(|e| e.kind == kind && e.ordinal == ordinal)
    }

    /// A plain-text table (one line per mode).
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "Floquet characteristic exponents (Ω = {:.3} rad/s; {} azimuth samples, {} steps/rev)",
            self.rotor_speed, self.options.azimuth_samples, self.options.steps_per_rev
        );
        let _ = writeln!(
            s,
            "{:<10} {:>12} {:>12} {:>11} {:>11} {:>9} {:>7}",
            "mode", "ζ (1/rev)", "ω (1/rev)", "ζ (1/s)", "ω (rad/s)", "damping", "share"
        );
        for e in &self.exponents {
            let _ = writeln!(
                s,
                "{:<10} {:>12.6} {:>12.6} {:>11.4} {:>11.4} {:>9.5} {:>7.3}{}",
                format!("{} {}", kind_name(e.kind), e.ordinal),
                e.real_per_rev,
                e.imag_per_rev,
                e.real_per_s,
                e.imag_per_s,
                e.damping_ratio,
                e.participation,
                if e.real_per_rev > 0.0 {
                    "  UNSTABLE"
                } else {
                    ""
                }
            );
        }
        s
    }
}

/// `flap`, `lag`, `torsion`.
pub fn kind_name(kind: ModeKind) -> &'static str {
    match kind {
        ModeKind::Flap => "flap",
        ModeKind::Lag => "lag",
        ModeKind::Torsion => "torsion",
    }
}
