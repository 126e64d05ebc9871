//! The textbook case: a rigid flapping blade in forward flight (Johnson,
//! Helicopter Theory, 1980, §5.4 and §12.1.2: the flap equation
//! β** + (γ/8)(1 + (4/3)μ sin ψ)β* + [ν² + (γ/8)((4/3)μ cos ψ + μ² sin 2ψ)]β = 0).
//!
//! Derivation, for the line blade (no section inertia), linear lift, no drag,
//! θ = λ = 0 and so the trivial periodic solution β ≡ 0: the flap moment of
//! the aerodynamics in Lock-number units is γ∫₀¹ r·½(u_T²θ − u_T u_P)dr, with
//! u_T = r + μ sin ψ and u_P = λ + rβ* + μβ cos ψ. Linearized about β = 0 it is
//! −(γ/2)[β*∫r²u_T dr + μ cos ψ β∫r u_T dr], which gives Johnson's coefficients.
//! Our lift follows the relative wind through the reverse-flow circle
//! r < a = max(0, −μ sin ψ) (∝ |u_T|u_P, see the rotor's limit tests), so u_T
//! in the two integrals becomes |u_T|:
//!   ∫₀¹ r²|r + b|dr = 1/4 + b/3 + a⁴/6,  ∫₀¹ r|r + b|dr = 1/3 + b/2 + a³/3
//! (b = μ sin ψ; the reverse region contributes 2∫₀ᵃ r²(a − r)dr = a⁴/6 and
//! 2∫₀ᵃ r(a − r)dr = a³/3), so
//!   c(ψ) = (γ/8)(1 + (4/3)μ sin ψ) + (γ/12)a⁴,
//!   k(ψ) = ν² + (γ/8)((4/3)μ cos ψ + μ² sin 2ψ) + (γ/6)μ cos ψ a³.
//! One degree of freedom, so Liouville gives ζ₁ + ζ₂ = −(1/2π)∮c dψ, and with
//! (1/2π)∮a⁴dψ = μ⁴·(1/2)·(3/8) the mean damping is γ/8 + γμ⁴/64: a complex pair
//! has ζ = −γ/16 − γμ⁴/128 exactly. The frequency is checked against an
//! independent Runge–Kutta integration of this 1-DOF equation.

use nalgebra::{DMatrix, Matrix2};

use super::common::rk4_transition;
use crate::blade::{BladeProperties, ModalBasis, ModeKind, Section};
use crate::rotor::testing::rigid_blade_basis;
use crate::rotor::{Conditions, HubMotion, PeriodicState, RotorModel, RotorParams};
use crate::stability::{StabilityOptions, references, stability};

const GAMMA: f64 = 5.5;

fn line_section() -> Section {
    Section {
        mass: 1.0,
        ei_flap: 0.0,
        ei_lag: 0.0,
        gj: 0.0,
        x_i: 0.0,
        x_a: 0.0,
        k_m1: 1e-6,
        k_m2: 1e-6,
    }
}

/// The rigid flap mode alone (w = c·r, mass-normalized), on `elements` span
/// elements (3 Gauss points each).
fn flap_model(nu: f64, elements: usize) -> RotorModel {
    let b: ModalBasis = rigid_blade_basis(&line_section(), nu, 5.0, 30.0, elements)
        .single_mode(ModeKind::Flap)
        .unwrap();
    let rotor = RotorParams {
        lock_number: GAMMA,
        profile_drag: 0.0,
        alpha_point_chords: 0.0,
        pitch_rate_moment: 0.0,
        ..RotorParams::baseline()
    };
    RotorModel::new(b, BladeProperties::uniform(line_section()), rotor, 3)
}

/// The classical equation above as ẋ = A(ψ)x.
fn classical(nu: f64, mu: f64, psi: f64) -> DMatrix<f64> {
    let (s, c) = psi.sin_cos();
    let a = (-mu * s).max(0.0);
    let damping = GAMMA / 8.0 * (1.0 + 4.0 / 3.0 * mu * s) + GAMMA / 12.0 * a.powi(4);
    let stiffness = nu * nu
        + GAMMA / 8.0 * (4.0 / 3.0 * mu * c + mu * mu * (2.0 * psi).sin())
        + GAMMA / 6.0 * mu * c * a.powi(3);
    DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -stiffness, -damping])
}

/// ζ and ω (per rev) of the classical equation, by RK4 with many steps.
fn classical_exponent(nu: f64, mu: f64) -> (f64, f64) {
    let phi = rk4_transition(|psi| classical(nu, mu, psi), 20_000);
    let m = Matrix2::new(phi[(0, 0)], phi[(0, 1)], phi[(1, 0)], phi[(1, 1)]);
    let ev = m.complex_eigenvalues();
    assert!(
        ev[0].im.abs() > 1e-6,
        "classical multipliers are real: {ev:?}"
    );
    // The branch rule of the analysis: nearest the damped frequency √(ν² − ζ²).
    let zeta = ev[0].norm().ln() / (2.0 * std::f64::consts::PI);
    let l = crate::stability::floquet::exponent(ev[0], (nu * nu - zeta * zeta).sqrt());
    (l.re, l.im)
}

fn ours(nu: f64, mu: f64, elements: usize, options: &StabilityOptions) -> (f64, f64) {
    let model = flap_model(nu, elements);
    let cond = Conditions {
        hub: HubMotion {
            velocity: [-mu, 0.0, 0.0],
            ..HubMotion::default()
        },
        ..Conditions::default()
    };
    let state = PeriodicState::zeros(1, 4);
    let r = stability(
        &model,
        &state,
        &cond,
        &references(&model.basis),
        1.0,
        options,
    )
    .unwrap();
    let e = &r.exponents[0];
    assert_eq!((e.kind, e.ordinal), (ModeKind::Flap, 1));
    (e.real_per_rev, e.imag_per_rev)
}

/// ζ = −γ/16 − γμ⁴/128 for the complex flap pair, and ω as the classical
/// equation's. What limits the agreement is the span quadrature of the kink of
/// |u_T| at the reverse-flow boundary (3 Gauss points per element), so the
/// check is run on two meshes: within 2e-7 on 100 elements (measured ≤ 4.3e-8),
/// and the difference
/// shrinks with the element size. Without the reverse-flow term the real part
/// would differ by γμ⁴/128 = 3.5e-4 at μ = 0.3.
#[test]
fn rigid_flapping_has_the_classical_exponents() {
    let options = StabilityOptions {
        azimuth_samples: 64,
        steps_per_rev: 64,
        ..StabilityOptions::default()
    };
    for (nu, mu) in [(1.0f64, 0.0f64), (1.0, 0.3), (1.12, 0.2), (1.12, 0.4)] {
        let zeta = -GAMMA / 16.0 - GAMMA * mu.powi(4) / 128.0;
        let (cz, cw) = classical_exponent(nu, mu);
        assert!(
            (cz - zeta).abs() < 1e-9,
            "ν {nu}, μ {mu}: RK4 path ζ {cz} vs {zeta}"
        );
        let coarse = ours(nu, mu, 20, &options);
        let fine = ours(nu, mu, 100, &options);
        let err = |o: (f64, f64)| (o.0 - zeta).abs().max((o.1 - cw).abs());
        assert!(
            err(fine) < 2e-7,
            "ν {nu}, μ {mu}: ours {fine:?}, classical ({zeta}, {cw})"
        );
        assert!(
            mu == 0.0 || err(fine) < err(coarse),
            "ν {nu}, μ {mu}: no quadrature convergence ({:.2e} → {:.2e})",
            err(coarse),
            err(fine)
        );
    }
}
