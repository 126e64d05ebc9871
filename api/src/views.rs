//! The response bodies of the coordinator's REST endpoints: the server serializes
//! them, the client (and the command line) deserializes them.
//!
//! The optional fields a client may not get from an older coordinator default when
//! absent; the documents the coordinator stores as free-form JSON (an evaluation with
//! its diagnostics, an optimizer report, an optimizer step's answer) stay
//! [`serde_json::Value`].

use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::BTreeMap;

use crate::design::DesignPhase;
use crate::jobs::JobKind;
use crate::states::{DesignState, JobState, StudyPhase, StudyState};
use crate::study::StudySpec;

/// A study's state at a glance (`GET /v1/studies/{id}`, and each item of
/// `GET /v1/studies`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
pub struct StudySummary {
    /// The study's id.
    pub id: String,
    /// Its name.
    pub name: String,
    /// Running, or how it ended.
    pub state: StudyState,
    /// What it is doing (`done` once ended).
    pub phase: StudyPhase,
    /// Optimizer (or sweep driver) calls so far.
    #[serde(default)]
    pub iterations: i64,
    /// Designs proposed so far.
    #[serde(default)]
    pub designs_total: i64,
    /// Designs with a stored evaluation.
    #[serde(default)]
    pub designs_evaluated: i64,
    /// Designs whose analysis failed.
    #[serde(default)]
    pub designs_failed: i64,
    /// Designs waiting for or under analysis.
    #[serde(default)]
    pub designs_in_flight: i64,
    /// Jobs of the study by state (states without jobs absent).
    #[serde(default)]
    pub jobs: BTreeMap<JobState, i64>,
    /// The feasible design with the lowest objective so far.
    #[serde(default)]
    pub best_feasible: Option<BestView>,
    /// Why the study finished (max_designs, converged, stalled, sweep_complete,
    /// cancelled).
    #[serde(default)]
    pub finish_reason: Option<String>,
    /// Why the study failed.
    #[serde(default)]
    pub error: Option<String>,
    /// Creation time, Unix ms.
    #[serde(default)]
    pub created_ms: i64,
    /// Last change, Unix ms.
    #[serde(default)]
    pub updated_ms: i64,
    /// The analysis build its jobs are pinned to (the first lease's worker build,
    /// `rotor-worker --version`); absent before any lease.
    #[serde(default)]
    pub analysis: Option<String>,
    /// `optimization`, or `sweep` for a study with a `[sweep]` table (absent from
    /// an older coordinator).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<String>,
}

impl StudySummary {
    /// Whether the study will change no more.
    pub fn is_over(&self) -> bool {
        self.state.is_over()
    }
}

/// The best feasible design of a study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
pub struct BestView {
    /// Design index.
    pub index: i64,
    /// Objective.
    pub objective: f64,
    /// Variables by name.
    pub variables: BTreeMap<String, f64>,
}

/// One design (`GET /v1/studies/{id}/designs` lists them; `.../designs/{index}`
/// adds the evaluation, the optimizer's report and the jobs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
pub struct DesignView {
    /// k.
    pub index: i64,
    /// Who proposed it.
    pub phase: DesignPhase,
    /// Where its analysis stands.
    pub state: DesignState,
    /// Optimizer call that proposed it.
    #[serde(default)]
    pub iteration: i64,
    /// D by variable name.
    pub variables: BTreeMap<String, f64>,
    /// A sweep design's study-file parameters by dotted path (`rotor.lock_number`);
    /// absent for optimized studies.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub parameters: BTreeMap<String, f64>,
    /// f, when evaluated.
    #[serde(default)]
    pub objective: Option<f64>,
    /// With several flight conditions: the objective (ζ_P, 1/s) at each, by
    /// condition name, when evaluated.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub condition_objectives: Option<BTreeMap<String, f64>>,
    /// Every g ≤ 0 (behaviour, then linear) by name, when evaluated.
    #[serde(default)]
    pub constraints: Option<BTreeMap<String, f64>>,
    /// Whether every g is within the feasibility tolerance.
    #[serde(default)]
    pub feasible: Option<bool>,
    /// Why the analysis failed.
    #[serde(default)]
    pub failure: Option<String>,
    /// The full evaluation with the analysis's diagnostics (one design only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "schema", schema(value_type = Option<Object>))]
    pub evaluation: Option<Value>,
    /// How the optimizer obtained it (one design only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "schema", schema(value_type = Option<Object>))]
    pub report: Option<Value>,
    /// The design's jobs (one design only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jobs: Option<Vec<DesignJob>>,
}

/// One job of a design, as `GET /v1/studies/{id}/designs/{index}` shows it.
///
/// The fields are in alphabetical order, the order the coordinator has always sent
/// them in.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
pub struct DesignJob {
    /// The analysis build that produced a done job's output.
    #[serde(default)]
    pub analysis: Option<String>,
    /// Attempts so far (counting a lease in progress).
    pub attempts: i64,
    /// Why the last attempt ended without a result, if it did.
    #[serde(default)]
    pub error: Option<String>,
    /// The job's id.
    pub id: String,
    /// What it computes.
    pub kind: JobKind,
    /// Its node in the design's job graph.
    pub node: i64,
    /// Where it stands (`leased` while a worker holds it).
    pub state: JobState,
    /// The worker that produced a done job's output.
    #[serde(default)]
    pub worker_id: Option<String>,
}

/// One optimizer call and what came of it (`GET /v1/studies/{id}/iterations`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
pub struct IterationView {
    /// Call number (0 at the study's creation).
    pub iteration: i64,
    /// Designs 0..=through were settled when it was called (-1: none).
    pub through: i64,
    /// designs | wait | finished | error.
    pub kind: String,
    /// What the optimizer answered (indices of proposed designs, wait list, reason).
    #[cfg_attr(feature = "schema", schema(value_type = Object))]
    pub answer: Value,
    /// The proposed designs: approximations, move limits, predicted versus actual.
    pub designs: Vec<ProposedView>,
}

/// A proposed design with the optimizer's prediction and the analysis's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
pub struct ProposedView {
    /// k.
    pub index: i64,
    /// Who proposed it.
    pub phase: DesignPhase,
    /// Design the approximations were expanded about.
    pub expansion_index: Option<u32>,
    /// Side bounds ∩ move limits of the subproblem, by variable.
    #[cfg_attr(feature = "schema", schema(value_type = Object))]
    pub move_limits: Value,
    /// Fitted approximations and their leave-one-out errors.
    #[cfg_attr(feature = "schema", schema(value_type = Vec<Object>))]
    pub approximations: Value,
    /// f̃ and g̃ at the design, by name.
    #[cfg_attr(feature = "schema", schema(value_type = Option<Object>))]
    pub predicted: Option<Value>,
    /// f and g from the analysis, by name.
    #[cfg_attr(feature = "schema", schema(value_type = Option<Object>))]
    pub actual: Option<Value>,
    /// The optimizer's notes.
    #[cfg_attr(feature = "schema", schema(value_type = Vec<String>))]
    pub notes: Value,
}

/// `GET /v1/studies/{id}/export?format=json`: the study, its spec and its designs.
///
/// The fields are in alphabetical order, the order the coordinator sends them in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
pub struct ExportView {
    /// Every design, by index.
    pub designs: Vec<DesignView>,
    /// The study's specification.
    pub spec: StudySpec,
    /// The study's summary.
    pub study: StudySummary,
}

/// How the coordinator took a completion or a failure report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum ReportStatus {
    /// Stored now.
    Accepted,
    /// The same lease had already completed the job; nothing changed.
    AlreadyCompleted,
    /// The job goes back to the queue for another attempt.
    Requeued,
    /// The job, and so its design, failed for good.
    Failed,
}

/// The answer to `POST /v1/jobs/{id}/complete` and `POST /v1/jobs/{id}/fail`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
pub struct ReportAnswer {
    /// How the report was taken.
    pub status: ReportStatus,
}

/// The answer to `POST /v1/studies/{id}/unpin` (admin): the study's analysis pin
/// is cleared; its next result from a versioned worker pins it again.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct UnpinAnswer {
    /// The study.
    pub study: String,
    /// The analysis build it was pinned to (`None`: it was not pinned).
    pub was: Option<String>,
}

/// A study's iteration histories for the dashboard (`GET /v1/studies/{id}/history`):
/// the summary, what the axes are, and per design the numbers the paper's Figs. 2-8
/// plot, read from each evaluation's diagnostics by [`crate::diagnostics`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
pub struct HistoryView {
    /// The study's summary.
    pub study: StudySummary,
    /// `optimization`, or `sweep` for a study with a `[sweep]` table.
    pub kind: String,
    /// The objective's quantity and unit (`ζ_P, phugoid real part (1/s)` for the
    /// built-in analysis, else `objective`).
    pub objective_label: String,
    /// The design variables, in the spec's order, with their bounds.
    pub variables: Vec<HistoryVariable>,
    /// Every constraint's name, in the study's order (g ≤ 0 is satisfied).
    pub constraints: Vec<String>,
    /// A sweep's study-file parameters (dotted paths); empty otherwise.
    pub parameters: Vec<String>,
    /// The MIL-H-8501A limit on T_F (s).
    pub t_f_limit_s: f64,
    /// Every design, by index.
    pub points: Vec<HistoryPoint>,
}

/// A design variable as the history's axes need it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
pub struct HistoryVariable {
    /// Its name.
    pub name: String,
    /// Its quantity and unit, as an axis label (`x_I/c (chords)`).
    pub quantity: String,
    /// Its baseline value.
    pub baseline: f64,
    /// Lower side bound.
    pub lower: f64,
    /// Upper side bound.
    pub upper: f64,
}

/// One design in the histories: the listed view and what its diagnostics add.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
pub struct HistoryPoint {
    /// The design as `GET /v1/studies/{id}/designs` lists it.
    pub design: DesignView,
    /// The largest constraint value and its name, when evaluated.
    #[serde(default)]
    pub max_constraint: Option<NamedValue>,
    /// T_F (s) by the constraint's method.
    #[serde(default)]
    pub t_f_s: Option<f64>,
    /// The Floquet exponents' real parts (1/rev), labelled (`lag 1`, `flap 2`).
    #[serde(default)]
    pub exponents: Vec<NamedValue>,
    /// M_yR/M_yRB and M_xR/M_xRB (the root-load ratios of Eqs. 6-7).
    #[serde(default)]
    pub root_load_ratios: Vec<NamedValue>,
    /// The flight poles (1/s), each with its mode (`phugoid`, `short_period`).
    #[serde(default)]
    pub poles: Vec<Pole>,
}

/// A named number.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
pub struct NamedValue {
    /// What it is.
    pub name: String,
    /// Its value.
    pub value: f64,
}

/// One eigenvalue of the longitudinal flight model (1/s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
pub struct Pole {
    /// `phugoid` or `short_period`.
    pub mode: String,
    /// Real part (1/s).
    pub re: f64,
    /// Imaginary part (rad/s).
    pub im: f64,
}
