//! The optimizer loop. The optimizer is called once at the study's creation (empty
//! history) and then once for each design k, as soon as designs 0..=k are all settled
//! (evaluated or failed), with designs after k passed as pending even if some of them
//! are already evaluated. So every call sees a history that depends only on the spec
//! (not on worker count, arrival order or restarts), and the designs it proposes are
//! stored in the same transaction as the evaluation that triggered the call. A sweep
//! study (`[sweep]`) calls [`crate::sweep::step`] in the optimizer's place, under
//! the same rules: all its designs at creation, then waits, then the end.

use rotor_api::{Design, DesignPhase, JobState, StudyPhase, StudySpec, StudyState, job_graph_as};
use serde_json::json;
use std::collections::BTreeMap;
use std::sync::Arc;

use super::live::{LiveDesign, LiveJob, LiveState};
use super::state::{Effects, OpenStudy};
use super::{SchedError, Scheduler, granularity, locked, now_ms};
use crate::optimize::{self, Evaluated, Outcome, Proposal};
use crate::store::{Conn, designs, jobs, steps, studies};
use crate::{study_problem, sweep};

impl Scheduler {
    /// Calls the optimizer for every newly settled prefix of the study's designs.
    pub(crate) async fn advance(
        &self,
        c: &mut Conn,
        fx: &mut Effects,
        study_id: &str,
    ) -> Result<(), SchedError> {
        let Some(mut st) = self.take_study(c, fx, study_id).await? else {
            return Ok(());
        };
        let r = self.advance_state(c, fx, &mut st).await;
        fx.studies.insert(st.id.clone(), st);
        r
    }

    /// [`Self::advance`] on a study already taken; records the progress once.
    pub(crate) async fn advance_state(
        &self,
        c: &mut Conn,
        fx: &mut Effects,
        st: &mut OpenStudy,
    ) -> Result<(), SchedError> {
        let mut stepped = false;
        loop {
            let k = st.settled_through + 1;
            if st.state != StudyState::Running || !st.settled(k) {
                break;
            }
            self.run_step(c, fx, st, k).await?;
            stepped = true;
        }
        if stepped {
            studies::set_progress(
                c,
                &st.id,
                st.settled_through,
                st.step_count,
                st.phase,
                now_ms(),
            )
            .await?;
        }
        Ok(())
    }

    /// One optimizer call with designs 0..=through settled; stores its proposal and
    /// updates `st` to match the database (the caller records the progress columns).
    pub(crate) async fn run_step(
        &self,
        c: &mut Conn,
        fx: &mut Effects,
        st: &mut OpenStudy,
        through: i64,
    ) -> Result<(), SchedError> {
        // Designs after `through` are shown as pending even if already evaluated, so
        // the call sees a history that depends only on the spec.
        let mut hidden = Vec::new();
        for e in st.history.iter_mut().skip((through + 1) as usize) {
            if !matches!(e.outcome, Outcome::Pending) {
                hidden.push((
                    e.index as usize,
                    std::mem::replace(&mut e.outcome, Outcome::Pending),
                ));
            }
        }
        let span = tracing::info_span!("optimizer_step", study = %st.id, through);
        let started = std::time::Instant::now();
        // Inline, not `block_in_place`: a step takes microseconds to a few
        // milliseconds, and handing the runtime's core to another thread for it cost
        // more than it saved.
        let (result, parameters) = span.in_scope(|| match &st.spec.sweep {
            Some(_) => match sweep::step(&st.spec, &st.problem, &st.history) {
                Ok(s) => (Ok(s.proposal), s.parameters),
                Err(e) => (Err(e), Vec::new()),
            },
            None => (optimize::step(&st.problem, &st.history), Vec::new()),
        });
        for (i, o) in hidden {
            st.history[i].outcome = o;
        }
        fx.count("optimizer_seconds", started.elapsed().as_secs_f64());
        fx.count("optimizer_steps", 1.0);
        let seq = st.step_count;
        let now = now_ms();
        let mut phase = st.phase;
        let mut ended = None;
        match result {
            Ok(Proposal::Designs { designs: proposed }) => {
                let first = st.history.len() as i64;
                let mut indices = Vec::new();
                let none = BTreeMap::new();
                for (i, p) in proposed.iter().enumerate() {
                    let idx = first + i as i64;
                    let params = parameters.get(i).unwrap_or(&none);
                    self.add_design(c, fx, st, idx, seq, p, params).await?;
                    indices.push(idx);
                    phase = if st.spec.is_sweep() {
                        StudyPhase::Sweep
                    } else {
                        study_problem::study_phase(p.origin.phase)
                    };
                }
                let record = json!({"kind": "designs", "designs": indices});
                steps::insert(c, &st.id, seq, through, "designs", &record.to_string(), now).await?;
                tracing::info!(study = %st.id, through, designs = ?indices, "optimizer proposed");
            }
            Ok(Proposal::Wait { waiting_for }) => {
                let record = json!({"kind": "wait", "waiting_for": waiting_for});
                steps::insert(c, &st.id, seq, through, "wait", &record.to_string(), now).await?;
                let pending = st.history.iter().any(|d| d.index as i64 > through);
                if !pending {
                    let msg = "the optimizer waits for designs that are not pending";
                    self.end_study(c, fx, &st.id, StudyState::Failed, None, Some(msg), None)
                        .await?;
                    ended = Some(StudyState::Failed);
                }
            }
            Ok(Proposal::Finished { reason, best }) => {
                let record = json!({"kind": "finished", "reason": reason, "best": best});
                steps::insert(
                    c,
                    &st.id,
                    seq,
                    through,
                    "finished",
                    &record.to_string(),
                    now,
                )
                .await?;
                let reason = serde_json::to_value(reason)?;
                let best = best.map(|b| serde_json::to_string(&b)).transpose()?;
                self.end_study(
                    c,
                    fx,
                    &st.id,
                    StudyState::Finished,
                    reason.as_str(),
                    None,
                    best.as_deref(),
                )
                .await?;
                ended = Some(StudyState::Finished);
                tracing::info!(study = %st.id, ?reason, "study finished");
            }
            Err(e) => {
                let msg = format!("optimizer: {e}");
                let record = json!({"kind": "error", "error": msg});
                steps::insert(c, &st.id, seq, through, "error", &record.to_string(), now).await?;
                self.end_study(c, fx, &st.id, StudyState::Failed, None, Some(&msg), None)
                    .await?;
                ended = Some(StudyState::Failed);
                tracing::warn!(study = %st.id, error = %msg, "study failed");
            }
        }
        if let Some(state) = ended {
            phase = StudyPhase::Done;
            st.state = state;
        }
        st.settled_through = through;
        st.step_count = seq + 1;
        st.phase = phase;
        Ok(())
    }

    /// Ends a study and cancels its remaining work.
    #[allow(clippy::too_many_arguments)]
    async fn end_study(
        &self,
        c: &mut Conn,
        fx: &mut Effects,
        id: &str,
        state: StudyState,
        reason: Option<&str>,
        error: Option<&str>,
        best: Option<&str>,
    ) -> Result<(), SchedError> {
        let now = now_ms();
        jobs::cancel_study(c, id).await?;
        designs::cancel_pending(c, id, now).await?;
        studies::finish(c, id, state, reason, error, best, now).await?;
        fx.drop_studies.push(id.to_string());
        Ok(())
    }

    /// The granularity of a design of `spec` added now: the conditions with work
    /// left counted with those of the designs added earlier in the same
    /// transaction (`fx`).
    fn granularity_of_new(&self, spec: &StudySpec, fx: &Effects) -> rotor_api::Granularity {
        let policy = self.config.granularity;
        if policy != granularity::GranularityPolicy::Auto {
            return granularity::choose(policy, spec, 0, None);
        }
        let slots = locked(&self.fleet).slots(std::time::Instant::now());
        // Counted only as far as the slots: beyond them the answer is the same.
        let cap = match slots {
            Some(n) if n <= granularity::STAGED_SLOTS_MAX => n.max(1) as usize,
            _ => 0,
        };
        let pending = super::live::units(fx.new_designs.iter().flat_map(|(_, jobs)| jobs), cap);
        let in_flight = pending + locked(&self.live).units_in_flight(cap - pending);
        granularity::choose(policy, spec, in_flight, slots)
    }

    /// Inserts design `idx` (with a sweep design's study-file `parameters`) and its
    /// job graph (roots ready).
    #[allow(clippy::too_many_arguments)]
    async fn add_design(
        &self,
        c: &mut Conn,
        fx: &mut Effects,
        st: &mut OpenStudy,
        idx: i64,
        seq: i64,
        p: &optimize::ProposedDesign,
        parameters: &BTreeMap<String, f64>,
    ) -> Result<(), SchedError> {
        let spec = st.spec.clone();
        let phase = study_problem::design_phase(idx as u32, &p.origin, &spec);
        let variables = serde_json::to_string(&p.variables)?;
        let origin = serde_json::to_string(&p.origin)?;
        let params_json = (!parameters.is_empty())
            .then(|| serde_json::to_string(parameters))
            .transpose()?;
        designs::insert(
            c,
            &st.id,
            &designs::NewDesign {
                idx,
                variables: &variables,
                origin: &origin,
                phase,
                step_seq: seq,
                report: &serde_json::to_string(&p.report)?,
                parameters: params_json.as_deref(),
            },
            now_ms(),
        )
        .await?;
        // Parsed back, as a restart would read them.
        let values: Vec<f64> = serde_json::from_str(&variables)?;
        let params = parse_parameters(params_json.as_deref())?;
        let design = wire_parts(&spec, &st.id, idx, &values, &params, phase, seq)?;
        let study: Arc<str> = Arc::from(st.id.as_str());
        let graph = job_graph_as(&spec, self.granularity_of_new(&spec, fx));
        let last = graph.len().saturating_sub(1);
        let mut live_jobs = Vec::with_capacity(graph.len());
        for (n, node) in graph.iter().enumerate() {
            let kind = node.stage.kind();
            let ready = node.parents.is_empty();
            let id = jobs::insert(
                c,
                &st.id,
                &jobs::NewJob {
                    design_idx: idx,
                    node: n as i64,
                    kind,
                    stage: &serde_json::to_string(&node.stage)?,
                    parents: &serde_json::to_string(&node.parents)?,
                    is_last: n == last,
                    state: if ready {
                        JobState::Ready
                    } else {
                        JobState::Waiting
                    },
                },
            )
            .await?;
            live_jobs.push(LiveJob {
                id,
                study: study.clone(),
                design_idx: idx,
                node: n as i64,
                kind,
                stage: node.stage,
                condition: node.condition,
                parents: node.parents.iter().map(|&p| p as i64).collect(),
                is_last: n == last,
                attempts: 0,
                state: if ready {
                    LiveState::Ready
                } else {
                    LiveState::Waiting
                },
            });
        }
        fx.new_designs.push((
            LiveDesign {
                design,
                jobs: live_jobs.iter().map(|j| j.id).collect(),
            },
            live_jobs,
        ));
        st.history.push(Evaluated {
            index: idx as u32,
            variables: values,
            origin: serde_json::from_str(&origin)?,
            outcome: Outcome::Pending,
        });
        Ok(())
    }

    /// Records design `idx` as failed with `reason`, cancels its other jobs and lets
    /// the optimizer go on (a failed design is infeasible to it).
    pub(crate) async fn fail_design(
        &self,
        c: &mut Conn,
        fx: &mut Effects,
        study_id: &str,
        idx: i64,
        reason: &str,
    ) -> Result<(), SchedError> {
        jobs::cancel_design(c, study_id, idx).await?;
        fx.drop_designs.push((study_id.to_string(), idx));
        if designs::set_failed(c, study_id, idx, reason, now_ms()).await? {
            tracing::warn!(study = %study_id, design = idx, reason, "design failed");
            if let Some(mut st) = self.take_study(c, fx, study_id).await? {
                if let Some(e) = st.history.get_mut(idx as usize) {
                    e.outcome = Outcome::Failed {
                        reason: reason.to_string(),
                    };
                }
                let r = self.advance_state(c, fx, &mut st).await;
                fx.studies.insert(st.id.clone(), st);
                r?;
            }
        }
        Ok(())
    }
}

/// A stored design's study-file parameters (NULL: none).
pub(crate) fn parse_parameters(stored: Option<&str>) -> Result<BTreeMap<String, f64>, SchedError> {
    Ok(stored
        .map(serde_json::from_str)
        .transpose()?
        .unwrap_or_default())
}

/// The wire form of design `idx` of a study.
pub(crate) fn wire_parts(
    spec: &StudySpec,
    study_id: &str,
    idx: i64,
    values: &[f64],
    parameters: &BTreeMap<String, f64>,
    phase: DesignPhase,
    step_seq: i64,
) -> Result<Design, SchedError> {
    let iteration = matches!(phase, DesignPhase::Optimization | DesignPhase::Restoration)
        .then_some(step_seq as u32);
    Ok(Design {
        study_id: study_id.to_string().into(),
        index: idx as u32,
        variables: spec
            .design_variables
            .iter()
            .zip(values)
            .map(|(v, x)| (v.name.clone(), *x))
            .collect(),
        parameters: parameters.clone(),
        phase,
        iteration,
    })
}

/// The wire form of a stored design.
pub fn wire_design(spec: &StudySpec, d: &designs::DesignRow) -> Result<Design, SchedError> {
    let values: Vec<f64> = serde_json::from_str(&d.variables)?;
    let params = parse_parameters(d.parameters.as_deref())?;
    wire_parts(
        spec,
        &d.study_id,
        d.idx,
        &values,
        &params,
        d.phase,
        d.step_seq,
    )
}
