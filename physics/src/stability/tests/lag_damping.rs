//! The lag mode's aerodynamic damping against strip theory: the first lag mode
//! alone (zero offsets), in hover at a held collective θ₀ and inflow λ, about its
//! steady (drag-lagged) deflection.
//!
//! Derivation. A section meets the air at U_T = r + v̇ (lead positive, the
//! direction of rotation) and U_P = λ (down through the disk). Drag k c_d0 U² acts
//! along the relative air velocity and lift k a U² sin α cos α normal to it,
//! α = θ₀ − atan(U_P/U_T) (k = ½ρcR/m0 = γ/(6a), blade units). Their component
//! toward the leading edge is
//! F(U_T) = −k U [c_d0 U_T + a sin α cos α U_P], U = √(U_T² + U_P²),
//! so the mode v(r)q feels the damping C = −∫ F'(r) v² dr, with F' = ∂F/∂U_T at
//! U_T = r; small angles give the classical −F' = k (2 c_d0 r + a θ₀ λ): profile
//! drag and the rearward tilt of the lift both damp lag. M = ∫ m (v² + k_m2² v'²) dr
//! (the section's chordwise mass yaws with v'), and the exponent's real part is
//! ζ = −C/(2M) per rev. The pitch-rate couple does not act (a yawing chord does
//! not turn about the span axis). Both integrals are composite Simpson sums on the
//! mode shape, independent of the rotor's Gauss points. The steady deflection
//! (the blade lags under drag) changes U_T only at second order in v₀', ~1e-6 here.

use super::common::{simpson, single_exponent, single_mode_model};
use crate::blade::ModeKind;
use crate::rotor::{Conditions, Controls, Numerics, RotorModel, periodic_response};

fn lag_only(profile_drag: f64) -> RotorModel {
    single_mode_model(ModeKind::Lag, |rotor, _| rotor.profile_drag = profile_drag)
}

/// The Floquet exponent of the lag mode about its periodic (here steady) response.
fn exponent(model: &RotorModel, cond: &Conditions) -> (f64, f64) {
    let response = periodic_response(model, cond, &Numerics::default(), None).unwrap();
    single_exponent(model, &response.state, cond, ModeKind::Lag)
}

/// Measured, at θ₀ = 8°, λ = 0.05, c_d0 = 0.01: ζ = −0.0043292/rev at 0.726/rev,
/// the strip-theory closed form to 1e-5 relative (asserted 1e-4; the rest is the
/// second-order effect of the steady deflection); the small-angle
/// k(2c_d0 r + aθ₀λ) is 0.6 % larger. With c_d0 = 0 and λ = 0 the mode is
/// undamped (asserted 1e-9): the Coriolis and centrifugal terms of the implicit
/// inertia are conservative.
#[test]
fn lag_damping_is_the_profile_and_induced_drag_of_strip_theory() {
    let (theta_0, inflow, c_d0) = (8f64.to_radians(), 0.05, 0.01);
    let model = lag_only(c_d0);
    let cond = Conditions {
        controls: Controls {
            theta_0,
            ..Controls::default()
        },
        inflow,
        ..Conditions::default()
    };
    let (k, a) = (model.rotor.aero_factor(), model.rotor.lift_slope);
    let lead_force = |u_t: f64| {
        let u_p = inflow;
        let u = u_t.hypot(u_p);
        let alpha = theta_0 - u_p.atan2(u_t);
        -k * u * (c_d0 * u_t + a * alpha.sin() * alpha.cos() * u_p)
    };
    let slope = |r: f64| {
        let h = 1e-6;
        (lead_force(r + h) - lead_force(r - h)) / (2.0 * h)
    };
    let s = model.blade.sections[0];
    let shape = |r: f64| model.basis.shape(0, r);
    let mass = simpson(
        |r| s.mass * (shape(r).v.powi(2) + s.k_m2.powi(2) * shape(r).dv.powi(2)),
        2000,
    );
    let damping = simpson(|r| -slope(r) * shape(r).v.powi(2), 2000);
    let small_angle = simpson(
        |r| k * (2.0 * c_d0 * r + a * theta_0 * inflow) * shape(r).v.powi(2),
        2000,
    );
    let expected = -damping / (2.0 * mass);
    let (zeta, omega) = exponent(&model, &cond);
    eprintln!(
        "lag alone: ζ {zeta:.7} (closed form {expected:.7}, relative {:.1e}; small angles {:.7}), ω {omega:.4}/rev",
        zeta / expected - 1.0,
        -small_angle / (2.0 * mass)
    );
    assert!(
        (zeta / expected - 1.0).abs() < 1e-4,
        "ζ {zeta} vs closed form {expected}"
    );
    assert!((damping / small_angle - 1.0).abs() < 0.01);

    let (undamped, _) = exponent(&lag_only(0.0), &Conditions::default());
    assert!(undamped.abs() < 1e-9, "ζ without air loads {undamped}");
}
