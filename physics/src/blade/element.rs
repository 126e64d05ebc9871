//! One beam finite element in lag v, flap w and elastic twist φ.
//!
//! Element degrees of freedom, in this order (11):
//! `[v_a, v'_a, w_a, w'_a, φ_a, φ_mid, v_b, v'_b, w_b, w'_b, φ_b]`
//! (a = inboard node, b = outboard node, mid = element midpoint). v and w are cubic
//! Hermite, φ is quadratic Lagrange through a, mid, b, as in `basis.rs`.
//!
//! # The linear model, and where each term comes from
//!
//! Every matrix is the second variation, about the undeformed blade (zero pitch, no
//! twist, no precone), of the energies of the Hodges–Dowell moderate-deflection
//! kinematics (NASA TN D-7818). A section point at chordwise offset η (ahead of the
//! elastic axis, EA) and normal offset ζ sits at
//! `r_p = (x + u) e_x + v e_y + w e_z + η e_η + ζ e_ζ`, with the deformed section
//! axes from the H–D transformation (lag slope v', flap slope w', twist φ) and the
//! axial foreshortening `u = −½∫₀^x (v'² + w'²)`. To second order at zero pitch:
//!
//! ```text
//! r_x = x + u − η (v' + w'φ) + ζ (v'φ − w')
//! r_y = v + η (1 − v'²/2 − φ²/2) − ζ (φ + v'w')
//! r_z = w + η φ + ζ (1 − …)        (r_z enters only the relative velocity)
//! ```
//!
//! The hub spins at Ω about e_z (e_y points in the direction of rotation, toward
//! the leading edge). The section mass distribution enters through ∫dm = m,
//! ∫η dm = m x_I, ∫η² dm = m k_m2², ∫ζ² dm = m k_m1², ∫ζ dm = ∫ηζ dm = 0.
//!
//! Kinetic energy of the motion relative to the rotating frame, ½∫|ṙ_p|²:
//! - `m (v̇² + ẇ²)`: translation.
//! - `m (k_m1² + k_m2²) φ̇²`: torsional inertia.
//! - `2 m x_I ẇ φ̇`: flap–torsion inertia coupling (ṙ_z = ẇ + η φ̇).
//! - `m k_m2² v̇'²`, `m k_m1² ẇ'²`: rotary inertia of lag and flap (ṙ_x = −η v̇' − ζ ẇ').
//!
//! Centrifugal potential −½Ω²∫(r_x² + r_y²) dm, quadratic part, per rotation²:
//! - `T (v'² + w'²)`, T(r) = ∫_r^1 m ρ dρ: tension from the foreshortening
//!   (the 2 x u term, integrated by parts).
//! - `−m v²`: lag centrifugal softening (from r_y² ∋ v²).
//! - `m (k_m2² − k_m1²) φ²`: the propeller moment (2η·r_y ∋ −η²φ², and (ζφ)²).
//! - `2 m x_I x w' φ`: the centrifugal flap–torsion coupling of x_I
//!   (2x·r_x ∋ −2xη w'φ).
//! - `−m k_m1² w'²`: centrifugal part of the flap rotary inertia ((ζ w')² in r_x²).
//!   The lag analogue cancels exactly: (η v')² in r_x² against −η² v'² in 2η r_y.
//!
//! Strain energy: `EI_lag v''² + EI_flap w''² + GJ φ'²`.
//!
//! Deliberately absent: the Coriolis (gyroscopic, skew) terms of 2 ṙ_p·(Ω×r_p),
//! which at zero pitch are `Ω m x_I (v̇' v − v̇ v')` and `Ω m k_m1² (φ̇ w' − ẇ' φ)`:
//! they belong to a damping-like matrix, not to the symmetric normal-mode problem.
//! The linear forcing `Ω² m x_I (v − x v')` (the static in-plane load of a chordwise
//! CG offset) is not a stiffness either. At zero pitch x_I couples nothing into lag.
//! The kinematic twist correction of H–D (φ̂ = φ − ∫v''w') is third order in the
//! position at zero pitch and so leaves every matrix here unchanged.

use super::quadrature::span_points;
use super::section::BladeProperties;
use super::tension::CentrifugalTension;
use nalgebra::{SMatrix, SVector};

/// Degrees of freedom per element.
pub const ELEMENT_DOFS: usize = 11;

type Vec11 = SVector<f64, ELEMENT_DOFS>;
/// An 11×11 element matrix.
pub type Mat11 = SMatrix<f64, ELEMENT_DOFS, ELEMENT_DOFS>;

/// Positions of the v, w and φ interpolation parameters in the element vector.
const V_DOFS: [usize; 4] = [0, 1, 6, 7];
const W_DOFS: [usize; 4] = [2, 3, 8, 9];
const PHI_DOFS: [usize; 3] = [4, 5, 10];

/// Element matrices, nondimensional (mass m0 R, stiffness m0 Ω_ref² R³).
#[derive(Debug, Clone)]
pub struct ElementMatrices {
    /// Consistent mass (all kinetic terms above).
    pub mass: Mat11,
    /// Flap bending EI_flap w''².
    pub flap: Mat11,
    /// Lag bending EI_lag v''².
    pub lag: Mat11,
    /// Torsion GJ φ'².
    pub torsion: Mat11,
    /// All centrifugal terms above, per unit (Ω/Ω_ref)².
    pub centrifugal: Mat11,
}

/// Cubic Hermite shape functions on an element of length h at ξ: values, first
/// and second derivatives in r, for (u_a, u'_a, u_b, u'_b).
pub fn hermite_functions(h: f64, xi: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let x2 = xi * xi;
    let x3 = x2 * xi;
    (
        [
            1.0 - 3.0 * x2 + 2.0 * x3,
            h * (xi - 2.0 * x2 + x3),
            3.0 * x2 - 2.0 * x3,
            h * (x3 - x2),
        ],
        [
            (6.0 * x2 - 6.0 * xi) / h,
            1.0 - 4.0 * xi + 3.0 * x2,
            (6.0 * xi - 6.0 * x2) / h,
            3.0 * x2 - 2.0 * xi,
        ],
        [
            (12.0 * xi - 6.0) / (h * h),
            (6.0 * xi - 4.0) / h,
            (6.0 - 12.0 * xi) / (h * h),
            (6.0 * xi - 2.0) / h,
        ],
    )
}

/// Quadratic Lagrange shape functions through ξ = 0, ½, 1: values and first
/// derivatives in r, for (φ_a, φ_mid, φ_b).
pub fn quadratic_functions(h: f64, xi: f64) -> ([f64; 3], [f64; 3]) {
    (
        [
            (1.0 - xi) * (1.0 - 2.0 * xi),
            4.0 * xi * (1.0 - xi),
            xi * (2.0 * xi - 1.0),
        ],
        [
            (4.0 * xi - 3.0) / h,
            (4.0 - 8.0 * xi) / h,
            (4.0 * xi - 1.0) / h,
        ],
    )
}

fn scatter<const K: usize>(idx: [usize; K], vals: [f64; K]) -> Vec11 {
    let mut out = Vec11::zeros();
    for (i, v) in idx.into_iter().zip(vals) {
        out[i] = v;
    }
    out
}

/// Adds c·(a bᵀ + b aᵀ) (or c·a aᵀ when a and b are the same vector).
fn add_sym(m: &mut Mat11, a: &Vec11, b: &Vec11, c: f64) {
    if c != 0.0 {
        m.ger(c, a, b, 1.0);
        m.ger(c, b, a, 1.0);
    }
}

fn add_sq(m: &mut Mat11, a: &Vec11, c: f64) {
    if c != 0.0 {
        m.ger(c, a, a, 1.0);
    }
}

/// Matrices of the element spanning [r0, r1], by Gauss quadrature (split at the
/// property stations, hence exact for the piecewise-linear properties).
pub fn element_matrices(
    props: &BladeProperties,
    tension: &CentrifugalTension,
    r0: f64,
    r1: f64,
) -> ElementMatrices {
    element_matrices_pitched(props, tension, r0, r1, 0.0)
}

/// [`element_matrices`] of a blade whose section principal axes are turned by the
/// pitch θ (rad, nose up) about the x axis. The bending strain energy is that of
/// the curvatures in the principal axes, EI_flap (w'' cos θ − v'' sin θ)² +
/// EI_lag (v'' cos θ + w'' sin θ)² (Hodges & Dowell, NASA TN D-7818, linearized),
/// and the section inertia turns with it: rotary inertia
/// m k_m2² (v̇' cos θ + ẇ' sin θ)² + m k_m1² (ẇ' cos θ − v̇' sin θ)², and the x_I
/// coupling 2 m x_I φ̇ (ẇ cos θ − v̇ sin θ). The centrifugal matrix is left at its
/// zero-pitch form (the pitch-dependent propeller-moment and x_I terms are not
/// in it): exact for the non-rotating blade, a modal basis otherwise. At θ = 0 it
/// is [`element_matrices`] exactly.
pub fn element_matrices_pitched(
    props: &BladeProperties,
    tension: &CentrifugalTension,
    r0: f64,
    r1: f64,
    pitch: f64,
) -> ElementMatrices {
    let (sn, cs) = pitch.sin_cos();
    let h = r1 - r0;
    let mut e = ElementMatrices {
        mass: Mat11::zeros(),
        flap: Mat11::zeros(),
        lag: Mat11::zeros(),
        torsion: Mat11::zeros(),
        centrifugal: Mat11::zeros(),
    };
    for (r, wt) in span_points(r0, r1, &props.stations) {
        let xi = (r - r0) / h;
        let s = props.at(r);
        let t = tension.at(r);
        let (n, dn, ddn) = hermite_functions(h, xi);
        let (l, dl) = quadratic_functions(h, xi);
        let (v, dv, ddv) = (
            scatter(V_DOFS, n),
            scatter(V_DOFS, dn),
            scatter(V_DOFS, ddn),
        );
        let (w, dw, ddw) = (
            scatter(W_DOFS, n),
            scatter(W_DOFS, dn),
            scatter(W_DOFS, ddn),
        );
        let (p, dp) = (scatter(PHI_DOFS, l), scatter(PHI_DOFS, dl));
        let m = s.mass;
        let (k1, k2) = (s.k_m1 * s.k_m1, s.k_m2 * s.k_m2);

        // Displacement, slope and curvature along the principal axes: chordwise
        // (e_η) and normal (e_ζ) to the pitched chord.
        let normal = w * cs - v * sn;
        let (dchord, dnormal) = (dv * cs + dw * sn, dw * cs - dv * sn);
        let (ddchord, ddnormal) = (ddv * cs + ddw * sn, ddw * cs - ddv * sn);

        add_sq(&mut e.mass, &v, wt * m);
        add_sq(&mut e.mass, &w, wt * m);
        add_sq(&mut e.mass, &p, wt * m * (k1 + k2));
        add_sym(&mut e.mass, &normal, &p, wt * m * s.x_i);
        add_sq(&mut e.mass, &dchord, wt * m * k2);
        add_sq(&mut e.mass, &dnormal, wt * m * k1);

        add_sq(&mut e.lag, &ddchord, wt * s.ei_lag);
        add_sq(&mut e.flap, &ddnormal, wt * s.ei_flap);
        add_sq(&mut e.torsion, &dp, wt * s.gj);

        let c = &mut e.centrifugal;
        add_sq(c, &dv, wt * t);
        add_sq(c, &dw, wt * (t - m * k1));
        add_sq(c, &v, -wt * m);
        add_sq(c, &p, wt * m * (k2 - k1));
        add_sym(c, &dw, &p, wt * m * s.x_i * r);
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::blade::basis::{hermite, quadratic};

    #[test]
    fn shape_functions_agree_with_the_basis_interpolation() {
        let (h, xi) = (0.13, 0.37);
        let (n, dn, ddn) = hermite_functions(h, xi);
        let nodal = [0.3, -1.2, 0.8, 2.5];
        let (u, du, ddu) = hermite(nodal[0], nodal[1], nodal[2], nodal[3], h, xi);
        let dot = |a: [f64; 4]| a.iter().zip(nodal).map(|(x, y)| x * y).sum::<f64>();
        assert!((dot(n) - u).abs() < 1e-14);
        assert!((dot(dn) - du).abs() < 1e-12);
        assert!((dot(ddn) - ddu).abs() < 1e-10);
        let (l, dl) = quadratic_functions(h, xi);
        let (p, dp) = quadratic(0.4, -0.1, 0.9, h, xi);
        assert!((l[0] * 0.4 - l[1] * 0.1 + l[2] * 0.9 - p).abs() < 1e-14);
        assert!((dl[0] * 0.4 - dl[1] * 0.1 + dl[2] * 0.9 - dp).abs() < 1e-12);
    }
}
