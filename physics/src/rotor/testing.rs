//! Hand-made modal bases for tests (public so the stability and flight tests can
//! use them too): the classical rigid blade and polynomial elastic shapes.

use nalgebra::DMatrix;

use crate::blade::basis::ModeShape;
use crate::blade::{ModalBasis, ModeKind, Section};

/// Rigid flap, lag and pitch about a hinge at the root (w = c_f r, v = c_l r,
/// φ = c_t), each mass-normalized, with elastic (spring) stiffness chosen so that
/// the rotating frequencies are ν_flap, ν_lag, ν_torsion (per rev), for a uniform
/// blade of the given section with x_I = 0. The closed forms (Johnson, Helicopter
/// Theory §9.2/§9.3 for the hinged blade, with the section's own inertia added):
/// flap  I = ∫m(r² + k_m1²), centrifugal stiffness ∫m(r² − k_m1²);
/// lag   I = ∫m(r² + k_m2²), no centrifugal stiffness (zero hinge offset);
/// pitch I = ∫m(k_m1² + k_m2²), propeller moment ∫m(k_m2² − k_m1²).
/// `elements` sets the node grid (the shapes are exact on any grid; more elements
/// give more Gauss points for the aerodynamic integrals).
pub fn rigid_blade_basis(
    section: &Section,
    nu_flap: f64,
    nu_lag: f64,
    nu_torsion: f64,
    elements: usize,
) -> ModalBasis {
    let m = section.mass;
    let (k1, k2) = (section.k_m1 * section.k_m1, section.k_m2 * section.k_m2);
    let i_flap = m * (1.0 / 3.0 + k1);
    let i_lag = m * (1.0 / 3.0 + k2);
    let i_pitch = m * (k1 + k2);
    let k_flap = i_flap * nu_flap * nu_flap - m * (1.0 / 3.0 - k1);
    let k_lag = i_lag * nu_lag * nu_lag;
    let k_pitch = i_pitch * nu_torsion * nu_torsion - m * (k2 - k1);
    let nodes: Vec<f64> = (0..=elements).map(|i| i as f64 / elements as f64).collect();
    let ne = nodes.len();
    let zero = vec![0.0; ne];
    let mids: Vec<f64> = vec![0.0; ne - 1];
    let mut modes = vec![
        (nu_flap, ModeKind::Flap, k_flap / i_flap, {
            let c = 1.0 / i_flap.sqrt();
            ModeShape {
                v: zero.clone(),
                dv: zero.clone(),
                w: nodes.iter().map(|r| c * r).collect(),
                dw: vec![c; ne],
                phi: zero.clone(),
                phi_mid: mids.clone(),
            }
        }),
        (nu_lag, ModeKind::Lag, k_lag / i_lag, {
            let c = 1.0 / i_lag.sqrt();
            ModeShape {
                v: nodes.iter().map(|r| c * r).collect(),
                dv: vec![c; ne],
                w: zero.clone(),
                dw: zero.clone(),
                phi: zero.clone(),
                phi_mid: mids.clone(),
            }
        }),
        (nu_torsion, ModeKind::Torsion, k_pitch / i_pitch, {
            let c = 1.0 / i_pitch.sqrt();
            ModeShape {
                v: zero.clone(),
                dv: zero.clone(),
                w: zero.clone(),
                dw: zero.clone(),
                phi: vec![c; ne],
                phi_mid: vec![c; ne - 1],
            }
        }),
    ];
    modes.sort_by(|a, b| a.0.total_cmp(&b.0));
    let n = modes.len();
    ModalBasis {
        nodes,
        frequency_per_rev: modes.iter().map(|m| m.0).collect(),
        labels: modes.iter().map(|m| (m.1, 1)).collect(),
        elastic_stiffness: DMatrix::from_fn(n, n, |i, j| if i == j { modes[i].2 } else { 0.0 }),
        shapes: modes.into_iter().map(|m| m.3).collect(),
    }
}

/// Flap-only elastic basis of a clamped uniform blade from the polynomial shapes
/// w_j = r^(j+1), j = 1..=n (not eigenmodes, not normalized: the residual does not
/// need either), on `elements` Hermite elements, with the modal elastic stiffness
/// ∫EI_flap w_j'' w_k'' dr (exact for the polynomials). `frequency_per_rev` is left
/// empty: this basis is for load paths, not for the frequency checks.
pub fn polynomial_flap_basis(ei_flap: f64, n: usize, elements: usize) -> ModalBasis {
    let nodes: Vec<f64> = (0..=elements).map(|i| i as f64 / elements as f64).collect();
    let ne = nodes.len();
    let zero = vec![0.0; ne];
    let shapes = (1..=n)
        .map(|j| {
            let p = (j + 1) as i32;
            ModeShape {
                v: zero.clone(),
                dv: zero.clone(),
                w: nodes.iter().map(|r| r.powi(p)).collect(),
                dw: nodes.iter().map(|r| p as f64 * r.powi(p - 1)).collect(),
                phi: zero.clone(),
                phi_mid: vec![0.0; ne - 1],
            }
        })
        .collect::<Vec<_>>();
    let k = DMatrix::from_fn(n, n, |a, b| {
        let (pa, pb) = ((a + 2) as f64, (b + 2) as f64);
        ei_flap * pa * (pa - 1.0) * pb * (pb - 1.0) / (pa + pb - 3.0)
    });
    ModalBasis {
        nodes,
        frequency_per_rev: Vec::new(),
        labels: (1..=n).map(|j| (ModeKind::Flap, j as u32)).collect(),
        shapes,
        elastic_stiffness: k,
    }
}
