//! The transition-matrix integrator and the Fourier interpolant of A(ψ) against
//! independent paths: a fine classical Runge–Kutta integration, the matrix
//! exponential of a constant system, and the band-limited function sampled.

use nalgebra::DMatrix;

use super::common::rk4_transition;
use crate::stability::{MagnusOrder, PeriodicSystem, transition_matrix};

/// A two-mode Mathieu-like system with a slow (1.1/rev) and a fast (7.5/rev)
/// mode, periodic damping and stiffness and periodic coupling (harmonics 1 and 2).
fn mathieu(psi: f64) -> DMatrix<f64> {
    let (s, c) = psi.sin_cos();
    let s2 = (2.0 * psi).sin();
    let k = DMatrix::from_row_slice(2, 2, &[1.21 + 0.4 * c, 0.3 * s2, 0.3 * s2, 56.25 + 2.0 * s]);
    let d = DMatrix::from_row_slice(2, 2, &[0.6 * (1.0 + 0.4 * s), 0.1 * c, 0.0, 0.05]);
    let mut a = DMatrix::zeros(4, 4);
    for i in 0..2 {
        a[(i, 2 + i)] = 1.0;
        for j in 0..2 {
            a[(2 + i, j)] = -k[(i, j)];
            a[(2 + i, 2 + j)] = -d[(i, j)];
        }
    }
    a
}

fn error(order: MagnusOrder, steps: usize, reference: &DMatrix<f64>) -> f64 {
    let system = PeriodicSystem::from_fn(2, 16, mathieu).unwrap();
    let phi = transition_matrix(&system, steps, order).unwrap();
    (phi - reference).amax()
}

#[test]
fn fourier_interpolant_reproduces_a_band_limited_matrix_between_samples() {
    for samples in [7, 8] {
        let system = PeriodicSystem::from_fn(2, samples, mathieu).unwrap();
        for psi in [0.1, 1.234, 4.0, 6.2] {
            let e = (system.state_matrix(psi) - mathieu(psi)).amax();
            assert!(e < 1e-12, "{samples} samples, ψ = {psi}: {e:.2e}");
        }
    }
}

#[test]
fn magnus_is_exact_for_constant_coefficients() {
    let a = mathieu(0.7);
    let system = PeriodicSystem::from_fn(2, 1, |_| a.clone()).unwrap();
    let exact = (&a * (2.0 * std::f64::consts::PI)).exp();
    for order in [MagnusOrder::Fourth, MagnusOrder::Sixth] {
        let phi = transition_matrix(&system, 3, order).unwrap();
        let e = (phi - &exact).amax() / exact.amax();
        assert!(e < 1e-11, "{order:?}: {e:.2e}");
    }
}

/// Halving the step divides the error by 2⁴ and 2⁶ respectively (asymptotic
/// range: the steps are short against the 7.5/rev mode's period).
#[test]
fn magnus_integrators_converge_at_their_order() {
    let system = PeriodicSystem::from_fn(2, 16, mathieu).unwrap();
    let reference = rk4_transition(|psi| system.state_matrix(psi), 40_000);
    let ratio = |order, n| error(order, n, &reference) / error(order, 2 * n, &reference);
    let r4 = ratio(MagnusOrder::Fourth, 64);
    assert!((13.0..19.0).contains(&r4), "4th order: ratio {r4:.2}");
    let r6 = ratio(MagnusOrder::Sixth, 32);
    assert!((50.0..80.0).contains(&r6), "6th order: ratio {r6:.2}");
}

/// Liouville on the hand-made system: tr A(ψ) = −0.65 − 0.24 sin ψ, so the real
/// parts of the four exponents add up to −0.65 exactly.
#[test]
fn multipliers_obey_liouville_on_a_hand_made_system() {
    let system = PeriodicSystem::from_fn(2, 16, mathieu).unwrap();
    let phi = transition_matrix(&system, 32, MagnusOrder::Sixth).unwrap();
    let m = crate::stability::floquet::multipliers(&phi).unwrap();
    let sum: f64 = m
        .iter()
        .map(|x| x.value.norm().ln() / (2.0 * std::f64::consts::PI))
        .sum();
    assert!((sum + 0.65).abs() < 1e-12, "Σζ = {sum}");
}

/// The branch rule: Λ = exp(2π(ζ + iω)) maps back to ζ + iω for frequencies on
/// either side of an integer and of a half-integer, given a reference nearer to
/// ω than to its nearest alias (the branches are j ± f, f = |arg Λ|/2π); real
/// multipliers give integer (Λ > 0) or half-integer (Λ < 0) frequencies.
#[test]
fn exponent_branch_is_resolved_against_the_reference() {
    use crate::stability::floquet::exponent;
    use nalgebra::Complex;
    let two_pi = 2.0 * std::f64::consts::PI;
    for &(zeta, omega) in &[
        (-0.3, 0.939),
        (-0.01, 0.73),
        (0.002, 3.2),
        (-0.2, 7.44),
        (0.0, 4.6),
    ] {
        let m = Complex::new(two_pi * zeta, two_pi * omega).exp();
        let e = (omega - omega.round()).abs();
        let alias = (2.0 * e).min(1.0 - 2.0 * e);
        for shift in [-0.45 * alias, 0.0, 0.45 * alias] {
            for z in [m, m.conj()] {
                let l = exponent(z, omega + shift);
                assert!(
                    (l.re - zeta).abs() < 1e-12 && (l.im - omega).abs() < 1e-12,
                    "{l}"
                );
            }
        }
    }
    assert!((exponent(Complex::new(0.5, 0.0), 1.2).im - 1.0).abs() < 1e-15);
    assert!((exponent(Complex::new(-0.5, 0.0), 1.2).im - 1.5).abs() < 1e-15);
}

/// The signed branch: Λ = exp(2πλ) gets back λ for a target within 0.3 of ω,
/// and Λ̄ gets λ̄ for one near −ω, for frequencies on either side of a
/// half-integer (7.535 puts Λ in the lower half-plane); and on a system
/// Φ = exp(2πĀ) with Ā block-diagonal (two oscillators, ω = 0.73 and 7.535) the
/// eigenvector match hands each multiplier the frequency of its own mode.
#[test]
fn signed_branch_and_averaged_targets_recover_the_exponents() {
    use crate::stability::floquet::{averaged_targets, exponent_signed, multipliers};
    use nalgebra::Complex;
    let two_pi = 2.0 * std::f64::consts::PI;
    for &(zeta, omega) in &[
        (-0.243, 7.535),
        (-0.243, 7.465),
        (0.003, 4.45),
        (-0.3, 1.05),
    ] {
        let l = Complex::new(zeta, omega);
        let m = (l * two_pi).exp();
        for (z, t, want) in [
            (m, omega + 0.3, l),
            (m, omega - 0.3, l),
            (m.conj(), -omega + 0.2, l.conj()),
            (m.conj(), -omega - 0.2, l.conj()),
        ] {
            let got = exponent_signed(z, t);
            assert!(
                (got - want).norm() < 1e-12,
                "{z}, target {t} → {got}, want {want}"
            );
        }
    }
    let oscillator = |zeta: f64, omega: f64| {
        let k = zeta * zeta + omega * omega;
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -k, 2.0 * zeta])
    };
    let mut abar = DMatrix::zeros(4, 4);
    abar.view_mut((0, 0), (2, 2))
        .copy_from(&oscillator(-0.01, 0.73));
    abar.view_mut((2, 2), (2, 2))
        .copy_from(&oscillator(-0.243, 7.535));
    // Mix the coordinates so that the eigenvectors are not unit vectors.
    let t = DMatrix::from_fn(4, 4, |i, j| {
        if i == j {
            1.0
        } else {
            0.1 * (i + 2 * j) as f64
        }
    });
    let abar = &t * abar * t.clone().try_inverse().unwrap();
    let phi = (&abar * two_pi).exp();
    let mults = multipliers(&phi).unwrap();
    let targets = averaged_targets(&abar, &mults).unwrap();
    for (m, t) in mults.iter().zip(&targets) {
        let l = exponent_signed(m.value, *t);
        let expected = [Complex::new(-0.01, 0.73), Complex::new(-0.243, 7.535)];
        assert!(
            expected
                .iter()
                .any(|e| (l - e).norm() < 1e-9 || (l - e.conj()).norm() < 1e-9),
            "{} → {l} (target {t})",
            m.value
        );
    }
}
