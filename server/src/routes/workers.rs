//! The worker protocol: lease (long-poll), heartbeat, complete, fail.

use axum::Json;
use axum::extract::{Path, Query, State};
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use rotor_api::views::ReportAnswer;
use rotor_api::{
    CompletionAnswer, CompletionBatch, CompletionItem, CompletionStatus, ErrorBody, Heartbeat,
    JobFailure, JobResult, LeaseAnswer, LeaseBatch, LeaseRenewal, LeaseRequest, MAX_JOBS_PER_LEASE,
    MAX_RESULTS_PER_BATCH,
};
use serde::Deserialize;
use std::sync::Arc;
use std::time::Duration;

use super::App;
use super::error::{ApiError, JsonBody};
use crate::scheduler::{ReportStatus, SchedError};

/// Long-poll wait.
#[derive(Debug, Deserialize, utoipa::IntoParams)]
#[into_params(parameter_in = Query)]
pub struct LeaseQuery {
    /// How long to wait for a ready job (ms), bounded by the coordinator's maximum.
    #[param(value_type = Option<u64>)]
    pub wait_ms: Option<String>,
}

/// Lease one ready job (or, with `max_jobs`, up to that many in one answer); 204
/// when none became ready within the wait.
#[utoipa::path(post, path = "/v1/jobs/lease", tag = "workers", params(LeaseQuery),
    request_body(content = LeaseRequest, description = "max_jobs 1 to 64; analysis: the worker build, see rotor-worker --version", content_type = "application/json"),
    responses((status = 200, description = "a Lease; with max_jobs a LeaseBatch of 1 to max_jobs leases", body = LeaseAnswer),
        (status = 204, description = "nothing to do"),
        (status = 400, description = "malformed body, bad wait_ms or max_jobs (field named)", body = ErrorBody, content_type = "application/problem+json"),
        (status = 401, description = "missing or wrong bearer token", body = ErrorBody, content_type = "application/problem+json"),
        (status = 413, description = "body too large", body = ErrorBody, content_type = "application/problem+json"),
        (status = 500, description = "internal error", body = ErrorBody, content_type = "application/problem+json")),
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
        Json(LeaseAnswer::Batch(LeaseBatch { leases })).into_response()
    } else {
        match leases.into_iter().next() {
            Some(l) => Json(LeaseAnswer::One(l)).into_response(),
            None => StatusCode::NO_CONTENT.into_response(),
        }
    })
}

/// Extend a lease.
#[utoipa::path(post, path = "/v1/jobs/{id}/heartbeat", tag = "workers",
    params(("id" = String, Path, description = "job id")),
    request_body(content = Heartbeat, content_type = "application/json"),
    responses((status = 200, description = "the lease's new expiry", body = LeaseRenewal),
        (status = 400, description = "malformed body", body = ErrorBody, content_type = "application/problem+json"),
        (status = 401, description = "missing or wrong bearer token", body = ErrorBody, content_type = "application/problem+json"),
        (status = 404, description = "no such job", body = ErrorBody, content_type = "application/problem+json"),
        (status = 409, description = "job cancelled", body = ErrorBody, content_type = "application/problem+json"),
        (status = 410, description = "lease expired or foreign", body = ErrorBody, content_type = "application/problem+json"),
        (status = 500, description = "internal error", body = ErrorBody, content_type = "application/problem+json")),
    security(("bearer" = [])))]
pub async fn heartbeat(
    State(app): State<Arc<App>>,
    Path(id): Path<String>,
    JsonBody(hb): JsonBody<Heartbeat>,
) -> Result<Json<LeaseRenewal>, ApiError> {
    Ok(Json(app.sched.heartbeat(&id, &hb).await?))
}

/// Post a job's output. Repeating the same completion is harmless.
#[utoipa::path(post, path = "/v1/jobs/{id}/complete", tag = "workers",
    params(("id" = String, Path, description = "job id")),
    request_body(content = JobResult, content_type = "application/json"),
    responses((status = 200, description = "accepted or already_completed", body = ReportAnswer),
        (status = 400, description = "malformed body, or a job id that differs from the path's", body = ErrorBody, content_type = "application/problem+json"),
        (status = 401, description = "missing or wrong bearer token", body = ErrorBody, content_type = "application/problem+json"),
        (status = 404, description = "no such job", body = ErrorBody, content_type = "application/problem+json"),
        (status = 409, description = "job cancelled, or another analysis build's study", body = ErrorBody, content_type = "application/problem+json"),
        (status = 410, description = "lease expired or foreign", body = ErrorBody, content_type = "application/problem+json"),
        (status = 413, description = "body too large", body = ErrorBody, content_type = "application/problem+json"),
        (status = 422, description = "the output does not have its stage's shape (code invalid_output): counted as a failed attempt, the job requeued or its design failed", body = ErrorBody, content_type = "application/problem+json"),
        (status = 500, description = "internal error", body = ErrorBody, content_type = "application/problem+json")),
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
    request_body(content = CompletionBatch, description = "1 to 64 results", content_type = "application/json"),
    responses((status = 200, description = "one item per result, in the request's order", body = CompletionAnswer),
        (status = 400, description = "malformed, or not 1 to 64 results (field results)", body = ErrorBody, content_type = "application/problem+json"),
        (status = 401, description = "missing or wrong bearer token", body = ErrorBody, content_type = "application/problem+json"),
        (status = 413, description = "body too large", body = ErrorBody, content_type = "application/problem+json"),
        (status = 500, description = "internal error", body = ErrorBody, content_type = "application/problem+json")),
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
            Err(SchedError::InvalidOutput(m)) => (CompletionStatus::InvalidOutput, Some(m)),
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
    request_body(content = JobFailure, content_type = "application/json"),
    responses((status = 200, description = "requeued or failed", body = ReportAnswer),
        (status = 400, description = "malformed body, or a job id that differs from the path's", body = ErrorBody, content_type = "application/problem+json"),
        (status = 401, description = "missing or wrong bearer token", body = ErrorBody, content_type = "application/problem+json"),
        (status = 404, description = "no such job", body = ErrorBody, content_type = "application/problem+json"),
        (status = 409, description = "job cancelled", body = ErrorBody, content_type = "application/problem+json"),
        (status = 410, description = "lease expired or foreign", body = ErrorBody, content_type = "application/problem+json"),
        (status = 500, description = "internal error", body = ErrorBody, content_type = "application/problem+json")),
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
