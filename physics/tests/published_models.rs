//! The four-state model builder, the eigen solver and the mode identification against
//! published helicopter models with known characteristic equations: Prouty's example
//! helicopter in hover and at 115 kt.
//!
//! Source: R. W. Prouty, *Helicopter Performance, Stability and Control*, Chapter 9,
//! as transcribed (derivative totals, inertias, printed characteristic equations and
//! roots, page numbers) in the public repository `Louis-Kevin-Preira/prouty-helicopter-design`:
//! `tests/stability/test_g4_longitudinal.py` (hover, Table 9.4 and pp. 597-598),
//! `tests/stability/test_g7_longitudinal.py` (115 kt, Table 9.16 and p. 617),
//! `src/prouty/stability/long_matrix_ff_comp.py` (the p. 614 matrix layout) and
//! `docs/validation_stability.md` (the 2-DOF hover cubic and roots of pp. 598-602, the
//! transcriber's audit). Every number below is from those files; none is ours.
//!
//! Prouty writes X, Z, M in lb, ft, slug with z down and the inertia terms on the left
//! (−m ẍ, (dZ/dz̈ − m) z̈, −I_yy θ̈). Per unit mass or inertia his entries are our body-axis
//! derivatives: X_u = (dX/dẋ)/m, X_w = (dX/dż)/m, X_q = (dX/dq)/m, likewise Z, and
//! M_u = (dM/dẋ)/I_yy, M_w = (dM/dż)/I_yy, M_ẇ = (dM/dz̈)/I_yy, M_q = (dM/dq)/I_yy. We
//! convert to SI (ft = 0.3048 m exactly). His gravity is 32.2 ft/s² = 9.8146 m/s², ours
//! 9.80665 m/s²: 0.08 % on the gravity terms, below every printed digit used here.

use nalgebra::{Complex, Matrix4};
use rotor_physics::flight::modes::eigenvalues;
use rotor_physics::flight::{
    LongitudinalDerivatives, LongitudinalModel, TrimCondition, identify_modes,
};

const FT: f64 = 0.3048;
/// Prouty's example helicopter: G.W. = 20,000 lb, g = 32.2 ft/s² (slug), I_yy =
/// 40,000 slug ft² (both confirmed by the −621 s² and −40,000 s² of Table 9.20).
const MASS_SLUG: f64 = 20000.0 / 32.2;
const I_YY_SLUG_FT2: f64 = 40000.0;

/// One of Prouty's cases in his units: the derivative totals as listed in the
/// transcription, and the trim speed and attitude his matrix uses.
#[derive(Clone, Copy)]
struct ProutyCase {
    /// dX/dẋ, dX/dż, dX/dq, dZ/dẋ, dZ/dż, dZ/dq, dM/dẋ, dM/dż, dM/dz̈, dM/dq
    /// (lb s/ft, lb s/rad, lb s, lb s², ft lb s/rad).
    derivatives: [f64; 10],
    /// V̄ (ft/s).
    speed_ft_s: f64,
    /// Θ̄ (rad).
    theta_bar: f64,
}

impl ProutyCase {
    /// Our derivatives and trim for Prouty's matrix (Table 9.19 layout). His matrix is
    /// small-angle: the trim attitude enters only through the −m V̄ Θ̄ of the X row's q
    /// column; the cos Θ̄ on gravity and on V̄ and the Z-row gravity term −g sin Θ̄ θ of our
    /// body axes are not in it. So we build it at Θe = 0 with −V̄ Θ̄ moved into X_q, which
    /// makes our F exactly his matrix divided by m and I_yy.
    fn model(&self) -> (LongitudinalDerivatives, LongitudinalModel) {
        let [xu, xw, xq, zu, zw, zq, mu, mw, mwdot, mq] = self.derivatives;
        let (m, i) = (MASS_SLUG, I_YY_SLUG_FT2);
        let d = LongitudinalDerivatives {
            x_u: xu / m,
            x_w: xw / m,
            x_q: (xq / m - self.speed_ft_s * self.theta_bar) * FT,
            z_u: zu / m,
            z_w: zw / m,
            z_q: zq / m * FT,
            m_u: mu / i / FT,
            m_w: mw / i / FT,
            m_q: mq / i,
            m_wdot: mwdot / i / FT,
            x_theta_1s: 0.0,
            z_theta_1s: 0.0,
            m_theta_1s: 0.0,
            x_theta_0: 0.0,
            z_theta_0: 0.0,
            m_theta_0: 0.0,
        };
        let trim = TrimCondition {
            flight_speed_m_s: self.speed_ft_s * FT,
            pitch_attitude_rad: 0.0,
        };
        (d, LongitudinalModel::new(&d, trim).unwrap())
    }
}

/// The spread of `f` that the rounding of the printed inputs allows: the sum over inputs
/// of |f(input + half a unit of its last printed digit) − f(input)|. Tables 9.4 and 9.16
/// print the totals as integers, so half a unit is 0.5 (the least generous reading of
/// e.g. "−20" or "9"); Θ̄ comes from Table 9.20's integer 3927, so its half unit is
/// 0.5/(m V̄). Inputs printed as zero are structural and stay zero.
fn rounding_band(case: &ProutyCase, f: impl Fn(&ProutyCase) -> Vec<f64>) -> Vec<f64> {
    let base = f(case);
    let mut band = vec![0.0; base.len()];
    let mut add = |c: ProutyCase| {
        for (b, (x, x0)) in band.iter_mut().zip(f(&c).iter().zip(&base)) {
            *b += (x - x0).abs();
        }
    };
    for k in 0..10 {
        if case.derivatives[k] != 0.0 {
            let mut up = *case;
            up.derivatives[k] += 0.5;
            add(up);
        }
    }
    if case.theta_bar != 0.0 {
        let mut up = *case;
        up.theta_bar += 0.5 / (MASS_SLUG * case.speed_ft_s);
        add(up);
    }
    band
}

/// Table 9.4 totals (pp. 571-573): hover. dX/dż, dZ/dẋ, dZ/dq, dM/dz̈ are zero in hover
/// (p. 597).
const PROUTY_HOVER: ProutyCase = ProutyCase {
    derivatives: [
        -5.0, 0.0, 1008.0, 0.0, -182.0, 0.0, 143.0, 91.0, 0.0, -28659.0,
    ],
    speed_ft_s: 0.0,
    theta_bar: 0.0,
};

/// Table 9.16 totals (pp. 591-595): level flight at 115 kt = 194.1 ft/s (dZ/dz̈ = 0).
/// Θ̄ = −0.016507 rad is not printed in Chapter 9; the transcriber recovers it from
/// Table 9.20's 3927 s entry (dX/dq − m V̄ Θ̄ = 3927).
const PROUTY_115_KT: ProutyCase = ProutyCase {
    derivatives: [
        -20.0, -8.0, 1937.0, 49.0, -287.0, -217.0, 144.0, 650.0, 9.0, -43752.0,
    ],
    speed_ft_s: 194.1,
    theta_bar: -0.016507,
};

/// Coefficients (c3, c2, c1, c0) of det(sI − F) = s⁴ + c3 s³ + c2 s² + c1 s + c0 by the
/// Faddeev-LeVerrier recursion, independent of the eigen solver.
fn characteristic_polynomial(f: &Matrix4<f64>) -> [f64; 4] {
    let mut m = Matrix4::identity();
    let mut c = [0.0; 4];
    for k in 1..=4 {
        let am = f * m;
        let ck = -am.trace() / k as f64;
        c[k - 1] = ck;
        m = am + Matrix4::identity() * ck;
    }
    c
}

/// "Reproduces to the digits given": the printed value lies within half a unit of its
/// last digit of some result the rounded inputs allow, i.e.
/// |ours − printed| ≤ rounding band + half a unit of the printed last digit.
fn reproduces(what: &str, ours: f64, band: f64, printed: f64, last_digit: f64) -> bool {
    let ok = (ours - printed).abs() <= band + 0.5 * last_digit;
    println!(
        "{what:>14}: ours {ours:+.5} ± {band:.5} (input rounding), printed {printed:+} \
         (±{}) {}",
        0.5 * last_digit,
        if ok { "ok" } else { "MISMATCH" }
    );
    ok
}

fn sorted_by_re(mut v: Vec<Complex<f64>>) -> Vec<Complex<f64>> {
    v.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    v
}

/// Eigenvalues of the model sorted by real part.
fn roots(case: &ProutyCase) -> Vec<Complex<f64>> {
    sorted_by_re(eigenvalues(&case.model().1.f).unwrap().to_vec())
}

/// Hover quantities: quartic (c3, c2, c1, c0), the quartic divided by (s − Z_w) as
/// (a2, a1, a0, remainder), the roots −.87-ish, Z_w, and the oscillation (re, |im|),
/// its period and time to double.
fn hover_quantities(case: &ProutyCase) -> Vec<f64> {
    let (d, model) = case.model();
    let c = characteristic_polynomial(&model.f);
    let z_w = d.z_w;
    let a2 = c[0] + z_w;
    let a1 = c[1] + z_w * a2;
    let a0 = c[2] + z_w * a1;
    let remainder = c[3] + z_w * a0;
    let r = roots(case);
    let osc = r[3];
    vec![
        c[0],
        c[1],
        c[2],
        c[3],
        a2,
        a1,
        a0,
        remainder,
        r[0].re,
        r[1].re,
        osc.re,
        osc.im.abs(),
        2.0 * std::f64::consts::PI / osc.im.abs(),
        std::f64::consts::LN_2 / osc.re,
    ]
}

/// Hover (Prouty pp. 596-602). In hover dZ/dẋ = dZ/dq = 0, so the heave equation
/// decouples: det = (s − Z_w)·cubic, and the cubic is Prouty's two-degree-of-freedom
/// (speed, pitch) equation s³ + .724 s² + .115 = 0 (pp. 598-602), roots −.87 and
/// .075 ± .355i, period 17.7 s, time to double 9.2 s. Our roots reproduce those to the
/// printed digits, and the plunge root is Z_w = −182/621.1 = −.293 exactly.
///
/// The printed quartic s⁴ + 1.02 s³ + .215 s² + .12 s + .034 (p. 597) is reproduced in
/// s³, s and s⁰ but not in s²: the derivatives give .2123 ± .0008. Prouty's own four
/// roots (p. 598: −.89, −.28, .076 ± .360i) expand to an s² coefficient of .207, so the
/// printed quartic and its printed roots disagree with each other at that digit too; the
/// transcriber ("The quartic factors exactly", docs/validation_stability.md) puts it down
/// to two separately rounded polynomials. The s² coefficient and the four-root list are
/// therefore printed and discussed in the README, not asserted.
#[test]
fn prouty_hover_example_reproduces_the_printed_roots_and_modes() {
    let case = PROUTY_HOVER;
    let q = hover_quantities(&case);
    let b = rounding_band(&case, hover_quantities);
    let mut ok = true;
    ok &= reproduces("quartic s^3", q[0], b[0], 1.02, 0.01);
    println!(
        "   quartic s^2: ours {:+.5} ± {:.5}, printed +0.215 (not asserted, see doc)",
        q[1], b[1]
    );
    ok &= reproduces("quartic s^1", q[2], b[2], 0.12, 0.01);
    ok &= reproduces("quartic s^0", q[3], b[3], 0.034, 0.001);
    ok &= reproduces("2-DOF s^2", q[4], b[4], 0.724, 0.001);
    ok &= reproduces("2-DOF s^1", q[5], b[5], 0.0, 0.001);
    ok &= reproduces("2-DOF s^0", q[6], b[6], 0.115, 0.001);
    ok &= reproduces("real root", q[8], b[8], -0.87, 0.01);
    ok &= reproduces("oscillation re", q[10], b[10], 0.075, 0.001);
    ok &= reproduces("oscillation im", q[11], b[11], 0.355, 0.001);
    ok &= reproduces("period", q[12], b[12], 17.7, 0.1);
    ok &= reproduces("time to double", q[13], b[13], 9.2, 0.1);
    assert!(ok, "a printed hover number is not reproduced (table above)");
    // The heave decoupling is exact, whatever the rounding.
    assert!(q[7].abs() < 1e-15, "remainder {}", q[7]);
    let (d, model) = case.model();
    assert!((q[9] - d.z_w).abs() < 1e-12 && (d.z_w + 182.0 / MASS_SLUG).abs() < 1e-15);
    // Each eigenvalue is a root of the independently built polynomial.
    let c = characteristic_polynomial(&model.f);
    for r in roots(&case) {
        let p = (((r + c[0]) * r + c[1]) * r + c[2]) * r + c[3];
        assert!(p.norm() < 1e-14, "{r}: {p}");
    }

    // Identification: the oscillation is the speed/attitude mode (the one Prouty's 2-DOF
    // speed-pitch reduction keeps), i.e. our phugoid; the pitch and heave subsidences are
    // the other pair.
    let modes = identify_modes(&model).unwrap();
    println!("identification margin {:.3}", modes.identification_margin);
    assert!(modes.phugoid.oscillatory && !modes.short_period.oscillatory);
    assert!((modes.phugoid_real_part() - q[10]).abs() < 1e-12);
    assert!((modes.phugoid.roots[0].im - q[11]).abs() < 1e-12);
    let mut sp = [
        modes.short_period.roots[0].re,
        modes.short_period.roots[1].re,
    ];
    sp.sort_by(f64::total_cmp);
    assert!((sp[0] - q[8]).abs() < 1e-12 && (sp[1] - d.z_w).abs() < 1e-12);
}

/// 115 kt quantities: (c3, c2, c1, c0) and the four real parts, ascending.
fn forward_quantities(case: &ProutyCase) -> Vec<f64> {
    let (_, model) = case.model();
    let c = characteristic_polynomial(&model.f);
    let mut v = c.to_vec();
    v.extend(roots(case).iter().map(|r| r.re));
    v
}

/// 115 kt (Prouty pp. 614-617): Table 9.16 totals in the Table 9.19 layout, whose X row
/// carries (dX/dq − m V̄ Θ̄) and Z row (dZ/dq + m V̄) — our X_q − W_e and Z_q + U_e. The
/// printed equation is s⁴ + 1.545 s³ − 2.618 s² + .0228 s + .0949 = 0 with four real
/// roots −2.564, −.1782, .2106, .9867 (p. 617); the divergence doubles in 0.70 s.
#[test]
fn prouty_115_kt_example_reproduces_the_printed_characteristic_equation() {
    let case = PROUTY_115_KT;
    let q = forward_quantities(&case);
    let b = rounding_band(&case, forward_quantities);
    let printed = [
        1.545, -2.618, 0.0228, 0.0949, -2.564, -0.1782, 0.2106, 0.9867,
    ];
    let digit = [0.001, 0.001, 0.0001, 0.0001, 0.001, 0.0001, 0.0001, 0.0001];
    let names = [
        "s^3", "s^2", "s^1", "s^0", "root 1", "root 2", "root 3", "root 4",
    ];
    let mut ok = true;
    for k in 0..8 {
        ok &= reproduces(names[k], q[k], b[k], printed[k], digit[k]);
    }
    assert!(
        ok,
        "a printed 115 kt number is not reproduced (table above)"
    );
    let r = roots(&case);
    assert!(r.iter().all(|z| z.im == 0.0), "p. 617: four real roots");
    let doubling = std::f64::consts::LN_2 / r[3].re;
    assert!((doubling - 0.70).abs() <= 0.005 + 1e-3, "{doubling}");

    // Whatever the split, the identified pairs hold exactly the four roots.
    let modes = identify_modes(&case.model().1).unwrap();
    let ident = sorted_by_re(
        modes
            .phugoid
            .roots
            .iter()
            .chain(modes.short_period.roots.iter())
            .map(|z| z.complex())
            .collect(),
    );
    for (a, z) in ident.iter().zip(&r) {
        assert!((a - z).norm() < 1e-12);
    }

    // Our body axes at the true Θe = Θ̄ add the Z-row gravity term −g sin Θe θ and the
    // cos Θe factors that Prouty's small-angle matrix drops; printed for the README.
    let (d, _) = case.model();
    let mut body = d;
    body.x_q = PROUTY_115_KT.derivatives[2] / MASS_SLUG * FT;
    let trim = TrimCondition {
        flight_speed_m_s: case.speed_ft_s * FT,
        pitch_attitude_rad: case.theta_bar,
    };
    let full = LongitudinalModel::new(&body, trim).unwrap();
    let cf = characteristic_polynomial(&full.f);
    println!(
        "body axes at Θe = Θ̄: s^4 + {:.5} s^3 {:+.5} s^2 {:+.5} s {:+.5}; roots {:?}",
        cf[0],
        cf[1],
        cf[2],
        cf[3],
        sorted_by_re(eigenvalues(&full.f).unwrap().to_vec())
            .iter()
            .map(|z| z.re)
            .collect::<Vec<_>>()
    );
}
