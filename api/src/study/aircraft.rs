//! The aircraft around the rotor and the flight condition.

use serde::{Deserialize, Serialize};

use super::check::{self, Check, join};
use crate::error::SpecError;

/// The helicopter: weight, pitch inertia, centre of mass, tail, fuselage drag and the
/// dimensional scales (R, ΩR, ρ) that turn nondimensional results into seconds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct AircraftSpec {
    /// C_W = W/(ρ A (ΩR)²), weight coefficient (nondimensional). Trim at 1 g sets
    /// C_T ≈ C_W.
    pub weight_coefficient: f64,
    /// i_y = I_y/(W R²/g), pitch moment of inertia of the aircraft (nondimensional,
    /// Eq. 12).
    pub pitch_inertia: f64,
    /// x_cg/R, centre of mass ahead of the mast axis (positive forward).
    pub cg_ahead_of_mast: f64,
    /// h/R, centre of mass below the hub (positive down).
    pub cg_below_hub: f64,
    /// The horizontal tail.
    pub tail: TailSpec,
    /// f/A, fuselage equivalent flat-plate area over the rotor disk area.
    pub fuselage_flat_plate: f64,
    /// Fuselage lift, extra drag and pitching moment as polynomials in the
    /// fuselage incidence; absent: flat-plate drag only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fuselage: Option<FuselageSpec>,
    /// R, rotor radius (m).
    pub radius_m: f64,
    /// ΩR, rotor tip speed (m/s).
    pub tip_speed_m_s: f64,
    /// ρ, air density (kg/m³). Default 1.225 (sea level, ISA).
    #[serde(default = "default_density")]
    pub air_density_kg_m3: f64,
}

fn default_density() -> f64 {
    1.225
}

/// Most coefficients of an airframe polynomial (degree 5).
pub const MAX_POLYNOMIAL_COEFFICIENTS: usize = 6;

/// Fuselage aerodynamics in coefficient form: each entry is a polynomial
/// Σ c_k α_f^k in the fuselage incidence α_f (rad, nose up from the relative wind
/// at the CG to the body x axis, which is normal to the rotor shaft), times the
/// dynamic pressure q = ½ρV² of the CG's airspeed. No rotor downwash reaches
/// the fuselage in this model.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct FuselageSpec {
    /// L_f/(q A): lift normal to the relative wind, up for positive values (A is
    /// the rotor disk area). Coefficients c_0, c_1 (1/rad), c_2 (1/rad²), ...
    #[serde(default)]
    pub lift: Vec<f64>,
    /// ΔD_f/(q A): drag along the relative wind added to `fuselage_flat_plate`.
    #[serde(default)]
    pub drag: Vec<f64>,
    /// M_f/(q A R): pitching moment about the aircraft's CG, nose up positive.
    #[serde(default)]
    pub pitch_moment: Vec<f64>,
}

/// Horizontal tailplane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct TailSpec {
    /// a_t, tail lift-curve slope (1/rad). Paper: 4.5. Used with `area`; inside
    /// `area_ratio` otherwise.
    pub lift_slope: f64,
    /// S_t a_t / (σ a A), tail "area" as the paper gives it (0.05σa, read as
    /// S_t a_t = 0.05 σ a A; nondimensional). Give this or `area`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub area_ratio: Option<f64>,
    /// S_t/A, tail area over the rotor disk area; the tail's lift per radian is
    /// then q S_t a_t. Give this or `area_ratio`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub area: Option<f64>,
    /// l_t/R, tail arm behind the centre of mass.
    pub arm: f64,
    /// h_t/R, tail above the centre of mass (default 0: at CG height).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub height: f64,
    /// i_t, setting angle of the tail chord, leading edge up from the body x axis
    /// (deg; default 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub setting_angle_deg: f64,
    /// K_λT: the rotor's downwash at the tail is K_λT λ_i ΩR along the shaft
    /// (Padfield, *Helicopter Flight Dynamics*, 2nd ed. 2007, §3.2.4: tailplane
    /// downwash proportional to the main rotor's uniform inflow). 0 leaves the
    /// tail in the free stream (default), 1 is the value at the disk and 2 that of
    /// the fully developed far wake of momentum theory.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub downwash_factor: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

impl TailSpec {
    /// S_t a_t/(σ a A) with the rotor's σ and a: `area_ratio`, or `area` · a_t/(σa).
    pub fn lift_capability(&self, solidity: f64, rotor_lift_slope: f64) -> f64 {
        match (self.area_ratio, self.area) {
            (Some(r), _) => r,
            (None, Some(s)) => s * self.lift_slope / (solidity * rotor_lift_slope),
            (None, None) => 0.0,
        }
    }
}

/// The flight condition: straight level 1 g flight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct FlightSpec {
    /// μ = V/(ΩR), advance ratio (0 to 0.5). Paper: 0.3.
    pub advance_ratio: f64,
}

impl AircraftSpec {
    pub(crate) fn check(&self, path: &str) -> Check {
        check::above_up_to(
            &join(path, "weight_coefficient"),
            self.weight_coefficient,
            0.0,
            0.05,
        )?;
        check::above_up_to(&join(path, "pitch_inertia"), self.pitch_inertia, 0.0, 10.0)?;
        check::within(
            &join(path, "cg_ahead_of_mast"),
            self.cg_ahead_of_mast,
            -1.0,
            1.0,
        )?;
        check::within(&join(path, "cg_below_hub"), self.cg_below_hub, -1.0, 2.0)?;
        self.tail.check(&join(path, "tail"))?;
        check::within(
            &join(path, "fuselage_flat_plate"),
            self.fuselage_flat_plate,
            0.0,
            1.0,
        )?;
        if let Some(f) = &self.fuselage {
            f.check(&join(path, "fuselage"))?;
        }
        check::above_up_to(&join(path, "radius_m"), self.radius_m, 0.0, 100.0)?;
        check::above_up_to(&join(path, "tip_speed_m_s"), self.tip_speed_m_s, 0.0, 340.0)?;
        check::above_up_to(
            &join(path, "air_density_kg_m3"),
            self.air_density_kg_m3,
            0.0,
            2.0,
        )
    }
}

impl TailSpec {
    fn check(&self, path: &str) -> Check {
        check::within(&join(path, "lift_slope"), self.lift_slope, 0.0, 10.0)?;
        match (self.area_ratio, self.area) {
            (Some(r), None) => check::within(&join(path, "area_ratio"), r, 0.0, 1.0)?,
            (None, Some(s)) => check::within(&join(path, "area"), s, 0.0, 0.5)?,
            (Some(_), Some(_)) => {
                return Err(SpecError::at(
                    join(path, "area"),
                    "give either area (S_t/A) or area_ratio (S_t a_t/(σ a A)), not both",
                ));
            }
            (None, None) => {
                return Err(SpecError::at(
                    join(path, "area_ratio"),
                    "missing: give area_ratio (S_t a_t/(σ a A)) or area (S_t/A)",
                ));
            }
        }
        check::within(&join(path, "arm"), self.arm, 0.0, 5.0)?;
        check::within(&join(path, "height"), self.height, -1.0, 1.0)?;
        check::within(
            &join(path, "setting_angle_deg"),
            self.setting_angle_deg,
            -20.0,
            20.0,
        )?;
        check::within(
            &join(path, "downwash_factor"),
            self.downwash_factor,
            0.0,
            2.0,
        )
    }
}

impl FuselageSpec {
    fn check(&self, path: &str) -> Check {
        for (name, c) in [
            ("lift", &self.lift),
            ("drag", &self.drag),
            ("pitch_moment", &self.pitch_moment),
        ] {
            let p = join(path, name);
            if c.len() > MAX_POLYNOMIAL_COEFFICIENTS {
                return Err(SpecError::at(
                    &p,
                    format!(
                        "{} coefficients; at most {MAX_POLYNOMIAL_COEFFICIENTS} (degree 5)",
                        c.len()
                    ),
                ));
            }
            for (i, &v) in c.iter().enumerate() {
                check::within(&check::index(&p, i), v, -100.0, 100.0)?;
            }
        }
        Ok(())
    }
}

impl FlightSpec {
    pub(crate) fn check(&self, path: &str) -> Check {
        check::within(&join(path, "advance_ratio"), self.advance_ratio, 0.0, 0.5)
    }
}
