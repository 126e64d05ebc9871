//! A built-in-analysis study flows through the job graph (trim → [stability,
//! 10 perturb] → assemble). Until the physics lands, `trim` fails with "not available": that
//! failure must be clean (non-retryable, one attempt) and visible in the study.

use rotor_api::client::Client;
use rotor_e2e::{Server, Worker, case1, wait_over};
use std::time::Duration;

#[test]
fn a_builtin_study_flows_through_the_job_graph() {
    let dir = tempfile::tempdir().unwrap();
    // The per-stage graph (the default `auto` cuts a design submitted before any
    // worker asks into one job).
    let server = Server::start(
        &dir.path().join("builtin.db"),
        "builtin-token-0123456789",
        &["--job-granularity", "stages"],
    );
    let client = Client::new(&server.url, Some("builtin-token-0123456789".into()));
    let mut spec = case1();
    spec.optimizer.max_designs = spec.design_variables.len() as u32 + 1;
    let id = client.create_study(&spec).unwrap().id;
    let d0: serde_json::Value = client
        .get_json(&format!("/v1/studies/{id}/designs/0"))
        .unwrap();
    let jobs = d0["jobs"].as_array().unwrap();
    assert_eq!(
        jobs.len(),
        13,
        "trim, stability, ten perturbations, assemble"
    );
    assert_eq!(jobs[0]["kind"], "trim");
    assert_eq!(jobs[0]["state"], "ready");
    assert_eq!(jobs[1]["kind"], "stability");
    assert_eq!(jobs[1]["state"], "waiting");
    assert!(
        jobs[2..12]
            .iter()
            .all(|j| j["kind"] == "perturb" && j["state"] == "waiting")
    );
    assert_eq!(jobs[12]["kind"], "assemble");
    assert_eq!(jobs[12]["state"], "waiting");

    let cfg = dir.path().join("none.toml");
    std::fs::write(&cfg, "").unwrap();
    let _w = Worker::start(&server.url, "builtin-token-0123456789", &cfg, 1);
    let s = wait_over(&client, &id, Duration::from_secs(60));
    let designs = client.designs(&id).unwrap();
    let d0: serde_json::Value = client
        .get_json(&format!("/v1/studies/{id}/designs/0"))
        .unwrap();
    if d0["state"] == "failed" {
        let why = d0["failure"].as_str().unwrap();
        assert!(why.contains("not available"), "{why}");
        assert_eq!(d0["jobs"][0]["state"], "failed");
        assert_eq!(
            d0["jobs"][0]["attempts"], 1,
            "a non-retryable failure is not retried"
        );
        assert!(
            d0["jobs"].as_array().unwrap()[1..]
                .iter()
                .all(|j| j["state"] == "cancelled")
        );
        assert!(s.designs_failed >= 1);
        eprintln!(
            "study {}: {:?} {:?}, {} designs",
            s.state,
            s.finish_reason,
            s.error,
            designs.len()
        );
    } else {
        // The physics has landed: the design was evaluated through all thirteen jobs.
        assert_eq!(d0["state"], "evaluated");
        assert!(
            d0["jobs"]
                .as_array()
                .unwrap()
                .iter()
                .all(|j| j["state"] == "done")
        );
    }
}
