//! The recipe's stages as the coordinator runs them: every stage's output
//! survives JSON text unchanged, the job graph run stage by stage through JSON text
//! gives the in-process `evaluate` bit for bit, the root-load constraints use the
//! baseline design's loads, and bad inputs are errors with their reasons.

mod common;

use std::collections::BTreeMap;

use rotor_api::{
    Design, DesignPhase, Evaluation, Granularity, JobInput, Stage, StudySpec, job_graph_as,
    jobs::StudyId,
};
use rotor_physics::recipe::{
    DesignContext, Diagnostics, PerturbStageOutput, RecipeError, TrimStageOutput, evaluate,
    needs_restoration, perturb_stage, run_stage, stability_stage, trim_stage,
};

fn design(variables: &[(&str, f64)]) -> Design {
    Design {
        study_id: StudyId("s".into()),
        index: 1,
        variables: variables.iter().map(|(k, v)| (k.to_string(), *v)).collect(),
        parameters: Default::default(),
        phase: DesignPhase::User,
        iteration: None,
    }
}

/// Runs the job graph as the coordinator does: each job's input and output cross
/// the wire as JSON text.
fn staged(spec: &StudySpec, design: &Design) -> Evaluation {
    staged_as(spec, design, Granularity::Stages)
}

/// [`staged`] with the graph cut at `granularity`.
fn staged_as(spec: &StudySpec, design: &Design, granularity: Granularity) -> Evaluation {
    let graph = job_graph_as(spec, granularity);
    let mut outputs: Vec<String> = Vec::new();
    for node in &graph {
        // A condition's job runs on that condition's study, as the coordinator
        // sends it.
        let study = match node.condition {
            Some(i) => spec.at_condition(i as usize).unwrap(),
            None => spec.clone(),
        };
        let input = JobInput {
            study,
            design: design.clone(),
            stage: node.stage,
            parents: node
                .parents
                .iter()
                .map(|&p| serde_json::from_str(&outputs[p]).unwrap())
                .collect(),
        };
        let wire: JobInput = serde_json::from_str(&serde_json::to_string(&input).unwrap()).unwrap();
        let out = run_stage(&wire).unwrap_or_else(|e| panic!("{:?}: {e}", node.stage));
        outputs.push(serde_json::to_string(&out).unwrap());
    }
    serde_json::from_str(outputs.last().unwrap()).unwrap()
}

/// One job per condition (`Granularity::Conditions`: 1 job for case 1, 4 and a
/// `combine` for case 4) gives the 13-jobs-per-condition graph's evaluation as the
/// same JSON text, for the baseline design and another one (whose trim job takes
/// the baseline's root loads).
#[test]
fn one_job_per_condition_gives_the_staged_graph_bit_for_bit() {
    for file in ["case1-soft-inplane.toml", "case4-speed-range.toml"] {
        let spec = common::study(file);
        for d in [
            design(&[]),
            design(&[("gj", 0.9), ("x_i", 0.01), ("x_a", -0.02)]),
        ] {
            let graph = job_graph_as(&spec, Granularity::Conditions);
            let conditions = spec.conditions.len().max(1);
            assert_eq!(
                graph.iter().filter(|n| n.stage == Stage::Condition).count(),
                conditions,
                "{file}"
            );
            let whole = staged_as(&spec, &d, Granularity::Conditions);
            let stages = staged(&spec, &d);
            assert_eq!(
                serde_json::to_string(&whole).unwrap(),
                serde_json::to_string(&stages).unwrap(),
                "{file}, {:?}",
                d.variables
            );
        }
    }
}

/// Case 4 (four flight conditions, worst case): the staged graph of 53 jobs gives
/// the in-process `evaluate` bit for bit, and its μ = 0.3 condition is case 1's
/// evaluation bit for bit (the same study but for the list of conditions).
#[test]
fn a_multi_condition_design_is_its_conditions_evaluated_alone() {
    let case4 = common::study("case4-speed-range.toml");
    let case1 = common::study("case1-soft-inplane.toml");
    let d = design(&[("gj", 0.9), ("x_i", 0.01), ("x_a", -0.02)]);
    let local = evaluate(&case4, &d.variables).unwrap();
    let distributed = staged(&case4, &d);
    assert_eq!(
        serde_json::to_string(&local).unwrap(),
        serde_json::to_string(&distributed).unwrap()
    );
    let alone = evaluate(&case1, &d.variables).unwrap();
    let mu30 = &local.diagnostics["conditions"][2];
    assert_eq!(mu30["name"], "mu30");
    assert_eq!(mu30["diagnostics"], alone.diagnostics);
    assert_eq!(
        mu30["objective"].as_f64().unwrap().to_bits(),
        alone.objective.to_bits()
    );
    for c in &alone.constraints {
        let at = local.constraint(&format!("{}@mu30", c.name)).unwrap();
        assert_eq!(at.to_bits(), c.value.to_bits(), "{}", c.name);
    }
    // The worst case is the largest ζ_P, here at the highest speed.
    let worst = local
        .condition_objectives
        .iter()
        .map(|c| c.value)
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(local.objective, worst);
    assert_eq!(local.constraints.len(), 36);
}

fn bits(e: &Evaluation) -> Vec<u64> {
    let mut b = vec![e.objective.to_bits()];
    b.extend(e.constraints.iter().map(|c| c.value.to_bits()));
    b.extend(e.restoration_objective.map(f64::to_bits));
    b
}

#[test]
fn local_evaluate_equals_the_staged_job_graph_bit_for_bit() {
    let spec = common::study("case1-soft-inplane.toml");
    for vars in [vec![], vec![("gj", 0.9), ("x_i", 0.02)]] {
        let d = design(&vars);
        let local = evaluate(&spec, &d.variables).unwrap();
        let distributed = staged(&spec, &d);
        assert_eq!(bits(&local), bits(&distributed), "{vars:?}");
        assert_eq!(
            serde_json::to_string(&local).unwrap(),
            serde_json::to_string(&distributed).unwrap()
        );
        assert_eq!(local, distributed);
    }
}

/// A sweep design's study-file parameters reach every stage: the staged graph of a
/// design with `rotor.lock_number` set is `evaluate` of the study with that Lock
/// number, and its root loads are referred to that study's baseline (its
/// variables are at their baselines, so the load ratios are 1).
#[test]
fn a_designs_parameters_apply_to_the_study_in_every_stage() {
    let spec = common::study("case1-soft-inplane.toml");
    let mut d = design(&[]);
    d.parameters = [("rotor.lock_number".to_string(), 7.0)].into();
    let distributed = staged(&spec, &d);
    let mut changed = spec.clone();
    changed.rotor.lock_number = 7.0;
    let local = evaluate(&changed, &BTreeMap::new()).unwrap();
    assert_eq!(bits(&local), bits(&distributed));
    let own = evaluate(&spec, &BTreeMap::new()).unwrap();
    assert_ne!(own.objective, distributed.objective);
    let g = |name: &str| distributed.constraint(name).unwrap();
    assert!((g("root_flap_bending") - (1.0 / 1.3 - 1.0)).abs() < 1e-12);
    assert!((g("root_torsion") - (1.0 / 1.5 - 1.0)).abs() < 1e-12);
    // A parameter the study does not have fails the job with the path named.
    d.parameters = [("rotor.lock_numbr".to_string(), 7.0)].into();
    let input = JobInput {
        study: spec.clone(),
        design: d,
        stage: Stage::Trim,
        parents: vec![],
    };
    let e = run_stage(&input).unwrap_err().to_string();
    assert!(e.contains("rotor.lock_numbr"), "{e}");
}

fn round_trip<T>(value: &T)
where
    T: serde::Serialize + serde::de::DeserializeOwned + PartialEq + std::fmt::Debug,
{
    let text = serde_json::to_string(value).unwrap();
    let back: T = serde_json::from_str(&text).unwrap();
    assert_eq!(&back, value);
    assert_eq!(serde_json::to_string(&back).unwrap(), text);
}

#[test]
fn every_stage_output_round_trips_through_json_text() {
    let spec = common::study("case2-stiff-inplane.toml");
    let ctx = DesignContext::new(&spec, &BTreeMap::new()).unwrap();
    let trim = trim_stage(&ctx).unwrap();
    round_trip(&trim);
    let runs: Vec<PerturbStageOutput> = (0..10)
        .map(|i| perturb_stage(&ctx, &trim, i).unwrap())
        .collect();
    for r in &runs {
        round_trip(r);
    }
    let stability = stability_stage(&ctx, &trim).unwrap();
    round_trip(&stability);
    let e = rotor_physics::recipe::assemble_stage(&spec, &trim, &stability, &runs).unwrap();
    round_trip(&e);
    round_trip(&Diagnostics::of(&e).unwrap());
    // The job input of each stage, too.
    round_trip(&JobInput {
        study: spec.clone(),
        design: design(&[]),
        stage: Stage::Assemble,
        parents: [
            serde_json::to_value(&trim).unwrap(),
            serde_json::to_value(&stability).unwrap(),
        ]
        .into_iter()
        .chain(runs.iter().map(|r| serde_json::to_value(r).unwrap()))
        .collect(),
    });
}

/// The baseline's root-load constraints are 1/(1 + ΔM) − 1; another design's use
/// the baseline's loads, as a separate evaluation of the baseline gives them.
#[test]
fn root_load_constraints_are_against_the_baseline_design() {
    let spec = common::study("case1-soft-inplane.toml");
    let (dy, dx) = (spec.constraints.delta_m_y, spec.constraints.delta_m_x);
    let base = evaluate(&spec, &BTreeMap::new()).unwrap();
    assert_eq!(
        base.constraint("root_flap_bending"),
        Some(1.0 / (1.0 + dy) - 1.0)
    );
    assert_eq!(
        base.constraint("root_torsion"),
        Some(1.0 / (1.0 + dx) - 1.0)
    );
    let bd = Diagnostics::of(&base).unwrap();
    let vars = BTreeMap::from([("gj".to_string(), 0.7), ("x_a".to_string(), -0.03)]);
    let other = evaluate(&spec, &vars).unwrap();
    let od = Diagnostics::of(&other).unwrap();
    assert_eq!(od.root_loads.baseline.peak_to_peak, bd.root_loads.design);
    let my =
        od.root_loads.design.flap_bending / ((1.0 + dy) * bd.root_loads.design.flap_bending) - 1.0;
    let mx = od.root_loads.design.torsion / ((1.0 + dx) * bd.root_loads.design.torsion) - 1.0;
    assert!((other.constraint("root_flap_bending").unwrap() - my).abs() < 1e-14);
    assert!((other.constraint("root_torsion").unwrap() - mx).abs() < 1e-14);
    // The design differs, so do its loads.
    assert!((od.root_loads.design.torsion / bd.root_loads.design.torsion - 1.0).abs() > 1e-3);
}

/// Constraint names and order follow the study; ζ_k are the stability report's
/// exponents in basis order; t_f is T_F/limit − 1; feasibility and the restoration
/// flag follow from the values.
#[test]
fn constraints_follow_the_study() {
    let mut spec = common::study("case1-soft-inplane.toml");
    spec.constraints.root_torsion = false;
    spec.constraints.t_f_method = rotor_api::study::TfMethod::FourState;
    spec.validate().unwrap();
    let e = evaluate(&spec, &BTreeMap::new()).unwrap();
    let names: Vec<&str> = e.constraints.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, spec.behaviour_constraint_names());
    assert!(!names.contains(&"root_torsion"));
    let d = Diagnostics::of(&e).unwrap();
    for (k, x) in d.stability.exponents.iter().enumerate() {
        assert_eq!(
            e.constraint(&format!("zeta_{}", k + 1)),
            Some(x.real_per_rev)
        );
        assert_eq!(x.mode_index, k);
    }
    let t_f = d.flight.full_response.t_f_s;
    assert_eq!(d.t_f_s, t_f);
    assert_eq!(
        e.constraint("t_f"),
        Some(t_f / spec.constraints.t_f_limit_s - 1.0)
    );
    assert_eq!(
        e.feasible,
        e.constraints
            .iter()
            .all(|c| c.value <= spec.optimizer.feasibility_tolerance)
    );
    assert_eq!(
        needs_restoration(&e),
        Some(d.flight.full_response.first_zero_crossing_s.is_none())
    );
    assert_eq!(
        e.restoration_objective,
        Some(d.flight.full_response.n_ddot_at_limit_per_s2)
    );
}

fn input(spec: &StudySpec, stage: Stage, parents: Vec<serde_json::Value>) -> JobInput {
    JobInput {
        study: spec.clone(),
        design: design(&[]),
        stage,
        parents,
    }
}

#[test]
fn bad_inputs_are_errors_with_reasons() {
    let spec = common::study("case1-soft-inplane.toml");
    let e = run_stage(&input(&spec, Stage::External, vec![])).unwrap_err();
    assert!(matches!(e, RecipeError::NotBuiltin(_)), "{e}");
    let e = run_stage(&input(&spec, Stage::Perturb { index: 0 }, vec![])).unwrap_err();
    assert!(matches!(e, RecipeError::BadInput { .. }), "{e}");
    let e = run_stage(&input(&spec, Stage::Assemble, vec![serde_json::json!({})])).unwrap_err();
    assert!(matches!(e, RecipeError::BadInput { .. }), "{e}");
    let e = run_stage(&input(
        &spec,
        Stage::Perturb { index: 0 },
        vec![serde_json::json!({"not": "a trim"})],
    ))
    .unwrap_err();
    assert!(matches!(e, RecipeError::Json { .. }), "{e}");

    let ctx = DesignContext::new(&spec, &BTreeMap::new()).unwrap();
    let trim: TrimStageOutput = trim_stage(&ctx).unwrap();
    let e = perturb_stage(&ctx, &trim, 10).unwrap_err();
    assert!(e.to_string().contains("index 10"), "{e}");
    let other = DesignContext::new(&spec, &BTreeMap::from([("gj".to_string(), 0.8)])).unwrap();
    let e = perturb_stage(&other, &trim, 0).unwrap_err();
    assert!(e.to_string().contains("another design"), "{e}");
    let e = stability_stage(&other, &trim).unwrap_err();
    assert!(e.to_string().contains("another design"), "{e}");
    let e = run_stage(&input(&spec, Stage::Stability, vec![])).unwrap_err();
    assert!(matches!(e, RecipeError::BadInput { .. }), "{e}");
    let e = run_stage(&input(
        &spec,
        Stage::Stability,
        vec![serde_json::json!({"not": "a trim"})],
    ))
    .unwrap_err();
    assert!(matches!(e, RecipeError::Json { .. }), "{e}");
    // The assembly refuses a stability output of another design.
    let other_trim = trim_stage(&other).unwrap();
    let other_stability = stability_stage(&other, &other_trim).unwrap();
    let runs: Vec<_> = (0..10)
        .map(|i| perturb_stage(&ctx, &trim, i).unwrap())
        .collect();
    let e =
        rotor_physics::recipe::assemble_stage(&spec, &trim, &other_stability, &runs).unwrap_err();
    assert!(e.to_string().contains("another design"), "{e}");
    let e = evaluate(&spec, &BTreeMap::from([("gjj".to_string(), 1.0)])).unwrap_err();
    assert!(matches!(e, RecipeError::Setup(_)), "{e}");

    // A trim that cannot converge says so, with its iterations and residual.
    let mut tight = spec.clone();
    tight.numerics.trim_max_iterations = 1;
    tight.validate().unwrap();
    let e = run_stage(&input(&tight, Stage::Trim, vec![])).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, RecipeError::Trim { .. }), "{msg}");
    assert!(
        msg.contains("did not converge in 1 iterations") && msg.contains("residual"),
        "{msg}"
    );
}
