//! Lease life: heartbeats keep a long job's short lease alive; leases that keep
//! expiring exhaust the attempts, the design fails with the reason, and the study
//! goes on.

use rotor_api::LeaseRequest;
use rotor_api::client::Client;
use rotor_e2e::{
    Server, Worker, analytic_study, four_at_once, wait_over, wait_until, write_worker_config,
};
use std::time::Duration;

const TOKEN: &str = "lease-token-0123456789abcdef";

fn metric(client: &Client, name: &str) -> f64 {
    let text = client.get_text("/metrics").unwrap();
    text.lines()
        .find_map(|l| l.strip_prefix(name).and_then(|v| v.trim().parse().ok()))
        .unwrap_or(0.0)
}

#[test]
fn heartbeats_keep_a_job_longer_than_its_lease() {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(&dir.path().join("hb.db"), TOKEN, &["--lease-ttl-ms", "300"]);
    let client = Client::new(&server.url, Some(TOKEN.into()));
    // Each analysis takes 900 ms, three lease durations.
    let cfg = write_worker_config(dir.path(), &["--sleep-ms", "900"]);
    let _w = Worker::start(&server.url, TOKEN, &cfg, 2);
    let id = client.create_study(&analytic_study(4)).unwrap().id;
    let s = wait_over(&client, &id, Duration::from_secs(60));
    assert_eq!(s.state, rotor_api::StudyState::Finished, "{s:?}");
    assert_eq!(s.designs_evaluated, 4);
    assert_eq!(metric(&client, "rotor_lease_expiries_total"), 0.0);
}

#[test]
fn leases_taken_ahead_are_heartbeated_while_they_wait() {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(
        &dir.path().join("ahead.db"),
        TOKEN,
        &["--lease-ttl-ms", "300"],
    );
    let client = Client::new(&server.url, Some(TOKEN.into()));
    // One slot and two leases ahead of it: the second waits 900 ms and the third
    // 1800 ms before they start, three and six lease durations.
    let cfg = write_worker_config(dir.path(), &["--sleep-ms", "900"]);
    let _w = Worker::start_with(&server.url, TOKEN, &cfg, 1, &["--prefetch", "2"]);
    // Four designs ready at once (a given starting set), then the optimizer's.
    let id = client.create_study(&four_at_once()).unwrap().id;
    let s = wait_over(&client, &id, Duration::from_secs(60));
    assert_eq!(s.state, rotor_api::StudyState::Finished, "{s:?}");
    assert!(s.designs_evaluated >= 4, "{s:?}");
    assert_eq!(metric(&client, "rotor_lease_expiries_total"), 0.0);
    assert_eq!(metric(&client, "rotor_job_retries_total"), 0.0);
}

#[test]
fn a_job_whose_leases_keep_expiring_fails_its_design() {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(
        &dir.path().join("expire.db"),
        TOKEN,
        &["--lease-ttl-ms", "200", "--max-attempts", "2"],
    );
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let id = client.create_study(&analytic_study(6)).unwrap().id;
    let req = LeaseRequest {
        worker_id: "vanishing".into(),
        kinds: vec![],
        max_jobs: None,
        analysis: None,
        slots: None,
    };
    // Design 0's job, leased and abandoned twice.
    for attempt in 1..=2 {
        let lease = client
            .lease(&req, Duration::from_secs(2))
            .unwrap()
            .expect("a job");
        assert_eq!(lease.job.design_index, 0);
        assert_eq!(lease.job.attempt, attempt);
        std::thread::sleep(Duration::from_millis(500));
    }
    let s = wait_until(&client, &id, Duration::from_secs(10), |s| {
        s.designs_failed >= 1
    });
    let d0: serde_json::Value = client
        .get_json(&format!("/v1/studies/{id}/designs/0"))
        .unwrap();
    assert_eq!(d0["state"], "failed");
    let why = d0["failure"].as_str().unwrap();
    assert!(
        why.contains("2 attempts") && why.contains("expired"),
        "{why}"
    );
    assert_eq!(metric(&client, "rotor_lease_expiries_total"), 2.0);
    assert_eq!(metric(&client, "rotor_job_retries_total"), 1.0);
    // The optimizer treats the failure as an infeasible design and goes on.
    assert_eq!(s.state, rotor_api::StudyState::Running);
    let cfg = write_worker_config(dir.path(), &[]);
    let _w = Worker::start(&server.url, TOKEN, &cfg, 1);
    let s = wait_over(&client, &id, Duration::from_secs(60));
    assert!(s.designs_evaluated >= 1, "{s:?}");
    assert_eq!(s.designs_failed, 1);
}
