//! Independent designs are in flight together: the N+1 given starting designs are
//! all leasable at once, and the optimizer consumes their evaluations by design
//! index, so completing them in the opposite order changes nothing stored.

use rotor_api::client::Client;
use rotor_api::study::StartingSet;
use rotor_api::{JobResult, Lease, LeaseRequest};
use rotor_e2e::{Server, analytic_study, fingerprint, wait_over};
use std::collections::BTreeMap;
use std::time::Duration;

const TOKEN: &str = "in-flight-0123456789abcdef";

fn spec() -> rotor_api::StudySpec {
    let mut s = analytic_study(9);
    let given = [
        [0.5, 0.5, 0.5],
        [0.8, 0.5, 0.5],
        [0.5, 0.8, 0.5],
        [0.5, 0.5, 0.2],
    ];
    s.optimizer.starting_set = StartingSet::Given(
        given
            .iter()
            .map(|x| {
                BTreeMap::from([
                    ("x1".to_string(), x[0]),
                    ("x2".to_string(), x[1]),
                    ("x3".to_string(), x[2]),
                ])
            })
            .collect(),
    );
    s.validate().expect("valid study");
    s
}

/// The answer of a no-op analysis: a paraboloid and a ball constraint.
fn answer(lease: &Lease, worker: &LeaseRequest) -> JobResult {
    let v = &lease.job.input["design"]["variables"];
    let x = |n: &str| v[n].as_f64().unwrap();
    let (x1, x2, x3) = (x("x1"), x("x2"), x("x3"));
    let f = (x1 - 1.0).powi(2) + (x2 - 2.0).powi(2) + (x3 + 0.5).powi(2);
    let g = x1 * x1 + x2 * x2 + x3 * x3 - 4.0;
    JobResult {
        lease_id: lease.lease_id.clone(),
        job_id: lease.job.id.clone(),
        worker_id: worker.worker_id.clone(),
        output: serde_json::json!({"objective": f, "constraints": [{"name": "g_1", "value": g}], "feasible": g <= 0.0}),
        run_us: None,
    }
}

fn worker(k: usize) -> LeaseRequest {
    LeaseRequest {
        worker_id: format!("w{k}").into(),
        kinds: vec![],
        max_jobs: None,
        analysis: None,
        slots: None,
    }
}

/// Runs the study by hand; the starting set completes in index order or reversed.
fn run(reversed: bool) -> Vec<String> {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(&dir.path().join("in-flight.db"), TOKEN, &[]);
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let id = client.create_study(&spec()).unwrap().id;
    assert_eq!(client.study(&id).unwrap().designs_in_flight, 4);

    let mut held: Vec<(Lease, LeaseRequest)> = (0..4)
        .map(|k| {
            let w = worker(k);
            let l = client
                .lease(&w, Duration::from_secs(2))
                .unwrap()
                .expect("every starting design is ready at once");
            (l, w)
        })
        .collect();
    let mut indices: Vec<u32> = held.iter().map(|(l, _)| l.job.design_index).collect();
    indices.sort();
    assert_eq!(indices, [0, 1, 2, 3], "four designs in flight together");
    assert!(
        client
            .lease(&worker(9), Duration::from_millis(200))
            .unwrap()
            .is_none(),
        "nothing else is ready until the starting set is evaluated"
    );
    held.sort_by_key(|(l, _)| l.job.design_index);
    if reversed {
        held.reverse();
    }
    for (l, w) in &held {
        assert_eq!(
            client.complete(&answer(l, w)).unwrap()["status"],
            "accepted"
        );
    }
    let w = worker(0);
    loop {
        if client.study(&id).unwrap().is_over() {
            break;
        }
        if let Some(l) = client.lease(&w, Duration::from_millis(200)).unwrap() {
            client.complete(&answer(&l, &w)).unwrap();
        }
    }
    let s = wait_over(&client, &id, Duration::from_secs(10));
    assert_eq!(s.state, rotor_api::StudyState::Finished, "{s:?}");
    fingerprint(&client.designs(&id).unwrap())
}

#[test]
fn the_starting_set_is_in_flight_together_and_its_order_does_not_matter() {
    let forward = run(false);
    assert!(
        forward.len() > 4,
        "the optimizer went past the starting set"
    );
    assert_eq!(forward, run(true));
}

/// The same study with every lease request a batch (`max_jobs`): the four starting
/// designs come in one answer, each lease stands alone (a foreign completion is
/// refused, a repeat is idempotent), and the stored result is the one-at-a-time one.
fn run_batched() -> Vec<String> {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(&dir.path().join("batched.db"), TOKEN, &[]);
    let client = Client::new(&server.url, Some(TOKEN.into()));
    let id = client.create_study(&spec()).unwrap().id;
    let w = worker(0);
    let leases = client.lease_batch(&w, 8, Duration::from_secs(2)).unwrap();
    let mut indices: Vec<u32> = leases.iter().map(|l| l.job.design_index).collect();
    indices.sort();
    assert_eq!(indices, [0, 1, 2, 3], "one answer carries every ready job");
    let mut ids: Vec<&str> = leases.iter().map(|l| l.lease_id.0.as_str()).collect();
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), 4, "one lease per job");
    assert!(
        client
            .lease_batch(&worker(9), 8, Duration::from_millis(200))
            .unwrap()
            .is_empty(),
        "nothing else is ready until the starting set is evaluated"
    );
    let foreign = answer(&leases[0], &worker(9));
    let e = client.complete(&foreign).unwrap_err();
    assert_eq!(e.status(), Some(410), "{e}");
    for l in &leases {
        assert_eq!(
            client.complete(&answer(l, &w)).unwrap()["status"],
            "accepted"
        );
    }
    assert_eq!(
        client.complete(&answer(&leases[1], &w)).unwrap()["status"],
        "already_completed"
    );
    while !client.study(&id).unwrap().is_over() {
        for l in client
            .lease_batch(&w, 3, Duration::from_millis(200))
            .unwrap()
        {
            client.complete(&answer(&l, &w)).unwrap();
        }
    }
    let s = wait_over(&client, &id, Duration::from_secs(10));
    assert_eq!(s.state, rotor_api::StudyState::Finished, "{s:?}");
    fingerprint(&client.designs(&id).unwrap())
}

#[test]
fn a_batch_lease_takes_every_ready_job_and_changes_no_result() {
    assert_eq!(run_batched(), run(false));
}
