//! Bad requests get their 4xx with a clear JSON error, and nothing stored changes.

use rotor_api::client::{Client, ClientError};
use rotor_api::{JobResult, LeaseRequest};
use rotor_e2e::{Server, analytic_study};
use std::time::Duration;

const TOKEN: &str = "right-token-0123456789abcdef";

/// Everything a client can see of the stored state.
fn snapshot(c: &Client) -> String {
    let studies = c.get_text("/v1/studies").unwrap();
    let v: serde_json::Value = serde_json::from_str(&studies).unwrap();
    let mut out = studies.clone();
    for s in v.as_array().unwrap() {
        let id = s["id"].as_str().unwrap();
        out.push_str(&c.get_text(&format!("/v1/studies/{id}/designs")).unwrap());
        out.push_str(&c.get_text(&format!("/v1/studies/{id}/iterations")).unwrap());
    }
    let metrics = c.get_text("/metrics").unwrap();
    out.extend(
        metrics
            .lines()
            .filter(|l| l.starts_with("rotor_jobs{"))
            .map(|l| format!("{l}\n")),
    );
    out
}

fn expect_err(r: Result<Option<String>, ClientError>, status: u16, code: &str) -> ClientError {
    let e = r.expect_err("request must be refused");
    assert_eq!(e.status(), Some(status), "{e}");
    assert_eq!(e.code(), Some(code), "{e}");
    if let ClientError::Status { message, .. } = &e {
        assert!(!message.is_empty());
        assert!(
            !message.to_lowercase().contains("sqlx"),
            "leaks internals: {message}"
        );
    }
    e
}

#[test]
fn bad_requests_are_refused_and_change_nothing() {
    let dir = tempfile::tempdir().unwrap();
    // A small body limit, so that the oversized request fits in the socket buffers and
    // the client reads the early 413 instead of failing to write the rest.
    let server = Server::start(
        &dir.path().join("bad.db"),
        TOKEN,
        &["--lease-ttl-ms", "300", "--max-body-bytes", "65536"],
    );
    let good = Client::new(&server.url, Some(TOKEN.into()));
    let spec_json = serde_json::to_string(&analytic_study(10)).unwrap();
    let id = good.create_study(&analytic_study(10)).unwrap().id;
    let before = snapshot(&good);

    // Missing and wrong token.
    let anon = Client::new(&server.url, None);
    expect_err(
        anon.post_raw("/v1/studies", &spec_json),
        401,
        "unauthorized",
    );
    let wrong = Client::new(&server.url, Some("wrong-token".into()));
    expect_err(
        wrong.post_raw("/v1/studies", &spec_json),
        401,
        "unauthorized",
    );
    expect_err(
        wrong.post_raw(&format!("/v1/studies/{id}/cancel"), "{}"),
        401,
        "unauthorized",
    );
    expect_err(
        anon.post_raw("/v1/jobs/lease", r#"{"worker_id":"w"}"#),
        401,
        "unauthorized",
    );

    // Malformed JSON.
    expect_err(
        good.post_raw("/v1/studies", r#"{"name": "x", "rotor": "#),
        400,
        "bad_request",
    );
    expect_err(
        good.post_raw("/v1/jobs/lease", "not json"),
        400,
        "bad_request",
    );

    // A batch lease asks for 1 to 64 jobs: the field is named.
    for body in [
        r#"{"worker_id":"w","max_jobs":0}"#,
        r#"{"worker_id":"w","max_jobs":65}"#,
    ] {
        let e = expect_err(good.post_raw("/v1/jobs/lease", body), 400, "bad_request");
        let ClientError::Status { body: Some(b), .. } = e else {
            panic!()
        };
        assert_eq!(b.field.as_deref(), Some("max_jobs"), "{body}");
    }
    expect_err(
        good.post_raw("/v1/jobs/lease", r#"{"worker_id":"w","max_jobs":"all"}"#),
        400,
        "bad_request",
    );

    // A spec with an invalid field: the field is named.
    let mut bad: serde_json::Value = serde_json::from_str(&spec_json).unwrap();
    bad["optimizer"]["move_limits"]["relative"] = serde_json::json!(5.0);
    let e = expect_err(
        good.post_raw("/v1/studies", &bad.to_string()),
        422,
        "invalid_study",
    );
    let ClientError::Status { body: Some(b), .. } = e else {
        panic!()
    };
    assert_eq!(b.field.as_deref(), Some("optimizer.move_limits.relative"));
    let mut unknown: serde_json::Value = serde_json::from_str(&spec_json).unwrap();
    unknown["rotor"]["blade_count"] = serde_json::json!(4);
    let e = expect_err(
        good.post_raw("/v1/studies", &unknown.to_string()),
        422,
        "invalid_study",
    );
    assert!(e.to_string().contains("blade_count"), "{e}");

    // Unknown study id, design, job and route.
    let e = good
        .get_json::<serde_json::Value>("/v1/studies/no-such-study")
        .unwrap_err();
    assert_eq!((e.status(), e.code()), (Some(404), Some("not_found")));
    expect_err(
        good.post_raw("/v1/studies/no-such-study/cancel", "{}"),
        404,
        "not_found",
    );
    let e = good
        .get_json::<serde_json::Value>(&format!("/v1/studies/{id}/designs/999"))
        .unwrap_err();
    assert_eq!(e.status(), Some(404));
    let e = good
        .get_json::<serde_json::Value>("/v1/nothing-here")
        .unwrap_err();
    assert_eq!(e.status(), Some(404));

    // Oversized body (the limit is 64 KiB here, 1 MiB by default).
    let big = format!("{{\"name\": \"{}\"}}", "x".repeat(100_000));
    expect_err(good.post_raw("/v1/studies", &big), 413, "payload_too_large");
    // The worker protocol takes larger bodies (analysis outputs): read, then refused
    // for its shape.
    expect_err(good.post_raw("/v1/jobs/lease", &big), 400, "bad_request");

    assert_eq!(
        snapshot(&good),
        before,
        "a refused request changed stored state"
    );

    // A result posted with an expired lease.
    let req = LeaseRequest {
        worker_id: "slow-worker".into(),
        kinds: vec![],
        max_jobs: None,
        analysis: None,
        slots: None,
    };
    let lease = good
        .lease(&req, Duration::from_secs(2))
        .unwrap()
        .expect("a ready job");
    std::thread::sleep(Duration::from_millis(700));
    let leased = snapshot(&good);
    let result = JobResult {
        lease_id: lease.lease_id.clone(),
        job_id: lease.job.id.clone(),
        worker_id: req.worker_id.clone(),
        output: serde_json::json!({"objective": 1.0, "constraints": [{"name": "g_1", "value": -1.0}], "feasible": true}),
        run_us: None,
    };
    let e = good.complete(&result).unwrap_err();
    assert_eq!(
        (e.status(), e.code()),
        (Some(410), Some("lease_expired")),
        "{e}"
    );
    assert_eq!(
        snapshot(&good),
        leased,
        "the refused result changed stored state"
    );
    let d0: serde_json::Value = good
        .get_json(&format!("/v1/studies/{id}/designs/0"))
        .unwrap();
    assert_eq!(d0["state"], "pending");

    // A foreign lease is refused; the owner's completion is idempotent.
    let lease = good
        .lease(&req, Duration::from_secs(2))
        .unwrap()
        .expect("requeued job");
    assert_eq!(lease.job.attempt, 2);
    let foreign = JobResult {
        worker_id: "someone-else".into(),
        lease_id: lease.lease_id.clone(),
        job_id: lease.job.id.clone(),
        output: result.output.clone(),
        run_us: None,
    };
    let e = good.complete(&foreign).unwrap_err();
    assert_eq!(e.status(), Some(410), "{e}");
    let mine = JobResult {
        lease_id: lease.lease_id.clone(),
        job_id: lease.job.id.clone(),
        ..result
    };
    assert_eq!(good.complete(&mine).unwrap()["status"], "accepted");
    let after_first = snapshot(&good);
    assert_eq!(good.complete(&mine).unwrap()["status"], "already_completed");
    assert_eq!(snapshot(&good), after_first);
}
