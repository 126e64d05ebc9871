//! The advance-ratio sweep of issue 5 through the study set-up: the case-1 soft
//! in-plane baseline (study file, its numerics), coupled trim at μ = 0, 0.05, ...,
//! 0.4, each from the previous trim, the first two lag modes' exponents followed
//! by continuity. `--nocapture` prints the markdown table.

mod common;

use std::collections::BTreeMap;

use rotor_physics::blade::ModeKind;
use rotor_physics::rotor::trim;
use rotor_physics::rotor::{Perturbation, conditions_at};
use rotor_physics::setup::analysis::{rotor_speed, stability_options};
use rotor_physics::setup::{design_values, rotor_setup};
use rotor_physics::stability::{references, references_from, stability, stability_at_trim};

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
    let (mut guess, mut previous) = (None, None);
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
        let lag = [1, 2].map(|o| r.mode(ModeKind::Lag, o).unwrap().clone());
        table += &format!(
            "| {mu:.2} | {:.6} | {:.5} | {:.4} | {:.6} | {:.5} | {:.4} |\n",
            lag[0].real_per_rev,
            lag[0].imag_per_rev,
            lag[0].real_per_s,
            lag[1].real_per_rev,
            lag[1].imag_per_rev,
            lag[1].real_per_s
        );
        // The pitched blade couples lag 1 to the heavily damped flap mode: its
        // frequency falls from 0.73 to 0.675/rev at μ = 0.4 (stability README).
        for (e, nu) in lag.iter().zip([0.73, 4.46]) {
            assert!(e.participation > 0.5, "μ {mu}: {e:?}");
            assert!((e.imag_per_rev - nu).abs() < 0.07, "μ {mu}: {e:?}");
        }
        if let Some(p) = &previous {
            let p: &rotor_physics::stability::StabilityReport = p;
            for e in &lag {
                let before = p
                    .exponents
                    .iter()
                    .find(|x| x.mode_index == e.mode_index)
                    .unwrap();
                assert_eq!((before.kind, before.ordinal), (e.kind, e.ordinal));
                assert!(
                    (e.imag_per_rev - before.imag_per_rev).abs() < 0.03,
                    "μ {mu}"
                );
            }
        }
        guess = Some(t.state);
        previous = Some(r);
    }
    println!("{table}");
}
