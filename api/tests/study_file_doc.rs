//! `docs/study-file.md` documents every field of the study file, and nothing else.
//!
//! The known fields are read from specs, not from the doc: the three study files and
//! two fragments below (every optional field and every enum alternative), each
//! parsed by `StudySpec::from_toml_str` and serialized back to JSON and TOML values.
//! Every leaf path must be the first cell of a row of one of the doc's field tables,
//! every table path must appear in backticks, and every path in a first cell must be
//! known. The TOML examples of the doc must parse, and the enum values must be listed
//! in the rows of their fields.

use std::collections::BTreeSet;

use rotor_api::StudySpec;
use rotor_api::study::{AnalysisChoice, SectionProperties, StartingSet, TfMethod, VariableTarget};

const FILES: [&str; 3] = [
    "case1-soft-inplane.toml",
    "case2-stiff-inplane.toml",
    "case3-starting-set.toml",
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

/// Tables holding one alternative of an enum: a fragment that sets one replaces the
/// base's alternative instead of merging into it.
const ENUM_TABLES: [&str; 3] = ["rotor.sections", "analysis", "optimizer.starting_set"];

/// Every optional field present, on case 2 (move-limit schedule, given start).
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
[analysis.external]
command = "my-code"
constraints = 3
[optimizer]
max_designs = 20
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

/// The study files and the two fragments: together every field and alternative.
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
        ("FULL_TUNED_GIVEN", FILES[1], FULL_TUNED_GIVEN),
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

#[derive(Default)]
struct Paths {
    /// Scalars and arrays of scalars.
    leaves: BTreeSet<String>,
    /// Tables and arrays of tables.
    tables: BTreeSet<String>,
}

fn walk_json(path: &str, v: &serde_json::Value, out: &mut Paths) {
    use serde_json::Value;
    match v {
        Value::Object(m) => {
            if !path.is_empty() && !path.ends_with("[]") {
                out.tables.insert(path.to_string());
            }
            for (k, x) in m {
                let key = if NAME_MAPS.contains(&path) {
                    NAME_KEY
                } else {
                    k
                };
                walk_json(&join(path, key), x, out);
            }
        }
        Value::Array(a) if a.iter().any(Value::is_object) => {
            out.tables.insert(path.to_string());
            for x in a {
                walk_json(&format!("{path}[]"), x, out);
            }
        }
        _ => {
            out.leaves.insert(path.to_string());
        }
    }
}

fn walk_toml(path: &str, v: &toml::Value, out: &mut Paths) {
    use toml::Value;
    match v {
        Value::Table(m) => {
            if !path.is_empty() && !path.ends_with("[]") {
                out.tables.insert(path.to_string());
            }
            for (k, x) in m {
                let key = if NAME_MAPS.contains(&path) {
                    NAME_KEY
                } else {
                    k
                };
                walk_toml(&join(path, key), x, out);
            }
        }
        Value::Array(a) if a.iter().any(Value::is_table) => {
            out.tables.insert(path.to_string());
            for x in a {
                walk_toml(&format!("{path}[]"), x, out);
            }
        }
        _ => {
            out.leaves.insert(path.to_string());
        }
    }
}

/// The paths of the specs, the same whether serialized to JSON or to TOML.
fn spec_paths(specs: &[(String, StudySpec)]) -> Paths {
    let mut all = Paths::default();
    for (name, s) in specs {
        let mut j = Paths::default();
        walk_json("", &serde_json::to_value(s).unwrap(), &mut j);
        let mut t = Paths::default();
        walk_toml("", &toml::Value::try_from(s).unwrap(), &mut t);
        assert_eq!(
            j.leaves, t.leaves,
            "{name}: JSON and TOML leaf paths differ"
        );
        assert_eq!(
            j.tables, t.tables,
            "{name}: JSON and TOML table paths differ"
        );
        all.leaves.extend(j.leaves);
        all.tables.extend(j.tables);
    }
    all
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
fn coverage_specs_hold_every_enum_alternative() {
    // Exhaustive matches: a new variant does not compile until it is added here (and
    // to the doc, by `enum_values_are_listed_in_their_rows`).
    let specs = coverage_specs();
    let mut seen = BTreeSet::new();
    for (_, s) in &specs {
        seen.insert(match s.rotor.sections {
            SectionProperties::Tuned(_) => "tuned",
            SectionProperties::Distribution(_) => "distribution",
        });
        seen.insert(match s.analysis {
            AnalysisChoice::Builtin => "builtin",
            AnalysisChoice::External(_) => "external analysis",
        });
        seen.insert(match s.optimizer.starting_set {
            StartingSet::Given(_) => "given",
            StartingSet::Generated(_) => "generated",
        });
    }
    assert_eq!(seen.len(), 6, "{seen:?}");
}

fn all_targets() -> Vec<VariableTarget> {
    use VariableTarget::*;
    let all = vec![GjScale, XI, XA, GjScaleAt, XIAt, External];
    for t in &all {
        match t {
            GjScale | XI | XA | GjScaleAt | XIAt | External => {}
        }
    }
    all
}

fn all_tf_methods() -> Vec<TfMethod> {
    let all = vec![TfMethod::ShortPeriod, TfMethod::FourState];
    for m in &all {
        match m {
            TfMethod::ShortPeriod | TfMethod::FourState => {}
        }
    }
    all
}

fn wire_name<T: serde::Serialize>(v: T) -> String {
    serde_json::to_value(v)
        .unwrap()
        .as_str()
        .unwrap()
        .to_string()
}

#[test]
fn enum_values_are_listed_in_their_rows() {
    let rows = field_rows(&doc());
    let row = |path: &str| -> String {
        rows.iter()
            .find(|(p, _)| p == path)
            .map(|(_, r)| r.clone())
            .unwrap_or_else(|| panic!("no row for `{path}`"))
    };
    let lists: [(&str, Vec<String>); 3] = [
        (
            "design_variables[].target",
            all_targets().into_iter().map(wire_name).collect(),
        ),
        (
            "constraints.t_f_method",
            all_tf_methods().into_iter().map(wire_name).collect(),
        ),
        ("analysis", vec![wire_name(AnalysisChoice::Builtin)]),
    ];
    for (path, values) in lists {
        let r = row(path);
        let spans = code_spans(&r);
        for v in values {
            let quoted = format!("\"{v}\"");
            assert!(
                spans.contains(&quoted.as_str()),
                "the row of `{path}` does not list `{quoted}`: {r}"
            );
        }
    }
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
