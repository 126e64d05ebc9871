//! The first flap mode's frequency lock at 1/rev at high μ (soft in-plane
//! baseline, μ = 0.45): which part of the periodic coefficients causes it.

use nalgebra::DMatrix;

use super::common::{ROTOR_SPEED, baseline_model, elastic_jacobian, operating_point};
use crate::stability::linear::azimuth;
use crate::stability::{
    ModalMatrices, PeriodicSystem, StabilityOptions, floquet, modal_matrices, references, report,
};

#[derive(Clone, Copy, Debug)]
enum Elastic {
    /// The model as it is.
    Pitched,
    /// Elastic part of K at the collective pitch only (no cyclic turning of
    /// the principal axes), deformed state kept.
    Collective,
    /// The unpitched linear modal stiffness (the model before the elastic branch).
    Linear,
}

fn flap1(variant: Elastic, mu: f64, periodic_scale: f64) -> (f64, f64, [f64; 2]) {
    let model = baseline_model(0.73);
    let (cond, state) = operating_point(&model, mu);
    let options = StabilityOptions::default();
    let s = options.azimuth_samples;
    let samples: Vec<DMatrix<f64>> = (0..s)
        .map(|j| {
            let psi = azimuth(j, s);
            let (q, qd, qdd) = state.at(psi);
            let m = modal_matrices(&model, &q, &qd, &qdd, psi, &cond, options.fd_step);
            let jel = elastic_jacobian(&model, &q, cond.controls.pitch(psi));
            let replacement = match variant {
                Elastic::Pitched => jel.clone(),
                Elastic::Collective => elastic_jacobian(&model, &q, cond.controls.theta_0),
                Elastic::Linear => model.basis.elastic_stiffness.clone(),
            };
            ModalMatrices {
                stiffness: &m.stiffness - &jel + replacement,
                ..m
            }
            .state_matrix(psi)
            .unwrap()
        })
        .collect();
    let mean = samples.iter().fold(DMatrix::zeros(12, 12), |a, b| a + b) / s as f64;
    let samples = samples
        .iter()
        .map(|a| &mean + (a - &mean) * periodic_scale)
        .collect();
    let system = PeriodicSystem::from_samples(model.n_modes(), samples).unwrap();
    let refs = references(&model.basis);
    let f = floquet(&system, &refs, &options).unwrap();
    let r = report(&f, &refs, ROTOR_SPEED, &options);
    let e = &r.exponents[1];
    (e.real_per_rev, e.imag_per_rev, e.multiplier)
}

/// The lock is produced by the periodic part of A(ψ), and by the cyclic pitch
/// turning the principal axes; it is not a numerical artefact. Measured (flap 1,
/// ζ and ω per rev; "locked" = two real multipliers, ω = 1):
///
/// | variant | μ = 0.3 | μ = 0.4 | μ = 0.45 |
/// |---|---|---|---|
/// | model (axes turned by θ(ψ) + φ) | −0.327, 1.115 | −0.313, 1.077 | −0.246, locked |
/// | elastic part at θ₀ only | −0.324, 1.132 | −0.306, 1.148 | −0.294, 1.169 |
/// | unpitched linear stiffness | −0.346, 1.123 | −0.338, 1.132 | −0.332, 1.138 |
///
/// Scaling the periodic part of the model's A(ψ) at μ = 0.45 by s < 1 moves ω
/// continuously down toward the lock at s = 1, the pattern of a pair of
/// multipliers meeting on the real axis. The cyclic pitch θ_1s, θ_1c modulates
/// the flap stiffness at 1/rev through (EI_lag − EI_flap) sin 2θ(ψ), a real
/// effect of the pitched blade. (Without the section's pitch-rate moment the
/// torsion mode was nearly undamped and the lock came at μ = 0.3.)
#[test]
fn first_flap_lock_in_at_high_mu_comes_from_the_cyclic_pitch() {
    let locked = |r: (f64, f64, [f64; 2])| r.2[1] == 0.0 && r.1 == 1.0;
    let model = flap1(Elastic::Pitched, 0.45, 1.0);
    assert!(locked(model), "{model:?}");
    let at_03 = flap1(Elastic::Pitched, 0.3, 1.0);
    assert!(!locked(at_03) && at_03.1 > 1.05, "{at_03:?}");
    for v in [Elastic::Collective, Elastic::Linear] {
        let r = flap1(v, 0.45, 1.0);
        assert!(!locked(r) && r.1 > 1.1, "{v:?}: {r:?}");
    }
    let mut last = f64::INFINITY;
    for scale in [0.0, 0.5, 0.8, 0.9] {
        let r = flap1(Elastic::Pitched, 0.45, scale);
        assert!(!locked(r) && r.1 < last && r.1 > 1.0, "s = {scale}: {r:?}");
        last = r.1;
    }
}
