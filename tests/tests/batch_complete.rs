//! `POST /v1/jobs/complete`: several results in one request, each judged on its own
//! (accepted, already completed, expired or foreign lease, cancelled job, unknown
//! job); a refused one changes nothing stored, and a bad batch is a 4xx naming the
//! field.

use rotor_api::client::{Client, ClientError};
use rotor_api::{CompletionStatus, JobResult, Lease, LeaseRequest};
use rotor_e2e::{Server, analytic_answer, analytic_study, four_at_once};
use std::time::Duration;

const TOKEN: &str = "batch-token-0123456789abcdef";

fn worker() -> LeaseRequest {
    LeaseRequest {
        worker_id: "batch-worker".into(),
        kinds: vec![],
        max_jobs: None,
        analysis: None,
        slots: None,
    }
}

/// The analytic answer for a lease, from this test's worker.
fn answer(lease: &Lease) -> JobResult {
    analytic_answer(lease, &worker().worker_id.0)
}

/// One design as the REST view shows it, with its jobs.
fn design(c: &Client, study: &str, index: u32) -> serde_json::Value {
    c.get_json(&format!("/v1/studies/{study}/designs/{index}"))
        .unwrap()
}

fn statuses(c: &Client, results: &[JobResult]) -> Vec<CompletionStatus> {
    let a = c.complete_batch(results).unwrap();
    for (item, r) in a.results.iter().zip(results) {
        assert_eq!(item.job_id, r.job_id, "answers in the request's order");
        assert_eq!(
            item.message.is_some(),
            !item.status.is_stored(),
            "a refusal says why, a stored result does not: {item:?}"
        );
    }
    a.results.iter().map(|i| i.status).collect()
}

#[test]
fn each_result_of_a_batch_is_judged_on_its_own() {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(
        &dir.path().join("batch.db"),
        TOKEN,
        &["--lease-ttl-ms", "2000"],
    );
    let c = Client::new(&server.url, Some(TOKEN.into()));
    let s1 = c.create_study(&four_at_once()).unwrap().id;
    let w = worker();

    // A lease left to expire (2 s, and the reaper runs every 0.5 s): its job goes
    // back to the queue.
    let stale = c
        .lease(&w, Duration::from_secs(2))
        .unwrap()
        .expect("a ready job");
    std::thread::sleep(Duration::from_millis(3000));
    // A second study, to be cancelled with one of its jobs leased.
    let s2 = c.create_study(&analytic_study(10)).unwrap().id;
    let leases = c.lease_batch(&w, 64, Duration::from_secs(2)).unwrap();
    let (mine, theirs): (Vec<&Lease>, Vec<&Lease>) =
        leases.iter().partition(|l| l.job.study_id.0 == s1);
    assert_eq!(mine.len(), 4, "the requeued job and the three others");
    let again = mine
        .iter()
        .find(|l| l.job.id == stale.job.id)
        .expect("the expired job, leased again");
    assert_eq!(again.job.attempt, 2);
    let fresh: Vec<&Lease> = mine
        .iter()
        .copied()
        .filter(|l| l.job.id != stale.job.id)
        .collect();
    let (b, cc, d) = (fresh[0], fresh[1], fresh[2]);
    let cancelled = theirs.first().expect("a job of the second study");

    assert_eq!(c.complete(&answer(b)).unwrap()["status"], "accepted");
    c.cancel(&s2).unwrap();

    let a_before = design(&c, &s1, stale.job.design_index);
    let d_before = design(&c, &s1, d.job.design_index);
    let s2_before = c.get_text(&format!("/v1/studies/{s2}/designs")).unwrap();
    let foreign = JobResult {
        worker_id: "someone-else".into(),
        ..answer(d)
    };
    let unknown = JobResult {
        job_id: "999999".into(),
        ..answer(b)
    };
    let garbled = JobResult {
        job_id: "not-a-job".into(),
        ..answer(b)
    };
    let batch = [
        answer(b),
        answer(cc),
        answer(&stale),
        foreign,
        answer(cancelled),
        unknown,
        garbled,
    ];
    use CompletionStatus::*;
    assert_eq!(
        statuses(&c, &batch),
        [
            AlreadyCompleted,
            Accepted,
            LeaseExpired,
            LeaseExpired,
            Conflict,
            NotFound,
            NotFound
        ]
    );
    // The refused results changed nothing: the expired job and the foreign lease's
    // job are as they were (still leased to their current holder), the cancelled
    // study too; the accepted ones are stored.
    assert_eq!(design(&c, &s1, stale.job.design_index), a_before);
    assert_eq!(design(&c, &s1, d.job.design_index), d_before);
    assert_eq!(
        c.get_text(&format!("/v1/studies/{s2}/designs")).unwrap(),
        s2_before
    );
    for l in [b, cc] {
        assert_eq!(design(&c, &s1, l.job.design_index)["state"], "evaluated");
    }
    assert_eq!(a_before["state"], "pending");

    // The current holders still complete them (the same result twice in one batch:
    // stored once), and a repeated batch is idempotent.
    let rest = [answer(again), answer(d), answer(d)];
    assert_eq!(statuses(&c, &rest), [Accepted, Accepted, AlreadyCompleted]);
    let evaluated = c.study(&s1).unwrap().designs_evaluated;
    assert!(evaluated >= 4, "{evaluated}");
    let after = c.get_text(&format!("/v1/studies/{s1}/designs")).unwrap();
    assert_eq!(
        statuses(&c, &[answer(cc), answer(again), answer(d)]),
        [AlreadyCompleted, AlreadyCompleted, AlreadyCompleted]
    );
    assert_eq!(
        c.get_text(&format!("/v1/studies/{s1}/designs")).unwrap(),
        after
    );
}

fn refused(r: Result<Option<String>, ClientError>, status: u16, field: Option<&str>) -> String {
    let e = r.expect_err("the batch must be refused");
    assert_eq!(e.status(), Some(status), "{e}");
    let ClientError::Status {
        body: Some(body), ..
    } = &e
    else {
        panic!("not a JSON error: {e}");
    };
    assert_eq!(body.field.as_deref(), field, "{e}");
    assert!(!body.detail.is_empty());
    body.code.clone()
}

#[test]
fn a_bad_batch_is_refused_and_changes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(
        &dir.path().join("bad-batch.db"),
        TOKEN,
        &["--max-result-bytes", "65536"],
    );
    let c = Client::new(&server.url, Some(TOKEN.into()));
    let s1 = c.create_study(&four_at_once()).unwrap().id;
    let lease = c
        .lease(&worker(), Duration::from_secs(2))
        .unwrap()
        .expect("a ready job");
    let good = serde_json::to_value(answer(&lease)).unwrap();
    let snapshot = || {
        (
            c.get_text(&format!(
                "/v1/studies/{s1}/designs/{}",
                lease.job.design_index
            ))
            .unwrap(),
            c.get_text(&format!("/v1/studies/{s1}/iterations")).unwrap(),
        )
    };
    let before = snapshot();
    let post = |body: &serde_json::Value| c.post_raw("/v1/jobs/complete", &body.to_string());
    let path = "/v1/jobs/complete";

    let code = refused(
        post(&serde_json::json!({"results": []})),
        400,
        Some("results"),
    );
    assert_eq!(code, "bad_request");
    let many = vec![good.clone(); rotor_api::MAX_RESULTS_PER_BATCH + 1];
    refused(
        post(&serde_json::json!({ "results": many })),
        400,
        Some("results"),
    );
    let mut no_output = good.clone();
    no_output.as_object_mut().unwrap().remove("output");
    refused(
        post(&serde_json::json!({ "results": [good.clone(), no_output] })),
        400,
        Some("results[1]"),
    );
    let mut wrong_type = good.clone();
    wrong_type["lease_id"] = 7.into();
    refused(
        post(&serde_json::json!({ "results": [wrong_type] })),
        400,
        Some("results[0].lease_id"),
    );
    refused(
        post(&serde_json::json!({ "results": [good.clone()], "lease_next": 1 })),
        400,
        Some("lease_next"),
    );
    refused(
        post(&serde_json::json!({ "results": good.clone() })),
        400,
        Some("results"),
    );
    // Cut short: malformed, at the field where it broke off.
    let code = refused(
        c.post_raw(path, r#"{"results": [{"lease_id": "#),
        400,
        Some("results[0].lease_id"),
    );
    assert_eq!(code, "bad_request");
    // Larger than --max-result-bytes.
    let mut big = good.clone();
    big["output"]["diagnostics"] = serde_json::json!({"pad": "x".repeat(70_000)});
    let code = refused(post(&serde_json::json!({ "results": [big] })), 413, None);
    assert_eq!(code, "payload_too_large");
    let anon = Client::new(&server.url, None);
    let code = refused(
        anon.post_raw(
            path,
            &serde_json::json!({ "results": [good.clone()] }).to_string(),
        ),
        401,
        None,
    );
    assert_eq!(code, "unauthorized");
    assert_eq!(snapshot(), before, "a refused batch changed stored state");

    // The same result, well formed, is then taken.
    assert_eq!(
        statuses(&c, &[answer(&lease)]),
        [CompletionStatus::Accepted]
    );
}
