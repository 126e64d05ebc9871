//! What one optimizer step returns: designs to evaluate (with a report of how they
//! were obtained), a request to wait, or the end of the study.

use serde::{Deserialize, Serialize};

use super::history::Origin;
use super::problem::Order;

/// The optimizer's answer to one history.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Proposal {
    /// Evaluate these, in this order; the coordinator assigns them consecutive indices.
    Designs {
        /// One or more new designs (the starting set's D_0 and D_1, or all of a given
        /// set, come together; otherwise one).
        designs: Vec<ProposedDesign>,
    },
    /// Nothing to propose until pending designs have been evaluated.
    Wait {
        /// Indices of the pending designs the next step needs.
        waiting_for: Vec<u32>,
    },
    /// The study is over.
    Finished {
        /// Why.
        reason: FinishReason,
        /// Best design so far (feasible if any is; else the least infeasible).
        best: Option<BestDesign>,
    },
}

/// Why a study finished.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FinishReason {
    /// `StopRules::max_designs` designs proposed and evaluated.
    MaxDesigns,
    /// The best feasible objective changed less than DELFUN/DABFUN over ITRM main designs.
    Converged,
    /// The subproblem's solution is a design already in the history: the approximations
    /// see no better point inside the move limits.
    Stalled,
    /// Every design of a sweep (a study with `[sweep]`, not optimized) is settled.
    SweepComplete,
}

/// The best design of the history.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BestDesign {
    /// Its index.
    pub index: u32,
    /// D.
    pub variables: Vec<f64>,
    /// f(D).
    pub objective: f64,
    /// max_j g_j(D).
    pub max_constraint: f64,
    /// max_j g_j ≤ feasibility tolerance.
    pub feasible: bool,
}

/// One design to evaluate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProposedDesign {
    /// D, user units.
    pub variables: Vec<f64>,
    /// Phase and slot; store it and pass it back in `Evaluated::origin`.
    pub origin: Origin,
    /// How it was obtained.
    pub report: DesignReport,
}

/// How a proposed design was obtained.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct DesignReport {
    /// Index of the design the approximations are expanded about (D_0 of Eq. 4).
    pub expansion_index: Option<u32>,
    /// One per approximated function.
    pub approximations: Vec<ApproximationReport>,
    /// The approximate subproblem's result.
    pub subproblem: Option<SubproblemReport>,
    /// Bounds the subproblem used: side bounds intersected with move limits, user units.
    pub bounds: Vec<VariableBounds>,
    /// Free-text notes (repairs of the starting set, phase changes).
    pub notes: Vec<String>,
}

/// Which function an approximation stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "function", content = "j", rename_all = "snake_case")]
pub enum FunctionId {
    /// f.
    Objective,
    /// g_j.
    Constraint(u32),
    /// The restoration objective.
    Restoration,
    /// Term i of a worst-case objective (condition i's ζ_P).
    ObjectiveTerm(u32),
}

/// One fitted pseudo-Taylor approximation and its quality.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ApproximationReport {
    /// Which function.
    pub function: FunctionId,
    /// Order used.
    pub order: Order,
    /// Designs in the fit.
    pub designs_used: u32,
    /// Leave-one-out RMS error (function units), `None` when the fit is exactly
    /// determined and no design can be left out.
    pub loo_rms: Option<f64>,
    /// Largest leave-one-out error.
    pub loo_max: Option<f64>,
    /// Weighted RMS residual of the fit itself.
    pub residual_rms: f64,
}

/// Lower and upper bound of one variable in the subproblem.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VariableBounds {
    /// Lower bound, user units.
    pub lower: f64,
    /// Upper bound, user units.
    pub upper: f64,
}

/// Result of the approximate subproblem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SubproblemReport {
    /// f̃ at the proposed design.
    pub predicted_objective: f64,
    /// g̃_j at the proposed design (without funnel margins).
    pub predicted_constraints: Vec<f64>,
    /// Constraints with CT ≤ g̃_j + margin ≤ CTMIN at the solution.
    pub active_set: Vec<u32>,
    /// Constraints still violated (g̃_j + margin > CTMIN) at the solution.
    pub violated_set: Vec<u32>,
    /// Variables at their lower subproblem bound.
    pub at_lower: Vec<u32>,
    /// Variables at their upper subproblem bound.
    pub at_upper: Vec<u32>,
    /// Margins added to each constraint (funnel option), zeros when off.
    pub margins: Vec<f64>,
    /// Feasible-directions iterations.
    pub iterations: u32,
    /// Whether the solver met its convergence rule (else it stopped at ITMAX).
    pub converged: bool,
}
