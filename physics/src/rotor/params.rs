//! Rotor, aircraft and numerical parameters (serializable; the lead maps the study
//! spec onto them). Nondimensional as in `docs/physics.md` §1: lengths by R, time by 1/Ω,
//! mass by m0; ρcR/m0 = γ/(3a).

use serde::{Deserialize, Serialize};

/// Rotor parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RotorParams {
    /// N_b, number of blades.
    pub blade_count: u32,
    /// σ = N_b c/(πR), solidity. The chord follows from it: c/R = πσ/N_b.
    pub solidity: f64,
    /// γ = ρacR⁴/I_b, Lock number (I_b = m0R³/3).
    pub lock_number: f64,
    /// a, section lift-curve slope (1/rad).
    pub lift_slope: f64,
    /// c_d0, section profile drag coefficient.
    pub profile_drag: f64,
    /// Where the angle of attack is taken, in chords behind the aerodynamic centre:
    /// 0.5 is the three-quarter-chord point of quasi-steady thin-airfoil theory
    /// (AC at quarter chord), which puts the pitch rate into the lift; 0 takes it at
    /// the AC. That lift acts at the AC, so it damps torsion only through x_A.
    pub alpha_point_chords: f64,
    /// C_m,θ̇ = ∂c_m/∂(θ̇c/U), the section's pitch-rate moment about the AC: −π/4 from
    /// the non-circulatory part of Theodorsen's theory at low frequency (moment about
    /// the quarter chord of a section pitching about it, −πρb³Uθ̇ with b = c/2). It is
    /// the torsion mode's aerodynamic damping when the AC is on the elastic axis; 0
    /// leaves the section without it.
    #[serde(default = "RotorParams::theodorsen_pitch_rate_moment")]
    pub pitch_rate_moment: f64,
    /// c_m,ac, the section's pitching moment coefficient about the AC (nose up
    /// positive; cambered sections are slightly negative). 0: a symmetric section.
    #[serde(default)]
    pub section_moment: f64,
}

impl RotorParams {
    /// Baseline of `docs/physics.md` §12: N_b = 4, σ = 0.07, γ = 5.5, a = 2π, c_d0 = 0.01.
    pub fn baseline() -> Self {
        Self {
            blade_count: 4,
            solidity: 0.07,
            lock_number: 5.5,
            lift_slope: 2.0 * std::f64::consts::PI,
            profile_drag: 0.01,
            alpha_point_chords: 0.5,
            pitch_rate_moment: Self::theodorsen_pitch_rate_moment(),
            section_moment: 0.0,
        }
    }

    /// C_m,θ̇ = −π/4 (see [`RotorParams::pitch_rate_moment`]).
    pub fn theodorsen_pitch_rate_moment() -> f64 {
        -std::f64::consts::FRAC_PI_4
    }

    /// c/R = πσ/N_b.
    pub fn chord(&self) -> f64 {
        std::f64::consts::PI * self.solidity / self.blade_count as f64
    }

    /// ½ρcR/m0 = γ/(6a): the factor of ½ρcU² in blade units.
    pub fn aero_factor(&self) -> f64 {
        self.lock_number / (6.0 * self.lift_slope)
    }

    /// Multiplier from a per-blade mean load in blade units (m0Ω²R², m0Ω²R³) to the
    /// rotor coefficient summed over N_b blades (ρA(ΩR)², ρA(ΩR)²R): 3aσ/γ.
    pub fn coefficient_factor(&self) -> f64 {
        3.0 * self.lift_slope * self.solidity / self.lock_number
    }
}

/// Airframe and flight condition, in the paper's units (forces / ρA(ΩR)²,
/// lengths / R, speeds / ΩR).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AircraftParams {
    /// μ = V/(ΩR), flight speed (straight and level).
    pub advance_ratio: f64,
    /// C_W = W/(ρA(ΩR)²).
    pub weight_coefficient: f64,
    /// CG ahead of the rotor mast, x_cg/R.
    pub cg_ahead_of_mast: f64,
    /// CG below the hub, h/R.
    pub cg_below_hub: f64,
    /// f/A, fuselage equivalent flat-plate area over disk area. Drag acts at the CG.
    pub flat_plate_ratio: f64,
    /// S_t a_t/(σ a A), horizontal-tail lift capability ("area 0.05σa").
    pub tail_volume: f64,
    /// l_t/R, tail arm behind the CG (tail at CG height).
    pub tail_arm: f64,
    /// i_t, tail incidence relative to the fuselage reference line (rad).
    pub tail_incidence: f64,
    /// h_t/R, tail above the CG.
    #[serde(default)]
    pub tail_height: f64,
    /// K_λT, downwash at the tail over the rotor's induced inflow λ_i.
    #[serde(default)]
    pub tail_downwash_factor: f64,
    /// Fuselage lift, extra drag and pitching moment polynomials in α_f.
    #[serde(default)]
    pub fuselage: FuselagePolynomials,
}

/// Fuselage aerodynamics as polynomials Σ c_k α_f^k (α_f in rad), each times the
/// CG's dynamic pressure: lift L_f/(qA), extra drag ΔD_f/(qA), moment M_f/(qAR)
/// about the CG. All zeros: flat-plate drag only.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct FuselagePolynomials {
    pub lift: [f64; 6],
    pub drag: [f64; 6],
    pub pitch_moment: [f64; 6],
}

impl FuselagePolynomials {
    /// No coefficient set.
    pub fn is_empty(&self) -> bool {
        self.lift
            .iter()
            .chain(&self.drag)
            .chain(&self.pitch_moment)
            .all(|c| *c == 0.0)
    }
}

/// Σ c_k x^k by Horner's rule.
pub fn polynomial(c: &[f64; 6], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ck| acc * x + ck)
}

impl AircraftParams {
    /// Baseline of `docs/physics.md` §12 at μ = 0.3, C_W = 0.005.
    pub fn baseline() -> Self {
        Self {
            advance_ratio: 0.3,
            weight_coefficient: 0.005,
            cg_ahead_of_mast: 0.02,
            cg_below_hub: 0.25,
            flat_plate_ratio: 0.01,
            tail_volume: 0.05,
            tail_arm: 1.0,
            tail_incidence: 0.0,
            tail_height: 0.0,
            tail_downwash_factor: 0.0,
            fuselage: FuselagePolynomials::default(),
        }
    }
}

/// Numerical settings of the periodic response and trim.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Numerics {
    /// Harmonics kept in the Fourier series of each modal coordinate.
    pub harmonics: usize,
    /// Azimuth points of the Galerkin projection (≥ 2·harmonics + 1; more avoids
    /// aliasing of the nonlinear loads).
    pub azimuth_points: usize,
    /// Gauss points per element of the basis node grid.
    pub gauss_per_element: usize,
    /// Newton stops when the max-norm of the residual is below this.
    pub tolerance: f64,
    /// Newton iteration limit.
    pub max_iterations: usize,
    /// Relative finite-difference step of the per-azimuth linearization.
    pub fd_step: f64,
    /// Central instead of forward differences in the Newton Jacobians (forward
    /// costs half and still gives Newton a contraction ~1e-6 per step).
    pub central_differences: bool,
    /// Azimuth points of the root-load time histories.
    pub history_points: usize,
}

impl Default for Numerics {
    fn default() -> Self {
        Self {
            harmonics: 8,
            azimuth_points: 32,
            gauss_per_element: 4,
            tolerance: 1e-10,
            max_iterations: 30,
            fd_step: 1e-6,
            central_differences: false,
            history_points: 72,
        }
    }
}
