//! Behaviour constraints (Eqs. 5-8), linear constraints on the design variables, and
//! the choice of analysis.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

use super::check::{self, Check, index, join};
use super::variables::DesignVariable;
use crate::error::SpecError;

/// Which behaviour constraints g ≤ 0 the study imposes, and their limits.
/// The default is the paper's nine constraints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, default)]
pub struct ConstraintsSpec {
    /// Eq. 5: ζ_k ≤ 0 for each of the six modes' characteristic exponents (real part,
    /// per rev). Default on.
    pub aeroelastic_stability: bool,
    /// Eq. 6: peak-to-peak root flap bending M_yR ≤ (1 + ΔM_y) M_yRB. Default on.
    pub root_flap_bending: bool,
    /// ΔM_y, allowed fractional increase of M_yR over the baseline design's
    /// (nondimensional, > 0). Default 0.3.
    pub delta_m_y: f64,
    /// Eq. 7: peak-to-peak root torsion M_xR ≤ (1 + ΔM_x) M_xRB. Default on.
    pub root_torsion: bool,
    /// ΔM_x, allowed fractional increase of M_xR over the baseline design's
    /// (nondimensional, > 0). Default 0.5.
    pub delta_m_x: f64,
    /// Eq. 8: cyclic pitch response, T_F ≤ `t_f_limit_s`. Default on.
    pub cyclic_response: bool,
    /// T_F limit (s): n̈ must first cross zero within this time after a step θ1s.
    /// Default 2.0 (MIL-H-8501A).
    pub t_f_limit_s: f64,
    /// T_F assigned when n̈ has no zero crossing (s); must exceed the limit.
    /// Default 5.0 (the paper's rule).
    pub t_f_no_inflexion_s: f64,
    /// Which response gives T_F for the constraint. Default the paper's Eq. 9.
    pub t_f_method: TfMethod,
    /// Linear constraints Σ c_j D_j ≤ upper on the design variables, by name.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub linear: Vec<LinearConstraint>,
}

impl Default for ConstraintsSpec {
    fn default() -> Self {
        Self {
            aeroelastic_stability: true,
            root_flap_bending: true,
            delta_m_y: 0.3,
            root_torsion: true,
            delta_m_x: 0.5,
            cyclic_response: true,
            t_f_limit_s: 2.0,
            t_f_no_inflexion_s: 5.0,
            t_f_method: TfMethod::default(),
            linear: Vec::new(),
        }
    }
}

/// How T_F (Eq. 8) is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum TfMethod {
    /// The paper's short-period approximation, Eqs. 9-12.
    #[default]
    ShortPeriod,
    /// The full four-state (u, w, θ, q) time response to a step θ1s.
    FourState,
}

/// A linear constraint Σ_j c_j D_j ≤ upper, e.g. keeping the centre of mass ahead
/// of the aerodynamic centre (x_A − x_I ≤ 0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct LinearConstraint {
    /// Unique name, reported with the constraint values.
    pub name: String,
    /// c_j by design-variable name; every name must be a design variable.
    pub coefficients: BTreeMap<String, f64>,
    /// Right-hand side, in the variables' units.
    pub upper: f64,
}

/// Which analysis evaluates a design.
///
/// In TOML: `analysis = "builtin"` or `[analysis.external]`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum AnalysisChoice {
    /// The built-in aeroelastic and flight-mechanics analysis.
    #[default]
    Builtin,
    /// A named command from the worker's configuration.
    External(ExternalAnalysis),
}

/// An external analysis command.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ExternalAnalysis {
    /// The command's name in the worker's configuration (not a shell command line).
    pub command: String,
    /// How many constraint values g ≤ 0 the command returns (0 to 1000).
    pub constraints: u32,
}

impl ConstraintsSpec {
    pub(crate) fn check(&self, path: &str, vars: &[DesignVariable]) -> Check {
        if self.root_flap_bending {
            check::above_up_to(&join(path, "delta_m_y"), self.delta_m_y, 0.0, 10.0)?;
        } else {
            check::finite(&join(path, "delta_m_y"), self.delta_m_y)?;
        }
        if self.root_torsion {
            check::above_up_to(&join(path, "delta_m_x"), self.delta_m_x, 0.0, 10.0)?;
        } else {
            check::finite(&join(path, "delta_m_x"), self.delta_m_x)?;
        }
        check::above_up_to(&join(path, "t_f_limit_s"), self.t_f_limit_s, 0.0, 60.0)?;
        let np = join(path, "t_f_no_inflexion_s");
        check::finite(&np, self.t_f_no_inflexion_s)?;
        if self.t_f_no_inflexion_s <= self.t_f_limit_s {
            return Err(SpecError::at(
                np,
                format!(
                    "{} s is not above the limit t_f_limit_s = {} s; a design without inflexion must violate the constraint",
                    self.t_f_no_inflexion_s, self.t_f_limit_s
                ),
            ));
        }
        let lp = join(path, "linear");
        for (i, c) in self.linear.iter().enumerate() {
            let p = index(&lp, i);
            check::identifier(&join(&p, "name"), &c.name)?;
            if let Some(j) = self.linear[..i].iter().position(|d| d.name == c.name) {
                return Err(SpecError::at(
                    join(&p, "name"),
                    format!(
                        "{:?} is already the name of linear[{j}]; names must be unique",
                        c.name
                    ),
                ));
            }
            let cp = join(&p, "coefficients");
            if c.coefficients.is_empty() {
                return Err(SpecError::at(
                    cp,
                    "no coefficients; name at least one design variable",
                ));
            }
            for (name, &coef) in &c.coefficients {
                let kp = join(&cp, name);
                known_variable(&kp, name, vars)?;
                check::finite(&kp, coef)?;
            }
            check::finite(&join(&p, "upper"), c.upper)?;
        }
        Ok(())
    }
}

/// Fails unless `name` is one of the design variables.
pub(crate) fn known_variable(path: &str, name: &str, vars: &[DesignVariable]) -> Check {
    if vars.iter().any(|v| v.name == name) {
        return Ok(());
    }
    let names: Vec<&str> = vars.iter().map(|v| v.name.as_str()).collect();
    Err(SpecError::at(
        path,
        format!(
            "{name:?} is not a design variable; the design variables are {}",
            names.join(", ")
        ),
    ))
}

impl AnalysisChoice {
    /// Whether the study runs an external command.
    pub fn is_external(&self) -> bool {
        matches!(self, AnalysisChoice::External(_))
    }

    pub(crate) fn check(&self, path: &str) -> Check {
        if let AnalysisChoice::External(e) = self {
            let p = join(path, "external");
            check::identifier(&join(&p, "command"), &e.command)?;
            check::count(&join(&p, "constraints"), e.constraints, 0, 1000)?;
        }
        Ok(())
    }
}
