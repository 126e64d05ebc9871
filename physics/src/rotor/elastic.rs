//! Elastic generalized forces from the strain energy of the deformed, pitched
//! blade, evaluated at the Gauss points of the residual (`docs/physics.md` §3.4, in
//! the spirit of the implicit formulation: no hand-expanded structural operator).
//!
//! Curvatures of the section triad T = R_z(v')·R_y(−w')·R_x(θ̄) that the residual
//! uses for the kinematics (θ̄ = θ(ψ) + φ, total pitch), expressed in the section
//! axes (x along the deformed axis, η along the chord, ζ normal to it), are
//! exactly κ_x = φ' + v'' sin w', κ_η = −w'' cos θ̄ + v'' cos w' sin θ̄,
//! κ_ζ = w'' sin θ̄ + v'' cos w' cos θ̄. Kept to second order in the slopes
//! (cos w' → 1, sin w' → w'), as in the moderate-deflection theory of Hodges &
//! Dowell (NASA TN D-7818, 1974: the bending curvatures in the principal axes
//! turned by θ + φ and the torsion strain φ' + v''w' of its strain energy; the
//! report's text is not in our library, so its equation numbers are not cited):
//!
//! ```text
//! κ_c = v'' cos θ̄ + w'' sin θ̄      chordwise (lag-like) bending, stiffness EI_z = EI_lag
//! κ_f = w'' cos θ̄ − v'' sin θ̄      flapwise bending,               stiffness EI_y = EI_flap
//! κ_x = φ' + v'' w'                 torsion,                         stiffness GJ
//! U   = ½ ∫₀¹ (EI_flap κ_f² + EI_lag κ_c² + GJ κ_x²) dr      (m0 Ω² R³)
//! ```
//!
//! The squares are taken exactly (no further ordering). Expanded, the bending part
//! is ½[v'' w''] K(θ̄) [v'' w'']ᵀ with K = [EI_z c² + EI_y s², (EI_z − EI_y)sc;
//! (EI_z − EI_y)sc, EI_y c² + EI_z s²] (the pitch-dependent structural flap–lag
//! coupling of the H–D bending equations), and ∂U/∂φ carries H–D's
//! bending–torsion moment of the torsion equation,
//! (EI_z − EI_y)[(w''² − v''²) sc + v''w'' (c² − s²)] (c, s of θ̄). The v''w' in
//! κ_x gives the GJ φ' v'' w' couplings of the H–D flap and lag equations.
//!
//! Beyond H–D's ordering, the Hessian keeps ∂²U/∂φ² ⊃ (EI_z − EI_y)(κ_f² − κ_c²),
//! which H–D's torsion equation drops as third order. It is what keeps the
//! tangent stiffness the Hessian of one energy (symmetric) and the torsional
//! stiffness with the bending condensed positive: pointwise, for a pure flap curvature
//! κ₀ the condensed twist stiffness density is (EI_z − EI_y)κ₀² EI_y/EI_z ≥ 0,
//! while without the term it would be −(EI_z − EI_y)²κ₀²/EI_z.
//!
//! Checked against what it did not produce (`elastic_tests.rs`,
//! `elastic_statics_tests.rs`): the FE modal stiffness at θ = 0 (1e-10); the
//! closed-form frequencies and turned modes of a pitched cantilever; its
//! tip deflection by superposition in the principal axes; ∂U/∂q against
//! differences of U; the tangent symmetric at a deformed, pitched, twisted
//! state; and the second-order twist of a pitched cantilever under a dead tip
//! force against global statics (the torque of the force about the deformed
//! axis, M_x = P[(v(1) − v) − v'(1 − r)]), to 2e-9 — which fixes the sign and
//! size of the bending–torsion moment and of the v''w' term.
//!
//! What the deformed-state terms do to the rotor: a steady flap curvature w₀''
//! couples lag and torsion through (EI_z − EI_y) w₀'' (∂²U/∂v''∂φ =
//! (EI_z − EI_y)(κ_f c − κ_c s)), a structural pitch–lag coupling, strong when
//! GJ is small against (EI_z − EI_y) w₀'' (see `stability/README.md`).
//!
//! Left out, with why: axial strain and the tension–torsion ("trapeze") term
//! T k_A² φ'² (the blade is inextensional here, and k_A is not a section
//! property we carry); warping (EC₁ = 0); shear deformation; pretwist (θ' = 0:
//! the pitch is uniform along the span). A clamped root with zero offset is
//! assumed: the curvatures are measured from the straight, pitched blade.
//!
//! Generalized force Q_el,k = ∂U/∂q_k analytically:
//! ∂κ_c/∂q_k = v_k'' c + w_k'' s + κ_f φ_k, ∂κ_f/∂q_k = w_k'' c − v_k'' s − κ_c φ_k,
//! ∂κ_x/∂q_k = φ_k' + v_k'' w' + v'' w_k'.
//!
//! Part of a basis's `elastic_stiffness` need not come from EI and GJ of the
//! sections (the hinge springs of a rigid-blade basis, or a quadrature
//! difference where a property station falls inside an element): that part,
//! `elastic_stiffness − ∂²U/∂q²(q = 0, θ = 0)`, is kept as a linear spring
//! ([`RotorModel::spring_stiffness`]), so at θ = 0 and infinitesimal q the total
//! is `elastic_stiffness · q` whatever the basis.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::model::RotorModel;

/// Bending and torsional stiffness of one section (m0 Ω² R⁴).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct SectionStiffness {
    /// EI_y, flapwise (about the chord line).
    pub ei_flap: f64,
    /// EI_z, chordwise.
    pub ei_lag: f64,
    /// GJ.
    pub gj: f64,
}

impl From<&crate::blade::Section> for SectionStiffness {
    fn from(s: &crate::blade::Section) -> Self {
        Self {
            ei_flap: s.ei_flap,
            ei_lag: s.ei_lag,
            gj: s.gj,
        }
    }
}

/// The deformation at one station that the strain energy needs.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Deformation {
    /// v'' (1/R).
    pub d2v: f64,
    /// w'' (1/R).
    pub d2w: f64,
    /// w'.
    pub dw: f64,
    /// Elastic twist φ (rad).
    pub phi: f64,
    /// φ' (rad/R).
    pub dphi: f64,
}

/// Curvatures in the section principal axes (1/R), see the module doc.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Curvatures {
    /// κ_c, chordwise bending (EI_lag).
    pub chordwise: f64,
    /// κ_f, flapwise bending (EI_flap).
    pub flapwise: f64,
    /// κ_x, torsion (GJ).
    pub torsion: f64,
    /// sin θ̄, cos θ̄ of the total pitch.
    pub sin: f64,
    pub cos: f64,
}

impl Curvatures {
    /// Curvatures of the deformation `d` at collective-plus-cyclic pitch θ (rad).
    pub fn new(d: &Deformation, theta: f64) -> Self {
        let (s, c) = (theta + d.phi).sin_cos();
        Self {
            chordwise: d.d2v * c + d.d2w * s,
            flapwise: d.d2w * c - d.d2v * s,
            torsion: d.dphi + d.d2v * d.dw,
            sin: s,
            cos: c,
        }
    }

    /// Strain-energy density ½(EI_flap κ_f² + EI_lag κ_c² + GJ κ_x²).
    pub fn energy_density(&self, k: &SectionStiffness) -> f64 {
        0.5 * (k.ei_flap * self.flapwise.powi(2)
            + k.ei_lag * self.chordwise.powi(2)
            + k.gj * self.torsion.powi(2))
    }
}

/// Internal moments of a section, in the blade frame at a station where the
/// slopes and the twist vanish (the clamped root), with the signs of
/// [`RootLoads`](super::loads::RootLoads): the moments conjugate to w'', v'' and
/// φ' of the energy density, M = K(θ)·curvature.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SectionMoments {
    /// M_y (positive bending up; EI_flap w'' at θ = 0).
    pub flap: f64,
    /// M_z (positive toward the leading edge; EI_lag v'' at θ = 0).
    pub lag: f64,
    /// M_x (positive nose up), GJ κ_x.
    pub torsion: f64,
}

/// Section moments from the curvatures (see [`SectionMoments`]).
pub fn section_moments(k: &SectionStiffness, kappa: &Curvatures) -> SectionMoments {
    let (mf, mc) = (k.ei_flap * kappa.flapwise, k.ei_lag * kappa.chordwise);
    SectionMoments {
        flap: mf * kappa.cos + mc * kappa.sin,
        lag: mc * kappa.cos - mf * kappa.sin,
        torsion: k.gj * kappa.torsion,
    }
}

/// The deformation of the modal series Σ q_k·shape_k at one station.
pub fn deformation_at(q: &[f64], shapes: &[crate::blade::ShapeAt]) -> Deformation {
    let mut d = Deformation::default();
    for (qk, s) in q.iter().zip(shapes) {
        d.d2v += qk * s.d2v;
        d.d2w += qk * s.d2w;
        d.dw += qk * s.dw;
        d.phi += qk * s.phi;
        d.dphi += qk * s.dphi;
    }
    d
}

/// U(q; θ) (m0 Ω² R³): the strain energy of the sections at the Gauss points,
/// without the linear spring part.
pub fn strain_energy(model: &RotorModel, q: &[f64], theta: f64) -> f64 {
    model
        .points()
        .iter()
        .zip(model.section_stiffness())
        .map(|(p, k)| {
            let d = deformation_at(q, &p.shapes);
            p.weight * Curvatures::new(&d, theta).energy_density(k)
        })
        .sum()
}

/// Adds ∂U/∂q (m0 Ω² R³ per unit modal coordinate) at pitch θ to `out[..N]`.
pub fn add_strain_forces(model: &RotorModel, q: &[f64], theta: f64, out: &mut [f64]) {
    for (p, k) in model.points().iter().zip(model.section_stiffness()) {
        let d = deformation_at(q, &p.shapes);
        let kap = Curvatures::new(&d, theta);
        let (s, c) = (kap.sin, kap.cos);
        let mf = p.weight * k.ei_flap * kap.flapwise;
        let mc = p.weight * k.ei_lag * kap.chordwise;
        let mx = p.weight * k.gj * kap.torsion;
        for (o, sk) in out.iter_mut().zip(&p.shapes) {
            let dc = sk.d2v * c + sk.d2w * s + kap.flapwise * sk.phi;
            let df = sk.d2w * c - sk.d2v * s - kap.chordwise * sk.phi;
            let dx = sk.dphi + sk.d2v * d.dw + d.d2v * sk.dw;
            *o += mf * df + mc * dc + mx * dx;
        }
    }
}

/// The elastic generalized forces Q_el(q; θ) = K_spring q + ∂U/∂q that the
/// residual uses (length N).
pub fn elastic_forces(model: &RotorModel, q: &[f64], theta: f64) -> Vec<f64> {
    let mut out = vec![0.0; model.n_modes()];
    add_elastic_forces(model, q, theta, &mut out);
    out
}

/// Adds [`elastic_forces`] to `out[..N]`.
pub fn add_elastic_forces(model: &RotorModel, q: &[f64], theta: f64, out: &mut [f64]) {
    let ks = model.spring_stiffness();
    let n = model.n_modes();
    for (k, o) in out.iter_mut().enumerate().take(n) {
        *o += (0..n).map(|l| ks[(k, l)] * q[l]).sum::<f64>();
    }
    add_strain_forces(model, q, theta, out);
}

/// ∂²U/∂q² at q = 0 and pitch θ: the linear modal stiffness of the sections with
/// the principal axes turned by θ (N×N).
pub fn strain_stiffness(model: &RotorModel, theta: f64) -> DMatrix<f64> {
    let n = model.n_modes();
    let (s, c) = theta.sin_cos();
    let mut k = DMatrix::zeros(n, n);
    for (p, st) in model.points().iter().zip(model.section_stiffness()) {
        let kc: Vec<f64> = p.shapes.iter().map(|x| x.d2v * c + x.d2w * s).collect();
        let kf: Vec<f64> = p.shapes.iter().map(|x| x.d2w * c - x.d2v * s).collect();
        for a in 0..n {
            for b in 0..n {
                k[(a, b)] += p.weight
                    * (st.ei_lag * kc[a] * kc[b]
                        + st.ei_flap * kf[a] * kf[b]
                        + st.gj * p.shapes[a].dphi * p.shapes[b].dphi);
            }
        }
    }
    k
}

/// ∂Q_el/∂q at (q; θ): K_spring + ∂²U/∂q², the tangent stiffness (N×N,
/// symmetric). With f_k = w_k''c − v_k''s and c_k = v_k''c + w_k''s the
/// pitch-turned curvatures of mode k, the curvature derivatives of the module
/// doc differentiate once more to
/// ∂²κ_c/∂q_a∂q_b = φ_a f_b + φ_b f_a − κ_c φ_a φ_b,
/// ∂²κ_f/∂q_a∂q_b = −φ_a c_b − φ_b c_a − κ_f φ_a φ_b,
/// ∂²κ_x/∂q_a∂q_b = v_a'' w_b' + v_b'' w_a'.
pub fn elastic_tangent(model: &RotorModel, q: &[f64], theta: f64) -> DMatrix<f64> {
    let n = model.n_modes();
    let mut k = model.spring_stiffness().clone();
    let (mut dc, mut df, mut dx) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut fa, mut ca) = (vec![0.0; n], vec![0.0; n]);
    for (p, st) in model.points().iter().zip(model.section_stiffness()) {
        let d = deformation_at(q, &p.shapes);
        let kap = Curvatures::new(&d, theta);
        let (s, c) = (kap.sin, kap.cos);
        for (a, sk) in p.shapes.iter().enumerate() {
            fa[a] = sk.d2w * c - sk.d2v * s;
            ca[a] = sk.d2v * c + sk.d2w * s;
            dc[a] = ca[a] + kap.flapwise * sk.phi;
            df[a] = fa[a] - kap.chordwise * sk.phi;
            dx[a] = sk.dphi + sk.d2v * d.dw + d.d2v * sk.dw;
        }
        let (ef, ec, gj) = (
            p.weight * st.ei_flap,
            p.weight * st.ei_lag,
            p.weight * st.gj,
        );
        let (mf, mc, mx) = (ef * kap.flapwise, ec * kap.chordwise, gj * kap.torsion);
        for a in 0..n {
            let sa = &p.shapes[a];
            for b in a..n {
                let sb = &p.shapes[b];
                let pp = sa.phi * sb.phi;
                let d2c = sa.phi * fa[b] + sb.phi * fa[a] - kap.chordwise * pp;
                let d2f = -sa.phi * ca[b] - sb.phi * ca[a] - kap.flapwise * pp;
                let d2x = sa.d2v * sb.dw + sb.d2v * sa.dw;
                let h = ef * df[a] * df[b]
                    + ec * dc[a] * dc[b]
                    + gj * dx[a] * dx[b]
                    + mf * d2f
                    + mc * d2c
                    + mx * d2x;
                k[(a, b)] += h;
                if b != a {
                    k[(b, a)] += h;
                }
            }
        }
    }
    k
}
