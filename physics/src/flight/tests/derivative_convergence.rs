//! Derivative builders against an analytic load function, and the unit conversions
//! against the identities of the paper's nondimensional time.

use crate::flight::derivatives::*;
use crate::flight::finite_differences::*;
use crate::flight::fixtures::baseline_scales;

/// Analytic stand-in for the aircraft loads: X = sin(c_x·v), Z = exp(c_z·v),
/// M = s + s³ with s = c_m·v, v = (u, w, q, θ1s, θ0) offsets from trim.
struct AnalyticLoads;

const C_X: [f64; 5] = [0.9, -1.3, 0.7, 2.1, -0.4];
const C_Z: [f64; 5] = [-0.6, 1.1, 0.3, -0.8, 1.7];
const C_M: [f64; 5] = [1.4, 0.5, -1.9, 0.6, 1.2];
const V0: [f64; 5] = [0.3, -0.1, 0.05, 0.2, -0.15];

fn dot(c: &[f64; 5], v: &[f64; 5]) -> f64 {
    c.iter().zip(v).map(|(a, b)| a * b).sum()
}

impl AnalyticLoads {
    fn at(&self, v: [f64; 5]) -> ForceMomentSet {
        let s = dot(&C_M, &v);
        ForceMomentSet {
            x: dot(&C_X, &v).sin(),
            z: dot(&C_Z, &v).exp(),
            m: s + s * s * s,
        }
    }

    /// Exact ∂(X, Z, M)/∂v_k at V0.
    fn gradient(&self, k: usize) -> [f64; 3] {
        let s = dot(&C_M, &V0);
        [
            dot(&C_X, &V0).cos() * C_X[k],
            dot(&C_Z, &V0).exp() * C_Z[k],
            (1.0 + 3.0 * s * s) * C_M[k],
        ]
    }

    fn run(&self, p: Perturbation) -> PerturbationRun {
        let mut v = V0;
        let k = PerturbedVariable::ALL
            .iter()
            .position(|&x| x == p.variable)
            .unwrap();
        v[k] += p.step;
        PerturbationRun {
            perturbation: p,
            loads: self.at(v),
        }
    }
}

fn columns(d: &PaperDerivatives) -> [[f64; 3]; 5] {
    [
        [d.x_u, d.z_u, d.m_u],
        [d.x_w, d.z_w, d.m_w],
        [d.x_q, d.z_q, d.m_q],
        [d.x_theta_1s, d.z_theta_1s, d.m_theta_1s],
        [d.x_theta_0, d.z_theta_0, d.m_theta_0],
    ]
}

fn uniform(h: f64) -> PerturbationSteps {
    PerturbationSteps {
        u: h,
        w: h,
        q: h,
        theta_1s: h,
        theta_0: h,
    }
}

fn central(h: f64) -> [[f64; 3]; 5] {
    let runs: Vec<_> = uniform(h)
        .central_perturbations()
        .into_iter()
        .map(|p| AnalyticLoads.run(p))
        .collect();
    columns(&PaperDerivatives::from_central_differences(&runs).unwrap())
}

fn forward(h: f64) -> [[f64; 3]; 5] {
    let runs: Vec<_> = uniform(h)
        .forward_perturbations()
        .into_iter()
        .map(|p| AnalyticLoads.run(p))
        .collect();
    columns(&PaperDerivatives::from_forward_differences(AnalyticLoads.at(V0), &runs).unwrap())
}

fn max_error(d: &[[f64; 3]; 5]) -> f64 {
    let mut e: f64 = 0.0;
    for (k, col) in d.iter().enumerate() {
        let g = AnalyticLoads.gradient(k);
        for i in 0..3 {
            e = e.max((col[i] - g[i]).abs());
        }
    }
    e
}

#[test]
fn central_difference_error_falls_as_step_squared_until_round_off() {
    // Halving h must divide the truncation error by 4 while truncation dominates.
    let steps: Vec<f64> = (0..8).map(|k| 0.05 / 2f64.powi(k)).collect();
    let errors: Vec<f64> = steps.iter().map(|&h| max_error(&central(h))).collect();
    for k in 0..steps.len() - 1 {
        let ratio = errors[k] / errors[k + 1];
        assert!(
            (ratio - 4.0).abs() < 0.15,
            "h = {}: ratio {ratio} ({errors:?})",
            steps[k]
        );
    }
    // Error / h² is the third-derivative constant, the same at every step.
    let c0 = errors[0] / steps[0].powi(2);
    let c7 = errors[7] / steps[7].powi(2);
    assert!((c0 / c7 - 1.0).abs() < 0.01, "{c0} vs {c7}");
    // At h = 1e-9 round-off (~ε/h ≈ 1e-7) dominates: the error no longer follows h².
    let tiny = max_error(&central(1e-9));
    assert!(
        tiny > 1e3 * c7 * 1e-18 && tiny < 1e-5,
        "round-off floor {tiny}"
    );
    // Best achievable near h ~ ε^(1/3): close to 1e-10.
    assert!(max_error(&central(1e-5)) < 1e-9);
}

#[test]
fn forward_differences_are_first_order_and_agree_with_central() {
    let steps: Vec<f64> = (0..6).map(|k| 0.02 / 2f64.powi(k)).collect();
    let mut prev_err = f64::NAN;
    let mut prev_gap = f64::NAN;
    for &h in &steps {
        let (c, f) = (central(h), forward(h));
        let err = max_error(&f);
        let mut gap: f64 = 0.0;
        for k in 0..5 {
            for i in 0..3 {
                gap = gap.max((c[k][i] - f[k][i]).abs());
            }
        }
        if prev_err.is_finite() {
            assert!(
                (prev_err / err - 2.0).abs() < 0.1,
                "forward error ratio {}",
                prev_err / err
            );
            // Central − forward = −f''h/2 + O(h²): halves with h.
            assert!(
                (prev_gap / gap - 2.0).abs() < 0.1,
                "gap ratio {}",
                prev_gap / gap
            );
        }
        prev_err = err;
        prev_gap = gap;
    }
}

#[test]
fn builders_reject_incomplete_or_asymmetric_runs() {
    let runs: Vec<_> = uniform(0.01)
        .central_perturbations()
        .into_iter()
        .map(|p| AnalyticLoads.run(p))
        .collect();
    assert!(PaperDerivatives::from_central_differences(&runs[..9]).is_err());
    let mut asym = runs.clone();
    asym[1].perturbation.step = -0.02;
    assert!(PaperDerivatives::from_central_differences(&asym).is_err());
    let mut twice = runs.clone();
    twice[1] = twice[0];
    assert!(PaperDerivatives::from_central_differences(&twice).is_err());
    let fwd: Vec<_> = uniform(0.01)
        .forward_perturbations()
        .into_iter()
        .map(|p| AnalyticLoads.run(p))
        .collect();
    assert!(PaperDerivatives::from_forward_differences(AnalyticLoads.at(V0), &fwd[..4]).is_err());
}

#[test]
fn paper_units_and_aerodynamic_time_are_consistent() {
    let s = baseline_scales();
    assert!((s.weight_coefficient() - 0.005).abs() < 1e-15);
    assert!((s.pitch_inertia_ratio() - 0.094).abs() < 1e-15);
    let paper = PaperDerivatives {
        x_u: -0.011,
        x_w: 0.021,
        x_q: -0.031,
        z_u: -0.041,
        z_w: -0.51,
        z_q: 0.061,
        m_u: 0.071,
        m_w: 0.081,
        m_q: -0.091,
        m_wdot: -0.101,
        x_theta_1s: -0.111,
        z_theta_1s: -0.121,
        m_theta_1s: -0.131,
        x_theta_0: 0.141,
        z_theta_0: -0.151,
        m_theta_0: 0.161,
    };
    let d = LongitudinalDerivatives::from_paper(&paper, &s).unwrap();
    let back = d.to_paper(&s).unwrap();
    assert!((back.m_wdot - paper.m_wdot).abs() < 1e-15 && (back.x_q - paper.x_q).abs() < 1e-15);
    // In aerodynamic time, the paper's Ẑ_w is the heave rate: Z_w(1/s)·t̂ = Ẑ_w ...
    let t_hat = s.aerodynamic_time_s();
    assert!((d.z_w * t_hat - paper.z_w).abs() < 1e-12 * paper.z_w.abs());
    // ... and Eq. (12)'s Γ = −M̂_q/i_y is −M_q(1/s)·t̂.
    let gamma_paper = -paper.m_q / s.pitch_inertia_ratio();
    assert!((-d.m_q * t_hat - gamma_paper).abs() < 1e-12 * gamma_paper.abs());
    // k1 = −Ẑ_θ1s/(C_W/σ) is −Z_θ1s/g in SI.
    let k1_paper = -paper.z_theta_1s / (s.weight_coefficient() / s.solidity);
    assert!((-d.z_theta_1s / STANDARD_GRAVITY - k1_paper).abs() < 1e-12 * k1_paper.abs());
    // Hand check of one factor: X_θ = X̂_θ ρσA(ΩR)²/m.
    let f = 1.225 * 0.07 * std::f64::consts::PI * 4.91f64.powi(2) * 218.0f64.powi(2) / s.mass_kg;
    assert!((d.x_theta_1s - paper.x_theta_1s * f).abs() < 1e-12 * d.x_theta_1s.abs());
    // Baseline aircraft: about 2250 kg, t̂ = m/(ρσπR²ΩR) about 1.59 s.
    assert!((s.mass_kg - 2248.0).abs() < 2.0, "{}", s.mass_kg);
    assert!((t_hat - 1.588).abs() < 0.002, "{t_hat}");
}
