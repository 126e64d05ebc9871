//! A study over several flight conditions through the real coordinator and two
//! real workers: each condition's 13 jobs and one `combine`, the constraints named
//! `name@condition`, the worst-case objective fitted term by term, every condition
//! of design 0 equal bit for bit to that condition evaluated alone, and the same
//! study cut one `condition` job per condition giving every design bit for bit.

use rotor_api::StudySpec;
use rotor_api::client::Client;
use rotor_e2e::{Server, Worker, wait_over};
use std::time::Duration;

const TOKEN: &str = "conditions-token-0123456789";

fn two_speeds() -> StudySpec {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../studies/case4-speed-range.toml"
    ))
    .unwrap();
    let mut spec = StudySpec::from_toml_str(&text).unwrap();
    // μ = 0.2 and 0.35 only; the four given designs and one optimizer step.
    spec.conditions
        .retain(|c| c.name == "mu20" || c.name == "mu35");
    spec.optimizer.max_designs = 5;
    spec.validate().unwrap();
    spec
}

#[test]
fn a_two_condition_study_runs_condition_by_condition_then_combines() {
    let dir = tempfile::tempdir().unwrap();
    // 13 jobs per condition here; the same study cut one job per condition, below.
    let server = Server::start(
        &dir.path().join("conditions.db"),
        TOKEN,
        &["--job-granularity", "stages"],
    );
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let spec = two_speeds();

    // A bad list is refused naming the field, and nothing is stored.
    let mut dup = spec.clone();
    dup.conditions[1].name = "mu20".into();
    let e = client.create_study(&dup).unwrap_err();
    let shown = e.to_string();
    assert!(
        shown.contains("422") && shown.contains("conditions[1].name"),
        "{shown}"
    );
    let listed: Vec<serde_json::Value> = client.get_json("/v1/studies").unwrap();
    assert!(listed.is_empty());

    let id = client.create_study(&spec).unwrap().id;
    let d0: serde_json::Value = client
        .get_json(&format!("/v1/studies/{id}/designs/0"))
        .unwrap();
    let jobs = d0["jobs"].as_array().unwrap();
    assert_eq!(jobs.len(), 2 * 13 + 1);
    for c in 0..2 {
        assert_eq!(jobs[13 * c]["kind"], "trim");
        assert_eq!(
            jobs[13 * c]["state"],
            "ready",
            "both conditions' trims at once"
        );
        assert_eq!(jobs[13 * c + 12]["kind"], "assemble");
    }
    assert_eq!(jobs[26]["kind"], "combine");

    let cfg = dir.path().join("none.toml");
    std::fs::write(&cfg, "").unwrap();
    let _w1 = Worker::start(&server.url, TOKEN, &cfg, 1);
    let _w2 = Worker::start(&server.url, TOKEN, &cfg, 1);
    let s = wait_over(&client, &id, Duration::from_secs(300));
    assert_eq!(s.designs_evaluated, 5, "{s:?}");

    let designs = client.designs(&id).unwrap();
    for d in &designs {
        let z = d
            .condition_objectives
            .as_ref()
            .expect("ζ_P at each condition");
        let worst = z["mu20"].max(z["mu35"]);
        assert_eq!(
            d.objective,
            Some(worst),
            "design {}: the worst case",
            d.index
        );
        let g = d.constraints.as_ref().unwrap();
        assert!(g.contains_key("t_f@mu20") && g.contains_key("zeta_6@mu35"));
        assert_eq!(g.len(), 18);
    }
    // The optimizer's step fitted each condition's ζ_P (bound formulation).
    let d4: serde_json::Value = client
        .get_json(&format!("/v1/studies/{id}/designs/4"))
        .unwrap();
    let fits = d4["report"]["approximations"].as_array().unwrap();
    let terms = fits
        .iter()
        .filter(|a| a["function"]["function"] == "objective_term")
        .count();
    assert_eq!(terms, 2, "{fits:?}");

    // Each condition of design 0 is that condition's study evaluated alone.
    let d0: serde_json::Value = client
        .get_json(&format!("/v1/studies/{id}/designs/0"))
        .unwrap();
    let variables = spec.baseline_design();
    for (i, c) in spec.conditions.iter().enumerate() {
        let one = spec.at_condition(i).unwrap();
        let alone = rotor_physics::recipe::evaluate(&one, &variables).unwrap();
        let there = &d0["evaluation"]["diagnostics"]["conditions"][i];
        assert_eq!(there["name"], c.name.as_str());
        assert_eq!(there["diagnostics"], alone.diagnostics, "{}", c.name);
        assert_eq!(
            there["objective"].as_f64().unwrap().to_bits(),
            alone.objective.to_bits()
        );
    }

    // The same study on a coordinator that cuts every design one job per condition
    // (`condition` jobs, then `combine`): the same designs, every number bit for bit.
    let other = Server::start(
        &dir.path().join("per-condition.db"),
        TOKEN,
        &["--job-granularity", "conditions"],
    );
    let oc = Client::new(&other.url, Some(TOKEN.into()));
    let id2 = oc.create_study(&spec).unwrap().id;
    let _w3 = Worker::start(&other.url, TOKEN, &cfg, 1);
    let _w4 = Worker::start(&other.url, TOKEN, &cfg, 1);
    let s2 = wait_over(&oc, &id2, Duration::from_secs(300));
    assert_eq!(s2.designs_evaluated, 5, "{s2:?}");
    let per_condition = oc.designs(&id2).unwrap();
    for (a, b) in designs.iter().zip(&per_condition) {
        let da: serde_json::Value = client
            .get_json(&format!("/v1/studies/{id}/designs/{}", a.index))
            .unwrap();
        let db: serde_json::Value = oc
            .get_json(&format!("/v1/studies/{id2}/designs/{}", b.index))
            .unwrap();
        let kinds: Vec<&str> = db["jobs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|j| j["kind"].as_str().unwrap())
            .collect();
        assert_eq!(kinds, ["condition", "condition", "combine"]);
        assert_eq!(da["variables"], db["variables"], "design {}", a.index);
        assert_eq!(
            serde_json::to_string(&da["evaluation"]).unwrap(),
            serde_json::to_string(&db["evaluation"]).unwrap(),
            "design {}",
            a.index
        );
    }
}
