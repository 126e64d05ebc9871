//! Eigen solver and mode identification against hand-expanded characteristic
//! polynomials, the classical hover factorization, and axis invariance.
//!
//! A comparison with a published helicopter data set (derivatives with their published
//! eigenvalues) is still owed: none could be retrieved here. The checks below use paths
//! independent of the matrix code instead.

use nalgebra::{Complex, Matrix2, Matrix4};

use crate::flight::derivatives::{LongitudinalDerivatives, STANDARD_GRAVITY};
use crate::flight::longitudinal::{LongitudinalModel, TrimCondition};
use crate::flight::modes::*;

const G: f64 = STANDARD_GRAVITY;

/// Coefficients c3..c0 of s⁴ + c3 s³ + c2 s² + c1 s + c0 = det(sI − F) for level flight
/// in stability axes (Θe = 0, W_e = 0) with M_ẇ = 0, expanded by hand along the θ
/// column: det = s·det(sI − A3) + g(M_u s − M_u Z_w + Z_u M_w), with
/// A3 = [[X_u, X_w, X_q], [Z_u, Z_w, Z_q + U], [M_u, M_w, M_q]].
fn hand_characteristic_polynomial(d: &LongitudinalDerivatives, u: f64) -> [f64; 4] {
    let a = [
        [d.x_u, d.x_w, d.x_q],
        [d.z_u, d.z_w, d.z_q + u],
        [d.m_u, d.m_w, d.m_q],
    ];
    let tr = a[0][0] + a[1][1] + a[2][2];
    let minors = a[0][0] * a[1][1] - a[0][1] * a[1][0] + a[0][0] * a[2][2] - a[0][2] * a[2][0]
        + a[1][1] * a[2][2]
        - a[1][2] * a[2][1];
    let det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
        - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
        + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    [
        -tr,
        minors,
        -det + G * d.m_u,
        G * (d.z_u * d.m_w - d.m_u * d.z_w),
    ]
}

/// Vieta: coefficients of ∏(s − λ_k).
fn polynomial_from_roots(l: &[Complex<f64>; 4]) -> [f64; 4] {
    let mut c = [
        Complex::new(1.0, 0.0),
        Complex::new(0.0, 0.0),
        Complex::new(0.0, 0.0),
        Complex::new(0.0, 0.0),
        Complex::new(0.0, 0.0),
    ];
    for (n, root) in l.iter().enumerate() {
        for k in (1..=n + 1).rev() {
            let prev = c[k - 1];
            c[k] -= *root * prev;
        }
    }
    for z in &c {
        assert!(
            z.im.abs() < 1e-9 * (1.0 + z.re.abs()),
            "complex coefficient {z}"
        );
    }
    [c[1].re, c[2].re, c[3].re, c[4].re]
}

fn forward_flight() -> (LongitudinalDerivatives, f64) {
    // Helicopter-like magnitudes at about 60 m/s; an illustrative set, not a published one.
    let d = LongitudinalDerivatives {
        x_u: -0.022,
        x_w: 0.035,
        x_q: 0.45,
        z_u: -0.11,
        z_w: -0.85,
        z_q: 1.1,
        m_u: 0.011,
        m_w: 0.015,
        m_q: -2.2,
        m_wdot: 0.0,
        x_theta_1s: -9.2,
        z_theta_1s: -4.5,
        m_theta_1s: -21.0,
        x_theta_0: 2.5,
        z_theta_0: -92.0,
        m_theta_0: 1.8,
    };
    (d, 60.0)
}

fn level(v: f64) -> TrimCondition {
    TrimCondition {
        flight_speed_m_s: v,
        pitch_attitude_rad: 0.0,
    }
}

#[test]
fn eigenvalues_reproduce_the_hand_expanded_characteristic_polynomial() {
    let (d, v) = forward_flight();
    let model = LongitudinalModel::new(&d, level(v)).unwrap();
    let got = polynomial_from_roots(&eigenvalues(&model.f).unwrap());
    let want = hand_characteristic_polynomial(&d, v);
    for k in 0..4 {
        assert!(
            (got[k] - want[k]).abs() < 1e-11 * (1.0 + want[k].abs()),
            "c{}: {} vs {}",
            3 - k,
            got[k],
            want[k]
        );
    }
}

#[test]
fn hover_factorizes_into_heave_and_the_classical_cubic() {
    // In hover with the couplings X_w, Z_u, M_w, Z_q and X_q zero, det(sI − F) =
    // (s − Z_w)(s³ − (X_u + M_q)s² + X_u M_q s + g M_u): heave subsidence Z_w, and the
    // classical hover cubic of speed stability and pitch damping (an unstable phugoid
    // oscillation and a pitch subsidence for M_u > 0).
    let d = LongitudinalDerivatives {
        x_u: -0.03,
        z_w: -0.33,
        m_u: 0.045,
        m_q: -3.1,
        x_theta_1s: -9.8,
        z_theta_1s: -0.5,
        m_theta_1s: -26.0,
        ..Default::default()
    };
    let model = LongitudinalModel::new(&d, level(0.0)).unwrap();
    let modes = identify_modes(&model).unwrap();
    // The cubic's roots from its own companion matrix, an independent eigen problem.
    let cubic = nalgebra::Matrix3::new(
        d.x_u + d.m_q,
        -d.x_u * d.m_q,
        -G * d.m_u,
        1.0,
        0.0,
        0.0,
        0.0,
        1.0,
        0.0,
    );
    let cubic_roots = cubic.complex_eigenvalues();
    let complex_cubic: Vec<_> = cubic_roots.iter().filter(|z| z.im.abs() > 1e-9).collect();
    let real_cubic = cubic_roots.iter().find(|z| z.im.abs() <= 1e-9).unwrap().re;
    assert_eq!(complex_cubic.len(), 2);
    let p = modes.phugoid;
    assert!(p.oscillatory);
    assert!((p.roots[0].re - complex_cubic[0].re).abs() < 1e-12);
    assert!((p.roots[0].im - complex_cubic[0].im.abs()).abs() < 1e-12);
    assert!(
        p.roots[0].re > 0.0,
        "hover phugoid should be unstable: {p:?}"
    );
    let s = modes.short_period;
    assert!(!s.oscillatory);
    let mut sp = [s.roots[0].re, s.roots[1].re];
    sp.sort_by(f64::total_cmp);
    let mut expect = [d.z_w, real_cubic];
    expect.sort_by(f64::total_cmp);
    assert!(
        (sp[0] - expect[0]).abs() < 1e-12 && (sp[1] - expect[1]).abs() < 1e-12,
        "{sp:?} vs {expect:?}"
    );
    // Physical order: the phugoid is slower than the pitch subsidence.
    assert!(
        p.natural_frequency_rad_s < real_cubic.abs(),
        "{p:?} vs {real_cubic}"
    );
    assert!(
        modes.identification_margin > 0.3,
        "{}",
        modes.identification_margin
    );
}

/// Derivatives rotated from body axes at incidence α into stability axes (x along V):
/// velocities and forces rotate by R = [[cos α, sin α], [−sin α, cos α]].
fn to_stability_axes(d: &LongitudinalDerivatives, alpha: f64) -> LongitudinalDerivatives {
    assert_eq!(
        d.m_wdot, 0.0,
        "M_ẇ would create an M_u̇ term in stability axes"
    );
    let (s, c) = alpha.sin_cos();
    let r = Matrix2::new(c, s, -s, c);
    let a = r * Matrix2::new(d.x_u, d.x_w, d.z_u, d.z_w) * r.transpose();
    let xq = r * nalgebra::Vector2::new(d.x_q, d.z_q);
    let mu = nalgebra::RowVector2::new(d.m_u, d.m_w) * r.transpose();
    let t1 = r * nalgebra::Vector2::new(d.x_theta_1s, d.z_theta_1s);
    let t0 = r * nalgebra::Vector2::new(d.x_theta_0, d.z_theta_0);
    LongitudinalDerivatives {
        x_u: a[(0, 0)],
        x_w: a[(0, 1)],
        z_u: a[(1, 0)],
        z_w: a[(1, 1)],
        x_q: xq[0],
        z_q: xq[1],
        m_u: mu[0],
        m_w: mu[1],
        x_theta_1s: t1[0],
        z_theta_1s: t1[1],
        x_theta_0: t0[0],
        z_theta_0: t0[1],
        ..*d
    }
}

fn sorted(mut l: [Complex<f64>; 4]) -> [Complex<f64>; 4] {
    l.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    l
}

#[test]
fn eigenvalues_do_not_depend_on_the_axes() {
    // Body axes at a nose-down attitude vs stability axes: same motion, same roots.
    // This exercises the g cos Θe, g sin Θe and W_e terms that Eq. (1) prints wrongly.
    let (d, v) = forward_flight();
    let theta_e = -0.08;
    let body = LongitudinalModel::new(
        &d,
        TrimCondition {
            flight_speed_m_s: v,
            pitch_attitude_rad: theta_e,
        },
    )
    .unwrap();
    let stab = LongitudinalModel::new(&to_stability_axes(&d, theta_e), level(v)).unwrap();
    let (a, b) = (
        sorted(eigenvalues(&body.f).unwrap()),
        sorted(eigenvalues(&stab.f).unwrap()),
    );
    for k in 0..4 {
        assert!((a[k] - b[k]).norm() < 1e-10, "{:?} vs {:?}", a, b);
    }
    // And the identification agrees.
    let (mb, ms) = (
        identify_modes(&body).unwrap(),
        identify_modes(&stab).unwrap(),
    );
    assert!((mb.phugoid_real_part() - ms.phugoid_real_part()).abs() < 1e-10);
}

#[test]
fn forward_flight_modes_are_physically_ordered() {
    let (d, v) = forward_flight();
    let modes = identify_modes(&LongitudinalModel::new(&d, level(v)).unwrap()).unwrap();
    let (p, s) = (modes.phugoid, modes.short_period);
    let p_freq = p.natural_frequency_rad_s;
    let s_freq = s.natural_frequency_rad_s;
    assert!(p_freq < 0.5 * s_freq, "phugoid {p:?} short period {s:?}");
    assert!(p.phugoid_participation.iter().all(|&x| x > 0.8), "{p:?}");
    assert!(
        s.phugoid_participation
            .iter()
            .all(|&x| x < p.phugoid_participation[0]),
        "{s:?}"
    );
    assert!(modes.identification_margin > 0.0);
}

#[test]
fn an_overdamped_phugoid_of_two_real_roots_is_still_found() {
    // Strong drag damping X_u splits the phugoid into two real roots (approximately
    // s² − X_u s − g Z_u/U = 0), with an oscillatory short period (M_w < 0).
    let d = LongitudinalDerivatives {
        x_u: -1.0,
        z_u: -0.1,
        z_w: -1.2,
        m_w: -0.05,
        m_q: -2.0,
        ..Default::default()
    };
    let modes = identify_modes(&LongitudinalModel::new(&d, level(60.0)).unwrap()).unwrap();
    assert!(!modes.phugoid.oscillatory, "{modes:?}");
    assert!(modes.short_period.oscillatory, "{modes:?}");
    // The real pair is the speed/attitude motion, and its least stable root is ζ_P.
    let (p, sp) = (modes.phugoid, modes.short_period);
    assert!(p.phugoid_participation.iter().all(|&x| x > 0.8), "{p:?}");
    assert!(sp.phugoid_participation.iter().all(|&x| x < 0.5), "{sp:?}");
    assert!(p.roots[0].re >= p.roots[1].re);
    assert_eq!(modes.phugoid_real_part(), modes.phugoid.roots[0].re);
}

#[test]
fn four_real_roots_pair_by_eigenvector() {
    // Decoupled: speed mode X_u and pitch θ/q mode (u, θ family) vs heave Z_w and a
    // second heave-like root; the phugoid pair must be the u/θ roots.
    let mut f = Matrix4::zeros();
    f[(0, 0)] = -0.3; // u
    f[(1, 1)] = -0.6; // w
    f[(2, 3)] = 1.0; // θ̇ = q
    f[(3, 3)] = -0.9; // q̇ = M_q q (θ root at 0)
    f[(1, 3)] = 2.0; // w driven by q: couples the q root into w
    let lambdas = eigenvalues(&f).unwrap();
    let roots = lambdas.map(|l| {
        let v = eigenvector(&f, l).unwrap();
        (l, phugoid_participation(&v, 10.0))
    });
    let modes = identify_from_roots(roots).unwrap();
    let mut p: Vec<f64> = modes.phugoid.roots.iter().map(|r| r.re).collect();
    p.sort_by(f64::total_cmp);
    assert!(
        (p[0] + 0.3).abs() < 1e-12 && p[1].abs() < 1e-12,
        "{modes:?}"
    );
}

#[test]
fn eigenvectors_satisfy_the_eigen_equation() {
    let (d, v) = forward_flight();
    let model = LongitudinalModel::new(&d, level(v)).unwrap();
    let fc = model.f.map(|x| Complex::new(x, 0.0));
    for l in eigenvalues(&model.f).unwrap() {
        let x = eigenvector(&model.f, l).unwrap();
        let r = fc * x - x * l;
        assert!(
            r.norm() < 1e-10 * (1.0 + l.norm()),
            "λ {l}: residual {}",
            r.norm()
        );
        assert!((x.norm() - 1.0).abs() < 1e-12);
    }
}
