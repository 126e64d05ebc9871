//! Completions, group-committed: each is queued, and whoever takes the write lock
//! next stores every queued completion in one transaction and answers each of them.

use rotor_api::{JobResult, JobState, UNVERSIONED_ANALYSIS};
use std::collections::HashMap;
use tracing::Instrument;

use super::lease::{ReportStatus, cancelled_refusal, check_body_id, parse_job_id, refused};
use super::live::{LeaseHold, LiveJob, Refusal};
use super::state::Effects;
use super::{SchedError, Scheduler, locked, now_ms};
use crate::optimize::Outcome;
use crate::store::{Conn, designs, jobs, studies};
use crate::study_problem;

/// A completion's output as judged before it is stored.
enum Judged {
    /// Not what its stage produces: refused, a failed attempt of the job.
    Malformed(String),
    /// A well-formed intermediate output (its children may become ready).
    Intermediate,
    /// The design's last output, checked against the study: its evaluation, or
    /// why its values fail the design.
    Evaluation(Result<study_problem::Checked, study_problem::EvaluationError>),
}

/// A completion waiting for the write lock.
pub(crate) struct PendingCompletion {
    id: i64,
    result: JobResult,
    /// The output, as stored.
    output: String,
    reply: tokio::sync::oneshot::Sender<Result<ReportStatus, SchedError>>,
}

impl Scheduler {
    /// Stores a job's output; the last job of a design stores the design's evaluation
    /// and calls the optimizer in the same transaction.
    ///
    /// Group commit: the completion is queued, and whoever holds the write lock next
    /// stores every queued completion in one transaction and answers each of them.
    pub async fn complete(&self, path_id: &str, r: &JobResult) -> Result<ReportStatus, SchedError> {
        check_body_id(path_id, &r.job_id)?;
        let id = parse_job_id(path_id)?;
        let output = serde_json::to_string(&r.output)?;
        self.store_results(vec![(id, r.clone(), output)])
            .await
            .pop()
            .unwrap_or_else(|| Err(SchedError::Internal("completion lost".into())))
    }

    /// Stores several jobs' outputs (one request of a worker), each judged on its own
    /// as [`Scheduler::complete`] judges one; the answers are in the same order. They
    /// are queued together, so they share one group commit (with whatever else is
    /// queued); a refused one changes nothing and does not stop the others.
    pub async fn complete_many(
        &self,
        results: Vec<JobResult>,
    ) -> Vec<Result<ReportStatus, SchedError>> {
        let mut answers: Vec<Option<Result<ReportStatus, SchedError>>> = Vec::new();
        let mut queued = Vec::with_capacity(results.len());
        for r in results {
            let parsed = parse_job_id(&r.job_id.0).and_then(|id| {
                let output = serde_json::to_string(&r.output)?;
                Ok((id, output))
            });
            match parsed {
                Ok((id, output)) => {
                    answers.push(None);
                    queued.push((id, r, output));
                }
                Err(e) => answers.push(Some(Err(e))),
            }
        }
        let mut stored = self.store_results(queued).await.into_iter();
        answers
            .into_iter()
            .map(|a| {
                a.or_else(|| stored.next())
                    .unwrap_or_else(|| Err(SchedError::Internal("completion lost".into())))
            })
            .collect()
    }

    /// Queues `items` (job id, result, output as stored) in one go and answers each,
    /// leading a group commit if no one else takes them first.
    async fn store_results(
        &self,
        items: Vec<(i64, JobResult, String)>,
    ) -> Vec<Result<ReportStatus, SchedError>> {
        let lost = || Err(SchedError::Internal("completion lost".into()));
        let mut rxs = Vec::with_capacity(items.len());
        {
            let mut q = locked(&self.completions);
            for (id, result, output) in items {
                let (reply, rx) = tokio::sync::oneshot::channel();
                q.push(PendingCompletion {
                    id,
                    result,
                    output,
                    reply,
                });
                rxs.push(rx);
            }
        }
        if rxs.is_empty() {
            return Vec::new();
        }
        // Queued under one lock, so the leader that takes the first takes them all
        // and answers them before it lets the write lock go: the first answer stands
        // for all of them.
        let mut first = None;
        let w = tokio::select! {
            biased;
            a = &mut rxs[0] => {
                first = Some(a.unwrap_or_else(|_| lost()));
                None
            }
            w = self.write_lock.lock() => Some(w),
        };
        if let Some(_w) = w {
            match rxs[0].try_recv() {
                Ok(a) => first = Some(a),
                Err(tokio::sync::oneshot::error::TryRecvError::Closed) => first = Some(lost()),
                Err(tokio::sync::oneshot::error::TryRecvError::Empty) => {
                    let batch = std::mem::take(&mut *locked(&self.completions));
                    self.complete_batch(batch).await;
                }
            }
        }
        let mut answers = Vec::with_capacity(rxs.len());
        for (k, rx) in rxs.into_iter().enumerate() {
            if k == 0
                && let Some(a) = first.take()
            {
                answers.push(a);
                continue;
            }
            answers.push(rx.await.unwrap_or_else(|_| lost()));
        }
        answers
    }

    /// Stores a batch of completions in one transaction; if the transaction fails,
    /// each one in its own.
    async fn complete_batch(&self, batch: Vec<PendingCompletion>) {
        if batch.len() > 1 {
            match self.complete_together(&batch).await {
                Ok((fx, answers)) => {
                    self.apply(fx);
                    for (p, a) in batch.into_iter().zip(answers) {
                        let _ = p.reply.send(a);
                    }
                    return;
                }
                Err(e) => tracing::warn!(error = %e, n = batch.len(),
                    "a batch of completions failed; storing them one by one"),
            }
        }
        for p in batch {
            let one = std::slice::from_ref(&p);
            let a = match self.complete_together(one).await {
                Ok((fx, mut answers)) => {
                    self.apply(fx);
                    answers.pop().unwrap_or(Ok(ReportStatus::Accepted))
                }
                Err(e) => Err(e),
            };
            let _ = p.reply.send(a);
        }
    }

    /// One transaction for `batch`: the answers, and the effects to apply. A refused
    /// completion changes nothing and does not stop the others; any other error
    /// aborts the transaction.
    async fn complete_together(
        &self,
        batch: &[PendingCompletion],
    ) -> Result<(Effects, Vec<Result<ReportStatus, SchedError>>), SchedError> {
        let mut tx = self.store.write().await?;
        let mut fx = Effects::default();
        let mut stored: HashMap<i64, String> = HashMap::new();
        let mut answers = Vec::with_capacity(batch.len());
        for p in batch {
            match self.complete_one(&mut tx, &mut fx, p, &mut stored).await {
                Ok(s) => answers.push(Ok(s)),
                Err(e @ (SchedError::Internal(_) | SchedError::Store(_))) => return Err(e),
                Err(refusal) => answers.push(Err(refusal)),
            }
        }
        tx.commit().await?;
        Ok((fx, answers))
    }

    /// One completion inside a batch's transaction; `stored` holds the jobs completed
    /// earlier in the batch, with their leases.
    async fn complete_one(
        &self,
        tx: &mut Conn,
        fx: &mut Effects,
        p: &PendingCompletion,
        stored: &mut HashMap<i64, String>,
    ) -> Result<ReportStatus, SchedError> {
        let (id, r) = (p.id, &p.result);
        if let Some(lease) = stored.get(&id) {
            return if *lease == r.lease_id.0 {
                Ok(ReportStatus::AlreadyCompleted)
            } else {
                Err(refused(Refusal::NotLive, id, &r.lease_id))
            };
        }
        let (job, hold) = match self.live_job(id, &r.lease_id, &r.worker_id.0) {
            Ok(j) => j,
            Err(Refusal::NotLive) => {
                let row = self.settled_job(id, &p.result.job_id.0).await?;
                if row.state == JobState::Done
                    && row.lease_id.as_deref() == Some(r.lease_id.0.as_str())
                {
                    return Ok(ReportStatus::AlreadyCompleted);
                }
                if row.state == JobState::Cancelled {
                    return Err(cancelled_refusal(id));
                }
                return Err(refused(Refusal::NotLive, id, &r.lease_id));
            }
            Err(why) => return Err(refused(why, id, &r.lease_id)),
        };
        let pinned = self.pinned_build(fx, &job.study);
        if let Some(build) = pinned.as_deref()
            && build != &*hold.analysis
        {
            // Another build's result is stored for this study (a worker of it took
            // the lease before the first result landed): refuse this one and give
            // the job back, uncounted, to a worker of the study's build.
            locked(&self.live).release(id, &hold.lease_id);
            self.ready.notify_waiters();
            return Err(SchedError::Conflict(format!(
                "job {id}: the results of study {} come from analysis build {build:?}, this worker runs {:?}; result dropped, the job goes back to the queue",
                job.study, hold.analysis
            )));
        }
        let judged = self.judge(tx, fx, &job, &r.output).await?;
        if let Judged::Malformed(why) = &judged {
            let reason = format!("invalid {} output: {why}", job.kind_name());
            let status = self
                .give_up_or_retry(tx, fx, &job, &hold, &reason, true)
                .await?;
            fx.count("invalid_outputs", 1.0);
            let then = match status {
                ReportStatus::Requeued => "counted as a failed attempt; the job is requeued",
                _ => "counted as its last failed attempt; the design failed",
            };
            tracing::warn!(job = id, study = %job.study, reason, "output refused");
            return Err(SchedError::InvalidOutput(format!(
                "job {id}: {reason} ({then})"
            )));
        }
        let now = now_ms();
        let open = jobs::mark_done(
            tx,
            &jobs::Outcome {
                id,
                lease_id: &hold.lease_id,
                worker_id: &hold.worker_id,
                attempts: job.attempts + 1,
                leased_ms: hold.leased_ms,
                now_ms: now,
                analysis: Some(&hold.analysis),
                run_us: r.run_us.and_then(|us| i64::try_from(us).ok()),
            },
            &p.output,
        )
        .await?;
        if !open {
            // An earlier completion of this batch ended its design or study.
            return Err(cancelled_refusal(id));
        }
        stored.insert(id, hold.lease_id.clone());
        fx.done.push(id);
        if pinned.is_none() && &*hold.analysis != UNVERSIONED_ANALYSIS {
            // A build that names itself pins the study; "unversioned" cannot, or
            // no real worker would get the study's jobs again.
            studies::pin(tx, &job.study, &hold.analysis).await?;
            fx.pins.push((job.study.clone(), hold.analysis.clone()));
        }
        let span = tracing::info_span!("job", job = job.id, study = %job.study,
            design = job.design_idx, node = job.node, kind = job.kind_name());
        self.store_output(tx, fx, &job, &hold, judged, now)
            .instrument(span)
            .await?;
        Ok(ReportStatus::Accepted)
    }

    /// Judges `output` once: is it what `job`'s stage produces — a built-in
    /// intermediate stage's output type (`rotor_physics::recipe::check_stage_output`),
    /// or for the design's last job an evaluation of this study (its shape and its
    /// constraints' names) — and, for the last job, the evaluation as checked (its
    /// values may still fail the design when it is stored).
    async fn judge(
        &self,
        tx: &mut Conn,
        fx: &mut Effects,
        job: &LiveJob,
        output: &serde_json::Value,
    ) -> Result<Judged, SchedError> {
        if !job.is_last {
            return Ok(
                match rotor_physics::recipe::check_stage_output(job.stage, output) {
                    Ok(()) => Judged::Intermediate,
                    Err(why) => Judged::Malformed(why),
                },
            );
        }
        let Some(st) = self.take_study(tx, fx, &job.study).await? else {
            return Err(SchedError::Internal("job without study".into()));
        };
        let checked = st
            .history
            .get(job.design_idx as usize)
            .map(|e| study_problem::check_evaluation(&st.spec, &e.variables, output));
        fx.studies.insert(st.id.clone(), st);
        match checked {
            None => Err(SchedError::Internal("job without design".into())),
            Some(Err(e)) if e.is_malformed() => Ok(Judged::Malformed(e.to_string())),
            Some(c) => Ok(Judged::Evaluation(c)),
        }
    }

    /// Stores an accepted output's consequences: for the design's last job, its
    /// evaluation and the optimizer's next step; else the children it makes ready.
    async fn store_output(
        &self,
        tx: &mut Conn,
        fx: &mut Effects,
        job: &LiveJob,
        hold: &LeaseHold,
        judged: Judged,
        now: i64,
    ) -> Result<(), SchedError> {
        let seconds = (now - hold.leased_ms).max(0) as f64 / 1000.0;
        fx.count("analysis_seconds", seconds);
        fx.count("jobs_completed", 1.0);
        let Judged::Evaluation(checked) = judged else {
            // From the database, which sees every completion of this batch so far.
            let ready = jobs::release_children(tx, &job.study, job.design_idx).await?;
            fx.ready.extend(ready.into_iter().map(|id| (id, None)));
            return Ok(());
        };
        let Some(mut st) = self.take_study(tx, fx, &job.study).await? else {
            return Err(SchedError::Internal("job without study".into()));
        };
        let idx = job.design_idx;
        let r = async {
            match checked {
                Ok(checked) => {
                    let constraints = serde_json::to_string(&checked.constraints)?;
                    let evaluation = serde_json::to_string(&checked.evaluation)?;
                    let needs_restoration =
                        study_problem::needs_restoration(&st.spec, &checked.evaluation);
                    let terms = study_problem::objective_terms(&st.spec, &checked.evaluation);
                    let terms_json = if terms.is_empty() {
                        None
                    } else {
                        Some(serde_json::to_string(&terms)?)
                    };
                    let stored = designs::EvaluatedDesign {
                        evaluation: &evaluation,
                        constraints: &constraints,
                        feasible: checked.feasible,
                        objective: checked.evaluation.objective,
                        restoration_objective: checked.evaluation.restoration_objective,
                        needs_restoration,
                        objective_terms: terms_json.as_deref(),
                    };
                    if designs::set_evaluated(tx, &job.study, idx, &stored, now).await?
                        && let Some(e) = st.history.get_mut(idx as usize)
                    {
                        // As `stored_outcome` reads it back after a restart.
                        e.outcome = Outcome::Ok {
                            objective: checked.evaluation.objective,
                            constraints: serde_json::from_str(&constraints)?,
                            restoration_objective: checked.evaluation.restoration_objective,
                            needs_restoration,
                            objective_terms: match &terms_json {
                                Some(t) => serde_json::from_str(t)?,
                                None => Vec::new(),
                            },
                        };
                    }
                    tracing::info!(
                        objective = checked.evaluation.objective,
                        feasible = checked.feasible,
                        "design evaluated"
                    );
                    self.advance_state(tx, fx, &mut st).await?;
                    Ok::<Option<String>, SchedError>(None)
                }
                Err(e) => Ok(Some(format!("{} job {}: {e}", job.kind_name(), job.id))),
            }
        }
        .await;
        fx.studies.insert(st.id.clone(), st);
        if let Some(reason) = r? {
            self.fail_design(tx, fx, &job.study, idx, &reason).await?;
        }
        Ok(())
    }
}
