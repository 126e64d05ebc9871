//! Study endpoints: create, list, get, designs, one design, iterations, cancel, export.

use axum::Json;
use axum::extract::{Path, Query, State};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use rotor_api::study::is_parameter_path;
use rotor_api::views::{
    BestView, DesignJob, DesignView, ExportView, IterationView, StudySummary, UnpinAnswer,
};
use rotor_api::{ErrorBody, JobState, StudySpec};
use serde::Deserialize;
use std::sync::Arc;

use super::App;
use super::error::{ApiError, RawBody};
use super::views::{design_view, proposed_view, study_summary, variable_names};
use crate::store::{Conn, designs, jobs, steps, studies};
use crate::study_problem;

/// A study's summary: counts, live leases overlaid, best feasible design, pin.
pub(crate) async fn summary(
    app: &App,
    c: &mut Conn,
    st: &studies::StudyRow,
    spec: &StudySpec,
) -> Result<StudySummary, ApiError> {
    let dc = designs::counts(c, &st.id).await?;
    let mut jc = jobs::counts(c, Some(&st.id)).await?;
    let leased = app
        .sched
        .leased_counts()
        .get(st.id.as_str())
        .copied()
        .unwrap_or(0);
    super::views::overlay_leased(&mut jc, leased);
    let best = match designs::best_feasible(c, &st.id).await? {
        Some(d) => {
            let v = design_view(spec, &d)?;
            Some(BestView {
                index: d.idx,
                objective: d.objective.unwrap_or(f64::NAN),
                variables: v.variables,
            })
        }
        None => None,
    };
    let mut summary = study_summary(st, &dc, &jc, best);
    summary.analysis = app.sched.analysis_of(&st.id);
    summary.kind = Some(crate::dashboard::history::kind(spec).into());
    Ok(summary)
}

/// The stored study and its spec, or 404.
pub(crate) async fn study(
    app: &App,
    c: &mut Conn,
    id: &str,
) -> Result<(studies::StudyRow, Arc<StudySpec>), ApiError> {
    let st = studies::get(c, id)
        .await?
        .ok_or_else(|| ApiError::not_found(format!("no study with id {id:?}")))?;
    let spec = app.sched.spec_of(&st)?;
    Ok((st, spec))
}

/// Create a study from a JSON study spec (the same shape as a study file).
#[utoipa::path(post, path = "/v1/studies", tag = "studies",
    params(("Idempotency-Key" = Option<String>, Header, description = "1-200 visible ASCII characters: a retry with the same key and body returns the study the first request created (200) instead of a new one; the same key with another body is 409")),
    request_body(content = StudySpec, description = "A study specification (the shape of a study file)", content_type = "application/json"),
    responses((status = 201, description = "the new study", body = StudySummary),
        (status = 200, description = "the study created before with this Idempotency-Key and body", body = StudySummary),
        (status = 400, description = "malformed JSON or Idempotency-Key", body = ErrorBody, content_type = "application/problem+json"),
        (status = 401, description = "missing or wrong bearer token", body = ErrorBody, content_type = "application/problem+json"),
        (status = 403, description = "the token lacks the submitter role", body = ErrorBody, content_type = "application/problem+json"),
        (status = 409, description = "the Idempotency-Key was used with another body", body = ErrorBody, content_type = "application/problem+json"),
        (status = 413, description = "body too large", body = ErrorBody, content_type = "application/problem+json"),
        (status = 422, description = "invalid study, field named", body = ErrorBody, content_type = "application/problem+json"),
        (status = 500, description = "internal error", body = ErrorBody, content_type = "application/problem+json")),
    security(("bearer" = [])))]
pub async fn create(
    State(app): State<Arc<App>>,
    headers: axum::http::HeaderMap,
    RawBody(body): RawBody,
) -> Result<Response, ApiError> {
    let key = idempotency_key(&headers)?;
    // Malformed JSON is a 400; JSON that is not a valid study is a 422 naming the field.
    super::error::parse_json::<serde::de::IgnoredAny>(&body)?;
    let text =
        std::str::from_utf8(&body).map_err(|_| ApiError::bad_request("the body is not UTF-8"))?;
    let spec = StudySpec::from_json_str(text)?;
    let (id, created) = app.sched.create_study_keyed(spec, key.as_deref()).await?;
    let mut c = app.sched.store().read().await?;
    let (st, spec) = study(&app, &mut c, &id.0).await?;
    let s = summary(&app, &mut c, &st, &spec).await?;
    Ok((
        if created {
            StatusCode::CREATED
        } else {
            StatusCode::OK
        },
        [(header::LOCATION, format!("/v1/studies/{}", id.0))],
        Json(s),
    )
        .into_response())
}

/// The `Idempotency-Key` header: 1 to 200 visible ASCII characters.
fn idempotency_key(headers: &axum::http::HeaderMap) -> Result<Option<String>, ApiError> {
    let Some(v) = headers.get("idempotency-key") else {
        return Ok(None);
    };
    let k = v.to_str().ok().map(str::trim).unwrap_or_default();
    if k.is_empty() || k.len() > 200 || !k.bytes().all(|b| b.is_ascii_graphic()) {
        return Err(ApiError::bad_request(
            "Idempotency-Key: give 1 to 200 visible ASCII characters (e.g. a UUID)",
        )
        .with_field("Idempotency-Key"));
    }
    Ok(Some(k.to_string()))
}

/// Every study, oldest first.
#[utoipa::path(get, path = "/v1/studies", tag = "studies",
    responses((status = 200, description = "every study", body = Vec<StudySummary>),
        (status = 401, description = "missing or wrong bearer token (when reads need it)", body = ErrorBody, content_type = "application/problem+json"),
        (status = 500, description = "internal error", body = ErrorBody, content_type = "application/problem+json")))]
pub async fn list(State(app): State<Arc<App>>) -> Result<Json<Vec<StudySummary>>, ApiError> {
    let mut c = app.sched.store().read().await?;
    let mut out = Vec::new();
    for st in studies::list(&mut c).await? {
        let spec = app.sched.spec_of(&st)?;
        out.push(summary(&app, &mut c, &st, &spec).await?);
    }
    Ok(Json(out))
}

/// One study: state, phase, designs evaluated and in flight, best feasible design.
#[utoipa::path(get, path = "/v1/studies/{id}", tag = "studies",
    params(("id" = String, Path, description = "study id")),
    responses((status = 200, description = "the study", body = StudySummary),
        (status = 401, description = "missing or wrong bearer token (when reads need it)", body = ErrorBody, content_type = "application/problem+json"),
        (status = 404, description = "no such study", body = ErrorBody, content_type = "application/problem+json"),
        (status = 500, description = "internal error", body = ErrorBody, content_type = "application/problem+json")))]
pub async fn get(
    State(app): State<Arc<App>>,
    Path(id): Path<String>,
) -> Result<Json<StudySummary>, ApiError> {
    let mut c = app.sched.store().read().await?;
    let (st, spec) = study(&app, &mut c, &id).await?;
    Ok(Json(summary(&app, &mut c, &st, &spec).await?))
}

/// The study's designs, by index.
#[utoipa::path(get, path = "/v1/studies/{id}/designs", tag = "studies",
    params(("id" = String, Path, description = "study id")),
    responses((status = 200, description = "the designs", body = Vec<DesignView>),
        (status = 401, description = "missing or wrong bearer token (when reads need it)", body = ErrorBody, content_type = "application/problem+json"),
        (status = 404, description = "no such study", body = ErrorBody, content_type = "application/problem+json"),
        (status = 500, description = "internal error", body = ErrorBody, content_type = "application/problem+json")))]
pub async fn list_designs(
    State(app): State<Arc<App>>,
    Path(id): Path<String>,
) -> Result<Json<Vec<DesignView>>, ApiError> {
    let mut c = app.sched.store().read().await?;
    let (_, spec) = study(&app, &mut c, &id).await?;
    let rows = designs::list(&mut c, &id).await?;
    let views = rows
        .iter()
        .map(|d| design_view(&spec, d))
        .collect::<Result<_, _>>()?;
    Ok(Json(views))
}

/// One design with its full evaluation (diagnostics), optimizer report and jobs.
#[utoipa::path(get, path = "/v1/studies/{id}/designs/{index}", tag = "studies",
    params(("id" = String, Path, description = "study id"), ("index" = u32, Path, description = "design index")),
    responses((status = 200, description = "the design with its evaluation, report and jobs", body = DesignView),
        (status = 401, description = "missing or wrong bearer token (when reads need it)", body = ErrorBody, content_type = "application/problem+json"),
        (status = 404, description = "no such study or design", body = ErrorBody, content_type = "application/problem+json"),
        (status = 500, description = "internal error", body = ErrorBody, content_type = "application/problem+json")))]
pub async fn get_design(
    State(app): State<Arc<App>>,
    Path((id, index)): Path<(String, String)>,
) -> Result<Json<DesignView>, ApiError> {
    let mut c = app.sched.store().read().await?;
    let (_, spec) = study(&app, &mut c, &id).await?;
    let idx: i64 = index
        .parse()
        .ok()
        .filter(|&i: &i64| i >= 0)
        .ok_or_else(|| ApiError::not_found(format!("no design {index:?} in study {id}")))?;
    let d = designs::get(&mut c, &id, idx)
        .await?
        .ok_or_else(|| ApiError::not_found(format!("no design {idx} in study {id}")))?;
    let mut v = design_view(&spec, &d)?;
    v.evaluation = d
        .evaluation
        .as_deref()
        .map(serde_json::from_str)
        .transpose()?;
    v.report = Some(serde_json::from_str(&d.report)?);
    let js = jobs::of_design(&mut c, &id, idx).await?;
    v.jobs = Some(
        js.iter()
            .map(|j| {
                let (state, attempts) = app.sched.shown_job(j.id).unwrap_or((j.state, j.attempts));
                // Provenance of a done job: the worker and the analysis build.
                let done = state == JobState::Done;
                DesignJob {
                    analysis: j.analysis.clone().filter(|_| done),
                    attempts,
                    error: j.error.clone(),
                    id: j.id.to_string(),
                    kind: j.kind,
                    node: j.node,
                    state,
                    worker_id: j.worker_id.clone().filter(|_| done),
                }
            })
            .collect(),
    );
    Ok(Json(v))
}

/// Optimizer iterations: approximations, move limits, predicted versus actual.
#[utoipa::path(get, path = "/v1/studies/{id}/iterations", tag = "studies",
    params(("id" = String, Path, description = "study id")),
    responses((status = 200, description = "the optimizer's calls", body = Vec<IterationView>),
        (status = 401, description = "missing or wrong bearer token (when reads need it)", body = ErrorBody, content_type = "application/problem+json"),
        (status = 404, description = "no such study", body = ErrorBody, content_type = "application/problem+json"),
        (status = 500, description = "internal error", body = ErrorBody, content_type = "application/problem+json")))]
pub async fn iterations(
    State(app): State<Arc<App>>,
    Path(id): Path<String>,
) -> Result<Json<Vec<IterationView>>, ApiError> {
    let mut c = app.sched.store().read().await?;
    let (_, spec) = study(&app, &mut c, &id).await?;
    let rows = designs::list(&mut c, &id).await?;
    let mut out = Vec::new();
    for s in steps::list(&mut c, &id).await? {
        let answer: serde_json::Value = serde_json::from_str(&s.proposal)?;
        let designs = rows
            .iter()
            .filter(|d| d.step_seq == s.seq)
            .map(|d| proposed_view(&spec, d))
            .collect::<Result<_, _>>()?;
        out.push(IterationView {
            iteration: s.seq,
            through: s.through,
            kind: s.kind,
            answer,
            designs,
        });
    }
    Ok(Json(out))
}

/// Cancel a running study.
#[utoipa::path(post, path = "/v1/studies/{id}/cancel", tag = "studies",
    params(("id" = String, Path, description = "study id")),
    responses((status = 200, description = "the cancelled study", body = StudySummary),
        (status = 401, description = "missing or wrong bearer token", body = ErrorBody, content_type = "application/problem+json"),
        (status = 404, description = "no such study", body = ErrorBody, content_type = "application/problem+json"),
        (status = 409, description = "the study is not running", body = ErrorBody, content_type = "application/problem+json"),
        (status = 500, description = "internal error", body = ErrorBody, content_type = "application/problem+json")),
    security(("bearer" = [])))]
pub async fn cancel(
    State(app): State<Arc<App>>,
    Path(id): Path<String>,
) -> Result<Json<StudySummary>, ApiError> {
    app.sched.cancel(&id).await?;
    let mut c = app.sched.store().read().await?;
    let (st, spec) = study(&app, &mut c, &id).await?;
    Ok(Json(summary(&app, &mut c, &st, &spec).await?))
}

/// Clear a study's analysis pin (admin: the main token only). A study's first
/// result from a versioned worker pins it to that build, and its jobs then go only
/// to workers of that build; after an upgrade of every worker, or a pin that was a
/// mistake, this lets the study go on with the workers there are. The designs
/// stored so far keep their recorded build (each done job's `analysis`).
#[utoipa::path(post, path = "/v1/studies/{id}/unpin", tag = "studies",
    params(("id" = String, Path, description = "study id")),
    responses((status = 200, description = "pin cleared (was: the build it was pinned to)", body = UnpinAnswer),
        (status = 401, description = "missing or wrong bearer token", body = ErrorBody, content_type = "application/problem+json"),
        (status = 403, description = "the token lacks the admin role (only the main token has it)", body = ErrorBody, content_type = "application/problem+json"),
        (status = 404, description = "no such study", body = ErrorBody, content_type = "application/problem+json"),
        (status = 500, description = "internal error", body = ErrorBody, content_type = "application/problem+json")),
    security(("bearer" = [])))]
pub async fn unpin(
    State(app): State<Arc<App>>,
    Path(id): Path<String>,
) -> Result<Json<UnpinAnswer>, ApiError> {
    let was = app.sched.unpin(&id).await?;
    Ok(Json(UnpinAnswer { study: id, was }))
}

/// Export format.
#[derive(Debug, Deserialize, utoipa::IntoParams)]
#[into_params(parameter_in = Query)]
pub struct ExportQuery {
    /// csv or json (default json).
    pub format: Option<String>,
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Export every design: CSV (one row per design) or JSON (study, spec and designs).
#[utoipa::path(get, path = "/v1/studies/{id}/export", tag = "studies",
    params(("id" = String, Path, description = "study id"), ExportQuery),
    responses((status = 200, description = "JSON (study, spec, designs) or CSV (one row per design)",
            content((ExportView = "application/json"), (String = "text/csv"))),
        (status = 400, description = "format is not csv or json", body = ErrorBody, content_type = "application/problem+json"),
        (status = 401, description = "missing or wrong bearer token (when reads need it)", body = ErrorBody, content_type = "application/problem+json"),
        (status = 404, description = "no such study", body = ErrorBody, content_type = "application/problem+json"),
        (status = 500, description = "internal error", body = ErrorBody, content_type = "application/problem+json")))]
pub async fn export(
    State(app): State<Arc<App>>,
    Path(id): Path<String>,
    Query(q): Query<ExportQuery>,
) -> Result<Response, ApiError> {
    let mut c = app.sched.store().read().await?;
    let (st, spec) = study(&app, &mut c, &id).await?;
    let rows = designs::list(&mut c, &id).await?;
    let views: Vec<DesignView> = rows
        .iter()
        .map(|d| design_view(&spec, d))
        .collect::<Result<_, _>>()?;
    match q.format.as_deref().unwrap_or("json") {
        "json" => {
            let export = ExportView {
                designs: views,
                spec: (*spec).clone(),
                study: summary(&app, &mut c, &st, &spec).await?,
            };
            // Through a `Value`, as always: every object's keys in alphabetical order.
            Ok(Json(serde_json::to_value(export)?).into_response())
        }
        "csv" => {
            let vnames = variable_names(&spec);
            // A sweep's study-file parameters, after the design variables.
            let pnames: Vec<String> = spec
                .sweep
                .iter()
                .flat_map(|s| s.parameter_names())
                .filter(|n| is_parameter_path(n))
                .map(str::to_string)
                .collect();
            let cnames = study_problem::constraint_names(&spec);
            let mut out = String::from("index,phase,state,feasible,objective");
            for n in vnames.iter().chain(&pnames).chain(&cnames) {
                out.push(',');
                out.push_str(n);
            }
            out.push_str(",failure\n");
            for v in &views {
                let num = |x: Option<f64>| x.map(|x| format!("{x:e}")).unwrap_or_default();
                out.push_str(&format!(
                    "{},{},{},{},{}",
                    v.index,
                    v.phase,
                    v.state,
                    v.feasible.map(|f| f.to_string()).unwrap_or_default(),
                    num(v.objective)
                ));
                for n in &vnames {
                    out.push(',');
                    out.push_str(&num(v.variables.get(n).copied()));
                }
                for n in &pnames {
                    out.push(',');
                    out.push_str(&num(v.parameters.get(n).copied()));
                }
                for n in &cnames {
                    out.push(',');
                    out.push_str(&num(v.constraints.as_ref().and_then(|c| c.get(n).copied())));
                }
                out.push(',');
                out.push_str(&csv_field(v.failure.as_deref().unwrap_or("")));
                out.push('\n');
            }
            Ok(([(header::CONTENT_TYPE, "text/csv; charset=utf-8")], out).into_response())
        }
        other => Err(
            ApiError::bad_request(format!("format {other:?} is not csv or json"))
                .with_field("format"),
        ),
    }
}
