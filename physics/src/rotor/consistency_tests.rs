//! Consistency of the implicit residual with the structural model it is built on.

use nalgebra::DMatrix;

use super::residual::{Conditions, linearize};
use super::testing::rigid_blade_basis;
use super::{RotorModel, RotorParams};
use crate::blade::{BladeProperties, ModalBasis, Section};

pub(crate) fn section() -> Section {
    Section {
        mass: 1.0,
        ei_flap: 0.0,
        ei_lag: 0.0,
        gj: 0.0,
        x_i: 0.0,
        x_a: 0.0,
        k_m1: 0.004,
        k_m2: 0.25 * 0.055,
    }
}

fn opts(step: f64, central: bool) -> super::LinearizeOptions {
    super::LinearizeOptions {
        step,
        central,
        ..Default::default()
    }
}

pub(crate) fn vacuum() -> RotorParams {
    RotorParams {
        lock_number: 0.0,
        ..RotorParams::baseline()
    }
}

/// Natural frequencies (per rev) of M q̈ + K q = 0 with M, K from the residual's
/// Jacobian in vacuum, at rest, q = 0.
pub(crate) fn residual_frequencies(model: &RotorModel, psi: f64) -> Vec<f64> {
    let n = model.n_modes();
    let z = vec![0.0; n];
    let lin = linearize(
        model,
        &z,
        &z,
        &z,
        psi,
        &Conditions::default(),
        &opts(1e-5, true),
    );
    let m = lin.mass();
    let k = lin.stiffness();
    let m = (&m + m.transpose()) * 0.5;
    let k = (&k + k.transpose()) * 0.5;
    let l = m.cholesky().expect("mass matrix positive definite").l();
    let li = l.clone().try_inverse().unwrap();
    let a: DMatrix<f64> = &li * k * li.transpose();
    let mut w: Vec<f64> = a
        .symmetric_eigen()
        .eigenvalues
        .iter()
        .map(|x| x.sqrt())
        .collect();
    w.sort_by(f64::total_cmp);
    w
}

fn check(basis: ModalBasis, blade: BladeProperties) {
    let expected = basis.frequency_per_rev.clone();
    let model = RotorModel::new(basis, blade, vacuum(), 3);
    for psi in [0.0, 1.3] {
        let got = residual_frequencies(&model, psi);
        for (g, e) in got.iter().zip(&expected) {
            assert!((g - e).abs() < 1e-6, "ψ = {psi}: {got:?} vs {expected:?}");
        }
    }
}

/// In vacuum and at rest the residual's Jacobian reproduces the rotating
/// frequencies of the classical rigid blade (centrifugal flap stiffening, no lag
/// stiffening, propeller moment in torsion: all from the implicit inertia loads).
#[test]
fn vacuum_jacobian_reproduces_rigid_blade_frequencies() {
    let s = section();
    check(
        rigid_blade_basis(&s, 1.12, 0.73, 3.2, 4),
        BladeProperties::uniform(s),
    );
    check(
        rigid_blade_basis(&s, 1.0, 1.43, 4.5, 1),
        BladeProperties::uniform(s),
    );
}

/// The residual is affine in q̈ and its mass matrix is the modal mass (identity
/// for a mass-normalized basis).
#[test]
fn mass_matrix_is_identity_for_normalized_rigid_basis() {
    let s = section();
    let model = RotorModel::new(
        rigid_blade_basis(&s, 1.12, 0.73, 3.2, 2),
        BladeProperties::uniform(s),
        vacuum(),
        3,
    );
    let z = [0.0; 3];
    let lin = linearize(
        &model,
        &z,
        &z,
        &z,
        0.4,
        &Conditions::default(),
        &opts(1e-4, false),
    );
    let m = lin.mass();
    assert!((m - DMatrix::identity(3, 3)).amax() < 1e-9);
}

/// The implicit centrifugal stiffening (from the foreshortening accumulated across
/// elements) equals the classical ∫T w_j'w_k' dr with T = ∫ᵣ¹ mρ dρ = (1 − r²)/2,
/// and the mass matrix ∫m w_j w_k dr, for w_j = r^p (p = 2, 3: exact in the Hermite elements) on five elements
/// (4-point Gauss integrates the degree-7 integrand exactly).
#[test]
fn elastic_shapes_get_the_classical_centrifugal_stiffness() {
    let s = Section {
        k_m1: 0.0,
        k_m2: 0.0,
        ..section()
    };
    let basis = super::testing::polynomial_flap_basis(0.01, 2, 5);
    let kel = basis.elastic_stiffness.clone();
    let model = RotorModel::new(basis, BladeProperties::uniform(s), vacuum(), 4);
    let z = [0.0; 2];
    let lin = linearize(
        &model,
        &z,
        &z,
        &z,
        0.0,
        &Conditions::default(),
        &opts(1e-5, true),
    );
    let (m, k) = (lin.mass(), lin.stiffness() - kel);
    for a in 0..2 {
        for b in 0..2 {
            let (pa, pb) = ((a + 2) as f64, (b + 2) as f64);
            let s = pa + pb;
            let kc = 0.5 * pa * pb * (1.0 / (s - 1.0) - 1.0 / (s + 1.0));
            assert!(
                (k[(a, b)] - kc).abs() < 1e-9,
                "K[{a},{b}] = {} vs {kc}",
                k[(a, b)]
            );
            assert!((m[(a, b)] - 1.0 / (s + 1.0)).abs() < 1e-9);
        }
    }
}

/// The finite-element modes (blade branch): the baseline soft in-plane blade,
/// tuned to 1.12 / 0.73 / 3.2 per rev, with a centre-of-mass offset so that flap
/// and torsion couple. The residual's Jacobian in vacuum at rest reproduces all
/// six coupled FE frequencies (with 4 Gauss points per element, the default:
/// measured 8e-8; 3 points leave 1e-5 on the sixth mode).
#[test]
fn vacuum_jacobian_reproduces_finite_element_frequencies() {
    use crate::blade::{ModesOptions, rotating_modes};
    use crate::fixtures::{SOFT_LAG, tuned_baseline};
    let chord = RotorParams::baseline().chord();
    let opts = ModesOptions::default();
    let tuned = tuned_baseline(chord, SOFT_LAG, &opts);
    for x_i in [0.0, 0.1 * chord] {
        let mut props = tuned.properties.clone();
        for s in &mut props.sections {
            s.x_i = x_i;
        }
        let modes = rotating_modes(&props, &opts).unwrap();
        let expected = modes.basis.frequency_per_rev.clone();
        for gauss in [4, 5] {
            let model = RotorModel::new(modes.basis.clone(), props.clone(), vacuum(), gauss);
            let got = residual_frequencies(&model, 0.7);
            eprintln!("x_I = {x_i}, gauss {gauss}: {got:?} vs {expected:?}");
            for (g, e) in got.iter().zip(&expected) {
                assert!(
                    (g - e).abs() < 1e-6,
                    "x_I = {x_i}, gauss {gauss}: {got:?} vs {expected:?}"
                );
            }
        }
    }
}

/// The Coriolis coupling of flap and lag at a coning angle β₀ (rigid blade, in
/// vacuum): a flapping blade at β₀ moves radially at −rβ₀β̇, which pushes it
/// forward by 2mrβ₀β̇; a lagging blade is pushed outward by 2mrζ̇, which at height
/// rβ₀ is a flap-down moment. In mass-normalized angles the damping matrix is
/// gyroscopic: C_lag,flap = −2β₀, C_flap,lag = +2β₀ (Johnson, Helicopter Theory
/// §12.1, coupled flap-lag equations, in our signs).
#[test]
fn coning_gives_the_gyroscopic_flap_lag_coupling() {
    let s = Section {
        k_m1: 0.0,
        k_m2: 1e-6,
        ..section()
    };
    let basis = rigid_blade_basis(&s, 1.12, 0.73, 3.2, 4);
    let (lag, flap) = (0, 1);
    let beta_0 = 0.05;
    let slope = basis.shapes[flap].dw[0];
    let model = RotorModel::new(basis, BladeProperties::uniform(s), vacuum(), 3);
    let mut q = [0.0; 3];
    q[flap] = beta_0 / slope;
    let z = [0.0; 3];
    let lin = linearize(
        &model,
        &q,
        &z,
        &z,
        0.3,
        &Conditions::default(),
        &opts(1e-6, true),
    );
    let c = lin.damping();
    // With u = −½rβ² the radial velocity is exactly −rβ₀β̇, so the coupling is
    // exactly 2β₀ (the rigid rotation would give 2 sin β₀ cos β₀); measured 1e-11.
    let tol = 1e-8;
    assert!((c[(lag, flap)] + 2.0 * beta_0).abs() < tol, "{c}");
    assert!((c[(flap, lag)] - 2.0 * beta_0).abs() < tol, "{c}");
    assert!(c[(lag, lag)].abs() < 1e-9 && c[(flap, flap)].abs() < 1e-9);
}
