//! The wire types' JSON shapes, as the coordinator and workers will exchange them.

use rotor_api::{
    CompletionAnswer, CompletionBatch, CompletionItem, CompletionStatus, ConstraintValue, Design,
    DesignPhase, ErrorBody, Evaluation, Heartbeat, Job, JobFailure, JobKind, JobResult, Lease,
    LeaseBatch, LeaseRenewal, LeaseRequest,
};
use serde_json::json;

fn round_trip<T>(v: &T) -> serde_json::Value
where
    T: serde::Serialize + serde::de::DeserializeOwned + PartialEq + std::fmt::Debug,
{
    let j = serde_json::to_value(v).unwrap();
    let back: T = serde_json::from_value(j.clone()).unwrap();
    assert_eq!(&back, v);
    j
}

fn job() -> Job {
    Job {
        id: "j-7".into(),
        kind: JobKind::Perturb,
        study_id: "s-1".into(),
        design_index: 3,
        input: json!({"variable": "theta_1s", "sign": -1}),
        attempt: 1,
    }
}

#[test]
fn jobs_and_leases_have_the_documented_shape() {
    let j = round_trip(&job());
    assert_eq!(
        j,
        json!({"id": "j-7", "kind": "perturb", "study_id": "s-1", "design_index": 3,
               "input": {"variable": "theta_1s", "sign": -1}, "attempt": 1})
    );
    let lease = Lease {
        lease_id: "l-9".into(),
        job: job(),
        expires_at_ms: 1_700_000_000_000,
        ttl_ms: 30_000,
    };
    assert_eq!(round_trip(&lease)["job"]["kind"], "perturb");
    let req = LeaseRequest {
        worker_id: "w-1".into(),
        kinds: vec![JobKind::Trim, JobKind::Assemble, JobKind::External],
        max_jobs: None,
        analysis: None,
        slots: None,
    };
    assert_eq!(
        round_trip(&req)["kinds"],
        json!(["trim", "assemble", "external"])
    );
    let any: LeaseRequest = serde_json::from_value(json!({"worker_id": "w-2"})).unwrap();
    assert!(any.kinds.is_empty());
    assert_eq!(any.max_jobs, None);
    assert!(
        round_trip(&req).get("max_jobs").is_none(),
        "absent, not null"
    );
    let batch = LeaseRequest {
        max_jobs: Some(8),
        analysis: None,
        slots: None,
        ..req.clone()
    };
    assert_eq!(round_trip(&batch)["max_jobs"], 8);
    assert_eq!(
        round_trip(&LeaseBatch {
            leases: vec![lease.clone()]
        })["leases"][0],
        round_trip(&lease)
    );
    round_trip(&Heartbeat {
        lease_id: "l-9".into(),
        worker_id: "w-1".into(),
    });
    round_trip(&LeaseRenewal {
        lease_id: "l-9".into(),
        expires_at_ms: 1_700_000_030_000,
        ttl_ms: 30_000,
    });
    round_trip(&JobResult {
        lease_id: "l-9".into(),
        job_id: "j-7".into(),
        worker_id: "w-1".into(),
        output: json!({"forces": [1.0, 2.0]}),
        run_us: None,
    });
    let f = round_trip(&JobFailure {
        lease_id: "l-9".into(),
        job_id: "j-7".into(),
        worker_id: "w-1".into(),
        reason: "trim did not converge: 50 iterations, residual 3e-4".into(),
        retryable: false,
    });
    assert_eq!(f["retryable"], false);
}

#[test]
fn completion_batches_have_the_documented_shape() {
    let r = JobResult {
        lease_id: "l-9".into(),
        job_id: "j-7".into(),
        worker_id: "w-1".into(),
        output: json!({"objective": 1.5}),
        run_us: None,
    };
    let b = round_trip(&CompletionBatch {
        results: vec![r.clone(), r],
    });
    assert_eq!(b["results"][1]["job_id"], "j-7");
    let a = round_trip(&CompletionAnswer {
        results: vec![
            CompletionItem {
                job_id: "j-7".into(),
                status: CompletionStatus::Accepted,
                message: None,
            },
            CompletionItem {
                job_id: "j-8".into(),
                status: CompletionStatus::LeaseExpired,
                message: Some("lease l-3 expired".into()),
            },
        ],
    });
    assert_eq!(
        a["results"][0],
        json!({"job_id": "j-7", "status": "accepted"})
    );
    assert_eq!(a["results"][1]["status"], "lease_expired");
    let all: Vec<CompletionStatus> = serde_json::from_value(json!([
        "accepted",
        "already_completed",
        "lease_expired",
        "conflict",
        "not_found"
    ]))
    .unwrap();
    let stored: Vec<bool> = all.iter().map(|s| s.is_stored()).collect();
    assert_eq!(stored, [true, true, false, false, false]);
    let e =
        serde_json::from_value::<CompletionBatch>(json!({"results": [], "more": 1})).unwrap_err();
    assert!(e.to_string().contains("unknown field `more`"), "{e}");
}

#[test]
fn wire_types_reject_unknown_fields() {
    let mut j = serde_json::to_value(job()).unwrap();
    j["priority"] = 1.into();
    let e = serde_json::from_value::<Job>(j).unwrap_err();
    assert!(e.to_string().contains("unknown field `priority`"), "{e}");
    let e = serde_json::from_value::<JobKind>(json!("solve")).unwrap_err();
    assert!(e.to_string().contains("unknown variant"), "{e}");
}

#[test]
fn designs_and_evaluations_round_trip() {
    let d = Design {
        study_id: "s-1".into(),
        index: 4,
        variables: [("gj".to_string(), 0.9), ("x_i".to_string(), 0.025)].into(),
        parameters: Default::default(),
        phase: DesignPhase::Optimization,
        iteration: Some(1),
    };
    let j = round_trip(&d);
    assert_eq!(j["phase"], "optimization");
    assert_eq!(j["variables"]["x_i"], 0.025);
    assert!(
        j.get("parameters").is_none(),
        "no parameters, none on the wire"
    );
    let swept = Design {
        parameters: [("rotor.lock_number".to_string(), 7.1)].into(),
        phase: DesignPhase::Sweep,
        iteration: None,
        ..d
    };
    let j = round_trip(&swept);
    assert_eq!(j["phase"], "sweep");
    assert_eq!(j["parameters"]["rotor.lock_number"], 7.1);
    let g = |name: &str, value: f64| ConstraintValue {
        name: name.into(),
        value,
    };
    let feasible = Evaluation::new(
        -0.01,
        vec![g("zeta_1", -0.02), g("t_f", 0.0)],
        Some(-0.3),
        json!({"frequencies": [1.12, 0.73]}),
        0.0,
    );
    assert!(feasible.feasible);
    assert_eq!(feasible.constraint("t_f"), Some(0.0));
    assert_eq!(feasible.max_constraint(), 0.0);
    round_trip(&feasible);
    let infeasible = Evaluation::new(
        0.02,
        vec![g("zeta_1", -0.02), g("t_f", 1.5)],
        None,
        json!(null),
        1e-3,
    );
    assert!(!infeasible.feasible);
    assert_eq!(infeasible.constraint("root_torsion"), None);
    let j = round_trip(&infeasible);
    assert!(j.get("restoration_objective").is_none());
}

#[test]
fn error_body_is_an_rfc9457_problem() {
    let b = ErrorBody::new(404, "not_found", "no study s-9", None);
    assert_eq!(
        round_trip(&b),
        json!({"type": "tag:rotor-design,2026:problem:not_found", "title": "not found",
               "status": 404, "detail": "no study s-9", "code": "not_found"})
    );
    let b = ErrorBody::new(
        422,
        "invalid_study",
        "rotor.blades: 0 is outside",
        Some("rotor.blades".into()),
    );
    assert_eq!(round_trip(&b)["field"], "rotor.blades");
    // RFC 9457 §3.2: a client ignores members it does not know.
    let later: ErrorBody = serde_json::from_value(json!({
        "type": "tag:rotor-design,2026:problem:conflict", "title": "conflict",
        "status": 409, "detail": "d", "code": "conflict", "instance": "/v1/studies/x"
    }))
    .unwrap();
    assert_eq!(later.code, "conflict");
}

/// The coordinator's invariant (results depend only on the spec, bit for bit) needs
/// every f64 to survive JSON exactly; serde_json guarantees that only with its
/// `float_roundtrip` feature, which this crate turns on.
#[test]
fn floats_survive_json_bit_for_bit() {
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut failures = 0;
    for _ in 0..20_000 {
        // xorshift64*: arbitrary bit patterns, keeping the finite ones.
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        let x = f64::from_bits(state.wrapping_mul(0x2545_F491_4F6C_DD1D));
        if !x.is_finite() {
            continue;
        }
        let text = serde_json::to_string(&x).unwrap();
        let back: f64 = serde_json::from_str(&text).unwrap();
        if back.to_bits() != x.to_bits() {
            failures += 1;
        }
    }
    assert_eq!(failures, 0, "{failures} floats changed through JSON");
}
