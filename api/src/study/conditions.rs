//! Several flight conditions in one study (`[[conditions]]`), the objective over
//! them (`[objective]`), and the single-condition study each condition's analysis
//! runs on ([`StudySpec::at_condition`]).
//!
//! A study gives either `[flight]` (one condition: the paper's set-up, evaluated
//! exactly as before) or a list `[[conditions]]` of at least one named
//! condition. With a list, every condition's trim, stability, perturbations and
//! assembly run on the study with that condition's flight state; the design's
//! evaluation combines them ([`crate::conditions::combine`]): constraints
//! `name@condition`, and the objective the `[objective]` table chooses.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

use super::check::{self, Check, index, join};
use super::{ConstraintsSpec, StudySpec};
use crate::error::SpecError;

/// The most conditions one study may list (each adds 13 jobs per design).
pub const MAX_CONDITIONS: usize = 16;

/// The behaviour-constraint families a condition can select (`constraints`), by the
/// name of the `[constraints]` switch that enables each.
pub const CONSTRAINT_FAMILIES: [&str; 4] = [
    "aeroelastic_stability",
    "root_flap_bending",
    "root_torsion",
    "cyclic_response",
];

/// One flight condition of a multi-condition study.
///
/// The helicopter is the study's: a condition changes its flight state only.
/// `air_density_kg_m3` is the same aircraft at another altitude: the Lock number
/// scales with the density (γ = ρacR⁴/I_β) and, unless `weight_coefficient` is
/// given too, C_W = W/(ρA(ΩR)²) scales inversely, so the weight W stays the
/// study's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ConditionSpec {
    /// The condition's name (ASCII letters, digits, `_`, `-`; starting with a
    /// letter): constraints are reported as `name@condition`.
    pub name: String,
    /// μ = V/(ΩR), advance ratio (0 to 0.5).
    pub advance_ratio: f64,
    /// C_W at this condition (default: the aircraft's, scaled for the density).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weight_coefficient: Option<f64>,
    /// x_cg/R ahead of the mast at this condition (default: the aircraft's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cg_ahead_of_mast: Option<f64>,
    /// z_cg/R below the hub at this condition (default: the aircraft's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cg_below_hub: Option<f64>,
    /// Air density ρ (kg/m³) at this condition's altitude (default: the
    /// aircraft's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub air_density_kg_m3: Option<f64>,
    /// The behaviour-constraint families imposed at this condition, by the name of
    /// their `[constraints]` switch (see [`CONSTRAINT_FAMILIES`]); default: every
    /// family the study enables. A family the study disables cannot be named.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub constraints: Option<Vec<String>>,
}

/// What a multi-condition study minimizes. In TOML: `[objective]` with `kind`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ObjectiveSpec {
    /// ζ_P at one named condition (the paper's objective, at its μ).
    Condition {
        /// The condition's name.
        condition: String,
    },
    /// The largest ζ_P over the conditions (min-max), solved in the bound
    /// formulation: minimize t subject to ζ_P,i ≤ t. (A struct variant without
    /// fields, so that an unknown key next to `kind` is refused.)
    WorstCase {},
    /// Σ_i w_i ζ_P,i over the conditions named (weights ≥ 0, at least one > 0).
    WeightedSum {
        /// w_i by condition name.
        weights: BTreeMap<String, f64>,
    },
}

impl ObjectiveSpec {
    /// The name stored and shown for the kind.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Self::Condition { .. } => "condition",
            Self::WorstCase {} => "worst_case",
            Self::WeightedSum { .. } => "weighted_sum",
        }
    }
}

impl StudySpec {
    /// Whether the study lists its flight conditions (`[[conditions]]`, even one)
    /// rather than giving `[flight]`.
    pub fn has_conditions(&self) -> bool {
        !self.conditions.is_empty()
    }

    /// The study's objective over its conditions: the one given, or the worst
    /// case (a `[flight]` study has none: its objective is ζ_P).
    pub fn objective_over_conditions(&self) -> Option<ObjectiveSpec> {
        if !self.has_conditions() {
            return None;
        }
        Some(
            self.objective
                .clone()
                .unwrap_or(ObjectiveSpec::WorstCase {}),
        )
    }

    /// The position of the condition called `name`.
    pub fn condition_index(&self, name: &str) -> Option<usize> {
        self.conditions.iter().position(|c| c.name == name)
    }

    /// The single-condition study condition `i` is analysed on: `[flight]` with the
    /// condition's μ, the aircraft's C_W, c.g. and density replaced where the
    /// condition gives them (the Lock number scaled with the density, C_W too
    /// unless given: the same aircraft, see [`ConditionSpec`]), and only the
    /// constraint families the condition selects. Its evaluation is an ordinary
    /// single-condition evaluation; with `i` out of range, `None`.
    pub fn at_condition(&self, i: usize) -> Option<StudySpec> {
        let c = self.conditions.get(i)?;
        let mut one = self.clone();
        one.conditions = Vec::new();
        one.objective = None;
        one.flight = Some(super::FlightSpec {
            advance_ratio: c.advance_ratio,
        });
        let ac = &mut one.aircraft;
        if let Some(rho) = c.air_density_kg_m3 {
            let ratio = rho / self.aircraft.air_density_kg_m3;
            one.rotor.lock_number = self.rotor.lock_number * ratio;
            ac.weight_coefficient = self.aircraft.weight_coefficient / ratio;
            ac.air_density_kg_m3 = rho;
        }
        if let Some(w) = c.weight_coefficient {
            ac.weight_coefficient = w;
        }
        if let Some(x) = c.cg_ahead_of_mast {
            ac.cg_ahead_of_mast = x;
        }
        if let Some(z) = c.cg_below_hub {
            ac.cg_below_hub = z;
        }
        one.constraints = self.constraints_at(c);
        Some(one)
    }

    /// The study's `[constraints]` with only the families condition `c` selects
    /// switched on.
    pub(crate) fn constraints_at(&self, c: &ConditionSpec) -> ConstraintsSpec {
        let mut k = self.constraints.clone();
        if let Some(families) = &c.constraints {
            let on = |f: &str| families.iter().any(|n| n == f);
            k.aeroelastic_stability &= on("aeroelastic_stability");
            k.root_flap_bending &= on("root_flap_bending");
            k.root_torsion &= on("root_torsion");
            k.cyclic_response &= on("cyclic_response");
        }
        k
    }

    /// Checks `flight`, `conditions` and `objective` together.
    pub(crate) fn check_conditions(&self) -> Check {
        match (&self.flight, self.conditions.is_empty()) {
            (Some(_), false) => {
                return Err(SpecError::at(
                    "conditions",
                    "the study gives both [flight] and [[conditions]]; give one condition as \
                     [flight] or several as [[conditions]]",
                ));
            }
            (None, true) => {
                return Err(SpecError::at(
                    "flight",
                    "missing: give the flight condition as [flight] (advance_ratio) or a \
                     non-empty list [[conditions]]",
                ));
            }
            (Some(f), true) => {
                f.check("flight")?;
                if self.objective.is_some() {
                    return Err(SpecError::at(
                        "objective",
                        "a study with one [flight] condition minimizes its ζ_P; [objective] \
                         chooses among [[conditions]]",
                    ));
                }
                return Ok(());
            }
            (None, false) => {}
        }
        if self.conditions.len() > MAX_CONDITIONS {
            return Err(SpecError::at(
                "conditions",
                format!(
                    "{} conditions; at most {MAX_CONDITIONS} are allowed",
                    self.conditions.len()
                ),
            ));
        }
        if self.sweep.is_some() {
            return Err(SpecError::at(
                "sweep",
                "a sweep evaluates one flight condition: give it as [flight], not [[conditions]]",
            ));
        }
        for (i, c) in self.conditions.iter().enumerate() {
            self.check_condition(i, c, &index("conditions", i))?;
            if let Some(j) = self.conditions[..i].iter().position(|o| o.name == c.name) {
                return Err(SpecError::at(
                    join(&index("conditions", i), "name"),
                    format!(
                        "{:?} is the name of conditions[{j}] too; names must be unique",
                        c.name
                    ),
                ));
            }
            if let Some(j) = self.conditions[..i].iter().position(|o| same_state(o, c)) {
                return Err(SpecError::at(
                    index("conditions", i),
                    format!(
                        "the same flight condition as conditions[{j}] ({:?}); each condition must differ",
                        self.conditions[j].name
                    ),
                ));
            }
        }
        match &self.objective {
            None | Some(ObjectiveSpec::WorstCase {}) => Ok(()),
            Some(ObjectiveSpec::Condition { condition }) => {
                self.known_condition("objective.condition", condition)
            }
            Some(ObjectiveSpec::WeightedSum { weights }) => {
                if weights.is_empty() {
                    return Err(SpecError::at(
                        "objective.weights",
                        "empty: give a weight for at least one condition",
                    ));
                }
                for (name, &w) in weights {
                    let p = join("objective.weights", name);
                    self.known_condition(&p, name)?;
                    check::within(&p, w, 0.0, 1e6)?;
                }
                if weights.values().all(|&w| w == 0.0) {
                    return Err(SpecError::at(
                        "objective.weights",
                        "every weight is 0; at least one must be positive",
                    ));
                }
                Ok(())
            }
        }
    }

    fn known_condition(&self, path: &str, name: &str) -> Check {
        if self.condition_index(name).is_some() {
            return Ok(());
        }
        let names: Vec<&str> = self.conditions.iter().map(|c| c.name.as_str()).collect();
        Err(SpecError::at(
            path,
            format!(
                "no condition named {name:?}; the study's conditions are {}",
                names.join(", ")
            ),
        ))
    }

    fn check_condition(&self, i: usize, c: &ConditionSpec, path: &str) -> Check {
        check::identifier(&join(path, "name"), &c.name)?;
        check::within(&join(path, "advance_ratio"), c.advance_ratio, 0.0, 0.5)?;
        if let Some(w) = c.weight_coefficient {
            check::above_up_to(&join(path, "weight_coefficient"), w, 0.0, 0.05)?;
        }
        if let Some(x) = c.cg_ahead_of_mast {
            check::within(&join(path, "cg_ahead_of_mast"), x, -1.0, 1.0)?;
        }
        if let Some(z) = c.cg_below_hub {
            check::within(&join(path, "cg_below_hub"), z, -1.0, 2.0)?;
        }
        if let Some(rho) = c.air_density_kg_m3 {
            check::above_up_to(&join(path, "air_density_kg_m3"), rho, 0.0, 2.0)?;
        }
        if let Some(families) = &c.constraints {
            if self.analysis.is_external() {
                return Err(SpecError::at(
                    join(path, "constraints"),
                    "an external analysis returns its own constraints at every condition; \
                     selecting families is for the built-in analysis",
                ));
            }
            let k = &self.constraints;
            let enabled = [
                k.aeroelastic_stability,
                k.root_flap_bending,
                k.root_torsion,
                k.cyclic_response,
            ];
            for (j, f) in families.iter().enumerate() {
                let p = index(&join(path, "constraints"), j);
                let Some(pos) = CONSTRAINT_FAMILIES.iter().position(|n| n == f) else {
                    return Err(SpecError::at(
                        p,
                        format!(
                            "{f:?} is not a constraint family; use one of {}",
                            CONSTRAINT_FAMILIES.join(", ")
                        ),
                    ));
                };
                if !enabled[pos] {
                    return Err(SpecError::at(
                        p,
                        format!(
                            "{f:?} is switched off in [constraints]; switch it on to impose it"
                        ),
                    ));
                }
                if families[..j].contains(f) {
                    return Err(SpecError::at(p, format!("{f:?} is listed twice")));
                }
            }
        }
        // The condition's own study must be valid (the scaled Lock number and C_W
        // inside their ranges).
        if let Some(one) = self.at_condition(i)
            && let Err(e) = one.rotor.check("rotor").and(one.aircraft.check("aircraft"))
        {
            return Err(SpecError::at(
                path,
                format!("at this condition the study is not valid: {e}"),
            ));
        }
        Ok(())
    }
}

/// Whether two conditions describe the same flight state (names aside).
fn same_state(a: &ConditionSpec, b: &ConditionSpec) -> bool {
    a.advance_ratio == b.advance_ratio
        && a.weight_coefficient == b.weight_coefficient
        && a.cg_ahead_of_mast == b.cg_ahead_of_mast
        && a.cg_below_hub == b.cg_below_hub
        && a.air_density_kg_m3 == b.air_density_kg_m3
}
