//! Several flight conditions per study: the spec's checks (each bad input names its
//! field), the one-condition studies, the job graph and the combined evaluation.

use rotor_api::conditions::{CombineError, combine};
use rotor_api::study::ObjectiveSpec;
use rotor_api::{ConstraintValue, Evaluation, SpecError, Stage, StudySpec, job_graph};
use serde_json::json;

fn case(file: &str) -> String {
    let path = format!("{}/../studies/{file}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn case4() -> StudySpec {
    StudySpec::from_toml_str(&case("case4-speed-range.toml")).unwrap()
}

fn case4_with(from: &str, to: &str) -> String {
    let src = case("case4-speed-range.toml");
    assert_eq!(src.matches(from).count(), 1, "{from:?} must occur once");
    src.replacen(from, to, 1)
}

fn err(src: &str) -> SpecError {
    match StudySpec::from_toml_str(src) {
        Ok(_) => panic!("accepted a bad study"),
        Err(e) => e,
    }
}

fn expect(e: &SpecError, field: &str, words: &[&str]) {
    assert_eq!(e.field.as_deref(), Some(field), "{e}");
    for w in words {
        assert!(e.message.contains(w), "{w:?} missing from {:?}", e.message);
    }
}

#[test]
fn case4_reads_and_its_conditions_are_one_condition_studies() {
    let s = case4();
    assert!(s.has_conditions() && s.flight.is_none());
    assert_eq!(
        s.objective_over_conditions(),
        Some(ObjectiveSpec::WorstCase {})
    );
    let case1 = StudySpec::from_toml_str(&case("case1-soft-inplane.toml")).unwrap();
    for (i, mu) in [0.1, 0.2, 0.3, 0.35].into_iter().enumerate() {
        let one = s.at_condition(i).unwrap();
        one.validate().unwrap();
        assert_eq!(one.flight.as_ref().unwrap().advance_ratio, mu);
        assert!(!one.has_conditions() && one.objective.is_none());
        // Everything else is case 1's.
        assert_eq!(one.rotor, case1.rotor);
        assert_eq!(one.aircraft, case1.aircraft);
        assert_eq!(one.constraints, case1.constraints);
        assert_eq!(
            one.behaviour_constraint_names(),
            case1.behaviour_constraint_names()
        );
    }
    assert!(s.at_condition(4).is_none());
    // Names condition by condition, `name@condition`.
    let names = s.behaviour_constraint_names();
    assert_eq!(names.len(), 4 * 9);
    assert_eq!(names[0], "zeta_1@mu10");
    assert_eq!(names[8], "t_f@mu10");
    assert_eq!(names[35], "t_f@mu35");
    // Round trip through TOML and JSON.
    assert_eq!(
        StudySpec::from_toml_str(&s.to_toml_string().unwrap()).unwrap(),
        s
    );
    let j = serde_json::to_string(&s).unwrap();
    assert_eq!(StudySpec::from_json_str(&j).unwrap(), s);
}

#[test]
fn the_altitude_of_a_condition_is_the_same_aircraft_in_thinner_air() {
    let src = case4_with(
        "name = \"mu35\"\nadvance_ratio = 0.35",
        "name = \"mu35\"\nadvance_ratio = 0.35\nair_density_kg_m3 = 0.9093",
    );
    let s = StudySpec::from_toml_str(&src).unwrap();
    let one = s.at_condition(3).unwrap();
    let ratio = 0.9093 / 1.225;
    // γ = ρacR⁴/I_β ∝ ρ; C_W = W/(ρA(ΩR)²) ∝ 1/ρ at the same weight.
    assert!((one.rotor.lock_number - s.rotor.lock_number * ratio).abs() < 1e-12);
    assert!(
        (one.aircraft.weight_coefficient - s.aircraft.weight_coefficient / ratio).abs() < 1e-15
    );
    let w = |spec: &StudySpec| spec.aircraft.weight_coefficient * spec.aircraft.air_density_kg_m3;
    assert!((w(&one) - w(&s)).abs() < 1e-15, "the weight is the study's");
    // A given C_W wins.
    let src = case4_with(
        "name = \"mu35\"\nadvance_ratio = 0.35",
        "name = \"mu35\"\nadvance_ratio = 0.35\nair_density_kg_m3 = 0.9093\nweight_coefficient = 0.006",
    );
    let one = StudySpec::from_toml_str(&src)
        .unwrap()
        .at_condition(3)
        .unwrap();
    assert_eq!(one.aircraft.weight_coefficient, 0.006);
}

#[test]
fn a_condition_may_impose_some_constraint_families_only() {
    let src = case4_with(
        "name = \"mu10\"\nadvance_ratio = 0.1",
        "name = \"mu10\"\nadvance_ratio = 0.1\nconstraints = [\"aeroelastic_stability\", \"root_torsion\"]",
    );
    let s = StudySpec::from_toml_str(&src).unwrap();
    let names = s.behaviour_constraint_names();
    assert_eq!(names.len(), 7 + 3 * 9);
    assert_eq!(names[6], "root_torsion@mu10");
    assert_eq!(names[7], "zeta_1@mu20");
    assert!(!names.iter().any(|n| n == "t_f@mu10"));
}

#[test]
fn bad_conditions_are_refused_naming_the_field() {
    // Both forms, or neither.
    let both = case4_with(
        "[[conditions]]\nname = \"mu10\"",
        "[flight]\nadvance_ratio = 0.3\n\n[[conditions]]\nname = \"mu10\"",
    );
    expect(&err(&both), "conditions", &["both"]);
    let empty = StudySpec::from_toml_str(&case("case4-speed-range.toml")).unwrap();
    let mut v = serde_json::to_value(&empty).unwrap();
    v["conditions"] = json!([]);
    let e = StudySpec::from_json_str(&v.to_string()).unwrap_err();
    expect(&e, "flight", &["non-empty list"]);
    // Duplicate names, duplicate states.
    let dup = case4_with("name = \"mu20\"", "name = \"mu10\"");
    expect(
        &err(&dup),
        "conditions[1].name",
        &["\"mu10\"", "conditions[0]"],
    );
    let same = case4_with("advance_ratio = 0.2\n", "advance_ratio = 0.1\n");
    expect(
        &err(&same),
        "conditions[1]",
        &["same flight condition", "conditions[0]"],
    );
    // Out of range, bad name, unknown field.
    let fast = case4_with("advance_ratio = 0.35", "advance_ratio = 0.6");
    expect(
        &err(&fast),
        "conditions[3].advance_ratio",
        &["0.6", "0 to 0.5"],
    );
    let name = case4_with("name = \"mu35\"", "name = \"35 kt\"");
    expect(&err(&name), "conditions[3].name", &["not a valid name"]);
    let unknown = case4_with("name = \"mu35\"", "name = \"mu35\"\nspeed_kt = 150");
    assert!(err(&unknown).to_string().contains("speed_kt"));
    // The objective names a missing condition, or weights nothing.
    let missing = case4_with(
        "kind = \"worst_case\"",
        "kind = \"condition\"\ncondition = \"mu40\"",
    );
    expect(
        &err(&missing),
        "objective.condition",
        &["\"mu40\"", "mu10, mu20, mu30, mu35"],
    );
    let weights = case4_with(
        "kind = \"worst_case\"",
        "kind = \"weighted_sum\"\nweights = { mu45 = 1.0 }",
    );
    expect(&err(&weights), "objective.weights.mu45", &["no condition"]);
    let zero = case4_with(
        "kind = \"worst_case\"",
        "kind = \"weighted_sum\"\nweights = { mu10 = 0.0 }",
    );
    expect(&err(&zero), "objective.weights", &["positive"]);
    let kind = case4_with("kind = \"worst_case\"", "kind = \"best_case\"");
    assert!(err(&kind).to_string().contains("best_case"));
    // An objective with one [flight] condition.
    let case1 = case("case1-soft-inplane.toml") + "\n[objective]\nkind = \"worst_case\"\n";
    expect(&err(&case1), "objective", &["[flight]"]);
    // A constraint family that is not one, or is switched off.
    let family = case4_with(
        "advance_ratio = 0.1\n",
        "advance_ratio = 0.1\nconstraints = [\"t_f\"]\n",
    );
    expect(
        &err(&family),
        "conditions[0].constraints[0]",
        &["not a constraint family"],
    );
    let off = case4_with("root_torsion = true ", "root_torsion = false ");
    let off = off.replace(
        "advance_ratio = 0.1\n",
        "advance_ratio = 0.1\nconstraints = [\"root_torsion\"]\n",
    );
    expect(
        &err(&off),
        "conditions[0].constraints[0]",
        &["switched off"],
    );
    // A density that takes C_W (the same weight in thin air) out of its range.
    let thin = case4_with(
        "advance_ratio = 0.35",
        "advance_ratio = 0.35\nair_density_kg_m3 = 1e-6",
    );
    expect(
        &err(&thin),
        "conditions[3]",
        &["at this condition", "weight_coefficient"],
    );
}

#[test]
fn a_condition_graph_per_condition_then_combine() {
    let s = case4();
    let g = job_graph(&s);
    assert_eq!(g.len(), 4 * 13 + 1);
    for c in 0..4 {
        let block = &g[13 * c..13 * (c + 1)];
        assert_eq!(block[0].stage, Stage::Trim);
        assert!(
            block[0].parents.is_empty(),
            "every condition starts at once"
        );
        assert_eq!(block[12].stage, Stage::Assemble);
        assert_eq!(block[12].parents, (13 * c..13 * c + 12).collect::<Vec<_>>());
        assert!(block.iter().all(|n| n.condition == Some(c as u32)));
    }
    let last = g.last().unwrap();
    assert_eq!(last.stage, Stage::Combine);
    assert_eq!(last.parents, vec![12, 25, 38, 51]);
    assert_eq!(last.condition, None);
    // A [flight] study's graph is unchanged: 13 nodes, no condition.
    let case1 = StudySpec::from_toml_str(&case("case1-soft-inplane.toml")).unwrap();
    let g1 = job_graph(&case1);
    assert_eq!(g1.len(), 13);
    assert!(g1.iter().all(|n| n.condition.is_none()));
    assert!(!serde_json::to_string(&g1).unwrap().contains("condition"));
}

/// A condition's evaluation with constraint values `g` under case 1's names.
fn condition_evaluation(
    s: &StudySpec,
    i: usize,
    objective: f64,
    g: f64,
    restoration: f64,
) -> Evaluation {
    let one = s.at_condition(i).unwrap();
    let constraints = one
        .behaviour_constraint_names()
        .into_iter()
        .map(|name| ConstraintValue { name, value: g })
        .collect();
    Evaluation::new(
        objective,
        constraints,
        Some(restoration),
        json!({"needs_restoration": g > 0.0}),
        0.0,
    )
}

#[test]
fn combine_names_every_constraint_and_takes_the_chosen_objective() {
    let s = case4();
    let objectives = [0.004, 0.005, 0.068, 0.176];
    let es: Vec<Evaluation> = (0..4)
        .map(|i| {
            condition_evaluation(
                &s,
                i,
                objectives[i],
                if i == 1 { 0.5 } else { -0.1 },
                i as f64,
            )
        })
        .collect();
    let e = combine(&s, &es).unwrap();
    assert_eq!(e.objective, 0.176, "the worst case");
    assert_eq!(e.constraints.len(), 36);
    let names: Vec<&str> = e.constraints.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, s.behaviour_constraint_names());
    assert_eq!(e.constraint("t_f@mu20"), Some(0.5));
    assert_eq!(e.constraint("t_f@mu30"), Some(-0.1));
    assert!(!e.feasible, "infeasible at μ = 0.2 is infeasible");
    assert_eq!(e.restoration_objective, Some(3.0), "the largest n̈(2 s)");
    assert_eq!(e.diagnostics["needs_restoration"], json!(true));
    assert_eq!(e.diagnostics["objective_kind"], json!("worst_case"));
    assert_eq!(e.diagnostics["conditions"][2]["advance_ratio"], json!(0.3));
    let terms: Vec<(&str, f64)> = e
        .condition_objectives
        .iter()
        .map(|c| (c.name.as_str(), c.value))
        .collect();
    assert_eq!(
        terms,
        vec![
            ("mu10", 0.004),
            ("mu20", 0.005),
            ("mu30", 0.068),
            ("mu35", 0.176)
        ]
    );

    let mut at = s.clone();
    at.objective = Some(ObjectiveSpec::Condition {
        condition: "mu30".into(),
    });
    assert_eq!(combine(&at, &es).unwrap().objective, 0.068);
    let mut sum = s.clone();
    sum.objective = Some(ObjectiveSpec::WeightedSum {
        weights: [("mu10".to_string(), 1.0), ("mu35".to_string(), 2.0)].into(),
    });
    assert!((combine(&sum, &es).unwrap().objective - (0.004 + 2.0 * 0.176)).abs() < 1e-15);

    // The wrong number of conditions, or a condition with other constraints.
    assert!(matches!(
        combine(&s, &es[..3]),
        Err(CombineError::Count {
            got: 3,
            expected: 4
        })
    ));
    let mut short = es.clone();
    short[2].constraints.pop();
    let e = combine(&s, &short).unwrap_err();
    assert!(
        matches!(&e, CombineError::Constraints { condition, .. } if condition == "mu30"),
        "{e}"
    );
    let case1 = StudySpec::from_toml_str(&case("case1-soft-inplane.toml")).unwrap();
    assert_eq!(combine(&case1, &es), Err(CombineError::NotMultiCondition));
}

#[test]
fn a_one_condition_evaluation_has_no_condition_objectives_on_the_wire() {
    let s = case4();
    let e = condition_evaluation(&s, 0, 0.1, -1.0, 0.0);
    assert!(
        !serde_json::to_string(&e)
            .unwrap()
            .contains("condition_objectives")
    );
}
