//! The worker protocol: lease (long-poll), heartbeat, complete, fail.

use axum::Json;
use axum::extract::{Path, Query, State};
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use rotor_api::views::ReportAnswer;
use rotor_api::{
    CompletionAnswer, CompletionBatch, CompletionItem, CompletionStatus, Heartbeat, JobFailure,
    JobResult, LeaseBatch, LeaseRequest, MAX_JOBS_PER_LEASE, MAX_RESULTS_PER_BATCH,
};
use serde::Deserialize;
use std::sync::Arc;
use std::time::Duration;

use super::App;
use super::error::{ApiError, JsonBody};
use crate::scheduler::{ReportStatus, SchedError};

/// Long-poll wait.
#[derive(Debug, Deserialize, utoipa::IntoParams)]
pub struct LeaseQuery {
    /// How long to wait for a ready job (ms), bounded by the coordinator's maximum.
    #[param(value_type = Option<u64>)]
    pub wait_ms: Option<String>,
}

/// Lease one ready job (or, with `max_jobs`, up to that many in one answer); 204
/// when none became ready within the wait.
#[utoipa::path(post, path = "/v1/jobs/lease", tag = "workers", params(LeaseQuery),
    request_body(content = Object, description = "LeaseRequest {worker_id, kinds, max_jobs?, analysis?} (max_jobs 1 to 64; analysis: the worker build, see rotor-worker --version)"),
    responses((status = 200, description = "a Lease; with max_jobs a LeaseBatch {leases: [Lease, ...]} of 1 to max_jobs"),
        (status = 204, description = "nothing to do"),
        (status = 400), (status = 401)),
    security(("bearer" = [])))]
pub async fn lease(
    State(app): State<Arc<App>>,
    Query(q): Query<LeaseQuery>,
    JsonBody(req): JsonBody<LeaseRequest>,
) -> Result<Response, ApiError> {
    // Parsed here rather than by the extractor, so that a bad value gets a JSON error.
    let wait_ms = match q.wait_ms.as_deref() {
        None => 2000,
        Some(v) => v.parse::<u64>().map_err(|_| {
            ApiError::bad_request(format!(
                "wait_ms {v:?} is not a whole number of milliseconds"
            ))
            .with_field("wait_ms")
        })?,
    };
    let wait = Duration::from_millis(wait_ms);
    if let Some(n) = req.max_jobs
        && !(1..=MAX_JOBS_PER_LEASE).contains(&n)
    {
        return Err(ApiError::bad_request(format!(
            "max_jobs {n} is outside 1 to {MAX_JOBS_PER_LEASE}"
        ))
        .with_field("max_jobs"));
    }
    // A lease touches only memory and is safe to drop half way (a job taken but not
    // handed out goes back to its queue), so it runs in the request's own task.
    let leases = app
        .sched
        .lease_many(&req, req.max_jobs.unwrap_or(1) as usize, wait)
        .await?;
    Ok(if leases.is_empty() {
        StatusCode::NO_CONTENT.into_response()
    } else if req.max_jobs.is_some() {
        Json(LeaseBatch { leases }).into_response()
    } else {
        Json(leases.into_iter().next()).into_response()
    })
}

/// Extend a lease.
#[utoipa::path(post, path = "/v1/jobs/{id}/heartbeat", tag = "workers",
    params(("id" = String, Path, description = "job id")),
    request_body(content = Object, description = "Heartbeat {lease_id, worker_id}"),
    responses((status = 200, description = "LeaseRenewal"), (status = 401), (status = 404),
        (status = 409, description = "job cancelled"), (status = 410, description = "lease expired or foreign")),
    security(("bearer" = [])))]
pub async fn heartbeat(
    State(app): State<Arc<App>>,
    Path(id): Path<String>,
    JsonBody(hb): JsonBody<Heartbeat>,
) -> Result<Response, ApiError> {
    let r = app.sched.heartbeat(&id, &hb).await?;
    Ok(Json(r).into_response())
}

/// Post a job's output. Repeating the same completion is harmless.
#[utoipa::path(post, path = "/v1/jobs/{id}/complete", tag = "workers",
    params(("id" = String, Path, description = "job id")),
    request_body(content = Object, description = "JobResult {lease_id, job_id, worker_id, output}"),
    responses((status = 200, body = ReportAnswer), (status = 400), (status = 401), (status = 404),
        (status = 409, description = "job cancelled"), (status = 410, description = "lease expired or foreign")),
    security(("bearer" = [])))]
pub async fn complete(
    State(app): State<Arc<App>>,
    Path(id): Path<String>,
    JsonBody(r): JsonBody<JobResult>,
) -> Result<Json<ReportAnswer>, ApiError> {
    // In its own task so that a client hanging up cannot cancel a transaction (or a
    // group commit carrying other workers' results) half way.
    let sched = app.sched.clone();
    let status = tokio::spawn(async move { sched.complete(&id, &r).await })
        .await
        .map_err(ApiError::internal)??;
    Ok(Json(ReportAnswer { status }))
}

/// Post several jobs' outputs at once; each is accepted or refused on its own, as
/// `/v1/jobs/{id}/complete` would take it alone, and a refused one changes nothing.
#[utoipa::path(post, path = "/v1/jobs/complete", tag = "workers",
    request_body(content = Object, description = "CompletionBatch {results: [JobResult, ...]} (1 to 64)"),
    responses((status = 200, description = "CompletionAnswer {results: [{job_id, status, message?}, ...]}, in the request's order; status accepted | already_completed | lease_expired | conflict | not_found"),
        (status = 400, description = "malformed, or not 1 to 64 results (field results)"), (status = 401),
        (status = 413)),
    security(("bearer" = [])))]
pub async fn complete_batch(
    State(app): State<Arc<App>>,
    JsonBody(b): JsonBody<CompletionBatch>,
) -> Result<Json<CompletionAnswer>, ApiError> {
    let n = b.results.len();
    if !(1..=MAX_RESULTS_PER_BATCH).contains(&n) {
        return Err(ApiError::bad_request(format!(
            "results holds {n} results; a batch carries 1 to {MAX_RESULTS_PER_BATCH}"
        ))
        .with_field("results"));
    }
    let ids: Vec<_> = b.results.iter().map(|r| r.job_id.clone()).collect();
    // In its own task, as a single completion: a hang-up must not cut a group commit.
    let sched = app.sched.clone();
    let answers = tokio::spawn(async move { sched.complete_many(b.results).await })
        .await
        .map_err(ApiError::internal)?;
    let mut results = Vec::with_capacity(n);
    for (job_id, a) in ids.into_iter().zip(answers) {
        let (status, message) = match a {
            Ok(ReportStatus::Accepted) => (CompletionStatus::Accepted, None),
            Ok(ReportStatus::AlreadyCompleted) => (CompletionStatus::AlreadyCompleted, None),
            Ok(s @ (ReportStatus::Requeued | ReportStatus::Failed)) => {
                return Err(ApiError::internal(format!("a completion answered {s:?}")));
            }
            Err(SchedError::LeaseGone(m)) => (CompletionStatus::LeaseExpired, Some(m)),
            Err(SchedError::Conflict(m)) => (CompletionStatus::Conflict, Some(m)),
            Err(SchedError::NotFound(m)) => (CompletionStatus::NotFound, Some(m)),
            // The database failed: the whole request is a 500, and the worker's retry
            // finds the stored ones already completed.
            Err(e) => return Err(e.into()),
        };
        results.push(CompletionItem {
            job_id,
            status,
            message,
        });
    }
    Ok(Json(CompletionAnswer { results }))
}

/// Report that a job could not be completed.
#[utoipa::path(post, path = "/v1/jobs/{id}/fail", tag = "workers",
    params(("id" = String, Path, description = "job id")),
    request_body(content = Object, description = "JobFailure {lease_id, job_id, worker_id, reason, retryable}"),
    responses((status = 200, body = ReportAnswer), (status = 400), (status = 401), (status = 404),
        (status = 409), (status = 410)),
    security(("bearer" = [])))]
pub async fn fail(
    State(app): State<Arc<App>>,
    Path(id): Path<String>,
    JsonBody(f): JsonBody<JobFailure>,
) -> Result<Json<ReportAnswer>, ApiError> {
    let sched = app.sched.clone();
    let status = tokio::spawn(async move { sched.fail(&id, &f).await })
        .await
        .map_err(ApiError::internal)??;
    Ok(Json(ReportAnswer { status }))
}
