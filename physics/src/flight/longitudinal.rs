//! The four-state longitudinal model of paper Eqs. (1)-(2):
//! `[E]`ẏ = `[F̄]`y + `[Ḡ]`u, ẏ = `[F]`y + `[G]`u with F = E⁻¹F̄, G = E⁻¹Ḡ.
//!
//! State y = (u, w, θ, q): body-axis velocity perturbations u (forward) and w (down) in
//! m/s, pitch attitude perturbation θ (rad), pitch rate q (rad/s). Control
//! u = (θ1s, θ0) in rad. Body axes of the trimmed fuselage, level flight at speed V
//! with trim pitch attitude Θe (nose up positive, equal to the trim angle of attack of
//! the body x axis since the flight path is horizontal), so the trim body velocities are
//! U_e = V cos Θe, W_e = V sin Θe.
//!
//! Derivation. Newton about the centre of mass in body axes,
//! m(u̇ + qW − rV) = X − mg sin Θ, m(ẇ + pV − qU) = Z + mg cos Φ cos Θ, I_y q̇ = M,
//! θ̇ = q, linearized about the symmetric trim (p = r = V_e = Φ = 0), with
//! X = X_e + m(X_u u + X_w w + X_q q + X_θ1s θ1s + X_θ0 θ0) and likewise Z, and
//! M = M_e + I_y(M_u u + M_w w + M_ẇ ẇ + M_q q + M_θ1s θ1s + M_θ0 θ0):
//! ```text
//!   u̇          = X_u u + X_w w − g cosΘe θ + (X_q − W_e) q + X_θ1s θ1s + X_θ0 θ0
//!   ẇ          = Z_u u + Z_w w − g sinΘe θ + (Z_q + U_e) q + Z_θ1s θ1s + Z_θ0 θ0
//!   θ̇          = q
//!   q̇ − M_ẇ ẇ = M_u u + M_w w + M_q q + M_θ1s θ1s + M_θ0 θ0
//! ```
//! so E is the identity but for E(q, w) = −M_ẇ.
//!
//! Differences from Eq. (1) as printed, all typographical or notational:
//! - the second row of Ḡ reads (Z_θ1s, X_θ0); it is (Z_θ1s, Z_θ0);
//! - E's fourth row has −M_w under ẇ; it is −M_ẇ (M_w is in F̄);
//! - E's first row carries −X_q under θ̇: equivalent to X_q q on the right since θ̇ = q;
//!   it is moved to F̄ here;
//! - the gravity column reads −W sin θ (X row), −W cos θ (Z row); with Θ measured from
//!   the horizontal the perturbation of −W sin Θ is −W cos Θe θ in X and of W cos Θ is
//!   −W sin Θe θ in Z, so the printed entries are swapped (in stability axes, Θe = 0,
//!   the X row is −W and the Z row zero, which is the dominant phugoid coupling);
//! - the X row lacks −mW_e q, which vanishes in stability axes (W_e = 0) but not in
//!   body axes at a non-zero trim attitude;
//! - E mixes m (force rows) with 1 (moment row); here every row is per unit mass or
//!   inertia, so the diagonal is 1. The state vector's ẇ is printed v̇.

use nalgebra::{Matrix2x4, Matrix4, Matrix4x2, RowVector4, Vector4};
use serde::{Deserialize, Serialize};

use super::derivatives::{LongitudinalDerivatives, STANDARD_GRAVITY, finite};
use super::error::FlightError;

/// Trim flight condition the model is linearized about (level flight).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrimCondition {
    /// Flight speed V (m/s), ≥ 0.
    pub flight_speed_m_s: f64,
    /// Trim pitch attitude Θe of the body x axis above the horizon (rad), nose up positive.
    pub pitch_attitude_rad: f64,
}

impl TrimCondition {
    /// Trim body-axis forward velocity U_e = V cos Θe (m/s).
    pub fn u_e(&self) -> f64 {
        self.flight_speed_m_s * self.pitch_attitude_rad.cos()
    }

    /// Trim body-axis vertical velocity W_e = V sin Θe (m/s), positive down.
    pub fn w_e(&self) -> f64 {
        self.flight_speed_m_s * self.pitch_attitude_rad.sin()
    }

    fn validate(&self) -> Result<(), FlightError> {
        finite("flight_speed_m_s", self.flight_speed_m_s)?;
        finite("pitch_attitude_rad", self.pitch_attitude_rad)?;
        if self.flight_speed_m_s < 0.0 {
            return Err(FlightError::NotPositive {
                name: "flight_speed_m_s",
                value: self.flight_speed_m_s,
            });
        }
        Ok(())
    }
}

/// Index of each state in y = (u, w, θ, q).
pub mod state {
    /// u (m/s).
    pub const U: usize = 0;
    /// w (m/s).
    pub const W: usize = 1;
    /// θ (rad).
    pub const THETA: usize = 2;
    /// q (rad/s).
    pub const Q: usize = 3;
}

/// The linear model of Eqs. (1)-(2) in body axes, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LongitudinalModel {
    /// `[E]`, the mass matrix per unit mass/inertia (–, with E(q, w) = −M_ẇ in rad/m).
    pub e: Matrix4<f64>,
    /// [F̄], right-hand side state matrix.
    pub f_bar: Matrix4<f64>,
    /// `[Ḡ]`, right-hand side control matrix, columns θ1s, θ0.
    pub g_bar: Matrix4x2<f64>,
    /// `[F]` = E⁻¹F̄, the system matrix (rows u̇, ẇ, θ̇, q̇).
    pub f: Matrix4<f64>,
    /// `[G]` = E⁻¹Ḡ, control matrix.
    pub g: Matrix4x2<f64>,
    /// Trim the model is built about.
    pub trim: TrimCondition,
}

impl LongitudinalModel {
    /// Builds E, F̄, Ḡ from the derivatives and trim (module doc gives the derivation).
    pub fn new(d: &LongitudinalDerivatives, trim: TrimCondition) -> Result<Self, FlightError> {
        d.validate()?;
        trim.validate()?;
        let g0 = STANDARD_GRAVITY;
        let (s, c) = trim.pitch_attitude_rad.sin_cos();
        let mut e = Matrix4::identity();
        e[(state::Q, state::W)] = -d.m_wdot;
        #[rustfmt::skip]
        let f_bar = Matrix4::new(
            d.x_u, d.x_w, -g0 * c, d.x_q - trim.w_e(),
            d.z_u, d.z_w, -g0 * s, d.z_q + trim.u_e(),
            0.0,   0.0,   0.0,     1.0,
            d.m_u, d.m_w, 0.0,     d.m_q,
        );
        #[rustfmt::skip]
        let g_bar = Matrix4x2::new(
            d.x_theta_1s, d.x_theta_0,
            d.z_theta_1s, d.z_theta_0,
            0.0,          0.0,
            d.m_theta_1s, d.m_theta_0,
        );
        // E is unit lower triangular, so E⁻¹ is exact: add M_ẇ × (ẇ row) to the q̇ row.
        let mut e_inv = Matrix4::identity();
        e_inv[(state::Q, state::W)] = d.m_wdot;
        let f = e_inv * f_bar;
        let g = e_inv * g_bar;
        Ok(LongitudinalModel {
            e,
            f_bar,
            g_bar,
            f,
            g,
            trim,
        })
    }

    /// Column of G for a step in θ1s.
    pub fn g_theta_1s(&self) -> Vector4<f64> {
        self.g.column(0).into_owned()
    }

    /// Output row and feedthrough of the incremental load factor Δn (–): the body-axis
    /// normal load factor (accelerometer at the centre of mass) is n = −Z/(mg), so
    /// Δn = −(Z_u u + Z_w w + Z_q q + Z_θ1s θ1s + Z_θ0 θ0)/g. Returns (C, D) with
    /// Δn = C y + D u. Equivalently Δn = −(ẇ − U_e q + g sinΘe θ)/g.
    pub fn load_factor_output(
        &self,
        d: &LongitudinalDerivatives,
    ) -> (RowVector4<f64>, Matrix2x4<f64>) {
        let g0 = STANDARD_GRAVITY;
        let c = RowVector4::new(-d.z_u / g0, -d.z_w / g0, 0.0, -d.z_q / g0);
        let mut dd = Matrix2x4::zeros();
        dd[(0, 0)] = -d.z_theta_1s / g0;
        dd[(1, 0)] = -d.z_theta_0 / g0;
        (c, dd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> LongitudinalDerivatives {
        LongitudinalDerivatives {
            x_u: -0.02,
            x_w: 0.03,
            x_q: 0.5,
            z_u: -0.1,
            z_w: -0.7,
            z_q: 1.2,
            m_u: 0.01,
            m_w: 0.02,
            m_q: -2.0,
            m_wdot: 0.003,
            x_theta_1s: -9.0,
            z_theta_1s: -4.0,
            m_theta_1s: -20.0,
            x_theta_0: 3.0,
            z_theta_0: -90.0,
            m_theta_0: 2.0,
        }
    }

    #[test]
    fn e_times_f_reproduces_f_bar() {
        let trim = TrimCondition {
            flight_speed_m_s: 60.0,
            pitch_attitude_rad: -0.05,
        };
        let m = LongitudinalModel::new(&sample(), trim).unwrap();
        assert!((m.e * m.f - m.f_bar).abs().max() < 1e-13);
        assert!((m.e * m.g - m.g_bar).abs().max() < 1e-13);
    }

    #[test]
    fn load_factor_output_matches_its_kinematic_form() {
        // Δn = −(ẇ − U_e q + g sinΘe θ)/g must equal C y + D u for any y, u.
        let d = sample();
        let trim = TrimCondition {
            flight_speed_m_s: 60.0,
            pitch_attitude_rad: -0.05,
        };
        let m = LongitudinalModel::new(&d, trim).unwrap();
        let (c, dd) = m.load_factor_output(&d);
        let y = Vector4::new(0.3, -0.2, 0.01, 0.02);
        let u = nalgebra::Vector2::new(0.01, -0.004);
        let ydot = m.f * y + m.g * u;
        let kin = -(ydot[state::W] - trim.u_e() * y[state::Q]
            + STANDARD_GRAVITY * trim.pitch_attitude_rad.sin() * y[state::THETA])
            / STANDARD_GRAVITY;
        let out = (c * y)[0] + (dd.transpose() * u)[0];
        assert!((kin - out).abs() < 1e-14, "{kin} vs {out}");
    }

    #[test]
    fn rejects_non_finite_and_negative_speed() {
        let mut d = sample();
        d.m_q = f64::NAN;
        let trim = TrimCondition {
            flight_speed_m_s: 60.0,
            pitch_attitude_rad: 0.0,
        };
        assert!(LongitudinalModel::new(&d, trim).is_err());
        let trim = TrimCondition {
            flight_speed_m_s: -1.0,
            pitch_attitude_rad: 0.0,
        };
        assert!(LongitudinalModel::new(&sample(), trim).is_err());
    }
}
