//! Wire types every process shares: the study specification, designs, jobs and
//! results. Serde only: no physics, no SQL.

#[cfg(feature = "client")]
pub mod client;
pub mod conditions;
pub mod design;
pub mod diagnostics;
pub mod error;
pub mod jobs;
pub mod recipe;
pub mod states;
pub mod study;
pub mod views;

pub use design::{ConstraintValue, Design, DesignPhase, Evaluation};
pub use error::{ErrorBody, PROBLEM_JSON, SpecError};
pub use jobs::{
    CompletionAnswer, CompletionBatch, CompletionItem, CompletionStatus, Heartbeat, Job,
    JobFailure, JobId, JobKind, JobResult, Lease, LeaseAnswer, LeaseBatch, LeaseId, LeaseRenewal,
    LeaseRequest, MAX_JOBS_PER_LEASE, MAX_RESULTS_PER_BATCH, StudyId, UNVERSIONED_ANALYSIS,
    WorkerId,
};
pub use recipe::{Granularity, JobInput, PERTURBATIONS, Stage, StageNode, job_graph, job_graph_as};
pub use states::{DesignState, JobState, StudyPhase, StudyState, UnknownName};
pub use study::StudySpec;
