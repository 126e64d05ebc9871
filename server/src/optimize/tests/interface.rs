//! The contract with the coordinator: errors for inconsistent input, serde defaults,
//! the design budget, and move limits that change during the study.

use super::harness::{evaluate, problem_for, run, run_with_failures};
use super::problems::ball;
use crate::optimize::{
    Evaluated, FinishReason, MoveLimitStage, Origin, Outcome, Phase, Problem, Proposal, StepError,
    step,
};

fn entry(index: u32, variables: Vec<f64>, outcome: Outcome) -> Evaluated {
    Evaluated {
        index,
        variables,
        origin: Origin::external(),
        outcome,
    }
}

fn ok(g: Vec<f64>) -> Outcome {
    Outcome::Ok {
        objective: 1.0,
        constraints: g,
        restoration_objective: None,
        needs_restoration: false,
        objective_terms: Vec::new(),
    }
}

#[test]
fn inconsistent_histories_are_errors_not_panics() {
    let problem = problem_for(&ball(2), &[0.5, 0.5]);
    let two = |i| entry(i, vec![0.5, 0.5], ok(vec![0.0]));
    assert_eq!(
        step(&problem, &[two(3), two(3)]),
        Err(StepError::DuplicateIndex(3))
    );
    assert!(matches!(
        step(&problem, &[entry(0, vec![0.5], ok(vec![0.0]))]),
        Err(StepError::WrongLength {
            what: "variables",
            expected: 2,
            got: 1,
            ..
        })
    ));
    assert!(matches!(
        step(&problem, &[entry(0, vec![0.5, 0.5], ok(vec![0.0, 1.0]))]),
        Err(StepError::WrongLength {
            what: "constraints",
            expected: 1,
            got: 2,
            ..
        })
    ));
    assert_eq!(
        step(&problem, &[entry(4, vec![0.5, f64::NAN], Outcome::Pending)]),
        Err(StepError::NonFinite(4))
    );
    assert_eq!(
        step(
            &problem,
            &[entry(5, vec![0.5, 0.5], ok(vec![f64::INFINITY]))]
        ),
        Err(StepError::NonFinite(5))
    );
    let mut bad = problem.clone();
    bad.variables[0].lower = 2.0;
    bad.variables[0].upper = 1.0;
    assert!(matches!(step(&bad, &[]), Err(StepError::InvalidProblem(_))));
    let mut empty = problem;
    empty.variables.clear();
    assert!(matches!(
        step(&empty, &[]),
        Err(StepError::InvalidProblem(_))
    ));
}

#[test]
fn problem_json_needs_only_variables_and_constraint_count() {
    let json = r#"{"variables":[{"name":"gj","baseline":1.0,"lower":0.5,"upper":1.5,"scale":1.0}],"constraint_count":9}"#;
    let p: Problem = serde_json::from_str(json).unwrap();
    assert_eq!(p.move_limits.relative, 0.20);
    assert_eq!(p.conmin.theta, 1.0);
    assert_eq!(p.conmin.phi, 5.0);
    assert_eq!(p.restoration.enter_after, 2);
    let back: Problem = serde_json::from_str(&serde_json::to_string(&p).unwrap()).unwrap();
    assert_eq!(back, p);
}

#[test]
fn the_design_budget_truncates_and_then_finishes() {
    let p = ball(3);
    let mut problem = problem_for(&p, &[0.5; 3]);
    problem.stop.max_designs = 1;
    let Proposal::Designs { designs } = step(&problem, &[]).unwrap() else {
        panic!()
    };
    assert_eq!(designs.len(), 1, "D_1 cut by the budget");
    let d = &designs[0];
    let mut h = vec![Evaluated {
        index: 0,
        variables: d.variables.clone(),
        origin: d.origin.clone(),
        outcome: Outcome::Pending,
    }];
    assert_eq!(
        step(&problem, &h).unwrap(),
        Proposal::Wait {
            waiting_for: vec![0]
        }
    );
    h[0].outcome = evaluate(&p, &h[0].variables, None);
    let Proposal::Finished { reason, best } = step(&problem, &h).unwrap() else {
        panic!()
    };
    assert_eq!(reason, FinishReason::MaxDesigns);
    assert_eq!(best.unwrap().index, 0);
}

#[test]
fn move_limits_follow_their_schedule_and_absolute_limits() {
    // Paper case 2: ±10 % first, then wider limits with absolute ones on an offset.
    let p = ball(3);
    let mut problem = problem_for(&p, &[0.5; 3]);
    problem.move_limits.relative = 0.10;
    problem.move_limits.schedule = vec![MoveLimitStage {
        from_design: 7,
        relative: 0.5,
        absolute: vec![None, Some(0.05), None],
    }];
    let mut history: Vec<Evaluated> = Vec::new();
    while history.len() < 9 {
        let Proposal::Designs { designs } = step(&problem, &history).unwrap() else {
            panic!()
        };
        for d in designs {
            let index = history.len() as u32;
            if d.origin.phase == Phase::Main {
                let center = &history[d.report.expansion_index.unwrap() as usize].variables;
                for (i, b) in d.report.bounds.iter().enumerate() {
                    let h = match (index >= 7, i) {
                        (false, _) => 0.10 * center[i].abs().max(0.1),
                        (true, 1) => 0.05,
                        (true, _) => 0.5 * center[i].abs().max(0.1),
                    };
                    let lo = (center[i] - h).max(p.lower[i]);
                    let hi = (center[i] + h).min(p.upper[i]);
                    assert!(
                        (b.lower - lo).abs() < 1e-12 && (b.upper - hi).abs() < 1e-12,
                        "design {index}, x{i}"
                    );
                    assert!(d.variables[i] >= b.lower - 1e-12 && d.variables[i] <= b.upper + 1e-12);
                }
            }
            let outcome = evaluate(&p, &d.variables, None);
            history.push(Evaluated {
                index,
                variables: d.variables,
                origin: d.origin,
                outcome,
            });
        }
    }
    assert!(history[5..].iter().all(|e| e.origin.phase == Phase::Main));
}

#[test]
fn failed_analyses_are_stepped_around_and_the_optimum_still_found() {
    // The ball's path passes x_1 ≈ 1.0 on its way to x_1* = 0.74; make x_1 > 0.85 fail.
    let p = ball(3);
    let problem = problem_for(&p, &[0.5; 3]);
    let plain = run(&problem, &p, None);
    assert!(
        plain.history.iter().any(|e| e.variables[0] > 0.85),
        "the test needs the detour"
    );
    let r = run_with_failures(&problem, &p, None, |x| x[0] > 0.85);
    let failed = r
        .history
        .iter()
        .filter(|e| matches!(e.outcome, Outcome::Failed { .. }))
        .count();
    assert!(failed >= 1);
    assert_eq!(r.finish, FinishReason::Converged);
    assert!(
        r.evaluations_to(p.f_star, 1e-3 * p.f_star.abs(), 1e-6)
            .is_some()
    );
}
