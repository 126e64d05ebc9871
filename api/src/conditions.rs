//! One design's evaluation over several flight conditions, from each condition's
//! own evaluation: the `combine` stage of the job graph. Data only, no physics:
//! each condition's evaluation is an ordinary one-condition evaluation of the
//! study [`StudySpec::at_condition`] gives.
//!
//! - constraints: condition by condition in the study's order, each named
//!   `name@condition`;
//! - objective: ζ_P at the named condition, the largest ζ_P (worst case), or
//!   Σ w_i ζ_P,i ([`ObjectiveSpec`]); every condition's ζ_P is kept in
//!   [`Evaluation::condition_objectives`];
//! - restoration objective (n̈(2 s)): the largest over the conditions that impose
//!   the cyclic-response constraint, and the design needs restoration when any of
//!   them does;
//! - diagnostics: `{"objective_kind", "needs_restoration", "conditions": [{"name",
//!   "advance_ratio", "objective", "feasible", "restoration_objective",
//!   "diagnostics"}]}`, each condition's diagnostics whole.

use serde_json::json;

use crate::design::{ConstraintValue, Evaluation};
use crate::study::{AnalysisChoice, ObjectiveSpec, StudySpec};

/// Why the conditions' evaluations do not make the study's evaluation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CombineError {
    /// The study gives `[flight]`: there is nothing to combine.
    #[error("the study has one [flight] condition; only a study with [[conditions]] combines")]
    NotMultiCondition,
    /// Not one evaluation per condition.
    #[error("{got} condition evaluations; the study has {expected} conditions")]
    Count { got: usize, expected: usize },
    /// A condition's evaluation has other constraints than its study.
    #[error("condition {condition:?}: {reason}")]
    Constraints { condition: String, reason: String },
}

/// Whether one condition's evaluation `e` (of the one-condition study `one`) lacks
/// the inflexion of n̈ that the restoration phase cures: the analysis says so in
/// its diagnostics (`needs_restoration`, or an external one's `no_inflexion`), or
/// else T_F sits at the no-inflexion value.
pub fn needs_restoration(one: &StudySpec, e: &Evaluation) -> bool {
    for key in ["needs_restoration", "no_inflexion"] {
        if let Some(b) = e.diagnostics.get(key).and_then(|v| v.as_bool()) {
            return b;
        }
    }
    if matches!(one.analysis, AnalysisChoice::External(_)) || !one.constraints.cyclic_response {
        return false;
    }
    let c = &one.constraints;
    let at_no_inflexion = c.t_f_no_inflexion_s / c.t_f_limit_s - 1.0;
    e.constraint("t_f")
        .is_some_and(|g| g >= at_no_inflexion - 1e-12)
}

/// Condition `i`'s own evaluation, as it was before [`combine`]: its objective,
/// its constraints without the `@condition` suffix, its restoration objective and
/// diagnostics. `None` when `e` has no such condition.
pub fn condition_evaluation(spec: &StudySpec, e: &Evaluation, i: usize) -> Option<Evaluation> {
    let c = spec.conditions.get(i)?;
    let detail = e.diagnostics["conditions"].get(i)?;
    let at = format!("@{}", c.name);
    let constraints = e
        .constraints
        .iter()
        .filter_map(|k| {
            k.name.strip_suffix(&at).map(|n| ConstraintValue {
                name: n.to_string(),
                value: k.value,
            })
        })
        .collect();
    Some(Evaluation::new(
        detail["objective"].as_f64()?,
        constraints,
        detail["restoration_objective"].as_f64(),
        detail["diagnostics"].clone(),
        spec.optimizer.feasibility_tolerance,
    ))
}

/// The design's evaluation from its conditions' evaluations, in the study's order.
pub fn combine(spec: &StudySpec, evaluations: &[Evaluation]) -> Result<Evaluation, CombineError> {
    let objective_kind = spec
        .objective_over_conditions()
        .ok_or(CombineError::NotMultiCondition)?;
    if evaluations.len() != spec.conditions.len() {
        return Err(CombineError::Count {
            got: evaluations.len(),
            expected: spec.conditions.len(),
        });
    }
    let mut constraints = Vec::new();
    let mut objectives = Vec::new();
    let mut restoration: Option<f64> = None;
    let mut restore = false;
    let mut details = Vec::new();
    for (i, (c, e)) in spec.conditions.iter().zip(evaluations).enumerate() {
        let one = spec
            .at_condition(i)
            .ok_or(CombineError::NotMultiCondition)?;
        let names = one.behaviour_constraint_names();
        let got: Vec<&str> = e.constraints.iter().map(|k| k.name.as_str()).collect();
        if got != names {
            return Err(CombineError::Constraints {
                condition: c.name.clone(),
                reason: format!(
                    "constraints [{}], its study has [{}]",
                    got.join(", "),
                    names.join(", ")
                ),
            });
        }
        constraints.extend(e.constraints.iter().map(|k| ConstraintValue {
            name: format!("{}@{}", k.name, c.name),
            value: k.value,
        }));
        objectives.push(ConstraintValue {
            name: c.name.clone(),
            value: e.objective,
        });
        if one.constraints.cyclic_response || one.analysis.is_external() {
            if let Some(r) = e.restoration_objective {
                restoration = Some(restoration.map_or(r, |m| m.max(r)));
            }
            restore |= needs_restoration(&one, e);
        }
        details.push(json!({
            "name": c.name,
            "advance_ratio": c.advance_ratio,
            "objective": e.objective,
            "feasible": e.feasible,
            "restoration_objective": e.restoration_objective,
            "diagnostics": e.diagnostics,
        }));
    }
    let value = |name: &str| {
        objectives
            .iter()
            .find(|o| o.name == name)
            .map_or(f64::NAN, |o| o.value)
    };
    let objective = match &objective_kind {
        ObjectiveSpec::Condition { condition } => value(condition),
        ObjectiveSpec::WorstCase {} => objectives
            .iter()
            .map(|o| o.value)
            .fold(f64::NEG_INFINITY, f64::max),
        ObjectiveSpec::WeightedSum { weights } => {
            weights.iter().map(|(name, w)| w * value(name)).sum()
        }
    };
    let diagnostics = json!({
        "objective_kind": objective_kind.kind_name(),
        "needs_restoration": restore,
        "conditions": details,
    });
    let mut out = Evaluation::new(
        objective,
        constraints,
        restoration,
        diagnostics,
        spec.optimizer.feasibility_tolerance,
    );
    out.condition_objectives = objectives;
    Ok(out)
}
