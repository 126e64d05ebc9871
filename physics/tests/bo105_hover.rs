//! Our hover derivatives of the Bo105 as NASA CR-3144 describes it
//! (`tests/data/bo105-hover.toml`) beside the published CASE 29 set, and the heave
//! damping against its closed form.
//!
//! Published set: Heffley, Jewell, Lehman, Van Winkle, *A Compilation and Analysis of
//! Helicopter Handling Qualities Data, Vol. 1: Data Compilation*, NASA CR-3144 (1979),
//! Table III-3, CASE 29 (0 kt, sea level, 2096 kg, mid c.g.), body axes, SI, forces per
//! unit mass and moments per unit inertia; values as transcribed in the public
//! repository SethKitchen/Helicopter, `crates/validation/BO105_HEFFLEY_CR3144.md`
//! ("Oracle hover values"): X_u = −0.0166 1/s, Z_w = −0.3317 1/s,
//! M_u = +0.0663 rad/(m s), M_q = −3.3972 1/s. The other longitudinal entries are not in
//! that transcription. CR-3144's numbers come from a Boeing-Vertol analysis program, not
//! from flight test. The comparison table and the reasons for the differences are in
//! `src/flight/README.md`; this test asserts only what physics dictates (signs, orders of
//! magnitude) and the closed-form heave damping, and prints the table.

use std::collections::BTreeMap;

use rotor_api::StudySpec;
use rotor_physics::recipe::{Diagnostics, evaluate};

const CR3144_X_U: f64 = -0.0166;
const CR3144_Z_W: f64 = -0.3317;
const CR3144_M_U: f64 = 0.0663;
const CR3144_M_Q: f64 = -3.3972;

fn bo105() -> StudySpec {
    let path = format!("{}/tests/data/bo105-hover.toml", env!("CARGO_MANIFEST_DIR"));
    StudySpec::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Heave damping of a rigid, untwisted-or-not blade with linear lift in hover with
/// uniform momentum inflow (no tail, no fuselage: both are quadratic in speed at μ = 0).
///
/// Derivation. With λ_c = −w/(ΩR) (w down, so a descent is λ_c < 0) and λ = λ_c + λ_i:
/// blade element C_T = (aσ/2)(θ_0/3 + θ_tw/4 − λ/2) gives dC_T = −(aσ/4)(dλ_c + dλ_i);
/// momentum C_T = 2λ_i(λ_c + λ_i) gives dC_T = 2λ_0 dλ_c + 4λ_0 dλ_i at λ_c = 0. Eliminating
/// dλ_i: dC_T/dλ_c = −(aσ/8)/(1 + aσ/(16λ_0)) = −2aσλ_0/(16λ_0 + aσ). With T = ρA(ΩR)²C_T
/// and Z = −T: Z_w = −(1/m)dT/dw = −(ρAΩR/m)·2aσλ_0/(16λ_0 + aσ), λ_0 = √(C_T/2); and
/// ρAΩR/m = g/(C_W ΩR).
///
/// What our model has that this formula lacks: the vertical component of profile drag,
/// which adds c_d0/a = 0.16 % to the blade-element slope; the exact inflow angle
/// atan(λ/r) instead of λ/r (inboard stations, weighted by r²); coning (cos β_0, β_0 ≈
/// 0.02 rad: 0.02 %); elastic flap-lag-torsion couplings of a blade with zero offsets
/// (second order in the perturbation). Together well under 0.5 %, so 1 % is the test.
fn closed_form_heave_damping(spec: &StudySpec, thrust_coefficient: f64) -> f64 {
    let a = &spec.aircraft;
    let asig = spec.rotor.lift_slope * spec.rotor.solidity_ratio();
    let lambda0 = (thrust_coefficient / 2.0).sqrt();
    let k = 9.80665 / (a.weight_coefficient * a.tip_speed_m_s);
    -k * 2.0 * asig * lambda0 / (16.0 * lambda0 + asig)
}

#[test]
fn bo105_hover_derivatives_beside_cr3144() {
    let spec = bo105();
    let e = evaluate(&spec, &BTreeMap::new()).unwrap();
    let diag = Diagnostics::of(&e).unwrap();
    let d = &diag.flight.derivatives;
    let rows = [
        ("X_u (1/s)", d.x_u, CR3144_X_U),
        ("Z_w (1/s)", d.z_w, CR3144_Z_W),
        ("M_u (rad/(m s))", d.m_u, CR3144_M_U),
        ("M_q (1/s)", d.m_q, CR3144_M_Q),
    ];
    println!("| derivative | ours | CR-3144 CASE 29 | ours / CR-3144 |\n|---|---|---|---|");
    for (name, ours, published) in rows {
        println!(
            "| {name} | {ours:.4} | {published:.4} | {:.2} |",
            ours / published
        );
    }
    println!(
        "other: X_w {:.4}, X_q {:.4}, Z_u {:.4}, Z_q {:.4}, M_w {:.4}, M_theta_1s {:.3}, \
         Z_theta_0 {:.2}; C_T {:.6}, pitch attitude {:.3} deg; modes {:?}",
        d.x_w,
        d.x_q,
        d.z_u,
        d.z_q,
        d.m_w,
        d.m_theta_1s,
        d.z_theta_0,
        diag.trim.thrust_coefficient,
        diag.flight.trim.condition.pitch_attitude_rad.to_degrees(),
        diag.flight.modes
    );
    // Physics: drag damping, heave damping, speed instability (the rotor flaps back and
    // the hub moment pitches the nose up), pitch damping.
    assert!(
        d.x_u < 0.0 && d.z_w < 0.0 && d.m_u > 0.0 && d.m_q < 0.0,
        "{d:?}"
    );
    // Orders of magnitude (not agreement): within a factor of 3 of the published value.
    for (name, ours, published) in rows {
        let r = ours / published;
        assert!((1.0 / 3.0..3.0).contains(&r), "{name}: ratio {r}");
    }
    // The closed form is for a blade that does not twist. At 3.2/rev ours twists under
    // the heave: the coned section's pitch-rate couple (rotation Ω sin β about the span
    // axis, RotorParams::pitch_rate_moment) and the bent blade's bending–torsion terms;
    // Z_w is 4.5 % below the closed form there. A torsionally stiff copy (10/rev) is the
    // blade the closed form describes.
    let expected = closed_form_heave_damping(&spec, diag.trim.thrust_coefficient);
    println!(
        "Z_w closed form {expected:.5}, ours at 3.2/rev {:.5}",
        d.z_w
    );
    let mut stiff = spec.clone();
    if let rotor_api::study::SectionProperties::Tuned(t) = &mut stiff.rotor.sections {
        t.torsion_frequency = 10.0;
    }
    let e = evaluate(&stiff, &BTreeMap::new()).unwrap();
    let diag = Diagnostics::of(&e).unwrap();
    let expected = closed_form_heave_damping(&stiff, diag.trim.thrust_coefficient);
    let z_w = diag.flight.derivatives.z_w;
    println!("Z_w closed form {expected:.5}, ours at 10/rev {z_w:.5}");
    assert!(
        (z_w / expected - 1.0).abs() < 0.01,
        "Z_w {z_w} vs closed form {expected}"
    );
}

/// The inputs CR-3144 does not give (flap frequency, c.g. height, lift slope) moved over
/// plausible ranges, to size how much of the table's differences they can explain.
/// Physics checked: a stiffer hub spring raises the hub moment per unit of disc tilt,
/// so |M_q| and M_u grow with the flap frequency; a lower c.g. lengthens the thrust
/// arm, so |M_q| grows with the c.g. distance below the hub.
#[test]
fn bo105_hover_sensitivity_to_the_unpublished_inputs() {
    let run = |f: &dyn Fn(&mut StudySpec)| {
        let mut spec = bo105();
        f(&mut spec);
        spec.validate().unwrap();
        let e = evaluate(&spec, &BTreeMap::new()).unwrap();
        Diagnostics::of(&e).unwrap().flight.derivatives
    };
    let flap = |nu: f64| {
        move |s: &mut StudySpec| {
            if let rotor_api::study::SectionProperties::Tuned(t) = &mut s.rotor.sections {
                t.flap_frequency = nu;
            }
        }
    };
    let base = run(&|_| {});
    let soft = run(&flap(1.08));
    let stiff = run(&flap(1.15));
    let high = run(&|s| s.aircraft.cg_below_hub = 0.15);
    let low = run(&|s| s.aircraft.cg_below_hub = 0.35);
    let slope = run(&|s| {
        // a = 5.73 with CR-3144's blade inertia: γ = 5.02.
        s.rotor.lift_slope = 5.73;
        s.rotor.lock_number = 5.0181;
    });
    println!("| variant | X_u | Z_w | M_u | M_q |\n|---|---|---|---|---|");
    for (name, d) in [
        ("as in the study file", &base),
        ("flap frequency 1.08", &soft),
        ("flap frequency 1.15", &stiff),
        ("c.g. 0.15R below hub", &high),
        ("c.g. 0.35R below hub", &low),
        ("a = 5.73, γ = 5.02", &slope),
    ] {
        println!(
            "| {name} | {:.4} | {:.4} | {:.4} | {:.4} |",
            d.x_u, d.z_w, d.m_u, d.m_q
        );
    }
    assert!(
        soft.m_q > base.m_q && base.m_q > stiff.m_q,
        "|M_q| grows with ν_β"
    );
    assert!(
        soft.m_u < base.m_u && base.m_u < stiff.m_u,
        "M_u grows with ν_β"
    );
    assert!(
        high.m_q > base.m_q && base.m_q > low.m_q,
        "|M_q| grows with h"
    );
}

/// Collective heave sensitivity in hover against the closed form with the blade's
/// static torsion, at three torsion frequencies.
///
/// Rigid blade. The derivation of `closed_form_heave_damping` with dθ_0 in place of dλ_c:
/// blade element dC_T = (aσ/6)dθ_0 − (aσ/4)dλ_i, momentum dC_T = 4λ_0 dλ_i, so
/// dC_T/dθ_0 = (aσ/6)/(1 + aσ/(16λ_0)) and Z_θ0 = −(g/C_W)·(aσ/6)/(1 + aσ/(16λ_0)).
///
/// Torsion. A uniform blade with zero offsets (AC on the EA, k_m1 = 0) twists under a
/// collective change only through the propeller moment −I_θ'Ω²cos 2θ (Δθ_0 + φ) (per
/// unit span). Static balance with GJ φ'' (x = r/R): s²φ'' − c φ = c Δθ_0, φ(0) = 0,
/// φ'(1) = 0, c = cos 2θ_0, whose solution is φ = −Δθ_0 [1 − cosh(k(1 − x))/cosh k] with
/// k² = c/s². The first rotating torsion frequency of that blade (propeller term
/// included, as our tuning defines it) is ν_θ² = (π/2)² s² + 1, so
/// s² = (ν_θ² − 1)/(π/2)². Thrust weights the pitch by r², so the effective fraction of
/// Δθ_0 is κ_t = 3∫x²(1 + φ/Δθ_0)dx = 6(sinh k − k)/(k³ cosh k), and the expected
/// Z_θ0 is κ_t times the rigid value.
///
/// Expected model difference: the exact inflow angle (lift ∝ U²(θ − φ)cos φ rather than
/// r²θ − λr). A blade-element integration at this C_T, θ_0 = 7.8° gives dC_T/dθ_0
/// 0.47 % above the linear closed form. Beyond that we observe +0.5 % to +0.6 % that we
/// have not traced, the same at every torsion frequency, so it is not the torsion
/// (candidates: elastic flap-lag-torsion couplings of the nonlinear beam, coning). The
/// test asks for 2 %, a fifth of the torsion effect at 6/rev (κ_t = 0.97) and
/// about what separates 6 from 10/rev.
///
/// Not at 3.2/rev: there the model has two twisting effects the closed form lacks,
/// the bent blade's bending–torsion terms (+6 % on Z_θ0 without the next one) and the
/// coned section's pitch-rate couple (rotation Ω sin β about the span axis, −7 %); they
/// happen to cancel to 1 % at 3.2/rev, which would make a check there meaningless.
#[test]
fn bo105_collective_heave_sensitivity_with_static_torsion() {
    for nu_theta in [6.0, 10.0] {
        let mut spec = bo105();
        if let rotor_api::study::SectionProperties::Tuned(t) = &mut spec.rotor.sections {
            t.torsion_frequency = nu_theta;
        }
        let e = evaluate(&spec, &BTreeMap::new()).unwrap();
        let diag = Diagnostics::of(&e).unwrap();
        let z_theta_0 = diag.flight.derivatives.z_theta_0;
        let asig = spec.rotor.lift_slope * spec.rotor.solidity_ratio();
        let lambda0 = (diag.trim.thrust_coefficient / 2.0).sqrt();
        let rigid = -(9.80665 / spec.aircraft.weight_coefficient) * (asig / 6.0)
            / (1.0 + asig / (16.0 * lambda0));
        let c = (2.0 * diag.trim.theta_0_deg.to_radians()).cos();
        let k = (c * std::f64::consts::FRAC_PI_2.powi(2) / (nu_theta * nu_theta - 1.0)).sqrt();
        let kappa_t = 6.0 * (k.sinh() - k) / (k.powi(3) * k.cosh());
        let expected = kappa_t * rigid;
        println!(
            "ν_θ {nu_theta}: Z_θ0 {z_theta_0:.3}, rigid {rigid:.3}, κ_t {kappa_t:.4}, \
             ours / (κ_t rigid) {:.4}",
            z_theta_0 / expected
        );
        assert!(
            (z_theta_0 / expected - 1.0).abs() < 0.02,
            "ν_θ {nu_theta}: Z_θ0 {z_theta_0} vs {expected}"
        );
    }
}
