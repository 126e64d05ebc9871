//! The study spec as the optimizer sees it: `StudySpec` → `optimize::Problem`, and an
//! `Evaluation` → `optimize::Outcome`.
//!
//! The spec's linear constraints Σ c_j D_j ≤ upper are evaluated here, exactly, and
//! appended to the behaviour constraints: the optimizer sees `behaviour + linear`
//! constraints and fits every one of them.

use rotor_api::study::{ObjectiveSpec, StartingSet};
use rotor_api::{DesignPhase, Evaluation, StudyPhase, StudySpec};

use crate::optimize::{
    Funnel, MoveLimitStage, MoveLimits, Origin, Outcome, Phase, Problem, RestorationSettings,
    StartingSetMode, StopRules, Variable,
};

/// The optimizer problem of a study.
pub fn problem(spec: &StudySpec) -> Problem {
    let vars = &spec.design_variables;
    let variables = vars
        .iter()
        .map(|v| Variable {
            name: v.name.clone(),
            baseline: v.baseline,
            lower: v.bounds.lower,
            upper: v.bounds.upper,
            scale: v.scale,
        })
        .collect();
    let absolute = |m: &std::collections::BTreeMap<String, f64>| -> Vec<Option<f64>> {
        if m.is_empty() {
            Vec::new()
        } else {
            vars.iter().map(|v| m.get(&v.name).copied()).collect()
        }
    };
    let o = &spec.optimizer;
    let move_limits = MoveLimits {
        relative: o.move_limits.relative,
        absolute: absolute(&o.move_limits.absolute),
        // The spec's rule: ±relative × max(|D_j|, s_j).
        floor_fraction: 1.0,
        schedule: o
            .move_limits
            .schedule
            .iter()
            .map(|s| MoveLimitStage {
                from_design: s.from_design,
                relative: s.relative,
                absolute: absolute(&s.absolute),
            })
            .collect(),
    };
    let starting_set = match &o.starting_set {
        StartingSet::Generated(g) => StartingSetMode::Generated {
            perturbation: g.perturbation,
            d1: None,
            alpha_move_limit: g.alpha_move_limit,
        },
        StartingSet::Given(designs) => StartingSetMode::Given {
            designs: designs
                .iter()
                .map(|d| vars.iter().map(|v| d[&v.name]).collect())
                .collect(),
        },
    };
    let mut p = Problem::new(variables, constraint_names(spec).len());
    p.move_limits = move_limits;
    p.starting_set = starting_set;
    p.restoration = RestorationSettings {
        enabled: o.restoration.enabled,
        enter_after: o.restoration.after_designs,
        designs: o.restoration.designs,
    };
    p.stop = StopRules {
        max_designs: o.max_designs,
        // The spec's tolerance is absolute (objective units).
        delfun: 0.0,
        dabfun: o.objective_tolerance,
        itrm: o.stall_designs,
    };
    p.feasibility_tolerance = o.feasibility_tolerance;
    if let Some(ObjectiveSpec::WorstCase {}) = spec.objective_over_conditions() {
        p.objective_terms = spec.conditions.len();
    }
    p.funnel = if o.funnel {
        Funnel::Margin {
            margin: 0.0,
            fit_error_factor: 1.0,
        }
    } else {
        Funnel::Off
    };
    p
}

/// Names of every constraint the optimizer sees: the behaviour constraints, then the
/// linear ones (by their names).
pub fn constraint_names(spec: &StudySpec) -> Vec<String> {
    let mut names = spec.behaviour_constraint_names();
    names.extend(spec.constraints.linear.iter().map(|c| c.name.clone()));
    names
}

/// g of each linear constraint at `variables` (spec order): Σ c_j D_j − upper.
pub fn linear_values(spec: &StudySpec, variables: &[f64]) -> Vec<f64> {
    spec.constraints
        .linear
        .iter()
        .map(|c| {
            let sum: f64 = spec
                .design_variables
                .iter()
                .zip(variables)
                .map(|(v, &x)| c.coefficients.get(&v.name).copied().unwrap_or(0.0) * x)
                .sum();
            sum - c.upper
        })
        .collect()
}

/// Why an analysis output cannot be used as the design's evaluation.
#[derive(Debug, thiserror::Error)]
pub enum EvaluationError {
    #[error("the analysis output is not an evaluation: {0}")]
    Shape(String),
    #[error("the analysis returned {got} constraints, the study expects {expected} ({names})")]
    Count {
        got: usize,
        expected: usize,
        names: String,
    },
    #[error("the analysis returned constraint {got:?} where the study expects {expected:?}")]
    Name { got: String, expected: String },
    #[error("the analysis returned a non-finite {0}")]
    NonFinite(String),
    #[error(
        "the analysis returned {what} = {value:e}, beyond the bound ±{MAX_MAGNITUDE:e} on any reported value"
    )]
    TooLarge { what: String, value: f64 },
}

impl EvaluationError {
    /// Whether the output is not an evaluation of this study at all (its shape,
    /// its constraints' number or names), which the coordinator refuses (422, a
    /// failed attempt of the job); the other errors are values an analysis did
    /// return, which fail the design with the reason.
    pub fn is_malformed(&self) -> bool {
        matches!(
            self,
            Self::Shape(_) | Self::Count { .. } | Self::Name { .. }
        )
    }
}

/// The largest magnitude an analysis may report for the objective, a constraint
/// or the restoration objective. A larger value is taken for a failed analysis
/// (the design fails with the reason; the study goes on): no physical ζ_P, g or
/// n̈ comes near it, and the optimizer squares and sums these values (least
/// squares, the subproblem's scaling), which must stay far from overflow
/// (1e15² · 1e3 terms is 1e33, against f64's 1.8e308).
pub const MAX_MAGNITUDE: f64 = 1e15;

/// The value, if finite and within [`MAX_MAGNITUDE`].
fn bounded(what: impl Into<String>, value: f64) -> Result<f64, EvaluationError> {
    if !value.is_finite() {
        Err(EvaluationError::NonFinite(what.into()))
    } else if value.abs() > MAX_MAGNITUDE {
        Err(EvaluationError::TooLarge {
            what: what.into(),
            value,
        })
    } else {
        Ok(value)
    }
}

/// A checked evaluation: every constraint value (behaviour then linear), feasibility.
#[derive(Debug, Clone)]
pub struct Checked {
    pub evaluation: Evaluation,
    pub constraints: Vec<f64>,
    pub feasible: bool,
}

/// Checks an analysis output against the study and adds the linear constraints.
pub fn check_evaluation(
    spec: &StudySpec,
    variables: &[f64],
    output: &serde_json::Value,
) -> Result<Checked, EvaluationError> {
    let evaluation: Evaluation = serde_json::from_value(output.clone())
        .map_err(|e| EvaluationError::Shape(e.to_string()))?;
    let names = spec.behaviour_constraint_names();
    if evaluation.constraints.len() != names.len() {
        return Err(EvaluationError::Count {
            got: evaluation.constraints.len(),
            expected: names.len(),
            names: names.join(", "),
        });
    }
    for (c, n) in evaluation.constraints.iter().zip(&names) {
        if &c.name != n {
            return Err(EvaluationError::Name {
                got: c.name.clone(),
                expected: n.clone(),
            });
        }
        bounded(format!("constraint {n}"), c.value)?;
    }
    bounded("objective", evaluation.objective)?;
    let conditions: Vec<&str> = spec.conditions.iter().map(|c| c.name.as_str()).collect();
    if evaluation.condition_objectives.len() != conditions.len() {
        return Err(EvaluationError::Count {
            got: evaluation.condition_objectives.len(),
            expected: conditions.len(),
            names: format!("condition objectives {}", conditions.join(", ")),
        });
    }
    for (c, n) in evaluation.condition_objectives.iter().zip(&conditions) {
        if c.name != *n {
            return Err(EvaluationError::Name {
                got: c.name.clone(),
                expected: n.to_string(),
            });
        }
        bounded(format!("objective at {n}"), c.value)?;
    }
    if let Some(r) = evaluation.restoration_objective {
        bounded("restoration objective", r)?;
    }
    let mut constraints: Vec<f64> = evaluation.constraints.iter().map(|c| c.value).collect();
    constraints.extend(linear_values(spec, variables));
    let tol = spec.optimizer.feasibility_tolerance;
    let feasible = constraints.iter().all(|&g| g <= tol);
    Ok(Checked {
        evaluation,
        constraints,
        feasible,
    })
}

/// The optimizer's outcome of an evaluated design.
pub fn outcome(spec: &StudySpec, checked: &Checked) -> Outcome {
    Outcome::Ok {
        objective: checked.evaluation.objective,
        constraints: checked.constraints.clone(),
        restoration_objective: checked.evaluation.restoration_objective,
        needs_restoration: needs_restoration(spec, &checked.evaluation),
        objective_terms: objective_terms(spec, &checked.evaluation),
    }
}

/// Each condition's objective (ζ_P, in the study's order): stored with the design
/// and shown side by side; the terms a worst-case objective's bound formulation
/// fits (`Problem::objective_terms`). Empty for a one-condition study.
pub fn objective_terms(spec: &StudySpec, e: &Evaluation) -> Vec<f64> {
    if spec.has_conditions() {
        e.condition_objectives.iter().map(|c| c.value).collect()
    } else {
        Vec::new()
    }
}

/// Whether the design has no inflexion of n̈ (T_F was set to the no-inflexion value),
/// which is what the restoration phase cures. The built-in analysis says so itself
/// with a boolean `needs_restoration` in its diagnostics (an external one may use
/// `no_inflexion`); otherwise T_F at the no-inflexion value decides.
///
/// A study with `[[conditions]]`: its combined evaluation carries the flag, set when
/// any condition needs restoration (`rotor_api::conditions::combine`).
pub use rotor_api::conditions::needs_restoration;

/// The wire phase of a design from its optimizer origin (`sweep` for every design
/// of a sweep study).
pub fn design_phase(index: u32, origin: &Origin, spec: &StudySpec) -> DesignPhase {
    if spec.is_sweep() {
        return DesignPhase::Sweep;
    }
    match origin.phase {
        Phase::StartingSet
            if index == 0 && matches!(spec.optimizer.starting_set, StartingSet::Generated(_)) =>
        {
            DesignPhase::Baseline
        }
        Phase::StartingSet | Phase::Repair => DesignPhase::StartingSet,
        Phase::Main => DesignPhase::Optimization,
        Phase::Restoration => DesignPhase::Restoration,
        Phase::External => DesignPhase::User,
    }
}

/// The study's phase from the phase of its latest design.
pub fn study_phase(phase: Phase) -> StudyPhase {
    match phase {
        Phase::StartingSet | Phase::Repair => StudyPhase::StartingSet,
        Phase::Main | Phase::External => StudyPhase::Main,
        Phase::Restoration => StudyPhase::Restoration,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rotor_api::study::LinearConstraint;
    use serde_json::json;

    fn case1() -> StudySpec {
        StudySpec::from_toml_str(include_str!("../../studies/case1-soft-inplane.toml")).unwrap()
    }

    fn output(spec: &StudySpec, g: f64, t_f: f64) -> serde_json::Value {
        let constraints: Vec<_> = spec
            .behaviour_constraint_names()
            .into_iter()
            .map(|n| {
                let value = if n == "t_f" { t_f } else { g };
                json!({"name": n, "value": value})
            })
            .collect();
        json!({"objective": -0.1, "constraints": constraints, "feasible": g <= 0.0})
    }

    #[test]
    fn given_starting_set_is_passed_in_variable_order() {
        let spec = case1();
        let p = problem(&spec);
        let StartingSet::Given(given) = &spec.optimizer.starting_set else {
            panic!("case 1 gives its starting set")
        };
        let StartingSetMode::Given { designs } = &p.starting_set else {
            panic!("mapped to a given set")
        };
        assert_eq!(designs.len(), given.len());
        for (d, g) in designs.iter().zip(given) {
            for (v, x) in spec.design_variables.iter().zip(d) {
                assert_eq!(*x, g[&v.name]);
            }
        }
        assert_eq!(p.variables.len(), 3);
        assert_eq!(p.constraint_count, spec.behaviour_constraint_names().len());
        assert_eq!(p.stop.max_designs, spec.optimizer.max_designs);
        assert_eq!(p.stop.dabfun, spec.optimizer.objective_tolerance);
    }

    #[test]
    fn linear_constraints_are_evaluated_and_appended() {
        let mut spec = case1();
        // x_A − x_I ≤ 0.01: at x_A = 0.05, x_I = 0.02, g = 0.05 − 0.02 − 0.01 = 0.02.
        spec.constraints.linear.push(LinearConstraint {
            name: "cg_ahead".into(),
            coefficients: [("x_a".to_string(), 1.0), ("x_i".to_string(), -1.0)].into(),
            upper: 0.01,
        });
        spec.validate().unwrap();
        let order: Vec<&str> = spec
            .design_variables
            .iter()
            .map(|v| v.name.as_str())
            .collect();
        let vars: Vec<f64> = order
            .iter()
            .map(|n| match *n {
                "x_a" => 0.05,
                "x_i" => 0.02,
                _ => 1.0,
            })
            .collect();
        let g = linear_values(&spec, &vars);
        assert_eq!(g.len(), 1);
        assert!((g[0] - 0.02).abs() < 1e-15);
        let names = constraint_names(&spec);
        assert_eq!(names.last().map(String::as_str), Some("cg_ahead"));
        let checked = check_evaluation(&spec, &vars, &output(&spec, -1.0, -0.5)).unwrap();
        assert_eq!(checked.constraints.len(), names.len());
        assert!(
            !checked.feasible,
            "the violated linear constraint makes it infeasible"
        );
        assert_eq!(problem(&spec).constraint_count, names.len());
    }

    #[test]
    fn outputs_that_do_not_fit_the_study_are_refused() {
        let spec = case1();
        let vars = vec![1.0, 0.0, 0.0];
        let short = json!({"objective": 0.0, "constraints": [{"name": "zeta_1", "value": 0.0}], "feasible": true});
        assert!(matches!(
            check_evaluation(&spec, &vars, &short),
            Err(EvaluationError::Count { got: 1, .. })
        ));
        assert!(matches!(
            check_evaluation(&spec, &vars, &json!({"objective": "x"})),
            Err(EvaluationError::Shape(_))
        ));
        let mut renamed = output(&spec, 0.0, 0.0);
        renamed["constraints"][0]["name"] = json!("zeta_9");
        assert!(matches!(
            check_evaluation(&spec, &vars, &renamed),
            Err(EvaluationError::Name { .. })
        ));
    }

    #[test]
    fn extreme_values_fail_the_design() {
        let spec = case1();
        let vars = vec![1.0, 0.0, 0.0];
        for bad in [-1e308, 1e300, 1e100, -1e16] {
            let mut o = output(&spec, 0.0, 0.0);
            o["objective"] = json!(bad);
            let e = check_evaluation(&spec, &vars, &o).unwrap_err();
            assert!(
                matches!(&e, EvaluationError::TooLarge { what, .. } if what == "objective"),
                "{e}"
            );
            let e = check_evaluation(&spec, &vars, &output(&spec, bad, 0.0)).unwrap_err();
            assert!(
                matches!(&e, EvaluationError::TooLarge { what, .. } if what.starts_with("constraint")),
                "{e}"
            );
            let mut r = output(&spec, 0.0, 0.0);
            r["restoration_objective"] = json!(bad);
            let e = check_evaluation(&spec, &vars, &r).unwrap_err();
            assert!(e.to_string().contains("restoration objective"), "{e}");
        }
        // At the bound, accepted.
        let mut o = output(&spec, -MAX_MAGNITUDE, MAX_MAGNITUDE);
        o["objective"] = json!(MAX_MAGNITUDE);
        assert!(check_evaluation(&spec, &vars, &o).is_ok());
    }

    #[test]
    fn no_inflexion_means_restoration() {
        let spec = case1();
        let vars = vec![1.0, 0.0, 0.0];
        let c = &spec.constraints;
        // T_F at the no-inflexion value gives g = 5/2 − 1 = 1.5.
        let at = c.t_f_no_inflexion_s / c.t_f_limit_s - 1.0;
        let e = check_evaluation(&spec, &vars, &output(&spec, -1.0, at)).unwrap();
        assert!(needs_restoration(&spec, &e.evaluation));
        let e = check_evaluation(&spec, &vars, &output(&spec, -1.0, 0.2)).unwrap();
        assert!(!needs_restoration(&spec, &e.evaluation));
        // The built-in analysis's own flag wins over the T_F value.
        let mut flagged = e.evaluation.clone();
        flagged.diagnostics = serde_json::json!({ "needs_restoration": true });
        assert!(needs_restoration(&spec, &flagged));
        assert!(matches!(
            outcome(&spec, &e),
            Outcome::Ok {
                needs_restoration: false,
                ..
            }
        ));
    }
}
