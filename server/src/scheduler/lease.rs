//! The worker protocol: lease, heartbeat, complete, fail, and lease expiry.
//!
//! Leasing and heartbeats touch only the in-memory dispatch state; completions
//! (`complete.rs`), failures and expiries are transactions that make their outcome
//! durable.

use rotor_api::{
    Heartbeat, Job, JobFailure, JobId, JobInput, JobState, Lease, LeaseId, LeaseRenewal,
    LeaseRequest,
};
use std::time::{Duration, Instant};

use super::live::{LeaseHold, LiveJob, Refusal, Taken};
use super::state::Effects;
use super::{SchedError, Scheduler, locked, now_ms};
use crate::store::{Conn, jobs};

/// How a completion or failure report was taken (the wire type).
pub use rotor_api::views::ReportStatus;

/// Leases taken but not yet handed out: dropped armed (an error, or the worker hung
/// up while the inputs were read), every one goes back to its queue uncounted.
struct Unsent<'a> {
    sched: &'a Scheduler,
    taken: Vec<(i64, String)>,
    armed: bool,
}

impl Drop for Unsent<'_> {
    fn drop(&mut self) {
        if self.armed && !self.taken.is_empty() {
            let mut live = locked(&self.sched.live);
            for (id, lease_id) in &self.taken {
                live.release(*id, lease_id);
            }
            drop(live);
            self.sched.ready.notify_waiters();
        }
    }
}

pub(super) fn parse_job_id(id: &str) -> Result<i64, SchedError> {
    id.parse::<i64>()
        .map_err(|_| SchedError::NotFound(format!("no job with id {id:?}")))
}

pub(super) fn check_body_id(path_id: &str, body_id: &JobId) -> Result<(), SchedError> {
    if body_id.0 != path_id {
        return Err(SchedError::BadRequest {
            field: "job_id".into(),
            message: format!(
                "job_id {:?} differs from the job {path_id:?} of the URL",
                body_id.0
            ),
        });
    }
    Ok(())
}

/// The error for a refused lease of job `id`.
pub(super) fn refused(why: Refusal, id: i64, lease_id: &LeaseId) -> SchedError {
    SchedError::LeaseGone(match why {
        Refusal::Foreign => format!("lease {lease_id} belongs to another worker"),
        Refusal::Expired => {
            format!("lease {lease_id} of job {id} expired; the job goes back to the queue")
        }
        Refusal::NotCurrent | Refusal::NotLive => format!(
            "lease {lease_id} is not the current lease of job {id}; it expired and the job was requeued"
        ),
    })
}

/// The refusal of a report on a cancelled job.
pub(super) fn cancelled_refusal(id: i64) -> SchedError {
    SchedError::Conflict(format!(
        "job {id} was cancelled (its study ended or its design failed); drop it"
    ))
}

impl Scheduler {
    /// Leases one ready job, waiting up to `wait` (bounded by the configured maximum)
    /// for one to become ready.
    pub async fn lease(
        &self,
        req: &LeaseRequest,
        wait: Duration,
    ) -> Result<Option<Lease>, SchedError> {
        Ok(self.lease_many(req, 1, wait).await?.pop())
    }

    /// Leases up to `max_jobs` ready jobs (at least one), waiting up to `wait`
    /// (bounded by the configured maximum) for the first; empty when none came. Only
    /// the first is waited for: the rest are whatever is ready at that moment.
    pub async fn lease_many(
        &self,
        req: &LeaseRequest,
        max_jobs: usize,
        wait: Duration,
    ) -> Result<Vec<Lease>, SchedError> {
        locked(&self.fleet).saw(req, Instant::now());
        let deadline = Instant::now() + wait.min(self.config.max_lease_wait);
        loop {
            let notified = self.ready.notified();
            tokio::pin!(notified);
            notified.as_mut().enable();
            let leases = self.try_lease(req, max_jobs.max(1)).await?;
            if !leases.is_empty() {
                return Ok(leases);
            }
            let now = Instant::now();
            if now >= deadline {
                return Ok(leases);
            }
            tokio::select! {
                _ = &mut notified => {}
                _ = tokio::time::sleep(deadline - now) => return Ok(Vec::new()),
            }
        }
    }

    async fn try_lease(
        &self,
        req: &LeaseRequest,
        max_jobs: usize,
    ) -> Result<Vec<Lease>, SchedError> {
        let now = now_ms();
        let ttl = self.config.lease_ttl.as_millis() as i64;
        let mut taken = Vec::new();
        let analysis: std::sync::Arc<str> = req
            .analysis
            .as_deref()
            .unwrap_or(rotor_api::UNVERSIONED_ANALYSIS)
            .into();
        {
            let mut live = locked(&self.live);
            while taken.len() < max_jobs {
                let hold = LeaseHold {
                    lease_id: uuid::Uuid::new_v4().simple().to_string(),
                    worker_id: req.worker_id.0.clone(),
                    analysis: analysis.clone(),
                    leased_ms: now,
                    expires_ms: now + ttl,
                };
                let lease_id = hold.lease_id.clone();
                let Some(t) = live.take(&req.kinds, hold) else {
                    break;
                };
                taken.push((t, lease_id));
            }
        }
        // Until the leases are handed out, an error or a dropped request (the worker
        // hung up) puts the jobs back without counting an attempt.
        let mut unsent = Unsent {
            sched: self,
            taken: taken.iter().map(|(t, l)| (t.job.id, l.clone())).collect(),
            armed: true,
        };
        let mut leases = Vec::with_capacity(taken.len());
        for (t, lease_id) in taken {
            let input = self.job_input(&t).await?;
            let job = &t.job;
            tracing::info!(job = job.id, study = %job.study, design = job.design_idx, kind = ?job.kind,
                attempt = job.attempts + 1, worker = %req.worker_id, "leased");
            leases.push(Lease {
                lease_id: LeaseId(lease_id),
                job: Job {
                    id: JobId(job.id.to_string()),
                    kind: job.kind,
                    study_id: job.study.to_string().into(),
                    design_index: job.design_idx as u32,
                    input,
                    attempt: (job.attempts + 1) as u32,
                },
                expires_at_ms: (now + ttl) as u64,
                ttl_ms: ttl as u64,
            });
        }
        unsent.armed = false;
        Ok(leases)
    }

    /// The `JobInput` of a leased job: study, design, stage and the parents' outputs
    /// (read from the database: a parent is done, and committed, before its child is
    /// ready).
    async fn job_input(&self, t: &Taken) -> Result<serde_json::Value, SchedError> {
        let job = &t.job;
        let mut outputs = Vec::with_capacity(job.parents.len());
        if !job.parents.is_empty() {
            let mut c = self.store.read().await?;
            for out in jobs::outputs_of(&mut c, &job.study, job.design_idx, &job.parents).await? {
                let out =
                    out.ok_or_else(|| SchedError::Internal("parent output missing".into()))?;
                outputs.push(serde_json::from_str(&out)?);
            }
        }
        let cached = locked(&self.specs).get(&*job.study).cloned();
        let spec = match cached {
            Some(s) => s,
            None => {
                let mut c = self.store.read().await?;
                self.spec_by_id(&mut c, &job.study).await?
            }
        };
        // The study of one design: a sweep's table of designs is not sent (the
        // design carries its own parameters), so workers do not re-validate it.
        let mut study = match job.condition {
            // A condition's job runs on that condition's one-condition study.
            Some(i) => spec.at_condition(i as usize).ok_or_else(|| {
                SchedError::Internal(format!("job {} names condition {i}", job.id))
            })?,
            None => (*spec).clone(),
        };
        study.sweep = None;
        let input = JobInput {
            study,
            design: t.design.clone(),
            stage: job.stage,
            parents: outputs,
        };
        Ok(serde_json::to_value(input)?)
    }

    /// The refusal of a report on job `id` that is no longer unfinished: whatever its
    /// stored row says.
    pub(super) async fn settled_job(
        &self,
        id: i64,
        path_id: &str,
    ) -> Result<jobs::JobRow, SchedError> {
        let mut c = self.store.read().await?;
        jobs::get(&mut c, id)
            .await?
            .ok_or_else(|| SchedError::NotFound(format!("no job with id {path_id:?}")))
    }

    /// The live job a report names, if `lease_id` of `worker_id` is its lease.
    pub(super) fn live_job(
        &self,
        id: i64,
        lease_id: &LeaseId,
        worker_id: &str,
    ) -> Result<(LiveJob, LeaseHold), Refusal> {
        let live = locked(&self.live);
        let job = live.check(id, &lease_id.0, worker_id, now_ms())?;
        let hold = match &job.state {
            super::live::LiveState::Leased(h) => h.clone(),
            _ => return Err(Refusal::NotCurrent),
        };
        Ok((job.clone(), hold))
    }

    /// Extends a live lease by the lease duration.
    pub async fn heartbeat(
        &self,
        path_id: &str,
        hb: &Heartbeat,
    ) -> Result<LeaseRenewal, SchedError> {
        let id = parse_job_id(path_id)?;
        let now = now_ms();
        let ttl = self.config.lease_ttl.as_millis() as i64;
        let r = locked(&self.live).extend(id, &hb.lease_id.0, &hb.worker_id.0, now, now + ttl);
        match r {
            Ok(()) => Ok(LeaseRenewal {
                lease_id: hb.lease_id.clone(),
                expires_at_ms: (now + ttl) as u64,
                ttl_ms: ttl as u64,
            }),
            Err(Refusal::NotLive) => {
                let row = self.settled_job(id, path_id).await?;
                if row.state == JobState::Cancelled {
                    return Err(cancelled_refusal(id));
                }
                Err(refused(Refusal::NotLive, id, &hb.lease_id))
            }
            Err(why) => Err(refused(why, id, &hb.lease_id)),
        }
    }

    /// A worker could not complete its job: retry it (if retryable and attempts
    /// remain) or fail the job and its design.
    pub async fn fail(&self, path_id: &str, f: &JobFailure) -> Result<ReportStatus, SchedError> {
        check_body_id(path_id, &f.job_id)?;
        let id = parse_job_id(path_id)?;
        let _w = self.write_lock.lock().await;
        let (job, hold) = match self.live_job(id, &f.lease_id, &f.worker_id.0) {
            Ok(j) => j,
            Err(Refusal::NotLive) => {
                let row = self.settled_job(id, path_id).await?;
                if row.state == JobState::Failed
                    && row.lease_id.as_deref() == Some(f.lease_id.0.as_str())
                {
                    return Ok(ReportStatus::Failed);
                }
                if row.state == JobState::Cancelled {
                    return Err(cancelled_refusal(id));
                }
                return Err(refused(Refusal::NotLive, id, &f.lease_id));
            }
            Err(why) => return Err(refused(why, id, &f.lease_id)),
        };
        let reason: String = f.reason.chars().take(2000).collect();
        let mut tx = self.store.write().await?;
        let mut fx = Effects::default();
        let status = self
            .give_up_or_retry(&mut tx, &mut fx, &job, &hold, &reason, f.retryable)
            .await?;
        tx.commit().await?;
        self.apply(fx);
        Ok(status)
    }

    /// Counts a failed attempt of `job`: requeued while attempts remain (and the
    /// failure is `retryable`), else the job and its design fail with `reason`.
    pub(super) async fn give_up_or_retry(
        &self,
        c: &mut Conn,
        fx: &mut Effects,
        job: &LiveJob,
        hold: &LeaseHold,
        reason: &str,
        retryable: bool,
    ) -> Result<ReportStatus, SchedError> {
        let attempts = job.attempts + 1;
        if retryable && attempts < self.config.max_attempts as i64 {
            jobs::count_attempt(c, job.id, attempts, reason).await?;
            fx.ready.push((job.id, Some(attempts)));
            fx.count("retries", 1.0);
            tracing::info!(job = job.id, attempts, reason, "job requeued");
            return Ok(ReportStatus::Requeued);
        }
        let why = format!(
            "{} job {} failed after {attempts} attempt{}: {reason}",
            job.kind_name(),
            job.id,
            if attempts == 1 { "" } else { "s" }
        );
        let now = now_ms();
        jobs::fail(
            c,
            &jobs::Outcome {
                id: job.id,
                lease_id: &hold.lease_id,
                worker_id: &hold.worker_id,
                attempts,
                leased_ms: hold.leased_ms,
                now_ms: now,
                analysis: None,
                run_us: None,
            },
            &why,
        )
        .await?;
        fx.count("jobs_failed", 1.0);
        self.fail_design(c, fx, &job.study, job.design_idx, &why)
            .await?;
        Ok(ReportStatus::Failed)
    }

    /// Expires every overdue lease (the coordinator's clock decides).
    pub async fn expire_due(&self) -> Result<usize, SchedError> {
        let _w = self.write_lock.lock().await;
        let due = locked(&self.live).expire_due(now_ms());
        if due.is_empty() {
            return Ok(0);
        }
        let r = async {
            let mut tx = self.store.write().await?;
            let mut fx = Effects::default();
            for (job, hold) in &due {
                fx.count("lease_expiries", 1.0);
                let reason = format!(
                    "lease of worker {} expired without a result",
                    hold.worker_id
                );
                self.give_up_or_retry(&mut tx, &mut fx, job, hold, &reason, true)
                    .await?;
            }
            tx.commit().await?;
            Ok::<Effects, SchedError>(fx)
        }
        .await;
        match r {
            Ok(fx) => {
                self.apply(fx);
                Ok(due.len())
            }
            Err(e) => {
                // The leases stay void; the jobs go back to the queue uncounted.
                let mut live = locked(&self.live);
                for (job, _) in &due {
                    live.make_ready(job.id, None);
                }
                drop(live);
                self.ready.notify_waiters();
                Err(e)
            }
        }
    }
}
