//! The report's serialized form, its text, the constraints, and bad input.

use super::common::{ROTOR_SPEED, baseline_model, trimmed};
use crate::blade::ModeKind;
use crate::rotor::AircraftParams;
use crate::stability::{
    MagnusOrder, PeriodicSystem, StabilityError, StabilityOptions, StabilityReport, references,
    stability, stability_at_trim, transition_matrix,
};

fn report_at(mu: f64) -> StabilityReport {
    let model = baseline_model(0.73);
    let (_, t) = trimmed(&model, mu, None);
    let ac = AircraftParams {
        advance_ratio: mu,
        ..AircraftParams::baseline()
    };
    stability_at_trim(&model, &ac, &t, ROTOR_SPEED, &StabilityOptions::default()).unwrap()
}

/// JSON carries `exponents[]` with the fields the CLI promises, the kinds in
/// snake case, per-second values = per-rev values × Ω, and it round-trips.
#[test]
fn report_serializes_with_the_promised_fields() {
    let r = report_at(0.3);
    let v = serde_json::to_value(&r).unwrap();
    let ex = v["exponents"].as_array().unwrap();
    assert_eq!(ex.len(), 6);
    for field in [
        "real_per_rev",
        "imag_per_rev",
        "real_per_s",
        "imag_per_s",
        "kind",
        "ordinal",
        "damping_ratio",
    ] {
        assert!(ex.iter().all(|e| !e[field].is_null()), "missing {field}");
    }
    assert_eq!(ex[0]["kind"], "lag");
    assert_eq!(ex[0]["ordinal"], 1);
    for e in &r.exponents {
        assert!((e.real_per_s - e.real_per_rev * ROTOR_SPEED).abs() < 1e-12);
        assert!((e.imag_per_s - e.imag_per_rev * ROTOR_SPEED).abs() < 1e-12);
        let modulus = e.real_per_rev.hypot(e.imag_per_rev);
        assert!((e.damping_ratio + e.real_per_rev / modulus).abs() < 1e-12);
    }
    let back: StabilityReport = serde_json::from_value(v).unwrap();
    assert_eq!(back, r);
}

/// One constraint per basis mode, ζ_k in the basis's order; every label of the
/// basis appears once, on the exponent its own mode carries; the text has a
/// line per mode.
#[test]
fn constraints_and_text_cover_every_mode_once() {
    let r = report_at(0.3);
    let g = r.constraints();
    assert_eq!(g.len(), 6);
    for (k, e) in r.exponents.iter().enumerate() {
        assert_eq!(e.mode_index, k);
        assert_eq!(g[k], e.real_per_rev);
    }
    let model = baseline_model(0.73);
    let mut labels: Vec<(ModeKind, u32)> =
        r.exponents.iter().map(|e| (e.kind, e.ordinal)).collect();
    let mut expected = model.basis.labels.clone();
    labels.sort_by_key(|l| (l.0 as u8, l.1));
    expected.sort_by_key(|l| (l.0 as u8, l.1));
    assert_eq!(labels, expected);
    // The baseline blade's modes are nearly uncoupled: each exponent is carried
    // by its own basis mode, at the frequency of the matching eigenvalue of the
    // period-averaged system Ā (the branch reference; the basis's ν and damped
    // √(ν² − ζ²) are for the unpitched blade, and with the pitched elastic
    // forces the third flap mode is at 7.556/rev for ν = 7.457, 7.548 already in
    // the hover vacuum linearization, where only the pitched structure acts).
    // Except where the frequency locks: the first flap mode locks at 1/rev
    // (two real multipliers) from μ ≈ 0.45 on this blade (`lock_in.rs`), where Ā
    // still has a complex pair whose real part is the mean of the two ζ: Floquet
    // lock-in of a heavily damped mode whose frequency is near 1/rev (Peters &
    // Hohenemser 1971 find it for rigid flapping at high μ). A locked mode must
    // have ω the integer nearest its Ā frequency and a real positive multiplier.
    for e in &r.exponents {
        let nu = model.basis.frequency_per_rev[e.mode_index];
        let reference = e.reference_frequency_per_rev;
        assert!((reference - nu).abs() < 0.15, "{e:?} vs ν = {nu}");
        // Torsion 1 (3.22/rev) and flap 2 (3.33/rev) are 0.11/rev apart and
        // coupled by the pitched principal axes and by the section's pitch-rate
        // moment, which damps torsion at ζ ≈ 0.22: torsion's share is 0.79.
        assert!(e.participation > 0.75, "{e:?}");
        if e.multiplier[1] == 0.0 {
            assert_eq!((e.kind, e.ordinal), (ModeKind::Flap, 1), "{e:?}");
            assert!(e.multiplier[0] > 0.0, "{e:?}");
            assert_eq!(e.imag_per_rev, reference.round(), "{e:?}");
            assert!((reference - 1.0).abs() < 0.1, "{e:?}");
        } else {
            assert!((e.imag_per_rev - reference).abs() < 0.05, "{e:?}");
        }
    }
    let text = r.to_text();
    for name in ["lag 1", "flap 1", "torsion 1", "flap 2", "lag 2", "flap 3"] {
        assert_eq!(text.matches(name).count(), 1, "{name} in\n{text}");
    }
    // Lag 2 is weakly unstable (see `lag2.rs`); the text flags exactly the
    // modes with ζ > 0.
    let unstable = r.exponents.iter().filter(|e| e.real_per_rev > 0.0).count();
    assert_eq!(unstable, 1, "{text}");
    assert_eq!(text.matches("UNSTABLE").count(), unstable, "{text}");
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    assert!(matches!(
        PeriodicSystem::from_samples(2, Vec::new()),
        Err(StabilityError::InvalidInput(_))
    ));
    assert!(matches!(
        PeriodicSystem::from_samples(2, vec![nalgebra::DMatrix::zeros(3, 3)]),
        Err(StabilityError::InvalidInput(_))
    ));
    let mut nan = nalgebra::DMatrix::zeros(4, 4);
    nan[(2, 0)] = f64::NAN;
    assert!(matches!(
        PeriodicSystem::from_samples(2, vec![nan]),
        Err(StabilityError::NonFinite(_))
    ));
    let system = PeriodicSystem::from_samples(1, vec![nalgebra::DMatrix::identity(2, 2)]).unwrap();
    assert!(transition_matrix(&system, 0, MagnusOrder::Sixth).is_err());
    let model = baseline_model(0.73);
    let (cond, t) = trimmed(&model, 0.1, None);
    let refs = references(&model.basis);
    let zero_samples = StabilityOptions {
        azimuth_samples: 0,
        ..StabilityOptions::default()
    };
    assert!(stability(&model, &t.response, &cond, &refs, 1.0, &zero_samples).is_err());
    let wrong = t.response.resized(2);
    let mut fewer = wrong.clone();
    fewer.n_modes = 5;
    fewer.coefficients.truncate(5 * fewer.n_coef());
    assert!(
        stability(
            &model,
            &fewer,
            &cond,
            &refs,
            1.0,
            &StabilityOptions::default()
        )
        .is_err()
    );
    assert!(
        stability(
            &model,
            &t.response,
            &cond,
            &refs[..5],
            1.0,
            &StabilityOptions::default()
        )
        .is_err()
    );
}
