//! The airframe fields (`aircraft.fuselage`, the tail's area, height, setting angle
//! and downwash): defaults, and bad values refused with the field named.

use rotor_api::{SpecError, StudySpec};

fn case1() -> serde_json::Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../studies/case1-soft-inplane.toml"
    );
    let spec = StudySpec::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    serde_json::to_value(&spec).unwrap()
}

fn err(v: &serde_json::Value) -> SpecError {
    match StudySpec::from_json_str(&v.to_string()) {
        Ok(_) => panic!("accepted a bad study: {}", v["aircraft"]),
        Err(e) => e,
    }
}

fn expect(e: &SpecError, field: &str, word: &str) {
    assert_eq!(e.field.as_deref(), Some(field), "{e}");
    assert!(
        e.message.contains(word),
        "{word:?} missing from {:?}",
        e.message
    );
}

/// Removes the tail's size, whichever form the file uses.
fn without_size(mut v: serde_json::Value) -> serde_json::Value {
    let t = v["aircraft"]["tail"].as_object_mut().unwrap();
    t.remove("area_ratio");
    t.remove("area");
    v
}

#[test]
fn a_tail_by_area_and_a_fuselage_parse_and_round_trip() {
    let mut v = without_size(case1());
    v["aircraft"]["tail"]["area"] = 0.0106.into();
    v["aircraft"]["tail"]["height"] = 0.05.into();
    v["aircraft"]["tail"]["setting_angle_deg"] = 2.0.into();
    v["aircraft"]["tail"]["downwash_factor"] = 1.0.into();
    v["aircraft"]["fuselage"] =
        serde_json::json!({"lift": [0.0, 0.02], "pitch_moment": [0.0, 0.012]});
    let spec = StudySpec::from_json_str(&v.to_string()).unwrap();
    let t = &spec.aircraft.tail;
    assert_eq!((t.area, t.area_ratio, t.height), (Some(0.0106), None, 0.05));
    // S_t a_t/(σ a A) from S_t/A and a_t.
    let cap = t.lift_capability(spec.rotor.solidity_ratio(), spec.rotor.lift_slope);
    let expect = 0.0106 * t.lift_slope / (spec.rotor.solidity_ratio() * spec.rotor.lift_slope);
    assert!((cap - expect).abs() < 1e-15);
    let f = spec.aircraft.fuselage.as_ref().unwrap();
    assert_eq!(
        (f.lift.len(), f.drag.len(), f.pitch_moment.len()),
        (2, 0, 2)
    );
    let back = StudySpec::from_json_str(&serde_json::to_string(&spec).unwrap()).unwrap();
    assert_eq!(back, spec);
}

#[test]
fn a_study_without_the_new_fields_serializes_as_before() {
    // The frozen copy of the case-1 file from before the airframe fields.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../physics/tests/golden/case1-legacy.toml"
    );
    let spec = StudySpec::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let v = serde_json::to_value(&spec).unwrap();
    let tail = v["aircraft"]["tail"].as_object().unwrap();
    for k in ["height", "setting_angle_deg", "downwash_factor", "area"] {
        assert!(
            !tail.contains_key(k),
            "{k} written for a study that does not set it"
        );
    }
    assert!(v["aircraft"].get("fuselage").is_none());
}

#[test]
fn bad_airframe_values_are_refused_with_the_field() {
    let mut both = case1();
    both["aircraft"]["tail"]["area"] = 0.01.into();
    both["aircraft"]["tail"]["area_ratio"] = 0.05.into();
    expect(&err(&both), "aircraft.tail.area", "not both");

    let neither = without_size(case1());
    expect(&err(&neither), "aircraft.tail.area_ratio", "missing");

    let mut big = without_size(case1());
    big["aircraft"]["tail"]["area"] = 0.9.into();
    expect(&err(&big), "aircraft.tail.area", "outside");

    for (field, value) in [
        ("downwash_factor", 2.5),
        ("downwash_factor", -0.1),
        ("height", 1.5),
        ("setting_angle_deg", 30.0),
    ] {
        let mut v = case1();
        v["aircraft"]["tail"][field] = value.into();
        expect(&err(&v), &format!("aircraft.tail.{field}"), "outside");
    }

    let mut many = case1();
    many["aircraft"]["fuselage"] =
        serde_json::json!({"pitch_moment": [0.0, 0.1, 0.0, 0.0, 0.0, 0.0, 0.1]});
    expect(&err(&many), "aircraft.fuselage.pitch_moment", "at most 6");

    let mut huge = case1();
    huge["aircraft"]["fuselage"] = serde_json::json!({"lift": [0.0, 1e3]});
    expect(&err(&huge), "aircraft.fuselage.lift[1]", "outside");

    let mut unknown = case1();
    unknown["aircraft"]["fuselage"] = serde_json::json!({"moment": [0.0, 0.01]});
    let e = err(&unknown);
    assert!(e.to_string().contains("moment"), "{e}");

    let mut cm = case1();
    cm["rotor"]["section_pitching_moment"] = 0.5.into();
    expect(&err(&cm), "rotor.section_pitching_moment", "outside");
}
