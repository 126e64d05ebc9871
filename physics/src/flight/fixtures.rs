//! Reference inputs shared by the flight-mechanics tests and benchmarks (not for
//! production use): the baseline scales of `docs/physics.md` §12 and an illustrative
//! derivative set with the ten perturbation runs it implies.

use super::*;

/// Baseline of `docs/physics.md` §12: R = 4.91 m, ΩR = 218 m/s, ρ = 1.225, σ = 0.07,
/// C_W = 0.005, i_y = 0.094.
pub fn baseline_scales() -> ReferenceScales {
    ReferenceScales::from_coefficients(4.91, 218.0, 1.225, 0.07, 0.005, 0.094)
}

/// A set in the paper's units chosen so that, at the baseline scales, it is
/// hingeless-helicopter-like at μ = 0.3 (V = 65.4 m/s; X_u ≈ −0.02/s, Z_w ≈ −0.8/s,
/// M_u ≈ M_w ≈ 0.02 rad/(m s), M_q ≈ −2.5/s, M_θ1s ≈ −22/s²): illustrative, not a
/// published set.
pub fn illustrative_paper_set() -> PaperDerivatives {
    PaperDerivatives {
        x_u: -0.032,
        x_w: 0.048,
        x_q: 0.16,
        z_u: -0.16,
        z_w: -1.27,
        z_q: 0.32,
        m_u: 0.0147,
        m_w: 0.0147,
        m_q: -0.373,
        m_wdot: 0.0,
        x_theta_1s: -0.0656,
        z_theta_1s: -0.029,
        m_theta_1s: -0.074,
        x_theta_0: 0.0146,
        z_theta_0: -0.656,
        m_theta_0: 0.0067,
    }
}

/// Loads linear in the perturbation with the gradient of `illustrative_paper_set`, so central
/// differences must return it to round-off.
pub fn linear_runs(d: &PaperDerivatives, steps: &PerturbationSteps) -> Vec<PerturbationRun> {
    let trim = ForceMomentSet {
        x: 0.0004,
        z: -0.07,
        m: 0.0,
    };
    steps
        .central_perturbations()
        .into_iter()
        .map(|p| {
            let h = p.step;
            let (dx, dz, dm) = match p.variable {
                PerturbedVariable::U => (d.x_u, d.z_u, d.m_u),
                PerturbedVariable::W => (d.x_w, d.z_w, d.m_w),
                PerturbedVariable::Q => (d.x_q, d.z_q, d.m_q),
                PerturbedVariable::Theta1s => (d.x_theta_1s, d.z_theta_1s, d.m_theta_1s),
                PerturbedVariable::Theta0 => (d.x_theta_0, d.z_theta_0, d.m_theta_0),
            };
            PerturbationRun {
                perturbation: p,
                loads: ForceMomentSet {
                    x: trim.x + dx * h,
                    z: trim.z + dz * h,
                    m: trim.m + dm * h,
                },
            }
        })
        .collect()
}

/// Level flight at μ = 0.3 (V = 65.4 m/s), Θe = −0.03 rad, baseline scales.
pub fn baseline_trim() -> FlightTrim {
    FlightTrim {
        condition: TrimCondition {
            flight_speed_m_s: 0.3 * 218.0,
            pitch_attitude_rad: -0.03,
        },
        scales: baseline_scales(),
        weight_coefficient: 0.005,
    }
}
