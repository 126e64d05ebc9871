//! `assemble` end to end: from the ten perturbation runs to the constraint value.

use crate::flight::fixtures::{
    baseline_trim as trim, illustrative_paper_set as paper_set, linear_runs,
};
use crate::flight::*;

fn evaluate(settings: &FlightSettings) -> FlightEvaluation {
    let runs = linear_runs(&paper_set(), &PerturbationSteps::default());
    let d = LongitudinalDerivatives::from_central_differences(&runs, 0.0, &trim().scales).unwrap();
    assemble(&d, &trim(), settings).unwrap()
}

#[test]
fn runs_to_evaluation_recovers_the_derivatives_and_reports_consistently() {
    let e = evaluate(&FlightSettings::default());
    let back = e.derivatives_paper;
    let want = paper_set();
    for (a, b) in [
        (back.m_u, want.m_u),
        (back.z_w, want.z_w),
        (back.m_theta_1s, want.m_theta_1s),
    ] {
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }
    assert_eq!(e.phugoid_real_part_per_s, e.modes.phugoid_real_part());
    assert_eq!(e.t_f_s, e.closed_form.inflexion.t_f_s);
    assert_eq!(e.cyclic_response_constraint_s, e.t_f_s - 2.0);
    // Physical signs at this set: speed stability, pitch and heave damping.
    assert!(e.derivatives.m_u > 0.0 && e.derivatives.m_q < 0.0 && e.derivatives.z_w < 0.0);
    // The closed form used the full model's short-period pair.
    assert_eq!(e.closed_form.roots, e.modes.short_period.roots);
    assert!((e.closed_form.gamma_per_s + e.derivatives.m_q).abs() < 1e-15);
    // Every eigenvalue of the list is in one of the two pairs.
    for r in e.eigenvalues {
        let found = e
            .modes
            .phugoid
            .roots
            .iter()
            .chain(&e.modes.short_period.roots)
            .any(|p| (p.re - r.re).abs() < 1e-12 && (p.im - r.im).abs() < 1e-12);
        assert!(found, "{r:?} not identified");
    }
}

#[test]
fn constraint_follows_the_chosen_method() {
    let settings = FlightSettings {
        constraint_method: TfMethod::FullResponse,
        ..Default::default()
    };
    let e = evaluate(&settings);
    assert_eq!(e.t_f_s, e.full_response.t_f_s);
    assert_eq!(e.cyclic_response_constraint_s, e.full_response.t_f_s - 2.0);
    assert_eq!(
        e.n_ddot_at_limit_per_s2,
        e.full_response.n_ddot_at_limit_per_s2
    );
    let runs = linear_runs(&paper_set(), &PerturbationSteps::default());
    assert_eq!(
        assemble_from_runs(&runs, 0.0, &trim(), &settings).unwrap(),
        e
    );
    let two_state = FlightSettings {
        closed_form_roots: ShortPeriodRoots::TwoStateModel,
        ..Default::default()
    };
    let e2 = evaluate(&two_state);
    let sp = ShortPeriodModel::from_derivatives(&e2.derivatives, &e2.trim.condition).eigenvalues();
    assert_eq!(e2.closed_form.roots[0].re, sp[0].re);
}

#[test]
fn evaluation_round_trips_through_json() {
    let e = evaluate(&FlightSettings::default());
    let text = serde_json::to_string(&e).unwrap();
    let back: FlightEvaluation = serde_json::from_str(&text).unwrap();
    // serde_json without `float_roundtrip` may move the last bit; compare to 1e-15.
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * a.abs().max(b.abs()).max(1e-300);
    assert!(close(
        back.phugoid_real_part_per_s,
        e.phugoid_real_part_per_s
    ));
    assert!(close(back.derivatives.m_q, e.derivatives.m_q));
    assert!(close(back.t_f_s, e.t_f_s));
    assert_eq!(back.settings, e.settings);
    assert_eq!(back.modes.phugoid.oscillatory, e.modes.phugoid.oscillatory);
    let runs = linear_runs(&paper_set(), &PerturbationSteps::default());
    let text = serde_json::to_string(&runs).unwrap();
    assert!(text.contains("\"theta_1s\""), "{text}");
    let back: Vec<PerturbationRun> = serde_json::from_str(&text).unwrap();
    assert_eq!(back.len(), runs.len());
    assert_eq!(back[3].perturbation, runs[3].perturbation);
}

#[test]
fn bad_inputs_are_errors_not_numbers() {
    let runs = linear_runs(&paper_set(), &PerturbationSteps::default());
    let d = LongitudinalDerivatives::from_central_differences(&runs, 0.0, &trim().scales).unwrap();
    let mut t = trim();
    t.weight_coefficient = 0.006;
    assert!(matches!(
        assemble(&d, &t, &FlightSettings::default()),
        Err(FlightError::InconsistentWeight { .. })
    ));
    let mut t = trim();
    t.scales.mass_kg = -1.0;
    assert!(assemble(&d, &t, &FlightSettings::default()).is_err());
    let s = FlightSettings {
        t_f_limit_s: 0.0,
        ..Default::default()
    };
    assert!(assemble(&d, &trim(), &s).is_err());
    let mut bad = d;
    bad.x_u = f64::INFINITY;
    assert!(assemble(&bad, &trim(), &FlightSettings::default()).is_err());
}

#[test]
fn hingeless_like_set_shows_the_papers_situation() {
    // The paper's baseline: an unstable phugoid oscillation at μ = 0.3, a short period of
    // two real roots, and no inflexion by Eq. (9) (T_F = 5 s), while the full response,
    // driven by the cyclic's pitching moment, does inflect before 2 s.
    let e = evaluate(&FlightSettings::default());
    assert!(
        e.modes.phugoid.oscillatory && e.phugoid_real_part_per_s > 0.0,
        "{:?}",
        e.modes
    );
    assert!(!e.modes.short_period.oscillatory, "{:?}", e.modes);
    assert_eq!(e.closed_form.inflexion.first_zero_crossing_s, None);
    assert_eq!(e.t_f_s, 5.0);
    assert_eq!(e.cyclic_response_constraint_s, 3.0);
    assert!(e.closed_form.inflexion.n_ddot_at_limit_per_s2 > 0.0);
    let t = e
        .full_response
        .first_zero_crossing_s
        .expect("full response inflects");
    assert!(
        t < 2.0 && e.full_response.n_ddot_at_limit_per_s2 < 0.0,
        "{:?}",
        e.full_response
    );
}
