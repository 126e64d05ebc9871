//! Arbitrary (finite) histories never make `step` panic: it answers or returns an error.

use proptest::prelude::*;

use crate::optimize::{Evaluated, Origin, Outcome, Phase, Problem, Variable, step};

fn problem() -> Problem {
    let vars = vec![
        Variable::new("a", 1.0, 0.1, 5.0),
        Variable::new("b", 0.0, -1.0, 1.0),
    ];
    Problem::new(vars, 2)
}

fn outcome() -> impl Strategy<Value = Outcome> {
    prop_oneof![
        Just(Outcome::Pending),
        "[a-z]{0,8}".prop_map(|reason| Outcome::Failed { reason }),
        (
            -1e3f64..1e3,
            -2.0f64..2.0,
            -2.0f64..2.0,
            proptest::option::of(-5.0f64..5.0),
            any::<bool>()
        )
            .prop_map(
                |(objective, g1, g2, restoration_objective, needs_restoration)| Outcome::Ok {
                    objective,
                    constraints: vec![g1, g2],
                    restoration_objective,
                    needs_restoration,
                    objective_terms: Vec::new(),
                }
            ),
    ]
}

fn phase() -> impl Strategy<Value = Phase> {
    prop_oneof![
        Just(Phase::StartingSet),
        Just(Phase::Main),
        Just(Phase::Restoration),
        Just(Phase::Repair),
        Just(Phase::External)
    ]
}

fn entry() -> impl Strategy<Value = (f64, f64, Phase, Option<u32>, Outcome)> {
    (
        -3.0f64..6.0,
        -2.0f64..2.0,
        phase(),
        proptest::option::of(0u32..5),
        outcome(),
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn step_never_panics(entries in proptest::collection::vec(entry(), 0..24)) {
        let history: Vec<Evaluated> = entries
            .into_iter()
            .enumerate()
            .map(|(i, (a, b, phase, slot, outcome))| Evaluated {
                index: i as u32,
                variables: vec![a, b],
                origin: Origin { phase, slot, alpha: vec![] },
                outcome,
            })
            .collect();
        let _ = step(&problem(), &history);
    }

    #[test]
    fn step_never_panics_after_a_complete_starting_set(
        start in proptest::collection::vec((0.1f64..5.0, -1.0f64..1.0, -10.0f64..10.0, -1.0f64..1.0, -1.0f64..1.0), 4),
        entries in proptest::collection::vec(entry(), 0..20),
        restoration in any::<bool>(),
    ) {
        let mut history: Vec<Evaluated> = start
            .into_iter()
            .enumerate()
            .map(|(i, (a, b, f, g1, g2))| Evaluated {
                index: i as u32,
                variables: vec![a, b],
                origin: Origin { phase: Phase::StartingSet, slot: Some(i as u32), alpha: vec![] },
                outcome: Outcome::Ok {
                    objective: f,
                    constraints: vec![g1, g2],
                    restoration_objective: Some(f),
                    needs_restoration: restoration,
                    objective_terms: Vec::new(),
                },
            })
            .collect();
        for (a, b, phase, _, outcome) in entries {
            let outcome = if matches!(outcome, Outcome::Pending) { Outcome::Failed { reason: String::new() } } else { outcome };
            history.push(Evaluated {
                index: history.len() as u32,
                variables: vec![a, b],
                origin: Origin::new(if phase == Phase::StartingSet { Phase::Main } else { phase }),
                outcome,
            });
        }
        let _ = step(&problem(), &history);
    }

    /// A generated starting set never proposes a design outside the side bounds,
    /// however close to a bound its designs are (Eq. 17's step can exceed the room on
    /// both sides of a bound; case 3 once asked for GJ 0.256 with a lower bound 0.3).
    #[test]
    fn the_starting_set_stays_within_the_side_bounds(
        start in proptest::collection::vec((0.3f64..0.32, -1.0f64..1.0, -10.0f64..10.0, -1.0f64..1.0, -1.0f64..1.0), 1..4),
        near in proptest::collection::vec(any::<bool>(), 4),
    ) {
        // A narrow side range: the 10 % steps of Eqs. 13 and 17 (0.03) exceed the
        // room on both sides (0.02).
        let p = Problem::new(
            vec![Variable::new("a", 0.31, 0.3, 0.32), Variable::new("b", 0.0, -1.0, 1.0)],
            2,
        );
        let history: Vec<Evaluated> = start
            .into_iter()
            .enumerate()
            .map(|(i, (a, b, f, g1, g2))| {
                // Half the designs sit on a bound.
                let (a, b) = if near[i] { (0.3, 1.0) } else { (a, b) };
                Evaluated {
                    index: i as u32,
                    variables: vec![a, b],
                    origin: Origin { phase: Phase::StartingSet, slot: Some(i as u32), alpha: vec![] },
                    outcome: Outcome::Ok {
                        objective: f,
                        constraints: vec![g1, g2],
                        restoration_objective: Some(f),
                        needs_restoration: false,
                        objective_terms: Vec::new(),
                    },
                }
            })
            .collect();
        if let Ok(crate::optimize::Proposal::Designs { designs }) = step(&p, &history) {
            for d in designs {
                for (v, var) in d.variables.iter().zip(&p.variables) {
                    prop_assert!(*v >= var.lower && *v <= var.upper, "{v} outside [{}, {}]", var.lower, var.upper);
                }
            }
        }
    }
}
