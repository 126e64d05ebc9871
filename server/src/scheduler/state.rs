//! What a write transaction carries besides SQL: the optimizer's view of the studies
//! it touches, and the changes to the in-memory dispatch state that take effect only
//! once the transaction has committed.

use rotor_api::{DesignState, StudyPhase, StudySpec, StudyState};
use std::collections::HashMap;
use std::sync::Arc;

use super::SchedError;
use super::live::{LiveDesign, LiveJob};
use crate::optimize::{self, Evaluated, Origin, Outcome};
use crate::store::{designs, studies};

/// One running study as the optimizer loop needs it, kept between transactions so
/// that an evaluation does not reread and reparse the whole history.
///
/// Every number in it was parsed back from the JSON text stored in the database, so
/// a copy rebuilt from the database after a restart is bit for bit the same.
#[derive(Debug, Clone)]
pub(crate) struct OpenStudy {
    pub id: String,
    /// Running, or how it ended.
    pub state: StudyState,
    pub phase: StudyPhase,
    pub settled_through: i64,
    pub step_count: i64,
    pub spec: Arc<StudySpec>,
    pub problem: optimize::Problem,
    /// Every design by index, with its stored outcome (`Pending` until settled).
    pub history: Vec<Evaluated>,
}

impl OpenStudy {
    /// From the stored study and its designs.
    pub fn from_rows(
        st: &studies::StudyRow,
        spec: Arc<StudySpec>,
        rows: &[designs::HistoryRow],
    ) -> Result<Self, SchedError> {
        let mut history = Vec::with_capacity(rows.len());
        for d in rows {
            history.push(Evaluated {
                index: d.idx as u32,
                variables: serde_json::from_str(&d.variables)?,
                origin: serde_json::from_str::<Origin>(&d.origin)?,
                outcome: if d.state == DesignState::Pending {
                    Outcome::Pending
                } else {
                    stored_outcome(d)?
                },
            });
        }
        Ok(Self {
            id: st.id.clone(),
            state: st.state,
            phase: st.phase,
            settled_through: st.settled_through,
            step_count: st.step_count,
            spec,
            problem: serde_json::from_str(&st.problem)?,
            history,
        })
    }

    /// Whether design `idx` is settled (evaluated or failed).
    pub fn settled(&self, idx: i64) -> bool {
        self.history
            .get(idx as usize)
            .is_some_and(|e| !matches!(e.outcome, Outcome::Pending))
    }
}

/// The optimizer's view of a settled design, from its stored columns.
pub(crate) fn stored_outcome(d: &designs::HistoryRow) -> Result<Outcome, SchedError> {
    match d.state {
        DesignState::Evaluated => Ok(Outcome::Ok {
            objective: d
                .objective
                .ok_or_else(|| SchedError::Internal("evaluated design without objective".into()))?,
            constraints: serde_json::from_str(d.constraints.as_deref().unwrap_or("[]"))?,
            restoration_objective: d.restoration_objective,
            needs_restoration: d.needs_restoration.unwrap_or(false),
            objective_terms: match &d.objective_terms {
                Some(t) => serde_json::from_str(t)?,
                None => Vec::new(),
            },
        }),
        DesignState::Failed => Ok(Outcome::Failed {
            reason: d.failure.clone().unwrap_or_default(),
        }),
        other @ (DesignState::Pending | DesignState::Cancelled) => Ok(Outcome::Failed {
            reason: format!("design {other}"),
        }),
    }
}

/// Changes that take effect when the transaction commits (and are dropped with it
/// when it does not).
#[derive(Debug, Default)]
pub(crate) struct Effects {
    /// Designs added, with their unfinished jobs.
    pub new_designs: Vec<(LiveDesign, Vec<LiveJob>)>,
    /// Jobs done.
    pub done: Vec<i64>,
    /// Jobs that go to their queue, with the attempts now counted (if changed).
    pub ready: Vec<(i64, Option<i64>)>,
    /// Designs whose remaining jobs are cancelled or failed.
    pub drop_designs: Vec<(String, i64)>,
    /// Studies that ended.
    pub drop_studies: Vec<String>,
    /// The studies this transaction touched, as they will be after it.
    pub studies: HashMap<String, OpenStudy>,
    /// Counter increments.
    pub counters: Vec<(&'static str, f64)>,
    /// Studies pinned to an analysis build by their first stored result.
    pub pins: Vec<(Arc<str>, Arc<str>)>,
}

impl Effects {
    /// Adds `by` to counter `name` once committed.
    pub fn count(&mut self, name: &'static str, by: f64) {
        self.counters.push((name, by));
    }

    /// Whether workers waiting for a lease may find something now.
    pub fn wakes(&self) -> bool {
        !self.new_designs.is_empty() || !self.ready.is_empty()
    }
}
