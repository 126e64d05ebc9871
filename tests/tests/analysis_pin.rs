//! One analysis build per study: the first stored result pins a study to its
//! worker's build (`rotor-worker --version`), a worker of another build gets none
//! of its jobs (it runs other studies), every done job records the worker and the
//! build, and a restarted coordinator recovers the pin. A result from a worker
//! that names no build pins nothing, and the admin route unpins a study.

use rotor_api::LeaseRequest;
use rotor_api::client::Client;
use rotor_e2e::{
    Server, Worker, analytic_answer, analytic_study, binaries, four_at_once, wait_over, wait_until,
    write_worker_config,
};
use std::time::Duration;

const TOKEN: &str = "pin-token-0123456789abcdef";

/// (worker_id, analysis) of every done job of study `id`.
fn provenance(client: &Client, id: &str, designs: i64) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for k in 0..designs {
        let d: serde_json::Value = client
            .get_json(&format!("/v1/studies/{id}/designs/{k}"))
            .unwrap();
        for j in d["jobs"].as_array().unwrap() {
            if j["state"] == "done" {
                out.push((
                    j["worker_id"].as_str().unwrap().to_string(),
                    j["analysis"].as_str().unwrap().to_string(),
                ));
            }
        }
    }
    out
}

#[test]
fn a_study_keeps_to_the_analysis_build_of_its_first_result() {
    let version = std::process::Command::new(&binaries().worker)
        .arg("--version")
        .output()
        .unwrap();
    let build = String::from_utf8_lossy(&version.stdout).trim().to_string();
    assert!(
        build.starts_with("rotor-worker ") && build.contains("+src."),
        "{build}"
    );

    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("pin.db");
    let mut server = Server::start(&db, TOKEN, &[]);
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let cfg = write_worker_config(dir.path(), &["--sleep-ms", "60"]);
    let mut a = Worker::start_with(&server.url, TOKEN, &cfg, 1, &["--worker-id", "a"]);
    let first = client.create_study(&analytic_study(10)).unwrap().id;
    wait_until(&client, &first, Duration::from_secs(30), |s| {
        s.designs_evaluated >= 2
    });
    assert_eq!(
        client.study(&first).unwrap().analysis.as_deref(),
        Some(build.as_str())
    );

    // Another build joins: it gets nothing of the first study.
    let _b = Worker::start_with(
        &server.url,
        TOKEN,
        &cfg,
        2,
        &["--worker-id", "b", "--analysis-id", "other-build"],
    );
    let s = wait_over(&client, &first, Duration::from_secs(60));
    assert_eq!(s.state, rotor_api::StudyState::Finished, "{s:?}");
    let done = provenance(&client, &first, s.designs_total);
    assert_eq!(done.len() as i64, s.designs_total);
    for (worker, analysis) in &done {
        assert_eq!((worker.as_str(), analysis.as_str()), ("a", build.as_str()));
    }

    // With only the other build left, a new study runs on it.
    a.kill();
    let second = client.create_study(&analytic_study(4)).unwrap().id;
    let s = wait_over(&client, &second, Duration::from_secs(60));
    assert_eq!(s.state, rotor_api::StudyState::Finished, "{s:?}");
    assert_eq!(s.analysis.as_deref(), Some("other-build"));
    for (worker, analysis) in provenance(&client, &second, s.designs_total) {
        assert_eq!((worker.as_str(), analysis.as_str()), ("b", "other-build"));
    }

    // A restart recovers both pins from the stored jobs.
    server.kill();
    let addr = server.url.trim_start_matches("http://").to_string();
    let restarted = Server::start(&db, TOKEN, &["--bind", &addr]);
    let client = Client::new(&restarted.url, Some(TOKEN.into()));
    assert_eq!(
        client.study(&first).unwrap().analysis.as_deref(),
        Some(build.as_str())
    );
    assert_eq!(
        client.study(&second).unwrap().analysis.as_deref(),
        Some("other-build")
    );
}

/// Two builds lease before any result is stored: the first result pins the study,
/// the other build's result is refused (409, nothing stored) and its job comes back
/// uncounted, to the pinned build only.
#[test]
fn a_result_of_another_build_is_refused_after_the_pin() {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(&dir.path().join("race.db"), TOKEN, &[]);
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let id = client.create_study(&four_at_once()).unwrap().id;
    let req = |worker: &str, build: &str| LeaseRequest {
        worker_id: worker.into(),
        kinds: vec![],
        max_jobs: None,
        analysis: Some(build.into()),
        slots: None,
    };
    let wait = Duration::from_millis(500);
    let x = client.lease(&req("wx", "build-x"), wait).unwrap().unwrap();
    let y = client.lease(&req("wy", "build-y"), wait).unwrap().unwrap();
    assert_ne!(x.job.id, y.job.id);
    client.complete(&analytic_answer(&x, "wx")).unwrap();
    assert_eq!(
        client.study(&id).unwrap().analysis.as_deref(),
        Some("build-x")
    );
    let refused = client.complete(&analytic_answer(&y, "wy")).unwrap_err();
    assert_eq!(refused.status(), Some(409), "{refused}");
    assert!(refused.to_string().contains("build-x"), "{refused}");
    let d: serde_json::Value = client
        .get_json(&format!("/v1/studies/{id}/designs/{}", y.job.design_index))
        .unwrap();
    assert_eq!(d["state"], "pending", "nothing stored: {d}");
    // The other build gets nothing more of this study; the pinned one gets the
    // refused job back at its first attempt.
    assert!(client.lease(&req("wy", "build-y"), wait).unwrap().is_none());
    let mut seen = Vec::new();
    while let Some(l) = client.lease(&req("wx", "build-x"), wait).unwrap() {
        seen.push((l.job.id.clone(), l.job.attempt));
    }
    assert!(seen.contains(&(y.job.id.clone(), 1)), "{seen:?}");
}

/// Issue 16, failure 7: a completion from a worker that names no build used to pin
/// the study to "unversioned", after which no real worker got its jobs and nothing
/// could undo it. Now it pins nothing; the first versioned result pins; the admin
/// route (main token only) clears a pin, and a restart recovers the latest pin.
#[test]
fn an_unversioned_result_pins_nothing_and_an_admin_unpins() {
    const SUBMITTER: &str = "pin-submitter-0123456789";
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("unpin.db");
    let mut server = Server::start_with(
        &db,
        TOKEN,
        &[],
        None,
        &[("ROTOR_SUBMITTER_TOKEN", SUBMITTER)],
    );
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let id = client.create_study(&four_at_once()).unwrap().id;
    let req = |worker: &str, build: Option<&str>| LeaseRequest {
        worker_id: worker.into(),
        kinds: vec![],
        max_jobs: None,
        analysis: build.map(str::to_string),
        slots: None,
    };
    let wait = Duration::from_millis(500);
    let u = client.lease(&req("wu", None), wait).unwrap().unwrap();
    client.complete(&analytic_answer(&u, "wu")).unwrap();
    assert_eq!(
        client.study(&id).unwrap().analysis,
        None,
        "unversioned pins nothing"
    );
    // A real build still gets the study's jobs, and its first result pins.
    let x = client.lease(&req("wx", Some("build-x")), wait).unwrap();
    let x = x.expect("a versioned worker gets the unpinned study's job");
    client.complete(&analytic_answer(&x, "wx")).unwrap();
    assert_eq!(
        client.study(&id).unwrap().analysis.as_deref(),
        Some("build-x")
    );
    assert!(
        client
            .lease(&req("wy", Some("build-y")), wait)
            .unwrap()
            .is_none()
    );

    // Only the main token unpins.
    let submitter = Client::new(&server.url, Some(SUBMITTER.into()));
    let e = submitter.unpin(&id).unwrap_err();
    assert_eq!(
        (e.status(), e.code()),
        (Some(403), Some("forbidden")),
        "{e}"
    );
    let e = client.unpin("no-such-study").unwrap_err();
    assert_eq!(e.status(), Some(404), "{e}");
    let a = client.unpin(&id).unwrap();
    assert_eq!(
        (a.study.as_str(), a.was.as_deref()),
        (id.as_str(), Some("build-x"))
    );
    assert_eq!(client.study(&id).unwrap().analysis, None);
    let y = client.lease(&req("wy", Some("build-y")), wait).unwrap();
    let y = y.expect("after the unpin, another build gets the study's jobs");
    client.complete(&analytic_answer(&y, "wy")).unwrap();
    assert_eq!(
        client.study(&id).unwrap().analysis.as_deref(),
        Some("build-y")
    );

    // A restart keeps the latest pin (not the smallest build name of the jobs).
    server.kill();
    let addr = server.url.trim_start_matches("http://").to_string();
    let restarted = Server::start(&db, TOKEN, &["--bind", &addr]);
    let client = Client::new(&restarted.url, Some(TOKEN.into()));
    assert_eq!(
        client.study(&id).unwrap().analysis.as_deref(),
        Some("build-y")
    );
    assert!(
        client
            .lease(&req("wx", Some("build-x")), wait)
            .unwrap()
            .is_none()
    );
    assert!(
        client
            .lease(&req("wy", Some("build-y")), wait)
            .unwrap()
            .is_some()
    );
}
