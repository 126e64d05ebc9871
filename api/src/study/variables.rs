//! Design variables: what each changes in the blade, its baseline, bounds and scale.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

use super::check::{self, Check, index, join};
use crate::error::SpecError;

/// One design variable D_j.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct DesignVariable {
    /// Unique name (ASCII letters, digits, `_`, `-`), the key of the variable in
    /// designs, move limits and linear constraints.
    pub name: String,
    /// What the variable changes.
    pub target: VariableTarget,
    /// r/R of the variable's station, for the `*_at` targets only (0 to 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub station: Option<f64>,
    /// The baseline design's value (design 0), in the target's unit.
    pub baseline: f64,
    /// Side constraints, in the target's unit.
    pub bounds: Bounds,
    /// Scale s_j > 0: the optimizer works in D_j/s_j, and a relative move limit never
    /// shrinks below `relative × s_j` (so variables near zero can still move).
    /// Default 1.
    #[serde(default = "one")]
    pub scale: f64,
}

fn one() -> f64 {
    1.0
}

/// What a design variable changes.
///
/// A design's variables override the blade of `rotor.sections`: GJ scales multiply
/// the baseline GJ (tuned or given), offset targets replace x_I or x_A. Tuning to the
/// target frequencies is done once, for the baseline, at zero offsets.
///
/// The `*_at` targets are spanwise: the variables of one target, at their stations,
/// define a piecewise-linear distribution along the span, and those stations must
/// include the root (0) and the tip (1), as in the paper's case 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum VariableTarget {
    /// GJ/GJ_baseline, a uniform factor on the baseline torsional stiffness
    /// (nondimensional, > 0).
    GjScale,
    /// x_I/c, uniform centre-of-mass offset ahead of the elastic axis (chords).
    XI,
    /// x_A/c, uniform aerodynamic-centre offset ahead of the elastic axis (chords).
    XA,
    /// GJ/GJ_baseline at `station` (nondimensional, > 0).
    GjScaleAt,
    /// x_I/c at `station` (chords).
    XIAt,
    /// A value passed by name to an external analysis command; the built-in analysis
    /// rejects it. Unit as the command defines it.
    External,
}

impl VariableTarget {
    /// Whether the target is a spanwise station value (needs `station`).
    pub fn is_spanwise(self) -> bool {
        matches!(self, VariableTarget::GjScaleAt | VariableTarget::XIAt)
    }

    /// The uniform target that a spanwise target refines (they cannot be mixed).
    fn uniform_counterpart(self) -> Option<VariableTarget> {
        match self {
            VariableTarget::GjScaleAt => Some(VariableTarget::GjScale),
            VariableTarget::XIAt => Some(VariableTarget::XI),
            _ => None,
        }
    }

    fn is_offset(self) -> bool {
        matches!(
            self,
            VariableTarget::XI | VariableTarget::XA | VariableTarget::XIAt
        )
    }

    fn is_stiffness_scale(self) -> bool {
        matches!(self, VariableTarget::GjScale | VariableTarget::GjScaleAt)
    }

    fn as_str(self) -> &'static str {
        match self {
            VariableTarget::GjScale => "gj_scale",
            VariableTarget::XI => "x_i",
            VariableTarget::XA => "x_a",
            VariableTarget::GjScaleAt => "gj_scale_at",
            VariableTarget::XIAt => "x_i_at",
            VariableTarget::External => "external",
        }
    }
}

/// Side constraints lower ≤ D ≤ upper.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Bounds {
    /// Lower bound, in the variable's unit.
    pub lower: f64,
    /// Upper bound, in the variable's unit.
    pub upper: f64,
}

impl Bounds {
    /// Whether lower ≤ v ≤ upper.
    pub fn contains(&self, v: f64) -> bool {
        v >= self.lower && v <= self.upper
    }
}

impl DesignVariable {
    fn check(&self, path: &str) -> Check {
        check::identifier(&join(path, "name"), &self.name)?;
        let sp = join(path, "station");
        match (self.target.is_spanwise(), self.station) {
            (true, None) => {
                return Err(SpecError::at(
                    sp,
                    format!(
                        "target {} is spanwise and needs a station r/R (0 to 1)",
                        self.target.as_str()
                    ),
                ));
            }
            (true, Some(r)) => check::within(&sp, r, 0.0, 1.0)?,
            (false, Some(_)) => {
                return Err(SpecError::at(
                    sp,
                    format!(
                        "target {} is uniform along the span and takes no station; use gj_scale_at or x_i_at for spanwise variables",
                        self.target.as_str()
                    ),
                ));
            }
            (false, None) => {}
        }
        let bp = join(path, "bounds");
        check::finite(&join(&bp, "lower"), self.bounds.lower)?;
        check::finite(&join(&bp, "upper"), self.bounds.upper)?;
        if self.bounds.lower >= self.bounds.upper {
            let rel = if self.bounds.lower > self.bounds.upper {
                "is above"
            } else {
                "equals"
            };
            return Err(SpecError::at(
                bp,
                format!(
                    "lower {} {rel} upper {}; lower must be below upper",
                    self.bounds.lower, self.bounds.upper
                ),
            ));
        }
        if self.target.is_stiffness_scale() && self.bounds.lower <= 0.0 {
            return Err(SpecError::at(
                join(&bp, "lower"),
                format!(
                    "{} would allow a zero or negative torsional stiffness; a GJ scale's lower bound must be greater than 0",
                    self.bounds.lower
                ),
            ));
        }
        if self.target.is_offset() && (self.bounds.lower < -1.0 || self.bounds.upper > 1.0) {
            return Err(SpecError::at(
                bp,
                format!(
                    "[{}, {}] allows offsets beyond one chord; offsets x/c must stay within -1 to 1",
                    self.bounds.lower, self.bounds.upper
                ),
            ));
        }
        let basep = join(path, "baseline");
        check::finite(&basep, self.baseline)?;
        if !self.bounds.contains(self.baseline) {
            return Err(SpecError::at(
                basep,
                format!(
                    "{} is outside the bounds {} to {}",
                    self.baseline, self.bounds.lower, self.bounds.upper
                ),
            ));
        }
        check::positive(&join(path, "scale"), self.scale)
    }
}

/// Checks the list as a whole: each variable, unique names, spanwise consistency.
/// `external_analysis` is whether the study runs an external command.
pub(crate) fn check_all(vars: &[DesignVariable], path: &str, external_analysis: bool) -> Check {
    if vars.is_empty() {
        return Err(SpecError::at(
            path,
            "no design variables; give at least one [[design_variables]]",
        ));
    }
    if vars.len() > 100 {
        return Err(SpecError::at(
            path,
            format!("{} design variables; at most 100 are allowed", vars.len()),
        ));
    }
    let mut seen: BTreeMap<&str, usize> = BTreeMap::new();
    for (i, v) in vars.iter().enumerate() {
        let p = index(path, i);
        v.check(&p)?;
        if let Some(first) = seen.insert(v.name.as_str(), i) {
            return Err(SpecError::at(
                join(&p, "name"),
                format!(
                    "{:?} is already the name of design_variables[{first}]; names must be unique",
                    v.name
                ),
            ));
        }
        if v.target == VariableTarget::External && !external_analysis {
            return Err(SpecError::at(
                join(&p, "target"),
                "target external needs an external analysis ([analysis.external]); the built-in analysis knows gj_scale, x_i, x_a, gj_scale_at and x_i_at",
            ));
        }
    }
    // Uniform targets: at most one variable each; spanwise: unique stations that
    // span the blade, and no uniform variable of the same quantity.
    for (i, v) in vars.iter().enumerate() {
        let p = index(path, i);
        let t = v.target;
        if t == VariableTarget::External {
            continue;
        }
        if let Some(j) = vars[..i]
            .iter()
            .position(|w| w.target == t && (!t.is_spanwise() || w.station == v.station))
        {
            let what = if t.is_spanwise() {
                format!("station {}", v.station.unwrap_or_default())
            } else {
                "the whole span".to_string()
            };
            return Err(SpecError::at(
                join(&p, if t.is_spanwise() { "station" } else { "target" }),
                format!(
                    "design_variables[{j}] already sets {} over {what}; one variable per target and station",
                    t.as_str()
                ),
            ));
        }
        if let Some(u) = t.uniform_counterpart()
            && let Some(j) = vars.iter().position(|w| w.target == u)
        {
            return Err(SpecError::at(
                join(&p, "target"),
                format!(
                    "{} cannot be combined with the uniform {} of design_variables[{j}]",
                    t.as_str(),
                    u.as_str()
                ),
            ));
        }
    }
    for t in [VariableTarget::GjScaleAt, VariableTarget::XIAt] {
        let stations: Vec<f64> = vars
            .iter()
            .filter(|v| v.target == t)
            .filter_map(|v| v.station)
            .collect();
        if stations.is_empty() {
            continue;
        }
        let has = |r: f64| stations.contains(&r);
        if !has(0.0) || !has(1.0) {
            let i = vars.iter().position(|v| v.target == t).unwrap_or(0);
            return Err(SpecError::at(
                join(&index(path, i), "station"),
                format!(
                    "the {} stations {stations:?} must include 0 (root) and 1 (tip) so that the piecewise-linear distribution covers the span",
                    t.as_str()
                ),
            ));
        }
    }
    Ok(())
}
