//! Optimizer settings: design budget, move limits, starting set, tolerances,
//! restoration and the "funnel" option.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

use super::check::{self, Check, index, join};
use super::constraints::known_variable;
use super::variables::DesignVariable;
use crate::error::SpecError;

/// How the sequence of approximate problems is run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, default)]
pub struct OptimizerSpec {
    /// Analyses allowed in the whole study, starting set included (2 to 10000).
    /// Default 25 (the paper stopped at 22 and 24).
    pub max_designs: u32,
    /// Move limits on each approximate subproblem.
    pub move_limits: MoveLimits,
    /// The N + 1 designs that start the optimization.
    pub starting_set: StartingSet,
    /// Converged when the best feasible objective changes by less than this
    /// (absolute, in the objective's unit ζ_P) over `stall_designs` designs.
    /// Default 1e-4.
    pub objective_tolerance: f64,
    /// Consecutive designs without improvement beyond `objective_tolerance` that
    /// stop the study (1 to 100). Default 4.
    pub stall_designs: u32,
    /// A design is feasible when every g ≤ this (≥ 0). Default 0.
    pub feasibility_tolerance: f64,
    /// Restoration: minimize n̈(2 s) when the optimizer cannot find an inflexion.
    pub restoration: Restoration,
    /// Keep the subproblem's solution away from the constraint boundaries ("funnel
    /// down the middle" of the feasible region, as the paper suggests). Default off.
    pub funnel: bool,
}

impl Default for OptimizerSpec {
    fn default() -> Self {
        Self {
            max_designs: 25,
            move_limits: MoveLimits::default(),
            starting_set: StartingSet::default(),
            objective_tolerance: 1e-4,
            stall_designs: 4,
            feasibility_tolerance: 0.0,
            restoration: Restoration::default(),
            funnel: false,
        }
    }
}

/// Move limits: each variable may move by ±`absolute[name]` if given, else by
/// ±`relative` × max(|D_j|, scale_j) from the current design. `schedule` changes
/// them from a given design on (the paper's case 2 did so by hand).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, default)]
pub struct MoveLimits {
    /// Fraction, more than 0 and at most 1. Default 0.2 (the paper's ±20 %).
    pub relative: f64,
    /// Absolute limits by design-variable name, in the variable's unit (> 0).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub absolute: BTreeMap<String, f64>,
    /// Later stages, in increasing `from_design`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub schedule: Vec<MoveLimitStage>,
}

impl Default for MoveLimits {
    fn default() -> Self {
        Self {
            relative: 0.2,
            absolute: BTreeMap::new(),
            schedule: Vec::new(),
        }
    }
}

/// Move limits in force from design `from_design` on (replacing the earlier ones).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct MoveLimitStage {
    /// Index of the first design proposed under these limits (≥ 1).
    pub from_design: u32,
    /// Fraction, more than 0 and at most 1.
    pub relative: f64,
    /// Absolute limits by design-variable name (> 0).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub absolute: BTreeMap<String, f64>,
}

/// The starting set of N + 1 designs.
///
/// In TOML: `[optimizer.starting_set.generated]` or
/// `[[optimizer.starting_set.given]]` (one table per design, variable = value).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum StartingSet {
    /// The user's designs: at least N + 1, each giving every design variable by name.
    /// Design 0 is the first (usually the baseline).
    Given(Vec<BTreeMap<String, f64>>),
    /// The paper's starting-set algorithm (Eqs. 13-14) from the baseline.
    Generated(GeneratedStart),
}

impl Default for StartingSet {
    fn default() -> Self {
        StartingSet::Generated(GeneratedStart::default())
    }
}

/// Settings of the starting-set algorithm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, default)]
pub struct GeneratedStart {
    /// δ_k of Eq. 13 as a fraction of the design variable (or of its scale where
    /// the variable is near zero); more than 0, at most 1. Default 0.1 (paper).
    pub perturbation: f64,
    /// Move limit on each α_j of the starting subproblem, fraction of its previous
    /// optimum (more than 0, at most 1). Default 0.2 (paper).
    pub alpha_move_limit: f64,
}

impl Default for GeneratedStart {
    fn default() -> Self {
        Self {
            perturbation: 0.1,
            alpha_move_limit: 0.2,
        }
    }
}

/// The restoration phase of the paper's case 1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, default)]
pub struct Restoration {
    /// Whether restoration may run. Default on.
    pub enabled: bool,
    /// Consecutive optimizer designs without an inflexion (T_F at the no-inflexion
    /// value) that start restoration (1 to 100). Default 2 (paper).
    pub after_designs: u32,
    /// Designs generated by minimizing n̈(2 s) before the main problem resumes
    /// (1 to 100). Default 3 (paper: designs 6, 7, 8).
    pub designs: u32,
}

impl Default for Restoration {
    fn default() -> Self {
        Self {
            enabled: true,
            after_designs: 2,
            designs: 3,
        }
    }
}

fn check_absolute(path: &str, absolute: &BTreeMap<String, f64>, vars: &[DesignVariable]) -> Check {
    for (name, &v) in absolute {
        let p = join(path, name);
        known_variable(&p, name, vars)?;
        check::positive(&p, v)?;
    }
    Ok(())
}

fn move_fraction(path: &str, v: f64) -> Check {
    check::finite(path, v)?;
    if v > 0.0 && v <= 1.0 {
        Ok(())
    } else {
        Err(SpecError::at(
            path,
            format!(
                "{v} is not a move limit: give a fraction more than 0 and at most 1 (0.2 is ±20 %)"
            ),
        ))
    }
}

impl OptimizerSpec {
    pub(crate) fn check(&self, path: &str, vars: &[DesignVariable]) -> Check {
        let n = vars.len();
        let mp = join(path, "max_designs");
        check::count(&mp, self.max_designs, 2, 10_000)?;
        if (self.max_designs as usize) < n + 1 {
            return Err(SpecError::at(
                mp,
                format!(
                    "{} designs cannot complete a starting set of N + 1 = {} for {n} design variables",
                    self.max_designs,
                    n + 1
                ),
            ));
        }
        let lp = join(path, "move_limits");
        let ml = &self.move_limits;
        move_fraction(&join(&lp, "relative"), ml.relative)?;
        check_absolute(&join(&lp, "absolute"), &ml.absolute, vars)?;
        let sp = join(&lp, "schedule");
        for (i, s) in ml.schedule.iter().enumerate() {
            let p = index(&sp, i);
            let prev = if i == 0 {
                0
            } else {
                ml.schedule[i - 1].from_design
            };
            if s.from_design <= prev {
                return Err(SpecError::at(
                    join(&p, "from_design"),
                    format!(
                        "{} must be above {prev}; stages start at design 1 or later, in increasing order",
                        s.from_design
                    ),
                ));
            }
            move_fraction(&join(&p, "relative"), s.relative)?;
            check_absolute(&join(&p, "absolute"), &s.absolute, vars)?;
        }
        self.check_start(&join(path, "starting_set"), vars)?;
        check::non_negative(&join(path, "objective_tolerance"), self.objective_tolerance)?;
        check::count(&join(path, "stall_designs"), self.stall_designs, 1, 100)?;
        check::non_negative(
            &join(path, "feasibility_tolerance"),
            self.feasibility_tolerance,
        )?;
        let rp = join(path, "restoration");
        check::count(
            &join(&rp, "after_designs"),
            self.restoration.after_designs,
            1,
            100,
        )?;
        check::count(&join(&rp, "designs"), self.restoration.designs, 1, 100)
    }

    fn check_start(&self, path: &str, vars: &[DesignVariable]) -> Check {
        let n = vars.len();
        match &self.starting_set {
            StartingSet::Generated(g) => {
                let p = join(path, "generated");
                move_fraction(&join(&p, "perturbation"), g.perturbation)?;
                move_fraction(&join(&p, "alpha_move_limit"), g.alpha_move_limit)
            }
            StartingSet::Given(designs) => {
                let p = join(path, "given");
                if designs.len() < n + 1 {
                    return Err(SpecError::at(
                        p,
                        format!(
                            "{} designs given; the optimizer needs at least N + 1 = {} for {n} design variables",
                            designs.len(),
                            n + 1
                        ),
                    ));
                }
                if designs.len() > self.max_designs as usize {
                    return Err(SpecError::at(
                        p,
                        format!(
                            "{} designs given, more than max_designs = {}",
                            designs.len(),
                            self.max_designs
                        ),
                    ));
                }
                for (i, d) in designs.iter().enumerate() {
                    let dp = index(&p, i);
                    for (name, &v) in d {
                        let vp = join(&dp, name);
                        known_variable(&vp, name, vars)?;
                        check::finite(&vp, v)?;
                    }
                    for var in vars {
                        let vp = join(&dp, &var.name);
                        let Some(&v) = d.get(&var.name) else {
                            return Err(SpecError::at(
                                vp,
                                "missing: every given design sets every design variable",
                            ));
                        };
                        if !var.bounds.contains(v) {
                            return Err(SpecError::at(
                                vp,
                                format!(
                                    "{v} is outside the bounds {} to {}",
                                    var.bounds.lower, var.bounds.upper
                                ),
                            ));
                        }
                    }
                }
                Ok(())
            }
        }
    }
}
