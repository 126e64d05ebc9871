//! The paper's three cases parse, hold the values `docs/physics.md` §12 gives, and survive
//! TOML → spec → JSON → spec (and → TOML → spec) unchanged.

use rotor_api::StudySpec;
use rotor_api::study::{AnalysisChoice, SectionProperties, StartingSet, TfMethod, VariableTarget};

const FILES: [&str; 3] = [
    "case1-soft-inplane.toml",
    "case2-stiff-inplane.toml",
    "case3-starting-set.toml",
];

fn source(file: &str) -> String {
    let path = format!("{}/../studies/{file}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn load(file: &str) -> StudySpec {
    StudySpec::from_toml_str(&source(file)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

#[test]
fn all_study_files_parse() {
    for f in FILES {
        let spec = load(f);
        assert_eq!(spec.name, f.trim_end_matches(".toml"));
        spec.validate().unwrap();
    }
}

#[test]
fn study_files_round_trip_through_json_unchanged() {
    for f in FILES {
        let spec = load(f);
        let json = serde_json::to_string_pretty(&spec).unwrap();
        let back = StudySpec::from_json_str(&json).unwrap_or_else(|e| panic!("{f}: {e}\n{json}"));
        assert_eq!(back, spec, "{f}: TOML → spec → JSON → spec");
        let via_serde: StudySpec = serde_json::from_str(&json).unwrap();
        assert_eq!(via_serde, spec, "{f}: serde_json::from_str");
        let json2 = serde_json::to_string_pretty(&back).unwrap();
        assert_eq!(json2, json, "{f}: JSON → spec → JSON text");
    }
}

#[test]
fn study_files_round_trip_through_toml_unchanged() {
    for f in FILES {
        let spec = load(f);
        let toml = spec.to_toml_string().unwrap();
        let back = StudySpec::from_toml_str(&toml).unwrap_or_else(|e| panic!("{f}: {e}\n{toml}"));
        assert_eq!(back, spec, "{f}");
    }
}

#[test]
fn case1_holds_the_paper_values() {
    let s = load("case1-soft-inplane.toml");
    assert_eq!(s.rotor.solidity, Some(0.07));
    // c/R = πσ/N_b = 0.054978 (`docs/physics.md` §12 rounds it to 0.055).
    assert!((s.rotor.chord_ratio() - 0.07 * std::f64::consts::PI / 4.0).abs() < 1e-15);
    assert!((s.rotor.chord_ratio() - 0.055).abs() < 1e-4);
    let SectionProperties::Tuned(t) = &s.rotor.sections else {
        panic!("case 1 is tuned");
    };
    assert_eq!((t.flap_frequency, t.lag_frequency), (1.12, 0.73));
    assert_eq!(s.flight.as_ref().unwrap().advance_ratio, 0.3);
    assert_eq!(s.aircraft.weight_coefficient, 0.005);
    assert_eq!(
        (s.aircraft.cg_ahead_of_mast, s.aircraft.cg_below_hub),
        (0.02, 0.25)
    );
    assert_eq!(s.aircraft.tail.lift_slope, 4.5);
    assert_eq!(s.optimizer.move_limits.relative, 0.2);
    assert_eq!(s.constraints.t_f_limit_s, 2.0);
    assert_eq!(s.constraints.t_f_no_inflexion_s, 5.0);
    assert_eq!(s.constraints.t_f_method, TfMethod::ShortPeriod);
    assert_eq!(s.analysis, AnalysisChoice::Builtin);
    let StartingSet::Given(d) = &s.optimizer.starting_set else {
        panic!("case 1 gives its starting set");
    };
    assert_eq!(d.len(), 4);
    assert_eq!(d[0], s.baseline_design());
    // The paper's nine constraints: six ζ_k, two root loads, T_F.
    let names = s.behaviour_constraint_names();
    assert_eq!(names.len(), 9);
    assert_eq!(names[0], "zeta_1");
    assert_eq!(names[8], "t_f");
}

#[test]
fn case2_is_stiff_in_plane_with_the_hand_move_limits() {
    let s = load("case2-stiff-inplane.toml");
    let SectionProperties::Tuned(t) = &s.rotor.sections else {
        panic!("case 2 is tuned");
    };
    assert_eq!(t.lag_frequency, 1.43);
    let ml = &s.optimizer.move_limits;
    assert_eq!(ml.relative, 0.1);
    assert_eq!(ml.schedule.len(), 2);
    assert_eq!(ml.schedule[0].from_design, 12);
    assert_eq!(ml.schedule[0].relative, 0.5);
    assert_eq!(ml.schedule[0].absolute.get("x_i"), Some(&0.05));
    assert_eq!(ml.schedule[1].from_design, 17);
    assert_eq!(ml.schedule[1].relative, 0.1);
}

#[test]
fn case3_has_nine_spanwise_variables_and_a_generated_start() {
    let s = load("case3-starting-set.toml");
    assert_eq!(s.design_variables.len(), 9);
    let at = |t: VariableTarget| -> Vec<f64> {
        s.design_variables
            .iter()
            .filter(|v| v.target == t)
            .map(|v| v.station.unwrap())
            .collect()
    };
    assert_eq!(at(VariableTarget::GjScaleAt), [0.0, 0.5, 0.75, 1.0]);
    assert_eq!(at(VariableTarget::XIAt), [0.0, 0.5, 0.75, 1.0]);
    let x_a: Vec<_> = s
        .design_variables
        .iter()
        .filter(|v| v.target == VariableTarget::XA)
        .collect();
    assert_eq!(x_a.len(), 1);
    assert_eq!(x_a[0].station, None);
    let StartingSet::Generated(g) = &s.optimizer.starting_set else {
        panic!("case 3 generates its starting set");
    };
    assert_eq!((g.perturbation, g.alpha_move_limit), (0.1, 0.2));
    assert_eq!(s.optimizer.max_designs, 10);
}

#[test]
fn a_minimal_study_gets_the_defaults() {
    let toml = r#"
name = "minimal"
[rotor]
blades = 4
solidity = 0.07
lock_number = 5.5
[rotor.sections.tuned]
flap_frequency = 1.12
lag_frequency = 0.73
torsion_frequency = 3.2
[aircraft]
weight_coefficient = 0.005
pitch_inertia = 0.094
cg_ahead_of_mast = 0.02
cg_below_hub = 0.25
fuselage_flat_plate = 0.01
radius_m = 4.91
tip_speed_m_s = 218.0
tail = { lift_slope = 4.5, area_ratio = 0.05, arm = 1.0 }
[flight]
advance_ratio = 0.3
[[design_variables]]
name = "gj"
target = "gj_scale"
baseline = 1.0
bounds = { lower = 0.5, upper = 1.5 }
"#;
    let s = StudySpec::from_toml_str(toml).unwrap();
    assert_eq!(s.rotor.lift_slope, 2.0 * std::f64::consts::PI);
    assert_eq!(s.rotor.profile_drag, 0.01);
    assert_eq!(s.aircraft.air_density_kg_m3, 1.225);
    assert_eq!(s.numerics.modes, 6);
    assert_eq!(s.optimizer.move_limits.relative, 0.2);
    assert_eq!(
        s.optimizer.starting_set,
        StartingSet::Generated(rotor_api::study::GeneratedStart {
            perturbation: 0.1,
            alpha_move_limit: 0.2
        })
    );
    assert!(s.optimizer.restoration.enabled);
    assert!(!s.optimizer.funnel);
    assert_eq!(s.constraints.delta_m_y, 0.3);
    assert_eq!(s.design_variables[0].scale, 1.0);
    let SectionProperties::Tuned(t) = &s.rotor.sections else {
        panic!()
    };
    assert_eq!(
        (t.mass, t.x_i, t.x_a, t.k_m1, t.k_m2),
        (1.0, 0.0, 0.0, 0.0, 0.25)
    );
    // Serialized defaults come back the same.
    let back = StudySpec::from_json_str(&serde_json::to_string(&s).unwrap()).unwrap();
    assert_eq!(back, s);
}

#[test]
fn explicit_distributions_and_external_analysis_parse() {
    let mut s = load("case1-soft-inplane.toml");
    let json = serde_json::to_value(&s).unwrap();
    let mut j = json.clone();
    j["rotor"]["sections"] = serde_json::json!({"distribution": {
        "stations": [0.0, 0.5, 1.0],
        "ei_flap": [0.0106, 0.0106, 0.0106],
        "ei_lag": [0.0301, 0.0301, 0.0301],
        "gj": [0.0057, 0.0050, 0.0045],
        "mass": [1.0, 1.0, 1.0],
        "x_i": [0.0, 0.01, 0.02],
        "x_a": [0.0, 0.0, 0.0],
        "k_m1": [0.0, 0.0, 0.0],
        "k_m2": [0.25, 0.25, 0.25]
    }});
    j["analysis"] = serde_json::json!({"external": {"command": "camrad", "constraints": 4}});
    s = StudySpec::from_json_str(&j.to_string()).unwrap();
    assert!(matches!(
        s.rotor.sections,
        SectionProperties::Distribution(_)
    ));
    assert_eq!(s.behaviour_constraint_names(), ["g_1", "g_2", "g_3", "g_4"]);
    let toml = s.to_toml_string().unwrap();
    assert_eq!(StudySpec::from_toml_str(&toml).unwrap(), s);
}
