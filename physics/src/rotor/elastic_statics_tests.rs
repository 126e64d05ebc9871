//! The deformed-state (second-order) terms of the elastic forces against the
//! statics of a tip-loaded cantilever, which they did not produce.
//!
//! A uniform, non-rotating cantilever (L = 1) with its principal axes turned by
//! a constant pitch θ carries a dead vertical tip force P. To first order it bends
//! in its principal axes (superposition, EI_flap along e_ζ, EI_lag along e_η):
//! v = A r²(3 − r), w = B r²(3 − r) with A = P sin θ cos θ (1/EI_lag − 1/EI_flap)/6,
//! B = P (sin²θ/EI_lag + cos²θ/EI_flap)/6. The torque about the deformed axis at r
//! is the moment of the tip force about the section, projected on the tangent
//! t = (1, v', w'): M_x(r) = P[(v(1) − v(r)) − v'(r)(1 − r)] + O(P³) (global
//! statics: no beam theory in it). With the torsion strain of the energy,
//! κ_x = φ' + v''w' and M_x = GJ κ_x, the elastic twist to second order is
//! φ(r) = ∫₀ʳ [M_x/GJ − v''w'] dr. Its derivative dM_x/dr = −P v''(1 − r) equals,
//! through the first-order curvatures, (EI_z − EI_y)[(w''² − v''²) sin θ cos θ +
//! v''w'' cos 2θ], so the check covers the Hodges–Dowell bending–torsion moment
//! of the torsion equation (sign and size) and the GJ v''w' term together.

use nalgebra::{DMatrix, DVector};

use super::RotorModel;
use super::consistency_tests::vacuum;
use super::elastic::{elastic_forces, elastic_tangent, strain_stiffness};
use crate::blade::basis::ModeShape;
use crate::blade::{BladeProperties, ModalBasis, ModeKind, Section};

fn section() -> Section {
    Section {
        mass: 1.0,
        ei_flap: 0.01,
        ei_lag: 0.03,
        gj: 0.002,
        x_i: 0.0,
        x_a: 0.0,
        k_m1: 1e-5,
        k_m2: 1e-5,
    }
}

/// v = r², r³ and w = r², r³ (the first-order solution is in their span), and
/// every twist degree of freedom of a mesh of quadratic elements (nodal and
/// midpoint, root clamped): for −(GJφ')' = load, Galerkin with such elements is
/// exact at the nodes (the Green's function of a node is in the space), so the
/// second-order twist needs no convergence study. Elastic stiffness: that of
/// the sections (no spring part).
fn model(s: Section, elements: usize) -> RotorModel {
    let nodes: Vec<f64> = (0..=elements).map(|i| i as f64 / elements as f64).collect();
    let ne = nodes.len();
    let zero = vec![0.0; ne];
    let mut shapes = Vec::new();
    let mut labels = Vec::new();
    for (lag, p) in [(true, 2), (true, 3), (false, 2), (false, 3)] {
        let f: Vec<f64> = nodes.iter().map(|r| r.powi(p)).collect();
        let df: Vec<f64> = nodes.iter().map(|r| p as f64 * r.powi(p - 1)).collect();
        shapes.push(ModeShape {
            v: if lag { f.clone() } else { zero.clone() },
            dv: if lag { df.clone() } else { zero.clone() },
            w: if lag { zero.clone() } else { f },
            dw: if lag { zero.clone() } else { df },
            phi: zero.clone(),
            phi_mid: vec![0.0; elements],
        });
        labels.push((
            if lag { ModeKind::Lag } else { ModeKind::Flap },
            p as u32 - 1,
        ));
    }
    for dof in 0..2 * elements {
        let mut phi = zero.clone();
        let mut phi_mid = vec![0.0; elements];
        if dof < elements {
            phi[dof + 1] = 1.0;
        } else {
            phi_mid[dof - elements] = 1.0;
        }
        shapes.push(ModeShape {
            v: zero.clone(),
            dv: zero.clone(),
            w: zero.clone(),
            dw: zero.clone(),
            phi,
            phi_mid,
        });
        labels.push((ModeKind::Torsion, dof as u32 + 1));
    }
    let n = shapes.len();
    let basis = ModalBasis {
        nodes,
        frequency_per_rev: Vec::new(),
        labels,
        shapes,
        elastic_stiffness: DMatrix::zeros(n, n),
    };
    let props = BladeProperties::uniform(s);
    let bare = RotorModel::new(basis.clone(), props.clone(), vacuum(), 4);
    let k = strain_stiffness(&bare, 0.0);
    RotorModel::new(
        ModalBasis {
            elastic_stiffness: k,
            ..basis
        },
        props,
        vacuum(),
        4,
    )
}

/// ∂Q_el/∂q by central differences.
fn tangent(model: &RotorModel, q: &[f64], theta: f64, h: f64) -> DMatrix<f64> {
    let n = q.len();
    let mut j = DMatrix::zeros(n, n);
    for c in 0..n {
        let mut x = q.to_vec();
        x[c] += h;
        let fp = elastic_forces(model, &x, theta);
        x[c] -= 2.0 * h;
        let fm = elastic_forces(model, &x, theta);
        for r in 0..n {
            j[(r, c)] = (fp[r] - fm[r]) / (2.0 * h);
        }
    }
    j
}

/// Static equilibrium Q_el(q; θ) = P·∂w(1)/∂q by Newton with the q = 0 pitched
/// stiffness (the nonlinear terms are O(P) relative, so it contracts fast).
fn tip_loaded(model: &RotorModel, theta: f64, p: f64) -> DVector<f64> {
    let n = model.n_modes();
    let f = DVector::from_iterator(n, (0..n).map(|k| p * model.basis.shape(k, 1.0).w));
    let lu = (strain_stiffness(model, theta) + model.spring_stiffness()).lu();
    let mut q = DVector::zeros(n);
    for _ in 0..30 {
        let r = DVector::from_vec(elastic_forces(model, q.as_slice(), theta)) - &f;
        q -= lu.solve(&r).unwrap();
    }
    q
}

/// The closed-form second-order twist φ(x) (module doc), by 3-point Gauss on
/// [0, x] (exact: the integrand is a cubic).
fn closed_form_twist(s: &Section, theta: f64, p: f64, x: f64) -> (f64, f64) {
    let (sn, cs) = theta.sin_cos();
    let a = p * sn * cs * (1.0 / s.ei_lag - 1.0 / s.ei_flap) / 6.0;
    let b = p * (sn * sn / s.ei_lag + cs * cs / s.ei_flap) / 6.0;
    let v = |r: f64| a * r * r * (3.0 - r);
    let dv = |r: f64| a * (6.0 * r - 3.0 * r * r);
    let d2v = |r: f64| a * (6.0 - 6.0 * r);
    let dw = |r: f64| b * (6.0 * r - 3.0 * r * r);
    let torque = |r: f64| p * ((v(1.0) - v(r)) - dv(r) * (1.0 - r));
    let g = [
        (-(0.6f64).sqrt(), 5.0 / 9.0),
        (0.0, 8.0 / 9.0),
        ((0.6f64).sqrt(), 5.0 / 9.0),
    ];
    let (mut from_torque, mut from_kinematics) = (0.0, 0.0);
    for (xi, wt) in g {
        let r = 0.5 * x * (1.0 + xi);
        from_torque += 0.5 * x * wt * torque(r) / s.gj;
        from_kinematics -= 0.5 * x * wt * d2v(r) * dw(r);
    }
    (from_torque, from_kinematics)
}

/// Second-order twist of the pitched, tip-loaded cantilever against statics.
/// Measured: the relative error at the nodes is ≤ 2.3e-9 (the O(P²) relative
/// remainder of the moderate-deflection theory at P = 1e-6), while the two parts
/// of the closed form (torque and the v''w' kinematic term) are each tens of
/// percent of the total, and at θ = 0 the twist vanishes (v = 0).
#[test]
fn pitched_cantilever_twists_as_the_tip_force_torque_about_the_deformed_axis() {
    let s = section();
    let elements = 6;
    let model = model(s, elements);
    let p = 1e-6;
    for theta_deg in [10.0, 30.0, 60.0] {
        let theta = f64::to_radians(theta_deg);
        let q = tip_loaded(&model, theta, p);
        let mut worst: f64 = 0.0;
        for i in 1..=elements {
            let x = i as f64 / elements as f64;
            let got: f64 = (0..model.n_modes())
                .map(|k| q[k] * model.basis.shape(k, x).phi)
                .sum();
            let (t, k) = closed_form_twist(&s, theta, p, x);
            let exact = t + k;
            worst = worst.max((got - exact).abs() / exact.abs());
            if i == elements {
                eprintln!(
                    "θ = {theta_deg}°: φ(1) = {got:.12e}, statics {exact:.12e} \
                     (torque {t:.3e}, −∫v''w' {k:.3e})"
                );
                // The check can tell a wrong sign of either part.
                assert!(t.abs() > 0.1 * exact.abs() && k.abs() > 0.1 * exact.abs());
                assert!((t - k).abs() > 0.1 * exact.abs());
            }
        }
        eprintln!("  worst relative error at the nodes {worst:.2e}");
        assert!(worst < 1e-7, "θ = {theta_deg}°: {worst:.2e}");
    }
    let q = tip_loaded(&model, 0.0, p);
    let tw: f64 = (0..model.n_modes())
        .map(|k| q[k] * model.basis.shape(k, 1.0).phi)
        .sum();
    assert!(tw.abs() < 1e-20, "{tw:e}");
}

/// The tangent stiffness at a deformed, pitched, twisted state is symmetric (it
/// is the Hessian of one energy), and its deformed-state part is there: it
/// differs from the q = 0 pitched stiffness by O(|q|).
#[test]
fn tangent_stiffness_at_a_deformed_pitched_state_is_symmetric() {
    let s = Section {
        gj: 0.0007,
        ei_lag: 0.15,
        ..section()
    };
    let model = model(s, 4);
    let n = model.n_modes();
    let q: Vec<f64> = (0..n)
        .map(|k| 0.05 * (0.7 + 0.37 * k as f64).sin())
        .collect();
    let theta = 0.16;
    let j = tangent(&model, &q, theta, 1e-6);
    let asym = (&j - j.transpose()).amax() / j.amax();
    let k0 = strain_stiffness(&model, theta) + model.spring_stiffness();
    let deformed = (&j - &k0).amax() / j.amax();
    eprintln!("asymmetry {asym:.2e}, deformed-state part {deformed:.2e}");
    assert!(asym < 1e-8, "{asym:.2e}");
    assert!(deformed > 1e-3, "{deformed:.2e}");
    // The analytic tangent the linearizations use is this Hessian.
    let analytic = elastic_tangent(&model, &q, theta);
    let diff = (&analytic - &j).amax() / j.amax();
    eprintln!("analytic tangent vs differences {diff:.2e}");
    assert!(diff < 1e-8, "{diff:.2e}");
}

/// A section with EI_y = EI_z has no principal axes: the elastic forces of any
/// deformed, twisted state do not depend on the pitch (the bending energy is
/// ½EI(v''² + w''²) whatever θ + φ), and the bending–torsion moment vanishes.
#[test]
fn isotropic_section_forces_do_not_depend_on_the_pitch() {
    let s = Section {
        ei_lag: 0.01,
        ..section()
    };
    let model = model(s, 4);
    let n = model.n_modes();
    let q: Vec<f64> = (0..n)
        .map(|k| 0.05 * (0.7 + 0.37 * k as f64).sin())
        .collect();
    let f0 = DVector::from_vec(elastic_forces(&model, &q, 0.0));
    for theta in [0.1, 0.5, 1.2] {
        let f = DVector::from_vec(elastic_forces(&model, &q, theta));
        let d = (&f - &f0).amax() / f0.amax();
        assert!(d < 1e-13, "θ = {theta}: {d:.2e}");
    }
    // The pitched stiffness at q = 0 is the unpitched one.
    let k = strain_stiffness(&model, 0.7) - strain_stiffness(&model, 0.0);
    assert!(k.amax() < 1e-14 * strain_stiffness(&model, 0.0).amax());
}
