//! `rotor-worker stability` and `rotor-worker evaluate` on the study files.

mod common;

use std::collections::BTreeMap;

use rotor_api::Evaluation;

use common::{worker as run, worker_json as json};

/// Six exponents with the documented fields, labelled with the basis modes; the
/// first lag mode near its rotating frequency. For the case-1 baseline every mode
/// but the second lag mode is stable. The paper finds both lag modes stable in
/// case 1; our pitched-blade model (principal axes turned by θ + φ, Hodges–Dowell
/// deformed-state terms, no structural damping) finds lag 2 weakly unstable,
/// ζ ≈ +0.009/rev at μ = 0.3 — an aeroelastic flap–lag–torsion coupling, checked
/// in `stability::tests::lag2` (vacuum: ζ = 0; unpitched stiffness: stable).
#[test]
fn stability_json_lists_the_exponents_of_every_mode() {
    for (study, lag) in [
        ("case1-soft-inplane.toml", 0.73),
        ("case2-stiff-inplane.toml", 1.43),
    ] {
        let path = common::study_path(study);
        let v = json(&["stability", &path, "--json"]);
        let ex = v["exponents"].as_array().unwrap();
        assert_eq!(ex.len(), 6, "{study}");
        for e in ex {
            for key in ["real_per_rev", "imag_per_rev", "real_per_s", "ordinal"] {
                assert!(e[key].is_number(), "{study}: {key} in {e}");
            }
            assert!(["flap", "lag", "torsion"].contains(&e["kind"].as_str().unwrap()));
            if lag < 1.0 {
                let zeta = e["real_per_rev"].as_f64().unwrap();
                if e["kind"] == "lag" && e["ordinal"] == 2 {
                    // Near neutral: −0.0053/rev with the calibrated aircraft of the
                    // study file (c_m,ac +0.005, torsion 3.79/rev), +0.0005 on the
                    // earlier one; the coupling itself is pinned in
                    // `stability::tests::lag2` on its own blade.
                    assert!((-0.02..0.02).contains(&zeta), "{study}: {e}");
                } else {
                    assert!(zeta < 0.0, "{study}: {e}");
                }
            }
        }
        let lag1 = ex
            .iter()
            .find(|e| e["kind"] == "lag" && e["ordinal"] == 1)
            .unwrap();
        // In air and trimmed, the frequency is that of the averaged system Ā (the
        // branch reference), not the rotating natural frequency: the soft blade's
        // lag 1 sits at 0.71/rev, the stiff blade's at 1.56/rev, raised by the
        // (EI_z − EI_y) lag–torsion coupling of the steady flap bending through the
        // air (`stability::tests::deformed_state`: 1.43 without the deformed-state
        // terms, 1.41 with them in vacuum).
        let omega = lag1["imag_per_rev"].as_f64().unwrap();
        let reference = lag1["reference_frequency_per_rev"].as_f64().unwrap();
        // Within 0.05 of Ā (0.033 for the stiff blade); a wrong Floquet branch, 2 − ω,
        // would be 0.3 away.
        assert!((omega - reference).abs() < 0.05, "{lag1}");
        // The stiff blade: 1.56/rev with the study's torsion frequency 3.79/rev
        // (1.62 at 3.2/rev: the coupling grows as GJ falls).
        let expected = if lag < 1.0 { 0.73 } else { 1.56 };
        assert!((omega - expected).abs() < 0.03, "{lag1}");
        assert_eq!(v["advance_ratio"], 0.3);
    }
}

#[test]
fn stability_takes_the_advance_ratio_and_prints_a_table() {
    let path = common::study_path("case1-soft-inplane.toml");
    let hover = json(&["stability", &path, "--advance-ratio", "0", "--json"]);
    assert_eq!(hover["advance_ratio"], 0.0);
    let cruise = json(&["stability", &path, "--json"]);
    assert_ne!(hover["exponents"], cruise["exponents"]);
    let out = run(&["stability", &path, "--set", "gj=0.8"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("lag 1") && text.contains("torsion 1"),
        "{text}"
    );
}

/// The printed evaluation is the library's, bit for bit (JSON text in between),
/// for each study's baseline.
#[test]
fn evaluate_json_is_the_library_evaluation() {
    for study in [
        "case1-soft-inplane.toml",
        "case2-stiff-inplane.toml",
        "case3-starting-set.toml",
    ] {
        let path = common::study_path(study);
        let printed: Evaluation =
            serde_json::from_value(json(&["evaluate", &path, "--json"])).unwrap();
        let spec = common::study(study);
        let local = rotor_physics::recipe::evaluate(&spec, &BTreeMap::new()).unwrap();
        assert_eq!(printed, local, "{study}");
        let names: Vec<String> = printed.constraints.iter().map(|c| c.name.clone()).collect();
        assert_eq!(names, spec.behaviour_constraint_names(), "{study}");
        for key in ["flight", "stability", "root_loads", "trim", "perturbations"] {
            assert!(printed.diagnostics.get(key).is_some(), "{study}: {key}");
        }
    }
}

#[test]
fn evaluate_prints_every_part_of_the_evaluation() {
    let path = common::study_path("case1-soft-inplane.toml");
    let out = run(&["evaluate", &path, "--set", "x_i=0.02"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    for part in [
        "M_q",
        "Z_θ1s",
        "phugoid",
        "short period",
        "Eqs. 9-12",
        "four-state",
        "M_yR",
        "M_xR",
        "lag 1",
        "Objective",
        "root_torsion",
        "t_f",
        "Feasible",
    ] {
        assert!(text.contains(part), "no {part:?} in\n{text}");
    }
}

#[test]
fn evaluate_refuses_a_value_out_of_bounds() {
    let path = common::study_path("case1-soft-inplane.toml");
    let out = run(&["evaluate", &path, "--set", "gj=9"]);
    assert!(!out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("outside its bounds"), "{err}");
}
