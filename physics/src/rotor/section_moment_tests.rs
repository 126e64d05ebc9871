//! The section pitching moment c_m,ac against its closed form: on the undeformed
//! blade in hover at zero pitch and inflow, the air at station r moves at U = Ωr in
//! the chord plane, so α = 0 and the only aerodynamic couple about the span is
//! ½ρc²U²c_m,ac. Its root torque is ½ρc²Ω²R³c_m,ac/3 (k_aero·c·c_m/3 in blade
//! units), and its generalized force on mode k is ∫ k_aero c r² c_m φ_k dr.

use super::residual::{Conditions, blade_hub_loads, residual};
use super::testing::rigid_blade_basis;
use super::trim_tests::baseline_model;
use super::{RotorModel, RotorParams};
use crate::blade::{BladeProperties, Section};

fn model(cm: f64) -> RotorModel {
    let base = baseline_model();
    let s = Section {
        x_i: 0.0,
        x_a: 0.0,
        ..super::consistency_tests::section()
    };
    RotorModel::new(
        rigid_blade_basis(&s, 1.12, 0.73, 3.2, 10),
        BladeProperties::uniform(s),
        RotorParams {
            section_moment: cm,
            ..base.rotor
        },
        base.gauss_per_element,
    )
}

#[test]
fn section_moment_gives_the_closed_form_root_torque_and_modal_force() {
    let cm = -0.02;
    let (m0, m1) = (model(0.0), model(cm));
    let n = m0.n_modes();
    let z = vec![0.0; n];
    let cond = Conditions::default();
    let psi = 0.7;
    let (_, t0) = blade_hub_loads(&m0, &z, &z, &z, psi, &cond);
    let (_, t1) = blade_hub_loads(&m1, &z, &z, &z, psi, &cond);
    let k = m1.rotor.aero_factor();
    let c = m1.rotor.chord();
    let expect = k * c * cm / 3.0;
    // The span axis at azimuth ψ in hub axes: (−cos ψ, sin ψ, 0)·… take the
    // projection of the change on the horizontal plane and its size.
    let d: Vec<f64> = (0..3).map(|i| t1[i] - t0[i]).collect();
    let size = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    assert!(d[2].abs() < 1e-14 * size.max(1e-30), "{d:?}");
    assert!(
        (size - expect.abs()).abs() < 1e-12 * expect.abs(),
        "{size} {expect}"
    );
    // The generalized forces: the residual changes by −∫ k c r² c_m φ_k dr.
    let r0 = residual(&m0, &z, &z, &z, psi, &cond);
    let r1 = residual(&m1, &z, &z, &z, psi, &cond);
    for kk in 0..n {
        let integral: f64 = m1
            .points()
            .iter()
            .map(|p| p.weight * k * c * p.r * p.r * cm * p.shapes[kk].phi)
            .sum();
        let got = r1[kk] - r0[kk];
        assert!(
            (got + integral).abs() < 1e-12 * (1e-6 + integral.abs()),
            "mode {kk}: {got} vs {}",
            -integral
        );
    }
}
