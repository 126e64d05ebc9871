//! The response bodies of the study endpoints ([`rotor_api::views`]), built from
//! stored rows.

use rotor_api::views::{BestView, DesignView, ProposedView, StudySummary};
use rotor_api::{DesignState, JobState, StudySpec};
use serde_json::Value;
use std::collections::BTreeMap;

use crate::store::designs::DesignRow;
use crate::store::studies::StudyRow;
use crate::study_problem;

/// Named values in the spec's order.
fn named(names: &[String], values: &[f64]) -> BTreeMap<String, f64> {
    names.iter().cloned().zip(values.iter().copied()).collect()
}

/// The design variables' names, in the spec's order.
pub fn variable_names(spec: &StudySpec) -> Vec<String> {
    spec.design_variables
        .iter()
        .map(|v| v.name.clone())
        .collect()
}

/// A stored design as listed (without evaluation, report and jobs).
pub fn design_view(spec: &StudySpec, d: &DesignRow) -> Result<DesignView, serde_json::Error> {
    let values: Vec<f64> = serde_json::from_str(&d.variables)?;
    let constraints = match &d.constraints {
        Some(c) => {
            let g: Vec<f64> = serde_json::from_str(c)?;
            Some(named(&study_problem::constraint_names(spec), &g))
        }
        None => None,
    };
    Ok(DesignView {
        index: d.idx,
        phase: d.phase,
        state: d.state,
        iteration: d.step_seq,
        variables: named(&variable_names(spec), &values),
        parameters: d
            .parameters
            .as_deref()
            .map(serde_json::from_str)
            .transpose()?
            .unwrap_or_default(),
        objective: d.objective,
        condition_objectives: match &d.objective_terms {
            Some(t) => {
                let z: Vec<f64> = serde_json::from_str(t)?;
                let names: Vec<String> = spec.conditions.iter().map(|c| c.name.clone()).collect();
                Some(named(&names, &z))
            }
            None => None,
        },
        constraints,
        feasible: d.feasible,
        failure: d.failure.clone(),
        evaluation: None,
        report: None,
        jobs: None,
    })
}

/// A stored study's summary from its counts of designs and jobs by state (the
/// analysis pin left to the caller).
pub fn study_summary(
    st: &StudyRow,
    design_counts: &[(DesignState, i64)],
    job_counts: &[(JobState, i64)],
    best: Option<BestView>,
) -> StudySummary {
    let count = |s: DesignState| {
        design_counts
            .iter()
            .find(|(k, _)| *k == s)
            .map_or(0, |(_, n)| *n)
    };
    StudySummary {
        id: st.id.clone(),
        name: st.name.clone(),
        state: st.state,
        phase: st.phase,
        iterations: st.step_count,
        designs_total: design_counts.iter().map(|(_, n)| n).sum(),
        designs_evaluated: count(DesignState::Evaluated),
        designs_failed: count(DesignState::Failed),
        designs_in_flight: count(DesignState::Pending),
        jobs: job_counts.iter().copied().collect(),
        best_feasible: best,
        finish_reason: st.finish_reason.clone(),
        error: st.error.clone(),
        created_ms: st.created_ms,
        updated_ms: st.updated_ms,
        analysis: None,
        kind: None,
    }
}

/// A stored design as one optimizer call proposed it, with the prediction from its
/// report and the analysis's result.
pub fn proposed_view(spec: &StudySpec, d: &DesignRow) -> Result<ProposedView, serde_json::Error> {
    let report: Value = serde_json::from_str(&d.report)?;
    let names = study_problem::constraint_names(spec);
    let vnames = variable_names(spec);
    let move_limits: BTreeMap<String, Value> = report["bounds"]
        .as_array()
        .map(|b| vnames.iter().cloned().zip(b.iter().cloned()).collect())
        .unwrap_or_default();
    let predicted = report.get("subproblem").filter(|s| !s.is_null()).map(|s| {
        let g: Vec<f64> = s["predicted_constraints"]
            .as_array()
            .map(|a| a.iter().filter_map(Value::as_f64).collect())
            .unwrap_or_default();
        serde_json::json!({
            "objective": s["predicted_objective"],
            "constraints": named(&names, &g),
        })
    });
    let actual = match (&d.objective, &d.constraints) {
        (Some(f), Some(c)) => {
            let g: Vec<f64> = serde_json::from_str(c)?;
            Some(serde_json::json!({"objective": f, "constraints": named(&names, &g)}))
        }
        _ => None,
    };
    Ok(ProposedView {
        index: d.idx,
        phase: d.phase,
        expansion_index: report["expansion_index"].as_u64().map(|v| v as u32),
        move_limits: serde_json::to_value(move_limits)?,
        approximations: report["approximations"].clone(),
        predicted,
        actual,
        notes: report["notes"].clone(),
    })
}

/// Moves `leased` jobs from `ready` to `leased` in stored counts by state: leases
/// live in memory, so the database shows a leased job as ready.
pub fn overlay_leased(counts: &mut Vec<(JobState, i64)>, leased: i64) {
    if leased == 0 {
        return;
    }
    if let Some((_, n)) = counts.iter_mut().find(|(k, _)| *k == JobState::Ready) {
        *n -= leased;
    }
    match counts.iter_mut().find(|(k, _)| *k == JobState::Leased) {
        Some((_, n)) => *n += leased,
        None => counts.push((JobState::Leased, leased)),
    }
    counts.retain(|(_, n)| *n != 0);
    counts.sort();
}
