//! The elastic forces of the pitched, deformed blade against what they did not
//! produce: the finite-element modal stiffness, the closed-form frequencies of a
//! uniform cantilever, the static tip deflection by superposition in principal
//! axes, and the Hodges–Dowell bending–torsion term.

use nalgebra::{DMatrix, DVector};

use super::consistency_tests::vacuum;
use super::elastic::{
    Curvatures, add_strain_forces, deformation_at, elastic_forces, strain_energy, strain_stiffness,
};
use super::residual::{Conditions, Controls, LinearizeOptions, linearize};
use super::{RotorModel, RotorParams};
use crate::blade::basis::ModeShape;
use crate::blade::{BladeProperties, ModalBasis, ModeKind, ModesOptions, Section, rotating_modes};
use crate::fixtures::{SOFT_LAG, tuned_baseline_blade};

/// A deterministic, sign-mixed state of length n and scale a.
fn state(n: usize, a: f64) -> Vec<f64> {
    (0..n).map(|k| a * (0.7 + 0.37 * k as f64).sin()).collect()
}

fn fe_soft_inplane(x_i: f64) -> RotorModel {
    let chord = RotorParams::baseline().chord();
    let opts = ModesOptions::default();
    let mut props = tuned_baseline_blade(chord, SOFT_LAG, &opts);
    for s in &mut props.sections {
        s.x_i = x_i;
    }
    let modes = rotating_modes(&props, &opts).unwrap();
    RotorModel::new(modes.basis, props, vacuum(), 4)
}

/// (a) At θ = 0 the strain energy at the residual's Gauss points reproduces the
/// finite-element modal stiffness Φᵀ K_el Φ (the spring remainder is round-off),
/// and for infinitesimal q the elastic forces are elastic_stiffness · q to 1e-10;
/// at finite q they are not (the nonlinear terms are there, growing like |q|).
#[test]
fn elastic_forces_at_zero_pitch_reproduce_the_modal_stiffness() {
    for x_i in [0.0, 0.0055] {
        let model = fe_soft_inplane(x_i);
        let n = model.n_modes();
        let kel = model.elastic_stiffness();
        let k0 = strain_stiffness(&model, 0.0);
        let spring = (&k0 - kel).amax() / kel.amax();
        eprintln!("x_I = {x_i}: |U'' − Φᵀ K_el Φ| / |K_el| = {spring:.2e}");
        assert!(spring < 1e-10, "{spring:.2e}");
        let mut rel = Vec::new();
        for a in [1e-12, 1e-4] {
            let q = state(n, a);
            let lin = kel * DVector::from_column_slice(&q);
            let got = DVector::from_vec(elastic_forces(&model, &q, 0.0));
            rel.push((got - &lin).amax() / lin.amax());
        }
        eprintln!("relative difference from K_el q at |q| = 1e-12, 1e-4: {rel:?}");
        assert!(rel[0] < 1e-10, "{rel:?}");
        // Quadratic terms: the relative difference grows ∝ |q| (1e8 from 1e-12 to 1e-4).
        assert!(rel[1] > 1e6 * rel[0].max(1e-16) && rel[1] < 1e-2, "{rel:?}");
    }
}

/// Uniform cantilever, non-rotating: β_j L for the clamped–free Euler–Bernoulli
/// beam (Blevins, Formulas for Natural Frequency and Mode Shape, Table 8-1).
const BETA_L: [f64; 3] = [
    1.875_104_068_711_961,
    4.694_091_132_974_175,
    7.854_757_438_237_613,
];

fn pitched_cantilever_section() -> Section {
    Section {
        mass: 1.0,
        ei_flap: 0.01,
        ei_lag: 0.03,
        gj: 0.002,
        x_i: 0.0,
        x_a: 0.0,
        // Isotropic and negligible rotary inertia (shifts ω by ~(βk)² = 6e-9).
        k_m1: 1e-5,
        k_m2: 1e-5,
    }
}

/// Natural frequencies of the elastic part of the residual's Jacobian at pitch θ:
/// K = ∂R/∂q of the blade minus ∂R/∂q of the same basis with no stiffness at all
/// (which removes every rotating-frame inertia term: the inertial stiffness does
/// not depend on EI), M = ∂R/∂q̈. Vacuum, q = 0. Also returns the eigenvectors.
fn pitched_frequencies(model: &RotorModel, theta: f64) -> (Vec<f64>, DMatrix<f64>) {
    let n = model.n_modes();
    let mut bare_basis = model.basis.clone();
    bare_basis.elastic_stiffness = DMatrix::zeros(n, n);
    let mut bare_blade = model.blade.clone();
    for s in &mut bare_blade.sections {
        s.ei_flap = 0.0;
        s.ei_lag = 0.0;
        s.gj = 0.0;
    }
    let bare = RotorModel::new(bare_basis, bare_blade, model.rotor, 4);
    let cond = Conditions {
        controls: Controls {
            theta_0: theta,
            ..Controls::default()
        },
        ..Conditions::default()
    };
    let z = vec![0.0; n];
    let opts = LinearizeOptions {
        step: 1e-5,
        ..LinearizeOptions::default()
    };
    let lin = linearize(model, &z, &z, &z, 0.7, &cond, &opts);
    let lin0 = linearize(&bare, &z, &z, &z, 0.7, &cond, &opts);
    let k = lin.stiffness() - lin0.stiffness();
    let m = lin.mass();
    let (m, k) = ((&m + m.transpose()) * 0.5, (&k + k.transpose()) * 0.5);
    let l = m.cholesky().expect("mass positive definite").l();
    let li = l.try_inverse().unwrap();
    let eig = (&li * k * li.transpose()).symmetric_eigen();
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let w = idx.iter().map(|&i| eig.eigenvalues[i].sqrt()).collect();
    let vecs = DMatrix::from_columns(
        &idx.iter()
            .map(|&i| li.transpose() * eig.eigenvectors.column(i))
            .collect::<Vec<_>>(),
    );
    (w, vecs)
}

/// (b) A uniform cantilever whose principal axes are turned by θ has the same
/// frequencies as the unpitched one, β_j² sqrt(EI_y/m) and β_j² sqrt(EI_z/m)
/// (two uncoupled bending families in the principal axes), while its modes turn
/// with the axes: the flapwise mode moves along e_ζ = (0, −sin θ, cos θ), so its
/// lag/flap coordinates are −tan θ. Basis: three flap and three lag non-rotating
/// FE modes of the unpitched beam (60 elements), coupled by the pitch through the
/// residual's strain energy. Measured: 5e-10 (modes 1–2), 2.4e-8, 2e-7 (mode
/// 3 of each family: FE discretization) from the closed form at every θ. Without the pitched stiffness the frequencies would
/// move by tens of percent (flap 1 by +26 % at 30°, EI_lag = 3 EI_flap).
#[test]
fn pitched_cantilever_keeps_its_frequencies_and_turns_its_modes() {
    let s = pitched_cantilever_section();
    let props = BladeProperties::uniform(s);
    let opts = ModesOptions {
        n_elements: 60,
        n_modes: 6,
        rotation: 0.0,
    };
    let modes = rotating_modes(&props, &opts).unwrap();
    let b = &modes.basis;
    let mut exact: Vec<(f64, ModeKind)> = BETA_L
        .iter()
        .flat_map(|bl| {
            [
                (bl * bl * (s.ei_flap / s.mass).sqrt(), ModeKind::Flap),
                (bl * bl * (s.ei_lag / s.mass).sqrt(), ModeKind::Lag),
            ]
        })
        .collect();
    exact.sort_by(|a, b| a.0.total_cmp(&b.0));
    for ((_, kind), (label, _)) in exact.iter().zip(&b.labels) {
        assert_eq!(kind, label);
    }
    let model = RotorModel::new(b.clone(), props, vacuum(), 4);
    let flap1 = b
        .labels
        .iter()
        .position(|l| *l == (ModeKind::Flap, 1))
        .unwrap();
    let lag1 = b
        .labels
        .iter()
        .position(|l| *l == (ModeKind::Lag, 1))
        .unwrap();
    // The FE eigensolver's own ω is only good to ~1e-8 on the lowest modes of a
    // 60-element mesh (absolute accuracy ε·λ_max); the Ritz re-solve is better, so
    // the identity is checked against the residual's own θ = 0 frequencies.
    let mut unpitched: Option<Vec<f64>> = None;
    for theta_deg in [0.0, 10.0, 30.0] {
        let theta = f64::to_radians(theta_deg);
        let (w, x) = pitched_frequencies(&model, theta);
        let err: Vec<f64> = w
            .iter()
            .zip(&exact)
            .map(|(g, e)| (g - e.0).abs() / e.0)
            .collect();
        let unpitched = unpitched.get_or_insert_with(|| w.clone());
        let shift: Vec<f64> = w
            .iter()
            .zip(unpitched.iter())
            .map(|(g, e)| (g - e).abs() / e)
            .collect();
        eprintln!("θ = {theta_deg}°: ω {w:.9?}\n  vs closed form {err:?}\n  vs θ = 0 {shift:?}");
        for (e, f) in err.iter().zip(&shift) {
            assert!(
                *e < 1e-6 && *f < 1e-9,
                "θ = {theta_deg}°: {err:?} {shift:?}"
            );
        }
        // Lowest mode: flapwise principal direction.
        let ratio = x[(lag1, 0)] / x[(flap1, 0)];
        eprintln!(
            "  lowest mode lag/flap = {ratio:.9} (−tan θ = {:.9})",
            -theta.tan()
        );
        assert!((ratio + theta.tan()).abs() < 1e-6, "{ratio}");
    }
    // The linear stiffness without the pitch coupling would not keep them.
    let k = strain_stiffness(&model, 0.0);
    let w_unc = (k[(flap1, flap1)] * 0.75 + k[(flap1, flap1)] * 3.0 * 0.25).sqrt();
    assert!(w_unc / b.frequency_per_rev[flap1] > 1.2);
}

/// A clamped uniform blade basis of polynomial shapes: v = r², r³ and w = r², r³
/// (exact in the Hermite elements: the tip-loaded cantilever's deflection is in
/// their span), and optionally the twist φ = r. The modal elastic stiffness is the
/// closed form ∫EI (rᵖ)''(rᵍ)'' dr = EI p(p−1)q(q−1)/(p + q − 3), ∫GJ·1 dr.
fn polynomial_bending_basis(s: &Section, with_twist: bool) -> ModalBasis {
    let elements = 4;
    let nodes: Vec<f64> = (0..=elements).map(|i| i as f64 / elements as f64).collect();
    let ne = nodes.len();
    let zero = vec![0.0; ne];
    let pw = |p: i32| nodes.iter().map(|r| r.powi(p)).collect::<Vec<_>>();
    let dpw = |p: i32| {
        nodes
            .iter()
            .map(|r| p as f64 * r.powi(p - 1))
            .collect::<Vec<_>>()
    };
    let mut shapes = Vec::new();
    let mut kinds = Vec::new();
    for (lag, p) in [(true, 2), (true, 3), (false, 2), (false, 3)] {
        shapes.push(ModeShape {
            v: if lag { pw(p) } else { zero.clone() },
            dv: if lag { dpw(p) } else { zero.clone() },
            w: if lag { zero.clone() } else { pw(p) },
            dw: if lag { zero.clone() } else { dpw(p) },
            phi: zero.clone(),
            phi_mid: vec![0.0; ne - 1],
        });
        kinds.push((if lag { ModeKind::Lag } else { ModeKind::Flap }, p));
    }
    if with_twist {
        shapes.push(ModeShape {
            v: zero.clone(),
            dv: zero.clone(),
            w: zero.clone(),
            dw: zero.clone(),
            phi: nodes.clone(),
            phi_mid: nodes.windows(2).map(|x| 0.5 * (x[0] + x[1])).collect(),
        });
        kinds.push((ModeKind::Torsion, 1));
    }
    let n = shapes.len();
    let k = DMatrix::from_fn(n, n, |a, b| {
        let (ka, pa) = kinds[a];
        let (kb, pb) = kinds[b];
        if ka != kb {
            return 0.0;
        }
        if ka == ModeKind::Torsion {
            return s.gj;
        }
        let ei = if ka == ModeKind::Lag {
            s.ei_lag
        } else {
            s.ei_flap
        };
        let (p, q) = (pa as f64, pb as f64);
        ei * p * (p - 1.0) * q * (q - 1.0) / (p + q - 3.0)
    });
    ModalBasis {
        nodes,
        frequency_per_rev: Vec::new(),
        labels: kinds.iter().map(|k| (k.0, k.1 as u32)).collect(),
        shapes,
        elastic_stiffness: k,
    }
}

/// (c) Static tip deflection of a pitched uniform cantilever under a vertical tip
/// load P (blade z axis), by superposition in the principal axes: P cos θ along
/// e_ζ bends flapwise (EI_y), P sin θ along e_η chordwise (EI_z), so
/// w_tip = PL³/3 (cos²θ/EI_y + sin²θ/EI_z), v_tip = PL³/3 sin θ cos θ (1/EI_z − 1/EI_y).
/// Solved by Newton on the nonlinear elastic forces Q_el(q) = P·w_k(1), P small
/// enough that the moderate-deflection terms are below 1e-9.
#[test]
fn pitched_cantilever_tip_deflection_by_superposition() {
    let s = pitched_cantilever_section();
    let basis = polynomial_bending_basis(&s, false);
    let model = RotorModel::new(basis, BladeProperties::uniform(s), vacuum(), 4);
    let n = model.n_modes();
    assert!(model.spring_stiffness().amax() < 1e-12 * model.elastic_stiffness().amax());
    let p = 1e-7;
    for theta_deg in [0.0, 10.0, 30.0, 60.0] {
        let theta = f64::to_radians(theta_deg);
        let tip: Vec<_> = (0..n).map(|k| model.basis.shape(k, 1.0)).collect();
        let f = DVector::from_iterator(n, tip.iter().map(|t| p * t.w));
        let jac = strain_stiffness(&model, theta) + model.spring_stiffness();
        let lu = jac.lu();
        let mut q = DVector::zeros(n);
        for _ in 0..4 {
            let r = DVector::from_vec(elastic_forces(&model, q.as_slice(), theta)) - &f;
            q -= lu.solve(&r).unwrap();
        }
        let r = DVector::from_vec(elastic_forces(&model, q.as_slice(), theta)) - &f;
        assert!(r.amax() < 1e-14 * f.amax().max(1e-30) + 1e-20, "{r}");
        let w: f64 = (0..n).map(|k| q[k] * tip[k].w).sum();
        let v: f64 = (0..n).map(|k| q[k] * tip[k].v).sum();
        let (sn, cs) = theta.sin_cos();
        let w_exact = p / 3.0 * (cs * cs / s.ei_flap + sn * sn / s.ei_lag);
        let v_exact = p / 3.0 * sn * cs * (1.0 / s.ei_lag - 1.0 / s.ei_flap);
        eprintln!("θ = {theta_deg}°: w {w:.9e} ({w_exact:.9e}), v {v:.9e} ({v_exact:.9e})");
        assert!((w - w_exact).abs() < 1e-9 * w_exact, "w {w} vs {w_exact}");
        assert!((v - v_exact).abs() < 1e-9 * w_exact, "v {v} vs {v_exact}");
    }
}

/// The generalized forces are the gradient of the strain energy (against central
/// differences of U, step 1e-6 on a deflection of 0.05), and the twist equation
/// carries the Hodges–Dowell bending–torsion moment (TN D-7818, torsion equation):
/// ∂U/∂φ = (EI_z − EI_y)[(w''² − v''²) sin θ cos θ + v''w''(cos²θ − sin²θ)] + …,
/// checked at φ = 0 on the polynomial basis with the expanded formula.
#[test]
fn elastic_forces_are_the_energy_gradient_with_the_hodges_dowell_torsion_term() {
    let s = Section {
        gj: 0.004,
        ..pitched_cantilever_section()
    };
    let model = RotorModel::new(
        polynomial_bending_basis(&s, true),
        BladeProperties::uniform(s),
        vacuum(),
        4,
    );
    let n = model.n_modes();
    let theta = 0.16;
    let mut q = state(n, 0.05);
    let f = elastic_forces(&model, &q, theta);
    let h = 1e-6;
    for k in 0..n {
        let mut qp = q.clone();
        qp[k] += h;
        let mut qm = q.clone();
        qm[k] -= h;
        let fd =
            (strain_energy(&model, &qp, theta) - strain_energy(&model, &qm, theta)) / (2.0 * h);
        assert!(
            (f[k] - fd).abs() < 1e-8 * f[k].abs().max(1e-3),
            "k = {k}: {} vs {fd}",
            f[k]
        );
    }
    // Twist generalized force at zero twist, in H–D's expanded form.
    let tw = n - 1;
    q[tw] = 0.0;
    let mut got = vec![0.0; n];
    add_strain_forces(&model, &q, theta, &mut got);
    let (sn, cs) = theta.sin_cos();
    let expected: f64 = model
        .points()
        .iter()
        .map(|p| {
            let d = deformation_at(&q, &p.shapes);
            let sk = &p.shapes[tw];
            let bend = (s.ei_lag - s.ei_flap)
                * ((d.d2w * d.d2w - d.d2v * d.d2v) * sn * cs + d.d2v * d.d2w * (cs * cs - sn * sn));
            p.weight * (sk.phi * bend + s.gj * d.d2v * d.dw * sk.dphi)
        })
        .sum();
    eprintln!("twist force {:.12e} vs H–D {expected:.12e}", got[tw]);
    assert!(
        (got[tw] - expected).abs() < 1e-12 * expected.abs(),
        "{}",
        got[tw]
    );
    assert!(expected.abs() > 1e-6);
    let _ = Curvatures::default();
}

/// Global FE vector of a mode from its nodal shape (the inverse of the blade
/// module's `mode_shape`).
fn global_vector(shape: &ModeShape, n_dofs: usize) -> DVector<f64> {
    use crate::blade::assembly::{NodeDof, mid_dof, node_dof};
    let mut x = DVector::zeros(n_dofs);
    for node in 1..shape.v.len() {
        for (d, vals) in [
            (NodeDof::V, &shape.v),
            (NodeDof::DV, &shape.dv),
            (NodeDof::W, &shape.w),
            (NodeDof::DW, &shape.dw),
            (NodeDof::Phi, &shape.phi),
        ] {
            x[node_dof(node, d).unwrap()] = vals[node];
        }
    }
    for (e, p) in shape.phi_mid.iter().enumerate() {
        x[mid_dof(e)] = *p;
    }
    x
}

/// The residual's Jacobian at pitch θ against the pitched finite-element model
/// (`BeamModel::assemble_pitched`) projected on the same modes: elastic
/// stiffness (∂R/∂q less its stiffness-free part) Φᵀ(K_flap + K_lag + K_GJ)(θ)Φ
/// and mass ∂R/∂q̈ = Φᵀ M(θ) Φ (turned rotary inertia and x_I coupling, which the
/// residual gets from its exact section kinematics). Soft in-plane FE basis with
/// x_I = 0.1c, k_m1 ≠ 0. Step 1e-7: the torsion coordinate of a mass-normalized
/// mode is ~70 rad per unit q, so the trigonometry of θ + φ leaves a central-
/// difference error (70h)² (5e-7 at h = 1e-5).
#[test]
fn residual_jacobian_agrees_with_the_pitched_finite_element_model() {
    let chord = RotorParams::baseline().chord();
    let mut model = fe_soft_inplane(0.1 * chord);
    let mut blade = model.blade.clone();
    for s in &mut blade.sections {
        s.k_m1 = 0.004;
    }
    model = RotorModel::new(model.basis.clone(), blade, model.rotor, 4);
    let n = model.n_modes();
    let ne = model.basis.nodes.len() - 1;
    let phi = DMatrix::from_columns(
        &model
            .basis
            .shapes
            .iter()
            .map(|s| global_vector(s, 6 * ne))
            .collect::<Vec<_>>(),
    );
    let mut bare_basis = model.basis.clone();
    bare_basis.elastic_stiffness = DMatrix::zeros(n, n);
    let mut bare_blade = model.blade.clone();
    for s in &mut bare_blade.sections {
        s.ei_flap = 0.0;
        s.ei_lag = 0.0;
        s.gj = 0.0;
    }
    let bare = RotorModel::new(bare_basis, bare_blade, model.rotor, 4);
    let z = vec![0.0; n];
    let opts = LinearizeOptions {
        step: 1e-7,
        ..LinearizeOptions::default()
    };
    for theta_deg in [10.0_f64, 30.0] {
        let theta = theta_deg.to_radians();
        let fe = crate::blade::BeamModel::assemble_pitched(&model.blade, ne, theta).unwrap();
        let k_fe = phi.transpose() * fe.elastic_stiffness() * &phi;
        let m_fe = phi.transpose() * &fe.mass * &phi;
        let cond = Conditions {
            controls: Controls {
                theta_0: theta,
                ..Controls::default()
            },
            ..Conditions::default()
        };
        let lin = linearize(&model, &z, &z, &z, 0.4, &cond, &opts);
        let lin0 = linearize(&bare, &z, &z, &z, 0.4, &cond, &opts);
        let k_res = lin.stiffness() - lin0.stiffness();
        let dk = (&k_res - &k_fe).amax() / k_fe.amax();
        let dm = (lin.mass() - &m_fe).amax() / m_fe.amax();
        let coupling = (&k_fe - model.elastic_stiffness()).amax() / k_fe.amax();
        eprintln!(
            "θ = {theta_deg}°: stiffness {dk:.2e}, mass {dm:.2e} (pitch changes K by {coupling:.2})"
        );
        assert!(dk < 1e-9 && dm < 1e-9, "{dk:.2e} {dm:.2e}");
        // Not a trivial agreement: the pitch moves K by 5 % (10°) of its largest
        // entry (the torsion mode's), 10⁷ times the tolerance.
        assert!(coupling > 0.01);
    }
}
