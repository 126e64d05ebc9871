//! Bad studies are rejected with the field path and what is allowed.

use rotor_api::{SpecError, StudySpec};

fn case(file: &str) -> String {
    let path = format!("{}/../studies/{file}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Case 1 with `from` replaced by `to` (which must occur exactly once).
fn case1_with(from: &str, to: &str) -> String {
    edit(&case("case1-soft-inplane.toml"), from, to)
}

fn edit(src: &str, from: &str, to: &str) -> String {
    assert_eq!(src.matches(from).count(), 1, "{from:?} must occur once");
    src.replacen(from, to, 1)
}

fn toml_err(src: &str) -> SpecError {
    match StudySpec::from_toml_str(src) {
        Ok(_) => panic!("accepted a bad study"),
        Err(e) => e,
    }
}

/// The error is at `field` and its message (and Display) contains every `words`.
fn expect(e: &SpecError, field: &str, words: &[&str]) {
    assert_eq!(e.field.as_deref(), Some(field), "{e}");
    let shown = e.to_string();
    assert!(
        shown.starts_with(field) || shown.starts_with("line "),
        "{shown}"
    );
    assert!(shown.contains(field), "{shown}");
    for w in words {
        assert!(e.message.contains(w), "{w:?} missing from {:?}", e.message);
    }
}

fn case3_with(from: &str, to: &str) -> String {
    edit(&case("case3-starting-set.toml"), from, to)
}

/// 1-based line of the first occurrence of `needle` in `src`.
fn line_of(src: &str, needle: &str) -> usize {
    src[..src.find(needle).unwrap()].matches('\n').count() + 1
}

fn case1_json() -> serde_json::Value {
    let spec = StudySpec::from_toml_str(&case("case1-soft-inplane.toml")).unwrap();
    serde_json::to_value(&spec).unwrap()
}

fn json_err(v: &serde_json::Value) -> SpecError {
    match StudySpec::from_json_str(&v.to_string()) {
        Ok(_) => panic!("accepted a bad study: {v}"),
        Err(e) => e,
    }
}

#[test]
fn unknown_field_is_rejected_with_its_path_and_line() {
    let src = case1_with("lock_number = 5.04", "lock_number = 5.04\ncolour = 1");
    let e = toml_err(&src);
    expect(
        &e,
        "rotor.colour",
        &["unknown field `colour`", "lock_number"],
    );
    assert_eq!(e.line, Some(line_of(&src, "colour")));
    // Nested deep, and in JSON.
    let e = toml_err(&case1_with(
        "[optimizer.move_limits]\n",
        "[optimizer.move_limits]\nrelativ = 0.2\n",
    ));
    expect(
        &e,
        "optimizer.move_limits.relativ",
        &["unknown field", "relative"],
    );
    let mut j = case1_json();
    j["design_variables"][1]["units"] = "chords".into();
    expect(
        &json_err(&j),
        "design_variables[1].units",
        &["unknown field `units`"],
    );
    j = case1_json();
    j["tuning"] = 1.into();
    expect(&json_err(&j), "tuning", &["unknown field `tuning`"]);
}

#[test]
fn lower_bound_above_upper_is_rejected() {
    let e = toml_err(&case1_with(
        "bounds = { lower = -0.2, upper = 0.2 }  # ours\nscale = 0.1                      # ours (move",
        "bounds = { lower = 0.5, upper = 0.2 }  # ours\nscale = 0.1                      # ours (move",
    ));
    expect(
        &e,
        "design_variables[1].bounds",
        &["lower 0.5 is above upper 0.2"],
    );
    assert_eq!(
        e.to_string(),
        "design_variables[1].bounds: lower 0.5 is above upper 0.2; lower must be below upper"
    );
}

#[test]
fn negative_stiffness_is_rejected() {
    let mut j = case1_json();
    j["rotor"]["sections"] = serde_json::json!({"distribution": {
        "stations": [0.0, 0.5, 1.0],
        "ei_flap": [0.01, 0.01, 0.01],
        "ei_lag": [0.03, 0.03, 0.03],
        "gj": [0.005, -0.005, 0.005],
        "mass": [1.0, 1.0, 1.0],
        "x_i": [0.0, 0.0, 0.0],
        "x_a": [0.0, 0.0, 0.0],
        "k_m1": [0.0, 0.0, 0.0],
        "k_m2": [0.25, 0.25, 0.25]
    }});
    expect(
        &json_err(&j),
        "rotor.sections.distribution.gj[1]",
        &["-0.005", "greater than 0"],
    );
    // A GJ scale whose bounds allow GJ ≤ 0.
    let e = toml_err(&case1_with(
        "bounds = { lower = 0.3, upper = 2.0 }",
        "bounds = { lower = -0.1, upper = 2.0 }",
    ));
    expect(
        &e,
        "design_variables[0].bounds.lower",
        &["-0.1", "greater than 0"],
    );
}

#[test]
fn advance_ratio_outside_0_to_0_5_is_rejected() {
    for bad in ["0.6", "-0.1"] {
        let e = toml_err(&case1_with(
            "advance_ratio = 0.3 ",
            &format!("advance_ratio = {bad} "),
        ));
        expect(&e, "flight.advance_ratio", &[bad, "0 to 0.5"]);
    }
    // The ends are allowed (hover, and the top of the range).
    for ok in ["0.0", "0.5"] {
        let src = case1_with("advance_ratio = 0.3 ", &format!("advance_ratio = {ok} "));
        StudySpec::from_toml_str(&src).unwrap();
    }
}

#[test]
fn zero_blades_is_rejected() {
    let e = toml_err(&case1_with("blades = 4 ", "blades = 0 "));
    expect(&e, "rotor.blades", &["0", "2 to 12"]);
    let e = toml_err(&case1_with("blades = 4 ", "blades = -4 "));
    assert_eq!(e.field.as_deref(), Some("rotor.blades"), "{e}");
}

#[test]
fn a_constraint_naming_an_unknown_design_variable_is_rejected() {
    let src = case1_with(
        "t_f_method = \"short_period\"      # paper (Eqs. 9-12)\n",
        "t_f_method = \"short_period\"\n\n[[constraints.linear]]\nname = \"cg_ahead_of_ac\"\ncoefficients = { x_a = 1.0, x_j = -1.0 }\nupper = 0.0\n",
    );
    let e = toml_err(&src);
    expect(
        &e,
        "constraints.linear[0].coefficients.x_j",
        &["\"x_j\" is not a design variable", "gj, x_i, x_a"],
    );
    // The same constraint with the right names is accepted.
    let ok = StudySpec::from_toml_str(&src.replace("x_j", "x_i")).unwrap();
    assert_eq!(ok.constraints.linear[0].coefficients["x_i"], -1.0);
    // Per-variable move limits name variables too.
    let e = toml_err(&case1_with(
        "relative = 0.2                   # paper (±20 % throughout)",
        "relative = 0.2\nabsolute = { x_k = 0.05 }",
    ));
    expect(
        &e,
        "optimizer.move_limits.absolute.x_k",
        &["not a design variable"],
    );
}

#[test]
fn a_move_limit_of_0_or_above_1_is_rejected() {
    for bad in ["0.0", "1.5", "-0.2"] {
        let e = toml_err(&case1_with(
            "relative = 0.2                   # paper",
            &format!("relative = {bad} # "),
        ));
        expect(
            &e,
            "optimizer.move_limits.relative",
            &["not a move limit", "more than 0 and at most 1"],
        );
    }
    let ok = case1_with(
        "relative = 0.2                   # paper",
        "relative = 1.0 #",
    );
    StudySpec::from_toml_str(&ok).unwrap();
    // In a schedule stage too.
    let e = toml_err(&edit(
        &case("case2-stiff-inplane.toml"),
        "relative = 0.5 ",
        "relative = 0 ",
    ));
    expect(
        &e,
        "optimizer.move_limits.schedule[0].relative",
        &["not a move limit"],
    );
}

#[test]
fn a_spanwise_station_outside_0_to_1_is_rejected() {
    let e = toml_err(&case3_with(
        "(GJ at 75 % span, relative to baseline)\nstation = 0.75 ",
        "(GJ at 75 % span, relative to baseline)\nstation = 1.2 ",
    ));
    expect(&e, "design_variables[2].station", &["1.2", "0 to 1"]);
    let mut j = case1_json();
    j["rotor"]["sections"] = serde_json::json!({"distribution": {
        "stations": [0.0, 1.5],
        "ei_flap": [0.01, 0.01], "ei_lag": [0.03, 0.03], "gj": [0.005, 0.005],
        "mass": [1.0, 1.0], "x_i": [0.0, 0.0], "x_a": [0.0, 0.0],
        "k_m1": [0.0, 0.0], "k_m2": [0.25, 0.25]
    }});
    expect(
        &json_err(&j),
        "rotor.sections.distribution.stations[1]",
        &["1.5", "0 to 1"],
    );
}

#[test]
fn spanwise_stations_must_span_the_blade_and_be_unique() {
    // Moving the tip station of x_I to 0.9 leaves the distribution undefined at the tip.
    let src = case3_with(
        "name = \"x_i_100\"\ntarget = \"x_i_at\"                # paper (x_I/c at 100 % span)\nstation = 1.0 ",
        "name = \"x_i_100\"\ntarget = \"x_i_at\"\nstation = 0.9 ",
    );
    expect(
        &toml_err(&src),
        "design_variables[4].station",
        &["must include 0 (root) and 1 (tip)"],
    );
    let src = case3_with(
        "name = \"x_i_100\"\ntarget = \"x_i_at\"                # paper (x_I/c at 100 % span)\nstation = 1.0 ",
        "name = \"x_i_100\"\ntarget = \"x_i_at\"\nstation = 0.75 ",
    );
    expect(
        &toml_err(&src),
        "design_variables[7].station",
        &["already sets x_i_at over station 0.75"],
    );
}

#[test]
fn duplicate_design_variable_names_are_rejected() {
    let e = toml_err(&case1_with("name = \"x_a\"", "name = \"gj\""));
    expect(
        &e,
        "design_variables[2].name",
        &["already the name of design_variables[0]"],
    );
}

#[test]
fn malformed_toml_reports_its_line() {
    let src = case1_with("lock_number = 5.04", "lock_number = = 5.04");
    let e = toml_err(&src);
    assert_eq!(e.line, Some(line_of(&src, "lock_number")), "{e}");
    assert_eq!(e.line, Some(12));
    assert!(e.to_string().starts_with("line 12: "), "{e}");
    // An unclosed table header further down.
    let src = case1_with("[numerics]\n", "[numerics\n");
    let e = toml_err(&src);
    assert_eq!(e.line, Some(line_of(&src, "[numerics\n")), "{e}");
    // Malformed JSON says where, too.
    let e = StudySpec::from_json_str("{\"name\": \"x\", ").unwrap_err();
    assert_eq!(e.field, None);
    assert!(e.message.contains("line 1 column"), "{e}");
}

#[test]
fn baseline_outside_bounds_is_rejected() {
    let e = toml_err(&case1_with(
        "baseline = 1.0                   # paper (tuned blade)",
        "baseline = 2.5",
    ));
    expect(
        &e,
        "design_variables[0].baseline",
        &["2.5 is outside the bounds 0.3 to 2"],
    );
}

#[test]
fn nan_and_infinity_are_rejected() {
    let e = toml_err(&case1_with("lock_number = 5.04", "lock_number = nan"));
    expect(&e, "rotor.lock_number", &["not a finite number"]);
    let e = toml_err(&case1_with("q = 0.002", "q = inf"));
    expect(&e, "numerics.finite_difference.q", &["not a finite number"]);
}

#[test]
fn no_design_variables_is_rejected() {
    let mut j = case1_json();
    j["design_variables"] = serde_json::json!([]);
    expect(&json_err(&j), "design_variables", &["no design variables"]);
    let mut j = case1_json();
    j.as_object_mut().unwrap().remove("design_variables");
    expect(&json_err(&j), "design_variables", &["no design variables"]);
}

#[test]
fn wrong_types_name_the_field() {
    let e = toml_err(&case1_with("blades = 4 ", "blades = \"four\" "));
    expect(&e, "rotor.blades", &["invalid type", "u32"]);
    let e = toml_err(&case1_with("target = \"x_a\" ", "target = \"x_b\" "));
    expect(
        &e,
        "design_variables[2].target",
        &["unknown variant `x_b`", "gj_scale_at"],
    );
}

#[test]
fn given_starting_sets_must_set_every_variable_within_bounds() {
    let src = case1_with("gj = 0.9\nx_i = 0.0\nx_a = 0.0", "gj = 0.9\nx_i = 0.0");
    expect(
        &toml_err(&src),
        "optimizer.starting_set.given[1].x_a",
        &["missing"],
    );
    let src = case1_with("gj = 0.9\n", "gj = 2.9\n");
    expect(
        &toml_err(&src),
        "optimizer.starting_set.given[1].gj",
        &["outside the bounds"],
    );
    let src = case1_with("gj = 0.9\n", "gj = 0.9\nx_q = 0.0\n");
    expect(
        &toml_err(&src),
        "optimizer.starting_set.given[1].x_q",
        &["not a design variable"],
    );
    let mut j = case1_json();
    j["optimizer"]["starting_set"]["given"]
        .as_array_mut()
        .unwrap()
        .truncate(3);
    expect(
        &json_err(&j),
        "optimizer.starting_set.given",
        &["3 designs given", "N + 1 = 4"],
    );
}

#[test]
fn other_rules_name_their_fields() {
    // Aliasing: 17 azimuth points cannot carry the study's 8 harmonics.
    let e = toml_err(&case1_with("azimuth_points = 32", "azimuth_points = 17"));
    expect(
        &e,
        "numerics.azimuth_points",
        &["aliasing", "2 × harmonics + 1 = 17"],
    );
    // A no-inflexion T_F that would satisfy the constraint.
    let e = toml_err(&case1_with(
        "t_f_no_inflexion_s = 5.0",
        "t_f_no_inflexion_s = 1.5",
    ));
    expect(
        &e,
        "constraints.t_f_no_inflexion_s",
        &["not above the limit"],
    );
    // An external target needs an external analysis.
    let e = toml_err(&case1_with("target = \"x_a\" ", "target = \"external\" "));
    expect(&e, "design_variables[2].target", &["external analysis"]);
    // A uniform target cannot take a station.
    let e = toml_err(&case1_with(
        "target = \"x_a\" ",
        "station = 0.5\ntarget = \"x_a\" ",
    ));
    expect(&e, "design_variables[2].station", &["takes no station"]);
    // Neither chord nor solidity.
    let e = toml_err(&case1_with("solidity = 0.07 ", ""));
    expect(&e, "rotor", &["chord", "solidity"]);
    // Chord and solidity that disagree.
    let e = toml_err(&case1_with(
        "solidity = 0.07 ",
        "solidity = 0.07\nchord = 0.08 ",
    ));
    expect(&e, "rotor.solidity", &["disagrees"]);
    // A hingeless blade below 1/rev in flap.
    let e = toml_err(&case1_with("flap_frequency = 1.12", "flap_frequency = 0.9"));
    expect(&e, "rotor.sections.tuned.flap_frequency", &["above 1/rev"]);
    // Schedule stages out of order.
    let e = toml_err(&edit(
        &case("case2-stiff-inplane.toml"),
        "from_design = 17",
        "from_design = 10",
    ));
    expect(
        &e,
        "optimizer.move_limits.schedule[1].from_design",
        &["must be above 12"],
    );
    // A bad name.
    let e = toml_err(&case1_with("name = \"x_a\"", "name = \"x a\""));
    expect(&e, "design_variables[2].name", &["not a valid name"]);
}

#[test]
fn serde_deserialize_validates_too() {
    let mut j = case1_json();
    j["flight"]["advance_ratio"] = 0.7.into();
    let e = serde_json::from_value::<StudySpec>(j).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("flight.advance_ratio: 0.7 is outside"),
        "{e}"
    );
    let e = toml::from_str::<StudySpec>(&case1_with("blades = 4 ", "blades = 0 ")).unwrap_err();
    assert!(e.to_string().contains("rotor.blades: 0 is outside"), "{e}");
}

#[test]
fn spec_errors_become_error_bodies() {
    let e = toml_err(&case1_with("blades = 4 ", "blades = 0 "));
    let body = serde_json::to_value(e.to_body()).unwrap();
    assert_eq!(body["code"], "invalid_study");
    assert_eq!(body["status"], 422);
    assert_eq!(body["field"], "rotor.blades");
    assert!(
        body["detail"]
            .as_str()
            .unwrap()
            .starts_with("rotor.blades: 0 is outside")
    );
}

#[test]
fn a_destabilizing_pitch_rate_moment_is_rejected() {
    let e = toml_err(&case1_with(
        "pitch_rate_moment = -0.7853981633974483",
        "pitch_rate_moment = 0.5",
    ));
    expect(
        &e,
        "rotor.pitch_rate_moment",
        &["0.5 is outside the allowed range -2 to 0"],
    );
}

#[test]
fn control_characters_in_the_name_or_description_are_refused() {
    for (name, shown) in [
        ("a\u{0}b", "\\0"),
        ("x\u{1b}[31m", "\\u{1b}"),
        ("two\nlines", "\\n"),
    ] {
        let mut v = case1_json();
        v["name"] = serde_json::json!(name);
        let e = json_err(&v);
        expect(&e, "name", &["control character", shown]);
    }
    let mut v = case1_json();
    v["description"] = serde_json::json!("ok\nwith\ttabs");
    assert!(
        serde_json::from_value::<rotor_api::StudySpec>(v.clone())
            .unwrap()
            .validate()
            .is_ok()
    );
    v["description"] = serde_json::json!("bell\u{7}");
    expect(&json_err(&v), "description", &["control character"]);
}
