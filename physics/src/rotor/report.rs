//! The trim report: trim state, harmonics of each mode, root loads and hub loads,
//! serializable, with a text formatter for the command line.

use std::fmt::Write;

use serde::{Deserialize, Serialize};

use super::error::RotorError;
use super::loads::{RootLoads, root_loads};
use super::model::RotorModel;
use super::params::{AircraftParams, Numerics};
use super::trim::{Perturbation, TrimState, conditions_at, trim};
use crate::blade::ModeKind;

/// Fourier coefficients of one modal coordinate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeHarmonics {
    /// e.g. "lag 1".
    pub label: String,
    /// Rotating natural frequency (per rev).
    pub frequency_per_rev: f64,
    /// Mean q_k0.
    pub mean: f64,
    /// (q_knc, q_kns) for n = 1..H.
    pub harmonics: Vec<(f64, f64)>,
}

/// Everything `rotor-worker trim` prints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrimReport {
    /// μ.
    pub advance_ratio: f64,
    /// C_W.
    pub weight_coefficient: f64,
    /// θ₀, θ_1c, θ_1s (deg).
    pub theta_0_deg: f64,
    pub theta_1c_deg: f64,
    pub theta_1s_deg: f64,
    /// θ_F, fuselage pitch attitude, nose up (deg).
    pub pitch_attitude_deg: f64,
    /// λ_i, induced inflow.
    pub induced_inflow: f64,
    /// λ = λ_i + V_hub,z, total inflow through the disk.
    pub total_inflow: f64,
    /// C_T and C_T/σ.
    pub thrust_coefficient: f64,
    pub thrust_over_solidity: f64,
    /// Max-norm of the trim residual, and Newton iterations.
    pub residual_norm: f64,
    pub iterations: usize,
    pub modes: Vec<ModeHarmonics>,
    /// Root loads (m0Ω²R³) over one revolution.
    pub root_loads: RootLoads,
    /// Steady rotor hub force (N_b blades, ρA(ΩR)²) and hub moment about the hub
    /// centre (ρA(ΩR)²R), hub axes x aft, y starboard, z up.
    pub hub_force: [f64; 3],
    pub hub_moment: [f64; 3],
    /// Lateral force left unbalanced by the simplified lateral trim.
    pub side_force: f64,
    /// The trimmed state, input of the perturbation and stability jobs.
    pub state: TrimState,
}

/// Trims and evaluates the loads.
pub fn trim_report(
    model: &RotorModel,
    ac: &AircraftParams,
    numerics: &Numerics,
) -> Result<TrimReport, RotorError> {
    let t = trim(model, ac, numerics, None)?;
    let s = &t.state;
    let cond = conditions_at(ac, s, &Perturbation::default());
    let loads = root_loads(model, &s.response, &cond, numerics.history_points);
    let modes = (0..model.n_modes())
        .map(|k| {
            let (kind, ordinal) = model
                .basis
                .labels
                .get(k)
                .copied()
                .unwrap_or((ModeKind::Flap, 0));
            let kind = match kind {
                ModeKind::Flap => "flap",
                ModeKind::Lag => "lag",
                ModeKind::Torsion => "torsion",
            };
            ModeHarmonics {
                label: format!("{kind} {ordinal}"),
                frequency_per_rev: model
                    .basis
                    .frequency_per_rev
                    .get(k)
                    .copied()
                    .unwrap_or(f64::NAN),
                mean: s.response.harmonic(k, 0).0,
                harmonics: (1..=s.response.harmonics)
                    .map(|n| s.response.harmonic(k, n))
                    .collect(),
            }
        })
        .collect();
    let b = &t.balance;
    Ok(TrimReport {
        advance_ratio: ac.advance_ratio,
        weight_coefficient: ac.weight_coefficient,
        theta_0_deg: s.controls.theta_0.to_degrees(),
        theta_1c_deg: s.controls.theta_1c.to_degrees(),
        theta_1s_deg: s.controls.theta_1s.to_degrees(),
        pitch_attitude_deg: s.pitch_attitude.to_degrees(),
        induced_inflow: s.inflow,
        total_inflow: b.total_inflow,
        thrust_coefficient: b.thrust_coefficient,
        thrust_over_solidity: b.thrust_coefficient / model.rotor.solidity,
        residual_norm: t.residual_norm,
        iterations: t.iterations,
        modes,
        root_loads: loads,
        hub_force: b.rotor_force,
        hub_moment: b.rotor_hub_moment,
        side_force: b.total.force[1],
        state: t.state.clone(),
    })
}

/// Plain-text table of a report.
pub fn format_report(r: &TrimReport) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "Trim  μ = {:.3}  C_W = {:.5}",
        r.advance_ratio, r.weight_coefficient
    );
    let _ = writeln!(
        o,
        "  θ0 {:8.4}°  θ1c {:8.4}°  θ1s {:8.4}°  θF {:8.4}°",
        r.theta_0_deg, r.theta_1c_deg, r.theta_1s_deg, r.pitch_attitude_deg
    );
    let _ = writeln!(
        o,
        "  λi {:.6}  λ {:.6}  C_T {:.6}  C_T/σ {:.5}",
        r.induced_inflow, r.total_inflow, r.thrust_coefficient, r.thrust_over_solidity
    );
    let _ = writeln!(
        o,
        "  residual {:.2e}  Newton iterations {}",
        r.residual_norm, r.iterations
    );
    let _ = writeln!(o, "Modal harmonics (mean; cos, sin per harmonic)");
    for m in &r.modes {
        let _ = write!(
            o,
            "  {:<10} {:6.3}/rev  {:+.3e}",
            m.label, m.frequency_per_rev, m.mean
        );
        for (n, (c, s)) in m.harmonics.iter().enumerate() {
            let _ = write!(o, " | {}: {:+.2e} {:+.2e}", n + 1, c, s);
        }
        let _ = writeln!(o);
    }
    let p = &r.root_loads.peak_to_peak;
    let _ = writeln!(
        o,
        "Root loads, peak to peak (m0Ω²R³)   force summation   modal curvature"
    );
    let _ = writeln!(
        o,
        "  flap bending M_yR (Eq. 6)          {:.5e}       {:.5e}",
        p.flap_bending, p.flap_bending_modal
    );
    let _ = writeln!(
        o,
        "  torsion M_xR (Eq. 7)               {:.5e}       {:.5e}",
        p.torsion, p.torsion_modal
    );
    let _ = writeln!(
        o,
        "  lag bending M_zR                   {:.5e}       {:.5e}",
        p.lag_bending, p.lag_bending_modal
    );
    let h = &r.root_loads;
    let step = (h.azimuth.len() / 12).max(1);
    let _ = writeln!(
        o,
        "Root-load history (force summation; every {}°)",
        360 / (h.azimuth.len() / step).max(1)
    );
    let _ = writeln!(o, "  ψ (deg)   M_yR          M_xR          M_zR");
    for j in (0..h.azimuth.len()).step_by(step) {
        let _ = writeln!(
            o,
            "  {:7.1}   {:+.5e}  {:+.5e}  {:+.5e}",
            h.azimuth[j].to_degrees(),
            h.flap_bending[j],
            h.torsion[j],
            h.lag_bending[j]
        );
    }
    let f = r.hub_force;
    let m = r.hub_moment;
    let _ = writeln!(o, "Hub loads (x aft, y starboard, z up; ρA(ΩR)², ρA(ΩR)²R)");
    let _ = writeln!(o, "  force  {:+.5e} {:+.5e} {:+.5e}", f[0], f[1], f[2]);
    let _ = writeln!(o, "  moment {:+.5e} {:+.5e} {:+.5e}", m[0], m[1], m[2]);
    let _ = writeln!(
        o,
        "  unbalanced side force {:+.3e} (lateral trim: zero roll moment, zero bank)",
        r.side_force
    );
    o
}
