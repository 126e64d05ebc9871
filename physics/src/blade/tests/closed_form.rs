//! Non-rotating limits against closed form, and rotating identities.

use crate::blade::{BladeProperties, ModeKind, ModesOptions, Section, rotating_modes};

/// Uniform section with the given stiffnesses and no offsets.
pub(super) fn uniform(ei_flap: f64, ei_lag: f64, gj: f64, k_m1: f64, k_m2: f64) -> BladeProperties {
    BladeProperties::uniform(Section {
        mass: 1.0,
        ei_flap,
        ei_lag,
        gj,
        x_i: 0.0,
        x_a: 0.0,
        k_m1,
        k_m2,
    })
}

/// Frequencies (per Ω_ref) of the modes of one kind, in order.
pub(super) fn of_kind(props: &BladeProperties, opts: &ModesOptions, kind: ModeKind) -> Vec<f64> {
    let m = rotating_modes(props, opts).expect("modes");
    m.basis
        .labels
        .iter()
        .zip(&m.basis.frequency_per_rev)
        .filter(|(l, _)| l.0 == kind)
        .map(|(_, f)| *f)
        .collect()
}

fn all_modes(n_elements: usize, rotation: f64) -> ModesOptions {
    ModesOptions {
        n_elements,
        n_modes: 6 * n_elements,
        rotation,
    }
}

#[test]
fn nonrotating_cantilever_bending_matches_beta_l() {
    // Clamped-free Euler–Bernoulli beam: ω = (βL)² sqrt(EI/(m L⁴)), βL the roots of
    // cos βL cosh βL = −1. k_m1 = 0: no flap rotary inertia; small k_m2 only gives
    // the twist an inertia (it is uncoupled at x_I = 0).
    let beta = [
        1.875_104_068_711_961,
        4.694_091_132_974_175,
        7.854_757_438_237_613,
    ];
    let ei = 2.5;
    let props = uniform(ei, 1.0, 1.0, 0.0, 0.05);
    let f = of_kind(&props, &all_modes(20, 0.0), ModeKind::Flap);
    for (k, b) in beta.iter().enumerate() {
        let exact = b * b * ei.sqrt();
        let rel = (f[k] - exact).abs() / exact;
        assert!(
            rel < 1e-4,
            "flap mode {}: {} vs {exact} (rel {rel:e})",
            k + 1,
            f[k]
        );
    }
}

#[test]
fn nonrotating_uniform_torsion_matches_closed_form() {
    // Clamped-free shaft: ω_k = (2k − 1) π/2 · sqrt(GJ/(m k_m² L²)).
    let (gj, k1, k2) = (0.02, 0.01, 0.04);
    let props = uniform(1.0, 1.0, gj, k1, k2);
    let f = of_kind(&props, &all_modes(20, 0.0), ModeKind::Torsion);
    let inertia = k1 * k1 + k2 * k2;
    for k in 1..=3 {
        let exact = (2 * k - 1) as f64 * std::f64::consts::FRAC_PI_2 * (gj / inertia).sqrt();
        let rel = (f[k - 1] - exact).abs() / exact;
        assert!(
            rel < 1e-4,
            "torsion mode {k}: {} vs {exact} (rel {rel:e})",
            f[k - 1]
        );
    }
}

#[test]
fn rotating_uniform_torsion_adds_the_propeller_moment() {
    // Uniform blade, x_I = 0: the propeller moment m(k_m2² − k_m1²)Ω² φ is a
    // uniform spring on the same inertia m k_m², so each torsion eigenvalue rises
    // by exactly (k_m2² − k_m1²)/(k_m1² + k_m2²) (per rev²).
    let (gj, k1, k2) = (0.002, 0.003, 0.014);
    let props = uniform(1.0, 1.0, gj, k1, k2);
    let still = of_kind(&props, &all_modes(10, 0.0), ModeKind::Torsion);
    let spin = of_kind(&props, &all_modes(10, 1.0), ModeKind::Torsion);
    let shift = (k2 * k2 - k1 * k1) / (k1 * k1 + k2 * k2);
    for k in 0..3 {
        let expected = (still[k] * still[k] + shift).sqrt();
        assert!(
            (spin[k] - expected).abs() < 1e-10 * expected,
            "torsion {k}: {} vs {expected}",
            spin[k]
        );
    }
}

#[test]
fn lag_equals_flap_minus_one_per_rev_squared_for_equal_stiffness() {
    // Uniform blade, EI_lag = EI_flap, x_I = 0, no rotary inertia. Flap:
    //   EI w'''' − (T w')' + m ẅ = 0,
    // lag (the in-plane displacement also feels the centrifugal pull toward the
    // rotation axis, −∂/∂v of −½Ω² m (x² + v²)):
    //   EI v'''' − (T v')' − m Ω² v + m v̈ = 0.
    // Same operator and boundary conditions, shifted by −mΩ²: every eigenfunction
    // is shared and ω_lag² = ω_flap² − Ω². The discrete model keeps the identity
    // exactly (same Hermite mass matrix), so it holds to round-off per mode pair,
    // except for the lag rotary inertia m k_m2² v̇'², kept tiny here (k_m2 = 1e-4
    // shifts ω² by O(k_m2² (βL)²) ≈ 1e-7 relative).
    let ei = 0.02;
    let props = uniform(ei, ei, 1e-8, 0.0, 1e-4);
    let opts = all_modes(10, 1.0);
    let flap = of_kind(&props, &opts, ModeKind::Flap);
    let lag = of_kind(&props, &opts, ModeKind::Lag);
    for k in 0..4 {
        let expected = (flap[k] * flap[k] - 1.0).sqrt();
        let rel = (lag[k] - expected).abs() / expected;
        assert!(
            rel < 2e-6,
            "pair {k}: lag {} vs sqrt(flap² − 1) = {expected}",
            lag[k]
        );
    }
    // And the identity is not trivially satisfied by equal frequencies.
    assert!(flap[0] - lag[0] > 0.1);
}
