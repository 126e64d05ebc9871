//! The airframe's share of the derivatives through the whole evaluation (trim,
//! ten perturbation re-solves, assemble) against the closed forms derived by hand
//! (`rotor::airframe` module doc, docs/physics.md §5.1). Each airframe part is set
//! so that it carries no load at the trim (a tail set at i_t = −θ_F, a fuselage
//! moment m_0 = −m_1 θ_F), so the trim and the rotor's loads are those of the
//! aircraft without it, and the difference of the two evaluations' derivatives is
//! that part alone. The evaluation's central differences (Δw = 0.005 ΩR) carry an
//! O((Δw/μ)²) ≈ 3e-4 truncation error against the analytic slope.

use std::collections::BTreeMap;

use rotor_api::StudySpec;
use rotor_physics::recipe::{Diagnostics, evaluate};

fn case1() -> serde_json::Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../studies/case1-soft-inplane.toml"
    );
    let spec = StudySpec::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let mut v = serde_json::to_value(&spec).unwrap();
    // The airframe of the earlier model, whatever the file calibrates.
    let tail = v["aircraft"]["tail"].as_object_mut().unwrap();
    for k in ["height", "setting_angle_deg", "downwash_factor", "area"] {
        tail.remove(k);
    }
    tail.insert("area_ratio".into(), 0.05.into());
    v["aircraft"].as_object_mut().unwrap().remove("fuselage");
    v
}

fn diagnostics(v: &serde_json::Value) -> Diagnostics {
    let spec = StudySpec::from_json_str(&v.to_string()).unwrap();
    Diagnostics::of(&evaluate(&spec, &BTreeMap::new()).unwrap()).unwrap()
}

fn close(got: f64, expect: f64, rel: f64, what: &str) {
    assert!(
        (got - expect).abs() <= rel * expect.abs(),
        "{what}: {got:e} against the closed form {expect:e}"
    );
}

#[test]
fn tail_alone_gives_the_hand_derived_z_w_m_w_m_q() {
    let mut bare = case1();
    bare["aircraft"]["tail"]["area_ratio"] = 0.0.into();
    let b = diagnostics(&bare);
    let theta = b.trim.state.pitch_attitude;
    let mut with = bare.clone();
    let ratio = 0.08;
    with["aircraft"]["tail"]["area_ratio"] = ratio.into();
    with["aircraft"]["tail"]["height"] = 0.1.into();
    with["aircraft"]["tail"]["setting_angle_deg"] = (-theta.to_degrees()).into();
    let t = diagnostics(&with);
    // No load at trim: the same trim.
    assert!((t.trim.state.pitch_attitude - theta).abs() < 1e-9);
    let spec = StudySpec::from_json_str(&with.to_string()).unwrap();
    let (mu, a) = (
        spec.flight.as_ref().unwrap().advance_ratio,
        spec.rotor.lift_slope,
    );
    let l = spec.aircraft.tail.arm;
    // Paper units (/σ): k/σ = (S_t a_t/(σ a A))·a.
    let k = ratio * a;
    let e = l * theta.cos() + 0.1 * theta.sin();
    let (pb, pt) = (&b.flight.derivatives_paper, &t.flight.derivatives_paper);
    close(
        pt.z_w - pb.z_w,
        -0.5 * k * mu * theta.cos().powi(2),
        1e-3,
        "Z_w",
    );
    close(
        pt.m_w - pb.m_w,
        -0.5 * k * mu * theta.cos() * e,
        1e-3,
        "M_w",
    );
    close(pt.m_q - pb.m_q, -0.5 * k * mu * e * e, 1e-3, "M_q");
}

#[test]
fn fuselage_moment_slope_alone_gives_the_hand_derived_m_w() {
    let bare = case1();
    let b = diagnostics(&bare);
    let theta = b.trim.state.pitch_attitude;
    let m1 = 0.02;
    let mut with = bare.clone();
    with["aircraft"]["fuselage"] = serde_json::json!({ "pitch_moment": [-m1 * theta, m1] });
    let f = diagnostics(&with);
    assert!((f.trim.state.pitch_attitude - theta).abs() < 1e-9);
    let spec = StudySpec::from_json_str(&with.to_string()).unwrap();
    let (mu, sigma) = (
        spec.flight.as_ref().unwrap().advance_ratio,
        spec.rotor.solidity_ratio(),
    );
    let (pb, pf) = (&b.flight.derivatives_paper, &f.flight.derivatives_paper);
    // M = ½|U|² m_1 (α_f − θ_F): ∂α_f/∂w = cos θ_F/μ, so M_w = ½μ m_1 cos θ_F; no
    // force, no pitch-rate term.
    close(
        pf.m_w - pb.m_w,
        0.5 * mu * m1 * theta.cos() / sigma,
        1e-3,
        "M_w",
    );
    assert!(
        (pf.z_w - pb.z_w).abs() < 1e-9,
        "Z_w moved by {}",
        pf.z_w - pb.z_w
    );
    assert!(
        (pf.m_q - pb.m_q).abs() < 1e-9,
        "M_q moved by {}",
        pf.m_q - pb.m_q
    );
}

#[test]
fn downwash_adds_the_lag_derivative_m_wdot() {
    let bare = case1();
    let b = diagnostics(&bare);
    assert_eq!(b.flight.derivatives_paper.m_wdot, 0.0);
    let mut with = bare.clone();
    with["aircraft"]["tail"]["downwash_factor"] = 1.0.into();
    let d = diagnostics(&with);
    // A nose-down (stabilizing) lag term, and a weaker tail in M_w: part of the
    // tail's angle-of-attack change is cancelled by the rotor's inflow change.
    assert!(d.flight.derivatives_paper.m_wdot < 0.0);
    assert!(d.flight.derivatives_paper.m_w > b.flight.derivatives_paper.m_w);
}
