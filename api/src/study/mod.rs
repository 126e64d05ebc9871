//! The study specification: the one input a user writes, as a TOML study file or a
//! JSON request body. A `StudySpec` that deserializes is a valid study.

mod aircraft;
mod check;
mod conditions;
mod constraints;
mod numerics;
mod optimizer;
mod parameters;
mod parse;
mod rotor;
mod sweep;
mod sweep_designs;
mod variables;

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

pub use aircraft::{AircraftSpec, FlightSpec, FuselageSpec, MAX_POLYNOMIAL_COEFFICIENTS, TailSpec};
pub use conditions::{CONSTRAINT_FAMILIES, ConditionSpec, MAX_CONDITIONS, ObjectiveSpec};
pub use constraints::{
    AnalysisChoice, ConstraintsSpec, ExternalAnalysis, LinearConstraint, TfMethod,
};
pub use numerics::{FiniteDifferenceSteps, NumericsSpec};
pub use optimizer::{
    GeneratedStart, MoveLimitStage, MoveLimits, OptimizerSpec, Restoration, StartingSet,
};
pub use parameters::is_parameter_path;
pub use rotor::{RotorSpec, SectionDistribution, SectionProperties, TunedSections};
pub use sweep::{MAX_SWEEP_DESIGNS, SweepDesign, SweepKind, SweepParameter, SweepSpec};
pub use sweep_designs::SplitMix64;
pub use variables::{Bounds, DesignVariable, VariableTarget};

use crate::error::SpecError;

/// A complete, valid design study.
///
/// On input the design variables, constraints, analysis, numerics and optimizer
/// settings may be left out (their defaults apply).
///
/// Built by [`StudySpec::from_toml_str`], [`StudySpec::from_json_str`] or serde
/// (`Deserialize` reads the unchecked shape, then validates). Fields are public for
/// reading; code that builds or edits a spec by hand should call
/// [`StudySpec::validate`] before using it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(try_from = "RawStudySpec")]
pub struct StudySpec {
    /// Short human name of the study (1 to 200 characters).
    pub name: String,
    /// Free text.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// The rotor.
    pub rotor: RotorSpec,
    /// The aircraft.
    pub aircraft: AircraftSpec,
    /// The flight condition, when the study has one (`[flight]`); otherwise the
    /// study lists its `conditions`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flight: Option<FlightSpec>,
    /// Several named flight conditions (`[[conditions]]`) instead of `[flight]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    #[cfg_attr(feature = "schema", schema(required = false))]
    pub conditions: Vec<ConditionSpec>,
    /// What a study with `conditions` minimizes (default: the worst case); not
    /// given with `[flight]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub objective: Option<ObjectiveSpec>,
    /// The design variables D_1..D_N, in this order everywhere.
    #[cfg_attr(feature = "schema", schema(required = false))]
    pub design_variables: Vec<DesignVariable>,
    /// The behaviour constraints.
    #[cfg_attr(feature = "schema", schema(required = false))]
    pub constraints: ConstraintsSpec,
    /// Built-in or external analysis.
    #[cfg_attr(feature = "schema", schema(required = false))]
    pub analysis: AnalysisChoice,
    /// Numerical settings of the analysis.
    #[cfg_attr(feature = "schema", schema(required = false))]
    pub numerics: NumericsSpec,
    /// Optimizer settings (not used by a sweep).
    #[cfg_attr(feature = "schema", schema(required = false))]
    pub optimizer: OptimizerSpec,
    /// The designs given up front: when present the study is a sweep and the
    /// optimizer is not used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepSpec>,
}

/// The unchecked shape of a study, as serde reads it; exists so that
/// `Deserialize for StudySpec` can validate.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawStudySpec {
    name: String,
    #[serde(default)]
    description: Option<String>,
    rotor: RotorSpec,
    aircraft: AircraftSpec,
    #[serde(default)]
    flight: Option<FlightSpec>,
    #[serde(default)]
    conditions: Vec<ConditionSpec>,
    #[serde(default)]
    objective: Option<ObjectiveSpec>,
    #[serde(default)]
    design_variables: Vec<DesignVariable>,
    #[serde(default)]
    constraints: ConstraintsSpec,
    #[serde(default)]
    analysis: AnalysisChoice,
    #[serde(default)]
    numerics: NumericsSpec,
    #[serde(default)]
    optimizer: OptimizerSpec,
    #[serde(default)]
    sweep: Option<SweepSpec>,
}

impl TryFrom<RawStudySpec> for StudySpec {
    type Error = SpecError;

    fn try_from(r: RawStudySpec) -> Result<Self, SpecError> {
        let spec = StudySpec {
            name: r.name,
            description: r.description,
            rotor: r.rotor,
            aircraft: r.aircraft,
            flight: r.flight,
            conditions: r.conditions,
            objective: r.objective,
            design_variables: r.design_variables,
            constraints: r.constraints,
            analysis: r.analysis,
            numerics: r.numerics,
            optimizer: r.optimizer,
            sweep: r.sweep,
        };
        spec.validate()?;
        Ok(spec)
    }
}

impl StudySpec {
    /// Parses and validates a TOML study file. Syntax errors carry their line.
    pub fn from_toml_str(s: &str) -> Result<Self, SpecError> {
        parse::from_toml_str(s)
    }

    /// Parses and validates a JSON study (a REST request body).
    pub fn from_json_str(s: &str) -> Result<Self, SpecError> {
        parse::from_json_str(s)
    }

    /// The study as TOML (same content as the file it came from, without comments).
    pub fn to_toml_string(&self) -> Result<String, SpecError> {
        toml::to_string(self).map_err(|e| SpecError::document(e.to_string()))
    }

    /// Checks every rule a parsed study satisfies; the first failure is returned.
    pub fn validate(&self) -> Result<(), SpecError> {
        let n = self.name.chars().count();
        if n == 0 || n > 200 || self.name.trim().is_empty() {
            return Err(SpecError::at(
                "name",
                format!("{n} characters; give a study name of 1 to 200 characters"),
            ));
        }
        // Names and descriptions go to terminals, logs, CSV and HTML: no control
        // characters (NUL, escape sequences, line breaks in a name).
        if let Some(c) = self.name.chars().find(|c| c.is_control()) {
            return Err(SpecError::at(
                "name",
                format!("contains the control character {c:?}; use printable characters only"),
            ));
        }
        if let Some(c) = self.description.as_deref().and_then(|d| {
            d.chars()
                .find(|c| c.is_control() && !matches!(c, '\n' | '\t'))
        }) {
            return Err(SpecError::at(
                "description",
                format!(
                    "contains the control character {c:?}; only line breaks and tabs are allowed"
                ),
            ));
        }
        self.rotor.check("rotor")?;
        self.aircraft.check("aircraft")?;
        self.check_conditions()?;
        self.analysis.check("analysis")?;
        variables::check_all(
            &self.design_variables,
            "design_variables",
            self.analysis.is_external(),
        )?;
        self.constraints
            .check("constraints", &self.design_variables)?;
        self.numerics.check("numerics")?;
        self.optimizer.check("optimizer", &self.design_variables)?;
        match &self.sweep {
            Some(s) => sweep::check(s, self, "sweep"),
            None => Ok(()),
        }
    }

    /// Whether the study is a sweep (its designs given up front, no optimizer).
    pub fn is_sweep(&self) -> bool {
        self.sweep.is_some()
    }

    /// The most designs the study evaluates: a sweep's design count, else the
    /// optimizer's `max_designs`.
    pub fn design_budget(&self) -> usize {
        match &self.sweep {
            Some(s) => s.design_count(),
            None => self.optimizer.max_designs as usize,
        }
    }

    /// The design variable called `name`.
    pub fn variable(&self, name: &str) -> Option<&DesignVariable> {
        self.design_variables.iter().find(|v| v.name == name)
    }

    /// The baseline design (design 0 of a generated starting set): every variable at
    /// its baseline value, by name.
    pub fn baseline_design(&self) -> BTreeMap<String, f64> {
        self.design_variables
            .iter()
            .map(|v| (v.name.clone(), v.baseline))
            .collect()
    }

    /// Names of the behaviour constraints g ≤ 0 an evaluation returns, in order:
    /// built-in: `zeta_1`..`zeta_m` (Eq. 5, m = `numerics.modes`), `root_flap_bending`
    /// (Eq. 6), `root_torsion` (Eq. 7), `t_f` (Eq. 8), each only if enabled;
    /// external: `g_1`..`g_n`. Linear constraints are the optimizer's, not listed.
    /// With `conditions`: each condition's names as `name@condition`, condition by
    /// condition in the study's order.
    pub fn behaviour_constraint_names(&self) -> Vec<String> {
        if self.has_conditions() {
            return self
                .conditions
                .iter()
                .flat_map(|c| {
                    self.constraint_names_with(&self.constraints_at(c))
                        .into_iter()
                        .map(move |n| format!("{n}@{}", c.name))
                })
                .collect();
        }
        self.constraint_names_with(&self.constraints)
    }

    /// The names of one condition's constraints with the switches `c`.
    fn constraint_names_with(&self, c: &ConstraintsSpec) -> Vec<String> {
        match &self.analysis {
            AnalysisChoice::External(e) => (1..=e.constraints).map(|k| format!("g_{k}")).collect(),
            AnalysisChoice::Builtin => {
                let mut names = Vec::new();
                if c.aeroelastic_stability {
                    names.extend((1..=self.numerics.modes).map(|k| format!("zeta_{k}")));
                }
                if c.root_flap_bending {
                    names.push("root_flap_bending".into());
                }
                if c.root_torsion {
                    names.push("root_torsion".into());
                }
                if c.cyclic_response {
                    names.push("t_f".into());
                }
                names
            }
        }
    }
}
