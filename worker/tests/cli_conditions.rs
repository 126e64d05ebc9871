//! `--condition NAME` on a study with several flight conditions: one condition's
//! analysis is the one-condition study's bit for bit; without it the single
//! analyses refuse, naming the conditions, and `evaluate` runs them all.

mod common;

use common::{study_path, worker, worker_json};

#[test]
fn one_condition_of_case_4_is_case_1_bit_for_bit() {
    let case4 = study_path("case4-speed-range.toml");
    let case1 = study_path("case1-soft-inplane.toml");
    let at = worker_json(&["trim", &case4, "--condition", "mu30", "--json"]);
    let alone = worker_json(&["trim", &case1, "--json"]);
    assert_eq!(at, alone);
    let at = worker_json(&[
        "evaluate",
        &case4,
        "--condition",
        "mu30",
        "--set",
        "gj=0.8",
        "--json",
    ]);
    let alone = worker_json(&["evaluate", &case1, "--set", "gj=0.8", "--json"]);
    assert_eq!(at, alone);
}

#[test]
fn a_missing_or_unknown_condition_is_a_clear_error() {
    let case4 = study_path("case4-speed-range.toml");
    let out = worker(&["trim", &case4, "--json"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("mu10, mu20, mu30, mu35") && err.contains("--condition"),
        "{err}"
    );
    let out = worker(&["stability", &case4, "--condition", "mu40"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--condition mu40: no such condition") && err.contains("mu35"),
        "{err}"
    );
    let case1 = study_path("case1-soft-inplane.toml");
    let out = worker(&["modes", &case1, "--condition", "mu30"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("one [flight] condition"),
        "{err}"
    );
}
