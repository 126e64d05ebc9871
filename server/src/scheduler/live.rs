//! The dispatch state in memory: every unfinished job of the running studies, which
//! of them are ready, and the leases held by workers.
//!
//! Leases are deliberately not durable: a coordinator restart voids every lease
//! anyway (the worker's result would be refused), so writing them to SQLite would buy
//! nothing. What is durable is what a lease ends in: a job done with its output, an
//! attempt counted after an expiry or a failure, a job failed for good. At start the
//! state is rebuilt from the database ([`Live::load`]): every `waiting` or `ready`
//! job of a running study.
//!
//! A lease takes this state's mutex only, never the database, so leasing does not
//! queue behind writers.

use rotor_api::{Design, JobKind, JobState, Stage};
use std::collections::{BTreeSet, HashMap, VecDeque};
use std::sync::Arc;

/// A worker's hold on a job.
#[derive(Debug, Clone)]
pub(crate) struct LeaseHold {
    pub lease_id: String,
    pub worker_id: String,
    /// The worker's analysis build.
    pub analysis: Arc<str>,
    pub leased_ms: i64,
    pub expires_ms: i64,
}

/// Where an unfinished job stands.
#[derive(Debug, Clone)]
pub(crate) enum LiveState {
    /// Some parent is not done.
    Waiting,
    /// In its study's queue.
    Ready,
    /// Held by a worker.
    Leased(LeaseHold),
    /// Its lease expired; the expiry is being recorded (no longer leasable, and the
    /// old lease is refused).
    Expiring,
}

/// One unfinished job.
#[derive(Debug, Clone)]
pub(crate) struct LiveJob {
    pub id: i64,
    pub study: Arc<str>,
    pub design_idx: i64,
    pub node: i64,
    pub kind: JobKind,
    pub stage: Stage,
    /// The flight condition whose one-condition study the job runs on
    /// (`StageNode::condition`); `None` for a `[flight]` study and `combine`.
    pub condition: Option<u32>,
    /// Node positions of the parents.
    pub parents: Vec<i64>,
    pub is_last: bool,
    /// Attempts that ended without a result (durable); the current lease, if any, is
    /// attempt `attempts + 1`.
    pub attempts: i64,
    pub state: LiveState,
}

impl LiveJob {
    /// The stored name of the job's kind.
    pub fn kind_name(&self) -> &'static str {
        self.kind.as_str()
    }
}

/// A design with unfinished jobs.
#[derive(Debug, Clone)]
pub(crate) struct LiveDesign {
    /// Its wire form, as every job's input carries it.
    pub design: Design,
    /// Job id of each node.
    pub jobs: Vec<i64>,
}

/// What a lease hands out: the job and its design.
#[derive(Debug, Clone)]
pub(crate) struct Taken {
    pub job: LiveJob,
    pub design: Design,
}

/// Why a lease was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Refusal {
    /// The job is not unfinished any more (done, failed, cancelled) or never was.
    NotLive,
    /// The lease is not the job's current one.
    NotCurrent,
    /// Another worker holds it.
    Foreign,
    /// It expired.
    Expired,
}

/// The dispatch state.
#[derive(Debug, Default)]
pub(crate) struct Live {
    jobs: HashMap<i64, LiveJob>,
    designs: HashMap<(Arc<str>, i64), LiveDesign>,
    /// Ready job ids of each study, oldest first.
    ready: HashMap<Arc<str>, BTreeSet<i64>>,
    /// Round-robin order of the studies with live jobs: the front leases next.
    turns: VecDeque<Arc<str>>,
    /// The analysis build each study is pinned to: the build of its first stored
    /// result from a versioned worker (stored in `studies.analysis`, read back
    /// after a restart). Its jobs then go to that build only, so a study's
    /// evaluations never mix builds of the analysis; before any result, a lease
    /// that vanishes binds nothing, and an unversioned result pins nothing.
    pins: HashMap<Arc<str>, Arc<str>>,
}

/// The distinct (study, design, condition) of `jobs`, `combine` jobs left out,
/// counted up to `cap` (the count stops there: a design is added in time
/// independent of how many are queued).
pub fn units<'a>(jobs: impl IntoIterator<Item = &'a LiveJob>, cap: usize) -> usize {
    let mut seen = std::collections::HashSet::new();
    for j in jobs {
        if seen.len() >= cap {
            break;
        }
        if j.stage != Stage::Combine {
            seen.insert((j.study.clone(), j.design_idx, j.condition));
        }
    }
    seen.len()
}

impl Live {
    /// The flight conditions of unfinished designs with work left, over every
    /// study, counted up to `cap`: a condition counts once however many of its
    /// jobs are left, a `combine` not at all.
    pub fn units_in_flight(&self, cap: usize) -> usize {
        units(self.jobs.values(), cap)
    }

    /// Adds a design and its unfinished jobs (`jobs` by node; done nodes absent).
    pub fn add_design(&mut self, design: LiveDesign, jobs: Vec<LiveJob>) {
        let Some(first) = jobs.first() else {
            return;
        };
        let study = first.study.clone();
        let idx = first.design_idx;
        if !self.ready.contains_key(&study) {
            self.ready.insert(study.clone(), BTreeSet::new());
            self.turns.push_back(study.clone());
        }
        for j in jobs {
            if matches!(j.state, LiveState::Ready)
                && let Some(q) = self.ready.get_mut(&study)
            {
                q.insert(j.id);
            }
            self.jobs.insert(j.id, j);
        }
        self.designs.insert((study, idx), design);
    }

    /// Pins `study` to the analysis build `analysis` unless it is pinned already
    /// (the first stored result, or recovery).
    pub fn pin(&mut self, study: Arc<str>, analysis: Arc<str>) {
        self.pins.entry(study).or_insert(analysis);
    }

    /// Clears `study`'s pin.
    pub fn unpin(&mut self, study: &str) {
        self.pins.remove(study);
    }

    /// The analysis build `study` is pinned to, if a result of it is stored.
    pub fn pin_of(&self, study: &str) -> Option<&str> {
        self.pins.get(study).map(|a| &**a)
    }

    /// Leases the oldest ready job of one of `kinds` (empty: any) from the study
    /// whose turn it is, among the studies not pinned to another analysis build
    /// than the hold's.
    pub fn take(&mut self, kinds: &[JobKind], hold: LeaseHold) -> Option<Taken> {
        let accepts = |k: JobKind| kinds.is_empty() || kinds.contains(&k);
        let mut found = None;
        for (pos, study) in self.turns.iter().enumerate() {
            let Some(q) = self.ready.get(study) else {
                continue;
            };
            if self.pins.get(study).is_some_and(|a| *a != hold.analysis) {
                continue;
            }
            if let Some(&id) = q
                .iter()
                .find(|id| self.jobs.get(id).is_some_and(|j| accepts(j.kind)))
            {
                found = Some((pos, id));
                break;
            }
        }
        let (pos, id) = found?;
        if let Some(study) = self.turns.remove(pos) {
            self.turns.push_back(study);
        }
        let job = self.jobs.get_mut(&id)?;
        if let Some(q) = self.ready.get_mut(&job.study) {
            q.remove(&id);
        }
        job.state = LiveState::Leased(hold);
        let job = job.clone();
        let design = self
            .designs
            .get(&(job.study.clone(), job.design_idx))?
            .design
            .clone();
        Some(Taken { job, design })
    }

    /// The job `id`, if unfinished.
    #[cfg(test)]
    pub fn get(&self, id: i64) -> Option<&LiveJob> {
        self.jobs.get(&id)
    }

    /// Checks that `lease_id` held by `worker_id` is job `id`'s live lease at `now`.
    pub fn check(
        &self,
        id: i64,
        lease_id: &str,
        worker_id: &str,
        now: i64,
    ) -> Result<&LiveJob, Refusal> {
        let job = self.jobs.get(&id).ok_or(Refusal::NotLive)?;
        let LiveState::Leased(h) = &job.state else {
            return Err(Refusal::NotCurrent);
        };
        if h.lease_id != lease_id {
            return Err(Refusal::NotCurrent);
        }
        if h.worker_id != worker_id {
            return Err(Refusal::Foreign);
        }
        if h.expires_ms <= now {
            return Err(Refusal::Expired);
        }
        Ok(job)
    }

    /// Extends a live lease to `expires_ms`.
    pub fn extend(
        &mut self,
        id: i64,
        lease_id: &str,
        worker_id: &str,
        now: i64,
        expires_ms: i64,
    ) -> Result<(), Refusal> {
        self.check(id, lease_id, worker_id, now)?;
        if let Some(LiveJob {
            state: LiveState::Leased(h),
            ..
        }) = self.jobs.get_mut(&id)
        {
            h.expires_ms = expires_ms;
        }
        Ok(())
    }

    /// Job `id` is done: it leaves the state (and so does its design with its last
    /// job).
    pub fn mark_done(&mut self, id: i64) {
        let Some(job) = self.jobs.remove(&id) else {
            return;
        };
        if let Some(q) = self.ready.get_mut(&job.study) {
            q.remove(&id);
        }
        let key = (job.study.clone(), job.design_idx);
        if self
            .designs
            .get(&key)
            .is_some_and(|d| d.jobs.iter().all(|j| !self.jobs.contains_key(j)))
        {
            self.designs.remove(&key);
        }
    }

    /// Puts job `id` in its study's queue with `attempts` counted.
    pub fn make_ready(&mut self, id: i64, attempts: Option<i64>) {
        let Some(job) = self.jobs.get_mut(&id) else {
            return;
        };
        job.state = LiveState::Ready;
        if let Some(a) = attempts {
            job.attempts = a;
        }
        let study = job.study.clone();
        if !self.ready.contains_key(&study) {
            self.turns.push_back(study.clone());
        }
        self.ready.entry(study).or_default().insert(id);
    }

    /// Puts job `id` back in its queue if `lease_id` still holds it (a lease that
    /// was never handed out), without counting an attempt.
    pub fn release(&mut self, id: i64, lease_id: &str) {
        let held = self
            .jobs
            .get(&id)
            .is_some_and(|j| matches!(&j.state, LiveState::Leased(h) if h.lease_id == lease_id));
        if held {
            self.make_ready(id, None);
        }
    }

    /// Removes every job of one design.
    pub fn drop_design(&mut self, study: &str, idx: i64) {
        let key: (Arc<str>, i64) = (Arc::from(study), idx);
        if let Some(d) = self.designs.remove(&key) {
            for id in d.jobs {
                self.jobs.remove(&id);
                if let Some(q) = self.ready.get_mut(study) {
                    q.remove(&id);
                }
            }
        }
    }

    /// Removes every job of a study.
    pub fn drop_study(&mut self, study: &str) {
        self.jobs.retain(|_, j| &*j.study != study);
        self.designs.retain(|(s, _), _| &**s != study);
        self.ready.remove(study);
        self.turns.retain(|s| &**s != study);
    }

    /// Marks every lease due at `now` as expiring and returns those jobs.
    pub fn expire_due(&mut self, now: i64) -> Vec<(LiveJob, LeaseHold)> {
        let mut due: Vec<(LiveJob, LeaseHold)> = Vec::new();
        for j in self.jobs.values_mut() {
            if let LiveState::Leased(h) = &j.state
                && h.expires_ms <= now
            {
                let h = h.clone();
                j.state = LiveState::Expiring;
                due.push((j.clone(), h));
            }
        }
        due.sort_by_key(|(j, _)| j.id);
        due
    }

    /// Number of leased jobs, per study.
    pub fn leased_by_study(&self) -> HashMap<Arc<str>, i64> {
        let mut m: HashMap<Arc<str>, i64> = HashMap::new();
        for j in self.jobs.values() {
            if matches!(j.state, LiveState::Leased(_)) {
                *m.entry(j.study.clone()).or_default() += 1;
            }
        }
        m
    }

    /// The state name and attempt count to show for job `id`, if it is leased or
    /// expiring (the database says `ready` for it).
    pub fn shown(&self, id: i64) -> Option<(JobState, i64)> {
        self.jobs.get(&id).and_then(|j| match j.state {
            LiveState::Leased(_) | LiveState::Expiring => Some((JobState::Leased, j.attempts + 1)),
            _ => None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rotor_api::DesignPhase;

    fn design(study: &str) -> Design {
        Design {
            study_id: study.to_string().into(),
            index: 0,
            variables: Default::default(),
            parameters: Default::default(),
            phase: DesignPhase::Baseline,
            iteration: None,
        }
    }

    fn job(id: i64, study: &Arc<str>, node: i64, parents: Vec<i64>, ready: bool) -> LiveJob {
        LiveJob {
            id,
            study: study.clone(),
            design_idx: 0,
            node,
            kind: if parents.is_empty() {
                JobKind::Trim
            } else {
                JobKind::Perturb
            },
            stage: Stage::Trim,
            condition: None,
            parents,
            is_last: false,
            attempts: 0,
            state: if ready {
                LiveState::Ready
            } else {
                LiveState::Waiting
            },
        }
    }

    #[test]
    fn units_count_each_condition_of_a_design_once_and_stop_at_the_cap() {
        let s: Arc<str> = Arc::from("s");
        let at = |id, design_idx, condition, stage| LiveJob {
            design_idx,
            condition,
            stage,
            ..job(id, &s, id, vec![], true)
        };
        let jobs = [
            // Design 0: condition 0 with three jobs left, condition 1 with one.
            at(1, 0, Some(0), Stage::Trim),
            at(2, 0, Some(0), Stage::Perturb { index: 0 }),
            at(3, 0, Some(0), Stage::Assemble),
            at(4, 0, Some(1), Stage::Condition),
            at(5, 0, None, Stage::Combine),
            // Design 1: only its combine left.
            at(6, 1, None, Stage::Combine),
            // Design 2: a one-condition design.
            at(7, 2, None, Stage::Trim),
        ];
        assert_eq!(units(&jobs, usize::MAX), 3);
        assert_eq!(units(&jobs, 2), 2);
        assert_eq!(units(&jobs, 0), 0);
    }

    fn hold(lease: &str, expires_ms: i64) -> LeaseHold {
        LeaseHold {
            lease_id: lease.into(),
            analysis: "test-build".into(),
            worker_id: "w".into(),
            leased_ms: 0,
            expires_ms,
        }
    }

    fn add(live: &mut Live, study: &str, first_id: i64) {
        let s: Arc<str> = Arc::from(study);
        let jobs = vec![
            job(first_id, &s, 0, vec![], true),
            job(first_id + 1, &s, 1, vec![0], false),
            job(first_id + 2, &s, 2, vec![0], false),
            job(first_id + 3, &s, 3, vec![0, 1, 2], false),
        ];
        live.add_design(
            LiveDesign {
                design: design(study),
                jobs: jobs.iter().map(|j| j.id).collect(),
            },
            jobs,
        );
    }

    #[test]
    fn studies_take_turns_and_kinds_filter() {
        let mut live = Live::default();
        add(&mut live, "a", 1);
        add(&mut live, "b", 10);
        assert!(live.take(&[JobKind::Assemble], hold("x", 9)).is_none());
        assert_eq!(live.take(&[], hold("l1", 9)).unwrap().job.id, 1);
        assert_eq!(live.take(&[], hold("l2", 9)).unwrap().job.id, 10);
        assert!(live.take(&[], hold("l3", 9)).is_none(), "the rest wait");
        assert_eq!(live.leased_by_study().values().sum::<i64>(), 2);
    }

    #[test]
    fn a_pinned_study_leases_to_its_build_only() {
        let mut live = Live::default();
        add(&mut live, "a", 1);
        add(&mut live, "b", 10);
        live.pin("b".into(), "old-build".into());
        let other = |lease: &str| LeaseHold {
            analysis: "other-build".into(),
            ..hold(lease, 9)
        };
        // "b" is pinned to another build; "a" is free and takes this one.
        assert_eq!(live.take(&[], other("l1")).unwrap().job.id, 1);
        assert_eq!(live.pin_of("a"), None, "a lease alone pins nothing");
        live.mark_done(1);
        live.pin("a".into(), "other-build".into());
        live.pin("a".into(), "late-build".into());
        assert_eq!(live.pin_of("a"), Some("other-build"), "the first pin stays");
        live.make_ready(2, None);
        assert!(
            live.take(&[], hold("l2", 9)).is_none(),
            "a: other-build, b: old-build"
        );
        assert_eq!(live.take(&[], other("l3")).unwrap().job.id, 2);
    }

    #[test]
    fn a_design_leaves_with_its_last_job() {
        let mut live = Live::default();
        add(&mut live, "a", 1);
        live.take(&[], hold("l", 9)).unwrap();
        live.mark_done(1);
        for id in [2, 3] {
            live.make_ready(id, None);
        }
        assert_eq!(live.take(&[], hold("m", 9)).unwrap().job.id, 2);
        for id in [2, 3, 4] {
            live.mark_done(id);
        }
        assert!(live.designs.is_empty());
        assert!(live.take(&[], hold("n", 9)).is_none());
    }

    #[test]
    fn a_lease_is_checked_for_owner_currency_and_expiry() {
        let mut live = Live::default();
        add(&mut live, "a", 1);
        live.take(&[], hold("l", 100)).unwrap();
        assert!(live.check(1, "l", "w", 50).is_ok());
        assert_eq!(
            live.check(1, "m", "w", 50).unwrap_err(),
            Refusal::NotCurrent
        );
        assert_eq!(live.check(1, "l", "v", 50).unwrap_err(), Refusal::Foreign);
        assert_eq!(live.check(1, "l", "w", 100).unwrap_err(), Refusal::Expired);
        assert_eq!(live.check(7, "l", "w", 50).unwrap_err(), Refusal::NotLive);
        live.extend(1, "l", "w", 50, 200).unwrap();
        assert!(live.expire_due(150).is_empty());
        assert_eq!(live.expire_due(200).len(), 1);
        assert_eq!(live.check(1, "l", "w", 0).unwrap_err(), Refusal::NotCurrent);
        live.make_ready(1, Some(1));
        assert_eq!(live.take(&[], hold("n", 300)).unwrap().job.attempts, 1);
        live.release(1, "other");
        assert!(live.take(&[], hold("o", 300)).is_none(), "still held by n");
        live.release(1, "n");
        let again = live.take(&[], hold("o", 300)).unwrap().job;
        assert_eq!((again.id, again.attempts), (1, 1), "no attempt counted");
    }

    #[test]
    fn dropping_a_study_removes_its_jobs_and_turn() {
        let mut live = Live::default();
        add(&mut live, "a", 1);
        add(&mut live, "b", 10);
        live.drop_study("a");
        assert_eq!(live.take(&[], hold("l", 9)).unwrap().job.id, 10);
        assert!(live.take(&[], hold("l", 9)).is_none());
        live.drop_design("b", 0);
        assert!(live.get(11).is_none());
    }
}
