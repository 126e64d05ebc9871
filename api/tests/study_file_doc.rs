//! `docs/study-file.md` documents every field of the study file, and nothing else.
//!
//! The known fields are read from specs, not from the doc: the three study files and
//! the fragments below, each parsed by `StudySpec::from_toml_str` and serialized back
//! to JSON and TOML values, whose key paths are walked. That these specs hold every
//! field and enum alternative the spec declares is itself checked, by asking serde:
//! an unknown key (or variant) put into each table makes the parser list the fields
//! (or variants) it expects. Then every leaf path must be the first cell of a row of
//! one of the doc's field tables, every table path must appear in backticks, every
//! first cell must be a known path, the string values of enums must be listed in
//! their rows, and the TOML examples of the doc must parse.

use std::collections::BTreeSet;

use rotor_api::StudySpec;
use rotor_api::study::VariableTarget;

const FILES: [&str; 4] = [
    "case1-soft-inplane.toml",
    "case2-stiff-inplane.toml",
    "case3-starting-set.toml",
    "case4-speed-range.toml",
];

/// Tables whose keys are the user's design-variable names rather than fields; the doc
/// writes such a key as `<variable>`.
const NAME_MAPS: [&str; 4] = [
    "constraints.linear[].coefficients",
    "optimizer.move_limits.absolute",
    "optimizer.move_limits.schedule[].absolute",
    "optimizer.starting_set.given[]",
];
const NAME_KEY: &str = "<variable>";

/// Tables whose keys are the study's condition names; the doc writes `<condition>`.
const CONDITION_MAPS: [&str; 1] = ["objective.weights"];
const CONDITION_KEY: &str = "<condition>";

/// Tables holding one alternative of an enum (and the tail, whose size is one of two
/// exclusive fields): a fragment that sets one replaces the base's table instead of
/// merging into it.
const ENUM_TABLES: [&str; 5] = [
    "objective",
    "rotor.sections",
    "analysis",
    "optimizer.starting_set",
    "aircraft.tail",
];

/// Every enum of the spec, by the path of its value.
const ENUM_PATHS: [&str; 7] = [
    "objective.kind",
    "rotor.sections",
    "analysis",
    "optimizer.starting_set",
    "design_variables[].target",
    "constraints.t_f_method",
    "sweep.kind",
];

/// The key (or variant) the spec does not know, whose error lists what it knows.
const PROBE: &str = "zz_probe";

/// The optional fields the study files leave out, on case 2 (move-limit schedule,
/// given start).
const FULL_TUNED_GIVEN: &str = r#"
description = "every optional field"
[rotor]
chord = 0.054977871437821385   # = πσ/N_b for σ = 0.07, N_b = 4
solidity = 0.07
[constraints]
linear = [ { name = "cg_ahead_of_ac", coefficients = { x_a = 1.0, x_i = -1.0 }, upper = 0.0 } ]
[optimizer.move_limits]
absolute = { gj = 0.2 }
"#;

/// The other alternatives, on case 3 (spanwise variables, generated start):
/// tabulated sections, an external analysis and an external variable.
const DISTRIBUTION_EXTERNAL: &str = r#"
[rotor.sections.distribution]
stations = [0.0, 1.0]
ei_flap = [0.01, 0.01]
ei_lag = [0.02, 0.02]
gj = [0.003, 0.003]
mass = [1.0, 1.0]
x_i = [0.0, 0.0]
x_a = [0.0, 0.0]
k_m1 = [0.0, 0.0]
k_m2 = [0.25, 0.25]
[rotor]
section_pitching_moment = -0.01
[aircraft.tail]
lift_slope = 4.5
area = 0.0106
arm = 1.0
height = 0.05
setting_angle_deg = 2.0
downwash_factor = 1.0
[aircraft.fuselage]
lift = [0.0, 0.02]
drag = [0.0, 0.0, 0.1]
pitch_moment = [0.0, 0.012]
[constraints]
t_f_method = "four_state"
[analysis.external]
command = "my-code"
constraints = 3
[optimizer]
max_designs = 20
"#;

/// The three kinds of sweep, on case 1: every field of `[sweep]`.
const SWEEP_LIST: &str = r#"
[sweep]
kind = "list"
[[sweep.parameters]]
name = "rotor.lock_number"
values = [5.5, 7.0]
"#;
const SWEEP_GRID: &str = r#"
[sweep]
kind = "grid"
[[sweep.parameters]]
name = "gj"
levels = [0.8, 1.0]
"#;
const SWEEP_LHS: &str = r#"
[sweep]
kind = "latin_hypercube"
samples = 4
seed = 3
[[sweep.parameters]]
name = "aircraft.tail.area_ratio"
bounds = { lower = 0.04, upper = 0.08 }
"#;

/// Case 4's other objectives and every optional field of a condition.
const CONDITIONS_AT: &str = r#"
[[conditions]]
name = "hover_ige"
advance_ratio = 0.0
weight_coefficient = 0.0045
cg_ahead_of_mast = 0.01
cg_below_hub = 0.2
air_density_kg_m3 = 1.0
constraints = ["aeroelastic_stability", "root_flap_bending"]
[[conditions]]
name = "cruise"
advance_ratio = 0.3
[objective]
kind = "condition"
condition = "cruise"
"#;
const CONDITIONS_WEIGHTED: &str = r#"
[objective]
kind = "weighted_sum"
weights = { mu10 = 1.0, mu35 = 2.0 }
"#;

fn root() -> String {
    format!("{}/..", env!("CARGO_MANIFEST_DIR"))
}

fn read(rel: &str) -> String {
    let path = format!("{}/{rel}", root());
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn study_table(file: &str) -> toml::Table {
    read(&format!("studies/{file}"))
        .parse()
        .unwrap_or_else(|e| panic!("{file}: {e}"))
}

fn join(parent: &str, key: &str) -> String {
    if parent.is_empty() {
        key.to_string()
    } else {
        format!("{parent}.{key}")
    }
}

/// Deep merge of `frag` into `base`: tables merge, everything else (arrays included)
/// replaces, and an enum's table is replaced whole.
fn merge(base: &mut toml::Table, frag: &toml::Table, path: &str) {
    for (k, v) in frag {
        let p = join(path, k);
        match (base.get_mut(k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(f))
                if !ENUM_TABLES.contains(&p.as_str()) =>
            {
                merge(b, f, &p)
            }
            _ => {
                base.insert(k.clone(), v.clone());
            }
        }
    }
}

fn parse_merged(base: toml::Table, frag: &str, what: &str) -> StudySpec {
    let frag: toml::Table = frag
        .parse()
        .unwrap_or_else(|e| panic!("{what}: not TOML: {e}\n{frag}"));
    let mut t = base;
    // `[[conditions]]` takes the place of the base's `[flight]`.
    if frag.contains_key("conditions") {
        t.remove("flight");
    }
    merge(&mut t, &frag, "");
    let text = toml::to_string(&t).unwrap();
    StudySpec::from_toml_str(&text).unwrap_or_else(|e| panic!("{what}: {e}\n{text}"))
}

/// Case 1 with the generated starting set, so that a fragment may replace the design
/// variables: the base of the doc's examples.
fn example_base() -> toml::Table {
    let mut t = study_table("case1-soft-inplane.toml");
    let start: toml::Table = "[optimizer.starting_set.generated]".parse().unwrap();
    merge(&mut t, &start, "");
    t
}

/// The study files and the fragments: together every field and alternative.
fn coverage_specs() -> Vec<(String, StudySpec)> {
    let mut specs: Vec<(String, StudySpec)> = FILES
        .iter()
        .map(|f| {
            let s = StudySpec::from_toml_str(&read(&format!("studies/{f}")))
                .unwrap_or_else(|e| panic!("{f}: {e}"));
            (f.to_string(), s)
        })
        .collect();
    for (name, base, frag) in [
        ("SWEEP_LIST", FILES[0], SWEEP_LIST),
        ("SWEEP_GRID", FILES[0], SWEEP_GRID),
        ("SWEEP_LHS", FILES[0], SWEEP_LHS),
        ("FULL_TUNED_GIVEN", FILES[1], FULL_TUNED_GIVEN),
        ("CONDITIONS_AT", FILES[3], CONDITIONS_AT),
        ("CONDITIONS_WEIGHTED", FILES[3], CONDITIONS_WEIGHTED),
        ("DISTRIBUTION_EXTERNAL", FILES[2], DISTRIBUTION_EXTERNAL),
    ] {
        specs.push((name.into(), parse_merged(study_table(base), frag, name)));
    }
    let mut external = specs.last().unwrap().1.clone();
    let mut var = external.design_variables[0].clone();
    var.name = "tip_mass".into();
    var.target = VariableTarget::External;
    var.station = None;
    external.design_variables.push(var);
    external.validate().expect("external variable");
    specs.push(("DISTRIBUTION_EXTERNAL + external variable".into(), external));
    specs
}

#[derive(Default, Debug, PartialEq)]
struct Paths {
    /// Scalars and arrays of scalars.
    leaves: BTreeSet<String>,
    /// Tables and arrays of tables (not their elements).
    tables: BTreeSet<String>,
    /// Where a struct sits, elements of arrays included: the tables a key can be
    /// added to (not the enums' and the name maps).
    structs: BTreeSet<String>,
    /// (path, value) of the string leaves.
    strings: BTreeSet<(String, String)>,
}

impl Paths {
    fn knows(&self, path: &str) -> bool {
        self.leaves.contains(path) || self.tables.contains(path)
    }

    fn extend(&mut self, other: Paths) {
        self.leaves.extend(other.leaves);
        self.tables.extend(other.tables);
        self.structs.extend(other.structs);
        self.strings.extend(other.strings);
    }
}

fn walk_json(path: &str, v: &serde_json::Value, out: &mut Paths) {
    use serde_json::Value;
    match v {
        Value::Object(m) => {
            table_at(path, out);
            for (k, x) in m {
                walk_json(&join(path, key_of(path, k)), x, out);
            }
        }
        Value::Array(a) if a.iter().any(Value::is_object) => {
            out.tables.insert(path.to_string());
            for x in a {
                walk_json(&format!("{path}[]"), x, out);
            }
        }
        Value::String(s) => leaf_at(path, Some(s), out),
        _ => leaf_at(path, None, out),
    }
}

fn walk_toml(path: &str, v: &toml::Value, out: &mut Paths) {
    use toml::Value;
    match v {
        Value::Table(m) => {
            table_at(path, out);
            for (k, x) in m {
                walk_toml(&join(path, key_of(path, k)), x, out);
            }
        }
        Value::Array(a) if a.iter().any(Value::is_table) => {
            out.tables.insert(path.to_string());
            for x in a {
                walk_toml(&format!("{path}[]"), x, out);
            }
        }
        Value::String(s) => leaf_at(path, Some(s), out),
        _ => leaf_at(path, None, out),
    }
}

fn key_of<'a>(path: &str, key: &'a str) -> &'a str {
    if NAME_MAPS.contains(&path) {
        NAME_KEY
    } else if CONDITION_MAPS.contains(&path) {
        CONDITION_KEY
    } else {
        key
    }
}

fn table_at(path: &str, out: &mut Paths) {
    if !path.is_empty() && !path.ends_with("[]") {
        out.tables.insert(path.to_string());
    }
    let element = path.replace("[]", "");
    if !NAME_MAPS.contains(&path)
        && !CONDITION_MAPS.contains(&path)
        && !ENUM_PATHS.iter().any(|e| e.replace("[]", "") == element)
    {
        out.structs.insert(path.to_string());
    }
}

fn leaf_at(path: &str, s: Option<&String>, out: &mut Paths) {
    out.leaves.insert(path.to_string());
    if let Some(s) = s {
        out.strings.insert((path.to_string(), s.clone()));
    }
}

fn paths_of(name: &str, s: &StudySpec) -> Paths {
    let mut j = Paths::default();
    walk_json("", &serde_json::to_value(s).unwrap(), &mut j);
    let mut t = Paths::default();
    walk_toml("", &toml::Value::try_from(s).unwrap(), &mut t);
    assert_eq!(j, t, "{name}: JSON and TOML paths differ");
    t
}

/// The paths of the specs, the same whether serialized to JSON or to TOML.
fn spec_paths(specs: &[(String, StudySpec)]) -> Paths {
    let mut all = Paths::default();
    for (name, s) in specs {
        all.extend(paths_of(name, s));
    }
    all
}

/// The value at `path` (`a.b[].c`, first element of each array) in `t`.
fn value_at<'a>(t: &'a mut toml::Table, path: &str) -> Option<&'a mut toml::Value> {
    let mut segments = path.split('.');
    let first = segments.next()?;
    let mut v = element(t.get_mut(first.trim_end_matches("[]"))?, first)?;
    for seg in segments {
        let next = v.as_table_mut()?.get_mut(seg.trim_end_matches("[]"))?;
        v = element(next, seg)?;
    }
    Some(v)
}

fn element<'a>(v: &'a mut toml::Value, segment: &str) -> Option<&'a mut toml::Value> {
    if segment.ends_with("[]") {
        v.as_array_mut()?.first_mut()
    } else {
        Some(v)
    }
}

/// What the parser expects instead of `PROBE` in `t`: the names in backticks after
/// "expected" in its error.
fn expected(t: toml::Table, what: &str) -> Vec<String> {
    let text = toml::to_string(&t).unwrap();
    let e = StudySpec::from_toml_str(&text).expect_err(what);
    // An enum alternative without fields (`[objective] kind = "worst_case"`).
    if e.message == format!("unknown field `{PROBE}`, there are no fields") {
        return Vec::new();
    }
    let unknown = [
        format!("unknown field `{PROBE}`, expected"),
        format!("unknown variant `{PROBE}`, expected"),
    ];
    assert!(
        unknown.iter().any(|u| e.message.starts_with(u.as_str())),
        "{what}: {e}"
    );
    let (_, list) = e.message.split_once("expected").unwrap();
    code_spans(list).into_iter().map(str::to_string).collect()
}

/// Every field and enum alternative the spec declares at the places the `specs`
/// reach, as paths (enum alternatives as `path = "variant"`).
fn declared(specs: &[(String, StudySpec)]) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for (name, s) in specs {
        let t = toml::Table::try_from(s).unwrap();
        for st in &paths_of(name, s).structs {
            let mut probe = t.clone();
            let table = if st.is_empty() {
                &mut probe
            } else {
                value_at(&mut probe, st).unwrap().as_table_mut().unwrap()
            };
            table.insert(PROBE.into(), toml::Value::Integer(0));
            for f in expected(probe, &format!("{name}, key added to `{st}`")) {
                out.insert(join(st, &f));
            }
        }
        for e in ENUM_PATHS {
            let mut probe = t.clone();
            let Some(v) = value_at(&mut probe, e) else {
                continue;
            };
            *v = toml::Value::String(PROBE.into());
            for variant in expected(probe, &format!("{name}, variant set at `{e}`")) {
                out.insert(format!("{e} = \"{variant}\""));
            }
        }
    }
    out
}

#[test]
fn coverage_specs_hold_every_field_and_alternative() {
    let specs = coverage_specs();
    let paths = spec_paths(&specs);
    let declared = declared(&specs);
    assert!(
        declared.contains("rotor.sections.tuned.k_m2"),
        "{declared:?}"
    );
    assert!(declared.contains("design_variables[].target = \"x_i_at\""));
    let missing: Vec<&String> = declared
        .iter()
        .filter(|d| match d.split_once(" = ") {
            None => !paths.knows(d),
            Some((p, v)) => {
                let v = v.trim_matches('"');
                !paths.tables.contains(&join(p, v))
                    && !paths.strings.contains(&(p.to_string(), v.to_string()))
            }
        })
        .collect();
    assert!(
        missing.is_empty(),
        "declared by the spec but in no coverage spec (add them to a fragment here, then to the doc): {missing:?}"
    );
}

/// Backticked spans of `text`.
fn code_spans(text: &str) -> Vec<&str> {
    text.split('`').skip(1).step_by(2).collect()
}

/// `[a.b]`, `[[a]]` → `a.b`, `a`; a path `a[].b` is left alone.
fn unbracket(span: &str) -> &str {
    if span.starts_with('[') {
        span.trim_start_matches('[').trim_end_matches(']')
    } else {
        span
    }
}

/// The rows of the doc's field tables (the tables whose header starts `| path |`):
/// first-cell path and the whole row.
fn field_rows(doc: &str) -> Vec<(String, String)> {
    let mut rows = Vec::new();
    let mut in_field_table = false;
    for l in doc.lines() {
        if !l.starts_with('|') {
            in_field_table = false;
        } else if l.starts_with("| path |") {
            in_field_table = true;
        } else if in_field_table && !l.starts_with("|-") {
            let first = l.split('|').nth(1).unwrap_or_default();
            let span = code_spans(first).first().copied().unwrap_or(first.trim());
            rows.push((span.to_string(), l.to_string()));
        }
    }
    rows
}

fn doc() -> String {
    read("docs/study-file.md")
}

/// Leaf paths of the spec without a row, and table paths never named, in `doc`.
fn undocumented(doc: &str, paths: &Paths) -> Vec<String> {
    let rows: BTreeSet<String> = field_rows(doc).into_iter().map(|(p, _)| p).collect();
    let spans: BTreeSet<&str> = code_spans(doc).into_iter().map(unbracket).collect();
    let leaves = paths.leaves.iter().filter(|p| !rows.contains(*p));
    let tables = paths.tables.iter().filter(|p| !spans.contains(p.as_str()));
    leaves.chain(tables).cloned().collect()
}

/// First cells of the field tables of `doc` that are not paths of the spec.
fn unknown_rows(doc: &str, paths: &Paths) -> Vec<String> {
    field_rows(doc)
        .into_iter()
        .map(|(p, _)| p)
        .filter(|p| !paths.leaves.contains(p) && !paths.tables.contains(p))
        .collect()
}

#[test]
fn every_field_of_the_spec_has_a_row_in_the_doc() {
    let missing = undocumented(&doc(), &spec_paths(&coverage_specs()));
    assert!(
        missing.is_empty(),
        "fields without a row (tables never named) in docs/study-file.md: {missing:?}"
    );
}

#[test]
fn every_row_of_the_doc_is_a_field_of_the_spec() {
    let unknown = unknown_rows(&doc(), &spec_paths(&coverage_specs()));
    assert!(
        unknown.is_empty(),
        "rows of docs/study-file.md that are not fields of the spec: {unknown:?}"
    );
}

#[test]
fn the_checks_report_a_removed_row_and_an_invented_one() {
    let paths = spec_paths(&coverage_specs());
    let doc = doc();
    let row = "| `rotor.lock_number` |";
    assert!(doc.contains(row));
    let mutated = doc.replace(row, "| lock number |").replace(
        "| `rotor.blades` |",
        "| `rotor.twist` | x |\n| `rotor.blades` |",
    );
    assert_eq!(undocumented(&mutated, &paths), ["rotor.lock_number"]);
    // A row whose first cell is not a backticked path is reported as it stands.
    assert_eq!(
        unknown_rows(&mutated, &paths),
        ["rotor.twist", "lock number"]
    );
    // A table named only inside a longer path is not named.
    let mutated = doc.replace("`[aircraft.tail]`", "the tail table");
    assert_eq!(undocumented(&mutated, &paths), ["aircraft.tail"]);
}

#[test]
fn enum_values_are_listed_in_their_rows() {
    let rows = field_rows(&doc());
    let paths = spec_paths(&coverage_specs());
    let mut listed = 0;
    for (path, value) in &paths.strings {
        if !ENUM_PATHS.contains(&path.as_str()) {
            continue;
        }
        let (_, r) = rows
            .iter()
            .find(|(p, _)| p == path)
            .unwrap_or_else(|| panic!("no row for `{path}`"));
        let quoted = format!("\"{value}\"");
        assert!(
            code_spans(r).contains(&quoted.as_str()),
            "the row of `{path}` does not list `{quoted}`: {r}"
        );
        listed += 1;
    }
    // Six targets, two T_F methods, "builtin", three sweep kinds, three objectives.
    assert_eq!(listed, 15);
}

#[test]
fn toml_examples_of_the_doc_parse() {
    let doc = doc();
    let blocks: Vec<&str> = doc
        .split("```toml\n")
        .skip(1)
        .map(|b| b.split("```").next().unwrap())
        .collect();
    assert!(blocks.len() >= 8, "{} TOML examples", blocks.len());
    for (i, b) in blocks.iter().enumerate() {
        parse_merged(example_base(), b, &format!("example {}", i + 1));
    }
}
