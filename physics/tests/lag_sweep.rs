//! The advance-ratio sweep of issue 5 through the study set-up: the case-1 soft
//! in-plane baseline (study file, its numerics), coupled trim at μ = 0, 0.05, ...,
//! 0.4, each from the previous trim, the first two lag modes' exponents followed
//! by continuity (each point's references from the previous point's report).
//! `--nocapture` prints the markdown table (README, "Lag exponents along μ").
//!
//! The one lag sweep: it also holds the checks of the stability module's former
//! sweep on a hand-built model of the same blade (issue 14).

mod common;

use std::collections::BTreeMap;

use rotor_physics::blade::ModeKind;
use rotor_physics::rotor::trim;
use rotor_physics::rotor::{Perturbation, conditions_at};
use rotor_physics::setup::analysis::{rotor_speed, stability_options};
use rotor_physics::setup::{design_values, rotor_setup};
use rotor_physics::stability::{
    StabilityReport, references, references_from, stability, stability_at_trim,
};

/// Along the sweep, the exponents labelled lag 1 and lag 2 stay on the basis's
/// lag modes (participation above one half) and near the rotating natural
/// frequencies; they keep their basis mode from one point to the next, their
/// frequencies move continuously (< 0.03/rev per step of 0.05 in μ); lag 1 is
/// stable and lag 2 weakly damped or weakly unstable (|ζ| < 0.02/rev).
#[test]
fn soft_inplane_lag_exponents_along_the_advance_ratio() {
    let spec = common::study("case1-soft-inplane.toml");
    let values = design_values(&spec, &BTreeMap::new()).unwrap();
    let mut s = rotor_setup(&spec, &values).unwrap();
    let (omega, options) = (rotor_speed(&spec), stability_options(&spec));
    let base = references(&s.model.basis);
    let mut table = String::from(
        "| μ | lag 1 ζ (1/rev) | lag 1 ω (1/rev) | lag 1 ζ (1/s) | lag 2 ζ (1/rev) | lag 2 ω (1/rev) | lag 2 ζ (1/s) |\n|---|---|---|---|---|---|---|\n",
    );
    let (mut guess, mut previous): (_, Option<StabilityReport>) = (None, None);
    for i in 0..=8 {
        let mu = 0.05 * i as f64;
        s.aircraft.advance_ratio = mu;
        let t = trim(&s.model, &s.aircraft, &s.numerics, guess.as_ref()).unwrap();
        let r = match &previous {
            None => stability_at_trim(&s.model, &s.aircraft, &t.state, omega, &options).unwrap(),
            Some(p) => {
                let cond = conditions_at(&s.aircraft, &t.state, &Perturbation::default());
                stability(
                    &s.model,
                    &t.state.response,
                    &cond,
                    &references_from(&base, p),
                    omega,
                    &options,
                )
                .unwrap()
            }
        };
        let lag = [1, 2].map(|o| r.mode(ModeKind::Lag, o).expect("lag mode").clone());
        table += &format!(
            "| {mu:.2} | {:.6} | {:.5} | {:.4} | {:.6} | {:.5} | {:.4} |\n",
            lag[0].real_per_rev,
            lag[0].imag_per_rev,
            lag[0].real_per_s,
            lag[1].real_per_rev,
            lag[1].imag_per_rev,
            lag[1].real_per_s
        );
        for (e, nu) in lag.iter().zip([0.73, 4.46]) {
            assert!(e.participation > 0.5, "μ {mu}: {e:?}");
            // The pitched blade couples lag 1 to the heavily damped flap mode: its
            // frequency falls from 0.73 to 0.675/rev at μ = 0.4 (stability
            // README), hence 0.07.
            assert!((e.imag_per_rev - nu).abs() < 0.07, "μ {mu}: {e:?}");
        }
        // Lag 1 is stable; lag 2 is near neutral along the sweep (weakly unstable
        // at low μ), the flap–lag–torsion coupling of the pitched blade (see the
        // stability module's `tests/lag2.rs` for the independent checks, and the
        // README).
        assert!(lag[0].real_per_rev < 0.0, "μ {mu}: {:?}", lag[0]);
        assert!(lag[1].real_per_rev.abs() < 0.02, "μ {mu}: {:?}", lag[1]);
        if let Some(p) = &previous {
            for (o, e) in (1..).zip(&lag) {
                // The exponent labelled lag o is on the same basis mode as the
                // previous point's lag o ...
                let was = p.mode(ModeKind::Lag, o).expect("lag mode");
                assert_eq!(e.mode_index, was.mode_index, "μ {mu}: lag {o}");
                // ... and the previous point's exponent of this basis mode had
                // this label.
                let before = p
                    .exponents
                    .iter()
                    .find(|x| x.mode_index == e.mode_index)
                    .unwrap();
                assert_eq!((before.kind, before.ordinal), (e.kind, e.ordinal));
                // 0.03: lag 1 moves smoothly by about 0.02/rev from μ = 0.35 to
                // 0.4 as its damping grows with the coupling.
                assert!(
                    (e.imag_per_rev - before.imag_per_rev).abs() < 0.03,
                    "μ {mu}: {e:?} after ω = {}",
                    before.imag_per_rev
                );
            }
        }
        guess = Some(t.state);
        previous = Some(r);
    }
    println!("{table}");
}
