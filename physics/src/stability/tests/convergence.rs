//! Convergence of the exponents with the resolution of the analysis.

use super::common::{baseline_model, operating_point};
use crate::stability::{StabilityOptions, StabilityReport, references, stability};

fn largest_change(a: &StabilityReport, b: &StabilityReport) -> f64 {
    a.exponents
        .iter()
        .zip(&b.exponents)
        .map(|(x, y)| {
            assert_eq!((x.kind, x.ordinal), (y.kind, y.ordinal));
            (x.real_per_rev - y.real_per_rev)
                .abs()
                .max((x.imag_per_rev - y.imag_per_rev).abs())
        })
        .fold(0.0, f64::max)
}

/// Doubling both the azimuth samples of the coefficients and the integration
/// steps changes no exponent (real or imaginary part) by 1e-5 per rev or more,
/// at the default settings, for both baseline blades in fast forward flight.
#[test]
fn exponents_converge_when_the_resolution_doubles() {
    let base = StabilityOptions::default();
    let doubled = StabilityOptions {
        azimuth_samples: 2 * base.azimuth_samples,
        steps_per_rev: 2 * base.steps_per_rev,
        ..base
    };
    for (lag, mu) in [(0.73, 0.3), (0.73, 0.4), (1.43, 0.3)] {
        let model = baseline_model(lag);
        let (cond, state) = operating_point(&model, mu);
        let refs = references(&model.basis);
        let a = stability(&model, &state, &cond, &refs, 1.0, &base).unwrap();
        let b = stability(&model, &state, &cond, &refs, 1.0, &doubled).unwrap();
        let d = largest_change(&a, &b);
        eprintln!("lag {lag} μ {mu}: largest change {d:.2e}");
        assert!(d < 1e-5, "lag {lag}, μ {mu}: exponents change by {d:.2e}");
    }
}
