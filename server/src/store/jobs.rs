//! The `jobs` table: one row per node of each design's job graph.

use super::{Conn, StoreError};
use rotor_api::{JobKind, JobState};
use sqlx::FromRow;

/// One row of `jobs`.
#[derive(Debug, Clone, FromRow)]
pub struct JobRow {
    pub id: i64,
    pub study_id: String,
    pub design_idx: i64,
    pub node: i64,
    #[sqlx(try_from = "String")]
    pub kind: JobKind,
    pub stage: String,
    pub parents: String,
    pub is_last: bool,
    /// Decoded from its stored name; an unknown name is a column decode error.
    #[sqlx(try_from = "String")]
    pub state: JobState,
    pub attempts: i64,
    pub lease_id: Option<String>,
    pub worker_id: Option<String>,
    pub lease_expires_ms: Option<i64>,
    pub leased_ms: Option<i64>,
    pub output: Option<String>,
    pub error: Option<String>,
    pub finished_ms: Option<i64>,
    /// The analysis build that produced the output (done jobs).
    pub analysis: Option<String>,
}

/// A new job.
pub struct NewJob<'a> {
    pub design_idx: i64,
    pub node: i64,
    pub kind: JobKind,
    pub stage: &'a str,
    pub parents: &'a str,
    pub is_last: bool,
    /// `Ready` for nodes without parents, else `Waiting`.
    pub state: JobState,
}

/// Inserts a job; returns its id.
pub async fn insert(c: &mut Conn, study_id: &str, j: &NewJob<'_>) -> Result<i64, StoreError> {
    sqlx::query_scalar(
        "INSERT INTO jobs (study_id, design_idx, node, kind, stage, parents, is_last, state) \
         VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8) RETURNING id",
    )
    .bind(study_id)
    .bind(j.design_idx)
    .bind(j.node)
    .bind(j.kind.as_str())
    .bind(j.stage)
    .bind(j.parents)
    .bind(j.is_last)
    .bind(j.state.as_str())
    .fetch_one(c)
    .await
}

/// The job `id`.
pub async fn get(c: &mut Conn, id: i64) -> Result<Option<JobRow>, StoreError> {
    sqlx::query_as::<_, JobRow>(
        "SELECT id, study_id, design_idx, node, kind, stage, parents, is_last, state, attempts, \
         lease_id, worker_id, lease_expires_ms, leased_ms, output, error, finished_ms, analysis \
         FROM jobs WHERE id = ?1",
    )
    .bind(id)
    .fetch_optional(c)
    .await
}

/// Every job of one design, by node.
pub async fn of_design(
    c: &mut Conn,
    study_id: &str,
    design_idx: i64,
) -> Result<Vec<JobRow>, StoreError> {
    sqlx::query_as::<_, JobRow>(
        "SELECT id, study_id, design_idx, node, kind, stage, parents, is_last, state, attempts, \
         lease_id, worker_id, lease_expires_ms, leased_ms, output, error, finished_ms, analysis \
         FROM jobs WHERE study_id = ?1 AND design_idx = ?2 ORDER BY node",
    )
    .bind(study_id)
    .bind(design_idx)
    .fetch_all(c)
    .await
}

/// The stored outputs of nodes `parents` of a design, in that order (`None` for a
/// node without one).
pub async fn outputs_of(
    c: &mut Conn,
    study_id: &str,
    design_idx: i64,
    parents: &[i64],
) -> Result<Vec<Option<String>>, StoreError> {
    let nodes = serde_json::to_string(parents).unwrap_or_else(|_| "[]".into());
    let rows = sqlx::query_as::<_, (i64, Option<String>)>(
        "SELECT node, output FROM jobs WHERE study_id = ?1 AND design_idx = ?2 \
         AND node IN (SELECT value FROM json_each(?3))",
    )
    .bind(study_id)
    .bind(design_idx)
    .bind(nodes)
    .fetch_all(c)
    .await?;
    Ok(parents
        .iter()
        .map(|p| {
            rows.iter()
                .find(|(n, _)| n == p)
                .and_then(|(_, o)| o.clone())
        })
        .collect())
}

/// How a lease ended in a stored outcome: the lease (kept, so that a repeated report
/// is recognized), the attempts counted with it, and when.
pub struct Outcome<'a> {
    pub id: i64,
    pub lease_id: &'a str,
    pub worker_id: &'a str,
    pub attempts: i64,
    pub leased_ms: i64,
    pub now_ms: i64,
    /// The analysis build of the lease (stored with a done job's output).
    pub analysis: Option<&'a str>,
    /// How long a done job ran on its worker (µs, `JobResult::run_us`).
    pub run_us: Option<i64>,
}

/// Stores job `o.id` as done with its output, if it is still open (`waiting` or
/// `ready`: leases live in memory). Returns whether it was stored.
pub async fn mark_done(c: &mut Conn, o: &Outcome<'_>, output: &str) -> Result<bool, StoreError> {
    let r = sqlx::query(
        "UPDATE jobs SET state = 'done', output = ?2, lease_id = ?3, worker_id = ?4, \
         attempts = ?5, leased_ms = ?6, finished_ms = ?7, lease_expires_ms = NULL, \
         analysis = ?8, run_us = ?9 WHERE id = ?1 AND state IN ('waiting', 'ready')",
    )
    .bind(o.id)
    .bind(output)
    .bind(o.lease_id)
    .bind(o.worker_id)
    .bind(o.attempts)
    .bind(o.leased_ms)
    .bind(o.now_ms)
    .bind(o.analysis)
    .bind(o.run_us)
    .execute(c)
    .await?;
    Ok(r.rows_affected() == 1)
}

/// Marks a job failed for good.
pub async fn fail(c: &mut Conn, o: &Outcome<'_>, error: &str) -> Result<(), StoreError> {
    sqlx::query(
        "UPDATE jobs SET state = 'failed', error = ?2, lease_id = ?3, worker_id = ?4, \
         attempts = ?5, leased_ms = ?6, finished_ms = ?7, lease_expires_ms = NULL \
         WHERE id = ?1",
    )
    .bind(o.id)
    .bind(error)
    .bind(o.lease_id)
    .bind(o.worker_id)
    .bind(o.attempts)
    .bind(o.leased_ms)
    .bind(o.now_ms)
    .execute(c)
    .await?;
    Ok(())
}

/// Counts an attempt that ended without a result (the job stays ready); `error`
/// records why.
pub async fn count_attempt(
    c: &mut Conn,
    id: i64,
    attempts: i64,
    error: &str,
) -> Result<(), StoreError> {
    sqlx::query("UPDATE jobs SET attempts = ?2, error = ?3 WHERE id = ?1")
        .bind(id)
        .bind(attempts)
        .bind(error)
        .execute(c)
        .await?;
    Ok(())
}

/// Makes ready every waiting job of the design whose parents are all done (as this
/// transaction sees them); returns their ids.
pub async fn release_children(
    c: &mut Conn,
    study_id: &str,
    design_idx: i64,
) -> Result<Vec<i64>, StoreError> {
    sqlx::query_scalar(
        "UPDATE jobs SET state = 'ready' WHERE study_id = ?1 AND design_idx = ?2 \
         AND state = 'waiting' AND NOT EXISTS ( \
           SELECT 1 FROM json_each(jobs.parents) p JOIN jobs q \
             ON q.study_id = jobs.study_id AND q.design_idx = jobs.design_idx \
            AND q.node = p.value WHERE q.state <> 'done') \
         RETURNING id",
    )
    .bind(study_id)
    .bind(design_idx)
    .fetch_all(c)
    .await
}

/// Rows left `leased` by a coordinator that stored leases: ready again, the attempt
/// refunded (a restart is not the job's fault). Returns how many.
pub async fn void_stored_leases(c: &mut Conn) -> Result<u64, StoreError> {
    let r = sqlx::query(
        "UPDATE jobs SET state = 'ready', lease_id = NULL, worker_id = NULL, \
         lease_expires_ms = NULL, leased_ms = NULL, error = 'coordinator restarted', \
         attempts = MAX(attempts - 1, 0) WHERE state = 'leased'",
    )
    .execute(c)
    .await?;
    Ok(r.rows_affected())
}

/// The unfinished (`waiting` or `ready`) jobs of running studies, by id.
pub async fn unfinished_of_running(c: &mut Conn) -> Result<Vec<JobRow>, StoreError> {
    sqlx::query_as::<_, JobRow>(
        "SELECT id, study_id, design_idx, node, kind, stage, parents, is_last, state, attempts, \
         lease_id, worker_id, lease_expires_ms, leased_ms, output, error, finished_ms, analysis \
         FROM jobs WHERE state IN ('waiting', 'ready') \
         AND study_id IN (SELECT id FROM studies WHERE state = 'running') ORDER BY id",
    )
    .fetch_all(c)
    .await
}

/// Cancels every unfinished job of a design.
pub async fn cancel_design(
    c: &mut Conn,
    study_id: &str,
    design_idx: i64,
) -> Result<(), StoreError> {
    sqlx::query(
        "UPDATE jobs SET state = 'cancelled', lease_expires_ms = NULL WHERE study_id = ?1 \
         AND design_idx = ?2 AND state IN ('waiting', 'ready', 'leased')",
    )
    .bind(study_id)
    .bind(design_idx)
    .execute(c)
    .await?;
    Ok(())
}

/// Cancels every unfinished job of a study.
pub async fn cancel_study(c: &mut Conn, study_id: &str) -> Result<(), StoreError> {
    sqlx::query(
        "UPDATE jobs SET state = 'cancelled', lease_expires_ms = NULL WHERE study_id = ?1 \
         AND state IN ('waiting', 'ready', 'leased')",
    )
    .bind(study_id)
    .execute(c)
    .await?;
    Ok(())
}

/// Counts of jobs by state, over every study (`None`) or one.
pub async fn counts(
    c: &mut Conn,
    study_id: Option<&str>,
) -> Result<Vec<(JobState, i64)>, StoreError> {
    let rows: Vec<(String, i64)> = sqlx::query_as(
        "SELECT state, COUNT(*) FROM jobs WHERE (?1 IS NULL OR study_id = ?1) \
         GROUP BY state ORDER BY state",
    )
    .bind(study_id)
    .fetch_all(c)
    .await?;
    super::named_counts(rows)
}
