//! The section's pitch-rate couple against its strip-theory closed form: the torsion
//! mode alone, in hover with no pitch and no inflow (so the trivial solution q ≡ 0),
//! zero offsets and no profile drag.
//!
//! Derivation. With the AC on the elastic axis the lift acts at the axis and does
//! no work on φ, so the only aerodynamic torsion load is the couple
//! τ = ½ρc²U²·C_m,θ̇·(θ̇c/U) = k c²·C_m,θ̇·U·φ̇ per unit span (blade units, k = ½ρcR/m0 =
//! γ/(6a), U = r in hover, θ̇ = φ̇). For the single mode φ(r)q the equation is
//! M q̈ − (k c² C_m,θ̇ ∫ r φ² dr) q̇ + K q = 0 with M = ∫ m (k_m1² + k_m2²) φ² dr, so
//! its exponent has the real part ζ = k c² C_m,θ̇ ∫ r φ² dr / (2M) per rev, exactly
//! (the mode's propeller and elastic stiffness only set K). Both integrals are taken
//! here by a composite Simpson rule on the mode shape, independent of the rotor's
//! Gauss points.
//!
//! With the AC at x_A ahead of the axis (second test), the lift L = k a U² α acts
//! at x_A and its moment x_A L is the classical pitch–divergence and pitch-damping
//! pair: α = φ − η_α φ̇/U at the angle-of-attack point η_α = x_A − c/2 (three-quarter
//! chord: a nose-up rate moves a point behind the axis down, raising α). So
//! M q̈ + [k a x_A (x_A − c/2) − k c² C_m,θ̇] I₁ q̇ + (K − k a x_A I₂) q = 0 with
//! I₁ = ∫ r φ² dr, I₂ = ∫ r² φ² dr: an AC ahead of the axis softens the mode
//! (divergence) and, while it stays ahead of the three-quarter chord, undamps it;
//! an AC behind does the opposite. K (elastic and propeller) is not needed: it
//! cancels against the x_A = 0 run, |s|² = (K − k a x_A I₂)/M.

use super::common::{simpson, single_exponent, single_mode_model};
use crate::blade::ModeKind;
use crate::rotor::{Conditions, PeriodicState, RotorModel};

fn torsion_only(pitch_rate_moment: f64) -> RotorModel {
    torsion_only_with_ac(pitch_rate_moment, 0.0)
}

/// The same with the aerodynamic centre `x_a` (by R) ahead of the elastic axis.
/// x_A is aerodynamic only, so the mode (computed at zero offsets) stays exact.
fn torsion_only_with_ac(pitch_rate_moment: f64, x_a: f64) -> RotorModel {
    single_mode_model(ModeKind::Torsion, |rotor, blade| {
        rotor.profile_drag = 0.0;
        rotor.pitch_rate_moment = pitch_rate_moment;
        for s in &mut blade.sections {
            s.x_a = x_a;
        }
    })
}

/// About the trivial solution q ≡ 0 of hover with no pitch and no inflow.
fn exponent(model: &RotorModel) -> (f64, f64) {
    single_exponent(
        model,
        &PeriodicState::zeros(1, 4),
        &Conditions::default(),
        ModeKind::Torsion,
    )
}

/// Measured: ζ = −0.6436 per rev at 3.13/rev for C_m,θ̇ = −π/4 (damping ratio 0.2),
/// equal to the closed form to six digits (asserted 1e-5); without the couple the
/// mode is undamped (asserted |ζ| < 1e-8).
#[test]
fn torsion_damping_is_the_pitch_rate_couple_of_strip_theory() {
    let c_m = -std::f64::consts::FRAC_PI_4;
    let model = torsion_only(c_m);
    let s = model.blade.sections[0];
    let phi = |r: f64| model.basis.shape(0, r).phi;
    let inertia = simpson(
        |r| s.mass * (s.k_m1.powi(2) + s.k_m2.powi(2)) * phi(r).powi(2),
        2000,
    );
    let chord = model.rotor.chord();
    let work = simpson(|r| r * phi(r).powi(2), 2000);
    let expected = model.rotor.aero_factor() * chord * chord * c_m * work / (2.0 * inertia);
    let (zeta, omega) = exponent(&model);
    eprintln!("torsion alone: ζ {zeta:.6} (closed form {expected:.6}), ω {omega:.4} per rev");
    assert!(
        (zeta / expected - 1.0).abs() < 1e-5,
        "ζ {zeta} vs closed form {expected}"
    );
    let (undamped, _) = exponent(&torsion_only(0.0));
    assert!(undamped.abs() < 1e-8, "ζ without the couple {undamped}");
}

/// Measured at x_A = ±0.03c with C_m,θ̇ = −π/4: the real part and the shift of
/// |s|² equal the closed form to better than 1e-5 (asserted), with the classical
/// signs (ahead: softer and less damped; behind: stiffer and more damped). At
/// x_A = +0.1c the closed form has K − k a x_A I₂ < 0, divergence: the exponent
/// is real and positive, s = −C/2M + √((C/2M)² − (K − k a x_A I₂)/M), and the
/// Floquet analysis finds that root (asserted 1e-5).
#[test]
fn an_offset_aerodynamic_centre_gives_the_strip_theory_pitch_stiffness_and_damping() {
    let c_m = -std::f64::consts::FRAC_PI_4;
    let reference = torsion_only(c_m);
    let chord = reference.rotor.chord();
    let s = reference.blade.sections[0];
    let phi = |r: f64| reference.basis.shape(0, r).phi;
    let inertia = simpson(
        |r| s.mass * (s.k_m1.powi(2) + s.k_m2.powi(2)) * phi(r).powi(2),
        2000,
    );
    let i1 = simpson(|r| r * phi(r).powi(2), 2000);
    let i2 = simpson(|r| r * r * phi(r).powi(2), 2000);
    let (k, a) = (reference.rotor.aero_factor(), reference.rotor.lift_slope);
    let (zeta0, omega0) = exponent(&reference);
    // K/M = |s|² of the x_A = 0 mode.
    let stiffness0 = zeta0 * zeta0 + omega0 * omega0;
    // −C/2M and the change of K/M for an AC at x_a.
    let closed_form = |x_a: f64| {
        let damping = k * a * x_a * (x_a - 0.5 * chord) * i1 - k * chord * chord * c_m * i1;
        (-damping / (2.0 * inertia), -k * a * x_a * i2 / inertia)
    };
    for x_a_chords in [0.03, -0.03] {
        let x_a = x_a_chords * chord;
        let (zeta, omega) = exponent(&torsion_only_with_ac(c_m, x_a));
        let (expected_zeta, expected_shift) = closed_form(x_a);
        let shift = zeta * zeta + omega * omega - stiffness0;
        eprintln!(
            "x_A {x_a_chords:+}c: ζ {zeta:.6} (closed form {expected_zeta:.6}), |s|² shift {shift:.6} ({expected_shift:.6}), ω {omega:.4}"
        );
        assert!((zeta / expected_zeta - 1.0).abs() < 1e-5, "ζ {zeta}");
        assert!((shift / expected_shift - 1.0).abs() < 1e-5, "shift {shift}");
        assert_eq!(shift < 0.0, x_a > 0.0);
        assert_eq!(zeta > zeta0, x_a > 0.0);
    }
    let x_a = 0.1 * chord;
    let (half_c, shift) = closed_form(x_a);
    assert!(stiffness0 + shift < 0.0, "the closed form does not diverge");
    let expected = half_c + (half_c * half_c - (stiffness0 + shift)).sqrt();
    let (zeta, omega) = exponent(&torsion_only_with_ac(c_m, x_a));
    eprintln!("x_A +0.1c: s {zeta:.6} (closed form {expected:.6}), ω {omega}");
    assert!(omega.abs() < 1e-9 && (zeta / expected - 1.0).abs() < 1e-5);
}
