//! Convergence rate of the frequencies with the number of elements.
//!
//! Cubic Hermite elements for the fourth-order bending operator and quadratic
//! Lagrange elements for the second-order torsion operator both have eigenvalue
//! errors O(h^{2(p+1−m)}) = O(h⁴) (p the polynomial degree, m the order of the
//! energy); the frequency error falls at the same rate.

use super::closed_form::{of_kind, uniform};
use crate::blade::{ModeKind, ModesOptions};

fn opts(n_elements: usize) -> ModesOptions {
    ModesOptions {
        n_elements,
        n_modes: 6 * n_elements,
        rotation: 0.0,
    }
}

/// Observed orders log2(e_h / e_{h/2}) over the meshes 4, 8, 16 elements.
fn rates(kind: ModeKind, mode: usize, exact: f64) -> Vec<f64> {
    let props = uniform(1.0, 1.0, 1.0, 0.0, 0.1);
    let err: Vec<f64> = [4, 8, 16]
        .iter()
        .map(|&n| {
            let f = of_kind(&props, &opts(n), kind)[mode];
            assert!(f >= exact, "Rayleigh–Ritz bounds from above: {f} < {exact}");
            (f - exact) / exact
        })
        .collect();
    err.windows(2).map(|e| (e[0] / e[1]).log2()).collect()
}

#[test]
fn bending_frequency_error_falls_as_h_to_the_fourth() {
    let beta: f64 = 4.694_091_132_974_175;
    let r = rates(ModeKind::Flap, 1, beta * beta);
    for rate in &r {
        assert!(
            (rate - 4.0).abs() < 0.3,
            "second flap mode: observed orders {r:?}"
        );
    }
}

#[test]
fn torsion_frequency_error_falls_as_h_to_the_fourth() {
    // GJ = 1, I = m k_m2² = 0.01: ω₂ = 3π/2 · 10.
    let exact = 1.5 * std::f64::consts::PI * 10.0;
    let r = rates(ModeKind::Torsion, 1, exact);
    for rate in &r {
        assert!(
            (rate - 4.0).abs() < 0.3,
            "second torsion mode: observed orders {r:?}"
        );
    }
}

#[test]
fn default_mesh_accuracy() {
    // Justifies DEFAULT_ELEMENTS = 10 for the six-mode basis (flap 1–3, lag 1–2,
    // torsion 1 for the paper's blades): first flap and first torsion within 1e-5,
    // second flap within 1e-4, third flap within 3e-4 (≈ 0.002/rev at 7.5/rev).
    let props = uniform(1.0, 1.0, 1.0, 0.0, 0.1);
    let o = opts(crate::blade::DEFAULT_ELEMENTS);
    let flap = of_kind(&props, &o, ModeKind::Flap);
    let tors = of_kind(&props, &o, ModeKind::Torsion);
    let beta = [
        1.875_104_068_711_961,
        4.694_091_132_974_175,
        7.854_757_438_237_613,
    ];
    let err: Vec<f64> = (0..3)
        .map(|k| flap[k] / (beta[k] * beta[k]) - 1.0)
        .chain([tors[0] / (std::f64::consts::FRAC_PI_2 * 10.0) - 1.0])
        .collect();
    let bound = [1e-5, 1e-4, 3e-4, 1e-5];
    for (e, b) in err.iter().zip(bound) {
        assert!(e.abs() < b, "relative errors (flap 1-3, torsion 1) {err:?}");
    }
}
