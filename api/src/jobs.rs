//! The worker protocol: jobs, leases, heartbeats, results and failures.
//!
//! A worker sends a [`LeaseRequest`] and receives a [`Lease`] (or nothing); while it
//! works it sends [`Heartbeat`]s and gets a [`LeaseRenewal`]; it ends with a
//! [`JobResult`] or a [`JobFailure`]; several results may travel together as a
//! [`CompletionBatch`]. Expiry is by the coordinator's clock.

use serde::{Deserialize, Serialize};
use std::fmt;

macro_rules! id_type {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
        #[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
        #[serde(transparent)]
        pub struct $name(pub String);

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(&self.0)
            }
        }

        impl From<&str> for $name {
            fn from(s: &str) -> Self {
                Self(s.to_string())
            }
        }

        impl From<String> for $name {
            fn from(s: String) -> Self {
                Self(s)
            }
        }
    };
}

id_type!(
    /// A study's id, assigned by the coordinator (opaque string).
    StudyId
);
id_type!(
    /// A job's id, assigned by the coordinator (opaque string).
    JobId
);
id_type!(
    /// A lease's id, assigned by the coordinator (opaque string).
    LeaseId
);
id_type!(
    /// A worker's self-chosen id (e.g. host name and process id).
    WorkerId
);

/// What a job computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum JobKind {
    /// Trim, periodic response, mode frequencies and root loads of one design (and
    /// the baseline design's root loads).
    Trim,
    /// Floquet stability (Eq. 5) about the trim of one design.
    Stability,
    /// One finite-difference perturbation (u, w, q, θ1s or θ0, ±) about the trim.
    Perturb,
    /// Derivatives, four-state model, eigenvalues, T_F: objective and constraints.
    Assemble,
    /// One run of an external analysis command.
    External,
    /// A multi-condition design's evaluation from its conditions' evaluations.
    Combine,
    /// One flight condition's whole built-in evaluation in one job.
    Condition,
}

crate::states::names!(JobKind, "job kind", {
    Trim => "trim",
    Stability => "stability",
    Perturb => "perturb",
    Assemble => "assemble",
    External => "external",
    Combine => "combine",
    Condition => "condition",
});

/// A unit of work handed to a worker.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Job {
    /// The job's id.
    pub id: JobId,
    /// What to compute.
    pub kind: JobKind,
    /// The study it serves.
    pub study_id: StudyId,
    /// Index k of the design it serves.
    pub design_index: u32,
    /// Everything the job needs (spec parts, design, parents' outputs), as the
    /// worker's recipe defines it.
    pub input: serde_json::Value,
    /// 1 for the first try, incremented on each requeue.
    pub attempt: u32,
}

/// The most jobs one lease request may ask for ([`LeaseRequest::max_jobs`]).
pub const MAX_JOBS_PER_LEASE: u32 = 64;

/// `POST /v1/jobs/lease` body: a worker asks for ready jobs.
///
/// Without `max_jobs` the answer is one [`Lease`]; with it, a [`LeaseBatch`] of one
/// to `max_jobs` leases (each its own lease, expiring and refused independently).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct LeaseRequest {
    /// Who asks.
    pub worker_id: WorkerId,
    /// Kinds the worker can run; empty means any.
    #[serde(default)]
    pub kinds: Vec<JobKind>,
    /// At most this many jobs (1 to [`MAX_JOBS_PER_LEASE`]), answered as a
    /// [`LeaseBatch`]; absent: one job, answered as a [`Lease`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_jobs: Option<u32>,
    /// The worker's analysis build (`rotor-worker --version`; absent:
    /// [`UNVERSIONED_ANALYSIS`]). A study's first stored result pins it to the
    /// build that produced it; its jobs then go only to workers of that build, so
    /// its evaluations never mix two versions of the analysis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub analysis: Option<String>,
    /// How many jobs the worker runs at once (`rotor-worker --concurrency`; absent:
    /// unknown). The coordinator adds up the slots of the workers it has seen
    /// lately to choose a new design's [`crate::Granularity`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slots: Option<u32>,
}

/// The analysis build of a lease request that names none.
pub const UNVERSIONED_ANALYSIS: &str = "unversioned";

/// The answer to a [`LeaseRequest`] with `max_jobs`: the jobs ready now (at least
/// one; the coordinator waits for the first only, never to fill the batch).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct LeaseBatch {
    /// One lease per job.
    pub leases: Vec<Lease>,
}

/// The answer to a [`LeaseRequest`] that got jobs: a [`Lease`] without `max_jobs`,
/// a [`LeaseBatch`] with it (serialized as the one or the other, untagged).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(untagged)]
pub enum LeaseAnswer {
    /// Up to `max_jobs` leases.
    Batch(LeaseBatch),
    /// One lease.
    One(Lease),
}

/// A job leased to one worker until `expires_at_ms`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Lease {
    /// The lease's id; every later message about the job names it.
    pub lease_id: LeaseId,
    /// The job.
    pub job: Job,
    /// Expiry, Unix time in milliseconds by the coordinator's clock.
    pub expires_at_ms: u64,
    /// Lease duration granted (ms); heartbeat well within it (e.g. every third).
    pub ttl_ms: u64,
}

/// A worker's sign of life for a lease.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Heartbeat {
    /// The lease being extended.
    pub lease_id: LeaseId,
    /// The worker holding it.
    pub worker_id: WorkerId,
}

/// The coordinator's answer to a heartbeat: the lease's new expiry.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct LeaseRenewal {
    /// The lease extended.
    pub lease_id: LeaseId,
    /// New expiry, Unix time in milliseconds by the coordinator's clock.
    pub expires_at_ms: u64,
    /// Lease duration granted (ms).
    pub ttl_ms: u64,
}

/// A finished job's output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct JobResult {
    /// The lease under which the job ran.
    pub lease_id: LeaseId,
    /// The job.
    pub job_id: JobId,
    /// The worker that ran it.
    pub worker_id: WorkerId,
    /// The output, as the worker's recipe defines it for the job's kind (for
    /// `assemble` and `external`: an `Evaluation`).
    pub output: serde_json::Value,
    /// How long the job ran on the worker (µs), from its start to its output: a
    /// lease taken ahead of a free slot (`--prefetch`) waits before it starts, so
    /// the coordinator's lease-to-completion time is not the job's. Optional (an
    /// older worker does not send it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub run_us: Option<u64>,
}

/// A job that could not be completed.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct JobFailure {
    /// The lease under which the job ran.
    pub lease_id: LeaseId,
    /// The job.
    pub job_id: JobId,
    /// The worker that ran it.
    pub worker_id: WorkerId,
    /// Why, for a person (e.g. "trim did not converge: 50 iterations, residual 3e-4").
    pub reason: String,
    /// False when another attempt would fail the same way (bad input, a solver
    /// that does not converge for this design); true for crashes and timeouts.
    #[serde(default)]
    pub retryable: bool,
}

/// The most results one `POST /v1/jobs/complete` may carry ([`CompletionBatch`]).
pub const MAX_RESULTS_PER_BATCH: usize = 64;

/// `POST /v1/jobs/complete` body: several finished jobs' results in one request.
///
/// Each result is judged on its own (its lease, its job) exactly as
/// `POST /v1/jobs/{id}/complete` would judge it; a refused one changes nothing and
/// does not stop the others.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct CompletionBatch {
    /// 1 to [`MAX_RESULTS_PER_BATCH`] results.
    pub results: Vec<JobResult>,
}

/// How one result of a [`CompletionBatch`] was taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum CompletionStatus {
    /// Stored now.
    Accepted,
    /// The same lease had already completed the job; nothing changed.
    AlreadyCompleted,
    /// The lease expired, was requeued, or is another worker's; nothing changed
    /// (the single-job route answers 410).
    LeaseExpired,
    /// The job was cancelled (its study ended or its design failed); drop it (409).
    Conflict,
    /// No such job (404).
    NotFound,
    /// The output does not have its stage's shape: refused and counted as a
    /// failed attempt of the job, which is requeued or, at its last attempt,
    /// fails its design (the single-job route answers 422).
    InvalidOutput,
}

impl CompletionStatus {
    /// Whether the coordinator holds this result (now or from before).
    pub fn is_stored(self) -> bool {
        matches!(self, Self::Accepted | Self::AlreadyCompleted)
    }
}

/// The answer about one result of a [`CompletionBatch`].
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct CompletionItem {
    /// The job the result was for.
    pub job_id: JobId,
    /// How it was taken.
    pub status: CompletionStatus,
    /// Why it was refused, for a person (absent when stored).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
}

/// The answer to a [`CompletionBatch`]: one item per result, in the request's order.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct CompletionAnswer {
    /// One per result of the batch, same order.
    pub results: Vec<CompletionItem>,
}
