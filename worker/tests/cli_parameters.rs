//! `--set PATH=VALUE`: numbers of the study file set by their dotted path, next to
//! design variables set by name.

mod common;

use std::collections::BTreeMap;

use rotor_api::Evaluation;

use common::{worker as run, worker_json as ok_json};

fn torsion_frequency(report: &serde_json::Value) -> f64 {
    report["modes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["kind"] == "torsion" && m["ordinal"] == 1)
        .unwrap()["frequency_per_rev"]
        .as_f64()
        .unwrap()
}

#[test]
fn a_path_changes_the_analysis_input() {
    let path = common::study_path("case1-soft-inplane.toml");
    let tuned = ok_json(&[
        "modes",
        &path,
        "--json",
        "--set",
        "rotor.sections.tuned.torsion_frequency=3.6",
    ]);
    assert!((torsion_frequency(&tuned) - 3.6).abs() < 1e-6, "{tuned}");
}

/// A path and a design variable together: the printed evaluation is the library's
/// for the study with the parameter set, and differs from the study's own.
#[test]
fn evaluate_with_a_path_is_the_evaluation_of_the_changed_study() {
    let path = common::study_path("case1-soft-inplane.toml");
    let printed: Evaluation = serde_json::from_value(ok_json(&[
        "evaluate",
        &path,
        "--json",
        "--set",
        "rotor.lock_number=7.1",
        "--set",
        "aircraft.tail.area_ratio=0.08",
        "--set",
        "gj=0.9",
    ]))
    .unwrap();
    let mut spec = common::study("case1-soft-inplane.toml");
    spec.rotor.lock_number = 7.1;
    spec.aircraft.tail.area_ratio = Some(0.08);
    let gj = BTreeMap::from([("gj".to_string(), 0.9)]);
    let local = rotor_physics::recipe::evaluate(&spec, &gj).unwrap();
    assert_eq!(printed, local);
    let own =
        rotor_physics::recipe::evaluate(&common::study("case1-soft-inplane.toml"), &gj).unwrap();
    assert_ne!(printed.objective, own.objective);
}

#[test]
fn bad_paths_fail_naming_the_path() {
    let path = common::study_path("case1-soft-inplane.toml");
    for (set, words) in [
        (
            "rotor.lock_numbr=7",
            "rotor.lock_numbr: `rotor` has no field `lock_numbr`",
        ),
        (
            "constraints.t_f_method=1",
            "constraints.t_f_method: is a string, not a number",
        ),
        (
            "rotor.lock_number=50",
            "rotor.lock_number: 50 is outside the allowed range",
        ),
        ("aircraft.tail.arm=x", "expected NAME=VALUE"),
    ] {
        let out = run(&["modes", &path, "--set", set]);
        assert!(!out.status.success(), "{set}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.starts_with("error: ") && err.contains(words),
            "{set}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
    // A plain name is still a design variable, with the same error as before.
    let out = run(&["modes", &path, "--set", "lock_number=7"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("design variable `lock_number` is not in the study"),
        "{err}"
    );
}
