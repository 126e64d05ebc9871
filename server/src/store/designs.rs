//! The `designs` table.

use super::{Conn, StoreError};
use rotor_api::{DesignPhase, DesignState};
use sqlx::FromRow;

/// One row of `designs`.
#[derive(Debug, Clone, FromRow)]
pub struct DesignRow {
    pub study_id: String,
    pub idx: i64,
    pub variables: String,
    pub origin: String,
    /// Decoded from its stored name; an unknown name is a column decode error.
    #[sqlx(try_from = "String")]
    pub phase: DesignPhase,
    pub step_seq: i64,
    pub report: String,
    #[sqlx(try_from = "String")]
    pub state: DesignState,
    pub evaluation: Option<String>,
    pub constraints: Option<String>,
    pub feasible: Option<bool>,
    pub objective: Option<f64>,
    pub failure: Option<String>,
    pub created_ms: i64,
    pub finished_ms: Option<i64>,
    /// A sweep design's study-file parameters, JSON object by path (NULL: none).
    pub parameters: Option<String>,
    /// A multi-condition design's ζ_P at each condition, JSON array in the study's
    /// order (NULL: a one-condition study).
    pub objective_terms: Option<String>,
}

/// What the optimizer needs of a design, without the large documents.
#[derive(Debug, Clone, FromRow)]
pub struct HistoryRow {
    pub idx: i64,
    #[sqlx(try_from = "String")]
    pub state: DesignState,
    pub variables: String,
    pub origin: String,
    pub objective: Option<f64>,
    pub constraints: Option<String>,
    pub restoration_objective: Option<f64>,
    pub needs_restoration: Option<bool>,
    pub failure: Option<String>,
    /// A multi-condition design's ζ_P at each condition, JSON array (NULL: none).
    pub objective_terms: Option<String>,
}

/// A study's designs as the optimizer sees them, by index.
pub async fn history(c: &mut Conn, study_id: &str) -> Result<Vec<HistoryRow>, StoreError> {
    sqlx::query_as::<_, HistoryRow>(
        "SELECT idx, state, variables, origin, objective, constraints, restoration_objective, \
         needs_restoration, failure, objective_terms FROM designs WHERE study_id = ?1 ORDER BY idx",
    )
    .bind(study_id)
    .fetch_all(c)
    .await
}

/// A new pending design.
pub struct NewDesign<'a> {
    pub idx: i64,
    pub variables: &'a str,
    pub origin: &'a str,
    pub phase: DesignPhase,
    pub step_seq: i64,
    pub report: &'a str,
    /// A sweep design's study-file parameters, JSON object (None: none).
    pub parameters: Option<&'a str>,
}

/// Inserts a pending design.
pub async fn insert(
    c: &mut Conn,
    study_id: &str,
    d: &NewDesign<'_>,
    now_ms: i64,
) -> Result<(), StoreError> {
    sqlx::query(
        "INSERT INTO designs (study_id, idx, variables, origin, phase, step_seq, report, state, \
         created_ms, parameters) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, 'pending', ?8, ?9)",
    )
    .bind(study_id)
    .bind(d.idx)
    .bind(d.variables)
    .bind(d.origin)
    .bind(d.phase.as_str())
    .bind(d.step_seq)
    .bind(d.report)
    .bind(now_ms)
    .bind(d.parameters)
    .execute(c)
    .await?;
    Ok(())
}

/// Every design of a study, by index.
pub async fn list(c: &mut Conn, study_id: &str) -> Result<Vec<DesignRow>, StoreError> {
    sqlx::query_as::<_, DesignRow>(
        "SELECT study_id, idx, variables, origin, phase, step_seq, report, state, evaluation, \
         constraints, feasible, objective, failure, created_ms, finished_ms, parameters, \
         objective_terms FROM designs WHERE study_id = ?1 ORDER BY idx",
    )
    .bind(study_id)
    .fetch_all(c)
    .await
}

/// Design `idx` of a study.
pub async fn get(c: &mut Conn, study_id: &str, idx: i64) -> Result<Option<DesignRow>, StoreError> {
    sqlx::query_as::<_, DesignRow>(
        "SELECT study_id, idx, variables, origin, phase, step_seq, report, state, evaluation, \
         constraints, feasible, objective, failure, created_ms, finished_ms, parameters, \
         objective_terms FROM designs WHERE study_id = ?1 AND idx = ?2",
    )
    .bind(study_id)
    .bind(idx)
    .fetch_optional(c)
    .await
}

/// A design's stored evaluation.
pub struct EvaluatedDesign<'a> {
    /// The `Evaluation`, JSON.
    pub evaluation: &'a str,
    /// Every constraint value (behaviour, then linear), JSON array.
    pub constraints: &'a str,
    pub feasible: bool,
    pub objective: f64,
    pub restoration_objective: Option<f64>,
    pub needs_restoration: bool,
    /// A multi-condition design's ζ_P at each condition, JSON array; `None` for a
    /// one-condition study.
    pub objective_terms: Option<&'a str>,
}

/// Stores a design's evaluation (if still pending). Returns whether it was stored.
pub async fn set_evaluated(
    c: &mut Conn,
    study_id: &str,
    idx: i64,
    e: &EvaluatedDesign<'_>,
    now_ms: i64,
) -> Result<bool, StoreError> {
    let r = sqlx::query(
        "UPDATE designs SET state = 'evaluated', evaluation = ?3, constraints = ?4, \
         feasible = ?5, objective = ?6, finished_ms = ?7, restoration_objective = ?8, \
         needs_restoration = ?9, objective_terms = ?10 WHERE study_id = ?1 AND idx = ?2 AND state = 'pending'",
    )
    .bind(study_id)
    .bind(idx)
    .bind(e.evaluation)
    .bind(e.constraints)
    .bind(e.feasible)
    .bind(e.objective)
    .bind(now_ms)
    .bind(e.restoration_objective)
    .bind(e.needs_restoration)
    .bind(e.objective_terms)
    .execute(c)
    .await?;
    Ok(r.rows_affected() == 1)
}

/// Records a design as failed (if still pending). Returns whether it was changed.
pub async fn set_failed(
    c: &mut Conn,
    study_id: &str,
    idx: i64,
    reason: &str,
    now_ms: i64,
) -> Result<bool, StoreError> {
    let r = sqlx::query(
        "UPDATE designs SET state = 'failed', failure = ?3, feasible = 0, finished_ms = ?4 \
         WHERE study_id = ?1 AND idx = ?2 AND state = 'pending'",
    )
    .bind(study_id)
    .bind(idx)
    .bind(reason)
    .bind(now_ms)
    .execute(c)
    .await?;
    Ok(r.rows_affected() == 1)
}

/// Cancels every pending design of a study.
pub async fn cancel_pending(c: &mut Conn, study_id: &str, now_ms: i64) -> Result<(), StoreError> {
    sqlx::query(
        "UPDATE designs SET state = 'cancelled', finished_ms = ?2 \
         WHERE study_id = ?1 AND state = 'pending'",
    )
    .bind(study_id)
    .bind(now_ms)
    .execute(c)
    .await?;
    Ok(())
}

/// Counts of a study's designs by state.
pub async fn counts(c: &mut Conn, study_id: &str) -> Result<Vec<(DesignState, i64)>, StoreError> {
    let rows: Vec<(String, i64)> = sqlx::query_as(
        "SELECT state, COUNT(*) FROM designs WHERE study_id = ?1 GROUP BY state ORDER BY state",
    )
    .bind(study_id)
    .fetch_all(c)
    .await?;
    super::named_counts(rows)
}

/// The best feasible design: lowest objective, lowest index on ties.
pub async fn best_feasible(c: &mut Conn, study_id: &str) -> Result<Option<DesignRow>, StoreError> {
    sqlx::query_as::<_, DesignRow>(
        "SELECT study_id, idx, variables, origin, phase, step_seq, report, state, evaluation, \
         constraints, feasible, objective, failure, created_ms, finished_ms, parameters, \
         objective_terms FROM designs WHERE study_id = ?1 AND state = 'evaluated' AND feasible = 1 \
         ORDER BY objective, idx LIMIT 1",
    )
    .bind(study_id)
    .fetch_optional(c)
    .await
}
