//! The values of a design's variables: the study's baselines, overridden by the
//! design (or by `--set NAME=VALUE` on the command line); and the split of
//! `--set` assignments into design variables (plain names) and study-file
//! parameters (dotted paths, applied by `StudySpec::with_parameters`).

use std::collections::BTreeMap;

use rotor_api::StudySpec;
use rotor_api::study::is_parameter_path;

use super::SetupError;

/// Value of every design variable of a study, by name.
pub type DesignValues = BTreeMap<String, f64>;

/// The study's baseline design with `overrides` applied; every override must name a
/// design variable and lie within its bounds.
pub fn design_values(
    spec: &StudySpec,
    overrides: &BTreeMap<String, f64>,
) -> Result<DesignValues, SetupError> {
    let mut values: DesignValues = spec
        .design_variables
        .iter()
        .map(|v| (v.name.clone(), v.baseline))
        .collect();
    for (name, &value) in overrides {
        let Some(var) = spec.design_variables.iter().find(|v| &v.name == name) else {
            return Err(SetupError::UnknownVariable {
                name: name.clone(),
                known: spec
                    .design_variables
                    .iter()
                    .map(|v| v.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        };
        if !(value >= var.bounds.lower && value <= var.bounds.upper) {
            return Err(SetupError::OutOfBounds {
                name: name.clone(),
                value,
                lower: var.bounds.lower,
                upper: var.bounds.upper,
            });
        }
        values.insert(name.clone(), value);
    }
    Ok(values)
}

/// Parses command-line assignments `NAME=VALUE`.
pub fn parse_assignments(args: &[String]) -> Result<BTreeMap<String, f64>, SetupError> {
    args.iter()
        .map(|arg| {
            let bad = || SetupError::BadAssignment { arg: arg.clone() };
            let (name, value) = arg.split_once('=').ok_or_else(bad)?;
            let value: f64 = value.trim().parse().map_err(|_| bad())?;
            if name.trim().is_empty() || !value.is_finite() {
                return Err(bad());
            }
            Ok((name.trim().to_string(), value))
        })
        .collect()
}

/// Assignments split into design variables (plain names) and study-file
/// parameters (dotted paths such as `rotor.lock_number`), in that order.
pub fn split_assignments(
    all: BTreeMap<String, f64>,
) -> (BTreeMap<String, f64>, BTreeMap<String, f64>) {
    all.into_iter()
        .partition(|(name, _)| !is_parameter_path(name))
}
