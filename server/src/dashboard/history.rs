//! `GET /v1/studies/{id}/history`: every design with the numbers of the paper's
//! Figs. 2-8 (objective, variables, constraints, T_F, Floquet exponents, root-load
//! ratios, flight poles), in one answer for the dashboard's charts.

use axum::extract::{Path, State};
use axum::http::HeaderMap;
use axum::response::{IntoResponse, Response};
use rotor_api::ErrorBody;
use rotor_api::diagnostics::Diagnostics;
use rotor_api::study::AnalysisChoice;
use rotor_api::views::{HistoryPoint, HistoryVariable, HistoryView, NamedValue, Pole};
use std::sync::Arc;

use crate::routes::App;
use crate::routes::error::ApiError;
use crate::routes::studies::{study, summary};
use crate::routes::views::design_view;
use crate::store::designs;
use crate::study_problem;

/// The numbers a design's diagnostics add to its listed view.
fn point(view: rotor_api::views::DesignView, evaluation: Option<&str>) -> HistoryPoint {
    let max_constraint = view.constraints.as_ref().and_then(|c| {
        c.iter()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(n, v)| NamedValue {
                name: n.clone(),
                value: *v,
            })
    });
    let evaluation = evaluation.and_then(|e| serde_json::from_str::<serde_json::Value>(e).ok());
    // One condition's diagnostics, or with several flight conditions each
    // condition's, its series named `…@condition` (side by side in the charts).
    let sections: Vec<(String, Diagnostics)> = match &evaluation {
        Some(e) => match e["diagnostics"]["conditions"].as_array() {
            Some(conditions) => conditions
                .iter()
                .map(|c| {
                    let at = c["name"].as_str().unwrap_or("?");
                    (format!("@{at}"), Diagnostics::read(&c["diagnostics"]))
                })
                .collect(),
            None => vec![(String::new(), Diagnostics::read(&e["diagnostics"]))],
        },
        None => Vec::new(),
    };
    let mut exponents = Vec::new();
    let mut root_load_ratios = Vec::new();
    let mut poles = Vec::new();
    let mut t_f_s: Option<f64> = None;
    for (at, diagnostics) in &sections {
        exponents.extend(
            diagnostics
                .stability
                .iter()
                .flat_map(|s| &s.exponents)
                .map(|e| NamedValue {
                    name: format!("{} {}{at}", e.kind, e.ordinal),
                    value: e.real_per_rev,
                }),
        );
        root_load_ratios.extend(
            diagnostics
                .root_loads
                .iter()
                .flat_map(|r| {
                    [
                        ("M_yR/M_yRB", r.flap_bending_ratio),
                        ("M_xR/M_xRB", r.torsion_ratio),
                    ]
                })
                .map(|(n, v)| NamedValue {
                    name: format!("{n}{at}"),
                    value: v,
                }),
        );
        poles.extend(
            diagnostics
                .flight
                .iter()
                .flat_map(|f| {
                    let m = &f.modes;
                    [("phugoid", &m.phugoid), ("short_period", &m.short_period)]
                })
                .flat_map(|(mode, m)| {
                    m.roots.iter().map(move |r| Pole {
                        mode: format!("{mode}{at}"),
                        re: r.re,
                        im: r.im,
                    })
                }),
        );
        // The longest T_F over the conditions: the one the constraint fears.
        if let Some(t) = diagnostics.t_f_s {
            t_f_s = Some(t_f_s.map_or(t, |m| m.max(t)));
        }
    }
    HistoryPoint {
        design: view,
        max_constraint,
        t_f_s,
        exponents,
        root_load_ratios,
        poles,
    }
}

/// A design variable's quantity and unit, for an axis.
fn quantity(v: &rotor_api::study::DesignVariable) -> String {
    use rotor_api::study::VariableTarget as T;
    let at = v
        .station
        .map(|r| format!(" at r/R = {r}"))
        .unwrap_or_default();
    match v.target {
        T::GjScale | T::GjScaleAt => format!("GJ/GJ_baseline{at} (–)"),
        T::XI | T::XIAt => format!("x_I/c{at} (chords)"),
        T::XA => "x_A/c (chords)".into(),
        T::External => format!("{} (the analysis's unit)", v.name),
    }
}

/// A study's kind: `sweep` with a `[sweep]` table, else `optimization`.
pub fn kind(spec: &rotor_api::StudySpec) -> &'static str {
    if spec.sweep.is_some() {
        "sweep"
    } else {
        "optimization"
    }
}

/// A study's iteration histories: its summary and every design with what the
/// paper's Figs. 2-8 plot. Answers `304` to a matching `If-None-Match`.
#[utoipa::path(get, path = "/v1/studies/{id}/history", tag = "studies",
    params(("id" = String, Path, description = "study id"),
        ("If-None-Match" = Option<String>, Header, description = "the ETag of an earlier answer: 304 when nothing changed")),
    responses((status = 200, description = "the study's histories (with an ETag header)", body = HistoryView),
        (status = 304, description = "unchanged since the ETag in If-None-Match"),
        (status = 401, description = "missing or wrong bearer token (when reads need it)", body = ErrorBody, content_type = "application/problem+json"),
        (status = 404, description = "no such study", body = ErrorBody, content_type = "application/problem+json"),
        (status = 500, description = "internal error", body = ErrorBody, content_type = "application/problem+json")))]
pub async fn history(
    State(app): State<Arc<App>>,
    Path(id): Path<String>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let mut c = app.sched.store().read().await?;
    let (st, spec) = study(&app, &mut c, &id).await?;
    let rows = designs::list(&mut c, &id).await?;
    let points = rows
        .iter()
        .map(|d| Ok(point(design_view(&spec, d)?, d.evaluation.as_deref())))
        .collect::<Result<_, serde_json::Error>>()?;
    let view = HistoryView {
        study: summary(&app, &mut c, &st, &spec).await?,
        kind: kind(&spec).into(),
        objective_label: match spec.analysis {
            AnalysisChoice::Builtin => "ζ_P, phugoid real part (1/s)",
            _ => "objective",
        }
        .into(),
        variables: spec
            .design_variables
            .iter()
            .map(|v| HistoryVariable {
                name: v.name.clone(),
                quantity: quantity(v),
                baseline: v.baseline,
                lower: v.bounds.lower,
                upper: v.bounds.upper,
            })
            .collect(),
        constraints: study_problem::constraint_names(&spec),
        parameters: spec
            .sweep
            .iter()
            .flat_map(|s| s.parameter_names())
            .filter(|n| rotor_api::study::is_parameter_path(n))
            .map(str::to_string)
            .collect(),
        t_f_limit_s: spec.constraints.t_f_limit_s,
        points,
    };
    let body = serde_json::to_vec(&view)?;
    let tag = super::etag::tag_of(&body);
    let ok = (
        [(axum::http::header::CONTENT_TYPE, "application/json")],
        body,
    )
        .into_response();
    Ok(super::etag::conditional(&headers, &tag, ok))
}
