//! A sweep study through the scheduler: every design at creation, each job's
//! input the study without its sweep plus the design's parameters, a failed
//! design recorded as failed while the sweep goes on to `sweep_complete`.

use rotor_api::study::{SweepKind, SweepParameter, SweepSpec};
use rotor_api::{JobFailure, JobInput, LeaseRequest};
use std::time::Duration;

use super::tests::{result, spec};
use super::{Scheduler, SchedulerConfig};
use crate::store::{Store, designs, studies};

fn sweep_spec() -> rotor_api::StudySpec {
    let mut s = spec();
    s.name = "sweep".into();
    let p = |name: &str, values: &[f64]| SweepParameter {
        name: name.into(),
        values: Some(values.to_vec()),
        levels: None,
        bounds: None,
    };
    s.sweep = Some(SweepSpec {
        kind: SweepKind::List,
        parameters: vec![
            p("x1", &[0.1, 0.2, 0.3]),
            p("aircraft.tail.area_ratio", &[0.05, 0.06, 0.07]),
        ],
        samples: None,
        seed: None,
    });
    s.validate().expect("valid sweep");
    s
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_sweep_runs_every_design_and_goes_on_past_a_failure() {
    let dir = tempfile::tempdir().unwrap();
    let store = Store::open(&dir.path().join("sweep.db")).await.unwrap();
    let sched = Scheduler::new(store, SchedulerConfig::default());
    sched.recover().await.unwrap();
    let study = sched.create_study(sweep_spec()).await.unwrap().0;
    let req = LeaseRequest {
        worker_id: "w".into(),
        kinds: vec![],
        max_jobs: Some(8),
        analysis: None,
        slots: None,
    };
    let leases = sched.lease_many(&req, 8, Duration::ZERO).await.unwrap();
    assert_eq!(leases.len(), 3, "the three designs are ready at once");
    for (k, l) in leases.iter().enumerate() {
        let input: JobInput = serde_json::from_value(l.job.input.clone()).unwrap();
        assert!(
            input.study.sweep.is_none(),
            "workers get the study of one design"
        );
        assert_eq!(input.design.phase, rotor_api::DesignPhase::Sweep);
        assert_eq!(input.design.variables["x1"], [0.1, 0.2, 0.3][k]);
        assert_eq!(input.design.variables["x2"], 0.5, "unswept: baseline");
        let tail = input.design.parameters["aircraft.tail.area_ratio"];
        assert_eq!(tail, [0.05, 0.06, 0.07][k]);
    }
    let failure = JobFailure {
        lease_id: leases[1].lease_id.clone(),
        job_id: leases[1].job.id.clone(),
        worker_id: "w".into(),
        reason: "trim did not converge".into(),
        retryable: false,
    };
    sched.fail(&leases[1].job.id.0, &failure).await.unwrap();
    for l in [&leases[0], &leases[2]] {
        let r = result(l, "w", None);
        sched.complete(&r.job_id.0, &r).await.unwrap();
    }
    let mut c = sched.store().read().await.unwrap();
    let st = studies::get(&mut c, &study).await.unwrap().unwrap();
    assert_eq!(st.state, rotor_api::StudyState::Finished);
    assert_eq!(st.finish_reason.as_deref(), Some("sweep_complete"));
    let rows = designs::list(&mut c, &study).await.unwrap();
    let states: Vec<DesignState> = rows.iter().map(|d| d.state).collect();
    use rotor_api::DesignState;
    assert_eq!(
        states,
        [
            DesignState::Evaluated,
            DesignState::Failed,
            DesignState::Evaluated
        ]
    );
    assert!(
        rows.iter()
            .all(|d| d.phase == rotor_api::DesignPhase::Sweep)
    );
    assert_eq!(
        rows[2].parameters.as_deref(),
        Some(r#"{"aircraft.tail.area_ratio":0.07}"#)
    );
}

/// A restart rebuilds the sweep's ready jobs from the database: their designs
/// still carry the parameters (stored in `designs.parameters`).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_restart_keeps_each_designs_parameters() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("restart.db");
    let study = {
        let store = Store::open(&db).await.unwrap();
        let sched = Scheduler::new(store, SchedulerConfig::default());
        sched.recover().await.unwrap();
        sched.create_study(sweep_spec()).await.unwrap().0
    };
    let store = Store::open(&db).await.unwrap();
    let sched = Scheduler::new(store, SchedulerConfig::default());
    sched.recover().await.unwrap();
    let req = LeaseRequest {
        worker_id: "w".into(),
        kinds: vec![],
        max_jobs: Some(8),
        analysis: None,
        slots: None,
    };
    let leases = sched.lease_many(&req, 8, Duration::ZERO).await.unwrap();
    assert_eq!(leases.len(), 3);
    let input: JobInput = serde_json::from_value(leases[2].job.input.clone()).unwrap();
    assert_eq!(input.design.study_id.0, study);
    assert_eq!(input.design.parameters["aircraft.tail.area_ratio"], 0.07);
}
