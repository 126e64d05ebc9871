//! T_F by the closed form (Eqs. 9-12) and by the exact four-state response, each
//! against a classical RK4 integration of the same equations.

use nalgebra::{Vector2, Vector4};

use crate::flight::cyclic_response::*;
use crate::flight::derivatives::{LongitudinalDerivatives, STANDARD_GRAVITY};
use crate::flight::longitudinal::{LongitudinalModel, TrimCondition};

const G: f64 = STANDARD_GRAVITY;

/// RK4 integration of ẇ = Z_w w + U q + Z_θ, q̇ = M_w w + M_q q from rest; returns the
/// first t > 0 where n̈ = −Z_w ẅ/g changes sign (linear interpolation), if before t_end.
fn integrate_short_period(sp: &ShortPeriodModel, h: f64, t_end: f64) -> Option<f64> {
    let a = sp.matrix();
    let b = Vector2::new(sp.z_theta_1s, 0.0);
    let rhs = |x: Vector2<f64>| a * x + b;
    let n_ddot = |x: Vector2<f64>| {
        let xdot = rhs(x);
        let w_ddot = sp.z_w * xdot[0] + sp.u_e * xdot[1];
        -sp.z_w * w_ddot / G
    };
    let mut x = Vector2::zeros();
    let mut prev = n_ddot(x);
    let mut t = 0.0;
    while t < t_end {
        let k1 = rhs(x);
        let k2 = rhs(x + k1 * (h / 2.0));
        let k3 = rhs(x + k2 * (h / 2.0));
        let k4 = rhs(x + k3 * h);
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        t += h;
        let now = n_ddot(x);
        if now.signum() != prev.signum() && prev != 0.0 {
            return Some(t - h * now / (now - prev));
        }
        prev = now;
    }
    None
}

fn derivatives_of(sp: &ShortPeriodModel) -> LongitudinalDerivatives {
    LongitudinalDerivatives {
        z_w: sp.z_w,
        m_w: sp.m_w,
        m_q: sp.m_q,
        z_theta_1s: sp.z_theta_1s,
        ..Default::default()
    }
}

fn closed_form(sp: &ShortPeriodModel) -> ClosedFormResponse {
    ClosedFormResponse::new(&derivatives_of(sp), sp.eigenvalues())
}

fn check_against_integration(sp: ShortPeriodModel, expect_crossing: bool) -> Option<f64> {
    let cf = closed_form(&sp);
    let closed = cf.first_zero_crossing();
    let numeric = integrate_short_period(&sp, 1e-3, 30.0);
    match (closed, numeric) {
        (Some(c), Some(n)) => {
            eprintln!(
                "closed form {c:.9} s, RK4 (h = 1 ms) {n:.9} s, diff {:.2e} s",
                c - n
            );
            assert!((c - n).abs() < 1e-3, "closed {c} vs integrated {n}");
            // Measured agreement is far better than the 1e-3 s requirement.
            assert!((c - n).abs() < 1e-5, "closed {c} vs integrated {n}");
        }
        (None, None) => {}
        other => panic!("closed form and integration disagree on existence: {other:?}"),
    }
    assert_eq!(closed.is_some(), expect_crossing);
    closed
}

#[test]
fn closed_form_matches_integration_for_a_complex_short_period() {
    let sp = ShortPeriodModel {
        z_w: -0.8,
        m_w: -0.03,
        m_q: -2.5,
        u_e: 60.0,
        z_theta_1s: -5.0,
    };
    assert!(sp.eigenvalues()[0].im > 0.0);
    let t = check_against_integration(sp, true).unwrap();
    assert!(t > 0.0 && t < 3.0, "{t}");
}

#[test]
fn closed_form_matches_integration_for_two_real_roots_with_inflexion() {
    // |Z_w| > |M_q| and both roots below −Γ: a1 and a2 of opposite sign, one crossing.
    let sp = ShortPeriodModel {
        z_w: -3.0,
        m_w: -0.5 / 60.0,
        m_q: -1.0,
        u_e: 60.0,
        z_theta_1s: -5.0,
    };
    let l = sp.eigenvalues();
    assert!(l[0].im == 0.0 && l[0].re < -1.0 && l[1].re < -1.0, "{l:?}");
    check_against_integration(sp, true);
}

#[test]
fn two_real_roots_of_a_hingeless_rotor_have_no_inflexion() {
    // M_w > 0 (hingeless rotor), |Z_w| < |M_q|: the paper's "no inflexion" case.
    let sp = ShortPeriodModel {
        z_w: -0.8,
        m_w: 0.02,
        m_q: -2.5,
        u_e: 60.0,
        z_theta_1s: -5.0,
    };
    assert_eq!(sp.eigenvalues()[0].im, 0.0);
    check_against_integration(sp, false);
    let r = closed_form(&sp).inflexion(2.0, 10.0, 5.0);
    assert_eq!(r.t_f_s, 5.0);
    assert!(r.n_ddot_initial_per_s2 > 0.0 && r.n_ddot_at_limit_per_s2 > 0.0);
}

#[test]
fn unstable_real_root_is_handled() {
    let sp = ShortPeriodModel {
        z_w: -0.8,
        m_w: 0.06,
        m_q: -2.5,
        u_e: 60.0,
        z_theta_1s: -5.0,
    };
    assert!(sp.eigenvalues()[0].re > 0.0);
    check_against_integration(sp, closed_form(&sp).first_zero_crossing().is_some());
}

#[test]
fn double_root_limit_is_continuous() {
    // Z_w = −3, M_q = −1, U M_w = −1: λ = −2 twice, crossing at (Γ − 4)/(2(Γ − 2)) = 1.5 s.
    let sp = ShortPeriodModel {
        z_w: -3.0,
        m_w: -1.0 / 60.0,
        m_q: -1.0,
        u_e: 60.0,
        z_theta_1s: -5.0,
    };
    let t = closed_form(&sp).first_zero_crossing().unwrap();
    assert!((t - 1.5).abs() < 1e-6, "{t}");
    assert!((integrate_short_period(&sp, 1e-3, 30.0).unwrap() - 1.5).abs() < 1e-5);
    // Split the root slightly either way (complex, then real): T_F moves continuously.
    for dm in [1e-6, -1e-6] {
        let near = ShortPeriodModel {
            m_w: sp.m_w + dm / 60.0,
            ..sp
        };
        let tn = closed_form(&near).first_zero_crossing().unwrap();
        assert!((tn - 1.5).abs() < 1e-3, "dm {dm}: {tn}");
    }
}

fn four_state() -> (LongitudinalDerivatives, TrimCondition) {
    let d = LongitudinalDerivatives {
        x_u: -0.025,
        x_w: 0.04,
        x_q: 0.6,
        z_u: -0.08,
        z_w: -0.75,
        z_q: 0.9,
        m_u: 0.012,
        m_w: 0.018,
        m_q: -2.4,
        m_wdot: 0.002,
        x_theta_1s: -9.5,
        z_theta_1s: -3.0,
        m_theta_1s: -22.0,
        x_theta_0: 2.0,
        z_theta_0: -95.0,
        m_theta_0: 1.5,
    };
    (
        d,
        TrimCondition {
            flight_speed_m_s: 65.0,
            pitch_attitude_rad: -0.04,
        },
    )
}

/// RK4 of ẏ = F y + G from rest, n̈ = C F ẏ; first sign change before t_end and n̈(t_at).
fn integrate_four_state(
    model: &LongitudinalModel,
    d: &LongitudinalDerivatives,
    h: f64,
    t_end: f64,
    t_at: f64,
) -> (Option<f64>, f64) {
    let (c, _) = model.load_factor_output(d);
    let g = model.g_theta_1s();
    let rhs = |y: Vector4<f64>| model.f * y + g;
    let n_ddot = |y: Vector4<f64>| (c * model.f * rhs(y))[0];
    let (mut y, mut t, mut prev) = (Vector4::zeros(), 0.0, n_ddot(Vector4::zeros()));
    let (mut crossing, mut at) = (None, f64::NAN);
    let steps = (t_end / h).round() as usize;
    for k in 1..=steps {
        let k1 = rhs(y);
        let k2 = rhs(y + k1 * (h / 2.0));
        let k3 = rhs(y + k2 * (h / 2.0));
        let k4 = rhs(y + k3 * h);
        y += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        t = k as f64 * h;
        let now = n_ddot(y);
        if crossing.is_none() && prev != 0.0 && now.signum() != prev.signum() {
            crossing = Some(t - h * now / (now - prev));
        }
        if (t - t_at).abs() < 0.5 * h {
            at = now;
        }
        prev = now;
    }
    let _ = t;
    (crossing, at)
}

#[test]
fn four_state_response_matches_integration() {
    let (d, trim) = four_state();
    let model = LongitudinalModel::new(&d, trim).unwrap();
    let full = FullStepResponse::new(&model, &d);
    let (numeric, at2) = integrate_four_state(&model, &d, 1e-3, 10.0, 2.0);
    let exact = full.first_zero_crossing(10.0);
    let (e, n) = (exact.expect("this model inflects"), numeric.unwrap());
    assert!((e - n).abs() < 1e-5, "exact {e} vs integrated {n}");
    let v = full.n_ddot(2.0);
    assert!((v - at2).abs() < 1e-8 * v.abs().max(1e-3), "{v} vs {at2}");
}

#[test]
fn four_state_reduces_to_the_closed_form_when_decoupled() {
    // No speed or attitude coupling into w, q; no Z_q, M_ẇ or cyclic moment: the
    // four-state n̈ must be Eq. (9) with the two-state roots.
    let (mut d, _) = four_state();
    (d.z_u, d.m_u, d.z_q, d.m_wdot, d.m_theta_1s) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let trim = TrimCondition {
        flight_speed_m_s: 65.0,
        pitch_attitude_rad: 0.0,
    };
    let model = LongitudinalModel::new(&d, trim).unwrap();
    let full = FullStepResponse::new(&model, &d);
    let sp = ShortPeriodModel::from_derivatives(&d, &trim);
    let cf = ClosedFormResponse::new(&d, sp.eigenvalues());
    for t in [0.1, 0.7, 2.0, 4.5] {
        let (a, b) = (full.n_ddot(t), cf.n_ddot(t));
        assert!(
            (a - b).abs() < 1e-10 * a.abs().max(1e-6),
            "t {t}: {a} vs {b}"
        );
    }
    match (full.first_zero_crossing(10.0), cf.first_zero_crossing()) {
        (Some(a), Some(b)) => assert!((a - b).abs() < 1e-9, "{a} vs {b}"),
        (None, None) => {}
        other => panic!("{other:?}"),
    }
}

#[test]
fn cyclic_moment_makes_the_full_response_inflect_where_eq9_cannot() {
    // Hingeless-rotor-like short period with two real roots (M_w > 0): Eq. (9) has no
    // inflexion; the full response, driven mainly by M_θ1s, turns concave downward
    // early as the pitch rate builds and settles (`docs/physics.md` §9.4).
    let (mut d, trim) = four_state();
    d.m_w = 0.02;
    let model = LongitudinalModel::new(&d, trim).unwrap();
    let sp = ShortPeriodModel::from_derivatives(&d, &trim);
    assert_eq!(sp.eigenvalues()[0].im, 0.0);
    let closed = ClosedFormResponse::new(&d, sp.eigenvalues()).inflexion(2.0, 10.0, 5.0);
    let full = FullStepResponse::new(&model, &d).inflexion(2.0, 10.0, 5.0);
    assert!(closed.first_zero_crossing_s.is_none());
    let t = full.first_zero_crossing_s.expect("full response inflects");
    assert!(t < 2.0, "{t}");
    assert!(full.n_ddot_at_limit_per_s2 < 0.0);
}
