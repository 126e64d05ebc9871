//! Stability and control derivatives of the longitudinal model (paper Eq. 1), their
//! units and the conversion between the paper's units and SI (the finite-difference
//! builders are in `finite_differences`).
//!
//! Two representations:
//! - [`PaperDerivatives`]: the paper's nondimensional units. Forces X, Z by
//!   ρσA(ΩR)², moment M by ρσAR(ΩR)²; velocities u, w by ΩR, pitch rate q by Ω,
//!   ẇ by Ω²R, controls θ1s, θ0 in radians. So X_u = ∂(X/ρσA(ΩR)²)/∂(u/ΩR), and so on.
//!   This is what finite differences of the rotor runs produce directly.
//! - [`LongitudinalDerivatives`]: dimensional SI, forces per unit aircraft mass and
//!   moments per unit pitch inertia I_y (Padfield's convention), the form that enters
//!   the four-state model. Units are on each field.
//!
//! Conversion (A = πR², Ω = ΩR/R, m the mass, I_y the pitch inertia):
//! - X_u, X_w, Z_u, Z_w [1/s]          = paper × ρσA(ΩR)² / (m ΩR)
//! - X_q, Z_q [m/(s rad)]               = paper × ρσA(ΩR)² / (m Ω)
//! - X_θ, Z_θ [m/(s² rad)]              = paper × ρσA(ΩR)² / m
//! - M_u, M_w [rad/(m s)]               = paper × ρσAR(ΩR)² / (I_y ΩR)
//! - M_q [1/s]                          = paper × ρσAR(ΩR)² / (I_y Ω)
//! - M_ẇ [rad/m]                        = paper × ρσAR(ΩR)² / (I_y Ω² R)
//! - M_θ [1/s²]                         = paper × ρσAR(ΩR)² / I_y
//!
//! Axes: body axes of the trimmed fuselage, x forward, z down, pitch nose-up positive;
//! the loads are about the aircraft centre of mass and include rotor and airframe.
//! θ1s > 0 is aft cyclic in the sense the rotor analysis defines it; nothing here
//! depends on that sign except the pull-up normalization of the cyclic response, which
//! is chosen from the response itself (see `cyclic_response`).

use serde::{Deserialize, Serialize};

use super::error::FlightError;
use super::finite_differences::PerturbedVariable;

/// Standard gravity g (m/s²), used wherever weight and mass are related.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// Dimensional reference quantities that connect the paper's units to SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReferenceScales {
    /// Rotor radius R (m).
    pub radius_m: f64,
    /// Tip speed ΩR (m/s).
    pub tip_speed_m_s: f64,
    /// Air density ρ (kg/m³).
    pub density_kg_m3: f64,
    /// Rotor solidity σ = N_b c / (πR) (–).
    pub solidity: f64,
    /// Aircraft mass m (kg).
    pub mass_kg: f64,
    /// Aircraft pitch moment of inertia about the centre of mass I_y (kg m²).
    pub pitch_inertia_kg_m2: f64,
}

pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, FlightError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(FlightError::NotFinite { name, value })
    }
}

pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, FlightError> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(FlightError::NotPositive { name, value })
    }
}

impl ReferenceScales {
    /// The scales of an aircraft given by its weight coefficient C_W = W/(ρA(ΩR)²)
    /// and pitch inertia ratio i_y = I_y/(W R²/g) (paper Eq. 12): mass
    /// m = C_W ρ π R² (ΩR)² / g, I_y = i_y m R².
    pub fn from_coefficients(
        radius_m: f64,
        tip_speed_m_s: f64,
        density_kg_m3: f64,
        solidity: f64,
        weight_coefficient: f64,
        pitch_inertia_ratio: f64,
    ) -> Self {
        let area = std::f64::consts::PI * radius_m * radius_m;
        let mass_kg =
            weight_coefficient * density_kg_m3 * area * tip_speed_m_s.powi(2) / STANDARD_GRAVITY;
        Self {
            radius_m,
            tip_speed_m_s,
            density_kg_m3,
            solidity,
            mass_kg,
            pitch_inertia_kg_m2: pitch_inertia_ratio * mass_kg * radius_m * radius_m,
        }
    }

    /// Checks that every scale is finite and positive.
    pub fn validate(&self) -> Result<(), FlightError> {
        positive("radius_m", self.radius_m)?;
        positive("tip_speed_m_s", self.tip_speed_m_s)?;
        positive("density_kg_m3", self.density_kg_m3)?;
        positive("solidity", self.solidity)?;
        positive("mass_kg", self.mass_kg)?;
        positive("pitch_inertia_kg_m2", self.pitch_inertia_kg_m2)?;
        Ok(())
    }

    /// Rotor speed Ω (rad/s).
    pub fn rotor_speed_rad_s(&self) -> f64 {
        self.tip_speed_m_s / self.radius_m
    }

    /// Disk area A = πR² (m²).
    pub fn disk_area_m2(&self) -> f64 {
        std::f64::consts::PI * self.radius_m * self.radius_m
    }

    /// The paper's force unit ρσA(ΩR)² (N).
    pub fn force_unit_n(&self) -> f64 {
        self.density_kg_m3 * self.solidity * self.disk_area_m2() * self.tip_speed_m_s.powi(2)
    }

    /// The paper's moment unit ρσAR(ΩR)² (N m).
    pub fn moment_unit_nm(&self) -> f64 {
        self.force_unit_n() * self.radius_m
    }

    /// Weight coefficient C_W = m g / (ρA(ΩR)²) (–), the paper's C_W (= C_T in trim).
    pub fn weight_coefficient(&self) -> f64 {
        self.mass_kg * STANDARD_GRAVITY
            / (self.density_kg_m3 * self.disk_area_m2() * self.tip_speed_m_s.powi(2))
    }

    /// Nondimensional pitch inertia i_y = I_y / (W R²/g) (–), paper Eq. (12).
    pub fn pitch_inertia_ratio(&self) -> f64 {
        self.pitch_inertia_kg_m2 / (self.mass_kg * self.radius_m * self.radius_m)
    }

    /// Aerodynamic time t̂ = W / (g ρ σ A Ω R) = m / (ρσπR²·ΩR) (s): the time unit in
    /// which the paper's nondimensional derivatives are the rates of Eq. (9)-(12).
    ///
    /// The paper prints t̂ = W/(gρσΩ²R³), which has the dimension of s²; the consistent
    /// scale follows from m ẇ = Z divided by ρσA(ΩR)²: with ŵ = w/ΩR,
    /// (m/(ρσAΩR)) dŵ/dt = Ẑ_w ŵ + …, so τ = t/t̂ with t̂ = m/(ρσAΩR) makes the paper's
    /// Ẑ_w the eigen-rate in τ (Bramwell's aerodynamic time). The pitch equation agrees:
    /// I_y q̇ = M_q q gives dq/dτ = (M̂_q/i_y) q with M̂_q in the paper's units, which is
    /// why Eq. (12) has Γ = −M_q/i_y. Hence λ(1/s) = λ_τ / t̂.
    pub fn aerodynamic_time_s(&self) -> f64 {
        self.mass_kg
            / (self.density_kg_m3 * self.solidity * self.disk_area_m2() * self.tip_speed_m_s)
    }
}

/// Total aircraft loads about the centre of mass in the paper's units, body axes.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ForceMomentSet {
    /// Longitudinal force X / ρσA(ΩR)², positive forward (–).
    pub x: f64,
    /// Vertical force Z / ρσA(ΩR)², positive down (–).
    pub z: f64,
    /// Pitching moment M / ρσAR(ΩR)², positive nose up (–).
    pub m: f64,
}

impl ForceMomentSet {
    pub(crate) fn as_array(&self) -> [f64; 3] {
        [self.x, self.z, self.m]
    }
}

/// Derivatives in the paper's nondimensional units: X̂ = X/ρσA(ΩR)², Ẑ likewise,
/// M̂ = M/ρσAR(ΩR)², û = u/ΩR, ŵ = w/ΩR, q̂ = q/Ω. Field names as in
/// [`LongitudinalDerivatives`].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PaperDerivatives {
    /// ∂X̂/∂û.
    pub x_u: f64,
    /// ∂X̂/∂ŵ.
    pub x_w: f64,
    /// ∂X̂/∂q̂.
    pub x_q: f64,
    /// ∂Ẑ/∂û.
    pub z_u: f64,
    /// ∂Ẑ/∂ŵ.
    pub z_w: f64,
    /// ∂Ẑ/∂q̂.
    pub z_q: f64,
    /// ∂M̂/∂û.
    pub m_u: f64,
    /// ∂M̂/∂ŵ.
    pub m_w: f64,
    /// ∂M̂/∂q̂.
    pub m_q: f64,
    /// ∂(M/ρσAR(ΩR)²)/∂(ẇ/Ω²R); not produced by the ten runs, set by the airframe model.
    pub m_wdot: f64,
    /// ∂X̂/∂θ1s (1/rad).
    pub x_theta_1s: f64,
    /// ∂Ẑ/∂θ1s (1/rad).
    pub z_theta_1s: f64,
    /// ∂M̂/∂θ1s (1/rad).
    pub m_theta_1s: f64,
    /// ∂X̂/∂θ0 (1/rad).
    pub x_theta_0: f64,
    /// ∂Ẑ/∂θ0 (1/rad).
    pub z_theta_0: f64,
    /// ∂M̂/∂θ0 (1/rad).
    pub m_theta_0: f64,
}

impl PaperDerivatives {
    pub(crate) fn set_column(&mut self, variable: PerturbedVariable, d: [f64; 3]) {
        let [x, z, m] = d;
        match variable {
            PerturbedVariable::U => (self.x_u, self.z_u, self.m_u) = (x, z, m),
            PerturbedVariable::W => (self.x_w, self.z_w, self.m_w) = (x, z, m),
            PerturbedVariable::Q => (self.x_q, self.z_q, self.m_q) = (x, z, m),
            PerturbedVariable::Theta1s => {
                (self.x_theta_1s, self.z_theta_1s, self.m_theta_1s) = (x, z, m)
            }
            PerturbedVariable::Theta0 => {
                (self.x_theta_0, self.z_theta_0, self.m_theta_0) = (x, z, m)
            }
        }
    }
}

/// Stability and control derivatives of paper Eq. (1), dimensional SI, forces per unit
/// mass and moments per unit pitch inertia, body axes (x forward, z down, nose up).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LongitudinalDerivatives {
    /// X_u = ∂X/∂u / m (1/s).
    pub x_u: f64,
    /// X_w = ∂X/∂w / m (1/s).
    pub x_w: f64,
    /// X_q = ∂X/∂q / m (m/(s rad)).
    pub x_q: f64,
    /// Z_u = ∂Z/∂u / m (1/s).
    pub z_u: f64,
    /// Z_w = ∂Z/∂w / m (1/s); heave damping, negative for a rotor.
    pub z_w: f64,
    /// Z_q = ∂Z/∂q / m (m/(s rad)).
    pub z_q: f64,
    /// M_u = ∂M/∂u / I_y (rad/(m s)); speed stability, positive for a rotor.
    pub m_u: f64,
    /// M_w = ∂M/∂w / I_y (rad/(m s)); incidence stability.
    pub m_w: f64,
    /// M_q = ∂M/∂q / I_y (1/s); pitch damping, negative.
    pub m_q: f64,
    /// M_ẇ = ∂M/∂ẇ / I_y (rad/m); tail downwash lag, zero if the model has none.
    pub m_wdot: f64,
    /// X_θ1s = ∂X/∂θ1s / m (m/(s² rad)).
    pub x_theta_1s: f64,
    /// Z_θ1s = ∂Z/∂θ1s / m (m/(s² rad)).
    pub z_theta_1s: f64,
    /// M_θ1s = ∂M/∂θ1s / I_y (1/s²).
    pub m_theta_1s: f64,
    /// X_θ0 = ∂X/∂θ0 / m (m/(s² rad)).
    pub x_theta_0: f64,
    /// Z_θ0 = ∂Z/∂θ0 / m (m/(s² rad)).
    pub z_theta_0: f64,
    /// M_θ0 = ∂M/∂θ0 / I_y (1/s²).
    pub m_theta_0: f64,
}

/// Multipliers from paper units to SI, in the field order of the derivative structs.
fn paper_to_si_factors(s: &ReferenceScales) -> [f64; 16] {
    let f = s.force_unit_n() / s.mass_kg;
    let m = s.moment_unit_nm() / s.pitch_inertia_kg_m2;
    let v = s.tip_speed_m_s;
    let om = s.rotor_speed_rad_s();
    let wdot = om * om * s.radius_m;
    [
        f / v,
        f / v,
        f / om,
        f / v,
        f / v,
        f / om,
        m / v,
        m / v,
        m / om,
        m / wdot,
        f,
        f,
        m,
        f,
        f,
        m,
    ]
}

macro_rules! impl_array_conversions {
    ($($field:ident),*) => {
        impl PaperDerivatives {
            fn to_array(self) -> [f64; 16] {
                [$(self.$field),*]
            }
            fn from_array(a: [f64; 16]) -> Self {
                let [$($field),*] = a;
                PaperDerivatives { $($field),* }
            }
        }
        impl LongitudinalDerivatives {
            fn to_array(self) -> [f64; 16] {
                [$(self.$field),*]
            }
            fn from_array(a: [f64; 16]) -> Self {
                let [$($field),*] = a;
                LongitudinalDerivatives { $($field),* }
            }
        }
    };
}

// One field list keeps the two structs and the factor table in the same order.
impl_array_conversions!(
    x_u, x_w, x_q, z_u, z_w, z_q, m_u, m_w, m_q, m_wdot, x_theta_1s, z_theta_1s, m_theta_1s,
    x_theta_0, z_theta_0, m_theta_0
);

impl LongitudinalDerivatives {
    /// Converts from the paper's units (module doc gives each factor).
    pub fn from_paper(
        paper: &PaperDerivatives,
        scales: &ReferenceScales,
    ) -> Result<Self, FlightError> {
        scales.validate()?;
        let k = paper_to_si_factors(scales);
        let p = paper.to_array();
        Ok(Self::from_array(std::array::from_fn(|i| p[i] * k[i])))
    }

    /// Converts to the paper's units.
    pub fn to_paper(&self, scales: &ReferenceScales) -> Result<PaperDerivatives, FlightError> {
        scales.validate()?;
        let k = paper_to_si_factors(scales);
        let d = self.to_array();
        Ok(PaperDerivatives::from_array(std::array::from_fn(|i| {
            d[i] / k[i]
        })))
    }

    /// Checks that every derivative is finite.
    pub fn validate(&self) -> Result<(), FlightError> {
        for v in self.to_array() {
            finite("stability or control derivative", v)?;
        }
        Ok(())
    }
}
