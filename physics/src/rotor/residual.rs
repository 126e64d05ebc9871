//! The implicit formulation (`docs/physics.md` §3): position of a point of the
//! deformed blade section, its inertial velocity and acceleration from jets, the
//! quasi-steady aerodynamic load, and the generalized force of each mode as the
//! virtual work of inertia plus aerodynamic loads by Gauss quadrature.
//!
//! Frames (all right-handed). Hub non-rotating frame H: x aft (ψ = 0 over the
//! tail), y starboard, z up along the shaft. Blade frame B = R_z(ψ)·H: x outboard,
//! y toward the leading edge, z up (Hodges–Dowell). The rotor turns
//! counter-clockwise seen from above, so the advancing blade is on the starboard side.
//!
//! A section at r is displaced to p₀ = (r + u, v, w) with the foreshortening
//! u = −½∫₀ʳ(v'² + w'²)dρ, and rotated by R_z(v')·R_y(−w')·R_x(θ + φ): lag slope,
//! flap slope, then total pitch about the deformed axis (an exact rotation that
//! agrees with the Hodges–Dowell moderate-deflection triad to second order in the
//! slopes). A point of the section is p₀ + η e_η + ζ e_ζ. The hub moves with
//! velocity V and acceleration A and rotates at the constant angular velocity ω
//! (pitch rate q = ω_y), all in H axes at the current instant.
//!
//! Section inertia integrates over the cross-section exactly through
//! ∫dm = m, ∫η dm = m x_I, ∫ζ dm = 0, ∫η² dm = m k_m2², ∫ζ² dm = m k_m1², ∫ηζ dm = 0.
//! Aerodynamics: relative air velocity at the point η = x_A − (alpha point)·c gives
//! α and U (in the section plane; radial flow ignored); lift ½ρcU²·a·sinα·cosα
//! normal to the relative velocity and drag ½ρcU²c_d0 along it act at the AC
//! (η = x_A), so x_A ≠ 0 makes a pitching moment about the EA, as does the
//! section's own moment ½ρc²U²c_m,ac (`RotorParams::section_moment`). The
//! section also carries the pitch-rate couple ½ρc²U²·C_m,θ̇·(θ̇c/U) of Theodorsen's
//! low-frequency theory (`RotorParams::pitch_rate_moment`), θ̇ being the rate at which
//! the chord turns about the deformed span axis, ė_η·e_ζ (pitch controls, elastic
//! twist, and the components of flap, lag and body rates along the span).
//! Gravity on the blade is neglected.

use std::ops::{Add, Mul, Neg, Sub};

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use super::elastic::add_elastic_forces;
use super::elastic_many::add_elastic_forces_many;
use super::model::RotorModel;
use loads_at::loads_from_sums;
use sums::ModalSums;

/// Blade pitch controls θ = θ₀ + θ_1c cos ψ + θ_1s sin ψ (rad).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Controls {
    pub theta_0: f64,
    pub theta_1c: f64,
    pub theta_1s: f64,
}

impl Controls {
    /// θ(ψ) as a jet in ψ.
    pub fn pitch(&self, psi: f64) -> f64 {
        self.theta_0 + self.theta_1c * psi.cos() + self.theta_1s * psi.sin()
    }
}

/// Motion of the hub relative to the undisturbed air, in H axes (x aft,
/// y starboard, z up), blade units.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct HubMotion {
    /// Hub velocity V/(ΩR).
    pub velocity: [f64; 3],
    /// Hub angular velocity ω/Ω; ω_y is the pitch rate (nose up positive).
    pub angular_velocity: [f64; 3],
    /// Hub acceleration A/(Ω²R) (e.g. ω×(ω×d) when the hub rotates about the CG).
    pub acceleration: [f64; 3],
}

/// Everything but the blade state that the loads depend on.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Conditions {
    pub controls: Controls,
    pub hub: HubMotion,
    /// λ_i, uniform induced inflow (ΩR), positive down through the disk along −z_H.
    pub inflow: f64,
}

/// Number of scalar condition parameters, in the order of [`Conditions::to_array`].
pub const N_PARAMS: usize = 13;

impl Conditions {
    /// θ₀, θ_1c, θ_1s, λ_i, V (3), ω (3), A (3).
    pub fn to_array(&self) -> [f64; N_PARAMS] {
        let c = &self.controls;
        let h = &self.hub;
        [
            c.theta_0,
            c.theta_1c,
            c.theta_1s,
            self.inflow,
            h.velocity[0],
            h.velocity[1],
            h.velocity[2],
            h.angular_velocity[0],
            h.angular_velocity[1],
            h.angular_velocity[2],
            h.acceleration[0],
            h.acceleration[1],
            h.acceleration[2],
        ]
    }

    pub fn from_array(p: &[f64; N_PARAMS]) -> Self {
        Self {
            controls: Controls {
                theta_0: p[0],
                theta_1c: p[1],
                theta_1s: p[2],
            },
            inflow: p[3],
            hub: HubMotion {
                velocity: [p[4], p[5], p[6]],
                angular_velocity: [p[7], p[8], p[9]],
                acceleration: [p[10], p[11], p[12]],
            },
        }
    }
}

/// Length of the output of [`evaluate_into`]: N residuals, hub force (3), hub moment (3).
pub fn output_len(n_modes: usize) -> usize {
    n_modes + 6
}

/// The modal residual R(q, q̇, q̈, ψ) = Q_el(q; θ(ψ)) − Q(q, q̇, q̈, ψ; conditions)
/// (m0Ω²R³ per unit modal coordinate): zero on a solution of the blade's equations
/// of motion. Q_el is the gradient of the strain energy of the pitched, deformed
/// blade ([`elastic`](super::elastic)); Q the virtual work of inertia and air loads.
pub fn residual(
    model: &RotorModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    psi: f64,
    cond: &Conditions,
) -> DVector<f64> {
    let n = model.n_modes();
    let mut out = vec![0.0; output_len(n)];
    evaluate_into(model, q, qd, qdd, psi, cond, &mut out);
    DVector::from_column_slice(&out[..n])
}

/// The loads one blade exerts on the hub (force summation of inertia and aero
/// loads along the span), H axes: force (m0Ω²R²) and moment about the hub centre
/// (m0Ω²R³).
pub fn blade_hub_loads(
    model: &RotorModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    psi: f64,
    cond: &Conditions,
) -> ([f64; 3], [f64; 3]) {
    let n = model.n_modes();
    let mut out = vec![0.0; output_len(n)];
    evaluate_into(model, q, qd, qdd, psi, cond, &mut out);
    (
        [out[n], out[n + 1], out[n + 2]],
        [out[n + 3], out[n + 4], out[n + 5]],
    )
}

/// Residual and hub loads in one pass into `out` (length [`output_len`]).
pub fn evaluate_into(
    model: &RotorModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    psi: f64,
    cond: &Conditions,
    out: &mut [f64],
) {
    evaluate_loads_into(model, q, qd, qdd, psi, cond, out);
    let n = model.n_modes();
    add_elastic_forces(model, q, cond.controls.pitch(psi), &mut out[..n]);
}

/// [`evaluate_into`] at each of several points (e.g. azimuths of a balance) and
/// the same conditions, the loads formed several at a time
/// ([`loads_at`](mod@loads_at)), each output bit for bit [`evaluate_into`]'s.
/// `states[l]` is (q, q̇, q̈) of point `l`, at azimuth `psi[l]`, into `outs[l]`.
pub fn evaluate_into_many(
    model: &RotorModel,
    states: &[[&[f64]; 3]],
    psi: &[f64],
    cond: &Conditions,
    outs: &mut [Vec<f64>],
) {
    evaluate_loads_into_many(model, states, psi, cond, outs);
    let q: Vec<&[f64]> = states.iter().map(|s| s[0]).collect();
    let theta: Vec<f64> = psi.iter().map(|p| cond.controls.pitch(*p)).collect();
    add_elastic_forces_many(model, &q, &theta, outs);
}

/// [`evaluate_loads_into`] at each of several points (see
/// [`evaluate_into_many`]), each output bit for bit [`evaluate_loads_into`]'s.
pub fn evaluate_loads_into_many(
    model: &RotorModel,
    states: &[[&[f64]; 3]],
    psi: &[f64],
    cond: &Conditions,
    outs: &mut [Vec<f64>],
) {
    let sums = ModalSums::new_many(model, states);
    let refs: Vec<&ModalSums> = sums.iter().collect();
    let conds = vec![cond; states.len()];
    loads_at::loads_from_sums_many(model, &refs, psi, &conds, outs);
}

/// [`evaluate_into`] without the elastic forces: −Q (inertia and air loads) and
/// the hub loads. The elastic part depends on q and θ(ψ) only; linearizations
/// take its tangent analytically ([`elastic_tangent`](super::elastic::elastic_tangent)).
pub fn evaluate_loads_into(
    model: &RotorModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    psi: f64,
    cond: &Conditions,
    out: &mut [f64],
) {
    let sums = ModalSums::new(model, q, qd, qdd);
    loads_from_sums(model, &sums, psi, cond, out);
}

/// The section's chord and normal axes e_η, e_ζ in blade axes, from (sin, cos) of
/// v' (a), w' (b) and θ + φ (c): the columns of R_z(v')·R_y(−w')·R_x(θ + φ). Over
/// any number type (values, jets, lanes), in one order of operations.
#[inline(always)]
fn section_axes<T>(sa: T, ca: T, sb: T, cb: T, sc: T, cc: T) -> [[T; 3]; 2]
where
    T: Copy + Add<Output = T> + Sub<Output = T> + Mul<Output = T> + Neg<Output = T>,
{
    [
        [
            -(ca * sb * sc) - sa * cc,
            -(sa * sb * sc) + ca * cc,
            cb * sc,
        ],
        [
            -(ca * sb * cc) + sa * sc,
            -(sa * sb * cc) - ca * sc,
            cb * cc,
        ],
    ]
}

/// ∂e_η/∂v', ∂e_η/∂w', ∂e_ζ/∂v', ∂e_ζ/∂w' of [`section_axes`] (`zero` of the
/// number type for the components that do not depend on them).
#[inline(always)]
fn section_axes_slopes<T>(sa: T, ca: T, sb: T, cb: T, sc: T, cc: T, zero: T) -> [[T; 3]; 4]
where
    T: Copy + Add<Output = T> + Sub<Output = T> + Mul<Output = T> + Neg<Output = T>,
{
    [
        [sa * sb * sc - ca * cc, -ca * sb * sc - sa * cc, zero],
        [-ca * cb * sc, -sa * cb * sc, -sb * sc],
        [sa * sb * cc + ca * sc, -ca * sb * cc + sa * sc, zero],
        [-ca * cb * cc, -sa * cb * cc, -sb * cc],
    ]
}

mod linearize;
mod loads_at;
mod mass;
mod sums;
#[cfg(test)]
mod tests;

pub use linearize::{
    Linearization, LinearizeMethod, LinearizeOptions, elastic_pitch_derivative, linearize,
    linearize_many, linearize_with,
};
