//! The scheduler: the job graph of each design, leases and their expiry, retries,
//! the study state machine and the optimizer loop.
//!
//! Durable: studies, designs, evaluations, optimizer steps, and each job's outcome
//! (done with its output, attempts counted, failed, cancelled) — every such change
//! one `BEGIN IMMEDIATE` transaction, taken under the scheduler's write lock so that
//! the in-memory state changes in the same order as the database. In memory only:
//! the ready queues and the leases ([`live`]), rebuilt from the database at start
//! (every lease is void after a restart anyway), the optimizer's view of each study
//! (a cache of stored rows), and the counters not yet flushed (at most one reaper
//! period of them is lost if the process is killed).

mod advance;
mod complete;
pub mod granularity;
mod lease;
mod live;
mod state;
#[cfg(test)]
mod sweep_tests;
#[cfg(test)]
mod tests;

use rotor_api::{JobState, StudyId, StudyPhase, StudySpec, StudyState};
use std::collections::{BTreeMap, HashMap};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;
use tokio::sync::Notify;

use crate::store::{self, Store, designs, jobs, studies};
use crate::study_problem;
use live::{Live, LiveDesign, LiveJob, LiveState};
use state::{Effects, OpenStudy};

pub use lease::ReportStatus;

/// Scheduler settings.
#[derive(Debug, Clone)]
pub struct SchedulerConfig {
    /// Lease duration granted to a worker (extended by each heartbeat).
    pub lease_ttl: Duration,
    /// Attempts per job (leases that expired or failed retryably) before it fails.
    pub max_attempts: u32,
    /// Longest long-poll wait of a lease request.
    pub max_lease_wait: Duration,
    /// How a new design's built-in analysis is cut into jobs.
    pub granularity: granularity::GranularityPolicy,
}

impl Default for SchedulerConfig {
    fn default() -> Self {
        Self {
            lease_ttl: Duration::from_secs(30),
            max_attempts: 3,
            max_lease_wait: Duration::from_secs(5),
            granularity: granularity::GranularityPolicy::Auto,
        }
    }
}

/// Why a scheduler operation was refused or failed.
#[derive(Debug, thiserror::Error)]
pub enum SchedError {
    /// No such study, design or job.
    #[error("{0}")]
    NotFound(String),
    /// The lease expired or belongs to another worker or an earlier attempt.
    #[error("{0}")]
    LeaseGone(String),
    /// The state does not allow the request.
    #[error("{0}")]
    Conflict(String),
    /// A job's output does not have its stage's shape (refused, counted as a failed
    /// attempt of the job).
    #[error("{0}")]
    InvalidOutput(String),
    /// The request contradicts itself (e.g. a job id that differs from the path's).
    #[error("{message}")]
    BadRequest { field: String, message: String },
    /// The database failed.
    #[error(transparent)]
    Store(#[from] store::StoreError),
    /// Stored data could not be read back (a bug, not bad input).
    #[error("{0}")]
    Internal(String),
}

impl From<serde_json::Error> for SchedError {
    fn from(e: serde_json::Error) -> Self {
        SchedError::Internal(format!("stored JSON: {e}"))
    }
}

/// The coordinator's scheduler.
pub struct Scheduler {
    pub(crate) store: Store,
    pub(crate) config: SchedulerConfig,
    /// Woken whenever jobs become ready (long-polling lease requests wait on it).
    pub(crate) ready: Notify,
    specs: Mutex<HashMap<String, Arc<StudySpec>>>,
    /// Held by every write transaction from before `BEGIN` until its effects are
    /// applied in memory.
    write_lock: tokio::sync::Mutex<()>,
    /// Ready queues and leases.
    live: Mutex<Live>,
    /// The optimizer's view of running studies (absent: read from the database).
    cache: Mutex<HashMap<String, OpenStudy>>,
    /// Counter increments not yet written to the database.
    unflushed: Mutex<BTreeMap<&'static str, f64>>,
    /// Completions waiting to be stored together.
    completions: Mutex<Vec<complete::PendingCompletion>>,
    /// The workers that asked for jobs lately (for the granularity of new designs).
    fleet: Mutex<granularity::Fleet>,
}

fn locked<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// Milliseconds since the Unix epoch, by this process's clock.
pub fn now_ms() -> i64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_millis() as i64)
        .unwrap_or(0)
}

impl Scheduler {
    /// A scheduler over `store`.
    pub fn new(store: Store, config: SchedulerConfig) -> Arc<Self> {
        Arc::new(Self {
            store,
            config,
            ready: Notify::new(),
            specs: Mutex::new(HashMap::new()),
            write_lock: tokio::sync::Mutex::new(()),
            live: Mutex::new(Live::default()),
            cache: Mutex::new(HashMap::new()),
            unflushed: Mutex::new(BTreeMap::new()),
            completions: Mutex::new(Vec::new()),
            fleet: Mutex::new(granularity::Fleet::default()),
        })
    }

    /// The store.
    pub fn store(&self) -> &Store {
        &self.store
    }

    /// The spec of a stored study, parsed once.
    pub(crate) fn spec_of(&self, study: &studies::StudyRow) -> Result<Arc<StudySpec>, SchedError> {
        let mut cache = locked(&self.specs);
        if let Some(s) = cache.get(&study.id) {
            return Ok(s.clone());
        }
        let spec: StudySpec = serde_json::from_str(&study.spec)?;
        let spec = Arc::new(spec);
        cache.insert(study.id.clone(), spec.clone());
        Ok(spec)
    }

    /// The spec of study `id` (from the cache, else the database).
    pub(crate) async fn spec_by_id(
        &self,
        c: &mut store::Conn,
        id: &str,
    ) -> Result<Arc<StudySpec>, SchedError> {
        if let Some(s) = locked(&self.specs).get(id) {
            return Ok(s.clone());
        }
        let st = studies::get(c, id)
            .await?
            .ok_or_else(|| SchedError::Internal(format!("no study {id}")))?;
        self.spec_of(&st)
    }

    /// Creates a study from a validated spec and proposes its first designs (in the
    /// same transaction).
    pub async fn create_study(&self, spec: StudySpec) -> Result<StudyId, SchedError> {
        Ok(self.create_study_keyed(spec, None).await?.0)
    }

    /// Creates a study, or, when `key` names one created before with the same
    /// spec, returns that one (`false`: not created now). The same key with
    /// another spec is a conflict.
    pub async fn create_study_keyed(
        &self,
        spec: StudySpec,
        key: Option<&str>,
    ) -> Result<(StudyId, bool), SchedError> {
        let id = uuid::Uuid::new_v4().simple().to_string();
        let problem = study_problem::problem(&spec);
        let problem_json = serde_json::to_string(&problem)?;
        let spec_json = serde_json::to_string(&spec)?;
        let now = now_ms();
        let _w = self.write_lock.lock().await;
        let mut tx = self.store.write().await?;
        if let Some(k) = key
            && let Some((existing, stored)) = studies::by_idempotency_key(&mut tx, k).await?
        {
            return if stored == spec_json {
                Ok((StudyId(existing), false))
            } else {
                Err(SchedError::Conflict(format!(
                    "Idempotency-Key {k:?} was used for study {existing} with another body; use a new key for a new study"
                )))
            };
        }
        let mut fx = Effects::default();
        studies::insert(
            &mut tx,
            &id,
            &spec.name,
            &spec_json,
            &problem_json,
            now,
            key,
        )
        .await?;
        let spec = Arc::new(spec);
        locked(&self.specs).insert(id.clone(), spec.clone());
        let mut st = OpenStudy {
            id: id.clone(),
            state: StudyState::Running,
            phase: StudyPhase::StartingSet,
            settled_through: -1,
            step_count: 0,
            spec,
            // Parsed back, as a restart would read it.
            problem: serde_json::from_str(&problem_json)?,
            history: Vec::new(),
        };
        self.run_step(&mut tx, &mut fx, &mut st, -1).await?;
        studies::set_progress(
            &mut tx,
            &id,
            st.settled_through,
            st.step_count,
            st.phase,
            now,
        )
        .await?;
        fx.studies.insert(id.clone(), st);
        tx.commit().await?;
        self.apply(fx);
        tracing::info!(study = %id, "study created");
        Ok((StudyId(id), true))
    }

    /// Cancels a running study: its unfinished jobs and pending designs are cancelled.
    pub async fn cancel(&self, id: &str) -> Result<(), SchedError> {
        let _w = self.write_lock.lock().await;
        let mut tx = self.store.write().await?;
        let Some(st) = studies::get(&mut tx, id).await? else {
            return Err(SchedError::NotFound(format!("no study with id {id:?}")));
        };
        if st.state != StudyState::Running {
            return Err(SchedError::Conflict(format!(
                "study {id} is {} and cannot be cancelled",
                st.state
            )));
        }
        let now = now_ms();
        let mut fx = Effects::default();
        jobs::cancel_study(&mut tx, id).await?;
        designs::cancel_pending(&mut tx, id, now).await?;
        studies::finish(
            &mut tx,
            id,
            StudyState::Cancelled,
            Some("cancelled"),
            None,
            None,
            now,
        )
        .await?;
        fx.drop_studies.push(id.to_string());
        tx.commit().await?;
        self.apply(fx);
        tracing::info!(study = %id, "study cancelled");
        Ok(())
    }

    /// Start-up recovery: the dispatch state is rebuilt from the database (no lease
    /// survives a restart: every job that was leased is ready again, its attempt not
    /// counted, and its worker's result will be refused); then each running study is
    /// advanced as far as its stored designs allow.
    pub async fn recover(&self) -> Result<(), SchedError> {
        let _w = self.write_lock.lock().await;
        let mut tx = self.store.write().await?;
        let mut fx = Effects::default();
        // Databases written before leases moved to memory may hold leased rows.
        let voided = jobs::void_stored_leases(&mut tx).await?;
        if voided > 0 {
            fx.count("lease_expiries", voided as f64);
        }
        let rows = jobs::unfinished_of_running(&mut tx).await?;
        let mut by_design: BTreeMap<(String, i64), ()> = BTreeMap::new();
        for r in &rows {
            by_design.insert((r.study_id.clone(), r.design_idx), ());
        }
        let mut loaded = 0usize;
        for (study, idx) in by_design.into_keys() {
            let spec = self.spec_by_id(&mut tx, &study).await?;
            let Some(d) = designs::get(&mut tx, &study, idx).await? else {
                continue;
            };
            let all = jobs::of_design(&mut tx, &study, idx).await?;
            // Each stored stage parsed once: for the graph's granularity and the jobs.
            let stages = all
                .iter()
                .map(|j| serde_json::from_str::<rotor_api::Stage>(&j.stage))
                .collect::<Result<Vec<_>, _>>()?;
            let cut = rotor_api::Granularity::of_stages(stages.iter().copied());
            let graph = rotor_api::job_graph_as(&spec, cut);
            let study: Arc<str> = Arc::from(study.as_str());
            let mut live_jobs = Vec::new();
            for (j, &stage) in all.iter().zip(&stages) {
                let ps: Vec<i64> = serde_json::from_str(&j.parents)?;
                let state = match j.state {
                    JobState::Ready => LiveState::Ready,
                    JobState::Waiting => LiveState::Waiting,
                    _ => continue,
                };
                live_jobs.push(LiveJob {
                    id: j.id,
                    study: study.clone(),
                    design_idx: idx,
                    node: j.node,
                    kind: j.kind,
                    stage,
                    condition: graph.get(j.node as usize).and_then(|n| n.condition),
                    parents: ps,
                    is_last: j.is_last,
                    attempts: j.attempts.max(0),
                    state,
                });
            }
            loaded += live_jobs.len();
            fx.new_designs.push((
                LiveDesign {
                    design: advance::wire_design(&spec, &d)?,
                    jobs: all.iter().map(|j| j.id).collect(),
                },
                live_jobs,
            ));
        }
        for id in studies::running_ids(&mut tx).await? {
            self.advance(&mut tx, &mut fx, &id).await?;
        }
        let pins = studies::pins(&mut tx).await?;
        tx.commit().await?;
        {
            let mut live = locked(&self.live);
            for (study, analysis) in pins {
                live.pin(study.as_str().into(), analysis.as_str().into());
            }
        }
        self.apply(fx);
        tracing::info!(
            jobs = loaded,
            voided,
            "recovered from the database (leases do not survive a restart)"
        );
        Ok(())
    }

    /// Clears study `id`'s analysis pin (the admin route `POST
    /// /v1/studies/{id}/unpin`): its next result from a versioned worker pins it
    /// again, possibly to another build. The build it was pinned to, if any.
    pub async fn unpin(&self, id: &str) -> Result<Option<String>, SchedError> {
        let _w = self.write_lock.lock().await;
        let mut tx = self.store.write().await?;
        if studies::get(&mut tx, id).await?.is_none() {
            return Err(SchedError::NotFound(format!("no study with id {id:?}")));
        }
        let was = studies::unpin(&mut tx, id).await?;
        tx.commit().await?;
        locked(&self.live).unpin(id);
        // Jobs another build's workers were kept from are theirs to take now.
        self.ready.notify_waiters();
        tracing::warn!(study = %id, was = ?was, "analysis pin cleared");
        Ok(was)
    }

    /// The analysis build study `id` is pinned to (see `live.rs`), if any.
    pub fn analysis_of(&self, id: &str) -> Option<String> {
        locked(&self.live).pin_of(id).map(str::to_string)
    }

    /// The build `study`'s results come from: pinned, or pinned earlier in the
    /// transaction being built (`fx`).
    pub(super) fn pinned_build(&self, fx: &Effects, study: &str) -> Option<Arc<str>> {
        fx.pins
            .iter()
            .find(|(s, _)| &**s == study)
            .map(|(_, a)| a.clone())
            .or_else(|| locked(&self.live).pin_of(study).map(Arc::from))
    }

    /// Runs until the process ends: expires overdue leases, flushes the counters.
    pub async fn reaper(self: Arc<Self>) {
        let period =
            (self.config.lease_ttl / 4).clamp(Duration::from_millis(50), Duration::from_secs(1));
        let mut tick = tokio::time::interval(period);
        loop {
            tick.tick().await;
            if let Err(e) = self.expire_due().await {
                tracing::warn!(error = %e, "lease expiry pass failed");
            }
            if let Err(e) = self.flush_counters().await {
                tracing::warn!(error = %e, "counter flush failed");
            }
        }
    }

    /// Writes the counter increments gathered since the last flush.
    pub async fn flush_counters(&self) -> Result<(), SchedError> {
        let pending: Vec<(&'static str, f64)> = std::mem::take(&mut *locked(&self.unflushed))
            .into_iter()
            .collect();
        if pending.is_empty() {
            return Ok(());
        }
        let r = async {
            let _w = self.write_lock.lock().await;
            let mut tx = self.store.write().await?;
            store::metrics::add_many(&mut tx, &pending).await?;
            tx.commit().await?;
            Ok::<(), SchedError>(())
        }
        .await;
        if r.is_err() {
            let mut u = locked(&self.unflushed);
            for (k, v) in pending {
                *u.entry(k).or_default() += v;
            }
        }
        r
    }

    /// Counter increments not yet in the database (`/metrics` adds them).
    pub fn unflushed_counters(&self) -> Vec<(String, f64)> {
        locked(&self.unflushed)
            .iter()
            .map(|(k, v)| (k.to_string(), *v))
            .collect()
    }

    /// Leased jobs per study (the database shows them as `ready`).
    pub fn leased_counts(&self) -> HashMap<Arc<str>, i64> {
        locked(&self.live).leased_by_study()
    }

    /// State and attempts to show for job `id` when it is leased.
    pub fn shown_job(&self, id: i64) -> Option<(JobState, i64)> {
        locked(&self.live).shown(id)
    }

    /// Makes a committed transaction's effects visible.
    fn apply(&self, fx: Effects) {
        let wakes = fx.wakes();
        {
            let mut live = locked(&self.live);
            for (d, js) in fx.new_designs {
                live.add_design(d, js);
            }
            for id in &fx.done {
                live.mark_done(*id);
            }
            for (id, attempts) in &fx.ready {
                live.make_ready(*id, *attempts);
            }
            for (s, idx) in &fx.drop_designs {
                live.drop_design(s, *idx);
            }
            for s in &fx.drop_studies {
                live.drop_study(s);
            }
            for (s, a) in fx.pins {
                live.pin(s, a);
            }
        }
        {
            let mut cache = locked(&self.cache);
            for (id, st) in fx.studies {
                if st.state == StudyState::Running {
                    cache.insert(id, st);
                } else {
                    cache.remove(&id);
                }
            }
            for s in &fx.drop_studies {
                cache.remove(s);
            }
        }
        if !fx.counters.is_empty() {
            let mut u = locked(&self.unflushed);
            for (k, v) in fx.counters {
                *u.entry(k).or_default() += v;
            }
        }
        if wakes {
            self.ready.notify_waiters();
        }
    }

    /// Takes the optimizer's view of study `id` for this transaction (from `fx`, the
    /// cache, or the database), or `None` if there is no such study. The caller puts
    /// it back into `fx.studies`.
    pub(crate) async fn take_study(
        &self,
        c: &mut store::Conn,
        fx: &mut Effects,
        id: &str,
    ) -> Result<Option<OpenStudy>, SchedError> {
        if let Some(st) = fx.studies.remove(id) {
            return Ok(Some(st));
        }
        let cached = locked(&self.cache).remove(id);
        if let Some(st) = cached {
            return Ok(Some(st));
        }
        let Some(row) = studies::get(c, id).await? else {
            return Ok(None);
        };
        let spec = self.spec_of(&row)?;
        let rows = designs::history(c, id).await?;
        Ok(Some(OpenStudy::from_rows(&row, spec, &rows)?))
    }
}
