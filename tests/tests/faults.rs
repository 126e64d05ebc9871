//! Faults: a worker killed mid-job, the coordinator killed mid-study and restarted.
//! Either way the study completes with the same designs and evaluations as a clean run.
//! A second coordinator on the database of a running one is refused.

use rotor_api::client::Client;
use rotor_e2e::{
    Server, Worker, analytic_study, binaries, fingerprint, metric, reference_run, wait_over,
    wait_until, write_worker_config,
};
use std::time::Duration;

const TOKEN: &str = "e2e-token-0123456789abcdef";

fn submit(client: &Client) -> String {
    client.create_study(&analytic_study(10)).unwrap().id
}

/// A clean run: one worker, no faults.
fn reference() -> Vec<String> {
    let dir = tempfile::tempdir().unwrap();
    reference_run(dir.path(), TOKEN, &analytic_study(10), &[])
}

#[test]
fn a_worker_killed_mid_job_changes_nothing() {
    let expected = reference();
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(
        &dir.path().join("kill-worker.db"),
        TOKEN,
        &["--lease-ttl-ms", "600"],
    );
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let slow = write_worker_config(dir.path(), &["--sleep-ms", "400"]);
    let mut a = Worker::start(&server.url, TOKEN, &slow, 1);
    let id = submit(&client);
    // Let a few designs through, then catch the worker holding a lease and kill it.
    wait_until(&client, &id, Duration::from_secs(30), |s| {
        s.designs_evaluated >= 2
    });
    let t0 = std::time::Instant::now();
    while metric(&client, "rotor_jobs{state=\"leased\"}") < 1.0 {
        assert!(
            t0.elapsed() < Duration::from_secs(10),
            "worker never held a lease"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    a.kill();
    let fast = dir.path().join("fast");
    std::fs::create_dir(&fast).unwrap();
    let cfg = write_worker_config(&fast, &[]);
    let _b = Worker::start(&server.url, TOKEN, &cfg, 1);
    let s = wait_over(&client, &id, Duration::from_secs(60));
    assert_eq!(s.state, rotor_api::StudyState::Finished, "{s:?}");
    assert!(
        metric(&client, "rotor_lease_expiries_total") >= 1.0,
        "the killed worker's lease expired"
    );
    assert_eq!(fingerprint(&client.designs(&id).unwrap()), expected);
}

#[test]
fn the_coordinator_killed_mid_study_and_restarted_changes_nothing() {
    let expected = reference();
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("kill-server.db");
    let mut s1 = Server::start(&db, TOKEN, &[]);
    let client = Client::new(&s1.url, Some(TOKEN.into()));
    let cfg = write_worker_config(dir.path(), &["--sleep-ms", "100"]);
    let _w = Worker::start(&s1.url, TOKEN, &cfg, 2);
    let id = submit(&client);
    wait_until(&client, &id, Duration::from_secs(30), |s| {
        s.designs_evaluated >= 3
    });
    // A second coordinator on the same file is refused (it would lease the
    // same jobs again), naming the first one's pid.
    let second = std::process::Command::new(&binaries().server)
        .arg("--db")
        .arg(&db)
        .args(["--token", TOKEN, "--bind", "127.0.0.1:0"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&second.stderr);
    assert!(!second.status.success(), "{err}");
    assert!(
        err.contains("in use by another coordinator")
            && err.contains(&format!("pid {}", s1.child.id())),
        "{err}"
    );
    // SIGKILL releases the lock: the restart below takes it.
    s1.kill();
    std::thread::sleep(Duration::from_millis(300));
    // Same address, so the worker (backing off meanwhile) finds it again.
    let addr = s1.url.trim_start_matches("http://").to_string();
    let s2 = Server::start(&db, TOKEN, &["--bind", &addr]);
    assert_eq!(s2.url, s1.url);
    let s = wait_over(&client, &id, Duration::from_secs(60));
    assert_eq!(s.state, rotor_api::StudyState::Finished, "{s:?}");
    assert_eq!(fingerprint(&client.designs(&id).unwrap()), expected);
}

#[test]
fn a_worker_stops_cleanly_on_sigterm() {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(&dir.path().join("term.db"), TOKEN, &[]);
    let cfg = write_worker_config(dir.path(), &[]);
    let mut w = Worker::start(&server.url, TOKEN, &cfg, 2);
    std::thread::sleep(Duration::from_millis(300));
    let status = w.terminate();
    assert!(status.success(), "worker exit {status}");
}

#[test]
fn a_worker_finishes_its_job_on_sigterm() {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(&dir.path().join("term-busy.db"), TOKEN, &[]);
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let slow = write_worker_config(dir.path(), &["--sleep-ms", "600"]);
    let mut w = Worker::start(&server.url, TOKEN, &slow, 1);
    let _id = submit(&client);
    let t0 = std::time::Instant::now();
    while metric(&client, "rotor_jobs{state=\"leased\"}") < 1.0 {
        assert!(
            t0.elapsed() < Duration::from_secs(10),
            "worker never held a lease"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    let status = w.terminate();
    assert!(status.success(), "worker exit {status}");
    assert!(
        metric(&client, "rotor_jobs_completed_total") >= 1.0,
        "the job in hand was finished"
    );
    assert_eq!(metric(&client, "rotor_jobs{state=\"leased\"}"), 0.0);
    assert_eq!(metric(&client, "rotor_lease_expiries_total"), 0.0);
}

#[test]
fn a_worker_with_a_wrong_token_stops_with_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(&dir.path().join("token.db"), TOKEN, &[]);
    let cfg = write_worker_config(dir.path(), &[]);
    let mut w = Worker::start(&server.url, "not-the-token", &cfg, 1);
    let t0 = std::time::Instant::now();
    let status = loop {
        if let Some(s) = w.child.try_wait().unwrap() {
            break s;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(10),
            "worker kept running"
        );
        std::thread::sleep(Duration::from_millis(20));
    };
    assert!(!status.success());
}

#[test]
fn a_worker_leasing_for_six_slots_at_once_changes_nothing() {
    let expected = reference();
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(&dir.path().join("six.db"), TOKEN, &[]);
    let cfg = write_worker_config(dir.path(), &[]);
    let _w = Worker::start(&server.url, TOKEN, &cfg, 6);
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let id = submit(&client);
    let s = wait_over(&client, &id, Duration::from_secs(60));
    assert_eq!(s.state, rotor_api::StudyState::Finished, "{s:?}");
    assert_eq!(fingerprint(&client.designs(&id).unwrap()), expected);
}
