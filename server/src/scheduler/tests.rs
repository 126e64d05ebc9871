//! Group commit, deterministically: completions queued behind a held write lock are
//! stored by one leader in one transaction, each answered for itself.

use rotor_api::study::{
    AnalysisChoice, Bounds, DesignVariable, ExternalAnalysis, StartingSet, VariableTarget,
};
use rotor_api::{DesignState, JobResult, Lease, LeaseRequest, StudySpec};
use std::collections::BTreeMap;
use std::time::Duration;

use super::{ReportStatus, SchedError, Scheduler, SchedulerConfig, locked};
use crate::store::{Store, designs};

/// Case 1's file with an external two-variable analysis and four given designs.
pub(super) fn spec() -> StudySpec {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../studies/case1-soft-inplane.toml"
    ))
    .unwrap();
    let mut s = StudySpec::from_toml_str(&text).unwrap();
    s.name = "group-commit".into();
    s.analysis = AnalysisChoice::External(ExternalAnalysis {
        command: "none".into(),
        constraints: 1,
    });
    s.constraints.linear.clear();
    let var = |name: &str| DesignVariable {
        name: name.into(),
        target: VariableTarget::External,
        station: None,
        baseline: 0.5,
        bounds: Bounds {
            lower: -3.0,
            upper: 3.0,
        },
        scale: 1.0,
    };
    s.design_variables = vec![var("x1"), var("x2")];
    s.optimizer.max_designs = 6;
    s.optimizer.move_limits.absolute.clear();
    s.optimizer.move_limits.schedule.clear();
    s.optimizer.move_limits.relative = 0.5;
    s.optimizer.restoration.enabled = false;
    s.optimizer.starting_set = StartingSet::Given(
        [[0.5, 0.5], [0.8, 0.5], [0.5, 0.8], [0.2, 0.2]]
            .iter()
            .map(|x| BTreeMap::from([("x1".to_string(), x[0]), ("x2".to_string(), x[1])]))
            .collect(),
    );
    s.validate().expect("valid study");
    s
}

pub(super) fn result(l: &Lease, worker: &str, lease_id: Option<&str>) -> JobResult {
    let v = &l.job.input["design"]["variables"];
    let (x1, x2) = (v["x1"].as_f64().unwrap(), v["x2"].as_f64().unwrap());
    let g = x1 * x1 + x2 * x2 - 4.0;
    JobResult {
        lease_id: lease_id.map_or(l.lease_id.clone(), |s| rotor_api::LeaseId(s.into())),
        job_id: l.job.id.clone(),
        worker_id: worker.to_string().into(),
        output: serde_json::json!({"objective": (x1 - 1.0).powi(2) + (x2 - 2.0).powi(2),
            "constraints": [{"name": "g_1", "value": g}], "feasible": g <= 0.0}),
        run_us: None,
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn completions_queued_behind_the_lock_are_stored_together() {
    let dir = tempfile::tempdir().unwrap();
    let store = Store::open(&dir.path().join("group.db")).await.unwrap();
    let sched = Scheduler::new(store, SchedulerConfig::default());
    sched.recover().await.unwrap();
    let study = sched.create_study(spec()).await.unwrap().0;
    let mut leases = Vec::new();
    for k in 0..4 {
        let w = format!("w{k}");
        let req = LeaseRequest {
            worker_id: w.clone().into(),
            kinds: vec![],
            max_jobs: None,
            analysis: None,
            slots: None,
        };
        let l = sched.lease(&req, Duration::ZERO).await.unwrap();
        leases.push((l.expect("the four given designs are ready at once"), w));
    }
    let mut submissions: Vec<JobResult> = leases.iter().map(|(l, w)| result(l, w, None)).collect();
    submissions.push(result(&leases[0].0, &leases[0].1, None));
    submissions.push(result(&leases[1].0, &leases[1].1, Some("not-a-lease")));

    let held = sched.write_lock.lock().await;
    let handles: Vec<_> = submissions
        .into_iter()
        .map(|r| {
            let s = sched.clone();
            tokio::spawn(async move { s.complete(&r.job_id.0.clone(), &r).await })
        })
        .collect();
    while locked(&sched.completions).len() < 6 {
        tokio::time::sleep(Duration::from_millis(1)).await;
    }
    drop(held);
    let mut answers = Vec::new();
    for h in handles {
        answers.push(h.await.unwrap());
    }
    assert!(locked(&sched.completions).is_empty());
    let status = |a: &Result<ReportStatus, SchedError>| a.as_ref().ok().copied();
    for a in &answers[1..4] {
        assert_eq!(status(a), Some(ReportStatus::Accepted), "{a:?}");
    }
    // The repeated completion of job 0 (in the same batch, either order).
    let mut first_job = [status(&answers[0]), status(&answers[4])];
    first_job.sort_by_key(|s| format!("{s:?}"));
    assert_eq!(
        first_job,
        [
            Some(ReportStatus::Accepted),
            Some(ReportStatus::AlreadyCompleted)
        ]
    );
    assert!(
        matches!(answers[5], Err(SchedError::LeaseGone(_))),
        "{:?}",
        answers[5]
    );

    let mut c = sched.store().read().await.unwrap();
    let counts = designs::counts(&mut c, &study).await.unwrap();
    let n = |s: DesignState| counts.iter().find(|(k, _)| *k == s).map_or(0, |(_, n)| *n);
    assert_eq!(n(DesignState::Evaluated), 4);
    assert_eq!(
        n(DesignState::Pending),
        1,
        "the optimizer proposed design 4"
    );
    // After the commit, a repeat is recognized from the stored row.
    let again = result(&leases[2].0, &leases[2].1, None);
    assert_eq!(
        sched.complete(&again.job_id.0, &again).await.unwrap(),
        ReportStatus::AlreadyCompleted
    );
}
