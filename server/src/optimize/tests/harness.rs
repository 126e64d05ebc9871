//! A test harness that drives `step` with analytic functions in place of the analyses:
//! every proposed design is evaluated at once and appended to the history.

use nalgebra::DVector;

use super::problems::Analytic;
use crate::optimize::nlp::Nlp;
use crate::optimize::{Evaluated, FinishReason, Outcome, Problem, Proposal, Variable, step};

/// How one design's restoration quantities are computed.
pub type Restoration = fn(&[f64]) -> (f64, bool);

/// The history of a finished run.
pub struct Run {
    pub history: Vec<Evaluated>,
    pub finish: FinishReason,
}

impl Run {
    /// Index of the first design whose best-feasible-so-far objective is within `tol`
    /// of `f_star` (evaluations counted from 1).
    pub fn evaluations_to(&self, f_star: f64, tol: f64, feasibility: f64) -> Option<usize> {
        self.history
            .iter()
            .position(|e| match &e.outcome {
                Outcome::Ok {
                    objective,
                    constraints,
                    ..
                } => constraints.iter().all(|g| *g <= feasibility) && *objective <= f_star + tol,
                _ => false,
            })
            .map(|i| i + 1)
    }
}

/// Evaluates one design of `p`.
pub fn evaluate(p: &Analytic, x: &[f64], restoration: Option<Restoration>) -> Outcome {
    let v = DVector::from_vec(x.to_vec());
    let (restoration_objective, needs_restoration) = match restoration {
        Some(r) => {
            let (value, needs) = r(x);
            (Some(value), needs)
        }
        None => (None, false),
    };
    Outcome::Ok {
        objective: p.objective(&v),
        constraints: p.constraints(&v).iter().copied().collect(),
        restoration_objective,
        needs_restoration,
        objective_terms: Vec::new(),
    }
}

/// Runs `step` to the end.
pub fn run(problem: &Problem, p: &Analytic, restoration: Option<Restoration>) -> Run {
    run_with_failures(problem, p, restoration, |_| false)
}

/// Runs `step` to the end; designs where `fails` holds come back as failed analyses.
pub fn run_with_failures(
    problem: &Problem,
    p: &Analytic,
    restoration: Option<Restoration>,
    fails: fn(&[f64]) -> bool,
) -> Run {
    let mut history: Vec<Evaluated> = Vec::new();
    for _ in 0..1000 {
        match step(problem, &history).expect("step") {
            Proposal::Designs { designs } => {
                for d in designs {
                    // Side constraints and move limits hold for every proposal.
                    for (v, b) in d.variables.iter().zip(&d.report.bounds) {
                        assert!(
                            *v >= b.lower - 1e-12 && *v <= b.upper + 1e-12,
                            "{v} outside {b:?}"
                        );
                    }
                    for (v, (lo, hi)) in d.variables.iter().zip(p.lower.iter().zip(&p.upper)) {
                        assert!(v >= lo && v <= hi, "{v} outside side bounds");
                    }
                    let outcome = if fails(&d.variables) {
                        Outcome::Failed {
                            reason: "analysis did not converge".into(),
                        }
                    } else {
                        evaluate(p, &d.variables, restoration)
                    };
                    history.push(Evaluated {
                        index: history.len() as u32,
                        variables: d.variables,
                        origin: d.origin,
                        outcome,
                    });
                }
            }
            Proposal::Wait { waiting_for } => {
                panic!("nothing pending, yet asked to wait for {waiting_for:?}")
            }
            Proposal::Finished { reason, .. } => {
                return Run {
                    history,
                    finish: reason,
                };
            }
        }
    }
    panic!("no finish in 1000 steps");
}

/// A study problem over `p`'s variables with baseline `x0` and `p`'s side bounds
/// (finite ones; infinite bounds become ±1e6).
pub fn problem_for(p: &Analytic, x0: &[f64]) -> Problem {
    let vars = (0..p.n)
        .map(|i| {
            let lo = if p.lower[i].is_finite() {
                p.lower[i]
            } else {
                -1e6
            };
            let hi = if p.upper[i].is_finite() {
                p.upper[i]
            } else {
                1e6
            };
            let mut v = Variable::new(format!("x{}", i + 1), x0[i], lo, hi);
            v.scale = x0[i].abs().max(1.0);
            v
        })
        .collect();
    Problem::new(vars, p.m)
}
