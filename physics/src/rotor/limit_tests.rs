//! Limits: the very stiff (rigid) blade with uniform inflow against the classical
//! closed forms, and the harmonic-balance Jacobian against differencing.
//!
//! Closed forms: Johnson, "Helicopter Theory" (1980), §5.4 and §5.13 (articulated
//! rotor, ν = 1, zero hinge offset, uniform inflow, first-harmonic flapping):
//!   C_T/σa = θ₀/6 (1 + 3μ²/2) + μθ_1s/4 − λ/4,
//!   β₀ = γ [θ₀/8 (1 + μ²) + μθ_1s/6 − λ/6],
//!   β_1c = [−(8/3)μθ₀ − (1 + 3μ²/2)θ_1s + 2μλ] / (1 − μ²/2),
//!   β_1s = θ_1c − (4/3)μβ₀ / (1 + μ²/2),
//! (re-derived here from β** + β = γ∫r·½(u_T²θ − u_T u_P)dr with
//! u_T = r + μ sin ψ, u_P = λ + rβ* + μβ cos ψ, keeping the first harmonics), and in
//! hover the torque C_Q/σ = λ C_T/σ + c_d0/8.
//!
//! Reverse flow: the closed forms integrate u_T(u_Tθ − u_P) through the reverse-flow
//! circle (r < −μ sin ψ) as if the flow came from the leading edge; our
//! normal force follows the relative wind there (∝ |u_T|(u_Tθ − u_P), the flat-plate
//! sign). At μ = 0.3 this changes C_T by ~10 % at our small test angles, far more
//! than any approximation, so the test compares with the same classical model
//! solved with |u_T| (r-integrals in closed form, ψ by a 720-point rule, a 3×3 linear
//! solve for the first harmonics), after checking that this second path reproduces
//! Johnson's closed forms to 1e-10 when the reverse-flow sign is left out.
//!
//! What still differs, and so sets the tolerances: the classical forms are
//! small-angle (lift normal to the chord instead of the relative wind, cos θ = cos β
//! = 1) and linearize the kinematics. These differences are of second order in θ, β
//! and the inflow angle, so the tests run at small angles (θ₀ = 1.5°, λ = 0.01)
//! where they are ≲ 0.1 %, and check that the difference falls by ~4 when all angles
//! halve: a missing or wrong term of first order would not.

use std::f64::consts::PI;

use nalgebra::DMatrix;

use super::consistency_tests::section;
use super::harmonic::{PeriodicState, balance, periodic_response};
use super::residual::{Conditions, Controls, HubMotion};
use super::testing::rigid_blade_basis;
use super::{Numerics, RotorModel, RotorParams};
use crate::blade::{BladeProperties, ModalBasis};

/// The classical blade is a line: the section's own inertia (k_m ≈ 0.014 in the
/// baseline, 3k_m² ≈ 6e-4 of the flap inertia) is left out of it, so it is made
/// negligible here.
fn line_section() -> crate::blade::Section {
    crate::blade::Section {
        k_m1: 1e-6,
        k_m2: 1e-6,
        ..section()
    }
}

/// The classical rigid blade: the flap mode alone of the rigid basis (ν = 1).
fn flap_only(nu: f64) -> ModalBasis {
    rigid_blade_basis(&line_section(), nu, 5.0, 30.0, 20)
        .single_mode(crate::blade::ModeKind::Flap)
        .unwrap()
}

fn rotor(cd0: f64) -> RotorParams {
    RotorParams {
        profile_drag: cd0,
        alpha_point_chords: 0.0,
        pitch_rate_moment: 0.0,
        ..RotorParams::baseline()
    }
}

struct Classical {
    ct_sa: f64,
    beta_0: f64,
    beta_1c: f64,
    beta_1s: f64,
}

fn classical(gamma: f64, mu: f64, c: &Controls, lambda: f64) -> Classical {
    let beta_0 = gamma * (c.theta_0 / 8.0 * (1.0 + mu * mu) + mu * c.theta_1s / 6.0 - lambda / 6.0);
    Classical {
        ct_sa: c.theta_0 / 6.0 * (1.0 + 1.5 * mu * mu) + mu * c.theta_1s / 4.0 - lambda / 4.0,
        beta_0,
        beta_1c: (-(8.0 / 3.0) * mu * c.theta_0 - (1.0 + 1.5 * mu * mu) * c.theta_1s
            + 2.0 * mu * lambda)
            / (1.0 - 0.5 * mu * mu),
        beta_1s: c.theta_1c - (4.0 / 3.0) * mu * beta_0 / (1.0 + 0.5 * mu * mu),
    }
}

/// The classical rigid flapping model (ν, uniform inflow, linear aerodynamics),
/// solved for the first harmonics; `reverse` uses |u_T| in the lift (see the
/// module doc). Returns (C_T/σa, β₀, β_1c, β_1s).
fn classical_path(
    gamma: f64,
    nu: f64,
    mu: f64,
    c: &Controls,
    lambda: f64,
    reverse: bool,
) -> [f64; 4] {
    let np = 720;
    // Span integrals ½∫r^j·|u_T|/u_T·(r + b)(Ar + B) dr of the moment (j = 1) and thrust (j = 0).
    let integrals = |b: f64, a_: f64, b_: f64| {
        let pm =
            |r: f64| a_ * r.powi(4) / 4.0 + (a_ * b + b_) * r.powi(3) / 3.0 + b * b_ * r * r / 2.0;
        let pt = |r: f64| a_ * r.powi(3) / 3.0 + (a_ * b + b_) * r * r / 2.0 + b * b_ * r;
        let r0 = -b;
        if reverse && r0 > 0.0 && r0 < 1.0 {
            (
                0.5 * (pm(1.0) - 2.0 * pm(r0)),
                0.5 * (pt(1.0) - 2.0 * pt(r0)),
            )
        } else {
            (0.5 * pm(1.0), 0.5 * pt(1.0))
        }
    };
    // Harmonic projections of γM_F and the mean thrust for flapping β.
    let project = |beta: [f64; 3]| {
        let mut g = [0.0; 4];
        for j in 0..np {
            let psi = 2.0 * PI * j as f64 / np as f64;
            let (s, co) = psi.sin_cos();
            let theta = c.theta_0 + c.theta_1c * co + c.theta_1s * s;
            let b = beta[0] + beta[1] * co + beta[2] * s;
            let bd = -beta[1] * s + beta[2] * co;
            let (mf, t) = integrals(mu * s, theta - bd, mu * s * theta - lambda - mu * b * co);
            let w = 1.0 / np as f64;
            g[0] += gamma * mf * w;
            g[1] += 2.0 * gamma * mf * co * w;
            g[2] += 2.0 * gamma * mf * s * w;
            g[3] += t * w;
        }
        let k = [nu * nu, nu * nu - 1.0, nu * nu - 1.0];
        [
            g[0] - k[0] * beta[0],
            g[1] - k[1] * beta[1],
            g[2] - k[2] * beta[2],
            g[3],
        ]
    };
    let g0 = project([0.0; 3]);
    let a = DMatrix::from_fn(3, 3, |i, j| {
        let mut e = [0.0; 3];
        e[j] = 1.0;
        project(e)[i] - g0[i]
    });
    let beta = a
        .lu()
        .solve(&nalgebra::DVector::from_vec(vec![-g0[0], -g0[1], -g0[2]]))
        .unwrap();
    let t = project([beta[0], beta[1], beta[2]])[3];
    [t, beta[0], beta[1], beta[2]]
}

/// Our model's (C_T/σa, β₀, β_1c, β_1s, C_Q/σ) with first-harmonic flapping.
fn ours(mu: f64, c: &Controls, lambda: f64, cd0: f64) -> [f64; 5] {
    ours_nu(1.0, mu, c, lambda, cd0)
}

fn ours_nu(nu: f64, mu: f64, c: &Controls, lambda: f64, cd0: f64) -> [f64; 5] {
    let rp = rotor(cd0);
    let model = RotorModel::new(
        flap_only(nu),
        BladeProperties::uniform(line_section()),
        rp,
        3,
    );
    let numerics = Numerics {
        harmonics: 1,
        ..Numerics::default()
    };
    let cond = Conditions {
        controls: *c,
        hub: HubMotion {
            velocity: [-mu, 0.0, 0.0],
            ..HubMotion::default()
        },
        inflow: lambda,
    };
    let r = periodic_response(&model, &cond, &numerics, None).unwrap();
    // Flap angle β = w' = c_f·q for the rigid mode.
    let slope = model.basis.shapes[0].dw[0];
    let (b0, _) = r.state.harmonic(0, 0);
    let (b1c, b1s) = r.state.harmonic(0, 1);
    let bal = balance(&model, &r.state, &cond, &numerics, false);
    let f = rp.coefficient_factor();
    [
        bal.mean_loads[2] * f / (rp.solidity * rp.lift_slope),
        slope * b0,
        slope * b1c,
        slope * b1s,
        -bal.mean_loads[5] * f / rp.solidity,
    ]
}

fn relative_errors(nu: f64, mu: f64, scale: f64) -> [f64; 4] {
    let deg = PI / 180.0;
    let c = Controls {
        theta_0: 1.5 * deg * scale,
        theta_1c: 0.5 * deg * scale,
        theta_1s: -0.7 * deg * scale,
    };
    let lambda = 0.01 * scale;
    let e = classical_path(5.5, nu, mu, &c, lambda, true);
    let o = ours_nu(nu, mu, &c, lambda, 0.0);
    std::array::from_fn(|i| (o[i] - e[i]).abs() / e[i].abs())
}

/// Every quantity within 0.2 % at the test angles (second-order terms in θ₀ and
/// the inflow angle are ~1e-3 there; measured ≤ 1.03e-3), and, the discriminating
/// part, the difference falling at least as the square of the angles when they
/// halve, above a floor of 2e-5 (the span quadrature of the kink that the
/// reverse-flow boundary puts in the lift, independent of the angles).
fn check_second_order(nu: f64, mu: f64) {
    let big = relative_errors(nu, mu, 1.0);
    let small = relative_errors(nu, mu, 0.5);
    let names = ["C_T/σa", "β₀", "β_1c", "β_1s"];
    for i in 0..4 {
        let (b, s) = (big[i], small[i]);
        assert!(
            b < 2e-3,
            "ν = {nu}, μ = {mu}, {}: relative difference {b:.2e}",
            names[i]
        );
        assert!(
            s < 0.4 * b + 2e-5,
            "ν = {nu}, μ = {mu}, {}: difference not second order ({b:.2e} → {s:.2e})",
            names[i]
        );
    }
}

#[test]
fn rigid_blade_in_hover_matches_classical_thrust_coning_flapping() {
    check_second_order(1.0, 0.0);
}

#[test]
fn rigid_blade_in_forward_flight_matches_classical_closed_forms() {
    check_second_order(1.0, 0.15);
    check_second_order(1.0, 0.3);
}

/// Hover torque: induced plus profile, C_Q/σ = λC_T/σ + c_d0/8 (Johnson §2.4, §5.4).
#[test]
fn rigid_blade_hover_torque_is_induced_plus_profile() {
    let c = Controls {
        theta_0: 1.5 * PI / 180.0,
        ..Controls::default()
    };
    let (lambda, cd0) = (0.01, 0.01);
    let o = ours(0.0, &c, lambda, cd0);
    let a = RotorParams::baseline().lift_slope;
    let expected = lambda * o[0] * a + cd0 / 8.0;
    assert!(
        (o[4] - expected).abs() / expected < 3e-3,
        "{} vs {expected}",
        o[4]
    );
}

/// The harmonic-balance Jacobian assembled from the per-azimuth linearization
/// equals a central difference of the whole balance.
#[test]
fn balance_jacobian_matches_differencing() {
    let s = crate::blade::Section {
        x_i: 0.01,
        x_a: 0.005,
        ..section()
    };
    let model = RotorModel::new(
        rigid_blade_basis(&s, 1.12, 0.73, 3.2, 4),
        BladeProperties::uniform(s),
        RotorParams::baseline(),
        3,
    );
    let numerics = Numerics {
        harmonics: 2,
        azimuth_points: 12,
        central_differences: true,
        ..Numerics::default()
    };
    let cond = Conditions {
        controls: Controls {
            theta_0: 0.1,
            theta_1c: 0.02,
            theta_1s: -0.05,
        },
        hub: HubMotion {
            velocity: [-0.3, 0.0, 0.02],
            angular_velocity: [0.0, 0.01, 0.0],
            ..HubMotion::default()
        },
        inflow: 0.04,
    };
    let mut st = PeriodicState::zeros(3, 2);
    for (i, c) in st.coefficients.iter_mut().enumerate() {
        *c = 0.01 * ((i as f64) * 0.7).sin();
    }
    let b = balance(&model, &st, &cond, &numerics, true);
    let h = 1e-6;
    for i in 0..st.coefficients.len() {
        let (mut p, mut m) = (st.clone(), st.clone());
        p.coefficients[i] += h;
        m.coefficients[i] -= h;
        let bp = balance(&model, &p, &cond, &numerics, false);
        let bm = balance(&model, &m, &cond, &numerics, false);
        let col = (bp.residual - bm.residual) / (2.0 * h);
        let err = (col - b.d_residual_dx.column(i)).amax();
        assert!(err < 1e-7, "column {i}: {err:.2e}");
        for k in 0..6 {
            let d = (bp.mean_loads[k] - bm.mean_loads[k]) / (2.0 * h);
            assert!((d - b.d_loads_dx[(k, i)]).abs() < 1e-7);
        }
    }
}

/// The second classical path reproduces Johnson's closed forms when reverse flow is
/// treated as he does (it is the check that the path itself is right).
#[test]
fn classical_path_reproduces_johnson_closed_forms() {
    let c = Controls {
        theta_0: 0.12,
        theta_1c: 0.02,
        theta_1s: -0.06,
    };
    for mu in [0.0, 0.2, 0.4] {
        let e = classical(5.5, mu, &c, 0.05);
        let p = classical_path(5.5, 1.0, mu, &c, 0.05, false);
        let want = [e.ct_sa, e.beta_0, e.beta_1c, e.beta_1s];
        for i in 0..4 {
            assert!(
                (p[i] - want[i]).abs() < 1e-10,
                "μ = {mu}, {i}: {} vs {}",
                p[i],
                want[i]
            );
        }
    }
}

/// Hub pitch rate q (nose up) in hover, rigid blade ν = 1: the flap equation
/// gains the gyroscopic moment −2q sin ψ (Coriolis of the rotating blade in the
/// pitching hub frame) and the aerodynamic damping term q cos ψ/8 (the blade
/// moves down at −rq cos ψ), so β̈ + β = γ(θ/8 − λ/6 − β̇/8 + q cos ψ/8) − 2q sin ψ,
/// whose first harmonics are β_1c = 16q/γ, β_1s = q (the disk lags the shaft:
/// derived here in our signs). Measured differences ≤ 1.7e-4, from the
/// second-order coupling with θ₀, λ and the coning.
#[test]
fn rigid_blade_pitch_rate_gives_classical_gyroscopic_flapping() {
    let rp = rotor(0.0);
    let model = RotorModel::new(
        flap_only(1.0),
        BladeProperties::uniform(line_section()),
        rp,
        3,
    );
    let numerics = Numerics {
        harmonics: 1,
        ..Numerics::default()
    };
    for q in [0.002, -0.001] {
        let cond = Conditions {
            controls: Controls {
                theta_0: 0.01,
                ..Controls::default()
            },
            hub: HubMotion {
                angular_velocity: [0.0, q, 0.0],
                ..HubMotion::default()
            },
            inflow: 0.005,
        };
        let r = periodic_response(&model, &cond, &numerics, None).unwrap();
        let slope = model.basis.shapes[0].dw[0];
        let (b1c, b1s) = r.state.harmonic(0, 1);
        let (b1c, b1s) = (slope * b1c, slope * b1s);
        let want = (16.0 * q / rp.lock_number, q);
        assert!(
            (b1c - want.0).abs() < 2e-3 * want.0.abs(),
            "β_1c {b1c:.6e} vs {:.6e}",
            want.0
        );
        assert!(
            (b1s - want.1).abs() < 2e-3 * want.1.abs(),
            "β_1s {b1s:.6e} vs {:.6e}",
            want.1
        );
    }
}

/// The spring-restrained rigid blade (ν = 1.12, the hingeless baseline's flap
/// frequency) against the same classical path with ν ≠ 1, where the first
/// harmonics no longer decouple from the aerodynamics (Johnson §5.4 general ν).
#[test]
fn spring_restrained_rigid_blade_matches_classical_general_nu() {
    check_second_order(1.12, 0.0);
    check_second_order(1.12, 0.3);
}
