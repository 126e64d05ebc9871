//! The linear model is the linearization of the nonlinear kinematics.
//!
//! Independently of `element.rs`, this test writes the position of the points of a
//! deformed cross-section with a full rotation matrix (lag angle v' about the
//! vertical, then flap angle w', then twist φ about the deformed axis), the axial
//! foreshortening u = −½∫₀^r (v'² + w'²) integrated numerically, and the section's
//! mass as four point masses with the right first and second moments. Then:
//! - the centrifugal potential −½Ω²∫Σ m_p (x_p² + y_p²) is differentiated twice by
//!   central differences at q = 0, and must equal the assembled centrifugal matrix;
//! - the mass matrix ∫Σ m_p JᵀJ, J = ∂r_p/∂q at q = 0, must equal the assembled one.
//!
//! This is the check the rotor loads will make from their side (the Jacobian of
//! the implicit inertial loads at the undeformed blade).

use super::ritz::gauss_legendre_8;
use crate::blade::assembly::{BeamModel, NodeDof, mid_dof, node_dof};
use crate::blade::basis::{hermite, quadratic};
use crate::blade::{BladeProperties, Section};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

const N_ELEMENTS: usize = 3;

fn blade() -> BladeProperties {
    let s = |mass: f64, x_i: f64, k_m1: f64, k_m2: f64| Section {
        mass,
        ei_flap: 0.01,
        ei_lag: 0.03,
        gj: 0.002,
        x_i,
        x_a: 0.0,
        k_m1,
        k_m2,
    };
    BladeProperties {
        stations: vec![0.0, 0.5, 0.75, 1.0],
        sections: vec![
            s(1.3, 0.004, 0.003, 0.02),
            s(1.0, 0.008, 0.002, 0.015),
            s(0.9, -0.002, 0.004, 0.012),
            s(0.7, 0.006, 0.001, 0.01),
        ],
    }
}

/// (v, v', w, w', φ) at r from the global vector q.
fn fields(q: &DVector<f64>, r: f64) -> [f64; 5] {
    let e = ((r * N_ELEMENTS as f64).floor() as usize).min(N_ELEMENTS - 1);
    let h = 1.0 / N_ELEMENTS as f64;
    let xi = (r - e as f64 * h) / h;
    let g = |node, d| node_dof(node, d).map_or(0.0, |i| q[i]);
    let (v, dv, _) = hermite(
        g(e, NodeDof::V),
        g(e, NodeDof::DV),
        g(e + 1, NodeDof::V),
        g(e + 1, NodeDof::DV),
        h,
        xi,
    );
    let (w, dw, _) = hermite(
        g(e, NodeDof::W),
        g(e, NodeDof::DW),
        g(e + 1, NodeDof::W),
        g(e + 1, NodeDof::DW),
        h,
        xi,
    );
    let (phi, _) = quadratic(
        g(e, NodeDof::Phi),
        q[mid_dof(e)],
        g(e + 1, NodeDof::Phi),
        h,
        xi,
    );
    [v, dv, w, dw, phi]
}

/// Breakpoints of the integrands: element ends and property stations.
fn breakpoints(props: &BladeProperties) -> Vec<f64> {
    let mut b: Vec<f64> = (0..=N_ELEMENTS)
        .map(|i| i as f64 / N_ELEMENTS as f64)
        .collect();
    b.extend(&props.stations);
    b.sort_by(f64::total_cmp);
    b.dedup_by(|a, c| (*a - *c).abs() < 1e-12);
    b
}

/// Points (r, weight) of an 8-point rule on every piece of [a, b] between breakpoints.
fn points(a: f64, b: f64, breaks: &[f64]) -> Vec<(f64, f64)> {
    let (gx, gw) = gauss_legendre_8();
    let mut cuts = vec![a];
    cuts.extend(
        breaks
            .iter()
            .copied()
            .filter(|&x| x > a + 1e-14 && x < b - 1e-14),
    );
    cuts.push(b);
    let mut out = Vec::new();
    for c in cuts.windows(2) {
        let h = c[1] - c[0];
        out.extend(gx.iter().zip(&gw).map(|(x, w)| (c[0] + x * h, w * h)));
    }
    out
}

/// Point masses (η, ζ, share of m) with ∫η = x_I, ∫η² = k_m2², ∫ζ² = k_m1², ∫ζ = ∫ηζ = 0.
fn section_points(s: &Section) -> [(f64, f64, f64); 4] {
    let a = (2.0 * (s.k_m2 * s.k_m2 - s.x_i * s.x_i)).sqrt();
    let b = std::f64::consts::SQRT_2 * s.k_m1;
    [
        (s.x_i + a, 0.0, 0.25),
        (s.x_i - a, 0.0, 0.25),
        (s.x_i, b, 0.25),
        (s.x_i, -b, 0.25),
    ]
}

/// Section rotation: lag by v' about e_z, then flap by w' (nose of the axis up),
/// then twist φ about the deformed axis.
fn rotation(dv: f64, dw: f64, phi: f64) -> Matrix3<f64> {
    let (sz, cz) = dv.sin_cos();
    let (sb, cb) = dw.sin_cos();
    let (st, ct) = phi.sin_cos();
    let lag = Matrix3::new(cz, -sz, 0.0, sz, cz, 0.0, 0.0, 0.0, 1.0);
    let flap = Matrix3::new(cb, 0.0, -sb, 0.0, 1.0, 0.0, sb, 0.0, cb);
    let twist = Matrix3::new(1.0, 0.0, 0.0, 0.0, ct, -st, 0.0, st, ct);
    lag * flap * twist
}

/// Positions of the section's point masses at r.
fn positions(
    props: &BladeProperties,
    breaks: &[f64],
    q: &DVector<f64>,
    r: f64,
) -> Vec<(Vector3<f64>, f64)> {
    let u: f64 = -0.5
        * points(0.0, r, breaks)
            .iter()
            .map(|&(x, w)| {
                let f = fields(q, x);
                w * (f[1] * f[1] + f[3] * f[3])
            })
            .sum::<f64>();
    let [v, dv, w, dw, phi] = fields(q, r);
    let s = props.at(r);
    let rot = rotation(dv, dw, phi);
    let axis = Vector3::new(r + u, v, w);
    section_points(&s)
        .iter()
        .map(|&(eta, zeta, share)| (axis + rot * Vector3::new(0.0, eta, zeta), share * s.mass))
        .collect()
}

fn centrifugal_potential(props: &BladeProperties, breaks: &[f64], q: &DVector<f64>) -> f64 {
    points(0.0, 1.0, breaks)
        .iter()
        .map(|&(r, wt)| {
            let p = positions(props, breaks, q, r);
            -0.5 * wt
                * p.iter()
                    .map(|(x, m)| m * (x[0] * x[0] + x[1] * x[1]))
                    .sum::<f64>()
        })
        .sum()
}

fn rel_max_diff(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).abs().max() / b.abs().max()
}

#[test]
fn centrifugal_matrix_is_the_hessian_of_the_exact_centrifugal_potential() {
    let props = blade();
    let breaks = breakpoints(&props);
    let model = BeamModel::assemble(&props, N_ELEMENTS).unwrap();
    let n = model.n_dofs();
    let h = 1e-4;
    let mut hess = DMatrix::zeros(n, n);
    let at = |i: usize, si: f64, j: usize, sj: f64| {
        let mut q = DVector::zeros(n);
        q[i] += si * h;
        q[j] += sj * h;
        centrifugal_potential(&props, &breaks, &q)
    };
    for i in 0..n {
        for j in i..n {
            let d = (at(i, 1.0, j, 1.0) - at(i, 1.0, j, -1.0) - at(i, -1.0, j, 1.0)
                + at(i, -1.0, j, -1.0))
                / (4.0 * h * h);
            hess[(i, j)] = d;
            hess[(j, i)] = d;
        }
    }
    let diff = rel_max_diff(&hess, &model.centrifugal);
    assert!(
        diff < 1e-6,
        "centrifugal matrix vs Hessian of the kinematics: {diff:e}"
    );
}

#[test]
fn mass_matrix_is_the_kinetic_energy_of_the_exact_kinematics() {
    let props = blade();
    let breaks = breakpoints(&props);
    let model = BeamModel::assemble(&props, N_ELEMENTS).unwrap();
    let n = model.n_dofs();
    let h = 1e-6;
    let mut mass = DMatrix::zeros(n, n);
    for (r, wt) in points(0.0, 1.0, &breaks) {
        // J = ∂r_p/∂q at q = 0, one column per unknown, per point mass.
        let mut jac: Vec<DMatrix<f64>> = vec![DMatrix::zeros(3, n); 4];
        let mut m_p = [0.0; 4];
        for i in 0..n {
            let mut qp = DVector::zeros(n);
            qp[i] = h;
            let plus = positions(&props, &breaks, &qp, r);
            let minus = positions(&props, &breaks, &(-qp), r);
            for p in 0..4 {
                jac[p].set_column(i, &((plus[p].0 - minus[p].0) / (2.0 * h)));
                m_p[p] = plus[p].1;
            }
        }
        for p in 0..4 {
            mass += jac[p].transpose() * &jac[p] * (wt * m_p[p]);
        }
    }
    let diff = rel_max_diff(&mass, &model.mass);
    assert!(
        diff < 1e-8,
        "mass matrix vs kinetic energy of the kinematics: {diff:e}"
    );
}
