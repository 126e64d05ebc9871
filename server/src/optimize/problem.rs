//! The optimizer's settings for one study: design variables, side bounds, move limits,
//! starting set, restoration, approximations, CONMIN parameters, stop rules, funnel.
//!
//! These are the optimizer's own domain types; the coordinator maps the study spec's
//! optimizer settings onto them and may store them as JSON. Every field has a serde
//! default except the variables and the number of constraints.

use serde::{Deserialize, Serialize};

/// One design variable D_i (paper: GJ, x_A, x_I, ...), in the user's units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Variable {
    /// Name as the user knows it (e.g. `gj`, `x_a`, `x_i`).
    pub name: String,
    /// Baseline value D_0 (the paper's design 0).
    pub baseline: f64,
    /// Lower side bound (paper: "side constraints ... prevent unphysical values").
    pub lower: f64,
    /// Upper side bound.
    pub upper: f64,
    /// Scale s_i: the optimizer works in x_i = D_i / s_i (CONMIN's SCAL). Must be > 0.
    pub scale: f64,
}

impl Variable {
    /// A variable with the default scale: |baseline| when nonzero, else half the bound
    /// range when finite, else 1.
    pub fn new(name: impl Into<String>, baseline: f64, lower: f64, upper: f64) -> Self {
        let scale = if baseline != 0.0 {
            baseline.abs()
        } else if (upper - lower).is_finite() && upper > lower {
            0.5 * (upper - lower)
        } else {
            1.0
        };
        Self {
            name: name.into(),
            baseline,
            lower,
            upper,
            scale,
        }
    }
}

/// Move limits: side constraints about the expansion point that keep the subproblem
/// where the approximations are trusted (paper: ±20 % in case 1; case 2 used ±10 %,
/// then ±50 % on GJ and ±5 % of chord on the offsets, then ±10 % again).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MoveLimits {
    /// Half-width as a fraction of the variable: |D_i − D_i*| ≤ relative · max(|D_i*|, floor_fraction · s_i).
    pub relative: f64,
    /// Per-variable absolute half-widths (user units) that replace the relative rule
    /// where given (paper case 2: offsets ±0.05 c). Empty, or one entry per variable.
    pub absolute: Vec<Option<f64>>,
    /// Magnitude floor as a fraction of the scale, so a variable at or crossing zero
    /// still moves (default 0.1: the paper's pure percentage except near zero). Also
    /// the floor of the starting set's perturbations δ_k.
    pub floor_fraction: f64,
    /// Later stages: from the design index `from_design` on, the stage's limits apply
    /// (the last stage whose `from_design` ≤ the next design index wins).
    pub schedule: Vec<MoveLimitStage>,
}

impl Default for MoveLimits {
    fn default() -> Self {
        Self {
            relative: 0.20,
            absolute: Vec::new(),
            floor_fraction: 0.1,
            schedule: Vec::new(),
        }
    }
}

/// One stage of a move-limit schedule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MoveLimitStage {
    /// First design index the stage applies to.
    pub from_design: u32,
    /// Relative half-width, as [`MoveLimits::relative`].
    pub relative: f64,
    /// Absolute half-widths, as [`MoveLimits::absolute`].
    #[serde(default)]
    pub absolute: Vec<Option<f64>>,
}

/// How the N+1 starting designs are obtained.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "snake_case")]
pub enum StartingSetMode {
    /// The paper's algorithm (Eqs. 13-17): D_0 (baseline) and D_1 are proposed at once,
    /// then D_2 ... D_{N+1} one at a time.
    Generated {
        /// Perturbation fraction of δ_k (Eq. 13) and of δ_{N+1} (Eq. 17); paper: 0.10.
        perturbation: f64,
        /// D_1; when absent D_1 = D_0 + δ_1.
        d1: Option<Vec<f64>>,
        /// Side constraint on each α_j: |α_j − α_j^prev| ≤ alpha_move_limit · max(|α_j^prev|, 1);
        /// paper: "cannot vary by more than 20 % of its optimum value in the previous step".
        alpha_move_limit: f64,
    },
    /// A user-given set (e.g. from an earlier parametric study), proposed all at once.
    Given {
        /// At least N+1 designs, each with N values.
        designs: Vec<Vec<f64>>,
    },
}

impl Default for StartingSetMode {
    fn default() -> Self {
        Self::Generated {
            perturbation: 0.10,
            d1: None,
            alpha_move_limit: 0.20,
        }
    }
}

/// The restoration phase (paper case 1: designs 6-8 minimized n̈(2 s) without the
/// behaviour constraints because no design yet had an inflexion point).
///
/// Trigger: no successful design so far has `needs_restoration == false`, and at least
/// `enter_after` main designs have been evaluated since the start of the main phase
/// (or since the last restoration block). The phase minimizes the approximated
/// `restoration_objective` under side constraints and move limits only, for at most
/// `designs` designs, and is left at once when a design no longer needs restoration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RestorationSettings {
    /// Whether the phase may be entered at all.
    pub enabled: bool,
    /// Main designs that must still need restoration before the phase is entered (paper: 2).
    pub enter_after: u32,
    /// Designs per restoration block (paper: 3).
    pub designs: u32,
}

impl Default for RestorationSettings {
    fn default() -> Self {
        Self {
            enabled: true,
            enter_after: 2,
            designs: 3,
        }
    }
}

/// Polynomial order of a pseudo-Taylor approximation (Eq. 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Order {
    /// F_0 + ∇Fᵀ δD: needs N+1 designs.
    Linear,
    /// Plus ½ H_ii δD_i²: needs 2N+1 designs.
    DiagonalQuadratic,
    /// Plus every ½ H_ij δD_i δD_j: needs (N+1)(N+2)/2 designs.
    FullQuadratic,
}

/// How the pseudo-Taylor approximations are fitted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ApproximationSettings {
    /// Highest order used once enough designs exist.
    pub max_order: Order,
    /// Least-squares weight w = (1 + (r/R)²)^(−weight_power), r the scaled distance from
    /// the expansion point; 0 gives unweighted least squares. Default 4: a quadratic
    /// fit's error grows as r³, so far designs must fade faster than that to leave the
    /// local pseudo-gradient unbiased.
    pub weight_power: f64,
    /// R in scaled units; `None`: the distance of the p-th nearest design, p the number
    /// of coefficients of the highest order the design count allows.
    pub weight_radius: Option<f64>,
    /// Per function, use the determined order with the smallest leave-one-out error
    /// instead of the highest one (default off: on the README's problems it changed the
    /// evaluation counts by −6 … +1 and ended the 3-variable reciprocal study Stalled).
    pub order_by_loo: bool,
}

impl Default for ApproximationSettings {
    fn default() -> Self {
        Self {
            max_order: Order::FullQuadratic,
            weight_power: 4.0,
            weight_radius: None,
            order_by_loo: false,
        }
    }
}

/// Parameters of the feasible-directions subproblem solver, named as in CONMIN
/// (Vanderplaats, CONMIN user's manual, NASA TM X-62282). Defaults are CONMIN's except
/// ITMAX (CONMIN: 10), CTMIN (0.004), CTLMIN (0.001), DELFUN (0.001) and DABFUN
/// (0.001 |F_start|): the approximate subproblem is cheap, and a feasible-directions
/// solution is only as close to its active constraints as CTMIN, so CONMIN's defaults
/// would propose designs up to 0.004 beyond a constraint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ConminSettings {
    /// ITMAX: maximum iterations.
    pub itmax: u32,
    /// CT: initial constraint thickness (negative); g_j ≥ CT is active.
    pub ct: f64,
    /// CTMIN: final |CT|; g_j > CTMIN is violated.
    pub ctmin: f64,
    /// CTL: thickness for linear (side and move-limit) constraints.
    pub ctl: f64,
    /// CTLMIN: final |CTL|.
    pub ctlmin: f64,
    /// THETA: push-off factor θ_0; θ_j = θ_0 (1 − g_j/CT)².
    pub theta: f64,
    /// PHI: weight of the push-back term when constraints are violated.
    pub phi: f64,
    /// DELFUN: relative objective change for convergence.
    pub delfun: f64,
    /// DABFUN: absolute objective change for convergence.
    pub dabfun: f64,
    /// ITRM: consecutive iterations satisfying DELFUN or DABFUN before stopping.
    pub itrm: u32,
    /// ALPHAX: largest fractional change of any variable on the first trial step.
    pub alphax: f64,
    /// ABOBJ1: expected fractional objective change on the first trial step.
    pub abobj1: f64,
}

impl Default for ConminSettings {
    fn default() -> Self {
        Self {
            itmax: 200,
            ct: -0.1,
            ctmin: 1e-5,
            ctl: -0.01,
            ctlmin: 1e-6,
            theta: 1.0,
            phi: 5.0,
            delfun: 1e-7,
            dabfun: 1e-10,
            itrm: 3,
            alphax: 0.1,
            abobj1: 0.1,
        }
    }
}

/// When the study stops.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct StopRules {
    /// Maximum number of designs, counting every proposed design (pending, failed, ok).
    pub max_designs: u32,
    /// A feasible main design within max(DELFUN |f*|, DABFUN) of the best feasible
    /// objective f* before it (or improving on it by no more) counts toward convergence;
    /// any other main design restarts the count.
    pub delfun: f64,
    /// Absolute change, as `delfun`.
    pub dabfun: f64,
    /// Consecutive counted main designs before the study has converged.
    pub itrm: u32,
}

impl Default for StopRules {
    fn default() -> Self {
        Self {
            max_designs: 40,
            delfun: 1e-4,
            dabfun: 1e-8,
            itrm: 3,
        }
    }
}

/// "Funnel down the middle of the feasible region" (paper, conclusions).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Funnel {
    /// The plain method: the subproblem's constraints are g̃_j ≤ 0.
    #[default]
    Off,
    /// Constraint margins: g̃_j + margin + fit_error_factor · e_j ≤ 0, e_j the
    /// approximation's leave-one-out RMS error, so a poor fit keeps designs further inside.
    Margin {
        /// Fixed margin in constraint units.
        margin: f64,
        /// Multiplier of the leave-one-out error.
        fit_error_factor: f64,
    },
}

/// Everything the optimizer needs to know about a study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Problem {
    /// Design variables D_i.
    pub variables: Vec<Variable>,
    /// Number of behaviour constraints g_j ≤ 0 each evaluation carries.
    pub constraint_count: usize,
    /// Move limits and their schedule.
    #[serde(default)]
    pub move_limits: MoveLimits,
    /// Starting set: generated (Eqs. 13-17) or given.
    #[serde(default)]
    pub starting_set: StartingSetMode,
    /// Restoration phase.
    #[serde(default)]
    pub restoration: RestorationSettings,
    /// Approximations.
    #[serde(default)]
    pub approximation: ApproximationSettings,
    /// Subproblem solver.
    #[serde(default)]
    pub conmin: ConminSettings,
    /// Stop rules.
    #[serde(default)]
    pub stop: StopRules,
    /// A design is feasible when max_j g_j ≤ feasibility_tolerance (default 1e-6: the
    /// constraints are expected normalized, O(1)).
    #[serde(default = "default_feasibility_tolerance")]
    pub feasibility_tolerance: f64,
    /// Funnel option.
    #[serde(default)]
    pub funnel: Funnel,
    /// 0: minimize the objective. n ≥ 1: the objective is the largest of the n
    /// `Outcome::Ok::objective_terms` (a worst case over flight conditions), and
    /// the subproblem minimizes the largest of their approximations in the bound
    /// formulation (`bound.rs`).
    #[serde(default)]
    pub objective_terms: usize,
}

fn default_feasibility_tolerance() -> f64 {
    1e-6
}

impl Problem {
    /// A problem with default settings.
    pub fn new(variables: Vec<Variable>, constraint_count: usize) -> Self {
        Self {
            variables,
            constraint_count,
            move_limits: MoveLimits::default(),
            starting_set: StartingSetMode::default(),
            restoration: RestorationSettings::default(),
            approximation: ApproximationSettings::default(),
            conmin: ConminSettings::default(),
            stop: StopRules::default(),
            feasibility_tolerance: 1e-6,
            funnel: Funnel::Off,
            objective_terms: 0,
        }
    }

    /// N, the number of design variables.
    pub fn dimension(&self) -> usize {
        self.variables.len()
    }
}
