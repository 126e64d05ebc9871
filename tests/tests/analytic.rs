//! The analytic 3-variable study end to end: `rotor run` with 2 workers reaches the
//! known optimum; 1 and 3 workers give the same designs and evaluations bit for bit.

use rotor_api::views::DesignView;
use rotor_e2e::{analytic_optimum, analytic_study, binaries, fingerprint, write_worker_config};
use std::process::Command;

/// Runs `rotor run` on the analytic study with `workers`; returns the designs.
fn rotor_run(workers: usize) -> (serde_json::Value, Vec<DesignView>) {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("analytic.toml");
    std::fs::write(&study, analytic_study(14).to_toml_string().unwrap()).unwrap();
    let cfg = write_worker_config(dir.path(), &[]);
    let db = dir.path().join("analytic.db");
    let out = Command::new(&binaries().rotor)
        .arg("run")
        .arg(&study)
        .args(["--workers", &workers.to_string(), "--quiet", "--json"])
        .arg("--db")
        .arg(&db)
        .arg("--worker-config")
        .arg(&cfg)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "rotor run failed: {}\nstdout: {stdout}\nlog: {}",
        out.status,
        std::fs::read_to_string(db.with_extension("log")).unwrap_or_default()
    );
    assert!(db.exists(), "the database is left for inspection");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let designs: Vec<DesignView> = serde_json::from_value(v["designs"].clone()).unwrap();
    (v["study"].clone(), designs)
}

#[test]
fn rotor_run_with_two_workers_reaches_the_analytic_optimum() {
    let (study, designs) = rotor_run(2);
    assert_eq!(study["state"], "finished", "{study}");
    let (f_star, x_star) = analytic_optimum();
    let best = &study["best_feasible"];
    let f = best["objective"].as_f64().expect("a feasible design");
    let x: Vec<f64> = ["x1", "x2", "x3"]
        .iter()
        .map(|n| best["variables"][n].as_f64().unwrap())
        .collect();
    let dist = x
        .iter()
        .zip(x_star)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt();
    // Start: f(0.5, 0.5, 0.5) = 3.5, 41 times f* = 0.0835.
    eprintln!(
        "best f = {f} (f* = {f_star}), |x − x*| = {dist}, {} designs",
        designs.len()
    );
    assert!(
        f < f_star + 0.05,
        "best objective {f} not near f* = {f_star}"
    );
    assert!(
        dist < 0.25,
        "best design {x:?} is {dist} from x* = {x_star:?}"
    );
    assert!(
        designs
            .iter()
            .all(|d| d.state == rotor_api::DesignState::Evaluated
                || d.state == rotor_api::DesignState::Cancelled)
    );
}

#[test]
fn one_and_three_workers_give_identical_designs() {
    let (s1, d1) = rotor_run(1);
    let (s3, d3) = rotor_run(3);
    assert_eq!(s1["state"], s3["state"]);
    assert!(d1.len() >= 5, "{} designs", d1.len());
    assert_eq!(fingerprint(&d1), fingerprint(&d3));
}

/// One design answered with an extreme but finite value (−1e308, as a broken
/// analysis might): that design fails with the reason, the study goes on to its
/// end and still reaches the analytic optimum's neighbourhood.
#[test]
fn an_extreme_value_fails_its_design_not_the_study() {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("analytic.toml");
    std::fs::write(&study, analytic_study(14).to_toml_string().unwrap()).unwrap();
    let cfg = write_worker_config(dir.path(), &["--extreme-at", "5", "-1e308"]);
    let out = Command::new(&binaries().rotor)
        .arg("run")
        .arg(&study)
        .args(["--workers", "2", "--quiet", "--json"])
        .arg("--db")
        .arg(dir.path().join("x.db"))
        .arg("--worker-config")
        .arg(&cfg)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}: {stdout}", out.status);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["study"]["state"], "finished", "{}", v["study"]);
    let designs: Vec<DesignView> = serde_json::from_value(v["designs"].clone()).unwrap();
    let d5 = &designs[5];
    assert_eq!(d5.state, rotor_api::DesignState::Failed, "{d5:?}");
    let why = d5.failure.as_deref().unwrap_or_default();
    assert!(why.contains("beyond the bound"), "{why}");
    assert!(
        designs
            .iter()
            .filter(|d| d.state == rotor_api::DesignState::Evaluated)
            .count()
            >= 10,
        "{designs:?}"
    );
    assert!(v["study"]["best_feasible"]["objective"].is_number());
}
