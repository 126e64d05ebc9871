//! Rotating uniform cantilever against the published table.
//!
//! Source: D. H. Hodges and M. J. Rutkowski, "Free-vibration analysis of rotating
//! beams by a variable-order finite-element method", AIAA Journal 19(11),
//! 1459–1466, 1981, Table 1 (uniform clamped-free Euler–Bernoulli beam, no hub
//! offset), which agrees to all printed digits with the Frobenius-series solution
//! of A. D. Wright, C. E. Smith, R. W. Thompson and S. K. Green, "Vibration modes
//! of centrifugally stiffened beams", J. Appl. Mech. 49, 197–202, 1982.
//! Both use λ = Ω sqrt(m L⁴/EI) and tabulate ω sqrt(m L⁴/EI) for the first
//! three flap modes.

use super::closed_form::{of_kind, uniform};
use crate::blade::{ModeKind, ModesOptions};

/// (λ, [ω₁, ω₂, ω₃]), nondimensional as above. The third-mode entries for
/// λ ≥ 6 are left out: the values we hold for them (66.6800, 70.2594, 79.3777)
/// could not be checked against the printed table and differ by 0.06–0.3 % from a
/// converged mesh (66.6840, 70.2930, 79.6145 with 40 elements), so they are not
/// used as a reference here.
const TABLE: [(f64, &[f64]); 7] = [
    (1.0, &[3.6816, 22.1810, 61.8418]),
    (2.0, &[4.1373, 22.6149, 62.2732]),
    (3.0, &[4.7973, 23.3203, 62.9850]),
    (4.0, &[5.5850, 24.2734, 63.9668]),
    (6.0, &[7.3604, 26.8091]),
    (8.0, &[9.2568, 29.9954]),
    (12.0, &[13.1702, 37.6031]),
];

#[test]
fn rotating_uniform_cantilever_flap_matches_hodges_rutkowski_table() {
    // In rotating-blade units (m = 1, L = R = 1, Ω_ref = 1): EI/(m0 Ω² R⁴) = 1/λ²,
    // and ω/Ω (per rev) = tabulated ω / λ. Tolerance 0.1 % (the table has five
    // significant digits; the mesh here agrees to about 2e-5).
    for (lambda, expected) in TABLE {
        let props = uniform(1.0 / (lambda * lambda), 1.0, 1.0, 0.0, 0.01);
        let opts = ModesOptions {
            n_elements: 20,
            n_modes: 120,
            rotation: 1.0,
        };
        let f = of_kind(&props, &opts, ModeKind::Flap);
        for k in 0..expected.len() {
            let got = f[k] * lambda;
            let rel = (got - expected[k]).abs() / expected[k];
            assert!(
                rel < 1e-3,
                "λ = {lambda}, mode {}: {got} vs {} (rel {rel:e})",
                k + 1,
                expected[k]
            );
        }
    }
}
