//! Designs and their evaluations, as stored by the coordinator and sent to clients.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

use crate::jobs::StudyId;

/// Design k of a study: a value for every design variable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// The study the design belongs to.
    pub study_id: StudyId,
    /// k, 0-based position in the study's sequence of designs (0 is the first of the
    /// starting set).
    pub index: u32,
    /// D_j by design-variable name, in the variables' units.
    pub variables: BTreeMap<String, f64>,
    /// Study-file parameters of a sweep design by dotted path
    /// (`rotor.lock_number`), each in its field's unit; applied to the study with
    /// `StudySpec::with_parameters` before the analysis. Empty (and absent on the
    /// wire) for optimized studies.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub parameters: BTreeMap<String, f64>,
    /// Who proposed the design.
    pub phase: DesignPhase,
    /// Optimizer iteration that proposed it (None for the starting set and users).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub iteration: Option<u32>,
}

/// Where a design comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum DesignPhase {
    /// Design 0 at the baseline values.
    Baseline,
    /// A member of the starting set (given, or from the starting-set algorithm).
    StartingSet,
    /// A solution of the approximate optimization subproblem.
    Optimization,
    /// A solution of the restoration subproblem (minimum n̈(2 s)).
    Restoration,
    /// Submitted by a user for evaluation.
    User,
    /// One of the designs given up front by a study's `[sweep]`.
    Sweep,
}

crate::states::order_by_name!(DesignPhase);
crate::states::names!(DesignPhase, "design phase", {
    Baseline => "baseline",
    StartingSet => "starting_set",
    Optimization => "optimization",
    Restoration => "restoration",
    User => "user",
    Sweep => "sweep",
});

/// One named behaviour constraint value, feasible when ≤ 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ConstraintValue {
    /// Name, e.g. `zeta_2`, `root_torsion`, `t_f` (see
    /// `StudySpec::behaviour_constraint_names`).
    pub name: String,
    /// g (nondimensional for the built-in analysis: ζ_k per rev, load ratio − 1,
    /// T_F/limit − 1).
    pub value: f64,
}

/// The outcome of analysing one design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Evaluation {
    /// Objective to minimize; for the built-in analysis ζ_P, the real part of the
    /// phugoid eigenvalue (1/s).
    pub objective: f64,
    /// Behaviour constraints g ≤ 0, in the study's order.
    pub constraints: Vec<ConstraintValue>,
    /// Whether every constraint is within the study's feasibility tolerance.
    pub feasible: bool,
    /// n̈(2 s), the load-factor second derivative 2 s after the step θ1s (g/s²),
    /// which the restoration phase minimizes; None where not computed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub restoration_objective: Option<f64>,
    /// With several flight conditions: each condition's own objective (ζ_P at that
    /// condition, 1/s), named by the condition, in the study's order; the
    /// worst-case objective's bound formulation fits each of them. Empty (and
    /// absent on the wire) for a one-condition study.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub condition_objectives: Vec<ConstraintValue>,
    /// Everything else the analysis reports (trim, frequencies, exponents,
    /// derivatives, eigenvalues, loads, iterations and residuals).
    #[serde(default)]
    pub diagnostics: serde_json::Value,
}

impl Evaluation {
    /// An evaluation whose `feasible` is computed: every g ≤ `tolerance`.
    pub fn new(
        objective: f64,
        constraints: Vec<ConstraintValue>,
        restoration_objective: Option<f64>,
        diagnostics: serde_json::Value,
        tolerance: f64,
    ) -> Self {
        let feasible = constraints.iter().all(|c| c.value <= tolerance);
        Self {
            objective,
            constraints,
            feasible,
            restoration_objective,
            condition_objectives: Vec::new(),
            diagnostics,
        }
    }

    /// The value of the constraint called `name`.
    pub fn constraint(&self, name: &str) -> Option<f64> {
        self.constraints
            .iter()
            .find(|c| c.name == name)
            .map(|c| c.value)
    }

    /// max_k g_k, or −∞ without constraints.
    pub fn max_constraint(&self) -> f64 {
        self.constraints
            .iter()
            .map(|c| c.value)
            .fold(f64::NEG_INFINITY, f64::max)
    }
}
