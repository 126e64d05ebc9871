//! The sweep: a study whose designs are given up front instead of by the
//! optimizer — a list, a full-factorial grid or a seeded Latin hypercube over
//! design variables (by name) and study-file parameters (by dotted path, as
//! `StudySpec::with_parameters` takes them).
//!
//! The designs are a pure function of the spec ([`StudySpec::sweep_designs`]), so
//! the same spec always gives the same designs, in the same order.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

use super::check::{self, Check, index, join};
use super::parameters::is_parameter_path;
use super::{Bounds, StudySpec};
use crate::error::SpecError;

/// The most designs one sweep may have.
pub const MAX_SWEEP_DESIGNS: usize = 1000;

/// `[sweep]`: the designs of a study that is not optimized.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// How the designs are formed from the parameters.
    pub kind: SweepKind,
    /// The swept parameters, in this order (the grid's first varies slowest).
    pub parameters: Vec<SweepParameter>,
    /// Number of designs of a Latin hypercube (1 to [`MAX_SWEEP_DESIGNS`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples: Option<u32>,
    /// Seed of the Latin hypercube's generator (SplitMix64). Default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
}

/// How a sweep forms its designs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum SweepKind {
    /// Design k takes the kth of every parameter's `values`.
    List,
    /// Every combination of the parameters' `levels` (full factorial).
    Grid,
    /// `samples` designs, each parameter's range cut into `samples` equal strata and
    /// each stratum used once, at a random point within it.
    LatinHypercube,
}

/// One swept parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct SweepParameter {
    /// A design variable's name (`gj`) or a study-file number's dotted path
    /// (`rotor.lock_number`, `aircraft.tail.area_ratio`).
    pub name: String,
    /// List sweeps: the value in each design, in the parameter's unit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<f64>>,
    /// Grid sweeps: the levels, in the parameter's unit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub levels: Option<Vec<f64>>,
    /// Latin hypercubes: the range sampled, in the parameter's unit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bounds: Option<Bounds>,
}

/// One design of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepDesign {
    /// Every design variable of the study, by name (the swept ones at their sweep
    /// value, the others at their baseline).
    pub variables: BTreeMap<String, f64>,
    /// The swept study-file parameters, by path (empty when only design variables
    /// are swept).
    pub parameters: BTreeMap<String, f64>,
}

impl SweepKind {
    fn as_str(self) -> &'static str {
        match self {
            SweepKind::List => "list",
            SweepKind::Grid => "grid",
            SweepKind::LatinHypercube => "latin_hypercube",
        }
    }

    /// The one per-parameter field this kind takes.
    fn field(self) -> &'static str {
        match self {
            SweepKind::List => "values",
            SweepKind::Grid => "levels",
            SweepKind::LatinHypercube => "bounds",
        }
    }
}

impl SweepSpec {
    /// Number of designs (saturating; validation keeps it ≤ [`MAX_SWEEP_DESIGNS`]).
    pub fn design_count(&self) -> usize {
        match self.kind {
            SweepKind::List => self
                .parameters
                .first()
                .and_then(|p| p.values.as_ref())
                .map_or(0, Vec::len),
            SweepKind::Grid => self.parameters.iter().fold(1usize, |n, p| {
                n.saturating_mul(p.levels.as_ref().map_or(0, Vec::len))
            }),
            SweepKind::LatinHypercube => self.samples.unwrap_or(0) as usize,
        }
    }

    /// The names of the parameters, in order.
    pub fn parameter_names(&self) -> Vec<&str> {
        self.parameters.iter().map(|p| p.name.as_str()).collect()
    }
}

/// Checks the sweep of `spec` (whose other parts are already valid).
pub(crate) fn check(sweep: &SweepSpec, spec: &StudySpec, path: &str) -> Check {
    let pp = join(path, "parameters");
    if sweep.parameters.is_empty() {
        return Err(SpecError::at(
            pp,
            "no parameters; give at least one [[sweep.parameters]] (a design variable's name or a study path such as rotor.lock_number)",
        ));
    }
    let lhs = sweep.kind == SweepKind::LatinHypercube;
    if !lhs {
        for (field, given) in [
            ("samples", sweep.samples.is_some()),
            ("seed", sweep.seed.is_some()),
        ] {
            if given {
                return Err(SpecError::at(
                    join(path, field),
                    format!(
                        "only a latin_hypercube sweep takes `{field}`; this one is a {} sweep",
                        sweep.kind.as_str()
                    ),
                ));
            }
        }
    }
    let base = spec.with_parameters(&BTreeMap::new())?;
    let mut seen: BTreeMap<&str, usize> = BTreeMap::new();
    for (i, p) in sweep.parameters.iter().enumerate() {
        let at = index(&pp, i);
        check_name(&base, &join(&at, "name"), &p.name)?;
        if let Some(first) = seen.insert(p.name.as_str(), i) {
            return Err(SpecError::at(
                join(&at, "name"),
                format!(
                    "{:?} is already swept by sweep.parameters[{first}]; sweep each parameter once",
                    p.name
                ),
            ));
        }
        check_fields(sweep.kind, p, &at)?;
        for (vp, v) in values_to_check(p, &at) {
            check_value(&base, &vp, &p.name, v)?;
        }
    }
    let n = sweep.design_count();
    if sweep.kind == SweepKind::List {
        for (i, p) in sweep.parameters.iter().enumerate() {
            let len = p.values.as_ref().map_or(0, Vec::len);
            if len != n {
                return Err(SpecError::at(
                    join(&index(&pp, i), "values"),
                    format!(
                        "{len} values; every parameter of a list sweep needs one per design ({n}, as sweep.parameters[0])"
                    ),
                ));
            }
        }
    }
    if lhs && sweep.samples.is_none() {
        return Err(SpecError::at(
            join(path, "samples"),
            format!(
                "a latin_hypercube sweep needs `samples`, the number of designs (1 to {MAX_SWEEP_DESIGNS})"
            ),
        ));
    }
    if n == 0 || n > MAX_SWEEP_DESIGNS {
        let field = if lhs {
            join(path, "samples")
        } else {
            path.to_string()
        };
        return Err(SpecError::at(
            field,
            format!("{n} designs; a sweep has 1 to {MAX_SWEEP_DESIGNS}"),
        ));
    }
    // Each design's parameters together make a valid study (combinations may
    // conflict where single values do not; one path alone was checked above).
    let paths = sweep
        .parameters
        .iter()
        .filter(|p| is_parameter_path(&p.name))
        .count();
    if paths < 2 {
        return Ok(());
    }
    for (k, d) in super::sweep_designs::designs(sweep, spec)
        .iter()
        .enumerate()
    {
        if let Err(e) = base.with_parameters(&d.parameters) {
            return Err(SpecError::at(path, format!("design {k}: {e}")));
        }
    }
    Ok(())
}

/// A parameter's name is a design variable or a number of the study.
fn check_name(base: &StudySpec, at: &str, name: &str) -> Check {
    if is_parameter_path(name) {
        base.parameter_value(name).map(|_| ()).map_err(|e| {
            SpecError::at(
                at,
                format!("{name:?} is not a parameter of the study: {}", e.message),
            )
        })?;
        return base.check_not_a_variable(name).map_err(|e| {
            SpecError::at(
                at,
                format!("{name:?} is also a design variable: {}", e.message),
            )
        });
    }
    if base.variable(name).is_some() {
        return Ok(());
    }
    let known: Vec<&str> = base
        .design_variables
        .iter()
        .map(|v| v.name.as_str())
        .collect();
    Err(SpecError::at(
        at,
        format!(
            "{name:?} is not a design variable of the study (it has: {}); a study-file number is named by its dotted path, e.g. rotor.lock_number",
            known.join(", ")
        ),
    ))
}

/// The parameter gives exactly the field its sweep kind takes.
fn check_fields(kind: SweepKind, p: &SweepParameter, at: &str) -> Check {
    let given = [
        ("values", p.values.is_some()),
        ("levels", p.levels.is_some()),
        ("bounds", p.bounds.is_some()),
    ];
    for (field, is) in given {
        if is && field != kind.field() {
            return Err(SpecError::at(
                join(at, field),
                format!(
                    "a {} sweep takes `{}`, not `{field}`",
                    kind.as_str(),
                    kind.field()
                ),
            ));
        }
    }
    let missing = || {
        SpecError::at(
            join(at, kind.field()),
            format!(
                "a {} sweep needs `{}` for each parameter",
                kind.as_str(),
                kind.field()
            ),
        )
    };
    match kind {
        SweepKind::List | SweepKind::Grid => {
            let list = if kind == SweepKind::List {
                &p.values
            } else {
                &p.levels
            };
            let list = list.as_ref().ok_or_else(missing)?;
            if list.is_empty() {
                return Err(SpecError::at(
                    join(at, kind.field()),
                    format!("empty; give at least one value (at most {MAX_SWEEP_DESIGNS})"),
                ));
            }
            if kind == SweepKind::Grid {
                for (j, v) in list.iter().enumerate() {
                    if list[..j].contains(v) {
                        return Err(SpecError::at(
                            index(&join(at, "levels"), j),
                            format!("{v} is already a level; a grid's levels are distinct"),
                        ));
                    }
                }
            }
            Ok(())
        }
        SweepKind::LatinHypercube => {
            let b = p.bounds.ok_or_else(missing)?;
            let bp = join(at, "bounds");
            check::finite(&join(&bp, "lower"), b.lower)?;
            check::finite(&join(&bp, "upper"), b.upper)?;
            if b.lower >= b.upper {
                return Err(SpecError::at(
                    bp,
                    format!(
                        "lower {} is not below upper {}; lower must be below upper",
                        b.lower, b.upper
                    ),
                ));
            }
            Ok(())
        }
    }
}

/// Every value the parameter can take at its extremes, with its path: each value
/// or level, or the two bounds.
fn values_to_check(p: &SweepParameter, at: &str) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    for (field, list) in [("values", &p.values), ("levels", &p.levels)] {
        if let Some(list) = list {
            let fp = join(at, field);
            out.extend(list.iter().enumerate().map(|(j, &v)| (index(&fp, j), v)));
        }
    }
    if let Some(b) = p.bounds {
        let bp = join(at, "bounds");
        out.push((join(&bp, "lower"), b.lower));
        out.push((join(&bp, "upper"), b.upper));
    }
    out
}

/// One value of a parameter is allowed: within a design variable's bounds, or a
/// valid value of the study's number.
fn check_value(base: &StudySpec, at: &str, name: &str, v: f64) -> Check {
    check::finite(at, v)?;
    if let Some(var) = base.variable(name) {
        if !var.bounds.contains(v) {
            return Err(SpecError::at(
                at,
                format!(
                    "{v} is outside the bounds {} to {} of design variable {name:?}",
                    var.bounds.lower, var.bounds.upper
                ),
            ));
        }
        return Ok(());
    }
    let one = BTreeMap::from([(name.to_string(), v)]);
    let changed = base
        .with_parameters(&one)
        .map_err(|e| SpecError::at(at, e.to_string()))?;
    // The coordinator stores every design's constraints under the study's names.
    let (now, was) = (
        changed.behaviour_constraint_names(),
        base.behaviour_constraint_names(),
    );
    if now != was {
        return Err(SpecError::at(
            at,
            format!(
                "{name} = {v} changes the study's behaviour constraints ({} instead of {}); the designs of a sweep share one list of constraints",
                now.len(),
                was.len()
            ),
        ));
    }
    Ok(())
}
