//! Hover and Liouville: the Floquet exponents against paths that do not use the
//! transition matrix.

use std::f64::consts::PI;

use nalgebra::{Complex, DMatrix};

use super::common::{axisymmetric_hover, baseline_model, operating_point};
use crate::rotor::{LinearizeOptions, linearize};
use crate::stability::linear::azimuth;
use crate::stability::{PeriodicSystem, StabilityOptions, floquet, modal_matrices, references};

/// The rotor's linearization, central differences at a uniform step small
/// enough for the torsion columns (see `modal_matrices`).
fn fine_step() -> LinearizeOptions {
    LinearizeOptions {
        step: 1e-7,
        ..LinearizeOptions::default()
    }
}

/// A = [[0, I], [−M⁻¹K, −M⁻¹C]] from the rotor's own linearization (all
/// columns, central differences at a uniform step small enough for the torsion
/// columns).
fn rotor_state_matrix(
    model: &crate::rotor::RotorModel,
    state: &crate::rotor::PeriodicState,
    cond: &crate::rotor::Conditions,
    psi: f64,
) -> DMatrix<f64> {
    let n = model.n_modes();
    let (q, qd, qdd) = state.at(psi);
    let lin = linearize(model, &q, &qd, &qdd, psi, cond, &fine_step());
    let lu = lin.mass().lu();
    let mk = lu.solve(&lin.stiffness()).unwrap();
    let mc = lu.solve(&lin.damping()).unwrap();
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n)).fill_with_identity();
    a.view_mut((n, 0), (n, n)).copy_from(&(-mk));
    a.view_mut((n, n), (n, n)).copy_from(&(-mc));
    a
}

/// This module's M, C, K (one-sided in q̈, central in q̇ and q with steps scaled
/// per mode) equal the rotor's `linearize` (central everywhere, uniform step) in
/// forward flight, at an azimuth with blade motion.
#[test]
fn modal_matrices_match_the_rotor_linearization() {
    let model = baseline_model(0.73);
    let (cond, state) = operating_point(&model, 0.3);
    let psi = 2.1;
    let (q, qd, qdd) = state.at(psi);
    let ours = modal_matrices(&model, &q, &qd, &qdd, psi, &cond, 1e-5);
    // A uniform step small enough for the torsion columns (see `modal_matrices`).
    let lin = linearize(&model, &q, &qd, &qdd, psi, &cond, &fine_step());
    for (name, a, b) in [
        ("M", &ours.mass, lin.mass()),
        ("C", &ours.damping, lin.damping()),
        ("K", &ours.stiffness, lin.stiffness()),
    ] {
        let e = (a - &b).amax() / b.amax();
        assert!(e < 1e-8, "{name}: relative difference {e:.2e}");
    }
}

/// In hover (CG on the mast, so no cyclic) the periodic solution is constant and
/// the coefficients do not depend on ψ, so Φ = exp(2πA) and the characteristic exponents are the eigenvalues of
/// A (the integer ambiguity of the frequency resolved). The second path: the
/// eigenvalues (Schur/QR) of A built from the rotor's `linearize` at one azimuth.
#[test]
fn hover_exponents_equal_the_constant_coefficient_eigenvalues() {
    for lag in [0.73, 1.43] {
        let model = baseline_model(lag);
        let (cond, state) = axisymmetric_hover(&model);
        let harmonics = state.coefficients[model.n_modes()..]
            .iter()
            .fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(
            harmonics < 1e-10,
            "hover response not constant: {harmonics:.2e}"
        );
        let a = rotor_state_matrix(&model, &state, &cond, 0.9);
        let mut direct: Vec<Complex<f64>> = a.complex_eigenvalues().iter().copied().collect();
        let refs = references(&model.basis);
        let options = StabilityOptions::default();
        let system = PeriodicSystem::from_response(
            &model,
            &state,
            &cond,
            options.azimuth_samples,
            options.fd_step,
        )
        .unwrap();
        let f = floquet(&system, &refs, &options).unwrap();
        assert_eq!(f.exponents.len(), direct.len());
        for l in &f.exponents {
            let (i, d) = direct
                .iter()
                .enumerate()
                .map(|(i, z)| (i, (z - l).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            assert!(
                d < 1e-6,
                "lag {lag}: exponent {l:.8} vs eigenvalue {:.8}",
                direct[i]
            );
            direct.remove(i);
        }
    }
}

/// Liouville: det Φ(2π) = exp(∮ tr A dψ), so the real parts of all 2N exponents
/// add up to the period average of tr A. Checked in forward flight against
/// (1) the 3-point Gauss–Legendre quadrature of tr A on the integrator's steps,
/// computed here, to round-off (det exp Ω = exp tr Ω and the Magnus commutators
/// are traceless, so this is exact for the discrete flow); (2) the exact mean of
/// the interpolated system, which that quadrature reaches once the steps resolve
/// the interpolant's highest harmonic (steps = 2 × samples), to 1e-10; and (3) an
/// independent average of tr A from the rotor's own linearization at 4× as many
/// azimuths, to the resolution of the samples: the span quadrature makes
/// tr A(ψ) kink wherever the reverse-flow boundary r = −μ sin ψ crosses a Gauss
/// point, so sample means converge only algebraically (measured 7e-8 relative at
/// the default 32 samples; bound 1e-6).
#[test]
fn exponents_sum_to_the_mean_trace_of_the_state_matrix() {
    let model = baseline_model(0.73);
    let (cond, state) = operating_point(&model, 0.3);
    let refs = references(&model.basis);
    let options = StabilityOptions::default();
    let system = PeriodicSystem::from_response(
        &model,
        &state,
        &cond,
        options.azimuth_samples,
        options.fd_step,
    )
    .unwrap();
    let sum_of_real_parts = |o: &StabilityOptions| -> f64 {
        let f = floquet(&system, &refs, o).unwrap();
        f.exponents.iter().map(|l| l.re).sum()
    };
    let sum = sum_of_real_parts(&options);
    let steps = options.steps_per_rev;
    let h = 2.0 * PI / steps as f64;
    let (d, w) = (15f64.sqrt() / 10.0, [5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0]);
    let gauss: f64 = (0..steps)
        .flat_map(|n| {
            [0.5 - d, 0.5, 0.5 + d]
                .into_iter()
                .zip(w)
                .map(move |(c, wi)| (n as f64 * h + c * h, wi))
        })
        .map(|(psi, wi)| wi * h * system.state_matrix(psi).trace())
        .sum::<f64>()
        / (2.0 * PI);
    assert!(
        (sum - gauss).abs() < 1e-12,
        "Σζ = {sum}, quadrature of tr A = {gauss}"
    );
    let resolved = StabilityOptions {
        steps_per_rev: 2 * options.azimuth_samples,
        ..options
    };
    let own = system.mean_trace();
    let sum_resolved = sum_of_real_parts(&resolved);
    assert!(
        (sum_resolved - own).abs() < 1e-10,
        "Σζ = {sum_resolved}, mean tr A = {own}"
    );
    let fine = 4 * options.azimuth_samples;
    let independent: f64 = (0..fine)
        .map(|j| rotor_state_matrix(&model, &state, &cond, azimuth(j, fine)).trace())
        .sum::<f64>()
        / fine as f64;
    assert!(
        (sum - independent).abs() < 1e-6 * independent.abs(),
        "Σζ = {sum}, independent mean tr A = {independent}"
    );
}
