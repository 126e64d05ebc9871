//! The study's history as the optimizer sees it: every design proposed so far, with its
//! origin and its outcome (pending, evaluated, failed).

use serde::{Deserialize, Serialize};

/// Which part of the method produced a design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// One of the starting set D_0 ... D_{N+1} (generated or given).
    StartingSet,
    /// A solution of the approximate main problem.
    Main,
    /// A solution of the restoration problem (restoration objective, no behaviour constraints).
    Restoration,
    /// A design added because the successful designs do not span the space (after
    /// failures or a dependent starting set).
    Repair,
    /// A design the optimizer did not propose (e.g. added by the user); used in the fits.
    External,
}

/// Where a design came from. The coordinator stores the [`crate::optimize::ProposedDesign`]'s
/// origin verbatim and passes it back in [`Evaluated::origin`]; the optimizer reads it
/// to know which starting-set slot a design fills.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Origin {
    /// Phase that produced it.
    pub phase: Phase,
    /// Starting-set slot k of D_k (0 ... N+1); `None` outside the starting set.
    #[serde(default)]
    pub slot: Option<u32>,
    /// α* of Eq. (14) that gave D'_k (generated starting set only); empty otherwise.
    #[serde(default)]
    pub alpha: Vec<f64>,
}

impl Origin {
    /// An origin with no slot and no α.
    pub fn new(phase: Phase) -> Self {
        Self {
            phase,
            slot: None,
            alpha: Vec::new(),
        }
    }

    /// A design the user added by hand.
    pub fn external() -> Self {
        Self::new(Phase::External)
    }
}

/// What came of a design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum Outcome {
    /// Proposed, not yet evaluated. Pass such designs too: the optimizer never proposes
    /// a design that is already in the history, and waits when it needs their results.
    Pending,
    /// Evaluated.
    Ok {
        /// f(D), to be minimized (paper: real part of the phugoid pair, 1/s).
        objective: f64,
        /// g_j(D) ≤ 0, `Problem::constraint_count` of them.
        constraints: Vec<f64>,
        /// The quantity the restoration phase minimizes (paper: n̈ at t = 2 s).
        #[serde(default)]
        restoration_objective: Option<f64>,
        /// The design lacks the property whose absence triggers restoration (paper:
        /// the load factor has no inflexion point, T_F set to 5 s).
        #[serde(default)]
        needs_restoration: bool,
        /// The terms whose largest the objective is (`Problem::objective_terms`
        /// of them; condition i's ζ_P), empty for a plain objective.
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        objective_terms: Vec<f64>,
    },
    /// The analysis failed; the design is infeasible and excluded from every fit.
    Failed {
        /// Why, as the analysis said.
        reason: String,
    },
}

/// One entry of the history.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluated {
    /// Design index, assigned by the coordinator in proposal order (0, 1, 2, ...).
    pub index: u32,
    /// D, one value per variable, in user units.
    pub variables: Vec<f64>,
    /// Where it came from.
    pub origin: Origin,
    /// Pending, ok or failed.
    pub outcome: Outcome,
}

impl Evaluated {
    /// Objective and constraints when the design was evaluated successfully.
    pub fn ok(&self) -> Option<(f64, &[f64])> {
        match &self.outcome {
            Outcome::Ok {
                objective,
                constraints,
                ..
            } => Some((*objective, constraints)),
            _ => None,
        }
    }

    /// max_j g_j, or `None` unless evaluated successfully (0 when there are no constraints).
    pub fn max_constraint(&self) -> Option<f64> {
        self.ok().map(|(_, g)| max_or_zero(g))
    }

    /// Whether the design is still waiting for its evaluation.
    pub fn is_pending(&self) -> bool {
        matches!(self.outcome, Outcome::Pending)
    }
}

/// max of the values, 0 for none.
pub(crate) fn max_or_zero(values: &[f64]) -> f64 {
    values.iter().copied().reduce(f64::max).unwrap_or(0.0)
}
