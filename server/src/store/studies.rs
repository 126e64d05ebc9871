//! The `studies` table.

use super::{Conn, StoreError};
use rotor_api::{StudyPhase, StudyState};
use sqlx::FromRow;

/// One row of `studies`.
#[derive(Debug, Clone, FromRow)]
pub struct StudyRow {
    pub id: String,
    pub seq: i64,
    pub name: String,
    pub spec: String,
    pub problem: String,
    /// Decoded from its stored name; an unknown name is a column decode error.
    #[sqlx(try_from = "String")]
    pub state: StudyState,
    #[sqlx(try_from = "String")]
    pub phase: StudyPhase,
    pub settled_through: i64,
    pub step_count: i64,
    pub finish_reason: Option<String>,
    pub error: Option<String>,
    pub best: Option<String>,
    pub created_ms: i64,
    pub updated_ms: i64,
}

/// Inserts a new running study; its `seq` is one more than the largest so far.
pub async fn insert(
    c: &mut Conn,
    id: &str,
    name: &str,
    spec: &str,
    problem: &str,
    now_ms: i64,
    idempotency_key: Option<&str>,
) -> Result<(), StoreError> {
    sqlx::query(
        "INSERT INTO studies (id, seq, name, spec, problem, state, phase, created_ms, updated_ms, \
         idempotency_key) \
         VALUES (?1, (SELECT COALESCE(MAX(seq), 0) + 1 FROM studies), ?2, ?3, ?4, 'running', \
         'starting_set', ?5, ?5, ?6)",
    )
    .bind(id)
    .bind(name)
    .bind(spec)
    .bind(problem)
    .bind(now_ms)
    .bind(idempotency_key)
    .execute(c)
    .await?;
    Ok(())
}

/// The id and stored spec of the study created with `key`, if any.
pub async fn by_idempotency_key(
    c: &mut Conn,
    key: &str,
) -> Result<Option<(String, String)>, StoreError> {
    sqlx::query_as("SELECT id, spec FROM studies WHERE idempotency_key = ?1")
        .bind(key)
        .fetch_optional(c)
        .await
}

/// The study `id`.
pub async fn get(c: &mut Conn, id: &str) -> Result<Option<StudyRow>, StoreError> {
    sqlx::query_as::<_, StudyRow>(
        "SELECT id, seq, name, spec, problem, state, phase, settled_through, step_count, \
         finish_reason, error, best, created_ms, updated_ms FROM studies WHERE id = ?1",
    )
    .bind(id)
    .fetch_optional(c)
    .await
}

/// Every study, oldest first.
pub async fn list(c: &mut Conn) -> Result<Vec<StudyRow>, StoreError> {
    sqlx::query_as::<_, StudyRow>(
        "SELECT id, seq, name, spec, problem, state, phase, settled_through, step_count, \
         finish_reason, error, best, created_ms, updated_ms FROM studies ORDER BY seq",
    )
    .fetch_all(c)
    .await
}

/// Ids of the running studies, oldest first.
pub async fn running_ids(c: &mut Conn) -> Result<Vec<String>, StoreError> {
    sqlx::query_scalar("SELECT id FROM studies WHERE state = 'running' ORDER BY seq")
        .fetch_all(c)
        .await
}

/// Records an optimizer step's bookkeeping: prefix settled, step count, phase.
pub async fn set_progress(
    c: &mut Conn,
    id: &str,
    settled_through: i64,
    step_count: i64,
    phase: StudyPhase,
    now_ms: i64,
) -> Result<(), StoreError> {
    sqlx::query(
        "UPDATE studies SET settled_through = ?2, step_count = ?3, phase = ?4, updated_ms = ?5 \
         WHERE id = ?1",
    )
    .bind(id)
    .bind(settled_through)
    .bind(step_count)
    .bind(phase.as_str())
    .bind(now_ms)
    .execute(c)
    .await?;
    Ok(())
}

/// Ends the study: `state` finished, failed or cancelled, with a reason or error and
/// the best design.
pub async fn finish(
    c: &mut Conn,
    id: &str,
    state: StudyState,
    finish_reason: Option<&str>,
    error: Option<&str>,
    best: Option<&str>,
    now_ms: i64,
) -> Result<(), StoreError> {
    sqlx::query(
        "UPDATE studies SET state = ?2, phase = 'done', finish_reason = ?3, error = ?4, \
         best = ?5, updated_ms = ?6 WHERE id = ?1",
    )
    .bind(id)
    .bind(state.as_str())
    .bind(finish_reason)
    .bind(error)
    .bind(best)
    .bind(now_ms)
    .execute(c)
    .await?;
    Ok(())
}

/// The analysis build of every pinned study (what a restart recovers).
pub async fn pins(c: &mut Conn) -> Result<Vec<(String, String)>, StoreError> {
    sqlx::query_as::<_, (String, String)>(
        "SELECT id, analysis FROM studies WHERE analysis IS NOT NULL",
    )
    .fetch_all(c)
    .await
}

/// Pins study `id` to analysis build `analysis` unless it is pinned already.
pub async fn pin(c: &mut Conn, id: &str, analysis: &str) -> Result<(), StoreError> {
    sqlx::query("UPDATE studies SET analysis = ?2 WHERE id = ?1 AND analysis IS NULL")
        .bind(id)
        .bind(analysis)
        .execute(c)
        .await?;
    Ok(())
}

/// Clears study `id`'s pin; the build it was pinned to, if any.
pub async fn unpin(c: &mut Conn, id: &str) -> Result<Option<String>, StoreError> {
    let was: Option<Option<String>> =
        sqlx::query_scalar("SELECT analysis FROM studies WHERE id = ?1")
            .bind(id)
            .fetch_optional(&mut *c)
            .await?;
    sqlx::query("UPDATE studies SET analysis = NULL WHERE id = ?1")
        .bind(id)
        .execute(c)
        .await?;
    Ok(was.flatten())
}
