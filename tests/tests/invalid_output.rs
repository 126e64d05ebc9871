//! Issue 16, failure 8: job outputs are checked against their stage's shape when
//! a worker posts them. Before, a bogus trim output was answered 200 (the design
//! failed later, in the job that read it) and a malformed final evaluation was
//! answered `accepted` while its design was marked failed. Now a malformed output
//! is answered 422 `invalid_output`, nothing of it is stored, and it counts as a
//! failed attempt of its job: requeued while attempts remain, then the design
//! fails with the reason. A well-formed output is accepted as before.

use rotor_api::client::Client;
use rotor_api::{CompletionStatus, JobKind, Lease, LeaseRequest};
use rotor_e2e::{Server, analytic_answer, case1, four_at_once};
use std::time::Duration;

const TOKEN: &str = "invalid-output-token-0123";

fn lease(client: &Client, kind: JobKind) -> Lease {
    let req = LeaseRequest {
        worker_id: "w".into(),
        kinds: vec![kind],
        max_jobs: None,
        analysis: Some("test-build".into()),
        slots: None,
    };
    client
        .lease(&req, Duration::from_secs(5))
        .unwrap()
        .expect("a ready job")
}

fn answer(l: &Lease, output: serde_json::Value) -> rotor_api::JobResult {
    rotor_api::JobResult {
        lease_id: l.lease_id.clone(),
        job_id: l.job.id.clone(),
        worker_id: "w".into(),
        output,
        run_us: None,
    }
}

/// The refusal of a malformed output: 422, code `invalid_output`, field `output`.
fn refused(client: &Client, r: &rotor_api::JobResult) -> String {
    let e = client.complete(r).unwrap_err();
    assert_eq!(
        (e.status(), e.code()),
        (Some(422), Some("invalid_output")),
        "{e}"
    );
    match &e {
        rotor_api::client::ClientError::Status { body: Some(b), .. } => {
            assert_eq!(b.field.as_deref(), Some("output"));
            b.detail.clone()
        }
        other => panic!("{other}"),
    }
}

#[test]
fn a_malformed_trim_output_is_a_failed_attempt_and_then_fails_the_design() {
    let dir = tempfile::tempdir().unwrap();
    // A trim job to answer: the per-stage graph (`auto` would cut a design
    // submitted before any worker asks into one job).
    let server = Server::start(
        &dir.path().join("trim.db"),
        TOKEN,
        &["--job-granularity", "stages"],
    );
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let id = client.create_study(&case1()).unwrap().id;
    let first = lease(&client, JobKind::Trim);
    let (job, design) = (first.job.id.clone(), first.job.design_index);
    let bogus = [
        serde_json::json!({"bogus": 1}),
        serde_json::json!({"residual_norm": "small"}),
        serde_json::json!([]),
    ];
    let mut l = first;
    for (attempt, output) in bogus.iter().enumerate() {
        assert_eq!(l.job.id, job);
        assert_eq!(l.job.attempt as usize, attempt + 1);
        let detail = refused(&client, &answer(&l, output.clone()));
        assert!(detail.contains("invalid trim output"), "{detail}");
        let d: serde_json::Value = client
            .get_json(&format!("/v1/studies/{id}/designs/{design}"))
            .unwrap();
        if attempt + 1 < 3 {
            assert!(detail.contains("requeued"), "{detail}");
            assert_eq!(d["state"], "pending", "{d}");
            l = lease(&client, JobKind::Trim);
        } else {
            assert!(detail.contains("the design failed"), "{detail}");
            assert_eq!(d["state"], "failed", "{d}");
            assert!(
                d["failure"]
                    .as_str()
                    .unwrap_or("")
                    .contains("invalid trim output"),
                "{d}"
            );
        }
    }
    // Nothing of the refused outputs was stored as the job's output.
    let d: serde_json::Value = client
        .get_json(&format!("/v1/studies/{id}/designs/{design}"))
        .unwrap();
    let trim = d["jobs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|j| j["kind"] == "trim")
        .unwrap();
    assert_ne!(trim["state"], "done", "{trim}");
}

#[test]
fn a_malformed_evaluation_is_refused_not_accepted_and_a_good_one_is_taken() {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(&dir.path().join("eval.db"), TOKEN, &[]);
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let id = client.create_study(&four_at_once()).unwrap().id;
    let l = lease(&client, JobKind::External);
    let design = l.job.design_index;
    // No constraints; a constraint of another name; not an object.
    for output in [
        serde_json::json!({"objective": 1.0}),
        serde_json::json!({"objective": 1.0, "constraints": [{"name": "g_9", "value": 0.0}]}),
    ] {
        let l = if output["constraints"].is_null() {
            l.clone()
        } else {
            lease(&client, JobKind::External)
        };
        assert_eq!(l.job.design_index, design);
        let detail = refused(&client, &answer(&l, output));
        assert!(detail.contains("invalid external output"), "{detail}");
        let d: serde_json::Value = client
            .get_json(&format!("/v1/studies/{id}/designs/{design}"))
            .unwrap();
        assert_eq!(d["state"], "pending", "{d}");
    }
    // In a batch the same refusal is the item's status; then a good answer at the
    // third attempt is accepted and the design evaluated.
    let l = lease(&client, JobKind::External);
    assert_eq!((l.job.design_index, l.job.attempt), (design, 3));
    let batch = client
        .complete_batch(&[answer(&l, serde_json::json!("not an evaluation"))])
        .unwrap();
    assert_eq!(batch.results[0].status, CompletionStatus::InvalidOutput);
    let d: serde_json::Value = client
        .get_json(&format!("/v1/studies/{id}/designs/{design}"))
        .unwrap();
    assert_eq!(d["state"], "failed", "three malformed attempts: {d}");

    let next = lease(&client, JobKind::External);
    assert_ne!(next.job.design_index, design);
    let ok = client.complete(&analytic_answer(&next, "w")).unwrap();
    assert_eq!(ok["status"], "accepted", "{ok}");
}
