//! Operations: health, Prometheus metrics.

use axum::extract::State;
use axum::http::header;
use axum::response::IntoResponse;
use rotor_api::{ErrorBody, JobState};
use std::fmt::Write;
use std::sync::Arc;

use super::App;
use super::error::ApiError;
use crate::store::{jobs, metrics};

/// Liveness and database reachability.
#[utoipa::path(get, path = "/healthz", tag = "operations",
    responses((status = 200, description = "ok", body = String, content_type = "text/plain"),
        (status = 500, description = "the database is unreachable", body = ErrorBody, content_type = "application/problem+json")))]
pub async fn healthz(State(app): State<Arc<App>>) -> Result<&'static str, ApiError> {
    let mut c = app.sched.store().read().await?;
    jobs::counts(&mut c, None).await?;
    Ok("ok\n")
}

/// Prometheus text: jobs by state, lease expiries, retries, analysis seconds.
#[utoipa::path(get, path = "/metrics", tag = "operations",
    responses((status = 200, description = "Prometheus text format", body = String, content_type = "text/plain"),
        (status = 500, description = "internal error", body = ErrorBody, content_type = "application/problem+json")))]
pub async fn metrics(State(app): State<Arc<App>>) -> Result<impl IntoResponse, ApiError> {
    let mut c = app.sched.store().read().await?;
    let mut by_state = jobs::counts(&mut c, None).await?;
    let leased: i64 = app.sched.leased_counts().values().sum();
    super::views::overlay_leased(&mut by_state, leased);
    let mut counters = metrics::all(&mut c).await?;
    for (k, v) in app.sched.unflushed_counters() {
        match counters.iter_mut().find(|(n, _)| *n == k) {
            Some((_, total)) => *total += v,
            None => counters.push((k, v)),
        }
    }
    let get = |n: &str| {
        counters
            .iter()
            .find(|(k, _)| k == n)
            .map_or(0.0, |(_, v)| *v)
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# HELP rotor_jobs Jobs by state.\n# TYPE rotor_jobs gauge"
    );
    for &state in JobState::ALL {
        let n = by_state
            .iter()
            .find(|(k, _)| *k == state)
            .map_or(0, |(_, n)| *n);
        let _ = writeln!(s, "rotor_jobs{{state=\"{state}\"}} {n}");
    }
    for (name, help, key) in [
        (
            "rotor_lease_expiries_total",
            "Leases that expired (or were voided by a restart).",
            "lease_expiries",
        ),
        (
            "rotor_job_retries_total",
            "Jobs requeued for another attempt.",
            "retries",
        ),
        (
            "rotor_jobs_completed_total",
            "Job results accepted.",
            "jobs_completed",
        ),
        (
            "rotor_jobs_failed_total",
            "Jobs failed for good.",
            "jobs_failed",
        ),
        (
            "rotor_analysis_seconds_total",
            "Lease-to-result time of accepted jobs (s).",
            "analysis_seconds",
        ),
        (
            "rotor_optimizer_steps_total",
            "Optimizer calls.",
            "optimizer_steps",
        ),
        (
            "rotor_optimizer_seconds_total",
            "Time spent in optimizer calls (s).",
            "optimizer_seconds",
        ),
    ] {
        let _ = writeln!(
            s,
            "# HELP {name} {help}\n# TYPE {name} counter\n{name} {}",
            get(key)
        );
    }
    Ok(([(header::CONTENT_TYPE, "text/plain; version=0.0.4")], s))
}
