//! Numerical settings of the analysis. Defaults are our choice (the paper gives none
//! except six modes); a convergence study in the worker should confirm them.

use serde::{Deserialize, Serialize};

use super::check::{self, Check, join};
use crate::error::SpecError;

/// Discretization and solver settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, default)]
pub struct NumericsSpec {
    /// Beam finite elements along the span (2 to 50). Default 10.
    pub elements: u32,
    /// Coupled rotating modes kept as the modal basis (1 to 20). Default 6 (paper).
    pub modes: u32,
    /// Harmonics of the modal coordinates' Fourier series in ψ (1 to 20). Default 8.
    pub harmonics: u32,
    /// Azimuth points per rev where the harmonic-balance residual is evaluated; more
    /// than 2 × harmonics + 1 to avoid aliasing (up to 1024). Default 32.
    pub azimuth_points: u32,
    /// Integration steps per rev for the Floquet transition matrix (16 to 10000).
    /// Default 360.
    pub floquet_steps_per_rev: u32,
    /// Newton tolerance of the trim (max-norm of the scaled residual). Default 1e-10.
    pub trim_tolerance: f64,
    /// Newton iterations allowed for the trim (1 to 500). Default 50.
    pub trim_max_iterations: u32,
    /// Central-difference steps of the stability and control derivatives.
    pub finite_difference: FiniteDifferenceSteps,
}

impl Default for NumericsSpec {
    fn default() -> Self {
        Self {
            elements: 10,
            modes: 6,
            harmonics: 8,
            azimuth_points: 32,
            floquet_steps_per_rev: 360,
            trim_tolerance: 1e-10,
            trim_max_iterations: 50,
            finite_difference: FiniteDifferenceSteps::default(),
        }
    }
}

/// Half-steps ±Δ of the central differences, one per perturbed trim variable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, default)]
pub struct FiniteDifferenceSteps {
    /// Δu/(ΩR), forward velocity. Default 0.005.
    pub u: f64,
    /// Δw/(ΩR), vertical velocity (positive down). Default 0.005.
    pub w: f64,
    /// Δq/Ω, pitch rate. Default 0.002.
    pub q: f64,
    /// Δθ1s, longitudinal cyclic (rad). Default 0.005.
    pub theta_1s: f64,
    /// Δθ0, collective (rad). Default 0.005.
    pub theta_0: f64,
}

impl Default for FiniteDifferenceSteps {
    fn default() -> Self {
        Self {
            u: 0.005,
            w: 0.005,
            q: 0.002,
            theta_1s: 0.005,
            theta_0: 0.005,
        }
    }
}

impl NumericsSpec {
    pub(crate) fn check(&self, path: &str) -> Check {
        check::count(&join(path, "elements"), self.elements, 2, 50)?;
        check::count(&join(path, "modes"), self.modes, 1, 20)?;
        check::count(&join(path, "harmonics"), self.harmonics, 1, 20)?;
        let ap = join(path, "azimuth_points");
        check::count(&ap, self.azimuth_points, 3, 1024)?;
        if self.azimuth_points <= 2 * self.harmonics + 1 {
            return Err(SpecError::at(
                ap,
                format!(
                    "{} points cannot resolve {} harmonics without aliasing; give more than 2 × harmonics + 1 = {}",
                    self.azimuth_points,
                    self.harmonics,
                    2 * self.harmonics + 1
                ),
            ));
        }
        check::count(
            &join(path, "floquet_steps_per_rev"),
            self.floquet_steps_per_rev,
            16,
            10_000,
        )?;
        check::above_up_to(
            &join(path, "trim_tolerance"),
            self.trim_tolerance,
            0.0,
            1e-2,
        )?;
        check::count(
            &join(path, "trim_max_iterations"),
            self.trim_max_iterations,
            1,
            500,
        )?;
        let fp = join(path, "finite_difference");
        let f = &self.finite_difference;
        for (name, v) in [
            ("u", f.u),
            ("w", f.w),
            ("q", f.q),
            ("theta_1s", f.theta_1s),
            ("theta_0", f.theta_0),
        ] {
            check::above_up_to(&join(&fp, name), v, 0.0, 0.1)?;
        }
        Ok(())
    }
}
